"""``planarik.seeding.Seeding``: the typed seedings of ``compare``, their labels, and labels
and values accepted alike.

The expected labels and fields are the grammar the docstrings state (``"initial"`` or
``"previous"``, optionally ``+`` and one of link, joint, limits, objective), written out by hand.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import planarik
from planarik import Objective, paths
from planarik.compare import Seeding, compare

PAPER_LENGTHS = np.array([4.0, 3.5, 3.0, 2.5, 2.0])
PAPER_Q0 = np.radians([150, 90, 80, 60, 40])
LIMITS = np.radians([(-np.inf, np.inf)] + [(-100.0, 100.0)] * 4)

LABELS = {
    "initial": ("initial", None),
    "previous": ("previous", None),
    "initial+link": ("initial", "link"),
    "previous+joint": ("previous", "joint"),
    "previous+limits": ("previous", "limits"),
    "initial+objective": ("initial", "objective"),
}


@pytest.mark.parametrize(("label", "fields"), LABELS.items())
def test_parse_reads_each_label_and_the_label_reads_back(label, fields):
    seeding = Seeding.parse(label)
    assert (seeding.start, seeding.optimisation) == fields
    assert seeding == Seeding(*fields)
    assert seeding.label == label
    assert seeding.optimised == (fields[1] is not None)


@pytest.mark.parametrize("text", ["next", "initial+", "initial+best", "initial+link+joint", ""])
def test_parse_refuses_any_other_text_naming_it(text):
    with pytest.raises(planarik.InvalidInputError, match="unknown seeding"):
        Seeding.parse(text)


@pytest.mark.parametrize(
    ("start", "optimisation"), [("next", None), ("initial", "best"), (0, None)]
)
def test_a_seeding_with_unknown_fields_is_refused(start, optimisation):
    with pytest.raises(planarik.InvalidInputError, match="seeding"):
        Seeding(start, optimisation)


def test_a_seeding_is_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        Seeding("initial").start = "previous"


def test_each_optimisation_plans_with_its_objective():
    given = Objective("link", limit_margin=0.5)
    assert Seeding("initial").resolve_objective(given) is None
    assert Seeding("initial", "limits").resolve_objective(given) is None
    assert Seeding("initial", "objective").resolve_objective(given) is given
    assert Seeding("previous", "joint").resolve_objective(given).manipulability == "joint"
    assert Seeding("previous", "link").resolve_objective(None).manipulability == "link"


def test_optimised_for_names_the_objective_as_compare_does():
    assert Seeding.optimised_for("initial") == Seeding("initial")
    assert Seeding.optimised_for("initial", None, limits=True) == Seeding("initial", "limits")
    assert Seeding.optimised_for("previous", Objective("joint")) == Seeding("previous", "joint")
    other = Objective("link", limit_margin=0.5)
    assert Seeding.optimised_for("previous", other) == Seeding("previous", "objective")


def test_compare_takes_seeding_values_as_it_takes_their_labels():
    arm = planarik.PlanarArm(PAPER_LENGTHS)
    path = paths.segment(arm.end_effector(PAPER_Q0), (1.0, 9.0), 4)
    labels = ("previous+limits", "initial", "initial+objective", "previous+link")
    objective = Objective(None, rest=PAPER_Q0, rest_weight=1.0)
    kwargs = {"objective": objective, "limits": LIMITS}
    by_label = compare(arm, PAPER_Q0, path, labels, **kwargs)
    by_value = compare(arm, PAPER_Q0, path, [Seeding.parse(s) for s in labels], **kwargs)
    assert tuple(by_value.plans) == labels
    assert [s.seeding for s in by_value.summary.values()] == list(labels)
    for label in labels:
        np.testing.assert_array_equal(
            by_value.plans[label].link_angles, by_label.plans[label].link_angles
        )
    assert by_value.to_markdown() == by_label.to_markdown()
    assert by_value.objectives["initial+objective"] is objective
    one = compare(arm, PAPER_Q0, path, Seeding("previous"))
    assert tuple(one.plans) == ("previous",)


@pytest.mark.parametrize(
    ("seedings", "named"),
    [
        ((Seeding("initial"), "initial"), "repeat"),
        ((Seeding("initial", "limits"),), "needs limits"),
        ((Seeding("initial", "objective"),), "needs an objective"),
    ],
)
def test_seeding_values_are_checked_as_labels_are(seedings, named):
    arm = planarik.PlanarArm(PAPER_LENGTHS)
    path = paths.segment(arm.end_effector(PAPER_Q0), (1.0, 9.0), 2)
    with pytest.raises(planarik.InvalidInputError, match=named):
        compare(arm, PAPER_Q0, path, seedings)
