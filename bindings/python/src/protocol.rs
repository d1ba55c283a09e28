//! The Python protocols the classes share: a `repr` that reads as the call
//! that makes the object, a hash consistent with `==`, and the pieces of
//! pickling (`copy.deepcopy` goes the same way).

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

/// `Name(key=value, …)`, each value by Python's own `repr` (NumPy arrays as
/// lists, so the text evaluates back to an equal object).
pub fn call_repr(
    name: &str,
    args: &[Bound<'_, PyAny>],
    kwargs: &Bound<'_, PyDict>,
) -> PyResult<String> {
    let mut parts: Vec<String> = Vec::new();
    for a in args {
        parts.push(plain(a)?.repr()?.to_string());
    }
    for (k, v) in kwargs.iter() {
        parts.push(format!("{}={}", k.str()?, plain(&v)?.repr()?));
    }
    Ok(format!("{name}({})", parts.join(", ")))
}

/// A NumPy array as a list (its repr then reads as plain Python), anything
/// else as it is.
fn plain<'py>(v: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    if v.hasattr("tolist")? && v.hasattr("dtype")? {
        v.call_method0("tolist")
    } else {
        Ok(v.clone())
    }
}

/// A hash of a dict's items, lists and tuples of numbers hashed as tuples:
/// equal dicts (as `==` on the classes compares them) hash alike, -0.0 and
/// 0.0 included; a NaN hashes as None, so an object holding one hashes the
/// same twice (Python hashes a NaN float by identity).
pub fn dict_hash<'py>(dict: &Bound<'py, PyDict>) -> PyResult<isize> {
    let py = dict.py();
    let plain = |v: Bound<'py, PyAny>| -> Bound<'py, PyAny> {
        match v.extract::<f64>() {
            Ok(x) if x.is_nan() => py.None().into_bound(py),
            _ => v,
        }
    };
    let mut items: Vec<Bound<'py, PyAny>> = Vec::new();
    for (k, v) in dict.iter() {
        let v = if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
            let entries: Vec<Bound<'py, PyAny>> = v
                .try_iter()?
                .map(|e| e.map(plain))
                .collect::<PyResult<_>>()?;
            PyTuple::new(py, entries)?.into_any()
        } else {
            plain(v)
        };
        items.push(PyTuple::new(py, [k, v])?.into_any());
    }
    PyTuple::new(py, items)?.hash()
}

/// What `__getnewargs_ex__` returns: positional and keyword arguments of
/// `__new__` that rebuild the object.
pub fn new_args<'py>(
    py: Python<'py>,
    args: Vec<Bound<'py, PyAny>>,
    kwargs: Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyTuple>> {
    PyTuple::new(py, [PyTuple::new(py, args)?.into_any(), kwargs.into_any()])
}
