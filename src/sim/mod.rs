//! The closed-loop simulator: plant (6)–(7), reference (13)–(14), the
//! controller's state (z of (22) and the observer of (29) or (37)) integrated
//! together by fixed-step classical RK4 with every law evaluated in every
//! stage; an adaptive Dormand–Prince 5(4) for runs spanning many decades; a
//! Lyapunov monitor of (27), (33), (41); and settling-time metrics.

mod adaptive;
mod closed_loop;
mod monitor;
mod noise;
mod records;
mod sampled_loop;
mod signals;
mod state;

pub use adaptive::{
    integrate_adaptive, integrate_adaptive_until, AdaptiveSolution, AdaptiveTolerances, StopRule,
    DEFAULT_STEP_BUDGET,
};
pub use closed_loop::ClosedLoop;
pub use monitor::{lyapunov_monitor, LyapunovPoint};
pub use noise::{MeasurementNoise, NoiseStream, Sensor};
pub use records::{InitialConditions, Sample, SimConfig, SimulationError, Trace};
pub use sampled_loop::{
    peak_thrust, run_sampled, tau_columns, SampleClock, SampledConfig, SampledTrace,
};
pub use signals::{settling_time, total_variation, StepSeries, STEP_LEVELS};
pub use state::{ClosedLoopState, STATE_DIM};
