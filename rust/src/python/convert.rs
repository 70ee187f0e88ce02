//! Python values in, numpy arrays out: borrowing float64 arrays, reading the option and count
//! arguments (their allowed values are checked by the core, which names them), the result
//! arrays, and running a job with the GIL released while Ctrl-C is watched.

use super::errors::InvalidInputError;
use crate::engine::Run;
use crate::layout::ArrayRef;
use crate::policy;
use crate::Error;
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{
    IntoPyArray, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn,
    PyUntypedArrayMethods,
};
use pyo3::basic::CompareOp;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::pyclass::boolean_struct::True;
use pyo3::types::{PyBool, PyInt, PyString, PyTuple};
use pyo3::PyClass;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;

pub(crate) type F64Array<'py> = PyReadonlyArrayDyn<'py, f64>;
pub(crate) type Out<'py, T> = Bound<'py, PyArrayDyn<T>>;

/// The contiguous entries of `array`, or an error naming `arg`.
pub(crate) fn entries<'a>(arg: &str, array: &'a F64Array<'_>) -> PyResult<&'a [f64]> {
    array.as_slice().map_err(|_| {
        InvalidInputError::new_err(format!("{arg}: expected a C-contiguous float64 array"))
    })
}

/// Borrows `array` as a core array.
pub(crate) fn borrow<'a>(arg: &str, array: &'a F64Array<'_>) -> PyResult<ArrayRef<'a>> {
    Ok(ArrayRef::new(entries(arg, array)?, array.shape()))
}

/// `value` as the option `parse` reads; a value that is not a string is refused as an unknown
/// name is, naming what is allowed (the empty name is never one) and showing what came.
pub(crate) fn text<T>(
    value: &Bound<'_, PyAny>,
    parse: impl Fn(&str) -> crate::Result<T>,
) -> PyResult<T> {
    match value.cast::<PyString>() {
        Ok(name) => Ok(parse(&name.to_cow()?)?),
        Err(_) => Err(shown(parse("").err(), value)?),
    }
}

/// The core's refusal `error` of an option, showing `value` as Python prints it.
fn shown(error: Option<Error>, value: &Bound<'_, PyAny>) -> PyResult<PyErr> {
    Ok(match error {
        Some(Error::BadOption { arg, allowed, .. }) => Error::BadOption {
            arg,
            allowed,
            got: value.repr()?.to_string(),
        }
        .into(),
        Some(other) => other.into(),
        None => internal(&"an option accepted a value it cannot read"),
    })
}

/// An integer argument (numpy integers too, not a bool) checked by `check`; anything else is
/// refused as `check` refuses 0 (no count allows it), showing what came.
pub(crate) fn count<T>(
    value: &Bound<'_, PyAny>,
    check: impl Fn(i64) -> crate::Result<T>,
) -> PyResult<T> {
    let integer = if value.is_instance_of::<PyBool>() {
        None
    } else if value.is_instance_of::<PyInt>() {
        value.extract::<i64>().ok() // the common case, without a call into Python
    } else {
        let index = value.call_method0("__index__").ok();
        index.and_then(|i| i.extract::<i64>().ok())
    };
    match integer {
        Some(k) => Ok(check(k)?),
        None => Err(shown(check(0).err(), value)?),
    }
}

/// `threads`: None (the default pool) or a count the core accepts.
pub(crate) fn threads(value: Option<&Bound<'_, PyAny>>) -> PyResult<Option<usize>> {
    match value {
        None => Ok(None),
        Some(v) if v.is_none() => Ok(None),
        Some(v) => count(v, |k| policy::threads(Some(k))),
    }
}

/// `==` and `!=` of a frozen value with `other`, by `same` on the other's core value; other
/// types and orders are NotImplemented, as Python's own values do.
pub(crate) fn equality<T>(
    other: &Bound<'_, PyAny>,
    op: CompareOp,
    same: impl FnOnce(&T) -> bool,
) -> PyResult<Py<PyAny>>
where
    T: PyClass<Frozen = True> + Sync,
{
    let py = other.py();
    let Ok(other) = other.cast::<T>() else {
        return Ok(py.NotImplemented());
    };
    let equal = match op {
        CompareOp::Eq => same(other.get()),
        CompareOp::Ne => !same(other.get()),
        _ => return Ok(py.NotImplemented()),
    };
    Ok(PyBool::new(py, equal).to_owned().into_any().unbind())
}

/// The planarik internal error for a panic: no panic crosses into Python.
pub(crate) fn panicked() -> PyErr {
    PyRuntimeError::new_err("planarik internal error: the core panicked (a bug; please report it)")
}

/// An error that would be planarik's bug, not the caller's.
pub(crate) fn internal(error: &dyn std::fmt::Display) -> PyErr {
    PyRuntimeError::new_err(format!("planarik internal error: {error}"))
}

/// Runs `job` on `threads`, with the GIL released when `release` (a job of microseconds would
/// spend more on releasing it than it frees), asking Python now and then whether a signal
/// (Ctrl-C) arrived; if so the job stops and the signal's exception is raised.
pub(crate) fn detached<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    release: bool,
    job: impl FnOnce(&Run<'_>) -> crate::Result<T> + Send,
) -> PyResult<T> {
    let raised: Mutex<Option<PyErr>> = Mutex::new(None);
    let interrupted = || {
        Python::attach(|py| match py.check_signals() {
            Ok(()) => false,
            Err(error) => {
                *raised.lock().unwrap_or_else(|e| e.into_inner()) = Some(error);
                true
            }
        })
    };
    let run = Run {
        threads,
        path: None,
        interrupted: &interrupted,
    };
    let guarded = || catch_unwind(AssertUnwindSafe(|| job(&run)));
    let outcome = if release {
        py.detach(guarded)
    } else {
        guarded()
    };
    match outcome {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(Error::Interrupted)) => {
            let raised = raised.lock().unwrap_or_else(|e| e.into_inner()).take();
            Err(raised.unwrap_or_else(|| Error::Interrupted.into()))
        }
        Ok(Err(error)) => Err(error.into()),
        Err(_) => Err(panicked()),
    }
}

/// A new zeroed numpy array for the core to fill. numpy's allocator asks the kernel for huge
/// pages for large arrays (a Rust `Vec` gets 4 KiB pages), so writing a big result costs a
/// fraction of the page faults, and the array is handed back with no copy. Made through
/// `numpy.zeros`, so an allocation that fails is a `MemoryError`, not a panic.
pub(crate) fn zeros<'py, T: numpy::Element>(
    py: Python<'py>,
    shape: &[usize],
) -> PyResult<Out<'py, T>> {
    let shape = PyTuple::new(py, shape)?;
    let array = py
        .import("numpy")?
        .call_method1("zeros", (shape, numpy::dtype::<T>(py)))?;
    Ok(array.cast_into::<PyArrayDyn<T>>()?)
}

/// Write access to an array made by [`zeros`] (nothing else can hold it yet).
pub(crate) fn writer<'py, T: numpy::Element>(
    array: &Out<'py, T>,
) -> PyResult<PyReadwriteArrayDyn<'py, T>> {
    array.try_readwrite().map_err(|e| internal(&e))
}

/// The entries of a C-contiguous array being written.
pub(crate) fn slice_mut<'a, T: numpy::Element>(
    array: &'a mut PyReadwriteArrayDyn<'_, T>,
) -> PyResult<&'a mut [T]> {
    array.as_slice_mut().map_err(|e| internal(&e))
}

/// A new numpy array of `shape` owning `data` (no copy).
pub(crate) fn to_numpy<'py, T: numpy::Element>(
    py: Python<'py>,
    shape: &[usize],
    data: Vec<T>,
) -> PyResult<Out<'py, T>> {
    let array = ArrayD::from_shape_vec(IxDyn(shape), data).map_err(|e| internal(&e))?;
    Ok(array.into_pyarray(py))
}
