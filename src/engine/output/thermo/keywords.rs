//! Thermo keywords: each built-in keyword's column header, value type and value (as thermo
//! prints it, normalised by the atom count with `norm yes`), and the c_/f_/v_ references of a
//! custom style. Also the values formulas read by keyword name (`keyword_value`).

use crate::api::{CmdError, CmdResult};
use crate::engine::styles::compute;
use crate::engine::Sim;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum VType {
    Int,
    Float,
}

/// Column header and value type of a keyword.
pub(super) fn header_of(kw: &str) -> Option<(&'static str, VType)> {
    use VType::*;
    Some(match kw {
        "step" => ("Step", Int),
        "elapsed" => ("Elapsed", Int),
        "elaplong" => ("Elaplong", Int),
        "dt" => ("Dt", Float),
        "time" => ("Time", Float),
        "cpu" => ("CPU", Float),
        "tpcpu" => ("T/CPU", Float),
        "spcpu" => ("S/CPU", Float),
        "cpuremain" => ("CPULeft", Float),
        "part" => ("Part", Int),
        "timeremain" => ("TimeoutLeft", Float),
        "atoms" => ("Atoms", Int),
        "temp" => ("Temp", Float),
        "press" => ("Press", Float),
        "pe" => ("PotEng", Float),
        "ke" => ("KinEng", Float),
        "etotal" => ("TotEng", Float),
        "evdwl" => ("E_vdwl", Float),
        "ecoul" => ("E_coul", Float),
        "epair" => ("E_pair", Float),
        "ebond" => ("E_bond", Float),
        "eangle" => ("E_angle", Float),
        "edihed" => ("E_dihed", Float),
        "eimp" => ("E_impro", Float),
        "emol" => ("E_mol", Float),
        "elong" => ("E_long", Float),
        "etail" => ("E_tail", Float),
        "enthalpy" => ("Enthalpy", Float),
        "ecouple" => ("Ecouple", Float),
        "econserve" => ("Econserve", Float),
        "vol" => ("Volume", Float),
        "density" => ("Density", Float),
        "lx" => ("Lx", Float),
        "ly" => ("Ly", Float),
        "lz" => ("Lz", Float),
        "xlo" => ("Xlo", Float),
        "xhi" => ("Xhi", Float),
        "ylo" => ("Ylo", Float),
        "yhi" => ("Yhi", Float),
        "zlo" => ("Zlo", Float),
        "zhi" => ("Zhi", Float),
        "xy" => ("Xy", Float),
        "xz" => ("Xz", Float),
        "yz" => ("Yz", Float),
        "xlat" => ("Xlat", Float),
        "ylat" => ("Ylat", Float),
        "zlat" => ("Zlat", Float),
        "bonds" => ("Bonds", Int),
        "angles" => ("Angles", Int),
        "dihedrals" => ("Diheds", Int),
        "impropers" => ("Impros", Int),
        "pxx" => ("Pxx", Float),
        "pyy" => ("Pyy", Float),
        "pzz" => ("Pzz", Float),
        "pxy" => ("Pxy", Float),
        "pxz" => ("Pxz", Float),
        "pyz" => ("Pyz", Float),
        "fmax" => ("Fmax", Float),
        "fnorm" => ("Fnorm", Float),
        "nbuild" => ("Nbuild", Int),
        "ndanger" => ("Ndanger", Int),
        "cella" => ("Cella", Float),
        "cellb" => ("Cellb", Float),
        "cellc" => ("Cellc", Float),
        "cellalpha" => ("CellAlpha", Float),
        "cellbeta" => ("CellBeta", Float),
        "cellgamma" => ("CellGamma", Float),
        _ => return None,
    })
}

fn natoms(sim: &Sim) -> usize {
    sim.atoms.nlocal
}

/// Temperature and dof of the thermo temperature compute.
fn thermo_temp(sim: &mut Sim) -> CmdResult<(f64, f64)> {
    compute::ensure_thermo_computes(sim);
    let id = sim.thermo.temp_id.clone();
    compute::temp::temp_and_dof(sim, &id)
}

fn press_compute(sim: &mut Sim, index: Option<usize>) -> CmdResult<f64> {
    compute::ensure_thermo_computes(sim);
    let id = sim.thermo.press_id.clone();
    let k = sim
        .find_compute(&id)
        .ok_or_else(|| CmdError::new(format!("Could not find thermo pressure compute {id}")))?;
    sim.with_compute(k, |c, s| match index {
        None => c.scalar(s),
        Some(i) => c.vector(s, i),
    })
    .unwrap_or_else(|| Err(CmdError::new("pressure compute refers to itself")))
}

fn norm_on(sim: &Sim) -> bool {
    sim.thermo.norm_user.unwrap_or(sim.units.norm) && natoms(sim) > 0
}

fn fix_energy(sim: &mut Sim) -> f64 {
    compute::pe::fix_energy(sim)
}

fn volume(sim: &Sim) -> f64 {
    let p = sim.domain.prd();
    if sim.domain.dimension == 2 {
        p[0] * p[1]
    } else {
        p[0] * p[1] * p[2]
    }
}

fn nbonds(sim: &Sim) -> usize {
    let a = &sim.atoms;
    a.bonds.iter().take(a.nlocal).map(|b| b.len()).sum()
}

pub(super) fn cpu_now(sim: &Sim) -> f64 {
    sim.thermo
        .t_setup
        .map_or(0.0, |t| t.elapsed().as_secs_f64())
}

/// Value of a built-in keyword (normalised as thermo prints it); None if not a keyword.
fn builtin(sim: &mut Sim, kw: &str, first: bool) -> Option<CmdResult<f64>> {
    let norm = norm_on(sim);
    let n = natoms(sim).max(1) as f64;
    let nz = |v: f64| if norm { v / n } else { v };
    let b = &sim.domain;
    let ke_of = |sim: &mut Sim| -> CmdResult<f64> {
        let (t, dof) = thermo_temp(sim)?;
        // LAMMPS Thermo::compute_ke: ke = T; ke *= 0.5 * dof * kB
        Ok(t * (0.5 * dof * sim.units.boltz))
    };
    let pe_raw = |sim: &mut Sim| sim.eng_vdwl + sim.eng_bond + fix_energy(sim);
    let v = match kw {
        "step" => sim.ntimestep as f64,
        "elapsed" => sim.ntimestep.saturating_sub(sim.firststep) as f64,
        "elaplong" => sim.ntimestep.saturating_sub(sim.beginstep) as f64,
        "dt" => sim.dt,
        "time" => sim.time(),
        "cpu" => {
            if first {
                0.0
            } else {
                cpu_now(sim)
            }
        }
        "tpcpu" | "spcpu" => {
            let cpu = cpu_now(sim);
            let (t, s) = (sim.time(), sim.ntimestep);
            let r = match sim.thermo.last_tp {
                Some((t0, c0, s0)) if cpu > c0 => {
                    if kw == "tpcpu" {
                        (t - t0) / (cpu - c0)
                    } else {
                        (s - s0) as f64 / (cpu - c0)
                    }
                }
                _ => 0.0,
            };
            if !first {
                sim.thermo.last_tp = Some((t, cpu, s));
            }
            r
        }
        "cpuremain" | "timeremain" => 0.0,
        "part" => 0.0,
        "atoms" => natoms(sim) as f64,
        "temp" => return Some(thermo_temp(sim).map(|x| x.0)),
        "press" => return Some(press_compute(sim, None)),
        "pe" => nz(pe_raw(sim)),
        "ke" => return Some(ke_of(sim).map(nz)),
        "etotal" => {
            let pe = pe_raw(sim);
            return Some(ke_of(sim).map(|k| nz(pe) + nz(k)));
        }
        "enthalpy" => {
            let pe = pe_raw(sim);
            let e = match ke_of(sim) {
                Ok(k) => nz(pe) + nz(k),
                Err(e) => return Some(Err(e)),
            };
            let vol = nz(volume(sim));
            return Some(press_compute(sim, None).map(|p| e + p * vol / sim.units.nktv2p));
        }
        "ecouple" => 0.0,
        "econserve" => {
            let pe = pe_raw(sim);
            return Some(ke_of(sim).map(|k| nz(pe) + nz(k)));
        }
        "evdwl" | "epair" => nz(sim.eng_vdwl),
        "ecoul" | "elong" | "etail" | "eangle" | "edihed" | "eimp" => 0.0,
        "ebond" | "emol" => nz(sim.eng_bond),
        "vol" => volume(sim),
        "density" => {
            let m: f64 = (0..sim.atoms.nlocal).map(|i| compute::mass(sim, i)).sum();
            m / volume(sim)
        }
        "lx" => b.boxhi[0] - b.boxlo[0],
        "ly" => b.boxhi[1] - b.boxlo[1],
        "lz" => b.boxhi[2] - b.boxlo[2],
        "xlo" => b.boxlo[0],
        "xhi" => b.boxhi[0],
        "ylo" => b.boxlo[1],
        "yhi" => b.boxhi[1],
        "zlo" => b.boxlo[2],
        "zhi" => b.boxhi[2],
        "xy" | "xz" | "yz" => 0.0,
        "xlat" => b.xlattice,
        "ylat" => b.ylattice,
        "zlat" => b.zlattice,
        "cella" => b.boxhi[0] - b.boxlo[0],
        "cellb" => b.boxhi[1] - b.boxlo[1],
        "cellc" => b.boxhi[2] - b.boxlo[2],
        "cellalpha" | "cellbeta" | "cellgamma" => 90.0,
        "bonds" => nbonds(sim) as f64,
        "angles" | "dihedrals" | "impropers" => 0.0,
        "pxx" | "pyy" | "pzz" | "pxy" | "pxz" | "pyz" => {
            let i = ["pxx", "pyy", "pzz", "pxy", "pxz", "pyz"]
                .iter()
                .position(|k| *k == kw)
                .unwrap_or(0)
                + 1;
            return Some(press_compute(sim, Some(i)));
        }
        "fmax" => {
            let a = &sim.atoms;
            (0..a.nlocal)
                .flat_map(|i| a.f[i])
                .fold(0.0f64, |m, f| m.max(f.abs()))
        }
        "fnorm" => {
            let a = &sim.atoms;
            (0..a.nlocal)
                .flat_map(|i| a.f[i])
                .map(|f| f * f)
                .sum::<f64>()
                .sqrt()
        }
        "nbuild" => sim.neighbor.nbuild_run as f64,
        "ndanger" => sim.neighbor.ndanger_run as f64,
        _ => return None,
    };
    Some(Ok(v))
}

/// Value of a thermo keyword for formulas; None if `name` is not a keyword.
pub fn keyword_value(sim: &mut Sim, name: &str) -> Option<CmdResult<f64>> {
    header_of(name)?;
    if !sim.domain.box_exist {
        return Some(Err(CmdError::new(
            "Variable evaluation before simulation box is defined",
        )));
    }
    let refused = if sim.in_run {
        keyword_needs(name)
            .iter()
            .find_map(|need| unused(sim, name, *need))
    } else {
        between_runs(sim, name)
    };
    if let Some(e) = refused {
        return Some(Err(e));
    }
    builtin(sim, name, false)
}

/// LAMMPS Thermo::evaluate_keyword's checks for a keyword evaluated between runs, in its
/// order: time keywords need a run; energy keywords need the energy tallied on this step
/// (`update->eflag_global`: dmp's last thermo line, so never before the first run nor after
/// a reset_timestep); temp, press and pe need thermo's computes, which exist only once an
/// init (a run, write_data, ...) has set up the current thermo style and only when that style
/// uses them (check_temp, check_pe, check_press_*). During a run dmp tallies the energy and
/// initializes thermo at setup, so only the thermo style's use is checked then.
fn between_runs(sim: &Sim, name: &str) -> Option<CmdError> {
    const TIME: &[&str] = &["elapsed", "elaplong", "cpu", "tpcpu", "spcpu", "cpuremain"];
    if TIME.contains(&name) {
        return Some(CmdError::at(
            format!("The variable thermo keyword {name} cannot be used between runs"),
            name,
        ));
    }
    let tallied = sim.thermo.energy_step == Some(sim.ntimestep);
    if name == "etail" && !tallied {
        return Some(CmdError::at(
            "Energy was not tallied on needed timestep for thermo keyword etail",
            name,
        ));
    }
    for need in keyword_needs(name) {
        match *need {
            Need::Pe if !tallied => {
                return Some(CmdError::at(
                    "Energy was not tallied on needed timestep",
                    name,
                ))
            }
            _ if !sim.thermo.inited => return Some(requires(name, *need)),
            _ => {}
        }
        if let Some(e) = unused(sim, name, *need) {
            return Some(e);
        }
    }
    None
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Need {
    Pe,
    Temp,
    Press,
}

/// The thermo computes a keyword invokes, in Thermo::evaluate_keyword's order.
fn keyword_needs(name: &str) -> &'static [Need] {
    use Need::*;
    match name {
        "temp" | "ke" => &[Temp],
        "press" | "pxx" | "pyy" | "pzz" | "pxy" | "pxz" | "pyz" => &[Press],
        "etotal" | "econserve" => &[Pe, Temp],
        "enthalpy" => &[Pe, Temp, Press],
        "pe" | "evdwl" | "ecoul" | "epair" | "ebond" | "eangle" | "edihed" | "eimp" | "emol"
        | "elong" => &[Pe],
        _ => &[],
    }
}

fn requires(name: &str, need: Need) -> CmdError {
    let what = match need {
        Need::Pe => "potential energy",
        Need::Temp => "temperature",
        Need::Press => "press",
    };
    CmdError::at(
        format!("Thermo keyword {name} in variable requires thermo to use/init {what}"),
        name,
    )
}

/// The error when the thermo style does not use the compute `need` (Thermo::init sets the
/// temperature, pressure and pe pointers only for the computes its keywords invoke).
fn unused(sim: &Sim, name: &str, need: Need) -> Option<CmdError> {
    let uses = |set: &[&str]| {
        sim.thermo
            .keywords
            .iter()
            .any(|k| set.contains(&k.as_str()))
    };
    const T: &[&str] = &["temp", "ke", "etotal", "enthalpy", "econserve"];
    const P: &[&str] = &[
        "press", "enthalpy", "pxx", "pyy", "pzz", "pxy", "pxz", "pyz",
    ];
    const E: &[&str] = &[
        "pe",
        "etotal",
        "evdwl",
        "ecoul",
        "epair",
        "ebond",
        "eangle",
        "edihed",
        "eimp",
        "emol",
        "elong",
        "etail",
        "enthalpy",
        "ecouple",
        "econserve",
    ];
    let set = match need {
        Need::Pe => E,
        Need::Temp => T,
        Need::Press => P,
    };
    (!uses(set)).then(|| requires(name, need))
}

/// A thermo field value: keyword, c_ID, c_ID[i], f_ID, f_ID[i], v_name.
pub(super) fn field_value(sim: &mut Sim, kw: &str, first: bool) -> CmdResult<f64> {
    if let Some(r) = builtin(sim, kw, first) {
        return r;
    }
    let norm = norm_on(sim);
    let n = natoms(sim).max(1) as f64;
    if let Some((kind, id, i, j)) = compute::parse_ref2(kw) {
        // Thermo::compute_compute / compute_fix: an array element is divided by N when the
        // array is extensive (extarray)
        let (v, ext) = if kind == 'c' {
            let v = compute::compute_array(sim, &id, i, j, "Thermo")?;
            let c = sim.find_compute(&id).and_then(|k| sim.computes[k].as_ref());
            (v, c.is_some_and(|c| c.array_extensive()))
        } else {
            let v = crate::engine::styles::fix::fix_array(sim, &id, i, j, "Thermo")?;
            let f = sim.find_fix(&id).and_then(|k| sim.fixes[k].as_ref());
            (v, f.is_some_and(|f| f.array_extensive()))
        };
        return Ok(if norm && ext { v / n } else { v });
    }
    let Some((kind, id, idx)) = compute::parse_ref(kw) else {
        return Err(CmdError::at(
            format!("Unknown keyword '{kw}' in thermo_style custom command"),
            kw,
        ));
    };
    match kind {
        'c' => {
            let k = sim.find_compute(&id).ok_or_else(|| {
                CmdError::at(format!("Could not find thermo compute with ID {id}"), kw)
            })?;
            let (v, ext) = sim
                .with_compute(k, |c, s| match idx {
                    None => (c.scalar(s), c.extensive()),
                    Some(i) => (c.vector(s, i), c.vector_extensive(i)),
                })
                .ok_or_else(|| CmdError::new(format!("compute {id} refers to itself")))?;
            let v = v?;
            Ok(if norm && ext { v / n } else { v })
        }
        'f' => {
            let k = sim
                .find_fix(&id)
                .ok_or_else(|| CmdError::at(format!("Could not find thermo fix ID {id}"), kw))?;
            let (v, ext) = sim
                .with_fix(k, |f, s| match idx {
                    None => (f.scalar(s), f.extensive()),
                    Some(i) => (f.vector(s, i), f.vector_extensive(i)),
                })
                .ok_or_else(|| CmdError::new(format!("fix {id} refers to itself")))?;
            let v = v.ok_or_else(|| {
                CmdError::at(format!("Thermo fix {id} does not compute that value"), kw)
            })?;
            Ok(if norm && ext { v / n } else { v })
        }
        'v' => {
            let Some(i) = idx else {
                return sim.eval_equal(&id);
            };
            // Thermo::compute_variable: element i of a vector-style variable, 0 past its end
            if sim.var_style(&id) != Some(crate::input::variables::VarStyle::Vector) {
                return Err(CmdError::at(
                    format!("Thermo custom variable {id} is not a vector-style variable"),
                    kw,
                ));
            }
            let mut vars = sim.vars.clone();
            let v = vars.compute_vector(&id, sim)?;
            Ok(v.get(i.wrapping_sub(1)).copied().unwrap_or(0.0))
        }
        _ => Err(CmdError::at(
            format!("Unknown keyword '{kw}' in thermo_style custom command"),
            kw,
        )),
    }
}
