//! The `step-size` study: the observed order of the closed loop's RK4, with
//! and without the sign() observers.

use serde::{Deserialize, Serialize};

use crate::control::Lemma1Terms;
use crate::error::{ParameterError, Requirement};
use crate::scalar::math;
use crate::scenario::{Preset, Scenario};

use super::super::points::{Point, RunMode};
use super::super::row::Row;
use super::super::spec::{check_runs_and_laws, rule};
use super::{law_line, FigurePoint, StudyKind};

/// Each law at h = `coarsest`/2^k, k = 0 … `levels` − 1, each against its
/// own run at h/2: the state difference and the observed order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepSizeStudy {
    /// The largest step (s).
    pub coarsest: f64,
    /// Number of halvings.
    pub levels: usize,
    /// Simulated time per run (s).
    pub horizon: f64,
    /// The laws, by preset name.
    pub laws: Vec<Preset>,
}

impl StudyKind for StepSizeStudy {
    fn name(&self) -> &'static str {
        "step-size"
    }
    fn question(&self) -> &'static str {
        "The observed order of the closed loop under RK4 (the mean log₂ ratio of successive differences), with and without the sign() observers."
    }

    fn validate_fields(&self) -> Result<(), ParameterError> {
        check_runs_and_laws(1, &self.laws)?;
        let coarsest = self.coarsest;
        if !(coarsest.is_finite() && coarsest > 0.0 && coarsest <= 0.01) {
            return Err(rule("coarsest", coarsest, "must lie in (0, 0.01] s"));
        }
        if !(2..=16).contains(&self.levels) {
            return Err(rule("levels", self.levels as f64, "must be 2 to 16"));
        }
        // The steps must divide the 10 ms record interval.
        let n = 0.01 / coarsest;
        if (n - n.round()).abs() > 1e-9 * n {
            return Err(ParameterError::new(
                "coarsest",
                coarsest,
                Requirement::Derived {
                    rule: "must divide the 10 ms record interval, here 0.01 / coarsest =",
                    number: n,
                },
            ));
        }
        Ok(())
    }

    fn horizon(&self) -> f64 {
        self.horizon
    }

    fn finest_step(&self) -> f64 {
        self.coarsest / math::powi(2f64, self.levels as i32)
    }

    fn points(&self) -> Vec<Point> {
        let mut out = Vec::new();
        for name in &self.laws {
            let sc = Scenario::of(*name);
            for k in 0..self.levels {
                let step = self.coarsest / math::powi(2f64, k as i32);
                out.push(Point {
                    law: name.name().to_string(),
                    terms: Lemma1Terms::FixedTime,
                    inputs: vec![step],
                    scenario: sc.clone(),
                    horizon: self.horizon,
                    scale: 1.0,
                    mode: RunMode::StepHalving { step },
                });
            }
        }
        out
    }

    fn input_names(&self) -> &'static [&'static str] {
        &["h"]
    }

    fn extra_names(&self) -> &'static [&'static str] {
        &["difference_to_half_step", "observed_order"]
    }

    fn figure_point(&self, row: &Row) -> FigurePoint {
        let d = row.extra.first().copied().flatten().filter(|d| *d > 0.0);
        law_line(row, math::log10(row.inputs[0]), d.map(math::log10))
    }

    fn axes(&self) -> (&'static str, &'static str) {
        (
            "log10 RK4 step h (s)",
            "log10 max |η, ν difference| to h/2 (m, rad, m/s, rad/s)",
        )
    }

    /// The observed order between successive levels of one law (log₂ of
    /// the ratio of their differences to the half step, in `extra[1]`).
    /// Idempotent: it reads only `extra[0]`; a row without those entries is
    /// left as it is.
    fn join(&self, rows: &mut [Row]) {
        for k in 0..rows.len().saturating_sub(1) {
            if rows[k].law != rows[k + 1].law {
                continue;
            }
            let next = rows[k + 1].extra.first().copied().flatten();
            if let (Some(a), Some(b)) = (rows[k].extra.first().copied().flatten(), next) {
                if let Some(order) = rows[k].extra.get_mut(1).filter(|_| a > 0.0 && b > 0.0) {
                    *order = Some(math::log2(a / b));
                }
            }
        }
    }
}
