//! SPH kernels exactly as LAMMPS evaluates them (same constants, same operation order).
//! Lucy: only wfd = (1/r)·dW/dr is used; the missing r is folded into x_ij.

use super::real::Real;

/// Lucy kernel derivative over r, for r² < h².
#[inline(always)]
pub fn lucy_wfd(h: f64, rsq: f64, dim3: bool) -> f64 {
    lucy_wfd_ih(h, 1.0 / h, rsq, dim3)
}

/// `lucy_wfd` with 1/h given (bit-identical: the division is the same, done once per type
/// pair). Generic over the lane type: one pair (`f64`) or four (`f64x4`), same bits per lane.
#[inline(always)]
pub fn lucy_wfd_ih<T: Real>(h: T, ih: T, rsq: T, dim3: bool) -> T {
    let ihsq = ih * ih;
    let w = h - rsq.sqrt();
    if dim3 {
        T::splat(-25.066903536973515383e0) * w * w * ihsq * ihsq * ihsq * ih
    } else {
        T::splat(-19.098593171027440292e0) * w * w * ihsq * ihsq * ihsq
    }
}

/// `lucy_wfd_ih` regrouped for the opt loops: the kernel's constant factor C·h⁻⁷ (3-D) or
/// C·h⁻⁶ (2-D) is formed apart from w = h − r, so only two products follow the square root
/// (the constant is loop-invariant where h is). Differs from `lucy_wfd_ih` by rounding only
/// (a few ulp).
#[inline(always)]
pub fn lucy_wfd_opt<T: Real>(h: T, ih: T, rsq: T, dim3: bool) -> T {
    let ihsq = ih * ih;
    let ih6 = ihsq * ihsq * ihsq;
    let c = if dim3 {
        T::splat(-25.066903536973515383e0) * (ih6 * ih)
    } else {
        T::splat(-19.098593171027440292e0) * ih6
    };
    let w = h - rsq.sqrt();
    (w * w) * c
}

/// Quadric kernel value (sph/rhosum), for r² < h².
#[inline(always)]
pub fn quadric_w(h: f64, rsq: f64, dim3: bool) -> f64 {
    let ih = 1.0 / h;
    quadric_w_ih(ih, ih * ih, rsq, dim3)
}

/// `quadric_w` with 1/h and 1/h² given (the same bits: LAMMPS forms them per pair from the
/// same h). Generic over the lane type, the same bits per lane.
#[inline(always)]
pub fn quadric_w_ih<T: Real>(ih: T, ihsq: T, rsq: T, dim3: bool) -> T {
    let mut wf = T::splat(1.0) - rsq * ihsq;
    wf = wf * wf;
    wf = wf * wf;
    if dim3 {
        T::splat(2.1541870227086614782e0) * wf * ihsq * ih
    } else {
        T::splat(1.5915494309189533576e0) * wf * ihsq
    }
}

/// Quadric kernel self contribution W(0, h).
#[inline]
pub fn quadric_self(h: f64, dim3: bool) -> f64 {
    if dim3 {
        2.1541870227086614782 / (h * h * h)
    } else {
        1.5915494309189533576e0 / (h * h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn lucy_integrates_to_one() {
        // ∫ W dV = 1 with W = C (1+3q)(1-q)^3; check dW/dr numerically against wfd·r
        let h = 0.7;
        for &dim3 in &[false, true] {
            let c = if dim3 {
                105.0 / (16.0 * std::f64::consts::PI * h * h * h)
            } else {
                5.0 / (std::f64::consts::PI * h * h)
            };
            let w = |r: f64| {
                let q = r / h;
                c * (1.0 + 3.0 * q) * (1.0 - q).powi(3)
            };
            let r = 0.3;
            let e = 1e-6;
            let dwdr = (w(r + e) - w(r - e)) / (2.0 * e);
            let wfd = lucy_wfd(h, r * r, dim3);
            assert!(
                (wfd * r - dwdr).abs() < 1e-6 * dwdr.abs(),
                "{dim3}: {} vs {dwdr}",
                wfd * r
            );
        }
    }
    #[test]
    fn quadric_self_matches_zero_distance() {
        for &d3 in &[false, true] {
            assert!((quadric_w(0.5, 0.0, d3) - quadric_self(0.5, d3)).abs() < 1e-12);
        }
    }
}
