//! Capsule distances: parry2d-f64 against a hand-written segment test, as the optimiser's
//! loop asks them (8 links against 8 circles and the 15 non-neighbour link pairs).
use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::query::distance;
use parry2d_f64::shape::{Ball, Capsule};
use std::hint::black_box;
use std::time::Instant;

fn seg_point(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let (px, py) = (p[0] - a[0], p[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 { ((px * dx + py * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (px - t * dx).hypot(py - t * dy)
}
fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}
fn seg_seg(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> f64 {
    let (d1, d2, d3, d4) = (cross(c, d, a), cross(c, d, b), cross(a, b, c), cross(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return 0.0;
    }
    seg_point(a, b, c).min(seg_point(a, b, d)).min(seg_point(c, d, a)).min(seg_point(c, d, b))
}

fn main() {
    let n = 8;
    let mut seed = 12345u64;
    let mut rnd = || { seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407); (seed >> 11) as f64 / (1u64 << 53) as f64 };
    let poses: Vec<Vec<[f64; 2]>> = (0..1000).map(|_| {
        let mut p = vec![[0.0, 0.0]]; let mut a = 0.0f64;
        for _ in 0..n { a += rnd() * 6.28 - 3.14; let l = p.last().unwrap(); p.push([l[0] + a.cos(), l[1] + a.sin()]); }
        p }).collect();
    let circles: Vec<[f64; 3]> = (0..8).map(|_| [rnd() * 10.0 - 5.0, rnd() * 10.0 - 5.0, rnd() * 0.5 + 0.1]).collect();
    let r = 0.05;
    let reps = 200;
    // hand-written
    let t0 = Instant::now();
    let mut acc = 0.0;
    for _ in 0..reps { for p in &poses {
        let mut best = f64::INFINITY;
        for k in 0..n { for c in &circles { best = best.min(seg_point(p[k], p[k + 1], [c[0], c[1]]) - r - c[2]); } }
        for i in 0..n { for j in i + 2..n { best = best.min(seg_seg(p[i], p[i + 1], p[j], p[j + 1]) - 2.0 * r); } }
        acc += black_box(best);
    } }
    let hand = t0.elapsed().as_secs_f64() / (reps * poses.len()) as f64;
    // parry
    let id = Pose::IDENTITY;
    let balls: Vec<(Pose, Ball)> = circles.iter().map(|c| (Pose::from_translation(Vector::new(c[0], c[1])), Ball::new(c[2]))).collect();
    let t0 = Instant::now();
    let mut acc2 = 0.0;
    for _ in 0..reps { for p in &poses {
        let caps: Vec<Capsule> = (0..n).map(|k| Capsule::new(Vector::new(p[k][0], p[k][1]), Vector::new(p[k + 1][0], p[k + 1][1]), r)).collect();
        let mut best = f64::INFINITY;
        for cap in &caps { for (pose, ball) in &balls { best = best.min(distance(&id, cap, pose, ball).unwrap().distance); } }
        for i in 0..n { for j in i + 2..n { best = best.min(distance(&id, &caps[i], &id, &caps[j]).unwrap().distance); } }
        acc2 += black_box(best);
    } }
    let parry = t0.elapsed().as_secs_f64() / (reps * poses.len()) as f64;
    // parry clamps penetration to 0, so compare only the clear poses' sums loosely
    println!("per pose (8 links x 8 circles + 21 link pairs): hand {:.3} us, parry {:.3} us, ratio {:.1}x  (sums {acc:.3} {acc2:.3})", hand * 1e6, parry * 1e6, parry / hand);
}
