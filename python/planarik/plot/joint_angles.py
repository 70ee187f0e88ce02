"""The joint angles along plans, one panel per joint, with what is outside each joint's limits
shaded as the core reads the limits."""

from __future__ import annotations

import math

import numpy as np

from .._convert import positive_int
from ..angles import limit_violations, wrap
from ..errors import ShapeError
from ..results import STATUS_OUTSIDE_LIMITS
from ._draw import (
    LIMIT_COLOR,
    STATUS3_LABEL,
    figure_and_axes,
    labelled_plans,
    pyplot,
    status3_style,
)

#: The joint-angle circle, degrees, 0.01 apart, on which the core's limit test is read to find
#: where it flips; each flip is then bisected to the last bits (below). Both ends are the one
#: angle +-180, so a band ending at the seam is found from either side. The grid only has to be
#: finer than the narrowest arc worth drawing: a panel is ~230 pixels tall for 360 degrees
#: (~1.6 degrees a pixel), so an arc the grid can miss (narrower than 0.01 degrees) is under a
#: hundredth of a pixel.
_CIRCLE_DEGREES = np.linspace(-180.0, 180.0, 36001)

#: Halvings of a 0.01-degree bracket round a flip: 0.01 / 2**48 < 4e-17 degrees, below the
#: spacing of doubles anywhere a bound in degrees is not tiny, so each edge is the core's own.
_BISECTIONS = 48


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

    labelled = labelled_plans(plans)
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
        fig = pyplot().figure(figsize=size, dpi=100, layout="constrained")
    axes = np.atleast_1d(fig.subplots(rows, cols, sharex=True, squeeze=False)).ravel()
    for ax in axes[n:]:
        ax.set_visible(False)
    marked = shaded = False
    for k, ax in enumerate(axes[:n]):
        if lim is not None:
            for below, above in _outside_bands(lim[k : k + 1]):
                label = None if shaded else "outside the limits"
                ax.axhspan(below, above, color=LIMIT_COLOR, alpha=0.25, lw=0, label=label)
                shaded = True
        for j, (label, plan) in enumerate(labelled.items()):
            theta = np.degrees(wrap(np.asarray(plan.joint_angles)[:, k]))
            x, y = _break_at_wraps(theta)
            ax.plot(x, y, "-", color=f"C{j}", lw=1.5, label=label)
            outside = np.flatnonzero(np.asarray(plan.status) == STATUS_OUTSIDE_LIMITS)
            if outside.size:
                style = status3_style(None if marked else STATUS3_LABEL)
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
    return figure_and_axes(axes[0], None)[0]


def _outside_bands(joint_limits):
    """The (low, high) bands of [-180, 180] degrees outside one joint's limits (1, 2), radians.

    Read from the core's test, not from the bounds: an angle is shaded where
    :func:`planarik.angles.limit_violations` measures it outside the arc at all (violation > 0).
    The core counts a joint within up to ``LIMIT_TOLERANCE`` (1e-10 rad, 6e-9 degrees) past
    an edge, far below what a figure shows, so the edges drawn are the arc's own ends.
    """

    def outside(degrees):
        theta = np.radians(degrees)[:, np.newaxis]
        return limit_violations(theta, joint_limits)[:, 0] > 0.0

    grid = _CIRCLE_DEGREES
    flags = outside(grid)
    padded = np.concatenate(([False], flags, [False])).astype(np.int8)
    starts = np.flatnonzero(np.diff(padded) == 1)  # first outside point of each run
    ends = np.flatnonzero(np.diff(padded) == -1) - 1  # last outside point of each run
    lows = np.full(starts.size, grid[0])
    highs = np.full(ends.size, grid[-1])
    inner = starts > 0  # runs from the first point start at -180: nothing to bisect
    lows[inner] = _flip(outside, grid[starts[inner] - 1], grid[starts[inner]])
    inner = ends < grid.size - 1
    highs[inner] = _flip(outside, grid[ends[inner] + 1], grid[ends[inner]])
    return [(float(a), float(b)) for a, b in zip(lows, highs)]


def _flip(outside, inside_at, outside_at):
    """Where ``outside`` turns True between each ``inside_at`` (False) and ``outside_at``
    (True), by bisection: the first angle found outside."""
    if not inside_at.size:
        return outside_at
    for _ in range(_BISECTIONS):
        middle = 0.5 * (inside_at + outside_at)
        out = outside(middle)
        outside_at = np.where(out, middle, outside_at)
        inside_at = np.where(out, inside_at, middle)
    return outside_at


def _break_at_wraps(degrees):
    """A NaN between consecutive values more than 180 degrees apart, so a line does not cross
    the plot where an angle wraps from 180 to -180."""
    out = np.asarray(degrees, dtype=np.float64).copy()
    jumps = np.flatnonzero(np.abs(np.diff(out)) > 180.0)
    x = np.arange(out.size, dtype=np.float64)
    if not jumps.size:
        return x, out
    return np.insert(x, jumps + 1, jumps + 0.5), np.insert(out, jumps + 1, np.nan)
