//! `compute ID group com`: center of mass of the group from unwrapped coordinates (vector 3).
use super::api::Compute;

use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

super::plain_compute!(Com, "com");

impl Compute for Com {
    super::base_methods!(base);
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
