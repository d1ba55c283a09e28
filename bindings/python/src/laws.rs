//! The three laws of Section 4 as dynamic systems: ISMC (24) (Theorem 1),
//! FTDO-ISMC (29)–(31) (Theorem 2), FTUO-ISMC (36)–(39) (Theorem 3), each
//! with `initial_state`, the output map τ = h(t, x_c, y, y_d) and the state
//! derivative ẋ_c = f(t, x_c, y, y_d, τ).
//!
//! A law's state x_c is a float64 array: z of (22), shape (3,), for the
//! ISMC; [z, χ or e, d̂ or Φ̂], shape (9,), for the observer laws.

use nalgebra::Vector3;
use numpy::PyArray1;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

use asv_fixed_time::control::{
    Controller, ControllerState, Ftdo, FtdoIsmc, Ftuo, FtuoIsmc, InertiaModel, Ismc, Measurement,
};
use asv_fixed_time::control::{FixedTimeLaw, ReachingLaw};

use crate::convert::{array1, array2, floats, matrix3, parameter_error, vector3};
use crate::gains::{observer_law, PyFixedTimeGains, PyReachingGains};
use crate::reference::PyDesired;
use crate::vessel::PyVessel;

/// A law's state as a NumPy array, and back.
pub trait StateArray: Sized {
    /// Its length.
    const LEN: usize;
    /// As a new array.
    fn to_py<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>>;
    /// From an array or sequence named `name`.
    fn from_py(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Self>;
}

impl StateArray for Vector3<f64> {
    const LEN: usize = 3;
    fn to_py<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self)
    }
    fn from_py(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Self> {
        vector3(name, obj)
    }
}

impl StateArray for ControllerState<f64> {
    const LEN: usize = 9;
    fn to_py<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.to_array())
    }
    fn from_py(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(ControllerState::from_array(&floats::<9>(name, obj)?))
    }
}

fn measurement(eta: &Bound<'_, PyAny>, nu: &Bound<'_, PyAny>) -> PyResult<Measurement> {
    Ok(Measurement {
        eta: vector3("eta", eta)?,
        nu: vector3("nu", nu)?,
    })
}

fn laws(
    py: Python<'_>,
    fixed_time: &PyFixedTimeGains,
    reaching: &PyReachingGains,
) -> PyResult<(FixedTimeLaw, ReachingLaw)> {
    let f = FixedTimeLaw::new(fixed_time.inner).map_err(|e| parameter_error(py, &e))?;
    let r = ReachingLaw::new(reaching.inner).map_err(|e| parameter_error(py, &e))?;
    Ok((f, r))
}

/// The methods every law shares, on its Rust law `self.inner`.
macro_rules! dynamic_system {
    ($py_name:ident, $state:ty) => {
        #[pymethods]
        impl $py_name {
            /// x_c(0) from the first measurement and desired state: z(0) = 0 (22),
            /// χ(0) or e(0) = σ_e(0) and d̂(0) or Φ̂(0) = 0 ((29), (37)).
            fn initial_state<'py>(
                &self,
                py: Python<'py>,
                eta: &Bound<'py, PyAny>,
                nu: &Bound<'py, PyAny>,
                desired: &PyDesired,
            ) -> PyResult<Bound<'py, PyArray1<f64>>> {
                let x: $state = self
                    .inner
                    .initial_state(&measurement(eta, nu)?, &desired.inner);
                Ok(x.to_py(py))
            }

            /// The output map τ = h(t, x_c, y, y_d).
            fn output<'py>(
                &self,
                py: Python<'py>,
                t: f64,
                state: &Bound<'py, PyAny>,
                eta: &Bound<'py, PyAny>,
                nu: &Bound<'py, PyAny>,
                desired: &PyDesired,
            ) -> PyResult<Bound<'py, PyArray1<f64>>> {
                let x = <$state>::from_py("state", state)?;
                let tau = self
                    .inner
                    .output(t, &x, &measurement(eta, nu)?, &desired.inner);
                Ok(array1(py, &tau))
            }

            /// The state derivative ẋ_c = f(t, x_c, y, y_d, τ).
            #[allow(clippy::too_many_arguments)]
            fn derivative<'py>(
                &self,
                py: Python<'py>,
                t: f64,
                state: &Bound<'py, PyAny>,
                eta: &Bound<'py, PyAny>,
                nu: &Bound<'py, PyAny>,
                desired: &PyDesired,
                tau: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyArray1<f64>>> {
                let x = <$state>::from_py("state", state)?;
                let tau = vector3("tau", tau)?;
                let y = measurement(eta, nu)?;
                let dx: $state = self.inner.derivative(t, &x, &y, &desired.inner, &tau);
                Ok(dx.to_py(py))
            }

            /// The length of the law's state array.
            #[classattr]
            fn state_len() -> usize {
                <$state as StateArray>::LEN
            }
        }
    };
}

/// The ISMC of eq. (24) (Theorem 1): the sliding surface (22) with u_n of
/// Lemma 1 (23) and the reaching law (24)–(25), on the model ``model``.
/// State: z of (22), shape (3,).
#[pyclass(name = "Ismc", module = "asv_fixed_time", frozen)]
#[derive(Clone)]
pub struct PyIsmc {
    pub inner: Ismc,
}

#[pymethods]
impl PyIsmc {
    #[new]
    fn new(
        py: Python<'_>,
        model: &PyVessel,
        fixed_time: &PyFixedTimeGains,
        reaching: &PyReachingGains,
    ) -> PyResult<Self> {
        let (f, r) = laws(py, fixed_time, reaching)?;
        Ok(Self {
            inner: Ismc::new(model.inner, f, r),
        })
    }
}
dynamic_system!(PyIsmc, Vector3<f64>);

/// FTDO-ISMC, eqs. (29)–(31) (Theorem 2): the ISMC on ``model`` with the
/// fixed-time disturbance observer (29) in ``observer`` (``ObserverGains`` or
/// ``UniformObserverGains``). State: [z, χ, d̂], shape (9,).
#[pyclass(name = "FtdoIsmc", module = "asv_fixed_time", frozen)]
#[derive(Clone)]
pub struct PyFtdoIsmc {
    pub inner: FtdoIsmc,
}

#[pymethods]
impl PyFtdoIsmc {
    #[new]
    fn new(
        py: Python<'_>,
        model: &PyVessel,
        fixed_time: &PyFixedTimeGains,
        reaching: &PyReachingGains,
        observer: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let (f, r) = laws(py, fixed_time, reaching)?;
        let observer =
            Ftdo::with_law(observer_law(observer)?).map_err(|e| parameter_error(py, &e))?;
        Ok(Self {
            inner: FtdoIsmc::new(Ismc::new(model.inner, f, r), observer),
        })
    }
}
dynamic_system!(PyFtdoIsmc, ControllerState<f64>);

/// What the FTUO-ISMC knows of the plant: its inertia M of (10), nothing
/// else. ``InertiaModel(mass)`` takes a symmetric positive definite float64
/// (3, 3) array; ``InertiaModel.of(vessel)`` takes a vessel's M.
#[pyclass(name = "InertiaModel", module = "asv_fixed_time", frozen)]
#[derive(Clone)]
pub struct PyInertiaModel {
    pub inner: InertiaModel,
}

#[pymethods]
impl PyInertiaModel {
    #[new]
    fn new(py: Python<'_>, mass: &Bound<'_, PyAny>) -> PyResult<Self> {
        InertiaModel::new(matrix3("mass", mass)?)
            .map(|inner| Self { inner })
            .map_err(|e| parameter_error(py, &e))
    }

    /// The inertia of ``vessel``.
    #[staticmethod]
    fn of(vessel: &PyVessel) -> Self {
        Self {
            inner: InertiaModel::of(&vessel.inner),
        }
    }

    /// M, shape (3, 3).
    fn mass<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        array2(py, &self.inner.mass::<f64>())
    }
}

/// FTUO-ISMC, eqs. (36)–(39) with (39) completed (errata E11; Theorem 3):
/// the law knows only the inertia ``inertia`` (an ``InertiaModel``), and its
/// observer (37) in ``observer`` estimates the lumped disturbance Φ of (36).
/// State: [z, e, Φ̂], shape (9,).
#[pyclass(name = "FtuoIsmc", module = "asv_fixed_time", frozen)]
#[derive(Clone)]
pub struct PyFtuoIsmc {
    pub inner: FtuoIsmc,
}

#[pymethods]
impl PyFtuoIsmc {
    #[new]
    fn new(
        py: Python<'_>,
        inertia: &Bound<'_, PyAny>,
        fixed_time: &PyFixedTimeGains,
        reaching: &PyReachingGains,
        observer: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let inertia = inertia.cast::<PyInertiaModel>().map_err(|_| {
            PyTypeError::new_err(
                "inertia: FtuoIsmc knows only the inertia M (Theorem 3); pass \
                 InertiaModel.of(vessel) or InertiaModel(mass)",
            )
        })?;
        let (f, r) = laws(py, fixed_time, reaching)?;
        let observer = Ftuo::with_law(inertia.get().inner, observer_law(observer)?)
            .map_err(|e| parameter_error(py, &e))?;
        Ok(Self {
            inner: FtuoIsmc::new(f, r, observer),
        })
    }
}
dynamic_system!(PyFtuoIsmc, ControllerState<f64>);
