"""numpy masked arrays are refused by the public API, naming the argument (issue 9, item 4).

Converting one with ``np.asarray`` silently uses the values under the mask; planarik refuses
any masked array (whatever its mask, so the behaviour does not depend on the data) and any list
or tuple holding one, with InvalidInputError, before any work.
"""

from __future__ import annotations

import numpy as np
import pytest

import planarik
from planarik import paths

L = np.array([4.0, 3.5, 3.0, 2.5, 2.0])
Q0 = np.radians([150.0, 90.0, 80.0, 60.0, 40.0])
ARM = planarik.PlanarArm(L)
TARGETS = np.array([[3.0, 8.744], [1.0, 1.0], [20.0, 0.0]])
PATH = paths.segment(ARM.end_effector(Q0), [3.0, 8.0], 4)


def masked(a, where=None):
    """``a`` as a masked array: masked ``where`` (an index), or with nothing masked."""
    m = np.ma.masked_array(np.array(a, dtype=float), mask=False)
    if where is not None:
        m[where] = np.ma.masked
    return m


CALLS = {
    "solve_batch targets": (
        "targets",
        lambda: planarik.solve_batch(L, Q0, masked(TARGETS, (1, 0))),
    ),
    "solve_batch seeds": ("seeds", lambda: planarik.solve_batch(L, masked(Q0, 2), TARGETS)),
    "solve_batch lengths": ("lengths", lambda: planarik.solve_batch(masked(L), Q0, TARGETS)),
    "plan_batch paths": ("paths", lambda: planarik.plan_batch(L, Q0, masked(PATH, (2, 1)))),
    "plan_batch q0": ("q0", lambda: planarik.plan_batch(L, masked(Q0, 0), PATH)),
    "manipulability q": ("q", lambda: planarik.manipulability(L, masked([Q0, Q0], (1, 3)))),
    "manipulability lengths": ("lengths", lambda: planarik.manipulability(masked(L, 0), Q0)),
    "forward_kinematics q": ("q", lambda: planarik.forward_kinematics(L, masked(Q0))),
    "to_joint_angles": ("q", lambda: planarik.to_joint_angles(masked([Q0, Q0], (0, 1)))),
    "to_link_angles": ("theta", lambda: planarik.to_link_angles(masked(Q0, 4))),
    "PlanarArm lengths": ("lengths", lambda: planarik.PlanarArm(masked(L, 1))),
    "PlanarArm.solve target": ("target", lambda: ARM.solve(masked([3.0, 8.744], 0), Q0)),
    "PlanarArm.solve seed": ("seed", lambda: ARM.solve([3.0, 8.744], masked(Q0, 1))),
    "PlanarArm.plan q0": ("q0", lambda: ARM.plan(masked(Q0, 1), PATH)),
    "PlanarArm.plan path": ("path", lambda: ARM.plan(Q0, masked(PATH, (0, 0)))),
    "PlanarArm.fk": ("q", lambda: ARM.fk(masked(Q0, 1))),
    "PlanarArm.end_effector": ("q", lambda: ARM.end_effector(masked(Q0))),
    "paths.resample": ("path", lambda: paths.resample(masked(PATH, (1, 1)), 5)),
    "list of masked rows": ("targets", lambda: planarik.solve_batch(L, Q0, list(masked(TARGETS)))),
    "np.ma.masked in a list": (
        "targets",
        lambda: planarik.solve_batch(L, Q0, [[3.0, np.ma.masked]]),
    ),
    "np.ma.masked alone": ("q", lambda: planarik.to_joint_angles(np.ma.masked)),
    "nested tuple": ("theta", lambda: planarik.to_link_angles(([1.0, 2.0], (3.0, np.ma.masked)))),
}


@pytest.mark.parametrize("call", sorted(CALLS))
def test_a_masked_array_is_refused_naming_the_argument(call):
    name, fn = CALLS[call]
    with pytest.raises(planarik.InvalidInputError, match="masked array") as info:
        fn()
    assert str(info.value).startswith(f"{name}: ")


def test_the_unmasked_data_itself_is_accepted():
    m = masked(TARGETS, (1, 0))
    keep = ~np.ma.getmaskarray(m).any(axis=-1)
    result = planarik.solve_batch(L, Q0, m[keep].data)
    expected = planarik.solve_batch(L, Q0, TARGETS[[0, 2]])
    np.testing.assert_array_equal(result.link_angles, expected.link_angles)
    filled = planarik.to_joint_angles(masked(Q0, 2).filled(np.nan))
    assert np.isnan(filled[2:4]).all() and np.isfinite(filled[[0, 1, 4]]).all()


def test_plain_lists_and_arrays_still_convert():
    np.testing.assert_array_equal(
        planarik.to_link_angles([[1.0, 2.0], (3.0, 4.0)]), [[1.0, 3.0], [3.0, 7.0]]
    )
    self_holding = []
    self_holding.append(self_holding)
    with pytest.raises(planarik.ShapeError):  # not an endless search for a mask
        planarik.to_joint_angles(self_holding)
