//! NumPy arrays and Python values in and out, and the library's errors as
//! Python exceptions.
//!
//! An argument named `eta` may be any array-like of real numbers, converted
//! as `numpy.asarray(eta)` does and then cast to float64: a list or tuple,
//! an int64, float32 or float64 array. Its dtype must be an integer or a
//! floating one (else `TypeError`: bool, complex, string and object arrays
//! are refused rather than guessed at), its shape (3,) (else `ValueError`).
//! Every message names the argument.

use nalgebra::{Matrix3, SMatrix, Vector3};
use numpy::ndarray::Array2;
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods,
    PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use asv_fixed_time::error::ParameterError;
use asv_fixed_time::sim::SimulationError;

pyo3::create_exception!(
    asv_fixed_time,
    InvalidParameter,
    PyValueError,
    "A parameter outside its domain. The message names the field, its value and the \
     allowed range; the attributes `field` (str) and `value` (float) hold the first two."
);
pyo3::create_exception!(
    asv_fixed_time,
    DivergenceError,
    PyRuntimeError,
    "A run whose state became non-finite or left its divergence bound. Attributes: \
     `time` (s) and `state`, the 21 numbers [eta, nu, eta_d, nu_d, z, observer, estimate]."
);
pyo3::create_exception!(
    asv_fixed_time,
    FileError,
    PyValueError,
    "A malformed scenario or study file: the message names the key and, where known, \
     the line (attribute `line`, 1-based, or None)."
);

/// A [`ParameterError`] as an [`InvalidParameter`] (a `ValueError`).
pub fn parameter_error(py: Python<'_>, e: &ParameterError) -> PyErr {
    let err = InvalidParameter::new_err(e.to_string());
    let value = err.value(py);
    // Setting attributes on a fresh exception instance cannot fail short of
    // memory exhaustion; the message already carries both.
    let _ = value.setattr("field", e.field.to_string());
    let _ = value.setattr("value", e.value);
    err
}

/// A [`SimulationError`]: a parameter error as [`InvalidParameter`], a
/// divergence as [`DivergenceError`] with its time and state, a spent step
/// budget, a broken internal invariant or a kind a later version adds as
/// `RuntimeError`.
pub fn simulation_error(py: Python<'_>, e: &SimulationError) -> PyErr {
    match e {
        SimulationError::Parameter(p) => parameter_error(py, p),
        SimulationError::Diverged { time, state, .. } => {
            let err = DivergenceError::new_err(e.to_string());
            let value = err.value(py);
            let _ = value.setattr("time", *time);
            let _ = value.setattr("state", PyArray1::from_slice(py, &state[..]));
            err
        }
        _ => PyRuntimeError::new_err(e.to_string()),
    }
}

/// A file error with its line, as [`FileError`].
pub fn file_error(py: Python<'_>, message: String, line: Option<usize>) -> PyErr {
    let err = FileError::new_err(message);
    let _ = err.value(py).setattr("line", line);
    err
}

/// A file's text, or an `OSError` naming the file.
pub fn read_text(path: &std::path::Path) -> PyResult<String> {
    std::fs::read_to_string(path)
        .map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("{}: {e}", path.display())))
}

/// `obj` as a float64 array: `numpy.asarray(obj)`, refused unless its dtype
/// is an integer or floating one, then cast to float64 (no copy if it is).
pub fn real_array<'py>(
    name: &str,
    obj: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let py = obj.py();
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        return Ok(a.clone());
    }
    let numpy = py.import("numpy")?;
    let array = numpy.call_method1("asarray", (obj,)).map_err(|e| {
        PyTypeError::new_err(format!(
            "{name}: expected an array-like of real numbers, got {} ({e})",
            type_name(obj)
        ))
    })?;
    let untyped = array.cast::<PyUntypedArray>()?;
    let dtype = untyped.dtype();
    if !matches!(dtype.kind(), b'i' | b'u' | b'f') {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected real numbers (an integer or floating dtype), got {} of dtype {dtype}",
            type_name(obj)
        )));
    }
    let cast = array.call_method1("astype", (numpy.getattr("float64")?,))?;
    Ok(cast.cast_into::<PyArrayDyn<f64>>()?)
}

/// The shape `obj` has as an array, as text (for the messages).
fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|n| n.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// `obj` as N floats: an array-like of real numbers of shape (N,).
pub fn floats<const N: usize>(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<[f64; N]> {
    let array = real_array(name, obj)?;
    let readonly = array.readonly();
    let view = readonly.as_array();
    if view.shape() != [N] {
        return Err(PyValueError::new_err(format!(
            "{name}: expected shape ({N},), got {}",
            shape_text(view.shape())
        )));
    }
    Ok(core::array::from_fn(|i| view[[i]]))
}

/// `obj` as a 3-vector ([`floats`]).
pub fn vector3(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vector3<f64>> {
    floats::<3>(name, obj).map(Vector3::from)
}

/// `obj` as a (3, 3) matrix (row i, column j): an array-like of real numbers.
pub fn matrix3(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Matrix3<f64>> {
    let array = real_array(name, obj)?;
    let readonly = array.readonly();
    let view = readonly.as_array();
    if view.shape() != [3, 3] {
        return Err(PyValueError::new_err(format!(
            "{name}: expected shape (3, 3), got {}",
            shape_text(view.shape())
        )));
    }
    Ok(Matrix3::from_fn(|i, j| view[[i, j]]))
}

/// One vector or a batch of them: shape (N,), or (n, N) along a leading axis.
pub enum Rows<const N: usize> {
    /// Shape (N,).
    One([f64; N]),
    /// Shape (n, N).
    Many(Vec<[f64; N]>),
}

impl<const N: usize> Rows<N> {
    /// The batch size (None for one vector).
    pub fn len(&self) -> Option<usize> {
        match self {
            Rows::One(_) => None,
            Rows::Many(v) => Some(v.len()),
        }
    }

    /// Row k (the one vector for every k).
    pub fn row(&self, k: usize) -> [f64; N] {
        match self {
            Rows::One(x) => *x,
            Rows::Many(v) => v[k],
        }
    }
}

/// `obj` as [`Rows`]: an array-like of real numbers of shape (N,) or (n, N).
pub fn rows<const N: usize>(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Rows<N>> {
    let array = real_array(name, obj)?;
    let readonly = array.readonly();
    let view = readonly.as_array();
    match view.shape() {
        [n] if *n == N => Ok(Rows::One(core::array::from_fn(|i| view[[i]]))),
        [n, m] if *m == N => Ok(Rows::Many(
            (0..*n)
                .map(|k| core::array::from_fn(|i| view[[k, i]]))
                .collect(),
        )),
        shape => Err(PyValueError::new_err(format!(
            "{name}: expected shape ({N},) or (n, {N}), got {}",
            shape_text(shape)
        ))),
    }
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "an object".into())
}

/// A vector as a new float64 array of shape (N,).
pub fn array1<'py, const N: usize>(
    py: Python<'py>,
    v: &SMatrix<f64, N, 1>,
) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// A matrix as a new float64 array of shape (R, C), row-major as printed.
pub fn array2<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &SMatrix<f64, R, C>,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((R, C), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// Rows of three as a new float64 array of shape (n, 3).
pub fn rows3<'py>(
    py: Python<'py>,
    rows: impl ExactSizeIterator<Item = [f64; 3]>,
) -> Bound<'py, PyArray2<f64>> {
    let n = rows.len();
    let flat: Vec<f64> = rows.flatten().collect();
    // Cannot fail: `flat` has exactly n·3 entries.
    Array2::from_shape_vec((n, 3), flat)
        .expect("n rows of 3")
        .into_pyarray(py)
}

/// The keyword arguments that are flags (bools), not numbers.
const FLAGS: [&str; 1] = ["anti_windup"];

/// The keyword arguments as `T`, by serde (pythonize), with `T`'s own
/// rules for unknown, missing and defaulted fields: a missing or unknown key,
/// or a value of the wrong kind, is a `TypeError` naming `what` and the key.
/// Domains are checked by the caller (the library's validation).
pub fn from_kwargs<T: serde::de::DeserializeOwned>(
    py: Python<'_>,
    what: &str,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<T> {
    // Numbers as the vectors are (real_array: no bool, no complex): an array
    // or a sequence becomes a list of floats, a bool is refused where a
    // number is meant (the flags, named in FLAGS, take bools only). Each key
    // is converted alone so that an error names it.
    let dict = PyDict::new(py);
    if let Some(kwargs) = kwargs {
        for (key, value) in kwargs.iter() {
            let name: String = key.extract()?;
            let value = if FLAGS.contains(&name.as_str()) {
                value
            } else if value.is_instance_of::<pyo3::types::PyBool>() {
                return Err(PyTypeError::new_err(format!(
                    "{what}: `{name}`: expected a number, got bool"
                )));
            } else if value.cast::<PyUntypedArray>().is_ok()
                || value.is_instance_of::<pyo3::types::PyList>()
                || value.is_instance_of::<pyo3::types::PyTuple>()
            {
                real_array(&format!("{what}: `{name}`"), &value)?.call_method0("tolist")?
            } else {
                value
            };
            dict.set_item(&key, &value)?;
        }
    }
    // serde_path_to_error names the key (and index) where conversion failed.
    let mut de = pythonize::Depythonizer::from_object(dict.as_any());
    serde_path_to_error::deserialize::<_, T>(&mut de).map_err(|e| {
        let path = e.path().to_string();
        if path == "." || path.is_empty() {
            PyTypeError::new_err(format!("{what}: {}", e.inner()))
        } else {
            PyTypeError::new_err(format!("{what}: `{path}`: {}", e.inner()))
        }
    })
}

/// `value` as a Python object by serde (pythonize): structs become dicts.
pub fn to_python<'py, T: serde::Serialize>(
    py: Python<'py>,
    value: &T,
) -> PyResult<Bound<'py, PyAny>> {
    pythonize::pythonize(py, value).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}
