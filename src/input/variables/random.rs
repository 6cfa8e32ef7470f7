//! The generators behind `random()` and `normal()`: Marsaglia's RANMAR (as LAMMPS's
//! `RanMars`) and the equal-style / atom-style pair the table holds.

use super::Variables;
use crate::api::{CmdError, CmdResult};

/// Marsaglia's RANMAR generator, the one LAMMPS's `RanMars` uses for `random()` and `normal()`.
#[derive(Debug, Clone)]
pub struct RanMars {
    u: [f64; 98],
    i97: usize,
    j97: usize,
    c: f64,
    cd: f64,
    cm: f64,
    second: Option<f64>,
}

impl RanMars {
    pub fn new(seed: i32) -> Self {
        let seed = seed.max(1);
        let ij = (seed - 1) / 30082;
        let kl = (seed - 1) - 30082 * ij;
        let mut i = (ij / 177) % 177 + 2;
        let mut j = ij % 177 + 2;
        let mut k = (kl / 169) % 178 + 1;
        let mut l = kl % 169;
        let mut u = [0.0; 98];
        for uu in u.iter_mut().skip(1) {
            let mut s = 0.0;
            let mut t = 0.5;
            for _ in 0..24 {
                let m = ((i * j) % 179) * k % 179;
                i = j;
                j = k;
                k = m;
                l = (53 * l + 1) % 169;
                if (l * m) % 64 >= 32 {
                    s += t;
                }
                t *= 0.5;
            }
            *uu = s;
        }
        let mut r = RanMars {
            u,
            i97: 97,
            j97: 33,
            c: 362436.0 / 16777216.0,
            cd: 7654321.0 / 16777216.0,
            cm: 16777213.0 / 16777216.0,
            second: None,
        };
        r.uniform();
        r
    }
    pub fn uniform(&mut self) -> f64 {
        let mut uni = self.u[self.i97] - self.u[self.j97];
        if uni < 0.0 {
            uni += 1.0;
        }
        self.u[self.i97] = uni;
        self.i97 -= 1;
        if self.i97 == 0 {
            self.i97 = 97;
        }
        self.j97 -= 1;
        if self.j97 == 0 {
            self.j97 = 97;
        }
        self.c -= self.cd;
        if self.c < 0.0 {
            self.c += self.cm;
        }
        uni -= self.c;
        if uni < 0.0 {
            uni += 1.0;
        }
        uni
    }
    pub fn gaussian(&mut self) -> f64 {
        if let Some(s) = self.second.take() {
            return s;
        }
        loop {
            let v1 = 2.0 * self.uniform() - 1.0;
            let v2 = 2.0 * self.uniform() - 1.0;
            let rsq = v1 * v1 + v2 * v2;
            if rsq < 1.0 && rsq != 0.0 {
                let fac = (-2.0 * rsq.ln() / rsq).sqrt();
                self.second = Some(v1 * fac);
                return v2 * fac;
            }
        }
    }
}

/// The two generators of LAMMPS's `Variable` class: `randomequal` for random()/normal() in
/// equal-style formulas (seeded with the seed of the first call), `randomatom` for atom-style
/// ones (seeded with seed + rank, rank 0 here). Each is created at its first use and then
/// draws on through every later evaluation, whatever seed later calls give.
#[derive(Default, Debug)]
pub struct RandomGens {
    pub equal: Option<RanMars>,
    pub atom: Option<RanMars>,
}

/// `new RanMars(lmp, seed)`: LAMMPS's seed check, then the generator.
pub fn ranmars_checked(seed: f64) -> CmdResult<RanMars> {
    // static_cast<int>: truncation toward zero (seeds beyond int range are out of range anyway)
    let s = seed.trunc();
    if !(1.0..=900_000_000.0).contains(&s) {
        return Err(CmdError::new(
            "Invalid seed for Marsaglia random # generator",
        ));
    }
    Ok(RanMars::new(s as i32))
}

impl Variables {
    /// One draw of random(lo,hi,seed) / normal(mu,sigma,seed) from the equal-style generator
    /// (Variable::math_function): the seed is read, and checked, only when it is created.
    pub(crate) fn draw_equal(&self, normal: bool, a: f64, b: f64, seed: f64) -> CmdResult<f64> {
        let mut g = self.random.borrow_mut();
        if g.equal.is_none() {
            if (seed.trunc() as i64) <= 0 {
                return Err(CmdError::new("Invalid math function in variable formula"));
            }
            g.equal = Some(ranmars_checked(seed)?);
        }
        let r = g.equal.as_mut().expect("just created");
        Ok(if normal {
            a + b * r.gaussian()
        } else {
            r.uniform() * (b - a) + a
        })
    }

    /// Whether the atom-style generator exists yet.
    pub(crate) fn atom_rng_seeded(&self) -> bool {
        self.random.borrow().atom.is_some()
    }

    /// Create the atom-style generator with `seed` + rank (rank 0) if it does not exist yet.
    pub(crate) fn seed_atom(&self, seed: f64) -> CmdResult {
        let mut g = self.random.borrow_mut();
        if g.atom.is_none() {
            if (seed.trunc() as i64) <= 0 {
                return Err(CmdError::new("Invalid math function in variable formula"));
            }
            g.atom = Some(ranmars_checked(seed)?);
        }
        Ok(())
    }

    /// One draw from the atom-style generator (seeded before).
    pub(crate) fn draw_atom(&self, normal: bool, a: f64, b: f64) -> CmdResult<f64> {
        let mut g = self.random.borrow_mut();
        let Some(r) = g.atom.as_mut() else {
            return Err(CmdError::new("Invalid math function in variable formula"));
        };
        Ok(if normal {
            a + b * r.gaussian()
        } else {
            r.uniform() * (b - a) + a
        })
    }
}
