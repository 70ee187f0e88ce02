"""The figure of a comparison: a panel per seeding's plan above the manipulability of all of them
(the paper's Figs. 14-16), and a row of joint angles when the comparison has limits."""

from __future__ import annotations

import math

from ._draw import figure_and_axes, pyplot
from .joint_angles import plot_joint_angles
from .measures import plot_manipulability
from .poses import plot_plan
from .scene import chosen_scene


def plot_comparison(comparison, fig=None, every=None, *, joint_angles=None, scene=None):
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
    scene : planarik.Scene, optional
        Drawn in every plan's panel, the colliding poses marked (:func:`plot_plan`); by default
        each plan's own (``plan.scene``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    scene = chosen_scene(scene)  # refused before a figure is made
    names = list(comparison.plans)
    limits = getattr(comparison, "limits", None)
    if joint_angles is None:
        joint_angles = limits is not None
    if fig is None:
        size = (5.0 * len(names) + 0.5, 13.0 if joint_angles else 9.0)
        fig = pyplot().figure(figsize=size, dpi=100, layout="constrained")
    top = fig
    if joint_angles:
        top, bottom = fig.subfigures(2, 1, height_ratios=[5, 2.2])
    axes = top.subplot_mosaic([names, ["manipulability"] * len(names)], height_ratios=[3, 2])
    if every is None:
        every = max(1, math.ceil((len(comparison.path) - 1) / 12))
    for name in names:
        plan = comparison.plans[name]
        plot_plan(plan, ax=axes[name], every=every, scene=scene)
        if name != plan.seeding:  # an optimised seeding: its plan only knows its base seeding
            axes[name].set_title(f"plan, seeding {name!r} ({len(plan.path)} points)")
    plot_manipulability(comparison.plans, ax=axes["manipulability"])
    if joint_angles:
        plot_joint_angles(comparison.plans, limits, fig=bottom)
    return figure_and_axes(axes["manipulability"], None)[0]
