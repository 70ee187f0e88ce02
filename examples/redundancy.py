"""The paper's path with the pose of highest manipulability at every point, beside the paper.

The paper's arm ``l = [4, 3.5, 3, 2.5, 2]`` moves its end effector along ``y = a - x`` from the
end effector of ``q0 = [150, 90, 80, 60, 40]`` degrees to x = 3 in 10 steps. The paper's method
("initial") and its baseline ("previous", Sheng et al. 2006) each return one of the infinitely many
exact poses of every point; with ``objective=planarik.Objective("link")`` planarik returns, among
those poses, a local maximum of the paper's own measure, the link-angle manipulability, whose
largest possible value is ``sum(l**2) / 2 = 23.75``. The end effector stays exactly on the path.

Prints a markdown table (the published manipulability of Tables 3 and 6 beside planarik's plain
and optimised plans) and writes ``examples/figures/redundancy.png``.

Run: ``python examples/redundancy.py``
"""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import planarik
from planarik import paper, paths
from planarik.compare import compare
from planarik.plot import plot_manipulability, plot_plan, save

FIGURE = Path(__file__).resolve().parent / "figures" / "redundancy.png"
SEEDINGS = ("initial", "previous", "initial+link", "previous+link")
LIMITS = paper.limits(5)  # joint 1 free, +-100 degrees on joints 2-5


def main():
    data = paper.published()
    arm = planarik.PlanarArm(data["lengths"])
    q0 = np.radians(data["q0_deg"])
    path = paths.slope_line(arm.end_effector(q0), data["slope_b"], data["target_x"], steps=10)
    comparison = compare(arm, q0, path, SEEDINGS)
    limited = compare(arm, q0, path, ("initial+link", "previous+link"), limits=LIMITS)
    published = {
        "initial": np.asarray(data["initial_seeding"]["manipulability"]),
        "previous": np.asarray(data["previous_seeding"]["manipulability"]),
    }
    top = 0.5 * float(np.sum(np.square(arm.lengths)))

    print(_table(comparison, published, top))
    worst = max(
        float(np.abs(limited.plans[s].manipulability - comparison.plans[s].manipulability).max())
        for s in limited.plans
    )
    broken = sum(row.limits_broken for row in limited.summary.values())
    print(
        f"\nWith +-100 deg limits on joints 2-5: {broken} points break them, the manipulability "
        f"moves by at most {worst:.1e} (the limits never bind on this path)."
    )

    FIGURE.parent.mkdir(parents=True, exist_ok=True)
    fig = plt.figure(figsize=(15, 9.5), dpi=100, layout="constrained")
    upper, lower = fig.subfigures(2, 1, height_ratios=[3, 2])
    axes = upper.subplots(1, 3)
    titles = {
        "initial": "the paper's method ('initial')",
        "previous": "Sheng et al. 2006 ('previous')",
        "previous+link": "optimised: Objective('link'), 'previous'",
    }
    for ax, (name, title) in zip(axes, titles.items()):
        plot_plan(comparison.plans[name], ax=ax, every=2)
        m = comparison.plans[name].manipulability
        ax.set_title(f"{title}\nmanipulability {m[0]:.2f} -> {m[-1]:.2f}")
    # The optimised plan does not start at q0: the arm first moves along its self-motion.
    start = arm.fk(q0)
    axes[2].plot(*start.T, "o--", color="0.5", lw=1.5, ms=3, label="q0 (the paper's start)")
    axes[2].legend(fontsize="small", loc="best")
    ax = lower.subplots()
    plot_manipulability(comparison.plans, ax=ax)
    for line in ax.get_lines():
        if line.get_label() == "initial+link":  # equal to previous+link here: draw it dashed
            line.set(linestyle="--", marker="s", markersize=6, markerfacecolor="none")
    index = np.arange(len(path))
    for k, (name, values) in enumerate(published.items()):
        ax.plot(index, values, "x", color=f"C{k}", ms=9, mew=2, label=f"published ({name})")
    ax.legend(fontsize="small", ncols=2, loc="lower left")
    ax.set_title(f"Manipulability along the paper's path (maximum sum(l²)/2 = {top:g})")
    save(fig, FIGURE)
    print(f"\nwrote {FIGURE}")


def _table(comparison, published, top):
    plans = comparison.plans
    head = [
        "point",
        "published, paper's method",
        "planarik `initial`",
        "published, Sheng et al.",
        "planarik `previous`",
        "planarik `initial+link`",
        "planarik `previous+link`",
    ]
    columns = [
        published["initial"],
        plans["initial"].manipulability,
        published["previous"],
        plans["previous"].manipulability,
        plans["initial+link"].manipulability,
        plans["previous+link"].manipulability,
    ]
    labels = ["start", *[str(i) for i in range(2, 11)], "target"]
    lines = ["| " + " | ".join(head) + " |", "|---|" + "---:|" * (len(head) - 1)]
    for i, label in enumerate(labels):
        lines.append(f"| {label} | " + " | ".join(f"{c[i]:.4f}" for c in columns) + " |")
    lines.append("| mean | " + " | ".join(f"{c.mean():.4f}" for c in columns) + " |")
    steps = [
        paper.largest_joint_step(data)
        for data in (
            paper.published()["initial_seeding"]["q_rad"],
            plans["initial"].link_angles,
            paper.published()["previous_seeding"]["q_rad"],
            plans["previous"].link_angles,
            plans["initial+link"].link_angles,
            plans["previous+link"].link_angles,
        )
    ]
    lines.append("| largest joint step (rad) | " + " | ".join(f"{s:.4f}" for s in steps) + " |")
    return "\n".join(lines) + f"\n\nThe maximum over all poses is sum(l^2)/2 = {top:.2f}."


if __name__ == "__main__":
    main()
