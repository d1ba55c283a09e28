//! A study's figure, one panel per question the study asks.

use crate::report::figures::{Figure, Panel, Series, BLUE, GREEN, ORANGE};

use super::*;

/// The study's figure, one line per law (and limit case), through the
/// largest value at each input: `fixed-time` the settling time to 1e-3
/// against log₁₀ r; `initial-conditions` the settling time to 1e-3 against
/// the largest pose offset |η(0) − η_d(0)|∞; `model-error` the settling time
/// to 1e-2 against the plant's inertia scale; `sampling-and-limits` the
/// settling time to 1e-2 against log₁₀ of the rate; `step-size` log₁₀ of the
/// difference to the half step against log₁₀ h. Runs that did not settle (or
/// diverged) are left out of the lines; the CSV has them.
pub fn study_figure(study: &Study, rows: &[Row]) -> Figure {
    let colors = [BLUE, ORANGE, GREEN];
    let point = |r: &Row| -> Option<(String, f64, f64)> {
        match study {
            Study::FixedTime { .. } => Some((r.law.clone(), r.inputs[0].log10(), r.settling[2]?)),
            Study::InitialConditions { .. } => Some((
                r.law.clone(),
                r.inputs[..3].iter().fold(0.0_f64, |m, v| m.max(v.abs())),
                r.settling[2]?,
            )),
            Study::ModelError { .. } => Some((r.law.clone(), r.inputs[0], r.settling[1]?)),
            Study::SamplingAndLimits { .. } => {
                let case = if r.inputs[1].is_finite() {
                    format!("{}, |tau| <= {:?}", r.law, &r.inputs[1..4])
                } else {
                    r.law.clone()
                };
                Some((case, r.inputs[0].log10(), r.settling[1]?))
            }
            Study::StepSize { .. } => {
                let d = r.extra.first().copied().flatten().filter(|d| *d > 0.0)?;
                Some((r.law.clone(), r.inputs[0].log10(), d.log10()))
            }
        }
    };
    let mut keys: Vec<String> = Vec::new();
    let mut lines: Vec<Vec<(f64, f64)>> = Vec::new();
    for (key, x, y) in rows.iter().filter_map(point) {
        let k = match keys.iter().position(|q| *q == key) {
            Some(k) => k,
            None => {
                keys.push(key);
                lines.push(Vec::new());
                keys.len() - 1
            }
        };
        match lines[k].iter_mut().find(|p| p.0 == x) {
            Some(p) => p.1 = p.1.max(y),
            None => lines[k].push((x, y)),
        }
    }
    let series = keys
        .into_iter()
        .zip(lines)
        .enumerate()
        .map(|(k, (label, mut points))| {
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            Series {
                label,
                points,
                color: colors[k % 3],
                dashed: k >= 3,
            }
        })
        .collect();
    let (x_label, y_label) = match study {
        Study::FixedTime { .. } => (
            "log10 initial position error r (m)",
            "settling time to 1e-3 (s)",
        ),
        Study::InitialConditions { .. } => (
            "largest pose offset |eta(0) - eta_d(0)|",
            "settling time to 1e-3 (s)",
        ),
        Study::ModelError { .. } => ("plant inertia scale", "settling time to 1e-2 (s)"),
        Study::SamplingAndLimits { .. } => {
            ("log10 sampling rate (Hz)", "settling time to 1e-2 (s)")
        }
        Study::StepSize { .. } => ("log10 RK4 step h (s)", "log10 max state difference to h/2"),
    };
    Figure {
        number: 1,
        title: format!("Study {}", study.name()),
        panels: vec![Panel {
            x_label: x_label.into(),
            y_label: y_label.into(),
            series,
            vertical_lines: Vec::new(),
            x_range: None,
            equal_aspect: false,
        }],
    }
}
