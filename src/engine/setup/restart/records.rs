//! The per-atom records of a restart file (AtomVec pack_restart/unpack_restart of the sph,
//! bond and hybrid styles): the record type, integers in double slots (ubuf), packed image
//! flags, and the unpacking of one PERPROC block.

use crate::engine::system::atoms::Bond;

const IMGMAX: i32 = 512;
const IMGMASK: i64 = 1023;

pub fn pack_image(im: [i32; 3]) -> i64 {
    let f = |v: i32| ((v + IMGMAX) as i64) & IMGMASK;
    f(im[0]) | (f(im[1]) << 10) | (f(im[2]) << 20)
}

pub fn unpack_image(v: i64) -> [i32; 3] {
    [
        (v & IMGMASK) as i32 - IMGMAX,
        ((v >> 10) & IMGMASK) as i32 - IMGMAX,
        ((v >> 20) & IMGMASK) as i32 - IMGMAX,
    ]
}

/// An integer stored in a double slot (LAMMPS ubuf: the bits, not the value).
pub fn ubuf(v: i64) -> f64 {
    f64::from_bits(v as u64)
}
pub fn unubuf(d: f64) -> i64 {
    d.to_bits() as i64
}

/// One atom as stored in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct AtomRec {
    pub x: [f64; 3],
    pub tag: i64,
    pub typ: i64,
    pub mask: u32,
    pub image: [i32; 3],
    pub v: [f64; 3],
    pub rho: f64,
    pub esph: f64,
    pub cv: f64,
    pub vest: [f64; 3],
    pub molecule: i64,
    pub bonds: Vec<Bond>,
    /// The per-atom fix values after the style's fields (each set led by its count).
    pub extra: Vec<f64>,
}

pub fn unpack_atoms(buf: &[f64], fields: &[&str], out: &mut Vec<AtomRec>) -> Result<(), String> {
    let mut m = 0;
    while m < buf.len() {
        let size = buf[m];
        if !(size >= 11.0 && size.fract() == 0.0 && (m as f64 + size) <= buf.len() as f64) {
            return Err(format!("corrupt per-atom record size {size} at value {m}"));
        }
        let rec = &buf[m..m + size as usize];
        let mut k = 11;
        let mut take = |n: usize| -> Result<&[f64], String> {
            if k + n > rec.len() {
                return Err(format!("per-atom record at value {m} is too short"));
            }
            let s = &rec[k..k + n];
            k += n;
            Ok(s)
        };
        let mut a = AtomRec {
            x: [rec[1], rec[2], rec[3]],
            tag: unubuf(rec[4]),
            typ: unubuf(rec[5]),
            mask: unubuf(rec[6]) as u32,
            image: unpack_image(unubuf(rec[7])),
            v: [rec[8], rec[9], rec[10]],
            rho: 0.0,
            esph: 0.0,
            cv: 1.0,
            vest: [0.0; 3],
            molecule: 0,
            bonds: Vec::new(),
            extra: Vec::new(),
        };
        for f in fields {
            if *f == "sph" {
                let s = take(6)?;
                a.rho = s[0];
                a.esph = s[1];
                a.cv = s[2];
                a.vest = [s[3], s[4], s[5]];
            } else {
                let s = take(2)?;
                a.molecule = unubuf(s[0]);
                let nb = unubuf(s[1]);
                if nb < 0 || nb as usize > rec.len() {
                    return Err(format!("corrupt bond count {nb} for atom {}", a.tag));
                }
                let nb = nb as usize;
                let types: Vec<i64> = take(nb)?.iter().map(|&d| unubuf(d)).collect();
                let partners: Vec<i64> = take(nb)?.iter().map(|&d| unubuf(d)).collect();
                a.bonds = types
                    .iter()
                    .zip(&partners)
                    .map(|(&t, &p)| Bond {
                        btype: t as i32,
                        partner: p,
                    })
                    .collect();
            }
        }
        a.extra = rec[k..].to_vec();
        out.push(a);
        m += size as usize;
    }
    Ok(())
}
