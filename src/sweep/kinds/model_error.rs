//! The `model-error` study: the title's model uncertainty, plants whose
//! inertia and damping are scaled apart from the model the law keeps.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::control::Lemma1Terms;
use crate::error::ParameterError;
use crate::scenario::{PlantSpec, Preset, Scenario};

use super::super::points::{How, Point};
use super::super::run::Row;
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
                    how: How::Continuous,
                });
            }
        }
        out
    }

    fn input_names(&self) -> &'static [&'static str] {
        &["inertia_scale", "damping_scale"]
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
