//! The pair-style trait (LAMMPS `Pair`: settings, coeff, init_one, compute).

use crate::api::CmdResult;
use crate::engine::system::atoms::Atoms;
use crate::engine::system::neighbor::Lists;
use crate::engine::system::restart_io::{RestartReader, RestartWriter};

/// Per-atom virial, six components per atom (compute stress/atom).
pub type Vatom = [[f64; 6]];
/// The result of `PairStyle::virial_atom`.
pub type VatomResult = Result<(), String>;

/// What a pair compute can read besides the atoms.
#[derive(Clone, Copy)]
pub struct PairEnv {
    pub dimension: usize,
    /// special_lj weights by level (index 0 = ordinary pair = 1.0).
    pub special_lj: [f64; 4],
    pub ntimestep: u64,
    pub nthreads: usize,
    /// The virial is tallied on this step (opt styles then return it per pair).
    pub virial: bool,
    /// `Some(moving)`: on this step nothing reads the forces of still atoms (those in no
    /// group of the groupbits `moving`, with vest exactly zero) nor the virial, so an opt
    /// loop may leave out the pairs of two still atoms when their other terms vanish.
    pub still: Option<u32>,
    /// The groupbits `moving` of `still` when such steps come in this run (`still` is then
    /// Some on the steps that tally no virial): an opt loop lists its still rows' walks from
    /// the first step on.
    pub moving: Option<u32>,
    /// Every atom's f, drho and desph (owned and ghosts) holds +0.0 (cleared, nothing added
    /// since): an opt loop may sum straight into them. False: it looks for itself.
    pub cleared: bool,
}

/// Energy tallied by one compute.
#[derive(Debug, Clone, Copy, Default)]
pub struct PairTally {
    pub evdwl: f64,
    /// The pair virial, tallied per pair by an opt (gather) loop; `None`: the caller derives
    /// it from Σ x·f over owned and ghost atoms (exact loops, LAMMPS's fdotr).
    pub virial: Option<[f64; 6]>,
}

impl PairTally {
    /// Sum of two sub-styles' tallies (hybrid).
    pub fn add(&mut self, o: PairTally) {
        self.evdwl += o.evdwl;
        if let Some(w) = o.virial {
            let v = self.virial.get_or_insert([0.0; 6]);
            for k in 0..6 {
                v[k] += w[k];
            }
        }
    }
}

/// The type pairs a `pair_coeff I J` (or `fix adapt pair ... I J`) names: the I range
/// ilo..=ihi and the J range jlo..=jhi (1-based, inclusive; `pair_coeff` swaps numeric I > J
/// so that the I range is the lower one, as LAMMPS does).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TypePairs {
    pub ilo: usize,
    pub ihi: usize,
    pub jlo: usize,
    pub jhi: usize,
}

impl TypePairs {
    /// The single type pair (i, j).
    pub fn one(i: usize, j: usize) -> Self {
        TypePairs {
            ilo: i,
            ihi: i,
            jlo: j,
            jhi: j,
        }
    }
    /// The ranges of two type words (`*`, `n*`, `*n`, `m*n`, `n`; see `bounds`), as given.
    pub fn parse(iword: &str, jword: &str, ntypes: usize) -> CmdResult<Self> {
        let (ilo, ihi) = bounds(iword, ntypes)?;
        let (jlo, jhi) = bounds(jword, ntypes)?;
        Ok(TypePairs { ilo, ihi, jlo, jhi })
    }
    /// The pairs (i, j) with i <= j in LAMMPS's loop order: i = ilo..=ihi, then
    /// j = max(jlo, i)..=jhi.
    pub fn iter(self) -> impl Iterator<Item = (usize, usize)> {
        (self.ilo..=self.ihi).flat_map(move |i| (self.jlo.max(i)..=self.jhi).map(move |j| (i, j)))
    }
    /// The I range ilo..=ihi (the types LAMMPS's per-type SPH quirks write).
    pub fn is(self) -> std::ops::RangeInclusive<usize> {
        self.ilo..=self.ihi
    }
}

pub trait PairStyle: Send {
    fn name(&self) -> &str;
    /// `pair_style NAME args...`
    fn settings(&mut self, args: &[String], ntypes: usize) -> CmdResult;
    /// `pair_coeff I J args...` with I, J already expanded to ranges (`TypePairs`).
    fn coeff(&mut self, ij: TypePairs, args: &[String]) -> CmdResult;
    /// Cutoff of type pair (i, j) at run init; Err if coefficients are missing.
    fn init_one(&mut self, i: usize, j: usize) -> CmdResult<f64>;
    /// Whether coefficients for (i, j) were set explicitly (i <= j).
    fn is_set(&self, i: usize, j: usize) -> bool;
    /// `pair_modify args...` (LAMMPS `Pair::modify_params`). The default checks the keywords
    /// and keeps nothing: right for styles that neither shift nor mix (the SPH styles need
    /// every coefficient set); soft and zero mix geometrically only, so another rule is
    /// refused for them rather than ignored.
    fn modify_params(&mut self, args: &[String]) -> CmdResult {
        let mut m = super::mixing::PairModify::default();
        m.apply(args)?;
        if m.mix != super::mixing::Mix::Geometric && matches!(self.name(), "soft" | "zero") {
            return Err(crate::api::CmdError::new(format!(
                "pair_modify mix {} is not supported by dmp for pair style {}",
                m.mix.name(),
                self.name()
            )));
        }
        // tail yes: these styles have no long-range correction (LAMMPS adds 0)
        Ok(())
    }
    /// Run the opt loop (`-sf opt`, a gather over a full list) when `on`; returns whether the
    /// style now runs it. Styles without an opt version keep the exact loop (the default).
    fn set_opt(&mut self, on: bool) -> bool {
        let _ = on;
        false
    }
    /// Whether the style (or a hybrid's sub-style) runs an opt loop now.
    fn runs_opt(&self) -> bool {
        false
    }
    /// The style adds no force (rhosum, zero): it may run its exact loop under opt. It adds
    /// nothing to f, drho or desph either (`PairEnv::cleared` holds after it).
    fn force_free(&self) -> bool {
        false
    }
    /// The style as `Any`, for a style another one's loop can work with (`hybrid/overlay`'s
    /// fused walks, `fuse_heat.rs`: the heat and Tait styles); `None` for the others.
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        None
    }
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        None
    }
    /// "name: loop" lines for the log (which loop each style runs).
    fn loops(&self) -> Vec<String> {
        vec![format!("{}: exact", self.name())]
    }
    /// A full neighbor list instead of a half one (sph/rhosum, and every opt loop).
    fn full_list(&self) -> bool {
        false
    }
    /// Whether this style reads type pair (i, j) from the full list (hybrid: only its
    /// full-list sub-styles' own pairs), so that a full list built beside the half one may
    /// leave the other pairs out.
    fn full_pair(&self, _i: usize, _j: usize) -> bool {
        self.full_list()
    }
    /// Whether the exact loop of this style asks LAMMPS for a full list (sph/rhosum): then
    /// LAMMPS derives the half list from it (npair_halffull), whose pair ownership (which of
    /// i, j a pair is listed under) differs from the binned half list's. Styles with one-sided
    /// coefficients (sph/idealgas's viscosity[i][j] for i < j only) give other numbers under
    /// the other ownership, so an opt run keeps the exact run's rule even when it stores no
    /// full list.
    fn full_in_exact(&self) -> bool {
        false
    }
    /// Whether the numbers depend, beyond rounding, on which atom of a pair owns it in the
    /// half list (sph/idealgas's one-sided viscosity, spec §5.8). An opt run of such a style
    /// keeps the exact run's ownership rule (`full_in_exact`); the others take the cheaper
    /// binned half list whatever the exact run would build.
    fn owner_sensitive(&self) -> bool {
        false
    }
    /// Whether the numbers depend, beyond rounding, on the order of a row's neighbours
    /// (sph/lj's long-range correction, which accumulates along i's row, spec §5.9). An opt
    /// run then keeps every row in its list order: no near/far partition at builds.
    fn row_order_sensitive(&self) -> bool {
        false
    }
    /// Compute forces (and drho/desph) for the pairs in the half list (or the full one when
    /// `full_list()`); f, drho, desph were cleared.
    fn compute(&mut self, atoms: &mut Atoms, lists: &Lists, env: &PairEnv) -> PairTally;
    /// Per-atom energies of the pairs in the lists, from the current positions, added to
    /// `eatom` (owned + ghost atoms) as LAMMPS's `ev_tally` does with newton on: half of each
    /// pair's energy to i and half to j, ghosts included (the caller folds them into their
    /// owners). The default adds nothing: right for styles that tally no energy (the SPH
    /// styles, zero).
    fn energy_atom(&mut self, _atoms: &Atoms, _lists: &Lists, _env: &PairEnv, _eatom: &mut [f64]) {}
    /// Per-atom virial of the pairs in the lists (compute stress/atom), added to `vatom`
    /// (owned + ghost atoms) as LAMMPS's `ev_tally` does with `vflag_atom` and newton on:
    /// ½ d⊗d·fpair of each pair to i and to j, with the fpair each style passes. Called right
    /// after `compute` on the same step, so the styles' per-step state (rho, P/ρ²) is the one
    /// the forces used; only the exact loops are supported (`set_opt(false)` first). The
    /// default: the styles that call no `ev_tally` in LAMMPS (sph/heatconduction, sph/rhosum,
    /// zero) add nothing; any other style without it is an error, never a silent zero.
    fn virial_atom(&mut self, _a: &Atoms, _l: &Lists, _e: &PairEnv, _v: &mut Vatom) -> VatomResult {
        match self.name() {
            "sph/heatconduction" | "sph/rhosum" | "zero" => Ok(()),
            name => Err(format!(
                "compute stress/atom: pair style {name} has no per-atom virial in dmp"
            )),
        }
    }
    /// Coefficient lines for write_data ("Pair Coeffs" section); None if the style writes none.
    /// Bytes of per-atom scratch the style keeps between steps (for the log's memory line).
    fn scratch_bytes(&self) -> usize {
        0
    }
    fn data_coeffs(&self) -> Option<Vec<String>> {
        None
    }
    /// LAMMPS `Pair::extract(name, dim)` as fix adapt uses it: the per-type-pair table of the
    /// parameter `name` (entries `[i][j]`, 1-based; fix adapt writes i <= j and `init_one`
    /// derives the rest), or None: the style has no such adaptable parameter (the default,
    /// LAMMPS's "Fix adapt pair style S param P not supported").
    fn extract(&mut self, _name: &str) -> Option<&mut Vec<Vec<f64>>> {
        None
    }
    /// A hybrid's sub-styles in their `pair_style` order (LAMMPS `PairHybrid::styles`, for
    /// `Force::pair_match`); None for a plain style.
    fn sub_styles(&mut self) -> Option<&mut Vec<Box<dyn PairStyle>>> {
        None
    }
    /// LAMMPS `PairHybrid::check_ijtype`: whether a sub-style named `name` is assigned to the
    /// type pair (i, j); a plain style covers every pair.
    fn check_ijtype(&self, _i: usize, _j: usize, _name: &str) -> bool {
        true
    }
    /// A hybrid's own neighbor-list cutoff per sub-style (its largest cutoff over the type
    /// pairs assigned to it, without skin); empty for a plain style. lmp counts them in
    /// `create_bonds many`'s minimum cutoff.
    fn sublist_cutoffs(&mut self) -> Vec<f64> {
        Vec::new()
    }
    /// A hybrid's plan of its sub-styles' lists for a run (`system/sublists.rs`): the cutoffs
    /// (skin included) of the lists to build besides the master one; empty for a plain style.
    fn sublist_plan(&mut self, skin: f64, cutneighmin: f64, cutneighmax: f64) -> Vec<f64> {
        let _ = (skin, cutneighmin, cutneighmax);
        Vec::new()
    }
    /// LAMMPS's `restartinfo`: whether restart files store this style's settings and
    /// coefficients (the SPH styles store none, so a deck re-specifies them after
    /// read_restart).
    fn restart_info(&self) -> bool {
        false
    }
    /// The style's restart section (LAMMPS `Pair::write_restart`), when `restart_info`.
    fn write_restart(&self, _w: &mut RestartWriter) {}
    /// Restore settings and coefficients from the restart section (`Pair::read_restart`).
    fn read_restart(&mut self, _r: &mut RestartReader, _ntypes: usize) -> Result<(), String> {
        Ok(())
    }
}

/// Expand a type bound `*`, `n*`, `*n`, `m*n` or `n` into an inclusive range within 1..=n.
pub fn bounds(word: &str, nmax: usize) -> CmdResult<(usize, usize)> {
    let bad = || {
        crate::api::CmdError::at(
            format!("Numeric index {word} is out of bounds (1-{nmax})"),
            word,
        )
    };
    let parse = |s: &str| -> CmdResult<usize> { s.parse::<usize>().map_err(|_| bad()) };
    let (lo, hi) = if let Some(p) = word.find('*') {
        let (a, b) = (&word[..p], &word[p + 1..]);
        let lo = if a.is_empty() { 1 } else { parse(a)? };
        let hi = if b.is_empty() { nmax } else { parse(b)? };
        (lo, hi)
    } else {
        let v = parse(word)?;
        (v, v)
    };
    if lo < 1 || hi > nmax || lo > hi {
        return Err(bad());
    }
    Ok((lo, hi))
}

/// Parse a float argument with LAMMPS's message on failure.
pub fn num(word: &str) -> CmdResult<f64> {
    crate::engine::parse_f64(word)
}

#[cfg(test)]
mod tests {
    use super::TypePairs;

    /// LAMMPS's pair_coeff loop: i over the I range, j from max(jlo, i) (pairs i <= j only).
    #[test]
    fn type_pairs_in_lammps_order() {
        let ij = TypePairs::parse("1*2", "*", 3).unwrap();
        let pairs: Vec<_> = ij.iter().collect();
        assert_eq!(pairs, [(1, 1), (1, 2), (1, 3), (2, 2), (2, 3)]);
        assert_eq!(ij.is(), 1..=2);
        // an I range above the J range names no pair (the styles' "Incorrect args")
        assert_eq!(TypePairs::parse("3", "1*2", 3).unwrap().iter().count(), 0);
        assert_eq!(TypePairs::one(2, 3).iter().collect::<Vec<_>>(), [(2, 3)]);
        assert!(TypePairs::parse("4", "1", 3).is_err());
    }
}
