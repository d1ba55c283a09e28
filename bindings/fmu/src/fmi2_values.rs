//! The FMI 2.0 get and set functions of the variables (Real, Integer,
//! Boolean; the model has no String variables), over the checks of [`Instance`](crate::instance::Instance).

use std::ffi::{c_char, c_void};

use crate::fmi2::{slice, slice_mut, with, Status};

/// Reals by value reference (outputs computed from the current inputs).
///
/// # Safety
/// `vr` and `value` hold `n` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    value: *mut f64,
) -> Status {
    unsafe {
        with(c, |i| {
            let (vr, value) = (slice(vr, n, "vr")?, slice_mut(value, n, "value")?);
            for (r, v) in vr.iter().zip(value.iter_mut()) {
                *v = i.get_real(*r)?;
            }
            Ok(())
        })
    }
}

/// Sets Reals (inputs; parameters before initialization ends).
///
/// # Safety
/// `vr` and `value` hold `n` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    value: *const f64,
) -> Status {
    unsafe {
        with(c, |i| {
            let (vr, value) = (slice(vr, n, "vr")?, slice(value, n, "value")?);
            vr.iter()
                .zip(value)
                .try_for_each(|(r, v)| i.set_real(*r, *v))
        })
    }
}

/// Integer parameters (`law`, `observer`).
///
/// # Safety
/// `vr` and `value` hold `n` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    value: *mut i32,
) -> Status {
    unsafe {
        with(c, |i| {
            let (vr, value) = (slice(vr, n, "vr")?, slice_mut(value, n, "value")?);
            for (r, v) in vr.iter().zip(value.iter_mut()) {
                *v = i.integer(*r)?;
            }
            Ok(())
        })
    }
}

/// Sets Integer parameters before initialization ends.
///
/// # Safety
/// `vr` and `value` hold `n` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    value: *const i32,
) -> Status {
    unsafe {
        with(c, |i| {
            let (vr, value) = (slice(vr, n, "vr")?, slice(value, n, "value")?);
            vr.iter()
                .zip(value)
                .try_for_each(|(r, v)| i.set_integer(*r, *v))
        })
    }
}

/// The Boolean parameter (`own_reference`).
///
/// # Safety
/// `vr` and `value` hold `n` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    value: *mut i32,
) -> Status {
    unsafe {
        with(c, |i| {
            let (vr, value) = (slice(vr, n, "vr")?, slice_mut(value, n, "value")?);
            for (r, v) in vr.iter().zip(value.iter_mut()) {
                *v = i32::from(i.boolean(*r)?);
            }
            Ok(())
        })
    }
}

/// Sets the Boolean parameter before initialization ends.
///
/// # Safety
/// `vr` and `value` hold `n` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    value: *const i32,
) -> Status {
    unsafe {
        with(c, |i| {
            let (vr, value) = (slice(vr, n, "vr")?, slice(value, n, "value")?);
            vr.iter()
                .zip(value)
                .try_for_each(|(r, v)| i.set_boolean(*r, *v != 0))
        })
    }
}

/// The model has no String variables.
///
/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: *mut c_void,
    _vr: *const u32,
    n: usize,
    _value: *mut *const c_char,
) -> Status {
    unsafe {
        with(c, |_| {
            if n == 0 {
                Ok(())
            } else {
                Err("the model has no String variables".into())
            }
        })
    }
}

/// The model has no String variables.
///
/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: *mut c_void,
    _vr: *const u32,
    n: usize,
    _value: *const *const c_char,
) -> Status {
    unsafe {
        with(c, |_| {
            if n == 0 {
                Ok(())
            } else {
                Err("the model has no String variables".into())
            }
        })
    }
}
