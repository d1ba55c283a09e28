//! # asv_fixed_time (Python)
//!
//! The reference implementation of J. Cui and H. Sun, "Fixed-Time Trajectory
//! Tracking Control of Autonomous Surface Vehicle with Model Uncertainties
//! and Disturbances", *Complexity* 2020, as a Python module on NumPy arrays:
//! the vessel model of Section 3, the laws and observers of Section 4 (each
//! a dynamic system, and a sampled controller for a caller's loop), the
//! reference model (13)–(14), the Section 5 scenarios, the studies and the
//! theoretical times.
//!
//! | module | paper |
//! |---|---|
//! | [`vessel`] | Section 3: M (10), C(ν) (11), D(ν) (12), plant (6)–(7), Jacobians |
//! | [`gains`] | Lemma 1 (2)–(3), (23); reaching law (24); observers (29), (37); actuator limits |
//! | [`laws`] | ISMC (24), FTDO-ISMC (29)–(31), FTUO-ISMC (36)–(39) |
//! | [`reference`] | desired trajectory (13)–(14), Θ_d of (19) |
//! | [`sampled`] | the sampled controller over any law |
//! | [`scenario`] | Section 5 presets and scenario files; traces and metrics |
//! | [`study`] | studies beyond the paper; T₀ (27), T* after (30), t_f of Lemma 1 |
//! | [`convert`] | NumPy arrays in and out; errors as exceptions |
//!
//! Every long call (a run, a sweep, a certificate) releases the GIL. No Rust
//! panic is expected; PyO3 would turn one into `pyo3_runtime.PanicException`.

use pyo3::prelude::*;

mod batch;
mod convert;
mod gains;
mod laws;
mod protocol;
mod reference;
mod sampled;
mod scenario;
mod study;
mod trace;
mod vessel;

/// The Python module `asv_fixed_time`.
#[pymodule]
fn asv_fixed_time(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add(
        "InvalidParameter",
        py.get_type::<convert::InvalidParameter>(),
    )?;
    m.add("DivergenceError", py.get_type::<convert::DivergenceError>())?;
    m.add("FileError", py.get_type::<convert::FileError>())?;
    m.add_class::<vessel::PyVessel>()?;
    m.add_class::<gains::PyFixedTimeGains>()?;
    m.add_class::<gains::PyReachingGains>()?;
    m.add_class::<gains::PyObserverGains>()?;
    m.add_class::<gains::PyUniformObserverGains>()?;
    m.add_class::<gains::PyActuatorLimits>()?;
    m.add_class::<laws::PyIsmc>()?;
    m.add_class::<laws::PyFtdoIsmc>()?;
    m.add_class::<laws::PyInertiaModel>()?;
    m.add_class::<laws::PyFtuoIsmc>()?;
    m.add_class::<reference::PyDesired>()?;
    m.add_class::<reference::PyPeriodicThrust>()?;
    m.add_class::<reference::PyReferenceModel>()?;
    m.add_class::<sampled::PySampledController>()?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<trace::PyTrace>()?;
    m.add_class::<study::PyStudy>()?;
    m.add_class::<study::PyStudyRow>()?;
    m.add_function(wrap_pyfunction!(study::run_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(study::reaching_time_bound, m)?)?;
    m.add_function(wrap_pyfunction!(study::observer_time_bound, m)?)?;
    m.add_function(wrap_pyfunction!(study::lemma1_certificate, m)?)?;
    Ok(())
}
