//! `fix ID group wall/region regionID style args ... cutoff` (LAMMPS FixWallRegion): the
//! surface of a region as a wall. Styles harmonic, lj93, lj126, lj1043 (epsilon sigma
//! cutoff) and morse (D0 alpha r0 cutoff); each atom feels every contact within the cutoff
//! (region::surface), along the contact vector. A moving or rotating region is prematched
//! each step. f_ID is the wall energy, f_ID[1..3] the force on the wall (all extensive);
//! `fix_modify energy yes` and `virial yes` as LAMMPS. An atom outside the region, or on its
//! surface, is lmp's error "Particle outside surface of region used in fix wall/region".

use super::api::{hook, Fix, FixBase};
use super::common::{base, base_methods};
use super::wall::{precompute, wall_term, WallKind};
use crate::api::{CmdError, CmdResult};
use crate::engine::system::region::inside;
use crate::engine::system::region_surface::{has_surface, surface, Contact};
use crate::engine::{parse_f64, Sim};

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Style {
    Wall(WallKind),
    Lj1043,
    Morse,
}

pub struct FixWallRegion {
    b: FixBase,
    region: String,
    style: Style,
    epsilon: f64,
    sigma: f64,
    alpha: f64,
    cutoff: f64,
    c: [f64; 7],
    offset: f64,
    /// energy, then the force on the wall (x, y, z)
    ewall: [f64; 4],
    virial: [f64; 6],
    contacts: Vec<Contact>,
    /// the region moves or rotates (its variables are evaluated each step)
    dynamic: bool,
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "wall/region";
    if args.len() < 5 {
        return Err(CmdError::new(
            "Illegal fix wall/region command: missing argument(s)",
        ));
    }
    let rid = &args[0];
    let k = sim.find_region(rid).ok_or_else(|| {
        CmdError::at(
            format!("Region {rid} for fix wall/region does not exist"),
            rid,
        )
    })?;
    let style = match args[1].as_str() {
        "lj93" => Style::Wall(WallKind::Lj93),
        "lj126" => Style::Wall(WallKind::Lj126),
        "harmonic" => Style::Wall(WallKind::Harmonic),
        "lj1043" => Style::Lj1043,
        "morse" => Style::Morse,
        "colloid" => {
            return Err(CmdError::at(
                "Fix wall/region colloid requires atom attribute radius",
                &args[1],
            ))
        }
        w => {
            return Err(CmdError::at(
                format!("Unknown fix wall/region style {w}"),
                w,
            ))
        }
    };
    let (epsilon, alpha, sigma, cutoff) = if style == Style::Morse {
        if args.len() != 6 {
            return Err(CmdError::new("Illegal fix wall/region morse command"));
        }
        (
            parse_f64(&args[2])?,
            parse_f64(&args[3])?,
            parse_f64(&args[4])?,
            parse_f64(&args[5])?,
        )
    } else {
        if args.len() != 5 {
            return Err(CmdError::new("Illegal fix wall/region command"));
        }
        (
            parse_f64(&args[2])?,
            0.0,
            parse_f64(&args[3])?,
            parse_f64(&args[4])?,
        )
    };
    if cutoff <= 0.0 {
        return Err(CmdError::new("Fix wall/region cutoff <= 0.0"));
    }
    let reg = &sim.regions[k];
    if !has_surface(reg) || reg.open {
        return Err(CmdError::at(
            format!(
                "fix wall/region: region {rid} ({}{}) is not supported by dmp (block, sphere, cylinder and plane regions without open faces are)",
                reg.style,
                if reg.open { " with open faces" } else { "" }
            ),
            rid,
        ));
    }
    Ok(Box::new(FixWallRegion {
        b: base(sim, id, group, st)?,
        region: rid.clone(),
        style,
        epsilon,
        sigma,
        alpha,
        cutoff,
        c: [0.0; 7],
        offset: 0.0,
        ewall: [0.0; 4],
        virial: [0.0; 6],
        contacts: Vec::new(),
        dynamic: reg.motion.is_some(),
    }))
}

/// LAMMPS MathSpecial::powint.
fn powint(x: f64, n: i32) -> f64 {
    let mut yy = if n < 0 { 1.0 / x } else { x };
    let mut ww = 1.0;
    let mut nn = n.unsigned_abs();
    while nn != 0 {
        if nn & 1 != 0 {
            ww *= yy;
        }
        nn >>= 1;
        yy *= yy;
    }
    ww
}

impl FixWallRegion {
    /// FixWallRegion::init's coefficients and offset.
    fn coefficients(&mut self) {
        let (eps, sig, cut) = (self.epsilon, self.sigma, self.cutoff);
        match self.style {
            Style::Wall(kind) => {
                let (c, off) = precompute(kind, eps, sig, cut);
                self.c[..4].copy_from_slice(&c);
                self.offset = off;
            }
            Style::Lj1043 => {
                let two_pi = 2.0 * std::f64::consts::PI;
                let sqrt2 = std::f64::consts::SQRT_2;
                let c1 = two_pi * 2.0 / 5.0 * eps * powint(sig, 10);
                let c2 = two_pi * eps * powint(sig, 4);
                let c3 = two_pi * sqrt2 / 3.0 * eps * powint(sig, 3);
                let c4 = 0.61 / sqrt2 * sig;
                self.c = [c1, c2, c3, c4, c1 * 10.0, c2 * 4.0, c3 * 3.0];
                let rinv = 1.0 / cut;
                let r2inv = rinv * rinv;
                let r4inv = r2inv * r2inv;
                self.offset = c1 * r4inv * r4inv * r2inv - c2 * r4inv - c3 * powint(cut + c4, -3);
            }
            Style::Morse => {
                self.c[0] = 2.0 * eps * self.alpha;
                let alpha_dr = -self.alpha * (cut - sig);
                self.offset = eps * ((2.0 * alpha_dr).exp() - 2.0 * alpha_dr.exp());
            }
        }
    }

    /// (fwall, eng) at contact distance r (LAMMPS lj93/lj126/harmonic/lj1043/morse).
    fn term(&self, r: f64) -> (f64, f64) {
        let c = &self.c;
        match self.style {
            Style::Wall(kind) => {
                let cc = [c[0], c[1], c[2], c[3]];
                wall_term(kind, r, self.epsilon, self.cutoff, &cc, self.offset)
            }
            Style::Lj1043 => {
                let rinv = 1.0 / r;
                let r2inv = rinv * rinv;
                let r4inv = r2inv * r2inv;
                let r10inv = r4inv * r4inv * r2inv;
                (
                    c[4] * r10inv * rinv - c[5] * r4inv * rinv - c[6] * powint(r + c[3], -4),
                    c[0] * r10inv - c[1] * r4inv - c[2] * powint(r + c[3], -3) - self.offset,
                )
            }
            Style::Morse => {
                let dr = r - self.sigma;
                let dexp = (-self.alpha * dr).exp();
                (
                    c[0] * (dexp * dexp - dexp),
                    self.epsilon * (dexp * dexp - 2.0 * dexp) - self.offset,
                )
            }
        }
    }
}

impl Fix for FixWallRegion {
    base_methods!();
    fn hooks(&self) -> u32 {
        hook::POST_FORCE | hook::SETUP
    }
    fn evaluates_variables(&self) -> bool {
        self.dynamic
    }
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        if sim.find_region(&self.region).is_none() {
            return Err(CmdError::new(format!(
                "Region {} for fix wall/region does not exist",
                self.region
            )));
        }
        self.coefficients();
        Ok(())
    }
    fn setup(&mut self, sim: &mut Sim) -> CmdResult {
        self.post_force(sim)
    }
    fn post_force(&mut self, sim: &mut Sim) -> CmdResult {
        let k = sim.find_region(&self.region).ok_or_else(|| {
            CmdError::new(format!(
                "Region {} for fix wall/region does not exist",
                self.region
            ))
        })?;
        sim.region_prematch(k)?;
        // LAMMPS v_init(vflag): reset and tallied on steps that tally a virial
        let tally = self.b.virial_flag && sim.virial_step == Some(sim.ntimestep);
        if tally {
            self.virial = [0.0; 6];
        }
        self.ewall = [0.0; 4];
        let mut onflag = false;
        let mut contacts = std::mem::take(&mut self.contacts);
        let reg = &sim.regions[k];
        let a = &mut sim.atoms;
        for i in 0..a.nlocal {
            if a.mask[i] & self.b.groupbit == 0 {
                continue;
            }
            let x = a.x[i];
            if !inside(&sim.regions, reg, x) {
                onflag = true;
                continue;
            }
            surface(reg, x, self.cutoff, &mut contacts);
            for c in &contacts {
                if c.r <= 0.0 {
                    onflag = true;
                    continue;
                }
                let rinv = 1.0 / c.r;
                let (fwall, eng) = self.term(c.r);
                let [delx, dely, delz] = c.del;
                let fx = fwall * delx * rinv;
                let fy = fwall * dely * rinv;
                let fz = fwall * delz * rinv;
                a.f[i][0] += fx;
                a.f[i][1] += fy;
                a.f[i][2] += fz;
                self.ewall[1] -= fx;
                self.ewall[2] -= fy;
                self.ewall[3] -= fz;
                self.ewall[0] += eng;
                if tally {
                    let v = [
                        fx * delx,
                        fy * dely,
                        fz * delz,
                        fx * dely,
                        fx * delz,
                        fy * delz,
                    ];
                    for (s, x) in self.virial.iter_mut().zip(v) {
                        *s += x;
                    }
                }
            }
        }
        self.contacts = contacts;
        if onflag {
            return Err(CmdError::new(
                "Particle outside surface of region used in fix wall/region",
            ));
        }
        Ok(())
    }
    fn scalar(&mut self, _sim: &mut Sim) -> Option<f64> {
        Some(self.ewall[0])
    }
    fn vector(&mut self, _sim: &mut Sim, i: usize) -> Option<f64> {
        (1..=3).contains(&i).then(|| self.ewall[i])
    }
    fn vector_len(&self) -> usize {
        3
    }
    super::wall::wall_energy_methods!();
}
