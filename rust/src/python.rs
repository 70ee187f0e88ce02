//! The Python binding `planarik._core`: converts numpy arrays to slices, runs the core with the
//! GIL released, and turns core errors into planarik's exceptions. No math lives here.

use crate::batch::{self, Seeding, Unreachable};
use crate::manipulability::Wrt;
use crate::shapes::{self, check_lengths_shape, ArrayRef};
use crate::single;
use crate::validate::check_threads;
use crate::{Chain, Error};
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{
    IntoPyArray, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::panic::{catch_unwind, AssertUnwindSafe};

type F64Array<'py> = PyReadonlyArrayDyn<'py, f64>;
type Out<'py, T> = Bound<'py, PyArrayDyn<T>>;

/// The contiguous entries of `array`, or a planarik error naming `arg`.
fn entries<'a>(py: Python<'_>, arg: &str, array: &'a F64Array<'_>) -> PyResult<&'a [f64]> {
    array.as_slice().map_err(|_| {
        exception(
            py,
            "InvalidInputError",
            format!("{arg}: expected a C-contiguous float64 array"),
        )
    })
}

/// Borrows `array` as a core array.
fn borrow<'a>(py: Python<'_>, arg: &str, array: &'a F64Array<'_>) -> PyResult<ArrayRef<'a>> {
    Ok(ArrayRef::new(entries(py, arg, array)?, array.shape()))
}

/// The validated arm of `lengths`.
fn chain_of(py: Python<'_>, lengths: &F64Array<'_>) -> PyResult<Chain> {
    check_lengths_shape(lengths.shape()).map_err(|e| to_pyerr(py, e))?;
    Chain::new(entries(py, "lengths", lengths)?).map_err(|e| to_pyerr(py, e))
}

/// Runs `job` with the GIL released; a core error or a panic becomes a Python exception.
fn detached<T: Send>(py: Python<'_>, job: impl FnOnce() -> crate::Result<T> + Send) -> PyResult<T> {
    let outcome = py.detach(|| catch_unwind(AssertUnwindSafe(job)));
    settle(py, outcome)
}

/// A core result, or the exception for its error or panic: no panic crosses into Python.
fn settle<T>(py: Python<'_>, outcome: std::thread::Result<crate::Result<T>>) -> PyResult<T> {
    match outcome {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(error)) => Err(to_pyerr(py, error)),
        Err(_) => Err(PyRuntimeError::new_err(
            "planarik internal error: the core panicked (a bug; please report it)",
        )),
    }
}

/// An instance of `planarik.errors.<class>` with `message`; plain `ValueError` if that module
/// cannot be imported (the core used on its own).
fn exception(py: Python<'_>, class: &str, message: String) -> PyErr {
    exception_with(py, class, message, |_| Ok(()))
}

/// As [`exception`], with keyword attributes that `details` puts in a dict.
fn exception_with(
    py: Python<'_>,
    class: &str,
    message: String,
    details: impl FnOnce(&Bound<'_, PyDict>) -> PyResult<()>,
) -> PyErr {
    let built = py
        .import("planarik.errors")
        .and_then(|module| module.getattr(class))
        .and_then(|cls| {
            let kwargs = PyDict::new(py);
            details(&kwargs)?;
            cls.call((message.clone(),), Some(&kwargs))
        });
    match built {
        Ok(instance) => PyErr::from_value(instance),
        Err(_) => PyValueError::new_err(message),
    }
}

/// The planarik exception for a core error.
fn to_pyerr(py: Python<'_>, error: Error) -> PyErr {
    let message = error.to_string();
    let class = match error {
        Error::Shape { .. } | Error::TooFewLinks { .. } => "ShapeError",
        Error::NonFinite { .. } | Error::NonPositiveLength { .. } | Error::BadOption { .. } => {
            "InvalidInputError"
        }
        Error::ThreadPool(_) => "PlanarikError",
        Error::ReachOverflow => "InvalidInputError",
        Error::Unreachable {
            index,
            distance,
            inner,
            outer,
            ..
        } => {
            return exception_with(py, "UnreachableTargetError", message, |kwargs| {
                // A single target has no index.
                kwargs.set_item("index", (!index.is_empty()).then_some(index))?;
                kwargs.set_item("distance", distance)?;
                kwargs.set_item("inner", inner)?;
                kwargs.set_item("outer", outer)
            });
        }
    };
    exception(py, class, message)
}

/// A new zeroed numpy array for the core to fill. numpy's allocator asks the kernel for huge
/// pages for large arrays (a Rust `Vec` gets 4 KiB pages), so writing a big result costs a
/// fraction of the page faults, and the array is handed back with no copy.
fn zeros<'py, T: numpy::Element>(py: Python<'py>, shape: &[usize]) -> Out<'py, T> {
    PyArrayDyn::<T>::zeros(py, IxDyn(shape), false)
}

/// Write access to an array made by [`zeros`] (nothing else can hold it yet).
fn writer<'py, T: numpy::Element>(array: &Out<'py, T>) -> PyResult<PyReadwriteArrayDyn<'py, T>> {
    array.try_readwrite().map_err(|e| internal(&e))
}

/// The entries of a C-contiguous array being written.
fn slice_mut<'a, T: numpy::Element>(
    array: &'a mut PyReadwriteArrayDyn<'_, T>,
) -> PyResult<&'a mut [T]> {
    array.as_slice_mut().map_err(|e| internal(&e))
}

/// An error that would be planarik's bug, not the caller's.
fn internal(error: &dyn std::fmt::Display) -> PyErr {
    PyRuntimeError::new_err(format!("planarik internal error: {error}"))
}

/// A new numpy array of `shape` owning `data` (no copy).
fn to_numpy<'py, T: numpy::Element>(
    py: Python<'py>,
    shape: &[usize],
    data: Vec<T>,
) -> PyResult<Out<'py, T>> {
    let array = ArrayD::from_shape_vec(IxDyn(shape), data).map_err(|e| internal(&e))?;
    Ok(array.into_pyarray(py))
}

/// Options that are checked before any work.
fn threads_of(py: Python<'_>, threads: Option<i64>) -> PyResult<Option<usize>> {
    check_threads(threads).map_err(|e| to_pyerr(py, e))
}

#[pyfunction]
#[pyo3(signature = (lengths, seeds, targets, unreachable = "nan", threads = None))]
fn solve_batch<'py>(
    py: Python<'py>,
    lengths: F64Array<'py>,
    seeds: F64Array<'py>,
    targets: F64Array<'py>,
    unreachable: &str,
    threads: Option<i64>,
) -> PyResult<(Out<'py, f64>, Out<'py, u8>)> {
    let chain = chain_of(py, &lengths)?;
    let policy = Unreachable::parse(unreachable).map_err(|e| to_pyerr(py, e))?;
    let threads = threads_of(py, threads)?;
    let (seeds, targets) = (
        borrow(py, "seeds", &seeds)?,
        borrow(py, "targets", &targets)?,
    );
    let (_, rows) = shapes::solve_inputs(chain.n(), seeds, targets).map_err(|e| to_pyerr(py, e))?;
    let (q, status) = (
        zeros::<f64>(py, &[rows, chain.n()]),
        zeros::<u8>(py, &[rows]),
    );
    {
        let (mut q_rw, mut status_rw) = (writer(&q)?, writer(&status)?);
        let (q_out, status_out) = (slice_mut(&mut q_rw)?, slice_mut(&mut status_rw)?);
        detached(py, || {
            batch::solve_batch_into(&chain, seeds, targets, policy, threads, q_out, status_out)
        })?;
    }
    Ok((q, status))
}

#[pyfunction]
#[pyo3(signature = (
    lengths, q0, paths, seeding = "initial", unreachable = "nan", threads = None, one_path = false
))]
#[allow(clippy::too_many_arguments)] // the Python signature, keyword options included
fn plan_batch<'py>(
    py: Python<'py>,
    lengths: F64Array<'py>,
    q0: F64Array<'py>,
    paths: F64Array<'py>,
    seeding: &str,
    unreachable: &str,
    threads: Option<i64>,
    one_path: bool,
) -> PyResult<(Out<'py, f64>, Out<'py, f64>, Out<'py, u8>)> {
    let chain = chain_of(py, &lengths)?;
    let seeding = Seeding::parse(seeding).map_err(|e| to_pyerr(py, e))?;
    let policy = Unreachable::parse(unreachable).map_err(|e| to_pyerr(py, e))?;
    let threads = threads_of(py, threads)?;
    let (q0, paths) = (borrow(py, "q0", &q0)?, borrow(py, "paths", &paths)?);
    // `PlanarArm.plan` takes one `path`: its errors should say so.
    let named = |e: Error| {
        if one_path {
            e.renamed("paths", "path")
        } else {
            e
        }
    };
    let layout = shapes::plan_inputs(chain.n(), q0, paths).map_err(|e| to_pyerr(py, named(e)))?;
    let (b, m) = (layout.batch, layout.points);
    let q = zeros::<f64>(py, &[b, m, chain.n()]);
    let (manipulability, status) = (zeros::<f64>(py, &[b, m]), zeros::<u8>(py, &[b, m]));
    {
        let (mut q_rw, mut m_rw) = (writer(&q)?, writer(&manipulability)?);
        let mut status_rw = writer(&status)?;
        let out = batch::PlanOut {
            link_angles: slice_mut(&mut q_rw)?,
            manipulability: slice_mut(&mut m_rw)?,
            status: slice_mut(&mut status_rw)?,
        };
        detached(py, || {
            batch::plan_batch_into(&chain, q0, paths, seeding, policy, threads, out).map_err(named)
        })?;
    }
    Ok((q, manipulability, status))
}

#[pyfunction]
#[pyo3(signature = (lengths, q, wrt = "link", threads = None))]
fn manipulability<'py>(
    py: Python<'py>,
    lengths: F64Array<'py>,
    q: F64Array<'py>,
    wrt: &str,
    threads: Option<i64>,
) -> PyResult<Out<'py, f64>> {
    let chain = chain_of(py, &lengths)?;
    let wrt = Wrt::parse(wrt).map_err(|e| to_pyerr(py, e))?;
    let threads = threads_of(py, threads)?;
    let q = borrow(py, "q", &q)?;
    shapes::pose_rows(chain.n(), q.shape).map_err(|e| to_pyerr(py, e))?;
    let values = zeros::<f64>(py, &q.shape[..q.shape.len() - 1]);
    {
        let mut values_rw = writer(&values)?;
        let out = slice_mut(&mut values_rw)?;
        detached(py, || {
            batch::manipulability_batch_into(&chain, q, wrt, threads, out)
        })?;
    }
    Ok(values)
}

#[pyfunction]
#[pyo3(signature = (lengths, q, threads = None))]
fn forward_kinematics<'py>(
    py: Python<'py>,
    lengths: F64Array<'py>,
    q: F64Array<'py>,
    threads: Option<i64>,
) -> PyResult<Out<'py, f64>> {
    let chain = chain_of(py, &lengths)?;
    let threads = threads_of(py, threads)?;
    let q = borrow(py, "q", &q)?;
    shapes::pose_rows(chain.n(), q.shape).map_err(|e| to_pyerr(py, e))?;
    let mut shape = q.shape[..q.shape.len() - 1].to_vec();
    shape.extend([chain.n() + 1, 2]);
    let points = zeros::<f64>(py, &shape);
    {
        let mut points_rw = writer(&points)?;
        let out = slice_mut(&mut points_rw)?;
        detached(py, || {
            batch::forward_kinematics_batch_into(&chain, q, threads, out)
        })?;
    }
    Ok(points)
}

#[pyfunction]
#[pyo3(signature = (lengths, seed, target, unreachable = "raise"))]
fn solve_one<'py>(
    py: Python<'py>,
    lengths: F64Array<'py>,
    seed: F64Array<'py>,
    target: F64Array<'py>,
    unreachable: &str,
) -> PyResult<(Out<'py, f64>, Out<'py, f64>, u8)> {
    let chain = chain_of(py, &lengths)?;
    let policy = Unreachable::parse(unreachable).map_err(|e| to_pyerr(py, e))?;
    let (seed, target) = (borrow(py, "seed", &seed)?, borrow(py, "target", &target)?);
    // Microseconds of work: releasing the GIL would cost more than it frees.
    let outcome = catch_unwind(|| single::solve_one(&chain, seed, target, policy));
    let single = settle(py, outcome)?;
    let n = chain.n();
    Ok((
        to_numpy(py, &[n], single.link_angles)?,
        to_numpy(py, &[n + 1, 2], single.joint_points)?,
        single.status as u8,
    ))
}

#[pyfunction]
fn reach(py: Python<'_>, lengths: F64Array<'_>) -> PyResult<(f64, f64)> {
    let chain = chain_of(py, &lengths)?;
    Ok(chain.workspace())
}

/// The compiled core of planarik; use the `planarik` package instead.
#[pymodule]
mod _core {
    #[pymodule_export]
    use super::{forward_kinematics, manipulability, plan_batch, reach, solve_batch, solve_one};

    use pyo3::prelude::*;

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("__version__", env!("CARGO_PKG_VERSION"))
    }
}
