//! Reader for LAMMPS text dump files (`dump atom`, `dump custom`, spec §10.2): any number of
//! snapshots per file, gzip when the name ends in `.gz`, one-file-per-step patterns (`d.*.txt`),
//! orthogonal and triclinic box bounds. Values are read as f64 (ids and types too; exact up to 2^53).

use std::collections::{BTreeMap, HashMap};
use std::io::Read;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::logread::parse_num;
pub use super::logread::ReadError;

/// The `ITEM: BOX BOUNDS` block as written. For triclinic boxes LAMMPS writes the *bounding*
/// box (`xlo_bound xhi_bound xy` …), and `tilt` holds `[xy, xz, yz]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DumpBox {
    /// The boundary flags after `BOX BOUNDS` (`pp pp pp`, `ff ff pp`, …).
    pub boundary: Vec<String>,
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    pub tilt: Option<[f64; 3]>,
}

/// One snapshot (one `ITEM: TIMESTEP` record).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Snapshot {
    pub step: i64,
    /// `ITEM: TIME` (dump_modify time yes), when present.
    pub time: Option<f64>,
    pub natoms: usize,
    pub bbox: DumpBox,
    /// Column names after `ITEM: ATOMS` (`id type x y z`, `c_rho`, …).
    pub columns: Vec<String>,
    /// `natoms` rows, in file order.
    pub rows: Vec<Vec<f64>>,
    /// File and 1-based line of `ITEM: TIMESTEP`.
    pub file: String,
    pub line: usize,
}

impl Snapshot {
    /// Index of a column by name.
    pub fn col(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// Map atom id → row index. Errors if there is no `id` column or an id repeats.
    pub fn id_index(&self) -> Result<HashMap<i64, usize>, ReadError> {
        let c = self
            .col("id")
            .ok_or_else(|| ReadError::new(&self.file, self.line, "snapshot has no 'id' column"))?;
        let mut m = HashMap::with_capacity(self.rows.len());
        for (k, r) in self.rows.iter().enumerate() {
            if m.insert(r[c] as i64, k).is_some() {
                return Err(ReadError::new(
                    &self.file,
                    self.line,
                    format!(
                        "atom id {} appears twice in the snapshot of step {}",
                        r[c] as i64, self.step
                    ),
                ));
            }
        }
        Ok(m)
    }

    /// The row of atom `id` (linear scan; use `id_index` for many look-ups).
    pub fn atom(&self, id: i64) -> Option<&[f64]> {
        let c = self.col("id")?;
        self.rows
            .iter()
            .find(|r| r[c] as i64 == id)
            .map(|r| r.as_slice())
    }

    /// Value of `column` for atom `id`.
    pub fn value(&self, id: i64, column: &str) -> Option<f64> {
        let c = self.col(column)?;
        self.atom(id).map(|r| r[c])
    }
}

fn read_text(path: &Path) -> Result<String, ReadError> {
    let name = path.display().to_string();
    let raw =
        std::fs::read(path).map_err(|e| ReadError::new(&name, 0, format!("cannot read: {e}")))?;
    let bytes = if path.extension().is_some_and(|e| e == "gz") {
        let mut out = Vec::new();
        flate2::read::MultiGzDecoder::new(&raw[..])
            .read_to_end(&mut out)
            .map_err(|e| {
                ReadError::new(&name, 0, format!("gzip data is corrupt or truncated: {e}"))
            })?;
        out
    } else {
        raw
    };
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Reads every snapshot of one dump file (gzip if the name ends in `.gz`).
pub fn read_dump(path: impl AsRef<Path>) -> Result<Vec<Snapshot>, ReadError> {
    let path = path.as_ref();
    let text = read_text(path)?;
    parse_dump(&text, &path.display().to_string())
}

/// True when the file looks like a text dump (first line `ITEM: …`).
pub fn is_dump_file(path: impl AsRef<Path>) -> bool {
    let path = path.as_ref();
    let Ok(f) = std::fs::File::open(path) else {
        return false;
    };
    let mut head = Vec::new();
    let ok = if path.extension().is_some_and(|e| e == "gz") {
        flate2::read::MultiGzDecoder::new(f)
            .take(64)
            .read_to_end(&mut head)
            .is_ok()
    } else {
        f.take(64).read_to_end(&mut head).is_ok()
    };
    ok && head.starts_with(b"ITEM: ")
}

/// Files matching a dump pattern: a plain path, or a path whose file name contains `*`
/// (LAMMPS's one-file-per-step naming; `*` matches digits). Sorted by the number in place of `*`.
pub fn pattern_files(pattern: impl AsRef<Path>) -> Result<Vec<PathBuf>, ReadError> {
    let pattern = pattern.as_ref();
    let pname = pattern.display().to_string();
    let fname = pattern
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .ok_or_else(|| ReadError::new(&pname, 0, "not a file path"))?;
    let Some(star) = fname.find('*') else {
        return Ok(vec![pattern.to_path_buf()]);
    };
    let (pre, post) = (&fname[..star], &fname[star + 1..]);
    let dir = match pattern.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let rd = std::fs::read_dir(&dir)
        .map_err(|e| ReadError::new(&pname, 0, format!("cannot list {}: {e}", dir.display())))?;
    let mut found: Vec<(u64, PathBuf)> = Vec::new();
    for e in rd.flatten() {
        let n = e.file_name().to_string_lossy().into_owned();
        if n.len() > pre.len() + post.len() && n.starts_with(pre) && n.ends_with(post) {
            let mid = &n[pre.len()..n.len() - post.len()];
            if !mid.is_empty() && mid.bytes().all(|b| b.is_ascii_digit()) {
                found.push((mid.parse().unwrap_or(u64::MAX), dir.join(&n)));
            }
        }
    }
    if found.is_empty() {
        return Err(ReadError::new(&pname, 0, "no file matches this pattern"));
    }
    found.sort();
    Ok(found.into_iter().map(|(_, p)| p).collect())
}

/// Reads a plain dump file or all files of a `*` pattern, snapshots in step order of the files.
pub fn read_dump_pattern(pattern: impl AsRef<Path>) -> Result<Vec<Snapshot>, ReadError> {
    let mut all = Vec::new();
    for f in pattern_files(pattern)? {
        all.extend(read_dump(&f)?);
    }
    Ok(all)
}

struct Lines<'a> {
    file: &'a str,
    it: std::iter::Peekable<std::iter::Enumerate<std::str::Lines<'a>>>,
    last: usize,
}

impl<'a> Lines<'a> {
    fn next(&mut self, what: &str) -> Result<(usize, &'a str), ReadError> {
        match self.it.next() {
            Some((i, l)) => {
                self.last = i + 1;
                Ok((i + 1, l))
            }
            None => Err(ReadError::new(
                self.file,
                self.last + 1,
                format!("file ends early: expected {what}"),
            )),
        }
    }
    fn err(&self, line: usize, msg: impl Into<String>) -> ReadError {
        ReadError::new(self.file, line, msg)
    }
}

/// Parses dump text. `file` is used in messages and stored in each snapshot.
pub fn parse_dump(text: &str, file: &str) -> Result<Vec<Snapshot>, ReadError> {
    let mut ln = Lines {
        file,
        it: text.lines().enumerate().peekable(),
        last: 0,
    };
    let mut snaps = Vec::new();
    loop {
        // skip blank lines between snapshots
        while ln.it.peek().is_some_and(|(_, l)| l.trim().is_empty()) {
            ln.next("")?;
        }
        if ln.it.peek().is_none() {
            break;
        }
        snaps.push(parse_snapshot(&mut ln)?);
    }
    if snaps.is_empty() {
        return Err(ReadError::new(
            file,
            0,
            "empty file: expected 'ITEM: TIMESTEP'",
        ));
    }
    Ok(snaps)
}

fn parse_snapshot(ln: &mut Lines) -> Result<Snapshot, ReadError> {
    let mut time = None;
    let (start, mut l) = ln.next("ITEM: TIMESTEP")?;
    // optional ITEM: UNITS / ITEM: TIME before TIMESTEP
    loop {
        match l.trim() {
            "ITEM: UNITS" => {
                ln.next("the units name")?;
            }
            "ITEM: TIME" => {
                let (i, v) = ln.next("the time value")?;
                time = Some(parse_num(v.trim()).ok_or_else(|| {
                    ln.err(i, format!("expected a time value, found '{}'", v.trim()))
                })?);
            }
            "ITEM: TIMESTEP" => break,
            other => {
                return Err(ln.err(
                    ln.last,
                    format!("expected 'ITEM: TIMESTEP', found '{other}'"),
                ))
            }
        }
        l = ln.next("ITEM: TIMESTEP")?.1;
    }
    let (i, s) = ln.next("the timestep number")?;
    let step: i64 = s.trim().parse().map_err(|_| {
        ln.err(
            i,
            format!("expected a timestep number, found '{}'", s.trim()),
        )
    })?;
    let (i, l) = ln.next("ITEM: NUMBER OF ATOMS")?;
    if l.trim() != "ITEM: NUMBER OF ATOMS" {
        return Err(ln.err(
            i,
            format!("expected 'ITEM: NUMBER OF ATOMS', found '{}'", l.trim()),
        ));
    }
    let (i, s) = ln.next("the number of atoms")?;
    let natoms: usize = s.trim().parse().map_err(|_| {
        ln.err(
            i,
            format!("expected a number of atoms, found '{}'", s.trim()),
        )
    })?;
    let (i, l) = ln.next("ITEM: BOX BOUNDS")?;
    let rest = l.trim().strip_prefix("ITEM: BOX BOUNDS").ok_or_else(|| {
        ln.err(
            i,
            format!("expected 'ITEM: BOX BOUNDS ...', found '{}'", l.trim()),
        )
    })?;
    let words: Vec<&str> = rest.split_whitespace().collect();
    if words.first() == Some(&"abc") {
        return Err(ln.err(
            i,
            "general triclinic dumps (BOX BOUNDS abc origin) are not supported",
        ));
    }
    let triclinic = words.len() >= 3 && words[..3] == ["xy", "xz", "yz"];
    let boundary: Vec<String> = words[if triclinic { 3 } else { 0 }..]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let mut lo = [0.0; 3];
    let mut hi = [0.0; 3];
    let mut tilt = [0.0; 3];
    let want = if triclinic { 3 } else { 2 };
    for d in 0..3 {
        let (i, l) = ln.next("a box bounds line")?;
        let v: Vec<Option<f64>> = l.split_whitespace().map(parse_num).collect();
        if v.len() != want || v.iter().any(Option::is_none) {
            return Err(ln.err(
                i,
                format!(
                    "expected {want} numbers on box bounds line {} of 3, found '{}'",
                    d + 1,
                    l.trim()
                ),
            ));
        }
        lo[d] = v[0].unwrap_or_default();
        hi[d] = v[1].unwrap_or_default();
        if triclinic {
            tilt[d] = v[2].unwrap_or_default();
        }
    }
    let (i, l) = ln.next("ITEM: ATOMS")?;
    let cols = l.trim().strip_prefix("ITEM: ATOMS").ok_or_else(|| {
        ln.err(
            i,
            format!("expected 'ITEM: ATOMS ...', found '{}'", l.trim()),
        )
    })?;
    let columns: Vec<String> = cols.split_whitespace().map(str::to_string).collect();
    if columns.is_empty() {
        return Err(ln.err(i, "'ITEM: ATOMS' line names no columns"));
    }
    let mut rows = Vec::with_capacity(natoms);
    for k in 0..natoms {
        let (i, l) = ln
            .next(&format!("atom line {} of {natoms} (step {step})", k + 1))
            .map_err(|e| ReadError {
                msg: format!("{}: truncated snapshot", e.msg),
                ..e
            })?;
        let w: Vec<&str> = l.split_whitespace().collect();
        if w.len() != columns.len() {
            return Err(ln.err(
                i,
                format!(
                    "atom line has {} values, expected {} ({}): truncated or corrupt line",
                    w.len(),
                    columns.len(),
                    columns.join(" ")
                ),
            ));
        }
        let mut row = Vec::with_capacity(w.len());
        for (c, t) in w.iter().enumerate() {
            row.push(parse_num(t).ok_or_else(|| {
                ln.err(
                    i,
                    format!("column {}: expected a number, found '{t}'", columns[c]),
                )
            })?);
        }
        rows.push(row);
    }
    Ok(Snapshot {
        step,
        time,
        natoms,
        bbox: DumpBox {
            boundary,
            lo,
            hi,
            tilt: triclinic.then_some(tilt),
        },
        columns,
        rows,
        file: ln.file.to_string(),
        line: start,
    })
}

/// Groups dump file names (relative paths) of one run: files written one per step
/// (`d.100.txt` holding step 100) share a pattern key `d.*.txt`; others keep their name.
pub fn dump_key(name: &str, steps: &[i64]) -> String {
    if steps.len() != 1 {
        return name.to_string();
    }
    let step = steps[0].to_string();
    let (dir, file) = match name.rfind('/') {
        Some(k) => (&name[..=k], &name[k + 1..]),
        None => ("", name),
    };
    // the rightmost run of digits equal to the step
    let b = file.as_bytes();
    let mut end = b.len();
    while end > 0 {
        if b[end - 1].is_ascii_digit() {
            let mut start = end;
            while start > 0 && b[start - 1].is_ascii_digit() {
                start -= 1;
            }
            let digits = &file[start..end];
            if digits.trim_start_matches('0') == step.trim_start_matches('0') {
                return format!("{dir}{}*{}", &file[..start], &file[end..]);
            }
            end = start;
        } else {
            end -= 1;
        }
    }
    name.to_string()
}

/// Snapshots grouped by [`dump_key`], ordered by step within a group.
pub fn group_dumps(files: Vec<(String, Vec<Snapshot>)>) -> BTreeMap<String, Vec<Snapshot>> {
    let mut m: BTreeMap<String, Vec<Snapshot>> = BTreeMap::new();
    for (name, snaps) in files {
        let steps: Vec<i64> = snaps.iter().map(|s| s.step).collect();
        m.entry(dump_key(&name, &steps)).or_default().extend(snaps);
    }
    for v in m.values_mut() {
        v.sort_by_key(|s| s.step);
    }
    m
}
