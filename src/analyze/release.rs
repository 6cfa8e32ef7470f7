//! `dmp analyze release FILE`: released fraction, released mass and undissolved tablet
//! particles against t and τ = t/t0 (the paper's Eq. 17), and the paper's four release stages
//! where detected ([`Stages`]): CSV + plots (the paper's Fig. 8). The plot's subtitle names the
//! run's parameters when a `command.txt` (written by `dmp study`) lies beside FILE.
//!
//! Columns are found by name: time (`v_time`, `Time`, `time`, `t`, `t_s`), released fraction
//! (`v_released`, `released`, `released_fraction`) and undissolved count (`c_ntab`, `ntab`,
//! `undissolved`). t0 is `--t0`, else the time the released fraction first reaches 95 % (the
//! tablet is "dissolved" when every particle is below the 5 % solubility threshold), else the
//! last time of the series (then τ = 1 only marks the end of the run: said on stdout).

use super::plot::{write_plots, Legend, Panel, Series};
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
    let dir = std::path::Path::new(file)
        .parent()
        .unwrap_or(std::path::Path::new("."));
    let (csv, stem) = write_release(&rel, t0, mass, &out, &super::runinfo::subtitle_in(dir))?;
    match t0 {
        T0::Given(v) => println!("t0 = {v} s (given)"),
        T0::Reached95(v) => println!("t0 = {v} s (95 % released)"),
        T0::EndOfRun(v) => println!(
            "t0 = {v} s: the run ends before 95 % release, so tau = 1 is the end of the run (pass --t0)"
        ),
    }
    let stages = rel.stages();
    for (k, s) in stages.starts.iter().enumerate() {
        if let Some(s) = s {
            println!("release stage {} starts at t = {s:.4} s", k + 2);
        }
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

/// The paper's four release stages (Schütt et al. 2022, Fig. 8 and its text): 1, an almost
/// linear release while water and drug diffuse; 2, still linear but slower (the first
/// particles detach; the soaked outer layer resists the mass transfer); 3, a detachment burst
/// (more particles detach and the release speeds up for a while); 4, fragments detach and the
/// release speeds up again. `starts` holds the start times of stages 2, 3 and 4 where found.
///
/// The detector reads the release rate only: `rate[k]` is the least-squares slope of the
/// released fraction over a centred window of `2·half + 1` samples (`half` = n/24, at least 2),
/// over the samples before 95 % release. With θ = [`STAGE_THETA`] and a change counted only
/// when it holds for `half + 1` rate samples in a row (noise of one window does not count):
/// stage 2 starts where the rate falls below (1 − θ) of the initial rate (the mean of the
/// first `half + 1` rates); stage 3 where it rises by θ over its lowest value since stage 2
/// (by at least θ·10 % of the initial rate, so a near-zero rate's noise does not count); the
/// burst is over where the rate falls below (1 − θ) of its highest value since stage 3; stage
/// 4 starts where it then rises by θ over its lowest value since. A stage's start is the
/// first sample of its run of changed rates. Stages 3 and 4 are detachment stages: where the
/// undissolved tablet count is known, a rise of the rate counts as one only if the tablet loses
/// particles near it (from one window's width before its start to two after), so the wiggles
/// of a release from an intact tablet are no "burst". Without 95 % release or enough samples
/// the later stages are simply not found: the plot marks only the stages detected.
#[derive(Debug, Clone, PartialEq)]
pub struct Stages {
    /// Start times (s) of stages 2, 3 and 4.
    pub starts: [Option<f64>; 3],
    /// The windowed release rate (fraction/s) at each time, for the plot.
    pub rate: Vec<(f64, f64)>,
}

/// The relative change of the release rate that counts as a new stage.
pub const STAGE_THETA: f64 = 0.25;

/// Least-squares slope of `y` on `x`.
fn slope(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxx: f64 = x.iter().map(|v| (v - mx).powi(2)).sum();
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

impl Release {
    /// The release stages of the module's [`Stages`] detector.
    pub fn stages(&self) -> Stages {
        let n = self
            .released
            .iter()
            .take_while(|r| **r < 0.95)
            .count()
            .min(self.t.len());
        let half = (n / 24).max(2);
        let rate: Vec<(f64, f64)> = (half..n.saturating_sub(half))
            .filter_map(|k| {
                let r = k - half..k + half + 1;
                Some((self.t[k], slope(&self.t[r.clone()], &self.released[r])?))
            })
            .collect();
        let mut starts = [None; 3];
        let p = half + 1;
        if rate.len() < 3 * p {
            return Stages { starts, rate };
        }
        let g: Vec<f64> = rate.iter().map(|r| r.1).collect();
        let s1 = g[..p].iter().sum::<f64>() / p as f64;
        let floor = STAGE_THETA * 0.1 * s1.abs();
        // the first k ≥ from where `cond` holds on p rates in a row (and `accept(k)`)
        let run_if = |from: usize,
                      cond: &dyn Fn(usize) -> bool,
                      accept: &dyn Fn(usize) -> bool|
         -> Option<usize> {
            let mut len = 0;
            for k in from..g.len() {
                len = if cond(k) { len + 1 } else { 0 };
                if len >= p && accept(k + 1 - p) {
                    return Some(k + 1 - p);
                }
            }
            None
        };
        let run = |from: usize, cond: &dyn Fn(usize) -> bool| run_if(from, cond, &|_| true);
        // tablet particles lost near the rate's rise at k (always, without a count)
        let known = self.undissolved.len() == self.t.len();
        let count_at = |t: f64| {
            let i = self.t.partition_point(|x| *x <= t).max(1) - 1;
            self.undissolved[i]
        };
        let detaches = |k: usize| {
            !known || {
                let (a, b) = (k.saturating_sub(p), (k + 2 * p).min(g.len() - 1));
                count_at(rate[b].0) < count_at(rate[a].0)
            }
        };
        let lowest = |a: usize, b: usize| g[a..=b].iter().copied().fold(f64::INFINITY, f64::min);
        let highest = |a: usize, b: usize| g[a..=b].iter().copied().fold(f64::MIN, f64::max);
        let rise = |lo: f64| lo + (STAGE_THETA * lo.abs()).max(floor);
        let Some(k2) = run(p, &|k| g[k] < (1.0 - STAGE_THETA) * s1) else {
            return Stages { starts, rate };
        };
        starts[0] = Some(rate[k2].0);
        let Some(k3) = run_if(k2, &|k| g[k] > rise(lowest(k2, k)), &detaches) else {
            return Stages { starts, rate };
        };
        starts[1] = Some(rate[k3].0);
        let Some(kb) = run(k3, &|k| g[k] < (1.0 - STAGE_THETA) * highest(k3, k)) else {
            return Stages { starts, rate };
        };
        if let Some(k4) = run_if(kb, &|k| g[k] > rise(lowest(kb, k)), &detaches) {
            starts[2] = Some(rate[k4].0);
        }
        Stages { starts, rate }
    }
}

/// release.csv and release.png/svg in `out`; `subtitle` names the run's parameters.
pub fn write_release(
    rel: &Release,
    t0: T0,
    mass: f64,
    out: &std::path::Path,
    subtitle: &str,
) -> Result<(std::path::PathBuf, std::path::PathBuf), String> {
    let t0v = t0.value();
    let stages = rel.stages();
    let stage_of = |t: f64| {
        1 + stages
            .starts
            .iter()
            .filter(|s| s.is_some_and(|s| t >= s))
            .count()
    };
    let rows: Vec<Vec<f64>> = (0..rel.t.len())
        .map(|k| {
            vec![
                rel.t[k],
                rel.t[k] / t0v,
                rel.released[k],
                rel.released[k] * mass,
                rel.undissolved.get(k).copied().unwrap_or(f64::NAN),
                stage_of(rel.t[k]) as f64,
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
            "stage",
        ],
        &rows,
    )?;
    let pct: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], 100.0 * r[2])).collect();
    let marks: Vec<(f64, String)> = (stages.starts.iter().enumerate())
        .filter_map(|(k, s)| Some((*s.as_ref()?, format!("stage {}", k + 2))))
        .collect();
    let t0_note = match t0 {
        T0::Given(v) => format!("; t0 = {v:.4} s (given)"),
        T0::Reached95(v) => format!("; 95 % released at t0 = {v:.4} s"),
        T0::EndOfRun(_) => String::new(),
    };
    let found = match marks.len() {
        0 => "stage 1 throughout".to_string(),
        n => format!("stages 1 to {} of 4", n + 1),
    };
    let xs = rel.t.iter().copied().filter(|t| t.is_finite());
    let (ta, tb) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |a, t| {
        (a.0.min(t), a.1.max(t))
    });
    let xrange = (tb > ta).then_some((ta - 0.03 * (tb - ta), tb + 0.03 * (tb - ta)));
    let mut release = Panel {
        title: format!("Drug release ({found}){t0_note}"),
        xlabel: "t (s)".into(),
        ylabel: "drug released (%)".into(),
        series: vec![Series::line("released", pct)],
        marks: marks.clone(),
        xrange,
        ..Default::default()
    };
    // the tablet-particle count on the right axis where it changes (a flat count says nothing
    // that the title cannot)
    let cnt: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[4])).collect();
    let finite: Vec<f64> = cnt.iter().map(|c| c.1).filter(|v| v.is_finite()).collect();
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !finite.is_empty() && hi > lo {
        release.y2label = "undissolved tablet particles (-)".into();
        release.series2 = vec![Series::line("undissolved tablet particles (right)", cnt)];
    } else if !finite.is_empty() {
        release.series[0].name = format!("released ({hi} tablet particles, none dissolved yet)");
    }
    let rate: Vec<(f64, f64)> = stages.rate.iter().map(|r| (r.0, 100.0 * r.1)).collect();
    let panels = vec![
        release,
        Panel {
            title: format!(
                "Release rate (a new stage: a lasting change by {:.0} %)",
                100.0 * STAGE_THETA
            ),
            xlabel: "t (s)".into(),
            ylabel: "release rate (%/s)".into(),
            series: vec![Series::line("release rate", rate)],
            marks,
            xrange,
            legend: Legend::Auto,
            ..Default::default()
        },
    ];
    let stem = out.join("release");
    write_plots(&stem, subtitle, &panels)?;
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
        let (csv, stem) =
            write_release(&linear(), T0::Given(10.0), 566e-6, d.path(), "scale 4").unwrap();
        let text = std::fs::read_to_string(csv).unwrap();
        assert!(text.starts_with("t_s,tau,released_fraction,released_mass_kg,undissolved,stage\n"));
        assert!(text.lines().nth(21).unwrap().starts_with("10,1,1,"));
        let png = std::fs::read(stem.with_extension("png")).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
        let texts = super::super::plot::svg_texts(&svg);
        for t in [
            "t (s)",
            "drug released (%)",
            "release rate (%/s)",
            "undissolved tablet particles (-)",
            "scale 4",
        ] {
            assert!(texts.iter().any(|x| x == t), "{t} missing from {texts:?}");
        }
        // the τ panel and the separate count panel are gone
        assert!(!svg.contains("tau (-)") && !svg.contains("not yet dissolved"));
    }

    /// A release curve made of straight pieces with the given (time, rate) breakpoints,
    /// sampled every `dt`, with deterministic relative noise of `noise` on each increment.
    fn pieces(rates: &[(f64, f64)], t_end: f64, dt: f64, noise: f64) -> Release {
        let n = (t_end / dt).round() as usize;
        let mut t = vec![0.0];
        let mut r = vec![0.0];
        let mut seed = 12345u64;
        for k in 1..=n {
            let tk = k as f64 * dt;
            let mid = tk - 0.5 * dt;
            let rate = rates.iter().rev().find(|p| p.0 <= mid).unwrap().1;
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            t.push(tk);
            r.push(r[k - 1] + rate * dt * (1.0 + 2.0 * noise * u));
        }
        Release {
            t,
            released: r,
            undissolved: vec![],
        }
    }

    fn near(found: Option<f64>, want: f64, tol: f64) {
        let f = found.unwrap_or_else(|| panic!("no stage near {want}"));
        assert!(
            (f - want).abs() <= tol,
            "stage at {f}, expected {want} ± {tol}"
        );
    }

    /// (start time, release rate) of the pieces of a synthetic four-stage curve.
    const FOUR_STAGES: [(f64, f64); 5] = [
        (0.0, 0.010),
        (20.0, 0.005),
        (50.0, 0.015),
        (60.0, 0.006),
        (75.0, 0.012),
    ];

    /// The four stages of the paper's Fig. 8 on a synthetic curve: linear, slower linear,
    /// a burst, a slower stretch and a rise again; found within a window's width.
    #[test]
    fn stages_of_a_four_stage_curve() {
        for noise in [0.0, 0.3] {
            let r = pieces(&FOUR_STAGES, 100.0, 0.1, noise);
            assert!(*r.released.last().unwrap() < 0.95);
            let s = r.stages();
            // window: half = 1000/24 = 41 samples = 4.1 s
            near(s.starts[0], 20.0, 4.2);
            near(s.starts[1], 50.0, 4.2);
            near(s.starts[2], 75.0, 4.2);
            assert!(s.starts[0] < s.starts[1] && s.starts[1] < s.starts[2]);
            // the rate the plot shows is the slope of the pieces away from the breaks
            let at = |t: f64| s.rate.iter().find(|p| p.0 >= t).unwrap().1;
            assert!((at(10.0) - 0.010).abs() < 0.001 && (at(35.0) - 0.005).abs() < 0.001);
        }
    }

    /// Stages 3 and 4 need the tablet to lose particles near the rise: none lost, neither
    /// stage; particles lost only around t = 50, stage 3 but no stage 4.
    #[test]
    fn detachment_stages_need_detachment() {
        let mut r = pieces(&FOUR_STAGES, 100.0, 0.1, 0.0);
        r.undissolved = vec![582.0; r.t.len()];
        let s = r.stages();
        near(s.starts[0], 20.0, 4.2);
        assert_eq!(s.starts[1..], [None, None]);
        r.undissolved =
            r.t.iter()
                .map(|&t| {
                    if t < 49.0 {
                        582.0
                    } else if t < 53.0 {
                        560.0
                    } else {
                        540.0
                    }
                })
                .collect();
        let s = r.stages();
        near(s.starts[1], 50.0, 4.2);
        assert_eq!(s.starts[2], None);
    }

    /// No change of rate, no stage; the release after 95 % is no stage either.
    #[test]
    fn a_straight_line_is_one_stage() {
        let s = linear().stages();
        assert_eq!(s.starts, [None; 3]);
        let s = pieces(&[(0.0, 0.01)], 100.0, 0.5, 0.3).stages();
        assert_eq!(s.starts, [None; 3]);
        // only stage 2 (a slower second half) and nothing after it
        let s = pieces(&[(0.0, 0.01), (40.0, 0.004)], 100.0, 0.5, 0.0).stages();
        near(s.starts[0], 40.0, 4.5);
        assert_eq!(s.starts[1..], [None, None]);
        // too few samples to tell
        let short = Release {
            t: vec![0.0, 1.0, 2.0],
            released: vec![0.0, 0.1, 0.15],
            undissolved: vec![],
        };
        assert_eq!(short.stages().starts, [None; 3]);
    }
}
