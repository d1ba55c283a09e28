//! The 17 figures of Section 5 as SVG and PNG (plotters, with the DejaVu Sans
//! font embedded so that no system font library is needed).

use std::path::Path;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// One line of a panel.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// Line colour.
    pub color: RGBColor,
    /// Dashed (desired and estimated signals) or solid.
    pub dashed: bool,
    /// Drawn as markers (×) instead of a line: the runs of a study that
    /// never settled, at the top of the panel.
    pub markers: bool,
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
}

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

/// The corner whose box (35 % of the width, 30 % of the height) holds the
/// fewest data points, so the legend covers as little of the data as possible.
fn legend_corner(panel: &Panel, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> SeriesLabelPosition {
    let (w, h) = (x1 - x0, y1 - y0);
    let corners = [
        (SeriesLabelPosition::UpperRight, x1 - 0.35 * w, y1 - 0.3 * h),
        (SeriesLabelPosition::LowerRight, x1 - 0.35 * w, y0),
        (SeriesLabelPosition::UpperLeft, x0, y1 - 0.3 * h),
        (SeriesLabelPosition::LowerLeft, x0, y0),
    ];
    let count = |bx: f64, by: f64| {
        panel
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|p| p.0 >= bx && p.0 <= bx + 0.35 * w && p.1 >= by && p.1 <= by + 0.3 * h)
            .count()
    };
    corners
        .into_iter()
        .min_by_key(|(_, bx, by)| count(*bx, *by))
        .map(|(pos, _, _)| pos)
        .unwrap_or(SeriesLabelPosition::UpperRight)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("{e:?}");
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
    let (mut x0, mut x1) = (x0, x1);
    if panel.equal_aspect {
        let (w, h) = area.dim_in_pixel();
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let per_pixel = ((x1 - x0) / (w as f64 - 90.0)).max((y1 - y0) / (h as f64 - 60.0));
        x0 = cx - per_pixel * (w as f64 - 90.0) / 2.0;
        x1 = cx + per_pixel * (w as f64 - 90.0) / 2.0;
        y0 = cy - per_pixel * (h as f64 - 60.0) / 2.0;
        y1 = cy + per_pixel * (h as f64 - 60.0) / 2.0;
    }
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .margin_right(18)
        .x_label_area_size(38)
        .y_label_area_size(72)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    for s in &panel.series {
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0 >= x0 && p.0 <= x1)
            .collect();
        // A series with nothing in range draws nothing: no legend entry.
        if pts.is_empty() {
            continue;
        }
        let color = s.color;
        // The legend shows each entry in the style of its line.
        if s.markers {
            let drawn = chart
                .draw_series(pts.iter().map(|&p| Cross::new(p, 5, color.stroke_width(2))))
                .map_err(err)?;
            // Markers without a label share the legend entry of the first.
            if !s.label.is_empty() {
                drawn
                    .label(s.label.as_str())
                    .legend(move |(x, y)| Cross::new((x + 11, y), 5, color.stroke_width(2)));
            }
        } else if s.dashed {
            chart
                .draw_series(DashedLineSeries::new(
                    pts.clone(),
                    7,
                    4,
                    color.stroke_width(2),
                ))
                .map_err(err)?
                .label(s.label.as_str())
                .legend(move |(x, y)| {
                    DashedPathElement::new(vec![(x, y), (x + 22, y)], 7, 4, color.stroke_width(2))
                });
        } else {
            chart
                .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                .map_err(err)?
                .label(s.label.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(2))
                });
        }
        // A single point is no line: mark it so that it is seen.
        if pts.len() == 1 && !s.markers {
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(err)?;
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
                .map_err(err)?
                .label(label.as_str())
                .legend(move |(x, y)| {
                    DashedPathElement::new(vec![(x, y), (x + 22, y)], 4, 4, color.stroke_width(2))
                });
        }
    }
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 13))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .position(legend_corner(panel, (x0, x1), (y0, y1)))
        .draw()
        .map_err(err)?;
    Ok(())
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
    let panels = body.split_evenly((figure.panels.len(), 1));
    for (area, panel) in panels.iter().zip(&figure.panels) {
        draw_panel(area, panel)?;
    }
    root.present().map_err(err)
}

/// Pixel size of a figure.
pub fn size(figure: &Figure) -> (u32, u32) {
    if figure.panels.len() == 1 && figure.panels[0].equal_aspect {
        (820, 720)
    } else {
        // 250 px a panel, more where its legend has many entries (20 px
        // each), so that the legend leaves room for the data.
        let entries = figure
            .panels
            .iter()
            .map(|p| {
                p.series
                    .iter()
                    .filter(|s| !s.label.is_empty() && !s.points.is_empty())
                    .count()
                    + p.vertical_lines.len()
            })
            .max()
            .unwrap_or(0) as u32;
        let panel = 250.max(80 + 40 * entries);
        (900, 36 + panel * figure.panels.len() as u32)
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
