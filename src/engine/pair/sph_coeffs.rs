//! Coefficient tables shared by the SPH pair styles: per-type-pair cutoff, viscosity (or
//! diffusion), set flags; and the Tait per-type rho0 / c0 / B with LAMMPS's quirk that a
//! `pair_coeff I J` sets them for every type in the I range (spec §5.3).

use crate::api::{CmdError, CmdResult};

#[derive(Debug, Clone, Default)]
pub struct PairTable {
    pub n: usize,
    pub cut: Vec<Vec<f64>>,
    pub cutsq: Vec<Vec<f64>>,
    /// viscosity (taitwater, morris, idealgas, lj) or diffusion coefficient (heatconduction)
    pub coef: Vec<Vec<f64>>,
    pub set: Vec<Vec<bool>>,
    /// 1/h by type pair, set at init: the same division LAMMPS does per pair, done once.
    pub ih: Vec<Vec<f64>>,
}

impl PairTable {
    pub fn new(n: usize) -> Self {
        PairTable {
            n,
            cut: vec![vec![0.0; n + 1]; n + 1],
            cutsq: vec![vec![0.0; n + 1]; n + 1],
            coef: vec![vec![0.0; n + 1]; n + 1],
            set: vec![vec![false; n + 1]; n + 1],
            ih: vec![vec![0.0; n + 1]; n + 1],
        }
    }
    /// Loop i = ilo..ihi, j = max(jlo, i)..jhi as LAMMPS styles do; error if nothing was set.
    pub fn assign(
        &mut self,
        ilo: usize,
        ihi: usize,
        jlo: usize,
        jhi: usize,
        coef: f64,
        cut: f64,
    ) -> CmdResult {
        let mut count = 0;
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                self.coef[i][j] = coef;
                self.cut[i][j] = cut;
                self.set[i][j] = true;
                count += 1;
            }
        }
        if count == 0 {
            return Err(CmdError::new("Incorrect args for pair coefficients"));
        }
        Ok(())
    }
    /// init_one: mirror cut (and coef when `mirror_coef`) to [j][i]; cutsq both ways.
    pub fn init_one(
        &mut self,
        i: usize,
        j: usize,
        style: &str,
        mirror_coef: bool,
    ) -> CmdResult<f64> {
        let (a, b) = (i.min(j), i.max(j));
        if !self.set[a][b] {
            return Err(CmdError::new(format!(
                "All pair {style} coeffs are not set"
            )));
        }
        self.cut[b][a] = self.cut[a][b];
        if mirror_coef {
            self.coef[b][a] = self.coef[a][b];
        }
        let c = self.cut[a][b];
        self.cutsq[a][b] = c * c;
        self.cutsq[b][a] = c * c;
        self.ih[a][b] = 1.0 / c;
        self.ih[b][a] = 1.0 / c;
        Ok(c)
    }
    pub fn is_set(&self, i: usize, j: usize) -> bool {
        let (a, b) = (i.min(j), i.max(j));
        a >= 1 && b <= self.n && self.set[a][b]
    }
}

/// Per-type Tait parameters.
#[derive(Debug, Clone, Default)]
pub struct TaitTypes {
    pub rho0: Vec<f64>,
    pub soundspeed: Vec<f64>,
    pub b: Vec<f64>,
}

impl TaitTypes {
    pub fn new(n: usize) -> Self {
        TaitTypes {
            rho0: vec![0.0; n + 1],
            soundspeed: vec![0.0; n + 1],
            b: vec![0.0; n + 1],
        }
    }
    /// The quirk: every i in the I range gets rho0, c0, B (not the J range).
    pub fn assign(&mut self, ilo: usize, ihi: usize, rho0: f64, c0: f64) {
        for i in ilo..=ihi {
            self.rho0[i] = rho0;
            self.soundspeed[i] = c0;
            self.b[i] = c0 * c0 * rho0 / 7.0;
        }
    }
    /// P/ρ² for one particle, computed as LAMMPS does: t = ρ/ρ0; B (t⁷ − 1)/ρ².
    #[inline(always)]
    pub fn p_over_rho2(&self, typ: usize, rho: f64) -> f64 {
        let tmp = rho / self.rho0[typ];
        let mut f = tmp * tmp * tmp;
        f = self.b[typ] * (f * f * tmp - 1.0) / (rho * rho);
        f
    }
}

/// Parse the numeric arguments of a pair_coeff line, requiring exactly `n` of them.
pub fn args_exact(style: &str, args: &[String], n: usize) -> CmdResult<Vec<f64>> {
    if args.len() != n {
        return Err(CmdError::new(format!(
            "Incorrect args for pair coefficients: pair {style} takes {n} values after I J, got {}",
            args.len()
        )));
    }
    args.iter().map(|a| crate::engine::parse_f64(a)).collect()
}

/// One SPH pair inside its cutoff: separation, types, support, Lucy kernel gradient, masses.
/// Every Lucy-kernel style starts its pair work from this, in LAMMPS's operation order.
pub struct SphPair {
    pub del: [f64; 3],
    pub rsq: f64,
    pub it: usize,
    pub jt: usize,
    pub h: f64,
    pub wfd: f64,
    pub imass: f64,
    pub jmass: f64,
}

impl SphPair {
    /// `None` when r² ≥ h² (no interaction).
    #[inline(always)]
    pub fn new(
        i: usize,
        j: usize,
        r: &super::accum::Read,
        t: &PairTable,
        dim3: bool,
    ) -> Option<SphPair> {
        use super::accum::at;
        let (xi, xj) = (at(r.x, i), at(r.x, j));
        let del = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
        let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
        let (it, jt) = (at(r.typ, i), at(r.typ, j));
        if rsq >= t.cutsq[it][jt] {
            return None;
        }
        let h = t.cut[it][jt];
        Some(SphPair {
            del,
            rsq,
            it,
            jt,
            h,
            wfd: super::kernel::lucy_wfd_ih(h, t.ih[it][jt], rsq, dim3),
            imass: r.mass[it],
            jmass: r.mass[jt],
        })
    }
    /// vest_i − vest_j and its projection on the separation.
    #[inline(always)]
    pub fn vel(&self, i: usize, j: usize, r: &super::accum::Read) -> ([f64; 3], f64) {
        let (vi, vj) = (super::accum::at(r.vest, i), super::accum::at(r.vest, j));
        let vel = [vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]];
        let d = &self.del;
        (vel, d[0] * vel[0] + d[1] * vel[1] + d[2] * vel[2])
    }
}
