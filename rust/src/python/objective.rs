//! `planarik.Objective`: a frozen value made and checked by the core once, compared, hashed and
//! pickled by its fields, and checked against each arm it is used with (the rest pose's length).

use super::convert::{entries, equality, F64Array};
use crate::kernel::Wrt;
use crate::{Error, Objective};
use numpy::PyUntypedArrayMethods;
use pyo3::basic::CompareOp;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyFloat, PyString, PyTuple};

/// What to maximise over the exact poses of a target (see `planarik.Objective`).
#[pyclass(frozen, name = "Objective", module = "planarik")]
pub(crate) struct PyObjective(pub(crate) Objective);

/// The `manipulability` argument: a measure's name, or None for none. Anything else is the
/// core's `InvalidInputError` naming the field, not pyo3's `TypeError`.
struct Measure(Option<Wrt>);

impl<'a, 'py> FromPyObject<'a, 'py> for Measure {
    type Error = PyErr;

    fn extract(value: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if value.is_none() {
            return Ok(Self(None));
        }
        let name = value.cast::<PyString>().ok();
        let parsed = name.and_then(|n| n.to_cow().ok().and_then(|n| Wrt::parse(&n).ok()));
        match parsed {
            Some(wrt) => Ok(Self(Some(wrt))),
            None => Err(Error::BadObjective {
                field: "manipulability",
                message: format!("expected 'link', 'joint' or None, got {}", value.repr()?),
            }
            .into()),
        }
    }
}

/// A weight as a float: any real number (`numbers.Real`: Python, numpy and `fractions`
/// numbers) and a `decimal.Decimal` that a float holds exactly; not a bool, a string or a
/// complex number.
fn weight(field: &'static str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    let py = value.py();
    let refuse =
        |message: String| -> PyResult<f64> { Err(Error::BadObjective { field, message }.into()) };
    if value.is_instance_of::<PyBool>() {
        return refuse(format!("expected a real number, got {}", value.repr()?));
    }
    let real = py.import("numbers")?.getattr("Real")?;
    if value.is_instance_of::<PyFloat>() || value.is_instance(&real)? {
        return value.extract::<f64>();
    }
    let decimal = py.import("decimal")?.getattr("Decimal")?;
    if value.is_instance(&decimal)? {
        let x: f64 = value.call_method0("__float__")?.extract()?;
        if decimal.call1((x,))?.eq(value)? {
            return Ok(x);
        }
        return refuse(format!("{} is not exactly a float", value.repr()?));
    }
    refuse(format!("expected a real number, got {}", value.repr()?))
}

/// The rest pose as the package converts arrays (masked arrays refused), one-dimensional.
fn rest_pose(py: Python<'_>, rest: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let convert = py.import("planarik._convert")?.getattr("as_float_array")?;
    let array = convert.call1(("objective.rest", rest))?;
    let array: F64Array<'_> = array.extract()?;
    if array.ndim() != 1 {
        let got = crate::layout::format_shape(array.shape());
        let message = format!("expected shape (n,), got {got}");
        return Err(Error::BadObjective {
            field: "rest",
            message,
        }
        .into());
    }
    Ok(entries("objective.rest", &array)?.to_vec())
}

#[pymethods]
impl PyObjective {
    #[new]
    #[pyo3(signature = (
        manipulability = Measure(Some(Wrt::Link)), limit_margin = None, rest = None,
        rest_weight = None
    ))]
    fn new(
        py: Python<'_>,
        manipulability: Measure,
        limit_margin: Option<&Bound<'_, PyAny>>,
        rest: Option<&Bound<'_, PyAny>>,
        rest_weight: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let measure = manipulability.0;
        let limit_margin = limit_margin.map_or(Ok(0.0), |v| weight("limit_margin", v))?;
        let rest_weight = rest_weight.map_or(Ok(0.0), |v| weight("rest_weight", v))?;
        let rest = rest
            .filter(|r| !r.is_none())
            .map(|r| rest_pose(py, r))
            .transpose()?;
        let n = rest.as_ref().map_or(0, Vec::len); // checked against each arm when used
        Ok(Self(Objective::new(
            n,
            measure,
            limit_margin,
            rest,
            rest_weight,
        )?))
    }

    /// `"link"`, `"joint"` or None.
    #[getter]
    fn manipulability(&self) -> Option<&'static str> {
        self.0.measure.map(|wrt| match wrt {
            Wrt::Link => "link",
            Wrt::Joint => "joint",
        })
    }

    /// The weight of the distance-to-limits term.
    #[getter]
    fn limit_margin(&self) -> f64 {
        self.0.limit_margin
    }

    /// The rest pose (link angles), a tuple of floats, or None.
    #[getter]
    fn rest<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyTuple>>> {
        self.0
            .rest
            .as_ref()
            .map(|r| PyTuple::new(py, r))
            .transpose()
    }

    /// The weight of the squared distance to the rest pose.
    #[getter]
    fn rest_weight(&self) -> f64 {
        self.0.rest_weight
    }

    /// The fields as a tuple: what the objective compares, hashes and pickles by.
    fn _fields<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let fields = (
            self.manipulability(),
            self.limit_margin(),
            self.rest(py)?,
            self.rest_weight(),
        );
        fields.into_pyobject(py)
    }

    fn __richcmp__(&self, other: &Bound<'_, PyAny>, op: CompareOp) -> PyResult<Py<PyAny>> {
        equality::<PyObjective>(other, op, |other| self.0 == other.0)
    }

    fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
        self._fields(py)?.hash()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let rest = match self.rest(py)? {
            None => "None".to_string(),
            Some(rest) => rest.repr()?.to_string(),
        };
        let measure = match self.manipulability() {
            None => "None".to_string(),
            Some(name) => format!("'{name}'"),
        };
        Ok(format!(
            "Objective(manipulability={measure}, limit_margin={}, rest={rest}, rest_weight={})",
            float_repr(self.0.limit_margin),
            float_repr(self.0.rest_weight)
        ))
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        Ok((slf.get_type().into_any(), slf.get()._fields(py)?))
    }
}

/// A float as Python's `repr` prints it (`0.0`, `1.5`).
fn float_repr(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e16 {
        format!("{x:.1}")
    } else {
        format!("{x}")
    }
}
