//! The run's parameters for a figure's subtitle (scale, D, X, rpm, engine), from the command
//! line that `dmp study` records in `command.txt` beside its outputs (any `dmp`/`lmp` command
//! line with `-var NAME VALUE` pairs reads the same way).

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
}
