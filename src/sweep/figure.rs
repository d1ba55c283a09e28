//! A study's figure, one panel per question the study asks.

use plotters::style::RGBColor;

use crate::report::figures::{Figure, Panel, Series, BLUE, GREEN, GREY, ORANGE, PURPLE};

use super::*;

/// The study's figure, one line per law (and limit case), through the
/// largest value at each input: `fixed-time` the settling time to 1e-3
/// against log₁₀ r; `initial-conditions` the settling time to 1e-3 against
/// the largest pose offset |η(0) − η_d(0)|∞; `model-error` the settling time
/// to 1e-2 against the plant's inertia scale; `sampling-and-limits` the
/// settling time to 1e-2 against log₁₀ of the rate; `step-size` log₁₀ of the
/// difference to the half step against log₁₀ h. Each line has its own
/// colour; a limited case is dashed as well. Runs that did not settle (or
/// diverged) are marked × at the top of the panel, in their line's colour.
pub fn study_figure(study: &Study, rows: &[Row]) -> Figure {
    // The Okabe–Ito palette and a grey: nine lines apart by colour (the
    // sampling study has three laws in three limit cases).
    let colors = [
        BLUE,
        ORANGE,
        GREEN,
        PURPLE,
        RGBColor(0, 0, 0),
        RGBColor(86, 180, 233),
        RGBColor(230, 159, 0),
        GREY,
        RGBColor(240, 228, 66),
    ];
    let kind = study.kind();
    let mut keys: Vec<(String, usize, bool)> = Vec::new();
    let mut lines: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut unsettled: Vec<Vec<f64>> = Vec::new();
    for row in rows {
        let kinds::FigurePoint { key, limited, x, y } = kind.figure_point(row);
        let k = match keys.iter().position(|q| q.0 == key) {
            Some(k) => k,
            None => {
                // Each line its own colour (nine), a limited case dashed too.
                keys.push((key, keys.len(), limited));
                lines.push(Vec::new());
                unsettled.push(Vec::new());
                keys.len() - 1
            }
        };
        match y {
            None => unsettled[k].push(x),
            Some(y) => match lines[k].iter_mut().find(|p| p.0 == x) {
                Some(p) => p.1 = p.1.max(y),
                None => lines[k].push((x, y)),
            },
        }
    }
    let top = lines
        .iter()
        .flatten()
        .map(|p| p.1)
        .fold(f64::NEG_INFINITY, f64::max);
    let top = if top.is_finite() {
        top + 0.05 * top.abs().max(1.0)
    } else {
        1.0
    };
    let mut series = Vec::new();
    let mut marker_label = "x: did not settle (at the top, in its line's colour)";
    for (((label, color, limited), mut points), never) in keys.into_iter().zip(lines).zip(unsettled)
    {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let color = colors[color % colors.len()];
        if !never.is_empty() {
            series.push(Series {
                label: core::mem::take(&mut marker_label).to_string(),
                points: never.into_iter().map(|x| (x, top)).collect(),
                color,
                dashed: false,
                markers: true,
            });
        }
        series.push(Series {
            label,
            points,
            color,
            dashed: limited,
            markers: false,
        });
    }
    let (x_label, y_label) = kind.axes();
    Figure {
        number: 1,
        heading: format!("Study {}", study.name()),
        title: format!("{y_label} against {x_label}"),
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
