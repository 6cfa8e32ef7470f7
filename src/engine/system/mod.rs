//! The state every step touches and the machinery that moves it: atoms (structure of arrays),
//! the box and its boundaries, ghost-atom communication, neighbor lists, unit systems, groups
//! and the per-stage timers. Nothing here parses a deck command.

pub mod atoms;
pub mod comm;
pub mod domain;
pub mod group;
pub mod neighbor;
pub mod region;
pub mod timer;
pub mod units;
