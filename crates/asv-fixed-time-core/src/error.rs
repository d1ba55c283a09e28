//! Errors of the library: every one names the offending field, or the time
//! and state at which a run failed.
//!
//! A [`ParameterError`] holds no heap data: a field is a `&'static str` name
//! with an optional axis index and an optional enclosing table (set by the
//! scenario files), and the requirement that failed carries its numbers, so
//! the no_std core reports the same error as the simulator.

use core::fmt;

use thiserror::Error;

/// Where a parameter sits: `table.name[index]`, e.g. `observer.beta[2]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Field {
    /// The enclosing table of a scenario file, if any.
    pub table: Option<&'static str>,
    /// The parameter's name, as in its struct and the scenario files.
    pub name: &'static str,
    /// The axis (0-based) for per-axis gains.
    pub index: Option<usize>,
}

impl Field {
    /// A scalar parameter `name`.
    pub const fn new(name: &'static str) -> Self {
        Self {
            table: None,
            name,
            index: None,
        }
    }

    /// Axis `index` of the per-axis parameter `name`.
    pub const fn at(name: &'static str, index: usize) -> Self {
        Self {
            table: None,
            name,
            index: Some(index),
        }
    }

    /// The same field inside `table`.
    pub const fn in_table(self, table: &'static str) -> Self {
        Self {
            table: Some(table),
            ..self
        }
    }
}

impl From<&'static str> for Field {
    fn from(name: &'static str) -> Self {
        Field::new(name)
    }
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(t) = self.table {
            write!(f, "{t}.")?;
        }
        f.write_str(self.name)?;
        if let Some(i) = self.index {
            write!(f, "[{i}]")?;
        }
        Ok(())
    }
}

impl PartialEq<&str> for Field {
    /// Compares with the printed form, e.g. `"observer.beta[2]"`.
    fn eq(&self, other: &&str) -> bool {
        let mut printed = FixedText::<96>::new();
        fmt::write(&mut printed, format_args!("{self}")).is_ok() && printed.as_str() == *other
    }
}

/// A small stack buffer for comparing a printed field without allocating.
struct FixedText<const N: usize> {
    bytes: [u8; N],
    len: usize,
}

impl<const N: usize> FixedText<N> {
    fn new() -> Self {
        Self {
            bytes: [0; N],
            len: 0,
        }
    }
    fn as_str(&self) -> &str {
        core::str::from_utf8(&self.bytes[..self.len]).unwrap_or("")
    }
}

impl<const N: usize> fmt::Write for FixedText<N> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let end = self.len + s.len();
        if end > N {
            return Err(fmt::Error);
        }
        self.bytes[self.len..end].copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

/// The requirement a parameter failed, with its numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Requirement {
    /// The value must be finite.
    Finite,
    /// The value must be finite and > 0.
    Positive,
    /// The value must lie in the open interval (low, high).
    OpenInterval {
        /// The lower end.
        low: f64,
        /// The upper end.
        high: f64,
    },
    /// The value must be a whole multiple of `step` (the integration step).
    MultipleOf {
        /// The step.
        step: f64,
    },
    /// A rule in words, with the number it was checked on (a derived
    /// quantity, or the other side of an equality).
    Derived {
        /// The rule.
        rule: &'static str,
        /// The number the rule was checked on.
        number: f64,
    },
    /// A rule in words.
    Rule(&'static str),
}

impl fmt::Display for Requirement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Requirement::Finite => f.write_str("must be finite"),
            Requirement::Positive => f.write_str("must be > 0"),
            Requirement::OpenInterval { low, high } => {
                write!(f, "must lie in the open interval ({low}, {high})")
            }
            Requirement::MultipleOf { step } => {
                write!(f, "must be a whole multiple of step = {step}")
            }
            Requirement::Derived { rule, number } => write!(f, "{rule} ({number})"),
            Requirement::Rule(rule) => f.write_str(rule),
        }
    }
}

/// A parameter outside its domain, named by field.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[error("invalid parameter `{field}` = {value}: {requirement}")]
pub struct ParameterError {
    /// The field, as in the parameter struct and the scenario files.
    pub field: Field,
    /// The value that was rejected.
    pub value: f64,
    /// What it failed.
    pub requirement: Requirement,
}

impl ParameterError {
    /// A parameter error for `field` with `value`.
    pub fn new(field: impl Into<Field>, value: f64, requirement: Requirement) -> Self {
        Self {
            field: field.into(),
            value,
            requirement,
        }
    }

    /// A rule in words broken by `value` of `field`.
    pub fn rule(field: impl Into<Field>, value: f64, rule: &'static str) -> Self {
        Self::new(field, value, Requirement::Rule(rule))
    }

    /// The same error with its field inside `table`.
    pub fn in_table(mut self, table: &'static str) -> Self {
        self.field = self.field.in_table(table);
        self
    }
}

/// Checks that `value` is finite.
///
/// # Errors
///
/// [`ParameterError`] with [`Requirement::Finite`] naming `field` if `value`
/// is NaN or infinite.
pub fn require_finite(field: impl Into<Field>, value: f64) -> Result<(), ParameterError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ParameterError::new(field, value, Requirement::Finite))
    }
}

/// Checks that `value` is finite and strictly positive.
///
/// # Errors
///
/// [`ParameterError`] naming `field`: [`Requirement::Finite`] if `value` is
/// not finite, [`Requirement::Positive`] if it is ≤ 0.
pub fn require_positive(field: impl Into<Field>, value: f64) -> Result<(), ParameterError> {
    let field = field.into();
    require_finite(field, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(ParameterError::new(field, value, Requirement::Positive))
    }
}

/// Checks that `value` lies in the open interval (`low`, `high`).
///
/// # Errors
///
/// [`ParameterError`] naming `field`: [`Requirement::Finite`] if `value` is
/// not finite, [`Requirement::OpenInterval`] if it is outside (`low`, `high`).
pub fn require_open_interval(
    field: impl Into<Field>,
    value: f64,
    low: f64,
    high: f64,
) -> Result<(), ParameterError> {
    let field = field.into();
    require_finite(field, value)?;
    if value > low && value < high {
        Ok(())
    } else {
        Err(ParameterError::new(
            field,
            value,
            Requirement::OpenInterval { low, high },
        ))
    }
}
