//! Drawing a [`Figure`] to SVG and PNG with plotters (feature `plot`).

use std::path::Path;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::{Figure, FigureError, Mark, Panel, Rgb, Series, Stroke, BOUND_COLORS};

/// The plotters colour of `c`.
fn rgb(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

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
            Entry::Series(s, w) => (s.label.as_str(), rgb(s.color), *w, s.stroke, s.mark),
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
        let color = rgb(s.color);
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
        let color = rgb(BOUND_COLORS[k % BOUND_COLORS.len()]);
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

/// Writes `figNN.svg` and `figNN.png` into `dir`.
///
/// # Errors
///
/// [`FigureError`] naming the SVG or PNG file that could not be drawn or
/// written, with plotters' message.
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
