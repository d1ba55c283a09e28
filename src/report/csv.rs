//! Trace files: one row per recorded sample, written with the csv crate from
//! a serde row struct (the header is the struct's field names, so it cannot
//! drift from the values), f64 in shortest round-trip form.

use serde::{Deserialize, Serialize};

use crate::sim::Trace;

/// The header of every trace file (the fields of [`TraceRow`] without the observer columns).
pub const TRACE_HEADER: &str =
    "t,x,y,phi,u,v,r,x_d,y_d,phi_d,u_d,v_d,r_d,s_1,s_2,s_3,tau_1,tau_2,tau_3";
/// The extra columns of observer runs (d or Φ, and its estimate).
pub const TRACE_OBSERVER_HEADER: &str = "true_1,true_2,true_3,est_1,est_2,est_3";

/// One row of a trace file: t, η, ν, η_d, ν_d, s (22), τ, and for the
/// observer laws the estimated quantity (d or Φ) and its estimate.
/// Reading ignores columns it does not know (the golden files add the mean
/// thrust), so a file with extra columns still reads.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[allow(missing_docs)] // the field names are the column names, documented above
pub struct TraceRow {
    pub t: f64,
    pub x: f64,
    pub y: f64,
    pub phi: f64,
    pub u: f64,
    pub v: f64,
    pub r: f64,
    pub x_d: f64,
    pub y_d: f64,
    pub phi_d: f64,
    pub u_d: f64,
    pub v_d: f64,
    pub r_d: f64,
    pub s_1: f64,
    pub s_2: f64,
    pub s_3: f64,
    pub tau_1: f64,
    pub tau_2: f64,
    pub tau_3: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub true_1: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub true_2: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub true_3: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub est_1: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub est_2: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub est_3: Option<f64>,
}

/// The rows of `trace`, keeping every `stride`-th sample.
pub(crate) fn trace_rows(trace: &Trace, stride: usize) -> impl Iterator<Item = TraceRow> + '_ {
    trace.samples.iter().step_by(stride.max(1)).map(move |p| {
        let truth = p.estimated_truth(trace.estimate_kind);
        let est = truth.map(|_| p.controller.estimate());
        TraceRow {
            t: p.t,
            x: p.eta[0],
            y: p.eta[1],
            phi: p.eta[2],
            u: p.nu[0],
            v: p.nu[1],
            r: p.nu[2],
            x_d: p.eta_d[0],
            y_d: p.eta_d[1],
            phi_d: p.eta_d[2],
            u_d: p.nu_d[0],
            v_d: p.nu_d[1],
            r_d: p.nu_d[2],
            s_1: p.s[0],
            s_2: p.s[1],
            s_3: p.s[2],
            tau_1: p.tau[0],
            tau_2: p.tau[1],
            tau_3: p.tau[2],
            true_1: truth.map(|v| v[0]),
            true_2: truth.map(|v| v[1]),
            true_3: truth.map(|v| v[2]),
            est_1: est.map(|v| v[0]),
            est_2: est.map(|v| v[1]),
            est_3: est.map(|v| v[2]),
        }
    })
}

/// Writes the trace as CSV, keeping every `stride`-th sample.
pub(crate) fn write_trace<W: std::io::Write>(
    trace: &Trace,
    stride: usize,
    out: W,
) -> Result<(), ::csv::Error> {
    let mut writer = ::csv::Writer::from_writer(out);
    for row in trace_rows(trace, stride) {
        writer.serialize(row)?;
    }
    writer.flush()?;
    Ok(())
}

/// The trace as CSV text, keeping every `stride`-th sample.
///
/// # Errors
///
/// A [`csv::Error`](::csv::Error) if a row cannot be serialized (not expected:
/// every field is a number and the output is memory).
pub fn trace_csv(trace: &Trace, stride: usize) -> Result<String, ::csv::Error> {
    let mut out = Vec::new();
    write_trace(trace, stride, &mut out)?;
    // The csv crate writes UTF-8 (every field here is a formatted number).
    Ok(String::from_utf8_lossy(&out).into_owned())
}
