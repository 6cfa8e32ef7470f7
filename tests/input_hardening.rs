//! Bounded stress tests of the input layer: decks that used to panic, overflow the stack,
//! allocate without bound, take seconds, or echo a foreign file's content. Each deck is
//! built in a temporary folder and run by the `dmp` binary under a time limit, so a crash
//! (a signal, a panic's exit status) or a hang fails the test instead of the test process.

use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

struct Run {
    /// Exit status (None: killed by a signal).
    code: Option<i32>,
    out: String,
    secs: f64,
}

/// Run `deck` (written to `name` in `dir`) with a time limit; panics on a timeout.
fn run_deck(dir: &Path, name: &str, deck: &str, limit: Duration) -> Run {
    run_deck_with(dir, name, deck, limit, None)
}

/// `run_deck` with the address space of dmp limited to `as_bytes` (`ulimit -v`).
fn run_deck_with(
    dir: &Path,
    name: &str,
    deck: &str,
    limit: Duration,
    as_bytes: Option<u64>,
) -> Run {
    use std::os::unix::process::CommandExt;
    std::fs::write(dir.join(name), deck).expect("write deck");
    let t0 = Instant::now();
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_dmp"));
    cmd.args(["-in", name, "-log", "none"])
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    if let Some(b) = as_bytes {
        // SAFETY: setrlimit is async-signal-safe; the closure touches nothing else
        unsafe {
            cmd.pre_exec(move || {
                let r = libc::rlimit {
                    rlim_cur: b as libc::rlim_t,
                    rlim_max: b as libc::rlim_t,
                };
                if libc::setrlimit(libc::RLIMIT_AS, &r) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
    }
    let mut child = cmd.spawn().expect("spawn dmp");
    // drain both pipes on threads so that a chatty deck cannot block on a full pipe
    let mut so = child.stdout.take().expect("stdout");
    let mut se = child.stderr.take().expect("stderr");
    let ho = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = so.read_to_end(&mut s);
        s
    });
    let he = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = se.read_to_end(&mut s);
        s
    });
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        if t0.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{name}: still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let secs = t0.elapsed().as_secs_f64();
    let mut out = String::from_utf8_lossy(&ho.join().unwrap_or_default()).into_owned();
    out.push_str(&String::from_utf8_lossy(&he.join().unwrap_or_default()));
    Run {
        code: status.code(),
        out,
        secs,
    }
}

fn scratch(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("dmp-hardening-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

const LIMIT: Duration = Duration::from_secs(60);

/// A deck that must run to the end: exit 0, and the printed lines.
fn ok_lines(dir: &Path, name: &str, deck: &str) -> Vec<String> {
    let r = run_deck(dir, name, deck, LIMIT);
    assert_eq!(r.code, Some(0), "{name} failed:\n{}", tail(&r.out));
    r.out.lines().map(String::from).collect()
}

/// A deck that must stop with an error (exit 1, not a signal or a panic) naming `want`.
fn err_text(dir: &Path, name: &str, deck: &str, want: &str) -> String {
    let r = run_deck(dir, name, deck, LIMIT);
    assert_eq!(
        r.code,
        Some(1),
        "{name}: exit {:?}\n{}",
        r.code,
        tail(&r.out)
    );
    assert!(
        !r.out.contains("panicked"),
        "{name} panicked:\n{}",
        tail(&r.out)
    );
    assert!(
        r.out.contains(want),
        "{name}: no '{want}' in\n{}",
        tail(&r.out)
    );
    r.out
}

fn tail(s: &str) -> String {
    let n = s.len();
    let mut k = n.saturating_sub(2000);
    while !s.is_char_boundary(k) {
        k += 1;
    }
    s[k..].to_string()
}

#[test]
fn formats_never_panic_and_truncate_as_lmp() {
    let d = scratch("fmt");
    // lmp formats an immediate into 256 bytes: 255 characters of "1.000…"
    for conv in ["f", "e"] {
        let lines = ok_lines(&d, "f.in", &format!("print \"$(1:%.70000{conv})\"\n"));
        let l = lines
            .iter()
            .find(|l| l.starts_with("1.0000"))
            .expect("the printed value");
        assert_eq!(l.len(), 255, "%.70000{conv}");
        assert!(l[2..].bytes().all(|c| c == b'0'));
    }
    let lines = ok_lines(&d, "g.in", "print \"$(1/3:%.70000g)\"\n");
    assert!(lines.iter().any(|l| l.starts_with("0.3333333333333333148")));
    // a format-style value lives in 64 bytes there
    let lines = ok_lines(
        &d,
        "v.in",
        "variable x equal 1\nvariable f format x %.70000f\nprint \"[${f}]\"\n",
    );
    let l = lines.iter().find(|l| l.starts_with('[')).expect("value");
    assert_eq!(l.len(), 63 + 2);
    // widths C cannot print are an error, at once and without allocating them
    let out = err_text(
        &d,
        "w.in",
        "print \"$(1:%099999999999999999999.2f)\"\n",
        "field width",
    );
    assert!(out.contains("w.in"), "{out}");
}

#[test]
fn deep_formulas_evaluate_or_fail_cleanly() {
    let d = scratch("deep");
    let n = 5000;
    let nested = format!("{}1{}", "(".repeat(n), ")".repeat(n));
    let right = format!("{}1{}", "1+(".repeat(n), ")".repeat(n));
    let sum = vec!["1"; 100_000].join("+");
    let unary = format!("{}1", "-".repeat(100_000));
    let deck = format!(
        "print \"A $({nested})\"\nprint \"B $({right})\"\nprint \"C $({sum})\"\n\
         print \"D $({unary})\"\nvariable s equal {sum}\nprint \"E ${{s}}\"\n"
    );
    let lines = ok_lines(&d, "deep.in", &deck);
    for (tag, want) in [
        ("A", "1"),
        ("B", "5001"),
        ("C", "100000"),
        ("D", "1"),
        ("E", "100000"),
    ] {
        let got = lines.iter().find(|l| l.starts_with(&format!("{tag} ")));
        assert_eq!(got.map(|l| &l[2..]), Some(want), "{tag}");
    }
    // nesting beyond any use is refused, not a crash (lmp overflows its stack there)
    let k = 100_000;
    err_text(
        &d,
        "toodeep.in",
        &format!("print \"$({}1{})\"\n", "(".repeat(k), ")".repeat(k)),
        "nested too deeply",
    );
}

#[test]
fn lmp_checks() {
    let d = scratch("checks");
    // ramp() between runs is its first argument (lmp 22 Jul 2025)
    let lines = ok_lines(
        &d,
        "ramp.in",
        "variable a equal ramp(0,10)\nprint \"r ${a} $(ramp(3,10))\"\n",
    );
    assert!(lines.iter().any(|l| l == "r 0 3"), "{lines:?}");
    err_text(
        &d,
        "vec.in",
        "variable a vector [\n",
        "Vector variable formula lacks opening or closing brace",
    );
    // a continuation `&` on the last line joins nothing: it stays a word
    err_text(&d, "amp.in", "print \"a\" &\n", "Unknown print keyword: &");
    for lit in ["1e400", "1e-400", "1e-310"] {
        err_text(
            &d,
            "big.in",
            &format!("print \"$({lit}*0)\"\n"),
            "out of range",
        );
    }
    err_text(
        &d,
        "vbig.in",
        "variable a vector [1,1e400]\n",
        "out of range",
    );
}

#[test]
fn long_words_and_loops_are_fast() {
    let d = scratch("slow");
    let word = "x".repeat(10 << 20);
    let r = run_deck(&d, "word.in", &format!("{word}\n"), LIMIT);
    assert_eq!(r.code, Some(1));
    assert!(r.out.contains("unknown command 'xxxx"), "{}", tail(&r.out));
    assert!(
        r.out.len() < 10_000,
        "the error echoes {} bytes",
        r.out.len()
    );
    assert!(r.secs < 10.0, "{} s to report a long unknown word", r.secs);
    // a label/next/jump loop: 10^5 prints well under a second's work each 10^4
    let n = 100_000;
    let deck = format!(
        "variable i loop {n}\nlabel top\nprint \"$i\"\nnext i\njump SELF top\nprint done\n"
    );
    let r = run_deck(&d, "loop.in", &deck, LIMIT);
    assert_eq!(r.code, Some(0), "{}", tail(&r.out));
    assert!(r.out.contains(&format!("\n{n}\n")) && r.out.contains("\ndone\n"));
    assert!(r.secs < 20.0, "{} s for {n} loop iterations", r.secs);
}

#[test]
fn include_of_a_foreign_file_shows_no_content() {
    let d = scratch("include");
    std::fs::write(
        d.join("secret.txt"),
        "root:x:0:0:s3cret-token:/root\nmore s3cret\n",
    )
    .expect("secret");
    let out = err_text(
        &d,
        "inc.in",
        "print start\ninclude secret.txt\n",
        "secret.txt line 1",
    );
    assert!(!out.contains("s3cret"), "{out}");
    // a real included deck still shows its line once one of its commands has run
    std::fs::write(d.join("part.in"), "print one\nprnt two\n").expect("part");
    let out = err_text(&d, "inc2.in", "include part.in\n", "unknown command 'prnt'");
    assert!(out.contains("prnt two"), "{out}");
}

/// A ghost cutoff 65 times a tiny periodic box (fuzz campaign seed 2312 case 1605: `lattice
/// sc 1000000.0` in lj units makes a 0.02 box for `pair_style soft 1.0`) asks for 18 million
/// periodic images of 8 atoms: under an address-space limit that cannot hold them, an error
/// naming the ghosts and the limit, not an abort in an allocation (the guard subtracts what
/// the process maps already from `ulimit -v`).
#[test]
fn ghosts_beyond_the_address_space_are_an_error() {
    let dir = scratch("ghost-limit");
    let deck = "lattice sc 1000000.0\nregion box block 0 2 0 2 0 2\ncreate_box 1 box\n\
                create_atoms 1 box\nmass 1 1.0\npair_style soft 1.0\npair_coeff * * 1.0\n\
                run 0\n";
    let r = run_deck_with(&dir, "ghosts.in", deck, LIMIT, Some(2 << 30));
    assert_eq!(r.code, Some(1), "exit {:?}\n{}", r.code, tail(&r.out));
    assert!(!r.out.contains("panicked") && !r.out.contains("memory allocation of"));
    assert!(
        r.out.contains("ghost atoms") && r.out.contains("exceeds the available memory"),
        "{}",
        tail(&r.out)
    );
}
