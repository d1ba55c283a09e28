//! What is measured on a recorded run: settling times, the surface
//! reaching time, observer convergence and band, peak and total variation of
//! τ, a chattering ratio, and the sup of ḋ and Φ̇ (Assumptions 1 and 2).

use std::collections::BTreeMap;

use nalgebra::Vector3;
use serde::Serialize;

use crate::analysis::verdict::{level_key, Criteria};
use crate::sim::{settling_time, total_variation, Trace};

/// Settling times of ‖η_e‖∞ and ‖σ_e‖∞ (s); `None` = not settled by the horizon.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SettlingTimes {
    /// By threshold, for ‖η_e‖∞.
    pub eta: BTreeMap<String, Option<f64>>,
    /// By threshold, for ‖σ_e‖∞.
    pub sigma: BTreeMap<String, Option<f64>>,
}

/// Observer convergence on one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObserverMetrics {
    /// What is estimated: "d" or "Phi".
    pub estimates: String,
    /// Per axis: max |x − x̂| over the second half of the run.
    pub band: [f64; 3],
    /// Per axis: the time after which |x − x̂| stays ≤ 2 × band, counted only
    /// where the band is at most 10 % of the peak |x| (`None`: not converged).
    pub convergence_time: [Option<f64>; 3],
    /// Per axis: max |x| over the run, for scale.
    pub peak_truth: [f64; 3],
}

/// Assumption 1 (sup|ḋᵢ| ≤ κᵢ < βᵢ) or 2 (sup|Φ̇ᵢ| ≤ h₀ < βᵢ) measured along a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AssumptionCheck {
    /// "1" (d) or "2" (Phi).
    pub assumption: String,
    /// Per axis: sup over the recorded points of |ḋᵢ| or |Φ̇ᵢ|, both evaluated
    /// exactly (Φ̇ from (36) differentiated along (6)–(7)).
    pub sup_rate: [f64; 3],
    /// βᵢ.
    pub beta: [f64; 3],
    /// sup_rate < β per axis.
    pub holds: [bool; 3],
}

/// Everything measured on one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunMetrics {
    /// Settling times.
    pub settling_time: SettlingTimes,
    /// The time after which ‖s‖∞ stays below 1e-3.
    pub surface_time: Option<f64>,
    /// ‖η_e‖∞, ‖σ_e‖∞ and ‖s‖∞ at the horizon.
    pub final_error: BTreeMap<String, f64>,
    /// Per axis: max |τᵢ| over every RK4 step.
    pub peak_tau: [f64; 3],
    /// Per axis: total variation Σ|Δτᵢ| over every RK4 step of the run (chattering index).
    pub total_variation_tau: [f64; 3],
    /// Per axis: TV(τᵢ) / TV(0.5 s moving average of τᵢ) over [10 s, horizon]
    /// (the whole run if shorter), τ taken at every RK4 step:
    /// ≈ 1 for a smooth input, ≫ 1 for a chattering one.
    pub chattering_ratio: [f64; 3],
    /// Observer convergence, for the observer laws.
    pub observer: Option<ObserverMetrics>,
    /// Assumption 1 or 2, for the observer laws.
    pub assumption: Option<AssumptionCheck>,
}

fn column(trace: &Trace, f: impl Fn(&crate::sim::Sample) -> f64) -> Vec<f64> {
    trace.samples.iter().map(f).collect()
}

/// Centred moving average over `window` samples (prefix sums, O(n)).
/// TV(τᵢ) / TV(moving average of τᵢ over the report's window) of a signal
/// sampled every `dt` over a run of `horizon` s, from the report's
/// `chattering_from` on (the whole run if shorter): ≈ 1 for a smooth input,
/// ≫ 1 for a chattering one.
pub fn chattering_ratio(tau: &[f64], dt: f64, horizon: f64) -> f64 {
    let criteria = Criteria::REPORT;
    let window = ((criteria.chattering_window / dt).round() as usize).max(1);
    let from = if horizon > criteria.chattering_from {
        ((criteria.chattering_from / dt).round() as usize).min(tau.len().saturating_sub(2))
    } else {
        0
    };
    let late = &tau[from.min(tau.len())..];
    let smooth = total_variation(&moving_average(late, window));
    total_variation(late) / smooth.max(1e-12)
}

fn moving_average(values: &[f64], window: usize) -> Vec<f64> {
    let half = window / 2;
    let mut prefix = Vec::with_capacity(values.len() + 1);
    prefix.push(0.0);
    for v in values {
        prefix.push(prefix.last().copied().unwrap_or(0.0) + v);
    }
    (0..values.len())
        .map(|i| {
            let lo = i.saturating_sub(half);
            let hi = (i + half + 1).min(values.len());
            (prefix[hi] - prefix[lo]) / (hi - lo) as f64
        })
        .collect()
}

/// Measures `trace` with the thresholds of [`Criteria::REPORT`]; `beta` are
/// the observer's switching gains, if any.
pub fn measure(trace: &Trace, beta: Option<[f64; 3]>) -> RunMetrics {
    let criteria = Criteria::REPORT;
    let t = column(trace, |p| p.t);
    let eta = column(trace, |p| p.eta_e.amax());
    let sigma = column(trace, |p| p.sigma_e.amax());
    let s = column(trace, |p| p.s.amax());
    let by = |values: &[f64]| {
        criteria
            .settling_levels
            .iter()
            .map(|&level| (level_key(level), settling_time(&t, values, level)))
            .collect()
    };
    // A trace from the simulator always holds t = 0; an empty one is measured
    // as all-NaN final errors rather than a panic.
    let nan = Vector3::repeat(f64::NAN);
    let (last_eta, last_sigma, last_s) = trace
        .samples
        .last()
        .map_or((nan, nan, nan), |p| (p.eta_e, p.sigma_e, p.s));
    let tau: [Vec<f64>; 3] = core::array::from_fn(|i| {
        if trace.step_tau.is_empty() {
            column(trace, |p| p.tau[i])
        } else {
            trace.step_tau.iter().map(|v| v[i]).collect()
        }
    });
    let dt = if trace.step_tau.is_empty() {
        trace.config.record_interval
    } else {
        trace.config.step
    };
    let chattering_ratio =
        core::array::from_fn(|i| chattering_ratio(&tau[i], dt, trace.config.horizon));
    let (observer, assumption) = match (trace.estimate_kind, beta) {
        (Some(kind), Some(beta)) => {
            let truth_of = |p: &crate::sim::Sample| match kind {
                crate::control::EstimateKind::Disturbance => p.disturbance,
                crate::control::EstimateKind::LumpedDisturbance => p.lumped_disturbance,
            };
            let err: [Vec<f64>; 3] = core::array::from_fn(|i| {
                column(trace, |p| (truth_of(p) - p.controller.estimate())[i])
            });
            let truth: [Vec<f64>; 3] = core::array::from_fn(|i| column(trace, |p| truth_of(p)[i]));
            let half = ((t.len() as f64) * criteria.observer_band_from) as usize;
            let band: [f64; 3] = core::array::from_fn(|i| {
                err[i][half..].iter().fold(0.0_f64, |m, v| m.max(v.abs()))
            });
            let peak_truth: [f64; 3] =
                core::array::from_fn(|i| truth[i].iter().fold(0.0_f64, |m, v| m.max(v.abs())));
            let convergence_time = core::array::from_fn(|i| {
                if band[i] <= criteria.estimation_band_fraction * peak_truth[i] {
                    settling_time(
                        &t,
                        &err[i],
                        criteria.observer_band_multiple * band[i] + f64::MIN_POSITIVE,
                    )
                } else {
                    None
                }
            });
            let lumped = kind == crate::control::EstimateKind::LumpedDisturbance;
            let sup_rate: [f64; 3] = core::array::from_fn(|i| {
                if lumped {
                    trace
                        .samples
                        .iter()
                        .map(|p| p.lumped_disturbance_rate[i].abs())
                        .fold(0.0, f64::max)
                } else {
                    trace
                        .samples
                        .iter()
                        .map(|p| p.disturbance_rate[i].abs())
                        .fold(0.0, f64::max)
                }
            });
            (
                Some(ObserverMetrics {
                    estimates: if lumped { "Phi" } else { "d" }.into(),
                    band,
                    convergence_time,
                    peak_truth,
                }),
                Some(AssumptionCheck {
                    assumption: if lumped { "2" } else { "1" }.into(),
                    sup_rate,
                    beta,
                    holds: core::array::from_fn(|i| sup_rate[i] < beta[i]),
                }),
            )
        }
        _ => (None, None),
    };
    RunMetrics {
        settling_time: SettlingTimes {
            eta: by(&eta),
            sigma: by(&sigma),
        },
        surface_time: settling_time(&t, &s, criteria.surface_level),
        final_error: [
            ("eta", last_eta.amax()),
            ("sigma", last_sigma.amax()),
            ("s", last_s.amax()),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect(),
        peak_tau: core::array::from_fn(|i| tau[i].iter().fold(0.0_f64, |m, v| m.max(v.abs()))),
        total_variation_tau: core::array::from_fn(|i| total_variation(&tau[i])),
        chattering_ratio,
        observer,
        assumption,
    }
}
