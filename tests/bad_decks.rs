//! Bad decks (tests/decks/bad/*.in): each carries its expected error inline, on the line
//! after the offending one: `#^ text the message must contain`. The interpreter must report
//! that line and message, and never panic; `check_file` must not panic on them either.
//!
//! And each is held to LAMMPS: reference/bad/lmp.txt (scripts/make-bad-reference) records what
//! the reference lmp says on every bad deck, and how dmp's message relates to it (`dmp:` lines):
//! `same` (dmp's message contains lmp's), `substance: TEXT` (TEXT is in both, ignoring case;
//! several lines: each), `differs: WHY`
//! (the same error in other words), `by-design: WHY` (lmp runs the deck; dmp refuses it on
//! purpose), `known-different: WHY` (lmp behaves otherwise; an engine fix is pending). With
//! DMP_LMP set, every deck is run on that lmp and must still say what the file records.

use dmp::input::{DeckError, Interpreter};
use dmp::output::Output;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The tests that run decks from a scratch folder change the process's working directory: one at a time.
static CWD: std::sync::Mutex<()> = std::sync::Mutex::new(());

struct Expect {
    line: usize,
    text: String,
}

fn expectation(bytes: &[u8]) -> Option<Expect> {
    for (i, l) in bytes.split(|&c| c == b'\n').enumerate() {
        if let Some(rest) = l.strip_prefix(b"#^") {
            return Some(Expect {
                line: i, // 1-based number of the line above the marker
                text: String::from_utf8_lossy(rest).trim().to_string(),
            });
        }
    }
    None
}

fn run(name: &str) -> Result<(), DeckError> {
    let mut it = Interpreter::new(dmp::engine::new_engine(), Output::silent());
    let r = it.run_file(name);
    if r.is_ok() {
        it.finish();
    }
    r
}

#[test]
fn bad_decks_report_line_and_message() {
    let dir = root().join("tests/decks/bad");
    let scratch = std::env::temp_dir().join(format!("dmp-bad-decks-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&scratch).expect("scratch");
    let mut names = Vec::new();
    for e in std::fs::read_dir(&dir).expect("bad deck dir").flatten() {
        std::fs::copy(e.path(), scratch.join(e.file_name())).expect("copy");
        let n = e.file_name().to_string_lossy().into_owned();
        if n.ends_with(".in") {
            names.push(n);
        }
    }
    names.sort();
    assert!(names.len() >= 25, "only {} bad decks", names.len());
    let _cwd = CWD.lock().unwrap_or_else(|e| e.into_inner());
    let prev = std::env::current_dir().expect("cwd");
    std::env::set_current_dir(&scratch).expect("cd");
    let mut failures = Vec::new();
    for n in &names {
        let bytes = std::fs::read(n).expect("read deck");
        let Some(want) = expectation(&bytes) else {
            failures.push(format!("{n}: no '#^ expected error' line"));
            continue;
        };
        let got = std::panic::catch_unwind(|| run(n));
        let static_pass = std::panic::catch_unwind(|| {
            let mut it = Interpreter::new(dmp::engine::new_engine(), Output::silent());
            it.check_file(n).len()
        });
        if static_pass.is_err() {
            failures.push(format!("{n}: check_file panicked"));
        }
        match got {
            Err(_) => failures.push(format!("{n}: PANIC")),
            Ok(Ok(())) => {
                failures.push(format!("{n}: ran without error, expected '{}'", want.text))
            }
            Ok(Err(e)) => {
                let span = (e.span as usize).max(e.text.split('\n').count()).max(1);
                let eline = e.line as usize;
                let line_ok = eline <= want.line && want.line < eline + span;
                let msg_ok = e.message().contains(&want.text);
                let file_ok = e.file.ends_with(n.as_str()) || e.file.is_empty();
                let shown = e.to_string();
                if !(line_ok && msg_ok && file_ok) {
                    failures.push(format!(
                        "{n}: expected line {} containing '{}', got line {} in '{}':\n{shown}",
                        want.line, want.text, e.line, e.file
                    ));
                }
                if !shown.starts_with("ERROR: ") {
                    failures.push(format!("{n}: Display does not start with 'ERROR: '"));
                }
            }
        }
    }
    std::env::set_current_dir(prev).expect("cd back");
    let _ = std::fs::remove_dir_all(&scratch);
    for f in &failures {
        eprintln!("FAIL {f}");
    }
    assert!(
        failures.is_empty(),
        "{} of {} bad decks failed",
        failures.len(),
        names.len()
    );
}

/// One deck's entry in reference/bad/lmp.txt.
#[derive(Debug, Default)]
struct LmpGolden {
    exit: i32,
    /// lmp's first ERROR message, `(none)` when it ran to the end.
    lmp: String,
    /// How dmp's message relates to it: (kind, text).
    dmp: Vec<(String, String)>,
}

fn lmp_goldens() -> BTreeMap<String, LmpGolden> {
    let text = std::fs::read_to_string(root().join("reference/bad/lmp.txt"))
        .expect("reference/bad/lmp.txt (scripts/make-bad-reference)");
    let mut m: BTreeMap<String, LmpGolden> = BTreeMap::new();
    let mut cur: Option<String> = None;
    for l in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        if let Some(n) = l.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
            m.insert(n.to_string(), LmpGolden::default());
            cur = Some(n.to_string());
            continue;
        }
        let g = m
            .get_mut(cur.as_deref().expect("a line before the first [deck]"))
            .expect("entry");
        let (key, val) = l.split_once(": ").unwrap_or((l, ""));
        match key {
            "exit" => g.exit = val.parse().expect("exit status"),
            "lmp" => g.lmp = val.to_string(),
            "warning" | "abort" => {}
            "dmp" => {
                let (kind, why) = val.split_once(": ").unwrap_or((val, ""));
                g.dmp.push((kind.to_string(), why.to_string()));
            }
            _ => panic!("reference/bad/lmp.txt: unknown line '{l}'"),
        }
    }
    m
}

/// dmp's message on every bad deck carries LAMMPS's substance, or the golden says why not.
#[test]
fn bad_decks_say_what_lammps_says() {
    let goldens = lmp_goldens();
    let dir = root().join("tests/decks/bad");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("bad deck dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".in"))
        .collect();
    names.sort();
    let recorded: Vec<String> = goldens.keys().cloned().collect();
    assert_eq!(
        names, recorded,
        "decks vs reference/bad/lmp.txt: run scripts/make-bad-reference"
    );
    let scratch = tempfile::tempdir().expect("scratch");
    for e in std::fs::read_dir(&dir).expect("dir").flatten() {
        std::fs::copy(e.path(), scratch.path().join(e.file_name())).expect("copy");
    }
    let _cwd = CWD.lock().unwrap_or_else(|e| e.into_inner());
    let prev = std::env::current_dir().expect("cwd");
    std::env::set_current_dir(scratch.path()).expect("cd");
    let mut failures = Vec::new();
    for n in &names {
        let g = &goldens[n];
        let msg = match std::panic::catch_unwind(|| run(n)) {
            Ok(Err(e)) => e.message().to_string(),
            other => {
                failures.push(format!(
                    "{n}: dmp gave no error ({:?})",
                    other.map(|r| r.is_ok())
                ));
                continue;
            }
        };
        let Some((kind, why)) = g.dmp.first() else {
            failures.push(format!("{n}: no 'dmp:' line"));
            continue;
        };
        let contains = msg.contains(g.lmp.as_str());
        match kind.as_str() {
            "same" if !contains => failures.push(format!(
                "{n}: 'dmp: same' but dmp says '{msg}', lmp '{}'",
                g.lmp
            )),
            "same" => {}
            "substance" => {
                // the substance, not the capitals: "unknown command" is in "Unknown command: …"
                let has = |m: &str, t: &str| m.to_lowercase().contains(&t.to_lowercase());
                for (_, t) in g.dmp.iter().filter(|(k, _)| k == "substance") {
                    if !(has(&msg, t) && has(&g.lmp, t)) {
                        failures.push(format!(
                            "{n}: substance '{t}' not in both: dmp '{msg}', lmp '{}'",
                            g.lmp
                        ));
                    }
                }
            }
            "differs" | "by-design" | "known-different" => {
                if why.trim().is_empty() {
                    failures.push(format!("{n}: 'dmp: {kind}' without a reason"));
                }
                if contains {
                    failures.push(format!(
                        "{n}: dmp's message '{msg}' now contains lmp's '{}': say 'same'",
                        g.lmp
                    ));
                }
                if kind != "differs" && g.exit == 1 && kind == "by-design" {
                    failures.push(format!("{n}: by-design refusal, but lmp fails too"));
                }
            }
            _ => failures.push(format!("{n}: unknown relation 'dmp: {kind}'")),
        }
        // (none) with exit 0: lmp runs the deck; with another exit it failed without an
        // ERROR line (an uncaught exception), which "differs" may explain
        let lmp_ran = g.lmp == "(none)" && g.exit == 0;
        if lmp_ran && !matches!(kind.as_str(), "by-design" | "known-different") {
            failures.push(format!(
                "{n}: lmp runs it (exit {}), dmp fails: say why",
                g.exit
            ));
        }
    }
    std::env::set_current_dir(prev).expect("cd back");
    for f in &failures {
        eprintln!("FAIL {f}");
    }
    assert!(
        failures.is_empty(),
        "{} bad decks: see above",
        failures.len()
    );
}

/// What an lmp run says, normalised as scripts/make-bad-reference records it.
fn lmp_says(lmp: &Path, dir: &Path, deck: &str) -> (i32, String) {
    let out = std::process::Command::new(lmp)
        .current_dir(dir)
        .args(["-in", deck, "-log", "none", "-nocite"])
        .env("OMP_NUM_THREADS", "1")
        .stdin(std::process::Stdio::null())
        .output()
        .expect("start lmp");
    let mut text = out.stdout;
    text.extend_from_slice(&out.stderr);
    let text: String = text
        .iter()
        .filter(|&&b| b != 0)
        .map(|&b| {
            if b == b'\t' || (0x20..0x7f).contains(&b) || b == b'\n' {
                b as char
            } else {
                '?'
            }
        })
        .collect();
    let err = text.lines().find(|l| l.starts_with("ERROR")).map(|l| {
        let m = l.split_once(": ").map_or(l, |(_, r)| r);
        let m = match m.rfind(" (src/") {
            Some(k) if m.ends_with(')') => &m[..k],
            _ => m,
        };
        m.trim_end().to_string()
    });
    (
        out.status.code().unwrap_or(-1),
        err.unwrap_or_else(|| "(none)".into()),
    )
}

/// The recorded lmp lines still hold for the live lmp (DMP_LMP).
#[test]
fn live_lmp_says_what_the_goldens_record() {
    let Some(lmp) = std::env::var_os("DMP_LMP")
        .map(PathBuf::from)
        .filter(|p| p.is_file())
    else {
        eprintln!("skipped: DMP_LMP is not set to an lmp binary");
        return;
    };
    let goldens = lmp_goldens();
    let scratch = tempfile::tempdir().expect("scratch");
    // a deck recorded with exit 124 ran into the recording's 60 s limit on lmp (lmp has no
    // allocation guard: the memory decks): re-running it would take as long, or longer
    let names: Vec<&String> = goldens
        .iter()
        .filter(|(_, g)| g.exit != 124)
        .map(|(n, _)| n)
        .collect();
    let results: Vec<(String, i32, String)> = std::thread::scope(|sc| {
        let hs: Vec<_> = (0..4)
            .map(|k| {
                let (names, lmp, base) = (&names, &lmp, scratch.path());
                sc.spawn(move || {
                    names
                        .iter()
                        .skip(k)
                        .step_by(4)
                        .map(|n| {
                            let d = base.join(format!("{n}.d"));
                            std::fs::create_dir_all(&d).expect("dir");
                            for e in std::fs::read_dir(root().join("tests/decks/bad"))
                                .expect("dir")
                                .flatten()
                            {
                                std::fs::copy(e.path(), d.join(e.file_name())).expect("copy");
                            }
                            let (rc, m) = lmp_says(lmp, &d, n);
                            (n.to_string(), rc, m)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        hs.into_iter()
            .flat_map(|h| h.join().expect("thread"))
            .collect()
    });
    let mut failures = Vec::new();
    for (n, rc, m) in results {
        let g = &goldens[&n];
        if rc != g.exit || m != g.lmp {
            failures.push(format!(
                "{n}: lmp exit {rc} '{m}', recorded exit {} '{}'",
                g.exit, g.lmp
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "run scripts/make-bad-reference:\n{}",
        failures.join("\n")
    );
}

#[test]
fn error_in_included_file_names_that_file() {
    let dir = std::env::temp_dir().join(format!("dmp-bad-include-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let inc = dir.join("inner.inc");
    std::fs::write(&inc, "print ok\nprint ${undefined_here}\n").expect("write");
    let mut it = Interpreter::new(dmp::engine::new_engine(), Output::silent());
    let e = it
        .run_string("main", &format!("print a\ninclude {}\n", inc.display()))
        .unwrap_err();
    assert!(e.file.ends_with("inner.inc"), "{e}");
    assert_eq!(e.line, 2);
    assert!(e.message().contains("undefined_here"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shell_allowed_with_flag() {
    let mut it = Interpreter::new(dmp::engine::new_engine(), Output::silent());
    it.set_allow_shell(true);
    it.run_string("s", "shell putenv DMP_SHELL_TEST=yes\nvariable g getenv DMP_SHELL_TEST\nif \"${g} == yes\" then \"print ok\" else \"quit 3\"\n")
        .expect("shell with --allow-shell");
    assert_eq!(it.quit_status(), None);
}

#[test]
fn jump_self_from_stream_is_refused() {
    let mut it = Interpreter::new(dmp::engine::new_engine(), Output::silent());
    let e = it
        .run_reader(
            "-",
            std::io::Cursor::new(b"label a\njump SELF a\n".to_vec()),
        )
        .unwrap_err();
    assert_eq!(e.line, 2);
    assert!(e.message().contains("jump SELF"));
}
