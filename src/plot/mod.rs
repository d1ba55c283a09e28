//! Figures as plain data — a [`Figure`] of stacked [`Panel`]s of
//! [`Series`] — and, with the feature `plot`, their drawing to SVG and PNG
//! (plotters, with the DejaVu Sans font embedded so that no system font
//! library is needed). A leaf: it knows nothing of the vessel, the laws or
//! the runs; the report's Figures 1–18 and each study's figure are built as
//! this data one layer up, so the studies compute without plotters.

#[cfg(feature = "plot")]
mod render;
#[cfg(feature = "plot")]
pub use render::{register_fonts, size, write_figure};

/// A colour, 8 bits per channel (sRGB).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

/// How a line is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    /// Solid. Solid lines of one panel are layered: the first drawn widest,
    /// the last narrowest, so that a line laid over another leaves it seen.
    Solid,
    /// Dashed (desired and estimated signals, a first limited case).
    Dashed,
    /// Dotted (a second limited case).
    Dotted,
}

/// What marks a line's points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// The line alone (a single point gets a dot, so that it is seen).
    Line,
    /// The line with a dot at every point (sampled values, not a trace).
    LineAndDots,
    /// Crosses (×) and no line: the runs of a study that never settled, in
    /// rows above the data ([`add_unsettled_rows`]).
    Crosses,
}

/// One line of a panel.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text; an empty label draws no legend entry.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// Line colour.
    pub color: Rgb,
    /// Solid, dashed or dotted.
    pub stroke: Stroke,
    /// Line, line and dots, or crosses.
    pub mark: Mark,
}

impl Series {
    /// A line of `points`: solid, or dashed if `dashed`.
    pub fn line(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        color: Rgb,
        dashed: bool,
    ) -> Self {
        Self {
            label: label.into(),
            points,
            color,
            stroke: if dashed {
                Stroke::Dashed
            } else {
                Stroke::Solid
            },
            mark: Mark::Line,
        }
    }
}

/// One panel (axes) of a figure.
#[derive(Debug, Clone)]
pub struct Panel {
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Vertical lines (x, legend text): the theoretical bounds.
    pub vertical_lines: Vec<(f64, String)>,
    /// x range; the data's range when `None`.
    pub x_range: Option<(f64, f64)>,
    /// Equal scaling of both axes (planar trajectories).
    pub equal_aspect: bool,
    /// A legend entry under the others, after a black cross: what the
    /// crosses mean. StyledTrace only where the panel draws crosses.
    pub note: Option<String>,
}

/// Adds, for each line `series[i]` with inputs `xs` whose runs never
/// settled, a row of crosses (×) in the line's colour above every line's
/// data, one row per line (top to bottom in the order given), so that no
/// two lines' crosses fall on each other. A line with no settled point
/// hands its legend entry to its crosses, so that it is still named; the
/// others' crosses carry none (`UNSETTLED_NOTE` explains them).
pub fn add_unsettled_rows(series: &mut Vec<Series>, unsettled: &[(usize, Vec<f64>)]) {
    let ys = series.iter().flat_map(|s| s.points.iter().map(|p| p.1));
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
        (a.min(y), b.max(y))
    });
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    let gap = 0.12 * (hi - lo).max(1e-3 * hi.abs().max(1.0));
    let mut row = 0;
    for (line, xs) in unsettled {
        if xs.is_empty() {
            continue;
        }
        let line_series = &mut series[*line];
        let label = if line_series.points.is_empty() {
            core::mem::take(&mut line_series.label) + ": never settled"
        } else {
            String::new()
        };
        let y = hi + gap * (1 + row) as f64;
        row += 1;
        let color = line_series.color;
        series.push(Series {
            label,
            points: xs.iter().map(|x| (*x, y)).collect(),
            color,
            stroke: Stroke::Solid,
            mark: Mark::Crosses,
        });
    }
}

/// The note a panel with [`add_unsettled_rows`]' crosses carries (the
/// legend draws a black cross before it).
pub const UNSETTLED_NOTE: &str = "did not settle (a row per line, in its colour)";

/// A figure of the paper: a title (the caption) and stacked panels.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Figure number, 1–17 for the paper's, 18 beyond it (the file name
    /// `figNN`); a study's figure is number 1 of its own folder.
    pub number: u8,
    /// What the figure is called above its caption: "Figure 4", or the
    /// study's name for a study's figure.
    pub heading: String,
    /// The paper's caption.
    pub title: String,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
}

/// Colours used for the runs (colour-blind safe palette).
pub const BLUE: Rgb = Rgb(0, 114, 178);
/// Second colour.
pub const ORANGE: Rgb = Rgb(213, 94, 0);
/// Third colour.
pub const GREEN: Rgb = Rgb(0, 158, 115);
/// Fourth colour.
pub const PURPLE: Rgb = Rgb(204, 121, 167);
/// Colour of the bound lines.
pub const GREY: Rgb = Rgb(90, 90, 90);
/// Colours of successive bound lines in a panel.
pub const BOUND_COLORS: [Rgb; 2] = [GREY, Rgb(200, 30, 30)];

/// A figure that could not be drawn or written, with the file and plotters' message.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("figure {path}: {message}")]
pub struct FigureError {
    /// The file being written.
    pub path: std::path::PathBuf,
    /// What plotters reported (its error type is generic over the backend).
    pub message: String,
}
