//! Deck commands that build or edit the state once, between runs: `create_box`,
//! `create_atoms`, `delete_atoms`, `displace_atoms`, `lattice`, `region`, `read_data`,
//! `write_data`, `set`, `velocity`, `group` and the settings commands (`units`,
//! `atom_style`, `neighbor`, `mass`, `timestep`, ...). A command's file carries its name.

pub mod create_atoms;
pub mod create_box;
pub mod data_file;
pub mod delete_atoms;
pub mod displace_atoms;
pub mod group_cmd;
pub mod group_dynamic;
pub mod lattice;
pub mod random;
pub mod read_data;
pub mod region;
pub mod restart;
pub mod set;
pub mod settings;
pub mod velocity;
pub mod write_data;
