//! `dmp analyze shear DUMP…`: the shear rate acting on the tablet particles, from the velocity
//! field of the surrounding fluid (the paper's Figs. 9, 12, 14).
//!
//! Estimator, per snapshot and per tablet particle i (type `--tablet-type`): the fluid
//! particles j (types `--fluid-type`) within the kernel support h give the velocity gradient
//! by the kernel-weighted, first-order corrected SPH gradient
//!
//!   ∇v_i = [ Σ_j w_j (v_j − v_i) ⊗ d_j ] · [ Σ_j w_j d_j ⊗ d_j ]⁻¹,
//!   d_j = x_j − x_i,  w_j = |W'(r_j)| / r_j ∝ (h − r_j)²   (Lucy kernel),
//!
//! i.e. the weighted least-squares linear velocity field through the tablet particle's own
//! velocity (no slip at the particle). The correction matrix makes the estimate exact for a
//! linear field even when the fluid lies on one side only (a surface particle); equal fluid
//! particle volumes cancel. The shear rate is γ̇_i = √(2 S:S) with S the deviatoric part of
//! the symmetric gradient (the compressible part of weakly compressible SPH removed). Tablet
//! particles with fewer than `--min-neigh` fluid neighbours (the interior of the tablet) or a
//! near-singular correction matrix are skipped; the series reports the mean, median and
//! maximum over the wetted particles.
//!
//! h is `--h`, else the run's own fluid/fluid SPH smoothing length: the `pair_coeff` of the
//! log beside the (first) dump, or the study deck's hF from the scale of its `command.txt`
//! ([`super::runinfo::fluid_h_in`]; 7.35 mm at scale 3 in the mini-USP II vessel, 11.025 mm in
//! the colon). Only without either is it estimated as 2.45 × the median nearest-neighbour
//! distance of the first snapshot's fluid, which is right on a fresh fluid lattice (the colon's
//! dumps) but too small after a spin-up (a vessel's `shear.dump`: the disordered fluid has a
//! median nearest neighbour of 1.70 mm at scale 3, lattice 3 mm, so h = 4.16 mm).

use super::plot::{write_plots, Legend, Panel, Series};
use super::{write_csv, Opts};
use crate::compare::dumpread::Snapshot;
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;
use std::path::Path;

/// Shear-rate statistics of one snapshot.
#[derive(Debug, Clone, PartialEq)]
pub struct ShearRow {
    pub step: i64,
    pub t: f64,
    pub n_tablet: usize,
    pub n_wetted: usize,
    pub mean: f64,
    pub median: f64,
    pub max: f64,
}

pub struct Settings {
    pub tablet: Vec<i64>,
    pub fluid: Vec<i64>,
    pub h: Option<f64>,
    pub min_neigh: usize,
}

struct Cols {
    ty: usize,
    x: [usize; 3],
    v: [usize; 3],
}

fn cols(s: &Snapshot) -> Result<Cols, String> {
    let c = |n: &str| {
        s.col(n)
            .ok_or_else(|| format!("{}: dump has no column {n}", s.file))
    };
    let x = |a: &str, b: &str| {
        s.col(a)
            .or_else(|| s.col(b))
            .ok_or_else(|| format!("{}: dump has no column {a}", s.file))
    };
    Ok(Cols {
        ty: c("type")?,
        x: [x("x", "xu")?, x("y", "yu")?, x("z", "zu")?],
        v: [c("vx")?, c("vy")?, c("vz")?],
    })
}

/// A fluid spacing estimate: the median nearest-fluid-neighbour distance of up to 200 fluid
/// particles.
pub fn fluid_spacing(s: &Snapshot, fluid: &[i64]) -> Result<f64, String> {
    let c = cols(s)?;
    let pts: Vec<Vector3<f64>> = s
        .rows
        .iter()
        .filter(|r| fluid.contains(&(r[c.ty] as i64)))
        .map(|r| Vector3::new(r[c.x[0]], r[c.x[1]], r[c.x[2]]))
        .collect();
    if pts.len() < 2 {
        return Err(format!("{}: fewer than two fluid particles", s.file));
    }
    let step = (pts.len() / 200).max(1);
    let mut nn: Vec<f64> = pts
        .iter()
        .step_by(step)
        .map(|p| {
            pts.iter()
                .map(|q| (q - p).norm())
                .filter(|d| *d > 0.0)
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    nn.sort_by(|a, b| a.total_cmp(b));
    Ok(nn[nn.len() / 2])
}

/// The shear rate of every wetted tablet particle of a snapshot: (id index row, γ̇).
pub fn shear_rates(s: &Snapshot, st: &Settings, h: f64) -> Result<(usize, Vec<f64>), String> {
    let c = cols(s)?;
    let pos = |r: &Vec<f64>| Vector3::new(r[c.x[0]], r[c.x[1]], r[c.x[2]]);
    let vel = |r: &Vec<f64>| Vector3::new(r[c.v[0]], r[c.v[1]], r[c.v[2]]);
    let key = |p: &Vector3<f64>| {
        (
            (p.x / h).floor() as i64,
            (p.y / h).floor() as i64,
            (p.z / h).floor() as i64,
        )
    };
    let mut bins: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
    for (k, r) in s.rows.iter().enumerate() {
        if st.fluid.contains(&(r[c.ty] as i64)) {
            bins.entry(key(&pos(r))).or_default().push(k);
        }
    }
    let mut n_tab = 0;
    let mut out = Vec::new();
    for r in &s.rows {
        if !st.tablet.contains(&(r[c.ty] as i64)) {
            continue;
        }
        n_tab += 1;
        let (xi, vi) = (pos(r), vel(r));
        let (bx, by, bz) = key(&xi);
        let mut a = Matrix3::<f64>::zeros();
        let mut l = Matrix3::<f64>::zeros();
        let mut n = 0;
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let Some(list) = bins.get(&(bx + dx, by + dy, bz + dz)) else {
                        continue;
                    };
                    for &j in list {
                        let d = pos(&s.rows[j]) - xi;
                        let rr = d.norm();
                        if rr >= h || rr == 0.0 {
                            continue;
                        }
                        let w = (h - rr).powi(2);
                        a += w * (vel(&s.rows[j]) - vi) * d.transpose();
                        l += w * d * d.transpose();
                        n += 1;
                    }
                }
            }
        }
        if n < st.min_neigh {
            continue;
        }
        // conditioning: the smallest eigenvalue of the (symmetric) correction matrix
        let eig = l.symmetric_eigen().eigenvalues;
        let (lo, hi) = (eig.min(), eig.max());
        if hi <= 0.0 || lo / hi < 1e-6 {
            continue;
        }
        let Some(li) = l.try_inverse() else { continue };
        let g = a * li;
        let sym = 0.5 * (g + g.transpose());
        let dev = sym - Matrix3::identity() * (sym.trace() / 3.0);
        out.push((2.0 * dev.component_mul(&dev).sum()).sqrt());
    }
    Ok((n_tab, out))
}

pub fn analyse(
    snaps: &[Snapshot],
    st: &Settings,
    dt: Option<f64>,
) -> Result<(f64, Vec<ShearRow>), String> {
    let first = snaps.first().ok_or("no snapshots")?;
    let h = match st.h {
        Some(h) => h,
        None => 2.45 * fluid_spacing(first, &st.fluid)?,
    };
    let mut rows = Vec::new();
    for s in snaps {
        let (n_tablet, mut g) = shear_rates(s, st, h)?;
        g.sort_by(|a, b| a.total_cmp(b));
        let n = g.len();
        let t = s
            .time
            .or(dt.map(|dt| dt * s.step as f64))
            .unwrap_or(s.step as f64);
        rows.push(ShearRow {
            step: s.step,
            t,
            n_tablet,
            n_wetted: n,
            mean: if n > 0 {
                g.iter().sum::<f64>() / n as f64
            } else {
                f64::NAN
            },
            median: if n > 0 { g[n / 2] } else { f64::NAN },
            max: g.last().copied().unwrap_or(f64::NAN),
        });
    }
    Ok((h, rows))
}

fn types(s: &str) -> Result<Vec<i64>, String> {
    s.split(',')
        .map(|t| {
            t.trim()
                .parse()
                .map_err(|_| format!("'{t}' is not an atom type"))
        })
        .collect()
}

/// The options of `dmp analyze shear` with their value counts.
pub const OPTIONS: &[(&str, usize)] = &[
    ("tablet-type", 1),
    ("fluid-type", 1),
    ("h", 1),
    ("min-neigh", 1),
    ("dt", 1),
    ("t0", 1),
    ("out", 1),
];

pub fn main(args: &[String]) -> Result<(), String> {
    let o = Opts::parse(args, OPTIONS)?;
    if o.positional.is_empty() {
        return Err(
            "dmp analyze shear needs at least one dump (a pattern with * is allowed)".into(),
        );
    }
    let snaps = super::read_dumps(&o.positional)?;
    // the run's parameters (its log, a command.txt) beside the (first) dump
    let dir = Path::new(&o.positional[0])
        .parent()
        .map(|p| {
            if p.as_os_str().is_empty() {
                Path::new(".")
            } else {
                p
            }
        })
        .unwrap_or(Path::new("."))
        .to_path_buf();
    let fluid = types(o.get("fluid-type").unwrap_or("1"))?;
    let (h, h_from) = match o.num("h")? {
        Some(h) => (Some(h), "--h".to_string()),
        None => match super::runinfo::fluid_h_in(&dir, &fluid) {
            Some((h, from)) => (Some(h), from),
            None => (
                None,
                "2.45 x the first snapshot's median fluid spacing: no log or command.txt of the run beside the dump (pass --h)".to_string(),
            ),
        },
    };
    let st = Settings {
        tablet: types(o.get("tablet-type").unwrap_or("4"))?,
        fluid,
        h,
        min_neigh: o.num("min-neigh")?.map(|v| v as usize).unwrap_or(6),
    };
    let (h, rows) = analyse(&snaps, &st, o.num("dt")?)?;
    let out = o.out_dir()?;
    let csv = write_shear(
        &rows,
        o.num("t0")?,
        &out,
        &super::runinfo::subtitle_in(&dir),
    )?;
    let means: Vec<f64> = rows
        .iter()
        .map(|r| r.mean)
        .filter(|v| v.is_finite())
        .collect();
    let avg = means.iter().sum::<f64>() / means.len().max(1) as f64;
    println!(
        "h = {h:.4e} m ({h_from}); {} snapshots; mean shear rate on the tablet {avg:.4} 1/s -> {} shear.png shear.svg",
        rows.len(),
        csv.display()
    );
    Ok(())
}

/// shear.csv and shear.png/svg in `out`; `subtitle` names the run's parameters.
pub fn write_shear(
    rows: &[ShearRow],
    t0: Option<f64>,
    out: &Path,
    subtitle: &str,
) -> Result<std::path::PathBuf, String> {
    let t0v = t0.unwrap_or(f64::NAN);
    let table: Vec<Vec<f64>> = rows
        .iter()
        .map(|r| {
            vec![
                r.step as f64,
                r.t,
                r.t / t0v,
                r.n_tablet as f64,
                r.n_wetted as f64,
                r.mean,
                r.median,
                r.max,
            ]
        })
        .collect();
    let csv = out.join("shear.csv");
    write_csv(
        &csv,
        &[
            "step",
            "t_s",
            "tau",
            "n_tablet",
            "n_wetted",
            "mean_1_s",
            "median_1_s",
            "max_1_s",
        ],
        &table,
    )?;
    let of =
        |f: fn(&ShearRow) -> f64| -> Vec<(f64, f64)> { rows.iter().map(|r| (r.t, f(r))).collect() };
    let n_tab = rows.iter().map(|r| r.n_tablet).max().unwrap_or(0);
    write_plots(
        &out.join("shear"),
        subtitle,
        &[Panel {
            title: format!(
                "Shear rate on the wetted tablet particles (of {n_tab}: those with fluid neighbours)"
            ),
            xlabel: "t (s)".into(),
            ylabel: "shear rate (1/s)".into(),
            series: vec![
                Series::line("mean", of(|r| r.mean)),
                Series::line("median", of(|r| r.median)),
                Series::line("max", of(|r| r.max)),
            ],
            y2label: "wetted tablet particles (-)".into(),
            series2: vec![Series::line(
                "wetted tablet particles (right)",
                of(|r| r.n_wetted as f64),
            )],
            legend: Legend::Auto,
            ..Default::default()
        }],
    )?;
    Ok(csv)
}

/// A test fixture (the unit tests' and tests/analyze_fixes.rs's): one dump snapshot of a
/// fluid lattice (type 1) of spacing 1 mm in simple shear v = (γ z, 0, 0) around a block of
/// tablet particles (type 4) moving with it, so that γ̇ = γ on every wetted tablet particle.
#[doc(hidden)]
pub fn simple_shear_dump(gamma: f64) -> String {
    let dx = 1e-3;
    let mut rows = Vec::new();
    let mut id = 0;
    for i in -8i32..=8 {
        for j in -8i32..=8 {
            for k in -8i32..=8 {
                let (x, y, z) = (i as f64 * dx, j as f64 * dx, k as f64 * dx);
                let tablet = i.abs() <= 2 && j.abs() <= 2 && k.abs() <= 1;
                id += 1;
                rows.push(format!(
                    "{id} {} {x} {y} {z} {} 0 0\n",
                    if tablet { 4 } else { 1 },
                    gamma * z
                ));
            }
        }
    }
    format!(
        "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n-1 1\nITEM: ATOMS id type x y z vx vy vz\n{}",
        rows.len(),
        rows.concat()
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::dumpread::parse_dump;

    /// A fluid lattice in simple shear v = (γ z, 0, 0) around a block of tablet particles
    /// (moving with the fluid, no slip) gives γ̇ = γ on every wetted tablet particle.
    #[test]
    fn recovers_simple_shear() {
        let gamma = 3.7;
        let dx = 1e-3;
        let s = simple_shear_dump(gamma);
        let snaps = parse_dump(&s, "synthetic").unwrap();
        let st = Settings {
            tablet: vec![4],
            fluid: vec![1],
            h: None,
            min_neigh: 6,
        };
        assert!((fluid_spacing(&snaps[0], &[1]).unwrap() - dx).abs() < 1e-12);
        let (h, r) = analyse(&snaps, &st, Some(1e-5)).unwrap();
        assert!((h - 2.45e-3).abs() < 1e-12);
        assert_eq!(r[0].n_tablet, 75);
        assert!(r[0].n_wetted > 40, "{:?}", r[0]);
        assert!((r[0].t - 1e-3).abs() < 1e-15);
        assert!((r[0].mean - gamma).abs() < 1e-9, "{:?}", r[0]);
        assert!((r[0].max - gamma).abs() < 1e-9, "{:?}", r[0]);
        // solid-body rotation has no shear
        let rot = s
            .lines()
            .map(|l| {
                let f: Vec<&str> = l.split_whitespace().collect();
                if f.len() == 8 && f[0].parse::<i64>().is_ok() {
                    let (x, y): (f64, f64) = (f[2].parse().unwrap(), f[3].parse().unwrap());
                    format!(
                        "{} {} {} {} {} {} {} 0",
                        f[0],
                        f[1],
                        f[2],
                        f[3],
                        f[4],
                        -2.0 * y,
                        2.0 * x
                    )
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
        let snaps = parse_dump(&rot, "rot").unwrap();
        let (_, r) = analyse(&snaps, &st, None).unwrap();
        assert!(r[0].max < 1e-9, "{:?}", r[0]);
    }
}
