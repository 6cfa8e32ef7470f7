//! The `fix ave/chunk` command line: values, keywords and LAMMPS's checks, and the file header.

use super::{FixAveChunk, Value};
use crate::api::{CmdError, CmdResult};
use crate::engine::styles::compute::{self, with_chunk};
use crate::engine::styles::fix::api::Fix;
use crate::engine::styles::fix::ave_time::nextvalid;
use crate::engine::styles::fix::ave_time::{Ave, Sampling};
use crate::engine::styles::fix::common::base;
use crate::engine::{parse_f64, parse_i64, Sim};
use std::io::Write;

fn missing(kw: &str, args: &[String]) -> CmdError {
    let msg = if kw.is_empty() {
        "Illegal fix ave/chunk command: missing argument(s)".to_string()
    } else {
        format!("Illegal fix ave/chunk {kw} command: missing argument(s)")
    };
    CmdError::at_opt(msg, args.last())
}

/// Parse a per-atom `c_`/`f_`/`v_` value word and check it as LAMMPS's constructor does.
fn parse_ref_value(sim: &Sim, w: &str) -> CmdResult<Option<Value>> {
    let Some((kind, id, idx)) = compute::parse_ref(w) else {
        let k = &w.get(..2).unwrap_or("");
        if matches!(*k, "c_" | "f_" | "v_") {
            return Err(CmdError::at(
                format!("Unknown fix ave/chunk data value: {w}"),
                w,
            ));
        }
        return Ok(None);
    };
    if !matches!(kind, 'c' | 'f' | 'v') {
        return Ok(None);
    }
    let e = |m: String| Err(CmdError::at(m, w));
    match kind {
        'c' => {
            let Some(k) = sim.find_compute(&id) else {
                return e(format!("Compute ID {id} for fix ave/chunk does not exist"));
            };
            let c = sim.computes[k].as_ref().expect("compute slot");
            match (c.peratom_cols(), idx) {
                (None, _) => {
                    return e(format!(
                        "Fix ave/chunk compute {id} does not calculate per-atom values"
                    ))
                }
                (Some(n), None) if n > 0 => {
                    return e(format!(
                        "Fix ave/chunk compute {id} does not calculate a per-atom vector"
                    ))
                }
                (Some(0), Some(_)) => {
                    return e(format!(
                        "Fix ave/chunk compute {id} does not calculate a per-atom array"
                    ))
                }
                (Some(n), Some(i)) if i > n => {
                    return e(format!(
                        "Fix ave/chunk compute {id} vector is accessed out-of-range"
                    ))
                }
                _ => {}
            }
        }
        'f' => {
            if sim.find_fix(&id).is_none() {
                return e(format!("Fix ID {id} for fix ave/chunk does not exist"));
            }
        }
        _ => match sim.var_style(&id) {
            None => {
                return e(format!(
                    "Variable name {id} for fix ave/chunk does not exist"
                ))
            }
            Some(crate::input::variables::VarStyle::Atom) => {}
            Some(_) => {
                return e(format!(
                    "Fix ave/chunk variable {id} is not atom-style variable"
                ))
            }
        },
    }
    Ok(Some(Value::Ref(kind, id, idx)))
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    if args.len() < 4 {
        return Err(missing("", args));
    }
    let nevery = parse_i64(&args[0])?;
    let nrepeat = parse_i64(&args[1])?;
    let nfreq = parse_i64(&args[2])?;
    let idchunk = args[3].clone();
    let mut values = Vec::new();
    let mut names = Vec::new();
    let mut densityflag = false;
    let mut i = 4;
    while i < args.len() {
        let w = args[i].as_str();
        let v = match w {
            "vx" | "vy" | "vz" => Value::V((w.as_bytes()[1] - b'x') as usize),
            "fx" | "fy" | "fz" => Value::F((w.as_bytes()[1] - b'x') as usize),
            "mass" => Value::Mass,
            "density/number" => {
                densityflag = true;
                Value::DensityNumber
            }
            "density/mass" => {
                densityflag = true;
                Value::DensityMass
            }
            "temp" => Value::Temp,
            _ => match parse_ref_value(sim, w)? {
                Some(v) => v,
                None => break,
            },
        };
        values.push(v);
        names.push(w.to_string());
        i += 1;
    }
    if values.is_empty() && i < args.len() {
        return Err(CmdError::at(
            "No values from computes, fixes, or variables used in fix ave/chunk command",
            &args[i],
        ));
    }
    let mut f = FixAveChunk {
        b: base(sim, id, group, "ave/chunk")?,
        nevery: 0,
        nrepeat: 0,
        nfreq: 0,
        idchunk,
        values,
        densityflag,
        norm_all: true,
        noscale: false,
        ave: Ave::One,
        nwindow: 0,
        bias: None,
        adof: sim.domain.dimension as f64,
        cdof: 0.0,
        overwrite: false,
        format: None,
        file: None,
        filepos: 0,
        compress: false,
        ncoord: 0,
        nchunk: 1,
        maxchunk: 0,
        count_one: Vec::new(),
        count_many: Vec::new(),
        count_sum: Vec::new(),
        count_total: Vec::new(),
        values_one: Vec::new(),
        values_many: Vec::new(),
        values_sum: Vec::new(),
        values_total: Vec::new(),
        count_list: Vec::new(),
        values_list: Vec::new(),
        samp: Sampling::default(),
        lockforever: false,
    };
    let mut path: Option<&String> = None;
    let mut titles: [Option<&String>; 3] = [None, None, None];
    while i < args.len() {
        let kw = args[i].as_str();
        let val = |k: usize| args.get(i + k).ok_or_else(|| missing(kw, args));
        match kw {
            "norm" => {
                let w = val(1)?;
                (f.norm_all, f.noscale) = match w.as_str() {
                    "all" => (true, false),
                    "sample" => (false, false),
                    "none" => (false, true),
                    _ => {
                        return Err(CmdError::at(
                            format!("Unknown fix ave/chunk norm mode: {w}"),
                            w,
                        ))
                    }
                };
                i += 2;
            }
            "ave" => {
                let w = val(1)?;
                f.ave = Ave::parse(w).ok_or_else(|| {
                    CmdError::at(format!("Unknown fix ave/chunk ave mode: {w}"), w)
                })?;
                if f.ave == Ave::Window {
                    let w = args.get(i + 2).ok_or_else(|| missing("ave window", args))?;
                    let n = parse_i64(w)?;
                    if n <= 0 {
                        return Err(CmdError::at(
                            format!("Illegal fix ave/chunk number of windows: {n}"),
                            w,
                        ));
                    }
                    f.nwindow = n as usize;
                    i += 1;
                }
                i += 2;
            }
            "bias" => {
                f.bias = Some(val(1)?.clone());
                i += 2;
            }
            "adof" => {
                f.adof = parse_f64(val(1)?)?;
                i += 2;
            }
            "cdof" => {
                f.cdof = parse_f64(val(1)?)?;
                i += 2;
            }
            "file" => {
                path = Some(val(1)?);
                i += 2;
            }
            "overwrite" => {
                f.overwrite = true;
                i += 1;
            }
            "format" => {
                let w = val(1)?;
                if !crate::format::valid_float_format(w) {
                    return Err(CmdError::at(
                        format!(
                            "fix ave/chunk format '{w}' is not a float format dmp can reproduce"
                        ),
                        w,
                    )
                    .hint("give one %e, %f or %g conversion with a precision, e.g. %.6g"));
                }
                f.format = Some(crate::format::parse(w).map_err(|e| CmdError::at(e, w))?);
                i += 2;
            }
            "title1" | "title2" | "title3" => {
                titles[(kw.as_bytes()[5] - b'1') as usize] = Some(val(1)?);
                i += 2;
            }
            _ => {
                return Err(CmdError::at(
                    format!("Unknown fix ave/chunk keyword: {kw}"),
                    kw,
                ))
            }
        }
    }
    for (k, what) in [(nevery, "nevery"), (nrepeat, "nrepeat"), (nfreq, "nfreq")] {
        if k <= 0 {
            return Err(CmdError::new(format!(
                "Illegal fix ave/chunk {what} value: {k}"
            )));
        }
    }
    if nfreq % nevery != 0 || nrepeat * nevery > nfreq {
        return Err(CmdError::new(
            "Inconsistent fix ave/chunk nevery/nrepeat/nfreq values",
        ));
    }
    (f.nevery, f.nrepeat, f.nfreq) = (nevery as u64, nrepeat as u64, nfreq as u64);
    if f.ave != Ave::Running && f.overwrite {
        return Err(CmdError::new(
            "Fix ave/chunk overwrite keyword requires ave running setting",
        ));
    }
    if let Some(b) = &f.bias {
        let Some(k) = sim.find_compute(b) else {
            return Err(CmdError::at(
                format!("Could not find compute ID {b} for temperature bias"),
                b,
            ));
        };
        let style = sim.computes[k].as_ref().map_or("", |c| c.style());
        let msg = if style == "temp" {
            format!("Bias compute {b} does not calculate a velocity bias")
        } else {
            format!("Bias compute {b} does not calculate temperature")
        };
        // dmp's only temperature compute, `temp`, has no bias (as LAMMPS's)
        return Err(CmdError::at(msg, b));
    }
    let Some((compress, ncoord)) = with_chunk(sim, &f.idchunk, |c, _| (c.compress, c.ncoord))
    else {
        return Err(CmdError::at(
            format!(
                "Chunk/atom compute {} does not exist or is incorrect style for fix ave/chunk",
                f.idchunk
            ),
            &f.idchunk,
        ));
    };
    (f.compress, f.ncoord) = (compress, ncoord);
    if let Some(p) = path {
        let mut fp = std::fs::File::create(p).map_err(|e| {
            CmdError::at(
                format!(
                    "Cannot open fix ave/chunk file {p}: {}",
                    super::output::sys_error(&e)
                ),
                p,
            )
        })?;
        let mut h = String::new();
        match titles[0] {
            Some(t) => h.push_str(&format!("{t}\n")),
            None => h.push_str(&format!(
                "# Chunk-averaged data for fix {id} and group {group}\n"
            )),
        }
        match titles[1] {
            Some(t) => h.push_str(&format!("{t}\n")),
            None => h.push_str("# Timestep Number-of-chunks Total-count\n"),
        }
        match titles[2] {
            Some(t) => h.push_str(&format!("{t}\n")),
            None => {
                h.push_str("# Chunk");
                if compress {
                    h.push_str(" OrigID");
                }
                for k in 1..=ncoord {
                    h.push_str(&format!(" Coord{k}"));
                }
                h.push_str(" Ncount");
                for n in &names {
                    h.push(' ');
                    h.push_str(n);
                }
                h.push('\n');
            }
        }
        fp.write_all(h.as_bytes())
            .map_err(|e| CmdError::new(format!("Error writing file header: {e}")))?;
        f.filepos = h.len() as u64;
        f.file = Some(fp);
    }
    f.allocate()?;
    f.samp.nvalid = nextvalid(sim.ntimestep, f.nevery, f.nrepeat, f.nfreq, 0);
    Ok(Box::new(f))
}
