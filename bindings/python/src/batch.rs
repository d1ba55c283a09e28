//! Batch evaluation along a leading axis, as NumPy users expect: every
//! vector argument of a map may be one vector, shape (N,), or a batch,
//! shape (n, N); the batched arguments must share n, the others are used for
//! every row. The loop runs in Rust with the GIL released, and the result
//! has the batch axis exactly when an argument had one.

use nalgebra::{SMatrix, Vector3};
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::convert::{real_array, Rows};

/// The batch size the arguments share: None if none is batched; a
/// `ValueError` naming two arguments whose sizes differ.
pub fn common_len(args: &[(&str, Option<usize>)]) -> PyResult<Option<usize>> {
    let mut seen: Option<(&str, usize)> = None;
    for &(name, len) in args {
        if let Some(n) = len {
            match seen {
                Some((first, m)) if m != n => {
                    return Err(PyValueError::new_err(format!(
                        "{name}: a batch of {n} rows, but {first} has {m}"
                    )))
                }
                None => seen = Some((name, n)),
                _ => {}
            }
        }
    }
    Ok(seen.map(|(_, n)| n))
}

/// `obj` as one time or a batch of times: a real number, or an array-like of
/// shape (n,).
pub fn times(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Rows<1>> {
    let array: Bound<'_, PyArrayDyn<f64>> = real_array(name, obj)?;
    let readonly = array.readonly();
    let view = readonly.as_array();
    match view.shape() {
        [] => Ok(Rows::One([view[[] as [usize; 0]]])),
        [n] => Ok(Rows::Many((0..*n).map(|k| [view[[k]]]).collect())),
        shape => Err(PyValueError::new_err(format!(
            "{name}: expected a number or shape (n,), got {} dimensions",
            shape.len()
        ))),
    }
}

/// Row k of a 3-vector batch as a nalgebra vector.
pub fn v3(rows: &Rows<3>, k: usize) -> Vector3<f64> {
    Vector3::from(rows.row(k))
}

/// Vectors as an array of shape (N,) (no batch) or (n, N), built in Rust
/// alone (so inside the GIL-free part of a call).
pub fn vectors_array<const N: usize>(n: Option<usize>, rows: &[[f64; N]]) -> ArrayD<f64> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    let shape = match n {
        None => vec![N],
        Some(n) => vec![n, N],
    };
    // Cannot fail: `flat` has exactly n·N entries.
    ArrayD::from_shape_vec(IxDyn(&shape), flat).expect("n rows of N")
}

/// Matrices as an array of shape (R, C) (no batch) or (n, R, C), row-major
/// as printed, built in Rust alone.
pub fn matrices_array<const R: usize, const C: usize>(
    n: Option<usize>,
    m: &[SMatrix<f64, R, C>],
) -> ArrayD<f64> {
    let flat: Vec<f64> = m
        .iter()
        .flat_map(|a| (0..R).flat_map(move |i| (0..C).map(move |j| a[(i, j)])))
        .collect();
    let shape = match n {
        None => vec![R, C],
        Some(n) => vec![n, R, C],
    };
    // Cannot fail: `flat` has exactly n·R·C entries.
    ArrayD::from_shape_vec(IxDyn(&shape), flat).expect("n matrices of R x C")
}

/// An array built in Rust as a NumPy array (no copy).
pub fn to_py<'py>(py: Python<'py>, a: ArrayD<f64>) -> Bound<'py, PyAny> {
    a.into_pyarray(py).into_any()
}

/// `obj` as one item of `T` or a sequence of them (a list or tuple), by `get`.
pub fn one_or_many<T>(
    name: &str,
    what: &str,
    obj: &Bound<'_, PyAny>,
    get: impl Fn(&Bound<'_, PyAny>) -> Option<T>,
) -> PyResult<(Option<usize>, Vec<T>)> {
    if let Some(x) = get(obj) {
        return Ok((None, vec![x]));
    }
    let wrong = || PyTypeError::new_err(format!("{name}: expected a {what} or a sequence of them"));
    if obj.is_instance_of::<pyo3::types::PyString>() {
        return Err(wrong());
    }
    let items: Vec<Bound<'_, PyAny>> = obj
        .try_iter()
        .map_err(|_| wrong())?
        .collect::<PyResult<_>>()?;
    let all = items
        .iter()
        .map(&get)
        .collect::<Option<Vec<T>>>()
        .ok_or_else(wrong)?;
    Ok((Some(all.len()), all))
}
