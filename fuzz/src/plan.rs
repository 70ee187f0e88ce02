//! The `plan` target: `plan_batch_into` with both seedings and every policy, then
//! `manipulability_into` (both measures) and `forward_kinematics_into` on arbitrary poses and on
//! the plan's own.
//!
//! Properties of the plan:
//! - no panic; an error exactly for bad input (a non-finite `q0` or path entry, an unreachable
//!   point under `Raise`, band rows either way), the same for both seedings;
//! - every point's status matches the reach test; status 2 points have NaN angles and NaN
//!   manipulability, the others finite angles in `[-pi, pi]` and a finite manipulability
//!   `0 <= m <= sum l^2 / 2`; solved points are exact and clamped ones on the projection;
//! - "initial" seeding gives the bits `solve_batch_into` gives for the same seeds and targets;
//!   "previous" seeding gives those bits at the first point of every path;
//! - a point's manipulability agrees with the model's `det(J J^T)` of its angles;
//! - bitwise identical on every SIMD path, at 1 and 2 threads and with the defaults.
//!
//! Properties of the pose functions:
//! - an error exactly for a non-finite angle (or a wrong shape), never a panic;
//! - manipulability `>= 0`, never NaN, finite wherever the largest possible value
//!   `||J||_F^2 / 2` is, at most that, and equal to the model's `sqrt(det(J J^T))` within the
//!   rounding bound of [`Model::manipulability_tolerance`];
//! - joint points: the base at the origin, each point within the kernel's summation bound of
//!   the model's compensated forward kinematics, and bitwise `joint_points` (the kernel one row
//!   wide) times the chain's scale;
//! - bitwise identical on every SIMD path and thread count.

use crate::{
    check_angles, check_end_effector, configs, first_difference, ldexp, non_finite, same_bits,
    seed, target, Model, Reach, Reader,
};
use planarik::{
    forward_kinematics_into, joint_points, manipulability_into, plan_batch_into, solve_batch_into,
    ArrayRef, Chain, PlanOut, Redundancy, Seeding, Unreachable, Wrt,
};
use std::f64::consts::PI;

/// At most this many link-solves per call.
const WORK: usize = 200_000;

/// What one plan returned: the error's text, or angles, manipulability and statuses.
type Planned = Result<(Vec<f64>, Vec<f64>, Vec<u8>), String>;

/// Runs one fuzz input.
pub fn run(data: &[u8]) {
    let mut r = Reader::new(data);
    let Some((chain, model, _)) = crate::arm_under_test(&mut r, 10_000) else {
        return;
    };
    let n = model.n;

    // B paths of M points; q0 and the paths each shared or one per path.
    let cap = (WORK / n).max(1);
    let points = match r.byte() % 8 {
        0 => 0,
        1 => r.below(200) + 1,
        _ => r.below(24) + 1,
    }
    .min(cap);
    let batch = match r.byte() % 8 {
        0 => 0,
        1 => r.below(40) + 1,
        _ => r.below(10) + 1,
    }
    .min((cap / points.max(1)).max(1));
    let (shared_q0, shared_path) = match r.byte() % 4 {
        0 => (true, true),
        1 => (true, false),
        2 => (false, true),
        _ => (false, false),
    };
    let batch = if shared_q0 && shared_path { 1 } else { batch };
    let policy = r.pick(&[Unreachable::Raise, Unreachable::Nan, Unreachable::Clamp]);

    let q0_rows = if shared_q0 { 1 } else { batch };
    let mut q0: Vec<f64> = (0..q0_rows).flat_map(|_| seed(&mut r, n)).collect();
    let path_rows = if shared_path { 1 } else { batch };
    let mut paths: Vec<f64> = Vec::with_capacity(path_rows * points * 2);
    for b in 0..path_rows {
        let start = if q0.is_empty() {
            None
        } else {
            let row = if shared_q0 { 0 } else { b.min(q0_rows - 1) };
            Some(model.fk(&q0[row * n..(row + 1) * n])[n])
        };
        paths.extend(path(&mut r, &model, start, points));
    }
    crate::spoil_one_in_16(&mut r, &mut paths, &mut q0);
    let q0_shape = if shared_q0 { vec![n] } else { vec![batch, n] };
    let paths_shape = if shared_path {
        vec![points, 2]
    } else {
        vec![batch, points, 2]
    };
    let rows = batch * points;
    let target_of = |row: usize| {
        let (b, m) = (row / points, row % points);
        let start = if shared_path {
            2 * m
        } else {
            2 * (b * points + m)
        };
        [paths[start], paths[start + 1]]
    };
    let seed_of = |row: usize| {
        let b = if shared_q0 { 0 } else { row / points };
        &q0[b * n..(b + 1) * n]
    };

    let bad_input = !q0.iter().chain(&paths).all(|v| v.is_finite());
    let reach: Vec<Reach> = (0..rows).map(|row| model.reach(target_of(row))).collect();
    // Unreachable points under `Raise` are looked for in every stored path, shared or not.
    let stored_reach: Vec<Reach> = paths
        .chunks_exact(2)
        .map(|t| model.reach([t[0], t[1]]))
        .collect();
    let (must_fail, may_fail) = crate::failure_expected(bad_input, policy, &stored_reach);

    let (q0_ref, paths_ref) = (
        ArrayRef::new(&q0, &q0_shape),
        ArrayRef::new(&paths, &paths_shape),
    );
    let mut initial_q: Option<Vec<f64>> = None;
    for seeding in [Seeding::Initial, Seeding::Previous] {
        let mut reference: Option<Planned> = None;
        for config in configs() {
            let (mut q, mut m, mut status) =
                (vec![0.0; rows * n], vec![0.0; rows], vec![9u8; rows]);
            let out = PlanOut {
                link_angles: &mut q,
                manipulability: &mut m,
                status: &mut status,
            };
            let got: Planned = plan_batch_into(
                &chain,
                q0_ref,
                paths_ref,
                seeding,
                policy,
                &Redundancy::NONE,
                &config.run(),
                out,
            )
            .map(|()| (q, m, status))
            .map_err(|e| e.to_string());
            match &reference {
                None => reference = Some(got),
                Some(first) => compare(first, &got, &format!("{seeding:?} {config:?}")),
            }
        }
        let what = format!("plan {seeding:?} ({policy:?}, n {n}, {batch} x {points})");
        let (q, m, status) = match reference.expect("a configuration") {
            Err(e) => {
                assert!(may_fail, "{what}: failed on good input: {e}");
                continue;
            }
            Ok(out) => {
                assert!(!must_fail, "{what}: accepted bad input");
                out
            }
        };
        for row in 0..rows {
            let here = format!("{what}, point {row}");
            let qrow = &q[row * n..(row + 1) * n];
            check_point(
                &here,
                &model,
                qrow,
                m[row],
                target_of(row),
                status[row],
                reach[row],
                policy,
            );
        }
        match seeding {
            Seeding::Initial => {
                // The same bits as a batch of the same seeds and targets.
                let seeds: Vec<f64> = (0..rows).flat_map(|row| seed_of(row).to_vec()).collect();
                let targets: Vec<f64> = (0..rows).flat_map(target_of).collect();
                let (mut bq, mut bs) = (vec![0.0; rows * n], vec![0u8; rows]);
                let solved = solve_batch_into(
                    &chain,
                    ArrayRef::new(&seeds, &[rows, n]),
                    ArrayRef::new(&targets, &[rows, 2]),
                    policy,
                    &Redundancy::NONE,
                    &configs()[0].run(),
                    &mut bq,
                    &mut bs,
                );
                if solved.is_ok() {
                    assert_eq!(bs, status, "{what}: statuses differ from solve_batch_into");
                    assert!(
                        same_bits(&bq, &q),
                        "{what}: angles differ from solve_batch_into at {:?}",
                        first_difference(&bq, &q)
                    );
                }
                initial_q = Some(q.clone());
            }
            // Not fuzzed here (see the seedings this target draws): the graph planner's own
            // properties are checked by tests/test_avoid.py and tests/test_transitions.py.
            Seeding::Graph => {}
            Seeding::Previous => {
                if let Some(initial) = &initial_q {
                    for b in (0..batch).filter(|_| points > 0) {
                        let first = b * points * n..(b * points + 1) * n;
                        assert!(
                            same_bits(&initial[first.clone()], &q[first]),
                            "{what}: point 0 of path {b} differs from the initial seeding"
                        );
                    }
                }
            }
        }
        // The pose functions on the plan's own finite rows.
        let finite: Vec<f64> = (0..rows)
            .filter(|&row| status[row] != 2)
            .flat_map(|row| q[row * n..(row + 1) * n].to_vec())
            .collect();
        let count = finite.len() / n;
        if count > 0 {
            let ms = poses(&chain, &model, &finite, &[count, n], &what);
            // The plan's manipulability (from the sweep's own joint points) against that of
            // its angles: both near the model's det(J J^T).
            let plan_m: Vec<f64> = (0..rows)
                .filter(|&r| status[r] != 2)
                .map(|r| m[r])
                .collect();
            for (j, (&a, &b)) in plan_m.iter().zip(&ms).enumerate() {
                let pose = &finite[j * n..(j + 1) * n];
                let (det, f, area) = model.manipulability(pose, false);
                // The sweep's points and the forward kinematics of its rounded angles differ
                // by the contract at most.
                let dc = model.kernel_column_error() + 2.0 * model.tol;
                let tolerance = model.manipulability_tolerance(f, area, dc);
                for (which, v) in [("plan", a), ("manipulability_into", b)] {
                    check_manipulability(
                        &format!("{what}, {which} of solved pose {j}"),
                        &model,
                        v,
                        det,
                        f,
                        tolerance,
                    );
                }
            }
        }
    }

    // Arbitrary poses, sometimes with a non-finite angle or a wrong shape.
    let count = r.below((WORK / n).clamp(1, 40) + 1);
    let mut q: Vec<f64> = (0..count).flat_map(|_| seed(&mut r, n)).collect();
    let shape: Vec<usize> = match r.byte() % 4 {
        0 if count == 1 => vec![n],
        1 if count.is_multiple_of(2) => vec![2, count / 2, n],
        _ => vec![count, n],
    };
    if r.byte().is_multiple_of(16) && !q.is_empty() {
        let at = r.below(q.len());
        q[at] = non_finite(&mut r);
    }
    let _ = poses(&chain, &model, &q, &shape, "poses");
    if r.byte().is_multiple_of(32) {
        // A wrong last axis: refused.
        let wrong = [q.len() / (n + 1), n + 1];
        let data = &q[..wrong[0] * wrong[1]];
        let mut out = vec![0.0; wrong[0]];
        let run = configs()[0].run();
        assert!(
            manipulability_into(
                &chain,
                ArrayRef::new(data, &wrong),
                Wrt::Link,
                &run,
                &mut out
            )
            .is_err(),
            "a (.., n + 1) pose array was accepted"
        );
    }
}

/// Points of one path: independent targets, a segment, a circle about the base, or a walk from
/// the start pose's end effector.
fn path(r: &mut Reader, model: &Model, start: Option<[f64; 2]>, points: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(2 * points);
    match r.byte() % 4 {
        0 => {
            for _ in 0..points {
                out.extend(target(r, model, start));
            }
        }
        1 => {
            let (a, b) = (target(r, model, start), target(r, model, start));
            for m in 0..points {
                let s = m as f64 / (points.max(2) - 1) as f64;
                out.extend([a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])]);
            }
        }
        2 => {
            let radius = model.outer * r.range(0.0, 1.2);
            for m in 0..points {
                let angle = 2.0 * PI * m as f64 / points.max(1) as f64;
                out.extend([
                    model.up(radius * angle.cos()),
                    model.up(radius * angle.sin()),
                ]);
            }
        }
        _ => {
            let mut p = start.unwrap_or([model.outer / 2.0, 0.0]);
            let step = model.outer * 10f64.powf(-6.0 * r.unit());
            for _ in 0..points {
                out.extend([model.up(p[0]), model.up(p[1])]);
                let angle = r.range(-PI, PI);
                p = [p[0] + step * angle.cos(), p[1] + step * angle.sin()];
            }
        }
    }
    out
}

/// Checks one planned point.
#[allow(clippy::too_many_arguments)]
fn check_point(
    what: &str,
    model: &Model,
    q: &[f64],
    m: f64,
    t: [f64; 2],
    status: u8,
    reach: Reach,
    policy: Unreachable,
) {
    crate::check_status(what, model, t, status, reach, policy);
    if status == 2 {
        assert!(
            q.iter().all(|v| v.is_nan()) && m.is_nan(),
            "{what}: status 2 not NaN"
        );
        return;
    }
    check_angles(what, q);
    check_end_effector(what, model, q, t, status);
    let scaled = ldexp(ldexp(m, -model.k), -model.k);
    // An area overflows only if sum l^2 / 2 does.
    let bounded = if m.is_finite() {
        scaled <= model.max_link_m * (1.0 + 1e-12) + model.tiny
    } else {
        !area_representable(model, model.max_link_m)
    };
    assert!(
        m >= 0.0 && bounded,
        "{what}: manipulability {m:e} outside [0, sum l^2 / 2]"
    );
}

/// Whether an area up to `bound` (scaled units) is a finite double in user units.
fn area_representable(model: &Model, bound: f64) -> bool {
    ldexp(ldexp(bound, model.k), model.k).is_finite()
}

/// Checks a kernel manipulability `m` (user units) against the model's `det` (scaled).
fn check_manipulability(what: &str, model: &Model, m: f64, det: f64, f: f64, tolerance: f64) {
    assert!(m >= 0.0, "{what}: manipulability {m:e} is not >= 0");
    if area_representable(model, f / 2.0) {
        assert!(
            m.is_finite(),
            "{what}: manipulability {m:e} of a finite pose"
        );
    }
    if !m.is_finite() {
        return;
    }
    let scaled = ldexp(ldexp(m, -model.k), -model.k);
    // An area in user units may have underflowed: its granularity, scaled.
    let granule = ldexp(ldexp(crate::TINY, -model.k), -model.k);
    assert!(
        scaled <= f / 2.0 * (1.0 + 1e-12) + granule,
        "{what}: manipulability {m:e} above ||J||_F^2 / 2"
    );
    let root = det.max(0.0).sqrt();
    let off = (scaled * scaled - det).abs();
    let allowed = tolerance + (2.0 * root + granule) * granule;
    assert!(
        off <= allowed,
        "{what}: manipulability {m:e} (scaled {scaled:e}), the model's sqrt(det) {root:e} \
         (scaled): m^2 off by {off:e}, allowed {allowed:e}"
    );
}

/// Runs the pose functions on poses `q` of shape `shape` (last axis `n`) every way, checks
/// them, and returns the link-angle manipulability.
fn poses(chain: &Chain, model: &Model, q: &[f64], shape: &[usize], what: &str) -> Vec<f64> {
    let n = model.n;
    let count = q.len() / n;
    let bad = !q.iter().all(|v| v.is_finite());
    let array = ArrayRef::new(q, shape);
    let width = 2 * (n + 1);
    let mut link_m = Vec::new();
    for wrt in [Wrt::Link, Wrt::Joint] {
        let mut first: Option<Result<Vec<f64>, String>> = None;
        for config in configs() {
            let mut out = vec![-1.0; count];
            let got = manipulability_into(chain, array, wrt, &config.run(), &mut out)
                .map(|()| out)
                .map_err(|e| e.to_string());
            match &first {
                None => first = Some(got),
                Some(f) => same_outcome(
                    f,
                    &got,
                    &format!("{what}: manipulability {wrt:?} {config:?}"),
                ),
            }
        }
        let ms = match first.expect("a configuration") {
            Err(e) => {
                assert!(bad, "{what}: manipulability failed on finite poses: {e}");
                continue;
            }
            Ok(ms) => {
                assert!(!bad, "{what}: manipulability accepted a non-finite angle");
                ms
            }
        };
        for (j, &m) in ms.iter().enumerate() {
            let pose = &q[j * n..(j + 1) * n];
            let (det, f, area) = model.manipulability(pose, wrt == Wrt::Joint);
            let tolerance = model.manipulability_tolerance(f, area, model.kernel_column_error());
            check_manipulability(
                &format!("{what}: pose {j} {wrt:?}"),
                model,
                m,
                det,
                f,
                tolerance,
            );
        }
        if wrt == Wrt::Link {
            link_m = ms;
        }
    }
    let mut first: Option<Result<Vec<f64>, String>> = None;
    for config in configs() {
        let mut out = vec![-1.0; count * width];
        let got = forward_kinematics_into(chain, array, &config.run(), &mut out)
            .map(|()| out)
            .map_err(|e| e.to_string());
        match &first {
            None => first = Some(got),
            Some(f) => same_outcome(f, &got, &format!("{what}: forward kinematics {config:?}")),
        }
    }
    match first.expect("a configuration") {
        Err(e) => assert!(
            bad,
            "{what}: forward kinematics failed on finite poses: {e}"
        ),
        Ok(points) => {
            assert!(
                !bad,
                "{what}: forward kinematics accepted a non-finite angle"
            );
            for j in 0..count {
                let pose = &q[j * n..(j + 1) * n];
                let got = &points[j * width..(j + 1) * width];
                let one: Vec<f64> = joint_points(chain, pose)
                    .iter()
                    .flat_map(|p| [p.x * chain.scale(), p.y * chain.scale()])
                    .collect();
                assert!(
                    same_bits(got, &one),
                    "{what}: pose {j}: forward_kinematics_into differs from joint_points at {:?}",
                    first_difference(got, &one)
                );
                assert!(
                    got[0] == 0.0 && got[1] == 0.0,
                    "{what}: pose {j}: base not at 0"
                );
                let mine = model.fk(pose);
                for (k, p) in mine.iter().enumerate() {
                    let kx = model.down(got[2 * k]);
                    let ky = model.down(got[2 * k + 1]);
                    let off = (kx - p[0]).hypot(ky - p[1]);
                    let allowed = model.kernel_fk_bound(k) + model.fk_bound(k);
                    assert!(
                        off <= allowed,
                        "{what}: pose {j}, joint {k}: ({:e}, {:e}) is {:e} x reach from the \
                         model's, allowed {:e}",
                        got[2 * k],
                        got[2 * k + 1],
                        off / model.outer,
                        allowed / model.outer
                    );
                }
            }
        }
    }
    link_m
}

/// Bitwise the same result, or the same error.
fn same_outcome(a: &Result<Vec<f64>, String>, b: &Result<Vec<f64>, String>, what: &str) {
    match (a, b) {
        (Ok(x), Ok(y)) => assert!(
            same_bits(x, y),
            "{what}: differs from the first path at {:?}",
            first_difference(x, y)
        ),
        (Err(x), Err(y)) => assert_eq!(x, y, "{what}: a different error"),
        _ => panic!("{what}: one configuration failed and another did not"),
    }
}

/// Checks that `got` equals `first` bit for bit (or fails the same way).
fn compare(first: &Planned, got: &Planned, config: &str) {
    match (first, got) {
        (Err(a), Err(b)) => assert_eq!(a, b, "{config}: a different error"),
        (Ok((qa, ma, sa)), Ok((qb, mb, sb))) => {
            assert_eq!(sa, sb, "{config}: statuses differ from the first path");
            assert!(
                same_bits(qa, qb),
                "{config}: link angles differ from the first path at {:?}",
                first_difference(qa, qb)
            );
            assert!(
                same_bits(ma, mb),
                "{config}: manipulability differs from the first path at {:?}",
                first_difference(ma, mb)
            );
        }
        _ => panic!("{config}: one configuration failed and another did not"),
    }
}
