//! Shared parts of planarik's `cargo fuzz` targets: a byte reader that turns fuzz input into
//! arms, seeds, targets and paths, and an independent model of the arm (reach test, forward
//! kinematics with compensated summation, manipulability in double-double) that the targets
//! check the kernel against. Nothing here calls the kernel's own geometry: only the public API
//! is used, and only to be checked.
//!
//! Units: every check is done in "scaled units", the user's divided by a power of two `2^k`
//! that puts the total reach in `[1, 2)`. Dividing by a power of two is exact, so arms of
//! 1e-300 and 1e300 are checked with the same tolerances as an arm of 1.

#![forbid(unsafe_code)]

pub mod plan;
pub mod redundancy;
pub mod solve;

use planarik::{Run, SimdPath};
use std::f64::consts::PI;

/// The machine epsilon.
pub const EPS: f64 = f64::EPSILON;
/// The smallest subnormal: the granularity below which products lose relative precision.
pub const TINY: f64 = 5e-324;
/// The documented accuracy: end effector and link lengths to `1e-12 x R_n`, and the boundary
/// tolerance of the reach test.
pub const CONTRACT: f64 = 1e-12;

// ----------------------------------------------------------------------------------------------
// Reading the fuzz input
// ----------------------------------------------------------------------------------------------

/// Reads numbers off the fuzz input; an exhausted input reads as zeros, so every input (the
/// empty one too) is a valid case.
#[derive(Debug)]
pub struct Reader<'a> {
    data: &'a [u8],
}

impl<'a> Reader<'a> {
    /// A reader over `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Self { data }
    }

    /// The next byte (0 once exhausted).
    pub fn byte(&mut self) -> u8 {
        match self.data.split_first() {
            Some((&b, rest)) => {
                self.data = rest;
                b
            }
            None => 0,
        }
    }

    /// Two bytes, little-endian.
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.byte(), self.byte()])
    }

    /// Four bytes, little-endian.
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.byte(), self.byte(), self.byte(), self.byte()])
    }

    /// Eight bytes, little-endian.
    pub fn u64(&mut self) -> u64 {
        u64::from(self.u32()) | (u64::from(self.u32()) << 32)
    }

    /// A number in `0..n` (0 for `n <= 1`).
    pub fn below(&mut self, n: usize) -> usize {
        match n {
            0 | 1 => 0,
            2..=256 => usize::from(self.byte()) % n,
            257..=65_536 => usize::from(self.u16()) % n,
            _ => self.u32() as usize % n,
        }
    }

    /// A number in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        f64::from(self.u32()) / 4_294_967_296.0
    }

    /// A uniform number in `[a, b)`.
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }

    /// Any double, from its bits (NaN and infinities included).
    pub fn raw(&mut self) -> f64 {
        f64::from_bits(self.u64())
    }

    /// One of `choices`.
    pub fn pick<T: Copy>(&mut self, choices: &[T]) -> T {
        choices[self.below(choices.len())]
    }
}

// ----------------------------------------------------------------------------------------------
// Exact-ish arithmetic
// ----------------------------------------------------------------------------------------------

/// `2^e` for any `e` in `-2100..2100`, as two factors so that neither overflows.
pub fn pow2(e: i32) -> f64 {
    let half = e / 2;
    2f64.powi(half) * 2f64.powi(e - half)
}

/// `x * 2^e`, in two steps so that the intermediate neither overflows nor underflows early.
pub fn ldexp(x: f64, e: i32) -> f64 {
    let half = e / 2;
    x * 2f64.powi(half) * 2f64.powi(e - half)
}

/// The binary exponent of a positive finite `x`: `2^e <= x < 2^(e+1)`.
pub fn exponent(x: f64) -> i32 {
    let biased = ((x.to_bits() >> 52) & 0x7ff) as i32;
    if biased > 0 {
        biased - 1023
    } else {
        // Subnormal: the position of the highest set bit of the mantissa.
        let mantissa = x.to_bits() & ((1u64 << 52) - 1);
        -1074 + 63 - mantissa.leading_zeros() as i32
    }
}

/// Neumaier's compensated sum: the error does not grow with the number of terms.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sum {
    s: f64,
    c: f64,
}

impl Sum {
    /// Adds `x`.
    pub fn add(&mut self, x: f64) {
        let t = self.s + x;
        if self.s.abs() >= x.abs() {
            self.c += (self.s - t) + x;
        } else {
            self.c += (x - t) + self.s;
        }
        self.s = t;
    }

    /// The sum.
    pub fn value(self) -> f64 {
        self.s + self.c
    }
}

/// The sum of `values`, compensated.
pub fn sum(values: impl IntoIterator<Item = f64>) -> f64 {
    let mut s = Sum::default();
    for v in values {
        s.add(v);
    }
    s.value()
}

/// `a b - c d` with one rounding's worth of error (products split exactly by fused
/// multiply-add).
pub fn det2(a: f64, b: f64, c: f64, d: f64) -> f64 {
    let p = a * b;
    let ep = a.mul_add(b, -p);
    let q = c * d;
    let eq = c.mul_add(d, -q);
    (p - q) + (ep - eq)
}

// ----------------------------------------------------------------------------------------------
// The independent model of the arm
// ----------------------------------------------------------------------------------------------

/// What the reach test says of a target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reach {
    /// Inside the workspace (to the tolerance) and clear of its boundaries: status 0.
    Inside,
    /// Outside, and clear of the boundaries: status 1, 2 or an error, by policy.
    Outside,
    /// Within the band of a boundary where the kernel's own roundings of the reach decide:
    /// either outcome is accepted.
    Either,
}

/// The arm as the fuzz targets see it, in scaled units (user units / `2^k`).
#[derive(Debug, Clone)]
pub struct Model {
    /// The number of links.
    pub n: usize,
    /// The scale exponent: user = scaled `* 2^k`.
    pub k: i32,
    /// Link lengths, scaled.
    pub l: Vec<f64>,
    /// `R'_j = l_1 + ... + l_j`, compensated, `j = 0..=n`.
    pub prefix: Vec<f64>,
    /// `R'_n`, in `[1, 2)` up to rounding.
    pub outer: f64,
    /// `r'_n = max(0, 2 max l - R'_n)`.
    pub inner: f64,
    /// The boundary tolerance `1e-12 R'_n`.
    pub tol: f64,
    /// Half-width of the band around a boundary where either outcome is accepted:
    /// `(n + 16) eps R'_n`. The kernel sums the reach left to right (up to `(n - 1)` roundings
    /// of `R_n`), forms `2 l_max - R_n` and `R_n + 1e-12 R_n` (one rounding each) and measures
    /// `|t|` (two roundings); 16 more roundings cover those with room.
    pub band: f64,
    /// `sum l'^2 / 2`: the largest link-angle manipulability (scaled units).
    pub max_link_m: f64,
    /// The granularity of a user-unit result in scaled units: `2^-1074 / 2^k` (what underflow in
    /// user units can lose), for lengths; its square scale for areas uses `area_tiny`.
    pub tiny: f64,
}

impl Model {
    /// The model of an arm with valid lengths (finite, `> 0`, a finite total).
    pub fn new(lengths: &[f64]) -> Self {
        let n = lengths.len();
        let total = sum(lengths.iter().copied());
        let k = exponent(total);
        let l: Vec<f64> = lengths.iter().map(|&v| ldexp(v, -k)).collect();
        let mut prefix = vec![0.0; n + 1];
        let mut s = Sum::default();
        for (j, &v) in l.iter().enumerate() {
            s.add(v);
            prefix[j + 1] = s.value();
        }
        let outer = prefix[n];
        let longest = l.iter().copied().fold(0.0, f64::max);
        let inner = (2.0 * longest - outer).max(0.0);
        let max_link_m = sum(l.iter().map(|v| v * v)) / 2.0;
        Self {
            n,
            k,
            l,
            prefix,
            outer,
            inner,
            tol: CONTRACT * outer,
            band: (n as f64 + 16.0) * EPS * outer,
            max_link_m,
            tiny: ldexp(TINY, -k),
        }
    }

    /// A user-unit value in scaled units.
    pub fn down(&self, x: f64) -> f64 {
        ldexp(x, -self.k)
    }

    /// A scaled value in user units.
    pub fn up(&self, x: f64) -> f64 {
        ldexp(x, self.k)
    }

    /// `|t|` in scaled units of a user-unit target.
    pub fn distance(&self, t: [f64; 2]) -> f64 {
        let (x, y) = (self.down(t[0]), self.down(t[1]));
        if x.is_finite() && y.is_finite() {
            x.hypot(y)
        } else {
            f64::INFINITY
        }
    }

    /// The reach test of a user-unit target: `r_n - tol <= |t| <= R_n + tol`, with the band of
    /// [`Model::band`] around both boundaries. A non-finite target has no reach to speak of: it
    /// is an input error, which a caller checks on its own (`Either`, so nothing is expected).
    pub fn reach(&self, t: [f64; 2]) -> Reach {
        if !(t[0].is_finite() && t[1].is_finite()) {
            return Reach::Either;
        }
        let d = self.distance(t);
        let (outer, inner) = (self.outer + self.tol, self.inner - self.tol);
        let near_outer = (d - outer).abs() <= self.band;
        let near_inner = (d - inner).abs() <= self.band;
        if near_outer || near_inner {
            Reach::Either
        } else if d > outer || d < inner {
            Reach::Outside
        } else {
            Reach::Inside
        }
    }

    /// How far (scaled) a target is outside the annulus `[r_n, R_n]` (0 inside).
    pub fn excess(&self, t: [f64; 2]) -> f64 {
        let d = self.distance(t);
        (d - self.outer).max(self.inner - d).max(0.0)
    }

    /// Joint points (scaled) of link angles `q`, base first, with compensated sums and the
    /// platform's `sin`/`cos`.
    pub fn fk(&self, q: &[f64]) -> Vec<[f64; 2]> {
        let mut points = Vec::with_capacity(self.n + 1);
        let (mut x, mut y) = (Sum::default(), Sum::default());
        points.push([0.0, 0.0]);
        for (&l, &a) in self.l.iter().zip(q) {
            let (s, c) = a.sin_cos();
            x.add(l * c);
            y.add(l * s);
            points.push([x.value(), y.value()]);
        }
        points
    }

    /// A bound on the error of [`Model::fk`]'s joint `j` (scaled): each term `l cos q` is off
    /// by at most about 2 roundings of `l` (libm's `cos` within 1 ulp, the product half an ulp),
    /// the compensated sum adds one rounding of the result, and each term may underflow.
    pub fn fk_bound(&self, j: usize) -> f64 {
        4.0 * EPS * self.prefix[j] + 2.0 * (j as f64 + 1.0) * TINY
    }

    /// A bound on the kernel's error in joint point `j` (scaled): its `sin_cos` is accurate to 2
    /// ulp and it sums the links left to right (a rounding of the running point per link).
    pub fn kernel_fk_bound(&self, j: usize) -> f64 {
        4.0 * (j as f64 + 8.0) * EPS * self.prefix[j] + 4.0 * (j as f64 + 1.0) * self.tiny
    }

    /// Manipulability of link angles `q` as `(det, F, A)` in scaled units: `det = det(J J^T)`
    /// (double-double), `F = ||J||_F^2`, `A = sum |column|` (for error bounds).
    pub fn manipulability(&self, q: &[f64], joint: bool) -> (f64, f64, f64) {
        let points = self.fk(q);
        let end = points[self.n];
        let (mut xx, mut yy, mut xy, mut a) = (
            Sum::default(),
            Sum::default(),
            Sum::default(),
            Sum::default(),
        );
        for i in 0..self.n {
            let c = if joint {
                [end[0] - points[i][0], end[1] - points[i][1]]
            } else {
                let (s, cos) = q[i].sin_cos();
                [self.l[i] * cos, self.l[i] * s]
            };
            xx.add(c[0] * c[0]);
            yy.add(c[1] * c[1]);
            xy.add(c[0] * c[1]);
            a.add(c[0].hypot(c[1]));
        }
        let (xx, yy, xy) = (xx.value(), yy.value(), xy.value());
        (det2(xx, yy, xy, xy), xx + yy, a.value())
    }

    /// How far a kernel manipulability may be from the model's, in `m^2` (scaled units): the
    /// kernel's columns are off by up to `dc` each (its joint points carry the rounding of a
    /// sequential sum), which moves `det` by at most `2 F (2 A dc + n dc^2)`; its Gram-Schmidt
    /// evaluation adds about `(n + 2)` roundings of `F^2`.
    pub fn manipulability_tolerance(&self, f: f64, a: f64, dc: f64) -> f64 {
        let n = self.n as f64;
        2.0 * f * (2.0 * a * dc + n * dc * dc) * 4.0 + 32.0 * (n + 2.0) * EPS * f * f
    }

    /// The column error of the kernel's manipulability from its own forward kinematics.
    pub fn kernel_column_error(&self) -> f64 {
        2.0 * self.kernel_fk_bound(self.n)
    }
}

/// Whether `lengths` is a valid arm: at least two links, each finite and `> 0`, and a total
/// reach that does not overflow.
pub fn lengths_ok(lengths: &[f64]) -> bool {
    lengths.len() >= 2
        && lengths.iter().all(|v| v.is_finite() && *v > 0.0)
        && lengths.iter().sum::<f64>().is_finite()
}

/// What a constructor `made`, checked to accept exactly the `good` input: `None` for a refusal
/// (of bad input), which ends the fuzz input.
pub fn made_exactly_when<T, E: std::fmt::Display>(
    made: Result<T, E>,
    good: bool,
    what: &str,
) -> Option<T> {
    match made {
        Ok(value) => {
            assert!(good, "{what} accepted bad input");
            Some(value)
        }
        Err(e) => {
            assert!(!good, "{what} refused good input: {e}");
            None
        }
    }
}

/// The arm of an input, checked as `Chain::new` takes it, its independent model and its
/// lengths as shown in a failure's message; `None` for bad lengths (refused, as they must be).
pub fn arm_under_test(r: &mut Reader, max_n: usize) -> Option<(planarik::Chain, Model, String)> {
    let lengths = arm(r, max_n);
    let chain = chain_of(&lengths)?;
    Some((chain, Model::new(&lengths), show(&lengths)))
}

/// Checks that a row's plain status (0 solved, 1 clamped, 2 unreachable) fits the reach test
/// of its target `t`: 0 inside, the policy's status outside, either in the band.
pub fn check_status(
    what: &str,
    model: &Model,
    t: [f64; 2],
    status: u8,
    reach: Reach,
    policy: planarik::Unreachable,
) {
    assert!(
        status_fits(status, reach, policy),
        "{what}: status {status}, the reach test says {reach:?} (|t| = {:e}, annulus [{:e}, \
         {:e}] scaled, tolerance {:e}, band {:e}); target {t:?}",
        model.distance(t),
        model.inner,
        model.outer,
        model.tol,
        model.band
    );
}

/// Whether a row's plain status (0 solved, 1 clamped, 2 unreachable) fits the reach test:
/// 0 inside, the policy's status outside, either in the band.
pub fn status_fits(status: u8, reach: Reach, policy: planarik::Unreachable) -> bool {
    let outside = match policy {
        planarik::Unreachable::Raise => 0, // an unreachable row is an error: never checked
        planarik::Unreachable::Nan => 2,
        planarik::Unreachable::Clamp => 1,
    };
    match reach {
        Reach::Inside => status == 0,
        Reach::Outside => status == outside,
        Reach::Either => status == 0 || status == outside,
    }
}

/// The chain of `lengths`, which `Chain::new` must refuse exactly when they are bad.
pub fn chain_of(lengths: &[f64]) -> Option<planarik::Chain> {
    let what = format!("Chain::new with lengths {lengths:?}");
    made_exactly_when(planarik::Chain::new(lengths), lengths_ok(lengths), &what)
}

// ----------------------------------------------------------------------------------------------
// Generators
// ----------------------------------------------------------------------------------------------

/// The number of links: mostly 2..16, sometimes up to 300, sometimes up to 10,000, never more
/// than `max_n`.
pub fn links(r: &mut Reader, max_n: usize) -> usize {
    let kind = r.byte();
    let n = match kind {
        0..=169 => 2 + usize::from(kind % 15),
        170..=229 => 2 + r.below(299),
        230..=249 => 2 + r.below(9_999),
        250..=252 => 1, // too few links: refused
        253 => 0,
        _ => 10_000,
    };
    n.min(max_n)
}

/// An arm: `n` links whose lengths lie within `[M 1e-8, M]` for a largest length `M` between
/// `1e-292` and `1e300`, in one of several patterns; one in 16 is wild (bad lengths, which must
/// be refused, any ratio, subnormal to `DBL_MAX`). User units.
pub fn arm(r: &mut Reader, max_n: usize) -> Vec<f64> {
    let n = links(r, max_n);
    let style = r.byte();
    if style % 16 == 15 {
        // Wild: bad lengths (which must be refused), ratios far beyond 1e8 and lengths outside
        // 1e-300..1e300 (subnormal to DBL_MAX).
        let specials = [
            0.0,
            -0.0,
            -1.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1.0,
            1e-300,
            1e300,
            f64::MAX,
            f64::MAX / 4.0,
            f64::MIN_POSITIVE,
            TINY,
            1e-310,
            1e308,
        ];
        let lengths = (0..n)
            .map(|_| match r.byte() % 4 {
                0 => r.pick(&specials),
                1 => r.raw().abs(),
                2 => 10f64.powf(r.range(-323.0, 308.0)),
                _ => 1.0,
            })
            .collect();
        return lengths;
    }
    // The largest length: usually near 1, else anywhere in 1e-292..1e300.
    let top = if r.byte() < 128 {
        10f64.powf(r.range(-3.0, 3.0))
    } else {
        10f64.powf(r.range(-292.0, 300.0))
    }
    .min(1e300);
    let ratio = |r: &mut Reader| top * 10f64.powf(-8.0 * r.unit());
    let mut lengths = Vec::with_capacity(n);
    match style % 8 {
        // Ratios spread over 1e8.
        0 => (0..n).for_each(|_| lengths.push(ratio(r))),
        // A sensible arm: within a factor of 5.
        1 | 2 => (0..n).for_each(|_| lengths.push(top * r.range(0.2, 1.0))),
        // All equal.
        3 => lengths.resize(n, top),
        // One dominant link (a hole in the workspace), the others much shorter.
        4 => {
            let big = r.below(n.max(1));
            let scale = 10f64.powf(-8.0 * r.unit()) / n.max(1) as f64;
            for j in 0..n {
                lengths.push(if j == big {
                    top
                } else {
                    (top * scale * r.range(0.1, 1.0)).max(top * 1e-8)
                });
            }
        }
        // Link by link: the previous one again, the largest, the smallest, or anything.
        5 => {
            for j in 0..n {
                let v = match r.byte() % 5 {
                    0 if j > 0 => lengths[j - 1],
                    1 => top,
                    2 => top * 1e-8,
                    _ => ratio(r),
                };
                lengths.push(v);
            }
        }
        // Equal first links (the closure's concentric case), the rest anything.
        6 => {
            for j in 0..n {
                lengths.push(if j < 2 { top } else { ratio(r) });
            }
        }
        // The paper's arm, repeated and scaled.
        _ => {
            let paper = [4.0, 3.5, 3.0, 2.5, 2.0];
            (0..n).for_each(|j| lengths.push(top * paper[j % 5] / 4.0));
        }
    }
    lengths
}

/// Special angles: zeros, multiples of pi, the edge of the kernel's fast `sin_cos` (1e5), huge
/// and tiny values.
const ANGLES: [f64; 16] = [
    0.0,
    -0.0,
    PI,
    -PI,
    PI / 2.0,
    -PI / 2.0,
    2.0 * PI,
    1e5,
    -1e5,
    100_000.5,
    1e16,
    1e300,
    f64::MAX,
    -f64::MAX,
    TINY,
    1e-300,
];

/// A seed (link angles) of `n` finite entries, in one of several patterns.
pub fn seed(r: &mut Reader, n: usize) -> Vec<f64> {
    let style = r.byte() % 10;
    let a = r.range(-PI, PI);
    (0..n)
        .map(|j| match style {
            0 | 1 => r.range(-PI, PI),
            2 => 0.0,                                   // stretched along +x
            3 => a,                                     // stretched along a
            4 => a + if j % 2 == 0 { 0.0 } else { PI }, // folded
            5 => r.range(-1e6, 1e6),                    // beyond the fast sin_cos range too
            6 => match r.byte() % 3 {
                0 => r.pick(&ANGLES),
                _ => r.range(-PI, PI),
            },
            7 => a + 1e-3 * j as f64, // a gentle curve
            8 => {
                let v = r.raw();
                if v.is_finite() {
                    v
                } else {
                    0.0
                }
            }
            _ => r.range(-4.0 * PI, 4.0 * PI),
        })
        .collect()
}

/// A relative offset of a boundary: zero, a few ulps, the tolerance and a few ulps around it.
fn offset(r: &mut Reader) -> f64 {
    let ulps = f64::from(r.byte() % 64) * EPS;
    let sign = if r.byte() & 1 == 0 { 1.0 } else { -1.0 };
    sign * match r.byte() % 6 {
        0 => 0.0,
        1 => ulps,
        2 => CONTRACT + ulps,
        3 => CONTRACT - ulps,
        4 => CONTRACT * r.range(0.0, 3.0),
        _ => 4.0 * EPS + ulps,
    }
}

/// A finite-or-not user-unit target for `model`: inside, next to either boundary (exactly on
/// it, a few ulps off, at the tolerance), at the origin, tiny, far, huge, any double, or the
/// point `near` (a seed's end effector, scaled).
pub fn target(r: &mut Reader, model: &Model, near: Option<[f64; 2]>) -> [f64; 2] {
    let kind = r.byte() % 16;
    let direction = match r.byte() % 4 {
        0 => r.pick(&[[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]]),
        1 => [std::f64::consts::FRAC_1_SQRT_2; 2],
        _ => {
            let (s, c) = r.range(-PI, PI).sin_cos();
            [c, s]
        }
    };
    let (outer, inner) = (model.outer, model.inner);
    let radius = match kind {
        0..=4 => inner + (outer - inner) * r.unit(),
        5 | 6 => outer * (1.0 + offset(r)),
        7 | 8 => inner + outer * offset(r),
        9 => return r.pick(&[[0.0, 0.0], [-0.0, 0.0], [0.0, -0.0]]),
        10 => outer * 10f64.powf(-300.0 * r.unit()),
        11 => outer * 10f64.powf(10.0 * r.unit()),
        12 => return [r.raw(), r.raw()],
        13 => {
            let v = r.pick(&[f64::MAX, 1e300, 1e-300, f64::MIN_POSITIVE, TINY, 1.0]);
            return [v * direction[0], v * direction[1]];
        }
        14 => {
            if let Some(p) = near {
                let wiggle = outer * 10f64.powf(-16.0 * r.unit()) * f64::from(r.byte() % 3);
                return [
                    model.up(p[0] + wiggle * direction[0]),
                    model.up(p[1] + wiggle * direction[1]),
                ];
            }
            inner + (outer - inner) * r.unit()
        }
        _ => outer * r.range(0.0, 1.5),
    };
    [
        model.up(radius * direction[0]),
        model.up(radius * direction[1]),
    ]
}

/// A non-finite value.
pub fn non_finite(r: &mut Reader) -> f64 {
    r.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -f64::NAN])
}

/// One input in 16 gets a non-finite value at one entry of `first` (on an even byte, if it
/// has entries) or else of `second`.
pub fn spoil_one_in_16(r: &mut Reader, first: &mut [f64], second: &mut [f64]) {
    if r.byte().is_multiple_of(16) {
        let bad = non_finite(r);
        if r.byte().is_multiple_of(2) && !first.is_empty() {
            let at = r.below(first.len());
            first[at] = bad;
        } else if !second.is_empty() {
            let at = r.below(second.len());
            second[at] = bad;
        }
    }
}

/// Whether a call must fail, and whether it may: on bad input (a non-finite value) always;
/// under `Raise` when a target is (or may be, in the band) outside the workspace.
pub fn failure_expected(
    bad_input: bool,
    policy: planarik::Unreachable,
    reach: &[Reach],
) -> (bool, bool) {
    let raise = policy == planarik::Unreachable::Raise;
    let must = bad_input || (raise && reach.contains(&Reach::Outside));
    let may = must || (raise && reach.contains(&Reach::Either));
    (must, may)
}

// ----------------------------------------------------------------------------------------------
// Running a call every way the machine can
// ----------------------------------------------------------------------------------------------

/// A way to run a call: a SIMD path and a thread count.
#[derive(Debug, Clone, Copy)]
pub struct Config {
    /// The path (`None`: the default one).
    pub path: Option<SimdPath>,
    /// The threads (`None`: the default pool).
    pub threads: Option<usize>,
}

impl Config {
    /// The [`Run`] of this configuration.
    pub fn run(self) -> Run<'static> {
        Run {
            threads: self.threads,
            path: self.path,
            interrupted: &|| false,
        }
    }
}

/// Every SIMD path this CPU has at 1 thread, then the widest at 2 threads and the defaults; the
/// first is the reference the others must match bit for bit.
pub fn configs() -> Vec<Config> {
    let mut all: Vec<Config> = SimdPath::ALL
        .into_iter()
        .filter(|p| p.available())
        .map(|p| Config {
            path: Some(p),
            threads: Some(1),
        })
        .collect();
    all.push(Config {
        path: Some(SimdPath::best()),
        threads: Some(2),
    });
    all.push(Config {
        path: None,
        threads: None,
    });
    all
}

/// A slice for a message: every entry (round-trip precision) up to 12, else the first 12 and
/// the count.
pub fn show(v: &[f64]) -> String {
    if v.len() <= 12 {
        format!("{v:?}")
    } else {
        format!("{:?}... ({} entries)", &v[..12], v.len())
    }
}

/// Whether two float slices are equal bit for bit.
pub fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

/// The first index where two float slices differ in their bits.
pub fn first_difference(a: &[f64], b: &[f64]) -> Option<usize> {
    a.iter()
        .zip(b)
        .position(|(x, y)| x.to_bits() != y.to_bits())
}

/// Checks that the link angles of a solved or clamped row are finite and in `[-pi, pi]`.
pub fn check_angles(what: &str, q: &[f64]) {
    for (j, &a) in q.iter().enumerate() {
        assert!(
            a.is_finite() && a.abs() <= PI,
            "{what}: link angle {j} is {a:e}, not in [-pi, pi]"
        );
    }
}

/// Checks that joint points (user units, `(n + 1, 2)` flat) keep every link's length to
/// `1e-12 R_n`, plus `rounding` (scaled units) and what user units lose: an arm of subnormal
/// lengths rounds each coordinate to a multiple of the smallest subnormal. Returns the points,
/// scaled.
pub fn check_link_lengths(
    what: &str,
    model: &Model,
    points: &[f64],
    rounding: f64,
) -> Vec<[f64; 2]> {
    let p: Vec<[f64; 2]> = points
        .chunks_exact(2)
        .map(|xy| [model.down(xy[0]), model.down(xy[1])])
        .collect();
    let slack = model.tol + rounding + 4.0 * model.tiny;
    for k in 1..p.len() {
        let length = (p[k][0] - p[k - 1][0]).hypot(p[k][1] - p[k - 1][1]);
        let off = (length - model.l[k - 1]).abs();
        assert!(
            off <= slack,
            "{what}: link {k} has length {:e}, not {:e}: off by {:e} x reach",
            model.up(length),
            model.up(model.l[k - 1]),
            off / model.outer
        );
    }
    p
}

/// The point a solved (status 0) or clamped (status 1) row's end effector must be on, and how
/// far from it the end effector may be (scaled): the target itself, or its projection onto the
/// nearer workspace circle. `None`: only the distance from the base can be checked (a target at
/// the base, whose clamp direction comes from the seed). A target next to the base, however
/// close, has a direction, which the clamp must keep (the user's coordinates give it even where
/// the scaled ones underflow).
pub fn goal(model: &Model, t: [f64; 2], clamped: bool) -> (Option<[f64; 2]>, f64, f64) {
    let d = model.distance(t);
    // The kernel's own reach radii are off from the model's by up to `band`.
    let slack = model.tol + model.band;
    if !clamped {
        // Solved: on the target, to the contract plus however far outside it was (a target
        // within the tolerance outside is moved onto the boundary and solved there).
        let (x, y) = (model.down(t[0]), model.down(t[1]));
        return (Some([x, y]), model.excess(t) + slack, 0.0);
    }
    let radius = if d >= 0.5 * (model.outer + model.inner) {
        model.outer
    } else {
        model.inner
    };
    if d.is_nan() || (t[0] == 0.0 && t[1] == 0.0) {
        return (None, slack, radius);
    }
    // The direction from the user's coordinates (finite even where scaled ones overflow or
    // underflow), dividing by the larger coordinate first so that huge targets stay finite.
    let largest = t[0].abs().max(t[1].abs());
    let (ux, uy) = (t[0] / largest, t[1] / largest);
    let norm = ux.hypot(uy);
    (
        Some([radius * ux / norm, radius * uy / norm]),
        slack,
        radius,
    )
}

/// Checks the end effector of link angles `q` (the model's forward kinematics) against the
/// target `t`: on it for status 0, on its projection for status 1.
pub fn check_end_effector(what: &str, model: &Model, q: &[f64], t: [f64; 2], status: u8) {
    let ee = model.fk(q)[model.n];
    let bound = model.fk_bound(model.n) + 2.0 * EPS * model.outer;
    let (point, allowed, radius) = goal(model, t, status == 1);
    match point {
        Some(p) => {
            let miss = (ee[0] - p[0]).hypot(ee[1] - p[1]);
            assert!(
                miss <= allowed + bound,
                "{what}: status {status}, end effector {:?} misses {:?} by {:e} x reach \
                 (allowed {:e}); target {t:?}",
                [model.up(ee[0]), model.up(ee[1])],
                [model.up(p[0]), model.up(p[1])],
                miss / model.outer,
                (allowed + bound) / model.outer,
            );
        }
        None => {
            let miss = (ee[0].hypot(ee[1]) - radius).abs();
            assert!(
                miss <= allowed + bound,
                "{what}: status 1 at the base, end effector at {:e} from the base, the \
                 workspace circle at {:e} (scaled)",
                ee[0].hypot(ee[1]),
                radius
            );
        }
    }
}
