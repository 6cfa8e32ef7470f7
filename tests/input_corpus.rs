//! Input-language decks (tests/decks/input/*.in) run natively and compared with the real
//! lmp's screen output: the stored reference/input/<deck>.out always, and a live lmp run when
//! `DMP_LMP` is set or `.lammps/bin/lmp` exists.

use dmp::input::Interpreter;
use dmp::output::{Output, SharedBuf};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn decks() -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(root().join("tests/decks/input"))
        .expect("deck dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".in"))
        .map(|n| n.trim_end_matches(".in").to_string())
        .collect();
    v.sort();
    v
}

/// Extra lmp arguments from a `# args: …` first line.
fn deck_args(name: &str) -> Vec<String> {
    let text = std::fs::read_to_string(root().join(format!("tests/decks/input/{name}.in")))
        .unwrap_or_default();
    let first = text.lines().next().unwrap_or("");
    match first.trim_start_matches('#').trim().strip_prefix("args:") {
        Some(a) => a.split_whitespace().map(String::from).collect(),
        None => Vec::new(),
    }
}

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dmp-input-corpus-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    for e in std::fs::read_dir(root().join("tests/decks/input"))
        .expect("deck dir")
        .flatten()
    {
        if e.path().is_file() {
            std::fs::copy(e.path(), d.join(e.file_name())).expect("copy deck");
        }
    }
    d
}

/// Drop the lines that legitimately differ between dmp and lmp.
fn normalize(s: &str) -> Vec<String> {
    s.lines()
        .filter(|l| {
            !(l.starts_with("LAMMPS (")
                || (l.starts_with("dmp ") && l.contains(": not LAMMPS;"))
                || l.contains("OMP_NUM_THREADS")
                || l.contains("OpenMP thread")
                || l.starts_with("Total wall time"))
        })
        .map(|l| {
            // lmp's warnings end with the source location: "WARNING: … (src/src/input.cpp:478)"
            let l = l.trim_end();
            match l.rfind(" (src/") {
                Some(k) if l.starts_with("WARNING: ") && l.ends_with(')') => l[..k].to_string(),
                _ => l.to_string(),
            }
        })
        .collect()
}

fn run_native(name: &str) -> String {
    let buf = SharedBuf::default();
    {
        dmp::output::set_allow_write_anywhere(true); // decks write to temp folders
        let mut it = Interpreter::new(dmp::engine::new_engine(), Output::capture(buf.clone()));
        let opts = dmp::cli::parse_lmp_args(&deck_args(name), false).expect("deck args");
        for (n, v) in opts.vars {
            it.set_command_line_var(&n, v);
        }
        match it.run_file(&format!("{name}.in")) {
            Ok(()) => it.finish(),
            Err(e) => it.out.both(&format!("{e}\n")),
        }
    }
    buf.text()
}

fn lmp_path() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("DMP_LMP") {
        let p = PathBuf::from(p);
        return Some(if p.is_absolute() { p } else { root().join(p) });
    }
    let p = root().join(".lammps/bin/lmp");
    p.exists().then_some(p)
}

fn run_lmp(lmp: &Path, name: &str) -> String {
    let dir = scratch(&format!("lmp-{name}"));
    let out = Command::new(lmp)
        .current_dir(&dir)
        .env("OMP_NUM_THREADS", "1")
        .args(["-in", &format!("{name}.in"), "-log", "none", "-nocite"])
        .args(deck_args(name))
        .stdin(std::process::Stdio::null())
        .output()
        .expect("run lmp");
    let _ = std::fs::remove_dir_all(&dir);
    let mut s = String::from_utf8_lossy(&out.stdout).into_owned();
    s.push_str(&String::from_utf8_lossy(&out.stderr));
    s
}

/// First difference, or None.
fn diff(want: &[String], got: &[String]) -> Option<String> {
    for i in 0..want.len().max(got.len()) {
        let (w, g) = (want.get(i), got.get(i));
        if w != g {
            return Some(format!(
                "line {}:\n    lmp: {}\n    dmp: {}",
                i + 1,
                w.map(String::as_str).unwrap_or("<end of output>"),
                g.map(String::as_str).unwrap_or("<end of output>")
            ));
        }
    }
    None
}

#[test]
fn corpus_matches_lammps() {
    let names = decks();
    assert!(names.len() >= 60, "only {} input decks", names.len());
    let lmp = lmp_path();
    // live lmp runs first, in parallel, each in its own scratch copy
    let live: Vec<Option<String>> = match &lmp {
        Some(l) => std::thread::scope(|s| {
            let hs: Vec<_> = names
                .chunks(names.len().div_ceil(8))
                .map(|chunk| {
                    s.spawn(move || chunk.iter().map(|n| run_lmp(l, n)).collect::<Vec<_>>())
                })
                .collect();
            hs.into_iter()
                .flat_map(|h| h.join().expect("lmp thread"))
                .map(Some)
                .collect()
        }),
        None => vec![None; names.len()],
    };
    let prev = std::env::current_dir().expect("cwd");
    let mut failures = Vec::new();
    for (name, live) in names.iter().zip(live) {
        let dir = scratch(&format!("native-{name}"));
        std::env::set_current_dir(&dir).expect("cd scratch");
        let got = normalize(&run_native(name));
        std::env::set_current_dir(&prev).expect("cd back");
        let _ = std::fs::remove_dir_all(&dir);
        let refp = root().join(format!("reference/input/{name}.out"));
        match std::fs::read_to_string(&refp) {
            Ok(r) => {
                if let Some(d) = diff(&normalize(&r), &got) {
                    failures.push(format!("{name} (vs reference/input/{name}.out): {d}"));
                }
            }
            Err(_) => failures.push(format!(
                "{name}: no reference (run scripts/make-input-reference)"
            )),
        }
        if let Some(l) = live {
            if let Some(d) = diff(&normalize(&l), &got) {
                failures.push(format!("{name} (vs live lmp): {d}"));
            }
        }
    }
    for f in &failures {
        eprintln!("MISMATCH {f}");
    }
    assert!(
        failures.is_empty(),
        "{} mismatches of {} decks",
        failures.len(),
        names.len()
    );
}
