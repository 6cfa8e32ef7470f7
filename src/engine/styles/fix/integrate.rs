//! Time integration of particles: `fix sph`, `fix sph/stationary`, `fix nve` (spec §4.1–4.3).
//!
//! fix sph is the only writer of `vest`: at each run setup vest = v, and in initial_integrate
//! vest = v + dt·f/m (the predicted velocity at t+dt) before v is kicked.

use super::api::{hook, Fix, FixBase};
use super::common::{base, base_methods, no_args, verlet_steps};
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::{Atoms, V3};
use crate::engine::Sim;
use rayon::prelude::*;
use std::marker::PhantomData;

/// Below this many atoms per task the loops stay on one thread (rayon start-up dominates).
const PAR_MIN: usize = crate::engine::system::PAR_ATOMS / 2;

/// Atoms per chunk of an integration loop: all of them (a plain loop, no rayon) on one thread
/// or for small systems, else `CHUNK` (a fixed size, many chunks per thread: a fix's group
/// is often one contiguous block of the atoms, e.g. the water after the walls, so one chunk
/// per thread left one thread with most of the group; measured on the dam break). Each chunk
/// is a plain indexed loop over slices of equal length, which the compiler keeps free of
/// bounds checks.
fn chunk_len(n: usize, nthreads: usize) -> usize {
    if nthreads <= 1 || n < 2 * PAR_MIN {
        n.max(1)
    } else {
        CHUNK
    }
}

/// Atoms per parallel chunk of the integration loops.
const CHUNK: usize = 2048;

/// dtf/m by type (`mass` per type): the value each atom's step would divide out, once per
/// type instead of once per atom (the same bits).
fn per_type(mass: &[f64], dtf: f64) -> Vec<f64> {
    mass.iter().map(|&m| dtf / m).collect()
}

/// fix sph and sph/stationary take no arguments and need atom_style sph (LAMMPS's error
/// names the per-atom attributes `attrs` the fix uses).
fn sph_args(sim: &Sim, style: &str, args: &[String], attrs: &str) -> CmdResult {
    no_args(style, args)?;
    if sim.atoms.style.sph {
        Ok(())
    } else {
        Err(CmdError::new(format!(
            "Fix {style} requires atom attributes {attrs} (atom_style sph)"
        )))
    }
}

/// The `Fix` methods of an integrator with `dtv`, `dtf` fields: it integrates, and its step
/// lengths follow the timestep at each run's init and at `reset_dt`.
macro_rules! verlet_methods {
    () => {
        fn time_integrate(&self) -> bool {
            true
        }
        fn init(&mut self, sim: &mut Sim) -> CmdResult {
            self.reset_dt(sim)
        }
        fn reset_dt(&mut self, sim: &mut Sim) -> CmdResult {
            (self.dtv, self.dtf) = verlet_steps(sim);
            Ok(())
        }
    };
}

/// A velocity-Verlet integrator: its group and half-step lengths; `K` (`Sph` or `Nve`) picks
/// its `Fix` implementation.
pub struct Verlet<K> {
    b: FixBase,
    dtv: f64,
    dtf: f64,
    kind: PhantomData<K>,
}

/// `fix sph`: x, v, ρ, e and the velocity estimate vest.
pub struct Sph;
/// `fix nve`: x and v.
pub struct Nve;
pub type FixSph = Verlet<Sph>;
pub type FixNve = Verlet<Nve>;

fn verlet<K: Send + 'static>(
    sim: &Sim,
    id: &str,
    group: &str,
    style: &str,
) -> CmdResult<Box<dyn Fix>>
where
    Verlet<K>: Fix,
{
    let (dtv, dtf) = verlet_steps(sim);
    Ok(Box::new(Verlet::<K> {
        b: base(sim, id, group, style)?,
        dtv,
        dtf,
        kind: PhantomData,
    }))
}

pub fn create_sph(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Fix>> {
    sph_args(sim, "sph", args, "energy, density, and velocity estimates")?;
    verlet::<Sph>(sim, id, group, "sph")
}

impl Fix for FixSph {
    base_methods!();
    fn hooks(&self) -> u32 {
        hook::INITIAL_INTEGRATE | hook::FINAL_INTEGRATE | hook::SETUP_PRE_FORCE
    }
    verlet_methods!();
    fn setup_pre_force(&mut self, sim: &mut Sim) -> CmdResult {
        let a = &mut sim.atoms;
        for i in 0..a.nlocal {
            if a.mask[i] & self.b.groupbit != 0 {
                a.vest[i] = a.v[i];
            }
        }
        Ok(())
    }
    fn initial_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        let (dtf, dtv, bit) = (self.dtf, self.dtv, self.b.groupbit);
        let c = chunk_len(sim.atoms.nlocal, sim.nthreads);
        let a = &mut sim.atoms;
        let n = a.nlocal;
        let (typ, mask, f, drho, desph) = (&a.typ, &a.mask, &a.f, &a.drho, &a.desph);
        let dtfm_of = per_type(&a.mass, dtf);
        let body = |k: usize,
                    x: &mut [V3],
                    v: &mut [V3],
                    vest: &mut [V3],
                    rho: &mut [f64],
                    esph: &mut [f64]| {
            let r = k * c..k * c + x.len();
            let (mask, typ, f) = (&mask[r.clone()], &typ[r.clone()], &f[r.clone()]);
            let (drho, desph) = (&drho[r.clone()], &desph[r]);
            for l in 0..x.len() {
                if mask[l] & bit == 0 {
                    continue;
                }
                let dtfm = dtfm_of[typ[l]];
                esph[l] += dtf * desph[l];
                rho[l] += dtf * drho[l];
                let fi = f[l];
                let vi = &mut v[l];
                vest[l] = [
                    vi[0] + 2.0 * dtfm * fi[0],
                    vi[1] + 2.0 * dtfm * fi[1],
                    vi[2] + 2.0 * dtfm * fi[2],
                ];
                let xi = &mut x[l];
                for d in 0..3 {
                    vi[d] += dtfm * fi[d];
                    xi[d] += dtv * vi[d];
                }
            }
        };
        if c >= n {
            body(
                0,
                &mut a.x[..n],
                &mut a.v[..n],
                &mut a.vest[..n],
                &mut a.rho[..n],
                &mut a.esph[..n],
            );
        } else {
            (
                a.x[..n].par_chunks_mut(c),
                a.v[..n].par_chunks_mut(c),
                a.vest[..n].par_chunks_mut(c),
                a.rho[..n].par_chunks_mut(c),
                a.esph[..n].par_chunks_mut(c),
            )
                .into_par_iter()
                .enumerate()
                .for_each(|(k, (x, v, vest, rho, esph))| body(k, x, v, vest, rho, esph));
        }
        Ok(())
    }
    fn final_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        let (dtf, bit) = (self.dtf, self.b.groupbit);
        let c = chunk_len(sim.atoms.nlocal, sim.nthreads);
        let a = &mut sim.atoms;
        let n = a.nlocal;
        let (typ, mask, f, drho, desph) = (&a.typ, &a.mask, &a.f, &a.drho, &a.desph);
        let dtfm_of = per_type(&a.mass, dtf);
        let body = |k: usize, v: &mut [V3], rho: &mut [f64], esph: &mut [f64]| {
            let r = k * c..k * c + v.len();
            let (mask, typ, f) = (&mask[r.clone()], &typ[r.clone()], &f[r.clone()]);
            let (drho, desph) = (&drho[r.clone()], &desph[r]);
            for l in 0..v.len() {
                if mask[l] & bit == 0 {
                    continue;
                }
                let dtfm = dtfm_of[typ[l]];
                let fi = f[l];
                let vi = &mut v[l];
                for d in 0..3 {
                    vi[d] += dtfm * fi[d];
                }
                esph[l] += dtf * desph[l];
                rho[l] += dtf * drho[l];
            }
        };
        if c >= n {
            body(0, &mut a.v[..n], &mut a.rho[..n], &mut a.esph[..n]);
        } else {
            (
                a.v[..n].par_chunks_mut(c),
                a.rho[..n].par_chunks_mut(c),
                a.esph[..n].par_chunks_mut(c),
            )
                .into_par_iter()
                .enumerate()
                .for_each(|(k, (v, rho, esph))| body(k, v, rho, esph));
        }
        Ok(())
    }
}

pub struct FixSphStationary {
    b: FixBase,
    dtf: f64,
}

pub fn create_sph_stationary(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Fix>> {
    sph_args(sim, "sph/stationary", args, "energy and density")?;
    Ok(Box::new(FixSphStationary {
        b: base(sim, id, group, "sph/stationary")?,
        dtf: verlet_steps(sim).1,
    }))
}

impl FixSphStationary {
    fn half(&self, sim: &mut Sim) {
        let (dtf, bit) = (self.dtf, self.b.groupbit);
        let c = chunk_len(sim.atoms.nlocal, sim.nthreads);
        let a = &mut sim.atoms;
        let n = a.nlocal;
        let (mask, drho, desph) = (&a.mask, &a.drho, &a.desph);
        let body = |k: usize, rho: &mut [f64], esph: &mut [f64]| {
            let r = k * c..k * c + rho.len();
            let (mask, drho, desph) = (&mask[r.clone()], &drho[r.clone()], &desph[r]);
            for l in 0..rho.len() {
                if mask[l] & bit != 0 {
                    esph[l] += dtf * desph[l];
                    rho[l] += dtf * drho[l];
                }
            }
        };
        if c >= n {
            body(0, &mut a.rho[..n], &mut a.esph[..n]);
        } else {
            (a.rho[..n].par_chunks_mut(c), a.esph[..n].par_chunks_mut(c))
                .into_par_iter()
                .enumerate()
                .for_each(|(k, (rho, esph))| body(k, rho, esph));
        }
    }
}

impl Fix for FixSphStationary {
    base_methods!();
    fn hooks(&self) -> u32 {
        hook::INITIAL_INTEGRATE | hook::FINAL_INTEGRATE
    }
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        self.reset_dt(sim)
    }
    fn reset_dt(&mut self, sim: &mut Sim) -> CmdResult {
        self.dtf = verlet_steps(sim).1;
        Ok(())
    }
    fn initial_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        self.half(sim);
        Ok(())
    }
    fn final_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        self.half(sim);
        Ok(())
    }
}

pub fn create_nve(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Fix>> {
    no_args("nve", args)?;
    verlet::<Nve>(sim, id, group, "nve")
}

impl FixNve {
    /// `step(atoms, i, dtf/m_i)` for each owned atom of the group, in order.
    fn each_atom(&self, sim: &mut Sim, mut step: impl FnMut(&mut Atoms, usize, f64)) {
        let a = &mut sim.atoms;
        let dtfm_of = per_type(&a.mass, self.dtf);
        for i in 0..a.nlocal {
            if a.mask[i] & self.b.groupbit == 0 {
                continue;
            }
            step(a, i, dtfm_of[a.typ[i]]);
        }
    }
}

impl Fix for FixNve {
    base_methods!();
    fn hooks(&self) -> u32 {
        hook::INITIAL_INTEGRATE | hook::FINAL_INTEGRATE
    }
    verlet_methods!();
    fn initial_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        let dtv = self.dtv;
        self.each_atom(sim, |a, i, dtfm| {
            let f = a.f[i];
            for d in 0..3 {
                a.v[i][d] += dtfm * f[d];
                a.x[i][d] += dtv * a.v[i][d];
            }
        });
        Ok(())
    }
    fn final_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        self.each_atom(sim, |a, i, dtfm| {
            let f = a.f[i];
            for d in 0..3 {
                a.v[i][d] += dtfm * f[d];
            }
        });
        Ok(())
    }
}
