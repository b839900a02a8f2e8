//! Walker models.

pub mod described;
pub mod described3d;
pub mod planar;
pub mod rimless;
pub mod simplest;
pub mod walker3d;
