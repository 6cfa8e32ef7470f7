//! Rigid-body quantities of a set of atoms: the angular velocity that carries a given angular
//! momentum, `omega = I^-1 L` (LAMMPS `Group::omega` semantics). A regular inertia tensor is
//! inverted by cofactors; a (nearly) singular one, as for two atoms or a collinear group, is
//! diagonalised and its zero principal moments dropped, so the rotation about the other axes
//! is still removed.

#![allow(clippy::needless_range_loop)]

use crate::engine::system::atoms::{Atoms, V3};
use crate::engine::system::vec3::cross;

/// Angular momentum L = Σ m r×v and inertia tensor I = Σ m (r² δ − r r) about `xcm` of the
/// atoms `idx` at positions `xs` (unwrapped, in the order of `idx`), summed in that order.
pub fn angmom_inertia(atoms: &Atoms, idx: &[usize], xs: &[V3], xcm: V3) -> (V3, [[f64; 3]; 3]) {
    let mut l = [0.0; 3];
    let mut inertia = [[0.0; 3]; 3];
    for (k, &i) in idx.iter().enumerate() {
        let m = atoms.mass_of(i);
        let r = [xs[k][0] - xcm[0], xs[k][1] - xcm[1], xs[k][2] - xcm[2]];
        let c = cross(r, atoms.v[i]);
        for d in 0..3 {
            l[d] += m * c[d];
        }
        inertia[0][0] += m * (r[1] * r[1] + r[2] * r[2]);
        inertia[1][1] += m * (r[0] * r[0] + r[2] * r[2]);
        inertia[2][2] += m * (r[0] * r[0] + r[1] * r[1]);
        inertia[0][1] -= m * r[0] * r[1];
        inertia[1][2] -= m * r[1] * r[2];
        inertia[0][2] -= m * r[0] * r[2];
    }
    inertia[1][0] = inertia[0][1];
    inertia[2][1] = inertia[1][2];
    inertia[2][0] = inertia[0][2];
    (l, inertia)
}

/// v −= ω × r for the atoms `idx` at `xs` (r about `xcm`): the rigid rotation removed.
pub fn remove_rotation(v: &mut [V3], idx: &[usize], xs: &[V3], xcm: V3, w: V3) {
    for (k, &i) in idx.iter().enumerate() {
        let r = [xs[k][0] - xcm[0], xs[k][1] - xcm[1], xs[k][2] - xcm[2]];
        let c = cross(w, r);
        for d in 0..3 {
            v[i][d] -= c[d];
        }
    }
}

/// Below this determinant the tensor counts as singular, and principal moments below this
/// fraction of the largest count as zero (LAMMPS group.cpp `EPSILON`).
const EPSILON: f64 = 1.0e-6;

/// Angular velocity for angular momentum `l` and inertia tensor `inertia` (both space frame).
pub fn omega(inertia: [[f64; 3]; 3], l: V3) -> V3 {
    let i3 = inertia;
    let det = i3[0][0] * i3[1][1] * i3[2][2]
        + i3[0][1] * i3[1][2] * i3[2][0]
        + i3[0][2] * i3[1][0] * i3[2][1]
        - i3[0][0] * i3[1][2] * i3[2][1]
        - i3[0][1] * i3[1][0] * i3[2][2]
        - i3[2][0] * i3[1][1] * i3[0][2];
    if det > EPSILON {
        // exact zeroing of L by the velocity command: invert by cofactors
        let mut inv = [
            [
                i3[1][1] * i3[2][2] - i3[1][2] * i3[2][1],
                -(i3[0][1] * i3[2][2] - i3[0][2] * i3[2][1]),
                i3[0][1] * i3[1][2] - i3[0][2] * i3[1][1],
            ],
            [
                -(i3[1][0] * i3[2][2] - i3[1][2] * i3[2][0]),
                i3[0][0] * i3[2][2] - i3[0][2] * i3[2][0],
                -(i3[0][0] * i3[1][2] - i3[0][2] * i3[1][0]),
            ],
            [
                i3[1][0] * i3[2][1] - i3[1][1] * i3[2][0],
                -(i3[0][0] * i3[2][1] - i3[0][1] * i3[2][0]),
                i3[0][0] * i3[1][1] - i3[0][1] * i3[1][0],
            ],
        ];
        for row in inv.iter_mut() {
            for v in row.iter_mut() {
                *v /= det;
            }
        }
        return [
            inv[0][0] * l[0] + inv[0][1] * l[1] + inv[0][2] * l[2],
            inv[1][0] * l[0] + inv[1][1] * l[1] + inv[1][2] * l[2],
            inv[2][0] * l[0] + inv[2][1] * l[1] + inv[2][2] * l[2],
        ];
    }
    // singular: w = sum over principal axes e_k with a non-zero moment of (L.e_k / I_k) e_k
    let (mut idiag, axes) = eigen_sym3(inertia);
    let max = idiag[0].max(idiag[1]).max(idiag[2]);
    for v in idiag.iter_mut() {
        if *v < EPSILON * max {
            *v = 0.0;
        }
    }
    let mut w = [0.0; 3];
    for k in 0..3 {
        if idiag[k] == 0.0 {
            continue;
        }
        let e = axes[k];
        let wk = (l[0] * e[0] + l[1] * e[1] + l[2] * e[2]) / idiag[k];
        for d in 0..3 {
            w[d] += wk * e[d];
        }
    }
    w
}

/// Eigenvalues and unit eigenvectors (`axes[k]` belongs to `values[k]`) of a symmetric 3x3
/// matrix, by cyclic Jacobi rotations: each rotation zeroes one off-diagonal pair, and a few
/// sweeps bring the rest to round-off for any symmetric input.
pub fn eigen_sym3(m: [[f64; 3]; 3]) -> (V3, [V3; 3]) {
    let mut a = m;
    // columns of v are the eigenvectors
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _sweep in 0..50 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let diag = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if off == 0.0 || off <= f64::EPSILON * f64::EPSILON * diag {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            // rotation angle that zeroes a[p][q]: tan(phi) = t, the smaller root
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = if theta.abs() > 1.0e150 {
                0.5 / theta
            } else {
                theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
            };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // A <- J^T A J with J the identity but J[p][p] = J[q][q] = c, J[p][q] = s,
            // J[q][p] = -s
            for r in 0..3 {
                let (arp, arq) = (a[r][p], a[r][q]);
                a[r][p] = c * arp - s * arq;
                a[r][q] = s * arp + c * arq;
            }
            for r in 0..3 {
                let (apr, aqr) = (a[p][r], a[q][r]);
                a[p][r] = c * apr - s * aqr;
                a[q][r] = s * apr + c * aqr;
            }
            a[p][q] = 0.0;
            a[q][p] = 0.0;
            for row in v.iter_mut() {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let axes = [
        [v[0][0], v[1][0], v[2][0]],
        [v[0][1], v[1][1], v[2][1]],
        [v[0][2], v[1][2], v[2][2]],
    ];
    ([a[0][0], a[1][1], a[2][2]], axes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mul(m: [[f64; 3]; 3], x: V3) -> V3 {
        [0, 1, 2].map(|r| m[r][0] * x[0] + m[r][1] * x[1] + m[r][2] * x[2])
    }

    #[test]
    fn eigen_reconstructs_the_matrix() {
        let m = [[2.0, -1.0, 0.5], [-1.0, 3.0, 0.25], [0.5, 0.25, 1.0]];
        let (vals, axes) = eigen_sym3(m);
        for k in 0..3 {
            let mv = mul(m, axes[k]);
            for d in 0..3 {
                assert!((mv[d] - vals[k] * axes[k][d]).abs() < 1e-13, "{k} {d}");
            }
        }
        let tr: f64 = vals.iter().sum();
        assert!((tr - 6.0).abs() < 1e-13);
    }

    #[test]
    fn two_atoms_about_their_axis() {
        // two unit masses at x = -0.5 and +0.5 about their centre: I = diag(0, 0.5, 0.5)
        let inertia = [[0.0, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 0.5]];
        let w = omega(inertia, [0.3, 0.2, -0.1]);
        // the moment about the bond axis is zero: that component of L is dropped
        assert_eq!(w[0], 0.0);
        assert!((w[1] - 0.4).abs() < 1e-15 && (w[2] + 0.2).abs() < 1e-15);
    }
}
