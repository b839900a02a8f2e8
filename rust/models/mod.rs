//! Walker models.

pub mod described;
pub mod planar;
pub mod rimless;
pub mod simplest;
pub mod walker3d;
