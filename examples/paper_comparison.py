"""The paper's 5-link example with both seedings: its Figs. 14-16 and a comparison table.

The arm ``l = [4, 3.5, 3, 2.5, 2]`` starts at ``q0 = [150, 90, 80, 60, 40]`` degrees and moves its
end effector along ``y = a - x`` from where it is to x = 3 in 10 steps. "initial" (the paper's
proposal) solves every point from ``q0``; "previous" (the Sheng et al. 2006 baseline) from the
point before. Writes ``examples/figures/paper_comparison.png`` and prints the markdown table.

Run: ``python examples/paper_comparison.py``
"""

from pathlib import Path

import numpy as np

import planarik
from planarik import paths
from planarik.compare import compare
from planarik.plot import plot_comparison, save

LENGTHS = [4.0, 3.5, 3.0, 2.5, 2.0]
Q0_DEG = [150, 90, 80, 60, 40]
SLOPE, TARGET_X, STEPS = -1.0, 3.0, 10
FIGURE = Path(__file__).resolve().parent / "figures" / "paper_comparison.png"


def main():
    arm = planarik.PlanarArm(LENGTHS)
    q0 = np.radians(Q0_DEG)
    start = arm.end_effector(q0)  # the paper prints it rounded: (-0.1611, 11.9051)
    path = paths.slope_line(start, SLOPE, TARGET_X, steps=STEPS)
    comparison = compare(arm, q0, path)
    print(f"start {start.round(4).tolist()}, target {path[-1].round(4).tolist()}\n")
    print(comparison.to_markdown())
    FIGURE.parent.mkdir(parents=True, exist_ok=True)
    save(plot_comparison(comparison), FIGURE)
    print(f"\nwrote {FIGURE}")


if __name__ == "__main__":
    main()
