//! Compute styles: registry and the `compute`, `uncompute`, `compute_modify` commands.
//! Each style lives in its own file; values are computed lazily when thermo, dumps or
//! variables ask for them.

pub mod api;
pub mod bond_local;
pub mod chunk_atom;
pub mod chunk_bins;
pub mod com;
pub mod count_type;
pub mod global_vec;
pub mod group_fn;
pub mod ke;
pub mod ke_atom;
pub mod msd;
pub mod pe;
pub mod pe_atom;
pub mod pressure;
pub mod property_atom;
pub mod reduce;
pub mod reduce_chunk;
pub mod sph_atom;
pub mod stress_atom;
pub mod temp;

use crate::api::{CmdError, CmdResult};
use crate::engine::{CmdEntry, Sim};
use crate::input::boundary::CommandCtx;
use api::Compute;

/// Constructor of a compute style: (sim, id, group, style args).
pub type CreateFn = fn(&mut Sim, &str, &str, &[String]) -> CmdResult<Box<dyn Compute>>;

pub struct ComputeEntry {
    pub name: &'static str,
    pub doc: &'static str,
    pub create: CreateFn,
}

/// Fields every compute carries.
#[derive(Debug, Clone)]
pub struct Base {
    pub id: String,
    pub style: String,
    pub group: String,
    pub groupbit: u32,
}

impl Base {
    pub fn new(sim: &Sim, id: &str, style: &str, group: &str) -> CmdResult<Base> {
        Ok(Base {
            id: id.to_string(),
            style: style.to_string(),
            group: group.to_string(),
            groupbit: sim.find_group(group)?,
        })
    }
    /// `new` for a style that takes no arguments after its name.
    pub fn no_args(
        sim: &Sim,
        id: &str,
        style: &str,
        group: &str,
        args: &[String],
    ) -> CmdResult<Base> {
        if !args.is_empty() {
            return Err(CmdError::new(format!(
                "Illegal compute {style} command: no arguments expected"
            )));
        }
        Base::new(sim, id, style, group)
    }
}

/// A compute that keeps nothing but its `Base` and takes no arguments (com, ke, ke/atom).
pub trait Plain: Compute + Sized + 'static {
    const STYLE: &'static str;
    fn new(base: Base) -> Self;
}

/// Declares a `Plain` compute `$name` of style `$style`: a struct holding its `Base`.
macro_rules! plain_compute {
    ($name:ident, $style:literal) => {
        pub struct $name {
            pub base: $crate::engine::styles::compute::Base,
        }
        impl $crate::engine::styles::compute::Plain for $name {
            const STYLE: &'static str = $style;
            fn new(base: $crate::engine::styles::compute::Base) -> Self {
                $name { base }
            }
        }
    };
}
pub(crate) use plain_compute;

/// The registry's `create` of a `Plain` compute.
pub fn create_plain<T: Plain>(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    Ok(Box::new(T::new(Base::no_args(
        sim,
        id,
        T::STYLE,
        group,
        args,
    )?)))
}

/// The `id`, `style`, `groupbit` methods of a compute reading the `Base` in field `$f`.
macro_rules! base_methods {
    // and a global extensive scalar (ke, pe)
    ($f:ident, extensive scalar) => {
        $crate::engine::styles::compute::base_methods!($f);
        fn has_scalar(&self) -> bool {
            true
        }
        fn extensive(&self) -> bool {
            true
        }
    };
    ($f:ident) => {
        fn id(&self) -> &str {
            &self.$f.id
        }
        fn style(&self) -> &str {
            &self.$f.style
        }
        fn groupbit(&self) -> u32 {
            self.$f.groupbit
        }
    };
}
pub(crate) use base_methods;

static REGISTRY: &[ComputeEntry] = &[
    ComputeEntry {
        name: "ke",
        doc: "total kinetic energy of the group (global, extensive)",
        create: create_plain::<ke::Ke>,
    },
    ComputeEntry {
        name: "ke/atom",
        doc: "per-atom kinetic energy",
        create: create_plain::<ke_atom::KeAtom>,
    },
    ComputeEntry {
        name: "pe",
        doc: "potential energy (global, group all)",
        create: pe::create,
    },
    ComputeEntry {
        name: "pe/atom",
        doc: "per-atom potential energy (0 for SPH pair styles)",
        create: pe_atom::create,
    },
    ComputeEntry {
        name: "temp",
        doc: "temperature of the group (scalar) and KE tensor (vector 6)",
        create: temp::create,
    },
    ComputeEntry {
        name: "pressure",
        doc: "pressure: compute ID all pressure temp-ID [ke pair bond virial fix]",
        create: pressure::create,
    },
    ComputeEntry {
        name: "stress/atom",
        doc: "per-atom stress*volume (array 6: xx yy zz xy xz yz): stress/atom temp-ID|NULL [ke pair bond virial fix]",
        create: stress_atom::create,
    },
    ComputeEntry {
        name: "reduce",
        doc: "reduce sum|min|max|ave|sumsq|avesq|sumabs|aveabs inputs...",
        create: reduce::create,
    },
    ComputeEntry {
        name: "reduce/region",
        doc: "reduce over atoms in a region: reduce/region regionID mode inputs...",
        create: reduce::create_region,
    },
    ComputeEntry {
        name: "reduce/chunk",
        doc: "reduce per-atom values over each chunk: reduce/chunk chunkID sum|min|max inputs...",
        create: reduce_chunk::create,
    },
    ComputeEntry {
        name: "property/atom",
        doc: "per-atom properties: id type mass x y z vx ... rho drho esph desph cv",
        create: property_atom::create,
    },
    ComputeEntry {
        name: "chunk/atom",
        doc: "chunk index per atom: chunk/atom bin/1d|bin/2d|bin/3d dim origin delta ...|type|molecule [keywords]",
        create: chunk_atom::create,
    },
    ComputeEntry {
        name: "bond/local",
        doc: "per-bond values as a local vector/array: bond/local dist|dx|dy|dz|engpot|force|fx|fy|fz|engvib|engrot|engtrans|omega|velvib ... (compute reduce ... inputs local)",
        create: bond_local::create,
    },
    ComputeEntry {
        name: "nbond/atom",
        doc: "number of bonds of each atom (per-atom): nbond/atom [bond/type T]",
        create: bond_local::create_nbond,
    },
    ComputeEntry {
        name: "msd",
        doc: "mean-squared displacement (vector 4): msd [com yes|no] [average yes|no]",
        create: msd::create,
    },
    ComputeEntry {
        name: "com",
        doc: "center of mass of the group (vector 3)",
        create: create_plain::<com::Com>,
    },
    ComputeEntry {
        name: "count/type",
        doc: "count/type atom|bond: number of atoms (bonds) per type; bond: broken bonds as the scalar",
        create: count_type::create,
    },
    ComputeEntry {
        name: "sph/rho/atom",
        doc: "per-atom SPH density",
        create: sph_atom::create_rho,
    },
    ComputeEntry {
        name: "sph/e/atom",
        doc: "per-atom SPH internal energy",
        create: sph_atom::create_e,
    },
    ComputeEntry {
        name: "sph/t/atom",
        doc: "per-atom SPH temperature esph/cv",
        create: sph_atom::create_t,
    },
    ComputeEntry {
        name: "meso/rho/atom",
        doc: "old USER-SPH name of sph/rho/atom",
        create: sph_atom::create_rho,
    },
    ComputeEntry {
        name: "meso/e/atom",
        doc: "old USER-SPH name of sph/e/atom",
        create: sph_atom::create_e,
    },
    ComputeEntry {
        name: "meso/t/atom",
        doc: "old USER-SPH name of sph/t/atom",
        create: sph_atom::create_t,
    },
    ComputeEntry {
        name: "meso_rho/atom",
        doc: "2013 USER-SPH name of sph/rho/atom",
        create: sph_atom::create_rho,
    },
    ComputeEntry {
        name: "meso_e/atom",
        doc: "2013 USER-SPH name of sph/e/atom",
        create: sph_atom::create_e,
    },
    ComputeEntry {
        name: "meso_t/atom",
        doc: "2013 USER-SPH name of sph/t/atom",
        create: sph_atom::create_t,
    },
];

pub fn registry() -> &'static [ComputeEntry] {
    REGISTRY
}

/// Whether a compute that keeps the step of its last evaluation (LAMMPS's `invoked_vector`,
/// `invoked_array`, `invoked_local`) must evaluate again on this step.
pub fn stale(invoked: Option<u64>, sim: &Sim) -> bool {
    invoked != Some(sim.ntimestep)
}

/// Mass of owned atom i (per-type mass; atom styles here have no per-atom mass).
#[inline]
pub fn mass(sim: &Sim, i: usize) -> f64 {
    sim.atoms.mass.get(sim.atoms.typ[i]).copied().unwrap_or(0.0)
}

/// Per-atom property by keyword (dump custom, compute property/atom, compute reduce).
pub fn atom_prop(sim: &Sim, name: &str, i: usize) -> Option<f64> {
    let a = &sim.atoms;
    let unwrap = |d: usize| sim.domain.unmap(a.x[i], a.image[i])[d];
    let lo = sim.domain.boxlo;
    let prd = sim.domain.prd();
    Some(match name {
        // the ones `atom_value` (the input layer's per-atom keywords) knows alike
        "id" | "type" | "x" | "y" | "z" | "vx" | "vy" | "vz" | "fx" | "fy" | "fz" => {
            crate::engine::system::atoms::atom_value(a, name, i)
        }
        "mass" => mass(sim, i),
        "mol" => a.molecule.get(i).copied().unwrap_or(0) as f64,
        // bonds stored on the atom (LAMMPS num_bond: with newton_bond each bond sits on one atom)
        "nbonds" => a.bonds.get(i).map_or(0, |b| b.len()) as f64,
        "xs" => (a.x[i][0] - lo[0]) / prd[0],
        "ys" => (a.x[i][1] - lo[1]) / prd[1],
        "zs" => (a.x[i][2] - lo[2]) / prd[2],
        "xu" => unwrap(0),
        "yu" => unwrap(1),
        "zu" => unwrap(2),
        "xsu" => (a.x[i][0] - lo[0]) / prd[0] + a.image[i][0] as f64,
        "ysu" => (a.x[i][1] - lo[1]) / prd[1] + a.image[i][1] as f64,
        "zsu" => (a.x[i][2] - lo[2]) / prd[2] + a.image[i][2] as f64,
        "ix" => a.image[i][0] as f64,
        "iy" => a.image[i][1] as f64,
        "iz" => a.image[i][2] as f64,
        "rho" => a.rho[i],
        "drho" => a.drho[i],
        "esph" => a.esph[i],
        "desph" => a.desph[i],
        "cv" => a.cv[i],
        _ => return None,
    })
}

/// Keywords `atom_prop` knows.
pub const ATOM_PROPS: &[&str] = &[
    "id", "type", "mass", "mol", "x", "y", "z", "xs", "ys", "zs", "xu", "yu", "zu", "xsu", "ysu",
    "zsu", "ix", "iy", "iz", "vx", "vy", "vz", "fx", "fy", "fz", "rho", "drho", "esph", "desph",
    "cv",
];

pub fn is_atom_prop(name: &str) -> bool {
    ATOM_PROPS.contains(&name)
}

/// Keywords `atom_prop` knows that are integers (for dump formats).
pub fn atom_prop_is_int(name: &str) -> bool {
    matches!(name, "id" | "type" | "mol" | "ix" | "iy" | "iz")
}

/// Which SPH properties need `atom_style sph`.
pub fn atom_prop_needs_sph(name: &str) -> bool {
    matches!(name, "rho" | "drho" | "esph" | "desph" | "cv")
}

/// A reference `c_ID`, `c_ID[i]`, `f_ID`, `f_ID[i]`, `v_name` split into (kind, id, index).
pub fn parse_ref(word: &str) -> Option<(char, String, Option<usize>)> {
    let kind = match word.get(..2)? {
        "c_" => 'c',
        "f_" => 'f',
        "v_" => 'v',
        "i_" => 'i',
        "d_" => 'd',
        _ => return None,
    };
    let rest = &word[2..];
    if let Some(open) = rest.find('[') {
        let close = rest.rfind(']')?;
        if close != rest.len() - 1 || close < open {
            return None;
        }
        let idx: usize = rest[open + 1..close].parse().ok()?;
        Some((kind, rest[..open].to_string(), Some(idx)))
    } else {
        Some((kind, rest.to_string(), None))
    }
}

/// A two-index reference `c_ID[i][j]` / `f_ID[i][j]` split into (kind, id, i, j).
pub fn parse_ref2(word: &str) -> Option<(char, String, usize, usize)> {
    let kind = match word.get(..2)? {
        "c_" => 'c',
        "f_" => 'f',
        _ => return None,
    };
    let rest = word[2..].strip_suffix(']')?;
    let (head, j) = rest.rsplit_once('[')?;
    let (id, i) = head.strip_suffix(']')?.split_once('[')?;
    if id.is_empty() {
        return None;
    }
    Some((kind, id.to_string(), i.parse().ok()?, j.parse().ok()?))
}

/// Per-atom values of a reference (owned atoms), for dumps and reduce; atom-style variables
/// are evaluated for the caller's group (`groupbit`), as LAMMPS does.
pub fn peratom_ref(
    sim: &mut Sim,
    kind: char,
    id: &str,
    idx: Option<usize>,
    who: &str,
    groupbit: u32,
) -> CmdResult<Vec<f64>> {
    match kind {
        'c' => {
            let k = sim
                .find_compute(id)
                .ok_or_else(|| CmdError::at(format!("Could not find {who} compute ID {id}"), id))?;
            let cols = sim.computes[k].as_ref().and_then(|c| c.peratom_cols());
            match (cols, idx) {
                (None, _) => {
                    return Err(CmdError::at(
                        format!("{who} compute {id} does not calculate per-atom values"),
                        id,
                    ))
                }
                (Some(0), Some(_)) => {
                    return Err(CmdError::at(
                        format!("{who} compute {id} does not calculate a per-atom array"),
                        id,
                    ))
                }
                (Some(n), None) if n > 0 => {
                    return Err(CmdError::at(
                        format!("{who} compute {id} does not calculate a per-atom vector"),
                        id,
                    ))
                }
                (Some(n), Some(i)) if i == 0 || i > n => {
                    return Err(CmdError::at(
                        format!("{who} compute {id} array is accessed out-of-range"),
                        id,
                    ))
                }
                _ => {}
            }
            sim.with_compute(k, |c, s| c.peratom(s, idx))
                .unwrap_or_else(|| Err(CmdError::new(format!("compute {id} refers to itself"))))
        }
        'f' => {
            let k = sim
                .find_fix(id)
                .ok_or_else(|| CmdError::at(format!("Could not find {who} fix ID {id}"), id))?;
            sim.with_fix(k, |f, s| f.peratom(s, idx))
                .flatten()
                .ok_or_else(|| {
                    CmdError::at(
                        format!("{who} fix {id} does not calculate per-atom values"),
                        id,
                    )
                })
        }
        'v' => {
            use crate::input::variables::VarStyle;
            match sim.var_style(id) {
                None => Err(CmdError::at(
                    format!("Could not find {who} variable name {id}"),
                    id,
                )),
                Some(VarStyle::Atom) => sim.eval_atom_group(id, groupbit),
                Some(_) => Err(CmdError::at(
                    format!("{who} variable {id} is not atom-style variable"),
                    id,
                )),
            }
        }
        _ => Err(CmdError::at(
            format!("Invalid {who} reference {kind}_{id}"),
            id,
        )),
    }
}

/// `c_ID[i][j]` of a compute's global array (1-based), for formulas and thermo.
pub fn compute_array(sim: &mut Sim, id: &str, i: usize, j: usize, who: &str) -> CmdResult<f64> {
    let k = sim
        .find_compute(id)
        .ok_or_else(|| CmdError::at(format!("Invalid compute ID '{id}' in {who}"), id))?;
    let cols = sim.computes[k].as_ref().map_or(0, |c| c.array_cols());
    super::check_array_ref("compute", id, who, cols, (i, j))?;
    sim.with_compute(k, |c, s| c.array(s, i, j))
        .unwrap_or_else(|| Err(CmdError::new(format!("compute {id} refers to itself"))))
}

/// lmp->init() (run, write_data, write_restart, delete_bonds) initializes every compute that
/// exists: from then on formulas may invoke them.
pub fn mark_initialized(sim: &mut Sim) {
    let ids: Vec<String> = sim
        .computes
        .iter()
        .flatten()
        .map(|c| c.id().to_string())
        .collect();
    sim.computes_init.extend(ids);
    sim.thermo.inited = true;
}

/// A formula invokes compute `id` (LAMMPS Variable::evaluate checks Compute::is_initialized):
/// a compute defined since the last init has not been initialized by a run.
pub fn require_initialized(sim: &Sim, id: &str) -> CmdResult {
    if sim.find_compute(id).is_some() && !sim.computes_init.contains(id) {
        return Err(CmdError::at(
            "Variable formula compute cannot be invoked before initialization by a run",
            id,
        )
        .hint(format!(
            "no run has initialized compute {id} since it was defined: `run 0` would"
        )));
    }
    Ok(())
}

/// Every compute's run setup, in definition order (Verlet::setup → Modify::setup).
pub fn setup_all(sim: &mut Sim) -> CmdResult {
    for k in 0..sim.computes.len() {
        if let Some(Err(e)) = sim.with_compute(k, |c, s| c.setup(s)) {
            return Err(e);
        }
    }
    Ok(())
}

/// The compute chunk/atom `id` (None: no compute of that ID and style), taken out of the list
/// while `f` runs with it.
pub fn with_chunk<R>(
    sim: &mut Sim,
    id: &str,
    f: impl FnOnce(&mut chunk_atom::ChunkAtom, &mut Sim) -> R,
) -> Option<R> {
    let k = sim.find_compute(id)?;
    sim.with_compute(k, |c, s| {
        c.as_any_mut()
            .and_then(|a| a.downcast_mut::<chunk_atom::ChunkAtom>())
            .map(|ch| f(ch, s))
    })
    .flatten()
}

/// Degrees of freedom fixes remove from atoms in `groupbit` (rigid bodies).
pub fn fix_dof(sim: &Sim, groupbit: u32) -> f64 {
    sim.fixes
        .iter()
        .flatten()
        .map(|f| f.dof(sim, groupbit))
        .sum()
}

/// Number of owned atoms in a group.
pub fn group_count(sim: &Sim, bit: u32) -> usize {
    (0..sim.atoms.nlocal)
        .filter(|&i| sim.atoms.mask[i] & bit != 0)
        .count()
}

/// Create the computes thermo uses by default (thermo_temp, thermo_press, thermo_pe) if absent.
pub fn ensure_thermo_computes(sim: &mut Sim) {
    if sim.find_compute("thermo_temp").is_none() {
        if let Ok(c) = temp::create(sim, "thermo_temp", "all", &[]) {
            sim.computes.push(Some(c));
        }
    }
    if sim.find_compute("thermo_press").is_none() {
        if let Ok(c) = pressure::create(sim, "thermo_press", "all", &["thermo_temp".to_string()]) {
            sim.computes.push(Some(c));
        }
    }
    if sim.find_compute("thermo_pe").is_none() {
        if let Ok(c) = pe::create(sim, "thermo_pe", "all", &[]) {
            sim.computes.push(Some(c));
        }
    }
}

fn cmd_compute(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if args.len() < 3 {
        return Err(CmdError::new(
            "Illegal compute command: missing argument(s)",
        ));
    }
    let (id, group, style) = (&args[0], &args[1], &args[2]);
    if !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(CmdError::at(
            format!("Compute ID {id} must only have alphanumeric or underscore characters"),
            id,
        ));
    }
    if sim.find_compute(id).is_some() {
        return Err(CmdError::at(format!("Reuse of compute ID '{id}'"), id));
    }
    sim.require_box("Compute")?;
    ensure_thermo_computes(sim);
    if sim.find_compute(id).is_some() {
        return Err(CmdError::at(format!("Reuse of compute ID '{id}'"), id));
    }
    if let Some(new) = style
        .strip_prefix("meso")
        .filter(|_| style.ends_with("/atom"))
    {
        let new = format!("sph/{}", new.trim_start_matches(['/', '_']));
        sim.print(&super::legacy_warning(&format!("compute {style}"), &new));
    }
    let Some(entry) = REGISTRY.iter().find(|e| e.name == style.as_str()) else {
        return Err(crate::input::unsupported::unsupported_style(
            "compute",
            style,
            REGISTRY.iter().map(|e| e.name),
        ));
    };
    sim.find_group(group)?;
    let c = (entry.create)(sim, id, group, &args[3..])?;
    sim.computes_init.remove(id.as_str());
    sim.computes.push(Some(c));
    Ok(())
}

fn cmd_uncompute(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if args.len() != 1 {
        return Err(CmdError::new(
            "Illegal uncompute command: expected 1 argument",
        ));
    }
    let k = sim.find_compute(&args[0]).ok_or_else(|| {
        CmdError::at(
            format!("Could not find compute ID {} to delete", args[0]),
            &args[0],
        )
    })?;
    sim.computes.remove(k);
    sim.computes_init.remove(args[0].as_str());
    Ok(())
}

fn cmd_compute_modify(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if args.len() < 2 {
        return Err(CmdError::new(
            "Illegal compute_modify command: missing argument(s)",
        ));
    }
    ensure_thermo_computes(sim);
    let k = sim.find_compute(&args[0]).ok_or_else(|| {
        CmdError::at(
            format!("Could not find compute_modify ID {}", args[0]),
            &args[0],
        )
    })?;
    let rest = args[1..].to_vec();
    let r = sim
        .with_compute(k, |c, _s| c.modify_param(&rest))
        .unwrap_or(Ok(false))?;
    if !r {
        return Err(CmdError::at(
            format!(
                "Illegal compute_modify command: unknown keyword {}",
                args[1]
            ),
            &args[1],
        ));
    }
    Ok(())
}

pub static COMMANDS: &[CmdEntry] = &[
    CmdEntry {
        name: "compute",
        run: cmd_compute,
        doc: "compute ID group style args",
    },
    CmdEntry {
        name: "uncompute",
        run: cmd_uncompute,
        doc: "uncompute ID",
    },
    CmdEntry {
        name: "compute_modify",
        run: cmd_compute_modify,
        doc: "compute_modify ID extra/dof N | dynamic/dof yes|no",
    },
];
