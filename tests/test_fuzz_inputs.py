"""The inputs that cannot be right under a bounded fuzz: malformed URDF text and degenerate plans
to time give a PlanarikError or a correct result, never another exception, a warning or output.

The generator and the property are ``fuzz/python_inputs.py``'s (the atheris harness, which runs
longer; see its docstring); here Hypothesis makes the choices, so a failure shrinks and replays.
"""

from __future__ import annotations

import numpy as np
import pytest
from fuzz_harness import hypothesis_source, load
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

pytest.importorskip("yourdfpy", reason="the URDF input class needs yourdfpy (planarik[urdf])")
pytest.importorskip("toppra", reason="the retime input class needs toppra (planarik[timing])")

inputs = load("python_inputs")


FUZZ = settings(
    max_examples=100,
    deadline=None,
    # The same examples every run (the atheris harness explores; the suite must not flake).
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


@pytest.mark.parametrize("input_class", inputs.INPUT_CLASSES)
@FUZZ
@given(data=st.data())
def test_each_input_class_raises_a_planarik_error_or_is_correct(input_class, data):
    inputs.run_case(inputs.make_case(hypothesis_source(inputs, data), input_class))


# --- the property itself: it knows a fault when it sees one --------------------------------------


def _case(call, check=lambda result: None, refused=lambda error: None):
    return inputs.Case("a test call", call, check, refused)


def test_another_exception_a_warning_or_output_is_a_finding():
    import os
    import warnings

    def raises():
        raise OSError("File name too long")

    with pytest.raises(inputs.Finding, match="OSError: File name too long"):
        inputs.run_case(_case(raises))
    with pytest.raises(inputs.Finding, match="RuntimeWarning: overflow"):
        inputs.run_case(_case(lambda: warnings.warn("overflow", RuntimeWarning, stacklevel=1)))
    with pytest.raises(inputs.Finding, match="output during the call: 'from C'"):
        inputs.run_case(_case(lambda: os.write(2, b"from C")))  # below sys.stderr
    with pytest.raises(inputs.Finding, match="output during the call: 'log WARNING: parsed"):
        inputs.run_case(_case(lambda: __import__("logging").getLogger("x").warning("parsed")))


def test_a_secret_or_a_long_message_in_a_refusal_is_a_finding():
    import planarik

    def leaks():
        raise planarik.urdf.URDFError(f"cannot read {inputs.SECRET}")

    with pytest.raises(inputs.Finding, match="secret file's content"):
        inputs.run_case(_case(leaks))

    def long():
        raise planarik.urdf.URDFError("x" * 1000)

    with pytest.raises(inputs.Finding, match="message of 1000 characters"):
        inputs.run_case(_case(long))


def test_a_trajectory_over_its_limits_or_off_its_poses_is_a_finding(monkeypatch):
    import planarik

    q = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.5]])
    passed = {"max_velocity": 1.0, "max_acceleration": 2.0}
    timing = inputs.Timing(q, inputs._joint_angles(q), np.ones(2), np.full(2, 2.0), passed, [])
    inputs.run_case(inputs._retime_case(timing, None))  # the real retime passes
    real = planarik.retime

    def too_fast(*args, **kwargs):
        traj = real(*args, **kwargs)
        return planarik.Trajectory(
            traj.times / 2,
            traj.joint_angles,
            2 * traj.joint_velocities,
            4 * traj.joint_accelerations,
            traj.waypoints,
            traj._law,
        )

    monkeypatch.setattr(planarik, "retime", too_fast)
    with pytest.raises(inputs.Finding, match="velocity .* x its limit at the samples"):
        inputs.run_case(inputs._retime_case(timing, None))

    def off_the_poses(*args, **kwargs):
        traj = real(*args, **kwargs)
        angles = traj.joint_angles.copy()
        angles[1:] += 1e-9
        return planarik.Trajectory(
            traj.times,
            angles,
            traj.joint_velocities,
            traj.joint_accelerations,
            traj.waypoints,
            traj._law,
        )

    monkeypatch.setattr(planarik, "retime", off_the_poses)
    with pytest.raises(inputs.Finding, match="a planned pose missed by 1e-09 rad"):
        inputs.run_case(inputs._retime_case(timing, None))


def test_noise_that_changes_the_arm_is_a_finding():
    import planarik

    arm = planarik.PlanarArm([1.0, 2.0])
    other = planarik.PlanarArm([1.0, 2.0 + 1e-15])
    with pytest.raises(AssertionError):
        inputs._same_arm(other, arm)
    inputs._close_arm(other, arm)  # within 1e-12 of the reach
    with pytest.raises(AssertionError):
        inputs._close_arm(planarik.PlanarArm([1.0, 2.0 + 1e-11]), arm)
