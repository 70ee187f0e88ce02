"""Plots of optimised plans: joint limits shaded, status-3 points marked, optimised panels named."""

import math

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

import planarik  # noqa: E402
from planarik import Objective, paths, plot  # noqa: E402
from planarik.compare import compare  # noqa: E402

LENGTHS = [4.0, 3.5, 3.0, 2.5, 2.0]
Q0 = np.radians([150, 90, 80, 60, 40])
#: Joint 1 free, joints 2-4 within +-45 deg, joint 5 bounded above only.
LIMITS = np.radians([[-np.inf, np.inf], [-45, 45], [-45, 45], [-45, 45], [-np.inf, 30]])
#: No pose of the paper's line keeps +-5 deg on joints 2-5.
IMPOSSIBLE = np.radians([[-np.inf, np.inf]] + [[-5, 5]] * 4)
STATUS3 = "no pose within the limits (status 3)"


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def line():
    arm = planarik.PlanarArm(LENGTHS)
    return paths.slope_line(arm.end_effector(Q0), -1.0, 3.0)


def _spans(ax):
    """(low, high) in degrees of the shaded horizontal bands of ``ax``."""
    out = []
    for patch in ax.patches:
        if isinstance(patch, Rectangle):
            y0, h = patch.get_y(), patch.get_height()
            out.append((round(y0, 9), round(y0 + h, 9)))
    return sorted(out)


def _labels(fig):
    return {t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().texts}


def test_joint_angles_shade_what_is_outside_each_joints_limits(line):
    comparison = compare(LENGTHS, Q0, line, objective=Objective(), limits=LIMITS)
    fig = plot.plot_joint_angles(comparison.plans, LIMITS)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert len(axes) == 5
    assert _spans(axes[0]) == []  # joint 1 is free
    for ax in axes[1:4]:
        assert _spans(ax) == [(-180.0, -45.0), (45.0, 180.0)]
    assert _spans(axes[4]) == [(30.0, 180.0)]
    # One line per plan and joint, showing the wrapped joint angle in degrees.
    theta = np.degrees(np.angle(np.exp(1j * comparison.plans["previous"].joint_angles)))
    lines = axes[2].get_lines()
    assert len(lines) == 4
    np.testing.assert_allclose(lines[1].get_ydata(), theta[:, 2], atol=1e-12)
    assert "outside the limits" in _labels(fig)
    fig.canvas.draw()


def test_an_arc_across_180_degrees_is_shaded_as_one_band(line):
    # Joint 1 within 120..220 deg (across 180), joint 2 within -200..100 (from 160 round to 100).
    limits = np.radians([[120, 220], [-200, 100], [-180, 180], [-np.inf, np.inf], [-90, 90]])
    fig = plot.plot_joint_angles(compare(LENGTHS, Q0, line).plans, limits)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert _spans(axes[0]) == [(-140.0, 120.0)]
    assert _spans(axes[1]) == [(100.0, 160.0)]
    assert _spans(axes[2]) == [] and _spans(axes[3]) == []  # the whole circle, free
    assert _spans(axes[4]) == [(-180.0, -90.0), (90.0, 180.0)]


def test_a_comparison_with_limits_adds_the_joint_angle_row(line):
    comparison = compare(LENGTHS, Q0, line, objective=Objective(), limits=LIMITS)
    fig = plot.plot_comparison(comparison)
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert len(visible) == 4 + 1 + 5  # a plan per seeding, manipulability, a panel per joint
    titles = {ax.get_title() for ax in visible}
    assert "plan, seeding 'initial+link' (11 points)" in titles
    assert "plan, seeding 'previous' (11 points)" in titles
    fig.canvas.draw()
    plain = plot.plot_comparison(compare(LENGTHS, Q0, line))
    assert len(plain.axes) == 3  # no limits: the figure of before


def test_status_3_points_are_marked(line):
    comparison = compare(LENGTHS, Q0, line, seedings=("previous+limits",), limits=IMPOSSIBLE)
    plan = comparison.plans["previous+limits"]
    assert (plan.status == planarik.STATUS_OUTSIDE_LIMITS).all()
    for fig in (
        plot.plot_plan(plan),
        plot.plot_manipulability(comparison.plans),
        plot.plot_joint_angles(plan, IMPOSSIBLE),
    ):
        assert STATUS3 in _labels(fig)
        marked = [ln for ax in fig.axes for ln in ax.get_lines() if ln.get_label() == STATUS3]
        assert len(marked[0].get_xdata()) == len(plan.path)
    # A plan without status 3 has no such mark.
    assert STATUS3 not in _labels(plot.plot_plan(compare(LENGTHS, Q0, line).plans["initial"]))


def test_a_wrapping_joint_angle_does_not_draw_across_the_panel():
    # A 2-link arm turning once round the base: theta_1 wraps from 180 to -180 deg.
    arm = planarik.PlanarArm([1.0, 1.0])
    start = np.array([-math.acos(0.75), 2 * math.acos(0.75)])
    circle = paths.circle((0.0, 0.0), 1.5, 16, start_angle=0.0)
    plan = arm.plan(start, circle, seeding="previous")
    fig = plot.plot_joint_angles(plan)
    (line_1,) = fig.axes[0].get_lines()
    y = np.asarray(line_1.get_ydata(), dtype=float)
    assert np.isnan(y).sum() >= 1  # broken where it wraps
    segments = np.split(y, np.flatnonzero(np.isnan(y)))
    for segment in segments:
        finite = segment[np.isfinite(segment)]
        assert finite.size == 0 or np.abs(np.diff(finite)).max(initial=0.0) < 180.0
    # Every path point is still drawn, wrapped to (-180, 180].
    assert np.isfinite(y).sum() == len(circle)
    assert np.nanmax(y) <= 180.0 and np.nanmin(y) > -180.0


def test_joint_angles_refuse_limits_of_the_wrong_shape(line):
    plan = compare(LENGTHS, Q0, line).plans["initial"]
    with pytest.raises(planarik.ShapeError, match="limits"):
        plot.plot_joint_angles(plan, np.zeros((4, 2)))


def test_shaded_bands_are_where_the_core_puts_a_joint_outside_its_limits(line):
    # The oracle is the core's own test (planarik.limit_violations, tested on its own): an angle
    # is shaded exactly when the core judges it outside, here on a grid that is not the plot's
    # and a micro-degree either side of every edge.
    bounds_deg = [
        [-np.inf, np.inf],  # free: nothing shaded
        [150.0, 250.0],  # an arc across 180: allowed 150..180 and -180..-110
        [-np.inf, -100.0],  # one-sided upper bound
        [100.0, np.inf],  # one-sided lower bound
        [-30.0, 60.0],
    ]
    #: Where each joint's allowed arc ends, degrees in [-180, 180] (the seam +-180 included).
    edges_deg = [[], [150.0, -110.0], [-100.0], [100.0], [-30.0, 60.0]]
    limits = np.radians(bounds_deg)
    plan = compare(LENGTHS, Q0, line, seedings=("initial",)).plans["initial"]
    fig = plot.plot_joint_angles(plan, limits)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    for k, ax in enumerate(axes):
        bands = [
            (p.get_y(), p.get_y() + p.get_height()) for p in ax.patches if isinstance(p, Rectangle)
        ]
        edges = np.array(edges_deg[k] + [-180.0, 180.0])
        near = (edges[:, None] + [-1e-6, 1e-6]).ravel()
        samples = np.concatenate([np.linspace(-180.0, 180.0, 7919), near])
        # Clear of the 1e-10 rad (6e-9 degree) tolerance strip at each edge, and on the circle.
        clear = np.min(np.abs(samples[:, None] - edges[None, :]), axis=1) > 1e-7
        samples = samples[clear & (np.abs(samples) < 180.0)]
        violation = planarik.limit_violations(np.radians(samples)[:, None], limits[k : k + 1])
        outside = violation[:, 0] > planarik.LIMIT_TOLERANCE
        shaded = np.array([any(lo < x < hi for lo, hi in bands) for x in samples])
        np.testing.assert_array_equal(shaded, outside, err_msg=f"joint {k + 1}")
    # Nothing for the free joint; the arc across 180 leaves one band, each one-sided bound one.
    assert [len(_spans(ax)) for ax in axes] == [0, 1, 1, 1, 2]
