"""Turning user input into the float64 C-contiguous arrays the core reads.

Arrays that already are float64 and C-contiguous pass through without a copy; anything else
numeric is converted once. Shapes and values are checked by the core, which names the argument
and the first bad index.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .errors import InvalidDTypeError, ShapeError

_NUMERIC_KINDS = frozenset("iuf")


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
    return np.ascontiguousarray(array, dtype=np.float64)


def check_shape(name: str, array: np.ndarray, expected: tuple[int, ...]) -> None:
    """Fails unless ``array.shape == expected``."""
    if array.shape != expected:
        raise ShapeError(f"{name}: expected shape {expected}, got {array.shape}")
