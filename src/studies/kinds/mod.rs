//! Each study kind in one place: its file's fields, its checks, its points,
//! its column names, what its figure draws, and what joins its rows. A kind
//! is a [`StudyKind`]; [`Study::kind`] is the one dispatch over them.

mod fixed_time;
mod initial_conditions;
mod model_error;
mod sampling_and_limits;
mod step_size;

pub use fixed_time::FixedTimeStudy;
pub use initial_conditions::InitialConditionsStudy;
pub use model_error::ModelErrorStudy;
pub use sampling_and_limits::SamplingAndLimitsStudy;
pub use step_size::StepSizeStudy;

use crate::analysis::metrics::RunMetrics;
use crate::error::ParameterError;
use crate::sim::Trace;

use super::points::Point;
use super::row::Row;
use super::Study;

/// Where one row lands in its study's figure.
pub(in crate::studies) struct FigurePoint {
    /// The line it belongs to (its legend label).
    pub key: String,
    /// Which case of the law the line is: 0 the law alone (solid), 1, 2, …
    /// its limited cases (dashed, dotted).
    pub case: usize,
    /// The abscissa.
    pub x: f64,
    /// The ordinate, or `None` where the run never settled.
    pub y: Option<f64>,
}

/// What a kind of study is made of. Every method reads only the kind's own
/// fields; the checks every study shares (the horizon, the step budget) are
/// [`Study::validate`]'s.
pub(in crate::studies) trait StudyKind: Sync {
    /// The `study` tag of its file.
    fn name(&self) -> &'static str;
    /// The question it asks (the table of [`crate::studies`]), for its page.
    fn question(&self) -> &'static str;
    /// Its own fields checked against their domains, naming the field.
    fn validate_fields(&self) -> Result<(), ParameterError>;
    /// Simulated time per run (s).
    fn horizon(&self) -> f64;
    /// The finest RK4 step any of its runs takes (s), for the step budget.
    fn finest_step(&self) -> f64;
    /// Its points, drawn from its seed in order (the fields valid).
    fn points(&self) -> Vec<Point>;
    /// Names of a point's inputs, in the order of [`Point::inputs`].
    fn input_names(&self) -> &'static [&'static str];
    /// Names of its own outputs, in the order of [`Row::extra`].
    fn extra_names(&self) -> &'static [&'static str] {
        &[]
    }
    /// Where `row` lands in the figure.
    fn figure_point(&self, row: &Row) -> FigurePoint;
    /// The figure's axis labels (x, y).
    fn axes(&self) -> (&'static str, &'static str);
    /// Its own outputs of a continuous run, from the recorded trace and the
    /// report's measurements of it, in the order of [`Self::extra_names`]
    /// (the sampled and step-halving runs fill theirs where they run).
    fn extras_of_trace(&self, _trace: &Trace, _metrics: &RunMetrics) -> Vec<Option<f64>> {
        Vec::new()
    }
    /// What joins rows run apart (nothing, for most kinds).
    fn join(&self, _rows: &mut [Row]) {}
}

impl Study {
    /// The study's kind: the one match over the variants.
    pub(in crate::studies) fn kind(&self) -> &dyn StudyKind {
        match self {
            Study::FixedTime(s) => s,
            Study::InitialConditions(s) => s,
            Study::ModelError(s) => s,
            Study::SamplingAndLimits(s) => s,
            Study::StepSize(s) => s,
        }
    }
}

/// A law's line, not limited: the key most kinds draw a row under.
pub(super) fn law_line(row: &Row, x: f64, y: Option<f64>) -> FigurePoint {
    FigurePoint {
        key: row.law.clone(),
        case: 0,
        x,
        y,
    }
}
