"""A 12-link arm traces a circle five times with both seedings: does it come back?

"initial" solves every point from the initial configuration, so each point has one answer and the
arm returns exactly to where it started after every loop (drift 0). "previous" solves each point
from the one before, so the configuration wanders along the redundant self-motion and after five
loops the joints are far from where they began, though the end effector is on the circle
throughout. Writes ``examples/figures/circle_12_links.png`` and prints the table (with the drift).
The poses are drawn in a scene of no obstacles that checks self-collision, so a pose whose links
cross would be marked in red.

Run: ``python examples/circle_12_links.py``
"""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import planarik
from planarik import paths
from planarik.compare import compare
from planarik.plot import plot_comparison, plot_drift, save

LENGTHS = np.linspace(1.4, 0.6, 12)  # tapering links, total reach 12
Q0_DEG = np.linspace(120, -60, 12)  # a gentle curl
RADIUS, STEPS, LOOPS = 2.0, 72, 5
FIGURE = Path(__file__).resolve().parent / "figures" / "circle_12_links.png"


def main():
    arm = planarik.PlanarArm(LENGTHS)
    q0 = np.radians(Q0_DEG)
    start = arm.end_effector(q0)
    # The circle passes through the start point, centred RADIUS below it.
    center = start - (0.0, RADIUS)
    path = paths.circle(center, RADIUS, STEPS, start_angle=np.pi / 2)
    comparison = compare(arm, q0, path, loops=LOOPS)
    print(f"12 links, circle centre {center.round(4).tolist()}, radius {RADIUS}, {STEPS} steps\n")
    print(comparison.to_markdown())
    drift = comparison.summary["previous"].drift_per_loop
    print("\n'previous' drift after each loop (rad): " + ", ".join(f"{d:.4f}" for d in drift))
    FIGURE.parent.mkdir(parents=True, exist_ok=True)
    fig = plt.figure(figsize=(16, 9), dpi=100, layout="constrained")
    left, right = fig.subfigures(1, 2, width_ratios=[2, 1])
    crossing = planarik.Scene(self_collision=True)  # no obstacles: marks links that cross
    plot_comparison(comparison, fig=left, scene=crossing)
    plot_drift(comparison, "previous", ax=right.subplots(), scene=crossing)
    save(fig, FIGURE)
    print(f"\nwrote {FIGURE}")


if __name__ == "__main__":
    main()
