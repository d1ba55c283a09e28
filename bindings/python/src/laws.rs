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
    Controller, Ftdo, FtdoIsmc, Ftuo, FtuoIsmc, InertiaModel, Ismc, Measurement, ObserverLawState,
};
use asv_fixed_time::control::{FixedTimeLaw, ReachingLaw};

use crate::batch::{common_len, one_or_many, times, to_py, v3, vectors_array};
use crate::convert::{array1, array2, floats, matrix3, parameter_error, rows, vector3};
use crate::gains::{observer_law, PyFixedTimeGains, PyReachingGains};
use crate::protocol::call_repr;
use crate::reference::PyDesired;
use crate::vessel::PyVessel;
use asv_fixed_time::reference::Desired;
use pyo3::types::{PyDict, PyTuple};

/// A law's state as a NumPy array, and back.
pub trait StateArray: Sized {
    /// Its length.
    const LEN: usize;
    /// As a new array.
    fn to_py<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>>;
    /// From an array or sequence named `name`.
    fn from_py(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Self>;
    /// From a row of `LEN` numbers.
    fn from_row(row: &[f64]) -> Self;
    /// As a row of `LEN` numbers.
    fn to_row(&self) -> Vec<f64>;
}

impl StateArray for Vector3<f64> {
    const LEN: usize = 3;
    fn to_py<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self)
    }
    fn from_py(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Self> {
        vector3(name, obj)
    }
    fn from_row(row: &[f64]) -> Self {
        Vector3::from_column_slice(row)
    }
    fn to_row(&self) -> Vec<f64> {
        self.as_slice().to_vec()
    }
}

impl StateArray for ObserverLawState<f64> {
    const LEN: usize = 9;
    fn to_py<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.to_array())
    }
    fn from_py(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(ObserverLawState::from_array(&floats::<9>(name, obj)?))
    }
    fn from_row(row: &[f64]) -> Self {
        let mut a = [0.0; 9];
        a.copy_from_slice(row);
        ObserverLawState::from_array(&a)
    }
    fn to_row(&self) -> Vec<f64> {
        self.to_array().to_vec()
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

/// The desired state(s) of a batch: one ``Desired`` or a sequence of them.
fn desired_rows(obj: &Bound<'_, PyAny>) -> PyResult<(Option<usize>, Vec<Desired>)> {
    one_or_many("desired", "Desired", obj, |o| {
        o.cast::<PyDesired>().ok().map(|d| d.get().inner)
    })
}

/// The methods every law shares, on its Rust law `self.inner`. `output`
/// and `derivative` take one sample or a batch along a leading axis: t of
/// shape (n,), the state (n, len), η, ν, τ (n, 3), a sequence of n
/// ``Desired``; arguments without the axis are used for every row.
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

            /// The output map τ = h(t, x_c, y, y_d): shape (3,), or (n, 3) for a batch.
            fn output<'py>(
                &self,
                py: Python<'py>,
                t: &Bound<'py, PyAny>,
                state: &Bound<'py, PyAny>,
                eta: &Bound<'py, PyAny>,
                nu: &Bound<'py, PyAny>,
                desired: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyAny>> {
                const LEN: usize = <$state as StateArray>::LEN;
                let t = times("t", t)?;
                let x = rows::<LEN>("state", state)?;
                let (eta, nu) = (rows::<3>("eta", eta)?, rows::<3>("nu", nu)?);
                let (nd, yd) = desired_rows(desired)?;
                let n = common_len(&[
                    ("t", t.len()),
                    ("state", x.len()),
                    ("eta", eta.len()),
                    ("nu", nu.len()),
                    ("desired", nd),
                ])?;
                let law = &self.inner;
                let out = py.detach(|| {
                    let rows: Vec<[f64; 3]> = (0..n.unwrap_or(1))
                        .map(|k| {
                            let y = Measurement {
                                eta: v3(&eta, k),
                                nu: v3(&nu, k),
                            };
                            let xk = <$state>::from_row(&x.row(k));
                            law.output(t.row(k)[0], &xk, &y, &yd[if nd.is_some() { k } else { 0 }])
                                .into()
                        })
                        .collect();
                    vectors_array(n, &rows)
                });
                Ok(to_py(py, out))
            }

            /// The state derivative ẋ_c = f(t, x_c, y, y_d, τ): shape (len,), or (n, len).
            #[allow(clippy::too_many_arguments)]
            fn derivative<'py>(
                &self,
                py: Python<'py>,
                t: &Bound<'py, PyAny>,
                state: &Bound<'py, PyAny>,
                eta: &Bound<'py, PyAny>,
                nu: &Bound<'py, PyAny>,
                desired: &Bound<'py, PyAny>,
                tau: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyAny>> {
                const LEN: usize = <$state as StateArray>::LEN;
                let t = times("t", t)?;
                let x = rows::<LEN>("state", state)?;
                let (eta, nu, tau) = (
                    rows::<3>("eta", eta)?,
                    rows::<3>("nu", nu)?,
                    rows::<3>("tau", tau)?,
                );
                let (nd, yd) = desired_rows(desired)?;
                let n = common_len(&[
                    ("t", t.len()),
                    ("state", x.len()),
                    ("eta", eta.len()),
                    ("nu", nu.len()),
                    ("desired", nd),
                    ("tau", tau.len()),
                ])?;
                let law = &self.inner;
                let out = py.detach(|| {
                    let rows: Vec<[f64; LEN]> = (0..n.unwrap_or(1))
                        .map(|k| {
                            let y = Measurement {
                                eta: v3(&eta, k),
                                nu: v3(&nu, k),
                            };
                            let xk = <$state>::from_row(&x.row(k));
                            let dx: $state = law.derivative(
                                t.row(k)[0],
                                &xk,
                                &y,
                                &yd[if nd.is_some() { k } else { 0 }],
                                &v3(&tau, k),
                            );
                            let mut row = [0.0; LEN];
                            row.copy_from_slice(&dx.to_row());
                            row
                        })
                        .collect();
                    vectors_array(n, &rows)
                });
                Ok(to_py(py, out))
            }

            /// The length of the law's state array.
            #[classattr]
            fn state_len() -> usize {
                <$state as StateArray>::LEN
            }

            /// ``Name(…)`` with the arguments it was made from.
            fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
                let args: Vec<Bound<'_, PyAny>> = self.args.bind(py).iter().collect();
                call_repr(
                    stringify!($py_name).trim_start_matches("Py"),
                    &args,
                    &PyDict::new(py),
                )
            }

            /// Pickling and ``copy``: the constructor's arguments.
            fn __getnewargs__<'py>(&self, py: Python<'py>) -> Bound<'py, PyTuple> {
                self.args.bind(py).clone()
            }
        }
    };
}

/// The ISMC of eq. (24) (Theorem 1): the sliding surface (22) with u_n of
/// Lemma 1 (23) and the reaching law (24)–(25), on the model ``model``.
/// State: z of (22), shape (3,).
#[pyclass(name = "Ismc", module = "asv_fixed_time", frozen)]
pub struct PyIsmc {
    pub inner: Ismc,
    /// The constructor's arguments (for ``repr`` and pickling).
    args: Py<PyTuple>,
}

#[pymethods]
impl PyIsmc {
    #[new]
    fn new(
        py: Python<'_>,
        model: &Bound<'_, PyVessel>,
        fixed_time: &Bound<'_, PyFixedTimeGains>,
        reaching: &Bound<'_, PyReachingGains>,
    ) -> PyResult<Self> {
        let (f, r) = laws(py, fixed_time.get(), reaching.get())?;
        Ok(Self {
            inner: Ismc::new(model.get().inner, f, r),
            args: PyTuple::new(py, [model.as_any(), fixed_time.as_any(), reaching.as_any()])?
                .unbind(),
        })
    }
}
dynamic_system!(PyIsmc, Vector3<f64>);

/// FTDO-ISMC, eqs. (29)–(31) (Theorem 2): the ISMC on ``model`` with the
/// fixed-time disturbance observer (29) in ``observer`` (``ObserverGains`` or
/// ``UniformObserverGains``). State: [z, χ, d̂], shape (9,).
#[pyclass(name = "FtdoIsmc", module = "asv_fixed_time", frozen)]
pub struct PyFtdoIsmc {
    pub inner: FtdoIsmc,
    /// The constructor's arguments (for ``repr`` and pickling).
    args: Py<PyTuple>,
}

#[pymethods]
impl PyFtdoIsmc {
    #[new]
    fn new(
        py: Python<'_>,
        model: &Bound<'_, PyVessel>,
        fixed_time: &Bound<'_, PyFixedTimeGains>,
        reaching: &Bound<'_, PyReachingGains>,
        observer: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let args = PyTuple::new(
            py,
            [
                model.as_any(),
                fixed_time.as_any(),
                reaching.as_any(),
                observer,
            ],
        )?;
        let (f, r) = laws(py, fixed_time.get(), reaching.get())?;
        let observer =
            Ftdo::with_law(observer_law(observer)?).map_err(|e| parameter_error(py, &e))?;
        Ok(Self {
            inner: FtdoIsmc::new(Ismc::new(model.get().inner, f, r), observer),
            args: args.unbind(),
        })
    }
}
dynamic_system!(PyFtdoIsmc, ObserverLawState<f64>);

/// What the FTUO-ISMC knows of the plant: its inertia M of (10), nothing
/// else. ``InertiaModel(mass)`` takes a symmetric positive definite float64
/// (3, 3) array; ``InertiaModel.of(vessel)`` takes a vessel's M.
#[pyclass(name = "InertiaModel", module = "asv_fixed_time", frozen)]
#[derive(Clone)]
pub struct PyInertiaModel {
    pub inner: InertiaModel,
    /// The vessel it was taken from (``of``), whose M⁻¹ it keeps; None when
    /// M was given (M⁻¹ then from its Cholesky factor, other bits).
    vessel: Option<PyVessel>,
}

#[pymethods]
impl PyInertiaModel {
    #[new]
    fn new(py: Python<'_>, mass: &Bound<'_, PyAny>) -> PyResult<Self> {
        InertiaModel::new(matrix3("mass", mass)?)
            .map(|inner| Self {
                inner,
                vessel: None,
            })
            .map_err(|e| parameter_error(py, &e))
    }

    /// The inertia of ``vessel`` (its M and M⁻¹ as the vessel computed them).
    #[staticmethod]
    fn of(vessel: &PyVessel) -> Self {
        Self {
            inner: InertiaModel::of(&vessel.inner),
            vessel: Some(vessel.clone()),
        }
    }

    /// M, shape (3, 3).
    fn mass<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        array2(py, &self.inner.mass_matrix_in::<f64>())
    }

    /// ``InertiaModel.of(Vessel(…))`` or ``InertiaModel([[…], […], […]])``:
    /// the call that made it (the two compute M⁻¹ differently).
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        match &self.vessel {
            Some(v) => Ok(format!(
                "InertiaModel.of({})",
                v.clone().into_pyobject(py)?.repr()?
            )),
            None => call_repr(
                "InertiaModel",
                &[self.mass(py).into_any()],
                &PyDict::new(py),
            ),
        }
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyInertiaModel>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
        let (m, n) = (
            self.inner.mass_matrix_in::<f64>(),
            self.inner.mass_matrix_inverse_in::<f64>(),
        );
        let entries: Vec<f64> = m.iter().chain(n.iter()).map(|x| x + 0.0).collect();
        PyTuple::new(py, entries)?.hash()
    }

    /// Pickling and ``copy``: the call that made it, ``of`` or ``InertiaModel``.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let cls = py.get_type::<PyInertiaModel>();
        Ok(match &self.vessel {
            Some(v) => (cls.getattr("of")?, (v.clone(),))
                .into_pyobject(py)?
                .into_any(),
            None => (cls, (self.mass(py),)).into_pyobject(py)?.into_any(),
        })
    }
}

/// FTUO-ISMC, eqs. (36)–(39) with (39) completed (errata E11; Theorem 3):
/// the law knows only the inertia ``inertia`` (an ``InertiaModel``), and its
/// observer (37) in ``observer`` estimates the lumped disturbance Φ of (36).
/// State: [z, e, Φ̂], shape (9,).
#[pyclass(name = "FtuoIsmc", module = "asv_fixed_time", frozen)]
pub struct PyFtuoIsmc {
    pub inner: FtuoIsmc,
    /// The constructor's arguments (for ``repr`` and pickling).
    args: Py<PyTuple>,
}

#[pymethods]
impl PyFtuoIsmc {
    #[new]
    fn new(
        py: Python<'_>,
        inertia: &Bound<'_, PyAny>,
        fixed_time: &Bound<'_, PyFixedTimeGains>,
        reaching: &Bound<'_, PyReachingGains>,
        observer: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let args = PyTuple::new(
            py,
            [inertia, fixed_time.as_any(), reaching.as_any(), observer],
        )?;
        let (fixed_time, reaching) = (fixed_time.get(), reaching.get());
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
            args: args.unbind(),
        })
    }
}
dynamic_system!(PyFtuoIsmc, ObserverLawState<f64>);
