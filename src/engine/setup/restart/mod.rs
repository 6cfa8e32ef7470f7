//! Restart files in LAMMPS's own binary format: `write_restart file` (`*` → step),
//! `restart N file [file2]` / `restart 0` (written during runs, on steps LAMMPS also
//! reneighbors), `read_restart file` (`file.*` → the latest), and the checkpoint written when
//! a run with `restart N` set is stopped by SIGTERM or SIGINT. `format` holds the byte layout;
//! this file moves state between a decoded file and the Sim, as LAMMPS's read_restart does:
//! box, units, atom style, groups, masses, special_bonds, timestep, comm/atom settings, the
//! styles that store coefficients, atoms with their bonds. Fixes, computes, neighbor settings
//! and SPH pair styles are not stored, so a deck re-specifies them (as with LAMMPS).

pub mod fixes;
pub mod format;
pub mod records;
pub mod signal;

use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::NewAtom;
use crate::engine::system::units::Units;
use crate::engine::{illegal, parse_i64, CmdEntry, Newton, Sim};
use crate::input::boundary::CommandCtx;
use format::Restart;

/// The `restart` command's schedule.
#[derive(Debug, Clone, Default)]
pub struct Schedule {
    pub every: u64,
    /// One file (with `*` → step) or two toggled files.
    pub files: Vec<String>,
    pub toggle: usize,
}

impl Schedule {
    /// Whether a restart file is written at `step` of the current run (LAMMPS Output::setup
    /// schedules the first at the next multiple of N after the run's first step).
    fn due(&self, step: u64, firststep: u64) -> bool {
        self.every > 0 && step > firststep && step.is_multiple_of(self.every)
    }
    /// The file the next write goes to.
    fn next_file(&self, step: u64) -> String {
        if self.files.len() == 2 {
            self.files[self.toggle].clone()
        } else {
            star(&self.files[0], step)
        }
    }
}

fn star(file: &str, step: u64) -> String {
    file.replacen('*', &step.to_string(), 1)
}

/// LAMMPS's Neighbor::decide forces a rebuild on steps a restart file is written, so the
/// atoms are inside the box when they are stored.
pub fn reneighbor_due(sim: &Sim) -> bool {
    sim.restart.due(sim.ntimestep, sim.firststep)
}

/// End-of-step output: the scheduled restart file, and the checkpoint after a signal.
pub fn step(sim: &mut Sim) -> CmdResult {
    if sim.restart.due(sim.ntimestep, sim.firststep) {
        let f = sim.restart.next_file(sim.ntimestep);
        write_file(sim, &f)?;
        if sim.restart.files.len() == 2 {
            sim.restart.toggle = 1 - sim.restart.toggle;
        }
    }
    if let Some(sig) = signal::caught() {
        if sim.restart.every > 0 {
            let f = sim.restart.next_file(sim.ntimestep);
            write_file(sim, &f)?;
            for d in &mut sim.dumps {
                d.flush();
            }
            return Err(CmdError::new(format!(
                "caught {sig} at step {}: wrote restart file {f}; continue with read_restart {f}",
                sim.ntimestep
            )));
        }
    }
    Ok(())
}

/// Installs the SIGTERM/SIGINT handlers for a run when `restart N` is set (restored to the
/// default when the run ends).
pub fn signal_guard(sim: &Sim) -> Option<signal::Guard> {
    (sim.restart.every > 0).then(signal::Guard::install)
}

/// Write the current state to `file` (atoms as they are: callers wrap them first).
pub fn write_file(sim: &Sim, file: &str) -> CmdResult {
    let bytes = format::encode(sim)
        .map_err(|e| CmdError::at(format!("Cannot write restart file {file}: {e}"), file))?;
    crate::output::write_file(file, &bytes)
        .map_err(|e| CmdError::at(format!("Cannot write restart file {file}: {e}"), file))
}

fn check_name(file: &str) -> CmdResult {
    if file.contains('%') {
        return Err(CmdError::at(
            "multi-file restart files (% in the name) are not supported by dmp",
            file,
        ));
    }
    if file.ends_with(".mpiio") {
        return Err(CmdError::at(
            "MPI-IO restart files are not supported by dmp",
            file,
        ));
    }
    Ok(())
}

fn cmd_write_restart(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    if !sim.domain.box_exist {
        return Err(CmdError::new(
            "Write_restart command before simulation box is defined",
        ));
    }
    let Some(file) = args.first() else {
        return Err(illegal("write_restart", "expected a file name"));
    };
    check_name(file)?;
    for w in &args[1..] {
        if w != "noinit" {
            return Err(CmdError::at(
                format!("Unknown write_restart keyword: {w}"),
                w,
            ));
        }
    }
    let file = star(file, sim.ntimestep);
    // as LAMMPS: init, then pbc and reset_box before the atoms are written
    sim.atoms.clear_ghosts();
    let dom = sim.domain.clone();
    dom.pbc(&mut sim.atoms)?;
    sim.domain.reset_box(&sim.atoms);
    sim.atoms.map_valid = false;
    sim.print("System init for write_restart ...\n");
    crate::engine::styles::compute::mark_initialized(sim);
    write_file(sim, &file)
}

fn cmd_restart(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    let Some(n) = args.first() else {
        return Err(illegal("restart", "expected N"));
    };
    let every = parse_i64(n)?;
    if every < 0 {
        return Err(CmdError::at("Illegal restart command: N < 0", n));
    }
    if every == 0 {
        if args.len() > 1 {
            return Err(illegal("restart", "restart 0 takes no file"));
        }
        sim.restart = Schedule::default();
        return Ok(());
    }
    let files: Vec<String> = args[1..]
        .iter()
        .take_while(|w| !matches!(w.as_str(), "fileper" | "nfile"))
        .cloned()
        .collect();
    if let Some(w) = args[1..].get(files.len()) {
        return Err(CmdError::at(
            format!("restart {w}: multi-file restarts are not supported by dmp"),
            w,
        ));
    }
    match files.len() {
        1 => {}
        2 if files.iter().any(|f| f.contains('*')) => {
            return Err(CmdError::new(
                "Illegal restart command: wildcard not allowed with two toggled files",
            ))
        }
        2 => {}
        _ => {
            return Err(illegal(
                "restart",
                "expected restart N file or restart N file1 file2",
            ))
        }
    }
    for f in &files {
        check_name(f)?;
    }
    sim.restart = Schedule {
        every: every as u64,
        files,
        toggle: 0,
    };
    Ok(())
}

/// `file.*`: the matching file with the largest step.
fn resolve(pattern: &str) -> CmdResult<String> {
    let Some(p) = pattern.find('*') else {
        return Ok(pattern.to_string());
    };
    let path = std::path::Path::new(pattern);
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let base = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let Some(bp) = base.find('*') else {
        return Err(CmdError::at(
            "Wildcard '*' must be in the file name",
            pattern,
        ));
    };
    let (pre, post) = (&base[..bp], &base[bp + 1..]);
    let _ = p;
    let mut best: Option<(u64, String)> = None;
    let entries = std::fs::read_dir(dir).map_err(|e| {
        CmdError::at(
            format!(
                "Cannot open directory {} for restart files: {e}",
                dir.display()
            ),
            pattern,
        )
    })?;
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        if let Some(mid) = name
            .strip_prefix(pre)
            .and_then(|r| r.strip_suffix(post))
            .filter(|m| !m.is_empty() && m.bytes().all(|b| b.is_ascii_digit()))
        {
            if let Ok(n) = mid.parse::<u64>() {
                if best.as_ref().is_none_or(|(b, _)| n > *b) {
                    best = Some((n, dir.join(&name).to_string_lossy().to_string()));
                }
            }
        }
    }
    best.map(|(_, f)| f).ok_or_else(|| {
        CmdError::at(
            format!("Found no restart file matching pattern {pattern}"),
            pattern,
        )
    })
}

/// Read and decode a restart file; errors name the file.
pub fn load(file: &str) -> CmdResult<Restart> {
    let data = std::fs::read(file)
        .map_err(|e| CmdError::at(format!("Cannot open restart file {file}: {e}"), file))?;
    format::decode(&data)
        .map_err(|e| CmdError::at(format!("Invalid restart file {file}: {e}"), file))
}

fn cmd_read_restart(sim: &mut Sim, args: &[String], _: &mut CommandCtx) -> CmdResult {
    if sim.domain.box_exist {
        return Err(CmdError::new(
            "Cannot read_restart after simulation box is defined",
        ));
    }
    let Some(pat) = args.first() else {
        return Err(illegal("read_restart", "expected a file name"));
    };
    if let Some(w) = args.get(1) {
        return Err(CmdError::at(
            format!("Illegal read_restart keyword {w} (remap is obsolete; dmp takes none)"),
            w,
        ));
    }
    let file = resolve(pat)?;
    check_name(&file)?;
    let r = load(&file)?;
    apply(sim, r).map_err(|e| CmdError::at(format!("{} (restart file {file})", e.msg), &file))
}

/// Install a decoded restart file into a Sim that has no box yet.
pub fn apply(sim: &mut Sim, r: Restart) -> CmdResult {
    let mut out = String::from("Reading restart file ...\n");
    out += &format!(
        "  restart file = {}, LAMMPS = {}\n",
        r.version,
        format::VERSION
    );
    if r.version != format::VERSION {
        out += "WARNING: Restart file version does not match LAMMPS version\n";
    }
    let u = Units::lookup(&r.units)
        .ok_or_else(|| CmdError::new(format!("units {} are not supported by dmp", r.units)))?;
    sim.units = u;
    sim.units_set = true;
    sim.neigh.skin = u.skin;
    sim.neigh.skin_set = false;
    sim.thermo.norm = u.norm;
    sim.domain.dimension = r.dimension as usize;
    for d in 0..3 {
        for s in 0..2 {
            sim.domain.boundary[d][s] =
                format::bound_of(r.boundary[2 * d + s]).map_err(CmdError::new)?;
        }
        sim.domain.minlo[d] = r.minbound[2 * d];
        sim.domain.minhi[d] = r.minbound[2 * d + 1];
    }
    let mut words = vec![r.style.clone()];
    words.extend(r.style_args.iter().cloned());
    crate::engine::setup::settings::set_atom_style(sim, &words)?;
    out += &format!("  restoring atom style {} from restart\n", r.style);
    let ntypes = r.ntypes as usize;
    sim.atoms.set_ntypes(ntypes);
    if let Some(m) = &r.mass {
        for (t, &v) in m.iter().enumerate() {
            sim.atoms.mass[t + 1] = v;
            sim.atoms.mass_set[t + 1] = v > 0.0;
        }
    }
    sim.atoms.nbondtypes = r.nbondtypes.max(0) as usize;
    sim.atoms.extra_bond_per_atom = r.bond_per_atom.max(0) as usize;
    sim.atoms.extra_special_per_atom = ((r.maxspecial.max(1) - 1) / 2) as usize;
    sim.atoms.map_user = r.map_user != 0;
    let lo = [r.boxlo[0], r.boxlo[1], r.boxlo[2]];
    let hi = [r.boxhi[0], r.boxhi[1], r.boxhi[2]];
    if sim.domain.dimension == 2 && (lo[2] >= 0.0 || hi[2] <= 0.0) {
        return Err(CmdError::new("2d restart file box must straddle z = 0"));
    }
    sim.domain
        .set_initial_box(lo, hi, false)
        .map_err(CmdError::new)?;
    crate::engine::setup::settings::box_created(sim)?;
    let g = |v: f64| crate::format::fmt_g(v, 8);
    out += &format!(
        "  orthogonal box = ({} {} {}) to ({} {} {})\n  1 by 1 by 1 MPI processor grid\n",
        g(lo[0]),
        g(lo[1]),
        g(lo[2]),
        g(hi[0]),
        g(hi[1]),
        g(hi[2])
    );
    sim.newton_pair = if r.newton[0] != 0 {
        Newton::On
    } else {
        Newton::Off
    };
    sim.newton_bond = if r.newton[1] != 0 {
        Newton::On
    } else {
        Newton::Off
    };
    sim.special_lj = [1.0, r.special_lj[0], r.special_lj[1], r.special_lj[2]];
    sim.special_coul = [1.0, r.special_coul[0], r.special_coul[1], r.special_coul[2]];
    sim.dt = r.dt;
    sim.dt_set = true;
    sim.ntimestep = r.ntimestep.max(0) as u64;
    sim.atimestep = r.atimestep.max(0) as u64;
    sim.atime = r.atime;
    sim.sort_every = r.sortfreq.max(0) as u64;
    sim.sort_binsize = r.sortbin;
    sim.comm_cutoff = r.comm_cutoff;
    sim.comm_vel = r.comm_vel != 0;
    if let Some((name, style)) = r.pair {
        match style {
            Some(p) => {
                out += &format!("  restoring pair style {name} from restart\n");
                sim.pair = Some(p);
            }
            None => out += &format!("  pair style {name} stores no restart info\n"),
        }
    }
    if let Some(b) = r.bond {
        out += &format!("  restoring bond style {} from restart\n", b.name());
        sim.bond = Some(b);
    }
    sim.groups.names = r.groups;
    if sim.groups.names[0].as_deref() != Some("all") {
        return Err(CmdError::new("group slot 0 is not 'all'"));
    }
    let bonds = sim.atoms.style.bonds;
    let mut stored = crate::engine::styles::fix::restart_state::Stored {
        global: r
            .fix_global
            .into_iter()
            .map(|(id, style, v)| (id, style, v, false))
            .collect(),
        peratom: r
            .fix_peratom
            .into_iter()
            .map(|(id, style)| (id, style, false))
            .collect(),
        extra: Default::default(),
    };
    for a in r.atoms {
        if a.typ < 1 || a.typ as usize > ntypes {
            return Err(CmdError::new(format!(
                "atom {} has invalid type {}",
                a.tag, a.typ
            )));
        }
        if a.tag <= 0 {
            return Err(CmdError::new(format!("invalid atom ID {}", a.tag)));
        }
        for b in &a.bonds {
            if b.btype == 0 || b.btype.unsigned_abs() as usize > sim.atoms.nbondtypes {
                return Err(CmdError::new(format!(
                    "atom {} has a bond of invalid type {}",
                    a.tag, b.btype
                )));
            }
        }
        sim.atoms.push(NewAtom {
            tag: a.tag,
            typ: a.typ as usize,
            x: a.x,
            image: a.image,
            v: a.v,
            rho: a.rho,
            esph: a.esph,
            cv: a.cv,
            molecule: a.molecule,
        });
        let i = sim.atoms.nlocal - 1;
        sim.atoms.mask[i] = a.mask | 1;
        if !stored.peratom.is_empty() {
            stored.extra.insert(a.tag, a.extra);
        }
        sim.atoms.vest[i] = a.vest;
        if bonds {
            sim.atoms.bonds[i] = a.bonds;
        }
    }
    sim.natoms = sim.atoms.nlocal;
    if !stored.global.is_empty() || !stored.peratom.is_empty() {
        sim.fix_restart = Some(stored);
    }
    out += &format!("  {} atoms\n", sim.atoms.nlocal);
    if bonds {
        out += &format!("  {} bonds\n", sim.atoms.nbonds());
    }
    sim.print(&out);
    if sim.atoms.style.molecular && sim.atoms.nbonds() > 0 {
        crate::engine::styles::bond::rebuild_special(sim)?;
    }
    sim.print("  read_restart CPU = 0.000 seconds\n");
    sim.atoms_changed();
    Ok(())
}

/// `dmp restart2data in out` (lmp -restart2data): the restart file as a data file.
pub fn restart2data(input: &str, output: &str) -> CmdResult<String> {
    let mut sim = Sim::new();
    let r = load(input)?;
    apply(&mut sim, r)?;
    let text = crate::engine::setup::write_data::write_data_string(&sim, false);
    // the output named on the command line (not by a deck): outside the write sandbox
    std::fs::write(output, text)
        .map_err(|e| CmdError::at(format!("Cannot open data file {output}: {e}"), output))?;
    Ok(std::mem::take(&mut sim.pending_out))
}

pub static COMMANDS: &[CmdEntry] = &[
    CmdEntry {
        name: "write_restart",
        run: cmd_write_restart,
        doc: "write_restart file (* → step) in LAMMPS 22 Jul 2025's binary format",
    },
    CmdEntry {
        name: "read_restart",
        run: cmd_read_restart,
        doc: "read_restart file (file.* → the latest) written by dmp or lmp",
    },
    CmdEntry {
        name: "restart",
        run: cmd_restart,
        doc: "restart N file | restart N file1 file2 | restart 0 (also the SIGTERM/SIGINT checkpoint)",
    },
];
