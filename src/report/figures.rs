//! The 17 figures of Section 5 as SVG and PNG (plotters, with the DejaVu Sans
//! font embedded so that no system font library is needed).

use std::path::Path;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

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
    pub color: RGBColor,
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
        color: RGBColor,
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
    /// crosses mean. Drawn only where the panel draws crosses.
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
pub const BLUE: RGBColor = RGBColor(0, 114, 178);
/// Second colour.
pub const ORANGE: RGBColor = RGBColor(213, 94, 0);
/// Third colour.
pub const GREEN: RGBColor = RGBColor(0, 158, 115);
/// Fourth colour.
pub const PURPLE: RGBColor = RGBColor(204, 121, 167);
/// Colour of the bound lines.
pub const GREY: RGBColor = RGBColor(90, 90, 90);
/// Colours of successive bound lines in a panel.
pub const BOUND_COLORS: [RGBColor; 2] = [GREY, RGBColor(200, 30, 30)];

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the embedded font (idempotent).
pub fn register_fonts() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = (hi - lo).max(1e-9 * hi.abs().max(1.0)).max(1e-12);
    (lo - 0.06 * span, hi + 0.06 * span)
}

/// A tick label with the decimals the axis span needs, and never "-0".
fn tick_label(v: f64, span: f64) -> String {
    let decimals = if span > 0.0 && span.is_finite() {
        // Plotters puts about eight ticks on an axis.
        (-(span / 8.0).log10().floor()).clamp(0.0, 8.0) as usize
    } else {
        2
    };
    let text = format!("{v:.decimals$}");
    let zero = text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.');
    if zero {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

/// The stroke widths of a panel's series: solid lines layered from 2 + 2(n − 1)
/// (capped at 6) down to 2 in drawing order, everything else 2.
fn widths(series: &[&Series]) -> Vec<u32> {
    let solid = series
        .iter()
        .filter(|s| s.stroke == Stroke::Solid && s.mark != Mark::Crosses)
        .count();
    let mut seen = 0;
    series
        .iter()
        .map(|s| {
            if s.stroke == Stroke::Solid && s.mark != Mark::Crosses {
                seen += 1;
                (2 + 2 * (solid - seen) as u32).min(6)
            } else {
                2
            }
        })
        .collect()
}

/// The (length, gap) of a stroke's dashes in pixels.
fn dashes(stroke: Stroke) -> Option<(u32, u32)> {
    match stroke {
        Stroke::Solid => None,
        Stroke::Dashed => Some((8, 5)),
        Stroke::Dotted => Some((2, 4)),
    }
}

/// One legend entry: a sample drawn in the style of what it names.
enum Entry<'a> {
    /// A series, with its stroke width.
    Series(&'a Series, u32),
    /// A bound's vertical line, in its colour.
    Bound(&'a str, RGBColor),
}

/// The legend width a figure needs (pixels), from its longest entry.
fn legend_width(figure: &Figure) -> u32 {
    let longest = figure
        .panels
        .iter()
        .flat_map(|p| {
            p.series
                .iter()
                .map(|s| s.label.chars().count())
                .chain(p.vertical_lines.iter().map(|v| v.1.chars().count()))
                .chain(p.note.iter().map(|n| n.chars().count()))
        })
        .max()
        .unwrap_or(0) as u32;
    (56 + 7 * longest).clamp(150, 460)
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry<'_>],
    note: Option<&str>,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("{e:?}");
    let font = ("sans-serif", 13).into_font();
    let (x, mut y) = (8, 18);
    for entry in entries {
        let (label, color, width, stroke, mark) = match entry {
            Entry::Series(s, w) => (s.label.as_str(), s.color, *w, s.stroke, s.mark),
            Entry::Bound(l, c) => (*l, *c, 2, Stroke::Dashed, Mark::Line),
        };
        let style = color.stroke_width(width);
        let (a, b) = ((x, y), (x + 30, y));
        if mark == Mark::Crosses {
            area.draw(&Cross::new((x + 15, y), 5, color.stroke_width(2)))
                .map_err(err)?;
        } else {
            match dashes(stroke) {
                None => area
                    .draw(&PathElement::new(vec![a, b], style))
                    .map_err(err)?,
                Some((len, gap)) => area
                    .draw(&DashedPathElement::new(vec![a, b], len, gap, style))
                    .map_err(err)?,
            }
            if mark == Mark::LineAndDots {
                area.draw(&Circle::new((x + 15, y), 3, color.filled()))
                    .map_err(err)?;
            }
        }
        area.draw(&Text::new(label.to_string(), (x + 38, y - 7), font.clone()))
            .map_err(err)?;
        y += 20;
    }
    if let Some(note) = note {
        area.draw(&Cross::new((x + 15, y), 5, BLACK.stroke_width(2)))
            .map_err(err)?;
        area.draw(&Text::new(note.to_string(), (x + 38, y - 7), font))
            .map_err(err)?;
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    legend: u32,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("{e:?}");
    let (width, _) = area.dim_in_pixel();
    let (area, legend_area) = area.split_horizontally(width.saturating_sub(legend));
    let (x0, x1) = panel.x_range.unwrap_or_else(|| {
        range(
            panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0)),
        )
    });
    let visible = |p: &&(f64, f64)| p.0 >= x0 && p.0 <= x1;
    let (mut y0, mut y1) = range(
        panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().filter(visible).map(|p| p.1)),
    );
    let (keep0, keep1) = (x0, x1);
    let (mut x0, mut x1) = (x0, x1);
    if panel.x_range.is_some() {
        // A given range, padded a little, so that a line starting at its
        // left end is not drawn on the axis.
        let pad = 0.015 * (x1 - x0);
        (x0, x1) = (x0 - pad, x1 + pad);
    }
    if panel.equal_aspect {
        let (w, h) = area.dim_in_pixel();
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let per_pixel = ((x1 - x0) / (w as f64 - 90.0)).max((y1 - y0) / (h as f64 - 60.0));
        x0 = cx - per_pixel * (w as f64 - 90.0) / 2.0;
        x1 = cx + per_pixel * (w as f64 - 90.0) / 2.0;
        y0 = cy - per_pixel * (h as f64 - 60.0) / 2.0;
        y1 = cy + per_pixel * (h as f64 - 60.0) / 2.0;
    }
    let mut chart = ChartBuilder::on(&area)
        .margin(8)
        .margin_right(12)
        .x_label_area_size(38)
        .y_label_area_size(72)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    let (x_span, y_span) = (x1 - x0, y1 - y0);
    let x_tick = move |v: &f64| tick_label(*v, x_span);
    let y_tick = move |v: &f64| tick_label(*v, y_span);
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .x_label_formatter(&x_tick)
        .y_label_formatter(&y_tick)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    // A series with nothing in range draws nothing, and has no legend entry.
    let drawn: Vec<(&Series, Vec<(f64, f64)>)> = panel
        .series
        .iter()
        .map(|s| {
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| p.0 >= keep0 && p.0 <= keep1)
                .collect();
            (s, pts)
        })
        .filter(|(_, pts)| !pts.is_empty())
        .collect();
    let series: Vec<&Series> = drawn.iter().map(|(s, _)| *s).collect();
    let widths = widths(&series);
    let mut entries = Vec::new();
    for ((s, pts), width) in drawn.iter().zip(&widths) {
        let color = s.color;
        let style = color.stroke_width(*width);
        if s.mark == Mark::Crosses {
            chart
                .draw_series(pts.iter().map(|&p| Cross::new(p, 5, color.stroke_width(2))))
                .map_err(err)?;
        } else {
            match dashes(s.stroke) {
                None => chart
                    .draw_series(LineSeries::new(pts.clone(), style))
                    .map_err(err)?,
                Some((len, gap)) => chart
                    .draw_series(DashedLineSeries::new(pts.clone(), len, gap, style))
                    .map_err(err)?,
            };
            // Dots at every point, or at a single point (no line to see).
            if s.mark == Mark::LineAndDots || pts.len() == 1 {
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
                    .map_err(err)?;
            }
        }
        if !s.label.is_empty() {
            entries.push(Entry::Series(s, *width));
        }
    }
    for (k, (x, label)) in panel.vertical_lines.iter().enumerate() {
        let color = BOUND_COLORS[k % BOUND_COLORS.len()];
        if *x >= x0 && *x <= x1 {
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(*x, y0), (*x, y1)],
                    4,
                    4,
                    color.stroke_width(2),
                ))
                .map_err(err)?;
            entries.push(Entry::Bound(label.as_str(), color));
        }
    }
    let crosses = drawn.iter().any(|(s, _)| s.mark == Mark::Crosses);
    let note = panel.note.as_deref().filter(|_| crosses);
    draw_legend(&legend_area, &entries, note)
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, figure: &Figure) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("{e:?}");
    root.fill(&WHITE).map_err(err)?;
    let (title, body) = root.split_vertically(36);
    title
        .draw(&Text::new(
            format!("{}: {}", figure.heading, figure.title),
            (12, 10),
            ("sans-serif", 18).into_font(),
        ))
        .map_err(err)?;
    let legend = legend_width(figure);
    let panels = body.split_evenly((figure.panels.len(), 1));
    for (area, panel) in panels.iter().zip(&figure.panels) {
        draw_panel(area, panel, legend)?;
    }
    root.present().map_err(err)
}

/// Pixel size of a figure: the plot, and a legend strip to its right
/// wide enough for the longest entry, so that no legend covers data.
pub fn size(figure: &Figure) -> (u32, u32) {
    let legend = legend_width(figure);
    if figure.panels.len() == 1 && figure.panels[0].equal_aspect {
        (820 + legend, 720)
    } else {
        // 250 px a panel, more where its legend has many entries (20 px
        // each), so that the legend fits beside the panel.
        let entries = figure
            .panels
            .iter()
            .map(|p| {
                p.series
                    .iter()
                    .filter(|s| !s.label.is_empty() && !s.points.is_empty())
                    .count()
                    + p.vertical_lines.len()
                    + usize::from(p.note.is_some())
            })
            .max()
            .unwrap_or(0) as u32;
        let panel = 250.max(40 + 20 * entries);
        (900 + legend, 36 + panel * figure.panels.len() as u32)
    }
}

/// A figure that could not be drawn or written, with the file and plotters' message.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("figure {path}: {message}")]
pub struct FigureError {
    /// The file being written.
    pub path: std::path::PathBuf,
    /// What plotters reported (its error type is generic over the backend).
    pub message: String,
}

/// Writes `figNN.svg` and `figNN.png` into `dir`.
pub fn write_figure(dir: &Path, figure: &Figure) -> Result<(), FigureError> {
    register_fonts();
    let dims = size(figure);
    let svg = dir.join(format!("fig{:02}.svg", figure.number));
    draw(SVGBackend::new(&svg, dims).into_drawing_area(), figure).map_err(|message| {
        FigureError {
            path: svg.clone(),
            message,
        }
    })?;
    let png = dir.join(format!("fig{:02}.png", figure.number));
    draw(BitMapBackend::new(&png, dims).into_drawing_area(), figure)
        .map_err(|message| FigureError { path: png, message })
}
