//! Walker models.

pub mod planar;
/// The hand-unrolled planar walker the multibody one replaces; kept only for
/// the agreement test until the switch is complete.
#[doc(hidden)]
pub mod planar_legacy;
pub mod rimless;
pub mod simplest;
