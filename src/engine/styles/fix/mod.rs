//! Fix styles: registry (name → constructor) and the `fix`, `unfix`, `fix_modify` commands.

pub mod adapt;
pub mod addforce;
pub mod api;
pub mod atom_input;
pub mod ave_atom;
pub mod ave_chunk;
pub mod ave_time;
pub mod ave_time_vec;
pub mod aveforce;
pub mod bond_break;
pub mod common;
pub mod dt_reset;
pub mod enforce2d;
pub mod gravity;
pub mod integrate;
pub mod langevin;
pub mod momentum;
pub mod move_;
pub mod print;
pub mod restart_state;
pub mod rigid;
pub mod setforce;
pub mod spring_self;
pub mod store_state;
pub mod thermostat;
pub mod viscous;
pub mod wall;
pub mod wall_reflect;
pub mod wall_region;

use crate::api::{CmdError, CmdResult};
use crate::engine::{CmdEntry, Sim};
use crate::input::boundary::CommandCtx;
use api::Fix;

/// One fix style: deck name, one-line doc, constructor (sim, id, group name, args after style).
#[allow(clippy::type_complexity)]
pub struct FixEntry {
    pub name: &'static str,
    pub doc: &'static str,
    pub create: fn(&mut Sim, &str, &str, &[String]) -> CmdResult<Box<dyn Fix>>,
}

pub fn registry() -> &'static [FixEntry] {
    REGISTRY
}

static REGISTRY: &[FixEntry] = &[
    FixEntry {
        name: "sph",
        doc: "integrate SPH particles: x, v, vest, rho and esph (velocity Verlet)",
        create: integrate::create_sph,
    },
    FixEntry {
        name: "sph/stationary",
        doc: "integrate only rho and esph of SPH particles that do not move (walls)",
        create: integrate::create_sph_stationary,
    },
    FixEntry {
        name: "nve",
        doc: "constant NVE velocity-Verlet integration of x and v",
        create: integrate::create_nve,
    },
    FixEntry {
        name: "bond/break",
        doc: "break bonds of one type stretched beyond Rmax every N steps",
        create: bond_break::create,
    },
    FixEntry {
        name: "gravity",
        doc: "add m·g to group atoms: gravity mag vector x y z | chute angle | spherical phi theta",
        create: gravity::create,
    },
    FixEntry {
        name: "setforce",
        doc: "set force components (constant, variable or NULL): setforce fx fy fz [region R]",
        create: setforce::create,
    },
    FixEntry {
        name: "addforce",
        doc: "add a force: addforce fx fy fz [every N] [region R] [energy v_E]",
        create: addforce::create,
    },
    FixEntry {
        name: "aveforce",
        doc: "replace forces by the group average plus a value: aveforce fx fy fz [region R]",
        create: aveforce::create,
    },
    FixEntry {
        name: "enforce2d",
        doc: "zero z velocity and force (2d simulations)",
        create: enforce2d::create,
    },
    FixEntry {
        name: "viscous",
        doc: "damping force f -= gamma·v: viscous gamma [scale type ratio]",
        create: viscous::create,
    },
    FixEntry {
        name: "momentum",
        doc: "zero linear/angular momentum every N steps: momentum N [linear x y z] [angular] [rescale]",
        create: momentum::create,
    },
    FixEntry {
        name: "spring/self",
        doc: "tether atoms to their initial positions: spring/self K [xyz|xy|xz|yz|x|y|z]",
        create: spring_self::create,
    },
    FixEntry {
        name: "store/state",
        doc: "store per-atom attributes: store/state N attr... [com yes] (N = 0: once)",
        create: store_state::create,
    },
    FixEntry {
        name: "print",
        doc: "print text with variables every N steps: print N \"text\" [file f|append f] [screen yes|no] [title t]",
        create: print::create,
    },
    FixEntry {
        name: "ave/time",
        doc: "time-average global values: ave/time Nevery Nrepeat Nfreq values... (c_ID c_ID[i] c_ID[*] f_ID... v_name) [mode scalar|vector] [file f] [ave one|running|window M] [off N] [start S] [format F] [title1-3]",
        create: ave_time_vec::create,
    },
    FixEntry {
        name: "ave/chunk",
        doc: "chunk-average per-atom values: ave/chunk Nevery Nrepeat Nfreq chunkID values... [norm all|sample|none] [ave one|running|window M] [file f] [overwrite] [format f] [title1/2/3 t] [adof N] [cdof N]",
        create: ave_chunk::create,
    },
    FixEntry {
        name: "ave/atom",
        doc: "time-average per-atom values: ave/atom Nevery Nrepeat Nfreq values...",
        create: ave_atom::create,
    },
    FixEntry {
        name: "dt/reset",
        doc: "adapt the timestep: dt/reset N tmin tmax xmax [units box|lattice] [emax E]",
        create: dt_reset::create,
    },
    FixEntry {
        name: "move",
        doc: "prescribed motion: move linear|wiggle|rotate|variable ... [units box|lattice] (vest stays 0)",
        create: move_::create,
    },
    FixEntry {
        name: "rigid",
        doc: "rigid bodies: rigid single|molecule|group N g1 ... [force M x y z] [torque M x y z] (vest stays 0)",
        create: rigid::create,
    },
    FixEntry {
        name: "wall/reflect",
        doc: "reflecting walls: wall/reflect face EDGE|coord|v_name ... [units lattice|box]",
        create: wall_reflect::create,
    },
    FixEntry {
        name: "wall/harmonic",
        doc: "harmonic walls: wall/harmonic face coord eps sigma cutoff ... [units lattice|box] [pbc yes|no]",
        create: wall::create_harmonic,
    },
    FixEntry {
        name: "wall/lj93",
        doc: "9-3 Lennard-Jones walls: wall/lj93 face coord eps sigma cutoff ... [units lattice|box] [pbc yes|no]",
        create: wall::create_lj93,
    },
    FixEntry {
        name: "wall/lj126",
        doc: "12-6 Lennard-Jones walls: wall/lj126 face coord eps sigma cutoff ... [units lattice|box] [pbc yes|no]",
        create: wall::create_lj126,
    },
    FixEntry {
        name: "wall/region",
        doc: "a region's surface as a wall: wall/region regionID harmonic|lj93|lj126|lj1043 eps sigma cutoff, or morse D0 alpha r0 cutoff",
        create: wall_region::create,
    },
    FixEntry {
        name: "temp/rescale",
        doc: "rescale velocities every N steps: temp/rescale N Tstart Tstop window fraction",
        create: thermostat::create_rescale,
    },
    FixEntry {
        name: "temp/berendsen",
        doc: "Berendsen thermostat: temp/berendsen Tstart Tstop Tdamp",
        create: thermostat::create_berendsen,
    },
    FixEntry {
        name: "adapt",
        doc: "change pair/bond coefficients by a variable: adapt N pair STYLE PARAM I J v_name | bond STYLE PARAM T v_name ... [reset yes|no] [scale yes|no]",
        create: adapt::create,
    },
    FixEntry {
        name: "langevin",
        doc: "Langevin thermostat: langevin Tstart Tstop damp seed [scale t r] [zero yes] [tally yes]",
        create: langevin::create,
    },
];

/// Old USER-SPH fix names accepted as aliases (with a warning), for `dmp styles` and `dmp check`.
pub const ALIASES: &[(&str, &str)] = &[
    ("meso", "old USER-SPH name of sph (accepted with a warning)"),
    (
        "meso/stationary",
        "old USER-SPH name of sph/stationary (accepted with a warning)",
    ),
];

/// Old USER-SPH names accepted as aliases.
pub fn canonical(style: &str) -> &str {
    match style {
        "meso" => "sph",
        "meso/stationary" => "sph/stationary",
        s => s,
    }
}

/// `f_ID[i][j]` of a fix's global array (1-based), for formulas and thermo.
pub fn fix_array(sim: &mut Sim, id: &str, i: usize, j: usize, who: &str) -> CmdResult<f64> {
    let k = sim
        .find_fix(id)
        .ok_or_else(|| CmdError::at(format!("Invalid fix ID '{id}' in {who}"), id))?;
    let cols = sim.fixes[k].as_ref().map_or(0, |f| f.array_cols());
    super::check_array_ref("fix", id, who, cols, (i, j))?;
    sim.with_fix(k, |f, s| f.array(s, i, j))
        .flatten()
        .ok_or_else(|| CmdError::at(format!("{who} fix array is accessed out-of-range"), id))
}

fn cmd_fix(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if args.len() < 3 {
        return Err(crate::engine::illegal(
            "fix",
            "expected: fix ID group style args",
        ));
    }
    // lmp (Modify::add_fix): no fix before the box, checked before the ID and the style
    if !sim.domain.box_exist {
        return Err(CmdError::at(
            format!("Fix {} command before simulation box is defined", args[2]),
            &args[2],
        ));
    }
    let (id, group, style) = (&args[0], &args[1], canonical(&args[2]));
    if style != args[2] {
        sim.print(&super::legacy_warning(&format!("fix {}", args[2]), style));
    }
    // lmp checks the ID first (Fix::Fix), before the group and the style
    if !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(CmdError::at(
            "Fix ID must be alphanumeric or underscore characters",
            id,
        ));
    }
    sim.find_group(group)?;
    // LAMMPS has thermo_temp, thermo_press and thermo_pe from the start: a fix may name them
    crate::engine::styles::compute::ensure_thermo_computes(sim);
    let Some(entry) = REGISTRY.iter().find(|e| e.name == style) else {
        return Err(crate::input::unsupported::unsupported_style(
            "fix",
            style,
            REGISTRY.iter().map(|e| e.name),
        ));
    };
    let mut fix = (entry.create)(sim, id, group, &args[3..])?;
    restart_state::restore(sim, fix.as_mut());
    match sim.find_fix(id) {
        Some(k) => {
            let old = sim.fixes[k]
                .as_ref()
                .map(|f| f.style().to_string())
                .unwrap_or_default();
            if old != fix.style() {
                return Err(CmdError::at(
                    format!("Replacing a fix, but new style != old style ({old})"),
                    id,
                ));
            }
            sim.fixes[k] = Some(fix);
        }
        None => sim.fixes.push(Some(fix)),
    }
    Ok(())
}

fn cmd_unfix(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if args.len() != 1 {
        return Err(crate::engine::illegal("unfix", "expected: unfix ID"));
    }
    match sim.find_fix(&args[0]) {
        Some(k) => {
            sim.fixes.remove(k);
            Ok(())
        }
        None => Err(CmdError::at(
            format!("Could not find fix ID {} to delete", args[0]),
            &args[0],
        )),
    }
}

fn cmd_fix_modify(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if args.len() < 3 {
        return Err(crate::engine::illegal(
            "fix_modify",
            "expected: fix_modify ID keyword value",
        ));
    }
    let k = sim.find_fix(&args[0]).ok_or_else(|| {
        CmdError::at(
            format!("Could not find fix_modify ID {}", args[0]),
            &args[0],
        )
    })?;
    let fx = sim.fixes[k].as_mut().expect("fix present");
    if fx.modify_param(&args[1..])? {
        return Ok(());
    }
    Err(CmdError::at(
        format!("Illegal fix_modify keyword {}", args[1]),
        &args[1],
    ))
}

pub static COMMANDS: &[CmdEntry] = &[
    CmdEntry {
        name: "fix",
        run: cmd_fix,
        doc: "define a fix: fix ID group style args",
    },
    CmdEntry {
        name: "unfix",
        run: cmd_unfix,
        doc: "delete a fix",
    },
    CmdEntry {
        name: "fix_modify",
        run: cmd_fix_modify,
        doc: "change fix options (energy, virial, ...)",
    },
];
