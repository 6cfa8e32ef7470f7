//! The arithmetic a per-pair formula is written in, so that one formula serves every loop
//! strategy: the exact loop evaluates it on `f64` (one pair, LAMMPS's order), the opt loop on
//! `f64x4` (four neighbours of one atom at once). Every operation here is a lane-wise IEEE
//! operation (no fused multiply-add, no reciprocal approximation), so each lane of an `f64x4`
//! evaluation has exactly the bits of the `f64` evaluation of the same pair: the two engines
//! differ only in the order in which pair terms are summed.

use std::ops::{Add, Div, Mul, Neg, Sub};
pub use wide::f64x4;

pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    fn splat(v: f64) -> Self;
    fn sqrt(self) -> Self;
    /// `if self < 0 { then() } else { otherwise }`, lane by lane (a vector evaluates `then`
    /// for every lane and selects; a scalar only when it is taken: the same value).
    fn if_neg(self, then: impl FnOnce() -> Self, otherwise: Self) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn if_neg(self, then: impl FnOnce() -> Self, otherwise: Self) -> Self {
        if self < 0.0 {
            then()
        } else {
            otherwise
        }
    }
}

impl Real for f64x4 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        f64x4::splat(v)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64x4::sqrt(self)
    }
    #[inline(always)]
    fn if_neg(self, then: impl FnOnce() -> Self, otherwise: Self) -> Self {
        self.simd_lt(f64x4::splat(0.0)).select(then(), otherwise)
    }
}

/// The four lanes summed in a fixed order, ((l0 + l1) + (l2 + l3)): the same on every thread
/// count and every CPU, and what a GPU thread summing in the same pattern reproduces.
#[inline(always)]
pub fn hsum(v: f64x4) -> f64 {
    let a = v.to_array();
    (a[0] + a[1]) + (a[2] + a[3])
}

/// Four values gathered into lanes.
#[inline(always)]
pub fn lanes(a: f64, b: f64, c: f64, d: f64) -> f64x4 {
    f64x4::from([a, b, c, d])
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn lanes_round_like_scalars() {
        // each lane of a vector evaluation has the bits of the scalar evaluation
        let f = |a: f64, b: f64| -> f64 { (a * b - a / b) * (a + b).sqrt() };
        let g = |a: f64x4, b: f64x4| -> f64x4 { (a * b - a / b) * (a + b).sqrt() };
        let xs = [0.1, 1.0 / 3.0, 7.25e-3, 123.456];
        let ys = [0.7, 2.0 / 7.0, 1.1e5, 9.87e-4];
        let v = g(f64x4::from(xs), f64x4::from(ys)).to_array();
        for k in 0..4 {
            assert_eq!(v[k].to_bits(), f(xs[k], ys[k]).to_bits());
        }
        assert_eq!(hsum(f64x4::from([1.0, 2.0, 3.0, 4.0])), 10.0);
    }
}
