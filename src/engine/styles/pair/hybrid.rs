//! `pair_style hybrid` and `hybrid/overlay` (spec §6.2): sub-styles compute in the order
//! listed, each on a skip list holding only its assigned type pairs. `pair_coeff I J none`
//! gives a pair no interaction.

use super::api::{PairEnv, PairStyle, PairTally, TypePairs, Vatom, VatomResult};
use super::fuse_heat::FusedHeat;
use super::sph_coeffs::PairTable;
use super::sph_heatconduction::SphHeatConduction;
use super::sph_taitwater::Tait;
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::{Lists, NeighList};

pub struct Hybrid {
    pub overlay: bool,
    pub styles: Vec<Box<dyn PairStyle>>,
    /// Sub-style names (with duplicates) for `pair_coeff I J name [k]`.
    pub names: Vec<String>,
    /// map[i][j] = sub-styles assigned to type pair (i <= j).
    pub map: Vec<Vec<Vec<usize>>>,
    /// pair set to `none`.
    pub none: Vec<Vec<bool>>,
    ntypes: usize,
    cache_id: u64,
    /// per sub-style: its skip lists, or `None` when it takes every type pair (the build's
    /// own lists)
    sublists: Vec<Option<Lists>>,
    /// `-sf opt`: (Tait sub-style, heat sub-style) when the heat style's pairs are fused
    /// into the Tait style's walk on the type pairs `fused[i][j]` (i <= j; `fuse_heat.rs`)
    fusion: Option<(usize, usize)>,
    fused: Vec<Vec<bool>>,
    /// the heat sub-style has no pair left of its own (every one fused): not run
    heat_idle: bool,
    /// per sub-style: `pair_modify [pair NAME] neigh/trim` (default yes)
    trim: Vec<bool>,
    /// per sub-style: the cutoff of the build LAMMPS's list for it comes from, when not the
    /// master build (`system/sublists.rs`; the exact loops read it)
    roots: Vec<Option<f64>>,
}

impl Hybrid {
    pub fn new(overlay: bool) -> Self {
        Hybrid {
            overlay,
            styles: Vec::new(),
            names: Vec::new(),
            map: Vec::new(),
            none: Vec::new(),
            ntypes: 0,
            cache_id: u64::MAX,
            sublists: Vec::new(),
            fusion: None,
            fused: Vec::new(),
            heat_idle: false,
            trim: Vec::new(),
            roots: Vec::new(),
        }
    }
    /// Under `-sf opt`, the first `sph/heatconduction` sub-style fuses into the walk of the
    /// first Tait sub-style on the type pairs both are assigned where heat's cutoff does not
    /// exceed the Tait style's (`fuse_heat.rs`): (Tait index, heat index, fused[i][j] for
    /// i <= j, whether every heat pair is fused), or `None`.
    #[allow(clippy::type_complexity)]
    fn fusable(&self) -> Option<(usize, usize, Vec<Vec<bool>>, bool)> {
        let find = |f: &dyn Fn(&dyn PairStyle) -> bool| {
            (0..self.styles.len()).find(|&k| self.styles[k].runs_opt() && f(&*self.styles[k]))
        };
        let m = find(&|s| heat_table(s).is_some())?;
        let k = find(&|s| tait_table(s).is_some())?;
        let (ht, tt) = (heat_table(&*self.styles[m])?, tait_table(&*self.styles[k])?);
        let n = self.ntypes;
        let mut fused = vec![vec![false; n + 1]; n + 1];
        let (mut any, mut all) = (false, true);
        for i in 1..=n {
            for j in i..=n {
                if self.assigned(m, i, j) {
                    let f = self.assigned(k, i, j) && FusedHeat::fusable(ht, tt, i, j);
                    fused[i][j] = f;
                    any |= f;
                    all &= f;
                }
            }
        }
        any.then_some((k, m, fused, all))
    }
    /// Make the fusion plan (`fusable`) and hand the Tait style its heat terms.
    fn plan_fusion(&mut self) {
        for s in self.styles.iter_mut() {
            set_fused(&mut **s, None);
        }
        self.fusion = None;
        self.heat_idle = false;
        self.fused = Vec::new();
        let Some((k, m, fused, all)) = self.fusable() else {
            return;
        };
        let (Some(ht), Some(tt)) = (heat_table(&*self.styles[m]), tait_table(&*self.styles[k]))
        else {
            return;
        };
        let plan = FusedHeat::plan(ht, tt, |i, j| fused[i.min(j)][i.max(j)]);
        set_fused(&mut *self.styles[k], Some(plan));
        self.fusion = Some((k, m));
        self.fused = fused;
        self.heat_idle = all;
    }
    /// The per-sub-style skip lists for the current neighbor build (rebuilt when it changed).
    fn ensure_sublists(&mut self, atoms: &Atoms, lists: &Lists) {
        if self.cache_id != lists.order_id {
            self.plan_fusion();
            self.sublists.clear();
            for k in 0..self.styles.len() {
                let n = self.ntypes;
                // a fused heat style keeps only its pairs that are not fused
                let own = |i: usize, j: usize| {
                    self.assigned(k, i, j)
                        && !(self.fusion.is_some_and(|(_, m)| m == k)
                            && self.fused[i.min(j)][i.max(j)])
                };
                let mut involved = vec![false; n + 1];
                for i in 1..=n {
                    for j in 1..=n {
                        if own(i, j) {
                            involved[i] = true;
                        }
                    }
                }
                // the list LAMMPS derives from a build with a cutoff of its own: its rows hold
                // each pair with the owner (and ghost image) LAMMPS's list gives it, which the
                // first force evaluation of a run sees (ghosts' stale vest), in the exact and
                // the opt loops alike
                let root = self.roots.get(k).copied().flatten();
                let custom = root
                    .filter(|_| !self.styles[k].full_list() || self.styles[k].runs_opt())
                    .and_then(|c| lists.custom.iter().find(|(cc, _)| *cc == c))
                    .map(|(_, l)| l);
                // a sub-style of every type pair reads the build's own lists (no copy)
                if custom.is_none() && (1..=n).all(|i| (i..=n).all(|j| own(i, j))) {
                    self.sublists.push(None);
                    continue;
                }
                let keep = |ti: usize, tj: usize| own(ti, tj);
                let keep_i = |ti: usize| involved[ti];
                let filter = |l: &NeighList| {
                    let mut s = l.filtered(&atoms.typ, &keep, &keep_i);
                    s.skip_type = involved.iter().map(|&b| !b).collect();
                    s
                };
                // the half list for exact loops and for opt styles (their per-atom energies and
                // sph/idealgas's one-sided fallback); the full one for styles that ask for it
                // (sph/rhosum, which needs no half list, and every opt loop)
                let st = &self.styles[k];
                let sub = Lists {
                    half: if let Some(l) = custom {
                        filter(l)
                    } else if !st.full_list() || st.runs_opt() {
                        filter(&lists.half)
                    } else {
                        NeighList::default()
                    },
                    full: if self.styles[k].full_list() {
                        lists.full.as_ref().map(filter)
                    } else {
                        None
                    },
                    build_id: lists.build_id,
                    order_id: lists.order_id,
                    custom: Vec::new(),
                };
                self.sublists.push(Some(sub));
            }
            self.cache_id = lists.order_id;
        }
    }
    /// The sub-style that `NAME [k] ...` names (`pair_coeff I J NAME [k] args`, `pair_modify
    /// pair NAME [k] args`): the index k (1-based) follows the name when several sub-styles
    /// have it, as LAMMPS reads them. Its position in `styles` and the words after it; Err(true)
    /// when no sub-style has the name, Err(false) when the index is missing or out of range.
    fn pick<'a>(&self, args: &'a [String]) -> Result<(usize, &'a [String]), bool> {
        let sub = &args[0];
        let matches: Vec<usize> = (0..self.names.len())
            .filter(|&k| self.names[k] == *sub)
            .collect();
        match matches.len() {
            0 => Err(true),
            1 => Ok((matches[0], &args[1..])),
            _ => {
                let idx = args
                    .get(1)
                    .and_then(|w| w.parse::<usize>().ok())
                    .filter(|&n| n >= 1 && n <= matches.len())
                    .ok_or(false)?;
                Ok((matches[idx - 1], &args[2..]))
            }
        }
    }
    fn assigned(&self, k: usize, i: usize, j: usize) -> bool {
        let (a, b) = (i.min(j), i.max(j));
        self.map[a][b].contains(&k)
    }
}

impl PairStyle for Hybrid {
    fn name(&self) -> &str {
        if self.overlay {
            "hybrid/overlay"
        } else {
            "hybrid"
        }
    }
    fn settings(&mut self, args: &[String], ntypes: usize) -> CmdResult {
        if args.is_empty() {
            return Err("Illegal pair_style hybrid command: no sub-styles".into());
        }
        self.styles.clear();
        self.names.clear();
        let mut i = 0;
        while i < args.len() {
            let name = &args[i];
            if name.starts_with("hybrid") {
                return Err(CmdError::at(
                    "Pair style hybrid cannot have hybrid as a sub-style",
                    name.as_str(),
                ));
            }
            if name == "none" {
                return Err(CmdError::at(
                    "Pair style hybrid cannot have none as a sub-style",
                    name.as_str(),
                ));
            }
            let mut st = super::create(name)?;
            let mut j = i + 1;
            while j < args.len() && !super::is_style_name(&args[j]) {
                j += 1;
            }
            st.settings(&args[i + 1..j], ntypes)?;
            self.styles.push(st);
            self.names.push(name.clone());
            i = j;
        }
        self.ntypes = ntypes;
        self.map = vec![vec![Vec::new(); ntypes + 1]; ntypes + 1];
        self.none = vec![vec![false; ntypes + 1]; ntypes + 1];
        self.cache_id = u64::MAX;
        Ok(())
    }
    fn coeff(&mut self, ij: TypePairs, args: &[String]) -> CmdResult {
        let Some(sub) = args.first() else {
            return Err("Incorrect args for pair coefficients: missing sub-style name".into());
        };
        if sub == "none" {
            for (i, j) in ij.iter() {
                self.map[i][j].clear();
                self.none[i][j] = true;
            }
            return Ok(());
        }
        let (k, rest) = self.pick(args).map_err(|unknown| {
            if !unknown {
                return CmdError::at(
                    format!("Pair coeff for hybrid has invalid style index for {sub}"),
                    sub.as_str(),
                );
            }
            let e = CmdError::at(
                format!("Pair coeff for hybrid has invalid style: {sub}"),
                sub.as_str(),
            );
            match crate::api::suggest(sub, self.names.iter().map(|s| s.as_str())) {
                Some(s) => e.hint(format!("did you mean '{s}'?")),
                None => e.hint(format!(
                    "the hybrid sub-styles are: {}",
                    self.names.join(", ")
                )),
            }
        })?;
        self.styles[k].coeff(ij, rest)?;
        for (i, j) in ij.iter() {
            self.none[i][j] = false;
            if self.overlay {
                if !self.map[i][j].contains(&k) {
                    self.map[i][j].push(k);
                }
            } else {
                self.map[i][j] = vec![k];
            }
        }
        self.cache_id = u64::MAX;
        Ok(())
    }
    fn init_one(&mut self, i: usize, j: usize) -> CmdResult<f64> {
        let (a, b) = (i.min(j), i.max(j));
        if self.none[a][b] {
            return Ok(0.0);
        }
        if self.map[a][b].is_empty() {
            return Err(CmdError::new("All pair coeffs are not set"));
        }
        let mut cut: f64 = 0.0;
        for &k in &self.map[a][b].clone() {
            cut = cut.max(self.styles[k].init_one(a, b)?);
        }
        Ok(cut)
    }
    fn is_set(&self, i: usize, j: usize) -> bool {
        let (a, b) = (i.min(j), i.max(j));
        self.none[a][b] || !self.map[a][b].is_empty()
    }
    /// PairHybrid::modify_params: `pair NAME [k] keywords...` applies the keywords to one
    /// sub-style; without `pair`, to every sub-style.
    fn modify_params(&mut self, args: &[String]) -> CmdResult {
        if args.is_empty() {
            return Err("Illegal pair_modify command".into());
        }
        let trim = |a: &[String]| -> Option<bool> {
            let k = a.iter().rposition(|w| w == "neigh/trim")?;
            Some(
                a.get(k + 1)
                    .is_some_and(|v| v == "yes" || v == "on" || v == "true"),
            )
        };
        self.trim.resize(self.styles.len(), true);
        if args[0] != "pair" {
            for st in self.styles.iter_mut() {
                st.modify_params(args)?;
            }
            if let Some(t) = trim(args) {
                self.trim.iter_mut().for_each(|x| *x = t);
            }
            return Ok(());
        }
        let Some(sub) = args.get(1) else {
            return Err(CmdError::at("Illegal pair_modify command", "pair"));
        };
        let (k, rest) = self.pick(&args[1..]).map_err(|unknown| {
            if unknown {
                CmdError::at(
                    format!("Unknown pair_modify hybrid sub-style {sub}"),
                    sub.as_str(),
                )
            } else {
                CmdError::at(
                    "Illegal pair_modify command: invalid sub-style index",
                    sub.as_str(),
                )
            }
        })?;
        if let Some(w) = rest
            .first()
            .filter(|w| *w == "special" || *w == "compute/tally")
        {
            return Err(CmdError::at(
                format!("pair_modify pair {sub} {w} is not supported by dmp"),
                w.as_str(),
            ));
        }
        self.styles[k].modify_params(rest)?;
        if let Some(t) = trim(rest) {
            self.trim[k] = t;
        }
        Ok(())
    }
    fn full_list(&self) -> bool {
        self.styles.iter().any(|s| s.full_list())
    }
    fn full_pair(&self, i: usize, j: usize) -> bool {
        (0..self.styles.len()).any(|k| {
            let s = &self.styles[k];
            s.full_list() && s.full_pair(i, j) && self.assigned(k, i, j)
        })
    }
    fn full_in_exact(&self) -> bool {
        self.styles.iter().any(|s| s.full_in_exact())
    }
    fn owner_sensitive(&self) -> bool {
        self.styles.iter().any(|s| s.owner_sensitive())
    }
    fn row_order_sensitive(&self) -> bool {
        self.styles.iter().any(|s| s.row_order_sensitive())
    }
    /// Opt only when every sub-style that adds forces has an opt loop: the opt loops tally
    /// their virial per pair, which cannot be mixed with an exact loop's Σ x·f.
    fn set_opt(&mut self, on: bool) -> bool {
        let all = on
            && self
                .styles
                .iter_mut()
                .all(|s| s.set_opt(true) || s.force_free());
        if !all {
            for s in self.styles.iter_mut() {
                s.set_opt(false);
            }
        }
        self.cache_id = u64::MAX;
        all
    }
    fn runs_opt(&self) -> bool {
        self.styles.iter().any(|s| s.runs_opt())
    }
    fn loops(&self) -> Vec<String> {
        let mut v: Vec<String> = self.styles.iter().flat_map(|s| s.loops()).collect();
        if let Some((k, m, fused, all)) = self.fusable() {
            let pairs: Vec<String> = (1..=self.ntypes)
                .flat_map(|i| (i..=self.ntypes).map(move |j| (i, j)))
                .filter(|&(i, j)| fused[i][j])
                .map(|(i, j)| format!("{i}-{j}"))
                .collect();
            v.push(format!(
                "{}: fused into {}'s walk on type pairs {}{}",
                self.names[m],
                self.names[k],
                pairs.join(" "),
                if all {
                    " (all of its pairs)"
                } else {
                    "; its own walk for the rest"
                }
            ));
        }
        v
    }
    fn scratch_bytes(&self) -> usize {
        let list = |l: &NeighList| l.neigh.capacity() * 4 + l.offsets.capacity() * 4;
        let subs: usize = self
            .sublists
            .iter()
            .flatten()
            .map(|l| list(&l.half) + l.full.as_ref().map_or(0, list))
            .sum();
        subs + self.styles.iter().map(|s| s.scratch_bytes()).sum::<usize>()
    }
    fn compute(&mut self, atoms: &mut Atoms, lists: &Lists, env: &PairEnv) -> PairTally {
        self.ensure_sublists(atoms, lists);
        let mut tally = PairTally::default();
        // f, drho and desph stay cleared until a style that adds forces has run
        let mut cleared = env.cleared;
        for (k, st) in self.styles.iter_mut().enumerate() {
            if self.heat_idle && self.fusion.is_some_and(|(_, m)| m == k) {
                continue; // every pair of it is in the Tait walk
            }
            let sub = PairEnv { cleared, ..*env };
            let t = st.compute(atoms, self.sublists[k].as_ref().unwrap_or(lists), &sub);
            cleared &= st.force_free();
            tally.add(t);
        }
        tally
    }
    fn energy_atom(&mut self, atoms: &Atoms, lists: &Lists, env: &PairEnv, eatom: &mut [f64]) {
        // PairHybrid::compute: each sub-style tallies on its own skip list, and the
        // sub-styles' eatom arrays are summed
        self.ensure_sublists(atoms, lists);
        for (k, st) in self.styles.iter_mut().enumerate() {
            st.energy_atom(
                atoms,
                self.sublists[k].as_ref().unwrap_or(lists),
                env,
                eatom,
            );
        }
    }
    /// PairHybrid::compute with vflag_atom: each sub-style tallies into its own vatom on its
    /// own skip list, and the hybrid's vatom sums them in sub-style order.
    fn virial_atom(&mut self, a: &Atoms, l: &Lists, e: &PairEnv, v: &mut Vatom) -> VatomResult {
        self.ensure_sublists(a, l);
        let mut sub = vec![[0.0; 6]; v.len()];
        for (k, st) in self.styles.iter_mut().enumerate() {
            sub.fill([0.0; 6]);
            st.virial_atom(a, self.sublists[k].as_ref().unwrap_or(l), e, &mut sub)?;
            for (v, s) in v.iter_mut().zip(&sub) {
                for c in 0..6 {
                    v[c] += s[c];
                }
            }
        }
        Ok(())
    }
    fn sub_styles(&mut self) -> Option<&mut Vec<Box<dyn PairStyle>>> {
        Some(&mut self.styles)
    }
    fn check_ijtype(&self, i: usize, j: usize, name: &str) -> bool {
        let (a, b) = (i.min(j), i.max(j));
        self.map[a][b].iter().any(|&k| self.names[k] == name)
    }
    fn sublist_plan(&mut self, skin: f64, cutneighmin: f64, cutneighmax: f64) -> Vec<f64> {
        use crate::engine::system::sublists::{plan, SubReq};
        let nt = self.ntypes;
        let cut_style = self.sublist_cutoffs();
        self.trim.resize(self.styles.len(), true);
        let reqs: Vec<SubReq> = (0..self.styles.len())
            .map(|k| {
                let skip: Vec<Vec<bool>> = (0..=nt)
                    .map(|i| {
                        (0..=nt)
                            .map(|j| i > 0 && j > 0 && !self.assigned(k, i.min(j), i.max(j)))
                            .collect()
                    })
                    .collect();
                let skips = skip.iter().flatten().any(|&b| b);
                SubReq {
                    cut: (self.trim[k] && cut_style[k] > 0.0).then_some(cut_style[k]),
                    skip: if skips { skip } else { Vec::new() },
                    full: self.styles[k].full_list(),
                }
            })
            .collect();
        self.roots = plan(&reqs, skin, cutneighmin, cutneighmax);
        self.cache_id = u64::MAX;
        let mut cuts: Vec<f64> = Vec::new();
        for c in self.roots.iter().flatten() {
            if !cuts.contains(c) {
                cuts.push(*c);
            }
        }
        cuts
    }
    fn sublist_cutoffs(&mut self) -> Vec<f64> {
        let nt = self.ntypes;
        let mut cut_style = vec![0.0f64; self.styles.len()];
        for i in 1..=nt {
            for j in i..=nt {
                for &k in self.map.get(i).and_then(|r| r.get(j)).into_iter().flatten() {
                    if let Ok(c) = self.styles[k].init_one(i, j) {
                        cut_style[k] = cut_style[k].max(c);
                    }
                }
            }
        }
        cut_style
    }
}

/// `st`'s coefficient table when it is `sph/heatconduction`.
fn heat_table(st: &dyn PairStyle) -> Option<&PairTable> {
    st.as_any()?
        .downcast_ref::<SphHeatConduction>()
        .map(|h| &h.t)
}

/// `st`'s coefficient table when it is a Tait style (`sph/taitwater`, `.../morris`).
fn tait_table(st: &dyn PairStyle) -> Option<&PairTable> {
    let a = st.as_any()?;
    a.downcast_ref::<Tait<false>>()
        .map(|t| &t.t)
        .or_else(|| a.downcast_ref::<Tait<true>>().map(|t| &t.t))
}

/// Give a Tait style's opt walk the heat terms to add (`None`: none); other styles ignore it.
fn set_fused(st: &mut dyn PairStyle, fused: Option<FusedHeat>) {
    let Some(a) = st.as_any_mut() else {
        return;
    };
    if let Some(t) = a.downcast_mut::<Tait<false>>() {
        t.fused = fused;
    } else if let Some(t) = a.downcast_mut::<Tait<true>>() {
        t.fused = fused;
    }
}

#[cfg(test)]
mod tests {
    use super::super::api::{PairStyle, TypePairs};
    use super::Hybrid;

    fn words(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    /// hybrid/overlay of morris and heat over three types, with `coeffs` lines
    /// ("I J style args"), initialised as a run would, under opt when `opt`.
    fn hybrid(coeffs: &[&str], opt: bool) -> Hybrid {
        let mut h = Hybrid::new(true);
        h.settings(&words("sph/taitwater/morris sph/heatconduction"), 3)
            .unwrap();
        for c in coeffs {
            let w = words(c);
            let ij = TypePairs::parse(&w[0], &w[1], 3).unwrap();
            h.coeff(ij, &w[2..]).unwrap();
        }
        for i in 1..=3 {
            for j in i..=3 {
                if h.is_set(i, j) {
                    h.init_one(i, j).unwrap();
                }
            }
        }
        assert_eq!(h.set_opt(opt), opt);
        h
    }

    fn fused_line(h: &Hybrid) -> Option<String> {
        h.loops().into_iter().find(|l| l.contains("fused into"))
    }

    #[test]
    fn heat_fuses_on_shared_pairs_within_the_tait_cutoff() {
        let h = hybrid(
            &[
                "* * sph/taitwater/morris 1.0 1.0 0.1 0.03",
                "2 2 sph/taitwater/morris 1.0 1.0 0.1 0.02",
                "1 1 sph/heatconduction 1.0e-4 0.03",
                "1 2 sph/heatconduction 1.0e-4 0.01",
                "2 2 sph/heatconduction 1.0e-4 0.025",
            ],
            true,
        );
        // 1-1 (equal cutoffs) and 1-2 (within) fuse; 2-2 (0.025 beyond 0.02) keeps its walk;
        // 1-3, 2-3, 3-3 have no heat
        assert_eq!(
            fused_line(&h).as_deref(),
            Some(
                "sph/heatconduction: fused into sph/taitwater/morris's walk on type pairs \
                 1-1 1-2; its own walk for the rest"
            )
        );
    }

    #[test]
    fn all_heat_pairs_fused_leaves_no_walk_of_its_own() {
        let h = hybrid(
            &[
                "* * sph/taitwater/morris 1.0 1.0 0.1 0.03",
                "* * sph/heatconduction 1.0e-4 0.03",
            ],
            true,
        );
        let l = fused_line(&h).expect("fused");
        assert!(l.ends_with("(all of its pairs)"), "{l}");
    }

    #[test]
    fn no_fusion_without_opt_or_without_shared_pairs() {
        let coeffs = [
            "* * sph/taitwater/morris 1.0 1.0 0.1 0.03",
            "* * sph/heatconduction 1.0e-4 0.03",
        ];
        assert_eq!(fused_line(&hybrid(&coeffs, false)), None);
        // heat's cutoff beyond the Tait one's on its only pair
        let wide = [
            "* * sph/taitwater/morris 1.0 1.0 0.1 0.02",
            "1 1 sph/heatconduction 1.0e-4 0.03",
        ];
        assert_eq!(fused_line(&hybrid(&wide, true)), None);
    }
}
