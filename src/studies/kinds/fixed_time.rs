//! The `fixed-time` study: Theorem 1's fixed time over decades of initial
//! position error, for the ISMC of case 1 with the terms of (2) it keeps.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::control::Lemma1Terms;
use crate::error::ParameterError;
use crate::scalar::math;
use crate::scenario::{Preset, Scenario};

use super::super::points::{Point, RunMode};
use super::super::row::{step_for, Row};
use super::super::spec::{rule, terms_name};
use super::{law_line, FigurePoint, StudyKind};

/// Initial position errors r = 10^k m over decades, in random directions,
/// with heading errors uniform in ±min(r, π), for the ISMC of case 1 with
/// the terms of (2) that `laws` keeps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FixedTimeStudy {
    /// Seed of the directions and headings.
    pub seed: u64,
    /// Lowest and highest decade k of the error 10^k m.
    pub decades: [i32; 2],
    /// Random directions (and headings) per decade.
    pub samples_per_decade: usize,
    /// Simulated time per run (s).
    pub horizon: f64,
    /// The laws compared: "fixed-time", "finite-time", "exponential".
    pub laws: Vec<Lemma1Terms>,
}

impl StudyKind for FixedTimeStudy {
    fn name(&self) -> &'static str {
        "fixed-time"
    }
    fn question(&self) -> &'static str {
        "Theorem 1's fixed time: does the ISMC's settling time plateau below T₀ + T_f of Lemma 1 while the finite-time (k'' = 0) and exponential (linear) laws of the same surface grow?"
    }

    fn validate_fields(&self) -> Result<(), ParameterError> {
        let [lo, hi] = self.decades;
        if lo > hi || lo < -6 || hi > 6 {
            return Err(rule(
                "decades",
                f64::from(lo),
                "must be [lo, hi] with -6 <= lo <= hi <= 6",
            ));
        }
        if self.samples_per_decade == 0 || self.samples_per_decade > 1000 {
            return Err(rule(
                "samples_per_decade",
                self.samples_per_decade as f64,
                "must be 1 to 1000",
            ));
        }
        if self.laws.is_empty() {
            return Err(rule("laws", 0.0, "must name at least one law"));
        }
        Ok(())
    }

    fn horizon(&self) -> f64 {
        self.horizon
    }

    fn finest_step(&self) -> f64 {
        step_for(1e-3, math::powi(10f64, self.decades[1]))
    }

    fn points(&self) -> Vec<Point> {
        let base = Scenario::of(Preset::IsmcCase1);
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut out = Vec::new();
        for k in self.decades[0]..=self.decades[1] {
            let r = math::powi(10f64, k);
            for _ in 0..self.samples_per_decade {
                let theta: f64 = rng.random_range(-core::f64::consts::PI..core::f64::consts::PI);
                // The heading error grows with r up to ±π.
                let heading: f64 = r.min(core::f64::consts::PI) * rng.random_range(-1.0..1.0);
                let mut sc = base.clone();
                let ic = &mut sc.initial;
                ic.eta = [
                    ic.eta_d[0] + r * math::cos(theta),
                    ic.eta_d[1] + r * math::sin(theta),
                    ic.eta_d[2] + heading,
                ];
                ic.nu = ic.nu_d;
                for &terms in &self.laws {
                    out.push(Point {
                        law: terms_name(terms).into(),
                        terms,
                        inputs: vec![r, theta, heading],
                        scenario: sc.clone(),
                        horizon: self.horizon,
                        scale: r,
                        mode: RunMode::Continuous,
                    });
                }
            }
        }
        out
    }

    fn input_names(&self) -> &'static [&'static str] {
        &["r", "direction", "heading"]
    }

    fn figure_point(&self, row: &Row) -> FigurePoint {
        let mut point = law_line(row, math::log10(row.inputs[0]), row.settling[2]);
        // The legend says which terms of (2) each law keeps.
        point.key += match row.law.as_str() {
            "fixed-time" => " (every term of (2))",
            "finite-time" => " (k₁'', k₂'' terms dropped)",
            "exponential" => " (k₁'x₁ + k₂'x₂ alone)",
            _ => "",
        };
        point
    }

    fn axes(&self) -> (&'static str, &'static str) {
        (
            "log10 initial position error r (m)",
            "settling time to 1e-3 (s)",
        )
    }
}
