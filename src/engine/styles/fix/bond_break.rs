//! `fix ID group bond/break N btype Rmax [prob fraction seed]` (LAMMPS MC package, spec §7.4).
//!
//! At post_integrate on steps divisible by N: each atom picks its longest bond of type btype
//! with r² > Rmax² (both atoms in the group); a bond breaks when its two atoms picked each
//! other (and, with `prob`, the smaller-ID atom's uniform draw is < fraction). Broken bonds
//! leave the bond list and the 1-2 specials, 1-3/1-4 specials are rebuilt and a neighbor
//! rebuild is forced on the same step. f_ID[1] = bonds broken at the last check, f_ID[2] =
//! cumulative.
#![allow(clippy::needless_range_loop)]

use super::api::{hook, Fix, FixBase};
use crate::api::{CmdError, CmdResult};
use crate::engine::{parse_f64, parse_i64, Sim};
use crate::input::variables::RanMars;

pub struct FixBondBreak {
    b: FixBase,
    nevery: u64,
    btype: i32,
    cutsq: f64,
    fraction: f64,
    rng: Option<RanMars>,
    breakcount: u64,
    breakcount_total: u64,
}

fn illegal(why: &str) -> CmdError {
    CmdError::new(format!("Illegal fix bond/break command: {why}"))
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    if !sim.atoms.style.molecular {
        return Err(CmdError::new(
            "Cannot use fix bond/break with non-molecular systems",
        ));
    }
    if args.len() < 3 {
        return Err(illegal("expected N btype Rmax [prob fraction seed]"));
    }
    let nevery =
        super::common::positive_int(&args[0], "Illegal fix bond/break command: N must be > 0")?;
    let btype = parse_i64(&args[1])?;
    if btype < 1 || btype as usize > sim.atoms.nbondtypes {
        return Err(CmdError::at(
            "Invalid bond type in fix bond/break command",
            &args[1],
        ));
    }
    let cutoff = parse_f64(&args[2])?;
    if cutoff < 0.0 {
        return Err(CmdError::at(
            "Illegal fix bond/break command: Rmax must be >= 0",
            &args[2],
        ));
    }
    let mut fraction = 1.0;
    let mut seed = 12345i64;
    let mut i = 3;
    while i < args.len() {
        if args[i] == "prob" {
            if i + 3 > args.len() {
                return Err(illegal("prob needs fraction and seed"));
            }
            fraction = parse_f64(&args[i + 1])?;
            seed = parse_i64(&args[i + 2])?;
            if !(0.0..=1.0).contains(&fraction) {
                return Err(CmdError::at(
                    "Illegal fix bond/break command: fraction must be in 0..1",
                    &args[i + 1],
                ));
            }
            if seed <= 0 || seed > i32::MAX as i64 {
                return Err(CmdError::at(
                    "Illegal fix bond/break command: seed must be a positive integer",
                    &args[i + 2],
                ));
            }
            i += 3;
        } else {
            return Err(CmdError::at(
                format!(
                    "Illegal fix bond/break command: unknown keyword {}",
                    args[i]
                ),
                &args[i],
            ));
        }
    }
    Ok(Box::new(FixBondBreak {
        b: FixBase {
            id: id.to_string(),
            style: "bond/break".to_string(),
            group: group.to_string(),
            groupbit: sim.find_group(group)?,
            energy_flag: false,
            virial_flag: false,
        },
        nevery: nevery as u64,
        btype: btype as i32,
        cutsq: cutoff * cutoff,
        fraction,
        // LAMMPS seeds RanMars with seed + rank (rank 0 here)
        rng: Some(RanMars::new(seed as i32)),
        breakcount: 0,
        breakcount_total: 0,
    }))
}

impl FixBondBreak {
    /// One check: returns the number of bonds broken.
    pub fn check(&mut self, sim: &mut Sim) -> u64 {
        let a = &mut sim.atoms;
        a.rebuild_map();
        let nall = a.nall();
        let nlocal = a.nlocal;
        let mut partner = vec![0i64; nall];
        let mut distsq = vec![0.0f64; nall];
        for &(i1, i2, t) in &sim.neighbor.bondlist {
            if a.mask[i1] & self.b.groupbit == 0
                || a.mask[i2] & self.b.groupbit == 0
                || t != self.btype
            {
                continue;
            }
            let (x1, x2) = (a.x[i1], a.x[i2]);
            let d = [x1[0] - x2[0], x1[1] - x2[1], x1[2] - x2[2]];
            let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            if rsq <= self.cutsq {
                continue;
            }
            if rsq > distsq[i1] {
                partner[i1] = a.tag[i2];
                distsq[i1] = rsq;
            }
            if rsq > distsq[i2] {
                partner[i2] = a.tag[i1];
                distsq[i2] = rsq;
            }
        }
        // reverse comm: ghosts hand their candidate to the owner
        // (LAMMPS's order: last ghost first, each into the atom it was copied from)
        for g in (0..(nall - nlocal)).rev() {
            let (k, s) = (nlocal + g, a.ghost_parent[g]);
            if distsq[k] > distsq[s] {
                partner[s] = partner[k];
                distsq[s] = distsq[k];
            }
        }
        let mut probability = vec![0.0f64; nlocal];
        if self.fraction < 1.0 {
            if let Some(rng) = self.rng.as_mut() {
                for i in 0..nlocal {
                    if partner[i] != 0 {
                        probability[i] = rng.uniform();
                    }
                }
            }
        }
        let mut nbreak = 0;
        for i in 0..nlocal {
            if partner[i] == 0 {
                continue;
            }
            let Some(&j) = a.map.get(&partner[i]) else {
                continue;
            };
            if partner[j] != a.tag[i] {
                continue;
            }
            if self.fraction < 1.0 {
                let p = if a.tag[i] < a.tag[j] {
                    probability[i]
                } else {
                    probability[j]
                };
                if p >= self.fraction {
                    continue;
                }
            }
            // drop the bond if i stores it (order of the rest kept)
            if let Some(m) = a.bonds[i].iter().position(|b| b.partner == partner[i]) {
                a.bonds[i].remove(m);
            }
            // drop j from i's 1-2 specials
            if let Some(m) = a.special[i][..a.nspecial[i][0]]
                .iter()
                .position(|&t| t == partner[i])
            {
                a.special[i].remove(m);
                let ns = &mut a.nspecial[i];
                ns[0] -= 1;
                ns[1] -= 1;
                ns[2] -= 1;
            }
            if a.tag[i] < a.tag[j] {
                nbreak += 1;
            }
        }
        nbreak
    }
}

impl Fix for FixBondBreak {
    super::common::base_methods!();
    fn hooks(&self) -> u32 {
        hook::POST_INTEGRATE
    }
    fn nevery(&self) -> u64 {
        self.nevery
    }
    fn post_integrate(&mut self, sim: &mut Sim) -> CmdResult {
        if !sim.ntimestep.is_multiple_of(self.nevery) {
            return Ok(());
        }
        let n = self.check(sim);
        self.breakcount = n;
        self.breakcount_total += n;
        if n > 0 {
            sim.force_reneighbor = true;
            crate::engine::styles::bond::special::build(sim, false);
        }
        Ok(())
    }
    fn vector(&mut self, _sim: &mut Sim, i: usize) -> Option<f64> {
        match i {
            1 => Some(self.breakcount as f64),
            2 => Some(self.breakcount_total as f64),
            _ => None,
        }
    }
    fn vector_len(&self) -> usize {
        2
    }
}
