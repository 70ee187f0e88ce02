"""Turning user input into the float64 C-contiguous arrays the core reads (the core checks
their shapes and values, and every option).

Arrays that already are float64 and C-contiguous pass through without a copy; anything else
numeric is converted once (0-d stays 0-d). Shapes and values are checked by the core, which names
the argument and the first bad index.

Masked arrays (``numpy.ma``) are refused with :class:`InvalidInputError` naming the argument,
whatever their mask: converting one would silently use the values under the mask. So are lists
and tuples holding one (or ``numpy.ma.masked``) at any depth. The caller says what the mask means:
the unmasked rows ``x[~np.ma.getmaskarray(x).any(axis=-1)]``, or ``x.filled(value)``.
"""

from __future__ import annotations

import itertools
import operator
from typing import Any

import numpy as np
from numpy.ma import MaskedArray

from .errors import InvalidDTypeError, InvalidInputError, ShapeError

_NUMERIC_KINDS = frozenset("iuf")


def as_float_array(name: str, value: Any) -> np.ndarray:
    """``value`` as a float64 C-contiguous array, or an error naming ``name``.

    Raises InvalidInputError for a masked array (or a list or tuple holding one), InvalidDTypeError
    for a dtype that is not real numeric (bool, complex, object, str, datetime, ...), ShapeError
    for ragged nested sequences.
    """
    if isinstance(value, np.ndarray):
        if isinstance(value, MaskedArray):
            raise _masked(name)
        if value.dtype == np.float64 and value.flags.c_contiguous and value.flags.aligned:
            return value
    elif isinstance(value, (list, tuple)) and _holds_masked(value):
        raise _masked(name)
    try:
        array = np.asarray(value)
    except (ValueError, TypeError) as error:  # ragged nested lists, for one
        raise ShapeError(f"{name}: cannot be read as a rectangular array ({error})", name) from None
    if array.dtype.kind not in _NUMERIC_KINDS:
        raise InvalidDTypeError(
            f"{name}: expected a real numeric array, got dtype {array.dtype}",
            name,
            None,
            array.dtype,
        )
    # Aligned too: the core reads doubles in place (a buffer at an odd offset gets a copy).
    if array.dtype.itemsize > 8 and array.dtype.kind == "f":  # long double: may overflow
        with np.errstate(over="ignore"):  # to inf, which the core refuses naming the entry
            return np.require(array, np.float64, ["C_CONTIGUOUS", "ALIGNED"])
    return np.require(array, np.float64, ["C_CONTIGUOUS", "ALIGNED"])


def _masked(name: str) -> InvalidInputError:
    return InvalidInputError(
        f"{name}: a masked array is not accepted (its mask would be ignored); select the "
        f"unmasked rows, or pass {name}.filled(value) to use a value for the masked entries",
        name,
    )


def _holds_masked(value: list | tuple) -> bool:
    """Whether a masked array or ``np.ma.masked`` is anywhere in nested lists and tuples.

    Level by level, at C speed (``map`` and ``chain``): costs about half of what ``np.asarray``
    does on the same list, and stops at the first level that is not all lists and tuples.
    """
    level: Any = value
    for _ in range(MAX_DIMS + 1):  # a list that holds itself would go on for ever
        types = set(map(type, level))
        if any(issubclass(t, MaskedArray) for t in types):
            return True
        if not types or not types <= _SEQUENCES:
            return False
        level = list(itertools.chain.from_iterable(level))
    return False


_SEQUENCES = frozenset((list, tuple))
MAX_DIMS = 64
"""numpy's limit on dimensions: deeper nesting is refused by the conversion anyway."""


def check_shape(name: str, array: np.ndarray, expected: tuple[int, ...]) -> None:
    """Fails unless ``array.shape == expected``."""
    if array.shape != expected:
        raise ShapeError(f"{name}: expected shape {expected}, got {array.shape}", name)


def positive_int(name: str, value: Any) -> int:
    """``value`` as an integer >= 1 (not a bool), or an error naming ``name``."""
    try:
        count = operator.index(value)
    except TypeError:
        raise InvalidInputError(f"{name} must be an integer >= 1, got {value!r}", name) from None
    if isinstance(value, bool) or count < 1:
        raise InvalidInputError(f"{name} must be an integer >= 1, got {value!r}", name)
    return count
