"""``planarik paper``: the paper's example, Tables 1-6 beside the published values, figures."""

from __future__ import annotations

import argparse
import contextlib
import sys
from pathlib import Path

import numpy as np

from planarik_cli import interrupted_by

from .. import paper
from .._files import check_folder
from ..angles import wrap
from ..arm import Plan
from ._common import InputFileError, add_command

ROW_LABELS = ("start",) + tuple(f"point {i}" for i in range(2, 11)) + ("target",)


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = add_command(
        subparsers,
        "paper",
        _run,
        help="reproduce the paper's 5-link example: Tables 1-6 and Figs. 11-16",
        description=(
            "Plans the paper's 5-link example with both seedings, prints Tables 1-6 with each "
            "value beside the published one and the deviation, and writes the figures."
        ),
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=Path("paper-figures"),
        help="folder for the PNG figures (a folder this run makes is removed again on Ctrl-C)",
    )


def _run(args: argparse.Namespace) -> int:
    try:
        check_folder(args.out)
    except OSError as exc:
        raise InputFileError(str(exc)) from None
    data = paper.published()
    ex = paper.example(data)
    plans = paper.plans(ex)
    print(_header(ex, data))
    tables = paper.table_comparisons(plans, data)
    for table in tables:
        print(_format_table(table))
    print(_summary(tables, paper.published_link_errors(data), plans, ex))
    print("\n" + _optimised_table(ex, plans, data))
    _figures(ex, plans, args.out)
    return 0


def _header(ex: paper.Example, data: dict) -> str:
    start, target = ex.path[0], ex.path[-1]
    pub_start = data["published_initial_point"]
    return "\n".join(
        [
            "The paper's example: lengths 4, 3.5, 3, 2.5, 2; q0 = 150, 90, 80, 60, 40 deg;",
            f"path y = a + b x with b = {data['slope_b']:g} to x = {data['target_x']:g}, "
            f"{len(ex.path)} points.",
            f"  initial point ({start[0]:.4f}, {start[1]:.4f})   published "
            f"({pub_start[0]:.4f}, {pub_start[1]:.4f})",
            f"  a = {ex.a:.4f}   published {data['published_a']:.4f};   target y = "
            f"{target[1]:.4f}   published {data['published_target_y']:.4f}",
            "Each cell: planarik / published / deviation (planarik - published).",
            "",
        ]
    )


def _format_table(table: paper.TableComparison) -> str:
    # The origin column is 0 in both and is left out to keep rows readable.
    keep = [i for i, name in enumerate(table.columns) if not name.endswith("origin")]
    head = f"{'':>9} " + " ".join(f"{table.columns[i]:^26}" for i in keep)
    lines = [f"Table {table.number}: {table.title}", head]
    for label, ours, pub, dev in zip(ROW_LABELS, table.ours, table.published, table.deviation):
        cells = [f"{ours[i]:8.4f} {pub[i]:8.4f} {dev[i]:+8.1e}" for i in keep]
        lines.append(f"{label:>9} " + " ".join(f"{c:^26}" for c in cells))
    worst = " ".join(f"{'max |dev| ' + format(table.worst[i], '.1e'):^26}" for i in keep)
    lines.append(f"{'':>9} {worst}")
    return "\n".join(lines) + "\n"


def _summary(tables, link_errors, plans: dict[str, Plan], ex: paper.Example) -> str:
    lines = ["Deviation summary (largest |planarik - published| per column group):"]
    for table in tables:
        groups = _groups(table)
        parts = [f"{name} {worst:.2e} (bound {bound:g})" for name, worst, bound in groups]
        verdict = "within" if table.within else "OUTSIDE"
        summary = "; ".join(parts)
        lines.append(f"  Table {table.number}: {summary}  -> {verdict} bound (docs/paper.md)")
    reach = ex.arm.reach[1]
    for seeding, plan in plans.items():
        links = np.diff(plan.joint_points, axis=1)
        length_error = np.abs(np.hypot(links[..., 0], links[..., 1]) - ex.arm.lengths).max()
        ee_error = np.abs(plan.end_effector - plan.path).max()
        lines.append(
            f"  planarik, {seeding} seeding: link lengths exact to {length_error:.1e}, end "
            f"effector on the path to {ee_error:.1e} (contract 1e-12 x reach = {1e-12 * reach:.0e})"
        )
    for seeding, errors in link_errors.items():
        tables_of = "Tables 1-2" if seeding == "initial" else "Tables 4-5"
        per_link = ", ".join(f"l{i + 1} {e:.4f}" for i, e in enumerate(errors))
        lines.append(f"  published {tables_of}: their own link-length error {per_link}")
    lines.append(
        "  Why: the published joint 2 is off its link lengths (above), so exact geometry cannot"
        " match it;\n  the baseline feeds each step's error into the next, so Tables 4-6 drift"
        " further."
    )
    m = {s: p.manipulability for s, p in plans.items()}
    lines.append(
        f"  manipulability at the target: initial {m['initial'][-1]:.4f}, previous "
        f"{m['previous'][-1]:.4f} (published 23.0570, 21.2937)"
    )
    return "\n".join(lines)


def _optimised_table(ex: paper.Example, plans: dict[str, Plan], data: dict) -> str:
    """Table 7 (not in the paper): the path with the pose of highest manipulability at every
    point, beside the published manipulability and planarik's plain plans."""
    optimised = paper.optimised_plans(ex)
    columns = {
        "initial": np.asarray(data["initial_seeding"]["manipulability"], dtype=float),
        "previous": np.asarray(data["previous_seeding"]["manipulability"], dtype=float),
    }
    steps = {
        "initial": paper.largest_joint_step(data["initial_seeding"]["q_rad"]),
        "previous": paper.largest_joint_step(data["previous_seeding"]["q_rad"]),
    }
    ours = {**plans, **optimised}
    for name, plan in ours.items():
        columns[f"{name} "] = plan.manipulability  # the space keeps planarik's names apart
        steps[f"{name} "] = paper.largest_joint_step(plan.link_angles)
    width = 13
    top = max(0.5 * float(np.sum(np.square(ex.arm.lengths))), 0.0)
    lines = [
        "Table 7 (beyond the paper): manipulability (link angles) along the path, with the pose "
        "optimised",
        "  published: Tables 3 and 6; plain: planarik's sweep; +link: planarik.Objective('link'),"
        " the pose of",
        "  highest manipulability at each point (a local optimum over the exact poses).",
        f"{'':>9} " + f"{'published':^{2 * width + 1}} " + f"{'planarik, plain':^{2 * width + 1}} "
        f"{'planarik, optimised':^{2 * width + 1}}",
        f"{'':>9} " + " ".join(f"{name.strip():>{width}}" for name in columns),
    ]
    for i, label in enumerate(ROW_LABELS):
        lines.append(f"{label:>9} " + " ".join(f"{m[i]:>{width}.4f}" for m in columns.values()))
    lines.append(f"{'mean':>9} " + " ".join(f"{m.mean():>{width}.4f}" for m in columns.values()))
    lines.append(
        f"{'max step':>9} "
        + " ".join(f"{v:>{width}.4f}" for v in steps.values())
        + "   (largest joint step, rad)"
    )
    lines.append(
        f"  The maximum over all poses is sum(l^2)/2 = {top:.4f}. Optimised, the first point "
        "is not q0 itself: the arm first"
    )
    first = optimised["initial+link"]
    jump = np.abs(paper.largest_joint_step(np.vstack([ex.q0, first.link_angles[0]])))
    lines.append(
        f"  moves along its self-motion (largest joint change {jump:.4f} rad) to a pose of "
        f"manipulability {first.manipulability[0]:.4f}."
    )
    bounded = paper.optimised_plans(ex, paper.limits(ex.arm.n))
    worst = max(
        float(np.abs(bounded[k].manipulability - optimised[k].manipulability).max())
        for k in optimised
    )
    widest = max(
        float(np.degrees(np.abs(wrap(p.joint_angles[:, 1:])).max())) for p in bounded.values()
    )
    solved = all(bool((p.status == 0).all()) for p in bounded.values())
    lines.append(
        f"  With +-{paper.LIMIT_DEG:g} deg limits on joints 2-5 (joint 1 free): "
        f"{'every point solved within them' if solved else 'SOME POINTS OUTSIDE THEM'}, "
        f"largest |theta_2..5| {widest:.1f} deg,"
    )
    lines.append(
        f"  manipulability within {worst:.1e} of the columns above: the limits never bind on "
        "this path."
        if worst < 1e-9
        else f"  manipulability up to {worst:.4f} from the columns above."
    )
    return "\n".join(lines)


def _groups(table: paper.TableComparison):
    """(name, worst deviation, bound) for the column groups that have one bound each."""
    worst, bounds, names = table.worst, table.tolerances, table.columns
    if names[-1] == "m":
        return [("angles", worst[:5].max(), bounds[0]), ("manipulability", worst[5], bounds[5])]
    return [("joint 2", worst[1], bounds[1]), ("joints 3-5, end", worst[2:].max(), bounds[2])]


def _figures(ex: paper.Example, plans: dict[str, Plan], out: Path) -> None:
    try:
        import matplotlib

        matplotlib.use("Agg")
    except ImportError as exc:
        if interrupted_by(exc):  # Ctrl-C during the import, not a missing matplotlib
            raise
        print(
            '\nFigures skipped: matplotlib is not installed. pip install "planarik[plot]" and '
            "run again to write them.",
            file=sys.stderr,
        )
        return
    from .. import plot

    # What to undo on Ctrl-C or a failure: the folders this run makes (emptied first, if `out`
    # itself is one of them: its figures are this run's; `..` resolved, so that a folder that
    # exists is never emptied).
    fresh = not out.resolve().exists()
    missing = [folder for folder in (out, *out.parents) if not folder.exists()]
    written: list[Path] = []
    try:
        out.mkdir(parents=True, exist_ok=True)
        for name, make_figure in _paper_figures(plot, ex, plans):
            path = out / name
            written.append(path)  # before it is saved: a Ctrl-C right after the save, too
            plot.save(make_figure(), path)
    except BaseException:
        if fresh:
            for path in written:
                path.unlink(missing_ok=True)
        for folder in missing:
            with contextlib.suppress(OSError):  # not empty: it is not only this run's
                folder.rmdir()
        raise
    print("\nFigures written:\n" + "\n".join(f"  {path}" for path in written))


def _paper_figures(plot, ex: paper.Example, plans: dict[str, Plan]):
    """``(file name, function that draws the figure)`` for each of the paper's figures."""

    def pose_and_path():
        fig = plot.plot_pose(ex.arm, ex.q0, label="initial pose")
        ax = fig.axes[0]
        ax.plot(*ex.path.T, "o--", color=plot.PATH_COLOR, ms=4, label="path points")
        ax.legend(loc="best")
        ax.set_title("Initial pose and the desired path (paper Figs. 11-12)")
        return fig

    def plan_figure(seeding, title):
        def draw():
            fig = plot.plot_plan(plans[seeding])
            fig.axes[0].set_title(title)
            return fig

        return draw

    def manipulability():
        fig = plot.plot_manipulability(plans)
        fig.axes[0].set_title("Manipulability along the path (Fig. 16)")
        return fig

    names = {
        "initial": "fig14_plan_initial_seeding.png",
        "previous": "fig15_plan_previous_seeding.png",
    }
    titles = {
        "initial": "Proposed method: every point from q0 (Fig. 14)",
        "previous": "Sheng et al. 2006: each point from the previous (Fig. 15)",
    }
    yield "fig11-12_initial_pose_and_path.png", pose_and_path
    for seeding in plans:
        yield names[seeding], plan_figure(seeding, titles[seeding])
    yield "fig16_manipulability.png", manipulability
