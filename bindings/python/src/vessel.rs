//! `Vessel`: the CyberShip II model of Section 3, M (10), C(ν) (11), D(ν)
//! (12), the plant (6)–(7) and its Jacobians, on NumPy arrays. The maps of ν
//! (and of η, τ, d) take one vector, shape (3,), or a batch, shape (n, 3),
//! evaluated in one call with the GIL released ([`crate::batch`]).

use pyo3::prelude::*;
use pyo3::types::PyDict;

use asv_fixed_time::vessel::{Vessel, VesselParams};

use crate::batch::{common_len, matrices_array, to_py, v3, vectors_array};
use crate::convert::{array2, from_kwargs, parameter_error, rows, to_python, Rows};
use crate::protocol::{call_repr, dict_hash, new_args};
use numpy::ndarray::{ArrayD, IxDyn};

/// `f` over one ν or a batch of them, the GIL released, its values packed
/// into an array by `pack` there too: the batch size and the array.
fn map_nu<R>(
    py: Python<'_>,
    nu: &Bound<'_, PyAny>,
    f: impl Fn(&nalgebra::Vector3<f64>) -> R + Sync,
    pack: impl Fn(Option<usize>, &[R]) -> ArrayD<f64> + Sync,
) -> PyResult<(Option<usize>, ArrayD<f64>)> {
    let nu = rows::<3>("nu", nu)?;
    let n = nu.len();
    let out = py.detach(|| {
        let values: Vec<R> = (0..n.unwrap_or(1)).map(|k| f(&v3(&nu, k))).collect();
        pack(n, &values)
    });
    Ok((n, out))
}

/// A vector argument that may be omitted (zero then).
fn rows_or_zero(name: &str, obj: Option<&Bound<'_, PyAny>>) -> PyResult<Rows<3>> {
    match obj {
        Some(o) => rows(name, o),
        None => Ok(Rows::One([0.0; 3])),
    }
}

/// The vessel model of Section 3 (CyberShip II by default).
///
/// ``Vessel(**params)`` takes any of the 23 parameters of eqs. (10)–(12) by
/// name (``m``, ``i_z``, ``x_g``, ``x_u_dot``, …, ``n_abs_r_r``; see
/// ``Vessel.cybership2().params()``); those not given keep CyberShip II's
/// values, as in a scenario file's ``[model]`` table. An unknown name is a
/// ``TypeError``; a value outside its domain (m ≤ 0, M not positive
/// definite, a non-finite value) an ``InvalidParameter`` (``ValueError``)
/// naming the field, its value and the rule.
#[pyclass(name = "Vessel", module = "asv_fixed_time", frozen)]
#[derive(Clone)]
pub struct PyVessel {
    pub inner: Vessel,
}

#[pymethods]
impl PyVessel {
    #[new]
    #[pyo3(signature = (**params), text_signature = "(*, m=23.8, i_z=1.76, x_g=0.046, x_u_dot=-2.0, y_v_dot=-10.0, y_r_dot=0.0, n_v_dot=0.0, n_r_dot=-1.0, x_u=-0.72253, x_abs_u_u=-1.32742, x_uuu=-5.86643, y_v=-0.88965, y_abs_v_v=-36.47287, y_abs_r_v=-0.805, y_r=-7.25, y_abs_v_r=-0.845, y_abs_r_r=-3.45, n_v=0.0313, n_abs_v_v=3.95645, n_abs_r_v=0.13, n_r=-1.9, n_abs_v_r=0.08, n_abs_r_r=-0.75)")]
    fn new(py: Python<'_>, params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let p: VesselParams = from_kwargs(py, "Vessel", params)?;
        Vessel::new(p)
            .map(|inner| Self { inner })
            .map_err(|e| parameter_error(py, &e))
    }

    /// CyberShip II, the parameters of the paper's Table (Skjetne et al.).
    #[staticmethod]
    fn cybership2() -> Self {
        Self {
            inner: Vessel::cybership2(),
        }
    }

    /// The 23 parameters as a dict (name → value).
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, self.inner.params())
    }

    /// The inertia matrix M of eq. (10), shape (3, 3).
    fn mass_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        array2(py, &self.inner.mass_matrix())
    }

    /// M⁻¹, shape (3, 3).
    fn mass_matrix_inverse<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        array2(py, &self.inner.mass_matrix_inverse())
    }

    /// The Coriolis–centripetal matrix C(ν) of eq. (11): shape (3, 3), or
    /// (n, 3, 3) for ν of shape (n, 3).
    fn coriolis<'py>(
        &self,
        py: Python<'py>,
        nu: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let vessel = self.inner;
        let (_, out) = map_nu(py, nu, |v| vessel.coriolis(v), matrices_array)?;
        Ok(to_py(py, out))
    }

    /// The damping matrix D(ν) of eq. (12): shape (3, 3), or (n, 3, 3).
    fn damping<'py>(&self, py: Python<'py>, nu: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let vessel = self.inner;
        let (_, out) = map_nu(py, nu, |v| vessel.damping(v), matrices_array)?;
        Ok(to_py(py, out))
    }

    /// The plant (6)–(7) with g(η) = 0: returns (η̇, ν̇), η̇ = R(φ)ν and
    /// ν̇ = M⁻¹(τ − C(ν)ν − D(ν)ν) + R(φ)ᵀd; ``d`` defaults to zero. Each
    /// argument shape (3,) or (n, 3); the results (3,) or (n, 3).
    #[pyo3(signature = (eta, nu, tau, d = None))]
    fn plant_rhs<'py>(
        &self,
        py: Python<'py>,
        eta: &Bound<'py, PyAny>,
        nu: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        d: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let (eta, nu, tau) = (
            rows::<3>("eta", eta)?,
            rows::<3>("nu", nu)?,
            rows::<3>("tau", tau)?,
        );
        let d = rows_or_zero("d", d)?;
        let n = common_len(&[
            ("eta", eta.len()),
            ("nu", nu.len()),
            ("tau", tau.len()),
            ("d", d.len()),
        ])?;
        let vessel = self.inner;
        let (a, b) = py.detach(|| {
            let (a, b): (Vec<[f64; 3]>, Vec<[f64; 3]>) = (0..n.unwrap_or(1))
                .map(|k| {
                    let (e, v) =
                        vessel.plant_rhs(&v3(&eta, k), &v3(&nu, k), &v3(&tau, k), &v3(&d, k));
                    (<[f64; 3]>::from(e), <[f64; 3]>::from(v))
                })
                .unzip();
            (vectors_array(n, &a), vectors_array(n, &b))
        });
        Ok((to_py(py, a), to_py(py, b)))
    }

    /// ∂(η̇, ν̇)/∂(η, ν) of the plant (6)–(7), shape (6, 6) (or (n, 6, 6)),
    /// rows (η̇, ν̇), columns (x, y, φ, u, v, r); ``d`` defaults to zero.
    #[pyo3(signature = (eta, nu, d = None))]
    fn plant_jacobian<'py>(
        &self,
        py: Python<'py>,
        eta: &Bound<'py, PyAny>,
        nu: &Bound<'py, PyAny>,
        d: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (eta, nu, d) = (
            rows::<3>("eta", eta)?,
            rows::<3>("nu", nu)?,
            rows_or_zero("d", d)?,
        );
        let n = common_len(&[("eta", eta.len()), ("nu", nu.len()), ("d", d.len())])?;
        let vessel = self.inner;
        let out = py.detach(|| {
            let m: Vec<_> = (0..n.unwrap_or(1))
                .map(|k| vessel.plant_jacobian(&v3(&eta, k), &v3(&nu, k), &v3(&d, k)))
                .collect();
            matrices_array(n, &m)
        });
        Ok(to_py(py, out))
    }

    /// ∂ν̇/∂τ = M⁻¹, the input Jacobian of eq. (7), shape (3, 3).
    fn input_jacobian<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        array2(py, &self.inner.acceleration_input_jacobian())
    }

    /// ∂(C(ν)ν + D(ν)ν)/∂ν, shape (3, 3) (or (n, 3, 3)).
    fn hydrodynamic_force_jacobian<'py>(
        &self,
        py: Python<'py>,
        nu: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let vessel = self.inner;
        let (_, out) = map_nu(
            py,
            nu,
            |v| vessel.hydrodynamic_force_jacobian(v),
            matrices_array,
        )?;
        Ok(to_py(py, out))
    }

    /// The kinetic energy ½ νᵀMν: a float, or shape (n,) for ν of shape (n, 3).
    fn kinetic_energy<'py>(
        &self,
        py: Python<'py>,
        nu: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let vessel = self.inner;
        let pack = |_: Option<usize>, v: &[f64]| {
            ArrayD::from_shape_vec(IxDyn(&[v.len()]), v.to_vec()).expect("n values")
        };
        let (n, out) = map_nu(py, nu, |v| vessel.kinetic_energy(v), pack)?;
        match n {
            None => Ok(out[[0]].into_pyobject(py)?.into_any()),
            Some(_) => Ok(to_py(py, out)),
        }
    }

    /// The parameters that differ from CyberShip II's, as a dict.
    fn changed<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let cs2 = VesselParams::cybership2().fields();
        for ((name, value), (_, base)) in self.inner.params().fields().iter().zip(cs2.iter()) {
            if value.to_bits() != base.to_bits() {
                d.set_item(name, value)?;
            }
        }
        Ok(d)
    }

    /// ``Vessel(...)`` with the parameters that differ from CyberShip II's
    /// (those not named keep its values), or ``Vessel.cybership2()``.
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let changed = self.changed(py)?;
        if changed.is_empty() {
            return Ok("Vessel.cybership2()".into());
        }
        call_repr("Vessel", &[], &changed)
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyVessel>()
            .is_ok_and(|o| o.get().inner.params() == self.inner.params())
    }

    fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
        dict_hash(&self.params(py)?.cast_into::<PyDict>()?)
    }

    /// Pickling and ``copy``: ``Vessel(**params)``.
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        new_args(py, vec![], self.params(py)?.cast_into::<PyDict>()?)
    }
}
