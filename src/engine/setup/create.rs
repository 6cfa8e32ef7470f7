//! Box and atom creation: `create_box`, `create_atoms`, `delete_atoms`, `displace_atoms`, and
//! LAMMPS's Park–Miller generator (`RanPark`) that create_atoms, displace_atoms, set and
//! velocity draw from.

#![allow(clippy::needless_range_loop)]

use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::{NewAtom, V3};
use crate::engine::system::domain::Bound;
use crate::engine::{illegal, parse_f64, parse_i64, parse_usize, CmdEntry, NumOrVar, Sim};
use crate::format::fmt_g;
use crate::input::boundary::CommandCtx;

/// LAMMPS `RanPark`: minimal-standard Park–Miller with Marsaglia polar gaussians.
#[derive(Debug, Clone)]
pub struct RanPark {
    pub seed: i32,
    save: bool,
    second: f64,
}

const IA: i32 = 16807;
const IM: i32 = 2147483647;
const AM: f64 = 1.0 / IM as f64;
const IQ: i32 = 127773;
const IR: i32 = 2836;

impl RanPark {
    pub fn new(seed: i32) -> Self {
        RanPark {
            seed,
            save: false,
            second: 0.0,
        }
    }
    pub fn uniform(&mut self) -> f64 {
        let k = self.seed / IQ;
        self.seed = IA
            .wrapping_mul(self.seed - k * IQ)
            .wrapping_sub(IR.wrapping_mul(k));
        if self.seed < 0 {
            self.seed += IM;
        }
        AM * self.seed as f64
    }
    pub fn gaussian(&mut self) -> f64 {
        if self.save {
            self.save = false;
            return self.second;
        }
        let (v1, v2, rsq) = loop {
            let v1 = 2.0 * self.uniform() - 1.0;
            let v2 = 2.0 * self.uniform() - 1.0;
            let rsq = v1 * v1 + v2 * v2;
            if rsq < 1.0 && rsq != 0.0 {
                break (v1, v2, rsq);
            }
        };
        let fac = (-2.0 * rsq.ln() / rsq).sqrt();
        self.second = v1 * fac;
        self.save = true;
        v2 * fac
    }
    /// Reseed from a base seed and a coordinate (hash of their bytes), then warm up 5 draws.
    pub fn reset(&mut self, ibase: i32, coord: V3) {
        let mut hash: u32 = 0;
        let mut mix = |b: u8| {
            // LAMMPS hashes `char` values, which are signed on x86
            hash = hash.wrapping_add((b as i8) as i32 as u32);
            hash = hash.wrapping_add(hash << 10);
            hash ^= hash >> 6;
        };
        for b in ibase.to_ne_bytes() {
            mix(b);
        }
        for c in coord {
            for b in c.to_ne_bytes() {
                mix(b);
            }
        }
        hash = hash.wrapping_add(hash << 3);
        hash ^= hash >> 11;
        hash = hash.wrapping_add(hash << 15);
        self.seed = (hash & 0x7ffffff) as i32;
        if self.seed == 0 {
            self.seed = 1;
        }
        for _ in 0..5 {
            self.uniform();
        }
        self.save = false;
    }
}

fn fmt3(v: V3) -> String {
    format!("{} {} {}", fmt_g(v[0], 8), fmt_g(v[1], 8), fmt_g(v[2], 8))
}

// ---------------------------------------------------------------------------------------------
// create_box

fn cmd_create_box(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if sim.domain.box_exist {
        return Err(CmdError::new(
            "Cannot create_box after simulation box is defined",
        ));
    }
    if args.len() < 2 {
        return Err(illegal("create_box", "expected N and region ID"));
    }
    let ntypes = parse_usize(&args[0])?;
    if ntypes == 0 {
        return Err(CmdError::at(
            "Illegal create_box command: number of atom types must be > 0",
            &args[0],
        ));
    }
    let rid = &args[1];
    let k = sim
        .find_region(rid)
        .ok_or_else(|| CmdError::at(format!("Create_box region {rid} does not exist"), rid))?;
    let Some((lo, hi)) = sim.regions[k].extent else {
        return Err(CmdError::at(
            "Create_box region does not support a bounding box",
            rid,
        ));
    };
    if sim.domain.dimension == 2 && (lo[2] >= 0.0 || hi[2] <= 0.0) {
        return Err(CmdError::new(
            "Create_box region zlo/zhi for 2d simulation must straddle 0.0",
        ));
    }
    let mut nbondtypes = 0;
    let mut extra_bond = 0;
    let mut extra_special = 0;
    let mut i = 2;
    while i < args.len() {
        let kw = args[i].as_str();
        let v = args.get(i + 1).ok_or_else(|| {
            CmdError::at(
                format!("Illegal create_box command: missing value after {kw}"),
                kw,
            )
        })?;
        let n = parse_usize(v)?;
        match kw {
            "bond/types" => nbondtypes = n,
            "extra/bond/per/atom" => extra_bond = n,
            "extra/special/per/atom" => extra_special = n,
            "angle/types"
            | "dihedral/types"
            | "improper/types"
            | "extra/angle/per/atom"
            | "extra/dihedral/per/atom"
            | "extra/improper/per/atom" => {
                if n > 0 {
                    return Err(CmdError::at(format!("create_box {kw} > 0: angles/dihedrals/impropers are not supported by dmp"), kw));
                }
            }
            _ => {
                return Err(CmdError::at(
                    format!("Unknown create_box keyword: {kw}"),
                    kw,
                ))
            }
        }
        i += 2;
    }
    if (nbondtypes > 0 || extra_bond > 0) && !sim.atoms.style.bonds {
        return Err(CmdError::new(format!(
            "No bonds allowed with atom style {}",
            sim.atoms.style.name
        )));
    }
    sim.atoms.set_ntypes(ntypes);
    sim.atoms.nbondtypes = nbondtypes;
    sim.atoms.extra_bond_per_atom = extra_bond;
    sim.atoms.extra_special_per_atom = extra_special;
    sim.domain
        .set_initial_box(lo, hi, true)
        .map_err(CmdError::new)?;
    sim.print(&format!(
        "Created orthogonal box = ({}) to ({})\n  1 by 1 by 1 MPI processor grid\n",
        fmt3(lo),
        fmt3(hi)
    ));
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// create_atoms

/// Add new atoms (tags 0 are given max tag + 1, ... in order) and report.
pub fn add_atoms(sim: &mut Sim, new: Vec<NewAtom>) -> usize {
    sim.atoms.clear_ghosts();
    let mut next = sim.atoms.max_tag();
    let n = new.len();
    for mut a in new {
        if a.tag == 0 {
            next += 1;
            a.tag = next;
        }
        sim.atoms.push(a);
    }
    sim.natoms = sim.atoms.nlocal;
    sim.atoms.map_valid = false;
    n
}

fn type_arg(sim: &Sim, w: &str) -> CmdResult<usize> {
    let t = parse_i64(w)?;
    if t <= 0 || t as usize > sim.atoms.ntypes {
        return Err(CmdError::at("Invalid atom type in create_atoms command", w));
    }
    Ok(t as usize)
}

fn cmd_create_atoms(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if !sim.domain.box_exist {
        return Err(CmdError::new(
            "Create_atoms command before simulation box is defined",
        ));
    }
    if args.len() < 2 {
        return Err(illegal("create_atoms", "expected type and style"));
    }
    let itype = type_arg(sim, &args[0])?;
    enum St {
        Box,
        Region(usize),
        Single(V3),
        Random(usize, i32, Option<usize>),
    }
    let find_reg = |sim: &Sim, w: &str| {
        sim.find_region(w)
            .ok_or_else(|| CmdError::at(format!("Create_atoms region {w} does not exist"), w))
    };
    let need = |n: usize| {
        if args.len() < n {
            Err(illegal("create_atoms", "missing argument(s)"))
        } else {
            Ok(())
        }
    };
    let (style, mut i) = match args[1].as_str() {
        "box" => (St::Box, 2),
        "region" => {
            need(3)?;
            (St::Region(find_reg(sim, &args[2])?), 3)
        }
        "single" => {
            need(5)?;
            (
                St::Single([
                    parse_f64(&args[2])?,
                    parse_f64(&args[3])?,
                    parse_f64(&args[4])?,
                ]),
                5,
            )
        }
        "random" => {
            need(5)?;
            let n = parse_usize(&args[2])?;
            let seed = parse_i64(&args[3])?;
            if seed <= 0 || seed > i32::MAX as i64 {
                return Err(CmdError::at(
                    "Illegal create_atoms random seed: must be > 0",
                    &args[3],
                ));
            }
            let reg = if args[4] == "NULL" {
                None
            } else {
                Some(find_reg(sim, &args[4])?)
            };
            (St::Random(n, seed as i32, reg), 5)
        }
        w => return Err(CmdError::at(format!("Unknown create_atoms style {w}"), w)),
    };
    let nbasis = sim.lattice.as_ref().map_or(0, |l| l.basis.len());
    let mut basistype = vec![itype; nbasis];
    let mut scale_lattice = true;
    let mut remap = false;
    let mut overlap: Option<f64> = None;
    let mut maxtry = 1000usize;
    while i < args.len() {
        let kw = args[i].as_str();
        match kw {
            "basis" => {
                need(i + 3)?;
                if sim.lattice.is_none() {
                    return Err(CmdError::at(
                        "Cannot create atoms with undefined lattice",
                        kw,
                    ));
                }
                let b = parse_usize(&args[i + 1])?;
                if b == 0 || b > nbasis {
                    return Err(CmdError::at(
                        "Illegal create_atoms basis index",
                        &args[i + 1],
                    ));
                }
                basistype[b - 1] = type_arg(sim, &args[i + 2])?;
                i += 3;
            }
            "units" => {
                need(i + 2)?;
                scale_lattice = match args[i + 1].as_str() {
                    "box" => false,
                    "lattice" => true,
                    w => return Err(CmdError::at(format!("Illegal create_atoms units {w}"), w)),
                };
                i += 2;
            }
            "remap" => {
                need(i + 2)?;
                remap = crate::engine::parse_bool(&args[i + 1])?;
                i += 2;
            }
            "overlap" => {
                need(i + 2)?;
                overlap = Some(parse_f64(&args[i + 1])?);
                i += 2;
            }
            "maxtry" => {
                need(i + 2)?;
                maxtry = parse_usize(&args[i + 1])?;
                i += 2;
            }
            _ => {
                return Err(CmdError::at(
                    format!("Unknown create_atoms keyword: {kw}"),
                    kw,
                ))
            }
        }
    }
    let dom = sim.domain.clone();
    let prd = dom.prd();
    let mut new: Vec<NewAtom> = Vec::new();
    match style {
        St::Box | St::Region(_) => {
            let Some(lat) = sim.lattice.clone() else {
                return Err(CmdError::new("Cannot create atoms with undefined lattice"));
            };
            let reg = if let St::Region(k) = style {
                Some(k)
            } else {
                None
            };
            let (mn, mx) = lat.bbox_lattice(dom.boxlo, dom.boxhi);
            let lo_of = |v: f64| v as i64 - 1 - i64::from(v < 0.0);
            let hi_of = |v: f64| v as i64 + 1;
            let mut sublo = dom.boxlo;
            let mut subhi = dom.boxhi;
            for d in 0..3 {
                if dom.periodic(d) {
                    let eps = prd[d] * 1.0e-6;
                    sublo[d] -= eps;
                    subhi[d] -= 2.0 * eps;
                }
            }
            for k in lo_of(mn[2])..=hi_of(mx[2]) {
                for j in lo_of(mn[1])..=hi_of(mx[1]) {
                    for ii in lo_of(mn[0])..=hi_of(mx[0]) {
                        for (m, b) in lat.basis.iter().enumerate() {
                            let x =
                                lat.to_box([ii as f64 + b[0], j as f64 + b[1], k as f64 + b[2]]);
                            if let Some(r) = reg {
                                if !crate::engine::setup::region::inside(
                                    &sim.regions,
                                    &sim.regions[r],
                                    x,
                                ) {
                                    continue;
                                }
                            }
                            if (0..3).any(|d| x[d] < sublo[d] || x[d] >= subhi[d]) {
                                continue;
                            }
                            if dom.dimension == 2 && x[2] != 0.0 {
                                continue;
                            }
                            new.push(NewAtom::at(basistype[m], x));
                        }
                    }
                }
            }
        }
        St::Single(mut x) => {
            if scale_lattice {
                let s = dom.lattice_scale();
                for d in 0..3 {
                    x[d] *= s[d];
                }
            }
            if dom.dimension == 2 && x[2] != 0.0 {
                return Err(CmdError::new(
                    "Create_atoms single for 2d simulation requires z coord = 0.0",
                ));
            }
            let mut img = [0; 3];
            if remap {
                dom.remap(&mut x, &mut img);
            }
            if (0..3).all(|d| x[d] >= dom.boxlo[d] && x[d] < dom.boxhi[d]) {
                let mut a = NewAtom::at(itype, x);
                a.image = img;
                new.push(a);
            } else {
                sim.print("WARNING: Could not create single atom\n");
            }
        }
        St::Random(n, seed, reg) => {
            let mut rng = RanPark::new(seed);
            for _ in 0..30 {
                rng.uniform();
            }
            let mut lo = dom.boxlo;
            let mut hi = dom.boxhi;
            if let Some(r) = reg {
                if let Some((el, eh)) = sim.regions[r].extent {
                    for d in 0..3 {
                        lo[d] = lo[d].max(el[d]);
                        hi[d] = hi[d].min(eh[d]);
                    }
                }
            }
            let zmid = dom.boxlo[2] + 0.5 * (dom.boxhi[2] - dom.boxlo[2]);
            let nlocal = sim.atoms.nlocal;
            let mut ntry_fail = 0usize;
            for _ in 0..n {
                let mut placed = None;
                let mut tries = 0usize;
                loop {
                    let mut x = [0.0; 3];
                    for d in 0..3 {
                        x[d] = lo[d] + rng.uniform() * (hi[d] - lo[d]);
                    }
                    if dom.dimension == 2 {
                        x[2] = zmid;
                    }
                    tries += 1;
                    let mut ok = reg.is_none_or(|r| {
                        crate::engine::setup::region::inside(&sim.regions, &sim.regions[r], x)
                    });
                    if ok {
                        if let Some(d) = overlap {
                            let d2 = d * d;
                            let close = |y: &V3| {
                                let dx = dom.minimum_image([x[0] - y[0], x[1] - y[1], x[2] - y[2]]);
                                dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2] < d2
                            };
                            ok = !sim.atoms.x[..nlocal].iter().any(close)
                                && !new.iter().any(|a| close(&a.x));
                        }
                    }
                    if ok {
                        placed = Some(x);
                        break;
                    }
                    if overlap.is_some() && tries >= maxtry {
                        break;
                    }
                }
                match placed {
                    Some(x) => new.push(NewAtom::at(itype, x)),
                    None => ntry_fail += 1,
                }
            }
            if ntry_fail > 0 {
                sim.print(&format!(
                    "WARNING: Only inserted {} particles out of {}\n",
                    n - ntry_fail,
                    n
                ));
            }
        }
    }
    let n = add_atoms(sim, new);
    let units = if scale_lattice { "lattice" } else { "box" };
    sim.print(&format!(
        "Created {n} atoms\n  using {units} units in orthogonal box = ({}) to ({})\n  create_atoms CPU = 0.000 seconds\n",
        fmt3(sim.domain.boxlo),
        fmt3(sim.domain.boxhi)
    ));
    sim.atoms_changed();
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// delete_atoms

fn cmd_delete_atoms(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if !sim.domain.box_exist {
        return Err(CmdError::new(
            "Delete_atoms command before simulation box is defined",
        ));
    }
    if args.is_empty() {
        return Err(illegal("delete_atoms", "expected a style"));
    }
    sim.atoms.clear_ghosts();
    let n = sim.atoms.nlocal;
    let mut dlist = vec![false; n];
    let mut i = match args[0].as_str() {
        "group" => {
            let g = args
                .get(1)
                .ok_or_else(|| illegal("delete_atoms", "missing group ID"))?;
            let bit = sim.find_group(g)?;
            for (k, d) in dlist.iter_mut().enumerate() {
                *d = sim.atoms.mask[k] & bit != 0;
            }
            2
        }
        "region" => {
            let r = args
                .get(1)
                .ok_or_else(|| illegal("delete_atoms", "missing region ID"))?;
            let k = sim.find_region(r).ok_or_else(|| {
                CmdError::at(format!("Could not find delete_atoms region ID {r}"), r)
            })?;
            for (a, d) in dlist.iter_mut().enumerate() {
                *d = crate::engine::setup::region::inside(
                    &sim.regions,
                    &sim.regions[k],
                    sim.atoms.x[a],
                );
            }
            2
        }
        "overlap" => {
            if args.len() < 4 {
                return Err(illegal(
                    "delete_atoms",
                    "overlap needs cutoff group1 group2",
                ));
            }
            if sim.pair.is_none() {
                return Err(CmdError::new(
                    "Delete_atoms requires a pair style be defined",
                ));
            }
            let cut = parse_f64(&args[1])?;
            let b1 = sim.find_group(&args[2])?;
            let b2 = sim.find_group(&args[3])?;
            let c2 = cut * cut;
            // bins of at least the cutoff; neighbours within ±1 bin (periodic bins wrap)
            let dom = &sim.domain;
            let prd = dom.prd();
            let mut nb = [1usize; 3];
            for d in 0..3 {
                if cut > 0.0 {
                    nb[d] = ((prd[d] / cut).floor() as usize).clamp(1, 1024);
                }
            }
            let bin_of = |x: &V3| -> [usize; 3] {
                let mut b = [0usize; 3];
                for d in 0..3 {
                    let f = ((x[d] - dom.boxlo[d]) / prd[d] * nb[d] as f64).floor();
                    b[d] = (f.max(0.0) as usize).min(nb[d] - 1);
                }
                b
            };
            let mut bins: std::collections::HashMap<[usize; 3], Vec<usize>> =
                std::collections::HashMap::new();
            for b in 0..n {
                if sim.atoms.mask[b] & b2 != 0 {
                    bins.entry(bin_of(&sim.atoms.x[b])).or_default().push(b);
                }
            }
            for a in 0..n {
                if sim.atoms.mask[a] & b1 == 0 {
                    continue;
                }
                let xa = sim.atoms.x[a];
                let ba = bin_of(&xa);
                let mut cells = Vec::with_capacity(27);
                for dz in -1i64..=1 {
                    for dy in -1i64..=1 {
                        for dx in -1i64..=1 {
                            let off = [dx, dy, dz];
                            let mut c = [0usize; 3];
                            let mut ok = true;
                            for d in 0..3 {
                                let v = ba[d] as i64 + off[d];
                                let m = nb[d] as i64;
                                c[d] = if (0..m).contains(&v) {
                                    v as usize
                                } else if dom.periodic(d) {
                                    v.rem_euclid(m) as usize
                                } else {
                                    ok = false;
                                    0
                                };
                            }
                            if ok && !cells.contains(&c) {
                                cells.push(c);
                            }
                        }
                    }
                }
                'search: for c in cells {
                    let Some(list) = bins.get(&c) else { continue };
                    for &b in list {
                        if b == a || dlist[b] {
                            continue;
                        }
                        let xb = sim.atoms.x[b];
                        let dx = dom.minimum_image([xa[0] - xb[0], xa[1] - xb[1], xa[2] - xb[2]]);
                        if dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2] < c2 {
                            dlist[a] = true;
                            break 'search;
                        }
                    }
                }
            }
            4
        }
        "porosity" => {
            if args.len() < 4 {
                return Err(illegal(
                    "delete_atoms",
                    "porosity needs region fraction seed",
                ));
            }
            let reg = if args[1] == "NULL" {
                None
            } else {
                Some(sim.find_region(&args[1]).ok_or_else(|| {
                    CmdError::at(
                        format!("Could not find delete_atoms region ID {}", args[1]),
                        &args[1],
                    )
                })?)
            };
            let frac = parse_f64(&args[2])?;
            let seed = parse_i64(&args[3])? as i32;
            let mut rng = RanPark::new(seed);
            for (a, d) in dlist.iter_mut().enumerate() {
                if let Some(k) = reg {
                    if !crate::engine::setup::region::inside(
                        &sim.regions,
                        &sim.regions[k],
                        sim.atoms.x[a],
                    ) {
                        continue;
                    }
                }
                if rng.uniform() <= frac {
                    *d = true;
                }
            }
            4
        }
        w => return Err(CmdError::at(format!("Unknown delete_atoms style {w}"), w)),
    };
    let mut compress = true;
    let mut bond_flag = false;
    let mut mol_flag = false;
    while i < args.len() {
        let kw = args[i].as_str();
        let v = args.get(i + 1).ok_or_else(|| {
            CmdError::at(
                format!("Illegal delete_atoms command: missing value after {kw}"),
                kw,
            )
        })?;
        match kw {
            "compress" => compress = crate::engine::parse_bool(v)?,
            "bond" => bond_flag = crate::engine::parse_bool(v)?,
            "mol" => mol_flag = crate::engine::parse_bool(v)?,
            _ => {
                return Err(CmdError::at(
                    format!("Unknown delete_atoms keyword: {kw}"),
                    kw,
                ))
            }
        }
        i += 2;
    }
    if mol_flag {
        if !sim.atoms.style.molecular {
            return Err(CmdError::new(
                "Cannot delete_atoms mol yes for non-molecular systems",
            ));
        }
        let mols: std::collections::HashSet<i64> = (0..n)
            .filter(|&a| dlist[a] && sim.atoms.molecule[a] != 0)
            .map(|a| sim.atoms.molecule[a])
            .collect();
        for (a, d) in dlist.iter_mut().enumerate() {
            if mols.contains(&sim.atoms.molecule[a]) {
                *d = true;
            }
        }
    }
    let deleted_tags: std::collections::HashSet<i64> = (0..n)
        .filter(|&a| dlist[a])
        .map(|a| sim.atoms.tag[a])
        .collect();
    let nbonds_before = sim.atoms.nbonds();
    let mut k = 0;
    let mut nl = n;
    while k < nl {
        if dlist[k] {
            sim.atoms.delete(k);
            dlist.swap_remove(k);
            nl -= 1;
        } else {
            k += 1;
        }
    }
    // with `bond yes`, bonds pointing at deleted atoms go too (LAMMPS keeps them otherwise,
    // and a later run stops with "Bond atoms missing")
    if bond_flag && !deleted_tags.is_empty() {
        for b in sim.atoms.bonds.iter_mut() {
            b.retain(|bd| !deleted_tags.contains(&bd.partner));
        }
    }
    let ndel = n - nl;
    if compress {
        if sim.atoms.style.molecular {
            sim.print("WARNING: Ignoring 'compress yes' for molecular system\n");
        } else {
            for (a, t) in sim.atoms.tag.iter_mut().enumerate() {
                *t = a as i64 + 1;
            }
        }
    }
    sim.natoms = sim.atoms.nlocal;
    sim.atoms.map_valid = false;
    sim.print(&format!(
        "Deleted {ndel} atoms, new total = {}\n",
        sim.atoms.nlocal
    ));
    if bond_flag && sim.atoms.style.bonds {
        let nb = sim.atoms.nbonds();
        sim.print(&format!(
            "Deleted {} bonds, new total = {nb}\n",
            nbonds_before - nb
        ));
    }
    if sim.atoms.style.molecular && !deleted_tags.is_empty() {
        crate::engine::styles::bond::rebuild_special(sim)?;
    }
    sim.atoms_changed();
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// displace_atoms

fn cmd_displace_atoms(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if !sim.domain.box_exist {
        return Err(CmdError::new(
            "Displace_atoms command before simulation box is defined",
        ));
    }
    if args.len() < 2 {
        return Err(illegal("displace_atoms", "expected group and style"));
    }
    let bit = sim.find_group(&args[0])?;
    let style = args[1].as_str();
    let nparams = match style {
        "move" => 3,
        "ramp" => 6,
        "random" => 4,
        "rotate" => 7,
        w => return Err(CmdError::at(format!("Unknown displace_atoms style {w}"), w)),
    };
    if args.len() < 2 + nparams {
        return Err(illegal("displace_atoms", "missing argument(s)"));
    }
    let p = &args[2..2 + nparams];
    let mut scale_lattice = true;
    let mut i = 2 + nparams;
    while i < args.len() {
        match (args[i].as_str(), args.get(i + 1).map(|s| s.as_str())) {
            ("units", Some("box")) => scale_lattice = false,
            ("units", Some("lattice")) => scale_lattice = true,
            ("units", Some(w)) => {
                return Err(CmdError::at(format!("Illegal displace_atoms units {w}"), w))
            }
            (kw, _) => {
                return Err(CmdError::at(
                    format!("Unknown displace_atoms keyword: {kw}"),
                    kw,
                ))
            }
        }
        i += 2;
    }
    let sc = if scale_lattice {
        sim.domain.lattice_scale()
    } else {
        [1.0; 3]
    };
    sim.atoms.clear_ghosts();
    sim.print("Displacing atoms ...\n");
    let n = sim.atoms.nlocal;
    let dim = sim.domain.dimension;
    match style {
        "move" => {
            for d in 0..3 {
                let w = &p[d];
                let nv = NumOrVar::parse(w)?;
                match nv {
                    NumOrVar::Num(v) => {
                        for a in 0..n {
                            if sim.atoms.mask[a] & bit != 0 {
                                sim.atoms.x[a][d] += sc[d] * v;
                            }
                        }
                    }
                    NumOrVar::Var(name) => {
                        use crate::input::variables::VarStyle;
                        let st = sim.var_style(&name).ok_or_else(|| {
                            CmdError::at(
                                format!("Variable {name} for displace_atoms does not exist"),
                                w,
                            )
                        })?;
                        if matches!(st, VarStyle::Atom) {
                            let vals = sim.eval_atom(&name)?;
                            for a in 0..n {
                                if sim.atoms.mask[a] & bit != 0 {
                                    sim.atoms.x[a][d] += sc[d] * vals[a];
                                }
                            }
                        } else {
                            let v = sim.eval_equal(&name)?;
                            for a in 0..n {
                                if sim.atoms.mask[a] & bit != 0 {
                                    sim.atoms.x[a][d] += sc[d] * v;
                                }
                            }
                        }
                    }
                }
            }
        }
        "ramp" => {
            let dd = axis(&p[0])?;
            let dlo = sc[dd] * parse_f64(&p[1])?;
            let dhi = sc[dd] * parse_f64(&p[2])?;
            let cd = axis(&p[3])?;
            let clo = sc[cd] * parse_f64(&p[4])?;
            let chi = sc[cd] * parse_f64(&p[5])?;
            for a in 0..n {
                if sim.atoms.mask[a] & bit != 0 {
                    let f = ((sim.atoms.x[a][cd] - clo) / (chi - clo)).clamp(0.0, 1.0);
                    sim.atoms.x[a][dd] += dlo + f * (dhi - dlo);
                }
            }
        }
        "random" => {
            let dx = [
                sc[0] * parse_f64(&p[0])?,
                sc[1] * parse_f64(&p[1])?,
                sc[2] * parse_f64(&p[2])?,
            ];
            let seed = parse_i64(&p[3])?;
            if seed <= 0 {
                return Err(CmdError::at("Illegal displace_atoms random seed", &p[3]));
            }
            let seed = seed as i32;
            let mut rng = RanPark::new(seed);
            for a in 0..n {
                if sim.atoms.mask[a] & bit != 0 {
                    rng.reset(seed, sim.atoms.x[a]);
                    for d in 0..3 {
                        sim.atoms.x[a][d] += dx[d] * 2.0 * (rng.uniform() - 0.5);
                    }
                }
            }
        }
        _ => {
            let pt = [
                sc[0] * parse_f64(&p[0])?,
                sc[1] * parse_f64(&p[1])?,
                sc[2] * parse_f64(&p[2])?,
            ];
            let r = [parse_f64(&p[3])?, parse_f64(&p[4])?, parse_f64(&p[5])?];
            let theta = parse_f64(&p[6])?.to_radians();
            if dim == 2 && (r[0] != 0.0 || r[1] != 0.0) {
                return Err(CmdError::new("Invalid displace_atoms rotate axis for 2d"));
            }
            let len = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
            if len == 0.0 {
                return Err(CmdError::new(
                    "Zero length rotation vector with displace_atoms",
                ));
            }
            let u = [r[0] / len, r[1] / len, r[2] / len];
            let (s, c) = theta.sin_cos();
            for a in 0..n {
                if sim.atoms.mask[a] & bit == 0 {
                    continue;
                }
                let x = sim.domain.unmap(sim.atoms.x[a], sim.atoms.image[a]);
                let d = [x[0] - pt[0], x[1] - pt[1], x[2] - pt[2]];
                let ddotr = d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
                let a0 = [
                    pt[0] + ddotr * u[0],
                    pt[1] + ddotr * u[1],
                    pt[2] + ddotr * u[2],
                ];
                let b = [x[0] - a0[0], x[1] - a0[1], x[2] - a0[2]];
                let cx = [
                    u[1] * b[2] - u[2] * b[1],
                    u[2] * b[0] - u[0] * b[2],
                    u[0] * b[1] - u[1] * b[0],
                ];
                let mut xn = [0.0; 3];
                for k in 0..3 {
                    xn[k] = a0[k] + c * b[k] + s * cx[k];
                }
                if dim == 2 {
                    xn[2] = x[2];
                }
                sim.atoms.x[a] = xn;
                sim.atoms.image[a] = [0; 3];
            }
        }
    }
    // back into the periodic box (remap: atoms may have moved far)
    let dom = sim.domain.clone();
    for a in 0..n {
        let mut x = sim.atoms.x[a];
        let mut img = sim.atoms.image[a];
        dom.remap(&mut x, &mut img);
        sim.atoms.x[a] = x;
        sim.atoms.image[a] = img;
    }
    sim.domain.reset_box(&sim.atoms);
    let lost = (0..n)
        .filter(|&a| {
            (0..3).any(|d| {
                !sim.domain.periodic(d)
                    && sim.domain.boundary[d].contains(&Bound::Fixed)
                    && (sim.atoms.x[a][d] < sim.domain.boxlo[d]
                        || sim.atoms.x[a][d] > sim.domain.boxhi[d])
            })
        })
        .count();
    if lost > 0 {
        return Err(CmdError::new(format!(
            "Lost atoms via displace_atoms: original {n} current {}",
            n - lost
        )));
    }
    sim.atoms_changed();
    Ok(())
}

fn axis(w: &str) -> CmdResult<usize> {
    match w {
        "x" => Ok(0),
        "y" => Ok(1),
        "z" => Ok(2),
        _ => Err(CmdError::at(
            format!("Illegal dimension {w}: expected x, y or z"),
            w,
        )),
    }
}

pub static COMMANDS: &[CmdEntry] = &[
    CmdEntry {
        name: "create_box",
        run: cmd_create_box,
        doc: "create_box N region [bond/types n] [extra/bond/per/atom n] [extra/special/per/atom n]",
    },
    CmdEntry {
        name: "create_atoms",
        run: cmd_create_atoms,
        doc: "create_atoms type box|region R|single x y z|random N seed R [basis b t] [units box|lattice] [overlap d]",
    },
    CmdEntry {
        name: "delete_atoms",
        run: cmd_delete_atoms,
        doc: "delete_atoms group g|region R|overlap rc g1 g2|porosity R f seed [compress yes|no] [bond yes] [mol yes]",
    },
    CmdEntry {
        name: "displace_atoms",
        run: cmd_displace_atoms,
        doc: "displace_atoms g move|ramp|random|rotate ... [units box|lattice]",
    },
];

#[cfg(test)]
mod tests {
    use super::RanPark;

    #[test]
    fn ranpark_stream() {
        // Park–Miller minimal standard: seed 1 → 16807
        let mut r = RanPark::new(1);
        let u = r.uniform();
        assert_eq!(r.seed, 16807);
        assert!((u - 16807.0 / 2147483647.0).abs() < 1e-18);
    }
}
