//! Deck commands that build or edit the state once, between runs: `create_box`/`create_atoms`,
//! `lattice`, `region`, `read_data`/`write_data`, `set`, `velocity`, `group` and the
//! settings commands (`units`, `atom_style`, `neighbor`, `mass`, `timestep`, ...).

pub mod create;
pub mod data_file;
pub mod group_cmd;
pub mod group_dynamic;
pub mod lattice;
pub mod region;
pub mod restart;
pub mod set;
pub mod settings;
pub mod velocity;
