//! Moving and rotating regions at run time (LAMMPS `Region::init`, `prematch`): the checks
//! of their equal-style variables and the evaluation that `system::region::inside` then uses.

use crate::api::{CmdError, CmdResult};
use crate::engine::system::region::{dynamic_vars, set_motion};
use crate::engine::Sim;

impl Sim {
    /// LAMMPS `Region::init` of every region (at each run's init): a moving region's
    /// variables must exist and be equal-style.
    pub fn regions_init(&self) -> CmdResult {
        for k in 0..self.regions.len() {
            for (r, slot, name) in dynamic_vars(&self.regions, k) {
                self.region_var_check(r, slot, &name)?;
            }
        }
        Ok(())
    }
    /// (lmp words the wrong style "invalid" for the x displacement, "not equal" for the rest)
    fn region_var_check(&self, r: usize, slot: usize, name: &str) -> CmdResult {
        use crate::input::variables::VarStyle;
        let (style, id) = (&self.regions[r].style, &self.regions[r].id);
        match self.vars.style(name) {
            None => Err(CmdError::new(format!(
                "Variable {name} for region {style} {id} does not exist"
            ))),
            Some(VarStyle::Equal | VarStyle::Internal) => Ok(()),
            Some(_) => Err(CmdError::new(format!(
                "Variable {name} for region {style} {id} is {} style",
                if slot == 0 { "invalid" } else { "not equal" }
            ))),
        }
    }
    /// LAMMPS `Region::init` + `prematch` of region `k` (and its union/intersect members):
    /// a moving or rotating region evaluates its equal-style variables now, once before a
    /// loop over atoms, and `region::inside` then uses that displacement and angle.
    pub fn region_prematch(&mut self, k: usize) -> CmdResult {
        let vars = dynamic_vars(&self.regions, k);
        for (r, slot, name) in &vars {
            self.region_var_check(*r, *slot, name)?;
        }
        for (r, slot, name) in vars {
            let v = self.eval_equal(&name)?;
            set_motion(&mut self.regions[r], slot, v);
        }
        Ok(())
    }
}
