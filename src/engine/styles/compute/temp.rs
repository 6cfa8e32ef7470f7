//! `compute ID group temp`: T = Σ m v²·mvv2e / (dof·kB), dof = d·N − extra/dof (default d)
//! − dofs removed by fixes (rigid bodies). The vector is the KE tensor Σ m v_a v_b·mvv2e.
use super::api::Compute;
use super::{fix_dof, group_count, mass, Base};
use crate::api::{CmdError, CmdResult};
use crate::engine::{parse_bool, parse_f64, Sim};

pub struct Temp {
    pub base: Base,
    /// `compute_modify extra/dof` (None: the dimension).
    pub extra_dof: Option<f64>,
    pub dynamic: bool,
    pub dof: f64,
    /// Whether `dof` was counted since the last init: LAMMPS counts it once per run (at
    /// setup) unless `dynamic/dof`, so atoms lost during a run keep their share of the dof.
    pub dof_current: bool,
}

pub fn create(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    // thermo_temp exists in LAMMPS from the start: its extra/dof is the dimension of the
    // last `dimension` command, not one read_restart set (Domain::dimension_cmd)
    let extra_dof = (id == "thermo_temp").then_some(sim.domain.dimension_cmd as f64);
    Ok(Box::new(Temp {
        base: Base::no_args(sim, id, "temp", group, args)?,
        extra_dof,
        dynamic: false,
        dof: 0.0,
        dof_current: false,
    }))
}

impl Temp {
    pub fn dof_compute(&mut self, sim: &Sim) -> f64 {
        let d = sim.domain.dimension as f64;
        let n = group_count(sim, self.base.groupbit) as f64;
        let extra = self.extra_dof.unwrap_or(d);
        self.dof = d * n - extra - fix_dof(sim, self.base.groupbit);
        self.dof
    }
}

/// Σ m v² (mvv2e applied) over the group.
pub fn mv2(sim: &Sim, bit: u32) -> f64 {
    super::ke::sum_mv2(sim, bit) * sim.units.mvv2e
}

/// KE tensor Σ m v_a v_b (xx yy zz xy xz yz), mvv2e applied.
pub fn ke_tensor(sim: &Sim, bit: u32) -> [f64; 6] {
    let a = &sim.atoms;
    let mut t = [0.0; 6];
    for i in 0..a.nlocal {
        if a.mask[i] & bit != 0 {
            let v = a.v[i];
            let m = mass(sim, i);
            t[0] += m * v[0] * v[0];
            t[1] += m * v[1] * v[1];
            t[2] += m * v[2] * v[2];
            t[3] += m * v[0] * v[1];
            t[4] += m * v[0] * v[2];
            t[5] += m * v[1] * v[2];
        }
    }
    t.map(|x| x * sim.units.mvv2e)
}

impl Compute for Temp {
    super::base_methods!(base);
    fn init(&mut self, _sim: &mut Sim) -> CmdResult {
        self.dof_current = false;
        Ok(())
    }
    fn has_scalar(&self) -> bool {
        true
    }
    fn dof(&self) -> Option<f64> {
        Some(self.dof)
    }
    fn vector_len(&self) -> usize {
        6
    }
    /// LAMMPS ComputeTemp: extscalar 0, extvector 1 (the KE tensor is a sum over atoms, divided
    /// by N in thermo with `norm yes`)
    fn vector_extensive(&self, _i: usize) -> bool {
        true
    }
    fn scalar(&mut self, sim: &mut Sim) -> CmdResult<f64> {
        // LAMMPS counts the dof at run setup (the first evaluation after init here) and on
        // every evaluation with dynamic/dof
        let dof = if self.dynamic || !self.dof_current {
            self.dof_current = true;
            self.dof_compute(sim)
        } else {
            self.dof
        };
        // LAMMPS ComputeTemp: the sum times tfactor = mvv2e / (dof kB) (not divided by dof kB:
        // the last bit differs)
        let raw = super::ke::sum_mv2(sim, self.base.groupbit);
        Ok(if dof > 0.0 {
            raw * (sim.units.mvv2e / (dof * sim.units.boltz))
        } else {
            0.0
        })
    }
    fn vector(&mut self, sim: &mut Sim, i: usize) -> CmdResult<f64> {
        if i == 0 || i > 6 {
            return Err(CmdError::new(format!(
                "Compute {} vector is accessed out-of-range",
                self.base.id
            )));
        }
        Ok(ke_tensor(sim, self.base.groupbit)[i - 1])
    }
    fn modify_param(&mut self, args: &[String]) -> CmdResult<bool> {
        let mut k = 0;
        while k < args.len() {
            let need = |k: usize| -> CmdResult<&String> {
                args.get(k + 1).ok_or_else(|| {
                    CmdError::new("Illegal compute_modify command: missing argument")
                })
            };
            match args[k].as_str() {
                "extra/dof" | "extra" => self.extra_dof = Some(parse_f64(need(k)?)?),
                "dynamic/dof" | "dynamic" => self.dynamic = parse_bool(need(k)?)?,
                _ => return Ok(false),
            }
            k += 2;
        }
        Ok(true)
    }
}

/// Temperature and dof of compute `id` (must be a temp compute), for pressure and thermo.
pub fn temp_and_dof(sim: &mut Sim, id: &str) -> CmdResult<(f64, f64)> {
    let k = sim
        .find_compute(id)
        .ok_or_else(|| CmdError::at(format!("Could not find temperature compute {id}"), id))?;
    let t = sim
        .with_compute(k, |c, s| c.scalar(s))
        .unwrap_or_else(|| Err(CmdError::new("temperature compute refers to itself")))?;
    let bit = sim.computes[k].as_ref().map_or(1, |c| c.groupbit());
    // dof consistent with the compute's definition: T·dof·kB = Σ m v²
    let s = mv2(sim, bit);
    let def = default_dof(sim, bit);
    let dof = if t != 0.0 {
        let d = s / (t * sim.units.boltz);
        if (d - def).abs() <= 1e-9 * def.abs().max(1.0) {
            def
        } else {
            d
        }
    } else {
        def
    };
    Ok((t, dof))
}

fn default_dof(sim: &Sim, bit: u32) -> f64 {
    let d = sim.domain.dimension as f64;
    d * group_count(sim, bit) as f64 - d - fix_dof(sim, bit)
}
