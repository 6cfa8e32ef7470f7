//! `dmp run --engine lammps`: the same deck on the reference LAMMPS (optionally under mpirun or
//! a launcher template), on an upgraded temporary copy when the deck uses pre-2020 names.

use std::path::{Path, PathBuf};
use std::process::Command;

use super::lmp;
use super::upgrade::upgrade_deck;

/// Splits a launcher template into words (single and double quotes group words).
fn shell_words(s: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quote: Option<char> = None;
    let mut any = false;
    for c in s.chars() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => cur.push(c),
            None if c == '\'' || c == '"' => {
                quote = Some(c);
                any = true;
            }
            None if c.is_whitespace() => {
                if !cur.is_empty() || any {
                    out.push(std::mem::take(&mut cur));
                    any = false;
                }
            }
            None => cur.push(c),
        }
    }
    if !cur.is_empty() || any {
        out.push(cur);
    }
    out
}

/// The options `dmp run --engine lammps` adds to lmp's (`dmp run --help` declares them).
pub const OPTIONS: &[&str] = &["--engine", "--np", "--launcher", "--lmp"];

/// `dmp run --engine lammps [--np N] [--launcher 'srun -n {n}'] [--lmp PATH] deck.in [lmp args…]`.
pub fn run_lammps_main(args: &[String]) -> i32 {
    let mut np: Option<u32> = None;
    let mut launcher: Option<String> = None;
    let mut lmp_opt: Option<String> = None;
    let mut deck: Option<String> = None;
    let mut rest: Vec<String> = Vec::new();
    let mut k = 0;
    let next = |k: &mut usize, flag: &str| -> Result<String, i32> {
        *k += 1;
        args.get(*k).cloned().ok_or_else(|| {
            eprintln!("dmp run: {flag} needs a value");
            2
        })
    };
    while k < args.len() {
        let a = args[k].as_str();
        let r = match a {
            "--engine" => next(&mut k, a).and_then(|e| {
                if e == "lammps" {
                    Ok(())
                } else {
                    eprintln!("dmp run: this entry point runs --engine lammps only (got '{e}')");
                    Err(2)
                }
            }),
            "--np" => next(&mut k, a).and_then(|v| match v.parse::<u32>() {
                Ok(n) if n >= 1 => {
                    np = Some(n);
                    Ok(())
                }
                _ => {
                    eprintln!("dmp run: --np: '{v}' is not a positive integer");
                    Err(2)
                }
            }),
            "--launcher" => next(&mut k, a).map(|v| launcher = Some(v)),
            "--lmp" => next(&mut k, a).map(|v| lmp_opt = Some(v)),
            "-in" | "-i" if deck.is_none() => next(&mut k, a).map(|v| deck = Some(v)),
            _ if deck.is_none() && !a.starts_with('-') => {
                deck = Some(a.to_string());
                Ok(())
            }
            _ => {
                rest.push(a.to_string());
                Ok(())
            }
        };
        if let Err(c) = r {
            return c;
        }
        k += 1;
    }
    let Some(deck) = deck else {
        eprintln!("usage: dmp run --engine lammps [--np N] [--launcher 'srun -n {{n}}'] [--lmp PATH] deck.in [-var NAME VALUE ...]");
        return 2;
    };
    let lmp_path = match lmp::find_lmp(lmp_opt.as_deref()) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("dmp run: {e}");
            return 2;
        }
    };
    let text = match std::fs::read_to_string(&deck) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("dmp run: cannot read {deck}: {e}");
            return 2;
        }
    };
    // an upgraded copy beside the original, so relative paths in the deck still resolve
    let up = upgrade_deck(&text);
    let mut temp_copy: Option<PathBuf> = None;
    let mut deck_arg = deck.clone();
    if !up.renames.is_empty() {
        let p = Path::new(&deck);
        let name = p
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let copy = p.with_file_name(format!(".{name}.dmp-upgraded-{}", std::process::id()));
        if let Err(e) = std::fs::write(&copy, &up.text) {
            eprintln!(
                "dmp run: cannot write the upgraded copy {}: {e}",
                copy.display()
            );
            return 2;
        }
        eprintln!(
            "dmp run: {deck} uses pre-2020 USER-SPH names ({}); running an upgraded copy {}",
            up.renames
                .iter()
                .map(|r| format!("{}→{}", r.old, r.new))
                .collect::<Vec<_>>()
                .join(", "),
            copy.display()
        );
        deck_arg = copy.display().to_string();
        temp_copy = Some(copy);
    }
    let mut cmd = match (&launcher, np) {
        (Some(t), _) => {
            let words: Vec<String> = shell_words(t)
                .into_iter()
                .map(|w| w.replace("{n}", &np.unwrap_or(1).to_string()))
                .collect();
            let Some((prog, pre)) = words.split_first() else {
                eprintln!("dmp run: --launcher is empty");
                return 2;
            };
            let mut c = Command::new(prog);
            c.args(pre).arg(&lmp_path);
            c
        }
        (None, Some(n)) => {
            let mut c = Command::new(lmp::mpirun_for(&lmp_path));
            c.arg("-np").arg(n.to_string()).arg(&lmp_path);
            c
        }
        (None, None) => Command::new(&lmp_path),
    };
    cmd.arg("-in").arg(&deck_arg).args(&rest);
    if std::env::var_os("OMP_NUM_THREADS").is_none() {
        cmd.env("OMP_NUM_THREADS", "1");
    }
    let status = cmd.status();
    if let Some(c) = temp_copy {
        let _ = std::fs::remove_file(c);
    }
    match status {
        Ok(s) => s.code().unwrap_or(2),
        Err(e) => {
            eprintln!("dmp run: cannot start {:?}: {e}", cmd.get_program());
            2
        }
    }
}
