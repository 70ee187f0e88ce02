"""Command-line values that start with a minus sign, and .npz inputs without the named array
(issue "Refuse what cannot be right", items 1 and 2).

A negative first number is the common case (``--limits-deg -180:180,...``, ``--to -2,5``): it is
taken as the option's value, exactly as the ``--option=value`` spelling. An ``.npz`` input must
hold the array its option names, or exactly one array; any other archive is refused, naming the
arrays it has.
"""

from __future__ import annotations

import numpy as np
import pytest

import planarik
from planarik.cli import build_parser, main

LENGTHS = "4,3.5,3,2.5,2"
Q0 = np.radians([150, 90, 80, 60, 40])
PAPER = ["plan", "--lengths", LENGTHS, "--q0-deg", "150,90,80,60,40"]
LIMITS = "-180:180,-100:100,-100:100,-100:100,-100:100"


def _stdout(capsys, argv):
    status = main(argv)
    captured = capsys.readouterr()
    assert status == 0, captured.err
    return captured.out


def _error_line(capsys, command):
    err = capsys.readouterr().err
    assert err.startswith(f"planarik {command}: error: "), err
    assert err.count("\n") == 1 and "Traceback" not in err
    return err


# --- 1. values that start with a minus sign ---------------------------------------------------


@pytest.mark.parametrize(
    ("spaced", "joined"),
    [
        (["--limits-deg", LIMITS], [f"--limits-deg={LIMITS}"]),
        (["--limits-deg", "-inf:inf" + LIMITS[8:]], ["--limits-deg=-inf:inf" + LIMITS[8:]]),
    ],
)
def test_limits_deg_may_start_with_a_minus_sign(capsys, spaced, joined):
    line = ["--slope", "-1", "--target-x", "3", "--steps", "4"]
    out = _stdout(capsys, [*PAPER, *line, *spaced])
    assert "initial+limits" in out  # the limits were read, and planned with
    assert out == _stdout(capsys, [*PAPER, *line, *joined])


@pytest.mark.parametrize(
    ("spaced", "joined"),
    [
        (["--slope", "-1", "--target-x", "3"], ["--slope=-1", "--target-x=3"]),
        (["--slope", "-.5", "--target-x", "-3"], ["--slope=-.5", "--target-x=-3"]),
        (["--to", "-2,5"], ["--to=-2,5"]),
        (["--circle", "-1,2,3"], ["--circle=-1,2,3"]),
        (["--q0", "-1.5,0.3,0.2,0.1,0", "--to", "1,2"], ["--q0=-1.5,0.3,0.2,0.1,0", "--to=1,2"]),
    ],
)
def test_every_numeric_plan_option_may_start_with_a_minus_sign(capsys, spaced, joined):
    base = ["plan", "--lengths", LENGTHS, "--steps", "3"]
    q0 = [] if "--q0" in spaced else ["--q0-deg", "-30,90,80,60,40"]
    out = _stdout(capsys, [*base, *q0, *spaced])
    assert out.startswith("| metric | initial | previous |")
    assert out == _stdout(capsys, [*base, *[f"--q0-deg={v}" for v in q0[1:]], *joined])


def test_a_negative_q0_is_the_angles_given(tmp_path, capsys):
    # The end effector of q0 = (-90, 0) deg is (0, -2) for two unit links: the segment from
    # there to (1, 1) starts at (0, -2), so the first planned pose is q0 itself.
    argv = ["plan", "--lengths", "1,1", "--q0-deg", "-90,-90", "--to", "-1,1", "--steps", "2"]
    _stdout(capsys, [*argv, "--seeding", "initial", "--out", str(tmp_path / "p.npz")])
    with np.load(tmp_path / "p.npz") as z:
        (key,) = [k for k in z.files if k.endswith("link_angles")]
        np.testing.assert_allclose(z[key][0], np.radians([-90, -90]), rtol=0, atol=1e-12)


def test_a_value_that_is_an_option_is_still_a_missing_value(capsys):
    with pytest.raises(SystemExit) as exc:
        main([*PAPER, "--to", "--steps", "3"])
    assert exc.value.code == 2
    assert "--to: expected one argument" in capsys.readouterr().err


def test_the_help_says_negative_values_need_no_equals_sign():
    text = build_parser()._subparsers._group_actions[0].choices["plan"].format_help()
    assert "--limits-deg -180:180" in " ".join(text.split())


# --- 2. .npz inputs: the named array, or the only one -------------------------------------------


def _batch(folder, seeds, targets):
    argv = ["batch", "--lengths", LENGTHS, "--seeds", str(folder / seeds)]
    return main([*argv, "--targets", str(folder / targets), "--out", str(folder / "o.npz")])


TARGETS = np.array([[3.0, 8.744], [1.0, 1.0], [20.0, 0.0], [-2.0, 5.0]])


@pytest.fixture
def seed_file(tmp_path):
    np.save(tmp_path / "seed.npy", Q0)
    return tmp_path


def test_an_npz_without_the_named_array_is_refused_naming_its_arrays(seed_file, capsys):
    np.savez(seed_file / "t.npz", a=TARGETS, b=TARGETS[::-1])
    assert _batch(seed_file, "seed.npy", "t.npz") == 2
    err = _error_line(capsys, "batch")
    assert f"targets file {seed_file / 't.npz'}: no array 'targets'; it has 'a', 'b'" in err
    assert not (seed_file / "o.npz").exists()
    np.savez(seed_file / "s.npz", q=Q0, other=Q0)
    np.save(seed_file / "t.npy", TARGETS)
    assert _batch(seed_file, "s.npz", "t.npy") == 2
    assert "no array 'seeds'; it has 'q', 'other'" in _error_line(capsys, "batch")


def test_an_npz_with_one_array_of_any_name_is_that_array(seed_file, capsys):
    np.savez(seed_file / "t.npz", points=TARGETS)
    assert _batch(seed_file, "seed.npy", "t.npz") == 0
    capsys.readouterr()
    expected = planarik.solve_batch([4, 3.5, 3, 2.5, 2], Q0, TARGETS)
    with np.load(seed_file / "o.npz") as z:
        np.testing.assert_array_equal(z["link_angles"], expected.link_angles)


def test_plan_waypoints_npz_without_the_named_array_is_refused(tmp_path, capsys):
    waypoints = np.array([[1.0, 1.0], [1.5, 1.0], [1.5, 0.5]])
    np.savez(tmp_path / "w.npz", x=waypoints[:, 0], points=waypoints)
    argv = ["plan", "--lengths", "1,1", "--q0", "0.1,0.2", "--waypoints", str(tmp_path / "w.npz")]
    assert main(argv) == 2
    assert "no array 'waypoints'; it has 'x', 'points'" in _error_line(capsys, "plan")
    np.savez(tmp_path / "w.npz", points=waypoints)
    out = _stdout(capsys, argv)
    assert "| points solved / clamped / unreachable | 3 / 0 / 0 |" in out
