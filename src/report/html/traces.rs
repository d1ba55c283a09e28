//! The runs' traces as the page's interactive charts draw them: per run,
//! the error norms ‖η_e‖ and ‖σ_e‖ of (20), the surface s of (22), τ of
//! (24)/(31)/(39) and, for the observer runs, the estimate d̂ or Φ̂ against
//! the truth d of (42) or Φ of (36); each with the theoretical times of its
//! run (T₀ of Lemma 2, T_f1 or T_f of Theorems 1–3) as marked lines.
//!
//! Embedded at a resolution that keeps the page small: every recorded
//! sample of the first [`FULL_RESOLUTION_UNTIL`] seconds (where the surface
//! is reached and the errors fall), then per bucket of [`BUCKET`] samples
//! its smallest and largest value, so a zoom anywhere still shows the
//! envelope (chattering included) and no peak is lost. Values keep four
//! significant digits.

use std::collections::BTreeMap;

use crate::page::{Chart, ChartSeries, Line, Marker};
use crate::report::schema::RunOutcome;
use crate::sim::Sample;

/// Every sample is kept up to this time (s).
pub(crate) const FULL_RESOLUTION_UNTIL: f64 = 2.0;

/// After it, each bucket of this many samples gives its minimum and maximum.
pub(crate) const BUCKET: usize = 20;

const AXIS_COLORS: [&str; 3] = ["#0072b2", "#d55e00", "#009e73"];

/// Four significant digits: what a chart can show, at a third of the bytes.
/// (Zero, infinities and NaN print and parse back as themselves.)
fn round4(x: f64) -> f64 {
    format!("{x:.3e}").parse().unwrap_or(x)
}

/// The (t, y) points kept of `y` over `samples`: all up to
/// [`FULL_RESOLUTION_UNTIL`], then each bucket's minimum and maximum in
/// time order. Non-finite values are left out (a chart cannot draw them).
pub(crate) fn decimate(samples: &[Sample], y: impl Fn(&Sample) -> f64) -> Vec<[f64; 2]> {
    // Times to 0.1 ms (they are multiples of the record interval), values
    // to four significant digits.
    let point = |s: &Sample| [(s.t * 1e4).round() / 1e4, round4(y(s))];
    let split = samples
        .iter()
        .position(|s| s.t > FULL_RESOLUTION_UNTIL)
        .unwrap_or(samples.len());
    let mut out: Vec<[f64; 2]> = samples[..split].iter().map(point).collect();
    for bucket in samples[split..].chunks(BUCKET) {
        let finite = || bucket.iter().filter(|s| y(s).is_finite());
        let (Some(lo), Some(hi)) = (
            finite().min_by(|a, b| y(a).total_cmp(&y(b))),
            finite().max_by(|a, b| y(a).total_cmp(&y(b))),
        ) else {
            continue;
        };
        let (first, second) = if lo.t <= hi.t { (lo, hi) } else { (hi, lo) };
        out.push(point(first));
        if second.t != first.t {
            out.push(point(second));
        }
    }
    out.retain(|p| p[1].is_finite());
    out
}

fn axes(samples: &[Sample], name: &str, value: impl Fn(&Sample, usize) -> f64) -> Vec<ChartSeries> {
    (0..3)
        .map(|i| ChartSeries {
            label: format!("{name}{}", i + 1),
            color: AXIS_COLORS[i].to_string(),
            line: Line::Solid,
            dots: false,
            points: decimate(samples, |s| value(s, i)),
        })
        .collect()
}

/// The run's theoretical times: T* (the least upper bound of the reaching
/// time of (25)) and T₀ (Lemma 2's bound on it), t_obs where the observer's
/// bound after (30)/(38) is defined, and the whole-time bound T_f1 = T₀ + t_f
/// or T_f = t_obs + T₀ + t_f (t_f the Lemma 1 settling time).
pub(crate) fn markers(run: &RunOutcome) -> Vec<Marker> {
    let b = &run.summary.bounds;
    let mut m = vec![
        Marker {
            t: b.reaching_least_upper_bound,
            label: format!("T* = {:.2} s", b.reaching_least_upper_bound),
        },
        Marker {
            t: b.reaching,
            label: format!("T₀ = {:.2} s", b.reaching),
        },
    ];
    let defined: Vec<f64> = b.observer.iter().flatten().flatten().copied().collect();
    if let Some(t_obs) = defined.iter().copied().reduce(f64::max) {
        m.push(Marker {
            t: t_obs,
            label: format!("t_obs = {t_obs:.2} s"),
        });
    }
    if let Some(total) = b.total {
        let name = if b.observer.is_some() {
            "T_f = t_obs + T₀ + t_f"
        } else {
            "T_f1 = T₀ + t_f"
        };
        m.push(Marker {
            t: total,
            label: format!("{name} = {total:.2} s (t_f = {:.2} s)", b.lemma1),
        });
    }
    // A bound that is infinite (a certificate that did not settle) has no
    // place on a time axis.
    m.retain(|marker| marker.t.is_finite());
    m
}

/// The charts of one run.
pub(crate) fn run_charts(name: &str, run: &RunOutcome) -> Vec<Chart> {
    let samples = &run.trace.samples;
    let markers = || markers(run);
    // An element id of letters, digits and dashes, whatever the run's name.
    let safe: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect();
    let chart = |key: &str, title: &str, y_label: &str, log_allowed, series| Chart {
        id: format!("chart-{safe}-{key}"),
        group: name.to_string(),
        title: title.to_string(),
        x_label: "t (s)".to_string(),
        y_label: y_label.to_string(),
        log_allowed,
        series,
        markers: markers(),
        note: None,
    };
    let mut charts = vec![
        chart(
            "errors",
            "tracking error norms (20)",
            "‖η_e‖, ‖σ_e‖",
            true,
            vec![
                ChartSeries {
                    label: "‖η_e‖".into(),
                    color: AXIS_COLORS[0].to_string(),
                    line: Line::Solid,
                    dots: false,
                    points: decimate(samples, |s| s.eta_e.norm()),
                },
                ChartSeries {
                    label: "‖σ_e‖".into(),
                    color: AXIS_COLORS[1].to_string(),
                    line: Line::Solid,
                    dots: false,
                    points: decimate(samples, |s| s.sigma_e.norm()),
                },
            ],
        ),
        chart(
            "surface",
            "sliding surface s (22)",
            "s",
            false,
            axes(samples, "s", |s, i| s.s[i]),
        ),
        chart(
            "tau",
            "control input τ",
            "τ (N, N, N m)",
            false,
            axes(samples, "τ", |s, i| s.tau[i]),
        ),
    ];
    if let Some(kind) = run.trace.estimate_kind {
        let (truth, hat) = match kind {
            crate::control::EstimateKind::Disturbance => ("d", "d̂"),
            crate::control::EstimateKind::LumpedDisturbance => ("Φ", "Φ̂"),
        };
        let mut series = Vec::new();
        for (i, color) in AXIS_COLORS.into_iter().enumerate() {
            series.push(ChartSeries {
                label: format!("{truth}{}", i + 1),
                color: color.to_string(),
                line: Line::Solid,
                dots: false,
                points: decimate(samples, |s| {
                    s.estimated_truth(Some(kind)).map_or(f64::NAN, |v| v[i])
                }),
            });
            series.push(ChartSeries {
                label: format!("{hat}{}", i + 1),
                color: color.to_string(),
                line: Line::Dashed,
                dots: false,
                points: decimate(samples, |s| s.controller.estimate()[i]),
            });
        }
        charts.push(chart(
            "estimate",
            &format!("the observer's estimate {hat} against {truth}"),
            &format!("{truth}, {hat}"),
            false,
            series,
        ));
    }
    charts
}

/// Every run's charts, by run name.
pub(crate) fn all_charts(runs: &BTreeMap<String, RunOutcome>) -> Vec<Chart> {
    runs.iter()
        .flat_map(|(name, run)| run_charts(name, run))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::PackedState;
    use nalgebra::Vector3;

    fn sample(t: f64, y: f64) -> Sample {
        let v = Vector3::new(y, 0.0, 0.0);
        Sample {
            t,
            eta: v,
            nu: v,
            eta_d: v,
            nu_d: v,
            eta_e: v,
            sigma_e: v,
            s: v,
            s_dot: v,
            tau: v,
            disturbance: v,
            lumped_disturbance: v,
            lumped_disturbance_rate: v,
            disturbance_rate: v,
            controller: PackedState::default(),
        }
    }

    /// Every sample up to 2 s, then each bucket's extremes, in time order:
    /// checked against the samples themselves with a spike planted in one
    /// bucket (a decimation that strode over samples would drop it).
    #[test]
    fn decimation_keeps_the_start_and_every_buckets_extremes() {
        let y = |k: usize| {
            if k == 777 {
                50.0
            } else {
                (k as f64 * 0.37).sin()
            }
        };
        let samples: Vec<Sample> = (0..=5000).map(|k| sample(k as f64 * 0.01, y(k))).collect();
        let kept = decimate(&samples, |s| s.eta_e[0]);
        let start = samples
            .iter()
            .filter(|s| s.t <= FULL_RESOLUTION_UNTIL)
            .count();
        assert_eq!(start, 201);
        for (k, p) in kept.iter().take(start).enumerate() {
            assert_eq!(p[0], ((k as f64 * 0.01) * 1e4).round() / 1e4);
        }
        assert!(
            kept.windows(2).all(|w| w[0][0] < w[1][0]),
            "not in time order"
        );
        for bucket in samples[start..].chunks(BUCKET) {
            let values: Vec<f64> = bucket.iter().map(|s| s.eta_e[0]).collect();
            let (lo, hi) = values
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
            for extreme in [lo, hi] {
                assert!(
                    kept.iter().any(|p| p[1] == round4(extreme)),
                    "bucket from t = {} lost {extreme}",
                    bucket[0].t
                );
            }
        }
        assert!(kept.iter().any(|p| p[1] == 50.0), "the spike was dropped");
        assert!(kept.len() < 1200, "{} points kept of 5001", kept.len());
    }

    #[test]
    fn four_significant_digits() {
        assert_eq!(round4(0.0012345678), 0.001235);
        assert_eq!(round4(-391.629), -391.6);
        assert_eq!(round4(0.0), 0.0);
        assert_eq!(round4(f64::INFINITY), f64::INFINITY);
        assert_eq!(round4(f64::NEG_INFINITY), f64::NEG_INFINITY);
        assert!(round4(f64::NAN).is_nan());
    }
}
