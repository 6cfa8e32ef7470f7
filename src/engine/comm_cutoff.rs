//! The ghost (communication) cutoff as LAMMPS's `Comm::get_comm_cutoff`: the larger of the
//! neighbor cutoff and `comm_modify cutoff`; with bonds, a bond-length estimate (1.5 × the
//! largest equilibrium bond length + skin: dmp has no angles or dihedrals) widens it when no
//! pair style is defined and no cutoff was given, and is otherwise only lmp's warning.

use crate::engine::Sim;

impl Sim {
    /// The bond-length based estimate (0 without a bond style).
    fn bond_cutoff_estimate(&self) -> f64 {
        let Some(b) = self.bond.as_ref() else {
            return 0.0;
        };
        let mut m = 0.0f64;
        for t in 1..=self.atoms.nbondtypes {
            m = m.max(b.equilibrium_distance(t));
        }
        m * 1.5 + self.neigh.skin
    }

    /// (ghost cutoff, lmp's warning when the estimate is longer than the cutoff used) for
    /// neighbor cutoff `cutneighmax`.
    pub fn comm_cutoff(&self, cutneighmax: f64) -> (f64, Option<String>) {
        let maxbond = self.bond_cutoff_estimate();
        let mut cut = self.comm_cutoff.max(cutneighmax);
        let mut warn = None;
        if self.pair.is_none() && self.comm_cutoff == 0.0 {
            cut = cut.max(maxbond);
        } else if maxbond > cut {
            warn = Some(format!(
                "WARNING: Communication cutoff {cut} is shorter than a bond length based estimate of {maxbond}. This may lead to errors.\n"
            ));
        }
        (cut, warn)
    }

    /// The warnings lmp's `comm->setup()` prints at a run's setup.
    pub fn comm_setup_warnings(&mut self) {
        let (cut, warn) = self.comm_cutoff(self.neighbor.cutneighmax);
        if let Some(w) = warn {
            self.print(&w);
        }
        if self.comm_cutoff > 0.0 && cut > self.comm_cutoff {
            self.print(&format!(
                "WARNING: Communication cutoff adjusted to {cut}\n"
            ));
        }
    }
}
