//! `Scenario` (the Section 5 presets, errata R3, and scenario files) and the
//! `Trace` of a closed-loop run of (6)–(7), (13)–(14) and the law's state,
//! as NumPy arrays with the report's metrics.

use std::path::PathBuf;

use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use asv_fixed_time::scenario::{Preset, Scenario, ScenarioError};
use asv_fixed_time::sim::SimConfig;

use crate::convert::{file_error, parameter_error, read_text, rows3, simulation_error, to_python};
use crate::trace::PyTrace;

/// One closed-loop run, as configured by a scenario file.
///
/// ``Scenario.preset(name)`` is one of the paper's runs (``Scenario.presets()``
/// lists them); ``Scenario.load(path)`` and ``Scenario.from_toml(text)`` read
/// a scenario file (errors name the key and line: ``FileError``).
/// ``run()`` integrates it (releasing the GIL) and returns a ``Trace``.
#[pyclass(name = "Scenario", module = "asv_fixed_time", frozen)]
#[derive(Clone)]
pub struct PyScenario {
    pub inner: Scenario,
}

fn scenario_error(py: Python<'_>, e: ScenarioError) -> PyErr {
    let line = match &e {
        ScenarioError::Invalid { line, .. } | ScenarioError::LawTable { line, .. } => *line,
        // toml's message carries the line and column itself.
        _ => None,
    };
    file_error(py, e.to_string(), line)
}

#[pymethods]
impl PyScenario {
    /// A Section 5 preset by name, e.g. ``"ismc-case1"``, ``"ftuo-ismc"``.
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        Scenario::preset(name)
            .map(|inner| Self { inner })
            .ok_or_else(|| {
                PyValueError::new_err(format!(
                    "no scenario preset named {name:?}; the presets are {}",
                    preset_names().join(", ")
                ))
            })
    }

    /// The preset names.
    #[staticmethod]
    fn presets() -> Vec<&'static str> {
        preset_names()
    }

    /// A scenario file (TOML).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        Self::from_toml(py, &read_text(&path)?)
    }

    /// A scenario from TOML text.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Self> {
        Scenario::from_toml(text)
            .map(|inner| Self { inner })
            .map_err(|e| scenario_error(py, e))
    }

    /// The scenario as TOML text (``Scenario.from_toml`` reads it back).
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// Its name and law, and how to rebuild it (the TOML text is long).
    fn __repr__(&self) -> String {
        format!(
            "<Scenario {:?}, law {:?}: Scenario.from_toml(s.to_toml()) rebuilds it>",
            self.inner.name,
            self.inner.law.name()
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyScenario>()
            .is_ok_and(|o| o.get().inner.to_toml() == self.inner.to_toml())
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.inner.to_toml().hash(&mut h);
        h.finish()
    }

    /// Pickling and ``copy``: ``Scenario.from_toml(to_toml())``.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let from_toml = py.get_type::<PyScenario>().getattr("from_toml")?;
        Ok((from_toml, (self.inner.to_toml(),))
            .into_pyobject(py)?
            .into_any())
    }

    /// The run's name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// The law's name: ``"ismc"``, ``"ftdo-ismc"``, ``"ftuo-ismc"``, ….
    #[getter]
    fn law(&self) -> &'static str {
        self.inner.law.name()
    }

    /// The scenario's integration settings as a dict (``step``,
    /// ``horizon``, ``record_interval``, ``divergence_bound``).
    fn sim<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner.sim)
    }

    /// Integrates the closed loop by RK4 with the scenario's settings, or
    /// with ``horizon`` and ``step`` (s) if given; the GIL is released while
    /// it runs. A divergence raises ``DivergenceError`` with its time and state.
    #[pyo3(signature = (horizon = None, step = None))]
    fn run(&self, py: Python<'_>, horizon: Option<f64>, step: Option<f64>) -> PyResult<PyTrace> {
        let config = SimConfig {
            horizon: horizon.unwrap_or(self.inner.sim.horizon),
            step: step.unwrap_or(self.inner.sim.step),
            ..self.inner.sim
        };
        let scenario = &self.inner;
        let result = py.detach(|| {
            let built = scenario.build()?;
            let beta = built
                .controller
                .observer()
                .map(|o| o.law().switching_gain());
            let trace = built.closed_loop().run(&scenario.initial, &config)?;
            Ok::<_, asv_fixed_time::sim::SimulationError>((trace, beta))
        });
        let (trace, beta) = result.map_err(|e| simulation_error(py, &e))?;
        Ok(PyTrace { trace, beta })
    }

    /// Runs the scenario's law sampled at ``rate`` (Hz) around its plant:
    /// τ held over each period, the plant (6)–(7) and the law's state by RK4
    /// in sub-steps of at most ``plant_step``, for ``horizon`` (default the
    /// scenario's), under ``limits`` (an ``ActuatorLimits``; the scenario's
    /// own are not applied). GIL released. Returns a dict: ``t`` (n+1,),
    /// ``error`` = max(‖η_e‖∞, ‖σ_e‖∞) at each sample before τ (n+1,),
    /// ``tau`` (n, 3), ``plant`` = η, ν at each sample (n+1, 6),
    /// ``limited_samples``. ``timing`` = ``"immediate"`` applies each τ over
    /// its own period, ``"one_period_delay"`` over the next (zero over the
    /// first), as a Jacobi master does; ``clock`` = ``"multiples"`` samples
    /// at k/rate, ``"nanoseconds"`` at a master's integer-nanosecond times
    /// (libcosim's). A ``DivergenceError`` here carries η, ν, η_d, ν_d; the
    /// law's state entries are zero.
    #[pyo3(signature = (rate, plant_step = 1e-3, horizon = None, limits = None,
                        timing = "immediate", clock = "multiples"))]
    #[allow(clippy::too_many_arguments)]
    fn run_sampled<'py>(
        &self,
        py: Python<'py>,
        rate: f64,
        plant_step: f64,
        horizon: Option<f64>,
        limits: Option<&crate::gains::PyActuatorLimits>,
        timing: &str,
        clock: &str,
    ) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        use asv_fixed_time::sim::SampleClock;
        let clock = match clock {
            "multiples" => SampleClock::Multiples,
            "nanoseconds" => SampleClock::Nanoseconds,
            other => {
                return Err(pyo3::exceptions::PyValueError::new_err(format!(
                    "clock = {other:?}: must be \"multiples\" or \"nanoseconds\""
                )))
            }
        };
        let config = asv_fixed_time::sim::SampledConfig {
            rate,
            plant_step,
            horizon: horizon.unwrap_or(self.inner.sim.horizon),
            divergence_bound: self.inner.sim.divergence_bound,
            timing: crate::sampled::timing_of(timing)?,
            clock,
        };
        let limits = limits.map(|l| l.inner);
        let scenario = &self.inner;
        let run = py
            .detach(|| scenario.run_sampled(limits, &config))
            .map_err(|e| simulation_error(py, &e))?;
        let d = pyo3::types::PyDict::new(py);
        d.set_item("t", PyArray1::from_vec(py, run.t))?;
        d.set_item("error", PyArray1::from_vec(py, run.error))?;
        d.set_item("tau", rows3(py, run.tau.into_iter()))?;
        let plant: Vec<Vec<f64>> = run.plant.iter().map(|x| x.to_vec()).collect();
        d.set_item("plant", numpy::PyArray2::from_vec2(py, &plant)?)?;
        d.set_item("limited_samples", run.limited_samples)?;
        Ok(d)
    }

    /// Checks every value's domain (raises ``InvalidParameter``).
    fn validate(&self, py: Python<'_>) -> PyResult<()> {
        self.inner.validate().map_err(|e| parameter_error(py, &e))
    }
}

fn preset_names() -> Vec<&'static str> {
    Preset::ALL.iter().map(|p| p.name()).collect()
}
