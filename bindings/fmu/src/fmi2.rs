//! The FMI 2.0 co-simulation C API over a [`Model`]: every function the
//! standard requires of a co-simulation FMU, each body under
//! `catch_unwind` so that no panic crosses into the master.
//!
//! Supported: co-simulation (the controller: a fixed communication step of
//! one sampling period; the vessel: any step),
//! `fmi2GetFMUstate`/`fmi2SetFMUstate`/`fmi2FreeFMUstate`, logging in the
//! categories [`LOG_CATEGORIES`] (errors are always logged; `logEvents`,
//! what initialization built, only while logging is on). Not supported
//! (`fmi2Error`): serialized FMU states, directional derivatives, input
//! derivatives, asynchronous steps, strings.

use std::ffi::{c_char, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::slave::{Kind, Model, Slave};

pub(crate) type Status = i32;
const OK: Status = 0;
const ERROR: Status = 3;

type Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...);

/// fmi2CallbackFunctions.
#[repr(C)]
pub struct Callbacks {
    logger: Option<Logger>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    component_environment: *mut c_void,
}

/// The log categories `modelDescription.xml` declares: errors, and the
/// events of initialization (what was built from the parameters).
pub const LOG_CATEGORIES: [(&str, &str); 2] = [
    (
        "logStatusError",
        "every call that returns fmi2Error, with the reason",
    ),
    (
        "logEvents",
        "what fmi2ExitInitializationMode built from the parameters",
    ),
];

/// An instance with what the master gave at instantiation.
pub struct Component {
    model: Model,
    name: CString,
    logger: Option<Logger>,
    environment: *mut c_void,
    /// Whether `logEvents` messages are sent (loggingOn and the categories
    /// of fmi2SetDebugLogging).
    log_events: bool,
}

impl Component {
    fn log(&self, status: Status, category: &CStr, message: &str) {
        if let Some(logger) = self.logger {
            let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
            // SAFETY: the master's logger, called as FMI 2.0 specifies, with
            // the message passed through "%s" (never as a format).
            unsafe {
                logger(
                    self.environment,
                    self.name.as_ptr(),
                    status,
                    category.as_ptr(),
                    c"%s".as_ptr(),
                    text.as_ptr(),
                )
            };
        }
    }
}

/// Runs `f` on the component's model, logging a failure or a panic as fmi2Error.
pub(crate) unsafe fn with(
    c: *mut c_void,
    f: impl FnOnce(&mut dyn Slave) -> Result<(), String>,
) -> Status {
    unsafe { with_component(c, |component| f(component.model.slave())) }
}

/// Runs `f` on the component, logging a failure or a panic as fmi2Error.
unsafe fn with_component(
    c: *mut c_void,
    f: impl FnOnce(&mut Component) -> Result<(), String>,
) -> Status {
    // SAFETY: the master passes back the pointer fmi2Instantiate returned.
    let Some(component) = (unsafe { (c as *mut Component).as_mut() }) else {
        return ERROR;
    };
    let outcome = catch_unwind(AssertUnwindSafe(|| f(component)))
        .unwrap_or_else(|_| Err("panic inside the FMU (a bug)".into()));
    match outcome {
        Ok(()) => OK,
        Err(message) => {
            component.log(ERROR, c"logStatusError", &message);
            ERROR
        }
    }
}

/// `n` elements at `p` (an empty slice for n = 0); NULL with n > 0 is an error.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize, name: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(format!("`{name}` is NULL with {n} elements"))
    } else {
        // SAFETY: the master gives n elements at p.
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// `n` writable elements at `p`; NULL with n > 0 is an error.
pub(crate) unsafe fn slice_mut<'a, T>(
    p: *mut T,
    n: usize,
    name: &str,
) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(format!("`{name}` is NULL with {n} elements"))
    } else {
        // SAFETY: the master gives n writable elements at p.
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// "default".
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// "2.0".
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// Creates an instance (co-simulation only) of the model whose GUID the
/// master passes: the controller's or the vessel's.
///
/// # Safety
/// The strings are NUL-terminated or NULL; `functions` is valid or NULL.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    name: *const c_char,
    fmu_type: i32,
    guid: *const c_char,
    _resource_location: *const c_char,
    functions: *const Callbacks,
    _visible: i32,
    logging_on: i32,
) -> *mut c_void {
    catch_unwind(|| {
        // SAFETY: the caller's contract.
        let callbacks = unsafe { functions.as_ref() };
        let name = if name.is_null() {
            CString::default()
        } else {
            // SAFETY: NUL-terminated.
            unsafe { CStr::from_ptr(name) }.to_owned()
        };
        // SAFETY: NUL-terminated or NULL.
        let kind = (!guid.is_null())
            .then(|| Kind::of_guid(unsafe { CStr::from_ptr(guid) }.to_bytes()))
            .flatten();
        let component = Component {
            model: Model::new(kind.unwrap_or(Kind::Controller)),
            name,
            logger: callbacks.and_then(|c| c.logger),
            environment: callbacks.map_or(std::ptr::null_mut(), |c| c.component_environment),
            log_events: logging_on != 0,
        };
        if fmu_type != 1 || kind.is_none() {
            component.log(ERROR, c"logStatusError", "fmi2Instantiate: this FMU is co-simulation only, and the GUID must be its model description's (the model description and the binary are of different versions)");
            return std::ptr::null_mut();
        }
        Box::into_raw(Box::new(component)) as *mut c_void
    })
    .unwrap_or(std::ptr::null_mut())
}

/// Frees an instance.
///
/// # Safety
/// `c` from fmi2Instantiate, not freed before.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    if !c.is_null() {
        // SAFETY: the caller's contract.
        drop(unsafe { Box::from_raw(c as *mut Component) });
    }
}

/// Turns `logEvents` on or off: with `on` and no categories, or with
/// `logEvents` among them, it is sent; an unknown category is an error.
/// Errors are logged whatever is set.
///
/// # Safety
/// `c` from fmi2Instantiate; `categories` holds `n` NUL-terminated strings.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void,
    on: i32,
    n: usize,
    categories: *const *const c_char,
) -> Status {
    unsafe {
        with_component(c, |component| {
            let names = slice(categories, n, "categories")?;
            let mut events = n == 0;
            for p in names {
                if p.is_null() {
                    return Err("fmi2SetDebugLogging: a category is NULL".into());
                }
                // SAFETY: NUL-terminated (the caller's contract).
                let name = CStr::from_ptr(*p).to_string_lossy();
                if !LOG_CATEGORIES.iter().any(|(c, _)| *c == name) {
                    return Err(format!("fmi2SetDebugLogging: no log category {name:?} (the model description lists logStatusError, logEvents)"));
                }
                events |= name == "logEvents";
            }
            component.log_events = on != 0 && events;
            Ok(())
        })
    }
}

/// Sets the start time (the tolerance and stop time are not used); only
/// after fmi2Instantiate or fmi2Reset, and finite.
///
/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: *mut c_void,
    _tol_defined: i32,
    _tol: f64,
    start: f64,
    _stop_defined: i32,
    _stop: f64,
) -> Status {
    unsafe { with(c, |i| i.setup(start)) }
}

/// Nothing to do: parameters stay settable until initialization ends.
///
/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> Status {
    unsafe { with(c, |i| i.enter_initialization()) }
}

/// Builds the controller from the parameters (an invalid gain is an error
/// naming it).
///
/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> Status {
    unsafe {
        with_component(c, |component| {
            let built = component.model.slave().initialize()?;
            if component.log_events {
                component.log(OK, c"logEvents", &built);
            }
            Ok(())
        })
    }
}

/// Ends the simulation.
///
/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: *mut c_void) -> Status {
    unsafe { with(c, |i| i.terminate()) }
}

/// Back to the state after instantiation (every parameter at its start
/// value; the logging settings stay).
///
/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: *mut c_void) -> Status {
    unsafe {
        with_component(c, |component| {
            component.model = Model::new(component.model.kind());
            Ok(())
        })
    }
}

/// A copy of the whole instance.
///
/// # Safety
/// `c` from fmi2Instantiate; `state` valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: *mut c_void, state: *mut *mut c_void) -> Status {
    unsafe {
        with_component(c, |component| {
            let out = state.as_mut().ok_or("fmi2GetFMUstate: FMUstate is NULL")?;
            let now = component.model.clone();
            if out.is_null() {
                *out = Box::into_raw(Box::new(now)) as *mut c_void;
            } else {
                // A state the master passes back is overwritten in place (FMI 2.0).
                *(*out as *mut Model) = now;
            }
            Ok(())
        })
    }
}

/// Restores a copy made by fmi2GetFMUstate.
///
/// # Safety
/// `state` from fmi2GetFMUstate.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: *mut c_void, state: *mut c_void) -> Status {
    unsafe {
        with_component(c, |component| {
            let saved = (state as *const Model)
                .as_ref()
                .ok_or("fmi2SetFMUstate: FMUstate is NULL")?;
            if saved.kind() != component.model.kind() {
                return Err("fmi2SetFMUstate: the state is of the other model".into());
            }
            component.model = saved.clone();
            Ok(())
        })
    }
}

/// Frees a copy made by fmi2GetFMUstate.
///
/// # Safety
/// `state` points to NULL or to a state from fmi2GetFMUstate.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: *mut c_void, state: *mut *mut c_void) -> Status {
    unsafe {
        with(c, |_| {
            if let Some(s) = state.as_mut() {
                if !s.is_null() {
                    drop(Box::from_raw(*s as *mut Model));
                    *s = std::ptr::null_mut();
                }
            }
            Ok(())
        })
    }
}

macro_rules! unsupported {
    ($($name:ident($($arg:ident: $ty:ty),*);)*) => {$(
        /// Not supported by this FMU (canSerializeFMUstate, directional
        /// derivatives, input derivatives and asynchronous steps are false in
        /// its model description): returns fmi2Error.
        ///
        /// # Safety
        /// `c` from fmi2Instantiate.
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: *mut c_void, $(_: $ty),*) -> Status {
            unsafe { with(c, |_| Err(concat!(stringify!($name), " is not supported by this FMU").into())) }
        }
    )*};
}

unsupported! {
    fmi2SerializedFMUstateSize(s: *mut c_void, size: *mut usize);
    fmi2SerializeFMUstate(s: *mut c_void, data: *mut u8, size: usize);
    fmi2DeSerializeFMUstate(data: *const u8, size: usize, s: *mut *mut c_void);
    fmi2GetDirectionalDerivative(a: *const u32, b: usize, d: *const u32, e: usize, f: *const f64, g: *mut f64);
    fmi2SetRealInputDerivatives(a: *const u32, b: usize, d: *const i32, e: *const f64);
    fmi2GetRealOutputDerivatives(a: *const u32, b: usize, d: *const i32, e: *mut f64);
    fmi2CancelStep();
    fmi2GetStatus(a: i32, b: *mut i32);
    fmi2GetRealStatus(a: i32, b: *mut f64);
    fmi2GetIntegerStatus(a: i32, b: *mut i32);
    fmi2GetBooleanStatus(a: i32, b: *mut i32);
    fmi2GetStringStatus(a: i32, b: *mut *const c_char);
}

/// One communication step of one sampling period.
///
/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: *mut c_void,
    t: f64,
    h: f64,
    _no_prior_state: i32,
) -> Status {
    unsafe { with(c, |i| i.do_step(t, h)) }
}
