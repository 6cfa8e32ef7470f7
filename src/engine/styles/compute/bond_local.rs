//! `compute ID group bond/local value ...` (dist dx dy dz engpot force fx fy fz engvib engrot
//! engtrans omega velvib): one row per bond whose two atoms are in the group, in LAMMPS's
//! order (owned atoms in index order, each atom's bond list in order; newton_bond on, so
//! every bond once), as a local vector (one value) or array. A bond turned off (type < 0)
//! still has a row, with energy and force 0; a deleted one (type 0) has none.
//! And `compute ID group nbond/atom [bond/type T]`: the number of (not broken) bonds of each
//! atom in the group, both atoms of a bond counting it (0 outside the group).
use super::api::Compute;
use super::{mass, Base};
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Value {
    Dist,
    Dx,
    Dy,
    Dz,
    EngPot,
    Force,
    Fx,
    Fy,
    Fz,
    EngVib,
    EngRot,
    EngTrans,
    Omega,
    VelVib,
}

impl Value {
    fn parse(w: &str) -> Option<Value> {
        Some(match w {
            "dist" => Value::Dist,
            "dx" => Value::Dx,
            "dy" => Value::Dy,
            "dz" => Value::Dz,
            "engpot" => Value::EngPot,
            "force" => Value::Force,
            "fx" => Value::Fx,
            "fy" => Value::Fy,
            "fz" => Value::Fz,
            "engvib" => Value::EngVib,
            "engrot" => Value::EngRot,
            "engtrans" => Value::EngTrans,
            "omega" => Value::Omega,
            "velvib" => Value::VelVib,
            _ => return None,
        })
    }
    fn uses_velocity(self) -> bool {
        matches!(
            self,
            Value::EngVib | Value::EngRot | Value::EngTrans | Value::Omega | Value::VelVib
        )
    }
}

pub struct BondLocal {
    base: Base,
    values: Vec<Value>,
    /// Rows of the last evaluation, and the step it was made on.
    rows: Vec<Vec<f64>>,
    invoked: Option<u64>,
}

/// `msg` (LAMMPS's error) unless the atom style has bonds.
fn require_bonds(sim: &Sim, msg: &str) -> CmdResult {
    if sim.atoms.style.bonds {
        Ok(())
    } else {
        Err(CmdError::new(msg))
    }
}

pub fn create(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    require_bonds(sim, "Compute bond/local used when bonds are not allowed")?;
    if args.is_empty() {
        return Err(CmdError::new("Illegal compute bond/local command"));
    }
    let base = Base::new(sim, id, "bond/local", group)?;
    let mut values = Vec::new();
    for w in args {
        if let Some(v) = Value::parse(w) {
            values.push(v);
        } else if w.starts_with("v_")
            || w == "set"
            || (w.len() > 1 && w.starts_with('b') && w[1..].bytes().all(|c| c.is_ascii_digit()))
        {
            return Err(CmdError::at(
                format!("compute bond/local value {w} is not supported by dmp"),
                w,
            )
            .hint(
                "dmp has dist dx dy dz engpot force fx fy fz engvib engrot engtrans omega velvib",
            ));
        } else {
            return Err(CmdError::at(
                format!("Unknown compute bond/local keyword: {w}"),
                w,
            ));
        }
    }
    Ok(Box::new(BondLocal {
        base,
        values,
        rows: Vec::new(),
        invoked: None,
    }))
}

impl BondLocal {
    fn evaluate(&mut self, sim: &mut Sim) -> CmdResult {
        if !super::stale(self.invoked, sim) {
            return Ok(());
        }
        let Some(style) = sim.bond.as_ref() else {
            return Err(CmdError::new(
                "No bond style is defined for compute bond/local",
            ));
        };
        self.invoked = Some(sim.ntimestep);
        self.rows.clear();
        let a = &sim.atoms;
        let bit = self.base.groupbit;
        let single = self.values.iter().any(|v| {
            matches!(
                v,
                Value::EngPot | Value::Force | Value::Fx | Value::Fy | Value::Fz
            )
        });
        let velflag = self.values.iter().any(|v| v.uses_velocity());
        let mvv2e = sim.units.mvv2e;
        for i in 0..a.nlocal {
            if a.mask[i] & bit == 0 {
                continue;
            }
            for b in &a.bonds[i] {
                let Some(&j) = a.map.get(&b.partner) else {
                    continue;
                };
                if a.mask[j] & bit == 0 || b.btype == 0 {
                    continue;
                }
                let (xi, xj) = (a.x[i], a.x[j]);
                let d = sim
                    .domain
                    .minimum_image([xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]]);
                let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                let (mut fbond, mut engpot) = (0.0, 0.0);
                let mut kin = [0.0; 5]; // engtrans engvib engrot omegasq vvib
                if b.btype > 0 && single {
                    (fbond, engpot) = style.single(b.btype as usize, rsq);
                }
                if velflag {
                    kin = kinetic(sim, i, j, mvv2e);
                }
                let r = rsq.sqrt();
                let row = self
                    .values
                    .iter()
                    .map(|v| match v {
                        Value::Dist => r,
                        Value::Dx => d[0],
                        Value::Dy => d[1],
                        Value::Dz => d[2],
                        Value::EngPot => engpot,
                        Value::Force => r * fbond,
                        Value::Fx => d[0] * fbond,
                        Value::Fy => d[1] * fbond,
                        Value::Fz => d[2] * fbond,
                        Value::EngTrans => kin[0],
                        Value::EngVib => kin[1],
                        Value::EngRot => kin[2],
                        Value::Omega => kin[3].sqrt(),
                        Value::VelVib => kin[4],
                    })
                    .collect();
                self.rows.push(row);
            }
        }
        Ok(())
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The kinetic parts of a bond (LAMMPS ComputeBondLocal with velflag): translational,
/// vibrational and rotational energy (times mvv2e), omega², and the vibrational velocity,
/// from the stored positions of both owned atoms (atom->map's, no closest image: across a
/// periodic boundary the vectors span the box, as in LAMMPS).
fn kinetic(sim: &Sim, i: usize, j: usize, mvv2e: f64) -> [f64; 5] {
    let a = &sim.atoms;
    let (m1, m2) = (mass(sim, i), mass(sim, j));
    let mt = m1 + m2;
    let inv = 1.0 / mt;
    let (x1, x2, v1, v2) = (a.x[i], a.x[j], a.v[i], a.v[j]);
    let mut xcm = [0.0; 3];
    let mut vcm = [0.0; 3];
    for d in 0..3 {
        xcm[d] = (m1 * x1[d] + m2 * x2[d]) * inv;
        vcm[d] = (m1 * v1[d] + m2 * v2[d]) * inv;
    }
    let engtrans = 0.5 * mt * dot(vcm, vcm);
    // MathExtra::norm3: scale by 1/sqrt(lensq)
    let mut r12 = sub(x2, x1);
    let s = 1.0 / dot(r12, r12).sqrt();
    for c in &mut r12 {
        *c *= s;
    }
    let (dr1, dr2) = (sub(x1, xcm), sub(x2, xcm));
    let (dv1, dv2) = (sub(v1, vcm), sub(v2, vcm));
    let vpar1 = dot(dv1, r12);
    let vpar2 = dot(dv2, r12);
    let engvib = 0.5 * (m1 * vpar1 * vpar1 + m2 * vpar2 * vpar2);
    let vvib = vpar2 - vpar1;
    let inertia = m1 * dot(dr1, dr1) + m2 * dot(dr2, dr2);
    let vrotsq = dot(dv1, dv1) - vpar1 * vpar1;
    let omegasq = vrotsq / dot(dr1, dr1);
    let engrot = 0.5 * inertia * omegasq;
    [
        engtrans * mvv2e,
        engvib * mvv2e,
        engrot * mvv2e,
        omegasq,
        vvib,
    ]
}

impl Compute for BondLocal {
    super::base_methods!(base);
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        self.invoked = None;
        if sim.bond.is_none() {
            return Err(CmdError::new(
                "No bond style is defined for compute bond/local",
            ));
        }
        Ok(())
    }
    fn local_cols(&self) -> Option<usize> {
        Some(if self.values.len() == 1 {
            0
        } else {
            self.values.len()
        })
    }
    fn local(&mut self, sim: &mut Sim, col: Option<usize>) -> CmdResult<Vec<f64>> {
        self.evaluate(sim)?;
        let k = match col {
            None if self.values.len() == 1 => 0,
            Some(c) if c >= 1 && c <= self.values.len() && self.values.len() > 1 => c - 1,
            _ => {
                return Err(CmdError::new(format!(
                    "Compute {} local value is accessed out-of-range",
                    self.base.id
                )))
            }
        };
        Ok(self.rows.iter().map(|r| r[k]).collect())
    }
}

pub struct NBondAtom {
    base: Base,
    btype: Option<i32>,
}

pub fn create_nbond(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    require_bonds(sim, "Compute nbond/atom used in system without bonds")?;
    let base = Base::new(sim, id, "nbond/atom", group)?;
    let mut btype = None;
    let mut i = 0;
    while i < args.len() {
        if args[i] == "bond/type" {
            let w = args.get(i + 1).ok_or_else(|| {
                CmdError::at(
                    "Illegal compute nbond/atom command: missing bond type",
                    &args[i],
                )
            })?;
            btype = Some(crate::engine::parse_i64(w)? as i32);
            i += 2;
        } else {
            return Err(CmdError::at(
                format!("Unknown compute nbond/atom command {}", args[i]),
                &args[i],
            ));
        }
    }
    Ok(Box::new(NBondAtom { base, btype }))
}

impl Compute for NBondAtom {
    super::base_methods!(base);
    fn peratom_cols(&self) -> Option<usize> {
        Some(0)
    }
    fn peratom(&mut self, sim: &mut Sim, _col: Option<usize>) -> CmdResult<Vec<f64>> {
        let a = &sim.atoms;
        let mut n = vec![0.0; a.nlocal];
        for i in 0..a.nlocal {
            for b in &a.bonds[i] {
                if b.btype <= 0 || self.btype.is_some_and(|t| t != b.btype) {
                    continue;
                }
                let Some(&j) = a.map.get(&b.partner) else {
                    continue;
                };
                n[i] += 1.0;
                n[j] += 1.0;
            }
        }
        for i in 0..a.nlocal {
            if a.mask[i] & self.base.groupbit == 0 {
                n[i] = 0.0;
            }
        }
        Ok(n)
    }
}
