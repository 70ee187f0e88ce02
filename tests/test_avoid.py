"""scene= on solving: every pose reported clear checked against exact rational distances
(tests/exact_segments.py) from forward kinematics of our own, and its end effector against
mpmath at 40 digits; status 4 and CollisionError where no pose can be clear, checked against
the nearest contact computed the same way; 3 before 4; the same bits on any number of threads;
scene=None bitwise today's results; bad scenes refused by name.

Planted scenes are built around a pose known to be clear (so a clear pose exists), with
obstacles near it and across the plain sweep's answer (so that answer will not do)."""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest
from exact_segments import (
    chain_points,
    crossing_pairs,
    end_effector_error,
    scene_distance,
    scene_with_clear_poses,
    wrapped,
)

import planarik
from planarik import Objective, Scene

mpmath.mp.dps = 40
# How much clearer than asked a planted pose keeps of every obstacle and of itself.
MARGIN = 0.02
# How exact the end effector is to be (times the reach), and the rounding allowed between our
# distances and the core's (coordinates <= 8).
EXACT = 1e-12
KINDS = ("obstacle", "link")
INF = np.inf


def assert_exact_and_clear(lengths, q, target, scene):
    assert end_effector_error(lengths, q, target) <= EXACT * float(np.sum(lengths))
    assert scene_distance(lengths, q, scene)[0] >= scene.clearance - EXACT


def within_limits(q, limits):
    """Our own joint-limit test of link angles q: each joint angle (wrapped) between its bounds
    (bounds here lie in [-pi, pi] and do not cross it), to planarik.LIMIT_TOLERANCE."""
    theta = wrapped(np.r_[q[0], np.diff(q)])
    tol = planarik.LIMIT_TOLERANCE
    return bool(np.all((limits[:, 0] - tol <= theta) & (theta <= limits[:, 1] + tol)))


def clear_pose(rng, lengths, radius, clearance):
    """Random link angles (joint angles within +-1.2) whose links keep MARGIN past what the
    scene asks of each other, exactly."""
    alone = Scene(link_radius=radius, clearance=clearance)
    while True:
        theta = np.r_[rng.uniform(-np.pi, np.pi), rng.uniform(-1.2, 1.2, len(lengths) - 1)]
        q = np.cumsum(theta)
        if scene_distance(lengths, q, alone)[0] >= clearance + MARGIN:
            return q


def planted(rng, n, radius, clearance, limits=None):
    """(lengths, target, scene, across): n unit links, the end effector of a clear pose q_clear,
    3 circles and 2 regular polygons each 0.05-0.3 past one of its capsules (kept only if
    q_clear stays MARGIN clear of it), and up to 2 circles centred on the middle of a link of
    the plain sweep's pose from zeros (kept only if q_clear stays clear of them: `across`
    counts them)."""
    lengths = np.ones(n)
    q_clear = clear_pose(rng, lengths, radius, clearance)
    points = np.array([(float(x), float(y)) for x, y in chain_points(lengths, q_clear)])
    target = points[-1]
    widest = float(np.max(radius))
    circles, polygons = [], []

    def fits(**obstacle):
        alone = Scene(**obstacle, link_radius=radius, clearance=clearance, self_collision=False)
        return scene_distance(lengths, q_clear, alone)[0] >= clearance + MARGIN

    def beside():
        """A centre beside a random link of q_clear and the obstacle's size r."""
        k, t, r = rng.integers(n), rng.uniform(0.2, 0.8), rng.uniform(0.1, 0.4)
        along = points[k + 1] - points[k]
        normal = np.array([-along[1], along[0]]) * rng.choice([-1.0, 1.0])
        gap = rng.uniform(0.05, 0.3) + widest + clearance
        return points[k] + t * along + (gap + r) * normal, r

    for _ in range(50):
        if len(circles) == 3:
            break
        centre, r = beside()
        if fits(circles=[(*centre, r)]):
            circles.append((*centre, r))
    for _ in range(50):
        if len(polygons) == 2:
            break
        centre, r = beside()
        k, phase = int(rng.integers(3, 6)), rng.uniform(0, 2 * np.pi)
        turns = phase + 2 * np.pi * np.arange(k) / k
        ring = [tuple(centre + r * np.array([np.cos(t), np.sin(t)])) for t in turns]
        if fits(polygons=[ring]):
            polygons.append(ring)
    plain = planarik.solve_batch(lengths, np.zeros(n), target[None], limits=limits).link_angles[0]
    plain_points = np.array([(float(x), float(y)) for x, y in chain_points(lengths, plain)])
    across = 0
    for k in rng.permutation(n):
        middle = (plain_points[k] + plain_points[k + 1]) / 2
        circle = (*middle, rng.uniform(0.1, 0.3))
        if across < 2 and fits(circles=[circle]):
            circles.append(circle)
            across += 1
    scene = Scene(circles=circles, polygons=polygons, link_radius=radius, clearance=clearance)
    return lengths, target, scene, across


def solved_share(rng, n, radius, clearance, scenes, starts, limits=None, objective=None):
    """The share of planted targets solved clear, every status-0 pose checked. `radius`: one
    for all links, or "per link" (each scene its own, 0.02-0.08)."""
    solved = across = 0
    for _ in range(scenes):
        radii = tuple(rng.uniform(0.02, 0.08, n)) if radius == "per link" else radius
        lengths, target, scene, placed = planted(rng, n, radii, clearance, limits)
        across += placed > 0
        options = {"scene": scene, "starts": starts, "limits": limits, "objective": objective}
        result = planarik.solve_batch(lengths, np.zeros(n), target[None], **options)
        if result.status[0] == planarik.STATUS_SOLVED:
            q = result.link_angles[0]
            assert_exact_and_clear(lengths, q, target, scene)
            assert limits is None or within_limits(q, limits)
            solved += 1
    # The scenes are not trivial: in most, the plain sweep's pose passes through an obstacle.
    assert across >= 0.75 * scenes
    return solved / scenes


@pytest.mark.parametrize(
    ("n", "radius", "clearance"),
    [(5, 0.0, 0.0), (5, 0.05, 0.02), (8, 0.0, 0.0), (8, 0.05, 0.02), (8, "per link", 0.01)],
)
def test_planted_targets_are_solved_clear_and_exact(n, radius, clearance):
    # Measured: 24 of 24 in every case (and 199 or 200 of 200 fresh scenes with other seeds).
    rng = np.random.default_rng(100 + n)
    assert solved_share(rng, n, radius, clearance, scenes=24, starts=8) >= 0.9


@pytest.mark.parametrize(
    "objective", [Objective(), Objective(manipulability=None, limit_margin=1.0)]
)
def test_with_limits_and_an_objective_poses_keep_the_limits_and_clear(objective):
    n = 6
    limits = np.array([[-INF, INF]] + [[-1.4, 1.4]] * (n - 1))
    rng = np.random.default_rng(7)
    share = solved_share(
        rng, n, 0.03, 0.01, scenes=20, starts=8, limits=limits, objective=objective
    )
    assert share >= 0.9  # measured: 20 of 20 (and 200 of 200 with another seed), both


def test_poses_whose_plain_answer_crosses_itself_come_uncrossed():
    n = 8
    lengths = np.ones(n)
    rng = np.random.default_rng(3)
    seeds = rng.uniform(-np.pi, np.pi, (120, n))
    angle, distance = rng.uniform(-np.pi, np.pi, 120), rng.uniform(0.5, 4.0, 120)
    targets = np.stack([distance * np.cos(angle), distance * np.sin(angle)], axis=1)
    plain = planarik.solve_batch(lengths, seeds, targets).link_angles
    crossing = [i for i in range(120) if crossing_pairs(lengths, plain[i])]
    assert len(crossing) >= 40  # the test has cases to test
    scene = Scene(link_radius=0.03)
    result = planarik.solve_batch(
        lengths, seeds[crossing], targets[crossing], scene=scene, starts=8
    )
    solved = result.status == planarik.STATUS_SOLVED
    assert solved.mean() >= 0.95
    for q, target in zip(result.link_angles[solved], targets[crossing][solved]):
        assert crossing_pairs(lengths, q) == []
        assert_exact_and_clear(lengths, q, target, scene)


def assert_collision_error(arm, target, seed, scene, row):
    """arm.solve raises CollisionError naming the nearest contact of `row` (the batch's pose of
    the same target and seed), as computed exactly here."""
    with pytest.raises(planarik.CollisionError) as raised:
        arm.solve(target, seed, scene=scene)
    err = raised.value
    distance, kind, link, other = scene_distance(arm.lengths, row, scene)
    assert isinstance(err, ValueError) and err.arg == "target"
    assert (err.kind, err.link, err.other) == (KINDS[kind], link, other)
    assert abs(err.value - float(distance)) <= EXACT and err.value < scene.clearance


def assert_status_4_with_an_exact_pose(lengths, target, scene, seed=None):
    seed = np.zeros(len(lengths)) if seed is None else seed
    result = planarik.solve_batch(lengths, seed, [target], scene=scene)
    assert result.status[0] == planarik.STATUS_COLLISION
    row = result.link_angles[0]
    assert not np.isnan(row).any()
    assert end_effector_error(lengths, row, target) <= EXACT * float(np.sum(lengths))
    assert_collision_error(planarik.PlanarArm(lengths), target, seed, scene, row)


CIRCLE = (2.0, 1.0, 0.3)


@pytest.mark.parametrize(
    ("target", "radius", "clearance"),
    [
        ((2.0, 1.0), 0.0, 0.0),  # inside the circle
        ((2.35, 1.0), 0.1, 0.0),  # 0.05 from it, nearer than the link's radius
        ((2.35, 1.0), 0.0, 0.1),  # nearer than the clearance
        ((2.35, 1.0), (0.0, 0.0, 0.0, 0.0, 0.1), 0.0),  # nearer than the last link's radius
    ],
)
def test_a_target_too_near_an_obstacle_is_status_4(target, radius, clearance):
    scene = Scene(circles=[CIRCLE], link_radius=radius, clearance=clearance)
    assert_status_4_with_an_exact_pose(np.ones(5), target, scene)


def test_what_counts_is_the_last_links_radius_and_the_first_links_at_the_base():
    lengths = np.ones(5)
    # 0.15 from the circle: farther than the last link's 0.1 (the first's 0.3 does not count).
    scene = Scene(circles=[CIRCLE], link_radius=(0.3, 0.0, 0.0, 0.0, 0.1))
    result = planarik.solve_batch(lengths, np.zeros(5), [(2.45, 1.0)], scene=scene, starts=8)
    assert result.status[0] == planarik.STATUS_SOLVED
    assert_exact_and_clear(lengths, result.link_angles[0], (2.45, 1.0), scene)
    # A circle 0.05 from the base: status 4 once the first link's radius is 0.1, not the last's.
    near_base = [(0.35, 0.0, 0.3)]
    assert_status_4_with_an_exact_pose(
        lengths, (-2.0, 1.0), Scene(circles=near_base, link_radius=(0.1, 0.0, 0.0, 0.0, 0.0))
    )
    scene = Scene(circles=near_base, link_radius=(0.0, 0.0, 0.0, 0.0, 0.1))
    result = planarik.solve_batch(lengths, np.zeros(5), [(-2.0, 1.0)], scene=scene, starts=8)
    assert result.status[0] == planarik.STATUS_SOLVED
    assert_exact_and_clear(lengths, result.link_angles[0], (-2.0, 1.0), scene)


def ring_of_quads(inner, outer, pieces=8, overlap=0.05):
    """An annulus inner < |p| < outer, as `pieces` overlapping quadrilaterals: every path from
    inside the inner circle to outside the outer one passes through one."""
    quads = []
    for k in range(pieces):
        a, b = 2 * np.pi * k / pieces - overlap, 2 * np.pi * (k + 1) / pieces + overlap
        corners = [(inner, a), (outer, a), (outer, b), (inner, b)]
        quads.append([(r * np.cos(t), r * np.sin(t)) for r, t in corners])
    return quads


def test_a_target_every_pose_of_which_collides_is_status_4():
    # Three unit links from the base (inside the ring) to (2.5, 0) (outside it): every pose
    # crosses the ring, though neither the base nor the target is near it.
    scene = Scene(polygons=ring_of_quads(1.2, 1.5))
    assert_status_4_with_an_exact_pose(np.ones(3), (2.5, 0.0), scene)


def test_a_base_inside_an_obstacle_is_status_4():
    assert_status_4_with_an_exact_pose(np.ones(3), (1.5, 1.0), Scene(circles=[(0.0, 0.0, 0.5)]))


@pytest.mark.parametrize(
    "circles", [[(1.0, 1.0, 0.3)], [(0.0, 0.0, 0.5)]], ids=["target inside", "base inside"]
)
def test_limits_come_before_collision(circles):
    # Joints 2 and 3 within +-0.01: the arm is all but straight and cannot bend to (1, 1).
    limits = np.array([[-INF, INF], [-0.01, 0.01], [-0.01, 0.01]])
    scene = Scene(circles=circles)
    result = planarik.solve_batch(np.ones(3), np.zeros(3), [(1.0, 1.0)], limits=limits, scene=scene)
    assert result.status[0] == planarik.STATUS_OUTSIDE_LIMITS
    with pytest.raises(planarik.JointLimitError):
        planarik.PlanarArm(np.ones(3), limits).solve((1.0, 1.0), np.zeros(3), scene=scene)


def test_a_pose_within_the_limits_that_must_collide_is_status_4():
    # The same all-but-straight arm, a target it reaches within its limits, a circle across
    # the middle of link 1 of every such pose: within the limits, never clear.
    limits = np.array([[-INF, INF], [-0.01, 0.01], [-0.01, 0.01]])
    lengths, a = np.ones(3), 0.7
    target = [float(x) for x in chain_points(lengths, [a, a + 0.005, a + 0.01])[-1]]
    scene = Scene(circles=[(1.5 * np.cos(a), 1.5 * np.sin(a), 0.2)])
    result = planarik.solve_batch(lengths, np.zeros(3), [target], limits=limits, scene=scene)
    assert result.status[0] == planarik.STATUS_COLLISION
    row = result.link_angles[0]
    assert within_limits(row, limits)
    assert end_effector_error(lengths, row, target) <= EXACT * 3
    assert_collision_error(planarik.PlanarArm(lengths, limits), target, np.zeros(3), scene, row)


def test_solve_batch_is_the_same_bits_on_any_number_of_threads():
    rng = np.random.default_rng(11)
    scene, q = scene_with_clear_poses(rng, 6, 200)
    targets = planarik.forward_kinematics(np.ones(6), q)[:, -1]
    seeds = rng.uniform(-np.pi, np.pi, (200, 6))
    runs = [
        planarik.solve_batch(np.ones(6), seeds, targets, scene=scene, starts=4, threads=t)
        for t in (1, 2)
    ]
    # The scene is at work: most rows are not the plain sweep's pose.
    plain = planarik.solve_batch(np.ones(6), seeds, targets).link_angles
    assert (runs[0].link_angles != plain).any(axis=1).mean() >= 0.5
    assert same_bits(runs[0], runs[1])


@pytest.mark.parametrize("seeding", ["initial", "previous"])
def test_plan_batch_is_the_same_bits_on_any_number_of_threads(seeding):
    rng = np.random.default_rng(12)
    scene, q = scene_with_clear_poses(rng, 6, 120)
    paths = planarik.forward_kinematics(np.ones(6), q)[:, -1].reshape(4, 30, 2)
    runs = [
        planarik.plan_batch(np.ones(6), np.zeros(6), paths, seeding=seeding, scene=scene, threads=t)
        for t in (1, 2)
    ]
    assert same_bits([*runs[0], runs[0].transition_clear], [*runs[1], runs[1].transition_clear])


def same_bits(a, b):
    return all(x.dtype == y.dtype and x.tobytes() == y.tobytes() for x, y in zip(a, b))


LIMITS = np.array([[-INF, INF]] + [[-2.0, 2.0]] * 4)
OPTIONS = [
    {},
    {"objective": Objective()},
    {"limits": LIMITS},
    {"limits": LIMITS, "objective": Objective(limit_margin=0.5), "starts": 3},
]


@pytest.mark.parametrize("options", OPTIONS)
def test_scene_none_is_bitwise_todays_solve(options):
    rng = np.random.default_rng(13)
    lengths, targets = np.array([1.0, 0.9, 0.8, 0.7, 0.6]), rng.uniform(-4.5, 4.5, (300, 2))
    seeds = rng.uniform(-np.pi, np.pi, (300, 5))
    today = planarik.solve_batch(lengths, seeds, targets, **options)
    assert same_bits(today, planarik.solve_batch(lengths, seeds, targets, scene=None, **options))
    arm = planarik.PlanarArm(lengths, options.get("limits"))
    single = {k: v for k, v in options.items() if k != "limits"}
    for target, seed in zip(targets[:5], seeds[:5]):
        want = arm.solve(target, seed, "nan", **single)
        got = arm.solve(target, seed, "nan", scene=None, **single)
        assert same_bits(want[:2], got[:2]) and want.status == got.status


@pytest.mark.parametrize("options", OPTIONS)
@pytest.mark.parametrize("seeding", ["initial", "previous"])
def test_scene_none_is_bitwise_todays_plan(options, seeding):
    rng = np.random.default_rng(14)
    lengths, paths = np.array([1.0, 0.9, 0.8, 0.7, 0.6]), rng.uniform(-4.5, 4.5, (3, 40, 2))
    q0 = rng.uniform(-np.pi, np.pi, 5)
    today = planarik.plan_batch(lengths, q0, paths, seeding=seeding, **options)
    got = planarik.plan_batch(lengths, q0, paths, seeding=seeding, scene=None, **options)
    assert same_bits(today, got) and got.transition_clear is None
    arm = planarik.PlanarArm(lengths, options.get("limits"))
    single = {k: v for k, v in options.items() if k != "limits"}
    want, plan = (
        arm.plan(q0, paths[0], seeding, **single),
        arm.plan(q0, paths[0], seeding, scene=None, **single),
    )
    assert same_bits(
        [want.link_angles, want.manipulability, want.status],
        [plan.link_angles, plan.manipulability, plan.status],
    )
    assert plan.scene is None and plan.transition_clear is None


ARM = planarik.PlanarArm(np.ones(3))
CALLS = {
    "solve_batch": lambda scene: planarik.solve_batch(
        ARM.lengths, np.zeros(3), [(1, 1)], scene=scene
    ),
    "plan_batch": lambda scene: planarik.plan_batch(
        ARM.lengths, np.zeros(3), [(1, 1)], scene=scene
    ),
    "solve": lambda scene: ARM.solve((1, 1), np.zeros(3), scene=scene),
    "plan": lambda scene: ARM.plan(np.zeros(3), [(1, 1)], scene=scene),
}


@pytest.mark.parametrize("call", CALLS.values(), ids=CALLS.keys())
@pytest.mark.parametrize("scene", ["scene", 0.1, Objective(), {"circles": []}])
def test_a_scene_that_is_not_a_scene_is_refused_naming_it(call, scene):
    with pytest.raises(planarik.InvalidInputError) as raised:
        call(scene)
    assert raised.value.arg == "scene"


@pytest.mark.parametrize("call", CALLS.values(), ids=CALLS.keys())
@pytest.mark.parametrize("radius", [(0.1, 0.1), (0.1,) * 4])
def test_a_link_radius_of_the_wrong_length_is_refused_naming_it(call, radius):
    with pytest.raises(planarik.InvalidInputError) as raised:
        call(Scene(link_radius=radius))
    assert raised.value.arg == "scene.link_radius"


@pytest.mark.parametrize("exponent", [600, -600])
def test_a_scene_scales_with_its_arm_exactly(exponent):
    # Found by the redundancy fuzzer: an arm 1e181 long measured against a scene in its own
    # units squared past the largest double. The core measures in the arm's internal units,
    # so an arm and scene scaled by 2^k give the unit solution's very angles and its
    # distances times 2^k, bit for bit.
    rng = np.random.default_rng(5)
    scene, poses = scene_with_clear_poses(rng, 6, 4)
    targets = planarik.forward_kinematics(np.ones(6), poses)[:, -1]
    factor = 2.0**exponent
    big = planarik.Scene(
        circles=np.array(scene.circles) * factor,
        polygons=[np.array(p) * factor for p in scene.polygons],
        link_radius=scene.link_radius * factor,
        clearance=scene.clearance * factor,
    )
    unit = planarik.solve_batch(np.ones(6), np.zeros(6), targets, scene=scene)
    scaled = planarik.solve_batch(np.ones(6) * factor, np.zeros(6), targets * factor, scene=big)
    assert np.array_equal(unit.link_angles, scaled.link_angles)
    assert np.array_equal(unit.status, scaled.status)
    d_unit = planarik.clearance(np.ones(6), unit.link_angles, scene).distance
    d_big = planarik.clearance(np.ones(6) * factor, unit.link_angles, big).distance
    assert np.array_equal(d_unit * factor, d_big)


def test_an_obstacle_1e307_away_is_measured_and_kept_clear_of():
    # Found by the Python API fuzzer: a circle 1e307 away overflowed the dot product of the
    # distance, which came out NaN, and NaN was taken for clear. Its true distance is about
    # |c| - r = 2.6e307 (the nearest point of the arm is within its reach of the base).
    lengths = np.array([185.35316234] * 4 + [334.96543916])
    c, r = (6.274302227050548e307, 6.274301529519454e307), 6.274301529519454e307
    scene = Scene(circles=[[*c, r]], link_radius=10.76, clearance=1.07, self_collision=False)
    arm = planarik.PlanarArm(lengths)
    solved = arm.solve([-359.7, -359.7], np.array([-2.0, -2, -2, 0, 0]), scene=scene)
    distance = float(planarik.clearance(lengths, solved.link_angles, scene).distance)
    far = math.hypot(*c) - r
    assert far - lengths.sum() - 11 <= distance <= far
