//! The Python binding `planarik._core`: a frozen `Arm` holding the validated chain, whose
//! methods borrow numpy arrays, run the engine with the GIL released (and stop it on Ctrl-C),
//! and return new numpy arrays. Core errors become planarik's exceptions through one `From`.
//! No math lives here.

use crate::api::{self, PlanOut, Redundancy};
use crate::dispatch::SimdPath;
use crate::engine::Run;
use crate::kernel::Wrt;
use crate::layout::{check_lengths_shape, ArrayRef};
use crate::limits::Limits;
use crate::objective::Objective;
use crate::policy::{self, Seeding, Unreachable};
use crate::{Chain, Error};
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{
    IntoPyArray, PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;

pyo3::import_exception!(planarik.errors, PlanarikError);
pyo3::import_exception!(planarik.errors, InvalidInputError);
pyo3::import_exception!(planarik.errors, ShapeError);
pyo3::import_exception!(planarik.errors, UnreachableTargetError);

impl From<Error> for PyErr {
    fn from(error: Error) -> PyErr {
        let message = error.to_string();
        match error {
            Error::Shape { .. } | Error::TooFewLinks { .. } => ShapeError::new_err(message),
            Error::NonFinite { .. }
            | Error::NonPositiveLength { .. }
            | Error::BadOption { .. }
            | Error::BadLimits { .. }
            | Error::BadObjective { .. }
            | Error::ReachOverflow => InvalidInputError::new_err(message),
            Error::ThreadPool(_) => PlanarikError::new_err(message),
            Error::Interrupted => PyKeyboardInterrupt::new_err(message),
            Error::Unreachable {
                index,
                distance,
                inner,
                outer,
                ..
            } => {
                let index = (!index.is_empty()).then_some(index); // a single target has none
                UnreachableTargetError::new_err((message, index, distance, inner, outer))
            }
        }
    }
}

type F64Array<'py> = PyReadonlyArrayDyn<'py, f64>;
type Out<'py, T> = Bound<'py, PyArrayDyn<T>>;

/// The contiguous entries of `array`, or an error naming `arg`.
fn entries<'a>(arg: &str, array: &'a F64Array<'_>) -> PyResult<&'a [f64]> {
    array.as_slice().map_err(|_| {
        InvalidInputError::new_err(format!("{arg}: expected a C-contiguous float64 array"))
    })
}

/// Borrows `array` as a core array.
fn borrow<'a>(arg: &str, array: &'a F64Array<'_>) -> PyResult<ArrayRef<'a>> {
    Ok(ArrayRef::new(entries(arg, array)?, array.shape()))
}

/// The planarik internal error for a panic: no panic crosses into Python.
fn panicked() -> PyErr {
    PyRuntimeError::new_err("planarik internal error: the core panicked (a bug; please report it)")
}

/// Runs `job` with the GIL released on `threads`, asking Python between blocks whether a signal
/// (Ctrl-C) arrived; if so the job stops and the signal's exception is raised.
fn detached<T: Send>(
    py: Python<'_>,
    threads: Option<i64>,
    job: impl FnOnce(&Run<'_>) -> crate::Result<T> + Send,
) -> PyResult<T> {
    let threads = policy::threads(threads)?;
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
    let outcome = py.detach(|| catch_unwind(AssertUnwindSafe(|| job(&run))));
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
fn zeros<'py, T: numpy::Element>(py: Python<'py>, shape: &[usize]) -> PyResult<Out<'py, T>> {
    let shape = PyTuple::new(py, shape)?;
    let array = py
        .import("numpy")?
        .call_method1("zeros", (shape, numpy::dtype::<T>(py)))?;
    Ok(array.cast_into::<PyArrayDyn<T>>()?)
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
fn to_numpy<'py>(py: Python<'py>, shape: &[usize], data: Vec<f64>) -> PyResult<Out<'py, f64>> {
    let array = ArrayD::from_shape_vec(IxDyn(shape), data).map_err(|e| internal(&e))?;
    Ok(array.into_pyarray(py))
}

/// An objective as the Python layer passes it: `(measure, limit_margin, rest, rest_weight)`.
type ObjectiveArgs<'py> = (Option<String>, f64, Option<F64Array<'py>>, f64);

/// The validated objective of `args` for an arm of `n` links.
fn objective_of(n: usize, args: Option<ObjectiveArgs<'_>>) -> PyResult<Option<Objective>> {
    let Some((measure, limit_margin, rest, rest_weight)) = args else {
        return Ok(None);
    };
    let measure = match measure.as_deref() {
        None => None,
        Some(name) => Some(Wrt::parse(name).map_err(|_| Error::BadObjective {
            field: "manipulability",
            message: format!("expected 'link', 'joint' or None, got {name:?}"),
        })?),
    };
    let rest = match rest {
        None => None,
        Some(array) if array.ndim() == 1 => Some(entries("objective.rest", &array)?.to_vec()),
        Some(array) => {
            return Err(Error::BadObjective {
                field: "rest",
                message: format!(
                    "expected shape ({n},), got {}",
                    crate::layout::format_shape(array.shape())
                ),
            }
            .into())
        }
    };
    Ok(Some(Objective::new(
        n,
        measure,
        limit_margin,
        rest,
        rest_weight,
    )?))
}

/// `starts` checked: an integer in 1..=1024.
fn starts_of(starts: i64) -> PyResult<usize> {
    match starts {
        1..=1024 => Ok(starts as usize),
        _ => Err(Error::BadOption {
            arg: "starts",
            allowed: "an integer in 1..1024",
            got: starts.to_string(),
        }
        .into()),
    }
}

/// A planar arm: its link lengths (at least two, each finite and `> 0`) and joint limits,
/// validated once.
#[pyclass(frozen, module = "planarik._core")]
struct Arm {
    chain: Chain,
    lengths: Vec<f64>,
    limits: Option<Limits>,
}

#[pymethods]
impl Arm {
    #[new]
    #[pyo3(signature = (lengths, limits = None))]
    fn new(lengths: F64Array<'_>, limits: Option<F64Array<'_>>) -> PyResult<Self> {
        check_lengths_shape(lengths.shape())?;
        let values = entries("lengths", &lengths)?.to_vec();
        let chain = Chain::new(&values)?;
        let n = chain.n();
        let limits = match limits {
            None => None,
            Some(array) if array.shape() == [n, 2] => {
                Some(Limits::new(n, entries("limits", &array)?)?)
            }
            Some(array) => {
                return Err(Error::Shape {
                    arg: "limits",
                    expected: format!("({n}, 2)"),
                    got: crate::layout::format_shape(array.shape()),
                }
                .into())
            }
        };
        Ok(Self {
            chain,
            lengths: values,
            limits,
        })
    }

    /// The joint limits `(n, 2)` (lower, upper; radians on the joint angles), or None.
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Option<Out<'py, f64>>> {
        let Some(limits) = &self.limits else {
            return Ok(None);
        };
        let flat = (0..limits.n())
            .flat_map(|k| <[f64; 2]>::from(limits.bounds(k)))
            .collect();
        to_numpy(py, &[limits.n(), 2], flat).map(Some)
    }

    /// The link lengths `(n,)`.
    #[getter]
    fn lengths<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.lengths)
    }

    /// The number of links.
    #[getter]
    fn n(&self) -> usize {
        self.chain.n()
    }

    /// The workspace annulus `(inner, outer)`.
    #[getter]
    fn reach(&self) -> (f64, f64) {
        self.chain.workspace()
    }

    #[pyo3(signature = (seed, target, unreachable = "raise", objective = None, starts = 1))]
    fn solve<'py>(
        &self,
        py: Python<'py>,
        seed: F64Array<'py>,
        target: F64Array<'py>,
        unreachable: &str,
        objective: Option<ObjectiveArgs<'py>>,
        starts: i64,
    ) -> PyResult<(Out<'py, f64>, Out<'py, f64>, u8)> {
        let policy = Unreachable::parse(unreachable)?;
        let (seed, target) = (borrow("seed", &seed)?, borrow("target", &target)?);
        let objective = objective_of(self.chain.n(), objective)?;
        let how = self.redundancy(objective.as_ref(), starts_of(starts)?);
        // Microseconds of work: releasing the GIL would cost more than it frees. A long
        // optimised row asks for signals (Ctrl-C) now and then, at most every 20 ms.
        let raised: std::cell::RefCell<Option<PyErr>> = std::cell::RefCell::new(None);
        let last = std::cell::Cell::new(std::time::Instant::now());
        let interrupted = || {
            let now = std::time::Instant::now();
            if now - last.get() < std::time::Duration::from_millis(20) {
                return false;
            }
            last.set(now);
            match py.check_signals() {
                Ok(()) => false,
                Err(error) => {
                    *raised.borrow_mut() = Some(error);
                    true
                }
            }
        };
        let single = catch_unwind(AssertUnwindSafe(|| {
            api::solve_one_until(&self.chain, seed, target, policy, &how, &interrupted)
        }))
        .map_err(|_| panicked())?;
        let single = match single {
            Err(Error::Interrupted) => {
                let raised = raised.borrow_mut().take();
                return Err(raised.unwrap_or_else(|| Error::Interrupted.into()));
            }
            other => other?,
        };
        let n = self.chain.n();
        Ok((
            to_numpy(py, &[n], single.link_angles)?,
            to_numpy(py, &[n + 1, 2], single.joint_points)?,
            single.status as u8,
        ))
    }

    #[pyo3(signature = (
        seeds, targets, unreachable = "nan", threads = None, objective = None, starts = 1
    ))]
    #[allow(clippy::too_many_arguments)] // the Python signature, keyword options included
    fn solve_batch<'py>(
        &self,
        py: Python<'py>,
        seeds: F64Array<'py>,
        targets: F64Array<'py>,
        unreachable: &str,
        threads: Option<i64>,
        objective: Option<ObjectiveArgs<'py>>,
        starts: i64,
    ) -> PyResult<(Out<'py, f64>, Out<'py, u8>)> {
        let policy = Unreachable::parse(unreachable)?;
        let objective = objective_of(self.chain.n(), objective)?;
        let how = self.redundancy(objective.as_ref(), starts_of(starts)?);
        let (seeds, targets) = (borrow("seeds", &seeds)?, borrow("targets", &targets)?);
        let chain = &self.chain;
        let rows = api::solve_rows(chain, seeds, targets)?;
        let (q, status) = (
            zeros::<f64>(py, &[rows, chain.n()])?,
            zeros::<u8>(py, &[rows])?,
        );
        {
            let (mut q_rw, mut status_rw) = (writer(&q)?, writer(&status)?);
            let (q_out, status_out) = (slice_mut(&mut q_rw)?, slice_mut(&mut status_rw)?);
            detached(py, threads, |run| {
                api::solve_batch_into(chain, seeds, targets, policy, &how, run, q_out, status_out)
            })?;
        }
        Ok((q, status))
    }

    #[pyo3(signature = (
        q0, paths, seeding = "initial", unreachable = "nan", threads = None, one_path = false,
        objective = None, starts = 1
    ))]
    #[allow(clippy::too_many_arguments)] // the Python signature, keyword options included
    fn plan_batch<'py>(
        &self,
        py: Python<'py>,
        q0: F64Array<'py>,
        paths: F64Array<'py>,
        seeding: &str,
        unreachable: &str,
        threads: Option<i64>,
        one_path: bool,
        objective: Option<ObjectiveArgs<'py>>,
        starts: i64,
    ) -> PyResult<(Out<'py, f64>, Out<'py, f64>, Out<'py, u8>)> {
        let seeding = Seeding::parse(seeding)?;
        let policy = Unreachable::parse(unreachable)?;
        let objective = objective_of(self.chain.n(), objective)?;
        let how = self.redundancy(objective.as_ref(), starts_of(starts)?);
        let (q0, paths) = (borrow("q0", &q0)?, borrow("paths", &paths)?);
        // `PlanarArm.plan` takes one `path`: its errors should say so.
        let named = |e: Error| {
            if one_path {
                e.renamed("paths", "path")
            } else {
                e
            }
        };
        let chain = &self.chain;
        let (b, m) = api::plan_shape(chain, q0, paths).map_err(named)?;
        let q = zeros::<f64>(py, &[b, m, chain.n()])?;
        let (manipulability, status) = (zeros::<f64>(py, &[b, m])?, zeros::<u8>(py, &[b, m])?);
        {
            let (mut q_rw, mut m_rw) = (writer(&q)?, writer(&manipulability)?);
            let mut status_rw = writer(&status)?;
            let out = PlanOut {
                link_angles: slice_mut(&mut q_rw)?,
                manipulability: slice_mut(&mut m_rw)?,
                status: slice_mut(&mut status_rw)?,
            };
            detached(py, threads, |run| {
                api::plan_batch_into(chain, q0, paths, seeding, policy, &how, run, out)
                    .map_err(named)
            })?;
        }
        Ok((q, manipulability, status))
    }

    #[pyo3(signature = (q, wrt = "link", threads = None))]
    fn manipulability<'py>(
        &self,
        py: Python<'py>,
        q: F64Array<'py>,
        wrt: &str,
        threads: Option<i64>,
    ) -> PyResult<Out<'py, f64>> {
        let wrt = Wrt::parse(wrt)?;
        let q = borrow("q", &q)?;
        let chain = &self.chain;
        api::pose_count(chain, q)?;
        let values = zeros::<f64>(py, &q.shape[..q.shape.len() - 1])?;
        {
            let mut values_rw = writer(&values)?;
            let out = slice_mut(&mut values_rw)?;
            detached(py, threads, |run| {
                api::manipulability_into(chain, q, wrt, run, out)
            })?;
        }
        Ok(values)
    }

    #[pyo3(signature = (q, threads = None))]
    fn forward_kinematics<'py>(
        &self,
        py: Python<'py>,
        q: F64Array<'py>,
        threads: Option<i64>,
    ) -> PyResult<Out<'py, f64>> {
        let q = borrow("q", &q)?;
        let chain = &self.chain;
        api::pose_count(chain, q)?;
        let mut shape = q.shape[..q.shape.len() - 1].to_vec();
        shape.extend([chain.n() + 1, 2]);
        let points = zeros::<f64>(py, &shape)?;
        {
            let mut points_rw = writer(&points)?;
            let out = slice_mut(&mut points_rw)?;
            detached(py, threads, |run| {
                api::forward_kinematics_into(chain, q, run, out)
            })?;
        }
        Ok(points)
    }
}

impl Arm {
    /// How poses are chosen: `objective`, the arm's limits and `starts`.
    fn redundancy<'a>(&'a self, objective: Option<&'a Objective>, starts: usize) -> Redundancy<'a> {
        Redundancy {
            objective,
            limits: self.limits.as_ref(),
            starts,
        }
    }
}

/// The SIMD path every call uses: "avx512", "avx2" or "portable".
#[pyfunction]
fn simd_path() -> PyResult<&'static str> {
    Ok(SimdPath::current()?.name())
}

/// The SIMD paths this CPU can run, widest first.
#[pyfunction]
fn simd_paths(py: Python<'_>) -> PyResult<Bound<'_, PyTuple>> {
    let names: Vec<&str> = SimdPath::ALL
        .into_iter()
        .filter(|p| p.available())
        .map(SimdPath::name)
        .collect();
    PyTuple::new(py, names)
}

/// Makes every later call use the SIMD path `name` (None: back to the default); for benchmarks
/// and tests that compare the paths in one process.
#[pyfunction]
#[pyo3(signature = (name))]
fn set_simd_path(name: Option<&str>) -> PyResult<()> {
    SimdPath::set(name.map(SimdPath::parse).transpose()?);
    Ok(())
}

/// The compiled core of planarik; use the `planarik` package instead.
#[pymodule]
mod _core {
    #[pymodule_export]
    use super::{set_simd_path, simd_path, simd_paths, Arm};

    use pyo3::prelude::*;

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        // A bad PLANARIK_SIMD is refused at import, not at the first call.
        super::SimdPath::current()?;
        m.add("LIMIT_TOLERANCE", crate::LIMIT_TOLERANCE)?;
        m.add("__version__", env!("CARGO_PKG_VERSION"))
    }
}
