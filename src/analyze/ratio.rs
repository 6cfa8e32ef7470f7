//! `dmp analyze ratio`: how much longer other release curves (the colon's) take than a
//! reference (the mini-USP II's) to reach the same released fraction — the paper's result 6
//! (≈ 13.5× for PEG, ≈ 20× for Maltose at τ = 1) — and all curves on one τ = t/t0 axis, t0
//! the reference's (the paper's Eq. 17: t0 is the time of the reference's whole release;
//! here, as in `dmp analyze release`, the time it reaches 95 %, or `--t0`).
//!
//! The fraction is `--at F` (comma list), or `--at-tau T`: the reference's released fraction
//! at τ = T (the paper compares at τ = 1, i.e. at the reference's whole release). A curve's
//! time to a fraction is interpolated linearly between its samples ([`Release::time_to`]); a
//! curve that never reaches it gets no ratio, and the table says how far it got.

use super::plot::{write_plots, Panel, Series};
use super::release::{Release, RELEASED, TIME};
use super::{num, read_table, Opts};
use std::fmt::Write as _;
use std::path::Path;

/// The options of `dmp analyze ratio` with their value counts.
pub const OPTIONS: &[(&str, usize)] = &[
    ("ref", 2),
    ("run", 2),
    ("at", 1),
    ("at-tau", 1),
    ("t0", 1),
    ("out", 1),
];

/// One curve's time to a fraction against the reference's.
#[derive(Debug, Clone, PartialEq)]
pub struct Ratio {
    pub name: String,
    pub fraction: f64,
    /// The curve's time to the fraction (s); None when it does not reach it.
    pub t: Option<f64>,
    /// t / t_ref.
    pub ratio: Option<f64>,
}

/// The reference's time to `f` and each run's ratio to it.
pub fn ratios(
    reference: &Release,
    runs: &[(String, Release)],
    f: f64,
) -> Result<Vec<Ratio>, String> {
    let t_ref = reference.time_to(f).filter(|t| *t > 0.0).ok_or_else(|| {
        format!(
            "the reference reaches {:.2} % released only (asked: {:.2} %)",
            100.0 * reference.released.last().copied().unwrap_or(0.0),
            100.0 * f
        )
    })?;
    Ok(runs
        .iter()
        .map(|(name, r)| {
            let t = r.time_to(f);
            Ratio {
                name: name.clone(),
                fraction: f,
                t,
                ratio: t.map(|t| t / t_ref),
            }
        })
        .chain(std::iter::once(Ratio {
            name: "reference".into(),
            fraction: f,
            t: Some(t_ref),
            ratio: Some(1.0),
        }))
        .collect())
}

/// The released fraction of a curve at time t (linear between samples; None past its end).
pub fn released_at(r: &Release, t: f64) -> Option<f64> {
    let k = r.t.partition_point(|x| *x < t);
    if k >= r.t.len() {
        return None;
    }
    if k == 0 {
        return r.released.first().copied();
    }
    let (t0, t1) = (r.t[k - 1], r.t[k]);
    let (a, b) = (r.released[k - 1], r.released[k]);
    Some(if t1 > t0 {
        a + (b - a) * (t - t0) / (t1 - t0)
    } else {
        b
    })
}

fn load(file: &str) -> Result<Release, String> {
    let t = read_table(Path::new(file), &[TIME, RELEASED])?;
    Release::from_table(&t).map_err(|e| format!("{file}: {e}"))
}

pub fn main(args: &[String]) -> Result<(), String> {
    let o = Opts::parse(args, OPTIONS)?;
    let [rname, rfile] = o
        .all("ref")
        .last()
        .map(|v| [v[0].clone(), v[1].clone()])
        .ok_or("dmp analyze ratio needs --ref NAME FILE (the mini-USP II release)")?;
    let reference = load(&rfile)?;
    let runs: Vec<(String, Release)> = o
        .all("run")
        .iter()
        .map(|v| Ok((v[0].clone(), load(&v[1])?)))
        .collect::<Result<_, String>>()?;
    if runs.is_empty() {
        return Err(
            "dmp analyze ratio needs --run NAME FILE (repeated: the colon releases)".into(),
        );
    }
    let t0 = reference.t0(o.num("t0")?);
    if let super::release::T0::EndOfRun(v) = t0 {
        println!(
            "t0 = {v} s: the reference ends before 95 % release, so tau = 1 is its end (pass --t0)"
        );
    }
    let t0v = t0.value();
    let fractions: Vec<f64> = match (o.get("at"), o.num("at-tau")?) {
        (Some(_), Some(_)) => return Err("--at and --at-tau: give one".into()),
        (_, Some(tau)) => vec![released_at(&reference, tau * t0v).ok_or_else(|| {
            format!(
                "--at-tau {tau}: the reference ends at tau = {:.3}",
                reference.t.last().copied().unwrap_or(0.0) / t0v
            )
        })?],
        (Some(s), None) => s
            .split(',')
            .map(|w| num(w.trim(), "--at"))
            .collect::<Result<_, _>>()?,
        (None, None) => vec![0.5],
    };
    let out = o.out_dir()?;
    let mut csv = String::from("name,fraction,t_s,tau,ratio\n");
    let mut all = Vec::new();
    for &f in &fractions {
        if f <= 0.0 || f > 1.0 || f.is_nan() {
            return Err(format!("--at {f}: a released fraction in (0, 1]"));
        }
        let rs = ratios(&reference, &runs, f)?;
        for r in &rs {
            let name = if r.name == "reference" {
                &rname
            } else {
                &r.name
            };
            let show = |v: Option<f64>| v.map_or("nan".to_string(), |v| format!("{v}"));
            let _ = writeln!(
                csv,
                "{name},{f},{},{},{}",
                show(r.t),
                show(r.t.map(|t| t / t0v)),
                show(r.ratio)
            );
            match (r.t, r.ratio) {
                (Some(t), Some(q)) => println!(
                    "{name}: {:.2} % released at t = {t:.4} s (tau = {:.4}): {q:.3}x the {rname}'s time",
                    100.0 * f,
                    t / t0v
                ),
                _ => println!("{name}: never reaches {:.2} % released", 100.0 * f),
            }
        }
        all.extend(rs);
    }
    std::fs::write(out.join("ratio.csv"), csv)
        .map_err(|e| format!("cannot write ratio.csv: {e}"))?;
    let mut series = vec![Series::line(
        &rname,
        (reference.t.iter().zip(&reference.released))
            .map(|(t, r)| (t / t0v, 100.0 * r))
            .collect(),
    )];
    for (name, r) in &runs {
        series.push(Series::line(
            name,
            r.t.iter()
                .zip(&r.released)
                .map(|(t, x)| (t / t0v, 100.0 * x))
                .collect(),
        ));
    }
    let marks = all
        .iter()
        .filter(|r| r.name != "reference")
        .filter_map(|r| Some((r.t? / t0v, format!("{} {:.0}x", r.name, r.ratio?))))
        .collect();
    let panel = Panel {
        title: format!("Release on one tau axis (t0 = {t0v:.4} s, the {rname}'s)"),
        xlabel: "tau = t / t0 (-)".into(),
        ylabel: "drug released (%)".into(),
        series,
        marks,
        logx: true,
        ..Default::default()
    };
    write_plots(&out.join("ratio"), "", &[panel])?;
    println!(
        "-> {}  {}",
        out.join("ratio.csv").display(),
        out.join("ratio.png").display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    fn line(rate: f64, t_end: f64) -> Release {
        let t: Vec<f64> = (0..=100).map(|k| k as f64 * t_end / 100.0).collect();
        Release {
            released: t.iter().map(|t| (rate * t).min(1.0)).collect(),
            undissolved: vec![],
            t,
        }
    }
    #[test]
    fn ratio_of_two_linear_releases() {
        let usp = line(0.1, 10.0);
        let colon = line(0.1 / 13.5, 200.0);
        let rs = ratios(&usp, &[("PEG".into(), colon)], 0.5).unwrap();
        assert!((rs[0].ratio.unwrap() - 13.5).abs() < 1e-9, "{rs:?}");
        assert!((rs[1].t.unwrap() - 5.0).abs() < 1e-9);
        let slow = line(0.001, 10.0);
        let rs = ratios(&usp, &[("slow".into(), slow)], 0.5).unwrap();
        assert_eq!(rs[0].ratio, None);
        assert!(ratios(&line(0.01, 10.0), &[], 0.5).is_err());
        assert!((released_at(&usp, 2.55).unwrap() - 0.255).abs() < 1e-12);
        assert_eq!(released_at(&usp, 11.0), None);
    }
}
