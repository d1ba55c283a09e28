//! Study files: parsing, validation with the line of the key, the presets
//! and each study's column names.

use crate::control::Lemma1Terms;
use crate::error::{ParameterError, Requirement};

use super::run::step_for;
use super::*;

pub(super) fn rule(field: &'static str, value: f64, rule: &'static str) -> ParameterError {
    ParameterError::rule(field, value, rule)
}

impl Study {
    /// A preset study by name (the files in `studies/`).
    pub fn preset(name: &str) -> Option<Study> {
        let text = match name {
            "fixed-time" => include_str!("../../studies/fixed-time.toml"),
            "initial-conditions" => include_str!("../../studies/initial-conditions.toml"),
            "model-error" => include_str!("../../studies/model-error.toml"),
            "sampling-and-limits" => include_str!("../../studies/sampling-and-limits.toml"),
            "step-size" => include_str!("../../studies/step-size.toml"),
            _ => return None,
        };
        // Cannot fail: the five files are compiled in, and
        // tests/cli.rs and tests/sweep.rs parse and run every preset.
        Some(Study::from_toml(text).expect("the preset study files are valid"))
    }

    /// Parses and validates a study file.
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
        match self {
            Study::FixedTime { .. } => "fixed-time",
            Study::InitialConditions { .. } => "initial-conditions",
            Study::ModelError { .. } => "model-error",
            Study::SamplingAndLimits { .. } => "sampling-and-limits",
            Study::StepSize { .. } => "step-size",
        }
    }

    /// Checks every value against its domain, naming the field.
    pub fn validate(&self) -> Result<(), ParameterError> {
        let horizon = match self {
            Study::FixedTime {
                decades,
                samples_per_decade,
                horizon,
                laws,
                ..
            } => {
                if decades[0] > decades[1] || decades[0] < -6 || decades[1] > 6 {
                    return Err(rule(
                        "decades",
                        f64::from(decades[0]),
                        "must be [lo, hi] with -6 <= lo <= hi <= 6",
                    ));
                }
                if *samples_per_decade == 0 || *samples_per_decade > 1000 {
                    return Err(rule(
                        "samples_per_decade",
                        *samples_per_decade as f64,
                        "must be 1 to 1000",
                    ));
                }
                if laws.is_empty() {
                    return Err(rule("laws", 0.0, "must name at least one law"));
                }
                *horizon
            }
            Study::InitialConditions {
                runs,
                horizon,
                position_box,
                heading_box,
                velocity_box,
                laws,
                ..
            } => {
                for (f, v, why) in [
                    ("position_box", *position_box, "must lie in [0, 1000] m"),
                    ("heading_box", *heading_box, "must lie in [0, pi] rad"),
                    ("velocity_box", *velocity_box, "must lie in [0, 10]"),
                ] {
                    let max = match f {
                        "position_box" => 1e3,
                        "heading_box" => core::f64::consts::PI,
                        _ => 10.0,
                    };
                    if !(v.is_finite() && (0.0..=max).contains(&v)) {
                        return Err(rule(f, v, why));
                    }
                }
                check_runs_and_laws(*runs, laws)?;
                *horizon
            }
            Study::ModelError {
                runs,
                horizon,
                spread,
                laws,
                ..
            } => {
                if !(spread.is_finite() && *spread >= 0.0 && *spread < 1.0) {
                    return Err(rule("spread", *spread, "must lie in [0, 1)"));
                }
                check_runs_and_laws(*runs, laws)?;
                *horizon
            }
            Study::SamplingAndLimits {
                rates,
                limits,
                unlimited,
                horizon,
                laws,
            } => {
                check_runs_and_laws(1, laws)?;
                if rates.is_empty() {
                    return Err(rule("rates", 0.0, "must name at least one rate"));
                }
                for (i, r) in rates.iter().enumerate() {
                    if !(r.is_finite() && (1.0..=1e5).contains(r)) {
                        return Err(ParameterError::rule(
                            crate::error::Field::at("rates", i),
                            *r,
                            "must lie in [1, 1e5] Hz",
                        ));
                    }
                }
                for (i, l) in limits.iter().enumerate() {
                    if let Some(v) = l.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
                        return Err(ParameterError::rule(
                            crate::error::Field::at("limits", i),
                            *v,
                            "every limit must be finite and > 0",
                        ));
                    }
                }
                if limits.is_empty() && !unlimited {
                    return Err(rule(
                        "unlimited",
                        0.0,
                        "with no limits, the unlimited runs are the only ones: set it true",
                    ));
                }
                *horizon
            }
            Study::StepSize {
                coarsest,
                levels,
                horizon,
                laws,
            } => {
                check_runs_and_laws(1, laws)?;
                if !(coarsest.is_finite() && *coarsest > 0.0 && *coarsest <= 0.01) {
                    return Err(rule("coarsest", *coarsest, "must lie in (0, 0.01] s"));
                }
                if !(2..=16).contains(levels) {
                    return Err(rule("levels", *levels as f64, "must be 2 to 16"));
                }
                // The steps must divide the 10 ms record interval.
                let n = 0.01 / coarsest;
                if (n - n.round()).abs() > 1e-9 * n {
                    return Err(ParameterError::new(
                        "coarsest",
                        *coarsest,
                        Requirement::Derived {
                            rule: "must divide the 10 ms record interval, here 0.01 / coarsest =",
                            number: n,
                        },
                    ));
                }
                *horizon
            }
        };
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
        let finest = match self {
            Study::FixedTime { decades, .. } => step_for(1e-3, 10f64.powi(decades[1])),
            Study::InitialConditions { position_box, .. } => step_for(1e-3, *position_box),
            Study::ModelError { .. } | Study::SamplingAndLimits { .. } => 1e-3,
            Study::StepSize {
                coarsest, levels, ..
            } => coarsest / 2f64.powi(*levels as i32),
        };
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
        match self {
            Study::FixedTime { .. } => &["r", "direction", "heading"],
            Study::InitialConditions { .. } => &[
                "dx", "dy", "dphi", "u0", "v0", "r0", "u_d0", "v_d0", "r_d0", "phi_d0",
            ],
            Study::ModelError { .. } => &["inertia_scale", "damping_scale"],
            Study::SamplingAndLimits { .. } => &["rate", "limit_surge", "limit_sway", "limit_yaw"],
            Study::StepSize { .. } => &["h"],
        }
    }

    /// Names of the study-specific outputs, in the order of [`Row::extra`].
    pub fn extra_names(&self) -> &'static [&'static str] {
        match self {
            Study::SamplingAndLimits { .. } => &["limited_fraction"],
            Study::StepSize { .. } => &["difference_to_half_step", "observed_order"],
            _ => &[],
        }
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
