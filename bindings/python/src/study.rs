//! Studies beyond the paper (many closed-loop runs: decades of initial error,
//! initial conditions, model error, sampling and limits, step size) and the
//! theoretical times: T₀ of (27), the observer time T* after (30), and the
//! Lemma 1 settling certificate t_f (errata E15).

use std::path::PathBuf;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use asv_fixed_time::bounds::{observer_time_bounds, reaching_time_bound as t0_of_27};
use asv_fixed_time::certificate::standard_lemma1_certificate as certificate;
use asv_fixed_time::control::FixedTimeLaw;
use asv_fixed_time::studies::{
    join_rows, rows_csv, run_study, run_study_point, Integrator, Row, Study, StudyError, PRESETS,
};

use crate::convert::{file_error, floats, parameter_error, read_text, simulation_error, to_python};
use crate::gains::{PyFixedTimeGains, PyObserverGains, PyReachingGains};

/// A study file: ``Study.preset(name)`` (``fixed-time``, ``initial-conditions``,
/// ``model-error``, ``sampling-and-limits``, ``step-size``), ``Study.load(path)``
/// or ``Study.from_toml(text)``. ``len(study)`` points, each run alone by
/// ``run_point(i)`` (for a cluster: see ``examples/sweep_on_dask.py``), or all by
/// ``run_sweep(study)``; ``rows_csv(rows)`` writes the CLI's CSV.
#[pyclass(name = "Study", module = "asv_fixed_time", frozen)]
#[derive(Clone)]
pub struct PyStudy {
    inner: Study,
    points: usize,
}

fn study_error(py: Python<'_>, e: StudyError) -> PyErr {
    match e {
        StudyError::Parse { line, .. } | StudyError::Invalid { line, .. } => {
            file_error(py, e.to_string(), line)
        }
        StudyError::Run { error, .. } => simulation_error(py, &error),
        StudyError::Io { .. } | StudyError::Figure(_) => {
            pyo3::exceptions::PyOSError::new_err(e.to_string())
        }
        _ => pyo3::exceptions::PyRuntimeError::new_err(e.to_string()),
    }
}

impl PyStudy {
    fn new(py: Python<'_>, inner: Study) -> PyResult<Self> {
        let points = inner.points().map_err(|e| parameter_error(py, &e))?.len();
        Ok(Self { inner, points })
    }
}

#[pymethods]
impl PyStudy {
    /// A preset study by name.
    #[staticmethod]
    fn preset(py: Python<'_>, name: &str) -> PyResult<Self> {
        let study = Study::preset(name).ok_or_else(|| {
            PyValueError::new_err(format!(
                "no study preset named {name:?}; the presets are {}",
                PRESETS.join(", ")
            ))
        })?;
        Self::new(py, study)
    }

    /// A study file (TOML).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        Self::from_toml(py, &read_text(&path)?)
    }

    /// A study from TOML text.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Self> {
        let study = Study::from_toml(text).map_err(|e| study_error(py, e))?;
        Self::new(py, study)
    }

    /// The study's name (its file's ``study`` tag).
    #[getter]
    fn name(&self) -> &'static str {
        self.inner.name()
    }

    fn __len__(&self) -> usize {
        self.points
    }

    /// Runs point ``index`` alone (GIL released): the row ``run_sweep``
    /// gives at that index, but a step-size study's observed order, which
    /// ``rows_csv`` joins.
    fn run_point(&self, py: Python<'_>, index: usize) -> PyResult<PyStudyRow> {
        if index >= self.points {
            return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "index: {index} is past the last of the study's {} points",
                self.points
            )));
        }
        let study = &self.inner;
        py.detach(|| run_study_point(study, index))
            .map(|row| PyStudyRow { row })
            .map_err(|e| study_error(py, e))
    }

    /// The CSV the CLI writes (``asv-fixed-time sweep``) for these rows, in
    /// the order given.
    /// A row whose inputs or outputs do not have this study's columns (a
    /// row of another study) is a ``ValueError`` naming it.
    fn rows_csv(&self, rows: Vec<PyRef<'_, PyStudyRow>>) -> PyResult<String> {
        let (inputs, extras) = (self.inner.input_names(), self.inner.extra_names());
        for (i, r) in rows.iter().enumerate() {
            if r.row.inputs.len() != inputs.len() || r.row.extra.len() != extras.len() {
                return Err(PyValueError::new_err(format!(
                    "rows[{i}]: {} inputs and {} outputs, but study {} has columns {inputs:?} and {extras:?}",
                    r.row.inputs.len(),
                    r.row.extra.len(),
                    self.inner.name()
                )));
            }
        }
        let mut rows: Vec<Row> = rows.iter().map(|r| r.row.clone()).collect();
        join_rows(&self.inner, &mut rows);
        Ok(rows_csv(&self.inner, &rows))
    }

    /// The study as a dict (its file's keys), which ``Study.from_dict`` reads
    /// back; studies pickle through it (to travel to a cluster's workers).
    fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner)
    }

    /// A study from its ``as_dict()``, validated like a file.
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let study: Study = pythonize::depythonize(d.as_any())
            .map_err(|e| pyo3::exceptions::PyTypeError::new_err(format!("Study: {e}")))?;
        study.validate().map_err(|e| parameter_error(py, &e))?;
        Self::new(py, study)
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyAny>,))> {
        let restore = slf.get_type().getattr("from_dict")?;
        Ok((restore, (slf.get().as_dict(slf.py())?,)))
    }

    /// The column names of the study's inputs and its own outputs.
    fn column_names(&self) -> (Vec<&'static str>, Vec<&'static str>) {
        (
            self.inner.input_names().to_vec(),
            self.inner.extra_names().to_vec(),
        )
    }
}

/// Runs every point of a study (a ``Study`` or a preset name) in parallel
/// on the machine's cores, GIL released, and returns the rows in point order.
#[pyfunction]
pub fn run_sweep(py: Python<'_>, study: &Bound<'_, PyAny>) -> PyResult<Vec<PyStudyRow>> {
    let study: PyStudy = match study.extract::<String>() {
        Ok(name) => PyStudy::preset(py, &name)?,
        Err(_) => study
            .cast::<PyStudy>()
            .map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err("study: expected a Study or a preset name")
            })?
            .get()
            .clone(),
    };
    let inner = &study.inner;
    py.detach(|| run_study(inner, &|| {}))
        .map(|rows| rows.into_iter().map(|row| PyStudyRow { row }).collect())
        .map_err(|e| study_error(py, e))
}

/// What one run of a study measured. ``as_dict()`` gives every field;
/// rows pickle (to travel between processes).
#[pyclass(name = "StudyRow", module = "asv_fixed_time", frozen)]
#[derive(Clone)]
pub struct PyStudyRow {
    row: Row,
}

#[pymethods]
impl PyStudyRow {
    /// The fields: index, law, inputs, step, settling (per level 1e-1,
    /// 1e-2, 1e-3 of max(‖η_e‖∞, ‖σ_e‖∞)), surface_time, peak_tau,
    /// chattering_ratio, bound, bound_held, diverged_at, extra, integrator,
    /// steps, rejected_steps. Times not reached are None.
    fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let r = &self.row;
        let d = PyDict::new(py);
        d.set_item("index", r.index)?;
        d.set_item("law", &r.law)?;
        d.set_item("inputs", r.inputs.clone())?;
        d.set_item("step", r.step)?;
        d.set_item("settling", PyList::new(py, r.settling)?)?;
        d.set_item("surface_time", r.surface_time)?;
        d.set_item("peak_tau", r.peak_tau)?;
        d.set_item("chattering_ratio", r.chattering_ratio)?;
        d.set_item("bound", r.bound)?;
        d.set_item("bound_held", r.bound_held)?;
        d.set_item("diverged_at", r.diverged_at)?;
        d.set_item("extra", r.extra.clone())?;
        d.set_item("integrator", r.integrator.name())?;
        d.set_item("steps", r.steps)?;
        d.set_item("rejected_steps", r.rejected_steps)?;
        Ok(d)
    }

    /// A row from its ``as_dict()`` (what unpickling calls).
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let get = |k: &str| -> PyResult<Bound<'_, PyAny>> {
            d.get_item(k)?
                .ok_or_else(|| PyValueError::new_err(format!("StudyRow: missing `{k}`")))
        };
        let integrator: String = get("integrator")?.extract()?;
        let integrator = [Integrator::Rk4, Integrator::Dopri5, Integrator::Sampled]
            .into_iter()
            .find(|i| i.name() == integrator)
            .ok_or_else(|| {
                PyValueError::new_err(format!("StudyRow: unknown integrator {integrator:?}"))
            })?;
        let settling: Vec<Option<f64>> = get("settling")?.extract()?;
        Ok(Self {
            row: Row {
                index: get("index")?.extract()?,
                law: get("law")?.extract()?,
                inputs: get("inputs")?.extract()?,
                step: get("step")?.extract()?,
                settling: settling.try_into().map_err(|_| {
                    PyValueError::new_err("StudyRow: `settling` must have 3 entries")
                })?,
                surface_time: get("surface_time")?.extract()?,
                peak_tau: get("peak_tau")?.extract()?,
                chattering_ratio: get("chattering_ratio")?.extract()?,
                bound: get("bound")?.extract()?,
                bound_held: get("bound_held")?.extract()?,
                diverged_at: get("diverged_at")?.extract()?,
                extra: get("extra")?.extract()?,
                integrator,
                steps: get("steps")?.extract()?,
                rejected_steps: get("rejected_steps")?.extract()?,
            },
        })
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyDict>,))> {
        let restore = slf.get_type().getattr("from_dict")?;
        Ok((restore, (slf.get().as_dict(slf.py())?,)))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        // NaN fields (a diverged run's peak) compare by bits, so that a row
        // equals its own round trip.
        other
            .cast::<PyStudyRow>()
            .is_ok_and(|o| format!("{:?}", o.get().row) == format!("{:?}", self.row))
    }

    fn __repr__(&self) -> String {
        format!("StudyRow({:?})", self.row)
    }
}

/// T₀ of (27), the reaching-time bound of the reaching law (24)–(25) (s).
#[pyfunction]
pub fn reaching_time_bound(reaching: &PyReachingGains) -> f64 {
    t0_of_27(&reaching.inner)
}

/// The observer's fixed-time bound T* after (30)/(38) per axis (errata E9
/// reading) for rate bounds ``kappa`` (Assumption 1: |aᵢωᵢ|; Assumption 2:
/// h₀): a float per axis, or None where the bound is undefined (γᵢ ≤ 1 as in
/// Section 5, or βᵢ ≤ κᵢ).
#[pyfunction]
pub fn observer_time_bound(
    observer: &PyObserverGains,
    kappa: &Bound<'_, PyAny>,
) -> PyResult<Vec<Option<f64>>> {
    let kappa = nalgebra::Vector3::from(floats::<3>("kappa", kappa)?);
    Ok(observer_time_bounds(&observer.inner, &kappa)
        .into_iter()
        .map(|b| b.ok())
        .collect())
}

/// The numerical certificate of Lemma 1's settling time t_f for these
/// gains (the paper gives none, errata E15): a dict with ``bound`` (s), the
/// grid supremum and where it was measured, the decade times and the tail
/// ratio. Takes seconds; the GIL is released.
#[pyfunction]
pub fn lemma1_certificate<'py>(
    py: Python<'py>,
    fixed_time: &PyFixedTimeGains,
) -> PyResult<Bound<'py, PyAny>> {
    let law = FixedTimeLaw::new(fixed_time.inner).map_err(|e| parameter_error(py, &e))?;
    let c = py
        .detach(|| certificate(&law))
        .map_err(|e| simulation_error(py, &e))?;
    let d = PyDict::new(py);
    d.set_item("bound", c.bound)?;
    d.set_item("grid_supremum", c.grid_supremum)?;
    d.set_item("argmax", c.argmax)?;
    d.set_item("decade_times", c.decade_times)?;
    d.set_item("tail_ratio", c.tail_ratio)?;
    d.set_item("tolerance", c.tolerance)?;
    d.set_item("gains", to_python(py, &c.gains)?)?;
    Ok(d.into_any())
}
