//! `dmp analyze fit`: the mass flow φ* of each run (least-squares slope of the released mass
//! before 95 % release), the fit φ* = ε D^α per X (ordinary least squares of ln φ* on ln D,
//! with standard errors) and with one α common to all X (the paper's α = 0.61), the Péclet
//! number Pe = N d²/D (N in rev/s, d the paddle diameter), and the X whose fit best matches an
//! experimental (Pe, φ) point (smallest |ln(φ_fit/φ_exp)| at D = N d²/Pe). The paper's point is
//! the default: Pe = 9.15e5, φ = 8.29e-9 kg/s (Stamatopoulos et al. 2015, 50 rpm, d = 0.03 m).
//!
//! A single `--run` (or an X whose runs share one D) is a legitimate request: its φ* and Pe
//! are printed and written (fit_points.csv); the fit of α and ε needs runs at two or more
//! different D at one X, and an X without them is said to have none (no error, no usage).

use super::plot::{write_plots, Legend, Panel, Series};
use super::release::{Release, RELEASED, TIME};
use super::{num, read_table, write_csv, Opts};
use std::path::Path;

/// One run's point.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub x: f64,
    pub d: f64,
    pub phi: f64,
}

/// The fit for one X.
#[derive(Debug, Clone, PartialEq)]
pub struct XFit {
    pub x: f64,
    pub n: usize,
    pub alpha: f64,
    pub alpha_se: f64,
    pub eps: f64,
    /// ε·exp(∓ se(ln ε)): a one-standard-error band.
    pub eps_lo: f64,
    pub eps_hi: f64,
    /// ε with the common α.
    pub eps_common: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    pub per_x: Vec<XFit>,
    pub alpha_common: f64,
    pub alpha_common_se: f64,
}

fn stats(p: &[&Point]) -> (f64, f64, f64, f64, f64) {
    let n = p.len() as f64;
    let mx = p.iter().map(|q| q.d.ln()).sum::<f64>() / n;
    let my = p.iter().map(|q| q.phi.ln()).sum::<f64>() / n;
    let sxx = p.iter().map(|q| (q.d.ln() - mx).powi(2)).sum::<f64>();
    let sxy = p
        .iter()
        .map(|q| (q.d.ln() - mx) * (q.phi.ln() - my))
        .sum::<f64>();
    (n, mx, my, sxx, sxy)
}

/// Fit every X with at least two distinct D.
pub fn fit(points: &[Point]) -> Result<Fit, String> {
    let mut xs: Vec<f64> = points.iter().map(|p| p.x).collect();
    xs.sort_by(|a, b| a.total_cmp(b));
    xs.dedup();
    let (mut psxy, mut psxx) = (0.0, 0.0);
    let mut groups = Vec::new();
    for &x in &xs {
        let g: Vec<&Point> = points
            .iter()
            .filter(|p| p.x == x && p.phi > 0.0 && p.d > 0.0)
            .collect();
        let (n, mx, my, sxx, sxy) = stats(&g);
        if n < 2.0 || sxx <= 0.0 {
            return Err(format!(
                "X = {x}: needs runs at two or more different D (has {})",
                g.len()
            ));
        }
        psxx += sxx;
        psxy += sxy;
        groups.push((x, g, n, mx, my, sxx, sxy));
    }
    if groups.is_empty() {
        return Err("no points with positive D and phi".into());
    }
    let ac = psxy / psxx;
    let mut prss = 0.0;
    let mut ntot = 0.0;
    let mut per_x = Vec::new();
    for (x, g, n, mx, my, sxx, sxy) in &groups {
        let alpha = sxy / sxx;
        let b = my - alpha * mx;
        let rss: f64 = g
            .iter()
            .map(|q| (q.phi.ln() - b - alpha * q.d.ln()).powi(2))
            .sum();
        let s2 = if *n > 2.0 { rss / (n - 2.0) } else { f64::NAN };
        let alpha_se = (s2 / sxx).sqrt();
        let b_se = (s2 * (1.0 / n + mx * mx / sxx)).sqrt();
        let bc = my - ac * mx;
        prss += g
            .iter()
            .map(|q| (q.phi.ln() - bc - ac * q.d.ln()).powi(2))
            .sum::<f64>();
        ntot += n;
        per_x.push(XFit {
            x: *x,
            n: *n as usize,
            alpha,
            alpha_se,
            eps: b.exp(),
            eps_lo: (b - b_se).exp(),
            eps_hi: (b + b_se).exp(),
            eps_common: bc.exp(),
        });
    }
    let dof = ntot - groups.len() as f64 - 1.0;
    let alpha_common_se = if dof > 0.0 {
        (prss / dof / psxx).sqrt()
    } else {
        f64::NAN
    };
    Ok(Fit {
        per_x,
        alpha_common: ac,
        alpha_common_se,
    })
}

/// Pe = N d² / D with N in rev/s.
pub fn peclet(rpm: f64, d: f64, diff: f64) -> f64 {
    rpm / 60.0 * d * d / diff
}

/// The X whose (common-α) fit is closest to the experimental point, and each X's predicted φ.
pub fn best_x(f: &Fit, rpm: f64, d: f64, pe: f64, phi: f64) -> (f64, Vec<(f64, f64)>) {
    let dexp = rpm / 60.0 * d * d / pe;
    let pred: Vec<(f64, f64)> = f
        .per_x
        .iter()
        .map(|x| (x.x, x.eps_common * dexp.powf(f.alpha_common)))
        .collect();
    let best = pred
        .iter()
        .min_by(|a, b| (a.1 / phi).ln().abs().total_cmp(&(b.1 / phi).ln().abs()))
        .map(|p| p.0)
        .unwrap_or(f64::NAN);
    (best, pred)
}

/// The options of `dmp analyze fit` with their value counts.
pub const OPTIONS: &[(&str, usize)] = &[
    ("run", 3),
    ("points", 1),
    ("mass", 1),
    ("rpm", 1),
    ("d", 1),
    ("exp", 2),
    ("out", 1),
];

pub fn main(args: &[String]) -> Result<(), String> {
    let o = Opts::parse(args, OPTIONS)?;
    let mass = o.num("mass")?.unwrap_or(566e-6);
    let rpm = o.num("rpm")?.unwrap_or(50.0);
    let d = o.num("d")?.unwrap_or(0.03);
    let (pe_exp, phi_exp) = match o.all("exp").last() {
        Some(v) => (num(&v[0], "--exp Pe")?, num(&v[1], "--exp phi")?),
        None => (9.15e5, 8.29e-9),
    };
    let mut pts = Vec::new();
    for r in o.all("run") {
        let x = num(&r[0], "--run X")?;
        let dd = num(&r[1], "--run D")?;
        let t = read_table(Path::new(&r[2]), &[TIME, RELEASED])?;
        let rel = Release::from_table(&t).map_err(|e| format!("{}: {e}", r[2]))?;
        let phi = rel
            .mass_flow(mass)
            .ok_or_else(|| format!("{}: too few samples for a mass flow", r[2]))?;
        pts.push(Point { x, d: dd, phi });
    }
    if let Some(p) = o.get("points") {
        let t = read_table(Path::new(p), &[&["X"], &["D"], &["phi"]])?;
        let (ix, id, ip) = (
            t.col(&["X"]).ok_or("points: no X column")?,
            t.col(&["D"]).ok_or("points: no D column")?,
            t.col(&["phi", "phi_kg_s"]).ok_or("points: no phi column")?,
        );
        for r in &t.rows {
            pts.push(Point {
                x: r[ix],
                d: r[id],
                phi: r[ip],
            });
        }
    }
    if pts.is_empty() {
        return Err("dmp analyze fit needs --run X D FILE (repeated) or --points CSV".into());
    }
    let out = o.out_dir()?;
    // every run's own result: its mass flow and Péclet number
    write_points(&out, &pts, rpm, d)?;
    for p in &pts {
        println!(
            "run X = {}, D = {:e} m^2/s: Pe = {:.4e}, phi* = {:.4e} kg/s",
            p.x,
            p.d,
            peclet(rpm, d, p.d),
            p.phi
        );
    }
    // the D exponent: per X with runs at two or more different D (a single run, or one D,
    // gives phi* but no slope of ln phi* on ln D)
    let (fittable, single) = split_fittable(&pts);
    for (x, n) in &single {
        println!(
            "X = {x}: no fit phi* = eps D^alpha: {n} run(s) at one D only (the exponent alpha needs runs at two or more different D)"
        );
    }
    if fittable.is_empty() {
        println!(
            "phi* per run -> {} (no X has runs at two or more different D: no alpha, eps or best X)",
            out.join("fit_points.csv").display()
        );
        return Ok(());
    }
    let f = fit(&fittable)?;
    let (best, pred) = best_x(&f, rpm, d, pe_exp, phi_exp);
    write_fit(&out, &fittable, &f, &pred, rpm, d, (pe_exp, phi_exp))?;
    println!(
        "alpha (common) = {:.4} +- {:.4}",
        f.alpha_common, f.alpha_common_se
    );
    for x in &f.per_x {
        println!(
            "X = {}: n = {}, alpha = {:.4} +- {:.4}, eps = {:.4e} [{:.4e}, {:.4e}], eps(common alpha) = {:.4e}",
            x.x, x.n, x.alpha, x.alpha_se, x.eps, x.eps_lo, x.eps_hi, x.eps_common
        );
    }
    println!(
        "experimental point Pe = {pe_exp:.4e}, phi = {phi_exp:.4e} kg/s: best X = {best} -> {}",
        out.join("fit.csv").display()
    );
    Ok(())
}

/// The points of the X with positive phi* and D at two or more different D (those [`fit`]
/// takes), and (X, runs) of each other X.
pub fn split_fittable(pts: &[Point]) -> (Vec<Point>, Vec<(f64, usize)>) {
    let mut xs: Vec<f64> = pts.iter().map(|p| p.x).collect();
    xs.sort_by(|a, b| a.total_cmp(b));
    xs.dedup();
    let (mut fittable, mut single) = (Vec::new(), Vec::new());
    for x in xs {
        let g: Vec<&Point> = pts
            .iter()
            .filter(|p| p.x == x && p.phi > 0.0 && p.d > 0.0)
            .collect();
        let two_d = g.iter().any(|p| p.d != g[0].d);
        if two_d {
            fittable.extend(g.into_iter().cloned());
        } else {
            single.push((x, pts.iter().filter(|p| p.x == x).count()));
        }
    }
    (fittable, single)
}

/// fit_points.csv: X, D, Pe and phi* of every run (fit or not).
fn write_points(out: &Path, pts: &[Point], rpm: f64, d: f64) -> Result<(), String> {
    let rows: Vec<Vec<f64>> = pts
        .iter()
        .map(|p| vec![p.x, p.d, peclet(rpm, d, p.d), p.phi])
        .collect();
    write_csv(&out.join("fit_points.csv"), &["X", "D", "Pe", "phi"], &rows)
}

fn write_fit(
    out: &Path,
    pts: &[Point],
    f: &Fit,
    pred: &[(f64, f64)],
    rpm: f64,
    d: f64,
    exp: (f64, f64),
) -> Result<(), String> {
    let rows: Vec<Vec<f64>> = f
        .per_x
        .iter()
        .zip(pred)
        .map(|(x, p)| {
            vec![
                x.x,
                x.n as f64,
                x.alpha,
                x.alpha_se,
                x.eps,
                x.eps_lo,
                x.eps_hi,
                f.alpha_common,
                f.alpha_common_se,
                x.eps_common,
                p.1,
            ]
        })
        .collect();
    write_csv(
        &out.join("fit.csv"),
        &[
            "X",
            "n",
            "alpha",
            "alpha_se",
            "eps",
            "eps_lo",
            "eps_hi",
            "alpha_common",
            "alpha_common_se",
            "eps_common",
            "phi_at_exp_Pe",
        ],
        &rows,
    )?;
    let mut by_d = Vec::new();
    let mut by_pe = Vec::new();
    for x in &f.per_x {
        let g: Vec<&Point> = pts.iter().filter(|p| p.x == x.x).collect();
        by_d.push(Series::points(
            &format!("X = {}", x.x),
            g.iter().map(|p| (p.d, p.phi)).collect(),
        ));
        let (dlo, dhi) = g
            .iter()
            .fold((f64::INFINITY, 0.0f64), |a, p| (a.0.min(p.d), a.1.max(p.d)));
        let line: Vec<(f64, f64)> = (0..=20)
            .map(|k| {
                let dd = dlo * (dhi / dlo).powf(k as f64 / 20.0);
                (dd, x.eps_common * dd.powf(f.alpha_common))
            })
            .collect();
        by_d.push(Series::line(
            &format!("fit ε = {:.2e}", x.eps_common),
            line.clone(),
        ));
        by_pe.push(Series::points(
            &format!("X = {}", x.x),
            g.iter().map(|p| (peclet(rpm, d, p.d), p.phi)).collect(),
        ));
    }
    by_pe.push(Series::points("experiment", vec![exp]));
    let subtitle = format!(
        "{} runs; N = {rpm} rpm, d = {d} m; experiment: Pe = {:.3e}, φ = {:.3e} kg/s",
        pts.len(),
        exp.0,
        exp.1
    );
    write_plots(
        &out.join("fit"),
        &subtitle,
        &[
            Panel {
                title: format!("Mass flow φ* = ε D^α, α = {:.3}", f.alpha_common),
                xlabel: "D (m²/s)".into(),
                ylabel: "φ* (kg/s)".into(),
                logx: true,
                logy: true,
                series: by_d,
                legend: Legend::LowerRight,
                ..Default::default()
            },
            Panel {
                title: "Mass flow against Pe = N d²/D".into(),
                xlabel: "Pe (-)".into(),
                ylabel: "φ* (kg/s)".into(),
                logx: true,
                logy: true,
                series: by_pe,
                legend: Legend::LowerLeft,
                ..Default::default()
            },
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's Table 8 and α = 0.61 are recovered from points generated with ±2 %
    /// deterministic scatter, and X = 0.35 matches the experimental point.
    #[test]
    fn recovers_paper_constants() {
        let eps = [(0.1, 2.3e-3), (0.35, 2.9e-3), (0.6, 2.4e-3), (0.85, 1.9e-3)];
        let ds = [8e-6, 8e-7, 8e-8, 8e-9, 8e-10];
        let mut pts = Vec::new();
        for (k, (x, e)) in eps.iter().enumerate() {
            for (j, d) in ds.iter().enumerate() {
                let noise = 1.0 + 0.02 * (((k * 5 + j) * 7919 % 13) as f64 / 6.0 - 1.0);
                pts.push(Point {
                    x: *x,
                    d: *d,
                    phi: e * d.powf(0.61) * noise,
                });
            }
        }
        let f = fit(&pts).unwrap();
        assert!((f.alpha_common - 0.61).abs() < 0.005, "{f:?}");
        assert!(f.alpha_common_se > 0.0 && f.alpha_common_se < 0.01);
        for (x, (_, e)) in f.per_x.iter().zip(eps) {
            assert!((x.alpha - 0.61).abs() < 0.01, "{x:?}");
            assert!((x.eps_common / e - 1.0).abs() < 0.05, "{x:?}");
            assert!(x.eps_lo < x.eps && x.eps < x.eps_hi);
        }
        let (best, _) = best_x(&f, 50.0, 0.03, 9.15e5, 8.29e-9);
        assert_eq!(best, 0.35);
        // exact data: exact constants
        let exact: Vec<Point> = ds
            .iter()
            .map(|d| Point {
                x: 0.1,
                d: *d,
                phi: 2.3e-3 * d.powf(0.61),
            })
            .collect();
        let f = fit(&exact).unwrap();
        assert!((f.alpha_common - 0.61).abs() < 1e-12);
        assert!((f.per_x[0].eps / 2.3e-3 - 1.0).abs() < 1e-10);
        assert!((peclet(50.0, 0.03, 8.21e-10) - 9.135e5).abs() < 1e3);
        assert!(fit(&exact[..1]).is_err());
    }
}
