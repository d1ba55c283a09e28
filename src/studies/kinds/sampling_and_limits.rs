//! The `sampling-and-limits` study: what a real loop does to each law, a
//! sampling rate, a per-axis thrust limit and one period of computational
//! delay (the τ computed at a sample applied over the next period, as under
//! a Jacobi co-simulation master such as OSP's libcosim).

use serde::{Deserialize, Serialize};

use crate::control::Lemma1Terms;
use crate::error::{Field, ParameterError};
use crate::scalar::math;
use crate::scenario::{Preset, Scenario};

use super::super::points::{Point, RunMode};
use super::super::row::Row;
use super::super::spec::{check_runs_and_laws, rule};
use super::{FigurePoint, StudyKind};

/// Each law sampled at each rate, without limits (if `unlimited`) and
/// under each per-axis magnitude limit on τ (with conditional integration
/// of z), with each computational delay of `delays`, from the law's
/// Section 5 initial state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SamplingAndLimitsStudy {
    /// Sampling rates (Hz).
    pub rates: Vec<f64>,
    /// Per-axis magnitude limits [surge N, sway N, yaw N·m].
    pub limits: Vec<[f64; 3]>,
    /// Whether to include the unlimited runs.
    pub unlimited: bool,
    /// Simulated time per run (s).
    pub horizon: f64,
    /// The laws, by preset name.
    pub laws: Vec<Preset>,
    /// Computational delays in sampling periods: 0 (τ applied over its own
    /// period) and/or 1 (over the next one). Default `[0]`.
    #[serde(default = "no_delay")]
    pub delays: Vec<u32>,
}

fn no_delay() -> Vec<u32> {
    vec![0]
}

impl StudyKind for SamplingAndLimitsStudy {
    fn name(&self) -> &'static str {
        "sampling-and-limits"
    }
    fn question(&self) -> &'static str {
        "What a real loop does to each law: settling, peak demand and chattering when τ is sampled (and delayed) and limited per axis."
    }

    fn validate_fields(&self) -> Result<(), ParameterError> {
        check_runs_and_laws(1, &self.laws)?;
        if self.rates.is_empty() {
            return Err(rule("rates", 0.0, "must name at least one rate"));
        }
        for (i, r) in self.rates.iter().enumerate() {
            if !(r.is_finite() && (1.0..=1e5).contains(r)) {
                return Err(ParameterError::rule(
                    Field::at("rates", i),
                    *r,
                    "must lie in [1, 1e5] Hz",
                ));
            }
        }
        for (i, l) in self.limits.iter().enumerate() {
            if let Some(v) = l.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
                return Err(ParameterError::rule(
                    Field::at("limits", i),
                    *v,
                    "every limit must be finite and > 0",
                ));
            }
        }
        if self.delays.is_empty() {
            return Err(rule("delays", 0.0, "must name at least one delay (0 or 1)"));
        }
        for (i, d) in self.delays.iter().enumerate() {
            if *d > 1 {
                return Err(ParameterError::rule(
                    Field::at("delays", i),
                    f64::from(*d),
                    "must be 0 or 1 sampling period",
                ));
            }
        }
        if self.limits.is_empty() && !self.unlimited {
            return Err(rule(
                "unlimited",
                0.0,
                "with no limits, the unlimited runs are the only ones: set it true",
            ));
        }
        Ok(())
    }

    fn horizon(&self) -> f64 {
        self.horizon
    }

    fn finest_step(&self) -> f64 {
        1e-3
    }

    fn points(&self) -> Vec<Point> {
        let mut cases: Vec<Option<[f64; 3]>> = Vec::new();
        if self.unlimited {
            cases.push(None);
        }
        cases.extend(self.limits.iter().map(|l| Some(*l)));
        let mut out = Vec::new();
        for name in &self.laws {
            let sc = Scenario::of(*name);
            for &delay in &self.delays {
                for &rate in &self.rates {
                    for &limit in &cases {
                        let l = limit.unwrap_or([f64::INFINITY; 3]);
                        out.push(Point {
                            law: name.name().to_string(),
                            terms: Lemma1Terms::FixedTime,
                            inputs: vec![rate, l[0], l[1], l[2], f64::from(delay)],
                            scenario: sc.clone(),
                            horizon: self.horizon,
                            scale: 1.0,
                            mode: RunMode::Sampled {
                                rate,
                                limit,
                                delayed: delay == 1,
                            },
                        });
                    }
                }
            }
        }
        out
    }

    fn input_names(&self) -> &'static [&'static str] {
        &[
            "rate",
            "limit_surge",
            "limit_sway",
            "limit_yaw",
            "delay_periods",
        ]
    }

    fn extra_names(&self) -> &'static [&'static str] {
        &["limited_fraction"]
    }

    fn figure_point(&self, row: &Row) -> FigurePoint {
        let limit = &row.inputs[1..4];
        // The limited cases in the file's order: 1, 2, … (0 unlimited; a
        // limit not in the file, from a row built by hand, after them).
        let case = if limit[0].is_finite() {
            let listed = self.limits.iter().position(|l| l.as_slice() == limit);
            listed.unwrap_or(self.limits.len()) + 1
        } else {
            0
        };
        let key = if case > 0 {
            format!(
                "{}, |tau| <= {} N, {} N, {} N·m",
                row.law, limit[0], limit[1], limit[2]
            )
        } else {
            row.law.clone()
        };
        // A delayed line after every undelayed case of its law.
        let delayed = row.inputs.get(4).is_some_and(|d| *d > 0.0);
        let (key, case) = if delayed {
            (
                format!("{key}, one period of delay"),
                case + self.limits.len() + 2,
            )
        } else {
            (key, case)
        };
        FigurePoint {
            key,
            case,
            x: math::log10(row.inputs[0]),
            y: row.settling[1],
        }
    }

    fn axes(&self) -> (&'static str, &'static str) {
        ("log10 sampling rate (Hz)", "settling time to 1e-2 (s)")
    }
}
