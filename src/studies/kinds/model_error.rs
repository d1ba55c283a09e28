//! The `model-error` study: the title's model uncertainty, plants whose
//! inertia and damping are scaled apart from the model the law keeps.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::analysis::metrics::RunMetrics;
use crate::control::Lemma1Terms;
use crate::error::ParameterError;
use crate::scenario::{PlantSpec, Preset, Scenario};
use crate::sim::{settling_time, Trace};

use super::super::points::{Point, RunMode};
use super::super::row::Row;
use super::super::spec::{check_runs_and_laws, rule};
use super::{law_line, FigurePoint, StudyKind};

/// Plants whose inertia and damping are scaled by random factors in
/// [1 − spread, 1 + spread]; the controller keeps the nominal model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelErrorStudy {
    /// Seed of the factors.
    pub seed: u64,
    /// Runs per law.
    pub runs: usize,
    /// Simulated time per run (s).
    pub horizon: f64,
    /// Largest relative change of a coefficient group (0.3 = ±30 %).
    pub spread: f64,
    /// The laws, by preset name.
    pub laws: Vec<Preset>,
}

impl StudyKind for ModelErrorStudy {
    fn name(&self) -> &'static str {
        "model-error"
    }
    fn question(&self) -> &'static str {
        "The title's model uncertainty: where FTDO-ISMC and FTUO-ISMC still track a plant whose inertia and damping are scaled apart from the model, and where they diverge."
    }

    fn validate_fields(&self) -> Result<(), ParameterError> {
        let spread = self.spread;
        if !(spread.is_finite() && (0.0..1.0).contains(&spread)) {
            return Err(rule("spread", spread, "must lie in [0, 1)"));
        }
        check_runs_and_laws(self.runs, &self.laws)
    }

    fn horizon(&self) -> f64 {
        self.horizon
    }

    fn finest_step(&self) -> f64 {
        1e-3
    }

    fn points(&self) -> Vec<Point> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut out = Vec::new();
        for _ in 0..self.runs {
            let mut u = || {
                if self.spread == 0.0 {
                    1.0
                } else {
                    1.0 + rng.random_range(-self.spread..self.spread)
                }
            };
            let (inertia, damping) = (u(), u());
            for name in &self.laws {
                let mut sc = Scenario::of(*name);
                sc.plant = Some(PlantSpec {
                    inertia_scale: inertia,
                    damping_scale: damping,
                    ..PlantSpec::default()
                });
                out.push(Point {
                    law: name.name().to_string(),
                    terms: Lemma1Terms::FixedTime,
                    inputs: vec![inertia, damping],
                    scenario: sc,
                    horizon: self.horizon,
                    scale: 1.0,
                    mode: RunMode::Continuous,
                });
            }
        }
        out
    }

    fn input_names(&self) -> &'static [&'static str] {
        &["inertia_scale", "damping_scale"]
    }

    fn extra_names(&self) -> &'static [&'static str] {
        &[
            "settle_eta_1e-3",
            "settle_sigma_1e-3",
            "assumption_rate_over_beta",
        ]
    }

    /// The settling times of ‖η_e‖∞ (pose) and ‖σ_e‖∞ (velocity) of (20) to
    /// 1e-3 apart, and max over axes of sup|rateᵢ|/βᵢ along the run: the
    /// rate is Φ̇ of the plant's lumped disturbance (36) for the FTUO
    /// (Assumption 2, which fails where it reaches 1), ḋ for the FTDO
    /// (Assumption 1); empty for a law without an observer.
    fn extras_of_trace(&self, trace: &Trace, metrics: &RunMetrics) -> Vec<Option<f64>> {
        let t: Vec<f64> = trace.samples.iter().map(|p| p.t).collect();
        let norm = |f: fn(&crate::sim::Sample) -> f64| -> Vec<f64> {
            trace.samples.iter().map(f).collect()
        };
        let eta = settling_time(&t, &norm(|p| p.eta_e.amax()), 1e-3);
        let sigma = settling_time(&t, &norm(|p| p.sigma_e.amax()), 1e-3);
        let ratio = metrics.assumption.as_ref().map(|a| {
            (0..3)
                .map(|i| a.sup_rate[i] / a.beta[i])
                .fold(0.0, f64::max)
        });
        vec![eta, sigma, ratio]
    }

    fn figure_point(&self, row: &Row) -> FigurePoint {
        law_line(row, row.inputs[0], row.settling[1])
    }

    fn axes(&self) -> (&'static str, &'static str) {
        (
            "plant inertia scale (× the model's M)",
            "settling time to 1e-2 (s)",
        )
    }
}
