//! Measurement noise and bias on η and ν (beyond the paper, which measures
//! exactly): y = (η + b_η + n_η, ν + b_ν + n_ν) with nᵢ independent normal
//! samples of the given standard deviations, drawn once per integration
//! step and held over its RK4 stages (a sensor sampled at the step rate),
//! from a ChaCha8 stream seeded by `seed`: the same seed gives the same
//! stream on every platform, but for the normal sampler's rare slow path,
//! which calls exp and ln through `rand_distr` (std's, not the core's libm).
//! The plant and the recorded errors use the true state; only the
//! controller sees y, through a [`Sensor`].

use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::control::Measurement;
use crate::error::{require_finite, Field, ParameterError, Requirement};

/// What the controller reads of the plant's η and ν: the one input stage
/// between the closed loop's true state and the law. The plant, the
/// reference and the recorded errors always use the true state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[non_exhaustive]
pub enum Sensor {
    /// The true η and ν (the paper's measurement).
    #[default]
    Exact,
    /// η and ν offset by one sample of [`MeasurementNoise`] (bias plus
    /// noise), held over a step's RK4 stages.
    Offset {
        /// Added to η.
        eta: Vector3<f64>,
        /// Added to ν.
        nu: Vector3<f64>,
    },
}

impl Sensor {
    /// The measurement the law is handed when the plant is at `truth`.
    pub fn read(&self, truth: &Measurement) -> Measurement {
        match self {
            Sensor::Exact => *truth,
            Sensor::Offset { eta, nu } => Measurement {
                eta: truth.eta + eta,
                nu: truth.nu + nu,
            },
        }
    }
}

/// Noise and bias of the measured η = (x, y, φ) and ν = (u, v, r).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasurementNoise {
    /// Standard deviation of the noise on η (m, m, rad), ≥ 0.
    #[serde(default)]
    pub eta_std: [f64; 3],
    /// Standard deviation of the noise on ν (m/s, m/s, rad/s), ≥ 0.
    #[serde(default)]
    pub nu_std: [f64; 3],
    /// Constant bias on η.
    #[serde(default)]
    pub eta_bias: [f64; 3],
    /// Constant bias on ν.
    #[serde(default)]
    pub nu_bias: [f64; 3],
    /// Seed of the noise stream.
    #[serde(default)]
    pub seed: u64,
}

impl MeasurementNoise {
    /// No noise and no bias (seed 0): a starting point for struct updates.
    pub const fn default_off() -> Self {
        Self {
            eta_std: [0.0; 3],
            nu_std: [0.0; 3],
            eta_bias: [0.0; 3],
            nu_bias: [0.0; 3],
            seed: 0,
        }
    }

    /// Every deviation finite and ≥ 0, every bias finite.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming the first `eta_std[i]` or `nu_std[i]` that is
    /// not finite or is negative, or `eta_bias[i]` or `nu_bias[i]` not finite.
    pub fn validate(&self) -> Result<(), ParameterError> {
        for (name, v) in [("eta_std", &self.eta_std), ("nu_std", &self.nu_std)] {
            for (i, x) in v.iter().enumerate() {
                require_finite(Field::at(name, i), *x)?;
                if *x < 0.0 {
                    return Err(ParameterError::new(
                        Field::at(name, i),
                        *x,
                        Requirement::Rule("a standard deviation must be >= 0"),
                    ));
                }
            }
        }
        for (name, v) in [("eta_bias", &self.eta_bias), ("nu_bias", &self.nu_bias)] {
            for (i, x) in v.iter().enumerate() {
                require_finite(Field::at(name, i), *x)?;
            }
        }
        Ok(())
    }

    /// The stream of offsets (η then ν) for one run.
    pub fn stream(&self) -> NoiseStream {
        NoiseStream {
            noise: *self,
            rng: ChaCha8Rng::seed_from_u64(self.seed),
        }
    }
}

/// Offsets drawn one step at a time.
#[derive(Debug, Clone)]
pub struct NoiseStream {
    noise: MeasurementNoise,
    rng: ChaCha8Rng,
}

impl NoiseStream {
    /// The next step's offset (η then ν): bias plus std × a standard normal.
    pub fn next_offset(&mut self) -> [f64; 6] {
        let n = &self.noise;
        let mut out = [0.0; 6];
        let (eta, nu) = out.split_at_mut(3);
        for (o, (bias, std)) in eta.iter_mut().zip(n.eta_bias.iter().zip(&n.eta_std)) {
            let a: f64 = StandardNormal.sample(&mut self.rng);
            *o = bias + std * a;
        }
        for (o, (bias, std)) in nu.iter_mut().zip(n.nu_bias.iter().zip(&n.nu_std)) {
            let b: f64 = StandardNormal.sample(&mut self.rng);
            *o = bias + std * b;
        }
        out
    }

    /// The next step's reading: [`Self::next_offset`] as a [`Sensor`].
    pub fn next_reading(&mut self) -> Sensor {
        let o = self.next_offset();
        Sensor::Offset {
            eta: Vector3::new(o[0], o[1], o[2]),
            nu: Vector3::new(o[3], o[4], o[5]),
        }
    }
}
