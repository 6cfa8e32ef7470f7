//! LAMMPS's Park–Miller generator (`RanPark`) with Marsaglia polar gaussians, which
//! create_atoms, delete_atoms, displace_atoms, set and velocity draw from (same seeds give the
//! same streams as lmp).

use crate::engine::system::atoms::V3;

/// LAMMPS `RanPark`: minimal-standard Park–Miller with Marsaglia polar gaussians.
#[derive(Debug, Clone)]
pub struct RanPark {
    pub seed: i32,
    save: bool,
    second: f64,
}

const IA: i32 = 16807;
const IM: i32 = 2147483647;
const AM: f64 = 1.0 / IM as f64;
const IQ: i32 = 127773;
const IR: i32 = 2836;

impl RanPark {
    pub fn new(seed: i32) -> Self {
        RanPark {
            seed,
            save: false,
            second: 0.0,
        }
    }
    pub fn uniform(&mut self) -> f64 {
        let k = self.seed / IQ;
        self.seed = IA
            .wrapping_mul(self.seed - k * IQ)
            .wrapping_sub(IR.wrapping_mul(k));
        if self.seed < 0 {
            self.seed += IM;
        }
        AM * self.seed as f64
    }
    pub fn gaussian(&mut self) -> f64 {
        if self.save {
            self.save = false;
            return self.second;
        }
        let (v1, v2, rsq) = loop {
            let v1 = 2.0 * self.uniform() - 1.0;
            let v2 = 2.0 * self.uniform() - 1.0;
            let rsq = v1 * v1 + v2 * v2;
            if rsq < 1.0 && rsq != 0.0 {
                break (v1, v2, rsq);
            }
        };
        let fac = (-2.0 * rsq.ln() / rsq).sqrt();
        self.second = v1 * fac;
        self.save = true;
        v2 * fac
    }
    /// Reseed from a base seed and a coordinate (hash of their bytes), then warm up 5 draws.
    pub fn reset(&mut self, ibase: i32, coord: V3) {
        let mut hash: u32 = 0;
        let mut mix = |b: u8| {
            // LAMMPS hashes `char` values, which are signed on x86
            hash = hash.wrapping_add((b as i8) as i32 as u32);
            hash = hash.wrapping_add(hash << 10);
            hash ^= hash >> 6;
        };
        for b in ibase.to_ne_bytes() {
            mix(b);
        }
        for c in coord {
            for b in c.to_ne_bytes() {
                mix(b);
            }
        }
        hash = hash.wrapping_add(hash << 3);
        hash ^= hash >> 11;
        hash = hash.wrapping_add(hash << 15);
        self.seed = (hash & 0x7ffffff) as i32;
        if self.seed == 0 {
            self.seed = 1;
        }
        for _ in 0..5 {
            self.uniform();
        }
        self.save = false;
    }
}

#[cfg(test)]
mod tests {
    use super::RanPark;

    #[test]
    fn ranpark_stream() {
        // Park–Miller minimal standard: seed 1 → 16807
        let mut r = RanPark::new(1);
        let u = r.uniform();
        assert_eq!(r.seed, 16807);
        assert!((u - 16807.0 / 2147483647.0).abs() < 1e-18);
    }
}
