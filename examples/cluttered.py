"""An 8-link arm reaches through clutter: the same straight path planned without and with the
scene, side by side.

Without a scene the sweep plans straight through the obstacles (and through itself): the red
links collide. With ``scene=`` every pose keeps clear of the circles and polygons and of
itself, the end effector still exact, and ``seeding="graph"`` picks, among several clear poses
per point, the sequence of least joint motion whose every transition is certified clear.
Writes ``examples/figures/cluttered.png`` and prints what each plan hits.

Run: ``python examples/cluttered.py``
"""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import planarik
from planarik.plot import plot_plan, save

LENGTHS = np.ones(8)
START, END = (3.5, 5.0), (6.0, 0.4)  # from above the clutter down past the shelf
FIGURE = Path(__file__).resolve().parent / "figures" / "cluttered.png"
SCENE = planarik.Scene(
    circles=[[2.5, 3.5, 0.6], [4.6, 1.2, 0.5], [0.5, 5.0, 0.45]],
    polygons=[
        [[3.0, -1.2], [5.5, -1.2], [5.5, -0.4], [3.0, -0.4]],  # a shelf below the path
        [[1.0, 1.4], [2.0, 1.4], [1.5, 2.4]],  # a triangle inside the arm's reach
    ],
    link_radius=0.08,
    clearance=0.05,
)


def main():
    arm = planarik.PlanarArm(LENGTHS)
    # A clear pose to start from: the stretched arm's sweep onto START, moved clear.
    q0 = arm.solve(START, np.zeros(8), scene=SCENE).link_angles
    path = planarik.paths.segment(START, END, 40)
    free = arm.plan(q0, path, "previous")
    graph = arm.plan(q0, path, "graph", scene=SCENE)
    gaps = planarik.clearance(LENGTHS, free.link_angles, SCENE).distance
    hits = np.count_nonzero(gaps < SCENE.clearance)
    print(f"without the scene: {hits} of {len(path)} poses collide")
    gaps = planarik.clearance(LENGTHS, graph.link_angles, SCENE).distance
    print(
        f"with it (graph): {np.count_nonzero(graph.status == 0)} of {len(path)} clear, "
        f"smallest clearance left {gaps.min() - SCENE.clearance:.3f}, "
        f"{np.count_nonzero(graph.transition_clear)} of {len(path)} transitions certified"
    )
    FIGURE.parent.mkdir(parents=True, exist_ok=True)
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 6), layout="constrained")
    plot_plan(free, ax=left, every=4, scene=SCENE)
    left.set_title('"previous", no scene: links through the obstacles')
    plot_plan(graph, ax=right, every=4)
    right.set_title('"graph" in the scene: every pose and transition clear')
    save(fig, FIGURE)
    print(f"wrote {FIGURE}")


if __name__ == "__main__":
    main()
