//! The compute trait: global scalar/vector and per-atom values, evaluated lazily on demand.

use crate::api::CmdResult;
use crate::engine::Sim;

pub trait Compute: Send {
    fn id(&self) -> &str;
    fn style(&self) -> &str;
    fn groupbit(&self) -> u32;
    fn init(&mut self, _sim: &mut Sim) -> CmdResult {
        Ok(())
    }
    fn has_scalar(&self) -> bool {
        false
    }
    /// Global vector length (0 if none).
    fn vector_len(&self) -> usize {
        0
    }
    /// Per-atom: None = no per-atom output; Some(0) = a vector; Some(n) = an array of n columns.
    fn peratom_cols(&self) -> Option<usize> {
        None
    }
    /// Extensive global values are divided by N with `thermo_modify norm yes`.
    fn extensive(&self) -> bool {
        false
    }
    fn scalar(&mut self, _sim: &mut Sim) -> CmdResult<f64> {
        Err(format!("Compute {} does not calculate a scalar", self.id()).into())
    }
    /// Element i (1-based) of the global vector.
    fn vector(&mut self, _sim: &mut Sim, _i: usize) -> CmdResult<f64> {
        Err(format!("Compute {} does not calculate a vector", self.id()).into())
    }
    /// Per-atom values for owned atoms (col None for a vector, Some(k) 1-based for arrays).
    fn peratom(&mut self, _sim: &mut Sim, _col: Option<usize>) -> CmdResult<Vec<f64>> {
        Err(format!("Compute {} does not calculate per-atom values", self.id()).into())
    }
    /// Degrees of freedom of a temperature compute (LAMMPS `Compute::dof`), as of its last
    /// scalar; None for other computes.
    fn dof(&self) -> Option<f64> {
        None
    }
    /// `compute_modify` keywords; Ok(false) if not known.
    fn modify_param(&mut self, _args: &[String]) -> CmdResult<bool> {
        Ok(false)
    }
}
