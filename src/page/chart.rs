//! The data of one interactive chart, as `chart.js` reads it from the page:
//! series of (x, y) points over a zoomable x axis (the time of a run, or a
//! study's input), with marked abscissae (a run's theoretical times).

use serde::Serialize;

/// One chart: a panel of series with marked abscissae.
#[derive(Debug, Serialize)]
pub(crate) struct Chart {
    /// Its element id on the page.
    pub id: String,
    /// What it belongs to (a run's name, a study's): for the page's writer
    /// to place it; not written to the page.
    #[serde(skip)]
    pub group: String,
    /// What it shows.
    pub title: String,
    /// The zoomable axis' label (`t (s)` for a trace).
    pub x_label: String,
    /// The quantity's axis label.
    pub y_label: String,
    /// Whether a log scale makes sense (a norm is positive).
    pub log_allowed: bool,
    /// The series.
    pub series: Vec<ChartSeries>,
    /// Marked abscissae (a run's theoretical times).
    pub markers: Vec<Marker>,
    /// A last legend entry, after a black dot: what the dots without a
    /// line mean (a study's runs that never settled).
    pub note: Option<String>,
}

/// How a series' points are joined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum Line {
    /// A solid line.
    Solid,
    /// A dashed line (an estimate beside its truth, a first limited case).
    Dashed,
    /// A dotted line (a second limited case).
    Dotted,
    /// No line: the points alone (they need `dots`); written `none`.
    #[serde(rename = "none")]
    DotsOnly,
}

/// One series of a chart.
#[derive(Debug, Serialize)]
pub(crate) struct ChartSeries {
    /// Legend text; empty for none.
    pub label: String,
    /// CSS colour.
    pub color: String,
    /// How its points are joined.
    pub line: Line,
    /// A mark at every point (sampled values, not a trace).
    pub dots: bool,
    /// (x, y) pairs, in x order where a line joins them (dots alone may
    /// come in any order: the chart keeps every one in its x range).
    pub points: Vec<[f64; 2]>,
}

/// A vertical line at a marked abscissa.
#[derive(Debug, Serialize)]
pub(crate) struct Marker {
    /// Where (in the x axis' unit).
    pub t: f64,
    /// Its label.
    pub label: String,
}
