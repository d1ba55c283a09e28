//! The `initial-conditions` study: cases 1 and 2 of Section 5 generalised,
//! random initial states in a box around the reference, for each law.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::control::Lemma1Terms;
use crate::error::ParameterError;
use crate::scenario::{Preset, Scenario};

use super::super::points::{Point, RunMode};
use super::super::row::{step_for, Row};
use super::super::spec::{check_runs_and_laws, rule};
use super::{law_line, FigurePoint, StudyKind};

/// Random initial states in a box around the reference, for each law
/// (the Section 5 preset of the law: case 1's gains and reference).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialConditionsStudy {
    /// Seed of the initial states.
    pub seed: u64,
    /// Runs per law.
    pub runs: usize,
    /// Simulated time per run (s).
    pub horizon: f64,
    /// Half-width of the box of x(0) − x_d(0) and y(0) − y_d(0) (m).
    pub position_box: f64,
    /// Half-width of the box of φ(0) − φ_d(0) (rad).
    pub heading_box: f64,
    /// Half-width of the box of ν(0) and ν_d(0) components (m/s, rad/s).
    pub velocity_box: f64,
    /// The laws, by preset name: "ismc-case1", "ftdo-ismc", "ftuo-ismc", …
    pub laws: Vec<Preset>,
}

impl StudyKind for InitialConditionsStudy {
    fn name(&self) -> &'static str {
        "initial-conditions"
    }
    fn question(&self) -> &'static str {
        "Cases 1 and 2 of Section 5 generalised: the distribution of each law's settling times over initial states in a box."
    }

    fn validate_fields(&self) -> Result<(), ParameterError> {
        for (field, value, max, why) in [
            (
                "position_box",
                self.position_box,
                1e3,
                "must lie in [0, 1000] m",
            ),
            (
                "heading_box",
                self.heading_box,
                core::f64::consts::PI,
                "must lie in [0, pi] rad",
            ),
            (
                "velocity_box",
                self.velocity_box,
                10.0,
                "must lie in [0, 10]",
            ),
        ] {
            if !(value.is_finite() && (0.0..=max).contains(&value)) {
                return Err(rule(field, value, why));
            }
        }
        check_runs_and_laws(self.runs, &self.laws)
    }

    fn horizon(&self) -> f64 {
        self.horizon
    }

    fn finest_step(&self) -> f64 {
        step_for(1e-3, self.position_box)
    }

    fn points(&self) -> Vec<Point> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut out = Vec::new();
        for _ in 0..self.runs {
            let mut u = |half: f64| {
                if half == 0.0 {
                    0.0
                } else {
                    rng.random_range(-half..half)
                }
            };
            let (p, h, v) = (self.position_box, self.heading_box, self.velocity_box);
            let de = [u(p), u(p), u(h)];
            let nu = [u(v), u(v), u(v)];
            let nu_d = [u(v), u(v), u(v)];
            let phi_d = u(core::f64::consts::PI);
            for name in &self.laws {
                let mut sc = Scenario::of(*name);
                let ic = &mut sc.initial;
                ic.eta_d[2] = phi_d;
                ic.nu_d = nu_d;
                ic.eta = [ic.eta_d[0] + de[0], ic.eta_d[1] + de[1], phi_d + de[2]];
                ic.nu = nu;
                let scale = de.iter().chain(&nu).fold(0.0_f64, |m, v| m.max(v.abs()));
                let mut inputs = de.to_vec();
                inputs.extend(nu);
                inputs.extend(nu_d);
                inputs.push(phi_d);
                out.push(Point {
                    law: name.name().to_string(),
                    terms: Lemma1Terms::FixedTime,
                    inputs,
                    scenario: sc,
                    horizon: self.horizon,
                    scale,
                    mode: RunMode::Continuous,
                });
            }
        }
        out
    }

    fn input_names(&self) -> &'static [&'static str] {
        &[
            "dx", "dy", "dphi", "u0", "v0", "r0", "u_d0", "v_d0", "r_d0", "phi_d0",
        ]
    }

    fn figure_point(&self, row: &Row) -> FigurePoint {
        let largest = row.inputs[..3].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        law_line(row, largest, row.settling[2])
    }

    fn axes(&self) -> (&'static str, &'static str) {
        (
            "largest pose offset max(|x - x_d|, |y - y_d| in m, |φ - φ_d| in rad) at t = 0",
            "settling time to 1e-3 (s)",
        )
    }
}
