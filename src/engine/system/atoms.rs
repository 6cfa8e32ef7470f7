//! Per-atom storage as structure-of-arrays. Owned atoms are `0..nlocal`; periodic ghost
//! images follow at `nlocal..nall` (see `comm`). Every per-atom array has length `nall`.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

pub type V3 = [f64; 3];

/// Which fields the atom style carries (LAMMPS `atom_style`, hybrid = union).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StyleFlags {
    pub name: String,
    /// Sub-styles in the order given (`hybrid sph bond` → ["sph","bond"]); one entry otherwise.
    pub substyles: Vec<String>,
    pub sph: bool,
    pub molecular: bool,
    pub bonds: bool,
}

/// One bond stored on the atom that owns it (LAMMPS newton_bond on: each bond once).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bond {
    pub btype: i32,
    pub partner: i64,
}

#[derive(Debug, Clone, Default)]
pub struct Atoms {
    pub style: StyleFlags,
    pub nlocal: usize,
    pub tag: Vec<i64>,
    pub typ: Vec<usize>,
    pub mask: Vec<u32>,
    pub image: Vec<[i32; 3]>,
    pub x: Vec<V3>,
    pub v: Vec<V3>,
    pub f: Vec<V3>,
    pub vest: Vec<V3>,
    pub rho: Vec<f64>,
    pub drho: Vec<f64>,
    pub esph: Vec<f64>,
    pub desph: Vec<f64>,
    pub cv: Vec<f64>,
    pub molecule: Vec<i64>,
    /// Bonds owned by each atom (owned atoms only; ghosts have empty lists).
    /// Bonds, special lists: per atom only for styles with bonds (`style.bonds`), empty
    /// otherwise (72 bytes an atom an SPH-only run does not need).
    pub bonds: Vec<Vec<Bond>>,
    /// Special neighbours by tag: [1-2..., 1-3..., 1-4...] with counts in `nspecial`.
    pub special: Vec<Vec<i64>>,
    pub nspecial: Vec<[usize; 3]>,
    /// Ghost bookkeeping: owner index and the periodic shift added to its position.
    pub ghost_src: Vec<usize>,
    pub ghost_shift: Vec<V3>,
    /// The atom each ghost was copied from (owned, or an earlier ghost: the edge and corner
    /// images of LAMMPS's later swaps), which reverse comm adds it into.
    pub ghost_parent: Vec<usize>,
    /// The ghost count at the end of each swap of the last `comm::borders` (the ghosts of
    /// one swap have parents made before it: reverse comm runs a swap's ghosts in parallel).
    pub ghost_swaps: Vec<usize>,
    /// Per-type mass (index 1..=ntypes) and whether it was set.
    pub ntypes: usize,
    pub mass: Vec<f64>,
    pub mass_set: Vec<bool>,
    pub nbondtypes: usize,
    pub extra_bond_per_atom: usize,
    pub extra_special_per_atom: usize,
    /// `atom_modify map` asked for (needed for x[ID] references in atomic styles).
    pub map_user: bool,
    /// tag → local index of owned atoms; rebuilt by `rebuild_map`.
    pub map: HashMap<i64, usize, TagHash>,
    pub map_valid: bool,
}

/// Bytes every owned atom takes in the arrays every atom style carries (tag, type, mask, image,
/// x v f vest, the five SPH scalars, molecule): the per-atom size the memory guard
/// (`system::memory`) charges a request for new atoms. Bonds, ghosts and neighbor lists come
/// on top, so a request over the limit with this size certainly cannot fit.
pub const BYTES_PER_ATOM: usize = 2 * std::mem::size_of::<i64>()
    + std::mem::size_of::<usize>()
    + std::mem::size_of::<u32>()
    + std::mem::size_of::<[i32; 3]>()
    + 4 * std::mem::size_of::<V3>()
    + 5 * std::mem::size_of::<f64>();

/// What a ghost keeps beyond an owned atom's arrays: its source, parent and shift.
pub const GHOST_BYTES: usize = 2 * std::mem::size_of::<usize>() + std::mem::size_of::<V3>();

/// Values for one new atom.
#[derive(Debug, Clone)]
pub struct NewAtom {
    pub tag: i64,
    pub typ: usize,
    pub x: V3,
    pub image: [i32; 3],
    pub v: V3,
    pub rho: f64,
    pub esph: f64,
    pub cv: f64,
    pub molecule: i64,
}

impl NewAtom {
    pub fn at(typ: usize, x: V3) -> Self {
        NewAtom {
            tag: 0,
            typ,
            x,
            image: [0; 3],
            v: [0.0; 3],
            rho: 0.0,
            esph: 0.0,
            cv: 1.0,
            molecule: 0,
        }
    }
}

/// `$e` with `$v` bound to each per-atom array every atom style has (`$a.tag`, ... in
/// declaration order), then, as `bond_arrays!`, to the bond topology arrays of a bond style,
/// and, as `ghost_arrays!`, to the ghosts' own arrays: one list of the fields for the
/// operations that treat them all alike (truncate, shrink, reserve, delete, permute).
macro_rules! atom_arrays {
    ($a:expr, $v:ident => $e:expr) => {
        each_field!($a, $v => $e; tag, typ, mask, image, x, v, f, vest, rho, drho, esph, desph, cv, molecule)
    };
}
macro_rules! bond_arrays {
    ($a:expr, $v:ident => $e:expr) => {
        each_field!($a, $v => $e; bonds, special, nspecial)
    };
}
macro_rules! ghost_arrays {
    ($a:expr, $v:ident => $e:expr) => {
        each_field!($a, $v => $e; ghost_src, ghost_shift, ghost_parent)
    };
}
macro_rules! each_field {
    ($a:expr, $v:ident => $e:expr; $($f:ident),*) => {
        $({
            let $v = &mut $a.$f;
            $e;
        })*
    };
}

impl Atoms {
    pub fn nall(&self) -> usize {
        self.x.len()
    }
    pub fn nghost(&self) -> usize {
        self.x.len() - self.nlocal
    }

    pub fn set_ntypes(&mut self, n: usize) {
        self.ntypes = n;
        self.mass = vec![0.0; n + 1];
        self.mass_set = vec![false; n + 1];
    }

    /// Append an owned atom (ghosts must have been cleared).
    pub fn push(&mut self, a: NewAtom) {
        debug_assert_eq!(self.nlocal, self.x.len(), "push with ghosts present");
        self.tag.push(a.tag);
        self.typ.push(a.typ);
        self.mask.push(1);
        self.image.push(a.image);
        self.x.push(a.x);
        self.v.push(a.v);
        self.f.push([0.0; 3]);
        self.vest.push([0.0; 3]);
        self.rho.push(a.rho);
        self.drho.push(0.0);
        self.esph.push(a.esph);
        self.desph.push(0.0);
        self.cv.push(a.cv);
        self.molecule.push(a.molecule);
        if self.style.bonds {
            self.bonds.push(Vec::new());
            self.special.push(Vec::new());
            self.nspecial.push([0; 3]);
        }
        self.nlocal += 1;
        self.map_valid = false;
    }

    /// Largest tag in use (0 with no atoms).
    pub fn max_tag(&self) -> i64 {
        self.tag[..self.nlocal].iter().copied().max().unwrap_or(0)
    }

    /// Drop all ghost atoms.
    pub fn clear_ghosts(&mut self) {
        let n = self.nlocal;
        atom_arrays!(self, v => v.truncate(n));
        bond_arrays!(self, v => v.truncate(n));
        ghost_arrays!(self, v => v.clear());
        self.ghost_swaps.clear();
    }

    /// Release spare capacity of every per-atom array (after atoms were created one by one).
    pub fn shrink_to_fit(&mut self) {
        atom_arrays!(self, v => v.shrink_to_fit());
        bond_arrays!(self, v => v.shrink_to_fit());
        ghost_arrays!(self, v => v.shrink_to_fit());
    }

    /// Room for `n` more ghosts in every per-atom array (`comm::borders` counts a swap's
    /// images first: one growth per array instead of doublings past what is needed).
    pub fn reserve_ghosts(&mut self, n: usize) {
        atom_arrays!(self, v => v.reserve(n));
        if self.style.bonds {
            bond_arrays!(self, v => v.reserve(n));
        }
        ghost_arrays!(self, v => v.reserve(n));
    }

    /// Add a ghost image of owned atom `src` shifted by `shift`, copied from atom `parent`
    /// (`src` itself, or a ghost of it).
    pub fn push_ghost(&mut self, parent: usize, src: usize, shift: V3) {
        let xs = self.x[src];
        self.tag.push(self.tag[src]);
        self.typ.push(self.typ[src]);
        self.mask.push(self.mask[src]);
        self.image.push(self.image[src]);
        self.x
            .push([xs[0] + shift[0], xs[1] + shift[1], xs[2] + shift[2]]);
        self.v.push(self.v[src]);
        self.f.push([0.0; 3]);
        self.vest.push(self.vest[src]);
        self.rho.push(self.rho[src]);
        self.drho.push(0.0);
        self.esph.push(self.esph[src]);
        self.desph.push(0.0);
        self.cv.push(self.cv[src]);
        self.molecule.push(self.molecule[src]);
        if self.style.bonds {
            self.bonds.push(Vec::new());
            self.special.push(Vec::new());
            self.nspecial.push([0; 3]);
        }
        self.ghost_src.push(src);
        self.ghost_shift.push(shift);
        self.ghost_parent.push(parent);
    }

    /// Delete owned atom i the LAMMPS way: the last owned atom moves into the hole.
    /// Ghosts must have been cleared.
    pub fn delete(&mut self, i: usize) {
        debug_assert_eq!(self.nlocal, self.x.len());
        atom_arrays!(self, v => v.swap_remove(i));
        if self.style.bonds {
            bond_arrays!(self, v => v.swap_remove(i));
        }
        self.nlocal -= 1;
        self.map_valid = false;
    }

    /// Reorder owned atoms: new index k holds old atom `order[k]`. Ghosts must be cleared.
    pub fn permute(&mut self, order: &[usize]) {
        fn p<T: Clone>(v: &mut Vec<T>, order: &[usize]) {
            let nv: Vec<T> = order.iter().map(|&i| v[i].clone()).collect();
            *v = nv;
        }
        atom_arrays!(self, v => p(v, order));
        if self.style.bonds {
            bond_arrays!(self, v => p(v, order));
        }
        self.map_valid = false;
    }

    pub fn rebuild_map(&mut self) {
        if self.map_valid {
            return;
        }
        self.map.clear();
        for i in 0..self.nlocal {
            self.map.insert(self.tag[i], i);
        }
        self.map_valid = true;
    }

    /// Local index of the owned atom with this tag.
    pub fn local_of(&mut self, tag: i64) -> Option<usize> {
        self.rebuild_map();
        self.map.get(&tag).copied()
    }

    /// Whether an atom map exists as LAMMPS would have one (molecular styles or atom_modify map).
    pub fn has_map(&self) -> bool {
        self.style.molecular || self.map_user
    }

    /// Per-atom mass (always per type in the styles dmp supports).
    #[inline]
    pub fn mass_of(&self, i: usize) -> f64 {
        self.mass[self.typ[i]]
    }

    /// The first atom type without a mass (`mass` or a Masses section), if any.
    pub fn missing_mass(&self) -> Option<usize> {
        (1..=self.ntypes).find(|&t| !self.mass_set[t])
    }

    /// LAMMPS Atom::check_mass: every type's mass set, with or without atoms.
    pub fn check_mass(&self) -> crate::api::CmdResult {
        match self.missing_mass() {
            Some(t) => Err(crate::api::CmdError::new(format!(
                "Not all per-type masses are set. Type {t} is missing."
            ))),
            None => Ok(()),
        }
    }

    pub fn nbonds(&self) -> usize {
        self.bonds.iter().take(self.nlocal).map(|b| b.len()).sum()
    }
}

/// Whether `name` is a per-atom keyword of formulas (`x`, `vx`, `mass`, `type`, ...).
pub fn is_atom_keyword(name: &str) -> bool {
    matches!(
        name,
        "id" | "mass"
            | "type"
            | "mol"
            | "x"
            | "y"
            | "z"
            | "vx"
            | "vy"
            | "vz"
            | "fx"
            | "fy"
            | "fz"
            | "q"
            | "radius"
    )
}

/// Value of a per-atom keyword for owned atom i (0 for keywords the atom style lacks: q, radius).
pub fn atom_value(a: &Atoms, name: &str, i: usize) -> f64 {
    match name {
        "id" => a.tag[i] as f64,
        "mass" => a.mass[a.typ[i]],
        "type" => a.typ[i] as f64,
        "mol" => a.molecule[i] as f64,
        "x" => a.x[i][0],
        "y" => a.x[i][1],
        "z" => a.x[i][2],
        "vx" => a.v[i][0],
        "vy" => a.v[i][1],
        "vz" => a.v[i][2],
        "fx" => a.f[i][0],
        "fy" => a.f[i][1],
        "fz" => a.f[i][2],
        _ => 0.0,
    }
}

/// A hasher for atom tags (i64 keys of the tag → index map and of the special lists'
/// duplicate checks): one multiplication by an odd constant, a bijection, so distinct tags
/// never collide in the full 64 bits and sequential tags spread over the buckets. The default
/// SipHash was a fifth of a bonded block's setup (create_bonds and the 1-2/1-3/1-4 lists).
#[derive(Default, Clone, Copy)]
pub struct TagHasher(u64);

impl Hasher for TagHasher {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    fn write_i64(&mut self, x: i64) {
        self.0 = (x as u64 ^ self.0).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
    fn write_u64(&mut self, x: u64) {
        self.write_i64(x as i64);
    }
    fn write_usize(&mut self, x: usize) {
        self.write_i64(x as i64);
    }
    fn finish(&self) -> u64 {
        // hashbrown takes the bucket from the low bits and a tag byte from the top seven:
        // fold the well-mixed high half into the low one
        self.0 ^ (self.0 >> 32)
    }
}

/// `BuildHasher` of `TagHasher`, for `HashMap`/`HashSet` keyed by atom tags.
pub type TagHash = BuildHasherDefault<TagHasher>;
