//! The one error type of the engine. Falling down is not an error: it is a
//! [`crate::hybrid::Status`] of a stride.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum CoreError {
    /// Bad input: the argument `name` is not acceptable.
    #[error("{name}: {reason}")]
    InvalidArgument { name: String, reason: String },
    /// The numerics failed (step size underflow, non-finite values, grazing event).
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// A stop was requested ([`crate::cancel`]), e.g. by Ctrl-C.
    #[error("cancelled")]
    Cancelled,
}

impl CoreError {
    pub fn invalid(name: impl Into<String>, reason: impl Into<String>) -> Self {
        CoreError::InvalidArgument {
            name: name.into(),
            reason: reason.into(),
        }
    }
}

/// Check that a parameter is finite.
pub fn finite(name: &str, v: f64) -> Result<f64, CoreError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(CoreError::invalid(name, format!("must be finite, got {v}")))
    }
}

/// Check that a parameter is finite and > 0.
pub fn positive(name: &str, v: f64) -> Result<f64, CoreError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(CoreError::invalid(
            name,
            format!("must be positive and finite, got {v}"),
        ))
    }
}

/// Check that a parameter is finite and >= 0.
pub fn non_negative(name: &str, v: f64) -> Result<f64, CoreError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(CoreError::invalid(
            name,
            format!("must be non-negative and finite, got {v}"),
        ))
    }
}

/// A slope angle in (-pi/2, pi/2).
pub fn slope(v: f64) -> Result<f64, CoreError> {
    if v.is_finite() && v.abs() < std::f64::consts::FRAC_PI_2 {
        Ok(v)
    } else {
        Err(CoreError::invalid(
            "slope",
            format!("must be an angle in (-pi/2, pi/2) radians, got {v}"),
        ))
    }
}
