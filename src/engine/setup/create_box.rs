//! The `create_box N region [bond/types n] [extra/... n]` command: the simulation box from a
//! region's extent, the number of atom (and bond) types and the per-atom storage they need.

use crate::api::{CmdError, CmdResult};
use crate::engine::system::alloc_guard;
use crate::engine::system::atoms::V3;
use crate::engine::{illegal, parse_i64, CmdEntry, Sim};
use crate::format::fmt_g;
use crate::input::boundary::CommandCtx;

/// A point as LAMMPS prints box corners (`%g`-like, 8 digits).
pub(super) fn fmt3(v: V3) -> String {
    format!("{} {} {}", fmt_g(v[0], 8), fmt_g(v[1], 8), fmt_g(v[2], 8))
}

/// A non-negative count that lmp reads as a C `int` (utils::inumeric): larger values are
/// "out of range" there, so they are here too (before anything is sized by them).
pub(super) fn parse_int_count(w: &str) -> CmdResult<usize> {
    let v = parse_i64(w)?;
    if v > i32::MAX as i64 || v < i32::MIN as i64 {
        return Err(CmdError::at(
            format!("Integer {w} in input script or data file is out of range"),
            w,
        ));
    }
    usize::try_from(v).map_err(|_| {
        CmdError::at(
            format!("Expected a non-negative integer instead of '{w}'"),
            w,
        )
    })
}

fn cmd_create_box(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if sim.domain.box_exist {
        return Err(CmdError::new(
            "Cannot create_box after simulation box is defined",
        ));
    }
    if args.len() < 2 {
        return Err(illegal("create_box", "expected N and region ID"));
    }
    let ntypes = parse_int_count(&args[0])?;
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
        let n = parse_int_count(v)?;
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
    // per-type mass and its set flag (pair styles size their per-type-pair tables later)
    alloc_guard(
        ntypes as u64 + 1,
        std::mem::size_of::<f64>() + std::mem::size_of::<bool>(),
        "create_box: per-type arrays",
    )?;
    sim.atoms.set_ntypes(ntypes);
    sim.atoms.nbondtypes = nbondtypes;
    sim.atoms.extra_bond_per_atom = extra_bond;
    sim.atoms.extra_special_per_atom = extra_special;
    sim.domain
        .set_initial_box(lo, hi, true)
        .map_err(CmdError::new)?;
    crate::engine::setup::settings::box_created(sim)?;
    sim.print(&format!(
        "Created orthogonal box = ({}) to ({})\n  1 by 1 by 1 MPI processor grid\n",
        fmt3(lo),
        fmt3(hi)
    ));
    Ok(())
}

pub static COMMANDS: &[CmdEntry] = &[CmdEntry {
    name: "create_box",
    run: cmd_create_box,
    doc: "create_box N region [bond/types n] [extra/bond/per/atom n] [extra/special/per/atom n]",
}];
