//! The points of a study, drawn from its seed in order before any run.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::control::Lemma1Terms;
use crate::error::ParameterError;
use crate::scenario::{PlantSpec, Scenario};

use super::spec::terms_name;
use super::*;

impl Study {
    /// The study's points, drawn from its seed in order; the study is
    /// validated first.
    pub fn points(&self) -> Result<Vec<Point>, ParameterError> {
        self.validate()?;
        Ok(self.points_of_valid())
    }

    pub(super) fn points_of_valid(&self) -> Vec<Point> {
        match self {
            Study::FixedTime {
                seed,
                decades,
                samples_per_decade,
                horizon,
                laws,
            } => {
                let base = Scenario::of(Preset::IsmcCase1);
                let mut rng = ChaCha8Rng::seed_from_u64(*seed);
                let mut out = Vec::new();
                for k in decades[0]..=decades[1] {
                    let r = 10f64.powi(k);
                    for _ in 0..*samples_per_decade {
                        let theta: f64 =
                            rng.random_range(-core::f64::consts::PI..core::f64::consts::PI);
                        // The heading error grows with r up to ±π.
                        let heading: f64 =
                            r.min(core::f64::consts::PI) * rng.random_range(-1.0..1.0);
                        let mut sc = base.clone();
                        let ic = &mut sc.initial;
                        ic.eta = [
                            ic.eta_d[0] + r * theta.cos(),
                            ic.eta_d[1] + r * theta.sin(),
                            ic.eta_d[2] + heading,
                        ];
                        ic.nu = ic.nu_d;
                        for &terms in laws {
                            out.push(Point {
                                law: terms_name(terms).into(),
                                terms,
                                inputs: vec![r, theta, heading],
                                scenario: sc.clone(),
                                horizon: *horizon,
                                scale: r,
                                how: How::Continuous,
                            });
                        }
                    }
                }
                out
            }
            Study::InitialConditions {
                seed,
                runs,
                horizon,
                position_box,
                heading_box,
                velocity_box,
                laws,
            } => {
                let mut rng = ChaCha8Rng::seed_from_u64(*seed);
                let mut out = Vec::new();
                for _ in 0..*runs {
                    let mut u = |half: f64| {
                        if half == 0.0 {
                            0.0
                        } else {
                            rng.random_range(-half..half)
                        }
                    };
                    let de = [u(*position_box), u(*position_box), u(*heading_box)];
                    let nu = [u(*velocity_box), u(*velocity_box), u(*velocity_box)];
                    let nu_d = [u(*velocity_box), u(*velocity_box), u(*velocity_box)];
                    let phi_d = u(core::f64::consts::PI);
                    for name in laws {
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
                            horizon: *horizon,
                            scale,
                            how: How::Continuous,
                        });
                    }
                }
                out
            }
            Study::ModelError {
                seed,
                runs,
                horizon,
                spread,
                laws,
            } => {
                let mut rng = ChaCha8Rng::seed_from_u64(*seed);
                let mut out = Vec::new();
                for _ in 0..*runs {
                    let mut u = || {
                        if *spread == 0.0 {
                            1.0
                        } else {
                            1.0 + rng.random_range(-*spread..*spread)
                        }
                    };
                    let (inertia, damping) = (u(), u());
                    for name in laws {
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
                            horizon: *horizon,
                            scale: 1.0,
                            how: How::Continuous,
                        });
                    }
                }
                out
            }
            Study::SamplingAndLimits {
                rates,
                limits,
                unlimited,
                horizon,
                laws,
            } => {
                let mut cases: Vec<Option<[f64; 3]>> = Vec::new();
                if *unlimited {
                    cases.push(None);
                }
                cases.extend(limits.iter().map(|l| Some(*l)));
                let mut out = Vec::new();
                for name in laws {
                    let sc = Scenario::of(*name);
                    for &rate in rates {
                        for &limit in &cases {
                            let l = limit.unwrap_or([f64::INFINITY; 3]);
                            out.push(Point {
                                law: name.name().to_string(),
                                terms: Lemma1Terms::FixedTime,
                                inputs: vec![rate, l[0], l[1], l[2]],
                                scenario: sc.clone(),
                                horizon: *horizon,
                                scale: 1.0,
                                how: How::Sampled { rate, limit },
                            });
                        }
                    }
                }
                out
            }
            Study::StepSize {
                coarsest,
                levels,
                horizon,
                laws,
            } => {
                let mut out = Vec::new();
                for name in laws {
                    let sc = Scenario::of(*name);
                    for k in 0..*levels {
                        let step = coarsest / 2f64.powi(k as i32);
                        out.push(Point {
                            law: name.name().to_string(),
                            terms: Lemma1Terms::FixedTime,
                            inputs: vec![step],
                            scenario: sc.clone(),
                            horizon: *horizon,
                            scale: 1.0,
                            how: How::StepHalving { step },
                        });
                    }
                }
                out
            }
        }
    }
}

/// One run of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// The law (preset name, or the terms of (2) kept).
    pub law: String,
    /// The terms of (2) the law keeps.
    pub terms: Lemma1Terms,
    /// The varied inputs, named by [`Study::input_names`].
    pub inputs: Vec<f64>,
    /// The scenario run.
    pub scenario: Scenario,
    /// Simulated time (s).
    pub horizon: f64,
    /// Size of the initial error, for the step rule.
    pub scale: f64,
    /// How the point is run.
    pub how: How,
}

/// How a point is run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum How {
    /// The continuous-time closed loop at the step rule's h.
    Continuous,
    /// Sampled at `rate` Hz, τ limited per axis if `limit` is given.
    Sampled {
        /// Hz.
        rate: f64,
        /// Per-axis magnitude limits.
        limit: Option<[f64; 3]>,
    },
    /// The continuous-time closed loop at `step` and at `step`/2.
    StepHalving {
        /// The step (s).
        step: f64,
    },
}
