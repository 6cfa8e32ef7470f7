//! The run's parameters for a figure's subtitle (scale, D, X, rpm, engine), from the command
//! line that `dmp study` records in `command.txt` beside its outputs (any `dmp`/`lmp` command
//! line with `-var NAME VALUE` pairs reads the same way); the fluid's SPH smoothing length of
//! a run from its log or command line ([`fluid_h_in`]).

use std::path::Path;

/// The subtitle of a command line: `deck, scale S, D = … m²/s, X = …, N rpm, engine`. Only
/// the parameters the line sets are named; empty when it names none of them and no deck.
pub fn subtitle_from_command(cmd: &str) -> String {
    let w: Vec<&str> = cmd.split_whitespace().collect();
    let mut deck = None;
    let mut vars: Vec<(&str, &str)> = Vec::new();
    let mut engine = "exact engine";
    let mut k = 0;
    while k < w.len() {
        match w[k] {
            "-in" | "-i" if k + 1 < w.len() => {
                deck = Some(w[k + 1]);
                k += 1;
            }
            "-var" | "-v" | "--var" if k + 2 < w.len() => {
                vars.push((w[k + 1], w[k + 2]));
                k += 2;
            }
            "-sf" | "-suffix" if w.get(k + 1) == Some(&"opt") => {
                engine = "opt engine (-sf opt)";
                k += 1;
            }
            "--engine" if w.get(k + 1) == Some(&"lammps") => {
                engine = "LAMMPS";
                k += 1;
            }
            _ => {}
        }
        k += 1;
    }
    let var = |name: &str| vars.iter().rev().find(|v| v.0 == name).map(|v| v.1);
    let num = |v: &str| match v.parse::<f64>() {
        Ok(x) if x != 0.0 && (x.abs() < 1e-2 || x.abs() >= 1e4) => format!("{x:e}"),
        _ => v.to_string(),
    };
    let mut parts: Vec<String> = Vec::new();
    if let Some(d) = deck {
        parts.push(match d.trim_end_matches(".in") {
            "miniusp2" => "mini-USP II (miniusp2.in)".to_string(),
            _ => d.to_string(),
        });
    }
    if let Some(v) = var("scale") {
        parts.push(format!("scale {v}"));
    }
    if let Some(v) = var("D") {
        parts.push(format!("D = {} m²/s", num(v)));
    }
    if let Some(v) = var("X") {
        parts.push(format!("X = {v}"));
    }
    if let Some(v) = var("rpm") {
        parts.push(format!("{v} rpm"));
    }
    if parts.is_empty() {
        return String::new();
    }
    parts.push(format!("{engine}, dmp {}", env!("CARGO_PKG_VERSION")));
    parts.join(", ")
}

/// The subtitle for the outputs of a run in `dir` (its `command.txt`); empty without one.
pub fn subtitle_in(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("command.txt"))
        .map(|c| subtitle_from_command(&c))
        .unwrap_or_default()
}

/// Whether a LAMMPS type range (`3`, `*`, `1*3`, `2*`, `*4`) holds type `t`.
fn range_holds(r: &str, t: i64) -> bool {
    match r.split_once('*') {
        None => r.parse::<i64>() == Ok(t),
        Some((a, b)) => {
            let lo = if a.is_empty() {
                Some(i64::MIN)
            } else {
                a.parse().ok()
            };
            let hi = if b.is_empty() {
                Some(i64::MAX)
            } else {
                b.parse().ok()
            };
            matches!((lo, hi), (Some(lo), Some(hi)) if lo <= t && t <= hi)
        }
    }
}

/// The fluid/fluid SPH smoothing length h of a log: the last value of the first
/// `pair_coeff I J sph/taitwater[/morris] RHO0 C0 MU|ALPHA H` line (the input echo with its
/// variables substituted) whose I and J both hold one of the `fluid` types.
pub fn fluid_h_from_log(log: &str, fluid: &[i64]) -> Option<f64> {
    log.lines().find_map(|l| {
        let w: Vec<&str> = l.split_whitespace().collect();
        if w.first() != Some(&"pair_coeff") || w.len() < 8 {
            return None;
        }
        let k = w
            .iter()
            .position(|s| *s == "sph/taitwater/morris" || *s == "sph/taitwater")?;
        let args = w.get(k + 1..k + 5)?;
        let v: Vec<f64> = args.iter().map(|a| a.parse().ok()).collect::<Option<_>>()?;
        let holds = |r: &str| fluid.iter().any(|&t| range_holds(r, t));
        (k == 3 && holds(w[1]) && holds(w[2]) && v[3] > 0.0).then_some(v[3])
    })
}

/// The fluid's SPH smoothing length h (m) of the run whose outputs lie in `dir`, with where it
/// came from: the fluid/fluid `pair_coeff` of its log ([`fluid_h_from_log`]; `log.lammps`, or
/// the `-log` file of its `command.txt`), else the kernel the study decks define from the
/// command line's `-var scale S`: hF = 2.45e-3 S for decks/miniusp2/miniusp2.in, 2.45 × 1.50e-3
/// S for decks/colon/colon.in. None without either.
pub fn fluid_h_in(dir: &Path, fluid: &[i64]) -> Option<(f64, String)> {
    let cmd = std::fs::read_to_string(dir.join("command.txt")).unwrap_or_default();
    let w: Vec<&str> = cmd
        .lines()
        .next()
        .unwrap_or("")
        .split_whitespace()
        .collect();
    let after = |k: &str| w.iter().position(|x| *x == k).and_then(|i| w.get(i + 1));
    let mut logs = vec!["log.lammps".to_string()];
    if let Some(l) = after("-log") {
        logs.insert(0, l.to_string());
    }
    for l in logs {
        let p = dir.join(&l);
        if let Some(h) = std::fs::read_to_string(&p)
            .ok()
            .and_then(|t| fluid_h_from_log(&t, fluid))
        {
            return Some((h, format!("the fluid/fluid pair_coeff in {}", p.display())));
        }
    }
    let deck = after("-in").or(after("-i"))?;
    let scale: f64 = w
        .windows(3)
        .rfind(|v| matches!(v[0], "-var" | "-v" | "--var") && v[1] == "scale")
        .and_then(|v| v[2].parse().ok())?;
    let per_scale = match Path::new(deck).file_name()?.to_str()? {
        "miniusp2.in" => 2.45e-3,
        "colon.in" => 2.45 * 1.50e-3,
        _ => return None,
    };
    Some((
        per_scale * scale,
        format!(
            "the deck's hF at scale {scale} ({} -in {deck})",
            dir.join("command.txt").display()
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn study_command_line() {
        let c = "dmp -in miniusp2.in -log log.lammps -screen none -var scale 4 -var D 0.0001 -var X 0.35 -var rpm 50 -var out_every 10\n";
        let s = subtitle_from_command(c);
        assert!(
            s.starts_with(
                "mini-USP II (miniusp2.in), scale 4, D = 1e-4 m²/s, X = 0.35, 50 rpm, exact engine, dmp "
            ),
            "{s}"
        );
        let o = subtitle_from_command("dmp -in a.in -sf opt -var rpm 5 -var rpm 15");
        assert!(o.starts_with("a.in, 15 rpm, opt engine (-sf opt)"), "{o}");
        assert_eq!(subtitle_from_command("cat file"), "");
    }

    #[test]
    fn fluid_h_of_a_run() {
        // the input echo of decks/miniusp2/miniusp2.in at scale 3: substitution step by step
        let log = "pair_coeff      1*3 1*3 sph/taitwater/morris ${rho0} ${c0} ${mu} ${hF}
pair_coeff      1*3 1*3 sph/taitwater/morris 1000 0.5 0.001 ${hF}
pair_coeff      1*3 1*3 sph/taitwater/morris 1000 0.5 0.001 0.00735
pair_coeff      1 4 sph/taitwater/morris 1000 0.5 0.001 0.0054
";
        assert_eq!(fluid_h_from_log(log, &[1, 5]), Some(0.00735));
        // a fluid/tablet pair is not the fluid's kernel
        assert_eq!(
            fluid_h_from_log(&log[log.rfind("pair_coeff").unwrap()..], &[1]),
            None
        );
        assert_eq!(
            fluid_h_from_log("pair_coeff * * sph/taitwater 1 2 3 0.01", &[1]),
            Some(0.01)
        );
        assert!(range_holds("2*", 5) && range_holds("*3", 1) && !range_holds("2*3", 1));
        let d = tempfile::tempdir().unwrap();
        assert_eq!(fluid_h_in(d.path(), &[1]), None);
        let c =
            "dmp -in miniusp2.in -log log.lammps -screen none -sf opt -var scale 3 -var D 0.0001\n";
        std::fs::write(d.path().join("command.txt"), c).unwrap();
        let (h, from) = fluid_h_in(d.path(), &[1]).unwrap();
        assert!(
            (h - 7.35e-3).abs() < 1e-15 && from.contains("scale 3"),
            "{h} {from}"
        );
        std::fs::write(d.path().join("log.lammps"), log).unwrap();
        let (h, from) = fluid_h_in(d.path(), &[1]).unwrap();
        assert!(h == 0.00735 && from.contains("pair_coeff"), "{from}");
    }
}
