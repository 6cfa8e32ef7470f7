//! `compute ID group reduce/chunk chunkID sum|min|max input1 input2 ...`: per-atom values
//! (`c_ID`, `c_ID[i]`, `f_ID`, `f_ID[i]`, `v_name`) reduced over the atoms of each chunk of a
//! compute chunk/atom. One input: a global vector of Nchunk values (`c_ID[i]`); several: a
//! global array Nchunk x inputs (`c_ID[i][j]`); a row past the current Nchunk is an error, as
//! in LAMMPS. Chunks with no atom keep the initial value (0, +1e20,
//! -1e20).

use super::api::Compute;
use super::{parse_ref, peratom_ref, with_chunk, Base};
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    Sum,
    Min,
    Max,
}

pub struct ReduceChunk {
    b: Base,
    idchunk: String,
    mode: Mode,
    inputs: Vec<(char, String, Option<usize>)>,
    /// per chunk, per input
    values: Vec<Vec<f64>>,
    /// the step `values` were computed on (LAMMPS invoked_vector/invoked_array)
    invoked: Option<u64>,
}

pub fn create(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    if args.len() < 3 {
        let msg = "Illegal compute reduce/chunk command: missing argument(s)";
        return Err(CmdError::at_opt(msg, args.last()));
    }
    let idchunk = args[0].clone();
    if with_chunk(sim, &idchunk, |_, _| ()).is_none() {
        return Err(CmdError::at(
            format!("Chunk/atom compute {idchunk} does not exist or is incorrect style for compute reduce/chunk"),
            &idchunk,
        ));
    }
    let mode = match args[1].as_str() {
        "sum" => Mode::Sum,
        "min" => Mode::Min,
        "max" => Mode::Max,
        w => {
            return Err(CmdError::at(
                format!("Unknown compute reduce/chunk mode: {w}"),
                w,
            ))
        }
    };
    let mut inputs = Vec::new();
    for w in &args[2..] {
        let r = parse_ref(w).filter(|(k, _, _)| matches!(k, 'c' | 'f' | 'v'));
        let Some((kind, name, idx)) = r else {
            return Err(CmdError::at(
                format!("Illegal compute reduce/chunk argument: {w}"),
                w,
            ));
        };
        match kind {
            'c' => {
                let Some(k) = sim.find_compute(&name) else {
                    return Err(CmdError::at(
                        format!("Compute ID {name} for compute reduce/chunk does not exist"),
                        w,
                    ));
                };
                let cols = sim.computes[k].as_ref().and_then(|c| c.peratom_cols());
                let bad = match (cols, idx) {
                    (None, _) => Some("does not calculate per-atom values"),
                    (Some(n), None) if n > 0 => Some("does not calculate a per-atom vector"),
                    (Some(0), Some(_)) => Some("does not calculate a per-atom array"),
                    (Some(n), Some(i)) if i > n => Some("array is accessed out-of-range"),
                    _ => None,
                };
                if let Some(why) = bad {
                    return Err(CmdError::at(
                        format!("Compute reduce/chunk compute {name} {why}"),
                        w,
                    ));
                }
            }
            'f' => {
                if sim.find_fix(&name).is_none() {
                    return Err(CmdError::at(
                        format!("Fix ID {name} for compute reduce/chunk does not exist"),
                        w,
                    ));
                }
            }
            _ => match sim.var_style(&name) {
                None => {
                    return Err(CmdError::at(
                        format!("Variable name {name} for compute reduce/chunk does not exist"),
                        w,
                    ))
                }
                Some(crate::input::variables::VarStyle::Atom) => {}
                Some(_) => {
                    return Err(CmdError::at(
                        format!("Compute reduce/chunk variable {name} is not atom-style variable"),
                        w,
                    ))
                }
            },
        }
        inputs.push((kind, name, idx));
    }
    Ok(Box::new(ReduceChunk {
        b: Base::new(sim, id, "reduce/chunk", group)?,
        idchunk,
        mode,
        inputs,
        values: Vec::new(),
        invoked: None,
    }))
}

impl ReduceChunk {
    fn evaluate(&mut self, sim: &mut Sim) -> CmdResult {
        if !super::stale(self.invoked, sim) {
            return Ok(());
        }
        self.invoked = Some(sim.ntimestep);
        let id = self.idchunk.clone();
        let (nchunk, ichunk) = with_chunk(sim, &id, |c, s| -> CmdResult<(usize, Vec<i64>)> {
            let n = c.setup_chunks(s)?;
            c.compute_ichunk(s)?;
            Ok((n, c.ichunk.clone()))
        })
        .ok_or_else(|| {
            CmdError::new(format!(
                "Chunk/atom compute {id} does not exist or is incorrect style for compute reduce/chunk"
            ))
        })??;
        let init = match self.mode {
            Mode::Sum => 0.0,
            Mode::Min => 1.0e20,
            Mode::Max => -1.0e20,
        };
        let nv = self.inputs.len();
        crate::engine::system::alloc_guard(
            (nchunk as u64).saturating_mul(nv as u64 + 1),
            8,
            "compute reduce/chunk: per-chunk values",
        )?;
        self.values = vec![vec![init; nv]; nchunk];
        let bit = self.b.groupbit;
        for m in 0..nv {
            let (kind, name, idx) = self.inputs[m].clone();
            let vals = peratom_ref(sim, kind, &name, idx, "Compute reduce/chunk", bit)?;
            for i in 0..sim.atoms.nlocal {
                if sim.atoms.mask[i] & bit == 0 || ichunk[i] < 1 {
                    continue;
                }
                let one = &mut self.values[ichunk[i] as usize - 1][m];
                let two = vals.get(i).copied().unwrap_or(0.0);
                match self.mode {
                    Mode::Sum => *one += two,
                    Mode::Min if two < *one => *one = two,
                    Mode::Max if two > *one => *one = two,
                    _ => {}
                }
            }
        }
        Ok(())
    }
}

impl ReduceChunk {
    /// Row i (1-based) of the current Nchunk rows; past them an error, as LAMMPS's
    /// "compute vector/array is accessed out-of-range".
    fn row(&self, i: usize) -> CmdResult<&Vec<f64>> {
        let what = if self.inputs.len() == 1 {
            "vector"
        } else {
            "array"
        };
        self.values.get(i.wrapping_sub(1)).ok_or_else(|| {
            CmdError::new(format!(
                "Compute {} {what} is accessed out-of-range: row {i} of {}",
                self.b.id,
                self.values.len()
            ))
        })
    }
}

impl Compute for ReduceChunk {
    super::base_methods!(b);
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        self.invoked = None;
        if with_chunk(sim, &self.idchunk.clone(), |_, _| ()).is_none() {
            return Err(CmdError::new(format!(
                "Chunk/atom compute {} does not exist or is incorrect style for compute reduce/chunk",
                self.idchunk
            )));
        }
        Ok(())
    }
    fn vector_len(&self) -> usize {
        if self.inputs.len() == 1 {
            self.values.len().max(1)
        } else {
            0
        }
    }
    fn vector_variable(&self) -> bool {
        self.inputs.len() == 1
    }
    fn array_rows_variable(&self) -> bool {
        self.inputs.len() > 1
    }
    fn rows_now(&mut self, sim: &mut Sim, _array: bool) -> CmdResult<usize> {
        self.evaluate(sim)?;
        Ok(self.values.len())
    }
    fn vector(&mut self, sim: &mut Sim, i: usize) -> CmdResult<f64> {
        if self.inputs.len() != 1 {
            return Err(format!("Compute {} does not calculate a vector", self.b.id).into());
        }
        self.evaluate(sim)?;
        self.row(i).map(|r| r[0])
    }
    fn array_cols(&self) -> usize {
        if self.inputs.len() > 1 {
            self.inputs.len()
        } else {
            0
        }
    }
    fn array(&mut self, sim: &mut Sim, i: usize, j: usize) -> CmdResult<f64> {
        self.evaluate(sim)?;
        self.row(i).map(|r| r[j - 1])
    }
}
