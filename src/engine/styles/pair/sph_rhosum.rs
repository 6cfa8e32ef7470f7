//! `pair_style sph/rhosum Nstep` — density by summation with the quadric kernel (not Lucy),
//! every Nstep steps including setup; `pair_coeff I J h` (spec §5.6). Full neighbor list.

use super::api::{PairEnv, PairStyle, PairTally};
use super::gather;
use super::kernel::{quadric_self, quadric_w_ih};
use super::real::{f64x4, lanes};
use super::sph_coeffs::{shared_by_types, sph_table_methods, PairTable};
use super::sym::OptLoop;
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{Lists, NeighList, NEIGHMASK};
use rayon::prelude::*;

#[derive(Default)]
pub struct SphRhoSum {
    pub nstep: u64,
    pub t: PairTable,
    /// `-sf opt`: each pair once from the half list, both densities at once
    pub opt: bool,
    optl: OptLoop,
    /// per type pair (flat, it·(n+1)+jt): (h⁻², C·h⁻³ (3-D) or C·h⁻² (2-D), cut²) for the opt loop
    qp: Vec<[f64; 3]>,
    /// per type: every jt has the same `qp` entry (one splat instead of four lookups)
    uniform: Vec<bool>,
    /// per type: the self term m W(0, h) of the opt loop
    selfw: Vec<f64>,
    /// per type pair (flat): (cut², 1/h, 1/h²) for the exact loop
    qx: Vec<[f64; 3]>,
    /// per type: the (cut², 1/h, 1/h², m_j) all neighbour types share, for the exact loop
    ux: Vec<Option<[f64; 4]>>,
}

impl PairStyle for SphRhoSum {
    sph_table_methods!(coeff "sph/rhosum", 1);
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
    fn init_one(&mut self, i: usize, j: usize) -> CmdResult<f64> {
        self.t.init_one(i, j, "sph/rhosum", false)
    }
    fn full_list(&self) -> bool {
        !self.opt
    }
    fn full_in_exact(&self) -> bool {
        true
    }
    gather::opt_methods!(
        "opt (newton half list, f64x4, coloured chunks; both densities of a pair at once)"
    );
    fn scratch_bytes(&self) -> usize {
        self.optl.bytes() + self.qp.capacity() * 24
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
        if self.opt {
            self.opt_sum(atoms, list, dim3, lists.build_id);
            crate::engine::system::comm::forward_rho(atoms);
            return PairTally::default();
        }
        let t = &self.t;
        // per type pair (flat): cut², 1/h, 1/h² — the division LAMMPS makes per pair, made
        // once (the same operands, so the same bits)
        let n1 = t.n + 1;
        self.qx.clear();
        for it in 0..n1 {
            for jt in 0..n1 {
                let ih = 1.0 / t.cut[it][jt];
                self.qx.push([t.cutsq[it][jt], ih, ih * ih]);
            }
        }
        let qx = &self.qx;
        // per type: the (cut², 1/h, 1/h², m_j) every neighbour type shares, if one
        let um = shared_by_types(&atoms.mass, |m| m.to_bits());
        self.ux.clear();
        self.ux.extend((0..n1).map(|it| {
            let q = shared_by_types(&qx[it * n1..(it + 1) * n1], |q| q.map(f64::to_bits))?;
            Some([q[0], q[1], q[2], um?])
        }));
        let uni = &self.ux;
        let (x, typ, mass) = (&atoms.x, &atoms.typ, &atoms.mass);
        let nlocal = atoms.nlocal;
        let nall = atoms.nall();
        assert!(list.nall <= nall && x.len() >= nall && typ.len() >= nall);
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
                let row = &qx[it * n1..(it + 1) * n1];
                let xi = x[i];
                let js = list.of(i);
                // four neighbours' terms at a time, each lane with LAMMPS's operations, then
                // added to rho one after the other in list order (a lane outside its cutoff
                // adds +0.0, which leaves the positive sum's bits unchanged); a row whose
                // neighbour types all have one cutoff and mass (`uni`) takes them as splats
                let quads = js.len() / 4;
                let xi4 = [0, 1, 2].map(|d| f64x4::splat(xi[d]));
                // `par` behind a `dyn`: inlined into the walk (a generic), the loop spills its
                // registers and runs 1.5x slower (measured: shock3d exact pair 1.11 -> 1.74 s)
                let mut walk = |par: &dyn Fn(&[usize; 4]) -> [f64x4; 4]| {
                    for k in 0..quads {
                        let j: [usize; 4] = std::array::from_fn(|m| {
                            ((js[4 * k + m] & NEIGHMASK) as usize).min(nall - 1)
                        });
                        let c = |d: usize| lanes(x[j[0]][d], x[j[1]][d], x[j[2]][d], x[j[3]][d]);
                        let del = [xi4[0] - c(0), xi4[1] - c(1), xi4[2] - c(2)];
                        let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
                        let [cutsq, ih, ihsq, mj] = par(&j);
                        let w = quadric_w_ih(ih, ihsq, rsq, dim3);
                        let mw = rsq
                            .simd_lt(cutsq)
                            .select(mj * w, f64x4::splat(0.0))
                            .to_array();
                        rho += mw[0];
                        rho += mw[1];
                        rho += mw[2];
                        rho += mw[3];
                    }
                };
                match uni[it] {
                    Some(u) => {
                        let u4 = u.map(f64x4::splat);
                        walk(&|_| u4)
                    }
                    None => walk(&|j| {
                        let jt = j.map(|j| typ[j]);
                        let q = jt.map(|jt| row[jt]);
                        [
                            lanes(q[0][0], q[1][0], q[2][0], q[3][0]),
                            lanes(q[0][1], q[1][1], q[2][1], q[3][1]),
                            lanes(q[0][2], q[1][2], q[2][2], q[3][2]),
                            gather::of4_t(mass, &jt),
                        ]
                    }),
                }
                for &jw in &js[4 * quads..] {
                    let j = (jw & NEIGHMASK) as usize;
                    let jt = typ[j];
                    let xj = x[j];
                    let del = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
                    let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
                    let [cutsq, ih, ihsq] = row[jt];
                    if rsq < cutsq {
                        rho += mass[jt] * quadric_w_ih(ih, ihsq, rsq, dim3);
                    }
                }
                *rho_i = rho;
            });
        crate::engine::system::comm::forward_rho(atoms);
        PairTally::default()
    }
}

impl SphRhoSum {
    /// The opt loop: ρ_i = m_i W(0, h_ii) + Σ_j m_j W(r_ij, h_ij) with each half-list pair
    /// evaluated once for both atoms (the quadric kernel needs no square root), ghosts' sums
    /// taken to their owners (LAMMPS's reverse order), then owned atoms of the list's types
    /// get their new density.
    fn opt_sum(&mut self, atoms: &mut Atoms, list: &NeighList, dim3: bool, build: u64) {
        let t = &self.t;
        let n1 = t.n + 1;
        self.qp.clear();
        for it in 0..n1 {
            for jt in 0..n1 {
                let h = t.cut[it][jt];
                let (ih, ok) = if h > 0.0 {
                    (1.0 / h, true)
                } else {
                    (0.0, false)
                };
                let ihsq = ih * ih;
                let c = if dim3 {
                    2.1541870227086614782e0 * ihsq * ih
                } else {
                    1.5915494309189533576e0 * ihsq
                };
                let cutsq = if ok { t.cutsq[it][jt] } else { -1.0 };
                self.qp.push([ihsq, c, cutsq]);
            }
        }
        let qp = &self.qp;
        self.uniform.clear();
        self.uniform.extend((0..n1).map(|it| {
            shared_by_types(&qp[it * n1..(it + 1) * n1], |q| q.map(f64::to_bits)).is_some()
        }));
        let uniform = &self.uniform;
        let mass = &atoms.mass;
        let m_of = |t: usize| mass.get(t).copied().unwrap_or(0.0);
        let um = shared_by_types(mass, |m| m.to_bits());
        let zero = f64x4::splat(0.0);
        // the row's shares read once per row: its parameters as splats when every j type has
        // the same ones, i's mass
        let row_kernel = |it: usize| {
            let row = &qp[it * n1..(it + 1) * n1];
            let u = uniform[it].then(|| row[1].map(f64x4::splat));
            let mi = f64x4::splat(m_of(it));
            let umass = um.map(f64x4::splat);
            move |jt: [usize; 4], rsq: f64x4| {
                let [ihsq, c, cutsq] = match u {
                    Some(p) => p,
                    // four neighbours of one type (a row away from the other types): one lookup
                    None if jt[0] == jt[1] && jt[1] == jt[2] && jt[2] == jt[3] => {
                        row[jt[0]].map(f64x4::splat)
                    }
                    None => {
                        let q = [row[jt[0]], row[jt[1]], row[jt[2]], row[jt[3]]];
                        [0, 1, 2].map(|k| lanes(q[0][k], q[1][k], q[2][k], q[3][k]))
                    }
                };
                let wf = f64x4::splat(1.0) - rsq * ihsq;
                let wf2 = wf * wf;
                let w = rsq.simd_lt(cutsq).select(wf2 * wf2 * c, zero);
                match umass {
                    Some(m) => {
                        let mw = w * m;
                        (mw, mw)
                    }
                    None => (w * gather::of4_t(mass, &jt), w * mi),
                }
            }
        };
        let sums = self.optl.scalar(build, atoms, list, row_kernel);
        let nlocal = atoms.nlocal;
        for g in (0..atoms.ghost_parent.len()).rev() {
            let s = atoms.ghost_parent[g];
            sums[s] += sums[nlocal + g];
        }
        let skip = &list.skip_type;
        // each type's self term m W(0, h), formed once per type (the same expression, so the
        // same bits, as per atom)
        self.selfw.clear();
        self.selfw.extend((0..=t.n).map(|it| {
            atoms
                .mass
                .get(it)
                .map_or(0.0, |m| m * quadric_self(t.cut[it][it], dim3))
        }));
        let selfw = &self.selfw;
        let n = nlocal.min(list.inum());
        let typ = &atoms.typ[..n];
        let set = |base: usize, rho: &mut [f64]| {
            for (l, r) in rho.iter_mut().enumerate() {
                let it = typ[base + l];
                if skip.is_empty() || !skip[it] {
                    *r = selfw[it] + sums[base + l];
                }
            }
        };
        if rayon::current_num_threads() > 1 && n >= crate::engine::system::PAR_ATOMS {
            // per atom, no sum across atoms: any split gives the same bits
            const C: usize = 4096;
            atoms.rho[..n]
                .par_chunks_mut(C)
                .enumerate()
                .for_each(|(c, r)| set(c * C, r));
        } else {
            set(0, &mut atoms.rho[..n]);
        }
    }
}
