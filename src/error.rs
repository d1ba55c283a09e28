//! Errors of the library: every one names the offending field, or the time
//! and state at which a run failed.

use thiserror::Error;

/// A parameter outside its domain, named by field.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("invalid parameter `{field}` = {value}: {reason}")]
pub struct ParameterError {
    /// The field's name, as in the parameter struct and the scenario files.
    pub field: String,
    /// The value that was rejected.
    pub value: f64,
    /// Why it was rejected.
    pub reason: String,
}

impl ParameterError {
    /// A parameter error for `field` with `value`.
    pub fn new(field: impl Into<String>, value: f64, reason: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            value,
            reason: reason.into(),
        }
    }
}

/// Checks that `value` is finite.
pub fn require_finite(field: &str, value: f64) -> Result<(), ParameterError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ParameterError::new(field, value, "must be finite"))
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn require_positive(field: &str, value: f64) -> Result<(), ParameterError> {
    require_finite(field, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(ParameterError::new(field, value, "must be > 0"))
    }
}

/// Checks that `value` lies in the open interval (`low`, `high`).
pub fn require_open_interval(
    field: &str,
    value: f64,
    low: f64,
    high: f64,
) -> Result<(), ParameterError> {
    require_finite(field, value)?;
    if value > low && value < high {
        Ok(())
    } else {
        Err(ParameterError::new(
            field,
            value,
            format!("must lie in the open interval ({low}, {high})"),
        ))
    }
}
