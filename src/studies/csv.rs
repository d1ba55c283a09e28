//! A study's rows as CSV, one column per input and per output.

use std::fmt::Write as _;

use super::*;

pub(super) fn cell(v: Option<f64>) -> String {
    v.map_or_else(String::new, |x| format!("{x}"))
}

/// The rows as CSV: one row per run, the inputs by name, empty cells for
/// "none" (not settled, no bound, not diverged), NaN peak and chattering for
/// a diverged run. `settle_max_eta_sigma_L` is the settling time of
/// max(‖η_e‖∞, ‖σ_e‖∞) of (20) to the level L, sampled every 10 ms.
pub fn rows_csv(study: &Study, rows: &[Row]) -> String {
    let mut out = String::from("index,law,");
    for n in study.input_names() {
        let _ = write!(out, "{n},");
    }
    out.push_str("integrator,steps,rejected_steps,step,settle_max_eta_sigma_1e-1,settle_max_eta_sigma_1e-2,settle_max_eta_sigma_1e-3,surface_time,peak_tau,chattering_ratio,bound,bound_held,diverged_at");
    for n in study.extra_names() {
        let _ = write!(out, ",{n}");
    }
    out.push('\n');
    for r in rows {
        let _ = write!(out, "{},{},", r.index, r.law);
        for v in &r.inputs {
            let _ = write!(out, "{v},");
        }
        let _ = write!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.integrator.name(),
            r.steps,
            r.rejected_steps,
            r.step,
            cell(r.settling[0]),
            cell(r.settling[1]),
            cell(r.settling[2]),
            cell(r.surface_time),
            r.peak_tau,
            r.chattering_ratio,
            cell(r.bound),
            r.bound_held.map_or_else(String::new, |b| b.to_string()),
            cell(r.diverged_at),
        );
        for v in &r.extra {
            let _ = write!(out, ",{}", cell(*v));
        }
        out.push('\n');
    }
    out
}
