//! Group functions of formulas (LAMMPS group.cpp): count(g), mass(g), charge(g), xcm(g,dim),
//! vcm(g,dim), fcm(g,dim), bound(g,xmin|..|zmax), gyration(g), ke(g), angmom(g,dim),
//! torque(g,dim), inertia(g,xx|yy|zz|xy|yz|xz), omega(g,dim); each takes an optional
//! region ID as the last argument. Positions are unwrapped with the image flags.
use super::mass;
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::V3;
use crate::engine::system::vec3::cross;
use crate::engine::Sim;

/// Whether owned atom i is in group `bit` (and inside region `reg`, if given).
pub fn selected(sim: &Sim, bit: u32, reg: Option<usize>, i: usize) -> bool {
    sim.atoms.mask[i] & bit != 0
        && reg.is_none_or(|k| {
            crate::engine::system::region::inside(&sim.regions, &sim.regions[k], sim.atoms.x[i])
        })
}

/// Atoms of group `bit` (and inside region `reg`, if given).
fn members(sim: &Sim, bit: u32, reg: Option<usize>) -> Vec<usize> {
    (0..sim.atoms.nlocal)
        .filter(|&i| selected(sim, bit, reg, i))
        .collect()
}

pub fn mass_total(sim: &Sim, bit: u32, reg: Option<usize>) -> f64 {
    members(sim, bit, reg)
        .into_iter()
        .map(|i| mass(sim, i))
        .sum()
}

/// Center of mass (unwrapped); zero when the mass is zero.
pub fn xcm(sim: &Sim, bit: u32, masstotal: f64, reg: Option<usize>) -> V3 {
    let mut c = [0.0; 3];
    for i in members(sim, bit, reg) {
        let m = mass(sim, i);
        let u = sim.domain.unmap(sim.atoms.x[i], sim.atoms.image[i]);
        for (cd, ud) in c.iter_mut().zip(u) {
            *cd += m * ud;
        }
    }
    if masstotal > 0.0 {
        c.map(|v| v / masstotal)
    } else {
        [0.0; 3]
    }
}

pub fn vcm(sim: &Sim, bit: u32, masstotal: f64, reg: Option<usize>) -> V3 {
    let mut c = [0.0; 3];
    for i in members(sim, bit, reg) {
        let m = mass(sim, i);
        for (cd, vd) in c.iter_mut().zip(sim.atoms.v[i]) {
            *cd += m * vd;
        }
    }
    if masstotal > 0.0 {
        c.map(|v| v / masstotal)
    } else {
        [0.0; 3]
    }
}

pub fn fcm(sim: &Sim, bit: u32, reg: Option<usize>) -> V3 {
    let mut c = [0.0; 3];
    for i in members(sim, bit, reg) {
        for d in 0..3 {
            c[d] += sim.atoms.f[i][d];
        }
    }
    c
}

/// [xmin, xmax, ymin, ymax, zmin, zmax] of the wrapped positions.
pub fn bounds(sim: &Sim, bit: u32, reg: Option<usize>) -> [f64; 6] {
    const BIG: f64 = 1.0e20;
    let mut b = [BIG, -BIG, BIG, -BIG, BIG, -BIG];
    for i in members(sim, bit, reg) {
        let x = sim.atoms.x[i];
        for d in 0..3 {
            b[2 * d] = b[2 * d].min(x[d]);
            b[2 * d + 1] = b[2 * d + 1].max(x[d]);
        }
    }
    b
}

pub fn gyration(sim: &Sim, bit: u32, masstotal: f64, cm: V3, reg: Option<usize>) -> f64 {
    let mut rg = 0.0;
    for i in members(sim, bit, reg) {
        let u = sim.domain.unmap(sim.atoms.x[i], sim.atoms.image[i]);
        let d = [u[0] - cm[0], u[1] - cm[1], u[2] - cm[2]];
        rg += (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) * mass(sim, i);
    }
    if masstotal > 0.0 {
        (rg / masstotal).sqrt()
    } else {
        0.0
    }
}

pub fn ke(sim: &Sim, bit: u32, reg: Option<usize>) -> f64 {
    let mut s = 0.0;
    for i in members(sim, bit, reg) {
        let v = sim.atoms.v[i];
        s += mass(sim, i) * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
    0.5 * sim.units.mvv2e * s
}

pub fn angmom(sim: &Sim, bit: u32, cm: V3, reg: Option<usize>) -> V3 {
    let mut l = [0.0; 3];
    for i in members(sim, bit, reg) {
        let u = sim.domain.unmap(sim.atoms.x[i], sim.atoms.image[i]);
        let d = [u[0] - cm[0], u[1] - cm[1], u[2] - cm[2]];
        let m = mass(sim, i);
        let c = cross(d, sim.atoms.v[i]);
        for k in 0..3 {
            l[k] += m * c[k];
        }
    }
    l
}

pub fn torque(sim: &Sim, bit: u32, cm: V3, reg: Option<usize>) -> V3 {
    let mut t = [0.0; 3];
    for i in members(sim, bit, reg) {
        let u = sim.domain.unmap(sim.atoms.x[i], sim.atoms.image[i]);
        let d = [u[0] - cm[0], u[1] - cm[1], u[2] - cm[2]];
        let c = cross(d, sim.atoms.f[i]);
        for k in 0..3 {
            t[k] += c[k];
        }
    }
    t
}

pub fn inertia(sim: &Sim, bit: u32, cm: V3, reg: Option<usize>) -> [[f64; 3]; 3] {
    let mut m3 = [[0.0; 3]; 3];
    for i in members(sim, bit, reg) {
        let u = sim.domain.unmap(sim.atoms.x[i], sim.atoms.image[i]);
        let (dx, dy, dz) = (u[0] - cm[0], u[1] - cm[1], u[2] - cm[2]);
        let m = mass(sim, i);
        m3[0][0] += m * (dy * dy + dz * dz);
        m3[1][1] += m * (dx * dx + dz * dz);
        m3[2][2] += m * (dx * dx + dy * dy);
        m3[0][1] -= m * dx * dy;
        m3[1][2] -= m * dy * dz;
        m3[0][2] -= m * dx * dz;
    }
    m3[1][0] = m3[0][1];
    m3[2][1] = m3[1][2];
    m3[2][0] = m3[0][2];
    m3
}

/// ω = I⁻¹ L; for a singular inertia tensor, through the principal axes, ignoring tiny moments.
pub fn omega(l: V3, inertia: [[f64; 3]; 3]) -> V3 {
    const EPSILON: f64 = 1.0e-6;
    let i = nalgebra::Matrix3::from_fn(|r, c| inertia[r][c]);
    let lv = nalgebra::Vector3::new(l[0], l[1], l[2]);
    let det = i.determinant();
    if det > EPSILON {
        if let Some(inv) = i.try_inverse() {
            let w = inv * lv;
            return [w[0], w[1], w[2]];
        }
    }
    let eig = nalgebra::SymmetricEigen::new(i);
    let max = eig.eigenvalues.iter().fold(0.0f64, |a, &b| a.max(b));
    let mut w = nalgebra::Vector3::zeros();
    for k in 0..3 {
        let ev = eig.eigenvectors.column(k);
        let lk = ev.dot(&lv);
        let ik = eig.eigenvalues[k];
        if ik > EPSILON * max.max(f64::MIN_POSITIVE) {
            w += ev * (lk / ik);
        }
    }
    [w[0], w[1], w[2]]
}

fn dim_index(w: &str) -> Option<usize> {
    match w {
        "x" => Some(0),
        "y" => Some(1),
        "z" => Some(2),
        _ => None,
    }
}

/// Evaluate group function `func` with its arguments; None if `func` is not a group function.
pub fn group_function(sim: &mut Sim, func: &str, args: &[String]) -> Option<CmdResult<f64>> {
    const FUNCS: &[&str] = &[
        "count", "mass", "charge", "xcm", "vcm", "fcm", "bound", "gyration", "ke", "angmom",
        "torque", "inertia", "omega",
    ];
    if !FUNCS.contains(&func) {
        return None;
    }
    Some(eval(sim, func, args))
}

fn eval(sim: &mut Sim, func: &str, args: &[String]) -> CmdResult<f64> {
    let with_dim = matches!(
        func,
        "xcm" | "vcm" | "fcm" | "bound" | "angmom" | "torque" | "inertia" | "omega"
    );
    let nfixed = if with_dim { 2 } else { 1 };
    if args.len() < nfixed || args.len() > nfixed + 1 {
        return Err(CmdError::new(format!(
            "Invalid group function {func}() syntax in variable formula"
        )));
    }
    let g = &args[0];
    let bit = sim.groups.bit(g).ok_or_else(|| {
        CmdError::at(
            format!("Group ID {g} in variable formula does not exist"),
            g,
        )
    })?;
    let reg = match args.get(nfixed) {
        Some(r) => Some(sim.find_region(r).ok_or_else(|| {
            CmdError::at(
                format!("Region ID {r} in variable formula does not exist"),
                r,
            )
        })?),
        None => None,
    };
    if let Some(k) = reg {
        sim.region_prematch(k)?;
    }
    let bad_dim = |w: &String| {
        CmdError::at(
            format!("Invalid group function {func}() argument {w} in variable formula"),
            w,
        )
    };
    let s: &Sim = sim;
    Ok(match func {
        "count" => members(s, bit, reg).len() as f64,
        "mass" => mass_total(s, bit, reg),
        "charge" => 0.0,
        "xcm" | "vcm" => {
            let d = dim_index(&args[1]).ok_or_else(|| bad_dim(&args[1]))?;
            let m = mass_total(s, bit, reg);
            if func == "xcm" {
                xcm(s, bit, m, reg)[d]
            } else {
                vcm(s, bit, m, reg)[d]
            }
        }
        "fcm" => fcm(s, bit, reg)[dim_index(&args[1]).ok_or_else(|| bad_dim(&args[1]))?],
        "bound" => {
            let k = ["xmin", "xmax", "ymin", "ymax", "zmin", "zmax"]
                .iter()
                .position(|n| *n == args[1])
                .ok_or_else(|| bad_dim(&args[1]))?;
            bounds(s, bit, reg)[k]
        }
        "gyration" => {
            let m = mass_total(s, bit, reg);
            let cm = xcm(s, bit, m, reg);
            gyration(s, bit, m, cm, reg)
        }
        "ke" => ke(s, bit, reg),
        "angmom" | "torque" | "omega" => {
            let d = dim_index(&args[1]).ok_or_else(|| bad_dim(&args[1]))?;
            let m = mass_total(s, bit, reg);
            let cm = xcm(s, bit, m, reg);
            match func {
                "angmom" => angmom(s, bit, cm, reg)[d],
                "torque" => torque(s, bit, cm, reg)[d],
                _ => omega(angmom(s, bit, cm, reg), inertia(s, bit, cm, reg))[d],
            }
        }
        "inertia" => {
            let (r, c) = match args[1].as_str() {
                "xx" => (0, 0),
                "yy" => (1, 1),
                "zz" => (2, 2),
                "xy" => (0, 1),
                "yz" => (1, 2),
                "xz" => (0, 2),
                _ => return Err(bad_dim(&args[1])),
            };
            let m = mass_total(s, bit, reg);
            let cm = xcm(s, bit, m, reg);
            inertia(s, bit, cm, reg)[r][c]
        }
        _ => unreachable!("checked in group_function"),
    })
}
