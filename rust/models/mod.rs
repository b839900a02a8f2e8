//! Walker models.

pub mod rimless;
pub mod simplest;
