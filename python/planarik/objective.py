"""What a pose is chosen for among the infinitely many exact poses of a target.

:class:`Objective` is a frozen value made and checked by the core (``planarik._core``):
passed to :func:`planarik.solve_batch`, :func:`planarik.plan_batch` or
:meth:`planarik.PlanarArm.solve` (with or without joint limits), it makes the core return,
among the exact solutions of each target, a local optimum of

    log m(q) + limit_margin * margin(q) - rest_weight * |theta(q) - theta(rest)|^2

where ``m`` is the manipulability in the chosen parametrisation (left out when ``manipulability``
is None), ``margin`` is ``-sum(((theta_k - centre_k) / half_span_k) ** 2)`` over the joints with
two finite limits (0 at every centre, -1 at a bound), and joint-angle differences are wrapped.
See docs/redundancy.md.

Parameters: ``manipulability`` ({"link", "joint", None}, default "link"), ``limit_margin``
(float >= 0, default 0), ``rest`` ((n,) link angles or None, kept as a tuple of floats),
``rest_weight`` (float >= 0, default 0). Objectives compare, hash and pickle as the values they
are; a bad field raises :class:`planarik.InvalidInputError` naming it (``objective.rest``).
"""

from __future__ import annotations

from ._core import Objective

__all__ = ["Objective"]
