//! The Python binding `planarik._core`: it converts, releases the GIL, calls the core and
//! returns; no checks and no math live here. A file a job: the arm's methods ([`arm`]), the
//! objective value ([`objective`]), errors as exceptions ([`errors`]), and the conversions and
//! the GIL-free runner they share ([`convert`]).

mod angles;
mod arm;
mod convert;
mod errors;
mod objective;
mod options;
mod scene;

use crate::dispatch::SimdPath;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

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
    use super::angles::{limit_violations, wrap_angles};
    #[pymodule_export]
    use super::arm::Arm;
    #[pymodule_export]
    use super::errors::ErrorDetail;
    #[pymodule_export]
    use super::objective::PyObjective;
    #[pymodule_export]
    use super::scene::{clearance, transitions, PyScene};
    #[pymodule_export]
    use super::{set_simd_path, simd_path, simd_paths};

    use pyo3::prelude::*;

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        // A bad PLANARIK_SIMD is refused at import, not at the first call.
        super::SimdPath::current()?;
        m.add("LIMIT_TOLERANCE", crate::LIMIT_TOLERANCE)?;
        m.add("MAX_STARTS", crate::MAX_STARTS)?;
        m.add("__version__", env!("CARGO_PKG_VERSION"))
    }
}
