//! The state every step touches and the machinery that moves it: atoms (structure of arrays),
//! the box and its boundaries, region geometry, ghost-atom communication, neighbor lists, unit
//! systems, groups, rigid-body inertia, the per-stage timers and the memory guard for
//! deck-sized allocations. Nothing here parses a deck command.

pub mod atoms;
pub mod awake;
mod bins;
pub mod comm;
pub mod domain;
pub mod group;
pub mod inertia;
pub mod interrupt;
pub mod memory;
pub mod neighbor;
pub mod neighlist;
pub mod region;
pub mod region_surface;
pub mod restart_io;
pub mod stretch;
pub mod sublists;
pub mod timer;
pub mod units;
pub mod vec3;

pub use memory::alloc_guard;

/// Below this many atoms a per-atom loop stays on one thread: rayon's hand-off costs more
/// than the split saves (measured on water_collapse, 15k atoms: integrators, force clear and
/// the opt packs split from here gave 2 threads 1.10 -> 0.92 s).
pub const PAR_ATOMS: usize = 8_192;
