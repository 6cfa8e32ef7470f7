//! `compute ID group pressure temp-ID [ke] [pair] [bond] [virial] [fix]`: scalar
//! P = (dof·kB·T + Σ_{k<d} W_kk)/(d·V)·nktv2p (V = area in 2D) and the 6-vector of the
//! pressure tensor (KE tensor + virial)/V·nktv2p. W sums, as LAMMPS's virial_compute, the
//! pair and bond virial and then each fix's (`Fix::virial`, in fix order).
use super::api::Compute;
use super::temp::{ke_tensor, temp_and_dof};
use super::Base;
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

pub struct Pressure {
    pub base: Base,
    pub temp_id: Option<String>,
    pub ke: bool,
    /// pair, bond, ... virial (keywords pair, bond, angle, ..., virial)
    pub virial: bool,
    /// fix virials (keywords fix, virial)
    pub fixes: bool,
}

pub fn create(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    let base = Base::new(sim, id, "pressure", group)?;
    if base.groupbit != 1 {
        return Err(CmdError::at("Compute pressure must use group all", group));
    }
    let Some(t) = args.first() else {
        return Err(CmdError::new(
            "Illegal compute pressure command: missing temperature compute ID",
        ));
    };
    let temp_id = if t == "NULL" { None } else { Some(t.clone()) };
    let all = args.len() == 1;
    let (mut ke, mut virial, mut fixes) = (all, all, all);
    for a in &args[1..] {
        match a.as_str() {
            "ke" => ke = true,
            "pair" | "bond" | "angle" | "dihedral" | "improper" | "kspace" => virial = true,
            "fix" => fixes = true,
            "virial" => (virial, fixes) = (true, true),
            "pair/hybrid" => virial = true,
            _ => {
                return Err(CmdError::at(
                    format!("Illegal compute pressure command: unknown keyword {a}"),
                    a,
                ))
            }
        }
    }
    if ke && temp_id.is_none() {
        return Err(CmdError::new(
            "Compute pressure requires temperature ID to include kinetic energy",
        ));
    }
    Ok(Box::new(Pressure {
        base,
        temp_id,
        ke,
        virial,
        fixes,
    }))
}

impl Pressure {
    fn check_temp(&self, sim: &Sim) -> CmdResult {
        if let Some(t) = &self.temp_id {
            if sim.find_compute(t).is_none() {
                return Err(CmdError::at(
                    format!("Could not find compute pressure temperature ID {t}"),
                    t,
                ));
            }
        }
        Ok(())
    }
    /// The virial of the current step. During a run it exists only on the steps it was tallied
    /// for (LAMMPS's vflag schedule); reading it on another step is LAMMPS's error too.
    fn tallied_virial(&self, sim: &Sim) -> CmdResult<[f64; 6]> {
        if !self.virial && !self.fixes {
            return Ok([0.0; 6]);
        }
        if sim.in_run && sim.virial_step.is_some_and(|s| s != sim.ntimestep) {
            return Err(CmdError::new(format!(
                "Virial was not tallied on needed timestep (compute {} at step {}; the virial is tallied on thermo, dump and due end-of-step fix steps)",
                self.base.id, sim.ntimestep
            )));
        }
        let mut w = if self.virial { sim.virial } else { [0.0; 6] };
        if self.fixes {
            for v in sim.fixes.iter().flatten().filter_map(|f| f.virial()) {
                for k in 0..6 {
                    w[k] += v[k];
                }
            }
        }
        Ok(w)
    }
    fn inv_volume(sim: &Sim) -> f64 {
        let p = sim.domain.prd();
        if sim.domain.dimension == 2 {
            1.0 / (p[0] * p[1])
        } else {
            1.0 / (p[0] * p[1] * p[2])
        }
    }
}

impl Compute for Pressure {
    super::base_methods!(base);
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        self.check_temp(sim)
    }
    fn has_scalar(&self) -> bool {
        true
    }
    fn vector_len(&self) -> usize {
        6
    }
    fn scalar(&mut self, sim: &mut Sim) -> CmdResult<f64> {
        self.check_temp(sim)?;
        let d = sim.domain.dimension;
        let w = self.tallied_virial(sim)?;
        let kin = match (&self.temp_id, self.ke) {
            (Some(t), true) => {
                let (t, dof) = temp_and_dof(sim, t)?;
                dof * sim.units.boltz * t
            }
            _ => 0.0,
        };
        let inv = Self::inv_volume(sim);
        Ok(if d == 3 {
            (kin + w[0] + w[1] + w[2]) / 3.0 * inv * sim.units.nktv2p
        } else {
            (kin + w[0] + w[1]) / 2.0 * inv * sim.units.nktv2p
        })
    }
    fn vector(&mut self, sim: &mut Sim, i: usize) -> CmdResult<f64> {
        if i == 0 || i > 6 {
            return Err(CmdError::new(format!(
                "Compute {} vector is accessed out-of-range",
                self.base.id
            )));
        }
        self.check_temp(sim)?;
        let w = self.tallied_virial(sim)?;
        let kt = match (&self.temp_id, self.ke) {
            (Some(t), true) => {
                let bit = sim
                    .find_compute(t)
                    .and_then(|k| sim.computes[k].as_ref().map(|c| c.groupbit()))
                    .unwrap_or(1);
                ke_tensor(sim, bit)
            }
            _ => [0.0; 6],
        };
        if sim.domain.dimension == 2 && matches!(i, 3 | 5 | 6) {
            return Ok(0.0);
        }
        Ok((kt[i - 1] + w[i - 1]) * Self::inv_volume(sim) * sim.units.nktv2p)
    }
}
