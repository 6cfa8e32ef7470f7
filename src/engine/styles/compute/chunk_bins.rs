//! The spatial bins of `compute chunk/atom bin/1d|2d|3d`: the bin layout over the box (LAMMPS
//! `setup_xyz_bins`), each bin's volume (`bin_volumes`) and the assignment of atoms to bins with
//! the discard rules (`atom2bin1d/2d/3d`), in LAMMPS's arithmetic.

use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Origin {
    Lower,
    Center,
    Upper,
    Coord,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    Box,
    Lattice,
    Reduced,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Discard {
    No,
    Mixed,
    Yes,
}

/// The bin settings of one compute (after lattice scaling) and the layout last set up.
#[derive(Debug, Clone)]
pub struct Bins {
    pub ndim: usize,
    pub dim: [usize; 3],
    pub originflag: [Origin; 3],
    pub origin: [f64; 3],
    pub delta: [f64; 3],
    pub invdelta: [f64; 3],
    /// per box dimension x/y/z: `bound` given as a coordinate
    pub min_coord: [bool; 3],
    pub minvalue: [f64; 3],
    pub max_coord: [bool; 3],
    pub maxvalue: [f64; 3],
    pub scale: Scale,
    pub offset: [f64; 3],
    pub nlayers: [usize; 3],
    /// bin centres, `ndim` per bin
    pub coord: Vec<[f64; 3]>,
}

impl Bins {
    pub fn new() -> Bins {
        Bins {
            ndim: 0,
            dim: [0; 3],
            originflag: [Origin::Lower; 3],
            origin: [0.0; 3],
            delta: [0.0; 3],
            invdelta: [0.0; 3],
            min_coord: [false; 3],
            minvalue: [0.0; 3],
            max_coord: [false; 3],
            maxvalue: [0.0; 3],
            scale: Scale::Lattice,
            offset: [0.0; 3],
            nlayers: [0; 3],
            coord: Vec::new(),
        }
    }

    /// Box bounds in the binning coordinates (reduced: 0..1).
    fn box_bounds(&self, sim: &Sim) -> ([f64; 3], [f64; 3], [f64; 3]) {
        if self.scale == Scale::Reduced {
            ([0.0; 3], [1.0; 3], [1.0; 3])
        } else {
            (sim.domain.boxlo, sim.domain.boxhi, sim.domain.prd())
        }
    }

    /// Lay the bins over the box (or the `bound` limits); returns the number of bins.
    pub fn setup(&mut self, sim: &Sim) -> CmdResult<usize> {
        let (mut binlo, mut binhi, _) = self.box_bounds(sim);
        for d in 0..3 {
            if self.min_coord[d] {
                binlo[d] = self.minvalue[d];
            }
            if self.max_coord[d] {
                binhi[d] = self.maxvalue[d];
            }
        }
        let mut nbins: u128 = 1;
        for m in 0..self.ndim {
            let idim = self.dim[m];
            match self.originflag[m] {
                Origin::Lower => self.origin[m] = binlo[idim],
                Origin::Upper => self.origin[m] = binhi[idim],
                Origin::Center => self.origin[m] = 0.5 * (binlo[idim] + binhi[idim]),
                Origin::Coord => {}
            }
            let (o, dl, inv) = (self.origin[m], self.delta[m], self.invdelta[m]);
            let lo = if o < binlo[idim] {
                let n = c_int((binlo[idim] - o) * inv);
                o + n as f64 * dl
            } else {
                let n = c_int((o - binlo[idim]) * inv);
                let mut lo = o - n as f64 * dl;
                if lo > binlo[idim] {
                    lo -= dl;
                }
                lo
            };
            let hi = if o < binhi[idim] {
                let n = c_int((binhi[idim] - o) * inv);
                let mut hi = o + n as f64 * dl;
                if hi < binhi[idim] {
                    hi += dl;
                }
                hi
            } else {
                let n = c_int((o - binhi[idim]) * inv);
                o - n as f64 * dl
            };
            if lo > hi {
                return Err(CmdError::new("Invalid bin bounds in compute chunk/atom"));
            }
            self.offset[m] = lo;
            let layers = c_int((hi - lo) * inv + 0.5);
            if layers <= 0 {
                // LAMMPS multiplies the negative count on and fails to allocate
                return Err(CmdError::new(format!(
                    "Invalid bin bounds in compute chunk/atom: {} bins of size {dl} do not fit in an int",
                    (hi - lo) * inv
                )));
            }
            self.nlayers[m] = layers as usize;
            nbins = nbins.saturating_mul(self.nlayers[m] as u128);
        }
        let nbins = u64::try_from(nbins).unwrap_or(u64::MAX);
        // the bin centres here, then per-bin sums in every fix or compute that reads the chunks
        crate::engine::system::alloc_guard(nbins, 24, "compute chunk/atom: bins")?;
        let nbins = nbins as usize;
        let centre = |m: usize, i: usize| self.offset[m] + (i as f64 + 0.5) * self.delta[m];
        let mut coord = Vec::with_capacity(nbins);
        let n = self.nlayers;
        match self.ndim {
            1 => (0..n[0]).for_each(|i| coord.push([centre(0, i), 0.0, 0.0])),
            2 => {
                for i in 0..n[0] {
                    for j in 0..n[1] {
                        coord.push([centre(0, i), centre(1, j), 0.0]);
                    }
                }
            }
            _ => {
                for i in 0..n[0] {
                    for j in 0..n[1] {
                        for k in 0..n[2] {
                            coord.push([centre(0, i), centre(1, j), centre(2, k)]);
                        }
                    }
                }
            }
        }
        self.coord = coord;
        Ok(nbins)
    }

    /// The volume of one bin (all bins are equal): LAMMPS `bin_volumes` for bin/1d/2d/3d.
    pub fn volume(&self, sim: &Sim) -> f64 {
        let prd = sim.domain.prd();
        let mut v = if sim.domain.dimension == 3 {
            prd[0] * prd[1] * prd[2]
        } else {
            prd[0] * prd[1]
        };
        let p = if self.scale == Scale::Reduced {
            [1.0; 3]
        } else {
            prd
        };
        for m in 0..self.ndim {
            v *= self.delta[m] / p[self.dim[m]];
        }
        v
    }

    /// Assign each not-excluded owned atom its bin (1-based) into `ichunk`, excluding atoms the
    /// discard rule drops. In reduced units the positions go through LAMMPS's x2lamda/lamda2x
    /// round trip, as LAMMPS's binning converts the atoms' coordinates in place.
    pub fn assign(
        &self,
        sim: &mut Sim,
        discard: Discard,
        ichunk: &mut [i64],
        exclude: &mut [bool],
    ) {
        let nlocal = sim.atoms.nlocal;
        let (boxlo, boxhi, prd) = self.box_bounds(sim);
        let reduced = self.scale == Scale::Reduced;
        let (dlo, dprd) = (sim.domain.boxlo, sim.domain.prd());
        let hinv = [1.0 / dprd[0], 1.0 / dprd[1], 1.0 / dprd[2]];
        let lamda = |x: [f64; 3]| -> [f64; 3] {
            let d = [x[0] - dlo[0], x[1] - dlo[1], x[2] - dlo[2]];
            [
                hinv[0] * d[0] + 0.0 * d[1] + 0.0 * d[2],
                hinv[1] * d[1] + 0.0 * d[2],
                hinv[2] * d[2],
            ]
        };
        let periodic = [
            sim.domain.periodic(0),
            sim.domain.periodic(1),
            sim.domain.periodic(2),
        ];
        for i in 0..nlocal {
            if exclude[i] {
                continue;
            }
            let x = if reduced {
                lamda(sim.atoms.x[i])
            } else {
                sim.atoms.x[i]
            };
            let mut ibin = 0usize;
            let mut keep = true;
            for m in 0..self.ndim {
                let idim = self.dim[m];
                let mut xr = x[idim];
                if periodic[idim] {
                    if xr < boxlo[idim] {
                        xr += prd[idim];
                    }
                    if xr >= boxhi[idim] {
                        xr -= prd[idim];
                    }
                }
                let mut b = ((xr - self.offset[m]) * self.invdelta[m]) as i32 as i64;
                if xr < self.offset[m] {
                    b -= 1;
                }
                let top = self.nlayers[m] as i64 - 1;
                match discard {
                    Discard::Mixed => {
                        if !self.min_coord[idim] {
                            b = b.max(0);
                        } else if b < 0 {
                            keep = false;
                        }
                        if keep {
                            if !self.max_coord[idim] {
                                b = b.min(top);
                            } else if b > top {
                                keep = false;
                            }
                        }
                    }
                    Discard::No => b = b.max(0).min(top),
                    Discard::Yes => keep = b >= 0 && b <= top,
                }
                if !keep {
                    break;
                }
                ibin = ibin * self.nlayers[m] + b as usize;
            }
            if keep {
                ichunk[i] = ibin as i64 + 1;
            } else {
                exclude[i] = true;
            }
        }
        if reduced {
            // lamda2x(x2lamda(x)): the positions LAMMPS leaves behind
            for i in 0..nlocal {
                let l = lamda(sim.atoms.x[i]);
                let x = &mut sim.atoms.x[i];
                x[0] = dprd[0] * l[0] + 0.0 * l[1] + 0.0 * l[2] + dlo[0];
                x[1] = dprd[1] * l[1] + 0.0 * l[2] + dlo[1];
                x[2] = dprd[2] * l[2] + dlo[2];
            }
        }
    }
}

impl Default for Bins {
    fn default() -> Self {
        Self::new()
    }
}

/// C++ `static_cast<int>(x)` as LAMMPS's x86-64 build computes it (cvttsd2si): truncation, and
/// INT_MIN for NaN or a value out of int range (Rust's `as` saturates instead).
fn c_int(x: f64) -> i32 {
    if x.is_nan() || x >= 2147483648.0 || x <= -2147483649.0 {
        i32::MIN
    } else {
        x as i32
    }
}
