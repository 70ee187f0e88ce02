"""A ``fuzz/`` atheris harness loaded as a module, with Hypothesis as its source of choices: the
test suite runs each harness's generator and property, and a failure shrinks and replays."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

from hypothesis import strategies as st

FUZZ = Path(__file__).resolve().parents[1] / "fuzz"


def load(name: str) -> ModuleType:
    """``fuzz/<name>.py`` as the module ``planarik_fuzz_<name>``."""
    if str(FUZZ) not in sys.path:
        sys.path.insert(0, str(FUZZ))  # a harness may import another one
    spec = importlib.util.spec_from_file_location(f"planarik_fuzz_{name}", FUZZ / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up by name
    spec.loader.exec_module(module)
    return module


def hypothesis_source(harness: ModuleType, data):
    """A ``harness.Source`` whose choices Hypothesis draws from ``data``."""

    class HypothesisSource(harness.Source):
        def int(self, lo, hi):
            return data.draw(st.integers(lo, hi))

        def float(self):
            return data.draw(st.floats(allow_nan=True, allow_infinity=True))

    return HypothesisSource()
