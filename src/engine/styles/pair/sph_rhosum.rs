//! `pair_style sph/rhosum Nstep` — density by summation with the quadric kernel (not Lucy),
//! every Nstep steps including setup; `pair_coeff I J h` (spec §5.6). Full neighbor list.

use super::api::{PairEnv, PairStyle, PairTally};
use super::kernel::{quadric_self, quadric_w};
use super::sph_coeffs::{args_exact, PairTable};
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{Lists, NEIGHMASK};
use rayon::prelude::*;

#[derive(Default)]
pub struct SphRhoSum {
    pub nstep: u64,
    pub t: PairTable,
}

impl PairStyle for SphRhoSum {
    fn name(&self) -> &str {
        "sph/rhosum"
    }
    fn settings(&mut self, args: &[String], ntypes: usize) -> CmdResult {
        if args.len() != 1 {
            return Err("Illegal number of arguments for pair_style sph/rhosum".into());
        }
        let n = crate::engine::parse_i64(&args[0])?;
        if n < 0 {
            return Err(CmdError::at("sph/rhosum Nstep must be >= 0", &args[0]));
        }
        self.nstep = n as u64;
        self.t = PairTable::new(ntypes);
        Ok(())
    }
    fn coeff(
        &mut self,
        ilo: usize,
        ihi: usize,
        jlo: usize,
        jhi: usize,
        args: &[String],
    ) -> CmdResult {
        let v = args_exact("sph/rhosum", args, 1)?;
        self.t.assign(ilo, ihi, jlo, jhi, 0.0, v[0])
    }
    fn init_one(&mut self, i: usize, j: usize) -> CmdResult<f64> {
        self.t.init_one(i, j, "sph/rhosum", false)
    }
    fn is_set(&self, i: usize, j: usize) -> bool {
        self.t.is_set(i, j)
    }
    fn full_list(&self) -> bool {
        true
    }
    fn force_free(&self) -> bool {
        true
    }
    fn compute(&mut self, atoms: &mut Atoms, lists: &Lists, env: &PairEnv) -> PairTally {
        let list = lists.get(self.full_list());
        if self.nstep == 0 || env.ntimestep % self.nstep != 0 {
            return PairTally::default();
        }
        let dim3 = env.dimension == 3;
        let t = &self.t;
        let (x, typ, mass) = (&atoms.x, &atoms.typ, &atoms.mass);
        let nlocal = atoms.nlocal;
        let skip = &list.skip_type;
        let rho = &mut atoms.rho[..nlocal];
        rho.par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each(|(i, rho_i)| {
                let it = typ[i];
                if !skip.is_empty() && skip[it] {
                    return;
                }
                let mut rho = mass[it] * quadric_self(t.cut[it][it], dim3);
                let xi = x[i];
                for &jw in list.of(i) {
                    let j = (jw & NEIGHMASK) as usize;
                    let jt = typ[j];
                    let xj = x[j];
                    let del = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
                    let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
                    if rsq < t.cutsq[it][jt] {
                        rho += mass[jt] * quadric_w(t.cut[it][jt], rsq, dim3);
                    }
                }
                *rho_i = rho;
            });
        crate::engine::system::comm::forward_rho(atoms);
        PairTally::default()
    }
}
