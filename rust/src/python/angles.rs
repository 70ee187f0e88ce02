//! The angle predicates of the core as Python functions: the one wrap and the one joint-limit
//! test, over arrays of any shape (plots, compare, URDF and the CLI use these).

use super::convert::{borrow, entries, slice_mut, writer, zeros, F64Array, Out};
use crate::api;
use crate::layout::shape_error;
use crate::limits::Limits;
use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;

/// Each angle of `angles` (any shape) wrapped to `(-pi, pi]`; NaN stays NaN.
#[pyfunction]
pub(crate) fn wrap_angles<'py>(py: Python<'py>, angles: F64Array<'py>) -> PyResult<Out<'py, f64>> {
    let wrapped = zeros::<f64>(py, angles.shape())?;
    {
        let mut wrapped_rw = writer(&wrapped)?;
        api::wrap_into(entries("angles", &angles)?, slice_mut(&mut wrapped_rw)?)?;
    }
    Ok(wrapped)
}

/// How far each joint angle of `theta` `(..., n)` is outside `limits` `(n, 2)`, radians.
#[pyfunction]
pub(crate) fn limit_violations<'py>(
    py: Python<'py>,
    theta: F64Array<'py>,
    limits: F64Array<'py>,
) -> PyResult<Out<'py, f64>> {
    let n = match limits.shape() {
        [n, 2] => *n,
        other => return Err(shape_error("limits", "(n, 2)", other).into()),
    };
    let limits = Limits::new(n, entries("limits", &limits)?)?;
    let violations = zeros::<f64>(py, theta.shape())?;
    {
        let mut violations_rw = writer(&violations)?;
        let out = slice_mut(&mut violations_rw)?;
        api::limit_violations_into(&limits, borrow("theta", &theta)?, out)?;
    }
    Ok(violations)
}
