//! `fix ID group rigid single|molecule|group N g1 g2 ... [force M x y z] [torque M x y z]
//! [reinit yes|no]` (spec §4.6): constrained rigid bodies integrated with velocity Verlet
//! and a Richardson quaternion update. Bodies are rebuilt at every `init` (reinit yes);
//! vest is never touched (the SPH fluid sees the paddle at rest, spec §4.4).

#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{hook, Fix, FixBase};
use super::common::{arg, base, base_methods, illegal, unwrapped, verlet_steps};
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::V3;
use crate::engine::system::vec3::{cross, dot};
use crate::engine::Sim;
use std::collections::HashMap;

type M3 = [[f64; 3]; 3];

#[derive(Debug, Clone, Default)]
struct Body {
    tags: Vec<i64>,
    mass: f64,
    xcm: V3,
    vcm: V3,
    fcm: V3,
    torque: V3,
    angmom: V3,
    omega: V3,
    inertia: V3,
    ex: V3,
    ey: V3,
    ez: V3,
    quat: [f64; 4],
    fflag: [f64; 3],
    tflag: [f64; 3],
    /// LAMMPS imagebody: the periodic image of the body's centre, as LAMMPS keeps it
    /// remapped into the box at each neighbour build (pre_neighbor). `xcm` itself is kept
    /// unwrapped here; LAMMPS's in-box centre is `xcm − img·L`.
    img: [i32; 3],
}

pub struct FixRigid {
    b: FixBase,
    bodies: Vec<Body>,
    /// body-frame displacement of each atom by tag: (body, displace)
    displace: HashMap<i64, (usize, V3)>,
    reinit: bool,
    built: bool,
    dtv: f64,
    dtf: f64,
    /// The constraint-force virial (LAMMPS Fix::virial): zeroed at initial_integrate, one
    /// half tallied there and one half in final_integrate; at setup twice set_v's half.
    /// Tallied on every step (on steps that tally a virial LAMMPS gives the same numbers,
    /// and nothing reads it on the others).
    virial: [f64; 6],
    /// Linear bodies (a zero principal moment) wholly in the group of the last `dof` count
    /// (LAMMPS nlinear: recounted by each temperature compute's dof, read by `init`).
    nlinear: std::cell::Cell<usize>,
    /// LAMMPS tfactor, mvv2e / (ndof boltz) with the active force and torque flags less
    /// `nlinear` as it stood at `init`: the scale of the scalar (the bodies' temperature).
    tfactor: f64,
}

/// `M` of force/torque: `*`, `n`, `lo*hi`, `*hi`, `lo*` (1-based) → 0-based range.
fn bounds(w: &str, n: usize) -> CmdResult<(usize, usize)> {
    let bad = || {
        CmdError::at(
            format!("Illegal fix rigid body index {w} (bodies 1-{n})"),
            w,
        )
    };
    let p = |s: &str, d: usize| -> CmdResult<usize> {
        if s.is_empty() {
            Ok(d)
        } else {
            s.parse::<usize>().map_err(|_| bad())
        }
    };
    let (lo, hi) = match w.split_once('*') {
        Some((a, b)) => (p(a, 1)?, p(b, n)?),
        None => {
            let k = p(w, 0)?;
            (k, k)
        }
    };
    if lo < 1 || hi > n || lo > hi {
        return Err(bad());
    }
    Ok((lo - 1, hi - 1))
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "rigid";
    if args.is_empty() {
        return Err(illegal(
            st,
            "expected: fix ID group rigid single|molecule|group N g1 ...",
            None,
        ));
    }
    let mut b = base(sim, id, group, st)?;
    b.virial_flag = true; // LAMMPS FixRigid: thermo_virial = 1
    let a = &sim.atoms;
    let mine: Vec<usize> = (0..a.nlocal)
        .filter(|&i| a.mask[i] & b.groupbit != 0)
        .collect();
    let mut i;
    let mut bodies: Vec<Vec<i64>> = Vec::new();
    match args[0].as_str() {
        "single" => {
            bodies.push(mine.iter().map(|&i| a.tag[i]).collect());
            i = 1;
        }
        "molecule" => {
            if !a.style.molecular {
                return Err(CmdError::at(
                    "Fix rigid molecule requires atom attribute molecule",
                    &args[0],
                ));
            }
            let mut ids: Vec<i64> = mine.iter().map(|&i| a.molecule[i]).collect();
            ids.sort_unstable();
            ids.dedup();
            for m in ids {
                bodies.push(
                    mine.iter()
                        .filter(|&&i| a.molecule[i] == m)
                        .map(|&i| a.tag[i])
                        .collect(),
                );
            }
            i = 1;
        }
        "group" => {
            let n = crate::engine::parse_usize(arg(args, 1, st, "number of groups")?)?;
            if n == 0 {
                return Err(CmdError::at("Illegal fix rigid group count", &args[1]));
            }
            for k in 0..n {
                let g = arg(args, 2 + k, st, "group ID")?;
                let bit = sim.find_group(g)?;
                bodies.push(
                    mine.iter()
                        .filter(|&&i| a.mask[i] & bit != 0)
                        .map(|&i| a.tag[i])
                        .collect(),
                );
            }
            i = 2 + n;
        }
        w => {
            return Err(CmdError::at(
                format!("Illegal fix rigid command: unknown body style {w}"),
                &args[0],
            )
            .hint("body styles: single, molecule, group N g1 g2 ..."))
        }
    }
    if bodies.is_empty() || bodies.iter().any(|b| b.is_empty()) {
        return Err(CmdError::new("One or zero atoms in rigid body"));
    }
    let dim2 = sim.domain.dimension == 2;
    let mut bs: Vec<Body> = bodies
        .into_iter()
        .map(|tags| Body {
            tags,
            fflag: [1.0; 3],
            tflag: [1.0; 3],
            ..Default::default()
        })
        .collect();
    let nb = bs.len();
    let mut reinit = true;
    let flag = |w: &String| -> CmdResult<f64> {
        match w.as_str() {
            "on" => Ok(1.0),
            "off" => Ok(0.0),
            _ => Err(CmdError::at(
                "Illegal fix rigid force/torque flag: use on or off",
                w,
            )),
        }
    };
    while i < args.len() {
        match args[i].as_str() {
            kw @ ("force" | "torque") => {
                let (lo, hi) = bounds(arg(args, i + 1, st, "body index")?, nb)?;
                let f = [
                    flag(arg(args, i + 2, st, "x flag")?)?,
                    flag(arg(args, i + 3, st, "y flag")?)?,
                    flag(arg(args, i + 4, st, "z flag")?)?,
                ];
                if dim2
                    && ((kw == "force" && f[2] != 0.0)
                        || (kw == "torque" && (f[0] != 0.0 || f[1] != 0.0)))
                {
                    return Err(CmdError::at(
                        format!("Fix rigid {kw} cannot be on for 2d simulation"),
                        &args[i],
                    ));
                }
                for b in &mut bs[lo..=hi] {
                    if kw == "force" {
                        b.fflag = f;
                    } else {
                        b.tflag = f;
                    }
                }
                i += 5;
            }
            "reinit" => {
                reinit = crate::engine::parse_bool(arg(args, i + 1, st, "reinit value")?)?;
                i += 2;
            }
            w => {
                return Err(
                    CmdError::at(format!("Illegal fix rigid keyword {w}"), &args[i])
                        .hint("dmp supports force, torque and reinit"),
                )
            }
        }
    }
    if dim2 {
        for b in &mut bs {
            b.fflag[2] = 0.0;
            b.tflag[0] = 0.0;
            b.tflag[1] = 0.0;
        }
    }
    sim.print(&format!(
        "  {} rigid bodies with {} atoms\n",
        nb,
        mine.len()
    ));
    let (dtv, dtf) = verlet_steps(sim);
    Ok(Box::new(FixRigid {
        b,
        bodies: bs,
        displace: HashMap::new(),
        reinit,
        built: false,
        dtv,
        dtf,
        virial: [0.0; 6],
        nlinear: std::cell::Cell::new(0),
        tfactor: 0.0,
    }))
}

/// Eigen-decomposition of a symmetric 3×3 matrix (cyclic Jacobi); eigenvalues in decreasing
/// order with eigenvectors as columns.
fn jacobi3(mut a: M3) -> (V3, M3) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        if off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for k in 0..3 {
                let (vkp, vkq) = (v[k][p], v[k][q]);
                v[k][p] = c * vkp - s * vkq;
                v[k][q] = s * vkp + c * vkq;
            }
        }
    }
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&i, &j| {
        a[j][j]
            .partial_cmp(&a[i][i])
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let ev = [a[idx[0]][idx[0]], a[idx[1]][idx[1]], a[idx[2]][idx[2]]];
    let mut vs = [[0.0; 3]; 3];
    for r in 0..3 {
        for c in 0..3 {
            vs[r][c] = v[r][idx[c]];
        }
    }
    (ev, vs)
}

fn exyz_to_q(ex: V3, ey: V3, ez: V3) -> [f64; 4] {
    let q0sq = 0.25 * (ex[0] + ey[1] + ez[2] + 1.0);
    let q1sq = q0sq - 0.5 * (ey[1] + ez[2]);
    let q2sq = q0sq - 0.5 * (ex[0] + ez[2]);
    let q3sq = q0sq - 0.5 * (ex[0] + ey[1]);
    let mut q = [0.0; 4];
    if q0sq >= 0.25 {
        q[0] = q0sq.sqrt();
        q[1] = (ey[2] - ez[1]) / (4.0 * q[0]);
        q[2] = (ez[0] - ex[2]) / (4.0 * q[0]);
        q[3] = (ex[1] - ey[0]) / (4.0 * q[0]);
    } else if q1sq >= 0.25 {
        q[1] = q1sq.sqrt();
        q[0] = (ey[2] - ez[1]) / (4.0 * q[1]);
        q[2] = (ey[0] + ex[1]) / (4.0 * q[1]);
        q[3] = (ex[2] + ez[0]) / (4.0 * q[1]);
    } else if q2sq >= 0.25 {
        q[2] = q2sq.sqrt();
        q[0] = (ez[0] - ex[2]) / (4.0 * q[2]);
        q[1] = (ey[0] + ex[1]) / (4.0 * q[2]);
        q[3] = (ez[1] + ey[2]) / (4.0 * q[2]);
    } else {
        q[3] = q3sq.sqrt();
        q[0] = (ex[1] - ey[0]) / (4.0 * q[3]);
        q[1] = (ez[0] + ex[2]) / (4.0 * q[3]);
        q[2] = (ez[1] + ey[2]) / (4.0 * q[3]);
    }
    qnormalize(q)
}

fn qnormalize(q: [f64; 4]) -> [f64; 4] {
    let n = 1.0 / (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    [q[0] * n, q[1] * n, q[2] * n, q[3] * n]
}

fn q_to_exyz(q: [f64; 4]) -> (V3, V3, V3) {
    let ex = [
        q[0] * q[0] + q[1] * q[1] - q[2] * q[2] - q[3] * q[3],
        2.0 * (q[1] * q[2] + q[0] * q[3]),
        2.0 * (q[1] * q[3] - q[0] * q[2]),
    ];
    let ey = [
        2.0 * (q[1] * q[2] - q[0] * q[3]),
        q[0] * q[0] - q[1] * q[1] + q[2] * q[2] - q[3] * q[3],
        2.0 * (q[2] * q[3] + q[0] * q[1]),
    ];
    let ez = [
        2.0 * (q[1] * q[3] + q[0] * q[2]),
        2.0 * (q[2] * q[3] - q[0] * q[1]),
        q[0] * q[0] - q[1] * q[1] - q[2] * q[2] + q[3] * q[3],
    ];
    (ex, ey, ez)
}

/// (0,a) ⊗ b
fn vecquat(a: V3, b: [f64; 4]) -> [f64; 4] {
    [
        -a[0] * b[1] - a[1] * b[2] - a[2] * b[3],
        b[0] * a[0] + a[1] * b[3] - a[2] * b[2],
        b[0] * a[1] + a[2] * b[1] - a[0] * b[3],
        b[0] * a[2] + a[0] * b[2] - a[1] * b[1],
    ]
}

/// The angular velocity in the body frame: m along each principal axis over its moment (0
/// for a zero moment), as LAMMPS's angmom_to_omega and compute_scalar form it.
fn body_omega(m: V3, axes: [V3; 3], idiag: V3) -> V3 {
    [0, 1, 2].map(|k| {
        if idiag[k] == 0.0 {
            0.0
        } else {
            dot(m, axes[k]) / idiag[k]
        }
    })
}

fn angmom_to_omega(m: V3, ex: V3, ey: V3, ez: V3, idiag: V3) -> V3 {
    let wb = [ex, ey, ez];
    let wk = body_omega(m, wb, idiag);
    let mut w = [0.0; 3];
    for k in 0..3 {
        for d in 0..3 {
            w[d] += wk[k] * wb[k][d];
        }
    }
    w
}

/// LAMMPS MathExtra::richardson: the quaternion a full step on, and ω recomputed at the
/// half step from m and the half-step quaternion, which LAMMPS writes back into the body's
/// ω (set_xv then gives the atoms that ω: it is what fix langevin's drag and the virial of
/// set_xv see on the atoms of a body).
fn richardson(q: [f64; 4], m: V3, w: V3, moments: V3, dtq: f64) -> ([f64; 4], V3) {
    let wq = vecquat(w, q);
    let qfull = qnormalize([0, 1, 2, 3].map(|k| q[k] + dtq * wq[k]));
    let mut qhalf = qnormalize([0, 1, 2, 3].map(|k| q[k] + 0.5 * dtq * wq[k]));
    let (ex, ey, ez) = q_to_exyz(qhalf);
    let w2 = angmom_to_omega(m, ex, ey, ez, moments);
    let wq = vecquat(w2, qhalf);
    qhalf = qnormalize([0, 1, 2, 3].map(|k| qhalf[k] + 0.5 * dtq * wq[k]));
    let q = qnormalize([0, 1, 2, 3].map(|k| 2.0 * qhalf[k] - qfull[k]));
    (q, w2)
}

impl FixRigid {
    fn build(&mut self, sim: &mut Sim) -> CmdResult {
        self.displace.clear();
        for (ib, b) in self.bodies.iter_mut().enumerate() {
            let mut idx = Vec::with_capacity(b.tags.len());
            for &t in &b.tags {
                match sim.atoms.local_of(t) {
                    Some(i) => idx.push(i),
                    None => return Err(CmdError::new(format!("Fix rigid atom {t} was lost"))),
                }
            }
            let us: Vec<V3> = idx.iter().map(|&i| unwrapped(sim, i)).collect();
            let ms: Vec<f64> = idx.iter().map(|&i| sim.atoms.mass_of(i)).collect();
            b.mass = ms.iter().sum();
            b.xcm = [0.0; 3];
            for (k, u) in us.iter().enumerate() {
                for d in 0..3 {
                    b.xcm[d] += ms[k] * u[d];
                }
            }
            b.xcm = b.xcm.map(|x| x / b.mass);
            let mut t = [[0.0; 3]; 3];
            for (k, u) in us.iter().enumerate() {
                let r = [u[0] - b.xcm[0], u[1] - b.xcm[1], u[2] - b.xcm[2]];
                let m = ms[k];
                t[0][0] += m * (r[1] * r[1] + r[2] * r[2]);
                t[1][1] += m * (r[0] * r[0] + r[2] * r[2]);
                t[2][2] += m * (r[0] * r[0] + r[1] * r[1]);
                t[0][1] -= m * r[0] * r[1];
                t[1][2] -= m * r[1] * r[2];
                t[0][2] -= m * r[0] * r[2];
            }
            t[1][0] = t[0][1];
            t[2][1] = t[1][2];
            t[2][0] = t[0][2];
            let (ev, vecs) = jacobi3(t);
            b.ex = [vecs[0][0], vecs[1][0], vecs[2][0]];
            b.ey = [vecs[0][1], vecs[1][1], vecs[2][1]];
            b.ez = [vecs[0][2], vecs[1][2], vecs[2][2]];
            let max = ev[0].max(ev[1]).max(ev[2]);
            b.inertia = ev.map(|x| if x < 1.0e-7 * max { 0.0 } else { x });
            if dot(cross(b.ex, b.ey), b.ez) < 0.0 {
                b.ez = b.ez.map(|x| -x);
            }
            b.quat = exyz_to_q(b.ex, b.ey, b.ez);
            let (ex, ey, ez) = q_to_exyz(b.quat);
            (b.ex, b.ey, b.ez) = (ex, ey, ez);
            b.vcm = [0.0; 3];
            b.angmom = [0.0; 3];
            for (k, &i) in idx.iter().enumerate() {
                let r = [
                    us[k][0] - b.xcm[0],
                    us[k][1] - b.xcm[1],
                    us[k][2] - b.xcm[2],
                ];
                let v = sim.atoms.v[i];
                let c = cross(r, v);
                for d in 0..3 {
                    b.vcm[d] += ms[k] * v[d];
                    b.angmom[d] += ms[k] * c[d];
                }
                self.displace
                    .insert(b.tags[k], (ib, [dot(r, b.ex), dot(r, b.ey), dot(r, b.ez)]));
            }
            b.vcm = b.vcm.map(|x| x / b.mass);
            // LAMMPS setup_bodies_static: the body's image starts at 0, then pre_neighbor
            // remaps the centre into the box
            b.img = [0; 3];
        }
        self.remap_centres(sim);
        self.built = true;
        Ok(())
    }

    /// LAMMPS FixRigid::pre_neighbor (Domain::remap of each body's centre): the image of
    /// each body whose in-box centre has left the box along a periodic dimension.
    fn remap_centres(&mut self, sim: &Sim) {
        let (lo, hi, p) = (sim.domain.boxlo, sim.domain.boxhi, sim.domain.prd());
        for b in &mut self.bodies {
            for d in 0..3 {
                if !sim.domain.periodic(d) || !b.xcm[d].is_finite() {
                    continue;
                }
                let mut c = b.xcm[d] - b.img[d] as f64 * p[d];
                while c < lo[d] {
                    c += p[d];
                    b.img[d] -= 1;
                }
                while c >= hi[d] {
                    c -= p[d];
                    b.img[d] += 1;
                }
            }
        }
    }

    /// LAMMPS FixRigid::init's tfactor: mvv2e / (ndof boltz), ndof the bodies' active force
    /// and torque flags less the linear bodies of the last dof count.
    fn temperature_factor(&self, sim: &Sim) -> f64 {
        let mut ndof = 0.0;
        for b in &self.bodies {
            ndof += b.fflag[0] + b.fflag[1] + b.fflag[2];
            ndof += b.tflag[0] + b.tflag[1] + b.tflag[2];
        }
        ndof -= self.nlinear.get() as f64;
        if ndof > 0.0 {
            sim.units.mvv2e / (ndof * sim.units.boltz)
        } else {
            0.0
        }
    }

    fn forces_and_torques(&mut self, sim: &Sim) {
        for b in &mut self.bodies {
            b.fcm = [0.0; 3];
            b.torque = [0.0; 3];
        }
        for i in 0..sim.atoms.nlocal {
            let Some(&(ib, _)) = self.displace.get(&sim.atoms.tag[i]) else {
                continue;
            };
            let b = &mut self.bodies[ib];
            let f = sim.atoms.f[i];
            let u = unwrapped(sim, i);
            let r = [u[0] - b.xcm[0], u[1] - b.xcm[1], u[2] - b.xcm[2]];
            let c = cross(r, f);
            for d in 0..3 {
                b.fcm[d] += f[d];
                b.torque[d] += c[d];
            }
        }
    }

    /// Atom positions (unless `v_only`) and velocities from the body state (LAMMPS set_xv,
    /// set_v), tallying half of the constraint-force virial of each atom into `self.virial`:
    /// ½ x_unwrapped · (m Δv / dtf − f), with the position before the move in set_xv and
    /// after it in set_v, as LAMMPS does.
    fn set_xv(&mut self, sim: &mut Sim, v_only: bool) {
        let p = sim.domain.prd();
        let dim2 = sim.domain.dimension == 2;
        let tally = self.b.virial_flag;
        let dtf = self.dtf;
        let unwrap = |x: V3, img: [i32; 3]| -> V3 {
            [
                x[0] + img[0] as f64 * p[0],
                x[1] + img[1] as f64 * p[1],
                x[2] + img[2] as f64 * p[2],
            ]
        };
        for i in 0..sim.atoms.nlocal {
            let Some(&(ib, d)) = self.displace.get(&sim.atoms.tag[i]) else {
                continue;
            };
            let b = &self.bodies[ib];
            let img = sim.atoms.image[i];
            // LAMMPS unwraps by xcmimage, the atom's image relative to the body's
            let rel = [0, 1, 2].map(|k| img[k] - b.img[k]);
            let (x_old, v_old) = (unwrap(sim.atoms.x[i], rel), sim.atoms.v[i]);
            let r = [0, 1, 2].map(|k| b.ex[k] * d[0] + b.ey[k] * d[1] + b.ez[k] * d[2]);
            let w = cross(b.omega, r);
            // 2D: bodies move in the plane; the z parts of the principal axes are round-off
            // only, so z and vz stay exactly as LAMMPS keeps them (z unchanged, vz = 0)
            let nd = if dim2 { 2 } else { 3 };
            for k in 0..nd {
                sim.atoms.v[i][k] = w[k] + b.vcm[k];
            }
            if dim2 {
                sim.atoms.v[i][2] = 0.0;
            }
            if !v_only {
                for k in 0..nd {
                    sim.atoms.x[i][k] = r[k] + b.xcm[k] - img[k] as f64 * p[k];
                }
            }
            if tally {
                let m = sim.atoms.mass_of(i);
                let (v, f) = (sim.atoms.v[i], sim.atoms.f[i]);
                let fc = [0, 1, 2].map(|k| m * (v[k] - v_old[k]) / dtf - f[k]);
                let x0 = if v_only {
                    unwrap(sim.atoms.x[i], rel)
                } else {
                    x_old
                };
                let vr = [
                    0.5 * x0[0] * fc[0],
                    0.5 * x0[1] * fc[1],
                    0.5 * x0[2] * fc[2],
                    0.5 * x0[0] * fc[1],
                    0.5 * x0[0] * fc[2],
                    0.5 * x0[1] * fc[2],
                ];
                for k in 0..6 {
                    self.virial[k] += vr[k];
                }
            }
        }
    }
}

impl Fix for FixRigid {
    fn retag(&mut self, map: &std::collections::HashMap<i64, i64>) {
        crate::engine::styles::retag(&mut self.displace, map);
    }
    base_methods!();
    fn modify_param(&mut self, args: &[String]) -> CmdResult<bool> {
        super::common::modify_energy(args, &mut self.b, false, true)
    }
    fn hooks(&self) -> u32 {
        hook::INITIAL_INTEGRATE | hook::FINAL_INTEGRATE | hook::SETUP | hook::PRE_NEIGHBOR
    }
    fn time_integrate(&self) -> bool {
        true
    }
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        (self.dtv, self.dtf) = verlet_steps(sim);
        if self.reinit || !self.built {
            self.build(sim)?;
        }
        self.tfactor = self.temperature_factor(sim);
        Ok(())
    }
    fn pre_neighbor(&mut self, sim: &mut Sim) -> CmdResult {
        self.remap_centres(sim);
        Ok(())
    }
    fn reset_dt(&mut self, sim: &mut Sim) -> CmdResult {
        (self.dtv, self.dtf) = verlet_steps(sim);
        Ok(())
    }
    fn setup(&mut self, sim: &mut Sim) -> CmdResult {
        if !self.built {
            self.build(sim)?;
        }
        self.forces_and_torques(sim);
        for b in &mut self.bodies {
            b.omega = angmom_to_omega(b.angmom, b.ex, b.ey, b.ez, b.inertia);
        }
        self.virial = [0.0; 6];
        self.set_xv(sim, true);
        // LAMMPS: "guesstimate virial as 2x the set_v contribution"
        self.virial = self.virial.map(|v| v * 2.0);
        Ok(())
    }
    fn initial_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        let (dtv, dtf) = (self.dtv, self.dtf);
        for b in &mut self.bodies {
            let dtfm = dtf / b.mass;
            for d in 0..3 {
                b.vcm[d] += dtfm * b.fcm[d] * b.fflag[d];
                b.xcm[d] += dtv * b.vcm[d];
                b.angmom[d] += dtf * b.torque[d] * b.tflag[d];
            }
            b.omega = angmom_to_omega(b.angmom, b.ex, b.ey, b.ez, b.inertia);
            (b.quat, b.omega) = richardson(b.quat, b.angmom, b.omega, b.inertia, 0.5 * dtv);
            (b.ex, b.ey, b.ez) = q_to_exyz(b.quat);
        }
        self.virial = [0.0; 6];
        self.set_xv(sim, false);
        Ok(())
    }
    fn final_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        self.forces_and_torques(sim);
        let dtf = self.dtf;
        for b in &mut self.bodies {
            let dtfm = dtf / b.mass;
            for d in 0..3 {
                b.vcm[d] += dtfm * b.fcm[d] * b.fflag[d];
                b.angmom[d] += dtf * b.torque[d] * b.tflag[d];
            }
            b.omega = angmom_to_omega(b.angmom, b.ex, b.ey, b.ez, b.inertia);
        }
        self.set_xv(sim, true);
        Ok(())
    }
    fn dof(&self, sim: &Sim, groupbit: u32) -> f64 {
        let mut nall = vec![0usize; self.bodies.len()];
        for i in 0..sim.atoms.nlocal {
            if sim.atoms.mask[i] & groupbit == 0 {
                continue;
            }
            if let Some(&(ib, _)) = self.displace.get(&sim.atoms.tag[i]) {
                nall[ib] += 1;
            }
        }
        let mut n = 0.0;
        let mut nlinear = 0;
        for (b, &na) in self.bodies.iter().zip(&nall) {
            if na != b.tags.len() {
                continue;
            }
            if sim.domain.dimension == 3 {
                n += 3.0 * na as f64 - 6.0;
                if b.inertia.contains(&0.0) {
                    n += 1.0;
                    nlinear += 1;
                }
            } else {
                n += 2.0 * na as f64 - 3.0;
            }
        }
        self.nlinear.set(nlinear);
        n
    }
    /// LAMMPS FixRigid::compute_scalar: the bodies' temperature from their translational and
    /// rotational kinetic energies over the active degrees of freedom (intensive).
    fn scalar(&mut self, _sim: &mut Sim) -> Option<f64> {
        let mut t = 0.0;
        for b in &self.bodies {
            let (v, f) = (b.vcm, b.fflag);
            t += b.mass * (f[0] * v[0] * v[0] + f[1] * v[1] * v[1] + f[2] * v[2] * v[2]);
            // the axes are the quaternion's (q_to_exyz wherever the quaternion changes)
            let wb = body_omega(b.angmom, [b.ex, b.ey, b.ez], b.inertia);
            let (tf, mi) = (b.tflag, b.inertia);
            t += tf[0] * mi[0] * wb[0] * wb[0]
                + tf[1] * mi[1] * wb[1] * wb[1]
                + tf[2] * mi[2] * wb[2] * wb[2];
        }
        Some(t * self.tfactor)
    }
    /// LAMMPS FixRigid::compute_array, 15 values per body: the centre in the box (x, y, z),
    /// vcm, fcm, torque and the body's image flags.
    fn array(&mut self, sim: &mut Sim, i: usize, j: usize) -> Option<f64> {
        let b = self.bodies.get(i.checked_sub(1)?)?;
        let p = sim.domain.prd();
        Some(match j {
            1..=3 => b.xcm[j - 1] - b.img[j - 1] as f64 * p[j - 1],
            4..=6 => b.vcm[j - 4],
            7..=9 => b.fcm[j - 7],
            10..=12 => b.torque[j - 10],
            13..=15 => b.img[j - 13] as f64,
            _ => return None,
        })
    }
    fn array_cols(&self) -> usize {
        15
    }
    fn array_rows(&self) -> usize {
        self.bodies.len()
    }
    fn virial(&self) -> Option<[f64; 6]> {
        self.b.virial_flag.then_some(self.virial)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn body_index_bounds() {
        assert_eq!(bounds("*", 3).unwrap(), (0, 2));
        assert_eq!(bounds("2", 3).unwrap(), (1, 1));
        assert_eq!(bounds("2*", 3).unwrap(), (1, 2));
        assert!(bounds("4", 3).is_err());
    }

    #[test]
    fn jacobi_and_quaternion_round_trip() {
        let t = [[2.0, 0.5, 0.1], [0.5, 3.0, 0.2], [0.1, 0.2, 1.0]];
        let (ev, v) = jacobi3(t);
        assert!(ev[0] >= ev[1] && ev[1] >= ev[2]);
        for c in 0..3 {
            let col = [v[0][c], v[1][c], v[2][c]];
            for r in 0..3 {
                let tv: f64 = (0..3).map(|k| t[r][k] * col[k]).sum();
                assert!((tv - ev[c] * col[r]).abs() < 1e-12);
            }
        }
        let ex = [v[0][0], v[1][0], v[2][0]];
        let ey = [v[0][1], v[1][1], v[2][1]];
        let ez = cross(ex, ey);
        let q = exyz_to_q(ex, ey, ez);
        let (qx, qy, qz) = q_to_exyz(q);
        for d in 0..3 {
            assert!(
                (qx[d] - ex[d]).abs() < 1e-12
                    && (qy[d] - ey[d]).abs() < 1e-12
                    && (qz[d] - ez[d]).abs() < 1e-12
            );
        }
    }
}
