"""Plots of the manipulability: its value along plans (the paper's Fig. 16) and its ellipses at
chosen path points, both from the core's Jacobian."""

from __future__ import annotations

import math
import operator

import numpy as np

from ..arm import PlanarArm
from ..errors import InvalidInputError
from ..results import STATUS_OUTSIDE_LIMITS, STATUS_UNREACHABLE
from ._draw import (
    SQUARE,
    STATUS3_LABEL,
    WIDE,
    draw_base,
    draw_path,
    figure_and_axes,
    finish_spatial,
    labelled_plans,
    positive_float,
    status3_style,
)
from .scene import chosen_scene, collisions, draw_links, draw_scene, mark_collisions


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
    labelled = labelled_plans(plans)
    # Checked here too, before drawing: with wrt="link" the core is not asked (a plan has it).
    if wrt not in ("link", "joint"):
        raise InvalidInputError(f"wrt must be 'link' or 'joint', got {wrt!r}")
    fig, ax = figure_and_axes(ax, WIDE)
    marked = False
    for label, plan in labelled.items():
        m = _manipulability(plan, wrt)
        ax.plot(np.arange(m.size), m, "o-", markersize=4, label=label)
        outside = np.flatnonzero(np.asarray(plan.status) == STATUS_OUTSIDE_LIMITS)
        if outside.size:
            ax.plot(outside, m[outside], **status3_style(None if marked else STATUS3_LABEL))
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


def plot_ellipses(plan, indices, ax=None, scale=None, *, wrt="link", scene=None):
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
    scene : planarik.Scene, optional
        Drawn with the poses, the colliding ones marked (as :func:`plot_pose`); by default the
        plan's own (``plan.scene``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.patches import Ellipse

    scene = chosen_scene(scene, plan)
    rows = _check_indices(plan, indices)
    found = collisions(plan.lengths, plan.link_angles[rows], scene)
    axes = _ellipse_axes(plan.lengths, plan.link_angles[rows], wrt)
    reach = float(np.sum(plan.lengths))
    if scale is None:
        biggest = max(a[0] for a in axes)
        scale = 0.15 * reach / biggest if biggest > 0 else 1.0
    scale = positive_float("scale", scale)
    fig, ax = figure_and_axes(ax, SQUARE)
    obstacles = draw_scene(ax, scene)
    draw_path(ax, plan.path, np.asarray(plan.status))
    for j, (i, (major, minor, angle)) in enumerate(zip(rows, axes)):
        label = "arm" if j == 0 else None
        draw_links(ax, plan.joint_points[i], scene, color="0.55", label=label)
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
    mark_collisions(ax, plan.joint_points[rows], found, obstacles)
    draw_base(ax)
    ax.set_title(f"manipulability ellipses, seeding {plan.seeding!r}")
    finish_spatial(ax)
    return fig


def _manipulability(plan, wrt):
    """(M,) measure, NaN for unreachable points (the core rejects NaN angles)."""
    if wrt == "link":
        return np.asarray(plan.manipulability, dtype=np.float64)
    has_q = np.asarray(plan.status) != STATUS_UNREACHABLE
    m = np.full(has_q.shape, np.nan)
    if has_q.any():
        m[has_q] = PlanarArm(plan.lengths).manipulability(plan.link_angles[has_q], wrt=wrt)
    return m


def _ellipse_axes(lengths, q, wrt):
    """(major, minor, angle in degrees) of the manipulability ellipse at each row of link
    angles ``q`` (k, n), from the core's Jacobian (which checks ``wrt``)."""
    jac = PlanarArm(lengths).jacobian(q, wrt=wrt)  # (k, 2, n)
    values, vectors = np.linalg.eigh(jac @ np.swapaxes(jac, -1, -2))  # ascending
    out = []
    for value, vector in zip(values, vectors):
        major, minor = (math.sqrt(max(v, 0.0)) for v in value[::-1])
        angle = math.degrees(math.atan2(vector[1, 1], vector[0, 1]))
        out.append((major, minor, angle))
    return out


def _check_indices(plan, indices):
    """The path point rows ``indices`` names (negative from the end), each with a pose."""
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
        if status[i] == STATUS_UNREACHABLE:
            raise InvalidInputError(f"indices[{k}]={i} is an unreachable path point")
        rows.append(i)
    return rows
