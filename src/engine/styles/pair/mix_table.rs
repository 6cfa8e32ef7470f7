//! The per-type-pair coefficient table of the Lennard-Jones-like styles (lj/cut, morse, soft):
//! `pair_style NAME rc_global`, `pair_coeff I J p1 .. pK [rc]` over type ranges, the set flags,
//! a re-issued `pair_style` resetting the explicit cutoffs, `init_one`'s mixing of an unset I,J
//! from I,I and J,J (or its error), the mirrored [j][i] entries and cutsq, and the restart /
//! data-file layout of the coefficients (LAMMPS's PairLJCut, PairMorse, PairSoft all keep
//! them alike). Each parameter is a 1-based (n+1)² table found by its LAMMPS name (what
//! `Pair::extract` gives out), followed by the tables `init_one` derives from them.
#![allow(clippy::needless_range_loop)]

use super::api::TypePairs;
use super::mixing::{not_set_error, table, Mix, PairModify};
use crate::api::{CmdError, CmdResult};
use crate::engine::system::restart_io::{RestartReader, RestartWriter};
use std::marker::PhantomData;

/// How an unset I,J parameter comes from I,I and J,J.
#[derive(Clone, Copy, Debug)]
pub enum Rule {
    /// `Pair::mix_energy(p_ii, p_jj, s_ii, s_jj)`, s the parameter at this index (sigma).
    Energy(usize),
    /// `Pair::mix_distance(p_ii, p_jj)`.
    Distance,
    /// sqrt(p_ii p_jj) whatever the mix rule (soft's A).
    Geometric,
}

/// What a style's table holds.
pub trait Spec {
    const STYLE: &'static str;
    /// The `pair_coeff` parameters, in their order, by their LAMMPS (extract) names.
    const PARAMS: &'static [&'static str];
    /// The tables `init_one` derives (mirrored to [j][i] with the parameters).
    const DERIVED: &'static [&'static str];
    /// The `pair_coeff` arguments for the error message, e.g. "epsilon sigma [rc]".
    const USAGE: &'static str;
    /// One rule per parameter for an unset I,J (the cutoff mixes by `mix_distance`); `None`:
    /// the style does not mix, every I,J must be set.
    const MIX: Option<&'static [Rule]>;
    /// The settings `write_restart_settings` stores after the global cutoff, in its order.
    const RESTART: &'static [Flag];
}

/// One flag of a style's restart settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flag {
    /// offset_flag (`pair_modify shift`)
    Offset,
    /// mix_flag
    Mix,
    /// mix_flag, of a style that mixes geometrically only (soft)
    MixGeometric,
    /// tail_flag: no style of dmp has tail corrections, so a restart with them is refused
    Tail,
}

pub struct MixTable<S> {
    pub n: usize,
    pub cut_global: f64,
    pub m: PairModify,
    /// `S::PARAMS` then `S::DERIVED`, each indexed [i][j].
    pub p: Vec<Vec<Vec<f64>>>,
    pub cut: Vec<Vec<f64>>,
    pub cutsq: Vec<Vec<f64>>,
    pub set: Vec<Vec<bool>>,
    spec: PhantomData<fn() -> S>,
}

impl<S> Default for MixTable<S> {
    fn default() -> Self {
        MixTable {
            n: 0,
            cut_global: 0.0,
            m: PairModify::default(),
            p: Vec::new(),
            cut: Vec::new(),
            cutsq: Vec::new(),
            set: Vec::new(),
            spec: PhantomData,
        }
    }
}

impl<S: Spec> MixTable<S> {
    /// Fresh zeroed tables for n types (the global cutoff and pair_modify flags are kept).
    pub fn allocate(&mut self, n: usize) {
        self.n = n;
        self.p = (0..S::PARAMS.len() + S::DERIVED.len())
            .map(|_| table(n))
            .collect();
        self.cut = table(n);
        self.cutsq = table(n);
        self.set = vec![vec![false; n + 1]; n + 1];
    }

    /// The index in `p` of a parameter or derived table by name.
    pub fn index(name: &str) -> Option<usize> {
        S::PARAMS.iter().chain(S::DERIVED).position(|&p| p == name)
    }
    /// A parameter (or derived) table by its name.
    pub fn get(&self, name: &str) -> Option<&Vec<Vec<f64>>> {
        Self::index(name).and_then(|k| self.p.get(k))
    }
    pub fn get_mut(&mut self, name: &str) -> Option<&mut Vec<Vec<f64>>> {
        Self::index(name).and_then(|k| self.p.get_mut(k))
    }

    /// `pair_style NAME rc_global`: a re-issued style keeps the coefficients, and explicitly
    /// set cutoffs take the new global value.
    pub fn settings(&mut self, args: &[String], ntypes: usize) -> CmdResult {
        if args.len() != 1 {
            return Err(CmdError::new(format!(
                "Illegal pair_style {} command: expected one global cutoff",
                S::STYLE
            )));
        }
        self.cut_global = crate::engine::parse_f64(&args[0])?;
        if self.n != ntypes || self.set.is_empty() {
            self.allocate(ntypes);
        } else {
            for i in 1..=self.n {
                for j in i..=self.n {
                    if self.set[i][j] {
                        self.cut[i][j] = self.cut_global;
                    }
                }
            }
        }
        Ok(())
    }

    /// `pair_coeff I J p1 .. pK [rc]` for the type pairs of `ij`.
    pub fn coeff(&mut self, ij: TypePairs, args: &[String]) -> CmdResult {
        let k = S::PARAMS.len();
        if args.len() < k || args.len() > k + 1 {
            return Err(CmdError::new(format!(
                "Incorrect args for pair coefficients: pair {} takes {}, got {} values",
                S::STYLE,
                S::USAGE,
                args.len()
            )));
        }
        if self.n < ij.ihi.max(ij.jhi) {
            self.allocate(ij.ihi.max(ij.jhi));
        }
        let vals = args[..k]
            .iter()
            .map(|w| crate::engine::parse_f64(w))
            .collect::<CmdResult<Vec<f64>>>()?;
        let c = match args.get(k) {
            Some(w) => crate::engine::parse_f64(w)?,
            None => self.cut_global,
        };
        let mut count = 0;
        for (i, j) in ij.iter() {
            for (t, &v) in self.p.iter_mut().zip(&vals) {
                t[i][j] = v;
            }
            self.cut[i][j] = c;
            self.set[i][j] = true;
            count += 1;
        }
        if count == 0 {
            return Err(CmdError::new("Incorrect args for pair coefficients"));
        }
        Ok(())
    }

    /// The first half of `init_one`: (i, j) ordered i <= j, an unset pair mixed from I,I and
    /// J,J by `S::MIX`, LAMMPS's "All pair coeffs are not set" when it cannot be.
    pub fn init_ij(&mut self, i: usize, j: usize) -> CmdResult<(usize, usize)> {
        let (i, j) = (i.min(j), i.max(j));
        if i < 1 || j > self.n {
            return Err(not_set_error(&self.set, self.n));
        }
        if self.set[i][j] {
            return Ok((i, j));
        }
        let Some(rules) = S::MIX else {
            return Err(not_set_error(&self.set, self.n));
        };
        if !(self.set[i][i] && self.set[j][j]) {
            return Err(not_set_error(&self.set, self.n));
        }
        for (k, rule) in rules.iter().enumerate() {
            let (a, b) = (self.p[k][i][i], self.p[k][j][j]);
            self.p[k][i][j] = match *rule {
                Rule::Energy(s) => self.m.mix_energy(a, b, self.p[s][i][i], self.p[s][j][j]),
                Rule::Distance => self.m.mix_distance(a, b),
                Rule::Geometric => (a * b).sqrt(),
            };
        }
        self.cut[i][j] = self.m.mix_distance(self.cut[i][i], self.cut[j][j]);
        Ok((i, j))
    }

    /// The end of `init_one` (i <= j): every table's [i][j] mirrored to [j][i], cutsq both
    /// ways; the cutoff.
    pub fn mirror(&mut self, i: usize, j: usize) -> f64 {
        for t in self.p.iter_mut() {
            t[j][i] = t[i][j];
        }
        let c = self.cut[i][j];
        self.cut[j][i] = c;
        self.cutsq[i][j] = c * c;
        self.cutsq[j][i] = c * c;
        c
    }

    pub fn is_set(&self, i: usize, j: usize) -> bool {
        let (a, b) = (i.min(j), i.max(j));
        a >= 1 && b <= self.n && self.set[a][b]
    }

    /// `Pair::write_restart`: the global cutoff and `S::RESTART` flags, then for each I <= J
    /// the set flag and, when set, the parameters and the cutoff.
    pub fn write_restart(&self, w: &mut RestartWriter) {
        w.double(self.cut_global);
        for f in S::RESTART {
            w.int(match f {
                Flag::Offset => i32::from(self.m.shift),
                Flag::Mix | Flag::MixGeometric => self.m.mix.code(),
                Flag::Tail => i32::from(self.m.tail),
            });
        }
        for i in 1..=self.n {
            for j in i..=self.n {
                w.int(i32::from(self.set[i][j]));
                if self.set[i][j] {
                    for t in &self.p[..S::PARAMS.len()] {
                        w.double(t[i][j]);
                    }
                    w.double(self.cut[i][j]);
                }
            }
        }
    }
    /// `Pair::read_restart` of what `write_restart` wrote, into fresh tables for `ntypes`.
    pub fn read_restart(&mut self, r: &mut RestartReader, ntypes: usize) -> Result<(), String> {
        self.cut_global = r.double()?;
        for f in S::RESTART {
            let v = r.int()?;
            match f {
                Flag::Offset => self.m.shift = v != 0,
                Flag::Mix => {
                    self.m.mix = Mix::from_code(v).ok_or(format!("unknown pair mix flag {v}"))?
                }
                Flag::MixGeometric if v != 0 => {
                    return Err(format!(
                        "pair_modify mix {v} is not supported by dmp (geometric only)"
                    ))
                }
                Flag::MixGeometric => {}
                Flag::Tail if v != 0 => {
                    return Err(format!(
                        "pair {} with tail corrections is not supported by dmp",
                        S::STYLE
                    ))
                }
                Flag::Tail => self.m.tail = false,
            }
        }
        self.allocate(ntypes);
        for i in 1..=ntypes {
            for j in i..=ntypes {
                let set = r.int()?;
                self.set[i][j] = set != 0;
                if set != 0 {
                    for k in 0..S::PARAMS.len() {
                        self.p[k][i][j] = r.double()?;
                    }
                    self.cut[i][j] = r.double()?;
                }
            }
        }
        Ok(())
    }

    /// `write_data`'s "Pair Coeffs" lines: "i p1 .. pK" of I,I (%g), no cutoff.
    pub fn data_coeffs(&self) -> Vec<String> {
        (1..=self.n)
            .map(|i| {
                let mut s = i.to_string();
                for t in &self.p[..S::PARAMS.len()] {
                    s.push(' ');
                    s.push_str(&crate::format::fmt_g(t[i][i], 6));
                }
                s
            })
            .collect()
    }
}

/// The `PairStyle` methods a style with a `MixTable` named `t` takes from it: settings, coeff,
/// is_set, restart_info, write_restart, read_restart, data_coeffs.
macro_rules! table_methods {
    () => {
        fn settings(&mut self, args: &[String], ntypes: usize) -> $crate::api::CmdResult {
            self.t.settings(args, ntypes)
        }
        fn coeff(
            &mut self,
            ij: $crate::engine::styles::pair::api::TypePairs,
            args: &[String],
        ) -> $crate::api::CmdResult {
            self.t.coeff(ij, args)
        }
        fn is_set(&self, i: usize, j: usize) -> bool {
            self.t.is_set(i, j)
        }
        fn restart_info(&self) -> bool {
            true
        }
        fn write_restart(&self, w: &mut $crate::engine::system::restart_io::RestartWriter) {
            self.t.write_restart(w)
        }
        fn read_restart(
            &mut self,
            r: &mut $crate::engine::system::restart_io::RestartReader,
            ntypes: usize,
        ) -> Result<(), String> {
            self.t.read_restart(r, ntypes)
        }
        fn data_coeffs(&self) -> Option<Vec<String>> {
            Some(self.t.data_coeffs())
        }
    };
}
pub(crate) use table_methods;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::words;

    /// A table like lj/cut's: two parameters (the first mixes as an energy with the second
    /// as its sigma), one derived table.
    struct T;
    impl Spec for T {
        const STYLE: &'static str = "t";
        const PARAMS: &'static [&'static str] = &["e", "s"];
        const DERIVED: &'static [&'static str] = &["d"];
        const USAGE: &'static str = "e s [rc]";
        const MIX: Option<&'static [Rule]> = Some(&[Rule::Energy(1), Rule::Distance]);
        const RESTART: &'static [Flag] = &[Flag::Offset, Flag::Mix];
    }

    #[test]
    fn coefficients_mixing_names_and_restart() {
        let mut t = MixTable::<T>::default();
        t.settings(&words("2.5"), 3).unwrap();
        t.coeff(TypePairs::one(1, 1), &words("1.0 4.0")).unwrap();
        t.coeff(TypePairs::one(2, 2), &words("9.0 1.0 3.0"))
            .unwrap();
        assert!(t.coeff(TypePairs::one(1, 1), &words("1.0")).is_err());
        assert!(t
            .coeff(TypePairs::one(1, 1), &words("1.0 2.0 3.0 4.0"))
            .is_err());
        // geometric: e = sqrt(1·9), s = sqrt(4·1), rc = sqrt(2.5·3)
        assert_eq!(t.init_ij(2, 1).unwrap(), (1, 2));
        assert_eq!(t.mirror(1, 2), (2.5f64 * 3.0).sqrt());
        assert_eq!(t.get("e").unwrap()[2][1], 3.0);
        assert_eq!(t.get("s").unwrap()[1][2], 2.0);
        assert_eq!(t.cutsq[2][1], t.cut[1][2] * t.cut[1][2]);
        assert!(t.get("d").is_some() && t.get("x").is_none());
        assert!(t.is_set(2, 2) && !t.is_set(1, 2) && !t.is_set(0, 1));
        // type 3 has no coefficients: LAMMPS's status table
        let e = t.init_ij(1, 3).unwrap_err();
        assert!(format!("{e:?}").contains("All pair coeffs are not set"));
        assert_eq!(t.data_coeffs(), vec!["1 1 4", "2 9 1", "3 0 0"]);
        // re-issued pair_style: the explicit cutoffs take the new global value
        t.settings(&words("2.0"), 3).unwrap();
        assert_eq!(t.cut[2][2], 2.0);
        t.m.shift = true;
        let mut w = RestartWriter::default();
        t.write_restart(&mut w);
        let mut u = MixTable::<T>::default();
        u.read_restart(&mut RestartReader::new(&w.buf), 3).unwrap();
        assert!(u.m.shift && u.cut_global == 2.0 && u.is_set(1, 1) && !u.is_set(1, 2));
        assert_eq!((u.p[0][2][2], u.p[1][2][2], u.cut[2][2]), (9.0, 1.0, 2.0));
    }
}
