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
    /// Atom IDs were renumbered (old → new; `styles::retag`): re-key state held by ID.
    fn retag(&mut self, _map: &std::collections::HashMap<i64, i64>) {}
    /// Run setup, before the fixes' setup (LAMMPS Modify::setup calls compute->setup()).
    fn setup(&mut self, _sim: &mut Sim) -> CmdResult {
        Ok(())
    }
    /// The concrete style, for commands that drive a compute of one style (fix ave/chunk and
    /// compute chunk/atom).
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        None
    }
    fn has_scalar(&self) -> bool {
        false
    }
    /// Global vector length (0 if none).
    fn vector_len(&self) -> usize {
        0
    }
    /// The global vector's length changes (LAMMPS size_vector_variable: an index past its
    /// current length reads 0).
    fn vector_variable(&self) -> bool {
        false
    }
    /// Columns of the global array (0 if none).
    fn array_cols(&self) -> usize {
        0
    }
    /// Element (i, j) (1-based) of the global array.
    fn array(&mut self, _sim: &mut Sim, _i: usize, _j: usize) -> CmdResult<f64> {
        Err(format!("Compute {} does not calculate an array", self.id()).into())
    }
    /// Rows of the global vector (`array` false) or array as of now, evaluating the compute if
    /// the count depends on it (LAMMPS size_vector / size_array_rows, or lock_length for the
    /// variable-length outputs of chunk computes).
    fn rows_now(&mut self, _sim: &mut Sim, array: bool) -> CmdResult<usize> {
        Ok(if array { 0 } else { self.vector_len() })
    }
    /// The global array's row count changes (LAMMPS size_array_rows_variable).
    fn array_rows_variable(&self) -> bool {
        false
    }
    /// Local values: None = none; Some(0) = a local vector; Some(n) = an array of n columns.
    fn local_cols(&self) -> Option<usize> {
        None
    }
    /// The local vector (col None) or column `col` (1-based) of the local array, one value
    /// per local row (bond, pair ...) in LAMMPS's order.
    fn local(&mut self, _sim: &mut Sim, _col: Option<usize>) -> CmdResult<Vec<f64>> {
        Err(format!("Compute {} does not calculate local values", self.id()).into())
    }
    /// Per-atom: None = no per-atom output; Some(0) = a vector; Some(n) = an array of n columns.
    fn peratom_cols(&self) -> Option<usize> {
        None
    }
    /// Extensive global values are divided by N with `thermo_modify norm yes`.
    fn extensive(&self) -> bool {
        false
    }
    /// Whether element i (1-based) of the global vector is extensive (LAMMPS extvector, or
    /// extlist[i-1]): by default as the scalar.
    fn vector_extensive(&self, _i: usize) -> bool {
        self.extensive()
    }
    /// LAMMPS extvector as one flag for the whole vector; None where it is -1 (a flag per
    /// element in extlist). fix ave/time's array mode needs one flag per column.
    fn vector_ext_uniform(&self) -> Option<bool> {
        Some(self.vector_extensive(1))
    }
    /// Whether the global array is extensive (LAMMPS extarray): thermo divides c_ID[i][j] by
    /// N with `thermo_modify norm yes`.
    fn array_extensive(&self) -> bool {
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
