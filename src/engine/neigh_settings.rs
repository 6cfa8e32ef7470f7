//! The `neighbor` and `neigh_modify` settings of a simulation.

/// Neighbor settings (`neighbor`, `neigh_modify`).
#[derive(Debug, Clone)]
pub struct NeighSettings {
    pub skin: f64,
    pub skin_set: bool,
    pub every: u64,
    pub delay: u64,
    pub check: bool,
    pub once: bool,
    pub exclude_types: Vec<(usize, usize)>,
    pub exclude_groups: Vec<(u32, u32)>,
    pub exclude_mol_intra: Vec<u32>,
    pub exclude_mol_inter: Vec<u32>,
    pub binsize_user: f64,
    /// `neigh_modify one` / `page` (LAMMPS oneatom, pgsize): a row longer than `one` is
    /// LAMMPS's "Neighbor list overflow" error, and `page` must be at least 10× `one`
    pub one: i64,
    pub page: i64,
}

impl Default for NeighSettings {
    fn default() -> Self {
        NeighSettings {
            skin: 0.3,
            skin_set: false,
            every: 1,
            delay: 0,
            check: true,
            once: false,
            exclude_types: Vec::new(),
            exclude_groups: Vec::new(),
            exclude_mol_intra: Vec::new(),
            exclude_mol_inter: Vec::new(),
            binsize_user: 0.0,
            one: 2000,
            page: 100000,
        }
    }
}
