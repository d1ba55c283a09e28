//! `SampledController`: any of the three laws run by a caller's loop at its
//! own rate. At each sample τ = h(t, x_c, y, y_d) of (24), (31) or (39),
//! then x_c advanced over the period with τ, y and y_d held (RK4 in
//! sub-steps of at most `max_substep`), optionally under actuator limits
//! with anti-windup of z (22), and applied at once or one period later.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

use asv_fixed_time::control::{
    Controller, FtdoIsmc, FtuoIsmc, Ismc, Measurement, SampledController, SampledProgress, Timing,
};
use asv_fixed_time::error::ParameterError;
use pyo3::types::{PyDict, PyTuple};

use crate::convert::{array1, parameter_error, vector3};
use crate::gains::PyActuatorLimits;
use crate::laws::{PyFtdoIsmc, PyFtuoIsmc, PyIsmc, StateArray};
use crate::protocol::{call_repr, new_args};
use crate::reference::PyDesired;

/// The sampled controller of one law.
enum Sampled {
    Ismc(SampledController<Ismc>),
    Ftdo(SampledController<FtdoIsmc>),
    Ftuo(SampledController<FtuoIsmc>),
}

/// Runs `$body` with `$c` bound to the inner `SampledController`, whatever the law.
macro_rules! each_law {
    ($self:expr, $c:ident => $body:expr) => {
        match $self {
            Sampled::Ismc($c) => $body,
            Sampled::Ftdo($c) => $body,
            Sampled::Ftuo($c) => $body,
        }
    };
}

fn sampled<C: Controller>(
    law: C,
    max_substep: f64,
    limits: Option<&PyActuatorLimits>,
    timing: Timing,
) -> Result<SampledController<C>, ParameterError>
where
    C::State: asv_fixed_time::control::IntegrableState<f64>,
{
    let c = SampledController::new(law, max_substep)?.with_timing(timing);
    match limits {
        Some(l) => c.with_limits(l.inner),
        None => Ok(c),
    }
}

/// The names of the timings, as Python passes them.
const TIMINGS: [(&str, Timing); 2] = [
    ("immediate", Timing::Immediate),
    ("one_period_delay", Timing::OnePeriodDelay),
];

/// The timing named `name` (a ValueError naming `timing` otherwise).
pub(crate) fn timing_of(name: &str) -> PyResult<Timing> {
    TIMINGS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .ok_or_else(|| {
            pyo3::exceptions::PyValueError::new_err(format!(
                "timing = {name:?}: must be \"immediate\" or \"one_period_delay\""
            ))
        })
}

fn timing_name(timing: Timing) -> &'static str {
    TIMINGS
        .iter()
        .find(|(_, t)| *t == timing)
        .map_or("immediate", |(n, _)| n)
}

/// A law run by the caller's loop: ``SampledController(law,
/// max_substep=1e-3, limits=None, timing="immediate")`` with ``law`` an
/// ``Ismc``, ``FtdoIsmc`` or ``FtuoIsmc`` and ``limits`` an
/// ``ActuatorLimits``.
///
/// ``step(dt, eta, nu, desired)`` returns the τ to apply over ``dt`` and
/// advances the law's state over ``dt`` with it: with ``timing =
/// "immediate"`` the τ of this measurement (η, ν) and desired state, with
/// ``"one_period_delay"`` the τ computed at the previous step (zero at the
/// first), as under a Jacobi co-simulation master. The state
/// starts at the first step from that step's measurement, as (22), (29),
/// (37) set it. Errors name the field: ``dt`` not > 0, a non-finite input,
/// a law whose τ or state came out non-finite (the state is then kept).
///
/// It pickles and copies with its law, limits, state, clock and last τ, so a
/// rollout can be checkpointed or branched and resumed bit for bit.
#[pyclass(name = "SampledController", module = "asv_fixed_time")]
pub struct PySampledController {
    inner: Sampled,
    /// The law and limits it was made with (for ``repr`` and pickling).
    law: Py<PyAny>,
    limits: Option<PyActuatorLimits>,
}

#[pymethods]
impl PySampledController {
    #[new]
    #[pyo3(signature = (law, max_substep = 1e-3, limits = None, timing = "immediate"))]
    fn new(
        py: Python<'_>,
        law: &Bound<'_, PyAny>,
        max_substep: f64,
        limits: Option<&PyActuatorLimits>,
        timing: &str,
    ) -> PyResult<Self> {
        let err = |e: ParameterError| parameter_error(py, &e);
        let timing = timing_of(timing)?;
        let inner = if let Ok(l) = law.cast::<PyIsmc>() {
            Sampled::Ismc(sampled(l.get().inner.clone(), max_substep, limits, timing).map_err(err)?)
        } else if let Ok(l) = law.cast::<PyFtdoIsmc>() {
            Sampled::Ftdo(sampled(l.get().inner.clone(), max_substep, limits, timing).map_err(err)?)
        } else if let Ok(l) = law.cast::<PyFtuoIsmc>() {
            Sampled::Ftuo(sampled(l.get().inner.clone(), max_substep, limits, timing).map_err(err)?)
        } else {
            return Err(PyTypeError::new_err(
                "law: expected Ismc, FtdoIsmc or FtuoIsmc",
            ));
        };
        Ok(Self {
            inner,
            law: law.clone().unbind(),
            limits: limits.cloned(),
        })
    }

    /// One sample: τ now, then the state advanced over ``dt``.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        dt: f64,
        eta: &Bound<'py, PyAny>,
        nu: &Bound<'py, PyAny>,
        desired: &PyDesired,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let y = Measurement {
            eta: vector3("eta", eta)?,
            nu: vector3("nu", nu)?,
        };
        // A long dt over a short max_substep can take long: the GIL is released.
        let yd = desired.inner;
        let inner = &mut self.inner;
        let tau = py
            .detach(|| each_law!(inner, c => c.step(dt, &y, &yd)))
            .map_err(|e| parameter_error(py, &e))?;
        Ok(array1(py, &tau))
    }

    /// Forgets the state (the next step initialises it) and restarts the
    /// clock at ``t0``.
    #[pyo3(signature = (t0 = 0.0))]
    fn reset(&mut self, py: Python<'_>, t0: f64) -> PyResult<()> {
        each_law!(&mut self.inner, c => c.reset(t0)).map_err(|e| parameter_error(py, &e))
    }

    /// The law's state x_c (see the law's ``state_len``), or None before
    /// the first step. Setting it checks the length and that every entry is
    /// finite.
    #[getter]
    fn get_state<'py>(&self, py: Python<'py>) -> Option<Bound<'py, numpy::PyArray1<f64>>> {
        each_law!(&self.inner, c => c.state().map(|s| s.to_py(py)))
    }

    #[setter]
    fn set_state(&mut self, py: Python<'_>, state: &Bound<'_, PyAny>) -> PyResult<()> {
        let err = |e: ParameterError| parameter_error(py, &e);
        match &mut self.inner {
            Sampled::Ismc(c) => c
                .set_state(StateArray::from_py("state", state)?)
                .map_err(err),
            Sampled::Ftdo(c) => c
                .set_state(StateArray::from_py("state", state)?)
                .map_err(err),
            Sampled::Ftuo(c) => c
                .set_state(StateArray::from_py("state", state)?)
                .map_err(err),
        }
    }

    /// The controller's clock (s): t₀ plus the sum of the steps' dt.
    #[getter]
    fn time(&self) -> f64 {
        each_law!(&self.inner, c => c.time())
    }

    /// The bound on the RK4 sub-step (s).
    #[getter]
    fn max_substep(&self) -> f64 {
        each_law!(&self.inner, c => c.max_substep())
    }

    /// When a computed τ is applied: ``"immediate"`` or ``"one_period_delay"``.
    #[getter]
    fn timing(&self) -> &'static str {
        timing_name(each_law!(&self.inner, c => c.timing()))
    }

    /// The τ the last step returned (zero before the first).
    fn held_thrust<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        array1(py, &each_law!(&self.inner, c => c.held_thrust()))
    }

    /// Whether the limits changed the last step's τ.
    #[getter]
    fn was_limited(&self) -> bool {
        each_law!(&self.inner, c => c.was_limited())
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let kwargs = PyDict::new(py);
        kwargs.set_item("max_substep", self.max_substep())?;
        if let Some(l) = &self.limits {
            kwargs.set_item("limits", l.clone().into_pyobject(py)?)?;
        }
        if self.timing() != "immediate" {
            kwargs.set_item("timing", self.timing())?;
        }
        // Not the call that makes it: a controller carries state that a call
        // does not (pickle and copy keep it).
        let text = call_repr("SampledController", &[self.law.bind(py).clone()], &kwargs)?;
        let state = if self.get_state(py).is_some() {
            "a state"
        } else {
            "no state yet"
        };
        Ok(format!("<{text} at t = {}, {state}>", self.time()))
    }

    /// Pickling and ``copy``: the law, ``max_substep`` and the limits ...
    fn __getnewargs_ex__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let limits = match &self.limits {
            Some(l) => l.clone().into_pyobject(py)?.into_any(),
            None => py.None().into_bound(py),
        };
        let args = vec![
            self.law.bind(py).clone(),
            self.max_substep().into_pyobject(py)?.into_any(),
            limits,
        ];
        let kwargs = PyDict::new(py);
        kwargs.set_item("timing", self.timing())?;
        new_args(py, args, kwargs)
    }

    /// ... and the progress: state, clock, last τ, the τ waiting for the
    /// next period and the limiter's flags.
    fn __getstate__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (state, time, held, limited, has_previous, pending, pending_limited) = each_law!(&self.inner, c => {
            let p = c.progress();
            (p.state.map(|s| s.to_row()), p.time, <[f64; 3]>::from(p.held), p.limited,
             p.has_previous, <[f64; 3]>::from(p.pending), p.pending_limited)
        });
        let d = PyDict::new(py);
        d.set_item("state", state)?;
        d.set_item("time", time)?;
        d.set_item("held", held.to_vec())?;
        d.set_item("limited", limited)?;
        d.set_item("has_previous", has_previous)?;
        d.set_item("pending", pending.to_vec())?;
        d.set_item("pending_limited", pending_limited)?;
        Ok(d)
    }

    fn __setstate__(&mut self, py: Python<'_>, state: &Bound<'_, PyDict>) -> PyResult<()> {
        let item = |k: &str| {
            state
                .get_item(k)?
                .ok_or_else(|| PyTypeError::new_err(format!("SampledController state: no `{k}`")))
        };
        let x = item("state")?;
        let held = vector3("held", &item("held")?)?;
        // Absent from a pickle of a version without timing: no pending τ.
        let pending = match state.get_item("pending")? {
            Some(p) => vector3("pending", &p)?,
            None => nalgebra::Vector3::zeros(),
        };
        let pending_limited = match state.get_item("pending_limited")? {
            Some(p) => p.extract()?,
            None => false,
        };
        let (time, limited, has_previous): (f64, bool, bool) = (
            item("time")?.extract()?,
            item("limited")?.extract()?,
            item("has_previous")?.extract()?,
        );
        let err = |e: ParameterError| parameter_error(py, &e);
        macro_rules! resume {
            ($c:expr) => {{
                let s = if x.is_none() {
                    None
                } else {
                    Some(StateArray::from_py("state", &x)?)
                };
                $c.resume(SampledProgress {
                    state: s,
                    time,
                    held,
                    limited,
                    has_previous,
                    pending,
                    pending_limited,
                })
                .map_err(err)
            }};
        }
        match &mut self.inner {
            Sampled::Ismc(c) => resume!(c),
            Sampled::Ftdo(c) => resume!(c),
            Sampled::Ftuo(c) => resume!(c),
        }
    }
}
