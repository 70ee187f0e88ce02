"""URDF in and out: round trips, forward kinematics against yourdfpy's, a hand-written file with
offsets and a fixed tool link (expected values worked out by hand), and every refusal."""

from __future__ import annotations

import ast
import dataclasses
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import planarik
from planarik import InvalidInputError, PlanarikError, ShapeError
from planarik.urdf import Frame, URDFError, from_urdf_positions, to_urdf_positions

yourdfpy = pytest.importorskip("yourdfpy")

RNG = np.random.default_rng(20261215)


def _load(path_or_text):
    import io

    if str(path_or_text).lstrip().startswith("<"):
        path_or_text = io.BytesIO(str(path_or_text).encode())
    return yourdfpy.URDF.load(path_or_text, build_scene_graph=True, load_meshes=False)


def _positions_within(model, count):
    """URDF joint positions: uniform within each joint's URDF limits (continuous: a full turn)."""
    rows = []
    for name in model.actuated_joint_names:
        limit = model.joint_map[name].limit
        lo, hi = (-math.pi, math.pi) if limit is None else (limit.lower, limit.upper)
        rows.append(RNG.uniform(lo, hi, count))
    return np.stack(rows, axis=1)


def _tip_in_base(model, positions, names, tip="tool", base="base_link"):
    model.update_cfg(dict(zip(names, positions)))
    return model.get_transform(tip, base)[:3, 3]


# --- the arm's new attributes ---------------------------------------------------------------


def test_defaults_keep_todays_arm():
    arm = planarik.PlanarArm([4.0, 3.5, 3.0])
    np.testing.assert_array_equal(arm.joint_offsets, np.zeros(3))
    np.testing.assert_array_equal(arm.joint_signs, np.ones(3))
    np.testing.assert_array_equal(arm.base_offset, np.zeros(2))
    assert arm.height == 0.0
    for attribute in (arm.joint_offsets, arm.joint_signs, arm.base_offset):
        with pytest.raises(ValueError):
            attribute[0] = 1.0


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"joint_offsets": [0.0, np.nan, 0.0]}, InvalidInputError, r"joint_offsets: entry \[1\]"),
        ({"joint_offsets": [0.0, 0.0]}, ShapeError, r"joint_offsets: expected shape \(3,\)"),
        ({"joint_signs": [1, 2, 1]}, InvalidInputError, r"joint_signs: entry \[1\] is 2.0"),
        ({"height": np.inf}, InvalidInputError, "height: is not finite"),
        ({"height": [1.0]}, ShapeError, r"height: expected shape \(\)"),
        ({"base_offset": [0.0]}, ShapeError, r"base_offset: expected shape \(2,\)"),
    ],
)
def test_bad_frame_arguments_are_refused(kwargs, error, match):
    with pytest.raises(error, match=match):
        planarik.PlanarArm([4.0, 3.5, 3.0], **kwargs)


def test_frame_checks_each_value_naming_it_and_its_first_bad_entry():
    offsets, signs = [0.1, 0.2, 0.3], [1.0, -1.0, 1.0]
    cases = [
        ((offsets[:1] + [np.nan] + offsets[2:], signs), {}, InvalidInputError, "joint_offsets"),
        (([[0.1, 0.2, 0.3]], signs), {}, ShapeError, "joint_offsets"),
        ((offsets, [1.0, -1.0]), {}, ShapeError, "joint_signs"),
        ((offsets, [1.0, -1.0, 0.0]), {}, InvalidInputError, "joint_signs"),
        ((offsets, signs), {"height": -np.inf}, InvalidInputError, "height"),
        ((offsets, signs), {"base_offset": [0.0, 0.0, 0.0]}, ShapeError, "base_offset"),
    ]
    for args, kwargs, error, name in cases:
        with pytest.raises(error, match=f"^{name}: ") as info:
            Frame(*args, **kwargs)
        assert info.value.arg == name
    with pytest.raises(InvalidInputError, match=r"joint_signs: entry \[2\] is 0.0") as info:
        Frame(offsets, [1.0, -1.0, 0.0])
    assert info.value.index == (2,)
    with pytest.raises(InvalidInputError, match=r"joint_offsets: entry \[1\]") as info:
        Frame([0.1, np.nan, 0.3], signs)
    assert info.value.index == (1,)


def test_a_frame_is_frozen_and_keeps_its_own_read_only_copies():
    offsets = np.array([0.1, 0.2, 0.3])
    frame = Frame(offsets, [1, -1, 1], 0.5, (0.25, -0.75))
    offsets[0] = 9.0  # the caller's array changes, the frame does not
    np.testing.assert_array_equal(frame.joint_offsets, [0.1, 0.2, 0.3])
    assert frame.joint_signs.dtype == np.float64 and frame.height == 0.5
    np.testing.assert_array_equal(frame.base_offset, [0.25, -0.75])
    for array in (frame.joint_offsets, frame.joint_signs, frame.base_offset):
        with pytest.raises(ValueError):
            array[0] = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        frame.height = 1.0  # type: ignore[misc]
    assert frame == Frame([0.1, 0.2, 0.3], [1.0, -1.0, 1.0], 0.5, [0.25, -0.75])
    assert frame != Frame([0.1, 0.2, 0.3], [1.0, -1.0, 1.0], 0.5)
    assert Frame.identity(3) == Frame(np.zeros(3), np.ones(3), 0.0, np.zeros(2))


def test_an_arm_given_a_frame_behaves_as_one_given_the_four_keywords(tmp_path):
    keywords = {
        "joint_offsets": [0.1, 0.2, -0.3, 0.4, 3.0, -2.5],
        "joint_signs": [1, -1, 1, 1, -1, 1],
        "height": 0.7,
        "base_offset": [0.3, -0.2],
    }
    old = _placed_arm()  # the four keywords
    limits = old.limits
    new = planarik.PlanarArm(old.lengths, limits, frame=Frame(**keywords))
    assert new.frame == old.frame == Frame(**keywords)
    for name in ("joint_offsets", "joint_signs", "base_offset"):
        np.testing.assert_array_equal(getattr(new, name), getattr(old, name), err_msg=name)
    assert new.height == old.height == 0.7
    assert repr(new) == repr(old)
    q = RNG.uniform(-np.pi, np.pi, (50, old.n))
    np.testing.assert_array_equal(to_urdf_positions(new, q), to_urdf_positions(old, q))
    positions = RNG.uniform(-4.0, 4.0, (50, old.n))
    np.testing.assert_array_equal(
        from_urdf_positions(new, positions), from_urdf_positions(old, positions)
    )
    old_text = old.to_urdf(tmp_path / "old.urdf").read_text()
    assert new.to_urdf(tmp_path / "new.urdf").read_text() == old_text
    assert (
        planarik.PlanarArm.from_urdf(old_text).frame
        == planarik.PlanarArm.from_urdf(new.to_urdf(tmp_path / "again.urdf")).frame
    )


def test_an_arm_without_a_frame_has_none_and_the_identity_conversions():
    arm = planarik.PlanarArm([4.0, 3.5, 3.0])
    assert arm.frame is None
    q = np.array([[0.5, -2.0, 3.0]])  # signs 1, offsets 0: positions are the joint angles
    np.testing.assert_array_equal(to_urdf_positions(arm, q), [[0.5, -2.5, 5.0 - 2 * np.pi]])


def test_a_frame_and_the_keywords_together_or_a_wrong_frame_are_refused():
    frame = Frame([0.0, 0.0, 0.0], [1.0, 1.0, 1.0])
    with pytest.raises(InvalidInputError, match="frame: pass a Frame or"):
        planarik.PlanarArm([4.0, 3.5, 3.0], frame=frame, height=1.0)
    with pytest.raises(ShapeError, match="frame: has 3 joints, the arm 2 links"):
        planarik.PlanarArm([4.0, 3.5], frame=frame)
    with pytest.raises(InvalidInputError, match="frame: expected a planarik.urdf.Frame"):
        planarik.PlanarArm([4.0, 3.5, 3.0], frame={"height": 1.0})  # type: ignore[arg-type]


def test_an_arm_without_a_frame_loads_nothing_of_urdf_and_with_one_no_reading():
    # The module functions build an arm per call: the plain arm must not pay for URDF support.
    script = (
        "import sys, planarik\n"
        "def loaded():\n"
        "    print(sorted(m for m in sys.modules if m.startswith('planarik.urdf')))\n"
        "planarik.PlanarArm([1.0, 2.0])\n"
        "loaded()\n"
        "planarik.PlanarArm([1.0, 2.0], height=0.5)\n"
        "loaded()\n"
    )
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, env=env, check=True
    )
    plain, placed = (ast.literal_eval(line) for line in done.stdout.splitlines())
    assert plain == []
    assert placed == ["planarik.urdf", "planarik.urdf.errors", "planarik.urdf.frame"]


# --- out and back in ------------------------------------------------------------------------


def _placed_arm():
    limits = np.array(
        [[-np.inf, np.inf], [-1.0, 1.0], [-2.0, 0.5], [-0.3, 2.9], [0.2, 2.5], [-np.pi, np.pi]]
    )
    return planarik.PlanarArm(
        [4.0, 3.5, 3.0, 2.5, 2.0, 0.75],
        limits,
        joint_offsets=[0.1, 0.2, -0.3, 0.4, 3.0, -2.5],
        joint_signs=[1, -1, 1, 1, -1, 1],
        height=0.7,
        base_offset=[0.3, -0.2],
    )


def test_round_trip_keeps_the_arm(tmp_path):
    arm = _placed_arm()
    back = planarik.PlanarArm.from_urdf(arm.to_urdf(tmp_path / "arm.urdf"))
    np.testing.assert_allclose(back.lengths, arm.lengths, rtol=4e-16, atol=0)
    np.testing.assert_allclose(back.joint_offsets, arm.joint_offsets, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(back.joint_signs, arm.joint_signs)
    np.testing.assert_array_equal(back.base_offset, arm.base_offset)
    assert back.height == arm.height
    np.testing.assert_allclose(back.limits, arm.limits, rtol=0, atol=1e-15)
    # and once more: a file written from the read arm reads back the same
    again = planarik.PlanarArm.from_urdf((tmp_path / "arm.urdf").read_text())
    np.testing.assert_array_equal(again.lengths, back.lengths)


def test_one_sided_limits_come_back_closed_at_pi(tmp_path):
    # URDF revolute joints have two finite limits; wrapped angles never pass +-pi, so an open
    # side is the same set of poses as a side at +-pi.
    arm = planarik.PlanarArm([1.0, 1.0], [[-np.inf, 1.0], [-0.5, np.inf]])
    back = planarik.PlanarArm.from_urdf(arm.to_urdf(tmp_path / "arm.urdf"))
    np.testing.assert_allclose(back.limits, [[-np.pi, 1.0], [-0.5, np.pi]], atol=1e-15)


def test_an_arm_without_limits_is_all_continuous(tmp_path):
    arm = planarik.PlanarArm([1.0, 2.0, 0.5])
    model = _load(str(arm.to_urdf(tmp_path / "arm.urdf", name="free")))
    assert model.robot.name == "free"
    kinds = [model.joint_map[n].type for n in model.actuated_joint_names]
    assert kinds == ["continuous"] * 3
    assert planarik.PlanarArm.from_urdf(tmp_path / "arm.urdf").limits is None


def test_exported_file_loads_in_yourdfpy_with_its_limits(tmp_path):
    arm = _placed_arm()
    model = _load(str(arm.to_urdf(tmp_path / "arm.urdf")))
    assert model.validate()
    assert model.actuated_joint_names == [f"joint{k}" for k in range(1, 7)]
    assert model.joint_map["joint1"].type == "continuous"
    limit = model.joint_map["joint2"].limit  # theta in [-1, 1], sign -1, offset 0.2
    assert (limit.lower, limit.upper) == pytest.approx((-0.8, 1.2), abs=1e-15)


def test_exported_forward_kinematics_match_yourdfpy(tmp_path):
    arm = _placed_arm()
    model = _load(str(arm.to_urdf(tmp_path / "arm.urdf")))
    names = model.actuated_joint_names
    q = RNG.uniform(-np.pi, np.pi, (200, arm.n))
    positions = to_urdf_positions(arm, q)
    points = arm.fk(q)
    tolerance = 1e-12 * float(np.sum(arm.lengths))
    for row, p in zip(points, positions):
        model.update_cfg(dict(zip(names, p)))
        for k in range(arm.n + 1):  # every joint, then the tool
            frame = f"link{k + 1}" if k < arm.n else "tool"
            xyz = model.get_transform(frame, "base_link")[:3, 3]
            np.testing.assert_allclose(xyz[:2], arm.base_offset + row[k], rtol=0, atol=tolerance)
            assert abs(xyz[2] - arm.height) <= tolerance


def test_positions_and_link_angles_convert_both_ways(tmp_path):
    arm = _placed_arm()
    q = RNG.uniform(-np.pi, np.pi, (500, arm.n))
    positions = to_urdf_positions(arm, q)
    back = from_urdf_positions(arm, positions)
    np.testing.assert_allclose(np.angle(np.exp(1j * (back - q))), 0.0, atol=1e-14)
    # theta = sign * position + offset, modulo 2 pi
    theta = planarik.to_joint_angles(q)
    residue = theta - (arm.joint_signs * positions + arm.joint_offsets)
    np.testing.assert_allclose(np.angle(np.exp(1j * residue)), 0.0, atol=1e-14)
    # a position is put inside the joint's URDF limits when the pose is within them
    model = _load(str(arm.to_urdf(tmp_path / "arm.urdf")))
    inside = _positions_within(model, 300)
    again = to_urdf_positions(arm, from_urdf_positions(arm, inside))
    np.testing.assert_allclose(again, inside, atol=1e-13)
    assert model.num_actuated_joints == arm.n
    with pytest.raises(ShapeError, match=r"positions: expected shape \(\.\.\., 6\)"):
        from_urdf_positions(arm, np.zeros(5))


# --- a file written by hand -----------------------------------------------------------------

HAND = """<?xml version="1.0"?>
<robot name="hand_written">
  <link name="base_link"/>
  <link name="upper"/>
  <link name="fore"/>
  <link name="bracket"/>
  <link name="hand"/>
  <link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/><child link="upper"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0 0 0.5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0.3 0.4 0.05" rpy="0 0 0.25"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.5" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="bracket_joint" type="fixed">
    <parent link="fore"/><child link="bracket"/>
    <origin xyz="0.6 0 0" rpy="0 0 -0.4"/>
  </joint>
  <joint name="wrist" type="continuous">
    <parent link="bracket"/><child link="hand"/>
    <origin xyz="0 0.2 0.1"/>
    <axis xyz="0 0 2"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="hand"/><child link="tool"/>
    <origin xyz="0.25 0 -0.02" rpy="0.3 0.2 0"/>
  </joint>
</robot>
"""


def _hand_expected():
    """Lengths, offsets and limits of HAND, worked out on paper.

    Link 1: the elbow's axis is at (0.3, 0.4) in the shoulder's frame, turned 0.5: length 0.5,
    direction 0.5 + atan2(0.4, 0.3). Link 2: the elbow's frame is turned 0.5 + 0.25; the wrist's
    axis is at (0.6, 0) + Rot(-0.4) (0, 0.2) in it. Link 3: the wrist's frame is turned
    0.75 - 0.4; the tool is 0.25 along its x. The elbow's axis points down (sign -1).
    """
    d2 = np.array([0.6 + 0.2 * math.sin(0.4), 0.2 * math.cos(0.4)])
    directions = [0.5 + math.atan2(0.4, 0.3), 0.75 + math.atan2(d2[1], d2[0]), 0.35]
    lengths = [0.5, float(np.hypot(*d2)), 0.25]
    offsets = [directions[0], directions[1] - directions[0], directions[2] - directions[1]]
    signs = [1.0, -1.0, 1.0]
    shoulder = sorted([-2 + offsets[0], 1 + offsets[0]])
    elbow = sorted([1.5 + offsets[1], -1 + offsets[1]])
    limits = [shoulder, elbow, [-np.inf, np.inf]]
    return lengths, offsets, signs, limits


def test_hand_written_file_with_offsets_and_a_fixed_tool():
    arm = planarik.PlanarArm.from_urdf(HAND)
    lengths, offsets, signs, limits = _hand_expected()
    np.testing.assert_allclose(arm.lengths, lengths, rtol=1e-15)
    np.testing.assert_allclose(arm.joint_offsets, offsets, atol=1e-15)
    np.testing.assert_array_equal(arm.joint_signs, signs)
    np.testing.assert_allclose(arm.base_offset, [0.1, -0.2], atol=1e-16)
    assert arm.height == pytest.approx(0.3 + 0.05 + 0.1 - 0.02, abs=1e-16)
    assert all(-np.pi <= low < np.pi for low, _ in arm.limits[:2])
    np.testing.assert_allclose(arm.limits, limits, atol=1e-15)


def test_hand_written_forward_kinematics_match_yourdfpy():
    arm = planarik.PlanarArm.from_urdf(HAND)
    model = _load(HAND)
    names = ["shoulder", "elbow", "wrist"]
    positions = np.stack(
        [RNG.uniform(-2, 1, 300), RNG.uniform(-1.5, 1, 300), RNG.uniform(-9, 9, 300)], axis=1
    )
    q = from_urdf_positions(arm, positions)
    tips = arm.end_effector(q)
    for p, tip in zip(positions, tips):
        xyz = _tip_in_base(model, p, names)
        np.testing.assert_allclose(xyz[:2], arm.base_offset + tip, rtol=0, atol=1e-14)
        assert xyz[2] == pytest.approx(arm.height, abs=1e-14)


def test_a_vertical_plane_uses_the_documented_coordinates():
    # Axes along the base's y: the plane's x, y are the base's x, z, its normal x cross z = -y,
    # so an axis along +y has sign -1.
    text = HAND.replace('xyz="0 0 1"', 'xyz="0 1 0"').replace('xyz="0 0 -1"', 'xyz="0 -1 0"')
    text = text.replace('xyz="0 0 2"', 'xyz="0 3 0"')
    for old, new in (
        ('xyz="0.1 -0.2 0.3" rpy="0 0 0.5"', 'xyz="0.1 0.3 -0.2" rpy="0 -0.5 0"'),
        ('xyz="0.3 0.4 0.05" rpy="0 0 0.25"', 'xyz="0.3 0.05 0.4" rpy="0 -0.25 0"'),
        ('xyz="0.6 0 0" rpy="0 0 -0.4"', 'xyz="0.6 0 0" rpy="0 0.4 0"'),
        ('xyz="0 0.2 0.1"', 'xyz="0 0.1 0.2"'),
        ('xyz="0.25 0 -0.02" rpy="0.3 0.2 0"', 'xyz="0.25 -0.02 0" rpy="0.3 0.2 0"'),
    ):
        assert old in text
        text = text.replace(old, new)
    arm = planarik.PlanarArm.from_urdf(text)
    lengths, offsets, signs, _ = _hand_expected()
    np.testing.assert_allclose(arm.lengths, lengths, rtol=1e-15)
    np.testing.assert_allclose(arm.joint_offsets, offsets, atol=1e-15)
    np.testing.assert_array_equal(arm.joint_signs, [-s for s in signs])
    assert arm.height == pytest.approx(-(0.3 + 0.05 + 0.1 - 0.02), abs=1e-15)
    model = _load(text)
    positions = RNG.uniform(-1, 1, (100, 3))
    tips = arm.end_effector(from_urdf_positions(arm, positions))
    for p, tip in zip(positions, tips):
        x, y, z = _tip_in_base(model, p, ["shoulder", "elbow", "wrist"])
        plane = arm.base_offset + tip
        np.testing.assert_allclose([x, z], plane, atol=1e-14)
        assert -y == pytest.approx(arm.height, abs=1e-14)


def test_base_and_tip_pick_a_sub_chain():
    arm = planarik.PlanarArm.from_urdf(HAND, base="upper", tip="tool")
    lengths, offsets, _, _ = _hand_expected()
    np.testing.assert_allclose(arm.lengths, lengths[1:], rtol=1e-15)
    np.testing.assert_allclose(arm.base_offset, [0.3, 0.4], atol=1e-16)
    assert arm.joint_offsets[0] == pytest.approx(offsets[1] + offsets[0] - 0.5, abs=1e-15)
    shorter = planarik.PlanarArm.from_urdf(HAND, tip="bracket")  # the bracket's origin
    np.testing.assert_allclose(shorter.lengths, [0.5, 0.6], rtol=1e-15)
    assert shorter.limits.shape == (2, 2)


# --- refusals -------------------------------------------------------------------------------


def _refused(text, match, joint, **kwargs):
    with pytest.raises(URDFError, match=match) as info:
        planarik.PlanarArm.from_urdf(text, **kwargs)
    assert info.value.joint == joint
    assert isinstance(info.value, PlanarikError) and isinstance(info.value, ValueError)
    return info.value


def test_an_axis_not_parallel_to_the_first_is_refused():
    text = HAND.replace('<axis xyz="0 0 -1"/>', '<axis xyz="1 0 0"/>')
    _refused(text, r"joint 'elbow': its axis \(1 0 0\) is 1.57 rad from parallel", "elbow")


def test_a_roll_that_tilts_the_axis_is_refused():
    text = HAND.replace('rpy="0 0 0.25"', 'rpy="0.3 0 0.25"')
    _refused(
        text, r"joint 'elbow': the rotation of its origin \(rpy 0.3 0 0.25\) is not about", "elbow"
    )


def test_a_pitch_in_a_fixed_joint_that_tilts_the_next_axis_is_refused():
    text = HAND.replace('rpy="0 0 -0.4"', 'rpy="0 0.2 -0.4"')
    _refused(text, r"joint 'bracket_joint': .* tilts the axis of joint 'wrist'", "bracket_joint")


def test_a_roll_compensated_by_the_axis_is_accepted():
    # Joint b is rolled a quarter turn about x, with its axis along the rolled frame's y: that
    # is the base's z again, and the tool 1 along the rolled x is 1 along the base's x.
    text = f"""<robot name="rolled">
      <link name="a"/><link name="b"/><link name="c"/><link name="tool"/>
      <joint name="ja" type="continuous"><parent link="a"/><child link="b"/>
        <axis xyz="0 0 1"/></joint>
      <joint name="jb" type="continuous"><parent link="b"/><child link="c"/>
        <origin xyz="2 0 0" rpy="{math.pi / 2!r} 0 0"/><axis xyz="0 1 0"/></joint>
      <joint name="jt" type="fixed"><parent link="c"/><child link="tool"/>
        <origin xyz="1 0 0"/></joint>
    </robot>"""
    arm = planarik.PlanarArm.from_urdf(text)
    np.testing.assert_allclose(arm.lengths, [2.0, 1.0], rtol=1e-15)
    np.testing.assert_array_equal(arm.joint_signs, [1.0, 1.0])
    model = _load(text)
    for p in RNG.uniform(-np.pi, np.pi, (50, 2)):
        xyz = _tip_in_base(model, p, ["ja", "jb"], base="a")
        tip = arm.end_effector(from_urdf_positions(arm, p))
        np.testing.assert_allclose(xyz, [*tip, 0.0], atol=1e-14)


@pytest.mark.parametrize("kind", ["prismatic", "floating", "planar"])
def test_joints_that_are_not_revolute_are_refused(kind):
    text = HAND.replace('name="elbow" type="revolute"', f'name="elbow" type="{kind}"')
    _refused(text, f"joint 'elbow' is {kind}", "elbow")


def test_a_mimic_joint_is_refused():
    text = HAND.replace('<axis xyz="0 0 -1"/>', '<axis xyz="0 0 -1"/><mimic joint="shoulder"/>')
    _refused(text, "joint 'elbow' mimics joint 'shoulder'", "elbow")


BRANCH = HAND.replace(
    "</robot>",
    """  <link name="camera"/>
  <joint name="camera_joint" type="fixed">
    <parent link="fore"/><child link="camera"/>
    <origin xyz="0.1 0 0.2"/>
  </joint>
</robot>""",
)


def test_a_branching_tree_needs_a_tip():
    _refused(
        BRANCH,
        r"branches at link 'fore' \(joints 'bracket_joint', 'camera_joint'\)",
        "bracket_joint",
    )
    arm = planarik.PlanarArm.from_urdf(BRANCH, tip="tool")
    np.testing.assert_allclose(arm.lengths, _hand_expected()[0], rtol=1e-15)


def test_too_few_joints_and_zero_lengths_are_refused():
    with pytest.raises(URDFError, match=r"has 1 revolute joint\(s\) \('wrist'\)"):
        planarik.PlanarArm.from_urdf(HAND, base="fore")
    on_axis = HAND.replace('xyz="0.3 0.4 0.05"', 'xyz="0 0 0.05"')
    _refused(on_axis, "joint 'elbow' is on the axis of joint 'shoulder'", "elbow")
    _refused(HAND.replace('xyz="0.25 0 -0.02"', 'xyz="0 0 -0.02"'), "tip link 'tool'", "tool")
    _refused(
        HAND, "the tip link 'hand' is on the axis of the last joint 'wrist'", "hand", tip="hand"
    )


def test_unknown_links_and_unreadable_files_are_refused(tmp_path):
    _refused(HAND, "tip: link 'nowhere' is not in the file", "nowhere", tip="nowhere")
    _refused(
        HAND, "tip: link 'upper' is not below base link 'fore'", "upper", base="fore", tip="upper"
    )
    with pytest.raises(URDFError, match="does not exist"):
        planarik.PlanarArm.from_urdf(tmp_path / "missing.urdf")
    (tmp_path / "bad.urdf").write_text("this is not xml")
    with pytest.raises(URDFError, match="bad.urdf is not well-formed XML: Start tag expected"):
        planarik.PlanarArm.from_urdf(tmp_path / "bad.urdf")
