//! Status codes, the thread's last error message, and the guard that keeps
//! a Rust panic from crossing into C.

use std::cell::RefCell;
use std::panic::{catch_unwind, AssertUnwindSafe};

use asv_fixed_time_core::error::ParameterError;

/// What a call returned. 0 is success; the message of any other code is
/// [`asv_last_error_message`]'s until the next failing call on this thread.
pub type AsvStatus = i32;

/// Success.
pub const ASV_OK: AsvStatus = 0;
/// A parameter outside its domain (the message names the field, its value
/// and the allowed range), or a non-finite input.
pub const ASV_INVALID_PARAMETER: AsvStatus = 1;
/// A required pointer was NULL (the message names the argument).
pub const ASV_NULL_POINTER: AsvStatus = 2;
/// A selector (law or observer kind) outside its constants.
pub const ASV_INVALID_KIND: AsvStatus = 3;
/// A panic inside the library, caught at the boundary (a bug: please report
/// the message). The handle involved must not be used again, only freed.
pub const ASV_PANIC: AsvStatus = 4;

thread_local! {
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

/// A failure: its code and message.
pub struct Failure {
    /// The status code.
    pub code: AsvStatus,
    /// The message for [`asv_last_error_message`].
    pub message: String,
}

impl From<ParameterError> for Failure {
    fn from(e: ParameterError) -> Self {
        Failure {
            code: ASV_INVALID_PARAMETER,
            message: e.to_string(),
        }
    }
}

impl Failure {
    /// A NULL `argument`.
    pub fn null(argument: &str) -> Self {
        Failure {
            code: ASV_NULL_POINTER,
            message: format!("`{argument}` is NULL"),
        }
    }
}

/// Runs `body`, turning its failure or its panic into a status code and the
/// thread's last error message.
pub fn guard(body: impl FnOnce() -> Result<(), Failure>) -> AsvStatus {
    let outcome = catch_unwind(AssertUnwindSafe(body)).unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".into());
        Err(Failure {
            code: ASV_PANIC,
            message: format!("panic inside asv-fixed-time: {what}"),
        })
    });
    match outcome {
        Ok(()) => ASV_OK,
        Err(f) => {
            LAST_ERROR.with(|e| *e.borrow_mut() = f.message);
            f.code
        }
    }
}

/// Copies the last error message of this thread into `buffer` (at most
/// `capacity` bytes, NUL-terminated, truncated if need be) and returns the
/// length the whole message needs, NUL included (1 when there is none).
/// `buffer` may be NULL to ask for the length only.
///
/// # Safety
/// `buffer` is NULL or points to `capacity` writable bytes.
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_last_error_message(
    buffer: *mut core::ffi::c_char,
    capacity: usize,
) -> usize {
    LAST_ERROR.with(|e| {
        let message = e.borrow();
        let bytes = message.as_bytes();
        if !buffer.is_null() && capacity > 0 {
            let n = bytes.len().min(capacity - 1);
            // SAFETY: the caller gives `capacity` writable bytes at `buffer`.
            unsafe {
                core::ptr::copy_nonoverlapping(bytes.as_ptr().cast(), buffer, n);
                *buffer.add(n) = 0;
            }
        }
        bytes.len() + 1
    })
}

/// Panics inside the guard on purpose and returns [`ASV_PANIC`]: the test
/// that no panic crosses the boundary (the C example and the CI call it).
#[cfg(feature = "export")]
#[no_mangle]
pub extern "C" fn asv_debug_provoke_panic() -> AsvStatus {
    guard(|| panic!("provoked by asv_debug_provoke_panic"))
}
