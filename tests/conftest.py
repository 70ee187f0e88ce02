"""Shared fixtures: the paper's 5-link arm, its initial configuration and its published tables.

``tests/`` is put on ``sys.path`` so that the test oracle ``tests/reference.py`` (NumPy and
pure-Python references of the sweep, not part of the package) imports as ``reference`` whatever
pytest's import mode.

Hypothesis runs the ``ci`` profile (200 examples, no deadline) unless ``HYPOTHESIS_PROFILE``
names another (``thorough``: 5000 examples).

When a property fails, Hypothesis writes a patch with libcst, whose import emits a
DeprecationWarning (from mypy_extensions) inside a pytest hook; under ``filterwarnings = error``
that turns the failure report into an INTERNALERROR. Importing libcst here, with that warning
silenced, keeps failure reports readable. It changes nothing when the tests pass.
"""

from __future__ import annotations

import json
import os
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import settings

import planarik

with warnings.catch_warnings():
    warnings.simplefilter("ignore", DeprecationWarning)
    try:
        import libcst.codemod  # noqa: F401
        import libcst.metadata  # noqa: F401
    except ImportError:  # Hypothesis then reports failures without a patch
        pass

HERE = Path(__file__).parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

settings.register_profile("ci", max_examples=200, deadline=None)
settings.register_profile("thorough", max_examples=5000, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

DATA = HERE / "data"

PAPER_LENGTHS = (4.0, 3.5, 3.0, 2.5, 2.0)
PAPER_Q0_DEG = (150.0, 90.0, 80.0, 60.0, 40.0)


@pytest.fixture(scope="session")
def lengths() -> np.ndarray:
    """The paper's link lengths ``[4, 3.5, 3, 2.5, 2]`` (reach 15, no hole)."""
    return np.array(PAPER_LENGTHS)


@pytest.fixture(scope="session")
def q0() -> np.ndarray:
    """The paper's initial link angles, ``[150, 90, 80, 60, 40]`` degrees, in radians."""
    return np.radians(PAPER_Q0_DEG)


@pytest.fixture(scope="session")
def arm(lengths: np.ndarray) -> planarik.PlanarArm:
    """The paper's arm."""
    return planarik.PlanarArm(lengths)


@pytest.fixture(scope="session")
def tables() -> dict:
    """The paper's Tables 1-6 (``initial_seeding``, ``previous_seeding``) and example data."""
    with open(DATA / "paper_tables.json", encoding="utf-8") as handle:
        return json.load(handle)


@pytest.fixture(scope="session")
def paper_line_manipulability(tables: dict) -> np.ndarray:
    """(11,) link manipulability along the paper's line with "initial" seeding, computed by the
    NumPy reference (``tests/reference.py``), not by planarik.

    The line is built from the published inputs alone: ``y = a + b x`` from the end effector of
    ``q0`` to ``x = target_x``, 11 points equally spaced in x.
    """
    from reference import plan_numpy

    lengths = np.array(tables["lengths"])
    q0 = np.radians(tables["q0_deg"])
    start_x, start_y = np.sum(lengths * np.cos(q0)), np.sum(lengths * np.sin(q0))
    b = tables["slope_b"]
    x = np.linspace(start_x, tables["target_x"], 11)
    line = np.stack([x, start_y - b * start_x + b * x], axis=1)
    _, m, status = plan_numpy(lengths, q0, line, seeding="initial")
    assert (status == 0).all()
    return m[0]
