//! `dmp study miniusp2 --resume DIR`: continue an interrupted main job from its latest restart
//! file. The job's deck writes restart files at run boundaries only (`ckpt 1`): at the
//! spin-up's end (restart/spinup.restart) and at the start of every dissolution chunk (the
//! files restart/ck0.restart and restart/ck1.restart in turn), where the uninterrupted job
//! also goes through a run setup, so the continued run repeats the job's arithmetic exactly.
//! The continued run (`-var resume_loop k -var resume FILE`) writes its outputs into
//! DIR/resume/; they are then spliced into the job's own: the job's rows and snapshots up to
//! the restart step, the continued run's after it (the continued run's own row at that step
//! comes after the disintegration step the job had already done there). A resume that was
//! itself interrupted is spliced in first, so a job can be continued any number of times.

use std::path::{Path, PathBuf};

/// Restart files of the job (relative to its folder, as the deck's `ckdir`).
pub const CKDIR: &str = "restart";
/// Where a continued run writes its outputs (the deck's `outdir`).
pub const PARTDIR: &str = "resume";
/// What a continued run starts from (PARTDIR/from.txt: "resume_loop step file").
const FROM: &str = "from.txt";
/// The job's outputs that a continued run continues.
const SPLICED: &[&str] = &["release.txt", "shear.dump", "ovito.dump"];

/// Where a continued run starts.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The restart file, relative to the job's folder.
    pub file: String,
    /// 0: the spin-up's end; k >= 1: the start of chunk k.
    pub resume_loop: u64,
    /// The file's step (tablet phase; 0 for the spin-up's end).
    pub step: u64,
}

/// The job's command from DIR/command.txt (its first line): whether it ran the exact engine
/// (no `-sf opt`) and its `-var` pairs.
pub fn command_of(dir: &Path) -> Result<(bool, Vec<(String, String)>), String> {
    let f = dir.join("command.txt");
    let text = std::fs::read_to_string(&f).map_err(|e| {
        format!(
            "{} is not a dmp study folder (cannot read {}: {e})",
            dir.display(),
            f.display()
        )
    })?;
    // the job's own command (continuations are the lines after it)
    let w: Vec<&str> = text
        .lines()
        .next()
        .unwrap_or("")
        .split_whitespace()
        .collect();
    let exact = !w.windows(2).any(|p| p == ["-sf", "opt"]);
    let vars: Vec<(String, String)> = w
        .windows(3)
        .filter(|t| t[0] == "-var")
        .map(|t| (t[1].to_string(), t[2].to_string()))
        .collect();
    if vars.is_empty() {
        return Err(format!("{}: no -var settings in it", f.display()));
    }
    Ok((exact, vars))
}

/// The latest checkpoint in DIR/restart: the chunk file with the largest step, else the
/// spin-up's end. Files that do not decode (a write cut short) are passed over.
pub fn latest(dir: &Path, nchunk: u64) -> Result<Plan, String> {
    let step_of = |name: &str| -> Option<u64> {
        let p = dir.join(CKDIR).join(name);
        let r = crate::engine::setup::restart::load(p.to_str()?).ok()?;
        u64::try_from(r.ntimestep).ok()
    };
    let mut best: Option<Plan> = None;
    for name in ["ck0.restart", "ck1.restart"] {
        if let Some(step) = step_of(name) {
            if best.as_ref().is_none_or(|b| step > b.step) {
                if step % nchunk.max(1) != 0 {
                    return Err(format!(
                        "{}/{CKDIR}/{name}: step {step} is not at a chunk's start ({nchunk} steps a chunk): was the job run with other settings?",
                        dir.display()
                    ));
                }
                best = Some(Plan {
                    file: format!("{CKDIR}/{name}"),
                    resume_loop: step / nchunk.max(1) + 1,
                    step,
                });
            }
        }
    }
    if let Some(b) = best {
        return Ok(b);
    }
    if step_of("spinup.restart").is_some() {
        return Ok(Plan {
            file: format!("{CKDIR}/spinup.restart"),
            resume_loop: 0,
            step: 0,
        });
    }
    Err(format!(
        "no restart file to continue from in {}/{CKDIR} (the job stopped before the spin-up's end): start it again",
        dir.display()
    ))
}

/// Record where the continued run in DIR/resume starts (before it runs).
pub fn begin(dir: &Path, plan: &Plan) -> Result<PathBuf, String> {
    let part = dir.join(PARTDIR);
    let _ = std::fs::remove_dir_all(&part);
    std::fs::create_dir_all(&part).map_err(|e| format!("cannot create {}: {e}", part.display()))?;
    std::fs::write(
        part.join(FROM),
        format!("{} {} {}\n", plan.resume_loop, plan.step, plan.file),
    )
    .map_err(|e| format!("cannot write {}: {e}", part.join(FROM).display()))?;
    Ok(part)
}

/// Splice a continued run's outputs (DIR/resume, finished or not) into the job's and remove
/// the folder. Nothing to do when there is none.
pub fn splice(dir: &Path) -> Result<(), String> {
    let part = dir.join(PARTDIR);
    let Ok(from) = std::fs::read_to_string(part.join(FROM)) else {
        return Ok(());
    };
    let w: Vec<&str> = from.split_whitespace().collect();
    let (Some(lp), Some(st), Some(file)) = (w.first(), w.get(1), w.get(2)) else {
        return Err(format!("{}: corrupt", part.join(FROM).display()));
    };
    let (lp, step): (u64, u64) = (
        lp.parse().map_err(|_| "corrupt resume/from.txt")?,
        st.parse().map_err(|_| "corrupt resume/from.txt")?,
    );
    // from the spin-up's end the continued run made every tablet-phase output itself
    let keep = (lp > 0).then_some(step);
    let read = |p: PathBuf| std::fs::read_to_string(&p).ok();
    for name in SPLICED {
        let Some(new) = read(part.join(name)) else {
            continue;
        };
        let old = read(dir.join(name)).unwrap_or_default();
        let text = if name.ends_with(".dump") {
            splice_dump(&old, &new, keep)
        } else {
            splice_table(&old, &new, keep)
        };
        std::fs::write(dir.join(name), text).map_err(|e| format!("cannot write {name}: {e}"))?;
    }
    if let Some(m) = read(part.join("midplane.dump")) {
        // its frames span both phases (the step count restarts): kept beside the job's
        std::fs::write(dir.join("midplane.resume.dump"), m).map_err(|e| e.to_string())?;
    }
    if let Some(log) = read(part.join("log.lammps")) {
        use std::io::Write;
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .create(true)
            .open(dir.join("log.lammps"))
            .map_err(|e| format!("cannot append to log.lammps: {e}"))?;
        write!(
            f,
            "# dmp study --resume: continued from {file} (tablet-phase step {step}, chunk {lp})\n{log}"
        )
        .map_err(|e| format!("cannot append to log.lammps: {e}"))?;
    }
    std::fs::remove_dir_all(&part).map_err(|e| format!("cannot remove {}: {e}", part.display()))
}

fn row_step(line: &str) -> Option<u64> {
    line.split_whitespace().next()?.parse().ok()
}

/// A fix ave/time file: the job's comment lines and rows up to `keep`, then the continued
/// run's rows after it (the continued run's file when `keep` is None).
pub fn splice_table(old: &str, new: &str, keep: Option<u64>) -> String {
    let Some(k) = keep else {
        return new.to_string();
    };
    let mut out = String::new();
    let head = if old.is_empty() { new } else { old };
    let rows = old
        .lines()
        .filter(|l| !l.starts_with('#') && row_step(l).is_some_and(|s| s <= k))
        .chain(
            new.lines()
                .filter(|l| !l.starts_with('#') && row_step(l).is_some_and(|s| s > k)),
        );
    for l in head.lines().filter(|l| l.starts_with('#')).chain(rows) {
        out += l;
        out.push('\n');
    }
    out
}

/// Snapshots of a dump text with their steps (a snapshot starts with its ITEM: UNITS /
/// ITEM: TIME lines, when the dump has them, before ITEM: TIMESTEP).
fn frames(text: &str) -> Vec<(u64, &str)> {
    let mut starts: Vec<usize> = Vec::new();
    for (at, _) in text.match_indices("ITEM: TIMESTEP\n") {
        if at > 0 && text.as_bytes()[at - 1] != b'\n' {
            continue;
        }
        let mut s = at;
        // back over "ITEM: TIME\n<t>\n" and "ITEM: UNITS\n<u>\n"
        loop {
            let before = &text[..s];
            let lines: Vec<&str> = before.trim_end_matches('\n').rsplitn(3, '\n').collect();
            match lines.get(1) {
                Some(&("ITEM: TIME" | "ITEM: UNITS")) if lines.len() >= 2 => {
                    s -= lines[0].len() + lines[1].len() + 2;
                }
                _ => break,
            }
        }
        starts.push(s);
    }
    starts.push(text.len());
    starts
        .windows(2)
        .filter_map(|w| {
            let f = &text[w[0]..w[1]];
            let mut it = f.lines().skip_while(|l| *l != "ITEM: TIMESTEP");
            it.next();
            Some((it.next()?.trim().parse().ok()?, f))
        })
        .collect()
}

/// A dump: the job's snapshots up to `keep`, then the continued run's after it.
pub fn splice_dump(old: &str, new: &str, keep: Option<u64>) -> String {
    let mut out = String::new();
    if let Some(k) = keep {
        for (s, f) in frames(old) {
            if s <= k {
                out += f;
            }
        }
    }
    for (s, f) in frames(new) {
        if keep.is_none_or(|k| s > k) {
            out += f;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn splicing() {
        let old = "# Time-averaged data\n# TimeStep a\n0 1\n10 2\n20 3\n30 9\n";
        let new = "# Time-averaged data\n# TimeStep a\n20 7\n30 4\n40 5\n";
        assert_eq!(
            splice_table(old, new, Some(20)),
            "# Time-averaged data\n# TimeStep a\n0 1\n10 2\n20 3\n30 4\n40 5\n"
        );
        assert_eq!(splice_table(old, new, None), new);
        let d = |s: u64, v: &str| {
            format!("ITEM: TIME\n0.{s}\nITEM: TIMESTEP\n{s}\nITEM: ATOMS id\n{v}\n")
        };
        let old =
            d(0, "a") + &d(20, "b") + &d(40, "x") + "ITEM: TIME\n0.6\nITEM: TIMESTEP\n60\nITEM: AT";
        let new = d(20, "y") + &d(40, "c");
        assert_eq!(
            splice_dump(&old, &new, Some(20)),
            d(0, "a") + &d(20, "b") + &d(40, "c")
        );
    }
}
