//! The points of a study, drawn from its seed in order before any run (each
//! kind draws its own: `kinds/`).

use crate::control::Lemma1Terms;
use crate::error::ParameterError;
use crate::scenario::Scenario;

use super::*;

impl Study {
    /// The study's points, drawn from its seed in order; the study is
    /// validated first.
    ///
    /// # Errors
    ///
    /// As [`Study::validate`].
    pub fn points(&self) -> Result<Vec<Point>, ParameterError> {
        self.validate()?;
        Ok(self.points_of_valid())
    }

    pub(super) fn points_of_valid(&self) -> Vec<Point> {
        self.kind().points()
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
    pub mode: RunMode,
}

/// How a point is run.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum RunMode {
    /// The continuous-time closed loop at the step rule's h.
    Continuous,
    /// Sampled at `rate` Hz, τ limited per axis if `limit` is given.
    Sampled {
        /// Hz.
        rate: f64,
        /// Per-axis magnitude limits.
        limit: Option<[f64; 3]>,
        /// One period of computational delay.
        delayed: bool,
    },
    /// The continuous-time closed loop at `step` and at `step`/2.
    StepHalving {
        /// The step (s).
        step: f64,
    },
}
