"""Yoshikawa's manipulability (docs/method.md): the paper's value, the maximum
``sum(l^2) / 2``, singular poses, the joint-angle Jacobian, accuracy near singularity against
50-digit arithmetic, and leading shapes.

With link angles, ``det(J J^T) = (a^2 - |z|^2) / 4`` where ``a = sum l_i^2`` and
``z = sum l_i^2 exp(2 i q_i)``, so ``m <= a / 2`` with equality exactly when ``z = 0``.
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest

import planarik

MAXIMUM = 23.75  # sum(l^2) / 2 for [4, 3.5, 3, 2.5, 2]


def link_jacobian(lengths: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The 2 x n Jacobian of the end effector by the link angles: column i is l_i(-sin, cos)."""
    return np.stack([-lengths * np.sin(q), lengths * np.cos(q)])


def theta_to_q(n: int) -> np.ndarray:
    """``dq / dtheta``: ``q_i = theta_1 + ... + theta_i``, lower-triangular ones."""
    return np.tril(np.ones((n, n)))


def yoshikawa(jacobian: np.ndarray) -> float:
    return math.sqrt(max(0.0, float(np.linalg.det(jacobian @ jacobian.T))))


def mp_manipulability(lengths: np.ndarray, q: np.ndarray, wrt: str) -> mpmath.mpf:
    """The exact (50-digit) measure of the float64 pose, by Cauchy-Binet."""
    with mpmath.workdps(50):
        columns = [
            (
                -mpmath.mpf(float(length)) * mpmath.sin(mpmath.mpf(float(angle))),
                mpmath.mpf(float(length)) * mpmath.cos(mpmath.mpf(float(angle))),
            )
            for length, angle in zip(lengths, q)
        ]
        if wrt == "joint":
            columns = [
                (mpmath.fsum(c[0] for c in columns[k:]), mpmath.fsum(c[1] for c in columns[k:]))
                for k in range(len(columns))
            ]
        squared = mpmath.fsum(
            (columns[i][0] * columns[j][1] - columns[j][0] * columns[i][1]) ** 2
            for i in range(len(columns))
            for j in range(i + 1, len(columns))
        )
        return mpmath.sqrt(squared)


def test_the_papers_initial_pose_gives_22_5004(lengths, q0):
    assert abs(float(planarik.manipulability(lengths, q0)) - 22.5004) <= 5e-5


def test_the_link_measure_equals_numpys_determinant_on_random_poses(lengths):
    rng = np.random.default_rng(1)
    q = rng.uniform(-np.pi, np.pi, (200, 5))
    expected = [yoshikawa(link_jacobian(lengths, row)) for row in q]
    np.testing.assert_allclose(planarik.manipulability(lengths, q), expected, rtol=1e-12, atol=0)


def test_the_joint_measure_is_that_of_j_link_times_dq_dtheta(lengths):
    rng = np.random.default_rng(2)
    q = rng.uniform(-np.pi, np.pi, (200, 5))
    T = theta_to_q(5)
    expected = [yoshikawa(link_jacobian(lengths, row) @ T) for row in q]
    got = planarik.manipulability(lengths, q, wrt="joint")
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12)
    # the joint Jacobian's columns are the sums of the link columns k..n
    J = link_jacobian(lengths, q[0])
    np.testing.assert_allclose(J @ T, np.cumsum(J[:, ::-1], axis=1)[:, ::-1], rtol=0, atol=1e-14)


def test_the_two_measures_differ(lengths, q0):
    link = float(planarik.manipulability(lengths, q0, wrt="link"))
    joint = float(planarik.manipulability(lengths, q0, wrt="joint"))
    assert abs(link - joint) > 1.0


def test_the_maximum_is_attained_where_the_doubled_angles_close(lengths):
    # z = sum w_i exp(2 i q_i) = 0 with w = l^2 = [16, 12.25, 9, 6.25, 4]: put the last three
    # along one direction (19.25) and close a triangle with sides 16, 12.25 and 19.25.
    w = lengths**2
    a, b, c = w[0], w[1], w[2:].sum()
    gamma = math.acos((a * a + b * b - c * c) / (2 * a * b))  # angle between sides a and b
    phi_b = math.pi - gamma
    end = a + b * complex(math.cos(phi_b), math.sin(phi_b))
    phi_c = math.atan2(-end.imag, -end.real)
    q = np.array([0.0, phi_b, phi_c, phi_c, phi_c]) / 2
    assert abs(np.sum(w * np.exp(2j * q))) < 1e-13
    assert abs(float(planarik.manipulability(lengths, q)) - MAXIMUM) <= 1e-12


def test_a_dense_search_never_exceeds_sum_l2_over_2(lengths):
    rng = np.random.default_rng(3)
    q = rng.uniform(-np.pi, np.pi, (1_000_000, 5))
    m = planarik.manipulability(lengths, q)
    assert np.isfinite(m).all() and (m >= 0).all()
    assert m.max() <= MAXIMUM + 1e-12
    # refine the best poses by random local steps of shrinking size
    best = q[np.argsort(m)[-16:]]
    for step in np.geomspace(0.1, 1e-6, 40):
        trial = best[:, None, :] + rng.normal(0, step, (16, 256, 5))
        trial = np.concatenate([best[:, None, :], trial], axis=1)
        values = planarik.manipulability(lengths, trial)
        assert values.max() <= MAXIMUM + 1e-12
        best = trial[np.arange(16), values.argmax(axis=1)]
    found = planarik.manipulability(lengths, best).max()
    assert MAXIMUM - 1e-3 <= found <= MAXIMUM + 1e-12


@pytest.mark.parametrize("wrt", ["link", "joint"])
@pytest.mark.parametrize("angle", [0.0, 0.3, np.pi / 2, 2.0, np.pi, -1.0, -np.pi / 4, 100.0])
def test_stretched_and_folded_poses_give_zero_never_nan(lengths, wrt, angle):
    stretched = np.full(5, angle)
    folded = angle + np.array([0, np.pi, 0, np.pi, np.pi])
    m = planarik.manipulability(lengths, np.stack([stretched, folded]), wrt=wrt)
    assert not np.isnan(m).any()
    assert (m >= 0).all()
    assert m.max() < 1e-12


@pytest.mark.parametrize("wrt", ["link", "joint"])
@pytest.mark.parametrize("offset", [1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12])
def test_near_singular_poses_match_50_digit_arithmetic(lengths, wrt, offset):
    rng = np.random.default_rng(int(-math.log10(offset)))
    for _ in range(20):
        angle = rng.uniform(-np.pi, np.pi)
        q = angle + offset * rng.choice([-1.0, 1.0], 5) * rng.uniform(0.1, 1.0, 5)
        q[rng.integers(5)] = angle  # at least one link exactly on the line
        got = float(planarik.manipulability(lengths, q, wrt=wrt))
        expected = mp_manipulability(lengths, q, wrt)
        assert abs(got - float(expected)) <= 1e-12, (q.tolist(), got, expected)


@pytest.mark.parametrize("wrt", ["link", "joint"])
@pytest.mark.parametrize("shape", [(), (3,), (2, 4), (0,), (2, 0, 3)])
def test_leading_shapes_are_preserved(lengths, wrt, shape):
    rng = np.random.default_rng(4)
    q = rng.uniform(-np.pi, np.pi, (*shape, 5))
    m = planarik.manipulability(lengths, q, wrt=wrt)
    assert isinstance(m, np.ndarray)
    assert m.shape == shape
    assert m.dtype == np.float64
    flat = planarik.manipulability(lengths, q.reshape(-1, 5), wrt=wrt)
    np.testing.assert_array_equal(m.reshape(-1), flat)
