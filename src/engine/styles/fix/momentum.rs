//! `fix ID group momentum N [linear xflag yflag zflag] [angular] [rescale]`: every N steps
//! (end_of_step) remove the group's centre-of-mass velocity (flagged components) and/or
//! its angular momentum; `rescale` keeps the kinetic energy.
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{hook, Fix, FixBase};
use super::common::{arg, base, base_methods, illegal, positive_int, unknown_keyword, unwrapped};
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::V3;
use crate::engine::system::inertia::{angmom_inertia, remove_rotation};
use crate::engine::Sim;

pub struct FixMomentum {
    b: FixBase,
    nevery: u64,
    linear: Option<[bool; 3]>,
    angular: bool,
    rescale: bool,
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "momentum";
    if args.is_empty() {
        return Err(illegal(
            st,
            "expected: fix ID group momentum N [linear x y z] [angular] [rescale]",
            None,
        ));
    }
    let n = positive_int(&args[0], "Illegal fix momentum command: N must be > 0")?;
    let mut f = FixMomentum {
        b: base(sim, id, group, st)?,
        nevery: n as u64,
        linear: None,
        angular: false,
        rescale: false,
    };
    let mut i = 1;
    while i < args.len() {
        match args[i].as_str() {
            "linear" => {
                let mut fl = [false; 3];
                for (d, x) in fl.iter_mut().enumerate() {
                    let w = arg(args, i + 1 + d, st, "linear flag")?;
                    *x = match crate::engine::parse_i64(w)? {
                        0 => false,
                        1 => true,
                        _ => {
                            return Err(CmdError::at(
                                "Illegal fix momentum linear flag: use 0 or 1",
                                w,
                            ))
                        }
                    };
                }
                f.linear = Some(fl);
                i += 4;
            }
            "angular" => {
                f.angular = true;
                i += 1;
            }
            "rescale" => {
                f.rescale = true;
                i += 1;
            }
            _ => return Err(unknown_keyword(st, &args[i])),
        }
    }
    if f.linear.is_none() && !f.angular {
        return Err(CmdError::new(
            "Illegal fix momentum command: need linear or angular",
        ));
    }
    if let Some(l) = f.linear {
        if l == [false; 3] {
            return Err(CmdError::new(
                "Illegal fix momentum command: all linear flags are 0",
            ));
        }
    }
    Ok(Box::new(f))
}

impl FixMomentum {
    fn ke(&self, sim: &Sim) -> f64 {
        let a = &sim.atoms;
        (0..a.nlocal)
            .filter(|&i| a.mask[i] & self.b.groupbit != 0)
            .map(|i| a.mass[a.typ[i]] * (a.v[i][0].powi(2) + a.v[i][1].powi(2) + a.v[i][2].powi(2)))
            .sum()
    }
}

/// ω = I⁻¹ L (LAMMPS Group::omega: inverse when the determinant is not tiny).
fn omega(inertia: [[f64; 3]; 3], l: V3) -> V3 {
    let m = inertia;
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if det.abs() <= 1e-6 {
        return [0.0; 3];
    }
    let inv = [
        [
            (m[1][1] * m[2][2] - m[1][2] * m[2][1]) / det,
            -(m[0][1] * m[2][2] - m[0][2] * m[2][1]) / det,
            (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det,
        ],
        [
            -(m[1][0] * m[2][2] - m[1][2] * m[2][0]) / det,
            (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det,
            -(m[0][0] * m[1][2] - m[0][2] * m[1][0]) / det,
        ],
        [
            (m[1][0] * m[2][1] - m[1][1] * m[2][0]) / det,
            -(m[0][0] * m[2][1] - m[0][1] * m[2][0]) / det,
            (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det,
        ],
    ];
    let mut w = [0.0; 3];
    for r in 0..3 {
        w[r] = inv[r][0] * l[0] + inv[r][1] * l[1] + inv[r][2] * l[2];
    }
    w
}

impl Fix for FixMomentum {
    base_methods!();
    fn hooks(&self) -> u32 {
        hook::END_OF_STEP
    }
    fn nevery(&self) -> u64 {
        self.nevery
    }
    fn end_of_step(&mut self, sim: &mut Sim) -> CmdResult {
        let bit = self.b.groupbit;
        let ke_old = if self.rescale { self.ke(sim) } else { 0.0 };
        let members: Vec<usize> = (0..sim.atoms.nlocal)
            .filter(|&i| sim.atoms.mask[i] & bit != 0)
            .collect();
        let mtot: f64 = members.iter().map(|&i| sim.atoms.mass_of(i)).sum();
        if mtot <= 0.0 {
            return Ok(());
        }
        if let Some(fl) = self.linear {
            let mut p = [0.0; 3];
            for &i in &members {
                let m = sim.atoms.mass_of(i);
                for d in 0..3 {
                    p[d] += m * sim.atoms.v[i][d];
                }
            }
            for &i in &members {
                for d in 0..3 {
                    if fl[d] {
                        sim.atoms.v[i][d] -= p[d] / mtot;
                    }
                }
            }
        }
        if self.angular {
            let us: Vec<V3> = members.iter().map(|&i| unwrapped(sim, i)).collect();
            let mut xcm = [0.0; 3];
            for (k, &i) in members.iter().enumerate() {
                let m = sim.atoms.mass_of(i);
                for d in 0..3 {
                    xcm[d] += m * us[k][d];
                }
            }
            for x in &mut xcm {
                *x /= mtot;
            }
            let (l, inertia) = angmom_inertia(&sim.atoms, &members, &us, xcm);
            let w = omega(inertia, l);
            remove_rotation(&mut sim.atoms.v, &members, &us, xcm, w);
        }
        if self.rescale {
            let ke_new = self.ke(sim);
            if ke_new > 0.0 {
                let s = (ke_old / ke_new).sqrt();
                for &i in &members {
                    for d in 0..3 {
                        sim.atoms.v[i][d] *= s;
                    }
                }
            }
        }
        Ok(())
    }
}
