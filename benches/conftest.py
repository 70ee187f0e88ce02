"""Fixtures for the benchmarks: the libraries under test, imported or skipped with a reason."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

# The helpers live beside the benchmarks, which are not a package; make them importable
# whatever pytest's import mode. The NumPy peer is the tests' oracle, tests/reference.py (not
# part of the installed package): put tests/ on the path after benches/. The dependency is one
# way: the tests never import from benches/.
HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))
if str(HERE.parent / "tests") not in sys.path:
    sys.path.insert(1, str(HERE.parent / "tests"))

import numba_sweep  # noqa: E402


@pytest.fixture(scope="session")
def pk():
    """The planarik package (its Rust core must be built)."""
    return pytest.importorskip("planarik", reason="planarik (Rust core) is not built")


@pytest.fixture(scope="session")
def ref(pk):
    """``tests/reference.py``: the NumPy reference."""
    return pytest.importorskip("reference", reason="tests/reference.py is not beside benches/")


@pytest.fixture(scope="session")
def nb():
    """``sweep_numba``, compiled once per session so no benchmark times the JIT."""
    if not numba_sweep.available():
        pytest.skip("numba is not installed")
    numba_sweep.sweep_numba([1.0, 1.0, 1.0], [[0.0, 0.0, 0.0]], [[1.0, 1.0]], threads=1)
    return numba_sweep.sweep_numba
