//! Global settings commands: units, dimension, boundary, atom_style, timestep, mass,
//! neighbor/neigh_modify, comm/atom/processor settings, pair_style/pair_coeff, reset_timestep.

use crate::api::{CmdError, CmdResult};
use crate::engine::styles::pair;
use crate::engine::{
    illegal, parse_bool, parse_f64, parse_i64, parse_int, parse_usize, CmdEntry, Sim,
};
use crate::input::boundary::CommandCtx;

pub static ATOM_STYLES: &[(&str, &str)] = &[
    ("sph", "SPH particles: rho, esph, cv, vest (per-type mass)"),
    ("meso", "old USER-SPH name of atom_style sph"),
    ("atomic", "point particles"),
    ("bond", "molecular: molecule ID and bonds"),
    (
        "molecular",
        "molecule ID, bonds (angles etc. not used by dmp)",
    ),
    ("hybrid", "union of sub-styles, e.g. hybrid sph bond"),
];

fn cmd_units(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    if args.len() != 1 {
        return Err(illegal("units", "expected one unit style"));
    }
    if sim.domain.box_exist {
        return Err(CmdError::new(
            "Units command after simulation box is defined",
        ));
    }
    let u = crate::engine::system::units::Units::lookup(&args[0]).ok_or_else(|| {
        CmdError::at(
            format!("Illegal units command: unknown style {}", args[0]),
            &args[0],
        )
        .hint("dmp supports lj, si, cgs, micro, nano, metal, real")
    })?;
    sim.units = u;
    sim.units_set = true;
    sim.dt = u.dt;
    sim.dt_set = false;
    sim.neigh.skin = u.skin;
    sim.neigh.skin_set = false;
    sim.thermo.norm = u.norm;
    Ok(())
}

fn cmd_dimension(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    if args.len() != 1 {
        return Err(illegal("dimension", "expected 2 or 3"));
    }
    if sim.domain.box_exist {
        return Err(CmdError::new(
            "Dimension command after simulation box is defined",
        ));
    }
    sim.domain.dimension = match args[0].as_str() {
        "2" => 2,
        "3" => 3,
        w => return Err(CmdError::at(format!("Illegal dimension command: {w}"), w)),
    };
    sim.domain.dimension_cmd = sim.domain.dimension;
    Ok(())
}

fn cmd_boundary(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    if sim.domain.box_exist {
        return Err(CmdError::new(
            "Boundary command after simulation box is defined",
        ));
    }
    sim.domain.set_boundary(args).map_err(CmdError::new)
}

/// Set the atom style flags from `atom_style` words.
pub fn set_atom_style(sim: &mut Sim, args: &[String]) -> CmdResult {
    if args.is_empty() {
        return Err(illegal("atom_style", "expected a style"));
    }
    if sim.domain.box_exist {
        return Err(CmdError::new(
            "Atom_style command after simulation box is defined",
        ));
    }
    let subs: Vec<String> = if args[0] == "hybrid" {
        if args.len() < 2 {
            return Err(illegal("atom_style", "hybrid needs sub-styles"));
        }
        args[1..].to_vec()
    } else {
        if args.len() > 1 {
            return Err(CmdError::at(
                format!("Illegal atom_style {} command: extra argument", args[0]),
                &args[1],
            ));
        }
        vec![args[0].clone()]
    };
    for s in args.iter().filter(|s| *s == "meso") {
        sim.print(&crate::engine::styles::legacy_warning(
            &format!("atom_style {s}"),
            "sph",
        ));
    }
    let mut fl = crate::engine::system::atoms::StyleFlags {
        name: if args[0] == "hybrid" {
            "hybrid".into()
        } else {
            canonical_atom_style(&args[0]).into()
        },
        ..Default::default()
    };
    for s in &subs {
        match canonical_atom_style(s) {
            "sph" => fl.sph = true,
            "atomic" => {}
            "bond" | "molecular" | "angle" | "full" => {
                fl.molecular = true;
                fl.bonds = true;
            }
            other => {
                let known = ["sph", "atomic", "bond", "molecular", "hybrid"];
                let mut e =
                    crate::input::unsupported::unsupported_style("atom_style", other, known);
                // the word as written (an old alias points at its own place in the line)
                e.word = Some(s.clone());
                return Err(e);
            }
        }
        fl.substyles.push(canonical_atom_style(s).to_string());
    }
    sim.atoms.style = fl;
    sim.atom_style_set = true;
    Ok(())
}

pub fn canonical_atom_style(s: &str) -> &str {
    if s == "meso" {
        "sph"
    } else {
        s
    }
}

fn cmd_atom_style(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    set_atom_style(sim, args)
}

fn cmd_timestep(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    if args.len() != 1 {
        return Err(illegal("timestep", "expected one value"));
    }
    let dt = parse_f64(&args[0])?;
    // time accumulated so far stays; later steps use the new dt (Update::update_time)
    sim.atime = sim.time();
    sim.atimestep = sim.ntimestep;
    let old = sim.dt;
    sim.dt = dt;
    // as Input::timestep: fixes hear of the change only once a run has initialised them
    // (fix move forbids it then)
    if !sim.first_run {
        for k in 0..sim.fixes.len() {
            if let Some(Err(e)) = sim.with_fix(k, |f, s| f.reset_dt(s)) {
                sim.dt = old;
                return Err(e);
            }
        }
    }
    sim.dt_set = true;
    Ok(())
}

fn cmd_reset_timestep(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    if args.is_empty() {
        return Err(illegal("reset_timestep", "expected a step"));
    }
    let n = parse_i64(&args[0])?;
    if n < 0 {
        return Err(CmdError::at("Timestep must be >= 0", &args[0]));
    }
    let mut i = 1;
    let mut time = None;
    while i < args.len() {
        if args[i] == "time" && i + 1 < args.len() {
            time = Some(parse_f64(&args[i + 1])?);
            i += 2;
        } else {
            return Err(CmdError::at(
                format!("Illegal reset_timestep keyword {}", args[i]),
                &args[i],
            ));
        }
    }
    // as lmp 22 Jul 2025 (measured): forwards the elapsed time goes on as if the steps were
    // run (Update::update_time at the new step), backwards it starts again from 0
    let n = n as u64;
    if n >= sim.ntimestep {
        sim.atime += (n - sim.atimestep) as f64 * sim.dt;
    } else {
        sim.atime = 0.0;
    }
    sim.ntimestep = n;
    sim.atimestep = n;
    if let Some(t) = time {
        sim.atime = t;
    }
    for d in &mut sim.dumps {
        d.reset_timestep();
    }
    Ok(())
}

fn cmd_mass(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    if args.len() != 2 {
        return Err(illegal("mass", "expected: mass I value"));
    }
    sim.require_box("Mass")?;
    let (lo, hi) = pair::api::bounds(&args[0], sim.atoms.ntypes)?;
    let m = parse_f64(&args[1])?;
    if m <= 0.0 {
        return Err(CmdError::at("Invalid mass value", &args[1]));
    }
    for t in lo..=hi {
        sim.atoms.mass[t] = m;
        sim.atoms.mass_set[t] = true;
    }
    Ok(())
}

fn cmd_neighbor(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    if args.len() != 2 {
        return Err(illegal("neighbor", "expected: neighbor skin bin|nsq|multi"));
    }
    let skin = parse_f64(&args[0])?;
    if skin < 0.0 {
        return Err(CmdError::at("Invalid neighbor command: skin < 0", &args[0]));
    }
    match args[1].as_str() {
        "bin" | "nsq" | "multi" | "multi/old" => {}
        w => return Err(CmdError::at(format!("Unknown neighbor style {w}"), w)),
    }
    sim.neigh.skin = skin;
    sim.neigh.skin_set = true;
    Ok(())
}

fn cmd_neigh_modify(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    let mut i = 0;
    let need = |i: usize, n: usize| -> CmdResult {
        if i + n > args.len() {
            Err(illegal(
                "neigh_modify",
                &format!("missing value after {}", args[i]),
            ))
        } else {
            Ok(())
        }
    };
    while i < args.len() {
        let k = args[i].as_str();
        match k {
            "every" => {
                need(i, 2)?;
                let n = parse_int(&args[i + 1])?;
                if n <= 0 {
                    return Err(CmdError::at(
                        format!("Invalid neigh_modify every argument: {n}"),
                        &args[i + 1],
                    ));
                }
                sim.neigh.every = n as u64;
                i += 2;
            }
            "delay" => {
                need(i, 2)?;
                let n = parse_int(&args[i + 1])?;
                if n < 0 {
                    return Err(CmdError::at(
                        format!("Invalid neigh_modify delay argument: {n}"),
                        &args[i + 1],
                    ));
                }
                sim.neigh.delay = n as u64;
                i += 2;
            }
            "check" => {
                need(i, 2)?;
                sim.neigh.check = parse_bool(&args[i + 1])?;
                i += 2;
            }
            "once" => {
                need(i, 2)?;
                sim.neigh.once = parse_bool(&args[i + 1])?;
                i += 2;
            }
            "one" | "page" => {
                need(i, 2)?;
                let n = parse_int(&args[i + 1])?;
                // LAMMPS takes any integer and crashes on a row size of zero or less
                if n <= 0 {
                    return Err(CmdError::at(
                        format!("Illegal neigh_modify {k} value: {n} (must be positive)"),
                        &args[i + 1],
                    ));
                }
                if k == "one" {
                    sim.neigh.one = n;
                } else {
                    sim.neigh.page = n;
                }
                i += 2;
            }
            "cluster" => {
                need(i, 2)?;
                i += 2;
            }
            "binsize" => {
                need(i, 2)?;
                sim.neigh.binsize_user = parse_f64(&args[i + 1])?;
                i += 2;
            }
            "include" => {
                need(i, 2)?;
                sim.note_once(
                    "neigh_include",
                    "neigh_modify include is accepted and ignored (all atoms are listed)",
                );
                i += 2;
            }
            "exclude" => {
                need(i, 2)?;
                match args[i + 1].as_str() {
                    "type" => {
                        need(i, 4)?;
                        let a = parse_usize(&args[i + 2])?;
                        let b = parse_usize(&args[i + 3])?;
                        sim.neigh.exclude_types.push((a, b));
                        i += 4;
                    }
                    "group" => {
                        need(i, 4)?;
                        let a = sim.find_group(&args[i + 2])?;
                        let b = sim.find_group(&args[i + 3])?;
                        sim.neigh.exclude_groups.push((a, b));
                        i += 4;
                    }
                    "molecule/intra" | "molecule" => {
                        need(i, 3)?;
                        let a = sim.find_group(&args[i + 2])?;
                        sim.neigh.exclude_mol_intra.push(a);
                        i += 3;
                    }
                    "molecule/inter" => {
                        need(i, 3)?;
                        let a = sim.find_group(&args[i + 2])?;
                        sim.neigh.exclude_mol_inter.push(a);
                        i += 3;
                    }
                    "none" => {
                        sim.neigh.exclude_types.clear();
                        sim.neigh.exclude_groups.clear();
                        sim.neigh.exclude_mol_intra.clear();
                        sim.neigh.exclude_mol_inter.clear();
                        i += 2;
                    }
                    w => {
                        return Err(CmdError::at(
                            format!("Illegal neigh_modify exclude style {w}"),
                            w,
                        ))
                    }
                }
            }
            _ => return Err(CmdError::at(format!("Illegal neigh_modify keyword {k}"), k)),
        }
    }
    Ok(())
}

fn cmd_comm_modify(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "vel" if i + 1 < args.len() => {
                sim.comm_vel = parse_bool(&args[i + 1])?;
                i += 2;
            }
            "cutoff" if i + 1 < args.len() => {
                sim.comm_cutoff = parse_f64(&args[i + 1])?;
                i += 2;
            }
            "mode" | "group" | "cutoff/multi" | "reduce/multi" if i + 1 < args.len() => i += 2,
            w => return Err(CmdError::at(format!("Illegal comm_modify keyword {w}"), w)),
        }
    }
    Ok(())
}

fn cmd_atom_modify(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "map" if i + 1 < args.len() => {
                if sim.domain.box_exist {
                    return Err(CmdError::new(
                        "Atom_modify map command after simulation box is defined",
                    ));
                }
                match args[i + 1].as_str() {
                    "array" | "hash" | "yes" => sim.atoms.map_user = true,
                    w => {
                        return Err(CmdError::at(
                            format!("Illegal atom_modify map value {w}"),
                            w,
                        ))
                    }
                }
                i += 2;
            }
            "sort" if i + 2 < args.len() => {
                let every = parse_int(&args[i + 1])?;
                if every < 0 {
                    return Err(CmdError::at(
                        format!("Illegal atom_modify sort frequency {every}"),
                        &args[i + 1],
                    ));
                }
                let bin = parse_f64(&args[i + 2])?;
                if bin < 0.0 {
                    return Err(CmdError::at(
                        format!("Illegal atom_modify sort bin size {}", args[i + 2]),
                        &args[i + 2],
                    ));
                }
                sim.sort_every = every as u64;
                sim.sort_binsize = bin;
                i += 3;
            }
            "first" if i + 1 < args.len() => {
                sim.find_group(&args[i + 1])?;
                i += 2;
            }
            "id" if i + 1 < args.len() => {
                parse_bool(&args[i + 1])?;
                i += 2;
            }
            w => return Err(CmdError::at(format!("Illegal atom_modify keyword {w}"), w)),
        }
    }
    Ok(())
}

fn cmd_newton(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    if args.is_empty() || args.len() > 2 {
        return Err(illegal("newton", "expected on|off [on|off]"));
    }
    let p = parse_bool(&args[0])?;
    let b = if args.len() == 2 {
        parse_bool(&args[1])?
    } else {
        p
    };
    let nv = |x| {
        if x {
            crate::engine::Newton::On
        } else {
            crate::engine::Newton::Off
        }
    };
    sim.newton_pair = nv(p);
    sim.newton_bond = nv(b);
    Ok(())
}

fn cmd_accept_parallel(sim: &mut Sim, name: &str) {
    sim.note_once(
        name,
        &format!("'{name}' is accepted with its one-process meaning (dmp runs one process; use `dmp run --engine lammps --np N` for MPI)"),
    );
}

fn cmd_processors(sim: &mut Sim, _: &[String], _: &mut CommandCtx) -> CmdResult {
    cmd_accept_parallel(sim, "processors");
    Ok(())
}
fn cmd_comm_style(sim: &mut Sim, _: &[String], _: &mut CommandCtx) -> CmdResult {
    cmd_accept_parallel(sim, "comm_style");
    Ok(())
}
fn cmd_balance(sim: &mut Sim, _: &[String], _: &mut CommandCtx) -> CmdResult {
    cmd_accept_parallel(sim, "balance");
    Ok(())
}
fn cmd_package(sim: &mut Sim, _: &[String], _: &mut CommandCtx) -> CmdResult {
    cmd_accept_parallel(sim, "package");
    Ok(())
}
fn cmd_suffix(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    set_suffix(sim, args)
}

/// `suffix off|on|opt|...` and `-sf opt` (LAMMPS's suffix convention): styles created while a
/// suffix is on run their accelerated variant when they have one, the base style otherwise.
/// dmp has one accelerated variant, `opt` (the gather engine); other LAMMPS suffixes are
/// accepted and run the base styles, as LAMMPS does for a style without that variant.
pub fn set_suffix(sim: &mut Sim, args: &[String]) -> CmdResult {
    let Some(w) = args.first() else {
        return Err(illegal("suffix", "expected off, on or a suffix name"));
    };
    if args.len() > 1 && w != "hybrid" {
        return Err(CmdError::at("Illegal suffix command", args[1].as_str()));
    }
    match w.as_str() {
        "off" => sim.suffix_on = false,
        "on" => {
            if sim.suffix.is_none() {
                return Err(CmdError::new("May only enable suffixes after defining one"));
            }
            sim.suffix_on = true;
        }
        "opt" => {
            sim.suffix = Some("opt".into());
            sim.suffix_on = true;
        }
        "gpu" => {
            return Err(
                CmdError::at("suffix gpu: this dmp build has no GPU engine", w.as_str()).hint(
                    "use -sf opt (the CPU gather engine that the GPU engine is built to match)",
                ),
            );
        }
        "omp" | "intel" | "kk" | "hybrid" => {
            sim.suffix = Some(w.clone());
            sim.suffix_on = true;
            sim.note_once(
                "suffix",
                &format!("suffix {w}: dmp has no '{w}' styles; the styles run their base (exact) loops; -sf opt is dmp's fast engine"),
            );
        }
        _ => {
            return Err(CmdError::at(format!("Unknown suffix {w}"), w.as_str())
                .hint("dmp knows 'opt' (and accepts omp, intel, kk as base styles)"));
        }
    }
    Ok(())
}

/// Whether styles created now run their opt loops.
pub fn opt_on(sim: &Sim) -> bool {
    sim.suffix_on && sim.suffix.as_deref() == Some("opt")
}

fn cmd_pair_style(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    if args.is_empty() {
        return Err(illegal("pair_style", "expected a style"));
    }
    if args[0] == "none" {
        sim.pair = None;
        sim.pair_before_box = None;
        return Ok(());
    }
    sim.pair_before_box = (!sim.domain.box_exist).then(|| args.to_vec());
    // re-issuing the same style keeps coefficients (LAMMPS calls settings again)
    if let Some(p) = sim.pair.as_mut() {
        if p.name() == args[0] && !args[0].starts_with("hybrid") {
            return p.settings(&args[1..], sim.atoms.ntypes);
        }
    }
    make_pair(sim, args)
}

fn make_pair(sim: &mut Sim, args: &[String]) -> CmdResult {
    let n = sim.atoms.ntypes as u64 + 1;
    // the per-type-pair tables: cut, cutsq, coef, ih, set flags and the flat copy
    crate::engine::system::memory::alloc_guard(
        n.saturating_mul(n),
        80,
        "pair_style: per-type-pair tables",
    )?;
    let mut p = pair::create(&args[0])?;
    p.settings(&args[1..], sim.atoms.ntypes)?;
    if opt_on(sim) {
        p.set_opt(true);
    }
    sim.vatom.opt_held = false;
    sim.pair = Some(p);
    Ok(())
}

/// The box now exists (create_box, read_data): a pair style defined before it is made again
/// with the box's type count, as LAMMPS sizes a style's tables at the first pair_coeff.
pub fn box_created(sim: &mut Sim) -> CmdResult {
    match sim.pair_before_box.take() {
        Some(args) if sim.pair.is_some() => make_pair(sim, &args),
        _ => Ok(()),
    }
}

fn cmd_pair_coeff(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    sim.require_box("Pair_coeff")?;
    let Some(p) = sim.pair.as_mut() else {
        return Err(CmdError::new("Pair_coeff command without a pair style"));
    };
    if args.len() < 2 {
        return Err(illegal("pair_coeff", "expected: pair_coeff I J args"));
    }
    let n = sim.atoms.ntypes;
    let (mut a, mut b) = (args[0].clone(), args[1].clone());
    // LAMMPS swaps numeric I > J so the style always sees I <= J
    if let (Ok(i), Ok(j)) = (a.parse::<usize>(), b.parse::<usize>()) {
        if i > j {
            std::mem::swap(&mut a, &mut b);
        }
    }
    p.coeff(pair::api::TypePairs::parse(&a, &b, n)?, &args[2..])
}

fn cmd_pair_modify(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    let Some(p) = sim.pair.as_mut() else {
        return Err(CmdError::new(
            "Pair_modify command before pair_style is defined",
        ));
    };
    p.modify_params(args)
}

pub static COMMANDS: &[CmdEntry] = &[
    CmdEntry {
        name: "units",
        run: cmd_units,
        doc: "unit style: lj (default), si, cgs, micro, nano, metal, real",
    },
    CmdEntry {
        name: "dimension",
        run: cmd_dimension,
        doc: "2 or 3 (default 3)",
    },
    CmdEntry {
        name: "boundary",
        run: cmd_boundary,
        doc: "p f s m per box side",
    },
    CmdEntry {
        name: "atom_style",
        run: cmd_atom_style,
        doc: "sph, bond, hybrid sph bond, atomic (meso accepted)",
    },
    CmdEntry {
        name: "timestep",
        run: cmd_timestep,
        doc: "set the timestep size",
    },
    CmdEntry {
        name: "reset_timestep",
        run: cmd_reset_timestep,
        doc: "set the current step number",
    },
    CmdEntry {
        name: "mass",
        run: cmd_mass,
        doc: "per-type mass: mass I value (ranges allowed)",
    },
    CmdEntry {
        name: "neighbor",
        run: cmd_neighbor,
        doc: "neighbor skin and style",
    },
    CmdEntry {
        name: "neigh_modify",
        run: cmd_neigh_modify,
        doc: "every, delay, check, once, exclude ...",
    },
    CmdEntry {
        name: "comm_modify",
        run: cmd_comm_modify,
        doc: "vel yes / cutoff (ghosts always carry vest, rho, esph)",
    },
    CmdEntry {
        name: "atom_modify",
        run: cmd_atom_modify,
        doc: "map array|hash, sort Nfreq binsize, first",
    },
    CmdEntry {
        name: "newton",
        run: cmd_newton,
        doc: "newton on|off (accepted; results equal up to round-off)",
    },
    CmdEntry {
        name: "processors",
        run: cmd_processors,
        doc: "accepted: one process",
    },
    CmdEntry {
        name: "comm_style",
        run: cmd_comm_style,
        doc: "accepted: one process",
    },
    CmdEntry {
        name: "balance",
        run: cmd_balance,
        doc: "accepted: one process",
    },
    CmdEntry {
        name: "package",
        run: cmd_package,
        doc: "accepted: dmp uses its own threads",
    },
    CmdEntry {
        name: "suffix",
        run: cmd_suffix,
        doc: "accepted: dmp uses its own kernels",
    },
    CmdEntry {
        name: "pair_style",
        run: cmd_pair_style,
        doc: "choose the pair style (see the pair_style list)",
    },
    CmdEntry {
        name: "pair_coeff",
        run: cmd_pair_coeff,
        doc: "pair coefficients with * and i*j ranges",
    },
    CmdEntry {
        name: "pair_modify",
        run: cmd_pair_modify,
        doc: "accepted (mix, shift ...)",
    },
];
