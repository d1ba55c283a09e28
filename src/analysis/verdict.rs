//! Verdicts as data: the three outcomes of checking a claim of the paper
//! against a measurement, the criteria every verdict of the report uses, and
//! the small pure functions that decide them (each tested on synthetic
//! measurements at its boundaries).

use core::fmt;

use serde::Serialize;

use crate::sim::StepSeries;

/// The outcome of checking one claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Verdict {
    /// The measurement satisfies the claim.
    #[serde(rename = "holds")]
    Holds,
    /// The measurement contradicts the claim.
    #[serde(rename = "fails")]
    Fails,
    /// The claim's bound or premise is undefined for these parameters.
    #[serde(rename = "not checkable")]
    NotCheckable,
}

impl Verdict {
    /// `Holds` if `ok`, else `Fails`.
    pub fn from_bool(ok: bool) -> Self {
        if ok {
            Self::Holds
        } else {
            Self::Fails
        }
    }

    /// The verdict on a conjunction: any `Fails` fails it; otherwise any
    /// `NotCheckable` leaves it not checkable; an empty conjunction is not
    /// checkable (nothing was measured).
    pub fn all(verdicts: impl IntoIterator<Item = Verdict>) -> Self {
        let mut seen = false;
        let mut unknown = false;
        for v in verdicts {
            seen = true;
            match v {
                Self::Fails => return Self::Fails,
                Self::NotCheckable => unknown = true,
                Self::Holds => {}
            }
        }
        if !seen || unknown {
            Self::NotCheckable
        } else {
            Self::Holds
        }
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(match self {
            Self::Holds => "holds",
            Self::Fails => "fails",
            Self::NotCheckable => "not checkable",
        })
    }
}

/// Every threshold a verdict of the report depends on, in one place (and in
/// `summary.json`, so a reader sees what "holds" meant).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Criteria {
    /// ‖s‖∞ below this counts as on the surface (Theorem 1's reaching).
    pub surface_level: f64,
    /// The levels at which settling times of ‖η_e‖∞ and ‖σ_e‖∞ are measured
    /// (keys of `summary.json` as [`crate::analysis::verdict::level_key`] writes them).
    pub settling_levels: [f64; 3],
    /// An observer has converged once |x − x̂| stays within this multiple of
    /// its post-convergence band …
    pub observer_band_multiple: f64,
    /// … the band being the max of |x − x̂| after this fraction of the run.
    pub observer_band_from: f64,
    /// The chattering ratio compares τ with its moving average over this window (s) …
    pub chattering_window: f64,
    /// … from this time on (s), past the transient.
    pub chattering_from: f64,
    /// ‖η_e‖∞, ‖σ_e‖∞ below this counts as converged for the ISMC claims
    /// (the Lemma 1 certificate's own tolerance).
    pub ismc_tracking_level: f64,
    /// The same for the observer laws, whose estimates leave a band.
    pub observer_tracking_level: f64,
    /// An estimate is accurate if its post-convergence band is below this
    /// fraction of the peak of what it estimates.
    pub estimation_band_fraction: f64,
    /// Two settling times are "similar" within this fraction of the larger.
    pub similarity_fraction: f64,
    /// A control input is chattering-free if TV(τ)/TV(moving average) is below this.
    pub chattering_ratio_limit: f64,
    /// With no bound, a sweep is bounded if each of its last decade
    /// increments is at most this factor of the one before …
    pub growth_shrink_factor: f64,
    /// … up to this resolution of the recorded times (s).
    pub growth_time_resolution: f64,
}

impl Criteria {
    /// The criteria of the report.
    pub const REPORT: Criteria = Criteria {
        surface_level: 1e-3,
        settling_levels: [1e-2, 1e-3, 1e-4],
        observer_band_multiple: 2.0,
        observer_band_from: 0.5,
        chattering_window: 0.5,
        chattering_from: 10.0,
        ismc_tracking_level: 1e-4,
        observer_tracking_level: 1e-3,
        estimation_band_fraction: 0.1,
        similarity_fraction: 0.1,
        chattering_ratio_limit: 2.0,
        growth_shrink_factor: 0.8,
        growth_time_resolution: 0.02,
    };
}

impl Default for Criteria {
    fn default() -> Self {
        Self::REPORT
    }
}

/// A time bound checked on one measured time: holds if the time exists (the
/// quantity settled) and is at most the bound; a missing bound is not checkable.
pub fn within(time: Option<f64>, bound: Option<f64>) -> Verdict {
    match (time, bound) {
        (_, None) => Verdict::NotCheckable,
        (Some(t), Some(b)) => Verdict::from_bool(t <= b),
        (None, Some(_)) => Verdict::Fails,
    }
}

/// Two settling times similar within `fraction` of the larger, both settled.
pub fn similar(a: Option<f64>, b: Option<f64>, fraction: f64) -> Verdict {
    match (a, b) {
        (Some(a), Some(b)) => Verdict::from_bool((a - b).abs() <= fraction * a.max(b)),
        _ => Verdict::Fails,
    }
}

/// Every value strictly below its limit, one limit per value (per axis):
/// arrays of one length, so a missing limit cannot pass unseen.
pub fn all_below<const N: usize>(values: &[f64; N], limits: &[f64; N]) -> Verdict {
    Verdict::from_bool(values.iter().zip(limits).all(|(v, l)| v < l))
}

/// The running maximum of `values`: element k is max(values[..=k]).
pub fn running_max(values: &[f64]) -> Vec<f64> {
    values
        .iter()
        .scan(f64::NEG_INFINITY, |max, &v| {
            *max = max.max(v);
            Some(*max)
        })
        .collect()
}

/// Bounded growth over decades: with a bound, every time finite and at most
/// it; without one, every time finite and the last three decade increments
/// of the running maximum shrinking by `shrink` (up to `resolution`, so a
/// saturated time counts). The running maximum — the largest time over the
/// sampled decades up to this one — stands for the supremum that the
/// definition of fixed-time stability bounds; it equals the times where they
/// grow monotonically, and it keeps a time that oscillates with the phase at
/// which the state arrives (the uniform observer's, ±0.4 s) from reading as
/// growth. Its limit: growth that stays below an earlier peak is not seen
/// ([10, 1, 2, 4, 8] holds), and it says nothing between the sampled scales.
/// Fewer than four times without a bound cannot show the trend: not checkable.
pub fn bounded_growth(
    times: &[Option<f64>],
    bound: Option<f64>,
    shrink: f64,
    resolution: f64,
) -> Verdict {
    let finite: Vec<f64> = times.iter().flatten().copied().collect();
    if finite.len() != times.len() || finite.is_empty() {
        return Verdict::Fails;
    }
    match bound {
        Some(b) => Verdict::from_bool(finite.iter().all(|&t| t <= b)),
        None => {
            let envelope = running_max(&finite);
            let increments: Vec<f64> = envelope.windows(2).map(|w| w[1] - w[0]).collect();
            if increments.len() < 3 {
                return Verdict::NotCheckable;
            }
            let last = &increments[increments.len() - 3..];
            Verdict::from_bool(
                last.windows(2)
                    .all(|w| w[1] <= shrink * w[0].max(0.0) + resolution),
            )
        }
    }
}

/// "The h → 0 value of a step-dependent sup is below `limit`": fails if a
/// step-independent lower bound of it (its exact value at t = 0, say)
/// already reaches the limit; otherwise decided only where the series is in
/// its asymptotic range and the whole bracket [finest, extrapolated] lies on
/// one side of the limit; not checkable where it is not.
pub fn converged_below(series: &StepSeries, exact_lower_bound: f64, limit: f64) -> Verdict {
    if exact_lower_bound >= limit {
        return Verdict::Fails;
    }
    match series.bracket() {
        Some((_, hi)) if hi < limit => Verdict::Holds,
        Some((lo, _)) if lo >= limit => Verdict::Fails,
        _ => Verdict::NotCheckable,
    }
}

/// The key of a settling level in `summary.json` (`1e-4` → "1e-4").
pub fn level_key(level: f64) -> String {
    format!("{level:e}")
}
