//! The `write_data file [nocoeff] [nofix] [pair ii|ij]` command: the current state as a data
//! file laid out exactly as LAMMPS 22 Jul 2025 writes it.

use super::data_file::{atom_columns, fmt_shortest, style_name, Col};
use crate::api::{CmdError, CmdResult};
use crate::engine::{illegal, CmdEntry, Sim};
use crate::format::fmt_g;
use crate::input::boundary::CommandCtx;

fn f16(v: f64) -> String {
    fmt_g(v, 16)
}

/// The whole data file for the current state (`nocoeff`: without the Coeffs sections).
pub fn write_data_string(sim: &Sim, nocoeff: bool) -> String {
    let a = &sim.atoms;
    let mut s = String::new();
    s.push_str(&format!(
        "LAMMPS data file via write_data, version 22 Jul 2025, timestep = {}, units = {}\n\n",
        sim.ntimestep, sim.units.name
    ));
    s.push_str(&format!("{} atoms\n{} atom types\n", a.nlocal, a.ntypes));
    if a.style.bonds {
        s.push_str(&format!(
            "{} bonds\n{} bond types\n",
            a.nbonds(),
            a.nbondtypes
        ));
    }
    s.push('\n');
    let lo = sim.domain.boxlo;
    let hi = sim.domain.boxhi;
    for (d, n) in ["x", "y", "z"].iter().enumerate() {
        s.push_str(&format!(
            "{} {} {n}lo {n}hi\n",
            fmt_shortest(lo[d]),
            fmt_shortest(hi[d])
        ));
    }
    s.push_str("\nMasses\n\n");
    for t in 1..=a.ntypes {
        s.push_str(&format!("{t} {}\n", f16(a.mass[t])));
    }
    if !nocoeff {
        if let Some(lines) = sim.pair.as_ref().and_then(|p| p.data_coeffs()) {
            let name = sim
                .pair
                .as_ref()
                .map(|p| p.name().to_string())
                .unwrap_or_default();
            s.push_str(&format!("\nPair Coeffs # {name}\n\n"));
            for l in lines {
                s.push_str(&l);
                s.push('\n');
            }
        }
        if let Some(lines) = sim.bond.as_ref().and_then(|b| b.data_coeffs()) {
            let name = sim
                .bond
                .as_ref()
                .map(|b| b.name().to_string())
                .unwrap_or_default();
            s.push_str(&format!("\nBond Coeffs # {name}\n\n"));
            for l in lines {
                s.push_str(&l);
                s.push('\n');
            }
        }
    }
    s.push_str(&format!("\nAtoms # {}\n\n", style_name(sim)));
    let cols = atom_columns(sim);
    for i in 0..a.nlocal {
        let mut w: Vec<String> = cols
            .iter()
            .map(|c| match c {
                Col::Id => a.tag[i].to_string(),
                Col::Type => a.typ[i].to_string(),
                Col::X => fmt_shortest(a.x[i][0]),
                Col::Y => fmt_shortest(a.x[i][1]),
                Col::Z => fmt_shortest(a.x[i][2]),
                Col::Rho => f16(a.rho[i]),
                Col::Esph => f16(a.esph[i]),
                Col::Cv => f16(a.cv[i]),
                Col::Mol => a.molecule[i].to_string(),
            })
            .collect();
        w.extend(a.image[i].iter().map(|m| m.to_string()));
        s.push_str(&w.join(" "));
        s.push('\n');
    }
    s.push_str("\nVelocities\n\n");
    for i in 0..a.nlocal {
        s.push_str(&format!(
            "{} {} {} {}\n",
            a.tag[i],
            fmt_shortest(a.v[i][0]),
            fmt_shortest(a.v[i][1]),
            fmt_shortest(a.v[i][2])
        ));
    }
    if a.style.bonds && a.nbonds() > 0 {
        s.push_str("\nBonds\n\n");
        let mut n = 0;
        for i in 0..a.nlocal {
            for b in &a.bonds[i] {
                n += 1;
                s.push_str(&format!("{n} {} {} {}\n", b.btype, a.tag[i], b.partner));
            }
        }
    }
    s
}

fn cmd_write_data(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if args.is_empty() {
        return Err(illegal("write_data", "expected a file name"));
    }
    if !sim.domain.box_exist {
        return Err(CmdError::new(
            "Write_data command before simulation box is defined",
        ));
    }
    let mut nocoeff = false;
    let mut i = 1;
    while i < args.len() {
        match args[i].as_str() {
            "nocoeff" => {
                nocoeff = true;
                i += 1
            }
            "nofix" | "nolabelmap" => i += 1,
            "pair" => {
                match args.get(i + 1).map(|s| s.as_str()) {
                    Some("ii") | Some("ij") => {}
                    _ => return Err(illegal("write_data", "pair expects ii or ij")),
                }
                i += 2;
            }
            "types" => i += 2,
            w => return Err(CmdError::at(format!("Unknown write_data keyword: {w}"), w)),
        }
    }
    sim.atoms.clear_ghosts();
    // LAMMPS wraps atoms into the periodic box at the init before writing
    let dom = sim.domain.clone();
    dom.pbc(&mut sim.atoms)?;
    sim.domain.reset_box(&sim.atoms);
    sim.atoms.map_valid = false;
    let text = write_data_string(sim, nocoeff);
    let file = &args[0];
    crate::output::write_file(file, text.as_bytes())
        .map_err(|e| CmdError::at(format!("Cannot open data file {file}: {e}"), file))?;
    sim.print("System init for write_data ...\n");
    crate::engine::styles::compute::mark_initialized(sim);
    Ok(())
}

pub static COMMANDS: &[CmdEntry] = &[CmdEntry {
    name: "write_data",
    run: cmd_write_data,
    doc: "write_data file [nocoeff] [nofix] [pair ii|ij] (LAMMPS 22 Jul 2025 layout)",
}];
