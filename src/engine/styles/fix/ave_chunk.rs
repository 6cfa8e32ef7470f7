//! `fix ID group ave/chunk Nevery Nrepeat Nfreq chunkID values... [keywords]`: per-chunk sums
//! of per-atom values (`vx vy vz fx fy fz density/number density/mass mass temp`, `c_ID`,
//! `c_ID[i]`, `f_ID`, `f_ID[i]`, `v_name`) over the chunks of a compute chunk/atom, sampled every
//! Nevery steps, Nrepeat samples averaged and output every Nfreq steps as a global array
//! (`f_ID[i][j]`) and to an optional file in LAMMPS's format. Keywords `norm all|sample|none`,
//! `ave one|running|window M`, `bias`, `adof`, `cdof`, `file`, `overwrite`, `format`,
//! `title1/2/3`. The arithmetic and its order are LAMMPS's `FixAveChunk::end_of_step`.

use super::api::{hook, Fix, FixBase};
use super::ave_time::nextvalid;
use super::common::{base, base_methods};
use crate::api::{CmdError, CmdResult};
use crate::engine::styles::compute::{self, chunk_atom::ChunkAtom, with_chunk};
use crate::engine::{parse_f64, parse_i64, Sim};
use std::io::{Seek, SeekFrom, Write};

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

#[derive(Debug, Clone, Copy, PartialEq)]
enum Ave {
    One,
    Running,
    Window,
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
    irepeat: u64,
    iwindow: usize,
    window_limit: bool,
    normcount: usize,
    nvalid: u64,
    nvalid_last: Option<u64>,
    lockforever: bool,
}

fn missing(kw: &str, args: &[String]) -> CmdError {
    let msg = if kw.is_empty() {
        "Illegal fix ave/chunk command: missing argument(s)".to_string()
    } else {
        format!("Illegal fix ave/chunk {kw} command: missing argument(s)")
    };
    match args.last() {
        Some(w) => CmdError::at(msg, w),
        None => CmdError::new(msg),
    }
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
        irepeat: 0,
        iwindow: 0,
        window_limit: false,
        normcount: 0,
        nvalid: 0,
        nvalid_last: None,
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
                f.ave = match w.as_str() {
                    "one" => Ave::One,
                    "running" => Ave::Running,
                    "window" => Ave::Window,
                    _ => {
                        return Err(CmdError::at(
                            format!("Unknown fix ave/chunk ave mode: {w}"),
                            w,
                        ))
                    }
                };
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
                format!("Cannot open fix ave/chunk file {p}: {}", sys_error(&e)),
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
    f.allocate();
    f.nvalid = nextvalid(sim.ntimestep, f.nevery, f.nrepeat, f.nfreq, 0);
    Ok(Box::new(f))
}

/// The system's text for an I/O error, without Rust's " (os error N)" (LAMMPS getsyserror).
fn sys_error(e: &std::io::Error) -> String {
    let t = e.to_string();
    match t.find(" (os error") {
        Some(k) => t[..k].to_string(),
        None => t,
    }
}

/// fmt's `{}` of a double (the shortest repr; exponent form below 1e-4 or from 1e16).
pub fn fmt_shortest(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v.is_nan() {
            "nan".into()
        } else if v.is_infinite() {
            if v > 0.0 { "inf" } else { "-inf" }.into()
        } else if v.is_sign_negative() {
            "-0".into()
        } else {
            "0".into()
        };
    }
    let e = format!("{v:e}"); // shortest digits, "d.ddde±x"
    let (mant, exp) = e.split_once('e').expect("exponent");
    let exp: i32 = exp.parse().expect("exponent digits");
    if (-4..16).contains(&exp) {
        format!("{v}")
    } else {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{mant}e{sign}{:02}", exp.abs())
    }
}

impl FixAveChunk {
    fn nvalues(&self) -> usize {
        self.values.len()
    }

    /// LAMMPS `allocate`: grow the per-chunk arrays to nchunk (totals restart at 0 on growth).
    fn allocate(&mut self) {
        let (n, nv) = (self.nchunk, self.nvalues());
        if n > self.maxchunk {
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
        if step != self.nvalid {
            return Ok(());
        }
        self.nvalid_last = Some(self.nvalid);
        let id = self.b.id.clone();
        let idchunk = self.idchunk.clone();
        let chunk_err = || {
            CmdError::new(format!(
                "Chunk/atom compute {idchunk} does not exist or is incorrect style for fix ave/chunk"
            ))
        };
        let nv = self.nvalues();
        if self.irepeat == 0 {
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
            self.allocate();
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
        self.irepeat += 1;
        if self.irepeat < self.nrepeat {
            self.nvalid += self.nevery;
            return Ok(());
        }
        self.irepeat = 0;
        self.nvalid = step + self.nfreq - (self.nrepeat - 1) * self.nevery;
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
                self.normcount = 1;
            }
            Ave::Running => {
                for m in 0..n {
                    for j in 0..nv {
                        self.values_total[m][j] += self.values_sum[m][j];
                    }
                    self.count_total[m] += self.count_sum[m];
                }
                self.normcount += 1;
            }
            Ave::Window => {
                let w = self.iwindow;
                for m in 0..n {
                    for j in 0..nv {
                        self.values_total[m][j] += self.values_sum[m][j];
                        if self.window_limit {
                            self.values_total[m][j] -= self.values_list[w][m][j];
                        }
                        self.values_list[w][m][j] = self.values_sum[m][j];
                    }
                    self.count_total[m] += self.count_sum[m];
                    if self.window_limit {
                        self.count_total[m] -= self.count_list[w][m];
                    }
                    self.count_list[w][m] = self.count_sum[m];
                }
                self.iwindow += 1;
                if self.iwindow == self.nwindow {
                    self.iwindow = 0;
                    self.window_limit = true;
                }
                self.normcount = if self.window_limit {
                    self.nwindow
                } else {
                    self.iwindow
                };
            }
        }
        if self.file.is_some() {
            self.write(sim, step)?;
        }
        Ok(())
    }

    fn write(&mut self, sim: &mut Sim, step: u64) -> CmdResult {
        let n = self.nchunk;
        let nc = self.normcount as f64;
        let (chunk_id, coord): (Vec<i64>, Vec<Vec<f64>>) =
            with_chunk(sim, &self.idchunk.clone(), |c, _| {
                let coords = (0..c.bins.coord.len())
                    .map(|m| (0..c.ncoord).map(|k| c.coord(m, k)).collect())
                    .collect();
                (c.chunk_id.clone(), coords)
            })
            .unwrap_or_default();
        let count: f64 = self.count_total[..n].iter().sum();
        let mut out = format!("{step} {n} {}\n", fmt_shortest(count));
        let g = |x: f64| crate::format::fmt_g(x, 6);
        for m in 0..n {
            out.push_str(&format!("  {}", m + 1));
            let row = if self.compress {
                let j = chunk_id.get(m).copied().unwrap_or(0);
                out.push_str(&format!(" {j}"));
                (j - 1).max(0) as usize
            } else {
                m
            };
            for k in 0..self.ncoord {
                let x = coord
                    .get(row)
                    .and_then(|c| c.get(k))
                    .copied()
                    .unwrap_or(0.0);
                out.push_str(&format!(" {}", g(x)));
            }
            out.push_str(&format!(" {}", g(self.count_total[m] / nc)));
            for j in 0..self.nvalues() {
                let x = self.values_total[m][j] / nc;
                match &self.format {
                    None => {
                        out.push(' ');
                        out.push_str(&g(x));
                    }
                    Some(s) => out.push_str(&crate::format::apply(s, x)),
                }
            }
            out.push('\n');
        }
        let (overwrite, pos) = (self.overwrite, self.filepos);
        let Some(fp) = self.file.as_mut() else {
            return Ok(());
        };
        let werr =
            |e: std::io::Error| CmdError::new(format!("Error writing averaged chunk data: {e}"));
        if overwrite {
            fp.seek(SeekFrom::Start(pos)).map_err(werr)?;
        }
        fp.write_all(out.as_bytes()).map_err(werr)?;
        fp.flush().map_err(werr)?;
        if overwrite {
            let end = fp.stream_position().map_err(werr)?;
            fp.set_len(end).map_err(werr)?;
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
        if self.normcount == 0 {
            return 0.0;
        }
        let nc = self.normcount as f64;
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
    fn modify_param(&mut self, args: &[String]) -> CmdResult<bool> {
        super::common::modify_energy(args, &mut self.b, false, false)
    }
    fn hooks(&self) -> u32 {
        hook::END_OF_STEP | hook::SETUP
    }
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
        if self.nvalid < sim.ntimestep {
            self.irepeat = 0;
            self.nvalid = nextvalid(sim.ntimestep, self.nevery, self.nrepeat, self.nfreq, 0);
        }
        Ok(())
    }
    fn setup(&mut self, sim: &mut Sim) -> CmdResult {
        self.end_of_step_now(sim)
    }
    fn end_of_step(&mut self, sim: &mut Sim) -> CmdResult {
        self.end_of_step_now(sim)
    }
    fn array(&mut self, sim: &mut Sim, i: usize, j: usize) -> Option<f64> {
        (j >= 1 && j <= self.array_cols() && i >= 1).then(|| self.array_value(sim, i - 1, j - 1))
    }
    fn global_freq(&self) -> u64 {
        self.nfreq
    }
    fn array_cols(&self) -> usize {
        usize::from(self.compress) + self.ncoord + 1 + self.nvalues()
    }
}

#[cfg(test)]
mod tests {
    use super::fmt_shortest;

    #[test]
    fn shortest_like_fmt() {
        assert_eq!(fmt_shortest(160.0), "160");
        assert_eq!(fmt_shortest(80.25), "80.25");
        assert_eq!(fmt_shortest(1.0 / 3.0), "0.3333333333333333");
        assert_eq!(fmt_shortest(1e16), "1e+16");
        assert_eq!(fmt_shortest(1e-5), "1e-05");
        assert_eq!(fmt_shortest(0.0), "0");
    }
}
