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
/// spin-up's end; `None` when there is none (the job stopped in its spin-up: it starts again
/// from the beginning). Files that do not decode (a write cut short) are passed over.
pub fn latest(dir: &Path, nchunk: u64) -> Result<Option<Plan>, String> {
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
    if best.is_some() {
        return Ok(best);
    }
    Ok(step_of("spinup.restart").is_some().then(|| Plan {
        file: format!("{CKDIR}/spinup.restart"),
        resume_loop: 0,
        step: 0,
    }))
}

/// Clear what a job stopped before its first checkpoint left (log, outputs, a continued run's
/// folder, restart files cut short), so that it can start again from the beginning in DIR;
/// its deck and command.txt stay (the run rewrites them).
pub fn clear_for_restart(dir: &Path) -> Result<(), String> {
    let mut files: Vec<PathBuf> = ["log.lammps", "midplane.dump", "midplane.resume.dump"]
        .iter()
        .chain(SPLICED)
        .map(|f| dir.join(f))
        .collect();
    if let Ok(rd) = std::fs::read_dir(dir.join(CKDIR)) {
        files.extend(rd.flatten().map(|e| e.path()));
    }
    for f in files {
        match std::fs::remove_file(&f) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(format!("cannot remove {}: {e}", f.display()))
            }
            _ => {}
        }
    }
    let part = dir.join(PARTDIR);
    if part.exists() {
        std::fs::remove_dir_all(&part)
            .map_err(|e| format!("cannot remove {}: {e}", part.display()))?;
    }
    Ok(())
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
    let head = if old.lines().any(|l| l.starts_with('#')) {
        old
    } else {
        new
    };
    // a row cut short (the job stopped while writing it) has fewer words than the header's
    // last line names, or no newline at the end of the file
    let width = head
        .lines()
        .rfind(|l| l.starts_with('#'))
        .map(|l| l.trim_start_matches('#').split_whitespace().count());
    let whole = |text: &str, l: &str| {
        width.is_none_or(|w| l.split_whitespace().count() == w)
            && (text.ends_with('\n') || !text.ends_with(l))
    };
    let old_rows: Vec<&str> = old
        .lines()
        .filter(|l| !l.starts_with('#') && row_step(l).is_some_and(|s| s <= k) && whole(old, l))
        .collect();
    // the row at the restart step: the job's, or, when the job stopped before it wrote it (a
    // continuation from the tablet phase's step 0, where both runs print the same row), the
    // continued run's
    let has_k = old_rows.iter().any(|l| row_step(l) == Some(k));
    let rows =
        old_rows.into_iter().chain(new.lines().filter(|l| {
            !l.starts_with('#') && row_step(l).is_some_and(|s| s > k || s == k && !has_k)
        }));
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

/// Whether a snapshot is whole: as many atom lines as its NUMBER OF ATOMS, ending in a newline
/// (a job stopped while writing it leaves it cut).
fn whole_frame(f: &str) -> bool {
    let mut it = f.lines();
    let Some(n) = it
        .by_ref()
        .skip_while(|l| *l != "ITEM: NUMBER OF ATOMS")
        .nth(1)
        .and_then(|l| l.trim().parse::<usize>().ok())
    else {
        return false;
    };
    let atoms = it
        .skip_while(|l| !l.starts_with("ITEM: ATOMS"))
        .skip(1)
        .count();
    atoms == n && f.ends_with('\n')
}

/// A dump: the job's snapshots up to `keep`, then the continued run's after it. At `keep`
/// itself the job's snapshot, or the continued run's when the job stopped before it wrote it
/// whole (a job stopped before its first dump frame, continued from the tablet phase's step 0,
/// where both runs write the same snapshot).
pub fn splice_dump(old: &str, new: &str, keep: Option<u64>) -> String {
    let mut out = String::new();
    let mut has_k = false;
    if let Some(k) = keep {
        for (s, f) in frames(old) {
            if s <= k && whole_frame(f) {
                out += f;
                has_k |= s == k;
            }
        }
    }
    for (s, f) in frames(new) {
        if keep.is_none_or(|k| s > k || s == k && !has_k) {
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
            format!("ITEM: TIME\n0.{s}\nITEM: TIMESTEP\n{s}\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id\n{v}\n")
        };
        let old =
            d(0, "a") + &d(20, "b") + &d(40, "x") + "ITEM: TIME\n0.6\nITEM: TIMESTEP\n60\nITEM: AT";
        let new = d(20, "y") + &d(40, "c");
        assert_eq!(
            splice_dump(&old, &new, Some(20)),
            d(0, "a") + &d(20, "b") + &d(40, "c")
        );
    }

    /// A job stopped before its first dump frame (or while writing it, or before its first
    /// release row) and continued from step 0: the restart step's snapshot and row come from
    /// the continued run, which writes the same ones there.
    #[test]
    fn splicing_a_job_stopped_before_its_first_frame() {
        let d = |s: u64, v: &str| {
            format!("ITEM: TIMESTEP\n{s}\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS id\n{v}\n{v}\n")
        };
        let new = d(0, "a") + &d(20, "b");
        assert_eq!(splice_dump("", &new, Some(0)), new);
        // cut inside its first snapshot
        let cut = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS id\na\n";
        assert_eq!(splice_dump(cut, &new, Some(0)), new);
        assert_eq!(splice_dump(&d(0, "a")[..40], &new, Some(0)), new);
        // a whole snapshot of the job at the restart step is kept
        assert_eq!(
            splice_dump(&d(0, "x"), &new, Some(0)),
            d(0, "x") + &d(20, "b")
        );
        let new = "# Time-averaged data\n# TimeStep a b\n0 1 2\n10 3 4\n";
        assert_eq!(splice_table("", new, Some(0)), new);
        assert_eq!(
            splice_table("# Time-averaged data\n# TimeStep a b\n", new, Some(0)),
            new
        );
        assert_eq!(
            splice_table("# Time-averaged data\n# TimeStep a b\n0 1", new, Some(0)),
            new
        );
        assert_eq!(
            splice_table(
                "# Time-averaged data\n# TimeStep a b\n0 9 9\n",
                new,
                Some(0)
            ),
            "# Time-averaged data\n# TimeStep a b\n0 9 9\n10 3 4\n"
        );
    }
}
