//! The window-by-window comparison's report (`dmp compare --window-steps/--window-time`): the
//! windows' specification, per-window means and spreads, and their text rendering. The
//! comparison itself is `windows.rs`.

use std::fmt::Write as _;

use serde::Serialize;

/// What the windows are cut along.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum WindowKey {
    /// The `Step` column, windows of N steps.
    Step,
    /// The `Time` column (thermo keyword `time`), windows of T time units.
    Time,
}

/// The windowing `dmp compare` was asked for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WindowSpec {
    pub key: WindowKey,
    /// Window width: steps or time units (> 0).
    pub width: f64,
    /// K: means (and spreads) within K pooled standard deviations agree.
    pub spread: f64,
}

impl WindowSpec {
    pub(super) fn key_column(&self) -> &'static str {
        match self.key {
            WindowKey::Step => "Step",
            WindowKey::Time => "Time",
        }
    }

    pub(super) fn index(&self, key: f64) -> i64 {
        match self.key {
            WindowKey::Step => (key / self.width).floor() as i64,
            WindowKey::Time => (key / self.width * (1.0 + 1e-9) + 1e-12).floor() as i64,
        }
    }

    pub(super) fn bounds(&self, k: i64) -> String {
        self.span(k, k)
    }

    /// Windows k0 to k1 together.
    pub(super) fn span(&self, k0: i64, k1: i64) -> String {
        let (lo, hi) = (k0 as f64 * self.width, (k1 + 1) as f64 * self.width);
        match self.key {
            WindowKey::Step => format!("steps {}-{}", lo as i64, hi as i64 - 1),
            WindowKey::Time => format!("time {}-{}", g(lo), g(hi)),
        }
    }

    /// How the mode line of the report names the windows.
    pub fn describe(&self) -> String {
        match self.key {
            WindowKey::Step => format!("windows of {} steps", self.width as i64),
            WindowKey::Time => format!("windows of {} time units", g(self.width)),
        }
    }
}

/// A number printed short (up to 6 decimals, trailing zeros cut).
pub fn g(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// One column in one window.
#[derive(Debug, Clone, Serialize)]
pub struct WindowColumn {
    pub column: String,
    pub mean_a: f64,
    pub sd_a: f64,
    pub mean_b: f64,
    pub sd_b: f64,
    /// |mean_a − mean_b| ÷ the pooled standard deviation √((sd_a² + sd_b²)/2) (0 when the means
    /// are equal, infinite when they differ and both spreads are 0).
    pub mean_diff_sd: f64,
    /// The mean and the standard deviation both agree (see the module doc).
    pub pass: bool,
}

/// One window of one part.
#[derive(Debug, Clone, Serialize)]
pub struct Window {
    pub part: usize,
    /// Index k: the window holds keys in [k·width, (k+1)·width).
    pub index: i64,
    pub label: String,
    pub rows_a: usize,
    pub rows_b: usize,
    pub columns: Vec<WindowColumn>,
}

/// The window-by-window comparison (the report's `windows`).
#[derive(Debug, Clone, Serialize)]
pub struct WindowReport {
    pub spec: WindowSpec,
    /// Boundary rows dropped as repeats, per log.
    pub dropped_a: usize,
    pub dropped_b: usize,
    pub windows: Vec<Window>,
}

/// The per-window table of the text report: one block per column.
pub fn render_windows(w: &WindowReport, a: &str, b: &str, s: &mut String) {
    let mut cols: Vec<&str> = Vec::new();
    for win in &w.windows {
        for c in &win.columns {
            if !cols.contains(&c.column.as_str()) {
                cols.push(&c.column);
            }
        }
    }
    let parts = w.windows.iter().map(|x| x.part).max().unwrap_or(1);
    let _ = writeln!(
        s,
        "\nthermo {}, runs joined (A = {a}, B = {b}; |dmean|/sd: the means' difference in pooled standard deviations, agreement within {})",
        w.spec.describe(),
        g(w.spec.spread)
    );
    let lw = w
        .windows
        .iter()
        .map(|x| x.label.len() + if parts > 1 { 7 } else { 0 })
        .max()
        .unwrap_or(6)
        .max(6);
    for c in cols {
        let _ = writeln!(s, "  {c}");
        let _ = writeln!(
            s,
            "    {:<lw$}  {:>9}  {:>13}  {:>11}  {:>13}  {:>11}  {:>10}",
            "window", "rows A/B", "mean A", "sd A", "mean B", "sd B", "|dmean|/sd"
        );
        for win in &w.windows {
            let Some(x) = win.columns.iter().find(|x| x.column == c) else {
                continue;
            };
            let label = if parts > 1 {
                format!("part {} {}", win.part, win.label)
            } else {
                win.label.clone()
            };
            let _ = writeln!(
                s,
                "    {:<lw$}  {:>9}  {:>13.6e}  {:>11.4e}  {:>13.6e}  {:>11.4e}  {:>10}{}",
                label,
                format!("{}/{}", win.rows_a, win.rows_b),
                x.mean_a,
                x.sd_a,
                x.mean_b,
                x.sd_b,
                zfmt(x.mean_diff_sd),
                if x.pass { "" } else { "  over" }
            );
        }
    }
}

/// A difference in standard deviations as the report prints it.
pub fn zfmt(z: f64) -> String {
    if z.is_infinite() {
        "inf".into()
    } else {
        format!("{z:.2}")
    }
}
