//! `compute ID group msd [com yes|no] [average yes|no]` (LAMMPS ComputeMSD): the mean-squared
//! displacement of the group's atoms from their unwrapped positions when the compute was
//! defined (minus the group's center of mass then and now with `com yes`; against the running
//! average position with `average yes`). Global vector of 4: <dx²>, <dy²>, <dz²>, <dr²>.
//! Reference positions are kept by atom ID, so they follow atoms through reordering.
use super::api::Compute;
use super::group_fn::{mass_total, xcm};
use super::{group_count, Base};
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::V3;
use crate::engine::{parse_bool, Sim};
use std::collections::HashMap;

pub struct Msd {
    base: Base,
    com: bool,
    average: bool,
    xoriginal: HashMap<i64, V3>,
    naverage: u64,
    nmsd: usize,
    masstotal: f64,
    /// (step, vector) of the last evaluation (LAMMPS invoked_vector)
    cache: Option<(u64, [f64; 4])>,
}

pub fn create(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    let base = Base::new(sim, id, "msd", group)?;
    let (mut com, mut average) = (false, false);
    let mut i = 0;
    while i < args.len() {
        let kw = args[i].as_str();
        let v = args.get(i + 1).ok_or_else(|| {
            CmdError::at(
                format!("Illegal compute msd {kw} command: missing argument(s)"),
                kw,
            )
        })?;
        match kw {
            "com" => com = parse_bool(v)?,
            "average" => average = parse_bool(v)?,
            _ => {
                return Err(CmdError::at(
                    format!("Unknown compute msd keyword: {kw}"),
                    kw,
                ))
            }
        }
        i += 2;
    }
    let bit = base.groupbit;
    let a = &sim.atoms;
    let mut xoriginal = HashMap::new();
    for i in 0..a.nlocal {
        if a.mask[i] & bit != 0 {
            xoriginal.insert(a.tag[i], sim.domain.unmap(a.x[i], a.image[i]));
        }
    }
    let masstotal = mass_total(sim, bit, None);
    if com {
        let cm = xcm(sim, bit, masstotal, None);
        for x in xoriginal.values_mut() {
            for d in 0..3 {
                x[d] -= cm[d];
            }
        }
    }
    Ok(Box::new(Msd {
        base,
        com,
        average,
        xoriginal,
        naverage: 0,
        nmsd: group_count(sim, bit),
        masstotal,
        cache: None,
    }))
}

impl Msd {
    fn compute_vector(&mut self, sim: &Sim) -> [f64; 4] {
        let bit = self.base.groupbit;
        let cm = if self.com {
            xcm(sim, bit, self.masstotal, None)
        } else {
            [0.0; 3]
        };
        let mut navfac = 0.0;
        if self.average {
            self.naverage += 1;
            navfac = 1.0 / (self.naverage as f64 + 1.0);
        }
        let prd = sim.domain.prd();
        let a = &sim.atoms;
        let mut msd = [0.0; 4];
        for i in 0..a.nlocal {
            if a.mask[i] & bit == 0 {
                continue;
            }
            let img = a.image[i];
            let xt = [
                a.x[i][0] + img[0] as f64 * prd[0] - cm[0],
                a.x[i][1] + img[1] as f64 * prd[1] - cm[1],
                a.x[i][2] + img[2] as f64 * prd[2] - cm[2],
            ];
            let xo = self.xoriginal.entry(a.tag[i]).or_insert([0.0; 3]);
            if self.average {
                let n = self.naverage as f64;
                for d in 0..3 {
                    xo[d] = (xo[d] * n + xt[d]) * navfac;
                }
            }
            let (dx, dy, dz) = (xt[0] - xo[0], xt[1] - xo[1], xt[2] - xo[2]);
            msd[0] += dx * dx;
            msd[1] += dy * dy;
            msd[2] += dz * dz;
            msd[3] += dx * dx + dy * dy + dz * dz;
        }
        if self.nmsd > 0 {
            let n = self.nmsd as f64;
            for m in msd.iter_mut() {
                *m /= n;
            }
        }
        msd
    }
}

impl Compute for Msd {
    fn retag(&mut self, map: &std::collections::HashMap<i64, i64>) {
        crate::engine::styles::retag(&mut self.xoriginal, map);
    }
    super::base_methods!(base);
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        self.nmsd = group_count(sim, self.base.groupbit);
        self.masstotal = mass_total(sim, self.base.groupbit, None);
        self.cache = None;
        Ok(())
    }
    fn vector_len(&self) -> usize {
        4
    }
    fn vector(&mut self, sim: &mut Sim, i: usize) -> CmdResult<f64> {
        if i == 0 || i > 4 {
            return Err(CmdError::new(format!(
                "Compute {} vector is accessed out-of-range",
                self.base.id
            )));
        }
        let v = match self.cache {
            Some((s, v)) if s == sim.ntimestep => v,
            _ => {
                let v = self.compute_vector(sim);
                self.cache = Some((sim.ntimestep, v));
                v
            }
        };
        Ok(v[i - 1])
    }
}
