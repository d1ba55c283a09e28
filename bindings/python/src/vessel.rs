//! `Vessel`: the CyberShip II model of Section 3, M (10), C(ν) (11), D(ν)
//! (12), the plant (6)–(7) and its Jacobians, on NumPy arrays.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use asv_fixed_time::vessel::{Vessel, VesselParams};

use crate::convert::{array1, array2, from_kwargs, parameter_error, to_python, vector3};

/// (η̇, ν̇) as two arrays of shape (3,).
type Rates<'py> = (
    Bound<'py, numpy::PyArray1<f64>>,
    Bound<'py, numpy::PyArray1<f64>>,
);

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
    #[pyo3(signature = (**params))]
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

    /// The Coriolis–centripetal matrix C(ν) of eq. (11), shape (3, 3).
    fn coriolis<'py>(
        &self,
        py: Python<'py>,
        nu: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        Ok(array2(py, &self.inner.coriolis(&vector3("nu", nu)?)))
    }

    /// The damping matrix D(ν) of eq. (12), shape (3, 3).
    fn damping<'py>(
        &self,
        py: Python<'py>,
        nu: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        Ok(array2(py, &self.inner.damping(&vector3("nu", nu)?)))
    }

    /// The plant (6)–(7) with g(η) = 0: returns (η̇, ν̇), η̇ = R(φ)ν and
    /// ν̇ = M⁻¹(τ − C(ν)ν − D(ν)ν) + R(φ)ᵀd; ``d`` defaults to zero.
    #[pyo3(signature = (eta, nu, tau, d = None))]
    fn plant_rhs<'py>(
        &self,
        py: Python<'py>,
        eta: &Bound<'py, PyAny>,
        nu: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        d: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Rates<'py>> {
        let d = match d {
            Some(d) => vector3("d", d)?,
            None => nalgebra::Vector3::zeros(),
        };
        let (eta_dot, nu_dot) = self.inner.plant_rhs(
            &vector3("eta", eta)?,
            &vector3("nu", nu)?,
            &vector3("tau", tau)?,
            &d,
        );
        Ok((array1(py, &eta_dot), array1(py, &nu_dot)))
    }

    /// ∂(η̇, ν̇)/∂(η, ν) of the plant (6)–(7), shape (6, 6), rows (η̇, ν̇),
    /// columns (x, y, φ, u, v, r); ``d`` defaults to zero.
    #[pyo3(signature = (eta, nu, d = None))]
    fn plant_jacobian<'py>(
        &self,
        py: Python<'py>,
        eta: &Bound<'py, PyAny>,
        nu: &Bound<'py, PyAny>,
        d: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let d = match d {
            Some(d) => vector3("d", d)?,
            None => nalgebra::Vector3::zeros(),
        };
        let j = self
            .inner
            .plant_jacobian(&vector3("eta", eta)?, &vector3("nu", nu)?, &d);
        Ok(array2(py, &j))
    }

    /// ∂ν̇/∂τ = M⁻¹, the input Jacobian of eq. (7), shape (3, 3).
    fn input_jacobian<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        array2(py, &self.inner.acceleration_input_jacobian())
    }

    /// ∂(C(ν)ν + D(ν)ν)/∂ν, shape (3, 3).
    fn hydrodynamic_force_jacobian<'py>(
        &self,
        py: Python<'py>,
        nu: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        Ok(array2(
            py,
            &self.inner.hydrodynamic_force_jacobian(&vector3("nu", nu)?),
        ))
    }

    /// The kinetic energy ½ νᵀMν.
    fn kinetic_energy(&self, nu: &Bound<'_, PyAny>) -> PyResult<f64> {
        Ok(self.inner.kinetic_energy(&vector3("nu", nu)?))
    }

    fn __repr__(&self) -> String {
        let p = self.inner.params();
        if *p == VesselParams::cybership2() {
            "Vessel.cybership2()".into()
        } else {
            format!("Vessel(m={}, i_z={}, …)", p.m, p.i_z)
        }
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyVessel>()
            .is_ok_and(|o| o.get().inner.params() == self.inner.params())
    }
}
