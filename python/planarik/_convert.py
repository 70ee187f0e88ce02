"""Turning user input into the float64 C-contiguous arrays the core reads, and checking options.

Arrays that already are float64 and C-contiguous pass through without a copy; anything else
numeric is converted once (0-d stays 0-d). Shapes and values are checked by the core, which names
the argument and the first bad index.
"""

from __future__ import annotations

import numbers
import operator
from typing import Any

import numpy as np

from .errors import InvalidDTypeError, InvalidInputError, ShapeError

_NUMERIC_KINDS = frozenset("iuf")
MAX_THREADS = 1024
"""More worker threads than any machine planarik runs on has cores."""


def as_float_array(name: str, value: Any) -> np.ndarray:
    """``value`` as a float64 C-contiguous array, or an error naming ``name``."""
    if isinstance(value, np.ndarray) and value.dtype == np.float64 and value.flags.c_contiguous:
        return value
    try:
        array = np.asarray(value)
    except (ValueError, TypeError) as error:  # ragged nested lists, for one
        raise ShapeError(f"{name}: cannot be read as a rectangular array ({error})") from None
    if array.dtype.kind not in _NUMERIC_KINDS:
        raise InvalidDTypeError(f"{name}: expected a real numeric array, got dtype {array.dtype}")
    return np.asarray(array, dtype=np.float64, order="C")


def check_shape(name: str, array: np.ndarray, expected: tuple[int, ...]) -> None:
    """Fails unless ``array.shape == expected``."""
    if array.shape != expected:
        raise ShapeError(f"{name}: expected shape {expected}, got {array.shape}")


def check_threads(threads: Any) -> int | None:
    """``threads`` as the core wants it: None (all cores) or an integer in 1..MAX_THREADS."""
    if threads is None:
        return None
    if isinstance(threads, bool) or not isinstance(threads, numbers.Integral):
        raise InvalidInputError(f"threads: expected None or an integer >= 1, got {threads!r}")
    count = int(threads)
    if not 1 <= count <= MAX_THREADS:
        raise InvalidInputError(f"threads: expected None or 1..{MAX_THREADS}, got {count}")
    return count


def check_option(name: str, value: Any) -> str:
    """An option string (its allowed values are checked by the core)."""
    if not isinstance(value, str):
        raise InvalidInputError(f"{name}: expected a string, got {value!r}")
    return value


def positive_int(name: str, value: Any) -> int:
    """``value`` as an integer >= 1 (not a bool), or an error naming ``name``."""
    try:
        count = operator.index(value)
    except TypeError:
        raise InvalidInputError(f"{name} must be an integer >= 1, got {value!r}") from None
    if isinstance(value, bool) or count < 1:
        raise InvalidInputError(f"{name} must be an integer >= 1, got {value!r}")
    return count
