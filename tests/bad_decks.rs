//! Bad decks (tests/decks/bad/*.in): each carries its expected error inline, on the line
//! after the offending one: `#^ text the message must contain`. The interpreter must report
//! that line and message, and never panic; `check_file` must not panic on them either.

use dmp::input::{DeckError, Interpreter};
use dmp::output::Output;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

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
