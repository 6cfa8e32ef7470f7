//! `compute ID group reduce mode input1 input2 ...` and
//! `compute ID group reduce/region region-ID mode inputs...`: reduce per-atom quantities
//! (x y z vx vy vz fx fy fz, c_ID, c_ID[i], f_ID, f_ID[i], v_name) over the group to one
//! scalar (one input) or a vector (several). sum/sumsq/sumabs are extensive.
use super::api::Compute;
use super::{atom_prop, parse_ref, peratom_ref, Base};
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    Sum,
    Min,
    Max,
    Ave,
    SumSq,
    AveSq,
    SumAbs,
    AveAbs,
}

#[derive(Debug, Clone)]
enum Input {
    Prop(String),
    Ref(char, String, Option<usize>),
}

pub struct Reduce {
    pub base: Base,
    pub region: Option<String>,
    pub mode: Mode,
    inputs: Vec<Input>,
    /// `replace i j`: report the value of input i at the atom where input j is min/max.
    replace: Vec<Option<usize>>,
    /// `inputs local`: the inputs are local vectors/columns (compute bond/local), reduced over
    /// every row (the group plays no part), `ave` dividing by the row count.
    local: bool,
}

pub fn create(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    build(sim, id, group, args, None)
}

pub fn create_region(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    let Some(r) = args.first() else {
        return Err(CmdError::new(
            "Illegal compute reduce/region command: missing region ID",
        ));
    };
    if sim.find_region(r).is_none() {
        return Err(CmdError::at(
            format!("Region {r} for compute reduce/region does not exist"),
            r,
        ));
    }
    build(sim, id, group, &args[1..], Some(r.clone()))
}

fn build(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
    region: Option<String>,
) -> CmdResult<Box<dyn Compute>> {
    let style = if region.is_some() {
        "reduce/region"
    } else {
        "reduce"
    };
    let base = Base::new(sim, id, style, group)?;
    // ComputeReduce expands wildcards first (utils::expand_args, mode 1): c_ID[*] of a
    // per-atom or local array is one input per column
    let expanded = crate::engine::styles::expand::expand_args(sim, args, true)?;
    let args = &expanded[..];
    if args.len() < 2 {
        return Err(CmdError::new(format!(
            "Illegal compute {style} command: missing argument(s)"
        )));
    }
    let mode = match args[0].as_str() {
        "sum" => Mode::Sum,
        "min" => Mode::Min,
        "max" => Mode::Max,
        "ave" => Mode::Ave,
        "sumsq" => Mode::SumSq,
        "avesq" => Mode::AveSq,
        "sumabs" => Mode::SumAbs,
        "aveabs" => Mode::AveAbs,
        m => {
            return Err(CmdError::at(
                format!("Unknown compute {style} mode: {m}"),
                m,
            ))
        }
    };
    // lmp reads the keywords before it checks the inputs: `inputs local` may follow them
    let local = args.windows(2).any(|w| w[0] == "inputs" && w[1] == "local");
    let mut inputs = Vec::new();
    let mut k = 1;
    let mut replace_pairs = Vec::new();
    while k < args.len() {
        let w = &args[k];
        match w.as_str() {
            "replace" => {
                let (Some(a), Some(b)) = (args.get(k + 1), args.get(k + 2)) else {
                    return Err(CmdError::new(format!(
                        "Illegal compute {style} replace: missing argument(s)"
                    )));
                };
                let a = crate::engine::parse_usize(a)?;
                let b = crate::engine::parse_usize(b)?;
                replace_pairs.push((a, b));
                k += 3;
                continue;
            }
            "inputs" => {
                match args.get(k + 1).map(|s| s.as_str()) {
                    Some("peratom" | "local") => {}
                    Some(o) => {
                        return Err(CmdError::at(
                            format!("compute {style} inputs {o} is not supported by dmp"),
                            o,
                        ))
                    }
                    None => {
                        return Err(CmdError::new(format!(
                            "Illegal compute {style} inputs: missing argument"
                        )))
                    }
                }
                k += 2;
                continue;
            }
            _ => {}
        }
        if !local
            && matches!(
                w.as_str(),
                "x" | "y" | "z" | "vx" | "vy" | "vz" | "fx" | "fy" | "fz"
            )
        {
            inputs.push(Input::Prop(w.clone()));
        } else if let Some((kind @ ('c' | 'f' | 'v'), rid, idx)) = parse_ref(w) {
            match kind {
                'c' => {
                    let Some(ci) = sim.find_compute(&rid) else {
                        return Err(CmdError::at(
                            format!("Compute ID {rid} for compute {style} does not exist"),
                            w,
                        ));
                    };
                    if local {
                        check_local(sim, ci, &rid, idx, style, w)?;
                    } else if sim.computes[ci]
                        .as_ref()
                        .and_then(|c| c.peratom_cols())
                        .is_none()
                    {
                        return Err(CmdError::at(
                            format!(
                                "Compute {style} compute {rid} does not calculate per-atom values"
                            ),
                            w,
                        ));
                    }
                }
                'f' if local => {
                    return Err(CmdError::at(
                        format!("compute {style} inputs local of a fix is not supported by dmp"),
                        w,
                    ))
                }
                'v' if local => {
                    return Err(CmdError::at(
                        format!("Compute {style} inputs must be all local"),
                        w,
                    ))
                }
                'f' => {
                    if sim.find_fix(&rid).is_none() {
                        return Err(CmdError::at(
                            format!("Fix ID {rid} for compute {style} does not exist"),
                            w,
                        ));
                    }
                }
                _ => {
                    if sim.var_style(&rid).is_none() {
                        return Err(CmdError::at(
                            format!("Variable name {rid} for compute {style} does not exist"),
                            w,
                        ));
                    }
                }
            }
            inputs.push(Input::Ref(kind, rid, idx));
        } else {
            return Err(CmdError::at(
                format!("Illegal compute {style} command: unknown input {w}"),
                w,
            ));
        }
        k += 1;
    }
    if inputs.is_empty() {
        return Err(CmdError::new(format!(
            "Illegal compute {style} command: no inputs"
        )));
    }
    let mut replace = vec![None; inputs.len()];
    for (a, b) in replace_pairs {
        if a == 0 || b == 0 || a > inputs.len() || b > inputs.len() {
            return Err(CmdError::new(format!(
                "Illegal compute {style} replace: out-of-range input index"
            )));
        }
        if !matches!(mode, Mode::Min | Mode::Max) {
            return Err(CmdError::new(format!(
                "Compute {style} replace requires min or max mode"
            )));
        }
        replace[a - 1] = Some(b - 1);
    }
    Ok(Box::new(Reduce {
        base,
        region,
        mode,
        inputs,
        replace,
        local,
    }))
}

/// An `inputs local` compute reference: the compute has local values of the right shape.
fn check_local(
    sim: &Sim,
    ci: usize,
    rid: &str,
    idx: Option<usize>,
    style: &str,
    w: &str,
) -> CmdResult {
    let cols = sim.computes[ci].as_ref().and_then(|c| c.local_cols());
    let msg = match (cols, idx) {
        (None, _) => format!("Compute {style} compute {rid} does not calculate local values"),
        (Some(0), Some(_)) => {
            format!("Compute {style} compute {rid} does not calculate a local array")
        }
        (Some(n), None) if n > 0 => {
            format!("Compute {style} compute {rid} does not calculate a local vector")
        }
        (Some(n), Some(k)) if k > n => {
            format!("Compute {style} compute {rid} array is accessed out-of-range")
        }
        _ => return Ok(()),
    };
    Err(CmdError::at(msg, w))
}

impl Reduce {
    fn values(&self, sim: &mut Sim, m: usize) -> CmdResult<Vec<f64>> {
        if let (true, Input::Ref('c', id, idx)) = (self.local, &self.inputs[m]) {
            let ci = sim.find_compute(id).ok_or_else(|| {
                CmdError::new(format!("Compute ID {id} for compute reduce does not exist"))
            })?;
            let idx = *idx;
            return sim
                .with_compute(ci, |c, s| c.local(s, idx))
                .unwrap_or_else(|| Err(CmdError::new(format!("compute {id} refers to itself"))));
        }
        match &self.inputs[m] {
            Input::Prop(p) => Ok((0..sim.atoms.nlocal)
                .map(|i| atom_prop(sim, p, i).unwrap_or(0.0))
                .collect()),
            Input::Ref(kind, id, idx) => peratom_ref(
                sim,
                *kind,
                id,
                *idx,
                &format!("compute {}", self.base.style),
                self.base.groupbit,
            ),
        }
    }

    fn selected(&self, sim: &mut Sim) -> CmdResult<Vec<bool>> {
        let bit = self.base.groupbit;
        let reg = match &self.region {
            Some(r) => Some(sim.find_region(r).ok_or_else(|| {
                CmdError::at(
                    format!("Region {r} for compute reduce/region does not exist"),
                    r,
                )
            })?),
            None => None,
        };
        if let Some(k) = reg {
            sim.region_prematch(k)?;
        }
        Ok((0..sim.atoms.nlocal)
            .map(|i| super::group_fn::selected(sim, bit, reg, i))
            .collect())
    }

    /// Reduced value of input m; with `replace`, also the index of the extreme atom.
    fn reduce_one(&self, vals: &[f64], sel: &[bool]) -> (f64, Option<usize>) {
        let mut acc = match self.mode {
            Mode::Min => f64::MAX,
            Mode::Max => -f64::MAX,
            _ => 0.0,
        };
        let mut at = None;
        let mut n = 0usize;
        for (i, &v) in vals.iter().enumerate() {
            if !sel.get(i).copied().unwrap_or(false) {
                continue;
            }
            n += 1;
            match self.mode {
                Mode::Sum | Mode::Ave => acc += v,
                Mode::SumSq | Mode::AveSq => acc += v * v,
                Mode::SumAbs | Mode::AveAbs => acc += v.abs(),
                Mode::Min => {
                    if v < acc {
                        acc = v;
                        at = Some(i);
                    }
                }
                Mode::Max => {
                    if v > acc {
                        acc = v;
                        at = Some(i);
                    }
                }
            }
        }
        if matches!(self.mode, Mode::Ave | Mode::AveSq | Mode::AveAbs) {
            if n > 0 {
                acc /= n as f64;
            } else {
                acc = 0.0;
            }
        }
        (acc, at)
    }

    fn value(&self, sim: &mut Sim, m: usize) -> CmdResult<f64> {
        if self.local {
            let v = self.values(sim, m)?;
            let all = vec![true; v.len()];
            if let Some(j) = self.replace[m] {
                let vj = self.values(sim, j)?;
                let (_, at) = self.reduce_one(&vj, &vec![true; vj.len()]);
                return Ok(at.map_or(0.0, |i| v.get(i).copied().unwrap_or(0.0)));
            }
            return Ok(self.reduce_one(&v, &all).0);
        }
        let sel = self.selected(sim)?;
        if let Some(j) = self.replace[m] {
            let vj = self.values(sim, j)?;
            let (_, at) = self.reduce_one(&vj, &sel);
            let vm = self.values(sim, m)?;
            return Ok(at.map_or(0.0, |i| vm[i]));
        }
        let v = self.values(sim, m)?;
        Ok(self.reduce_one(&v, &sel).0)
    }
}

impl Compute for Reduce {
    super::base_methods!(base);
    fn has_scalar(&self) -> bool {
        self.inputs.len() == 1
    }
    fn vector_len(&self) -> usize {
        if self.inputs.len() > 1 {
            self.inputs.len()
        } else {
            0
        }
    }
    fn extensive(&self) -> bool {
        matches!(self.mode, Mode::Sum | Mode::SumSq | Mode::SumAbs)
    }
    fn scalar(&mut self, sim: &mut Sim) -> CmdResult<f64> {
        if self.inputs.len() != 1 {
            return Err(CmdError::new(format!(
                "Compute {} does not calculate a scalar",
                self.base.id
            )));
        }
        self.value(sim, 0)
    }
    fn vector(&mut self, sim: &mut Sim, i: usize) -> CmdResult<f64> {
        if self.inputs.len() < 2 {
            return Err(CmdError::new(format!(
                "Compute {} does not calculate a vector",
                self.base.id
            )));
        }
        if i == 0 || i > self.inputs.len() {
            return Err(CmdError::new(format!(
                "Compute {} vector is accessed out-of-range",
                self.base.id
            )));
        }
        self.value(sim, i - 1)
    }
}
