//! The bond-style trait (LAMMPS `Bond`).

use crate::api::CmdResult;

pub trait BondStyle: Send {
    fn name(&self) -> &str;
    fn settings(&mut self, args: &[String], nbondtypes: usize) -> CmdResult;
    /// `bond_coeff T args...` with T expanded to a range.
    fn coeff(&mut self, lo: usize, hi: usize, args: &[String]) -> CmdResult;
    fn is_set(&self, t: usize) -> bool;
    /// Force and energy of one bond of type `t` with separation vector `del` = x1 - x2 and
    /// r² = |del|². Returns (fbond, ebond): f1 += del·fbond, f2 −= del·fbond.
    fn single(&self, t: usize, rsq: f64) -> (f64, f64);
    /// Equilibrium length (for create_bonds checks, bond/break messages).
    fn equilibrium_distance(&self, t: usize) -> f64;
    /// Checks of LAMMPS's `init_style` at the start of a run (hybrid: every sub-style used).
    fn init_style(&self) -> CmdResult {
        Ok(())
    }
    /// Coefficient lines for write_data ("Bond Coeffs" section).
    fn data_coeffs(&self) -> Option<Vec<String>> {
        None
    }
}
