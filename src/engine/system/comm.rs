//! Periodic ghost atoms on one process, as LAMMPS's `comm->borders()`, forward and reverse
//! communication do it: ghosts are images of owned atoms within the ghost cutoff of a periodic
//! face; forward comm refreshes their x, v, vest, rho, esph; reverse comm adds their f, drho,
//! desph into the owners (newton on).

use crate::engine::system::atoms::Atoms;
use crate::engine::system::domain::Domain;

/// Create ghost images of owned atoms (and of earlier ghosts, for edges and corners) within
/// `cutghost` of each periodic face. Fields are copied as they are now (vest included: the
/// setup quirk of spec §4.4 follows from this).
pub fn borders(atoms: &mut Atoms, domain: &Domain, cutghost: f64) {
    atoms.clear_ghosts();
    let prd = domain.prd();
    for d in 0..3 {
        if !domain.periodic(d) || (d == 2 && domain.dimension == 2) {
            continue;
        }
        let lo = domain.boxlo[d];
        let hi = domain.boxhi[d];
        let n = atoms.nall();
        // number of periodic images needed when the cutoff exceeds the box length
        let nrep = (cutghost / prd[d]).ceil().max(1.0) as i32;
        for i in 0..n {
            let (src, base) = if i < atoms.nlocal {
                (i, [0.0; 3])
            } else {
                let g = i - atoms.nlocal;
                (atoms.ghost_src[g], atoms.ghost_shift[g])
            };
            let xi = atoms.x[i][d];
            for k in 1..=nrep {
                let s = k as f64 * prd[d];
                // image at +k·L lands within cutghost above hi
                if xi + s < hi + cutghost {
                    let mut sh = base;
                    sh[d] += s;
                    atoms.push_ghost(i, src, sh);
                }
                // image at −k·L lands within cutghost below lo
                if xi - s >= lo - cutghost {
                    let mut sh = base;
                    sh[d] -= s;
                    atoms.push_ghost(i, src, sh);
                }
            }
        }
    }
}

/// Refresh ghost positions and the fields SPH styles read (LAMMPS forward comm of atom_style sph).
pub fn forward(atoms: &mut Atoms) {
    let nlocal = atoms.nlocal;
    for g in 0..atoms.ghost_src.len() {
        let s = atoms.ghost_src[g];
        let sh = atoms.ghost_shift[g];
        let k = nlocal + g;
        let xs = atoms.x[s];
        atoms.x[k] = [xs[0] + sh[0], xs[1] + sh[1], xs[2] + sh[2]];
        atoms.v[k] = atoms.v[s];
        atoms.vest[k] = atoms.vest[s];
        atoms.rho[k] = atoms.rho[s];
        atoms.esph[k] = atoms.esph[s];
    }
}

/// Copy only rho to ghosts (after sph/rhosum).
pub fn forward_rho(atoms: &mut Atoms) {
    let nlocal = atoms.nlocal;
    for g in 0..atoms.ghost_src.len() {
        let s = atoms.ghost_src[g];
        atoms.rho[nlocal + g] = atoms.rho[s];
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
