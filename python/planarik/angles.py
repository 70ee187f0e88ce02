"""Conversions between link angles and joint angles, the wrap of an angle, and the joint-limit
test: the last two are the core's own (``planarik._core``), the one definition planarik has.

Link angles ``q`` (the paper's convention, planarik's default) are absolute: ``q_i`` is link
``i``'s angle from the x-axis. Joint angles ``theta`` are relative: ``theta_1 = q_1`` and
``theta_k = q_k - q_{k-1}``. Both in radians, last axis the links; NaN rows pass through.
Masked arrays (``numpy.ma``), and lists holding one, are refused with ``InvalidInputError``
naming the argument, since the values under the mask would otherwise be used: pass the unmasked
rows or ``x.filled(value)``.
"""

from __future__ import annotations

import numpy as np

from . import _core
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


def wrap(angles: np.ndarray) -> np.ndarray:
    """Angles wrapped to (-pi, pi], any shape (NaN stays NaN): the wrap the joint limits use.

    Parameters
    ----------
    angles : (...) float64
        Radians.

    Returns
    -------
    wrapped : (...) float64
    """
    return _core.wrap_angles(as_float_array("angles", angles))


def limit_violations(theta: np.ndarray, limits: np.ndarray) -> np.ndarray:
    """How far each joint angle of ``theta`` (..., n) is outside ``limits`` (n, 2), radians.

    The core's test, the one every check of planarik uses: two finite bounds less than 2 pi
    apart are an arc from ``lower`` counter-clockwise to ``upper``; one infinite bound is the
    arc from the other to +-pi (what the angle wrapped to (-pi, pi] can meet); the distance is
    measured along the circle. A joint is within its limits when its violation is at most
    :data:`planarik.LIMIT_TOLERANCE`. NaN stays NaN.

    Parameters
    ----------
    theta : (..., n) float64
        Joint angles, radians.
    limits : (n, 2) float64
        Lower and upper bounds, as :class:`planarik.PlanarArm` takes them (checked the same way).

    Returns
    -------
    violations : (..., n) float64
        0 within the limits.
    """
    return _core.limit_violations(as_float_array("theta", theta), as_float_array("limits", limits))


def _angles(name: str, value: np.ndarray) -> np.ndarray:
    array = as_float_array(name, value)
    if array.ndim == 0 or array.shape[-1] == 0:
        raise ShapeError(f"{name}: expected shape (..., n) with n >= 1, got {array.shape}")
    if np.isinf(array).any():
        index = tuple(int(i) for i in np.argwhere(np.isinf(array))[0])
        raise InvalidInputError(f"{name}: entry {list(index)} is infinite")
    return array
