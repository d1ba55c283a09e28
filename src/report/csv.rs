//! Trace files: one row per recorded sample, full precision (shortest
//! round-trip decimal representation of each f64).

use std::fmt::Write as _;

use crate::sim::Trace;

/// The header of every trace file.
pub const HEADER: &str = "t,x,y,phi,u,v,r,x_d,y_d,phi_d,u_d,v_d,r_d,s_1,s_2,s_3,tau_1,tau_2,tau_3";
/// The extra columns of observer runs (d or Φ, and its estimate).
pub const OBSERVER_HEADER: &str = "true_1,true_2,true_3,est_1,est_2,est_3";

/// The trace as CSV text, keeping every `stride`-th sample.
pub fn trace_csv(trace: &Trace, stride: usize) -> String {
    let observer = trace.estimate_kind.is_some();
    let mut out = String::with_capacity(trace.samples.len() / stride.max(1) * 400);
    out.push_str(HEADER);
    if observer {
        out.push(',');
        out.push_str(OBSERVER_HEADER);
    }
    out.push('\n');
    for p in trace.samples.iter().step_by(stride.max(1)) {
        let mut row: Vec<f64> = vec![p.t];
        for v in [&p.eta, &p.nu, &p.eta_d, &p.nu_d, &p.s, &p.tau] {
            row.extend(v.iter());
        }
        if let Some(truth) = p.estimated_truth(trace.estimate_kind) {
            row.extend(truth.iter());
            row.extend(p.controller.estimate.iter());
        }
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            let _ = write!(out, "{v}");
        }
        out.push('\n');
    }
    out
}
