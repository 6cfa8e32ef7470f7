//! Periodic ghost atoms on one process, as LAMMPS's `comm->borders()`, forward and reverse
//! communication do it: ghosts are images of owned atoms within the ghost cutoff of a periodic
//! face; forward comm refreshes their x, v, vest, rho, esph; reverse comm adds their f, drho,
//! desph into the owners (newton on).

use crate::engine::system::atoms::{Atoms, V3};
use crate::engine::system::domain::Domain;
use rayon::prelude::*;

/// Ghosts per parallel chunk of forward and reverse comm; fewer ghosts than
/// `system::PAR_ATOMS` (or one thread) stay on the calling thread. Every split gives the same
/// bits: forward comm copies, and reverse comm keeps each owner's sum in LAMMPS's order.
const CHUNK: usize = 4096;

fn par_ghosts(atoms: &Atoms) -> bool {
    atoms.ghost_src.len() >= crate::engine::system::PAR_ATOMS && rayon::current_num_threads() > 1
}

/// Create ghost images of owned atoms (and of earlier ghosts, for edges and corners) within
/// `cutghost` of each periodic face. Fields are copied as they are now (vest included: the
/// setup quirk of spec §4.4 follows from this).
///
/// Each swap's images are counted first and room is made for exactly them: the memory a
/// run's setup checked the ghosts against (`memory::ghost_guard`, an upper bound of the same
/// bytes per ghost) is then what they take, not up to twice that after a doubling.
pub fn borders(atoms: &mut Atoms, domain: &Domain, cutghost: f64) {
    atoms.clear_ghosts();
    let prd = domain.prd();
    let mut swaps = Vec::with_capacity(3);
    for d in 0..3 {
        if !domain.periodic(d) || (d == 2 && domain.dimension == 2) {
            continue;
        }
        let (lo, hi) = (domain.boxlo[d], domain.boxhi[d]);
        let n = atoms.nall();
        // number of periodic images needed when the cutoff exceeds the box length
        let nrep = (cutghost / prd[d]).ceil().max(1.0) as i32;
        // the k-th images of a coordinate xi: the shift k·L, whether the image at +k·L lands
        // within cutghost above hi, whether the one at −k·L lands within it below lo
        let images = |xi: f64, k: i32| {
            let s = k as f64 * prd[d];
            (s, xi + s < hi + cutghost, xi - s >= lo - cutghost)
        };
        let new: usize = (0..n)
            .flat_map(|i| (1..=nrep).map(move |k| (i, k)))
            .map(|(i, k)| {
                let (_, up, down) = images(atoms.x[i][d], k);
                usize::from(up) + usize::from(down)
            })
            .sum();
        atoms.reserve_ghosts(new);
        for i in 0..n {
            let (src, base) = if i < atoms.nlocal {
                (i, [0.0; 3])
            } else {
                let g = i - atoms.nlocal;
                (atoms.ghost_src[g], atoms.ghost_shift[g])
            };
            for k in 1..=nrep {
                let (s, up, down) = images(atoms.x[i][d], k);
                if up {
                    let mut sh = base;
                    sh[d] += s;
                    atoms.push_ghost(i, src, sh);
                }
                if down {
                    let mut sh = base;
                    sh[d] -= s;
                    atoms.push_ghost(i, src, sh);
                }
            }
        }
        swaps.push(atoms.ghost_src.len());
    }
    atoms.ghost_swaps = swaps;
}

/// Refresh ghost positions and the fields SPH styles read (LAMMPS forward comm of atom_style sph).
pub fn forward(atoms: &mut Atoms) {
    let nlocal = atoms.nlocal;
    let par = par_ghosts(atoms);
    let Atoms {
        ghost_src,
        ghost_shift,
        x,
        v,
        vest,
        rho,
        esph,
        ..
    } = atoms;
    let (x0, xg) = x.split_at_mut(nlocal);
    let (v0, vg) = v.split_at_mut(nlocal);
    let (vest0, vestg) = vest.split_at_mut(nlocal);
    let (rho0, rhog) = rho.split_at_mut(nlocal);
    let (esph0, esphg) = esph.split_at_mut(nlocal);
    // the ghosts from `g0` on, one slice each (a ghost's source is an owned atom)
    let copy = |g0: usize, xg: &mut [V3], vg: &mut [V3], vestg: &mut [V3], rg: &mut [f64]| {
        for l in 0..xg.len() {
            let (s, sh) = (ghost_src[g0 + l], ghost_shift[g0 + l]);
            let xs = x0[s];
            xg[l] = [xs[0] + sh[0], xs[1] + sh[1], xs[2] + sh[2]];
            vg[l] = v0[s];
            vestg[l] = vest0[s];
            rg[l] = rho0[s];
        }
    };
    let copy_e = |g0: usize, eg: &mut [f64]| {
        for l in 0..eg.len() {
            eg[l] = esph0[ghost_src[g0 + l]];
        }
    };
    let n = ghost_src.len();
    let (xg, vg, vestg, rhog, esphg) = (
        &mut xg[..n],
        &mut vg[..n],
        &mut vestg[..n],
        &mut rhog[..n],
        &mut esphg[..n],
    );
    if !par {
        copy(0, xg, vg, vestg, rhog);
        copy_e(0, esphg);
        return;
    }
    (
        xg.par_chunks_mut(CHUNK),
        vg.par_chunks_mut(CHUNK),
        vestg.par_chunks_mut(CHUNK),
        rhog.par_chunks_mut(CHUNK),
        esphg.par_chunks_mut(CHUNK),
    )
        .into_par_iter()
        .enumerate()
        .for_each(|(k, (x, v, vest, r, e))| {
            copy(k * CHUNK, x, v, vest, r);
            copy_e(k * CHUNK, e);
        });
}

/// Copy only rho to ghosts (after sph/rhosum).
pub fn forward_rho(atoms: &mut Atoms) {
    let nlocal = atoms.nlocal;
    let par = par_ghosts(atoms);
    let (r0, rg) = atoms.rho.split_at_mut(nlocal);
    let src = &atoms.ghost_src;
    let rg = &mut rg[..src.len()];
    let copy = |g0: usize, rg: &mut [f64]| {
        for l in 0..rg.len() {
            rg[l] = r0[src[g0 + l]];
        }
    };
    if par {
        rg.par_chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(k, r)| copy(k * CHUNK, r));
    } else {
        copy(0, rg);
    }
}

/// Copy per-atom type and mask to ghosts (after `set type` or group changes between runs).
pub fn forward_type_mask(atoms: &mut Atoms) {
    let nlocal = atoms.nlocal;
    for g in 0..atoms.ghost_src.len() {
        let s = atoms.ghost_src[g];
        atoms.typ[nlocal + g] = atoms.typ[s];
        atoms.mask[nlocal + g] = atoms.mask[s];
    }
}

/// Sum ghost f, drho, desph into their owners and zero the ghosts, in LAMMPS's order:
/// the swaps in reverse (last ghost first), each ghost into the atom it was copied from, so
/// an edge or corner image reaches its owner through the face image it was made from
/// (f_s = (f_s + f_y) + (f_x + f_xy), not ((f_s + f_x) + f_y) + f_xy).
pub fn reverse(atoms: &mut Atoms) {
    let nghost = atoms.ghost_src.len();
    if par_ghosts(atoms) && atoms.ghost_swaps.last() == Some(&nghost) {
        reverse_par(atoms);
        return;
    }
    reverse_serial(atoms);
}

/// `reverse` on the calling thread.
fn reverse_serial(atoms: &mut Atoms) {
    let nlocal = atoms.nlocal;
    for g in (0..atoms.ghost_src.len()).rev() {
        let s = atoms.ghost_parent[g];
        let k = nlocal + g;
        let f = atoms.f[k];
        for d in 0..3 {
            atoms.f[s][d] += f[d];
        }
        atoms.drho[s] += atoms.drho[k];
        atoms.desph[s] += atoms.desph[k];
        atoms.f[k] = [0.0; 3];
        atoms.drho[k] = 0.0;
        atoms.desph[k] = 0.0;
    }
}

/// Pointers to f, drho, desph that the chunks of one swap share.
#[derive(Clone, Copy)]
struct Sums(*mut V3, *mut f64, *mut f64);
// SAFETY: the chunks of one swap write disjoint atoms (see `reverse_par`).
unsafe impl Sync for Sums {}
unsafe impl Send for Sums {}

impl Sums {
    /// Add ghost k's f, drho, desph into atom s and zero them.
    ///
    /// # Safety
    /// k ≠ s, both below the arrays' length, and no other thread touches k or s meanwhile.
    unsafe fn take(&self, s: usize, k: usize) {
        let (fk, fs) = (&mut *self.0.add(k), &mut *self.0.add(s));
        for d in 0..3 {
            fs[d] += fk[d];
        }
        *fk = [0.0; 3];
        *self.1.add(s) += *self.1.add(k);
        *self.1.add(k) = 0.0;
        *self.2.add(s) += *self.2.add(k);
        *self.2.add(k) = 0.0;
    }
}

/// `reverse` on threads, with the same sums: the swaps one after the other, last first (a
/// swap's ghosts feed only atoms made before the swap, whose own ghosts are done by then);
/// a swap's ghosts in chunks of about `CHUNK`, cut only between ghosts of different parents
/// (borders makes a parent's images of one swap one after another), each chunk last ghost
/// first. So every atom receives its ghosts' terms in the serial loop's order, and no two
/// chunks write the same atom.
fn reverse_par(atoms: &mut Atoms) {
    let nlocal = atoms.nlocal;
    let n = atoms.nall();
    assert!(atoms.f.len() == n && atoms.drho.len() == n && atoms.desph.len() == n);
    let parent = &atoms.ghost_parent;
    let sums = Sums(
        atoms.f.as_mut_ptr(),
        atoms.drho.as_mut_ptr(),
        atoms.desph.as_mut_ptr(),
    );
    let mut hi = parent.len();
    for &lo in atoms.ghost_swaps.iter().rev().skip(1).chain([&0]) {
        // the first ghost of the chunk that starts near `b` (not inside a parent's run)
        let cut = |b: usize| {
            let mut b = b.min(hi);
            while b > lo && b < hi && parent[b] == parent[b - 1] {
                b += 1;
            }
            b
        };
        let nchunk = (hi - lo).div_ceil(CHUNK);
        (0..nchunk).into_par_iter().for_each(|c| {
            let (a, b) = (cut(lo + c * CHUNK), cut(lo + (c + 1) * CHUNK));
            for g in (a..b).rev() {
                let (s, k) = (parent[g], nlocal + g);
                debug_assert!(s < nlocal + lo);
                // SAFETY: k and s < n (the arrays' length); ghost k is this chunk's, and
                // s (made before this swap) is written by no other chunk: its images of
                // this swap are all in this chunk
                unsafe { sums.take(s, k) };
            }
        });
        hi = lo;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::system::atoms::NewAtom;

    /// A periodic unit box of `n`³ atoms with ghosts out to `cut` and arbitrary f, drho, desph.
    fn lattice(n: usize, cut: f64) -> Atoms {
        let mut a = Atoms::default();
        a.style.sph = true;
        a.set_ntypes(1);
        for k in 0..n * n * n {
            let c = [k % n, (k / n) % n, k / (n * n)];
            let x = c.map(|q| (q as f64 + 0.5) / n as f64 - 0.5);
            a.push(NewAtom::at(1, x));
        }
        borders(&mut a, &Domain::default(), cut);
        for i in 0..a.nall() {
            let r = |m: usize| ((i * 7919 + m * 104_729) % 1_000_003) as f64 / 997.0 - 500.0;
            a.f[i] = [r(1), r(2), r(3)];
            a.drho[i] = r(4);
            a.desph[i] = r(5);
        }
        a
    }

    #[test]
    fn parallel_reverse_comm_sums_in_the_serial_order() {
        // one image per face (cut 0.6) and two (cut 1.3: runs of a parent's images)
        for cut in [0.6, 1.3] {
            let a = lattice(16, cut);
            assert!(a.nghost() > 3 * CHUNK, "{} ghosts", a.nghost());
            assert_eq!(a.ghost_swaps.len(), 3);
            let (mut s, mut p) = (a.clone(), a);
            reverse_serial(&mut s);
            reverse_par(&mut p);
            // the first entry whose bits differ (None: all the same)
            let differ = |a: &[f64], b: &[f64]| {
                assert_eq!(a.len(), b.len());
                (0..a.len()).find(|&k| a[k].to_bits() != b[k].to_bits())
            };
            assert_eq!(differ(&s.f.concat(), &p.f.concat()), None, "cut {cut}: f");
            assert_eq!(differ(&s.drho, &p.drho), None, "cut {cut}: drho");
            assert_eq!(differ(&s.desph, &p.desph), None, "cut {cut}: desph");
            // the ghosts were emptied
            assert!(p.f[p.nlocal..].iter().all(|f| *f == [0.0; 3]));
        }
    }
}
