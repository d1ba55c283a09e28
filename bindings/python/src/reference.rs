//! The desired trajectory of eqs. (13)–(14): `Desired` (η_d, ν_d, τ_d and
//! Θ_d of (19)), the periodic thrust τ_d(t) of Section 5, and the
//! `ReferenceModel` a user's loop advances sample by sample.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use asv_fixed_time::reference::{Desired, PeriodicThrust, ReferenceModel, ReferenceModelSpec};

use crate::convert::{array1, array2, from_kwargs, parameter_error, to_python, vector3};
use crate::protocol::{call_repr, dict_hash, new_args};
use crate::vessel::PyVessel;

/// What the desired trajectory lets a law know at one instant: η_d, ν_d,
/// the thrust τ_d driving them and Θ_d of (19) (σ̇_d = R(φ_d)M⁻¹τ_d + Θ_d).
///
/// ``Desired.of_model(model, eta, nu, thrust)`` computes Θ_d from the
/// reference model ``model``; ``Desired(eta, nu, thrust, theta)`` takes a
/// Θ_d computed elsewhere. R(φ_d) is always computed from η_d.
#[pyclass(name = "Desired", module = "asv_fixed_time", frozen)]
#[derive(Clone)]
pub struct PyDesired {
    pub inner: Desired,
}

#[pymethods]
impl PyDesired {
    #[new]
    fn new(
        eta: &Bound<'_, PyAny>,
        nu: &Bound<'_, PyAny>,
        thrust: &Bound<'_, PyAny>,
        theta: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        Ok(Self {
            inner: Desired::from_parts(
                vector3("eta", eta)?,
                vector3("nu", nu)?,
                vector3("thrust", thrust)?,
                vector3("theta", theta)?,
            ),
        })
    }

    /// The desired state of the reference model ``model`` at (η_d, ν_d) under τ_d.
    #[staticmethod]
    fn of_model(
        model: &PyVessel,
        eta: &Bound<'_, PyAny>,
        nu: &Bound<'_, PyAny>,
        thrust: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        Ok(Self {
            inner: Desired::of_model(
                &model.inner,
                vector3("eta", eta)?,
                vector3("nu", nu)?,
                vector3("thrust", thrust)?,
            ),
        })
    }

    /// η_d = [x_d, y_d, φ_d].
    #[getter]
    fn eta<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        array1(py, &self.inner.eta())
    }

    /// ν_d = [u_d, v_d, r_d].
    #[getter]
    fn nu<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        array1(py, &self.inner.nu())
    }

    /// τ_d.
    #[getter]
    fn thrust<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        array1(py, &self.inner.thrust())
    }

    /// Θ_d of (19).
    #[getter]
    fn theta<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        array1(py, &self.inner.theta())
    }

    /// R(φ_d) of (8), shape (3, 3).
    #[getter]
    fn rotation<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        array2(py, self.inner.rotation())
    }

    /// ``Desired(eta=[…], nu=[…], thrust=[…], theta=[…])``, every number in
    /// full: the call that makes an equal object.
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        call_repr("Desired", &[], &self.parts(py)?)
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyDesired>().is_ok_and(|o| {
            let (a, b) = (&o.get().inner, &self.inner);
            a.eta() == b.eta()
                && a.nu() == b.nu()
                && a.thrust() == b.thrust()
                && a.theta() == b.theta()
        })
    }

    fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
        dict_hash(&self.parts(py)?)
    }

    /// Pickling and ``copy``: ``Desired(eta, nu, thrust, theta)``.
    fn __getnewargs_ex__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        new_args(py, vec![], self.parts(py)?)
    }
}

impl PyDesired {
    /// The four vectors by the constructor's names, as lists.
    fn parts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let i = &self.inner;
        for (k, v) in [
            ("eta", i.eta()),
            ("nu", i.nu()),
            ("thrust", i.thrust()),
            ("theta", i.theta()),
        ] {
            d.set_item(k, v.as_slice().to_vec())?;
        }
        Ok(d)
    }
}

/// The desired thrust of Section 5, τ_d(t) = [surge, sway·cos²(ωt),
/// yaw·sin²(ωt)]; ``PeriodicThrust()`` is the paper's (``surge``, ``sway``,
/// ``yaw``, ``angular_frequency`` by keyword override it).
#[pyclass(name = "PeriodicThrust", module = "asv_fixed_time", frozen)]
#[derive(Clone)]
pub struct PyPeriodicThrust {
    pub inner: PeriodicThrust,
}

#[pymethods]
impl PyPeriodicThrust {
    #[new]
    #[pyo3(signature = (**thrust), text_signature = "(*, surge=5.0, sway=2.0, yaw=1.0, angular_frequency=0.3141592653589793)")]
    fn new(py: Python<'_>, thrust: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        // The paper's values, overridden by the keywords given.
        let merged = to_python(py, &PeriodicThrust::paper())?.cast_into::<PyDict>()?;
        if let Some(t) = thrust {
            merged.update(t.as_mapping())?;
        }
        let inner: PeriodicThrust = from_kwargs(py, "PeriodicThrust", Some(&merged))?;
        inner.validate().map_err(|e| parameter_error(py, &e))?;
        Ok(Self { inner })
    }

    /// The parameters as a dict.
    fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner)
    }

    /// ``PeriodicThrust(surge=…, sway=…, yaw=…, angular_frequency=…)``.
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        call_repr(
            "PeriodicThrust",
            &[],
            &self.as_dict(py)?.cast_into::<PyDict>()?,
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyPeriodicThrust>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
        dict_hash(&self.as_dict(py)?.cast_into::<PyDict>()?)
    }

    /// Pickling and ``copy``: ``PeriodicThrust(**as_dict())``.
    fn __getnewargs_ex__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        new_args(py, vec![], self.as_dict(py)?.cast_into::<PyDict>()?)
    }
}

/// The desired trajectory (13)–(14) for a user's loop: the reference model
/// ``model`` driven by ``thrust`` (default: the paper's) with no
/// disturbance, from (η_d, ν_d) at ``t0``, by classical RK4 in sub-steps of
/// at most ``max_step`` (1e-3 s in Section 5).
///
/// It pickles and copies at its current time and state: the copy goes on
/// as the original would, bit for bit.
#[pyclass(name = "ReferenceModel", module = "asv_fixed_time")]
pub struct PyReferenceModel {
    inner: ReferenceModel<PeriodicThrust>,
    /// What it was made with (the current time and state are `inner`'s).
    model: PyVessel,
    thrust: PeriodicThrust,
    max_step: f64,
}

#[pymethods]
impl PyReferenceModel {
    #[new]
    #[pyo3(signature = (model, eta_d, nu_d, thrust = None, t0 = 0.0, max_step = 1e-3))]
    fn new(
        py: Python<'_>,
        model: &PyVessel,
        eta_d: &Bound<'_, PyAny>,
        nu_d: &Bound<'_, PyAny>,
        thrust: Option<&PyPeriodicThrust>,
        t0: f64,
        max_step: f64,
    ) -> PyResult<Self> {
        let spec = ReferenceModelSpec {
            model: model.inner,
            thrust: thrust.map_or_else(PeriodicThrust::paper, |t| t.inner),
            t0,
            eta_d: vector3("eta_d", eta_d)?,
            nu_d: vector3("nu_d", nu_d)?,
            max_step,
        };
        let thrust = spec.thrust;
        ReferenceModel::new(spec)
            .map(|inner| Self {
                inner,
                model: model.clone(),
                thrust,
                max_step,
            })
            .map_err(|e| parameter_error(py, &e))
    }

    /// The current time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time()
    }

    /// The desired state now.
    fn desired(&self) -> PyDesired {
        PyDesired {
            inner: self.inner.desired(),
        }
    }

    /// ``ReferenceModel(model, eta_d, nu_d, thrust=…, t0=…, max_step=…)`` at
    /// its current time and state.
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let (args, kwargs) = self.now(py)?;
        call_repr("ReferenceModel", &args, &kwargs)
    }

    /// Pickling and ``copy``: a reference model starting where this one is.
    fn __getnewargs_ex__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let (args, kwargs) = self.now(py)?;
        new_args(py, args, kwargs)
    }

    /// Advances by ``dt`` > 0 and returns the desired state at the new time
    /// (GIL released).
    fn advance(&mut self, py: Python<'_>, dt: f64) -> PyResult<PyDesired> {
        let inner = &mut self.inner;
        py.detach(|| inner.advance(dt))
            .map(|inner| PyDesired { inner })
            .map_err(|e| parameter_error(py, &e))
    }
}

impl PyReferenceModel {
    /// The constructor's arguments that start a model where this one is now.
    #[allow(clippy::type_complexity)]
    fn now<'py>(&self, py: Python<'py>) -> PyResult<(Vec<Bound<'py, PyAny>>, Bound<'py, PyDict>)> {
        let d = self.inner.desired();
        let args = vec![
            self.model.clone().into_pyobject(py)?.into_any(),
            d.eta().as_slice().to_vec().into_pyobject(py)?.into_any(),
            d.nu().as_slice().to_vec().into_pyobject(py)?.into_any(),
        ];
        let kwargs = PyDict::new(py);
        kwargs.set_item(
            "thrust",
            PyPeriodicThrust { inner: self.thrust }.into_pyobject(py)?,
        )?;
        kwargs.set_item("t0", self.inner.time())?;
        kwargs.set_item("max_step", self.max_step)?;
        Ok((args, kwargs))
    }
}
