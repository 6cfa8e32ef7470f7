//! `fix ID group addforce fx fy fz [every N] [region R] [energy v_E]` (spec §8).
//!
//! f += (fx, fy, fz) for group atoms (constants, equal- or atom-style variables) on steps
//! that are multiples of N. Scalar f_ID = −Σ F·x_unwrapped (or Σ E with an atom-style energy
//! variable); vector f_ID[1..3] = total force on the atoms before the addition.
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{Fix, FixBase};
use super::common::{
    base, base_methods, min_args, positive_int, unknown_keyword, unwrapped, xyz_force_methods, Val,
    XyzForce,
};
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

pub struct FixAddForce {
    b: FixBase,
    x: XyzForce,
    every: u64,
    energy: Option<Val>,
    /// f_ID: −Σ F·x_unwrapped or Σ E
    eng: f64,
    /// f_ID[1..3]
    foriginal: [f64; 3],
    /// Σ F ⊗ x_unwrapped over the atoms pushed (LAMMPS v_tally), with `fix_modify virial yes`;
    /// tallied on steps whose forces tally a virial, kept from the last such step otherwise.
    virial: [f64; 6],
    /// The same per atom (Fix::v_tally's vatom) on steps compute stress/atom tallies.
    vatom: Vec<[f64; 6]>,
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "addforce";
    min_args(args, 3, st, "fx fy fz [every N] [region R] [energy v_E]")?;
    let x = XyzForce::parse(args, false)?;
    let mut f = FixAddForce {
        b: base(sim, id, group, st)?,
        x,
        every: 1,
        energy: None,
        eng: 0.0,
        foriginal: [0.0; 3],
        virial: [0.0; 6],
        vatom: Vec::new(),
    };
    let mut i = 3;
    while i < args.len() {
        match args[i].as_str() {
            "every" => {
                let w = super::common::arg(args, i + 1, st, "every value")?;
                f.every = positive_int(w, "Illegal fix addforce every value")? as u64;
                i += 2;
            }
            "region" => {
                let w = super::common::arg(args, i + 1, st, "region ID")?;
                f.x.region.set(sim, w, st)?;
                i += 2;
            }
            "energy" => {
                let w = super::common::arg(args, i + 1, st, "energy variable")?;
                if !w.starts_with("v_") {
                    return Err(CmdError::at(
                        "Illegal fix addforce energy value: expected v_name",
                        w,
                    ));
                }
                f.energy = Some(Val::parse(w, false)?);
                i += 2;
            }
            _ => return Err(unknown_keyword(st, &args[i])),
        }
    }
    Ok(Box::new(f))
}

impl Fix for FixAddForce {
    base_methods!();
    xyz_force_methods!();
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        self.x.init_vals(sim, "addforce", true)?;
        if let Some(e) = &mut self.energy {
            e.init(sim, "addforce", true)?;
            if !matches!(e, Val::Var(_, true)) {
                return Err(CmdError::new("Variable for fix addforce is invalid style"));
            }
        }
        self.x.region.init(sim, "addforce")
    }
    fn post_force(&mut self, sim: &mut Sim) -> CmdResult {
        if !sim.ntimestep.is_multiple_of(self.every) {
            return Ok(());
        }
        let bit = self.b.groupbit;
        let (ev, sel) = self.x.eval(sim, bit)?;
        let eatom = match &self.energy {
            Some(e) => Some(e.eval(sim, bit)?),
            None => None,
        };
        self.eng = 0.0;
        self.foriginal = [0.0; 3];
        // LAMMPS v_init(vflag): the virial is reset and tallied on steps that tally one
        let tally = self.b.virial_flag && sim.virial_step == Some(sim.ntimestep);
        if tally {
            self.virial = [0.0; 6];
        }
        // vflag_atom: compute stress/atom tallied the pair virial on this step (v_setup zeroes)
        let tally_atom = tally && sim.vatom.on && sim.vatom.step == Some(sim.ntimestep);
        if tally_atom {
            self.vatom.clear();
            self.vatom.resize(sim.atoms.nlocal, [0.0; 6]);
        }
        // LAMMPS's constant branch subtracts F·x at once, the variable branch term by term
        let variable = self.x.vals.iter().any(|v| matches!(v, Val::Var(..)));
        for i in 0..sim.atoms.nlocal {
            if !sel[i] {
                continue;
            }
            let add = [
                ev[0].get(i).unwrap_or(0.0),
                ev[1].get(i).unwrap_or(0.0),
                ev[2].get(i).unwrap_or(0.0),
            ];
            match &eatom {
                Some(e) => self.eng += e.get(i).unwrap_or(0.0),
                None if variable => {
                    let u = unwrapped(sim, i);
                    for d in 0..3 {
                        self.eng -= add[d] * u[d];
                    }
                }
                None => {
                    let u = unwrapped(sim, i);
                    self.eng -= add[0] * u[0] + add[1] * u[1] + add[2] * u[2];
                }
            }
            if tally {
                let u = unwrapped(sim, i);
                let v = [
                    add[0] * u[0],
                    add[1] * u[1],
                    add[2] * u[2],
                    add[0] * u[1],
                    add[0] * u[2],
                    add[1] * u[2],
                ];
                for k in 0..6 {
                    self.virial[k] += v[k];
                }
                if tally_atom {
                    for k in 0..6 {
                        self.vatom[i][k] += v[k];
                    }
                }
            }
            let f = &mut sim.atoms.f[i];
            for d in 0..3 {
                self.foriginal[d] += f[d];
                f[d] += add[d];
            }
        }
        Ok(())
    }
    fn scalar(&mut self, _sim: &mut Sim) -> Option<f64> {
        Some(self.eng)
    }
    super::common::energy_methods!(eng, virial: true);
    fn virial(&self) -> Option<[f64; 6]> {
        self.b.virial_flag.then_some(self.virial)
    }
    fn virial_atom(&self) -> Option<&[[f64; 6]]> {
        Some(&self.vatom)
    }
}
