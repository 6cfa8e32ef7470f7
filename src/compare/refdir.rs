//! A run's output folder against a committed reference folder (`reference/<group>/<name>/`): the
//! comparison the equivalence and study suites make, and the one the yardstick test perturbs.
//! Every file of the reference is compared or named as uncompared: `log.lammps` (every thermo
//! column of every run), every text dump (every column, atoms by id), every `*.txt` written by
//! `print … file` / `fix print` / `fix ave/time` / `fix ave/chunk` (every numeric word position of
//! the lines of one word count as a column, other words and `#` comment lines exactly). Nothing is skipped silently: a reference file of another kind, a missing run
//! file, a row or word count mismatch is a problem in the report.

use std::path::Path;

use super::diff::{column_scale, compare_dumps, compare_logs, merge, ColumnDiff, FailAt};
use super::diff::{Report, Tolerance};
use super::dumpread::{is_dump_file, read_dump};
use super::logread::{parse_num, read_log};

/// The tolerance of the equivalence and study suites (tests/equivalence.rs, tests/study.rs) and of
/// the test of that yardstick (tests/yardstick.rs): relative to each column's magnitude, no
/// absolute floor. Measured agreement of dmp with the references (2026-12-14): worst thermo
/// 7.0e-13, worst dump 9.8e-14 of the column's magnitude.
pub const SUITE_RTOL: f64 = 1e-12;

/// References that cannot meet [`SUITE_RTOL`], with the tolerance they are held to and why
/// (`group/name` under reference/). Measured with dmp against the pinned lmp, 2026-12-17.
pub const RTOL_EXCEPTIONS: &[(&str, f64, &str)] = &[(
    "study/colon",
    5e-12,
    "dump shear.dump vy: 1.82e-12 of the column's magnitude (step 75, a near-zero vy of a \
     membrane particle after 75 steps of the peristaltic band); thermo and release.txt meet 1e-12",
)];

/// The tolerance the suites hold the reference folder `reference` to: [`SUITE_RTOL`] unless it is
/// one of the [`RTOL_EXCEPTIONS`].
pub fn suite_rtol(reference: &Path) -> f64 {
    let key = |p: &Path| -> Option<String> {
        let name = p.file_name()?.to_string_lossy().into_owned();
        let group = p.parent()?.file_name()?.to_string_lossy().into_owned();
        Some(format!("{group}/{name}"))
    };
    let k = key(reference).unwrap_or_default();
    RTOL_EXCEPTIONS
        .iter()
        .find(|(r, _, _)| *r == k)
        .map_or(SUITE_RTOL, |(_, t, _)| *t)
}

/// The worst relative difference of each source in a report ("thermo", "dump NAME", a text
/// file): (source, column, max rel), for the suites to print what they measured.
pub fn worst_by_source(rep: &Report) -> Vec<(String, String, f64)> {
    let mut v: Vec<(String, String, f64)> = Vec::new();
    for c in &rep.columns {
        match v.iter_mut().find(|(s, _, _)| *s == c.source) {
            Some(e) if c.max_rel > e.2 => {
                e.1 = c.column.clone();
                e.2 = c.max_rel;
            }
            Some(_) => {}
            None => v.push((c.source.clone(), c.column.clone(), c.max_rel)),
        }
    }
    v
}

/// Files of a reference folder that are not outputs: its provenance.
pub const NOT_OUTPUTS: &[&str] = &["SOURCE"];

/// Compares the run folder `run` with the reference folder `reference` into a finished report
/// (`a_label` names the run, the reference is "reference lmp").
pub fn compare_to_reference(
    run: &Path,
    reference: &Path,
    tol: &Tolerance,
    a_label: &str,
) -> Report {
    let mut rep = Report::new("per-step", *tol, a_label, "reference lmp");
    let mut names: Vec<String> = match std::fs::read_dir(reference) {
        Ok(rd) => rd
            .flatten()
            .filter(|e| e.path().is_file())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| !NOT_OUTPUTS.contains(&n.as_str()))
            .collect(),
        Err(e) => {
            rep.problems
                .push(format!("reference {}: {e}", reference.display()));
            rep.finish();
            return rep;
        }
    };
    names.sort();
    if !names.iter().any(|n| n == "log.lammps") {
        rep.problems.push(format!(
            "reference {} has no log.lammps",
            reference.display()
        ));
    }
    for n in &names {
        let (pa, pb) = (run.join(n), reference.join(n));
        if !pa.is_file() {
            rep.problems.push(format!("{a_label} did not write {n}"));
            continue;
        }
        if n == "log.lammps" {
            match (read_log(&pa), read_log(&pb)) {
                (Ok(a), Ok(b)) if !b.runs.is_empty() => compare_logs(&a, &b, tol, None, &mut rep),
                (Ok(_), Ok(_)) => rep.problems.push(format!("reference {n} has no thermo")),
                (Err(e), _) | (_, Err(e)) => rep.problems.push(format!("{n}: {e}")),
            }
        } else if is_dump_file(&pb) {
            match (read_dump(&pa), read_dump(&pb)) {
                (Ok(a), Ok(b)) => compare_dumps(n, &a, &b, tol, false, &mut rep),
                (Err(e), _) | (_, Err(e)) => rep.problems.push(format!("{n}: {e}")),
            }
        } else if n.ends_with(".txt") {
            match (std::fs::read_to_string(&pa), std::fs::read_to_string(&pb)) {
                (Ok(a), Ok(b)) => compare_text(n, &a, &b, tol, &mut rep),
                (Err(e), _) | (_, Err(e)) => rep.problems.push(format!("{n}: {e}")),
            }
        } else {
            rep.problems.push(format!(
                "reference file {n} is of no kind this comparison reads (log, dump, .txt)"
            ));
        }
    }
    rep.finish();
    rep
}

/// The data lines of a text output: not blank, not `#` comments. With their 1-based line numbers.
fn data_lines(text: &str) -> Vec<(usize, Vec<&str>)> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .map(|(k, l)| (k + 1, l.split_whitespace().collect()))
        .collect()
}

/// The `#` comment lines at the top of a text output (before the first data line), as words.
fn header_lines(text: &str) -> Vec<Vec<&str>> {
    text.lines()
        .take_while(|l| l.trim().is_empty() || l.trim_start().starts_with('#'))
        .filter(|l| l.trim_start().starts_with('#'))
        .map(|l| l.trim_start()[1..].split_whitespace().collect())
        .collect()
}

/// Column names of the data lines with `first.len()` words: the words of the last leading `#`
/// comment line with one word per data word (`fix ave/time`'s `# TimeStep v_a v_b`, `fix
/// ave/chunk`'s `# Timestep Number-of-chunks Total-count` and `# Chunk Coord1 Ncount vx`), else
/// the nearest non-numeric word before a number (`print "step ${s} press ${p}"` → `step`,
/// `press`), else `word K`. The flag says whether the names came from a header.
fn word_names(text: &str, first: &[&str]) -> (Vec<String>, bool) {
    if let Some(h) = header_lines(text)
        .into_iter()
        .rev()
        .find(|h| h.len() == first.len())
    {
        return (h.into_iter().map(String::from).collect(), true);
    }
    let mut label: Option<&str> = None;
    let names = first
        .iter()
        .enumerate()
        .map(|(k, w)| {
            if parse_num(w).is_none() {
                label = Some(w);
                return format!("word {}", k + 1);
            }
            match label.take() {
                Some(l) => l.to_string(),
                None => format!("word {}", k + 1),
            }
        })
        .collect();
    (names, false)
}

/// Compares two text outputs into `rep` as source `name`: the same `#` comment lines (exactly),
/// equal line structure, equal non-numeric words, and each numeric word position of the lines
/// with the same word count (a `fix ave/chunk` file has step lines and chunk rows) a column
/// measured against its magnitude over the file. With lines of several word counts a column
/// not named by its own header is `label (N-word lines, word K)`.
pub fn compare_text(name: &str, a: &str, b: &str, tol: &Tolerance, rep: &mut Report) {
    let comments = |t: &str| -> Vec<(usize, String)> {
        t.lines()
            .enumerate()
            .filter(|(_, l)| l.trim_start().starts_with('#'))
            .map(|(k, l)| (k + 1, l.trim_end().to_string()))
            .collect()
    };
    let (ca, cb) = (comments(a), comments(b));
    if ca.len() != cb.len() {
        rep.problems.push(format!(
            "{name}: {} has {} comment lines, {} has {}",
            rep.a_label,
            ca.len(),
            rep.b_label,
            cb.len()
        ));
        return;
    }
    for ((_, x), (nb, y)) in ca.iter().zip(&cb) {
        if x != y {
            rep.problems.push(format!(
                "{name}: line {nb}: comment '{x}' against '{y}' in the reference"
            ));
            return;
        }
    }
    let (la, lb) = (data_lines(a), data_lines(b));
    if la.len() != lb.len() {
        rep.problems.push(format!(
            "{name}: {} has {} data lines, {} has {}",
            rep.a_label,
            la.len(),
            rep.b_label,
            lb.len()
        ));
        return;
    }
    if lb.is_empty() {
        return;
    }
    for ((na, wa), (nb, wb)) in la.iter().zip(&lb) {
        if wa.len() != wb.len() {
            rep.problems.push(format!(
                "{name}: line {na} of {} has {} words, line {nb} of {} has {}",
                rep.a_label,
                wa.len(),
                rep.b_label,
                wb.len()
            ));
            return;
        }
        for (x, y) in wa.iter().zip(wb) {
            if (parse_num(x).is_some() != parse_num(y).is_some())
                || (parse_num(y).is_none() && x != y)
            {
                rep.problems.push(format!(
                    "{name}: line {nb}: '{x}' against '{y}' in the reference"
                ));
                return;
            }
        }
    }
    let mut counts: Vec<usize> = Vec::new();
    for (_, w) in &lb {
        if !counts.contains(&w.len()) {
            counts.push(w.len());
        }
    }
    let multi = counts.len() > 1;
    for &n in &counts {
        let rows: Vec<usize> = (0..lb.len()).filter(|&i| lb[i].1.len() == n).collect();
        let (names, from_header) = word_names(b, &lb[rows[0]].1);
        for k in 0..n {
            let col = |l: &[(usize, Vec<&str>)]| -> Option<Vec<f64>> {
                rows.iter()
                    .map(|&i| l[i].1.get(k).and_then(|t| parse_num(t)))
                    .collect()
            };
            let (Some(va), Some(vb)) = (col(&la), col(&lb)) else {
                continue; // a word position that is not numeric on every line: compared as words
            };
            let label = names
                .get(k)
                .cloned()
                .unwrap_or_else(|| format!("word {}", k + 1));
            let dup = names.iter().filter(|x| **x == label).count() > 1;
            let column = if multi && (dup || !from_header) {
                format!("{label} ({n}-word lines, word {})", k + 1)
            } else if dup {
                format!("{label} (word {})", k + 1)
            } else {
                label
            };
            let scale = column_scale(va.iter().chain(&vb));
            let mut d = ColumnDiff::new(name, &column);
            for (r, (x, y)) in va.iter().zip(&vb).enumerate() {
                let line = lb[rows[r]].0;
                d.add(*x, *y, scale, tol, || FailAt {
                    run: None,
                    step: line as i64,
                    atom: None,
                    window: Some(format!("line {line}")),
                    a: *x,
                    b: *y,
                });
            }
            merge(&mut rep.columns, d);
        }
    }
}

/// Why the reference folder `reference` no longer matches what made it (empty when fresh): its
/// `SOURCE` (see reference/README.md) must name the deck, hold the deck's sha256 and one
/// `input: PATH sha256 HEX` line for every file the deck includes or reads — each still matching
/// the committed file — and no path of the machine that made it. The list of inputs is checked
/// against the reading commands (`include`, `read_data`, `read_restart`, `read_dump`, `molecule`,
/// `variable … file|atomfile`) that lmp echoed, substituted, into the reference's log.
pub fn staleness(repo: &Path, reference: &Path) -> Vec<String> {
    let mut why = Vec::new();
    let Ok(source) = std::fs::read_to_string(reference.join("SOURCE")) else {
        return vec!["no SOURCE".into()];
    };
    let field = |key: &str| -> Option<&str> {
        source
            .lines()
            .find_map(|l| l.strip_prefix(key).and_then(|r| r.strip_prefix(": ")))
    };
    for (k, l) in source.lines().enumerate() {
        if l.split_whitespace().any(|w| w.starts_with('/')) {
            why.push(format!("SOURCE line {}: a machine path in '{l}'", k + 1));
        }
    }
    let Some(deck) = field("deck") else {
        why.push("SOURCE has no 'deck:' line".into());
        return why;
    };
    let sha_of = |rel: &str| -> Result<String, String> {
        std::fs::read(repo.join(rel))
            .map(|b| super::sha256::sha256_hex(&b))
            .map_err(|e| format!("{rel}: {e}"))
    };
    match (sha_of(deck), field("deck sha256")) {
        (Err(e), _) => why.push(e),
        (_, None) => why.push("SOURCE has no 'deck sha256:' line".into()),
        (Ok(h), Some(want)) if h != want => {
            why.push(format!("{deck} changed (sha256 {h}, SOURCE {want})"))
        }
        _ => {}
    }
    let mut listed = Vec::new();
    for l in source.lines().filter_map(|l| l.strip_prefix("input: ")) {
        let w: Vec<&str> = l.split_whitespace().collect();
        let [path, "sha256", want] = w[..] else {
            why.push(format!("malformed 'input: {l}'"));
            continue;
        };
        match sha_of(path) {
            Err(e) => why.push(e),
            Ok(h) if h != want => why.push(format!("{path} changed (sha256 {h}, SOURCE {want})")),
            _ => {}
        }
        listed.push(path.to_string());
    }
    // every file the run read is listed
    let deck_dir = Path::new(deck).parent().unwrap_or(Path::new(""));
    let log = std::fs::read_to_string(reference.join("log.lammps")).unwrap_or_default();
    for p in read_paths(&log) {
        let rel = match p.strip_prefix("_repo/") {
            Some(r) => r.to_string(),
            None if p.starts_with('/') => {
                why.push(format!(
                    "log.lammps reads {p}: a machine path (use {{repo}} in args)"
                ));
                continue;
            }
            None => deck_dir.join(&p).to_string_lossy().into_owned(),
        };
        if rel != deck && !listed.contains(&rel) {
            why.push(format!(
                "the run read {rel}, which SOURCE does not list as an input"
            ));
        }
    }
    why
}

/// The file arguments of the reading commands lmp echoed into a log, after substitution (lines
/// still holding a `$` are the unsubstituted echo).
pub fn read_paths(log: &str) -> Vec<String> {
    let mut v: Vec<String> = Vec::new();
    for l in log.lines() {
        let w: Vec<&str> = l.split_whitespace().collect();
        let p = match w.as_slice() {
            ["include" | "read_data" | "read_restart" | "read_dump", p, ..] => *p,
            ["molecule", _, p, ..] => *p,
            ["variable", _, "file" | "atomfile", p, ..] => *p,
            _ => continue,
        };
        if !p.contains('$') && !v.iter().any(|x| x == p) {
            v.push(p.to_string());
        }
    }
    v
}
