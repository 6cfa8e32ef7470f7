//! The boundary between the input language (`crate::input`) and the particle engine
//! (`crate::engine`). The interpreter knows nothing about atoms: it asks the engine through
//! these traits, so either side can be tested alone. This file holds what both sides share and
//! what sits below the input layer (errors, the formula environment `EvalEnv`, style docs);
//! the `Engine` trait that the interpreter drives lives with it in `input::boundary`.

/// An error raised by one command. The interpreter adds file, line, the line text and a caret.
#[derive(Debug, Clone, PartialEq)]
pub struct CmdError {
    pub msg: String,
    /// The offending word of the command line, if known (the caret goes under it).
    pub word: Option<String>,
    /// "did you mean …" text or another hint.
    pub hint: Option<String>,
}

impl CmdError {
    pub fn new(msg: impl Into<String>) -> Self {
        CmdError {
            msg: msg.into(),
            word: None,
            hint: None,
        }
    }
    pub fn at(msg: impl Into<String>, word: impl Into<String>) -> Self {
        CmdError {
            msg: msg.into(),
            word: Some(word.into()),
            hint: None,
        }
    }
    /// `at` the word when there is one, else `new` (a missing argument has no word).
    pub fn at_opt(msg: impl Into<String>, word: Option<&String>) -> Self {
        CmdError {
            msg: msg.into(),
            word: word.cloned(),
            hint: None,
        }
    }
    pub fn hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }
}

impl std::fmt::Display for CmdError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.msg)?;
        if let Some(h) = &self.hint {
            write!(f, "; {h}")?;
        }
        Ok(())
    }
}

impl From<String> for CmdError {
    fn from(s: String) -> Self {
        CmdError::new(s)
    }
}
impl From<&str> for CmdError {
    fn from(s: &str) -> Self {
        CmdError::new(s)
    }
}

pub type CmdResult<T = ()> = Result<T, CmdError>;

/// What a formula may ask of the engine. Every method has a default that says "no engine",
/// so the input layer runs alone (as `lmp` does before a box exists).
pub trait EvalEnv {
    /// A thermo keyword (`step`, `time`, `temp`, `lx`, ...). `None`: not a thermo keyword.
    fn thermo_keyword(&mut self, name: &str) -> Option<CmdResult<f64>> {
        let _ = name;
        None
    }
    /// A group function (`count(g)`, `xcm(g,x)`, `bound(g,xmin,region)` ...) with its raw
    /// arguments. `None`: not a group function name.
    fn group_function(&mut self, func: &str, args: &[String]) -> Option<CmdResult<f64>> {
        let _ = (func, args);
        None
    }
    /// `c_ID` (index None) or `c_ID[i]` (1-based) as a global value.
    fn compute_global(&mut self, id: &str, index: Option<usize>) -> CmdResult<f64> {
        let _ = index;
        Err(CmdError::at(
            format!("Variable formula compute ID {id} does not exist"),
            id,
        ))
    }
    /// `f_ID` / `f_ID[i]` as a global value.
    fn fix_global(&mut self, id: &str, index: Option<usize>) -> CmdResult<f64> {
        let _ = index;
        Err(CmdError::at(
            format!("Variable formula fix ID {id} does not exist"),
            id,
        ))
    }
    /// `c_ID[i][j]` (1-based) of a global array.
    fn compute_array(&mut self, id: &str, i: usize, j: usize) -> CmdResult<f64> {
        let _ = (i, j);
        Err(CmdError::at(
            format!("Variable formula compute ID {id} does not exist"),
            id,
        ))
    }
    /// `f_ID[i][j]` (1-based) of a global array.
    fn fix_array(&mut self, id: &str, i: usize, j: usize) -> CmdResult<f64> {
        let _ = (i, j);
        Err(CmdError::at(
            format!("Variable formula fix ID {id} does not exist"),
            id,
        ))
    }
    /// `x[ID]`, `vx[ID]`, `mass[ID]`, `type[ID]` ... `None`: `name` is not a per-atom keyword.
    fn atom_by_id(&mut self, name: &str, id: i64) -> Option<CmdResult<f64>> {
        let _ = (name, id);
        None
    }
    /// Number of owned atoms (the length of every per-atom vector).
    fn nlocal(&self) -> usize {
        0
    }
    /// A per-atom keyword in atom-style formulas (`id x y z vx vy vz fx fy fz mass type mol`).
    /// `None`: not a per-atom keyword.
    fn atom_vector(&mut self, name: &str) -> Option<CmdResult<Vec<f64>>> {
        let _ = name;
        None
    }
    /// A per-atom compute (`c_ID` or `c_ID[i]`) in an atom-style formula.
    fn compute_peratom(&mut self, id: &str, index: Option<usize>) -> CmdResult<Vec<f64>> {
        let _ = index;
        Err(CmdError::at(
            format!("Variable formula compute ID {id} does not exist"),
            id,
        ))
    }
    /// Whether `c_ID` names a per-atom compute (decides global vs per-atom meaning).
    fn compute_is_peratom(&mut self, id: &str) -> Option<bool> {
        let _ = id;
        None
    }
    /// A per-atom fix value (`f_ID` / `f_ID[i]`) in an atom-style formula.
    fn fix_peratom(&mut self, id: &str, index: Option<usize>) -> CmdResult<Vec<f64>> {
        let _ = index;
        Err(CmdError::at(
            format!("Variable formula fix ID {id} does not exist"),
            id,
        ))
    }
    fn fix_is_peratom(&mut self, id: &str) -> Option<bool> {
        let _ = id;
        None
    }
    /// `gmask(g)`: 1 for owned atoms in group g, else 0.
    fn group_mask(&mut self, group: &str) -> CmdResult<Vec<f64>> {
        Err(CmdError::at(
            format!("Group ID {group} in variable formula does not exist"),
            group,
        ))
    }
    /// `rmask(r)`: 1 for owned atoms inside region r, else 0.
    fn region_mask(&mut self, region: &str) -> CmdResult<Vec<f64>> {
        Err(CmdError::at(
            format!("Region ID {region} in variable formula does not exist"),
            region,
        ))
    }
    /// `is_available(category, name)`, `is_active(category, name)`, `is_defined(category, name)`
    /// for categories the engine owns (compute, fix, group, region, dump, style names...).
    fn feature(&mut self, func: &str, category: &str, name: &str) -> Option<CmdResult<f64>> {
        let _ = (func, category, name);
        None
    }
    /// `extract_setting(name)` (dimension, world_size, ...).
    fn extract_setting(&mut self, name: &str) -> Option<f64> {
        let _ = name;
        None
    }
    /// A global vector for `sum() min() max() ave() trap() slope()`: `kind` is `'c'` (compute)
    /// or `'f'` (fix), `index` a 1-based column of a global array. `None`: no such ID.
    fn global_vector(
        &mut self,
        kind: char,
        id: &str,
        index: Option<usize>,
    ) -> Option<CmdResult<Vec<f64>>> {
        let _ = (kind, id, index);
        None
    }
    /// The current timestep (LAMMPS `update->ntimestep`; vector-style variables keep their
    /// values for one step).
    fn ntimestep(&self) -> u64 {
        0
    }
    /// Whether a simulation box exists (thermo keywords need one).
    fn box_exists(&self) -> bool {
        false
    }
}

/// An `EvalEnv` with nothing behind it.
pub struct NoEngine;
impl EvalEnv for NoEngine {}

/// One supported name of one kind, with its one-line doc.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StyleDoc {
    /// "command", "atom_style", "pair_style", "bond_style", "fix", "compute", "dump", "region".
    pub kind: &'static str,
    pub name: &'static str,
    pub doc: &'static str,
}

/// LAMMPS's `utils::logical`: yes/on/true/1 or no/off/false/0, else its error at the word.
pub fn logical(w: &str) -> CmdResult<bool> {
    match w {
        "yes" | "on" | "true" | "1" => Ok(true),
        "no" | "off" | "false" | "0" => Ok(false),
        _ => Err(CmdError::at(
            format!("Expected boolean parameter instead of '{w}' in input script or data file"),
            w,
        )),
    }
}

/// The whitespace-separated words of `s`, owned (a command's arguments).
pub fn words(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

/// Closest name within edit distance 2 (or a prefix match), for "did you mean".
pub fn suggest<'a>(word: &str, names: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(usize, &str)> = None;
    let len = word.chars().count();
    for n in names {
        let limit = if word.len() <= 3 { 1 } else { 2 };
        // the distance is at least the difference in length: skip the quadratic table when
        // that alone rules the name out (a 10 MB word must not take seconds)
        if len.abs_diff(n.chars().count()) > limit {
            continue;
        }
        let d = levenshtein(word, n);
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, n));
        }
    }
    best.map(|(_, n)| n)
}

/// Edit distance counting a swap of two neighbouring letters as one edit (`rnu` -> `run`),
/// as well as an insertion, deletion or substitution (optimal string alignment).
pub fn levenshtein(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev2: Vec<usize> = vec![0; b.len() + 1];
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for i in 1..=a.len() {
        cur[0] = i;
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            cur[j] = (prev[j] + 1).min(cur[j - 1] + 1).min(prev[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                cur[j] = cur[j].min(prev2[j - 2] + 1);
            }
        }
        std::mem::swap(&mut prev2, &mut prev);
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}
