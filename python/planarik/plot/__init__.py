"""Plots of arms, plans, manipulability and the workspace (needs ``planarik[plot]``).

matplotlib is imported inside the functions, so ``import planarik`` stays light and works without
it. Every plotting function draws into ``ax`` when given one (so plots compose into the user's own
figures) or into a new figure sized for 100 dpi, and returns the Figure. Spatial plots use equal
aspect, so a link of length 1 looks the same in every direction.

One job a module: :mod:`.poses` (the arm in space), :mod:`.measures` (manipulability),
:mod:`.joint_angles`, :mod:`.comparison`, :mod:`.animation`, :mod:`.saving`, :mod:`.scene`
(obstacles, capsules and collision marks, for the ``scene=`` of every plot of poses); what they
share is in ``_draw``. The angle wrap, the joint-limit test and the Jacobian are the core's.
"""

from __future__ import annotations

# The figure sizes (inches) and colours, as before the split (``commands/paper.py`` draws to
# match them); public names of the module, not of ``__all__``.
from ._draw import (  # noqa: F401
    ARM_COLOR,
    BAD_COLOR,
    LIMIT_COLOR,
    PATH_COLOR,
    SQUARE,
    STATUS3_LABEL,
    WIDE,
)
from .animation import animate
from .comparison import plot_comparison
from .joint_angles import plot_joint_angles
from .measures import plot_ellipses, plot_manipulability
from .poses import plot_drift, plot_plan, plot_pose, plot_workspace
from .saving import save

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
