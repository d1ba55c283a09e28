//! Fixed-time stability tested the way its definition reads: the convergence
//! time must stay bounded as the initial error grows over decades. Each
//! function returns the measured convergence time per decade of initial error
//! for one claim of the paper; [`assess`] compares them with a theoretical
//! bound, or, where there is none, with the growth a bounded time allows.
//!
//! | claim | paper | function |
//! |---|---|---|
//! | Lemma 1 law, corrected and printed | (2)–(3) | [`lemma1_growth`] |
//! | reaching law | (25), Lemma 2 | [`reaching_growth`] |
//! | closed loop under a law | Theorems 1–3 | [`closed_loop_growth`] |
//! | observer error dynamics | (30), (38) | [`observer_growth`] |
//! | the uniform observer's worst case | beyond the paper | [`observer_supremum`] |
//!
//! This layer sits above the simulator, the bounds and the certificate and
//! below scenarios and the report: a sweep takes a built closed loop, not a
//! scenario.

mod closed_loop_decades;
mod decade_integration;
mod law_decades;
mod observer_decades;
mod observer_supremum;

pub use closed_loop_decades::*;
pub use decade_integration::*;
pub use law_decades::*;
pub use observer_decades::*;
pub use observer_supremum::*;

use serde::Serialize;

use crate::analysis::verdict::{bounded_growth, running_max, Criteria, Verdict};
use crate::scalar::math;

/// Convergence time per initial-error scale.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Growth {
    /// What was measured.
    pub claim: String,
    /// Initial-error scales (one per decade).
    pub scales: Vec<f64>,
    /// Convergence times (s); `None` = not converged within the horizon.
    pub times: Vec<Option<f64>>,
    /// The convergence threshold.
    pub threshold: f64,
    /// The theoretical fixed-time bound, where the paper gives or implies one.
    pub bound: Option<f64>,
    /// [`bounded_growth`] with [`Criteria::REPORT`]'s shrink factor and resolution.
    pub verdict: Verdict,
    /// Why, in numbers.
    pub evidence: String,
    /// The integration work per decade, where the sweep records it (the
    /// closed-loop sweeps; empty for the others).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub integration: Vec<DecadeIntegration>,
}

/// Judges `times` against `bound` (or, with none, against shrinking
/// increments), by [`bounded_growth`] with the report's criteria.
pub fn assess(
    claim: &str,
    scales: Vec<f64>,
    times: Vec<Option<f64>>,
    threshold: f64,
    bound: Option<f64>,
) -> Growth {
    let criteria = Criteria::REPORT;
    let verdict = bounded_growth(
        &times,
        bound,
        criteria.growth_shrink_factor,
        criteria.growth_time_resolution,
    );
    let finite: Vec<f64> = times.iter().flatten().copied().collect();
    let all = finite.len() == times.len();
    let (unsettled, scales_len) = (times.len() - finite.len(), times.len());
    let worst = finite.iter().copied().fold(0.0, f64::max);
    // The increments of the running maximum, which bounded_growth judges.
    let envelope = running_max(&finite);
    let increments: Vec<f64> = envelope.windows(2).map(|w| w[1] - w[0]).collect();
    let evidence = match bound {
        Some(b) => format!(
            "max time {worst:.3} s over scales {:e}..{:e} against the bound {b:.3} s",
            scales[0],
            scales[scales.len() - 1]
        ),
        None => format!(
            "decade increments of the running max {}: {}",
            increments
                .iter()
                .map(|d| format!("{d:.3}"))
                .collect::<Vec<_>>()
                .join(", "),
            match verdict {
                Verdict::Holds => "shrinking (bounded time)",
                Verdict::Fails => "not shrinking: the time grows with the initial error",
                Verdict::NotCheckable => "too few decades to show a trend",
            }
        ),
    };
    let ratio = match (finite.first(), finite.last()) {
        (Some(a), Some(b)) if *a > 0.0 => format!(
            "; time ratio last/first {:.1} for scale ratio {:.0e}",
            b / a,
            scales[scales.len() - 1] / scales[0]
        ),
        _ => String::new(),
    };
    Growth {
        claim: claim.into(),
        scales,
        times,
        threshold,
        bound,
        verdict,
        evidence: if all {
            evidence + &ratio
        } else {
            format!(
                "{} of {} scales did not converge, which fails the claim by itself",
                unsettled, scales_len
            )
        },
        integration: Vec::new(),
    }
}

pub(super) fn decades(lo: i32, hi: i32) -> Vec<f64> {
    (lo..=hi).map(|d| math::powi(10f64, d)).collect()
}
