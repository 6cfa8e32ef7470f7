//! The `read_data file [add ...] [offset ...] [shift ...] [extra/...] [nocoeff] [group g]`
//! command: the header (counts, types, box), then the Atoms, Velocities, Masses, Bonds and
//! Coeffs sections of a LAMMPS data file.

#![allow(clippy::needless_range_loop)]

use super::create_box::fmt3;
use super::data_file::{atom_columns, style_name, Col};
use crate::api::{CmdError, CmdResult};
use crate::engine::system::alloc_guard;
use crate::engine::system::atoms::{Bond, NewAtom};
use crate::engine::{illegal, parse_f64, parse_i64, parse_usize, CmdEntry, Sim};
use crate::input::boundary::CommandCtx;

struct Line<'a> {
    no: usize,
    words: Vec<&'a str>,
}

fn strip(l: &str) -> &str {
    match l.find('#') {
        Some(k) => &l[..k],
        None => l,
    }
}

const SECTIONS: &[&str] = &[
    "Atoms",
    "Velocities",
    "Masses",
    "Bonds",
    "Pair Coeffs",
    "PairIJ Coeffs",
    "Bond Coeffs",
    "Angles",
    "Dihedrals",
    "Impropers",
    "Angle Coeffs",
    "Dihedral Coeffs",
    "Improper Coeffs",
    "Ellipsoids",
    "Lines",
    "Triangles",
    "Bodies",
    "BondBond Coeffs",
    "BondAngle Coeffs",
    "MiddleBondTorsion Coeffs",
    "EndBondTorsion Coeffs",
    "AngleTorsion Coeffs",
    "AngleAngleTorsion Coeffs",
    "BondBond13 Coeffs",
    "AngleAngle Coeffs",
    "Atom Type Labels",
    "Bond Type Labels",
];

fn ferr(file: &str, no: usize, msg: impl std::fmt::Display) -> CmdError {
    CmdError::new(format!("{msg} in data file {file} line {no}"))
}

/// The words of a section line that must have exactly `n` of them (`msg` otherwise).
fn row<'a>(file: &str, l: &'a Line<'a>, n: usize, msg: &str) -> CmdResult<&'a [&'a str]> {
    if l.words.len() != n {
        return Err(ferr(file, l.no, msg));
    }
    Ok(&l.words)
}

fn cmd_read_data(sim: &mut Sim, args: &[String], ctx: &mut CommandCtx) -> CmdResult {
    if args.is_empty() {
        return Err(illegal("read_data", "expected a file name"));
    }
    let file = args[0].clone();
    // keywords
    let mut add: Option<&str> = None;
    let mut id_offset: i64 = 0;
    let mut toff = 0usize;
    let mut boff = 0usize;
    let mut shift = [0.0; 3];
    let mut extra_types = 0usize;
    let mut extra_btypes = 0usize;
    let mut extra_bond = None;
    let mut extra_special = None;
    let mut nocoeff = false;
    let mut group: Option<String> = None;
    let mut i = 1;
    let need = |i: usize, n: usize, kw: &str| -> CmdResult {
        if i + n > args.len() {
            Err(CmdError::new(format!(
                "Illegal read_data {kw} command: missing argument(s)"
            )))
        } else {
            Ok(())
        }
    };
    while i < args.len() {
        let kw = args[i].as_str();
        match kw {
            "add" => {
                need(i, 2, kw)?;
                match args[i + 1].as_str() {
                    "append" => add = Some("append"),
                    "merge" => add = Some("merge"),
                    w => {
                        add = Some("offset");
                        id_offset = parse_i64(w)?;
                    }
                }
                i += 2;
            }
            "offset" => {
                need(i, 6, kw)?;
                toff = parse_usize(&args[i + 1])?;
                boff = parse_usize(&args[i + 2])?;
                for k in 3..=5 {
                    if parse_usize(&args[i + k])? != 0 {
                        return Err(CmdError::at(
                            "angle/dihedral/improper offsets are not supported by dmp",
                            &args[i + k],
                        ));
                    }
                }
                i += 6;
            }
            "shift" => {
                need(i, 4, kw)?;
                shift = [
                    parse_f64(&args[i + 1])?,
                    parse_f64(&args[i + 2])?,
                    parse_f64(&args[i + 3])?,
                ];
                i += 4;
            }
            "extra/atom/types" => {
                need(i, 2, kw)?;
                extra_types = parse_usize(&args[i + 1])?;
                i += 2;
            }
            "extra/bond/types" => {
                need(i, 2, kw)?;
                extra_btypes = parse_usize(&args[i + 1])?;
                i += 2;
            }
            "extra/bond/per/atom" => {
                need(i, 2, kw)?;
                extra_bond = Some(parse_usize(&args[i + 1])?);
                i += 2;
            }
            "extra/special/per/atom" => {
                need(i, 2, kw)?;
                extra_special = Some(parse_usize(&args[i + 1])?);
                i += 2;
            }
            "extra/angle/types"
            | "extra/dihedral/types"
            | "extra/improper/types"
            | "extra/angle/per/atom"
            | "extra/dihedral/per/atom"
            | "extra/improper/per/atom" => {
                need(i, 2, kw)?;
                i += 2;
            }
            "nocoeff" => {
                nocoeff = true;
                i += 1;
            }
            "group" => {
                need(i, 2, kw)?;
                group = Some(args[i + 1].clone());
                i += 2;
            }
            "fix" => {
                return Err(CmdError::at(
                    "read_data fix keyword is not supported by dmp",
                    kw,
                ))
            }
            _ => return Err(CmdError::at(format!("Unknown read_data keyword: {kw}"), kw)),
        }
    }
    if sim.domain.box_exist && add.is_none() {
        return Err(CmdError::new(
            "Cannot read_data without add keyword after simulation box is defined",
        ));
    }
    if !sim.domain.box_exist && add.is_some() {
        return Err(CmdError::new(
            "Cannot use read_data add before simulation box is defined",
        ));
    }
    let text = std::fs::read_to_string(&file)
        .map_err(|e| CmdError::at(format!("Cannot open file {file}: {e}"), &file))?;
    // lmp needs at least the title line: a zero-byte file is an error, not a box of 0 atoms
    if text.is_empty() {
        return Err(CmdError::at(
            format!("Unexpected end of data file {file}"),
            &file,
        ));
    }
    let adding = add.is_some();
    if add == Some("append") {
        id_offset = sim.atoms.max_tag();
    }
    sim.atoms.clear_ghosts();

    // ---- header
    let lines: Vec<&str> = text.lines().collect();
    let mut k = 1; // first line is the title
    let mut natoms = 0usize;
    let mut ntypes = 0usize;
    let mut nbonds = 0usize;
    let mut nbtypes = 0usize;
    let mut lo = [-0.5; 3];
    let mut hi = [0.5; 3];
    let mut hdr_extra_bond = 0usize;
    let mut hdr_extra_special = 0usize;
    let mut section: Option<(String, usize)> = None;
    while k < lines.len() {
        let raw = lines[k];
        let l = strip(raw).trim();
        k += 1;
        if l.is_empty() {
            continue;
        }
        if SECTIONS.contains(&l) {
            section = Some((l.to_string(), k));
            break;
        }
        let w: Vec<&str> = l.split_whitespace().collect();
        let rest = w[1..].join(" ");
        let rest2 = if w.len() > 2 {
            w[2..].join(" ")
        } else {
            String::new()
        };
        let num = |s: &str| parse_f64(s).map_err(|e| ferr(&file, k, e.to_string()));
        let int = |s: &str| parse_usize(s).map_err(|e| ferr(&file, k, e.to_string()));
        match rest.as_str() {
            "atoms" => natoms = int(w[0])?,
            "atom types" => ntypes = int(w[0])?,
            "bonds" => nbonds = int(w[0])?,
            "bond types" => nbtypes = int(w[0])?,
            "extra bond per atom" => hdr_extra_bond = int(w[0])?,
            "extra special per atom" => hdr_extra_special = int(w[0])?,
            "angles"
            | "dihedrals"
            | "impropers"
            | "angle types"
            | "dihedral types"
            | "improper types"
            | "extra angle per atom"
            | "extra dihedral per atom"
            | "extra improper per atom" => {
                if int(w[0])? != 0 {
                    return Err(ferr(
                        &file,
                        k,
                        format!("'{rest}' > 0 is not supported by dmp"),
                    ));
                }
            }
            "ellipsoids" | "lines" | "triangles" | "bodies" => {
                return Err(ferr(&file, k, format!("'{rest}' is not supported by dmp")));
            }
            _ => match rest2.as_str() {
                "xlo xhi" | "ylo yhi" | "zlo zhi" => {
                    let d = match w[2] {
                        "xlo" => 0,
                        "ylo" => 1,
                        _ => 2,
                    };
                    lo[d] = num(w[0])?;
                    hi[d] = num(w[1])?;
                }
                _ => {
                    if w.len() >= 4 && w[3..].join(" ") == "xy xz yz" {
                        let t: Vec<f64> =
                            w[..3].iter().map(|s| num(s)).collect::<CmdResult<_>>()?;
                        if t.iter().any(|v| *v != 0.0) {
                            return Err(ferr(&file, k, "triclinic boxes are not supported by dmp"));
                        }
                    } else {
                        return Err(ferr(
                            &file,
                            k,
                            format!("Unknown identifier in data file: {l}"),
                        ));
                    }
                }
            },
        }
    }
    if sim.atoms.style.bonds {
        // fine
    } else if nbonds > 0 {
        return Err(CmdError::new(format!(
            "No bonds allowed with atom style {}",
            style_name(sim)
        )));
    }
    let lo_s = [lo[0] + shift[0], lo[1] + shift[1], lo[2] + shift[2]];
    let hi_s = [hi[0] + shift[0], hi[1] + shift[1], hi[2] + shift[2]];
    sim.print("Reading data file ...\n");
    if !adding {
        if sim.domain.dimension == 2 && (lo[2] >= 0.0 || hi[2] <= 0.0) {
            return Err(CmdError::new(
                "Read_data zlo/zhi for 2d simulation must straddle 0.0",
            ));
        }
        let nt = ntypes.saturating_add(extra_types);
        alloc_guard(
            nt as u64 + 1,
            std::mem::size_of::<f64>() + std::mem::size_of::<bool>(),
            "read_data: per-type arrays",
        )?;
        sim.atoms.set_ntypes(nt);
        sim.atoms.nbondtypes = nbtypes.saturating_add(extra_btypes);
        sim.atoms.extra_bond_per_atom = extra_bond.unwrap_or(hdr_extra_bond);
        sim.atoms.extra_special_per_atom = extra_special.unwrap_or(hdr_extra_special);
        sim.domain
            .set_initial_box(lo_s, hi_s, false)
            .map_err(|e| CmdError::new(format!("{e} in data file {file}")))?;
        crate::engine::setup::settings::box_created(sim)?;
        sim.print(&format!(
            "  orthogonal box = ({}) to ({})\n  1 by 1 by 1 MPI processor grid\n",
            fmt3(lo_s),
            fmt3(hi_s)
        ));
    } else {
        if ntypes.saturating_add(toff) > sim.atoms.ntypes {
            return Err(CmdError::new(
                "Read_data add: atom types exceed those of the current system",
            ));
        }
        if nbtypes.saturating_add(boff) > sim.atoms.nbondtypes {
            return Err(CmdError::new(
                "Read_data add: bond types exceed those of the current system",
            ));
        }
        // the box grows to hold the added (shifted) box
        let mut nlo = sim.domain.boxlo;
        let mut nhi = sim.domain.boxhi;
        for d in 0..3 {
            nlo[d] = nlo[d].min(lo_s[d]);
            nhi[d] = nhi[d].max(hi_s[d]);
        }
        if nlo != sim.domain.boxlo || nhi != sim.domain.boxhi {
            sim.domain
                .set_initial_box(nlo, nhi, false)
                .map_err(CmdError::new)?;
        }
        sim.print(&format!(
            "  orthogonal box = ({}) to ({})\n  1 by 1 by 1 MPI processor grid\n",
            fmt3(sim.domain.boxlo),
            fmt3(sim.domain.boxhi)
        ));
    }
    let ntypes_all = sim.atoms.ntypes;
    let nbtypes_all = sim.atoms.nbondtypes;
    let nlocal_before = sim.atoms.nlocal;
    let mut saw_atoms = false;

    // ---- sections
    while let Some((name, start)) = section.take() {
        // body: skip blank lines after the name, then read lines until the next section
        let mut body: Vec<Line> = Vec::new();
        let mut j = start;
        while j < lines.len() {
            let l = strip(lines[j]).trim();
            if SECTIONS.contains(&l) {
                section = Some((l.to_string(), j + 1));
                break;
            }
            if !l.is_empty() {
                body.push(Line {
                    no: j + 1,
                    words: l.split_whitespace().collect(),
                });
            }
            j += 1;
        }
        let count = match name.as_str() {
            "Atoms" | "Velocities" => natoms,
            "Masses" | "Pair Coeffs" => ntypes,
            "PairIJ Coeffs" => ntypes * (ntypes + 1) / 2,
            "Bonds" => nbonds,
            "Bond Coeffs" => nbtypes,
            other => {
                return Err(CmdError::new(format!(
                    "Data file section '{other}' is not supported by dmp (file {file} line {})",
                    start
                )))
            }
        };
        if body.len() < count {
            let at = body.last().map_or(start, |l| l.no);
            return Err(ferr(
                &file,
                at,
                format!(
                    "Unexpected end of data file: section {name} has {} of {count} lines",
                    body.len()
                ),
            ));
        }
        if body.len() > count {
            let l = &body[count];
            return Err(ferr(
                &file,
                l.no,
                format!("Unknown identifier in data file: {}", l.words.join(" ")),
            ));
        }
        match name.as_str() {
            "Atoms" => {
                saw_atoms = true;
                sim.print("  reading atoms ...\n");
                let cols = atom_columns(sim);
                let nc = cols.len();
                let mut new = Vec::with_capacity(count);
                for l in &body {
                    let w = &l.words;
                    if w.len() != nc && w.len() != nc + 3 {
                        return Err(ferr(
                            &file,
                            l.no,
                            format!(
                                "Incorrect format in Atoms section of data file: expected {nc} or {} columns for atom style {}, got {}",
                                nc + 3,
                                style_name(sim),
                                w.len()
                            ),
                        ));
                    }
                    let mut a = NewAtom::at(1, [0.0; 3]);
                    a.cv = 0.0;
                    for (c, s) in cols.iter().zip(w.iter()) {
                        let e = |e: CmdError| ferr(&file, l.no, e.to_string());
                        match c {
                            Col::Id => a.tag = parse_i64(s).map_err(e)? + id_offset,
                            Col::Type => {
                                let t = parse_i64(s).map_err(e)?.saturating_add(toff as i64);
                                if t <= 0 || t as usize > ntypes_all {
                                    return Err(ferr(
                                        &file,
                                        l.no,
                                        "Invalid atom type in Atoms section of data file",
                                    ));
                                }
                                a.typ = t as usize;
                            }
                            Col::X => a.x[0] = parse_f64(s).map_err(e)? + shift[0],
                            Col::Y => a.x[1] = parse_f64(s).map_err(e)? + shift[1],
                            Col::Z => a.x[2] = parse_f64(s).map_err(e)? + shift[2],
                            Col::Rho => a.rho = parse_f64(s).map_err(e)?,
                            Col::Esph => a.esph = parse_f64(s).map_err(e)?,
                            Col::Cv => a.cv = parse_f64(s).map_err(e)?,
                            Col::Mol => a.molecule = parse_i64(s).map_err(e)?,
                        }
                    }
                    if a.tag <= 0 {
                        return Err(ferr(
                            &file,
                            l.no,
                            "Invalid atom ID in Atoms section of data file",
                        ));
                    }
                    if w.len() == nc + 3 {
                        for d in 0..3 {
                            a.image[d] = parse_i64(w[nc + d])
                                .map_err(|e| ferr(&file, l.no, e.to_string()))?
                                as i32;
                        }
                    }
                    let mut img = a.image;
                    sim.domain.remap(&mut a.x, &mut img);
                    a.image = img;
                    let dom = &sim.domain;
                    let inside = (0..3).all(|d| {
                        dom.periodic(d) || (a.x[d] >= dom.boxlo[d] && a.x[d] < dom.boxhi[d])
                    }) || dom.nonperiodic_shrink();
                    if !inside {
                        return Err(ferr(
                            &file,
                            l.no,
                            "Did not assign all atoms correctly: atom outside the box",
                        ));
                    }
                    new.push(a);
                }
                let mut seen: std::collections::HashSet<i64> =
                    sim.atoms.tag[..sim.atoms.nlocal].iter().copied().collect();
                for a in &new {
                    if !seen.insert(a.tag) {
                        return Err(CmdError::new(format!(
                            "Duplicate atom IDs exist (atom ID {}) in data file {file}",
                            a.tag
                        )));
                    }
                }
                for a in new {
                    sim.atoms.push(a);
                }
                sim.natoms = sim.atoms.nlocal;
                sim.atoms.map_valid = false;
                sim.print(&format!("  {count} atoms\n"));
            }
            "Velocities" => {
                sim.print("  reading velocities ...\n");
                for l in &body {
                    let w = row(
                        &file,
                        l,
                        4,
                        "Incorrect format in Velocities section of data file",
                    )?;
                    let e = |e: CmdError| ferr(&file, l.no, e.to_string());
                    let tag = parse_i64(w[0]).map_err(e)? + id_offset;
                    let Some(m) = sim.atoms.local_of(tag) else {
                        return Err(ferr(
                            &file,
                            l.no,
                            format!("Invalid atom ID {tag} in Velocities section of data file"),
                        ));
                    };
                    for d in 0..3 {
                        sim.atoms.v[m][d] = parse_f64(w[1 + d]).map_err(e)?;
                    }
                }
                sim.print(&format!("  {count} velocities\n"));
            }
            "Masses" => {
                for l in &body {
                    let w = row(&file, l, 2, "Invalid line in Masses section of data file")?;
                    let e = |e: CmdError| ferr(&file, l.no, e.to_string());
                    let t = parse_i64(w[0]).map_err(e)?.saturating_add(toff as i64);
                    if t <= 0 || t as usize > ntypes_all {
                        return Err(ferr(&file, l.no, "Invalid type for mass set"));
                    }
                    let m = parse_f64(w[1]).map_err(e)?;
                    if m <= 0.0 {
                        return Err(ferr(&file, l.no, "Invalid mass value"));
                    }
                    sim.atoms.mass[t as usize] = m;
                    sim.atoms.mass_set[t as usize] = true;
                }
            }
            "Bonds" => {
                if !sim.atoms.style.bonds {
                    return Err(ferr(
                        &file,
                        start,
                        "Invalid data file section: Bonds (atom style has no bonds)",
                    ));
                }
                sim.print("  scanning bonds ...\n");
                let mut parsed = Vec::with_capacity(count);
                for l in &body {
                    let w = row(
                        &file,
                        l,
                        4,
                        "Incorrect format in Bonds section of data file",
                    )?;
                    let e = |e: CmdError| ferr(&file, l.no, e.to_string());
                    let bt = parse_i64(w[1]).map_err(e)?.saturating_add(boff as i64);
                    let a1 = parse_i64(w[2]).map_err(e)? + id_offset;
                    let a2 = parse_i64(w[3]).map_err(e)? + id_offset;
                    if bt <= 0 || bt as usize > nbtypes_all {
                        return Err(ferr(
                            &file,
                            l.no,
                            "Invalid bond type in Bonds section of data file",
                        ));
                    }
                    let (Some(m1), Some(_)) = (sim.atoms.local_of(a1), sim.atoms.local_of(a2))
                    else {
                        return Err(ferr(
                            &file,
                            l.no,
                            format!("Invalid atom ID in Bonds section of data file: {a1} {a2}"),
                        ));
                    };
                    if a1 == a2 {
                        return Err(ferr(
                            &file,
                            l.no,
                            "Invalid atom ID in Bonds section of data file: bond to itself",
                        ));
                    }
                    parsed.push((
                        m1,
                        Bond {
                            btype: bt as i32,
                            partner: a2,
                        },
                    ));
                }
                let mut per = vec![0usize; sim.atoms.nlocal];
                for (m, b) in parsed {
                    sim.atoms.bonds[m].push(b);
                    per[m] += 1;
                }
                let maxb = (0..sim.atoms.nlocal)
                    .map(|m| sim.atoms.bonds[m].len())
                    .max()
                    .unwrap_or(0);
                sim.print(&format!(
                    "  {maxb} = max bonds/atom\n  orthogonal box = ({}) to ({})\n  1 by 1 by 1 MPI processor grid\n  reading bonds ...\n  {count} bonds\n",
                    fmt3(sim.domain.boxlo),
                    fmt3(sim.domain.boxhi)
                ));
            }
            "Pair Coeffs" | "PairIJ Coeffs" | "Bond Coeffs" => {
                if nocoeff {
                    continue;
                }
                let is_pair = name != "Bond Coeffs";
                if is_pair && sim.pair.is_none() {
                    return Err(ferr(
                        &file,
                        start,
                        "Must define pair_style before Pair Coeffs",
                    ));
                }
                if !is_pair && sim.bond.is_none() {
                    return Err(ferr(
                        &file,
                        start,
                        "Must define bond_style before Bond Coeffs",
                    ));
                }
                let cmd = if is_pair { "pair_coeff" } else { "bond_coeff" };
                let entry = Sim::command_table()
                    .find(|c| c.name == cmd)
                    .ok_or_else(|| CmdError::new(format!("{cmd} is not available")))?;
                for l in &body {
                    let w = &l.words;
                    let mut a: Vec<String> = Vec::new();
                    let off = if is_pair { toff } else { boff };
                    let shift_id = |s: &str| -> CmdResult<String> {
                        Ok((parse_i64(s).map_err(|e| ferr(&file, l.no, e.to_string()))?
                            + off as i64)
                            .to_string())
                    };
                    match name.as_str() {
                        "Pair Coeffs" => {
                            let t = shift_id(w[0])?;
                            a.push(t.clone());
                            a.push(t);
                            a.extend(w[1..].iter().map(|s| s.to_string()));
                        }
                        "PairIJ Coeffs" => {
                            if w.len() < 2 {
                                return Err(ferr(
                                    &file,
                                    l.no,
                                    "Incorrect format in PairIJ Coeffs section",
                                ));
                            }
                            a.push(shift_id(w[0])?);
                            a.push(shift_id(w[1])?);
                            a.extend(w[2..].iter().map(|s| s.to_string()));
                        }
                        _ => {
                            a.push(shift_id(w[0])?);
                            a.extend(w[1..].iter().map(|s| s.to_string()));
                        }
                    }
                    (entry.run)(sim, &a, ctx).map_err(|e| ferr(&file, l.no, e.to_string()))?;
                }
            }
            _ => {}
        }
    }
    if natoms > 0 && !saw_atoms {
        return Err(CmdError::new(format!(
            "No Atoms section in data file {file}"
        )));
    }
    if let Some(g) = group {
        let gi = sim.groups.find_or_create(&g).map_err(CmdError::new)?;
        let bit = 1u32 << gi;
        for m in nlocal_before..sim.atoms.nlocal {
            sim.atoms.mask[m] |= bit;
        }
    }
    if !adding {
        let dom_atoms = &sim.atoms;
        sim.domain.reset_box(dom_atoms);
    }
    if sim.atoms.style.molecular && nbonds > 0 {
        crate::engine::styles::bond::rebuild_special(sim)?;
    }
    sim.print("  read_data CPU = 0.000 seconds\n");
    sim.atoms_changed();
    Ok(())
}

pub static COMMANDS: &[CmdEntry] = &[
    CmdEntry {
        name: "read_data",
        run: cmd_read_data,
        doc: "read_data file [add append|merge|N] [offset t b 0 0 0] [shift dx dy dz] [extra/...] [nocoeff] [group g]",
    },
];
