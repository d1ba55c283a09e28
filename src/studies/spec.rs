//! Study files: parsing, validation with the line of the key, the presets
//! and each study's column names.

use crate::control::Lemma1Terms;
use crate::error::{ParameterError, Requirement};

use super::*;

pub(super) fn rule(field: &'static str, value: f64, rule: &'static str) -> ParameterError {
    ParameterError::rule(field, value, rule)
}

impl Study {
    /// A preset study by name (the files in `studies/`).
    pub fn preset(name: &str) -> Option<Study> {
        let text = match name {
            "computational-delay" => include_str!("../../studies/computational-delay.toml"),
            "fixed-time" => include_str!("../../studies/fixed-time.toml"),
            "initial-conditions" => include_str!("../../studies/initial-conditions.toml"),
            "model-error" => include_str!("../../studies/model-error.toml"),
            "sampling-and-limits" => include_str!("../../studies/sampling-and-limits.toml"),
            "step-size" => include_str!("../../studies/step-size.toml"),
            _ => return None,
        };
        // Cannot fail: the six files are compiled in, and
        // tests/cli.rs and tests/sweep.rs parse and run every preset.
        Some(Study::from_toml(text).expect("the preset study files are valid"))
    }

    /// Parses and validates a study file.
    ///
    /// # Errors
    ///
    /// [`StudyError::Parse`] for malformed TOML, an unknown key or a missing
    /// field, with its line where known; [`StudyError::Invalid`] for a value
    /// [`Self::validate`] rejects, with the key's line.
    pub fn from_toml(text: &str) -> Result<Study, StudyError> {
        let study: Study = toml::from_str(text).map_err(|e| parse_error(text, &e))?;
        study.validate().map_err(|error| StudyError::Invalid {
            line: crate::scenario::locate(text, error.field.name),
            error,
        })?;
        Ok(study)
    }

    /// The study's name (its `study` tag).
    pub fn name(&self) -> &'static str {
        self.kind().name()
    }

    /// The question the study asks of the paper, in a sentence (its page's
    /// first line).
    pub fn question(&self) -> &'static str {
        self.kind().question()
    }

    /// Checks every value against its domain, naming the field: the kind's
    /// own fields, then what every study shares (the horizon, a whole number
    /// of 10 ms records, the step budget of one run).
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming the kind's field outside its domain, or
    /// `horizon` if not in (0, 1e4] s, not a whole number of 10 ms, or needing
    /// more than 2e7 RK4 steps at the study's finest step.
    pub fn validate(&self) -> Result<(), ParameterError> {
        let kind = self.kind();
        kind.validate_fields()?;
        let horizon = kind.horizon();
        if !(horizon.is_finite() && horizon > 0.0 && horizon <= 1e4) {
            return Err(rule("horizon", horizon, "must lie in (0, 1e4] s"));
        }
        // A whole number of 10 ms records.
        if ((horizon / 0.01).round() * 0.01 - horizon).abs() > 1e-9 {
            return Err(ParameterError::new(
                "horizon",
                horizon,
                Requirement::MultipleOf { step: 0.01 },
            ));
        }
        // No run longer than MAX_STEPS_PER_RUN RK4 steps (memory and time:
        // the simulator keeps τ of every step).
        let finest = kind.finest_step();
        if horizon / finest > MAX_STEPS_PER_RUN {
            return Err(ParameterError::new(
                "horizon",
                horizon,
                Requirement::Derived {
                    rule: "needs more than 2e7 RK4 steps in one run at the study's finest step; shorten it or lower the largest decade, here steps =",
                    number: horizon / finest,
                },
            ));
        }
        Ok(())
    }

    /// Names of the inputs of a point, in the order of [`Point::inputs`].
    pub fn input_names(&self) -> &'static [&'static str] {
        self.kind().input_names()
    }

    /// Names of the study-specific outputs, in the order of [`Row::extra`].
    pub fn extra_names(&self) -> &'static [&'static str] {
        self.kind().extra_names()
    }
}

/// The parser's error with its line: from its span, or (for the tagged
/// study enum, whose errors carry no span) from the key it names.
pub(super) fn parse_error(text: &str, e: &toml::de::Error) -> StudyError {
    let line = e
        .span()
        .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1)
        .or_else(|| {
            let message = e.message();
            let quoted = message.split('`').nth(1)?;
            if message.starts_with("unknown variant") {
                // A value (a law's name): the line that holds it quoted.
                let needle = format!("\"{quoted}\"");
                return text
                    .lines()
                    .position(|l| l.contains(&needle))
                    .map(|i| i + 1);
            }
            crate::scenario::locate(text, quoted)
        });
    StudyError::Parse {
        message: e.message().trim().to_string(),
        line,
    }
}

pub(super) fn check_runs_and_laws(runs: usize, laws: &[Preset]) -> Result<(), ParameterError> {
    if runs == 0 || runs > 100_000 {
        return Err(rule("runs", runs as f64, "must be 1 to 100000"));
    }
    if laws.is_empty() {
        return Err(rule("laws", 0.0, "must name at least one law"));
    }
    // A name that is no preset is refused by the parser, with its line.
    Ok(())
}

pub(super) fn terms_name(terms: Lemma1Terms) -> &'static str {
    match terms {
        Lemma1Terms::FixedTime => "fixed-time",
        Lemma1Terms::FiniteTime => "finite-time",
        Lemma1Terms::Exponential => "exponential",
    }
}
