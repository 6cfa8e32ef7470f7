//! The bond-style trait (LAMMPS `Bond`).

use crate::api::CmdResult;
use crate::engine::system::restart_io::{RestartReader, RestartWriter};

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
    /// LAMMPS `Bond::extract(name, dim)` as fix adapt uses it: the per-bond-type vector of the
    /// parameter `name` (1-based), or None: not adaptable (the default).
    fn extract(&mut self, _name: &str) -> Option<&mut Vec<f64>> {
        None
    }
    /// A hybrid's sub-styles (LAMMPS `Force::bond_match`); None for a plain style.
    fn sub_styles(&mut self) -> Option<&mut Vec<Box<dyn BondStyle>>> {
        None
    }
    /// LAMMPS `BondHybrid::check_itype`: whether bond type `t` is assigned to the sub-style
    /// `name`; a plain style covers every type.
    fn check_itype(&self, _t: usize, _name: &str) -> bool {
        true
    }
    /// Coefficient lines for write_data ("Bond Coeffs" section).
    fn data_coeffs(&self) -> Option<Vec<String>> {
        None
    }
    /// This style's section of a binary restart file (LAMMPS `Bond::write_restart`); every
    /// LAMMPS bond style writes one, so a style without it cannot be written.
    fn write_restart(&self, _w: &mut RestartWriter, _nbondtypes: usize) -> Result<(), String> {
        Err(format!(
            "bond style {} cannot be written to a restart file by dmp",
            self.name()
        ))
    }
    /// Restore the style from its restart section (LAMMPS `Bond::read_restart`).
    fn read_restart(&mut self, _r: &mut RestartReader, _nbondtypes: usize) -> Result<(), String> {
        Err(format!(
            "bond style {} cannot be read from a restart file by dmp",
            self.name()
        ))
    }
}
