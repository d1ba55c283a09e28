//! NumPy arrays and Python values in and out, and the library's errors as
//! Python exceptions.
//!
//! An argument named `eta` that is a NumPy array must be float64 (else
//! `TypeError`) of shape (3,) (else `ValueError`); a list or tuple of three
//! numbers is accepted too. Every message names the argument.

use nalgebra::{Matrix3, SMatrix, Vector3};
use numpy::ndarray::Array2;
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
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
/// budget as `RuntimeError`.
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
        SimulationError::StepBudgetExceeded { .. } => PyRuntimeError::new_err(e.to_string()),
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

/// `obj` as N floats: a float64 NumPy array of shape (N,) or a sequence of N numbers.
pub fn floats<const N: usize>(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<[f64; N]> {
    if let Ok(array) = obj.cast::<PyUntypedArray>() {
        let dtype = array.dtype();
        if !dtype.is_equiv_to(&numpy::dtype::<f64>(obj.py())) {
            return Err(PyTypeError::new_err(format!(
                "{name}: expected a float64 array, got dtype {dtype}"
            )));
        }
        if array.shape() != [N] {
            return Err(PyValueError::new_err(format!(
                "{name}: expected shape ({N},), got {:?}",
                array.shape()
            )));
        }
        let typed = array.cast::<PyArray1<f64>>()?.readonly();
        let view = typed.as_array();
        return Ok(core::array::from_fn(|i| view[i]));
    }
    let values: Vec<f64> = obj.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "{name}: expected a float64 array of shape ({N},) or {N} numbers, got {}",
            type_name(obj)
        ))
    })?;
    values.try_into().map_err(|v: Vec<f64>| {
        PyValueError::new_err(format!("{name}: expected {N} numbers, got {}", v.len()))
    })
}

/// `obj` as a 3-vector ([`floats`]).
pub fn vector3(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vector3<f64>> {
    floats::<3>(name, obj).map(Vector3::from)
}

/// `obj` as a float64 (3, 3) array (row i, column j).
pub fn matrix3(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Matrix3<f64>> {
    let array = obj.cast::<PyUntypedArray>().map_err(|_| {
        PyTypeError::new_err(format!(
            "{name}: expected a float64 array of shape (3, 3), got {}",
            type_name(obj)
        ))
    })?;
    if !array.dtype().is_equiv_to(&numpy::dtype::<f64>(obj.py())) {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected a float64 array, got dtype {}",
            array.dtype()
        )));
    }
    if array.shape() != [3, 3] {
        return Err(PyValueError::new_err(format!(
            "{name}: expected shape (3, 3), got {:?}",
            array.shape()
        )));
    }
    let typed = array.cast::<PyArray2<f64>>()?.readonly();
    let view = typed.as_array();
    Ok(Matrix3::from_fn(|i, j| view[(i, j)]))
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

/// The keyword arguments as `T`, by serde (pythonize), with `T`'s own
/// rules for unknown, missing and defaulted fields: a missing or unknown key,
/// or a value of the wrong kind, is a `TypeError` naming `what` and the key.
/// Domains are checked by the caller (the library's validation).
pub fn from_kwargs<T: serde::de::DeserializeOwned>(
    py: Python<'_>,
    what: &str,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<T> {
    // NumPy arrays become lists first (serde sees sequences of floats); each
    // key is converted alone so that an error names it.
    let dict = PyDict::new(py);
    if let Some(kwargs) = kwargs {
        for (key, value) in kwargs.iter() {
            let value = if value.cast::<PyUntypedArray>().is_ok() {
                value.call_method0("tolist")?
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
