"""Every plot function renders a non-blank image of the expected size; the GIF has one frame per
path point; bad arguments are rejected."""

import math

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Ellipse, Wedge  # noqa: E402
from PIL import Image  # noqa: E402

import planarik  # noqa: E402
from planarik import paths, plot  # noqa: E402
from planarik.compare import compare  # noqa: E402

LENGTHS = [4.0, 3.5, 3.0, 2.5, 2.0]
Q0 = np.radians([150, 90, 80, 60, 40])


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def arm():
    return planarik.PlanarArm(LENGTHS)


@pytest.fixture(scope="module")
def line_plan(arm):
    return arm.plan(Q0, paths.slope_line(arm.end_effector(Q0), -1.0, 3.0), seeding="initial")


@pytest.fixture(scope="module")
def circle_comparison(arm):
    circle = paths.circle(arm.end_effector(Q0) - (0, 2), 2.0, 12, start_angle=math.pi / 2)
    return compare(arm, Q0, circle, loops=2)


def _pixels(fig):
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba())


def _assert_rendered(fig, size):
    img = _pixels(fig)
    assert img.shape == (size[1], size[0], 4)
    assert img[..., :3].var() > 0


def _legend_texts(fig):
    return {t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().texts}


def test_plot_pose_from_lengths_and_from_arm(arm):
    for arm_or_lengths in (LENGTHS, arm):
        fig = plot.plot_pose(arm_or_lengths, Q0, target=(3.0, 8.744))
        _assert_rendered(fig, (640, 640))
        ax = fig.axes[0]
        assert ax.get_xlabel() == "x (length units)" and ax.get_ylabel() == "y (length units)"
        assert ax.get_aspect() == 1.0
        assert {"arm", "target", "base", "end effector"} <= _legend_texts(fig)
        np.testing.assert_allclose(ax.lines[0].get_xydata(), arm.fk(Q0), atol=1e-12)


def test_plot_pose_rejects_many_poses(arm):
    with pytest.raises(planarik.ShapeError, match="q"):
        plot.plot_pose(arm, np.stack([Q0, Q0]))


def test_plot_pose_draws_into_a_given_axes():
    fig, axes = plt.subplots(1, 2, figsize=(8, 4), dpi=100)
    assert plot.plot_pose(LENGTHS, Q0, ax=axes[1]) is fig
    assert len(axes[1].lines) > 0 and len(axes[0].lines) == 0
    _assert_rendered(fig, (800, 400))


def test_plot_plan_fades_from_first_to_last_pose(line_plan):
    fig = plot.plot_plan(line_plan, every=3)
    _assert_rendered(fig, (640, 640))
    arms = [line for line in fig.axes[0].lines if line.get_alpha() is not None]
    # Poses 0, 3, 6, 9 and the last one, 10.
    assert len(arms) == 5
    alphas = [line.get_alpha() for line in arms]
    assert alphas == sorted(alphas) and alphas[0] == pytest.approx(0.15) and alphas[-1] == 1.0
    np.testing.assert_allclose(arms[-1].get_xydata(), line_plan.joint_points[-1])
    assert {"first pose", "last pose", "path", "path points"} <= _legend_texts(fig)


def test_plot_plan_marks_unreachable_points(arm):
    plan = arm.plan(Q0, paths.segment(arm.end_effector(Q0), (20.0, 0.0), 6))
    fig = plot.plot_plan(plan)
    _assert_rendered(fig, (640, 640))
    assert "unreachable" in _legend_texts(fig)


def test_plot_plan_rejects_bad_every(line_plan):
    with pytest.raises(planarik.InvalidInputError, match="every"):
        plot.plot_plan(line_plan, every=0)


def test_plot_manipulability_draws_each_plan_and_the_maximum(arm, line_plan):
    prev = arm.plan(Q0, line_plan.path, seeding="previous")
    fig = plot.plot_manipulability({"proposed": line_plan, "baseline": prev})
    _assert_rendered(fig, (640, 400))
    ax = fig.axes[0]
    np.testing.assert_allclose(ax.lines[0].get_ydata(), line_plan.manipulability)
    np.testing.assert_allclose(ax.lines[1].get_ydata(), prev.manipulability)
    np.testing.assert_array_equal(ax.lines[0].get_xdata(), np.arange(11))
    assert ax.lines[2].get_ydata()[0] == pytest.approx(23.75)  # sum(l^2) / 2
    assert {"proposed", "baseline"} <= _legend_texts(fig)
    assert ax.get_xlabel() == "path point index"


def test_plot_manipulability_labels_a_list_by_seeding_and_can_use_joint_angles(arm, line_plan):
    prev = arm.plan(Q0, line_plan.path, seeding="previous")
    fig = plot.plot_manipulability([line_plan, prev], wrt="joint")
    _assert_rendered(fig, (640, 400))
    assert {"initial", "previous"} <= _legend_texts(fig)
    expected = planarik.manipulability(LENGTHS, prev.link_angles, wrt="joint")
    np.testing.assert_allclose(fig.axes[0].lines[1].get_ydata(), expected)
    assert len(fig.axes[0].lines) == 2  # no link-angle maximum on a joint-angle plot


def test_plot_manipulability_rejects_bad_arguments(line_plan):
    with pytest.raises(planarik.InvalidInputError, match="wrt"):
        plot.plot_manipulability([line_plan], wrt="tool")
    with pytest.raises(planarik.InvalidInputError, match="plans"):
        plot.plot_manipulability({})


def test_plot_ellipses_area_is_pi_times_manipulability(line_plan):
    fig = plot.plot_ellipses(line_plan, [0, 5, -1], scale=0.1)
    _assert_rendered(fig, (640, 640))
    ellipses = [p for p in fig.axes[0].patches if isinstance(p, Ellipse)]
    assert len(ellipses) == 3
    for e, i in zip(ellipses, [0, 5, 10]):
        area = math.pi * (e.width / 2) * (e.height / 2)
        assert area == pytest.approx(math.pi * line_plan.manipulability[i] * 0.1**2, rel=1e-9)
        np.testing.assert_allclose(e.center, line_plan.path[i], atol=1e-12)


def test_plot_ellipses_default_scale_draws_the_largest_axis_at_15_percent_of_reach(line_plan):
    fig = plot.plot_ellipses(line_plan, range(11))
    widths = [p.width for p in fig.axes[0].patches if isinstance(p, Ellipse)]
    assert max(widths) / 2 == pytest.approx(0.15 * 15.0, rel=1e-12)


def test_plot_ellipses_major_axis_follows_the_jacobian():
    # Stretched two-link arm along x: J = [[0, 0], [1, 1]], so the ellipse is a vertical segment.
    plan = planarik.PlanarArm([1.0, 1.0]).plan([0.0, 0.0], [[2.0, 0.0], [2.0, 0.0]])
    e = next(
        p
        for p in plot.plot_ellipses(plan, [0], scale=1.0).axes[0].patches
        if isinstance(p, Ellipse)
    )
    assert e.width / 2 == pytest.approx(math.sqrt(2.0), rel=1e-12)
    assert e.height == pytest.approx(0.0, abs=1e-7)
    assert abs(math.cos(math.radians(e.angle))) == pytest.approx(0.0, abs=1e-7)


def test_plot_ellipses_rejects_bad_indices(arm, line_plan):
    with pytest.raises(planarik.InvalidInputError, match="out of range"):
        plot.plot_ellipses(line_plan, [11])
    with pytest.raises(planarik.InvalidInputError, match="integer"):
        plot.plot_ellipses(line_plan, [1.5])
    far = arm.plan(Q0, paths.segment(arm.end_effector(Q0), (20.0, 0.0), 6))
    with pytest.raises(planarik.InvalidInputError, match="unreachable"):
        plot.plot_ellipses(far, [-1])


def test_plot_workspace_draws_the_annulus_and_marks_points_outside():
    arm = planarik.PlanarArm([5.0, 1.0, 1.0])  # r = 3, R = 7
    path = paths.segment((0.0, 4.0), (0.0, 9.0), 5)
    fig = plot.plot_workspace(arm, path=path)
    _assert_rendered(fig, (640, 640))
    (ring,) = [p for p in fig.axes[0].patches if isinstance(p, Wedge)]
    assert ring.r == pytest.approx(7.0) and ring.width == pytest.approx(4.0)
    assert {"path", "outside workspace"} <= _legend_texts(fig)


def test_plot_workspace_of_an_arm_that_reaches_its_base_is_a_disc():
    fig = plot.plot_workspace(LENGTHS)
    (ring,) = [p for p in fig.axes[0].patches if isinstance(p, Wedge)]
    assert ring.r == pytest.approx(15.0) and ring.width is None
    _assert_rendered(fig, (640, 640))


def test_plot_comparison_and_plot_drift(circle_comparison):
    fig = plot.plot_comparison(circle_comparison)
    _assert_rendered(fig, (1050, 900))
    assert len(fig.axes) == 3
    fig = plot.plot_drift(circle_comparison, "previous")
    _assert_rendered(fig, (640, 640))
    assert {"start", "after loop 1", "after loop 2"} <= _legend_texts(fig)


def test_plot_drift_needs_a_closed_path(arm, line_plan):
    open_comparison = compare(arm, Q0, line_plan.path)
    with pytest.raises(planarik.InvalidInputError, match="closed"):
        plot.plot_drift(open_comparison)


def test_animate_writes_one_gif_frame_per_path_point(tmp_path, line_plan):
    out = plot.animate(line_plan, tmp_path / "plan.gif", fps=5)
    assert out == tmp_path / "plan.gif"
    with Image.open(out) as gif:
        assert gif.n_frames == 11
        assert gif.size == (640, 640)
    assert [p.name for p in tmp_path.iterdir()] == ["plan.gif"]  # no temporary file left
    assert plt.get_fignums() == []  # the animation's figure is closed


def test_animate_shows_unreachable_points_as_their_own_frames(tmp_path, arm):
    plan = arm.plan(Q0, paths.segment(arm.end_effector(Q0), (20.0, 0.0), 5))
    with Image.open(plot.animate(plan, tmp_path / "far.gif")) as gif:
        assert gif.n_frames == 6


def test_animate_mp4_without_ffmpeg_raises_a_clear_error(tmp_path, line_plan, monkeypatch):
    from matplotlib import animation

    monkeypatch.setattr(animation.writers, "is_available", lambda name: False)
    with pytest.raises(planarik.PlanarikError, match="ffmpeg"):
        plot.animate(line_plan, tmp_path / "plan.mp4")
    assert list(tmp_path.iterdir()) == []


def test_animate_rejects_unknown_formats_and_bad_fps(tmp_path, line_plan):
    with pytest.raises(planarik.InvalidInputError, match="gif or .mp4"):
        plot.animate(line_plan, tmp_path / "plan.avi")
    with pytest.raises(planarik.InvalidInputError, match="fps"):
        plot.animate(line_plan, tmp_path / "plan.gif", fps=0)
    assert list(tmp_path.iterdir()) == []


def test_save_writes_the_expected_pixel_size(tmp_path, line_plan):
    fig = plot.plot_plan(line_plan)
    for dpi, size in ((100, (640, 640)), (50, (320, 320))):
        out = plot.save(fig, tmp_path / f"plan_{dpi}.png", dpi=dpi)
        with Image.open(out) as img:
            assert img.size == size
            assert np.asarray(img.convert("L")).var() > 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plan_100.png", "plan_50.png"]
