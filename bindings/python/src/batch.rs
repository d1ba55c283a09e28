//! Batch evaluation along a leading axis, as NumPy users expect: every
//! vector argument of a map may be one vector, shape (N,), or a batch,
//! shape (n, N); the batched arguments must share n, the others are used for
//! every row. The loop runs in Rust with the GIL released, and the result
//! has the batch axis exactly when an argument had one.

use nalgebra::{SMatrix, Vector3};
use numpy::ndarray::{Array1, Array2, Array3};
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

/// Vectors as shape (N,) (no batch) or (n, N).
pub fn vectors_out<'py, const N: usize>(
    py: Python<'py>,
    n: Option<usize>,
    rows: Vec<[f64; N]>,
) -> Bound<'py, PyAny> {
    match n {
        None => Array1::from_iter(rows[0]).into_pyarray(py).into_any(),
        Some(n) => Array2::from_shape_fn((n, N), |(k, i)| rows[k][i])
            .into_pyarray(py)
            .into_any(),
    }
}

/// Matrices as shape (R, C) (no batch) or (n, R, C).
pub fn matrices_out<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    n: Option<usize>,
    m: Vec<SMatrix<f64, R, C>>,
) -> Bound<'py, PyAny> {
    match n {
        None => Array2::from_shape_fn((R, C), |(i, j)| m[0][(i, j)])
            .into_pyarray(py)
            .into_any(),
        Some(n) => Array3::from_shape_fn((n, R, C), |(k, i, j)| m[k][(i, j)])
            .into_pyarray(py)
            .into_any(),
    }
}

/// Numbers as a float (no batch) or shape (n,).
pub fn scalars_out<'py>(
    py: Python<'py>,
    n: Option<usize>,
    v: Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    Ok(match n {
        None => v[0].into_pyobject(py)?.into_any(),
        Some(_) => Array1::from_vec(v).into_pyarray(py).into_any(),
    })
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
