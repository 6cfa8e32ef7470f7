//! The LAMMPS 22 Jul 2025 binary restart layout (format revision 3), both ways: `encode`
//! turns the Sim into the bytes LAMMPS's `write_restart` would write on one process, `decode`
//! parses such bytes into a `Restart` without touching any Sim. The layout was read from
//! LAMMPS's write_restart/read_restart/atom_vec sources and checked byte for byte against
//! files lmp writes: magic, endian flag, revision, a tagged header (flag + value, ended by
//! -1), group names, per-type masses, force-field sections, fix info, file layout, one
//! PERPROC block of per-atom records, and the magic string again at the end.

use super::records::{pack_image, ubuf, unpack_atoms, AtomRec};
use crate::engine::styles::bond::api::BondStyle;
use crate::engine::styles::pair::api::PairStyle;
use crate::engine::system::domain::Bound;
use crate::engine::system::restart_io::{RestartReader, RestartWriter};
use crate::engine::{Newton, Sim};

pub const MAGIC: &[u8; 16] = b"LammpS RestartT\0";
pub const ENDIAN: i32 = 1;
pub const REVISION: i32 = 3;
pub const VERSION: &str = "22 Jul 2025";

// Header flags (LAMMPS restart.h; 73 and 75 are ints LAMMPS 2025 writes after YZ / maxspecial)
const F_VERSION: i32 = 0;
const F_UNITS: i32 = 4;
const F_NTIMESTEP: i32 = 5;
const F_DIMENSION: i32 = 6;
const F_NPROCS: i32 = 7;
const F_PROCGRID: i32 = 8;
const F_NEWTON_PAIR: i32 = 9;
const F_NEWTON_BOND: i32 = 10;
const F_BOUNDARY: i32 = 14;
const F_ATOM_STYLE: i32 = 15;
const F_NATOMS: i32 = 16;
const F_NTYPES: i32 = 17;
const F_NBONDS: i32 = 18;
const F_NBONDTYPES: i32 = 19;
const F_BOND_PER_ATOM: i32 = 20;
const F_TRICLINIC: i32 = 30;
const F_BOXLO: i32 = 31;
const F_BOXHI: i32 = 32;
const F_SPECIAL_LJ: i32 = 36;
const F_SPECIAL_COUL: i32 = 37;
const F_MASS: i32 = 38;
const F_PAIR: i32 = 39;
const F_BOND: i32 = 40;
const F_MULTIPROC: i32 = 44;
const F_MPIIO: i32 = 45;
const F_PERPROC: i32 = 47;
const F_BOUNDMIN: i32 = 49;
const F_TIMESTEP: i32 = 50;
const F_MAP_STYLE: i32 = 52;
const F_MAP_USER: i32 = 53;
const F_SORTFREQ: i32 = 54;
const F_SORTBIN: i32 = 55;
const F_COMM_CUTOFF: i32 = 57;
const F_COMM_VEL: i32 = 58;
const F_NO_PAIR: i32 = 59;
const F_MAXSPECIAL: i32 = 65;
const F_ATIME: i32 = 70;
const F_ATIMESTEP: i32 = 71;
const F_LABELMAP: i32 = 72;

/// What a header value is, by flag (LAMMPS writes each with one fixed type).
#[derive(PartialEq)]
enum Kind {
    Int,
    Big,
    Dbl,
    Str,
    IntVec,
    DblVec,
}

fn kind(flag: i32) -> Option<Kind> {
    Some(match flag {
        1
        | 2
        | 3
        | 6
        | 7
        | 9..=13
        | 17
        | 19
        | 20
        | 22
        | 23
        | 25
        | 26
        | 28
        | 29
        | 30
        | 44
        | 46
        | 48
        | 51..=54
        | 56
        | 58
        | 60..=65
        | 73
        | 75 => Kind::Int,
        5 | 16 | 18 | 21 | 24 | 27 | 66..=69 | 71 => Kind::Big,
        33..=35 | 50 | 55 | 57 | 70 => Kind::Dbl,
        0 | 4 => Kind::Str,
        8 | 14 => Kind::IntVec,
        31 | 32 | 36 | 37 | 49 => Kind::DblVec,
        _ => return None,
    })
}

/// A decoded restart file.
pub struct Restart {
    pub version: String,
    pub units: String,
    pub ntimestep: i64,
    pub dimension: i32,
    pub newton: [i32; 2],
    pub boundary: Vec<i32>,
    pub minbound: Vec<f64>,
    pub style: String,
    pub style_args: Vec<String>,
    pub natoms: i64,
    pub ntypes: i32,
    pub nbonds: i64,
    pub nbondtypes: i32,
    pub bond_per_atom: i32,
    pub boxlo: Vec<f64>,
    pub boxhi: Vec<f64>,
    pub special_lj: Vec<f64>,
    pub special_coul: Vec<f64>,
    pub dt: f64,
    pub map_user: i32,
    pub sortfreq: i32,
    pub sortbin: f64,
    pub comm_cutoff: f64,
    pub comm_vel: i32,
    pub maxspecial: i32,
    pub atimestep: i64,
    pub atime: f64,
    pub nprocs: i32,
    pub groups: Vec<Option<String>>,
    pub mass: Option<Vec<f64>>,
    /// The pair style's name and, when the file stores its coefficients, the restored style.
    pub pair: Option<(String, Option<Box<dyn PairStyle>>)>,
    pub bond: Option<Box<dyn BondStyle>>,
    /// Fixes' global state (id, style, the doubles of its bytes), in the file's order.
    pub fix_global: Vec<(String, String, Vec<f64>)>,
    /// Fixes with per-atom state (id, style), in the order of each atom's value sets.
    pub fix_peratom: Vec<(String, String)>,
    pub atoms: Vec<AtomRec>,
}

/// Which per-atom field groups the style carries, in the file's order.
pub fn style_fields(style: &str, args: &[String]) -> Result<Vec<&'static str>, String> {
    let subs: Vec<&str> = if style == "hybrid" {
        args.iter().map(String::as_str).collect()
    } else {
        vec![style]
    };
    let mut out = Vec::new();
    for s in subs {
        let f = match s {
            "atomic" => None,
            "sph" => Some("sph"),
            "bond" => Some("bond"),
            other => {
                return Err(format!(
                    "atom style '{other}' is not supported by dmp (it reads atomic, sph, bond and hybrid of these)"
                ))
            }
        };
        if let Some(f) = f {
            if !out.contains(&f) {
                out.push(f);
            }
        }
    }
    Ok(out)
}

fn bound_code(b: Bound) -> i32 {
    match b {
        Bound::Periodic => 0,
        Bound::Fixed => 1,
        Bound::Shrink => 2,
        Bound::ShrinkMin => 3,
    }
}

pub fn bound_of(code: i32) -> Result<Bound, String> {
    Ok(match code {
        0 => Bound::Periodic,
        1 => Bound::Fixed,
        2 => Bound::Shrink,
        3 => Bound::ShrinkMin,
        c => return Err(format!("invalid boundary code {c}")),
    })
}

/// The bytes of a restart file of the current state (owned atoms in their current order).
pub fn encode(sim: &Sim) -> Result<Vec<u8>, String> {
    let a = &sim.atoms;
    let d = &sim.domain;
    let mut w = RestartWriter::default();
    w.buf.extend_from_slice(MAGIC);
    w.int(ENDIAN);
    w.int(REVISION);
    let int = |w: &mut RestartWriter, f: i32, v: i32| {
        w.int(f);
        w.int(v);
    };
    let big = |w: &mut RestartWriter, f: i32, v: i64| {
        w.int(f);
        w.bigint(v);
    };
    let dbl = |w: &mut RestartWriter, f: i32, v: f64| {
        w.int(f);
        w.double(v);
    };
    let dvec = |w: &mut RestartWriter, f: i32, v: &[f64]| {
        w.int(f);
        w.int(v.len() as i32);
        w.doubles(v);
    };
    w.int(F_VERSION);
    w.string(VERSION);
    int(&mut w, 1, 4); // smallint
    int(&mut w, 48, 4); // imageint
    int(&mut w, 2, 4); // tagint
    int(&mut w, 3, 8); // bigint
    w.int(F_UNITS);
    w.string(sim.units.name);
    big(&mut w, F_NTIMESTEP, sim.ntimestep as i64);
    int(&mut w, F_DIMENSION, d.dimension as i32);
    int(&mut w, F_NPROCS, 1);
    w.int(F_PROCGRID);
    w.int(3);
    for _ in 0..3 {
        w.int(1);
    }
    int(
        &mut w,
        F_NEWTON_PAIR,
        i32::from(sim.newton_pair == Newton::On),
    );
    int(
        &mut w,
        F_NEWTON_BOND,
        i32::from(sim.newton_bond == Newton::On),
    );
    for k in 0..3 {
        int(&mut w, 11 + k as i32, i32::from(d.periodic(k)));
    }
    w.int(F_BOUNDARY);
    w.int(6);
    for k in 0..3 {
        for s in 0..2 {
            w.int(bound_code(d.boundary[k][s]));
        }
    }
    let minb = [
        d.minlo[0], d.minhi[0], d.minlo[1], d.minhi[1], d.minlo[2], d.minhi[2],
    ];
    dvec(&mut w, F_BOUNDMIN, &minb);
    let st = &a.style;
    w.int(F_ATOM_STYLE);
    w.string(&st.name);
    let args: Vec<&String> = if st.name == "hybrid" {
        st.substyles.iter().collect()
    } else {
        Vec::new()
    };
    w.int(args.len() as i32);
    for s in args {
        w.string(s);
    }
    let fields = style_fields(&st.name, &st.substyles)?;
    let nlocal = a.nlocal;
    big(&mut w, F_NATOMS, nlocal as i64);
    int(&mut w, F_NTYPES, a.ntypes as i32);
    let bond_per_atom = if st.bonds {
        let most = a.bonds[..nlocal].iter().map(Vec::len).max().unwrap_or(0);
        a.extra_bond_per_atom.max(most)
    } else {
        0
    };
    big(
        &mut w,
        F_NBONDS,
        if st.bonds { a.nbonds() as i64 } else { 0 },
    );
    int(&mut w, F_NBONDTYPES, a.nbondtypes as i32);
    int(&mut w, F_BOND_PER_ATOM, bond_per_atom as i32);
    for f in 21..=29 {
        if kind(f) == Some(Kind::Big) {
            big(&mut w, f, 0);
        } else {
            int(&mut w, f, 0);
        }
    }
    int(&mut w, F_TRICLINIC, 0);
    dvec(&mut w, F_BOXLO, &d.boxlo);
    dvec(&mut w, F_BOXHI, &d.boxhi);
    for f in 33..=35 {
        dbl(&mut w, f, 0.0);
    }
    int(&mut w, 73, 0);
    dvec(&mut w, F_SPECIAL_LJ, &sim.special_lj[1..4]);
    dvec(&mut w, F_SPECIAL_COUL, &sim.special_coul[1..4]);
    dbl(&mut w, F_TIMESTEP, sim.dt);
    int(&mut w, 51, 1); // atom IDs enabled
    int(&mut w, F_MAP_STYLE, i32::from(a.has_map()));
    int(&mut w, F_MAP_USER, i32::from(a.map_user));
    int(&mut w, F_SORTFREQ, sim.sort_every as i32);
    dbl(&mut w, F_SORTBIN, sim.sort_binsize);
    int(&mut w, 56, 0); // comm mode single
    dbl(&mut w, F_COMM_CUTOFF, sim.comm_cutoff);
    int(&mut w, F_COMM_VEL, i32::from(sim.comm_vel));
    for f in 60..=63 {
        int(&mut w, f, 0);
    }
    let maxspecial = if st.bonds {
        let most = a.special[..nlocal].iter().map(Vec::len).max().unwrap_or(0);
        let extra = a.extra_special_per_atom;
        (1 + 2 * extra).max(most + extra)
    } else {
        1
    };
    int(&mut w, F_MAXSPECIAL, maxspecial as i32);
    int(&mut w, 75, 2 * bond_per_atom as i32);
    for f in 66..=69 {
        big(&mut w, f, 0);
    }
    // LAMMPS brings atime up to the current step before writing (Update::update_time)
    big(&mut w, F_ATIMESTEP, sim.ntimestep as i64);
    dbl(&mut w, F_ATIME, sim.time());
    w.int(-1);

    // groups: count, then names by slot until that many were written (holes as length 0)
    let ngroup = sim.groups.names.iter().flatten().count();
    w.int(ngroup as i32);
    let mut written = 0;
    for n in &sim.groups.names {
        if written == ngroup {
            break;
        }
        match n {
            Some(s) => {
                w.string(s);
                written += 1;
            }
            None => w.int(0),
        }
    }

    // per-type arrays
    dvec(&mut w, F_MASS, &a.mass[1..=a.ntypes]);
    w.int(-1);

    // force fields
    if let Some(p) = &sim.pair {
        if p.restart_info() {
            w.int(F_PAIR);
            w.string(p.name());
            p.write_restart(&mut w);
        } else {
            w.int(F_NO_PAIR);
            w.string(p.name());
        }
    }
    if st.bonds {
        if let Some(b) = &sim.bond {
            w.int(F_BOND);
            w.string(b.name());
            b.write_restart(&mut w, a.nbondtypes)?;
        }
    }
    w.int(-1);

    let peratom = super::fixes::write(&mut w, sim);
    int(&mut w, F_MULTIPROC, 0);
    w.int(-1);

    // per-atom records
    let mut buf: Vec<f64> = Vec::new();
    for i in 0..nlocal {
        let start = buf.len();
        buf.push(0.0);
        buf.extend_from_slice(&a.x[i]);
        buf.push(ubuf(a.tag[i]));
        buf.push(ubuf(a.typ[i] as i64));
        buf.push(ubuf(a.mask[i] as i64));
        buf.push(ubuf(pack_image(a.image[i])));
        buf.extend_from_slice(&a.v[i]);
        for f in &fields {
            match *f {
                "sph" => {
                    buf.push(a.rho[i]);
                    buf.push(a.esph[i]);
                    buf.push(a.cv[i]);
                    buf.extend_from_slice(&a.vest[i]);
                }
                _ => {
                    buf.push(ubuf(a.molecule[i]));
                    let bl = &a.bonds[i];
                    buf.push(ubuf(bl.len() as i64));
                    for b in bl {
                        buf.push(ubuf(b.btype as i64));
                    }
                    for b in bl {
                        buf.push(ubuf(b.partner));
                    }
                }
            }
        }
        // each per-atom fix's values, led by their count (AtomVec::pack_restart's extra)
        for f in &peratom {
            let v = f.restart_peratom(sim, i);
            buf.push((v.len() + 1) as f64);
            buf.extend_from_slice(&v);
        }
        buf[start] = (buf.len() - start) as f64;
    }
    if buf.len() > i32::MAX as usize {
        return Err("too many atoms for one restart block".into());
    }
    dvec(&mut w, F_PERPROC, &buf);
    w.buf.extend_from_slice(MAGIC);
    Ok(w.buf)
}

/// Parse a whole restart file. Errors say what is wrong; the caller names the file.
pub fn decode(data: &[u8]) -> Result<Restart, String> {
    let mut r = RestartReader::new(data);
    let magic = r
        .bytes(MAGIC.len())
        .map_err(|_| "not a LAMMPS restart file (too short)".to_string())?;
    if magic != MAGIC {
        return Err("not a LAMMPS binary restart file (no magic string)".into());
    }
    let endian = r.int()?;
    if endian == ENDIAN.swap_bytes() {
        return Err(
            "restart file has the wrong byte order (written on a big-endian machine)".into(),
        );
    }
    if endian != ENDIAN {
        return Err(format!(
            "restart file has an invalid endian flag {endian:#x}"
        ));
    }
    let rev = r.int()?;
    if rev != REVISION {
        return Err(format!(
            "restart file format revision {rev} is not supported (dmp reads revision {REVISION}, LAMMPS 22 Jul 2025)"
        ));
    }
    let mut h = Restart {
        version: String::new(),
        units: "lj".into(),
        ntimestep: 0,
        dimension: 3,
        newton: [1, 1],
        boundary: vec![0; 6],
        minbound: vec![0.0; 6],
        style: String::new(),
        style_args: Vec::new(),
        natoms: 0,
        ntypes: 0,
        nbonds: 0,
        nbondtypes: 0,
        bond_per_atom: 0,
        boxlo: vec![0.0; 3],
        boxhi: vec![0.0; 3],
        special_lj: vec![0.0; 3],
        special_coul: vec![0.0; 3],
        dt: 0.0,
        map_user: 0,
        sortfreq: 1000,
        sortbin: 0.0,
        comm_cutoff: 0.0,
        comm_vel: 0,
        maxspecial: 1,
        atimestep: 0,
        atime: 0.0,
        nprocs: 1,
        groups: vec![None; 32],
        mass: None,
        pair: None,
        bond: None,
        fix_global: Vec::new(),
        fix_peratom: Vec::new(),
        atoms: Vec::new(),
    };
    let vec_len = |r: &mut RestartReader, n: usize, v: &Vec<f64>, what: &str| {
        if v.len() != n {
            Err(format!(
                "header field {what} has {} values, expected {n}",
                v.len()
            ))
        } else {
            let _ = r;
            Ok(())
        }
    };
    loop {
        let at = r.pos;
        let flag = r.int()?;
        if flag == -1 {
            break;
        }
        if flag == F_ATOM_STYLE {
            h.style = r.string()?;
            let n = r.count(4, "atom style argument")?;
            for _ in 0..n {
                h.style_args.push(r.string()?);
            }
            continue;
        }
        let Some(k) = kind(flag) else {
            return Err(format!(
                "unknown header field {flag} at offset {at} (corrupt, or written by a newer LAMMPS)"
            ));
        };
        match k {
            Kind::Int => {
                let v = r.int()?;
                match flag {
                    1 | 2 | 48 if v != 4 => {
                        return Err(format!("restart file uses {v}-byte integers (field {flag}); dmp reads the default LAMMPS build (smallint, tagint, imageint = 4 bytes)"))
                    }
                    3 if v != 8 => return Err(format!("restart file uses {v}-byte bigints")),
                    F_DIMENSION => h.dimension = v,
                    F_NPROCS => h.nprocs = v,
                    F_NEWTON_PAIR => h.newton[0] = v,
                    F_NEWTON_BOND => h.newton[1] = v,
                    F_NTYPES => h.ntypes = v,
                    F_NBONDTYPES => h.nbondtypes = v,
                    F_BOND_PER_ATOM => h.bond_per_atom = v,
                    22 | 23 | 25 | 26 | 28 | 29 if v != 0 => {
                        return Err(
                            "restart file has angles, dihedrals or impropers, which dmp does not support"
                                .into(),
                        )
                    }
                    F_TRICLINIC if v != 0 => {
                        return Err("triclinic boxes are not supported by dmp".into())
                    }
                    F_MAP_USER => h.map_user = v,
                    F_SORTFREQ => h.sortfreq = v,
                    F_COMM_VEL => h.comm_vel = v,
                    F_MAXSPECIAL => h.maxspecial = v,
                    73 if v != 0 => {
                        return Err("general triclinic boxes are not supported by dmp".into())
                    }
                    _ => {}
                }
            }
            Kind::Big => {
                let v = r.bigint()?;
                match flag {
                    F_NTIMESTEP => h.ntimestep = v,
                    F_NATOMS => h.natoms = v,
                    F_NBONDS => h.nbonds = v,
                    F_ATIMESTEP => h.atimestep = v,
                    21 | 24 | 27 if v != 0 => {
                        return Err(
                            "restart file has angles, dihedrals or impropers, which dmp does not support"
                                .into(),
                        )
                    }
                    66..=69 if v != 0 => {
                        return Err("restart file has ellipsoids, lines, triangles or bodies, which dmp does not support".into())
                    }
                    _ => {}
                }
            }
            Kind::Dbl => {
                let v = r.double()?;
                match flag {
                    F_TIMESTEP => h.dt = v,
                    F_SORTBIN => h.sortbin = v,
                    F_COMM_CUTOFF => h.comm_cutoff = v,
                    F_ATIME => h.atime = v,
                    _ => {}
                }
            }
            Kind::Str => {
                let v = r.string()?;
                if flag == F_VERSION {
                    h.version = v;
                } else {
                    h.units = v;
                }
            }
            Kind::IntVec => {
                let n = r.count(4, "header vector")?;
                let v: Vec<i32> = (0..n).map(|_| r.int()).collect::<Result<_, _>>()?;
                if flag == F_BOUNDARY {
                    if v.len() != 6 {
                        return Err(format!("boundary field has {} values, expected 6", v.len()));
                    }
                    h.boundary = v;
                }
            }
            Kind::DblVec => {
                let n = r.count(8, "header vector")?;
                let v = r.doubles(n)?;
                match flag {
                    F_BOXLO => {
                        vec_len(&mut r, 3, &v, "boxlo")?;
                        h.boxlo = v
                    }
                    F_BOXHI => {
                        vec_len(&mut r, 3, &v, "boxhi")?;
                        h.boxhi = v
                    }
                    F_SPECIAL_LJ => {
                        vec_len(&mut r, 3, &v, "special_lj")?;
                        h.special_lj = v
                    }
                    F_SPECIAL_COUL => {
                        vec_len(&mut r, 3, &v, "special_coul")?;
                        h.special_coul = v
                    }
                    F_BOUNDMIN => {
                        vec_len(&mut r, 6, &v, "boundmin")?;
                        h.minbound = v
                    }
                    _ => {}
                }
            }
        }
    }
    if h.style.is_empty() {
        return Err("restart header has no atom style".into());
    }
    let fields = style_fields(&h.style, &h.style_args)?;
    if h.ntypes <= 0 || h.ntypes > 1_000_000 {
        return Err(format!("invalid number of atom types {}", h.ntypes));
    }
    if h.nbondtypes < 0 || h.nbondtypes > 1_000_000 {
        return Err(format!("invalid number of bond types {}", h.nbondtypes));
    }
    if h.dimension != 2 && h.dimension != 3 {
        return Err(format!("invalid dimension {}", h.dimension));
    }
    if h.nprocs <= 0 {
        return Err(format!("invalid number of processes {}", h.nprocs));
    }
    let ntypes = h.ntypes as usize;

    // groups
    let ngroup = r.count(4, "group")?;
    if ngroup > 32 {
        return Err(format!("{ngroup} groups (LAMMPS allows at most 32)"));
    }
    let mut count = 0;
    let mut slot = 0;
    while count < ngroup {
        if slot >= 32 {
            return Err("group names run past the 32 group slots".into());
        }
        let n = r.count(1, "group name length")?;
        if n > 0 {
            let b = r.bytes(n)?;
            let b = b.strip_suffix(&[0]).unwrap_or(b);
            let name = String::from_utf8(b.to_vec())
                .map_err(|_| "a group name is not text".to_string())?;
            h.groups[slot] = Some(name);
            count += 1;
        }
        slot += 1;
    }

    // per-type arrays
    loop {
        let flag = r.int()?;
        match flag {
            -1 => break,
            F_MASS => {
                let n = r.count(8, "mass")?;
                if n != ntypes {
                    return Err(format!("{n} masses for {ntypes} atom types"));
                }
                h.mass = Some(r.doubles(n)?);
            }
            F_LABELMAP => return Err("type labels (labelmap) are not supported by dmp".into()),
            f => return Err(format!("unknown per-type section {f}")),
        }
    }

    // force fields
    loop {
        let flag = r.int()?;
        match flag {
            -1 => break,
            F_NO_PAIR => h.pair = Some((r.string()?, None)),
            F_PAIR => {
                let name = r.string()?;
                let mut p = crate::engine::styles::pair::create(&name).map_err(|_| {
                    format!("pair style '{name}' in the restart file is not supported by dmp")
                })?;
                if !p.restart_info() {
                    return Err(format!(
                        "pair style '{name}' stores coefficients dmp cannot read back"
                    ));
                }
                p.read_restart(&mut r, ntypes)
                    .map_err(|e| format!("pair style {name} section: {e}"))?;
                h.pair = Some((name, Some(p)));
            }
            F_BOND => {
                let name = r.string()?;
                let mut b = crate::engine::styles::bond::create(&name).map_err(|_| {
                    format!("bond style '{name}' in the restart file is not supported by dmp")
                })?;
                b.read_restart(&mut r, h.nbondtypes as usize)
                    .map_err(|e| format!("bond style {name} section: {e}"))?;
                h.bond = Some(b);
            }
            41..=43 => {
                return Err("angle, dihedral and improper styles are not supported by dmp".into())
            }
            f => return Err(format!("unknown force-field section {f}")),
        }
    }

    (h.fix_global, h.fix_peratom) = super::fixes::read(&mut r)?;

    // file layout
    loop {
        let flag = r.int()?;
        match flag {
            -1 => break,
            F_MULTIPROC => {
                if r.int()? != 0 {
                    return Err(
                        "multi-file restarts (write_restart with %) are not supported by dmp"
                            .into(),
                    );
                }
            }
            F_MPIIO => return Err("MPI-IO restart files are not supported by dmp".into()),
            f => return Err(format!("unknown file-layout field {f}")),
        }
    }

    // per-atom blocks, one per writing process
    for _ in 0..h.nprocs {
        let at = r.pos;
        if r.int()? != F_PERPROC {
            return Err(format!("expected per-atom data at offset {at}"));
        }
        let n = r.count(8, "per-atom value")?;
        let buf = r.doubles(n)?;
        unpack_atoms(&buf, &fields, &mut h.atoms)?;
    }
    if r.remaining() < MAGIC.len() || r.bytes(MAGIC.len())? != MAGIC {
        return Err("file is truncated or corrupt (no closing magic string)".into());
    }
    if h.atoms.len() as i64 != h.natoms {
        return Err(format!(
            "header says {} atoms but the file holds {}",
            h.natoms,
            h.atoms.len()
        ));
    }
    Ok(h)
}
