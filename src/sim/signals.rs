//! Settling times and the chattering index read off a recorded run.

use crate::scalar::math;

/// The first time after which `value` stays below `tolerance` until the end
/// of the record: the sample after the last one at or above it. `None` if the
/// last sample is not below it.
pub fn settling_time(times: &[f64], values: &[f64], tolerance: f64) -> Option<f64> {
    let last_above = values
        .iter()
        .rposition(|v| v.is_nan() || v.abs() >= tolerance);
    match last_above {
        None => times.first().copied(),
        Some(i) if i + 1 < times.len() => Some(times[i + 1]),
        Some(_) => None,
    }
}

/// Total variation Σ|x_{k+1} − x_k| of a recorded signal: a chattering index.
pub fn total_variation(values: &[f64]) -> f64 {
    values.windows(2).map(|w| (w[1] - w[0]).abs()).sum()
}

/// How many step levels the step-dependence studies use by default: h, h/2,
/// …, h/16 (`reproduce --step-levels` sets another count).
pub const STEP_LEVELS: usize = 5;

/// A quantity measured at steps h, h/2, h/4, … (successive halvings), its
/// observed orders and, where the values are in the asymptotic range, the
/// h → 0 estimate (Richardson extrapolation on the last three).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StepSeries {
    /// The values at h, h/2, h/4, …
    pub values: Vec<f64>,
    /// p_k = log₂(Δ_k/Δ_{k+1}) for successive differences Δ_k = X_k − X_{k+1}
    /// of the same sign (NaN where they change sign or vanish).
    pub orders: Vec<f64>,
    /// The differences all vanish (a step-independent value), or they keep
    /// one sign, shrink at every halving and the last two orders agree within
    /// ½ (so four values at least: one order alone shows no agreement): only
    /// then is an h → 0 estimate claimed.
    pub asymptotic: bool,
    /// X₀ ≈ X_n − Δ_{n−1}/(2^p − 1) with the last order p, where asymptotic.
    pub extrapolated: Option<f64>,
}

impl StepSeries {
    /// Orders, asymptotic range and h → 0 estimate from values at successive
    /// halvings of the step; fewer than three values show no order and are
    /// never asymptotic.
    pub fn from_halvings(values: &[f64]) -> Self {
        if values.len() < 3 {
            return Self {
                values: values.to_vec(),
                orders: Vec::new(),
                asymptotic: false,
                extrapolated: None,
            };
        }
        let diffs: Vec<f64> = values.windows(2).map(|w| w[0] - w[1]).collect();
        let orders: Vec<f64> = diffs
            .windows(2)
            .map(|d| {
                if d[0] != 0.0 && d[1] != 0.0 && d[0].signum() == d[1].signum() {
                    math::log2(d[0] / d[1])
                } else {
                    f64::NAN
                }
            })
            .collect();
        let last = values[values.len() - 1];
        let constant = diffs.iter().all(|&d| d == 0.0);
        let shrinking = diffs.windows(2).all(|d| {
            d[0] != 0.0 && d[1] != 0.0 && d[0].signum() == d[1].signum() && d[1].abs() < d[0].abs()
        });
        let agree =
            orders.len() >= 2 && (orders[orders.len() - 1] - orders[orders.len() - 2]).abs() <= 0.5;
        let asymptotic = constant || (shrinking && agree);
        let extrapolated = if constant {
            Some(last)
        } else if asymptotic {
            let p = orders[orders.len() - 1];
            Some(last - diffs[diffs.len() - 1] / (math::powf(2f64, p) - 1.0))
        } else {
            None
        };
        Self {
            values: values.to_vec(),
            orders,
            asymptotic,
            extrapolated,
        }
    }

    /// The finest step's value (NaN for an empty series).
    pub fn finest(&self) -> f64 {
        self.values.last().copied().unwrap_or(f64::NAN)
    }

    /// Where the h → 0 value lies, as far as the series shows it: between the
    /// finest value and the extrapolation, when asymptotic; `None` otherwise.
    pub fn bracket(&self) -> Option<(f64, f64)> {
        let x = self.extrapolated?;
        let f = self.finest();
        Some((x.min(f), x.max(f)))
    }
}
