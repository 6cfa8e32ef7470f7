//! `compute ID group chunk/atom style args [keywords]`: assigns each atom a chunk index (1 to
//! Nchunk, 0 when in no chunk), a per-atom vector, with Nchunk as the global scalar.
//! Styles `bin/1d`, `bin/2d`, `bin/3d` (`dim origin delta` each), `type`, `molecule`; keywords
//! `region`, `nchunk once|every`, `limit N max|exact`, `ids once|nfreq|every`,
//! `compress yes|no`, `discard yes|no|mixed`, `bound x|y|z lo hi`, `units box|lattice|reduced`
//! (LAMMPS's default: lattice), `pbc`. Fix ave/chunk drives it through `setup_chunks`,
//! `compute_ichunk` and the lock, as LAMMPS's `ComputeChunkAtom`.

use super::api::Compute;
use super::chunk_bins::{Bins, Discard, Origin, Scale};
use super::Base;
use crate::api::{CmdError, CmdResult};
use crate::engine::system::region;
use crate::engine::{parse_f64, parse_i64, Sim};
use std::collections::{BTreeMap, HashMap};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Which {
    Bin,
    Type,
    Molecule,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Freq {
    Once,
    Nfreq,
    Every,
}

pub struct ChunkAtom {
    b: Base,
    pub which: Which,
    pub bins: Bins,
    /// number of bin coordinates written per chunk (0 for type/molecule)
    pub ncoord: usize,
    pub compress: bool,
    region: Option<String>,
    nchunkflag: Freq,
    nchunkset: bool,
    idsflag: Freq,
    discard: Discard,
    limit: usize,
    limit_exact: bool,
    limitfirst: bool,
    pub nchunk: usize,
    pub chunk_volume_scalar: f64,
    /// compressed chunk k (0-based) → original ID
    pub chunk_id: Vec<i64>,
    hash: BTreeMap<i64, usize>,
    invoked_setup: i64,
    invoked_ichunk: i64,
    pub ichunk: Vec<i64>,
    exclude: Vec<bool>,
    lockfix: Option<String>,
    lockstart: i64,
    lockstop: i64,
    /// persistent chunk IDs by atom tag (LAMMPS's FixStore for `ids once|nfreq`)
    store: HashMap<i64, i64>,
    molcheck: bool,
}

fn err(msg: impl Into<String>, word: &str) -> CmdError {
    CmdError::at(msg, word)
}

fn missing(what: &str, word: Option<&String>) -> CmdError {
    let msg = if what.is_empty() {
        "Illegal compute chunk/atom command: missing argument(s)".to_string()
    } else {
        format!("Illegal compute chunk/atom {what} command: missing argument(s)")
    };
    CmdError::at_opt(msg, word)
}

/// `dim origin delta` of one bin dimension.
fn readdim(sim: &Sim, args: &[String], i: usize, m: usize, bins: &mut Bins) -> CmdResult {
    if args.len() < i + 3 {
        return Err(missing("", args.last()));
    }
    bins.dim[m] = match args[i].as_str() {
        "x" => 0,
        "y" => 1,
        "z" => 2,
        w => return Err(err(format!("Illegal compute chunk/atom dimension {w}"), w)),
    };
    if bins.dim[m] == 2 && sim.domain.dimension == 2 {
        return Err(err(
            "Cannot use compute chunk/atom bin z for 2d model",
            &args[i],
        ));
    }
    bins.originflag[m] = match args[i + 1].as_str() {
        "lower" => Origin::Lower,
        "center" => Origin::Center,
        "upper" => Origin::Upper,
        w => {
            bins.origin[m] = parse_f64(w)?;
            Origin::Coord
        }
    };
    bins.delta[m] = parse_f64(&args[i + 2])?;
    Ok(())
}

pub fn create(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    let Some(style) = args.first() else {
        return Err(missing("", None));
    };
    let mut bins = Bins::new();
    let (which, mut i) = match style.as_str() {
        "bin/1d" | "bin/2d" | "bin/3d" => {
            let nd = (style.as_bytes()[4] - b'0') as usize;
            bins.ndim = nd;
            for m in 0..nd {
                readdim(sim, args, 1 + 3 * m, m, &mut bins)?;
            }
            (Which::Bin, 1 + 3 * nd)
        }
        "type" => (Which::Type, 1),
        "molecule" => (Which::Molecule, 1),
        s if s.starts_with("bin/sphere") || s.starts_with("bin/cylinder") => {
            return Err(err(
                format!("compute chunk/atom {s} is not supported by dmp yet"),
                s,
            )
            .hint("supported: bin/1d, bin/2d, bin/3d, type, molecule"))
        }
        s if s.starts_with("c_") || s.starts_with("f_") || s.starts_with("v_") => {
            return Err(err(
                format!(
                    "compute chunk/atom with a {} reference is not supported by dmp yet",
                    &s[..2]
                ),
                s,
            )
            .hint("supported: bin/1d, bin/2d, bin/3d, type, molecule"))
        }
        s => return Err(err(format!("Invalid compute chunk/atom argument {s}"), s)),
    };
    let binflag = which == Which::Bin;
    let mut c = ChunkAtom {
        b: Base::new(sim, id, "chunk/atom", group)?,
        which,
        bins,
        ncoord: 0,
        compress: false,
        region: None,
        nchunkflag: Freq::Every,
        nchunkset: false,
        idsflag: Freq::Every,
        discard: Discard::Mixed,
        limit: 0,
        limit_exact: false,
        limitfirst: false,
        nchunk: 0,
        chunk_volume_scalar: 1.0,
        chunk_id: Vec::new(),
        hash: BTreeMap::new(),
        invoked_setup: -1,
        invoked_ichunk: -1,
        ichunk: Vec::new(),
        exclude: Vec::new(),
        lockfix: None,
        lockstart: 0,
        lockstop: 0,
        store: HashMap::new(),
        molcheck: which == Which::Molecule,
    };
    c.ncoord = if binflag { c.bins.ndim } else { 0 };
    let mut discard_set = false;
    let val = |i: usize, kw: &str| -> CmdResult<&String> {
        args.get(i + 1).ok_or_else(|| missing(kw, args.get(i)))
    };
    while i < args.len() {
        let kw = args[i].as_str();
        match kw {
            "region" => {
                let w = val(i, kw)?;
                if sim.find_region(w).is_none() {
                    return Err(err(
                        format!("Region {w} for compute chunk/atom does not exist"),
                        w,
                    ));
                }
                c.region = Some(w.clone());
                i += 2;
            }
            "nchunk" => {
                let w = val(i, kw)?;
                c.nchunkflag = match w.as_str() {
                    "once" => Freq::Once,
                    "every" => Freq::Every,
                    _ => {
                        return Err(err(
                            format!("Unknown compute chunk/atom nchunk argument {w}"),
                            w,
                        ))
                    }
                };
                c.nchunkset = true;
                i += 2;
            }
            "limit" => {
                let w = val(i, kw)?;
                let n = parse_i64(w)?;
                if n < 0 {
                    return Err(err(
                        format!("Illegal compute chunk/atom limit value {n}"),
                        w,
                    ));
                }
                c.limit = n as usize;
                if c.limit > 0 && !c.compress {
                    c.limitfirst = true;
                }
                i += 2;
                if c.limit > 0 {
                    let w = args.get(i).ok_or_else(|| missing("limit", args.last()))?;
                    c.limit_exact = match w.as_str() {
                        "max" => false,
                        "exact" => true,
                        _ => {
                            return Err(err(
                                format!("Unknown compute chunk/atom limit keyword {w}"),
                                w,
                            ))
                        }
                    };
                    i += 1;
                }
            }
            "ids" => {
                let w = val(i, kw)?;
                c.idsflag = match w.as_str() {
                    "once" => Freq::Once,
                    "nfreq" => Freq::Nfreq,
                    "every" => Freq::Every,
                    _ => {
                        return Err(err(
                            format!("Unknown compute chunk/atom ids argument {w}"),
                            w,
                        ))
                    }
                };
                i += 2;
            }
            "compress" => {
                c.compress = crate::api::logical(val(i, kw)?)?;
                i += 2;
            }
            "discard" => {
                let w = val(i, kw)?;
                c.discard = match w.as_str() {
                    "mixed" => Discard::Mixed,
                    "no" => Discard::No,
                    "yes" => Discard::Yes,
                    _ => {
                        return Err(err(
                            format!("Unknown compute chunk/atom discard argument {w}"),
                            w,
                        ))
                    }
                };
                discard_set = true;
                i += 2;
            }
            "bound" => {
                if i + 4 > args.len() {
                    return Err(missing("bound", args.last()));
                }
                let d = match args[i + 1].as_str() {
                    "x" => 0,
                    "y" => 1,
                    "z" => 2,
                    w => {
                        return Err(err(
                            format!("Unknown compute chunk/atom bound argument {w}"),
                            w,
                        ))
                    }
                };
                c.bins.min_coord[d] = args[i + 2] != "lower";
                if c.bins.min_coord[d] {
                    c.bins.minvalue[d] = parse_f64(&args[i + 2])?;
                }
                c.bins.max_coord[d] = args[i + 3] != "upper";
                if c.bins.max_coord[d] {
                    c.bins.maxvalue[d] = parse_f64(&args[i + 3])?;
                }
                i += 4;
            }
            "units" => {
                let w = val(i, kw)?;
                c.bins.scale = match w.as_str() {
                    "box" => Scale::Box,
                    "lattice" => Scale::Lattice,
                    "reduced" => Scale::Reduced,
                    _ => {
                        return Err(err(
                            format!("Unknown compute chunk/atom units argument {w}"),
                            w,
                        ))
                    }
                };
                i += 2;
            }
            "pbc" => {
                // only bin/sphere and bin/cylinder use it
                crate::api::logical(val(i, kw)?)?;
                i += 2;
            }
            _ => return Err(err(format!("Unknown compute chunk/atom keyword {kw}"), kw)),
        }
    }
    if !c.nchunkset {
        if binflag {
            c.nchunkflag = if c.bins.scale == Scale::Reduced {
                Freq::Once
            } else {
                Freq::Every
            };
        }
        if which == Which::Type {
            c.nchunkflag = Freq::Once;
        }
        if which == Which::Molecule {
            c.nchunkflag = if c.region.is_some() {
                Freq::Every
            } else {
                Freq::Once
            };
        }
        if c.compress {
            c.nchunkflag = Freq::Every;
        }
    }
    if !discard_set {
        c.discard = if binflag {
            Discard::Mixed
        } else {
            Discard::Yes
        };
    }
    if which == Which::Molecule && !sim.atoms.style.molecular {
        return Err(err(
            "Compute chunk/atom molecule for non-molecular system",
            style,
        ));
    }
    if !binflag && c.discard == Discard::Mixed {
        return Err(err(
            "Compute chunk/atom without bins cannot use discard mixed",
            style,
        ));
    }
    if binflag {
        let nd = c.bins.ndim;
        let bad_delta = c.bins.delta[..nd].iter().any(|&d| d <= 0.0);
        let d = c.bins.dim;
        let same = (nd >= 2 && d[0] == d[1]) || (nd == 3 && (d[1] == d[2] || d[0] == d[2]));
        if bad_delta || same {
            return Err(err(
                format!("Illegal compute chunk/atom {style} command"),
                style,
            ));
        }
        let s = if c.bins.scale == Scale::Lattice {
            sim.domain.lattice_scale()
        } else {
            [1.0; 3]
        };
        let bn = &mut c.bins;
        for m in 0..nd {
            let scale = s[bn.dim[m]];
            bn.delta[m] *= scale;
            bn.invdelta[m] = 1.0 / bn.delta[m];
            if bn.originflag[m] == Origin::Coord {
                bn.origin[m] *= scale;
            }
            // as LAMMPS: `bound` values are stored by box dimension but scaled here by bin
            // index m (the same when the binned dims are x, y, z in that order)
            if bn.min_coord[m] {
                bn.minvalue[m] *= scale;
            }
            if bn.max_coord[m] {
                bn.maxvalue[m] *= scale;
            }
        }
    }
    Ok(Box::new(c))
}

impl ChunkAtom {
    fn step(sim: &Sim) -> i64 {
        sim.ntimestep as i64
    }

    /// LAMMPS `setup_chunks`: the number of chunks now (bins laid out, IDs scanned).
    pub fn setup_chunks(&mut self, sim: &mut Sim) -> CmdResult<usize> {
        let now = Self::step(sim);
        if self.invoked_setup == now {
            return Ok(self.nchunk);
        }
        if self.lockfix.is_some() || (self.nchunkflag == Freq::Once && self.invoked_setup >= 0) {
            if self.which == Which::Bin
                && self.bins.scale == Scale::Reduced
                && sim.domain.nonperiodic_shrink()
            {
                self.chunk_volume_scalar = self.bins.volume(sim);
            }
            return Ok(self.nchunk);
        }
        self.invoked_setup = now;
        if self.which == Which::Bin {
            self.nchunk = self.bins.setup(sim)?;
            self.chunk_volume_scalar = self.bins.volume(sim);
        } else {
            let p = sim.domain.prd();
            self.chunk_volume_scalar = p[0] * p[1];
            if sim.domain.dimension == 3 {
                self.chunk_volume_scalar *= p[2];
            }
        }
        self.assign_chunk_ids(sim)?;
        if self.which == Which::Type {
            self.nchunk = sim.atoms.ntypes;
        } else if self.which != Which::Bin {
            let hi = (0..sim.atoms.nlocal)
                .filter(|&i| !self.exclude[i])
                .map(|i| self.ichunk[i])
                .max()
                .unwrap_or(-1);
            self.nchunk = if hi <= 0 { 1 } else { hi as usize };
        }
        let binflag = self.which == Which::Bin;
        if self.limit > 0 && !binflag {
            if !self.compress {
                self.nchunk = if self.limit_exact {
                    self.limit
                } else {
                    self.nchunk.min(self.limit)
                };
            } else if self.limitfirst {
                self.nchunk = self.nchunk.min(self.limit);
            }
        }
        if self.compress {
            self.compress_chunk_ids(sim);
        }
        if self.limit > 0 && !binflag && self.compress {
            self.nchunk = if self.limit_exact {
                self.limit
            } else {
                self.nchunk.min(self.limit)
            };
        }
        Ok(self.nchunk)
    }

    /// Chunk IDs of all owned atoms before the discard rule (binning styles apply theirs).
    fn assign_chunk_ids(&mut self, sim: &mut Sim) -> CmdResult {
        let n = sim.atoms.nlocal;
        self.ichunk.clear();
        self.ichunk.resize(n, 0);
        let reg = self.region.as_ref().and_then(|r| sim.find_region(r));
        if let Some(k) = reg {
            sim.region_prematch(k)?;
        }
        let bit = self.b.groupbit;
        self.exclude = (0..n)
            .map(|i| {
                let in_reg = reg
                    .is_none_or(|k| region::inside(&sim.regions, &sim.regions[k], sim.atoms.x[i]));
                !(sim.atoms.mask[i] & bit != 0 && in_reg)
            })
            .collect();
        match self.which {
            Which::Bin => {
                let bins = std::mem::take(&mut self.bins);
                bins.assign(sim, self.discard, &mut self.ichunk, &mut self.exclude);
                self.bins = bins;
            }
            Which::Type => {
                for i in 0..n {
                    if !self.exclude[i] {
                        self.ichunk[i] = sim.atoms.typ[i] as i64;
                    }
                }
            }
            Which::Molecule => {
                for i in 0..n {
                    if !self.exclude[i] {
                        // LAMMPS: static_cast<int>(molecule[i])
                        self.ichunk[i] =
                            sim.atoms.molecule.get(i).copied().unwrap_or(0) as i32 as i64;
                    }
                }
            }
        }
        Ok(())
    }

    /// Drop chunk IDs no atom has; the rest numbered 1..Nchunk in ascending original ID.
    fn compress_chunk_ids(&mut self, sim: &Sim) {
        self.hash.clear();
        for i in 0..sim.atoms.nlocal {
            if !self.exclude[i] {
                self.hash.entry(self.ichunk[i]).or_insert(0);
            }
        }
        self.nchunk = self.hash.len();
        self.chunk_id.clear();
        for (k, (orig, v)) in self.hash.iter_mut().enumerate() {
            self.chunk_id.push(*orig);
            *v = k + 1;
        }
    }

    /// LAMMPS `compute_ichunk`: every owned atom's chunk (1..Nchunk) or 0.
    pub fn compute_ichunk(&mut self, sim: &mut Sim) -> CmdResult {
        let now = Self::step(sim);
        let n = sim.atoms.nlocal;
        // (atoms added or deleted since, on the same step: assign again)
        if self.invoked_ichunk == now && self.ichunk.len() == n {
            return Ok(());
        }
        let restore = (self.idsflag == Freq::Once && self.invoked_ichunk >= 0)
            || (self.idsflag == Freq::Nfreq && self.lockfix.is_some() && now > self.lockstart);
        if restore {
            self.invoked_ichunk = now;
            self.ichunk = (0..n)
                .map(|i| self.store.get(&sim.atoms.tag[i]).copied().unwrap_or(0))
                .collect();
            return Ok(());
        }
        if now > self.invoked_setup || self.invoked_ichunk < 0 || self.ichunk.len() != n {
            self.assign_chunk_ids(sim)?;
        }
        self.invoked_ichunk = now;
        let nchunk = self.nchunk as i64;
        for i in 0..n {
            if self.exclude[i] {
                continue;
            }
            if self.compress {
                match self.hash.get(&self.ichunk[i]) {
                    Some(&k) => self.ichunk[i] = k as i64,
                    None if self.which != Which::Bin && self.discard == Discard::No => {
                        self.ichunk[i] = nchunk
                    }
                    None => self.exclude[i] = true,
                }
            } else if self.ichunk[i] < 1 || self.ichunk[i] > nchunk {
                if self.discard == Discard::No {
                    self.ichunk[i] = nchunk;
                } else {
                    self.exclude[i] = true;
                }
            }
        }
        for i in 0..n {
            if self.exclude[i] {
                self.ichunk[i] = 0;
            }
        }
        if self.idsflag == Freq::Once || (self.idsflag == Freq::Nfreq && self.lockfix.is_some()) {
            self.store = (0..n).map(|i| (sim.atoms.tag[i], self.ichunk[i])).collect();
        }
        if self.molcheck {
            self.check_molecules(sim);
            self.molcheck = false;
        }
        Ok(())
    }

    fn check_molecules(&self, sim: &mut Sim) {
        let mol = &sim.atoms.molecule;
        let flag = (0..sim.atoms.nlocal).any(|i| {
            let m = mol.get(i).copied().unwrap_or(0);
            if !self.compress {
                m > 0 && m <= self.nchunk as i64 && self.ichunk[i] == 0
            } else {
                self.hash.contains_key(&(m as i32 as i64)) && self.ichunk[i] == 0
            }
        });
        if flag {
            sim.print("WARNING: One or more chunks do not contain all atoms in molecule\n");
        }
    }

    /// Hold Nchunk fixed from `start` to `stop` (-1: until unlocked) for fix `fix`.
    pub fn lock(&mut self, fix: &str, start: i64, stop: i64) -> CmdResult {
        if self.lockfix.is_none() {
            self.lockfix = Some(fix.to_string());
            self.lockstart = start;
            self.lockstop = stop;
            return Ok(());
        }
        if start != self.lockstart || stop != self.lockstop {
            return Err(CmdError::new(
                "Two fix commands using same compute chunk/atom command in incompatible ways",
            ));
        }
        self.lockfix = Some(fix.to_string());
        Ok(())
    }

    pub fn unlock(&mut self, fix: &str) {
        if self.lockfix.as_deref() == Some(fix) {
            self.lockfix = None;
        }
    }

    /// Bin coordinate `k` (0-based) of chunk `m` (0-based, as LAMMPS's coord[m][k]).
    pub fn coord(&self, m: usize, k: usize) -> f64 {
        self.bins.coord.get(m).map_or(0.0, |c| c[k])
    }
}

impl Compute for ChunkAtom {
    fn retag(&mut self, map: &std::collections::HashMap<i64, i64>) {
        crate::engine::styles::retag(&mut self.store, map);
    }
    super::base_methods!(b);
    fn init(&mut self, sim: &mut Sim) -> CmdResult {
        if let Some(r) = &self.region {
            if sim.find_region(r).is_none() {
                return Err(CmdError::new(format!(
                    "Region {r} for compute chunk/atom does not exist"
                )));
            }
        }
        // a lock held by a fix that is gone (unfix) ends with it, as in LAMMPS's destructor
        if let Some(f) = &self.lockfix {
            let alive = sim.find_fix(f).is_some_and(|k| {
                sim.fixes[k]
                    .as_ref()
                    .is_some_and(|x| x.style() == "ave/chunk")
            });
            if !alive {
                self.lockfix = None;
            }
        }
        if self.which == Which::Bin
            && !self.nchunkset
            && !self.compress
            && self.bins.scale != Scale::Reduced
        {
            if !sim.domain.nonperiodic_shrink() {
                if self.nchunkflag == Freq::Every && self.invoked_setup >= 0 {
                    self.invoked_setup = -1;
                }
                self.nchunkflag = Freq::Once;
            } else {
                self.nchunkflag = Freq::Every;
            }
        }
        if self.idsflag == Freq::Once && self.nchunkflag != Freq::Once {
            return Err(CmdError::new(
                "Compute chunk/atom ids once but nchunk is not once",
            ));
        }
        Ok(())
    }
    fn setup(&mut self, sim: &mut Sim) -> CmdResult {
        if self.nchunkflag == Freq::Once {
            self.setup_chunks(sim)?;
        }
        if self.idsflag == Freq::Once {
            self.compute_ichunk(sim)?;
        } else {
            self.invoked_ichunk = -1;
        }
        Ok(())
    }
    fn has_scalar(&self) -> bool {
        true
    }
    fn peratom_cols(&self) -> Option<usize> {
        Some(0)
    }
    fn scalar(&mut self, sim: &mut Sim) -> CmdResult<f64> {
        self.setup_chunks(sim)?;
        self.compute_ichunk(sim)?;
        Ok(self.nchunk as f64)
    }
    fn peratom(&mut self, sim: &mut Sim, _col: Option<usize>) -> CmdResult<Vec<f64>> {
        self.setup_chunks(sim)?;
        self.compute_ichunk(sim)?;
        Ok(self.ichunk.iter().map(|&c| c as f64).collect())
    }
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(self)
    }
}
