"""Conversions between link angles and joint angles.

Link angles ``q`` (the paper's convention, planarik's default) are absolute: ``q_i`` is link
``i``'s angle from the x-axis. Joint angles ``theta`` are relative: ``theta_1 = q_1`` and
``theta_k = q_k - q_{k-1}``. Both in radians, last axis the links; NaN rows pass through.
Masked arrays (``numpy.ma``), and lists holding one, are refused with ``InvalidInputError``
naming the argument, since the values under the mask would otherwise be used: pass the unmasked
rows or ``x.filled(value)``.
"""

from __future__ import annotations

import numpy as np

from ._convert import as_float_array
from .errors import InvalidInputError, ShapeError


def to_joint_angles(q: np.ndarray) -> np.ndarray:
    """Joint angles of link angles ``q``.

    Parameters
    ----------
    q : (..., n) float64
        Link angles, radians.

    Returns
    -------
    theta : (..., n) float64
    """
    q = _angles("q", q)
    with np.errstate(over="ignore", invalid="ignore"):  # angles near DBL_MAX: inf is the answer
        return np.concatenate([q[..., :1], np.diff(q, axis=-1)], axis=-1)


def to_link_angles(theta: np.ndarray) -> np.ndarray:
    """Link angles of joint angles ``theta`` (the inverse of :func:`to_joint_angles`).

    Parameters
    ----------
    theta : (..., n) float64
        Joint angles, radians.

    Returns
    -------
    q : (..., n) float64
    """
    theta = _angles("theta", theta)
    with np.errstate(over="ignore", invalid="ignore"):  # angles near DBL_MAX: inf is the answer
        return np.cumsum(theta, axis=-1)


def _angles(name: str, value: np.ndarray) -> np.ndarray:
    array = as_float_array(name, value)
    if array.ndim == 0 or array.shape[-1] == 0:
        raise ShapeError(f"{name}: expected shape (..., n) with n >= 1, got {array.shape}")
    if np.isinf(array).any():
        index = tuple(int(i) for i in np.argwhere(np.isinf(array))[0])
        raise InvalidInputError(f"{name}: entry {list(index)} is infinite")
    return array
