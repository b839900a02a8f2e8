//! passivewalk's engine: passive-dynamic walker models as hybrid systems,
//! an adaptive Runge-Kutta integrator with event location, and the stride
//! map with its exact (variational) Jacobian.
//!
//! Plain Rust; the Python bindings live in `py/` behind the `python` feature.

pub mod cancel;
pub mod description;
pub mod dual;
pub mod error;
pub mod hybrid;
pub mod integrator;
pub mod models;
pub mod multibody;
pub mod pool;
pub mod sweep;
pub mod tableau;
pub mod trig;

#[cfg(feature = "python")]
mod py;

pub use error::CoreError;
pub use hybrid::{HybridModel, Status, StrideOptions, StrideOutcome, simulate, stride, strides};
pub use integrator::Method;
