//! One vessel FMU instance: CyberShip II, the plant (6)–(7) with M, C(ν),
//! D(ν) of (10)–(12), integrated over each communication step [t, t + h)
//! with τ and the external disturbance held, by ⌈h/max_step⌉ equal
//! classical RK4 sub-steps from t (`ode::rk4_step`), under the disturbance
//! (42) at each sub-step's time plus the external input: the same
//! arithmetic as the crate's sampled loop (`sim::run_sampled`), so that a
//! trajectory under held τ equals the crate's to the bit. Any h > 0 is
//! accepted (`canHandleVariableCommunicationStepSize`).

use std::collections::BTreeMap;

use asv_fixed_time_core::disturbance::{Disturbance, SinusoidalDisturbance};
use asv_fixed_time_core::ode::rk4_step;
use asv_fixed_time_core::vessel::Vessel;
use nalgebra::{SVector, Vector3};

use crate::slave::{Phase, Slave};
use crate::vessel_variables::*;

/// The plant's state [η, ν].
type State = SVector<f64, 6>;

/// One vessel instance's whole state (cloned for `fmi2GetFMUstate`).
#[derive(Clone)]
pub struct VesselInstance {
    phase: Phase,
    reals: BTreeMap<u32, f64>,
    disturbance: SinusoidalDisturbance,
    state: State,
    time: f64,
}

impl Default for VesselInstance {
    fn default() -> Self {
        let reals = variables()
            .into_iter()
            .map(|v| (v.vr, v.start.unwrap_or(0.0)))
            .collect();
        let mut instance = Self {
            phase: Phase::Instantiated,
            reals,
            disturbance: SinusoidalDisturbance::paper(),
            state: State::zeros(),
            time: 0.0,
        };
        instance.state = instance.start_state();
        instance
    }
}

impl VesselInstance {
    fn three(&self, vr: u32) -> Vector3<f64> {
        Vector3::from_fn(|i, _| self.reals[&(vr + i as u32)])
    }

    fn start_state(&self) -> State {
        let (eta, nu) = (self.three(START), self.three(START + 3));
        State::from_iterator(eta.iter().chain(nu.iter()).copied())
    }

    /// The parameters' domains: every number finite, max_step > 0.
    fn check_parameters(&self) -> Result<(), String> {
        let names = variables();
        for v in names.iter().filter(|v| v.causality == "parameter") {
            let x = self.reals[&v.vr];
            if !x.is_finite() {
                return Err(format!(
                    "invalid parameter `{}` = {x}: must be finite",
                    v.name
                ));
            }
        }
        let h = self.reals[&MAX_STEP];
        if h <= 0.0 {
            return Err(format!("invalid parameter `max_step` = {h}: must be > 0"));
        }
        Ok(())
    }
}

impl Slave for VesselInstance {
    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        if !self.reals.contains_key(&vr) || (ETA..START).contains(&vr) {
            return Err(format!(
                "no settable Real with value reference {vr} (η, ν are outputs)"
            ));
        }
        if vr >= START {
            self.phase.parameters_settable(vr)?;
        } else if self.phase == Phase::Terminated {
            return Err("the instance is terminated".into());
        }
        self.reals.insert(vr, value);
        if matches!(self.phase, Phase::Instantiated | Phase::Initialization) {
            // η, ν read in initialization mode are the start values.
            self.state = self.start_state();
        }
        Ok(())
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, String> {
        if (ETA..START).contains(&vr) {
            return Ok(self.state[(vr - ETA) as usize]);
        }
        self.reals
            .get(&vr)
            .copied()
            .ok_or_else(|| format!("no Real with value reference {vr}"))
    }

    fn phase_mut(&mut self) -> &mut Phase {
        &mut self.phase
    }

    fn time_mut(&mut self) -> &mut f64 {
        &mut self.time
    }

    fn initialize(&mut self) -> Result<String, String> {
        self.phase.check_exit_initialization()?;
        self.check_parameters()?;
        let (a, w, p) = (
            self.three(DISTURBANCE),
            self.three(DISTURBANCE + 3),
            self.three(DISTURBANCE + 6),
        );
        self.disturbance = SinusoidalDisturbance {
            amplitude: a.into(),
            angular_frequency: w.into(),
            phase: p.into(),
        };
        self.state = self.start_state();
        self.phase = Phase::StepMode;
        Ok(format!(
            "CyberShip II from eta = {:?}, nu = {:?} at t = {} s, RK4 sub-steps of at most {} s, (42) with amplitudes {:?}",
            self.three(START).as_slice(),
            self.three(START + 3).as_slice(),
            self.time,
            self.reals[&MAX_STEP],
            a.as_slice()
        ))
    }

    /// The plant over [t, t + h) with τ and the external disturbance held.
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.phase.check_step(t, self.time)?;
        if !(h.is_finite() && h > 0.0) {
            return Err(format!(
                "communicationStepSize = {h}: must be finite and > 0"
            ));
        }
        let (tau, external) = (self.three(TAU), self.three(EXTERNAL));
        if let Some(i) = tau
            .iter()
            .chain(external.iter())
            .position(|v| !v.is_finite())
        {
            let name = if i < 3 { "tau" } else { "tau_ext" };
            return Err(format!(
                "input `{name}[{}]` is not finite at t = {t}",
                i % 3 + 1
            ));
        }
        let plant = Vessel::cybership2();
        let disturbance = &self.disturbance;
        let substeps = (h / self.reals[&MAX_STEP]).ceil().max(1.0);
        if substeps > 1e9 {
            return Err(format!(
                "communicationStepSize = {h}: more than 1e9 sub-steps of max_step"
            ));
        }
        let dt = h / substeps;
        let mut x = self.state;
        for j in 0..substeps as usize {
            let f = |s: f64, x: &State| {
                let d = disturbance.value(s);
                // Added only when set, so that a zero input leaves (42) to the bit.
                let d = if external == Vector3::zeros() {
                    d
                } else {
                    d + external
                };
                let (a, b) = plant.plant_rhs(
                    &x.fixed_rows::<3>(0).into_owned(),
                    &x.fixed_rows::<3>(3).into_owned(),
                    &tau,
                    &d,
                );
                State::from_iterator(a.iter().chain(&b).copied())
            };
            x = rk4_step(f, t + j as f64 * dt, &x, dt);
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "the plant state component {i} is not finite at t = {}: eta, nu = {:?}",
                t + h,
                x.as_slice()
            ));
        }
        self.state = x;
        self.time = t + h;
        Ok(())
    }
}
