//! The desired state of (13)–(14) with Θ_d of (19), and the reference model
//! a C loop advances sample by sample.

use asv_fixed_time_core::reference::{Desired, PeriodicThrust, ReferenceModel, ReferenceModelSpec};
use asv_fixed_time_core::vessel::{Vessel, VesselParams};
use nalgebra::Vector3;

use crate::controller::{handle, read, write};
use crate::status::{guard, AsvStatus};

/// What a law knows of the desired trajectory at one instant: η_d, ν_d, the
/// thrust τ_d driving them and Θ_d of (19). R(φ_d) is computed from η_d.
#[repr(C)]
#[derive(Clone, Copy, Default)]
pub struct AsvDesired {
    /// η_d = [x_d, y_d, φ_d].
    pub eta: [f64; 3],
    /// ν_d = [u_d, v_d, r_d].
    pub nu: [f64; 3],
    /// τ_d.
    pub thrust: [f64; 3],
    /// Θ_d of (19).
    pub theta: [f64; 3],
}

/// The library's desired state of `d`.
pub fn desired_of(d: &AsvDesired) -> Desired {
    Desired::from_parts(
        Vector3::from(d.eta),
        Vector3::from(d.nu),
        Vector3::from(d.thrust),
        Vector3::from(d.theta),
    )
}

fn as_c(d: &Desired) -> AsvDesired {
    AsvDesired {
        eta: d.eta().into(),
        nu: d.nu().into(),
        thrust: d.thrust().into(),
        theta: d.theta().into(),
    }
}

/// The desired trajectory (13)–(14): the reference model driven by a
/// periodic τ_d(t) with no disturbance, integrated by RK4.
pub struct AsvReferenceModel(ReferenceModel<PeriodicThrust>);

/// The parameters of CyberShip II (the paper's vessel) into `*out`.
///
/// # Safety
/// `out` is valid.
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_vessel_cybership2(out: *mut VesselParams) -> AsvStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        *unsafe { write(out, "out")? } = VesselParams::cybership2();
        Ok(())
    })
}

/// The paper's desired thrust of Section 5 into `*out`.
///
/// # Safety
/// `out` is valid.
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_periodic_thrust_paper(out: *mut PeriodicThrust) -> AsvStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        *unsafe { write(out, "out")? } = PeriodicThrust::paper();
        Ok(())
    })
}

/// The desired state of the reference model `model` at (η_d, ν_d) under
/// τ_d, with its Θ_d of (19), into `*out`.
///
/// # Safety
/// `model`, `out` valid; `eta`, `nu`, `thrust` point to 3 doubles.
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_desired_of_model(
    model: *const VesselParams,
    eta: *const [f64; 3],
    nu: *const [f64; 3],
    thrust: *const [f64; 3],
    out: *mut AsvDesired,
) -> AsvStatus {
    guard(|| {
        // SAFETY: the caller's contract, for each pointer.
        let (model, eta, nu, thrust, out) = unsafe {
            (
                read(model, "model")?,
                read(eta, "eta")?,
                read(nu, "nu")?,
                read(thrust, "thrust")?,
                write(out, "out")?,
            )
        };
        let vessel = Vessel::new(model)?;
        *out = as_c(&Desired::of_model(
            &vessel,
            Vector3::from(eta),
            Vector3::from(nu),
            Vector3::from(thrust),
        ));
        Ok(())
    })
}

/// Creates a reference model on `model` driven by `thrust`, from (η_d, ν_d)
/// at `t0`, with RK4 sub-steps of at most `max_step`, into `*out`.
///
/// # Safety
/// Each pointer valid; `eta_d`, `nu_d` point to 3 doubles.
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_reference_new(
    model: *const VesselParams,
    thrust: *const PeriodicThrust,
    t0: f64,
    eta_d: *const [f64; 3],
    nu_d: *const [f64; 3],
    max_step: f64,
    out: *mut *mut AsvReferenceModel,
) -> AsvStatus {
    guard(|| {
        // SAFETY: the caller's contract, for each pointer.
        let (model, thrust, eta_d, nu_d, out) = unsafe {
            (
                read(model, "model")?,
                read(thrust, "thrust")?,
                read(eta_d, "eta_d")?,
                read(nu_d, "nu_d")?,
                write(out, "out")?,
            )
        };
        thrust.validate()?;
        let model = ReferenceModel::new(ReferenceModelSpec {
            model: Vessel::new(model)?,
            thrust,
            t0,
            eta_d: Vector3::from(eta_d),
            nu_d: Vector3::from(nu_d),
            max_step,
        })?;
        *out = Box::into_raw(Box::new(AsvReferenceModel(model)));
        Ok(())
    })
}

/// The desired state now into `*out`.
///
/// # Safety
/// `reference` from [`asv_reference_new`]; `out` valid.
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_reference_desired(
    reference: *const AsvReferenceModel,
    out: *mut AsvDesired,
) -> AsvStatus {
    guard(|| {
        // SAFETY: the caller's contract, for each pointer.
        let (r, out) = unsafe { (handle(reference, "reference")?, write(out, "out")?) };
        *out = as_c(&r.0.desired());
        Ok(())
    })
}

/// Advances by `dt` > 0 and writes the desired state at the new time into `*out`.
///
/// # Safety
/// `reference` from [`asv_reference_new`]; `out` valid.
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_reference_advance(
    reference: *mut AsvReferenceModel,
    dt: f64,
    out: *mut AsvDesired,
) -> AsvStatus {
    guard(|| {
        // SAFETY: the caller's contract, for each pointer.
        let (r, out) = unsafe { (write(reference, "reference")?, write(out, "out")?) };
        *out = as_c(&r.0.advance(dt)?);
        Ok(())
    })
}

/// Frees a reference model (NULL is ignored).
///
/// # Safety
/// `reference` is NULL or from [`asv_reference_new`], not freed before.
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_reference_free(reference: *mut AsvReferenceModel) {
    if !reference.is_null() {
        // SAFETY: the caller's contract: it came from Box::into_raw.
        drop(unsafe { Box::from_raw(reference) });
    }
}
