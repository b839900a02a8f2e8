//! Walker models.

pub mod planar;
pub mod rimless;
pub mod simplest;
pub mod walker3d;
