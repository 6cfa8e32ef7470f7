//! Pair styles: registry (deck name → constructor) and the shared machinery.

pub mod accum;
pub mod api;
pub mod dag;
pub mod fuse_heat;
pub mod gather;
pub mod half_loop;
pub mod hybrid;
pub mod kernel;
pub mod lj_cut;
pub mod mix_table;
pub mod mixing;
pub mod morse;
pub mod real;
pub mod soft;
pub mod sph_coeffs;
pub mod sph_heatconduction;
pub mod sph_idealgas;
pub mod sph_lj;
pub mod sph_rhosum;
pub mod sph_taitwater;
pub mod sph_taitwater_morris;
pub mod sym;
pub mod virial_atom;
pub mod zero;

use crate::api::CmdResult;
use api::PairStyle;

pub struct PairEntry {
    pub name: &'static str,
    pub doc: &'static str,
    pub create: fn() -> Box<dyn PairStyle>,
}

static REGISTRY: &[PairEntry] = &[
    PairEntry {
        name: "sph/taitwater",
        doc: "SPH Tait EOS + Monaghan artificial viscosity",
        create: || Box::<sph_taitwater::SphTaitwater>::default(),
    },
    PairEntry {
        name: "sph/taitwater/morris",
        doc: "SPH Tait EOS + Morris laminar viscosity",
        create: || Box::<sph_taitwater_morris::SphTaitwaterMorris>::default(),
    },
    PairEntry {
        name: "sph/rhosum",
        doc: "SPH density by kernel summation (quadric kernel) every N steps",
        create: || Box::<sph_rhosum::SphRhoSum>::default(),
    },
    PairEntry {
        name: "sph/heatconduction",
        doc: "SPH diffusion of esph (heat or concentration)",
        create: || Box::<sph_heatconduction::SphHeatConduction>::default(),
    },
    PairEntry {
        name: "sph/idealgas",
        doc: "SPH ideal gas EOS + Monaghan artificial viscosity",
        create: || Box::<sph_idealgas::SphIdealGas>::default(),
    },
    PairEntry {
        name: "sph/lj",
        doc: "SPH Lennard-Jones EOS (Ree 1980) + Monaghan artificial viscosity",
        create: || Box::<sph_lj::SphLj>::default(),
    },
    PairEntry {
        name: "soft",
        doc: "soft cosine repulsion E = A[1+cos(pi r/rc)]",
        create: || Box::<soft::Soft>::default(),
    },
    PairEntry {
        name: "lj/cut",
        doc: "Lennard-Jones 12-6: pair_coeff I J epsilon sigma [rc] (pair_modify shift, mix)",
        create: || Box::<lj_cut::LjCut>::default(),
    },
    PairEntry {
        name: "morse",
        doc: "Morse: pair_coeff I J D0 alpha r0 [rc] (pair_modify shift)",
        create: || Box::<morse::Morse>::default(),
    },
    PairEntry {
        name: "zero",
        doc: "no interaction; only a cutoff for the neighbor list",
        create: || Box::<zero::Zero>::default(),
    },
    PairEntry {
        name: "hybrid",
        doc: "one sub-style per type pair",
        create: || Box::new(hybrid::Hybrid::new(false)),
    },
    PairEntry {
        name: "hybrid/overlay",
        doc: "several sub-styles per type pair, summed",
        create: || Box::new(hybrid::Hybrid::new(true)),
    },
];

pub fn registry() -> &'static [PairEntry] {
    REGISTRY
}

pub fn create(name: &str) -> CmdResult<Box<dyn PairStyle>> {
    if let Some(e) = REGISTRY.iter().find(|e| e.name == name) {
        return Ok((e.create)());
    }
    Err(crate::input::unsupported::unsupported_style(
        "pair_style",
        name,
        REGISTRY.iter().map(|e| e.name),
    ))
}

pub fn is_style_name(name: &str) -> bool {
    REGISTRY.iter().any(|e| e.name == name)
        || crate::input::unsupported::is_lammps_only("pair_style", name)
}
