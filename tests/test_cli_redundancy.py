"""``planarik plan --objective/--limits-deg/--starts`` and ``planarik paper``'s optimised table.

Expected values come from closed forms (the link-angle manipulability's maximum sum(l^2)/2 =
23.75 for the paper's arm), from the published tables, and from independent NumPy checks of the
end effector and the joint limits.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from markdown_table import table
from PIL import Image

from planarik.cli import main

LENGTHS = np.array([4.0, 3.5, 3.0, 2.5, 2.0])
PAPER = ["plan", "--lengths", "4,3.5,3,2.5,2", "--q0-deg", "150,90,80,60,40"]
LINE = [*PAPER, "--slope", "-1", "--target-x", "3"]
LIMITS_45 = "--limits-deg=-inf:inf,-45:45,-45:45,-45:45,-45:45"
LIMITS_45_RAD = np.radians([[-np.inf, np.inf]] + [[-45, 45]] * 4)
PAPER_MAX = 0.5 * float(np.sum(LENGTHS**2))  # 23.75


def _error_line(capsys):
    err = capsys.readouterr().err
    assert err.startswith("planarik plan: error: ")
    assert err.count("\n") == 1 and "Traceback" not in err
    return err


def numpy_end_effector(q):
    return np.stack([(LENGTHS * np.cos(q)).sum(-1), (LENGTHS * np.sin(q)).sum(-1)], axis=-1)


def numpy_violation(q, limits):
    """Largest distance of a wrapped joint angle beyond limits within (-pi, pi] (the flags of
    these tests give no arc across pi, where the two readings of the limits agree)."""
    assert (np.abs(limits[np.isfinite(limits)]) <= np.pi).all()
    theta = np.concatenate([q[..., :1], np.diff(q, axis=-1)], axis=-1)
    theta = np.angle(np.exp(1j * theta))
    return np.maximum(np.maximum(limits[:, 0] - theta, theta - limits[:, 1]), 0.0).max(-1)


def test_objective_adds_the_optimised_columns_at_the_closed_form_maximum(capsys):
    assert main([*LINE, "--objective", "manipulability"]) == 0
    columns, rows = table(capsys.readouterr().out)
    assert columns == ["initial", "previous", "initial+link", "previous+link"]
    assert rows["manipulability at end (link)"][2:] == [f"{PAPER_MAX:.4f}"] * 2
    # The plain columns are the paper's sweep: the end is 23.0487 / 21.2872 (< the maximum).
    assert all(float(v) < PAPER_MAX - 0.5 for v in rows["manipulability at end (link)"][:2])
    assert rows["points solved / clamped / unreachable"] == ["11 / 0 / 0"] * 4
    assert "points breaking a joint limit" not in rows  # no limits, no limit rows


def test_joint_objective_with_one_seeding(capsys):
    assert main([*LINE, "--objective", "joint-manipulability", "--seeding", "previous"]) == 0
    columns, rows = table(capsys.readouterr().out)
    assert columns == ["previous", "previous+joint"]
    plain, best = (float(v) for v in rows["manipulability mean (joint)"])
    assert best > plain


@pytest.mark.parametrize("objective", [[], ["--objective", "none"]])
def test_limits_alone_keep_the_limits_and_the_plain_columns_break_them(tmp_path, capsys, objective):
    out = tmp_path / "plan.npz"
    assert main([*LINE, LIMITS_45, *objective, "--out", str(out)]) == 0
    columns, rows = table(capsys.readouterr().out)
    assert columns == ["initial", "previous", "initial+limits", "previous+limits"]
    with np.load(out) as data:
        np.testing.assert_array_equal(data["limits"], LIMITS_45_RAD)
        path = data["path"]
        for k, name in enumerate(columns):
            q = data[f"{name}_link_angles"]
            beyond = numpy_violation(q, LIMITS_45_RAD)
            assert rows["points breaking a joint limit"][k] == str(
                int(np.count_nonzero(beyond > 1e-12))
            )
            assert np.abs(numpy_end_effector(q) - path).max() <= 1e-12 * LENGTHS.sum()
            if "+" in name:
                assert beyond.max() <= 1e-12
                assert (data[f"{name}_status"] == 0).all()
    # q0 has theta_2 = -60 deg, outside +-45: the plain plans start outside the limits.
    assert int(rows["points breaking a joint limit"][0]) >= 1


def test_starts_and_limits_write_json_with_null_for_a_free_side(tmp_path, capsys):
    out = tmp_path / "plan.json"
    argv = [*LINE, "--objective", "manipulability", LIMITS_45, "--starts", "3", "--out", str(out)]
    assert main(argv) == 0
    data = json.loads(out.read_text())
    assert data["limits"][0] == [None, None]
    np.testing.assert_allclose(data["limits"][1], np.radians([-45, 45]))
    q = np.array(data["plans"]["previous+link"]["link_angles"])
    assert numpy_violation(q, LIMITS_45_RAD).max() <= 1e-12
    assert np.abs(numpy_end_effector(q) - np.array(data["path"])).max() <= 1e-12 * 15
    assert data["summary"]["previous+link"]["limits_broken"] == 0


def test_an_arc_across_180_degrees_is_accepted(tmp_path, capsys):
    out = tmp_path / "plan.npz"
    argv = [*LINE, "--limits-deg=120:220,-inf:-40,-60:60,-60:60,-60:60", "--out", str(out)]
    assert main([*argv, "--objective", "manipulability"]) == 0
    _, rows = table(capsys.readouterr().out)
    assert rows["points breaking a joint limit"][2:] == ["0", "0"]
    with np.load(out) as data:
        np.testing.assert_allclose(data["limits"][0], np.radians([120, 220]))
        q = data["previous+link_link_angles"]
        theta_1 = np.degrees(np.mod(q[:, 0], 2 * np.pi))  # in 120..220 read on [0, 360)
        assert ((theta_1 >= 120 - 1e-9) & (theta_1 <= 220 + 1e-9)).all()


def test_no_pose_within_the_limits_is_counted_as_status_3(tmp_path, capsys):
    out = tmp_path / "plan.csv"
    argv = [*LINE, "--limits-deg=-inf:inf,-5:5,-5:5,-5:5,-5:5", "--seeding", "initial"]
    assert main([*argv, "--out", str(out)]) == 0
    columns, rows = table(capsys.readouterr().out)
    assert columns == ["initial", "initial+limits"]
    assert rows["points with no pose within the limits (status 3)"] == ["0", "11"]
    assert rows["points solved / clamped / unreachable"] == ["11 / 0 / 0", "0 / 0 / 0"]
    statuses = [line.split(",")[4] for line in out.read_text().splitlines()[1:]]
    assert statuses == ["0"] * 11 + ["3"] * 11


def test_closed_path_drift_is_zero_for_optimised_initial(capsys):
    argv = [*PAPER, "--circle=-0.1611,9.9051,2", "--steps", "24", "--loops", "2"]
    assert main([*argv, "--objective", "manipulability"]) == 0
    columns, rows = table(capsys.readouterr().out)
    assert columns == ["initial", "previous", "initial+link", "previous+link"]
    assert rows["joint drift after 2 loops (rad)"][2] == "0"


def test_plot_and_animations_with_limits(tmp_path, capsys):
    figure, gif = tmp_path / "plan.png", tmp_path / "plan.gif"
    argv = [*LINE, LIMITS_45, "--objective", "manipulability", "--seeding", "previous"]
    assert main([*argv, "--plot", str(figure), "--animate", str(gif)]) == 0
    with Image.open(figure) as img:
        assert img.size[1] > 900  # the joint-angle row under the plans and manipulability
    for name in ("previous", "previous+link"):
        with Image.open(tmp_path / f"plan_{name}.gif") as img:
            assert img.n_frames == 11


def test_timing_flags_still_work_with_an_objective(tmp_path, capsys):
    pytest.importorskip("toppra")
    out = tmp_path / "motion.npz"
    argv = [*LINE, "--objective", "manipulability", "--seeding", "initial"]
    timing = ["--max-velocity", "1", "--max-acceleration", "2", "--trajectory", str(out)]
    assert main([*argv, *timing]) == 0
    err = capsys.readouterr().err
    assert "initial: timed motion" in err and "initial+link: timed motion" in err
    with np.load(out) as data:
        theta = data["initial+link_joint_angles"]
        assert np.abs(np.diff(theta, axis=0)).max() < 1.0
        assert math.isfinite(float(data["initial+link_times"][-1]))


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (["--limits-deg=-90:90"], "--limits-deg: expected 5 LO:HI pairs"),
        (["--limits-deg=a:b,0:1,0:1,0:1,0:1"], "--limits-deg: joint 1: expected LO:HI"),
        (["--limits-deg=0:1,0:1,0:1,0:1,5"], "--limits-deg: joint 5: expected LO:HI"),
        (["--limits-deg=0:1:2,0:1,0:1,0:1,0:1"], "--limits-deg: joint 1"),
        (
            ["--limits-deg=10:-10,0:1,0:1,0:1,0:1"],
            "--limits-deg: joint 1, upper bound -10 deg: limits: entry [0, 1]",
        ),
        (
            ["--limits-deg=0:1,nan:1,0:1,0:1,0:1"],
            "--limits-deg: joint 2, lower bound nan deg: limits: entry [1, 0] is NaN",
        ),
        (["--limits-deg=0:1,0:1,inf:inf,0:1,0:1"], "--limits-deg: joint 3"),
        (
            ["--limits-deg=0:1,0:1,0:1,-200:200,0:1"],
            "--limits-deg: joint 4, upper bound 200 deg: limits: entry [3, 1]",
        ),
        (["--limits-deg=,,,,"], "--limits-deg: joint 1"),
        (["--limits-deg=0:1,-inf:-200,0:1,0:1,0:1"], "--limits-deg: joint 2, upper bound -200 deg"),
        (["--objective", "manipulability", "--starts", "0"], "--starts: expected an integer"),
        (["--objective", "manipulability", "--starts", "1025"], "--starts: expected an integer"),
        (["--objective", "manipulability", "--starts", "two"], "--starts: expected an integer"),
        (["--starts", "4"], "--starts needs --objective or --limits-deg"),
        (["--objective", "none"], "--objective none (limits only) needs --limits-deg"),
    ],
)
def test_bad_redundancy_flags_exit_2_with_one_line_naming_the_flag(
    tmp_path, capsys, flags, message
):
    out = tmp_path / "plan.npz"
    assert main([*LINE, *flags, "--out", str(out)]) == 2
    assert message in _error_line(capsys)
    assert not out.exists()


def test_an_unknown_objective_is_an_argument_error(capsys):
    with pytest.raises(SystemExit) as exc:
        main([*LINE, "--objective", "best"])
    assert exc.value.code == 2
    assert "--objective" in capsys.readouterr().err


def test_the_plain_table_is_unchanged_without_the_new_flags(capsys):
    assert main(LINE) == 0
    columns, rows = table(capsys.readouterr().out)
    assert columns == ["initial", "previous"]
    assert "joint step from q0 to the first point (rad)" not in rows
    assert "points breaking a joint limit" not in rows


# --- planarik paper ---------------------------------------------------------------------------


def test_paper_prints_the_optimised_table_beside_the_published_values(tmp_path, capsys, tables):
    assert main(["paper", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("Table 7"))
    header = lines[start + 4].split()
    assert header == ["initial", "previous", "initial", "previous", "initial+link", "previous+link"]
    rows = {}
    for line in lines[start + 5 : start + 5 + 13]:
        label, values = line[:9].strip(), [float(v) for v in line[9:].split()[:6]]
        rows[label] = values
    published = [
        tables["initial_seeding"]["manipulability"],
        tables["previous_seeding"]["manipulability"],
    ]
    labels = ["start", *[f"point {i}" for i in range(2, 11)], "target"]
    for i, label in enumerate(labels):
        assert rows[label][0] == pytest.approx(published[0][i], abs=5e-5)
        assert rows[label][1] == pytest.approx(published[1][i], abs=5e-5)
        # Optimised: never below the published (or plain) value, never above the maximum.
        for k in (4, 5):
            assert max(rows[label][:4]) - 5e-5 <= rows[label][k] <= PAPER_MAX + 5e-5
    assert rows["target"][4:] == [PAPER_MAX, PAPER_MAX]  # printed 23.7500
    assert rows["mean"][0] == pytest.approx(np.mean(published[0]), abs=5e-5)
    assert "sum(l^2)/2 = 23.7500" in out
    assert "every point solved within them" in out


def test_timing_a_plan_outside_the_joint_limits_needs_its_flag(tmp_path, capsys):
    pytest.importorskip("toppra", reason="needs toppra (planarik[timing])")
    # +-5 deg on joints 2-5 cannot hold the paper's start pose (its joint 2 is -60 deg): every
    # point of the limited plans is status 3.
    flags = [*LINE, "--limits-deg=-inf:inf,-5:5,-5:5,-5:5,-5:5"]
    timing = ["--max-velocity", "1", "--max-acceleration", "2"]
    assert main([*flags, *timing]) == 2
    line = _error_line(capsys)
    assert "outside the joint limits (the first is point 0)" in line
    assert "--time-outside-limits" in line
    assert main([*flags, *timing, "--time-outside-limits"]) == 0
    assert "initial+limits: timed motion" in capsys.readouterr().err
