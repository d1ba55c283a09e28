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
