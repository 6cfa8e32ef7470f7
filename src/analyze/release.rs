//! `dmp analyze release FILE`: released fraction, released mass and undissolved tablet
//! particles against t and τ = t/t0 (the paper's Eq. 17), CSV + plots (the paper's Fig. 8).
//!
//! Columns are found by name: time (`v_time`, `Time`, `time`, `t`, `t_s`), released fraction
//! (`v_released`, `released`, `released_fraction`) and undissolved count (`c_ntab`, `ntab`,
//! `undissolved`). t0 is `--t0`, else the time the released fraction first reaches 95 % (the
//! tablet is "dissolved" when every particle is below the 5 % solubility threshold), else the
//! last time of the series (then τ = 1 only marks the end of the run: said on stdout).

use super::plot::{write_plots, Panel, Series};
use super::{read_table, write_csv, Opts};

pub const TIME: &[&str] = &["v_time", "Time", "time", "t", "t_s"];
pub const RELEASED: &[&str] = &["v_released", "released", "released_fraction"];
pub const COUNT: &[&str] = &["c_ntab", "ntab", "undissolved"];

/// One release profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Release {
    pub t: Vec<f64>,
    pub released: Vec<f64>,
    pub undissolved: Vec<f64>,
}

/// Where t0 came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum T0 {
    Given(f64),
    Reached95(f64),
    EndOfRun(f64),
}

impl T0 {
    pub fn value(self) -> f64 {
        match self {
            T0::Given(v) | T0::Reached95(v) | T0::EndOfRun(v) => v,
        }
    }
}

impl Release {
    pub fn from_table(t: &super::Table) -> Result<Release, String> {
        let it = t
            .col(TIME)
            .ok_or("no time column (v_time, Time, time, t)")?;
        let ir = t
            .col(RELEASED)
            .ok_or("no released-fraction column (v_released, released)")?;
        let ic = t.col(COUNT);
        Ok(Release {
            t: t.column(it),
            released: t.column(ir),
            undissolved: ic.map(|i| t.column(i)).unwrap_or_default(),
        })
    }
    /// The dissolution time: first time the released fraction reaches `level` (interpolated).
    pub fn time_to(&self, level: f64) -> Option<f64> {
        for k in 0..self.t.len() {
            if self.released[k] >= level {
                if k == 0 {
                    return Some(self.t[0]);
                }
                let (r0, r1) = (self.released[k - 1], self.released[k]);
                let f = if r1 > r0 {
                    (level - r0) / (r1 - r0)
                } else {
                    1.0
                };
                return Some(self.t[k - 1] + f * (self.t[k] - self.t[k - 1]));
            }
        }
        None
    }
    pub fn t0(&self, given: Option<f64>) -> T0 {
        if let Some(g) = given {
            return T0::Given(g);
        }
        if let Some(t) = self.time_to(0.95) {
            if t > 0.0 {
                return T0::Reached95(t);
            }
        }
        T0::EndOfRun(self.t.last().copied().unwrap_or(1.0))
    }
    /// Mass flow (kg/s): least-squares slope of released mass against time over the samples
    /// before 95 % release (the paper's mean API flow φ).
    pub fn mass_flow(&self, tablet_mass: f64) -> Option<f64> {
        let pts: Vec<(f64, f64)> = self
            .t
            .iter()
            .zip(&self.released)
            .filter(|(_, r)| **r < 0.95)
            .map(|(t, r)| (*t, r * tablet_mass))
            .collect();
        if pts.len() < 2 {
            return None;
        }
        let n = pts.len() as f64;
        let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
        let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
        let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
        let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        (sxx > 0.0).then(|| sxy / sxx)
    }
}

/// The options of `dmp analyze release` with their value counts.
pub const OPTIONS: &[(&str, usize)] = &[("t0", 1), ("mass", 1), ("out", 1)];

pub fn main(args: &[String]) -> Result<(), String> {
    let o = Opts::parse(args, OPTIONS)?;
    let [file] = o.positional.as_slice() else {
        return Err("dmp analyze release needs one file".into());
    };
    let out = o.out_dir()?;
    let mass = o.num("mass")?.unwrap_or(566e-6);
    let table = read_table(std::path::Path::new(file), &[TIME, RELEASED])?;
    let rel = Release::from_table(&table)?;
    let t0 = rel.t0(o.num("t0")?);
    let (csv, stem) = write_release(&rel, t0, mass, &out)?;
    match t0 {
        T0::Given(v) => println!("t0 = {v} s (given)"),
        T0::Reached95(v) => println!("t0 = {v} s (95 % released)"),
        T0::EndOfRun(v) => println!(
            "t0 = {v} s: the run ends before 95 % release, so tau = 1 is the end of the run (pass --t0)"
        ),
    }
    if let Some(phi) = rel.mass_flow(mass) {
        println!("mean mass flow phi = {phi:.4e} kg/s (tablet mass {mass} kg)");
    }
    println!(
        "released at the end: {:.4} %  ->  {}  {}.png  {}.svg",
        100.0 * rel.released.last().copied().unwrap_or(0.0),
        csv.display(),
        stem.display(),
        stem.display()
    );
    Ok(())
}

/// release.csv and release.png/svg in `out`.
pub fn write_release(
    rel: &Release,
    t0: T0,
    mass: f64,
    out: &std::path::Path,
) -> Result<(std::path::PathBuf, std::path::PathBuf), String> {
    let t0v = t0.value();
    let rows: Vec<Vec<f64>> = (0..rel.t.len())
        .map(|k| {
            vec![
                rel.t[k],
                rel.t[k] / t0v,
                rel.released[k],
                rel.released[k] * mass,
                rel.undissolved.get(k).copied().unwrap_or(f64::NAN),
            ]
        })
        .collect();
    let csv = out.join("release.csv");
    write_csv(
        &csv,
        &[
            "t_s",
            "tau",
            "released_fraction",
            "released_mass_kg",
            "undissolved",
        ],
        &rows,
    )?;
    let pct: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], 100.0 * r[2])).collect();
    let pct_tau: Vec<(f64, f64)> = rows.iter().map(|r| (r[1], 100.0 * r[2])).collect();
    let cnt: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[4])).collect();
    let mut panels = vec![
        Panel {
            title: "Drug release".into(),
            xlabel: "t (s)".into(),
            ylabel: "drug released (%)".into(),
            series: vec![Series::line("released", pct)],
            ..Default::default()
        },
        Panel {
            title: format!("Drug release against tau = t/t0 (t0 = {:.4} s)", t0v),
            xlabel: "tau (-)".into(),
            ylabel: "drug released (%)".into(),
            series: vec![Series::line("released", pct_tau)],
            ..Default::default()
        },
    ];
    if !rel.undissolved.is_empty() {
        panels.push(Panel {
            title: "Tablet particles not yet dissolved".into(),
            xlabel: "t (s)".into(),
            ylabel: "tablet particles (-)".into(),
            series: vec![Series::line("undissolved", cnt)],
            ..Default::default()
        });
    }
    let stem = out.join("release");
    write_plots(&stem, &panels)?;
    Ok((csv, stem))
}

#[cfg(test)]
mod tests {
    use super::*;
    fn linear() -> Release {
        let t: Vec<f64> = (0..=20).map(|k| k as f64 * 0.5).collect();
        let released = t.iter().map(|t| (t / 10.0).min(1.0)).collect();
        Release {
            undissolved: t.iter().map(|t| 582.0 * (1.0 - t / 10.0)).collect(),
            t,
            released,
        }
    }
    #[test]
    fn t0_and_flow() {
        let r = linear();
        assert!((r.time_to(0.95).unwrap() - 9.5).abs() < 1e-12);
        assert_eq!(r.t0(None), T0::Reached95(9.5));
        assert_eq!(r.t0(Some(90.0)), T0::Given(90.0));
        // 566 mg over 10 s
        assert!((r.mass_flow(566e-6).unwrap() - 56.6e-6).abs() < 1e-12);
        let short = Release {
            t: vec![0.0, 1.0],
            released: vec![0.0, 0.1],
            undissolved: vec![],
        };
        assert_eq!(short.t0(None), T0::EndOfRun(1.0));
    }
    #[test]
    fn writes_outputs() {
        let d = tempfile::tempdir().unwrap();
        let (csv, stem) = write_release(&linear(), T0::Given(10.0), 566e-6, d.path()).unwrap();
        let text = std::fs::read_to_string(csv).unwrap();
        assert!(text.starts_with("t_s,tau,released_fraction,released_mass_kg,undissolved\n"));
        assert!(text.lines().nth(21).unwrap().starts_with("10,1,1,"));
        assert!(stem.with_extension("png").exists() && stem.with_extension("svg").exists());
    }
}
