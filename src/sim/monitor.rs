//! Lyapunov monitor of eqs. (26)–(27), (33) and (41): along a recorded run,
//! V = ½sᵀs, its derivative V̇ = sᵀṡ from the closed-loop right-hand side, and
//! the right-hand side the paper derives, −ξ₁Σ|sᵢ|^(α+1) − ξ₂Σ|sᵢ|^(β+1)
//! (+ sᵀ(estimation error) for the observer laws, (33) and (41)).

use crate::control::{lyapunov_function, ReachingLaw};
use crate::sim::Trace;

/// V, V̇ and the paper's right-hand side at one recorded point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovPoint {
    /// Time.
    pub t: f64,
    /// V = ½sᵀs (26).
    pub v: f64,
    /// V̇ = sᵀṡ measured on the closed loop, to compare with (27), (33), (41).
    pub v_dot: f64,
    /// −ξ₁Σ|sᵢ|^(α+1) − ξ₂Σ|sᵢ|^(β+1) (27)/(34).
    pub reaching_rate: f64,
    /// sᵀ(x − x̂), the estimation-error term of (33)/(41); sᵀd for a law
    /// without observer (0 when d = 0).
    pub estimation_term: f64,
}

/// The monitor along `trace` for the law's reaching gains.
pub fn lyapunov_monitor(trace: &Trace, reaching: &ReachingLaw) -> Vec<LyapunovPoint> {
    trace
        .samples
        .iter()
        .map(|p| {
            // The unmatched term of ṡ: x − x̂ for the observer laws ((32), (40)),
            // d itself for a law without observer under a disturbance.
            let estimation_term = match p.estimated_truth(trace.estimate_kind) {
                Some(truth) => p.s.dot(&(truth - p.controller.estimate())),
                None => p.s.dot(&p.disturbance),
            };
            LyapunovPoint {
                t: p.t,
                v: lyapunov_function(&p.s),
                v_dot: p.s.dot(&p.s_dot),
                reaching_rate: reaching.lyapunov_rate(&p.s),
                estimation_term,
            }
        })
        .collect()
}
