//! Settling times and the chattering index read off a recorded run.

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

/// A quantity measured at steps h, h/2, h/4, its observed order and its
/// h → 0 estimate (Richardson extrapolation).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StepSeries {
    /// The values at h, h/2, h/4.
    pub values: [f64; 3],
    /// p = log₂((X_h − X_h/2)/(X_h/2 − X_h/4)), where both differences have
    /// the same sign and the second is smaller (`None`: not in the
    /// asymptotic range, no order can be read).
    pub order: Option<f64>,
    /// X₀ ≈ X_h/4 − (X_h/2 − X_h/4)/(2^p − 1) where an order was read;
    /// `None` otherwise.
    pub extrapolated: Option<f64>,
}

impl StepSeries {
    /// Observed order and h → 0 estimate from values at h, h/2, h/4.
    pub fn from_halvings(values: [f64; 3]) -> Self {
        let (d1, d2) = (values[0] - values[1], values[1] - values[2]);
        let converging =
            d1 != 0.0 && d2 != 0.0 && d1.signum() == d2.signum() && d2.abs() < d1.abs();
        let order = converging.then(|| (d1 / d2).log2());
        let extrapolated = order.map(|p| values[2] - d2 / (2f64.powf(p) - 1.0));
        Self {
            values,
            order,
            extrapolated,
        }
    }

    /// The value a verdict should use: the h → 0 estimate where there is
    /// one, else the finest step's value.
    pub fn converged(&self) -> f64 {
        self.extrapolated.unwrap_or(self.values[2])
    }
}
