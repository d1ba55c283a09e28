//! What one run of a study measured (a CSV row), which integrator ran it,
//! and the step rule of a continuous run.

/// The integrator that ran a point (the CSV's `integrator` column).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Integrator {
    /// Fixed-step classical RK4 of the closed loop ([`crate::sim`]).
    Rk4,
    /// Dormand–Prince 5(4) with error control ([`crate::sim::integrate_adaptive`]).
    Dopri5,
    /// The sampled loop ([`crate::sim::run_sampled`]): τ held over each period.
    Sampled,
}

impl Integrator {
    /// The CSV name: "rk4", "dopri5" or "sampled".
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Rk4 => "rk4",
            Integrator::Dopri5 => "dopri5",
            Integrator::Sampled => "sampled",
        }
    }
}

/// What one run measured.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The point's index in the study.
    pub index: usize,
    /// The law.
    pub law: String,
    /// The inputs.
    pub inputs: Vec<f64>,
    /// RK4 step used (s).
    pub step: f64,
    /// Settling time per [`LEVELS`](super::LEVELS) of max(‖η_e‖∞, ‖σ_e‖∞) (s).
    pub settling: [Option<f64>; 3],
    /// Time after which ‖s‖∞ stays below 1e-3 (s).
    pub surface_time: Option<f64>,
    /// max over axes and steps of |τᵢ| (N, N·m).
    pub peak_tau: f64,
    /// max over axes of the chattering ratio of the report.
    pub chattering_ratio: f64,
    /// The bound the settling time is judged against, where the law has one.
    pub bound: Option<f64>,
    /// Whether the 1e-3 settling time lies within the bound.
    pub bound_held: Option<bool>,
    /// The time the run diverged, if it did.
    pub diverged_at: Option<f64>,
    /// The study's own outputs, named by [`Study::extra_names`](super::Study::extra_names).
    pub extra: Vec<Option<f64>>,
    /// Which integrator ran the point.
    pub integrator: Integrator,
    /// Steps taken (RK4 steps, accepted adaptive steps, or samples).
    pub steps: usize,
    /// Rejected adaptive steps (0 for the fixed-step integrators).
    pub rejected_steps: usize,
}

/// h = 0.01/⌈0.01/min(h₀, 0.2/r)⌉: a whole number of steps per 10 ms record.
pub(super) fn step_for(h0: f64, scale: f64) -> f64 {
    let h = h0.min(0.2 / scale.max(1e-12));
    0.01 / (0.01 / h).ceil()
}
