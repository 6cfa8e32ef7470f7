//! The `create_atoms type box|region R|single x y z|random N seed R [basis ...] [units ...]
//! [overlap d]` command: lattice points of the box or a region, single atoms and random
//! insertions, tagged in creation order (`add_atoms`).

use super::create_box::{fmt3, parse_int_count};
use super::lattice::Lattice;
use super::random::RanPark;
use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::{NewAtom, BYTES_PER_ATOM, V3};
use crate::engine::system::{alloc_guard, memory, region};
use crate::engine::{illegal, parse_f64, parse_i64, parse_usize, CmdEntry, Sim};
use crate::input::boundary::CommandCtx;

/// Add new atoms (tags 0 are given max tag + 1, ... in order) and report.
pub fn add_atoms(sim: &mut Sim, new: Vec<NewAtom>) -> CmdResult<usize> {
    sim.atoms.clear_ghosts();
    reserve(&mut sim.atoms, new.len())?;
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
    Ok(n)
}

/// Room for `n` more owned atoms in every per-atom array, asked for at once: pushing them one
/// by one would double each array as it fills (twice the memory at the moment of growth) and
/// abort when that fails (fuzz campaign seed 2 case 9747: 9 million lattice atoms under a 4 GB
/// address-space limit, which lmp's smaller arrays fit). A request the system refuses is an
/// error naming the count.
fn reserve(a: &mut crate::engine::system::atoms::Atoms, n: usize) -> CmdResult {
    fn room<T>(v: &mut Vec<T>, n: usize) -> bool {
        v.try_reserve(n).is_ok()
    }
    let mut ok = room(&mut a.tag, n)
        && room(&mut a.typ, n)
        && room(&mut a.mask, n)
        && room(&mut a.image, n)
        && room(&mut a.x, n)
        && room(&mut a.v, n)
        && room(&mut a.f, n)
        && room(&mut a.vest, n)
        && room(&mut a.rho, n)
        && room(&mut a.drho, n)
        && room(&mut a.esph, n)
        && room(&mut a.desph, n)
        && room(&mut a.cv, n)
        && room(&mut a.molecule, n);
    if ok && a.style.bonds {
        ok = room(&mut a.bonds, n) && room(&mut a.special, n) && room(&mut a.nspecial, n);
    }
    if !ok {
        return Err(CmdError::new(format!(
            "create_atoms: the memory for {n} new atoms ({BYTES_PER_ATOM} bytes each) could not be allocated ({:.1} GiB available)",
            memory::available_bytes() as f64 / (1u64 << 30) as f64
        )));
    }
    Ok(())
}

fn type_arg(sim: &Sim, w: &str) -> CmdResult<usize> {
    let t = parse_i64(w)?;
    if t <= 0 || t as usize > sim.atoms.ntypes {
        return Err(CmdError::at("Invalid atom type in create_atoms command", w));
    }
    Ok(t as usize)
}

/// The lattice points `create_atoms box|region` visits: lattice indices spanning the box, or
/// only the part of it inside the region's bounding box (lmp narrows the same way), looped
/// z slowest, then y, x and the basis, as lmp does, so atoms are created in lmp's order.
struct LatticeScan {
    /// Inclusive lattice index ranges per dimension.
    lo: [i64; 3],
    hi: [i64; 3],
    /// Points on or above these (periodic upper faces) or below `sublo` are outside.
    sublo: V3,
    subhi: V3,
    region: Option<usize>,
    nbasis: usize,
}

impl LatticeScan {
    fn new(sim: &Sim, lat: &Lattice, region: Option<usize>) -> LatticeScan {
        let dom = &sim.domain;
        let prd = dom.prd();
        let (mut blo, mut bhi) = (dom.boxlo, dom.boxhi);
        if let Some((el, eh)) = region.and_then(|r| sim.regions[r].extent) {
            for d in 0..3 {
                if el[d] > blo[d] {
                    blo[d] = el[d].min(bhi[d]);
                }
                if eh[d] < bhi[d] {
                    bhi[d] = eh[d].max(blo[d]);
                }
            }
        }
        let (mn, mx) = lat.bbox_lattice(blo, bhi);
        // saturating: a box of 1e19 lattice spacings gives bounds near i64's range, which the
        // point count (`points`, in i128) then refuses
        let lo_of = |v: f64| (v as i64).saturating_sub(1 + i64::from(v < 0.0));
        let hi_of = |v: f64| (v as i64).saturating_add(1);
        let mut sublo = dom.boxlo;
        let mut subhi = dom.boxhi;
        for d in 0..3 {
            if dom.periodic(d) {
                let eps = prd[d] * 1.0e-6;
                sublo[d] -= eps;
                subhi[d] -= 2.0 * eps;
            }
        }
        LatticeScan {
            lo: [lo_of(mn[0]), lo_of(mn[1]), lo_of(mn[2])],
            hi: [hi_of(mx[0]), hi_of(mx[1]), hi_of(mx[2])],
            sublo,
            subhi,
            region,
            nbasis: lat.basis.len(),
        }
    }

    /// How many lattice points (cells x basis) the scan visits.
    fn points(&self) -> u128 {
        (0..3)
            .map(|d| (self.hi[d] as i128 - self.lo[d] as i128 + 1).max(0) as u128)
            .product::<u128>()
            * self.nbasis as u128
    }

    /// Call `visit(basis index, position)` for each point that gets an atom, in creation
    /// order, until it returns false.
    fn run(&self, sim: &Sim, lat: &Lattice, mut visit: impl FnMut(usize, V3) -> bool) {
        let dim = sim.domain.dimension;
        for k in self.lo[2]..=self.hi[2] {
            for j in self.lo[1]..=self.hi[1] {
                for ii in self.lo[0]..=self.hi[0] {
                    for (m, b) in lat.basis.iter().enumerate() {
                        let x = lat.to_box([ii as f64 + b[0], j as f64 + b[1], k as f64 + b[2]]);
                        if let Some(r) = self.region {
                            if !region::inside(&sim.regions, &sim.regions[r], x) {
                                continue;
                            }
                        }
                        if (0..3).any(|d| x[d] < self.sublo[d] || x[d] >= self.subhi[d]) {
                            continue;
                        }
                        if dim == 2 && x[2] != 0.0 {
                            continue;
                        }
                        if !visit(m, x) {
                            return;
                        }
                    }
                }
            }
        }
    }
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
            let n = parse_int_count(&args[2])?;
            alloc_guard(
                n as u64,
                BYTES_PER_ATOM + std::mem::size_of::<NewAtom>(),
                "create_atoms: random atoms",
            )?;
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
    // LAMMPS: region->init() and prematch() before the atoms are made (a moving region at
    // its current displacement)
    if let St::Region(k) | St::Random(_, _, Some(k)) = style {
        sim.region_prematch(k)?;
    }
    let dom = sim.domain.clone();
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
            let scan = LatticeScan::new(sim, &lat, reg);
            // LAMMPS loops over int lattice indices: a wider range overflows there (lmp then
            // creates no atoms, silently); counting its points would take minutes
            for d in 0..3 {
                let cells = scan.hi[d] as i128 - scan.lo[d] as i128;
                if cells > i32::MAX as i128 {
                    return Err(CmdError::new(format!(
                        "create_atoms: the lattice spans {cells} cells in {}, more than the int lattice indices LAMMPS uses can hold",
                        ["x", "y", "z"][d]
                    )));
                }
            }
            // the scan's size bounds the atoms it can create: only when that bound does not
            // fit is it worth counting exactly (stopping as soon as the count cannot fit)
            let bytes = BYTES_PER_ATOM + std::mem::size_of::<NewAtom>();
            let budget = memory::Budget::now();
            let limit = budget.max_items(bytes);
            if scan.points() > limit as u128 {
                let mut count = 0u64;
                scan.run(sim, &lat, |_, _| {
                    count += 1;
                    count <= limit
                });
                budget.check(count, bytes, "create_atoms: lattice atoms")?;
            }
            // a big scan: count its atoms first and take room for exactly them (growing `new`
            // by doubling would need up to twice that at the moment of growth)
            if scan.points() > 1 << 20 {
                let mut count = 0usize;
                scan.run(sim, &lat, |_, _| {
                    count += 1;
                    true
                });
                if new.try_reserve_exact(count).is_err() {
                    return Err(CmdError::new(format!(
                        "create_atoms: the memory for {count} lattice atoms could not be allocated"
                    )));
                }
            }
            scan.run(sim, &lat, |m, x| {
                new.push(NewAtom::at(basistype[m], x));
                true
            });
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
            // LAMMPS: with units lattice the overlap distance is scaled by xlattice
            let overlap = overlap.map(|d| {
                if scale_lattice {
                    d * dom.lattice_scale()[0]
                } else {
                    d
                }
            });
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
                    let mut ok =
                        reg.is_none_or(|r| region::inside(&sim.regions, &sim.regions[r], x));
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
    let n = add_atoms(sim, new)?;
    let units = if scale_lattice { "lattice" } else { "box" };
    sim.print(&format!(
        "Created {n} atoms\n  using {units} units in orthogonal box = ({}) to ({})\n  create_atoms CPU = 0.000 seconds\n",
        fmt3(sim.domain.boxlo),
        fmt3(sim.domain.boxhi)
    ));
    sim.atoms_changed();
    Ok(())
}

pub static COMMANDS: &[CmdEntry] = &[
    CmdEntry {
        name: "create_atoms",
        run: cmd_create_atoms,
        doc: "create_atoms type box|region R|single x y z|random N seed R [basis b t] [units box|lattice] [overlap d]",
    },
];
