//! `fix ID group ave/chunk Nevery Nrepeat Nfreq chunkID values... [keywords]`: per-chunk sums
//! of per-atom values (`vx vy vz fx fy fz density/number density/mass mass temp`, `c_ID`,
//! `c_ID[i]`, `f_ID`, `f_ID[i]`, `v_name`) over the chunks of a compute chunk/atom, sampled every
//! Nevery steps, Nrepeat samples averaged and output every Nfreq steps as a global array
//! (`f_ID[i][j]`) and to an optional file in LAMMPS's format. Keywords `norm all|sample|none`,
//! `ave one|running|window M`, `bias`, `adof`, `cdof`, `file`, `overwrite`, `format`,
//! `title1/2/3`. The arithmetic and its order are LAMMPS's `FixAveChunk::end_of_step`.

mod create;
mod output;

pub use create::create;
pub use output::fmt_shortest;

use super::api::{Fix, FixBase};
use super::ave_time::{nextvalid, Ave, Sampling};
use super::common::{base_methods, sample_hooks};
use crate::api::{CmdError, CmdResult};
use crate::engine::styles::compute::{self, chunk_atom::ChunkAtom, with_chunk};
use crate::engine::Sim;

#[derive(Debug, Clone, PartialEq)]
enum Value {
    V(usize),
    F(usize),
    DensityNumber,
    DensityMass,
    Mass,
    Temp,
    /// `c_`, `f_`, `v_` with the index
    Ref(char, String, Option<usize>),
}

pub struct FixAveChunk {
    b: FixBase,
    nevery: u64,
    nrepeat: u64,
    nfreq: u64,
    idchunk: String,
    values: Vec<Value>,
    densityflag: bool,
    norm_all: bool,
    noscale: bool,
    ave: Ave,
    nwindow: usize,
    bias: Option<String>,
    adof: f64,
    cdof: f64,
    overwrite: bool,
    format: Option<crate::format::Spec>,
    file: Option<std::fs::File>,
    filepos: u64,
    compress: bool,
    ncoord: usize,
    nchunk: usize,
    maxchunk: usize,
    count_one: Vec<f64>,
    count_many: Vec<f64>,
    count_sum: Vec<f64>,
    count_total: Vec<f64>,
    values_one: Vec<Vec<f64>>,
    values_many: Vec<Vec<f64>>,
    values_sum: Vec<Vec<f64>>,
    values_total: Vec<Vec<f64>>,
    count_list: Vec<Vec<f64>>,
    values_list: Vec<Vec<Vec<f64>>>,
    samp: Sampling,
    lockforever: bool,
}

impl FixAveChunk {
    fn nvalues(&self) -> usize {
        self.values.len()
    }

    /// LAMMPS `allocate`: grow the per-chunk arrays to nchunk (totals restart at 0 on growth).
    fn allocate(&mut self) -> CmdResult {
        let (n, nv) = (self.nchunk, self.nvalues());
        if n > self.maxchunk {
            // 4 count and 4 value arrays per chunk, and the window's copies
            let windows = if self.ave == Ave::Window {
                self.nwindow
            } else {
                0
            };
            crate::engine::system::alloc_guard(
                (n as u64)
                    .saturating_mul(nv as u64 + 1)
                    .saturating_mul(4 + windows as u64),
                8,
                "fix ave/chunk: per-chunk values",
            )?;
            self.maxchunk = n;
            for v in [
                &mut self.count_one,
                &mut self.count_many,
                &mut self.count_sum,
                &mut self.count_total,
            ] {
                v.resize(n, 0.0);
            }
            for v in [
                &mut self.values_one,
                &mut self.values_many,
                &mut self.values_sum,
                &mut self.values_total,
            ] {
                v.resize(n, vec![0.0; nv]);
            }
            if self.ave == Ave::Window {
                self.count_list = vec![vec![0.0; n]; self.nwindow];
                self.values_list = vec![vec![vec![0.0; nv]; n]; self.nwindow];
            }
            for m in 0..n {
                self.values_total[m].iter_mut().for_each(|x| *x = 0.0);
                self.count_total[m] = 0.0;
            }
        }
        Ok(())
    }

    /// One sample: per-atom values of `v` for the owned atoms (None: summed from atom data).
    fn ref_values(&self, sim: &mut Sim, v: &Value) -> CmdResult<Vec<f64>> {
        let Value::Ref(kind, id, idx) = v else {
            unreachable!("only references are evaluated")
        };
        compute::peratom_ref(sim, *kind, id, *idx, "Fix ave/chunk", self.b.groupbit)
    }

    fn end_of_step_now(&mut self, sim: &mut Sim) -> CmdResult {
        let step = sim.ntimestep;
        if step != self.samp.nvalid {
            return Ok(());
        }
        self.samp.nvalid_last = Some(self.samp.nvalid);
        let id = self.b.id.clone();
        let idchunk = self.idchunk.clone();
        let chunk_err = || {
            CmdError::new(format!(
                "Chunk/atom compute {idchunk} does not exist or is incorrect style for fix ave/chunk"
            ))
        };
        let nv = self.nvalues();
        if self.samp.irepeat == 0 {
            let (nrepeat, nevery, ave, lockforever) =
                (self.nrepeat, self.nevery, self.ave, self.lockforever);
            let n = with_chunk(sim, &self.idchunk.clone(), |c: &mut ChunkAtom, s| {
                let n = c.setup_chunks(s)?;
                if nrepeat > 1 && ave == Ave::One {
                    c.lock(&id, step as i64, (step + (nrepeat - 1) * nevery) as i64)?;
                } else if (ave == Ave::Running || ave == Ave::Window) && !lockforever {
                    c.lock(&id, step as i64, -1)?;
                }
                Ok::<usize, CmdError>(n)
            })
            .ok_or_else(chunk_err)??;
            if (ave == Ave::Running || ave == Ave::Window) && !lockforever {
                self.lockforever = true;
            }
            self.nchunk = n;
            self.allocate()?;
            for m in 0..self.nchunk {
                self.count_many[m] = 0.0;
                self.count_sum[m] = 0.0;
                self.values_many[m].iter_mut().for_each(|x| *x = 0.0);
            }
        } else if self.densityflag {
            with_chunk(sim, &self.idchunk.clone(), |c, s| {
                c.setup_chunks(s).map(|_| ())
            })
            .ok_or_else(chunk_err)??;
        }
        for m in 0..self.nchunk {
            self.count_one[m] = 0.0;
            self.values_one[m].iter_mut().for_each(|x| *x = 0.0);
        }
        let (ichunk, volume) = with_chunk(sim, &self.idchunk.clone(), |c, s| {
            c.compute_ichunk(s)
                .map(|_| (c.ichunk.clone(), c.chunk_volume_scalar))
        })
        .ok_or_else(chunk_err)??;
        let bit = self.b.groupbit;
        let nlocal = sim.atoms.nlocal;
        let sel: Vec<Option<usize>> = (0..nlocal)
            .map(|i| {
                (sim.atoms.mask[i] & bit != 0 && ichunk[i] > 0).then(|| ichunk[i] as usize - 1)
            })
            .collect();
        for m in sel.iter().flatten() {
            self.count_one[*m] += 1.0;
        }
        for k in 0..nv {
            let v = self.values[k].clone();
            let mass = |i: usize| compute::mass(sim, i);
            match &v {
                Value::V(d) | Value::F(d) => {
                    let a = if matches!(v, Value::V(_)) {
                        &sim.atoms.v
                    } else {
                        &sim.atoms.f
                    };
                    for (i, s) in sel.iter().enumerate() {
                        if let Some(m) = *s {
                            self.values_one[m][k] += a[i][*d];
                        }
                    }
                }
                Value::DensityNumber => {
                    for m in sel.iter().flatten() {
                        self.values_one[*m][k] += 1.0;
                    }
                }
                Value::DensityMass | Value::Mass => {
                    for (i, s) in sel.iter().enumerate() {
                        if let Some(m) = *s {
                            self.values_one[m][k] += mass(i);
                        }
                    }
                }
                Value::Temp => {
                    let vv = &sim.atoms.v;
                    for (i, s) in sel.iter().enumerate() {
                        if let Some(m) = *s {
                            let x = vv[i];
                            self.values_one[m][k] +=
                                (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) * mass(i);
                        }
                    }
                }
                Value::Ref(..) => {
                    let vals = self.ref_values(sim, &v)?;
                    for (i, s) in sel.iter().enumerate() {
                        if let Some(m) = *s {
                            self.values_one[m][k] += vals.get(i).copied().unwrap_or(0.0);
                        }
                    }
                }
            }
        }
        let u = sim.units;
        let (mvv2e, boltz, mv2d) = (u.mvv2e, u.boltz, mv2d(u.name));
        if self.norm_all {
            for m in 0..self.nchunk {
                self.count_many[m] += self.count_one[m];
                for j in 0..nv {
                    self.values_many[m][j] += self.values_one[m][j];
                }
            }
        } else {
            self.count_many[..self.nchunk].copy_from_slice(&self.count_one[..self.nchunk]);
            for m in 0..self.nchunk {
                let cm = self.count_many[m];
                if cm > 0.0 {
                    for j in 0..nv {
                        let one = self.values_one[m][j];
                        let add = match self.values[j] {
                            Value::Temp => mvv2e * one / ((self.cdof + self.adof * cm) * boltz),
                            Value::DensityNumber => one / volume,
                            Value::DensityMass => mv2d * (one / volume),
                            _ if self.noscale => one,
                            _ => one / cm,
                        };
                        self.values_many[m][j] += add;
                    }
                }
                self.count_sum[m] += cm;
            }
        }
        let freq = (self.nevery, self.nrepeat, self.nfreq);
        if !self.samp.epoch_done(step, freq) {
            return Ok(());
        }
        if self.nrepeat > 1 && self.ave == Ave::One {
            with_chunk(sim, &self.idchunk.clone(), |c, _| c.unlock(&id));
        }
        let repeat = self.nrepeat as f64;
        let n = self.nchunk;
        if self.norm_all {
            // a density is normalised by the bin volume at the end of the epoch
            let volume = with_chunk(sim, &self.idchunk.clone(), |c, _| c.chunk_volume_scalar)
                .ok_or_else(chunk_err)?;
            for m in 0..n {
                self.count_sum[m] = self.count_many[m];
                self.values_sum[m].clone_from(&self.values_many[m]);
                let cs = self.count_sum[m];
                if cs > 0.0 {
                    for j in 0..nv {
                        let x = &mut self.values_sum[m][j];
                        match self.values[j] {
                            Value::Temp => {
                                *x *= mvv2e / ((repeat * self.cdof + self.adof * cs) * boltz)
                            }
                            Value::DensityNumber => {
                                *x /= volume;
                                *x /= repeat;
                            }
                            Value::DensityMass => {
                                *x /= volume;
                                *x *= mv2d / repeat;
                            }
                            _ if self.noscale => *x /= repeat,
                            _ => *x /= cs,
                        }
                    }
                }
                self.count_sum[m] /= repeat;
            }
        } else {
            for m in 0..n {
                for j in 0..nv {
                    self.values_sum[m][j] = self.values_many[m][j] / repeat;
                }
                self.count_sum[m] /= repeat;
            }
        }
        match self.ave {
            Ave::One => {
                for m in 0..n {
                    self.values_total[m].clone_from(&self.values_sum[m]);
                    self.count_total[m] = self.count_sum[m];
                }
                self.samp.norm = 1;
            }
            Ave::Running => {
                for m in 0..n {
                    for j in 0..nv {
                        self.values_total[m][j] += self.values_sum[m][j];
                    }
                    self.count_total[m] += self.count_sum[m];
                }
                self.samp.norm += 1;
            }
            Ave::Window => {
                let w = self.samp.iwindow;
                for m in 0..n {
                    for j in 0..nv {
                        self.values_total[m][j] += self.values_sum[m][j];
                        if self.samp.window_full {
                            self.values_total[m][j] -= self.values_list[w][m][j];
                        }
                        self.values_list[w][m][j] = self.values_sum[m][j];
                    }
                    self.count_total[m] += self.count_sum[m];
                    if self.samp.window_full {
                        self.count_total[m] -= self.count_list[w][m];
                    }
                    self.count_list[w][m] = self.count_sum[m];
                }
                self.samp.window_advance(self.nwindow);
            }
        }
        if self.file.is_some() {
            self.write(sim, step)?;
        }
        Ok(())
    }

    /// LAMMPS `compute_array(i, j)` (0-based).
    fn array_value(&mut self, sim: &mut Sim, i: usize, j: usize) -> f64 {
        if self.values_total.is_empty() || i >= self.nchunk {
            return 0.0;
        }
        let colextra = usize::from(self.compress) + self.ncoord;
        if j < colextra {
            let compress = self.compress;
            return with_chunk(sim, &self.idchunk.clone(), |c, _| {
                if compress {
                    if j == 0 {
                        c.chunk_id.get(i).copied().unwrap_or(0) as f64
                    } else {
                        // LAMMPS reads coord[i][j-1] here, by compressed index
                        c.coord(i, j - 1)
                    }
                } else {
                    c.coord(i, j)
                }
            })
            .unwrap_or(0.0);
        }
        if self.samp.norm == 0 {
            return 0.0;
        }
        let nc = self.samp.norm as f64;
        if j == colextra {
            return self.count_total[i] / nc;
        }
        self.values_total[i][j - colextra - 1] / nc
    }
}

/// LAMMPS force->mv2d: mass·volume⁻¹ to density units.
fn mv2d(units: &str) -> f64 {
    match units {
        "real" | "metal" => 1.0 / 0.602214129,
        _ => 1.0,
    }
}

impl Fix for FixAveChunk {
    base_methods!();
    sample_hooks!(end_of_step_now);
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        if with_chunk(sim, &self.idchunk.clone(), |_, _| ()).is_none() {
            return Err(CmdError::new(format!(
                "Chunk/atom compute {} does not exist or is incorrect style for fix ave/chunk",
                self.idchunk
            )));
        }
        for v in &self.values {
            if let Value::Ref('c', id, _) = v {
                if sim.find_compute(id).is_none() {
                    return Err(CmdError::new(format!(
                        "Compute ID {id} for fix ave/chunk does not exist"
                    )));
                }
            }
            if let Value::Ref('f', id, _) = v {
                if sim.find_fix(id).is_none() {
                    return Err(CmdError::new(format!(
                        "Fix ID {id} for fix ave/chunk does not exist"
                    )));
                }
            }
        }
        if self.samp.nvalid < sim.ntimestep {
            self.samp.irepeat = 0;
            self.samp.nvalid = nextvalid(sim.ntimestep, self.nevery, self.nrepeat, self.nfreq, 0);
        }
        Ok(())
    }
    fn array(&mut self, sim: &mut Sim, i: usize, j: usize) -> Option<f64> {
        (j >= 1 && j <= self.array_cols() && i >= 1).then(|| self.array_value(sim, i - 1, j - 1))
    }
    fn global_freq(&self) -> u64 {
        self.nfreq
    }
    fn array_rows_variable(&self) -> bool {
        true
    }
    fn array_cols(&self) -> usize {
        usize::from(self.compress) + self.ncoord + 1 + self.nvalues()
    }
}
