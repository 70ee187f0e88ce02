//! Core errors as planarik's Python exceptions, through one `From`: each exception gets the
//! message, the argument, the index (a tuple, or None) and the bad value as attributes, and
//! the core error itself, so a chunked caller can re-count the index ([`ErrorDetail::shifted`])
//! and the message is written once, here in the core.

use crate::Error;
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;

pyo3::import_exception!(planarik.errors, PlanarikError);
pyo3::import_exception!(planarik.errors, InvalidInputError);
pyo3::import_exception!(planarik.errors, ShapeError);
pyo3::import_exception!(planarik.errors, UnreachableTargetError);
pyo3::import_exception!(planarik.errors, JointLimitError);
pyo3::import_exception!(planarik.errors, CollisionError);

/// The core error behind a Python exception (its `_detail`).
#[pyclass(frozen, module = "planarik._core")]
pub(crate) struct ErrorDetail(Error);

#[pymethods]
impl ErrorDetail {
    /// The same exception with the index of argument `arg` counted from `starts` (one start per
    /// leading axis): the entry's place in the whole array a slice of which was passed.
    fn shifted(&self, py: Python<'_>, arg: &str, starts: Vec<usize>) -> Py<PyAny> {
        PyErr::from(self.0.clone().shifted(arg, &starts))
            .into_value(py)
            .into_any()
    }
}

impl From<Error> for PyErr {
    fn from(error: Error) -> PyErr {
        let message = error.to_string();
        let (arg, index) = (error.arg(), error.index());
        let detail = ErrorDetail(error.clone());
        let none = None::<f64>;
        match error {
            Error::Shape { got, .. } => ShapeError::new_err((message, arg, index, got, detail)),
            Error::TooFewLinks { n } => ShapeError::new_err((message, arg, index, n, detail)),
            Error::NonFinite { value, .. }
            | Error::NonPositiveLength { value, .. }
            | Error::BadLimits { value, .. } => {
                InvalidInputError::new_err((message, arg, index, value, detail))
            }
            Error::BadOption { got, .. } => {
                InvalidInputError::new_err((message, arg, index, got, detail))
            }
            Error::BadObjective { .. } | Error::BadScene { .. } | Error::ReachOverflow => {
                InvalidInputError::new_err((message, arg, index, none, detail))
            }
            Error::ThreadPool(_) => PlanarikError::new_err((message, arg, index, none, detail)),
            Error::Interrupted => PyKeyboardInterrupt::new_err(message),
            Error::Unreachable {
                target,
                distance,
                inner,
                outer,
                ..
            } => UnreachableTargetError::new_err((
                message,
                arg,
                index,
                (target[0], target[1]),
                detail,
                distance,
                inner,
                outer,
            )),
            Error::Collision {
                link,
                to_link,
                other,
                distance,
                ..
            } => {
                let kind = if to_link { "link" } else { "obstacle" };
                CollisionError::new_err((message, arg, index, distance, detail, kind, link, other))
            }
            Error::OutsideLimits {
                joint,
                theta,
                violation,
                ..
            } => {
                let number = joint + 1; // joints are named from 1, as in the message
                JointLimitError::new_err((message, arg, index, theta, detail, number, violation))
            }
        }
    }
}
