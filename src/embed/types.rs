//! Constants of LAMMPS's library interface that the session answers with.

/// LAMMPS's data-type constants (`LAMMPS_INT`, …) as the library interface numbers them.
pub mod dtype {
    pub const INT: i32 = 0;
    pub const INT_2D: i32 = 1;
    pub const DOUBLE: i32 = 2;
    pub const DOUBLE_2D: i32 = 3;
    pub const INT64: i32 = 4;
    pub const INT64_2D: i32 = 5;
    pub const STRING: i32 = 6;
}
