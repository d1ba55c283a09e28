//! The gains of Section 4 as validated, frozen value objects: Lemma 1 (2)–(3)
//! and (23), the reaching law (24), the observers (29)/(37) and the uniform
//! observer, and the actuator limits.
//!
//! Each is built from keyword arguments named as in the Rust structs and the
//! scenario files; construction validates, so an object that exists holds
//! gains inside their domains.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use asv_fixed_time::control::{
    ActuatorLimits, FixedTimeGains, FixedTimeLaw, ObserverGains, ObserverLaw, ReachingGains,
    ReachingLaw, UniformObserverGains,
};
use asv_fixed_time::error::ParameterError;

use crate::convert::{from_kwargs, parameter_error, to_python};
use crate::protocol::{call_repr, dict_hash, new_args};

/// A frozen pyclass around a serde gain struct: `Name(**kwargs)` validated by
/// `$validate`, `as_dict()`, `repr`, `==`.
macro_rules! gain_class {
    ($py_name:ident, $name:literal, $inner:ty, $validate:expr, $sig:literal, $doc:literal) => {
        #[doc = $doc]
        #[pyclass(name = $name, module = "asv_fixed_time", frozen)]
        #[derive(Clone)]
        pub struct $py_name {
            pub inner: $inner,
        }

        impl $py_name {
            /// Validated, or the library's error as `InvalidParameter`.
            pub fn checked(py: Python<'_>, inner: $inner) -> PyResult<Self> {
                let validate: fn(&$inner) -> Result<(), ParameterError> = $validate;
                validate(&inner).map_err(|e| parameter_error(py, &e))?;
                Ok(Self { inner })
            }
        }

        #[pymethods]
        impl $py_name {
            #[new]
            #[pyo3(signature = (**gains), text_signature = $sig)]
            fn new(py: Python<'_>, gains: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
                Self::checked(py, from_kwargs(py, $name, gains)?)
            }

            /// The gains as a dict, named as the constructor's arguments.
            fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
                to_python(py, &self.inner)
            }

            /// ``Name(key=value, …)``: the call that makes an equal object.
            fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
                call_repr($name, &[], &self.as_dict(py)?.cast_into::<PyDict>()?)
            }

            fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
                other
                    .cast::<$py_name>()
                    .is_ok_and(|o| o.get().inner == self.inner)
            }

            fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
                dict_hash(&self.as_dict(py)?.cast_into::<PyDict>()?)
            }

            /// Pickling and ``copy``: ``Name(**as_dict())``.
            fn __getnewargs_ex__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
                new_args(py, vec![], self.as_dict(py)?.cast_into::<PyDict>()?)
            }
        }
    };
}

gain_class!(
    PyFixedTimeGains,
    "FixedTimeGains",
    FixedTimeGains,
    |g| FixedTimeLaw::new(*g).map(|_| ()),
    "(*, rho, k1, k1_prime, k1_double_prime, k2, k2_prime, k2_double_prime)",
    "Gains of Lemma 1, eqs. (2)–(3) and u_n of (23): ``rho`` ∈ (0, 1), from which (3) \
     computes the exponents, and ``k1``, ``k1_prime``, ``k1_double_prime``, ``k2``, \
     ``k2_prime``, ``k2_double_prime`` > 0. ``FixedTimeGains.uniform(rho, k)`` sets all \
     six to k (Section 5: rho = 0.3, k = 5)."
);

gain_class!(
    PyReachingGains,
    "ReachingGains",
    ReachingGains,
    |g| ReachingLaw::new(*g).map(|_| ()),
    "(*, xi_1, xi_2, alpha, beta)",
    "Reaching-law gains of eq. (24): ``xi_1``, ``xi_2`` > 0, 0 < ``alpha`` < 1 < ``beta``. \
     T₀ of (27) is ``reaching_time_bound(gains)``."
);

gain_class!(
    PyObserverGains,
    "ObserverGains",
    ObserverGains,
    |g| g.validate().map(|_| ()),
    "(*, lambda_1, lambda_2, beta, gamma)",
    "Gains of the paper's observers (29) and (37), one per axis (sequences of three): \
     ``lambda_1``, ``lambda_2``, ``beta``, ``gamma`` > 0. The fixed-time guarantee after \
     (30) needs gamma > 1, which Section 5 does not have (errata E8): such gains are \
     accepted. ``ObserverGains.section_5_2()`` and ``section_5_3()`` are the paper's."
);

gain_class!(
    PyUniformObserverGains,
    "UniformObserverGains",
    UniformObserverGains,
    |g| g.validate(),
    "(*, k_1, k_2, mu_1, mu_2)",
    "Gains of the uniform observer (beyond the paper; Cruz-Zavala, Moreno and Fridman \
     2011) in the slots of (29)/(37), one per axis: ``k_1``, ``k_2``, ``mu_1``, ``mu_2`` > 0. \
     ``UniformObserverGains.matching(paper)`` keeps the paper's numbers where they have a \
     counterpart."
);

#[pymethods]
impl PyFixedTimeGains {
    /// All six gains equal to ``k``.
    #[staticmethod]
    fn uniform(py: Python<'_>, rho: f64, k: f64) -> PyResult<Self> {
        Self::checked(py, FixedTimeGains::uniform(rho, k))
    }
}

#[pymethods]
impl PyObserverGains {
    /// Section 5.2: λ₁ = λ₂ = 6, β = [9, 6, 3], γ = [0.3, 0.3, 0.8].
    #[staticmethod]
    fn section_5_2() -> Self {
        Self {
            inner: ObserverGains::section_5_2(),
        }
    }

    /// Section 5.3: λ₁ = λ₂ = 6, β = [9, 7, 4], γ = [0.3, 0.3, 0.6].
    #[staticmethod]
    fn section_5_3() -> Self {
        Self {
            inner: ObserverGains::section_5_3(),
        }
    }
}

#[pymethods]
impl PyUniformObserverGains {
    /// k₁ = λ₁, k₂ = 2β, μ₁ = μ₂ = 1 (needs λ₁ = λ₂ on every axis).
    #[staticmethod]
    fn matching(py: Python<'_>, paper: &PyObserverGains) -> PyResult<Self> {
        UniformObserverGains::matching(&paper.inner)
            .map(|inner| Self { inner })
            .map_err(|e| parameter_error(py, &e))
    }
}

/// The observer law a law's observer slot takes: the paper's gains or the uniform ones.
pub fn observer_law(observer: &Bound<'_, PyAny>) -> PyResult<ObserverLaw> {
    if let Ok(g) = observer.cast::<PyObserverGains>() {
        return Ok(ObserverLaw::Paper(g.get().inner));
    }
    if let Ok(g) = observer.cast::<PyUniformObserverGains>() {
        return Ok(ObserverLaw::Uniform(g.get().inner));
    }
    Err(PyTypeError::new_err(
        "observer: expected ObserverGains (the paper's (29)/(37)) or UniformObserverGains",
    ))
}

/// Magnitude and rate limits on τ (beyond the paper), applied by a
/// ``SampledController``: ``magnitude`` τ̄ᵢ > 0 with |τᵢ| ≤ τ̄ᵢ, ``rate`` ṙᵢ > 0
/// (per second) with |Δτᵢ| ≤ ṙᵢ·dt between samples, each a sequence of three
/// (default: unlimited), and ``anti_windup`` (default True): z of (22) is
/// not integrated while τ is limited.
#[pyclass(name = "ActuatorLimits", module = "asv_fixed_time", frozen)]
#[derive(Clone)]
pub struct PyActuatorLimits {
    pub inner: ActuatorLimits,
}

#[pymethods]
impl PyActuatorLimits {
    #[new]
    #[pyo3(signature = (**limits), text_signature = "(*, magnitude=(math.inf, math.inf, math.inf), rate=(math.inf, math.inf, math.inf), anti_windup=True)")]
    fn new(py: Python<'_>, limits: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let inner: ActuatorLimits = from_kwargs(py, "ActuatorLimits", limits)?;
        inner.validate().map_err(|e| parameter_error(py, &e))?;
        Ok(Self { inner })
    }

    /// The limits as a dict.
    fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner)
    }

    /// ``ActuatorLimits(magnitude=[…], rate=[…], anti_windup=…)`` (``inf`` as ``math.inf``).
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let text = call_repr(
            "ActuatorLimits",
            &[],
            &self.as_dict(py)?.cast_into::<PyDict>()?,
        )?;
        Ok(text.replace("inf", "math.inf"))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyActuatorLimits>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
        dict_hash(&self.as_dict(py)?.cast_into::<PyDict>()?)
    }

    /// Pickling and ``copy``: ``ActuatorLimits(**as_dict())``.
    fn __getnewargs_ex__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        new_args(py, vec![], self.as_dict(py)?.cast_into::<PyDict>()?)
    }
}
