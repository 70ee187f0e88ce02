"""Plots of arms, plans, manipulability and the workspace (needs ``planarik[plot]``).

matplotlib is imported inside the functions, so ``import planarik`` stays light and works without
it. Every plotting function draws into ``ax`` when given one (so plots compose into the user's own
figures) or into a new figure sized for 100 dpi, and returns the Figure. Spatial plots use equal
aspect, so a link of length 1 looks the same in every direction.
"""

from __future__ import annotations

import math
import operator
from pathlib import Path

import numpy as np

import planarik

from ._convert import positive_int
from ._files import write_atomically
from .errors import InvalidInputError, PlanarikError, ShapeError

__all__ = [
    "animate",
    "plot_comparison",
    "plot_drift",
    "plot_ellipses",
    "plot_joint_angles",
    "plot_manipulability",
    "plot_plan",
    "plot_pose",
    "plot_workspace",
    "save",
]

SQUARE = (6.4, 6.4)  # inches: 640 x 640 pixels at 100 dpi
WIDE = (6.4, 4.0)
ARM_COLOR = "C0"
PATH_COLOR = "C1"
BAD_COLOR = "C3"
LIMIT_COLOR = "0.5"


def plot_pose(arm_or_lengths, q, ax=None, *, target=None, label="arm", color=ARM_COLOR):
    """Draw one configuration: links, joints, base and end effector.

    Parameters
    ----------
    arm_or_lengths : PlanarArm or (n,) float
    q : (n,) float
        Link angles in radians.
    ax : matplotlib Axes, optional
    target : (2,) float, optional
        A point to mark, e.g. the IK target.
    label : str, default "arm"
    color : matplotlib colour, default "C0"

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = _figure_and_axes(ax, SQUARE)
    pts = planarik.forward_kinematics(_lengths(arm_or_lengths), q)
    if pts.ndim != 2:
        raise ShapeError(f"q must have shape (n,) for one pose, got {np.shape(q)}")
    _draw_arm(ax, pts, color=color, label=label)
    ax.plot(*pts[-1], "*", color=color, markersize=12, label="end effector")
    if target is not None:
        t = np.asarray(target, dtype=np.float64)
        ax.plot(*t, "x", color=BAD_COLOR, markersize=10, mew=2, label="target")
    _draw_base(ax)
    _finish_spatial(ax)
    return fig


def plot_plan(plan, ax=None, every=1):
    """Draw the arm along a plan, fading from the first pose (faint) to the last (solid).

    Parameters
    ----------
    plan : Plan
    ax : matplotlib Axes, optional
    every : int, default 1
        Draw every ``every``-th pose; the last pose is always drawn.

    Returns
    -------
    matplotlib.figure.Figure
    """
    step = positive_int("every", every)
    fig, ax = _figure_and_axes(ax, SQUARE)
    status = np.asarray(plan.status)
    m = status.size
    idx = [i for i in range(0, m, step) if status[i] != planarik.STATUS_UNREACHABLE]
    last = _last_with_configuration(status)
    if last is not None and (not idx or idx[-1] != last):
        idx.append(last)
    for j, (i, alpha) in enumerate(zip(idx, np.linspace(0.15, 1.0, len(idx)))):
        first, final = j == 0, j == len(idx) - 1
        label = "last pose" if final else ("first pose" if first else None)
        _draw_arm(ax, plan.joint_points[i], color=ARM_COLOR, alpha=float(alpha), label=label)
    _draw_path(ax, plan.path, status)
    _draw_base(ax)
    ax.set_title(f"plan, seeding {plan.seeding!r} ({m} points)")
    _finish_spatial(ax)
    return fig


def plot_manipulability(plans, ax=None, *, wrt="link", show_max=True):
    """Manipulability against path point index for one or more plans (the paper's Fig. 16).

    Points with status 3 (no pose within the joint limits found) are circled in red.

    Parameters
    ----------
    plans : dict of str to Plan, or sequence of Plan, or Plan
        A list is labelled by each plan's seeding.
    ax : matplotlib Axes, optional
    wrt : {"link", "joint"}, default "link"
        Parametrisation of the Jacobian; "link" is the paper's.
    show_max : bool, default True
        With ``wrt="link"`` and a single arm, draw the largest possible value ``sum(l_i^2) / 2``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    labelled = _labelled_plans(plans)
    if wrt not in ("link", "joint"):
        raise InvalidInputError(f"wrt must be 'link' or 'joint', got {wrt!r}")
    fig, ax = _figure_and_axes(ax, WIDE)
    marked = False
    for label, plan in labelled.items():
        m = _manipulability(plan, wrt)
        ax.plot(np.arange(m.size), m, "o-", markersize=4, label=label)
        outside = np.flatnonzero(np.asarray(plan.status) == planarik.STATUS_OUTSIDE_LIMITS)
        if outside.size:
            ax.plot(outside, m[outside], **_status3_style(None if marked else STATUS3_LABEL))
            marked = True
    arms = {tuple(np.asarray(p.lengths).tolist()) for p in labelled.values()}
    if show_max and wrt == "link" and len(arms) == 1:
        top = 0.5 * float(np.sum(np.square(next(iter(arms)))))
        ax.axhline(top, color="0.5", linestyle="--", label=f"maximum Σl²/2 = {top:.4g}")
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("path point index")
    ax.set_ylabel(f"manipulability, wrt {wrt} angles (length units²)")
    ax.set_title("Manipulability along the path")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    return fig


def plot_ellipses(plan, indices, ax=None, scale=None, *, wrt="link"):
    """Manipulability ellipses at chosen path points, with the arm in those poses.

    The ellipse at a point is ``{J u : |u| <= 1}`` for the 2 x n Jacobian ``J``: its semi-axes are
    the square roots of the eigenvalues of ``J J^T`` along its eigenvectors, so its area is
    ``pi`` times the manipulability. ``wrt="link"`` uses column ``i = l_i (-sin q_i, cos q_i)``.

    Parameters
    ----------
    plan : Plan
    indices : sequence of int
        Path point indices (negative counts from the end); each must have a configuration.
    ax : matplotlib Axes, optional
    scale : float, optional
        Length units per unit of ellipse axis; by default the largest semi-axis is drawn at 15% of
        the arm's reach.
    wrt : {"link", "joint"}, default "link"

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.patches import Ellipse

    rows = _check_indices(plan, indices)
    axes = [_ellipse_axes(plan.lengths, plan.link_angles[i], wrt) for i in rows]
    reach = float(np.sum(plan.lengths))
    if scale is None:
        biggest = max(a[0] for a in axes)
        scale = 0.15 * reach / biggest if biggest > 0 else 1.0
    scale = _positive_float("scale", scale)
    fig, ax = _figure_and_axes(ax, SQUARE)
    _draw_path(ax, plan.path, np.asarray(plan.status))
    for j, (i, (major, minor, angle)) in enumerate(zip(rows, axes)):
        _draw_arm(ax, plan.joint_points[i], color="0.55", label="arm" if j == 0 else None)
        ellipse = Ellipse(
            xy=plan.joint_points[i][-1],
            width=2 * major * scale,
            height=2 * minor * scale,
            angle=angle,
            facecolor="C2",
            alpha=0.35,
            edgecolor="C2",
            label=f"manipulability ellipse (×{scale:.3g})" if j == 0 else None,
        )
        ax.add_patch(ellipse)
    _draw_base(ax)
    ax.set_title(f"manipulability ellipses, seeding {plan.seeding!r}")
    _finish_spatial(ax)
    return fig


def plot_workspace(arm, path=None, ax=None):
    """The reachable annulus ``r_n <= |p| <= R_n`` and, optionally, a path in it.

    Parameters
    ----------
    arm : PlanarArm or (n,) float
    path : (M, 2) float, optional
        Points outside the workspace are marked.
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.patches import Wedge

    if not hasattr(arm, "reach"):
        arm = planarik.PlanarArm(arm)
    inner, outer = (float(r) for r in arm.reach)
    fig, ax = _figure_and_axes(ax, SQUARE)
    ring = Wedge(
        (0.0, 0.0),
        outer,
        0.0,
        360.0,
        width=(outer - inner) if inner > 0 else None,
        facecolor=ARM_COLOR,
        alpha=0.18,
        edgecolor=ARM_COLOR,
        label=f"workspace {inner:.4g} ≤ |p| ≤ {outer:.4g}",
    )
    ax.add_patch(ring)
    if path is not None:
        p = np.asarray(path, dtype=np.float64)
        if p.ndim != 2 or p.shape[1] != 2:
            raise ShapeError(f"path must have shape (M, 2), got {p.shape}")
        r = np.hypot(p[:, 0], p[:, 1])
        ax.plot(p[:, 0], p[:, 1], ".-", color=PATH_COLOR, label="path")
        outside = (r < inner) | (r > outer)
        if outside.any():
            ax.plot(*p[outside].T, "x", color=BAD_COLOR, mew=2, label="outside workspace")
    _draw_base(ax)
    ax.set_title("reachable workspace")
    _finish_spatial(ax)
    return fig


def plot_comparison(comparison, fig=None, every=None, *, joint_angles=None):
    """One panel per seeding's plan above the manipulability of all of them (Figs. 14-16).

    Parameters
    ----------
    comparison : Comparison
        From ``planarik.compare.compare``.
    fig : matplotlib Figure or SubFigure, optional
        Drawn into when given (it should be empty); otherwise a new figure.
    every : int, optional
        Passed to ``plot_plan``; by default about a dozen poses per plan.
    joint_angles : bool, optional
        Add a row of joint angles along the path (:func:`plot_joint_angles`), with the joint
        limits shaded. By default, when the comparison has limits.

    Returns
    -------
    matplotlib.figure.Figure
    """
    names = list(comparison.plans)
    limits = getattr(comparison, "limits", None)
    if joint_angles is None:
        joint_angles = limits is not None
    if fig is None:
        size = (5.0 * len(names) + 0.5, 13.0 if joint_angles else 9.0)
        fig = _pyplot().figure(figsize=size, dpi=100, layout="constrained")
    top = fig
    if joint_angles:
        top, bottom = fig.subfigures(2, 1, height_ratios=[5, 2.2])
    axes = top.subplot_mosaic([names, ["manipulability"] * len(names)], height_ratios=[3, 2])
    if every is None:
        every = max(1, math.ceil((len(comparison.path) - 1) / 12))
    for name in names:
        plan = comparison.plans[name]
        plot_plan(plan, ax=axes[name], every=every)
        if name != plan.seeding:  # an optimised seeding: its plan only knows its base seeding
            axes[name].set_title(f"plan, seeding {name!r} ({len(plan.path)} points)")
    plot_manipulability(comparison.plans, ax=axes["manipulability"])
    if joint_angles:
        plot_joint_angles(comparison.plans, limits, fig=bottom)
    return _figure_and_axes(axes["manipulability"], None)[0]


def plot_joint_angles(plans, limits=None, fig=None, *, ncols=None):
    """Joint angles along the path, one panel per joint, with the joint limits shaded.

    Each panel shows ``theta_k`` (``theta_1 = q_1``, ``theta_k = q_k - q_(k-1)``), wrapped to
    (-180, 180] degrees, for every plan; the angles outside joint ``k``'s limits are shaded grey
    (two finite bounds are an arc, which may cross 180), and points with status 3 (no pose
    within the limits found) are circled in red.

    Parameters
    ----------
    plans : dict of str to Plan, or sequence of Plan, or Plan
    limits : (n, 2) float, optional
        Lower and upper bounds on the joint angles, radians (+-inf for a free side), e.g.
        ``arm.limits`` or ``comparison.limits``.
    fig : matplotlib Figure or SubFigure, optional
        Drawn into when given (it should be empty); otherwise a new figure.
    ncols : int, optional
        Panels per row; by default ``min(n, 5)``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.ticker import MaxNLocator

    labelled = _labelled_plans(plans)
    n = int(np.asarray(next(iter(labelled.values())).link_angles).shape[-1])
    lim = None
    if limits is not None:
        lim = np.asarray(limits, dtype=np.float64)
        if lim.shape != (n, 2):
            raise ShapeError(f"limits must have shape ({n}, 2), got {lim.shape}")
    cols = min(n, 5) if ncols is None else positive_int("ncols", ncols)
    rows = math.ceil(n / cols)
    if fig is None:
        size = (2.6 * cols + 0.6, 2.3 * rows + 0.6)
        fig = _pyplot().figure(figsize=size, dpi=100, layout="constrained")
    axes = np.atleast_1d(fig.subplots(rows, cols, sharex=True, squeeze=False)).ravel()
    for ax in axes[n:]:
        ax.set_visible(False)
    marked = shaded = False
    for k, ax in enumerate(axes[:n]):
        if lim is not None:
            for below, above in _outside_bands(*np.degrees(lim[k])):
                label = None if shaded else "outside the limits"
                ax.axhspan(below, above, color=LIMIT_COLOR, alpha=0.25, lw=0, label=label)
                shaded = True
        for j, (label, plan) in enumerate(labelled.items()):
            theta = np.degrees(_wrap(np.asarray(plan.joint_angles)[:, k]))
            x, y = _break_at_wraps(theta)
            ax.plot(x, y, "-", color=f"C{j}", lw=1.5, label=label)
            outside = np.flatnonzero(np.asarray(plan.status) == planarik.STATUS_OUTSIDE_LIMITS)
            if outside.size:
                style = _status3_style(None if marked else STATUS3_LABEL)
                ax.plot(outside, theta[outside], **style)
                marked = True
        ax.set_ylim(-180.0, 180.0)
        ax.set_yticks([-180, -90, 0, 90, 180])
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_title(f"joint {k + 1}", fontsize="medium")
        ax.grid(alpha=0.3)
        if k % cols == 0:
            ax.set_ylabel("θ (degrees)")
        if k >= n - cols:
            ax.set_xlabel("path point index")
    handles, labels = [], []
    for ax in axes[:n]:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    axes[0].legend(handles, labels, fontsize="x-small", loc="best")
    return _figure_and_axes(axes[0], None)[0]


def plot_drift(comparison, seeding="previous", ax=None):
    """The arm at the start of a closed path and after each loop, for one seeding.

    With ``"initial"`` every pose is the same; with ``"previous"`` they drift apart.

    Parameters
    ----------
    comparison : Comparison
        Of a closed path (``comparison.closed``).
    seeding : str, default "previous"
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    if seeding not in comparison.loop_plans:
        raise InvalidInputError(
            f"seeding {seeding!r} has no loop plan: the path must be closed and compared with it"
        )
    plan = comparison.loop_plans[seeding]
    m, loops = len(comparison.path), comparison.loops
    fig, ax = _figure_and_axes(ax, SQUARE)
    ax.plot(*comparison.path.T, "--", color=PATH_COLOR, lw=1, label="path")
    _draw_arm(ax, plan.joint_points[0], color="k", label="start")
    for k, alpha in zip(range(1, loops + 1), np.linspace(0.3, 1.0, loops)):
        label = f"after loop {k}" if k in (1, loops) else None
        _draw_arm(ax, plan.joint_points[k * (m - 1)], color=ARM_COLOR, alpha=alpha, label=label)
    drift = comparison.summary[seeding].drift
    ax.set_title(f"seeding {seeding!r}: drift after {loops} loops {drift:.3g} rad")
    _draw_base(ax)
    _finish_spatial(ax)
    return fig


def animate(plan, filename, fps=10, *, dpi=100):
    """Write a GIF or MP4 of the arm moving along a plan, one frame per path point.

    Parameters
    ----------
    plan : Plan
    filename : str or Path
        Ends in ``.gif`` (written with Pillow) or ``.mp4`` (needs ``ffmpeg`` on PATH). The file
        appears only once complete.
    fps : float, default 10
    dpi : int, default 100

    Returns
    -------
    pathlib.Path
        The file written. (The figure is closed: an animation is a file, not a figure to reuse.)

    Raises
    ------
    PlanarikError
        For ``.mp4`` when ffmpeg is not installed.
    """
    from matplotlib import animation

    out = Path(filename)
    rate = _positive_float("fps", fps)
    writer = _writer(animation, out.suffix.lower(), rate)
    fig, update = _animation_frames(plan)
    frames = np.asarray(plan.status).size
    anim = animation.FuncAnimation(fig, update, frames=frames, repeat=False, blit=False)
    try:
        write_atomically(out, lambda tmp: anim.save(tmp, writer=writer, dpi=dpi))
    finally:
        _pyplot().close(fig)
    return out


def save(fig, path, dpi=100):
    """Save ``fig`` to ``path`` (format from the suffix) at ``dpi``; the file appears complete.

    Returns
    -------
    pathlib.Path
    """
    out = Path(path)
    fmt = out.suffix.lstrip(".").lower() or None
    write_atomically(out, lambda tmp: fig.savefig(tmp, dpi=dpi, format=fmt))
    return out


# --- drawing helpers ----------------------------------------------------------------------------


def _pyplot():
    try:
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("planarik.plot needs matplotlib: pip install 'planarik[plot]'") from exc
    return plt


def _figure_and_axes(ax, figsize):
    if ax is None:
        fig, ax = _pyplot().subplots(figsize=figsize, dpi=100, layout="constrained")
        return fig, ax
    try:
        fig = ax.get_figure(root=True)  # the Figure even when ax is in a SubFigure
    except TypeError:  # matplotlib < 3.10
        fig = ax.figure
    return fig, ax


def _draw_arm(ax, points, *, color, alpha=1.0, label=None):
    pts = np.asarray(points)
    ax.plot(pts[:, 0], pts[:, 1], "o-", color=color, alpha=alpha, lw=2, ms=4, label=label)


def _draw_base(ax):
    ax.plot(0.0, 0.0, "s", color="k", markersize=8, label="base")


def _draw_path(ax, path, status):
    p = np.asarray(path)
    ax.plot(p[:, 0], p[:, 1], "--", color=PATH_COLOR, lw=1, label="path")
    ax.plot(p[:, 0], p[:, 1], ".", color=PATH_COLOR, ms=6, label="path points")
    bad = status == planarik.STATUS_UNREACHABLE
    if bad.any():
        ax.plot(*p[bad].T, "x", color=BAD_COLOR, mew=2, ms=8, label="unreachable")
    outside = status == planarik.STATUS_OUTSIDE_LIMITS
    if outside.any():
        ax.plot(*p[outside].T, **_status3_style(STATUS3_LABEL))


STATUS3_LABEL = "no pose within the limits (status 3)"


def _status3_style(label):
    return dict(
        linestyle="none", marker="o", ms=9, mfc="none", mew=1.5, color=BAD_COLOR, label=label
    )


def _outside_bands(lo, hi):
    """The bands of (-180, 180] degrees outside the limits ``lo, hi`` (degrees), as the core
    reads them: two finite bounds are the arc from ``lo`` counter-clockwise to ``hi`` (it may
    cross 180); one infinite bound compares the other with the wrapped angle."""
    if math.isinf(lo) and math.isinf(hi):
        return []
    if math.isinf(lo) or math.isinf(hi):
        bands = [(-180.0, lo), (hi, 180.0)]
        return [(a, b) for a, b in bands if a < b]
    span = hi - lo
    if span >= 360.0:
        return []
    start = 180.0 - (180.0 - lo) % 360.0  # lo wrapped to (-180, 180]
    end = start + span
    if end <= 180.0:
        return [(a, b) for a, b in ((-180.0, start), (end, 180.0)) if a < b]
    return [(end - 360.0, start)]  # the arc crosses 180: what is outside is one band


def _wrap(x):
    """Angles wrapped to (-pi, pi], as the joint limits compare them."""
    return np.pi - np.mod(np.pi - x, 2.0 * np.pi)


def _break_at_wraps(degrees):
    """A NaN between consecutive values more than 180 degrees apart, so a line does not cross
    the plot where an angle wraps from 180 to -180."""
    out = np.asarray(degrees, dtype=np.float64).copy()
    jumps = np.flatnonzero(np.abs(np.diff(out)) > 180.0)
    x = np.arange(out.size, dtype=np.float64)
    if not jumps.size:
        return x, out
    return np.insert(x, jumps + 1, jumps + 0.5), np.insert(out, jumps + 1, np.nan)


def _finish_spatial(ax, adjustable="datalim"):
    ax.set_aspect("equal", adjustable=adjustable)
    ax.set_xlabel("x (length units)")
    ax.set_ylabel("y (length units)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small", loc="best")


def _animation_frames(plan):
    """A figure with fixed limits and the frame-update function for ``animate``."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=SQUARE, dpi=100, layout="constrained")
    reach = 1.05 * float(np.sum(plan.lengths))
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    status = np.asarray(plan.status)
    _draw_path(ax, plan.path, status)
    _draw_base(ax)
    (arm_line,) = ax.plot([], [], "o-", color=ARM_COLOR, lw=2, ms=4, label="arm")
    (trace,) = ax.plot([], [], "-", color="C2", lw=2, label="end effector so far")
    _finish_spatial(ax, adjustable="box")  # keep the fixed limits: every frame the same view
    m = status.size
    ee = np.asarray(plan.joint_points)[:, -1, :]

    def update(i):
        if status[i] == planarik.STATUS_UNREACHABLE:
            arm_line.set_data([], [])
            note = " (unreachable)"
        else:
            arm_line.set_data(plan.joint_points[i][:, 0], plan.joint_points[i][:, 1])
            note = " (outside the limits)" if status[i] == planarik.STATUS_OUTSIDE_LIMITS else ""
        trace.set_data(ee[: i + 1, 0], ee[: i + 1, 1])
        # A distinct title per frame also keeps Pillow from merging identical frames.
        ax.set_title(f"seeding {plan.seeding!r}: point {i} of {m - 1}{note}")
        return arm_line, trace

    return fig, update


def _writer(animation, suffix, fps):
    if suffix == ".gif":
        return animation.PillowWriter(fps=fps)
    if suffix == ".mp4":
        if not animation.writers.is_available("ffmpeg"):
            raise PlanarikError(
                "writing .mp4 needs ffmpeg on PATH and it was not found; install ffmpeg "
                "or write a .gif instead"
            )
        return animation.FFMpegWriter(fps=fps)
    raise InvalidInputError(f"filename must end in .gif or .mp4, got {suffix or 'no suffix'!r}")


# --- data helpers -------------------------------------------------------------------------------


def _lengths(arm_or_lengths):
    return np.asarray(getattr(arm_or_lengths, "lengths", arm_or_lengths), dtype=np.float64)


def _labelled_plans(plans):
    if isinstance(plans, dict):
        if not plans:
            raise InvalidInputError("plans must hold at least one plan")
        return {str(k): v for k, v in plans.items()}
    seq = [plans] if hasattr(plans, "status") else list(plans)
    if not seq:
        raise InvalidInputError("plans must hold at least one plan")
    out = {}
    for k, plan in enumerate(seq):
        label = plan.seeding if plan.seeding not in out else f"{plan.seeding} #{k}"
        out[label] = plan
    return out


def _manipulability(plan, wrt):
    """(M,) measure, NaN for unreachable points (the core rejects NaN angles)."""
    if wrt == "link":
        return np.asarray(plan.manipulability, dtype=np.float64)
    has_q = np.asarray(plan.status) != planarik.STATUS_UNREACHABLE
    m = np.full(has_q.shape, np.nan)
    if has_q.any():
        m[has_q] = planarik.manipulability(plan.lengths, plan.link_angles[has_q], wrt=wrt)
    return m


def _ellipse_axes(lengths, q, wrt):
    """(major, minor, angle in degrees) of the manipulability ellipse at link angles ``q``."""
    lengths = np.asarray(lengths, dtype=np.float64)
    jac = np.stack((-lengths * np.sin(q), lengths * np.cos(q)))  # (2, n), link columns
    if wrt == "joint":
        jac = np.cumsum(jac[:, ::-1], axis=1)[:, ::-1]  # column k = sum of link columns k..n
    elif wrt != "link":
        raise InvalidInputError(f"wrt must be 'link' or 'joint', got {wrt!r}")
    values, vectors = np.linalg.eigh(jac @ jac.T)  # ascending
    major, minor = (math.sqrt(max(v, 0.0)) for v in values[::-1])
    angle = math.degrees(math.atan2(vectors[1, 1], vectors[0, 1]))
    return major, minor, angle


def _check_indices(plan, indices):
    status = np.asarray(plan.status)
    m = status.size
    raw = [indices] if np.ndim(indices) == 0 else list(indices)
    if not raw:
        raise InvalidInputError("indices must name at least one path point")
    rows = []
    for k, value in enumerate(raw):
        try:
            i = operator.index(value)
        except TypeError:
            raise InvalidInputError(f"indices[{k}] must be an integer, got {value!r}") from None
        if not -m <= i < m:
            raise InvalidInputError(f"indices[{k}]={i} is out of range for {m} path points")
        i %= m
        if status[i] == planarik.STATUS_UNREACHABLE:
            raise InvalidInputError(f"indices[{k}]={i} is an unreachable path point")
        rows.append(i)
    return rows


def _last_with_configuration(status):
    ok = np.flatnonzero(status != planarik.STATUS_UNREACHABLE)
    return int(ok[-1]) if ok.size else None


def _positive_float(name, value):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a positive number, got {value!r}") from None
    if not (math.isfinite(x) and x > 0):
        raise InvalidInputError(f"{name} must be a positive number, got {value!r}")
    return x
