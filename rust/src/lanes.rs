//! Lanes: `W` rows advanced together, one `f64` each, written as fixed-size arrays.
//!
//! Why by hand: every operation is a loop over `W` lanes that the compiler turns into one vector
//! instruction once the kernel is compiled for AVX-512 (`W = 8`) or AVX2 (`W = 4`) by
//! [`crate::dispatch`]; the same source with `W = 1` is the single-target solve. Only exactly
//! rounded IEEE operations are used (`+ - * /`, `sqrt`, comparisons, selects), never a fused
//! multiply-add or a min/max whose NaN rules differ between instruction sets, so a row's bits do
//! not depend on the lane width or the CPU.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// `W` doubles, one per row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct F<const W: usize>(pub [f64; W]);

/// `W` lane masks: all ones (true) or all zeros (false) per lane.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct M<const W: usize>(pub [u64; W]);

/// `f` of each lane: a plain loop over a fixed-size array, which the compiler turns into vector
/// instructions (`std::array::from_fn` and `map` go through iterator adapters that it does not
/// always see through).
#[inline(always)]
fn each<const W: usize, T: Copy, R: Copy + Default>(a: [T; W], f: impl Fn(T) -> R) -> [R; W] {
    let mut out = [R::default(); W];
    for i in 0..W {
        out[i] = f(a[i]);
    }
    out
}

/// `f` of each pair of lanes (see [`each`]).
#[inline(always)]
fn pairs<const W: usize, T: Copy, U: Copy, R: Copy + Default>(
    a: [T; W],
    b: [U; W],
    f: impl Fn(T, U) -> R,
) -> [R; W] {
    let mut out = [R::default(); W];
    for i in 0..W {
        out[i] = f(a[i], b[i]);
    }
    out
}

/// Lane `i` is `f(i)` (see [`each`]).
#[inline(always)]
fn indexed<const W: usize, R: Copy + Default>(mut f: impl FnMut(usize) -> R) -> [R; W] {
    let mut out = [R::default(); W];
    for (i, slot) in out.iter_mut().enumerate() {
        *slot = f(i);
    }
    out
}

macro_rules! lanewise {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<const W: usize> $trait for F<W> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                F(pairs(self.0, other.0, |a, b| a $op b))
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl<const W: usize> Neg for F<W> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        F(each(self.0, |x| -x))
    }
}

impl<const W: usize> Mul<f64> for F<W> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, k: f64) -> Self {
        self * F::splat(k)
    }
}

/// A mask lane from a comparison.
#[inline(always)]
fn lane(condition: bool) -> u64 {
    (condition as u64).wrapping_neg()
}

impl<const W: usize> F<W> {
    /// Every lane `x`.
    #[inline(always)]
    pub fn splat(x: f64) -> Self {
        F([x; W])
    }

    /// Lane `i` is `f(i)`.
    #[inline(always)]
    pub fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        F(indexed(f))
    }

    /// Square root, exactly rounded.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        F(each(self.0, f64::sqrt))
    }

    /// `|x|` (clears the sign bit).
    #[inline(always)]
    pub fn abs(self) -> Self {
        self.bits_map(|b| b & !SIGN)
    }

    /// `|self|` with the sign of `sign`.
    #[inline(always)]
    pub fn copysign(self, sign: Self) -> Self {
        F(pairs(self.0, sign.0, |x, s| {
            f64::from_bits((x.to_bits() & !SIGN) | (s.to_bits() & SIGN))
        }))
    }

    /// Applies `f` to each lane's bits.
    #[inline(always)]
    pub fn bits_map(self, f: impl Fn(u64) -> u64) -> Self {
        F(each(self.0, |x| f64::from_bits(f(x.to_bits()))))
    }

    /// The mask of lanes where `f(bits)` holds.
    #[inline(always)]
    pub fn bits_test(self, f: impl Fn(u64) -> bool) -> M<W> {
        M(each(self.0, |x| lane(f(x.to_bits()))))
    }

    /// `self < other` lane by lane.
    #[inline(always)]
    pub fn lt(self, other: Self) -> M<W> {
        M(pairs(self.0, other.0, |a, b| lane(a < b)))
    }

    /// `self <= other` lane by lane.
    #[inline(always)]
    pub fn le(self, other: Self) -> M<W> {
        M(pairs(self.0, other.0, |a, b| lane(a <= b)))
    }

    /// `self > other` lane by lane.
    #[inline(always)]
    pub fn gt(self, other: Self) -> M<W> {
        other.lt(self)
    }

    /// `self >= other` lane by lane.
    #[inline(always)]
    pub fn ge(self, other: Self) -> M<W> {
        other.le(self)
    }

    /// `self == other` lane by lane.
    #[inline(always)]
    pub fn eq(self, other: Self) -> M<W> {
        M(pairs(self.0, other.0, |a, b| lane(a == b)))
    }

    /// Lanes that are neither infinite nor NaN.
    #[inline(always)]
    pub fn finite(self) -> M<W> {
        self.bits_test(|b| b & EXPONENT != EXPONENT)
    }

    /// The larger lane value, for values known not to be NaN.
    #[inline(always)]
    pub fn max(self, other: Self) -> Self {
        self.lt(other).select(other, self)
    }

    /// The smaller lane value, for values known not to be NaN.
    #[inline(always)]
    pub fn min(self, other: Self) -> Self {
        other.lt(self).select(other, self)
    }
}

const SIGN: u64 = 1 << 63;
const EXPONENT: u64 = 0x7ff0_0000_0000_0000;

impl<const W: usize> M<W> {
    /// Every lane `value`.
    #[inline(always)]
    pub fn splat(value: bool) -> Self {
        M([lane(value); W])
    }

    /// Lane `i` is `f(i)`.
    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> bool) -> Self {
        M(indexed(|i| lane(f(i))))
    }

    /// `if_true` where the mask is set, `if_false` elsewhere.
    #[inline(always)]
    pub fn select(self, if_true: F<W>, if_false: F<W>) -> F<W> {
        let (t, f) = (if_true.0, if_false.0);
        let mut out = [0.0; W];
        for i in 0..W {
            let m = self.0[i];
            out[i] = f64::from_bits((t[i].to_bits() & m) | (f[i].to_bits() & !m));
        }
        F(out)
    }

    /// Whether any lane is set (the branch the kernel takes for rare cases).
    #[inline(always)]
    pub fn any(self) -> bool {
        self.0.iter().fold(0, |acc, m| acc | m) != 0
    }

    /// Whether every lane is set.
    #[inline(always)]
    pub fn all(self) -> bool {
        self.0.iter().fold(u64::MAX, |acc, m| acc & m) == u64::MAX
    }

    /// Whether lane `i` is set.
    #[inline(always)]
    pub fn get(self, i: usize) -> bool {
        self.0[i] != 0
    }
}

impl<const W: usize> BitAnd for M<W> {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, other: Self) -> Self {
        M(pairs(self.0, other.0, |a, b| a & b))
    }
}

impl<const W: usize> BitOr for M<W> {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, other: Self) -> Self {
        M(pairs(self.0, other.0, |a, b| a | b))
    }
}

impl<const W: usize> Not for M<W> {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        M(each(self.0, |m| !m))
    }
}

/// `W` points of the plane, one per row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct P<const W: usize> {
    pub x: F<W>,
    pub y: F<W>,
}

impl<const W: usize> P<W> {
    /// `(x, y)` lanes.
    #[inline(always)]
    pub fn new(x: F<W>, y: F<W>) -> Self {
        Self { x, y }
    }

    /// The origin in every lane.
    #[inline(always)]
    pub fn zero() -> Self {
        Self::new(F::splat(0.0), F::splat(0.0))
    }

    /// `|p|^2`.
    #[inline(always)]
    pub fn norm_squared(self) -> F<W> {
        self.x * self.x + self.y * self.y
    }

    /// `|p|`: `sqrt(x^2 + y^2)` has no cancellation, so it is as accurate as `hypot` for every
    /// length an arm scaled into `2^-300..2^300` can have, at a fraction of its cost.
    #[inline(always)]
    pub fn norm(self) -> F<W> {
        self.norm_squared().sqrt()
    }

    /// `self . other`.
    #[inline(always)]
    pub fn dot(self, other: Self) -> F<W> {
        self.x * other.x + self.y * other.y
    }

    /// `p` scaled by `k`, lane by lane.
    #[inline(always)]
    pub fn scale(self, k: F<W>) -> Self {
        Self::new(self.x * k, self.y * k)
    }

    /// `p` turned by +90 degrees: its left side.
    #[inline(always)]
    pub fn left(self) -> Self {
        Self::new(-self.y, self.x)
    }

    /// `if_true` where `mask` is set, `self` elsewhere.
    #[inline(always)]
    pub fn replace(self, mask: M<W>, if_true: Self) -> Self {
        Self::new(
            mask.select(if_true.x, self.x),
            mask.select(if_true.y, self.y),
        )
    }
}

impl<const W: usize> Add for P<W> {
    type Output = Self;
    #[inline(always)]
    fn add(self, other: Self) -> Self {
        Self::new(self.x + other.x, self.y + other.y)
    }
}

impl<const W: usize> Sub for P<W> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, other: Self) -> Self {
        Self::new(self.x - other.x, self.y - other.y)
    }
}
