//! The geometric sweep on its edge cases (docs/method.md).

mod common;

use common::{assert_exact, solve, Chain, Rng, Status, Vec2};

/// Link angles of joint points (libm's `atan2`: an independent reference).
fn link_angles(points: &[Vec2], q: &mut [f64]) {
    for (angle, pair) in q.iter_mut().zip(points.windows(2)) {
        let link = pair[1] - pair[0];
        *angle = link.y.atan2(link.x);
    }
}
use std::f64::consts::{FRAC_PI_3, PI};

fn paper_arm() -> (Chain, Vec<f64>) {
    let q0 = [150.0_f64, 90.0, 80.0, 60.0, 40.0]
        .map(f64::to_radians)
        .to_vec();
    (Chain::new(&[4.0, 3.5, 3.0, 2.5, 2.0]).unwrap(), q0)
}

#[test]
fn seed_end_effector_gives_the_seed_back() {
    let (arm, q0) = paper_arm();
    let old = planarik::joint_points(&arm, &q0);
    let (status, new) = solve(&arm, &q0, old[5], false);
    assert_eq!(status, Status::Solved);
    let mut q = [0.0; 5];
    link_angles(&new, &mut q);
    for (a, b) in q.iter().zip(&q0) {
        assert!((a - b).abs() < 1e-14, "{a} vs {b}");
    }
}

#[test]
fn two_links_pick_the_elbow_nearer_the_seed() {
    let arm = Chain::new(&[2.0, 1.0]).unwrap();
    let target = Vec2::new(2.0, 1.0);
    for seed_elbow in [0.6, -0.6] {
        let (status, new) = solve(&arm, &[seed_elbow, 0.0], target, false);
        assert_eq!(status, Status::Solved);
        assert_exact(&arm, &new, target);
        let side = target.perp(&new[1]); // > 0 when joint 1 is left of the target ray
        assert_eq!(
            side > 0.0,
            seed_elbow > target.y.atan2(target.x),
            "elbow {new:?}"
        );
    }
}

#[test]
fn exact_tie_takes_the_counter_clockwise_branch() {
    // Seed stretched along +x: joint 1 lies on the ray to joint 2, equidistant to both branches.
    let arm = Chain::new(&[1.0, 1.0]).unwrap();
    let (_, new) = solve(&arm, &[0.0, 0.0], Vec2::new(1.0, 0.0), false);
    assert_exact(&arm, &new, Vec2::new(1.0, 0.0));
    assert!(
        (new[1] - Vec2::new(0.5, 0.75_f64.sqrt())).norm() < 1e-15,
        "{:?}",
        new[1]
    );
}

#[test]
fn tangent_closure_on_the_outer_boundary_stretches_the_arm() {
    let (arm, q0) = paper_arm();
    for angle in [0.3_f64, 2.0, -2.5] {
        let target = Vec2::new(angle.cos(), angle.sin()) * arm.reach();
        let (status, new) = solve(&arm, &q0, target, false);
        assert_eq!(status, Status::Solved);
        assert_exact(&arm, &new, target);
        let mut q = [0.0; 5];
        link_angles(&new, &mut q);
        for a in q {
            assert!((a - angle).abs() < 1e-14, "link angle {a} vs {angle}");
        }
    }
}

#[test]
fn target_just_outside_within_tolerance_is_solved_on_the_boundary() {
    let (arm, q0) = paper_arm();
    let target = Vec2::new(0.6, 0.8) * (arm.reach() * (1.0 + 1e-13));
    let (status, new) = solve(&arm, &q0, target, false);
    assert_eq!(status, Status::Solved);
    assert_exact(&arm, &new, target);
}

#[test]
fn dominant_link_makes_a_hole_and_its_inner_boundary_is_reachable() {
    let arm = Chain::new(&[5.0, 1.0, 1.0, 1.0]).unwrap();
    assert_eq!((arm.inner(4), arm.outer(4)), (2.0, 8.0));
    let seed = [0.4, 1.0, 2.0, 3.0];
    let on_hole = Vec2::new(0.0, 2.0);
    let (status, new) = solve(&arm, &seed, on_hole, false);
    assert_eq!(status, Status::Solved);
    assert_exact(&arm, &new, on_hole);
    // The only pose: link 1 toward the target, the other three folded straight back.
    assert!(
        (new[1] - Vec2::new(0.0, 5.0)).norm() < 1e-14,
        "{:?}",
        new[1]
    );
    let (inside, _) = solve(&arm, &seed, Vec2::new(0.0, 1.0), false);
    assert_eq!(inside, Status::Unreachable);
}

#[test]
fn inner_check_solves_what_the_outer_check_alone_misses() {
    // Joint 2 must stay out of the disc |p| < l_1 - l_2 = 3 of the paper's arm; random targets
    // from the seed q0 all close, including those that drag joint 2 inward.
    let (arm, q0) = paper_arm();
    let mut rng = Rng(7);
    for _ in 0..20_000 {
        let target = rng.annulus(0.0, arm.reach());
        let (status, new) = solve(&arm, &q0, target, false);
        assert_eq!(status, Status::Solved);
        assert_exact(&arm, &new, target);
        assert!(new[2].norm() >= arm.inner(2) - 1e-12 && new[2].norm() <= arm.outer(2) + 1e-12);
    }
}

#[test]
fn joint_on_its_moved_neighbour_keeps_the_old_link_direction() {
    let (arm, q0) = paper_arm();
    let old = planarik::joint_points(&arm, &q0);
    // The target is the old joint 4: the line from new joint 5 to old joint 4 has no direction.
    let (status, new) = solve(&arm, &q0, old[4], false);
    assert_eq!(status, Status::Solved);
    assert_exact(&arm, &new, old[4]);
    let mut q = [0.0; 5];
    link_angles(&new, &mut q);
    assert!(
        (q[4] - q0[4]).abs() < 1e-14,
        "last link angle {} vs seed {}",
        q[4],
        q0[4]
    );
}

#[test]
fn concentric_closure_keeps_the_old_first_joint_direction() {
    // l_1 = l_2 and the target at the base: joint 2 lands on the origin.
    let arm = Chain::new(&[1.0, 1.0]).unwrap();
    let (status, new) = solve(&arm, &[FRAC_PI_3, 0.0], Vec2::zeros(), false);
    assert_eq!(status, Status::Solved);
    assert_exact(&arm, &new, Vec2::zeros());
    assert!((new[1] - Vec2::new(FRAC_PI_3.cos(), FRAC_PI_3.sin())).norm() < 1e-15);
}

#[test]
fn reach_special_case_keeps_each_joint_inside_its_annulus() {
    // Seed: links 1-4 stretched toward (3.9, 0.9). For the target (4.5, 0) the line toward the old
    // joint 4 puts the new joint 4 beyond R_4 = 4; the reach circle takes over (paper step 9).
    let arm = Chain::new(&[1.0, 1.0, 1.0, 1.0, 1.0]).unwrap();
    let seed = [0.2268, 0.2268, 0.2268, 0.2268, 0.0];
    let target = Vec2::new(4.5, 0.0);
    let old = planarik::joint_points(&arm, &seed);
    let line_candidate = target + (old[4] - target).normalize();
    assert!(
        line_candidate.norm() > arm.outer(4),
        "the case is not exercised"
    );
    let (status, new) = solve(&arm, &seed, target, false);
    assert_eq!(status, Status::Solved);
    assert_exact(&arm, &new, target);
    assert!(
        (new[4].norm() - arm.outer(4)).abs() < 1e-12,
        "joint 4 not on its reach circle"
    );
    for (k, joint) in new.iter().enumerate() {
        assert!(
            joint.norm() <= arm.outer(k) * (1.0 + 1e-12),
            "joint {k} beyond reach"
        );
    }
}

#[test]
fn clamping_solves_the_nearest_workspace_point() {
    let (arm, q0) = paper_arm();
    let far = Vec2::new(30.0, -40.0);
    let (status, new) = solve(&arm, &q0, far, true);
    assert_eq!(status, Status::Clamped);
    assert_exact(&arm, &new, far / 50.0 * 15.0);
    let (status, nothing) = solve(&arm, &q0, far, false);
    assert_eq!(status, Status::Unreachable);
    assert!(
        nothing.iter().all(|p| p.x.is_nan() && p.y.is_nan()),
        "an unreachable target has no pose"
    );

    // Huge targets: neither the distance nor the clamp direction may overflow.
    let diagonal = Vec2::new(1.0, -1.0).normalize();
    for (far, direction) in [
        (Vec2::new(2e154, 0.0), Vec2::x()),
        (diagonal * 1.7e308, diagonal),
    ] {
        let (status, new) = solve(&arm, &q0, far, true);
        assert_eq!(status, Status::Clamped);
        assert_exact(&arm, &new, direction * 15.0);
    }

    let holed = Chain::new(&[5.0, 1.0, 1.0]).unwrap();
    let (status, new) = solve(&holed, &[0.0, 0.0, 0.0], Vec2::new(0.0, 0.5), true);
    assert_eq!(status, Status::Clamped);
    assert_exact(&holed, &new, Vec2::new(0.0, 3.0));
    // The origin has no direction: clamp toward the seed's end effector (+x here).
    let (status, new) = solve(&holed, &[0.0, 0.0, 0.0], Vec2::zeros(), true);
    assert_eq!(status, Status::Clamped);
    assert_exact(&holed, &new, Vec2::new(3.0, 0.0));
}

#[test]
fn random_arms_and_seeds_land_exactly() {
    let mut rng = Rng(0x5eed);
    for trial in 0..2_000 {
        let n = 2 + trial % 30;
        let mut lengths: Vec<f64> = (0..n).map(|_| rng.range(0.1, 3.0)).collect();
        if trial % 4 == 0 {
            let i = trial % n;
            lengths[i] = lengths.iter().sum::<f64>() + rng.range(0.1, 2.0); // a hole
        }
        let arm = Chain::new(&lengths).unwrap();
        let seed: Vec<f64> = (0..n).map(|_| rng.range(-PI, PI)).collect();
        let target = rng.annulus(arm.inner(n), arm.outer(n));
        let (status, new) = solve(&arm, &seed, target, false);
        assert_eq!(status, Status::Solved, "arm {lengths:?} target {target:?}");
        assert_exact(&arm, &new, target);
    }
}
