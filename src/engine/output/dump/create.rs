//! The `dump`, `undump` and `write_dump` commands: a new dump from its words (style, group,
//! period, file, custom keywords checked as LAMMPS does), its removal, and a one-off snapshot.

use super::modify::modify;
use super::snapshot::check_keyword;
use super::{write_one, Dump, DumpStyle, Sort, STYLES};
use crate::api::{CmdError, CmdResult};
use crate::engine::styles::compute;
use crate::engine::Sim;
use crate::input::boundary::CommandCtx;

fn new_dump(sim: &mut Sim, args: &[String], cmd: &str, with_every: bool) -> CmdResult<Dump> {
    let min = if with_every { 5 } else { 3 };
    if args.len() < min {
        return Err(CmdError::new(format!(
            "Illegal {cmd} command: missing argument(s)"
        )));
    }
    let (id, group, style) = (&args[0], &args[1], &args[2]);
    let groupbit = sim.find_group(group)?;
    let style = match style.as_str() {
        "atom" => DumpStyle::Atom,
        "custom" => DumpStyle::Custom,
        "vtk" if with_every => DumpStyle::Vtk,
        "atom/gz" | "custom/gz" => {
            return Err(CmdError::at(
                format!("dump style {style} is not supported; use a .gz file name"),
                style,
            ))
        }
        o => {
            return Err(crate::input::unsupported::unsupported_style(
                "dump",
                o,
                STYLES.iter().map(|s| s.0),
            ));
        }
    };
    let (every, file, rest) = if with_every {
        let n = crate::engine::parse_int(&args[3])?;
        if n <= 0 {
            return Err(CmdError::at(
                "Illegal dump frequency: must be > 0",
                &args[3],
            ));
        }
        (n as u64, args[4].clone(), &args[5..])
    } else {
        (0, args[3].clone(), &args[4..])
    };
    let keywords: Vec<String> = match style {
        DumpStyle::Atom => {
            if !rest.is_empty() && rest[0] != "modify" {
                return Err(CmdError::new(format!(
                    "Illegal {cmd} atom command: too many arguments"
                )));
            }
            Vec::new()
        }
        DumpStyle::Custom | DumpStyle::Vtk => {
            let kw: Vec<String> = rest
                .iter()
                .take_while(|w| *w != "modify")
                .cloned()
                .collect();
            if kw.is_empty() {
                return Err(CmdError::new(format!(
                    "Illegal {cmd} custom command: no per-atom attributes"
                )));
            }
            // DumpCustom expands wildcards (utils::expand_args, mode 1): c_ID[*] of a
            // per-atom array is one column per index, named so in the ITEM: ATOMS line
            let kw = crate::engine::styles::expand::expand_args(sim, &kw, true)?;
            for k in &kw {
                if compute::atom_prop_needs_sph(k) && !sim.atoms.style.sph {
                    return Err(CmdError::at(
                        format!("Dumping an atom property that isn't allocated: {k}"),
                        k,
                    ));
                }
                check_keyword(sim, k)?;
            }
            kw
        }
    };
    if style == DumpStyle::Vtk {
        super::vtk::check_file(&file)?;
    }
    let vtk = style == DumpStyle::Vtk;
    let n = keywords.len().max(8);
    Ok(Dump {
        id: id.clone(),
        group: group.clone(),
        groupbit,
        style,
        every,
        multifile: file.contains('*') && !vtk,
        gz: file.ends_with(".gz") && !vtk,
        file,
        keywords,
        sort: Sort::Off,
        first: false,
        append: false,
        pad: 0,
        thresh: Vec::new(),
        colname: vec![None; n],
        element: Vec::new(),
        scale: true,
        image: false,
        units: false,
        time: false,
        format_line: None,
        format_int: None,
        format_float: None,
        format_col: vec![None; n],
        writer: None,
        last_written: None,
        units_written: false,
        snapshots: 0,
        vtk_series: Vec::new(),
    })
}

pub(super) fn cmd_dump(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    sim.require_box("Dump")?;
    if let Some(id) = args.first() {
        if sim.dumps.iter().any(|d| &d.id == id) {
            return Err(CmdError::at(format!("Reuse of dump ID {id}"), id));
        }
        if !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(CmdError::at(
                format!("Dump ID {id} must only have alphanumeric or underscore characters"),
                id,
            ));
        }
    }
    let d = new_dump(sim, args, "dump", true)?;
    if sim.dumps.iter().any(|o| o.file == d.file) {
        return Err(CmdError::at(
            format!("Dump file {} is already in use by another dump", d.file),
            &args[4],
        ));
    }
    crate::output::write_allowed(&d.file).map_err(|e| CmdError::at(e, &args[4]))?;
    sim.dumps.push(d);
    Ok(())
}

pub(super) fn cmd_undump(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if args.len() != 1 {
        return Err(CmdError::new("Illegal undump command: expected 1 argument"));
    }
    let k = sim
        .dumps
        .iter()
        .position(|d| d.id == args[0])
        .ok_or_else(|| CmdError::at(format!("Could not find undump ID: {}", args[0]), &args[0]))?;
    let mut d = sim.dumps.remove(k);
    d.close();
    Ok(())
}

pub(super) fn cmd_write_dump(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    sim.require_box("Write_dump")?;
    let mut full = vec!["WRITE_DUMP".to_string()];
    full.extend_from_slice(args);
    let mut d = new_dump(sim, &full, "write_dump", false)?;
    if let Some(p) = args.iter().position(|w| w == "modify") {
        modify(sim, &mut d, &args[p + 1..])?;
    }
    d.multifile = d.file.contains('*');
    sim.dumps.push(d);
    let k = sim.dumps.len() - 1;
    let r = write_one(sim, k);
    let mut d = sim.dumps.remove(k);
    d.close();
    r
}
