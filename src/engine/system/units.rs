//! Unit styles: the constants the SPH/LSM subset needs (LAMMPS `update.cpp` set_units).

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Units {
    pub name: &'static str,
    pub boltz: f64,
    pub mvv2e: f64,
    pub ftm2v: f64,
    pub nktv2p: f64,
    pub dt: f64,
    pub skin: f64,
    /// lj: lattice scale is a reduced density; others: a lattice constant.
    pub lattice_is_density: bool,
    /// Thermo normalisation default.
    pub norm: bool,
}

impl Units {
    pub fn lookup(name: &str) -> Option<Units> {
        let u = match name {
            "lj" => Units {
                name: "lj",
                boltz: 1.0,
                mvv2e: 1.0,
                ftm2v: 1.0,
                nktv2p: 1.0,
                dt: 0.005,
                skin: 0.3,
                lattice_is_density: true,
                norm: true,
            },
            "si" => Units {
                name: "si",
                boltz: 1.3806504e-23,
                mvv2e: 1.0,
                ftm2v: 1.0,
                nktv2p: 1.0,
                dt: 1.0e-8,
                skin: 0.001,
                lattice_is_density: false,
                norm: false,
            },
            "cgs" => Units {
                name: "cgs",
                boltz: 1.3806504e-16,
                mvv2e: 1.0,
                ftm2v: 1.0,
                nktv2p: 1.0,
                dt: 1.0e-8,
                skin: 0.1,
                lattice_is_density: false,
                norm: false,
            },
            "micro" => Units {
                name: "micro",
                boltz: 1.3806504e-8,
                mvv2e: 1.0,
                ftm2v: 1.0,
                nktv2p: 1.0,
                dt: 2.0,
                skin: 0.1,
                lattice_is_density: false,
                norm: false,
            },
            "nano" => Units {
                name: "nano",
                boltz: 0.013806504,
                mvv2e: 1.0,
                ftm2v: 1.0,
                nktv2p: 1.0,
                dt: 0.00045,
                skin: 0.1,
                lattice_is_density: false,
                norm: false,
            },
            "metal" => Units {
                name: "metal",
                boltz: 8.617343e-5,
                mvv2e: 1.0364269e-4,
                ftm2v: 1.0 / 1.0364269e-4,
                nktv2p: 1.6021765e6,
                dt: 0.001,
                skin: 2.0,
                lattice_is_density: false,
                norm: false,
            },
            "real" => Units {
                name: "real",
                boltz: 0.0019872067,
                mvv2e: 48.88821291 * 48.88821291,
                ftm2v: 1.0 / 48.88821291 / 48.88821291,
                nktv2p: 68568.415,
                dt: 1.0,
                skin: 2.0,
                lattice_is_density: false,
                norm: false,
            },
            _ => return None,
        };
        Some(u)
    }
}

impl Default for Units {
    fn default() -> Self {
        Units::lookup("lj").expect("lj units")
    }
}
