//! `dmp analyze midplane DUMP…`: the time-averaged fluid velocity on the vertical mid-plane of
//! the stirred vessel (decks/validation/stirred.in writes `midplane.dump`: the fluid particles
//! with |y| < dx/2), for the comparison with the PIV pattern of Wang & Armenante (2016) in the
//! paper's Fig. 4.
//!
//! The plane y = 0 is folded onto the r–z half plane (r = |x|): the radial component is
//! u_r = vx·sign(x), the axial u_z = vz, the tangential u_θ = vy·sign(x) (positive in the
//! paddle's sense for a rotation about +z). Particles are binned on a square (r, z) grid and
//! the bin means are averaged over every snapshot from `--from` seconds (default: the second
//! half of the snapshots), so the rotating blade's angle is averaged out as in a time-averaged
//! PIV field. Writes `midplane.csv` (one row per bin) and `midplane.png/.svg` (arrows of
//! (u_r, u_z), with the blade outlined), and prints the mean velocities of the regions that
//! make the pattern: the radial jet off the blade tip, and the axial flow along the wall and
//! near the axis above and below the blade (the upper and lower circulation loops).

use super::plot::{register_fonts, FONT};
use super::{write_csv, Opts};
use crate::compare::dumpread::Snapshot;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// Geometry used for the region summary and the blade outline (the miniusp2 deck's defaults).
#[derive(Debug, Clone)]
pub struct Geometry {
    /// vessel radius
    pub r_vessel: f64,
    /// blade half-width (tip radius)
    pub r_tip: f64,
    /// blade bottom and top
    pub zb: (f64, f64),
    /// fill height (top of the plot)
    pub fill: f64,
}

impl Default for Geometry {
    fn default() -> Self {
        Geometry {
            r_vessel: 0.021,
            r_tip: 0.015,
            zb: (0.010, 0.0195),
            fill: 0.0808,
        }
    }
}

/// One (r, z) bin of the averaged field.
#[derive(Debug, Clone, PartialEq)]
pub struct Bin {
    pub r: f64,
    pub z: f64,
    /// particle samples over all snapshots
    pub n: usize,
    pub ur: f64,
    pub uz: f64,
    pub ut: f64,
}

/// Average the folded velocity field of `snaps` on bins of size `bin` (m).
pub fn average(snaps: &[&Snapshot], bin: f64) -> Result<Vec<Bin>, String> {
    let mut acc: BTreeMap<(i64, i64), (usize, f64, f64, f64)> = BTreeMap::new();
    for s in snaps {
        let c = |n: &str| {
            s.col(n)
                .ok_or_else(|| format!("{}: dump has no column {n}", s.file))
        };
        let (ix, iz, ivx, ivy, ivz) = (c("x")?, c("z")?, c("vx")?, c("vy")?, c("vz")?);
        for row in &s.rows {
            let x = row[ix];
            let sg = if x < 0.0 { -1.0 } else { 1.0 };
            let r = x.abs();
            let key = ((r / bin).floor() as i64, (row[iz] / bin).floor() as i64);
            let e = acc.entry(key).or_insert((0, 0.0, 0.0, 0.0));
            e.0 += 1;
            e.1 += sg * row[ivx];
            e.2 += row[ivz];
            e.3 += sg * row[ivy];
        }
    }
    Ok(acc
        .into_iter()
        .map(|((i, k), (n, ur, uz, ut))| Bin {
            r: (i as f64 + 0.5) * bin,
            z: (k as f64 + 0.5) * bin,
            n,
            ur: ur / n as f64,
            uz: uz / n as f64,
            ut: ut / n as f64,
        })
        .collect())
}

/// Sample-weighted mean of (u_r, u_z, u_θ) over the bins whose centres lie in the box.
pub fn region_mean(bins: &[Bin], r: (f64, f64), z: (f64, f64)) -> Option<(f64, f64, f64, usize)> {
    let mut n = 0usize;
    let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
    for q in bins {
        if q.r >= r.0 && q.r < r.1 && q.z >= z.0 && q.z < z.1 {
            n += q.n;
            a += q.ur * q.n as f64;
            b += q.uz * q.n as f64;
            c += q.ut * q.n as f64;
        }
    }
    (n > 0).then(|| (a / n as f64, b / n as f64, c / n as f64, n))
}

/// The named regions of the pattern: (name, r range, z range, the component that shows it).
pub fn regions(g: &Geometry) -> Vec<(&'static str, (f64, f64), (f64, f64), &'static str)> {
    let (z0, z1) = g.zb;
    let above = (z1, z1 + 0.02);
    vec![
        (
            "jet off the blade tip",
            (g.r_tip, g.r_vessel),
            (z0, z1),
            "u_r",
        ),
        (
            "wall, above the blade",
            (0.75 * g.r_vessel, g.r_vessel),
            above,
            "u_z",
        ),
        ("axis, above the blade", (0.004, 0.010), above, "u_z"),
        (
            "wall, below the blade",
            (0.010, g.r_vessel),
            (0.0, z0),
            "u_z",
        ),
        ("axis, below the blade", (0.0, 0.006), (0.0, z0), "u_z"),
    ]
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    bins: &[Bin],
    g: &Geometry,
    bin: f64,
    title: &str,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let ztop = g.fill.max(bins.iter().map(|b| b.z).fold(0.0, f64::max)) + bin;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, (FONT, 18))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..(g.r_vessel * 1e3 + 1.0), 0.0..(ztop * 1e3))
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("r (mm), both halves of the plane y = 0")
        .y_desc("z (mm)")
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .draw()
        .map_err(e)?;
    // arrows: the 90th percentile of |(u_r, u_z)| over the bins spans 1.2 bins (a few fast
    // bins of few samples would otherwise shrink every other arrow to a dot)
    let mut mags: Vec<f64> = bins
        .iter()
        .filter(|b| b.n >= 3)
        .map(|b| b.ur.hypot(b.uz))
        .collect();
    mags.sort_by(|a, b| a.total_cmp(b));
    let uref = mags
        .get(mags.len() * 9 / 10)
        .copied()
        .unwrap_or(1.0)
        .max(1e-12);
    let s = 1.2 * bin * 1e3 / uref;
    let blue = RGBColor(31, 119, 180);
    for b in bins.iter().filter(|b| b.n >= 3) {
        let (x0, y0) = (b.r * 1e3, b.z * 1e3);
        let (mut dx, mut dy) = (b.ur * s, b.uz * s);
        let l = dx.hypot(dy);
        if l > 2.0 * bin * 1e3 {
            // clipped at two bins
            dx *= 2.0 * bin * 1e3 / l;
            dy *= 2.0 * bin * 1e3 / l;
        }
        let (x1, y1) = (x0 + dx, y0 + dy);
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(x0, y0), (x1, y1)],
                blue.stroke_width(1),
            )))
            .map_err(e)?;
        let len = dx.hypot(dy);
        if len > 1e-9 {
            let (ux, uy) = (dx / len, dy / len);
            let hl = 0.35 * len;
            let head = |sgn: f64| {
                (
                    x1 - hl * (ux * 0.94 - sgn * uy * 0.34),
                    y1 - hl * (uy * 0.94 + sgn * ux * 0.34),
                )
            };
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![head(1.0), (x1, y1), head(-1.0)],
                    blue.stroke_width(1),
                )))
                .map_err(e)?;
        }
    }
    // blade outline and vessel wall
    let (z0, z1) = g.zb;
    let red = RGBColor(214, 39, 40);
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![
                (0.0, z0 * 1e3),
                (g.r_tip * 1e3, z0 * 1e3),
                (g.r_tip * 1e3, z1 * 1e3),
                (0.0, z1 * 1e3),
            ],
            red.stroke_width(2),
        )))
        .map_err(e)?;
    let wall: Vec<(f64, f64)> = (0..=40)
        .map(|k| {
            let a = std::f64::consts::FRAC_PI_2 * k as f64 / 40.0;
            (
                g.r_vessel * a.sin() * 1e3,
                (g.r_vessel - g.r_vessel * a.cos()) * 1e3,
            )
        })
        .chain(std::iter::once((g.r_vessel * 1e3, ztop * 1e3)))
        .collect();
    chart
        .draw_series(std::iter::once(PathElement::new(
            wall,
            BLACK.stroke_width(2),
        )))
        .map_err(e)?;
    root.present().map_err(|e| e.to_string())
}

pub fn write_plot(
    stem: &Path,
    bins: &[Bin],
    g: &Geometry,
    bin: f64,
    title: &str,
) -> Result<(), String> {
    register_fonts();
    let (w, h) = (560u32, 900u32);
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    {
        let bm = BitMapBackend::new(&png, (w, h));
        draw(bm.into_drawing_area(), bins, g, bin, title)
            .map_err(|e| format!("{}: {e}", png.display()))?;
    }
    {
        let sv = SVGBackend::new(&svg, (w, h));
        draw(sv.into_drawing_area(), bins, g, bin, title)
            .map_err(|e| format!("{}: {e}", svg.display()))?;
    }
    Ok(())
}

fn snap_time(s: &Snapshot, dt: Option<f64>) -> f64 {
    s.time
        .unwrap_or_else(|| s.step as f64 * dt.unwrap_or(f64::NAN))
}

/// The options of `dmp analyze midplane` with their value counts.
pub const OPTIONS: &[(&str, usize)] = &[("from", 1), ("bin", 1), ("dt", 1), ("out", 1)];

pub fn main(args: &[String]) -> Result<(), String> {
    let o = Opts::parse(args, OPTIONS)?;
    if o.positional.is_empty() {
        return Err(
            "dmp analyze midplane needs a dump (midplane.dump of decks/validation/stirred.in)"
                .into(),
        );
    }
    let snaps = super::read_dumps(&o.positional)?;
    if snaps.is_empty() {
        return Err("no snapshots in the dump".into());
    }
    let dt = o.num("dt")?;
    let used: Vec<&Snapshot> = match o.num("from")? {
        Some(t) => snaps.iter().filter(|s| snap_time(s, dt) >= t).collect(),
        None => snaps[snaps.len() / 2..].iter().collect(),
    };
    if used.is_empty() {
        return Err("no snapshot at or after --from".into());
    }
    let bin = o.num("bin")?.unwrap_or(0.003);
    let g = Geometry::default();
    let bins = average(&used, bin)?;
    let out = o.out_dir()?;
    let table: Vec<Vec<f64>> = bins
        .iter()
        .map(|b| vec![b.r, b.z, b.n as f64, b.ur, b.uz, b.ut, b.ur.hypot(b.uz)])
        .collect();
    write_csv(
        &out.join("midplane.csv"),
        &[
            "r_m",
            "z_m",
            "samples",
            "u_r_m_s",
            "u_z_m_s",
            "u_theta_m_s",
            "u_rz_m_s",
        ],
        &table,
    )?;
    let (t0, t1) = (snap_time(used[0], dt), snap_time(used[used.len() - 1], dt));
    let title = format!("Mid-plane (u_r, u_z), t = {t0:.1}-{t1:.1} s");
    write_plot(&out.join("midplane"), &bins, &g, bin, &title)?;
    println!(
        "{} snapshots (t = {t0:.3} ... {t1:.3} s), {} bins of {:.1} mm -> {} midplane.png midplane.svg",
        used.len(),
        bins.len(),
        bin * 1e3,
        out.join("midplane.csv").display()
    );
    for (name, r, z, comp) in regions(&g) {
        match region_mean(&bins, r, z) {
            Some((ur, uz, ut, n)) => println!(
                "{name:24} r {:4.1}-{:4.1} mm, z {:4.1}-{:4.1} mm: u_r {ur:+.4} u_z {uz:+.4} u_theta {ut:+.4} m/s ({n} samples; shows {comp})",
                r.0 * 1e3,
                r.1 * 1e3,
                z.0 * 1e3,
                z.1 * 1e3
            ),
            None => println!("{name:24}: no fluid samples"),
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn snap(rows: Vec<Vec<f64>>) -> Snapshot {
        let text = format!(
            "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n-1 1\nITEM: ATOMS id type x y z vx vy vz\n{}",
            rows.len(),
            rows.iter()
                .enumerate()
                .map(|(k, r)| format!("{} 1 {} 0 {} {} {} {}\n", k + 1, r[0], r[1], r[2], r[3], r[4]))
                .collect::<String>()
        );
        crate::compare::dumpread::parse_dump(&text, "t")
            .unwrap()
            .remove(0)
    }

    #[test]
    fn folds_both_halves_onto_r_z() {
        // an outward radial jet on both sides and a swirl in the +z sense: x>0 moves +y, x<0 -y
        let s = snap(vec![
            vec![0.0105, 0.0155, 0.02, 0.05, 0.0],
            vec![-0.0105, 0.0155, -0.02, -0.05, 0.0],
        ]);
        let bins = average(&[&s], 0.003).unwrap();
        assert_eq!(bins.len(), 1);
        let b = &bins[0];
        assert_eq!(b.n, 2);
        assert!((b.ur - 0.02).abs() < 1e-12 && (b.ut - 0.05).abs() < 1e-12 && b.uz.abs() < 1e-12);
        assert!((b.r - 0.0105).abs() < 1e-12 && (b.z - 0.0165).abs() < 1e-12);
        let g = Geometry::default();
        let jet = region_mean(&bins, (0.0, 0.021), (0.0, 0.03)).unwrap();
        assert!((jet.0 - 0.02).abs() < 1e-12);
        let dir = tempfile::tempdir().unwrap();
        write_plot(&dir.path().join("m"), &bins, &g, 0.003, "test").unwrap();
        assert!(dir.path().join("m.png").exists() && dir.path().join("m.svg").exists());
    }
}
