//! Reading LAMMPS-format logs and dumps, and comparing two runs.
