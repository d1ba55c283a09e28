//! A study's figure, one panel per question the study asks.

use crate::plot::Rgb;

use crate::plot::{
    add_unsettled_rows, Figure, Mark, Panel, Series, Stroke, BLUE, GREEN, GREY, ORANGE, PURPLE,
    UNSETTLED_NOTE,
};

use super::*;

/// The colour of a law, the same in every study's figure: the Okabe–Ito
/// palette by preset (and by the fixed-time study's three laws); `None`
/// for a name not listed.
fn law_color(law: &str) -> Option<Rgb> {
    const BY_NAME: [(&str, Rgb); 10] = [
        ("ismc-case1", BLUE),
        ("fixed-time", BLUE),
        ("ftdo-ismc", ORANGE),
        ("finite-time", ORANGE),
        ("ftuo-ismc", GREEN),
        ("exponential", GREEN),
        ("ismc-case2", Rgb(86, 180, 233)),
        ("ismc-disturbed", Rgb(0, 0, 0)),
        ("ftdo-ismc-uniform", PURPLE),
        ("ftuo-ismc-uniform", Rgb(230, 159, 0)),
    ];
    BY_NAME
        .iter()
        .find(|(name, _)| *name == law)
        .map(|(_, c)| *c)
}

/// Colours for lines whose law [`law_color`] does not list, in turn.
const OTHERS: [Rgb; 5] = [
    GREY,
    Rgb(240, 228, 66),
    Rgb(0, 0, 0),
    Rgb(120, 60, 20),
    Rgb(150, 150, 255),
];

/// The study's figure, one line per law (and limit case), through the
/// largest value at each input, a dot at each: `fixed-time` the settling
/// time to 1e-3 against log₁₀ r; `initial-conditions` the settling time to
/// 1e-3 against the largest pose offset; `model-error` the settling time to
/// 1e-2 against the plant's inertia scale; `sampling-and-limits` the
/// settling time to 1e-2 against log₁₀ of the rate; `step-size` log₁₀ of the
/// difference to the half step against log₁₀ h. A law has one colour in
/// every study; its limited cases are dashed, then dotted. Runs that did not
/// settle (or diverged) are crosses above the data, a row per line, in its
/// colour.
pub fn study_figure(study: &Study, rows: &[Row]) -> Figure {
    let kind = study.kind();
    // (key, law, case) per line, its settled points and its unsettled inputs.
    let mut keys: Vec<(String, String, usize)> = Vec::new();
    let mut lines: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut unsettled: Vec<Vec<f64>> = Vec::new();
    for row in rows {
        let kinds::FigurePoint { key, case, x, y } = kind.figure_point(row);
        let k = match keys.iter().position(|q| q.0 == key) {
            Some(k) => k,
            None => {
                keys.push((key, row.law.clone(), case));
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
    let mut series = Vec::new();
    let mut others = 0;
    let mut next_other = || {
        others += 1;
        OTHERS[(others - 1) % OTHERS.len()]
    };
    // A law's limited lines by their case (the file's order of limits): the
    // first dashed, the second dotted, any more in a colour of their own; a
    // case number a line of the same law already took moves past the
    // highest taken, so that no two lines of one law share a style.
    let mut taken: Vec<(String, usize)> = Vec::new();
    for ((label, law, case), mut points) in keys.into_iter().zip(lines) {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut nth = case;
        if taken.iter().any(|(l, c)| *l == law && *c == nth) {
            nth = 1 + taken
                .iter()
                .filter(|(l, _)| *l == law)
                .map(|(_, c)| *c)
                .max()
                .unwrap_or(0);
        }
        taken.push((law.clone(), nth));
        let own = law_color(&law);
        let (color, stroke) = match nth {
            0 => (own.unwrap_or_else(&mut next_other), Stroke::Solid),
            1 => (own.unwrap_or_else(&mut next_other), Stroke::Dashed),
            2 => (own.unwrap_or_else(&mut next_other), Stroke::Dotted),
            n => (
                next_other(),
                if n % 2 == 1 {
                    Stroke::Dashed
                } else {
                    Stroke::Dotted
                },
            ),
        };
        series.push(Series {
            label,
            points,
            color,
            stroke,
            mark: Mark::LineAndDots,
        });
    }
    let never: Vec<(usize, Vec<f64>)> = unsettled.into_iter().enumerate().collect();
    add_unsettled_rows(&mut series, &never);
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
            note: Some(UNSETTLED_NOTE.into()),
        }],
    }
}
