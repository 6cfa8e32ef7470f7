//! The simulation box: bounds, boundary codes (p f s m), dimension, periodic wrapping with
//! image flags, shrink-wrapping, and the lattice spacings used by `units lattice`.

use crate::engine::system::atoms::{Atoms, V3};

/// LAMMPS `SMALL` for shrink-wrapped boxes.
const SMALL: f64 = 1.0e-4;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    Periodic,
    Fixed,
    Shrink,
    ShrinkMin,
}

impl Bound {
    pub fn letter(self) -> char {
        match self {
            Bound::Periodic => 'p',
            Bound::Fixed => 'f',
            Bound::Shrink => 's',
            Bound::ShrinkMin => 'm',
        }
    }
}

#[derive(Debug, Clone)]
pub struct Domain {
    pub dimension: usize,
    /// The dimension as the `dimension` command last set it (3 at startup). LAMMPS creates
    /// thermo_temp at startup with extra/dof = the dimension then and resets it only in the
    /// `dimension` command, so after `read_restart` of a 2-D file (which sets the dimension
    /// itself) thermo_temp keeps extra/dof 3: dof = 2N − 3.
    pub dimension_cmd: usize,
    pub boundary: [[Bound; 2]; 3],
    pub box_exist: bool,
    pub boxlo: V3,
    pub boxhi: V3,
    pub small: V3,
    /// For `m` boundaries: the box never shrinks past these.
    pub minlo: V3,
    pub minhi: V3,
    /// Lattice spacings (1 with `lattice none`).
    pub xlattice: f64,
    pub ylattice: f64,
    pub zlattice: f64,
    pub lattice_defined: bool,
}

impl Default for Domain {
    fn default() -> Self {
        Domain {
            dimension: 3,
            dimension_cmd: 3,
            boundary: [[Bound::Periodic; 2]; 3],
            box_exist: false,
            boxlo: [-0.5; 3],
            boxhi: [0.5; 3],
            small: [0.0; 3],
            minlo: [0.0; 3],
            minhi: [0.0; 3],
            xlattice: 1.0,
            ylattice: 1.0,
            zlattice: 1.0,
            lattice_defined: false,
        }
    }
}

impl Domain {
    pub fn periodic(&self, d: usize) -> bool {
        self.boundary[d][0] == Bound::Periodic
    }
    pub fn prd(&self) -> V3 {
        [
            self.boxhi[0] - self.boxlo[0],
            self.boxhi[1] - self.boxlo[1],
            self.boxhi[2] - self.boxlo[2],
        ]
    }
    pub fn nonperiodic_shrink(&self) -> bool {
        self.boundary.iter().any(|b| {
            matches!(b[0], Bound::Shrink | Bound::ShrinkMin)
                || matches!(b[1], Bound::Shrink | Bound::ShrinkMin)
        })
    }
    /// Volume (area in 2D).
    pub fn volume(&self) -> f64 {
        let p = self.prd();
        if self.dimension == 2 {
            p[0] * p[1]
        } else {
            p[0] * p[1] * p[2]
        }
    }
    pub fn lattice_scale(&self) -> V3 {
        [self.xlattice, self.ylattice, self.zlattice]
    }

    /// Parse `boundary x y z` words.
    pub fn set_boundary(&mut self, words: &[String]) -> Result<(), String> {
        if words.len() != 3 {
            return Err("Illegal boundary command: expected 3 words".into());
        }
        for (d, w) in words.iter().enumerate() {
            let cs: Vec<char> = w.chars().collect();
            let pair = match cs.len() {
                1 => [cs[0], cs[0]],
                2 => [cs[0], cs[1]],
                _ => return Err(format!("Unknown boundary keyword: {w}")),
            };
            for (s, c) in pair.iter().enumerate() {
                self.boundary[d][s] = match c {
                    'p' => Bound::Periodic,
                    'f' => Bound::Fixed,
                    's' => Bound::Shrink,
                    'm' => Bound::ShrinkMin,
                    _ => return Err(format!("Unknown boundary keyword: {w}")),
                };
            }
            if (self.boundary[d][0] == Bound::Periodic) != (self.boundary[d][1] == Bound::Periodic)
            {
                return Err("Both sides of boundary must be periodic".into());
            }
        }
        Ok(())
    }

    /// create_box / read_data: set the box and pre-expand shrink-wrapped sides.
    pub fn set_initial_box(&mut self, lo: V3, hi: V3, expand: bool) -> Result<(), String> {
        for d in 0..3 {
            if lo[d] >= hi[d] {
                return Err("Box bounds are invalid or missing".into());
            }
        }
        self.boxlo = lo;
        self.boxhi = hi;
        for d in 0..3 {
            self.small[d] = SMALL * (hi[d] - lo[d]);
        }
        if expand {
            for d in 0..3 {
                match self.boundary[d][0] {
                    Bound::Shrink => self.boxlo[d] -= self.small[d],
                    Bound::ShrinkMin => self.minlo[d] = self.boxlo[d],
                    _ => {}
                }
                match self.boundary[d][1] {
                    Bound::Shrink => self.boxhi[d] += self.small[d],
                    Bound::ShrinkMin => self.minhi[d] = self.boxhi[d],
                    _ => {}
                }
            }
        }
        self.box_exist = true;
        Ok(())
    }

    /// Shrink-wrap: reset non-periodic `s`/`m` sides to the extent of the owned atoms.
    pub fn reset_box(&mut self, atoms: &Atoms) {
        if !self.nonperiodic_shrink() || atoms.nlocal == 0 {
            return;
        }
        let mut mn = [f64::INFINITY; 3];
        let mut mx = [f64::NEG_INFINITY; 3];
        for x in &atoms.x[..atoms.nlocal] {
            for d in 0..3 {
                mn[d] = mn[d].min(x[d]);
                mx[d] = mx[d].max(x[d]);
            }
        }
        for d in 0..3 {
            if self.periodic(d) {
                continue;
            }
            match self.boundary[d][0] {
                Bound::Shrink => self.boxlo[d] = mn[d] - self.small[d],
                Bound::ShrinkMin => self.boxlo[d] = (mn[d] - self.small[d]).min(self.minlo[d]),
                _ => {}
            }
            match self.boundary[d][1] {
                Bound::Shrink => self.boxhi[d] = mx[d] + self.small[d],
                Bound::ShrinkMin => self.boxhi[d] = (mx[d] + self.small[d]).max(self.minhi[d]),
                _ => {}
            }
        }
    }

    /// Wrap owned atoms into the periodic box, updating image flags (LAMMPS Domain::pbc): one
    /// period at most per call, as LAMMPS, so an atom that moved further than a box length
    /// since the last reneighboring stays outside and `exchange` loses it. A NaN or infinite
    /// coordinate is LAMMPS's error "Non-numeric atom coords - simulation unstable".
    pub fn pbc(&self, atoms: &mut Atoms) -> crate::api::CmdResult {
        if !atoms.x[..atoms.nlocal]
            .iter()
            .all(|x| x.iter().all(|c| c.is_finite()))
        {
            return Err(crate::api::CmdError::new(
                "Non-numeric atom coords - simulation unstable",
            ));
        }
        let prd = self.prd();
        for i in 0..atoms.nlocal {
            for d in 0..3 {
                if !self.periodic(d) {
                    continue;
                }
                let x = &mut atoms.x[i][d];
                if *x < self.boxlo[d] {
                    *x += prd[d];
                    atoms.image[i][d] -= 1;
                }
                if *x >= self.boxhi[d] {
                    *x -= prd[d];
                    *x = x.max(self.boxlo[d]);
                    atoms.image[i][d] += 1;
                }
            }
        }
        Ok(())
    }

    /// Unwrapped coordinates x + image·L.
    #[inline]
    pub fn unmap(&self, x: V3, image: [i32; 3]) -> V3 {
        let p = self.prd();
        [
            x[0] + image[0] as f64 * p[0],
            x[1] + image[1] as f64 * p[1],
            x[2] + image[2] as f64 * p[2],
        ]
    }

    /// Closest image of a separation vector (periodic dims only).
    #[inline]
    pub fn minimum_image(&self, mut dx: V3) -> V3 {
        let p = self.prd();
        for d in 0..3 {
            if self.periodic(d) {
                if dx[d].abs() > 0.5 * p[d] {
                    if dx[d] < 0.0 {
                        while dx[d] < -0.5 * p[d] {
                            dx[d] += p[d];
                        }
                    } else {
                        while dx[d] > 0.5 * p[d] {
                            dx[d] -= p[d];
                        }
                    }
                }
            }
        }
        dx
    }

    /// Map a point into the periodic box, returning the image shift (LAMMPS Domain::remap).
    pub fn remap(&self, x: &mut V3, image: &mut [i32; 3]) {
        let p = self.prd();
        for d in 0..3 {
            if !self.periodic(d) {
                continue;
            }
            while x[d] < self.boxlo[d] {
                x[d] += p[d];
                image[d] -= 1;
            }
            while x[d] >= self.boxhi[d] {
                x[d] -= p[d];
                image[d] += 1;
            }
            x[d] = x[d].max(self.boxlo[d]);
        }
    }

    /// Whether a point lies in the box for atom creation (lo ≤ x < hi per dim).
    pub fn inside(&self, x: &V3) -> bool {
        (0..3).all(|d| x[d] >= self.boxlo[d] && x[d] < self.boxhi[d])
    }

    /// Boundary string for dump headers ("pp pp ff").
    pub fn boundary_string(&self) -> String {
        (0..3)
            .map(|d| {
                format!(
                    "{}{}",
                    self.boundary[d][0].letter(),
                    self.boundary[d][1].letter()
                )
            })
            .collect::<Vec<_>>()
            .join(" ")
    }
}
