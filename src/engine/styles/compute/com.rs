//! `compute ID group com`: center of mass of the group from unwrapped coordinates (vector 3).
use super::api::Compute;
use super::Base;
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

pub struct Com {
    pub base: Base,
}

pub fn create(
    sim: &mut Sim,
    id: &str,
    group: &str,
    args: &[String],
) -> CmdResult<Box<dyn Compute>> {
    if !args.is_empty() {
        return Err(CmdError::new(
            "Illegal compute com command: no arguments expected",
        ));
    }
    Ok(Box::new(Com {
        base: Base::new(sim, id, "com", group)?,
    }))
}

impl Compute for Com {
    fn id(&self) -> &str {
        &self.base.id
    }
    fn style(&self) -> &str {
        &self.base.style
    }
    fn groupbit(&self) -> u32 {
        self.base.groupbit
    }
    fn vector_len(&self) -> usize {
        3
    }
    fn vector(&mut self, sim: &mut Sim, i: usize) -> CmdResult<f64> {
        if i == 0 || i > 3 {
            return Err(CmdError::new(format!(
                "Compute {} vector is accessed out-of-range",
                self.base.id
            )));
        }
        let m = super::group_fn::mass_total(sim, self.base.groupbit, None);
        Ok(super::group_fn::xcm(sim, self.base.groupbit, m, None)[i - 1])
    }
}
