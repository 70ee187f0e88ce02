//! Newton onto the link measure's maximisers, from near planted ones on random arms.

use super::*;

/// Link angles of a pose of `lengths` where `S = sum_k l_k^2 e^(2 i q_k)` vanishes (a global
/// maximiser of the link measure): random angles for links 3.., and links 1 and 2 closing the
/// polygon of the `l_k^2 e^(2 i q_k)` as a triangle; `None` where no triangle closes it.
fn planted_maximiser(lengths: &[f64], random: &mut Numbers) -> Option<Vec<f64>> {
    let mut q: Vec<f64> = lengths.iter().map(|_| random.between(-PI, PI)).collect();
    let square = |k: usize| Vec2::new((2.0 * q[k]).cos(), (2.0 * q[k]).sin()) * lengths[k].powi(2);
    let others: Vec2 = (2..lengths.len()).map(square).sum();
    let (a, b, c) = (lengths[0].powi(2), lengths[1].powi(2), others.norm());
    if c >= a + b || c <= (a - b).abs() {
        return None;
    }
    // w1 + w2 = -others with |w1| = a, |w2| = b: w1 at the triangle's angle from -others.
    let towards = (-others.y).atan2(-others.x);
    let first = towards + ((a * a + c * c - b * b) / (2.0 * a * c)).acos();
    let w1 = Vec2::new(first.cos(), first.sin()) * a;
    let w2 = -others - w1;
    q[0] = 0.5 * first;
    q[1] = 0.5 * w2.y.atan2(w2.x);
    Some(q)
}

#[test]
fn newton_reaches_a_planted_link_maximiser_from_nearby_on_random_arms() {
    // The claim of `maximisers::reach`: Newton on "end effector on the target, S = 0" with the
    // derivatives of S converges from a nearby pose (here 0.05 rad per joint off a planted
    // maximiser, then swept onto its target) within its 12 steps. Its stop is a residual of
    // 1e-13 x reach; the final sweep moves the pose by rounding, so S is checked to 1e-12.
    let mut random = Numbers::new(61);
    let mut planted = 0;
    while planted < 150 {
        let n = 4 + (random.next() * 9.0) as usize;
        let lengths: Vec<f64> = (0..n).map(|_| random.between(0.5, 2.0)).collect();
        let Some(q) = planted_maximiser(&lengths, &mut random) else {
            continue;
        };
        planted += 1;
        let chain = Chain::new(&lengths).unwrap();
        let mut theta = vec![0.0; n];
        joint_angles(&q, &mut theta);
        let target = end_effector(&lengths, &theta);
        theta
            .iter_mut()
            .for_each(|t| *t += random.between(-0.05, 0.05));
        let p = problem(&chain, None, target);
        let mut scratch = Scratch::new(n);
        p.retract(&mut theta, &mut scratch);
        let mut maximisers = Maximisers::new(n);
        assert!(
            reach(&p, &mut scratch, &mut maximisers, &mut theta),
            "{lengths:?} {q:?}"
        );
        let mut found = vec![0.0; n];
        link_angles(&theta, &mut found);
        let s: Vec2 = found
            .iter()
            .zip(&lengths)
            .map(|(a, l)| Vec2::new((2.0 * a).cos(), (2.0 * a).sin()) * (l * l))
            .sum();
        let reach2 = chain.reach().powi(2);
        assert!(s.norm() <= 1e-12 * reach2, "S = {s:?}");
        let top: f64 = lengths.iter().map(|l| l * l).sum::<f64>() / 2.0;
        let m = manipulability(&scratch.points, Wrt::Link).0[0];
        assert!(m >= top * (1.0 - 1e-12), "{m} < {top}");
        assert!((end_effector(&lengths, &theta) - target).norm() <= 1e-12 * chain.reach());
    }
}
