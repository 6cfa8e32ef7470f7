//! A test of the yardstick itself: the comparison the equivalence and study suites make
//! (`refdir::compare_to_reference` at `refdir::suite_rtol`) must catch a 1e-9 relative change in
//! any single compared column. For every reference folder under reference/equiv/ and
//! reference/study/, and for every column the comparison reports (each thermo column, each dump
//! column and the box, each numeric column of each `.txt`), a temporary copy of the folder gets
//! that one column scaled by 1 + 1e-9 in its file; the comparison of the copy against the
//! reference must then fail (exit 1, not "impossible") and name exactly that column.
//! A column that is zero on every line cannot be changed by a relative perturbation; those are
//! listed, and must be few.

use dmp::compare::diff::{Tolerance, UNCOMPARED_COLUMNS};
use dmp::compare::logread::{parse_num, read_log, LineStyle};
use dmp::compare::refdir::{compare_to_reference, suite_rtol};
use std::path::{Path, PathBuf};

const FACTOR: f64 = 1.0 + 1e-9;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scaled(word: &str) -> String {
    match parse_num(word) {
        Some(v) if v.is_finite() && v != 0.0 => format!("{:e}", v * FACTOR),
        _ => word.to_string(),
    }
}

/// Replaces word `k` of `line` (whitespace-separated) by its scaled value; counts a change in `n`.
fn replace_word(line: &str, k: usize, n: &mut usize) -> String {
    let w: Vec<String> = line
        .split_whitespace()
        .enumerate()
        .map(|(i, w)| {
            if i != k {
                return w.to_string();
            }
            let s = scaled(w);
            if s != w {
                *n += 1;
            }
            s
        })
        .collect();
    w.join(" ")
}

fn all_numeric(line: &str, n: usize) -> bool {
    let w: Vec<&str> = line.split_whitespace().collect();
    w.len() == n && w.iter().all(|t| parse_num(t).is_some())
}

/// log.lammps with thermo column `col` scaled in every row of every run.
fn perturb_log(path: &Path, col: &str) -> (String, usize) {
    let text = std::fs::read_to_string(path).unwrap();
    let log = read_log(path).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut changed = 0;
    for run in &log.runs {
        assert_eq!(
            run.style,
            LineStyle::One,
            "{}: only one-line thermo",
            path.display()
        );
        let Some(k) = run.col(col) else { continue };
        let n = run.columns.len();
        let mut left = run.rows.len();
        let mut i = run.line; // 0-based index of the line after the 1-based header line
        while left > 0 && i < lines.len() {
            if all_numeric(&lines[i], n) {
                lines[i] = replace_word(&lines[i], k, &mut changed);
                left -= 1;
            }
            i += 1;
        }
        assert_eq!(
            left,
            0,
            "{}: thermo rows of run at line {}",
            path.display(),
            run.line
        );
    }
    (lines.join("\n") + "\n", changed)
}

/// A text dump with column `col` (or the box bounds, `box`) scaled in every snapshot.
fn perturb_dump(path: &Path, col: &str) -> (String, usize) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut out = Vec::new();
    let mut changed = 0;
    let mut lines = text.lines();
    let mut natoms = 0usize;
    while let Some(l) = lines.next() {
        out.push(l.to_string());
        if l.starts_with("ITEM: NUMBER OF ATOMS") {
            let n = lines.next().unwrap();
            natoms = n.trim().parse().unwrap();
            out.push(n.to_string());
        } else if l.starts_with("ITEM: BOX BOUNDS") {
            for _ in 0..3 {
                let b = lines.next().unwrap();
                if col == "box" {
                    let n = b.split_whitespace().count();
                    let mut s = b.to_string();
                    for k in 0..n {
                        s = replace_word(&s, k, &mut changed);
                    }
                    out.push(s);
                } else {
                    out.push(b.to_string());
                }
            }
        } else if let Some(h) = l.strip_prefix("ITEM: ATOMS") {
            let k = h.split_whitespace().position(|c| c == col);
            for _ in 0..natoms {
                let a = lines.next().unwrap();
                match k {
                    Some(k) => out.push(replace_word(a, k, &mut changed)),
                    None => out.push(a.to_string()),
                }
            }
        }
    }
    (out.join("\n") + "\n", changed)
}

/// A text output with the numeric word at position `k` (0-based) scaled on every data line
/// (only those of `n` words when given).
fn perturb_text(path: &Path, (k, n): (usize, Option<usize>)) -> (String, usize) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut changed = 0;
    let lines: Vec<String> = text
        .lines()
        .map(|l| {
            if l.trim().is_empty()
                || l.trim_start().starts_with('#')
                || n.is_some_and(|n| l.split_whitespace().count() != n)
            {
                l.to_string()
            } else {
                replace_word(l, k, &mut changed)
            }
        })
        .collect();
    (lines.join("\n") + "\n", changed)
}

/// Word position of a text column from its report name, with the word count of the lines it
/// is on when the file has lines of several word counts: `label (N-word lines, word K)`, the
/// header name, `label (word K)`, `word K`, or a print label (found on the first data line as
/// the word after the label).
fn text_word(path: &Path, column: &str) -> (usize, Option<usize>) {
    if let Some((n, k)) = column.rsplit_once(" (").and_then(|(_, r)| {
        let (n, k) = r.trim_end_matches(')').split_once("-word lines, word ")?;
        Some((n.parse::<usize>().ok()?, k.parse::<usize>().ok()?))
    }) {
        return (k - 1, Some(n));
    }
    if let Some(k) = column
        .rsplit_once("(word ")
        .and_then(|(_, r)| r.trim_end_matches(')').parse::<usize>().ok())
    {
        return (k - 1, None);
    }
    if let Some(k) = column
        .strip_prefix("word ")
        .and_then(|r| r.parse::<usize>().ok())
    {
        return (k - 1, None);
    }
    let text = std::fs::read_to_string(path).unwrap();
    let headers: Vec<Vec<&str>> = text
        .lines()
        .take_while(|l| l.trim().is_empty() || l.trim_start().starts_with('#'))
        .filter(|l| l.trim_start().starts_with('#'))
        .map(|l| l.trim_start()[1..].split_whitespace().collect())
        .collect();
    let data: Vec<Vec<&str>> = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .map(|l| l.split_whitespace().collect())
        .collect();
    let mut counts: Vec<usize> = data.iter().map(|w| w.len()).collect();
    counts.sort();
    counts.dedup();
    let multi = counts.len() > 1;
    // the header that names the lines of its own word count
    for &n in &counts {
        if let Some(h) = headers.iter().rev().find(|h| h.len() == n) {
            if let Some(k) = h.iter().position(|w| *w == column) {
                return (k, multi.then_some(n));
            }
        }
    }
    let first = &data[0];
    (first.iter().position(|w| *w == column).unwrap() + 1, None)
}

fn copy_dir(src: &Path, dst: &Path) {
    std::fs::create_dir_all(dst).unwrap();
    for e in std::fs::read_dir(src).unwrap().flatten() {
        if e.path().is_file() {
            std::fs::copy(e.path(), dst.join(e.file_name())).unwrap();
        }
    }
}

/// Every compared column of `reference` is caught at 1e-9 relative; returns the all-zero columns.
fn yardstick(reference: &Path) -> Vec<String> {
    // the tolerance the suites use on this reference
    let rtol = suite_rtol(reference);
    assert!(rtol <= 1e-11, "{}: rtol {rtol}", reference.display());
    let tol = Tolerance::rel(rtol);
    let base = compare_to_reference(reference, reference, &tol, "copy");
    assert!(
        base.pass,
        "{}: the reference against itself:\n{}",
        reference.display(),
        base.render()
    );
    assert!(
        !base.columns.is_empty(),
        "{}: nothing compared",
        reference.display()
    );
    let tmp = std::env::temp_dir().join(format!(
        "dmp-yardstick-{}-{}",
        std::process::id(),
        reference.file_name().unwrap().to_string_lossy()
    ));
    let _ = std::fs::remove_dir_all(&tmp);
    copy_dir(reference, &tmp);
    let mut zero = Vec::new();
    let mut missed = Vec::new();
    for c in &base.columns {
        if c.source == "thermo" && UNCOMPARED_COLUMNS.contains(&c.column.as_str()) {
            continue;
        }
        let (file, (text, changed)) = match c.source.as_str() {
            "thermo" => (
                "log.lammps".to_string(),
                perturb_log(&reference.join("log.lammps"), &c.column),
            ),
            s if s.starts_with("dump ") => {
                let f = s["dump ".len()..].to_string();
                let r = perturb_dump(&reference.join(&f), &c.column);
                (f, r)
            }
            s => {
                let p = reference.join(s);
                let r = perturb_text(&p, text_word(&p, &c.column));
                (s.to_string(), r)
            }
        };
        let name = format!("{}:{}", c.source, c.column);
        if changed == 0 {
            // zero on every line: no relative change moves it
            zero.push(name);
            continue;
        }
        std::fs::write(tmp.join(&file), text).unwrap();
        let rep = compare_to_reference(&tmp, reference, &tol, "perturbed");
        std::fs::copy(reference.join(&file), tmp.join(&file)).unwrap();
        let failing: Vec<String> = rep
            .columns
            .iter()
            .filter(|d| !d.pass)
            .map(|d| format!("{}:{}", d.source, d.column))
            .collect();
        if rep.exit_code != 1 || failing != [name.clone()] {
            missed.push(format!(
                "{name}: exit {}, failing {failing:?}, problems {:?}",
                rep.exit_code, rep.problems
            ));
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
    assert!(
        missed.is_empty(),
        "{}: a 1e-9 relative change was not caught as that column:\n{}",
        reference.display(),
        missed.join("\n")
    );
    zero
}

fn references(group: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join("reference").join(group))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.join("log.lammps").is_file())
        .collect();
    v.sort();
    v
}

fn all(group: &str, at_least: usize) {
    let refs = references(group);
    assert!(refs.len() >= at_least, "{group}: {} references", refs.len());
    for r in refs {
        let zero = yardstick(&r);
        if !zero.is_empty() {
            eprintln!(
                "{}: all-zero columns (no relative change possible): {zero:?}",
                r.display()
            );
        }
        // an all-zero column compares nothing; more than a few means a deck that measures nothing
        assert!(
            zero.len() <= 4,
            "{}: all-zero columns {zero:?}",
            r.display()
        );
    }
}

#[test]
fn every_equivalence_column_is_caught_at_1e_9() {
    all("equiv", 16);
}

#[test]
fn every_study_column_is_caught_at_1e_9() {
    all("study", 4);
}

/// The freshness check notices a change to the deck and to a file it only includes, and a
/// machine path in SOURCE.
#[test]
fn a_changed_include_makes_a_reference_stale() {
    use dmp::compare::refdir::staleness;
    let reference = root().join("reference/study/miniusp2");
    assert!(staleness(&root(), &reference).is_empty());
    let source = std::fs::read_to_string(reference.join("SOURCE")).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let (repo, refc) = (tmp.path().join("repo"), tmp.path().join("ref"));
    copy_dir(&reference, &refc);
    let mut files = vec![source
        .lines()
        .find_map(|l| l.strip_prefix("deck: "))
        .unwrap()
        .to_string()];
    files.extend(
        source
            .lines()
            .filter_map(|l| l.strip_prefix("input: "))
            .map(|l| l.split_whitespace().next().unwrap().to_string()),
    );
    assert!(files.len() >= 3, "{files:?}");
    for f in &files {
        std::fs::create_dir_all(repo.join(f).parent().unwrap()).unwrap();
        std::fs::copy(root().join(f), repo.join(f)).unwrap();
    }
    assert!(staleness(&repo, &refc).is_empty());
    for f in &files {
        let orig = std::fs::read(repo.join(f)).unwrap();
        let mut changed = orig.clone();
        changed.extend_from_slice(b"# one more line\n");
        std::fs::write(repo.join(f), &changed).unwrap();
        let why = staleness(&repo, &refc);
        assert!(
            why.iter()
                .any(|w| w.contains(f.as_str()) && w.contains("changed")),
            "{f}: {why:?}"
        );
        std::fs::write(repo.join(f), orig).unwrap();
    }
    // an input dropped from SOURCE is noticed from the log
    let dropped: String = source
        .lines()
        .filter(|l| !l.contains("fragments/disintegrate.in"))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(refc.join("SOURCE"), dropped).unwrap();
    let why = staleness(&repo, &refc);
    assert!(
        why.iter()
            .any(|w| w.contains("disintegrate.in") && w.contains("does not list")),
        "{why:?}"
    );
    std::fs::write(
        refc.join("SOURCE"),
        format!("{source}lmp: /home/someone/.lammps/bin/lmp\n"),
    )
    .unwrap();
    let why = staleness(&repo, &refc);
    assert!(why.iter().any(|w| w.contains("machine path")), "{why:?}");
}

/// reference/compare/agree holds lmp's outputs of tests/decks/compare/agree.in, for `dmp
/// compare --logs/--dumps` on files without running any lmp. The native run agrees with it
/// at the suites' tolerance (the worst differences measured are asserted, so a README claim
/// about them is checked too), the file mode passes on it, and a 1e-9 change of one thermo
/// column and one dump column of the reference is caught as that column. The folder is fresh.
#[test]
fn agree_reference_checks_the_file_mode_without_lmp() {
    use dmp::compare::refdir::staleness;
    let reference = root().join("reference/compare/agree");
    assert!(
        staleness(&root(), &reference).is_empty(),
        "{:?}",
        staleness(&root(), &reference)
    );
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        root().join("tests/decks/compare/agree.in"),
        dir.path().join("agree.in"),
    )
    .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(dir.path())
        .args(["run", "agree.in", "-log", "log.lammps", "-screen", "none"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let rep = compare_to_reference(dir.path(), &reference, &Tolerance::rel(1e-12), "native");
    assert!(rep.pass, "{}", rep.render());
    let worst = |src: &str, col: &str| {
        rep.columns
            .iter()
            .find(|c| c.source == src && c.column == col)
            .unwrap_or_else(|| panic!("{src}:{col} not compared"))
            .max_rel
    };
    // measured 2026-12-17 (dmp at main 7bb0863, lmp 22 Jul 2025): Temp and KinEng bit-identical,
    // Press 6.1e-15, dump x 2.4e-20, y 0, vx 4.8e-16, vy 2.6e-16 (of each column's magnitude)
    assert_eq!(worst("thermo", "Temp"), 0.0);
    assert_eq!(worst("thermo", "KinEng"), 0.0);
    assert!(worst("thermo", "Press") < 1e-14);
    for c in ["x", "y", "vx", "vy"] {
        assert!(worst("dump dump.agree.txt", c) < 1e-15, "{c}");
    }
    let cli = |args: &[&str]| {
        let (mut o, mut e) = (Vec::new(), Vec::new());
        let args: Vec<String> = args.iter().map(|s| s.to_string()).collect();
        let code = dmp::compare::compare_with(&args, &mut o, &mut e);
        (code, String::from_utf8_lossy(&o).into_owned())
    };
    let (rlog, rdump) = (
        reference.join("log.lammps"),
        reference.join("dump.agree.txt"),
    );
    let (nlog, ndump) = (
        dir.path().join("log.lammps"),
        dir.path().join("dump.agree.txt"),
    );
    for (mode, r, n) in [("--logs", &rlog, &nlog), ("--dumps", &rdump, &ndump)] {
        let (code, o) = cli(&[mode, r.to_str().unwrap(), n.to_str().unwrap()]);
        assert_eq!(code, 0, "{mode}: {o}");
    }
    let (text, changed) = perturb_log(&rlog, "Press");
    assert!(changed >= 6, "{changed}");
    let bad = dir.path().join("log.perturbed");
    std::fs::write(&bad, text).unwrap();
    let (code, o) = cli(&["--logs", bad.to_str().unwrap(), nlog.to_str().unwrap()]);
    assert_eq!(code, 1, "{o}");
    assert!(o.contains("FAIL") && o.contains("Press"), "{o}");
    let (text, changed) = perturb_dump(&rdump, "vy");
    assert!(changed >= 200, "{changed}");
    let bad = dir.path().join("dump.perturbed");
    std::fs::write(&bad, text).unwrap();
    let (code, o) = cli(&["--dumps", bad.to_str().unwrap(), ndump.to_str().unwrap()]);
    assert_eq!(code, 1, "{o}");
    assert!(o.contains("vy"), "{o}");
}
