//! The `Trace` of a closed-loop run of (6)–(7), (13)–(14) and the law's
//! state, as NumPy arrays with the report's metrics: column getters, a dict
//! (and a pandas DataFrame) of every column, and pickling.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use asv_fixed_time::analysis::metrics::measure;
use asv_fixed_time::control::{EstimateKind, PackedState};
use asv_fixed_time::sim::{Sample, SimConfig, Trace};
use nalgebra::Vector3;

use crate::convert::{rows3, to_python};

/// A recorded run: samples every ``record_interval`` (10 ms in Section 5),
/// each a row of the arrays below, shape (n,) for ``t`` and (n, 3) for the rest.
#[pyclass(name = "Trace", module = "asv_fixed_time", frozen)]
pub struct PyTrace {
    pub trace: Trace,
    pub beta: Option<[f64; 3]>,
}

/// A getter for one (n, 3) column group of the samples.
macro_rules! columns {
    ($($name:ident => $field:ident, $doc:literal;)*) => {
        #[pymethods]
        impl PyTrace {
            $(
                #[doc = $doc]
                #[getter]
                fn $name<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
                    rows3(py, self.trace.samples.iter().map(|s| s.$field.into()))
                }
            )*
        }
    };
}

columns! {
    eta => eta, "η = [x, y, φ] (6).";
    nu => nu, "ν = [u, v, r] (7).";
    eta_d => eta_d, "η_d of (13).";
    nu_d => nu_d, "ν_d of (14).";
    eta_e => eta_e, "η_e = η − η_d (20).";
    sigma_e => sigma_e, "σ_e = σ − σ_d (15), (20).";
    s => s, "The sliding surface s of (22).";
    s_dot => s_dot, "ṡ.";
    tau => tau, "τ at the sample instant.";
    disturbance => disturbance, "d(t) of (7).";
    lumped_disturbance => lumped_disturbance, "Φ of (36).";
}

#[pymethods]
impl PyTrace {
    /// Sample times (s), shape (n,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let t: Vec<f64> = self.trace.samples.iter().map(|s| s.t).collect();
        PyArray1::from_vec(py, t)
    }

    /// z of (22), shape (n, 3).
    #[getter]
    fn z<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        rows3(
            py,
            self.trace.samples.iter().map(|s| s.controller.z().into()),
        )
    }

    /// The observer's estimate (d̂ for FTDO-ISMC, Φ̂ for FTUO-ISMC), shape
    /// (n, 3), or None for the ISMC.
    #[getter]
    fn estimate<'py>(&self, py: Python<'py>) -> Option<Bound<'py, numpy::PyArray2<f64>>> {
        self.trace.estimate_kind.map(|_| {
            rows3(
                py,
                self.trace
                    .samples
                    .iter()
                    .map(|s| s.controller.estimate().into()),
            )
        })
    }

    /// What the estimate estimates (d or Φ), shape (n, 3), or None for the ISMC.
    #[getter]
    fn estimated_truth<'py>(&self, py: Python<'py>) -> Option<Bound<'py, numpy::PyArray2<f64>>> {
        let kind = self.trace.estimate_kind?;
        Some(rows3(
            py,
            self.trace.samples.iter().map(|s| {
                // Cannot be None: kind is Some.
                s.estimated_truth(Some(kind)).unwrap_or_default().into()
            }),
        ))
    }

    /// τ at every RK4 step (not only the samples), shape (steps, 3).
    #[getter]
    fn step_tau<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        rows3(py, self.trace.step_tau.iter().copied())
    }

    /// The law that ran.
    #[getter]
    fn controller(&self) -> &'static str {
        self.trace.controller
    }

    /// The run's settings as a dict.
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.trace.config)
    }

    /// The report's measurements of this run (as in ``summary.json``):
    /// settling times of ‖η_e‖∞ and ‖σ_e‖∞ per level, the surface time
    /// (‖s‖∞ < 1e-3 for good), final errors, peak and total variation of τ,
    /// the chattering ratio, and for observer laws the estimation metrics
    /// and the check of Assumption 1 or 2.
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &measure(&self.trace, self.beta))
    }

    fn __len__(&self) -> usize {
        self.trace.samples.len()
    }
}

/// The laws whose traces a `Scenario` makes (a trace keeps the name as a
/// `&'static str`; unpickling maps the text back onto these).
const LAW_NAMES: [&str; 5] = [
    "ismc",
    "ftdo-ismc",
    "ftdo-ismc-uniform",
    "ftuo-ismc",
    "ftuo-ismc-uniform",
];

/// The numbers of one sample, in the order `unpack` reads them: t, then
/// η, ν, η_d, ν_d, η_e, σ_e, s, ṡ, τ, d, Φ, Φ̇, ḋ, then x_c (9).
const SAMPLE_LEN: usize = 49;

fn pack(s: &Sample) -> [f64; SAMPLE_LEN] {
    let mut out = [0.0; SAMPLE_LEN];
    out[0] = s.t;
    let groups = [
        s.eta,
        s.nu,
        s.eta_d,
        s.nu_d,
        s.eta_e,
        s.sigma_e,
        s.s,
        s.s_dot,
        s.tau,
        s.disturbance,
        s.lumped_disturbance,
        s.lumped_disturbance_rate,
        s.disturbance_rate,
    ];
    for (g, v) in groups.iter().enumerate() {
        out[1 + 3 * g..4 + 3 * g].copy_from_slice(v.as_slice());
    }
    out[40..].copy_from_slice(&s.controller.to_array());
    out
}

fn unpack(x: &[f64]) -> Sample {
    let g = |k: usize| Vector3::new(x[1 + 3 * k], x[2 + 3 * k], x[3 + 3 * k]);
    let mut c = [0.0; 9];
    c.copy_from_slice(&x[40..49]);
    Sample {
        t: x[0],
        eta: g(0),
        nu: g(1),
        eta_d: g(2),
        nu_d: g(3),
        eta_e: g(4),
        sigma_e: g(5),
        s: g(6),
        s_dot: g(7),
        tau: g(8),
        disturbance: g(9),
        lumped_disturbance: g(10),
        lumped_disturbance_rate: g(11),
        disturbance_rate: g(12),
        controller: PackedState::from_array(&c),
    }
}

#[pymethods]
impl PyTrace {
    /// Every column as a dict of arrays: ``t`` (n,), and (n, 3) each of
    /// ``eta``, ``nu``, ``eta_d``, ``nu_d``, ``eta_e``, ``sigma_e``, ``s``,
    /// ``s_dot``, ``tau``, ``disturbance``, ``lumped_disturbance``, ``z``,
    /// and ``estimate``, ``estimated_truth`` for the observer laws.
    fn to_dict<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(slf.py());
        for name in COLUMNS {
            let value = slf.getattr(name)?;
            if !value.is_none() {
                d.set_item(name, value)?;
            }
        }
        Ok(d)
    }

    /// The columns as a pandas DataFrame (pandas is an optional
    /// dependency: an ``ImportError`` says so if it is missing): ``t`` and,
    /// for each (n, 3) column of ``to_dict``, ``name_1``, ``name_2``, ``name_3``.
    fn to_pandas<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let pandas = py.import("pandas").map_err(|e| {
            pyo3::exceptions::PyImportError::new_err(format!(
                "Trace.to_pandas needs pandas (pip install pandas): {e}"
            ))
        })?;
        let flat = PyDict::new(py);
        for (name, value) in Self::to_dict(slf)?.iter() {
            let name: String = name.extract()?;
            if name == "t" {
                flat.set_item("t", value)?;
                continue;
            }
            for i in 0..3 {
                let column = value.get_item((pyo3::types::PySlice::full(py), i))?;
                flat.set_item(format!("{name}_{}", i + 1), column)?;
            }
        }
        pandas.call_method1("DataFrame", (flat,))
    }

    /// Pickling and ``copy``: every recorded number, the settings, the law.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let t = &slf.get().trace;
        let state = PyDict::new(py);
        state.set_item("controller", t.controller)?;
        state.set_item(
            "estimate_kind",
            t.estimate_kind.map(|k| match k {
                EstimateKind::Disturbance => "disturbance",
                EstimateKind::LumpedDisturbance => "lumped_disturbance",
            }),
        )?;
        state.set_item("config", to_python(py, &t.config)?)?;
        state.set_item("beta", slf.get().beta.map(|b| b.to_vec()))?;
        let flat: Vec<f64> = t.samples.iter().flat_map(pack).collect();
        let samples = Array2::from_shape_vec((t.samples.len(), SAMPLE_LEN), flat)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        state.set_item("samples", samples.into_pyarray(py))?;
        state.set_item("step_tau", rows3(py, t.step_tau.iter().copied()))?;
        let restore = py.get_type::<PyTrace>().getattr("_from_state")?;
        Ok((restore, (state,)).into_pyobject(py)?.into_any())
    }
}

/// The columns `to_dict` gathers, by getter name.
const COLUMNS: [&str; 15] = [
    "t",
    "eta",
    "nu",
    "eta_d",
    "nu_d",
    "eta_e",
    "sigma_e",
    "s",
    "s_dot",
    "tau",
    "disturbance",
    "lumped_disturbance",
    "z",
    "estimate",
    "estimated_truth",
];

#[pymethods]
impl PyTrace {
    /// Rebuilds a pickled ``Trace`` (the inverse of its ``__reduce__``).
    #[staticmethod]
    fn _from_state(state: &Bound<'_, PyDict>) -> PyResult<PyTrace> {
        from_state(state)
    }
}

fn from_state(state: &Bound<'_, PyDict>) -> PyResult<PyTrace> {
    let item = |k: &str| {
        state
            .get_item(k)?
            .ok_or_else(|| PyValueError::new_err(format!("Trace state: no `{k}`")))
    };
    let name: String = item("controller")?.extract()?;
    let controller = LAW_NAMES
        .iter()
        .find(|n| **n == name)
        .ok_or_else(|| PyValueError::new_err(format!("Trace state: unknown law {name:?}")))?;
    let estimate_kind = match item("estimate_kind")?
        .extract::<Option<String>>()?
        .as_deref()
    {
        None => None,
        Some("disturbance") => Some(EstimateKind::Disturbance),
        Some("lumped_disturbance") => Some(EstimateKind::LumpedDisturbance),
        Some(other) => {
            return Err(PyValueError::new_err(format!(
                "Trace state: unknown estimate kind {other:?}"
            )))
        }
    };
    let config: SimConfig = pythonize::depythonize(&item("config")?)
        .map_err(|e| PyValueError::new_err(format!("Trace state: config: {e}")))?;
    let beta: Option<Vec<f64>> = item("beta")?.extract()?;
    let beta = match beta {
        None => None,
        Some(b) => Some(
            <[f64; 3]>::try_from(b)
                .map_err(|_| PyValueError::new_err("Trace state: beta needs 3 numbers"))?,
        ),
    };
    let samples = item("samples")?;
    let samples = samples.cast::<PyArray2<f64>>()?.readonly();
    let view = samples.as_array();
    if view.ncols() != SAMPLE_LEN {
        return Err(PyValueError::new_err(
            "Trace state: samples of the wrong width",
        ));
    }
    let samples: Vec<Sample> = view
        .rows()
        .into_iter()
        .map(|r| unpack(&r.to_vec()))
        .collect();
    let step = item("step_tau")?;
    let step = step.cast::<PyArray2<f64>>()?.readonly();
    if step.as_array().ncols() != 3 {
        return Err(PyValueError::new_err(
            "Trace state: step_tau of the wrong width",
        ));
    }
    let step_tau = step
        .as_array()
        .rows()
        .into_iter()
        .map(|r| [r[0], r[1], r[2]])
        .collect();
    Ok(PyTrace {
        trace: Trace {
            controller,
            estimate_kind,
            config,
            samples,
            step_tau,
        },
        beta,
    })
}
