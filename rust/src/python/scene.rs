//! `planarik.Scene`: a frozen value made and checked by the core once (arrays read as the
//! package reads them), compared, hashed and pickled by its fields; and `clearance`, the
//! nearest obstacle or link pair of each pose, computed with the GIL released.

use super::arm::Arm;
use super::convert::{
    borrow, detached, entries, equality, slice_mut, threads, to_numpy, writer, zeros, F64Array, Out,
};
use crate::api::{self, ClearanceOut};
use crate::layout::format_shape;
use crate::{Error, Scene};
use numpy::PyUntypedArrayMethods;
use pyo3::basic::CompareOp;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// Obstacles, link radius, clearance and self-collision (see `planarik.Scene`).
#[pyclass(frozen, name = "Scene", module = "planarik")]
pub(crate) struct PyScene(pub(crate) Scene);

/// `value` as a float64 array the package's way, named `scene.<field>`, and its entries.
fn array(py: Python<'_>, arg: &str, value: &Bound<'_, PyAny>) -> PyResult<(Vec<usize>, Vec<f64>)> {
    let convert = py.import("planarik._convert")?.getattr("as_float_array")?;
    let array: F64Array<'_> = convert.call1((arg, value))?.extract()?;
    Ok((array.shape().to_vec(), entries(arg, &array)?.to_vec()))
}

fn bad_shape(field: &'static str, index: Vec<usize>, expected: &str, shape: &[usize]) -> PyErr {
    let message = format!("expected shape {expected}, got {}", format_shape(shape));
    Error::BadScene {
        field,
        index,
        message,
    }
    .into()
}

/// Rows `(x, y, r)`; an empty array is no circles.
fn circles(py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<Vec<[f64; 3]>> {
    let (shape, data) = array(py, "scene.circles", value)?;
    match shape.as_slice() {
        _ if data.is_empty() && shape.len() <= 2 => Ok(vec![]),
        [_, 3] => Ok(data.chunks(3).map(|c| [c[0], c[1], c[2]]).collect()),
        _ => Err(bad_shape("circles", vec![], "(k, 3)", &shape)),
    }
}

/// A sequence of `(m, 2)` vertex arrays.
fn polygons(py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<Vec<Vec<[f64; 2]>>> {
    let mut rings = vec![];
    for (p, polygon) in value.try_iter()?.enumerate() {
        let (shape, data) = array(py, "scene.polygons", &polygon?)?;
        if shape.len() != 2 || shape[1] != 2 {
            return Err(bad_shape("polygons", vec![p], "(m, 2)", &shape));
        }
        rings.push(data.chunks(2).map(|v| [v[0], v[1]]).collect());
    }
    Ok(rings)
}

/// One radius for all links (a number) or one per link, `(n,)`.
fn link_radius(py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let (shape, data) = array(py, "scene.link_radius", value)?;
    if shape.len() > 1 {
        return Err(bad_shape("link_radius", vec![], "() or (n,)", &shape));
    }
    Ok(data)
}

#[pymethods]
impl PyScene {
    /// A scene of shapely geometries: `planarik.scene_io.from_shapely` (the `shapely` extra).
    #[classmethod]
    #[pyo3(signature = (geometries, **keywords))]
    fn from_shapely<'py>(
        cls: &Bound<'py, pyo3::types::PyType>,
        geometries: &Bound<'py, PyAny>,
        keywords: Option<&Bound<'py, pyo3::types::PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let io = cls.py().import("planarik.scene_io")?;
        io.getattr("from_shapely")?.call((geometries,), keywords)
    }

    /// A scene read from a GeoJSON file: `planarik.scene_io.from_geojson` (the `shapely` extra).
    #[classmethod]
    #[pyo3(signature = (path, **keywords))]
    fn from_geojson<'py>(
        cls: &Bound<'py, pyo3::types::PyType>,
        path: &Bound<'py, PyAny>,
        keywords: Option<&Bound<'py, pyo3::types::PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let io = cls.py().import("planarik.scene_io")?;
        io.getattr("from_geojson")?.call((path,), keywords)
    }

    #[new]
    #[pyo3(signature = (
        circles = None, polygons = None, link_radius = None, clearance = 0.0,
        self_collision = true
    ))]
    fn new(
        py: Python<'_>,
        circles: Option<&Bound<'_, PyAny>>,
        polygons: Option<&Bound<'_, PyAny>>,
        link_radius: Option<&Bound<'_, PyAny>>,
        clearance: f64,
        self_collision: bool,
    ) -> PyResult<Self> {
        let circles = circles.map_or(Ok(vec![]), |c| self::circles(py, c))?;
        let polygons = polygons.map_or(Ok(vec![]), |p| self::polygons(py, p))?;
        let radius = link_radius.map_or(Ok(vec![0.0]), |r| self::link_radius(py, r))?;
        Ok(Self(Scene::new(
            circles,
            polygons,
            radius,
            clearance,
            self_collision,
        )?))
    }

    /// The circles, a tuple of `(x, y, r)` tuples.
    #[getter]
    fn circles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, self.0.circles.iter().map(|c| (c[0], c[1], c[2])))
    }

    /// The polygons, a tuple of tuples of `(x, y)` vertices.
    #[getter]
    fn polygons<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let rings: PyResult<Vec<_>> = (self.0.polygons.iter())
            .map(|ring| PyTuple::new(py, ring.iter().map(|v| (v[0], v[1]))))
            .collect();
        PyTuple::new(py, rings?)
    }

    /// The link radius: a float, or a tuple of one per link.
    #[getter]
    fn link_radius<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match self.0.link_radius.as_slice() {
            [r] => Ok(r.into_pyobject(py)?.into_any()),
            radii => Ok(PyTuple::new(py, radii)?.into_any()),
        }
    }

    /// The gap to keep, not subtracted from `clearance`'s distances.
    #[getter]
    fn clearance(&self) -> f64 {
        self.0.clearance
    }

    /// Whether non-neighbour links keep clear of each other.
    #[getter]
    fn self_collision(&self) -> bool {
        self.0.self_collision
    }

    /// The fields as a tuple: what the scene compares, hashes and pickles by.
    fn _fields<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let fields = (
            self.circles(py)?,
            self.polygons(py)?,
            self.link_radius(py)?,
            self.clearance(),
            self.self_collision(),
        );
        fields.into_pyobject(py)
    }

    fn __richcmp__(&self, other: &Bound<'_, PyAny>, op: CompareOp) -> PyResult<Py<PyAny>> {
        equality::<PyScene>(other, op, |other| self.0 == other.0)
    }

    fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
        self._fields(py)?.hash()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let fields = self._fields(py)?;
        let shown: PyResult<Vec<String>> = (0..5)
            .map(|i| Ok(fields.get_item(i)?.repr()?.to_string()))
            .collect();
        let [circles, polygons, radius, clearance, self_collision] = &shown?[..] else {
            unreachable!("a scene has five fields")
        };
        Ok(format!(
            "Scene(circles={circles}, polygons={polygons}, link_radius={radius}, \
             clearance={clearance}, self_collision={self_collision})"
        ))
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        Ok((slf.get_type().into_any(), slf.get()._fields(py)?))
    }
}

/// `clearance`'s arrays: distance, kind, link, other.
type Nearest<'py> = (Out<'py, f64>, Out<'py, i64>, Out<'py, i64>, Out<'py, i64>);

/// The nearest obstacle or link pair of each pose of `q` `(..., n)`: distance, kind, link, other.
#[pyfunction]
#[pyo3(signature = (arm, q, scene, *, threads = None))]
pub(crate) fn clearance<'py>(
    py: Python<'py>,
    arm: &Arm,
    q: F64Array<'py>,
    scene: &PyScene,
    threads: Option<&Bound<'py, PyAny>>,
) -> PyResult<Nearest<'py>> {
    let threads = self::threads(threads)?;
    let q = borrow("q", &q)?;
    let chain = &arm.chain;
    api::pose_count(chain, q)?;
    scene.0.check_links(chain.n())?;
    let lead = &q.shape[..q.shape.len() - 1];
    let distance = zeros::<f64>(py, lead)?;
    let (kind, link, other) = (zeros::<i64>(py, lead)?, zeros(py, lead)?, zeros(py, lead)?);
    {
        let (mut d, mut k) = (writer(&distance)?, writer(&kind)?);
        let (mut l, mut o) = (writer(&link)?, writer(&other)?);
        let out = ClearanceOut {
            distance: slice_mut(&mut d)?,
            kind: slice_mut(&mut k)?,
            link: slice_mut(&mut l)?,
            other: slice_mut(&mut o)?,
        };
        let scene = &scene.0;
        detached(py, threads, true, |run| {
            api::clearance_into(chain, q, scene, run, out)
        })?;
    }
    Ok((distance, kind, link, other))
}

/// Whether the motion into each point of plans `q` `(M, n)` or `(B, M, n)` from `q0` is
/// certified clear of `scene`: `(M,)` or `(B, M)` bool.
#[pyfunction]
#[pyo3(signature = (arm, q0, q, scene, *, threads = None))]
pub(crate) fn transitions<'py>(
    py: Python<'py>,
    arm: &Arm,
    q0: F64Array<'py>,
    q: F64Array<'py>,
    scene: &PyScene,
    threads: Option<&Bound<'py, PyAny>>,
) -> PyResult<Out<'py, bool>> {
    let threads = self::threads(threads)?;
    let (q0, q) = (borrow("q0", &q0)?, borrow("q", &q)?);
    let chain = &arm.chain;
    let lead = &q.shape[..q.shape.len().saturating_sub(1)];
    let mut clear = vec![0u8; lead.iter().product()];
    let scene = &scene.0;
    detached(py, threads, true, |run| {
        api::transitions_into(chain, q0, q, scene, run, &mut clear)
    })?;
    to_numpy(py, lead, clear.into_iter().map(|c| c == 1).collect())
}
