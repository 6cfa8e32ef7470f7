//! Deck fuzzing, bounded for CI: the test decks mutated with a fixed seed (numbers made
//! extreme, words swapped between decks, lines deleted, duplicated, swapped, moved or cut,
//! special characters inserted) and run through the dmp binary, each in its own scratch
//! folder under a time and an address-space limit. Asserted for every case: no panic, no
//! abort (signal), no hang past the limit, and every error names file:line (`--> f.in:N`, or
//! `N-M` for a command continued over lines).
//! Decks with jump/label loops are left out (a mutation easily makes an endless loop, which
//! lmp runs forever too), as are the memory-guard decks and `run` lengths are capped, so a case's time is bounded by the
//! deck's size; `scripts/fuzz-campaign` runs the long campaign (loops included, lmp asked
//! about every hang).
//!
//! DMP_DECK_FUZZ_CASES=N changes the number of cases (default 1000, about a minute on 2 cores).

use std::io::Read;
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

const LIMIT: Duration = Duration::from_secs(60);
const MEM_BYTES: u64 = 2 << 30;
const RUN_CAP: u64 = 50;

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        // splitmix64
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[self.below(v.len())]
    }
}

const EXTREME: &[&str] = &[
    "0",
    "-1",
    "1",
    "-0.0",
    "1e-300",
    "1e300",
    "1e400",
    "2147483647",
    "2147483648",
    "9223372036854775807",
    "9223372036854775808",
    "nan",
    "inf",
    "1e10",
    "-1e10",
    "0.5",
    "3",
    "100000000",
    "1e-10",
    "4.9e-324",
    "",
    "*",
    "2*",
    "0*0",
];
const SPECIAL: &[&str] = &[
    "&", "$", "${", "$(", "\"", "'", "\"\"\"", "#", "*", "${x}", "v_", "NULL", "none", "all", "[",
    "]", "%", "{", "}",
];

fn is_num(w: &str) -> bool {
    w.parse::<f64>().is_ok()
}

fn mutate(lines: &[String], pool: &[String], words: &[String], rng: &mut Rng) -> Vec<String> {
    let mut lines = if lines.is_empty() {
        vec![String::new()]
    } else {
        lines.to_vec()
    };
    for _ in 0..1 + rng.below(4) {
        let k = rng.below(lines.len());
        let mut w: Vec<String> = lines[k].split_whitespace().map(String::from).collect();
        match rng.below(9) {
            0 if !w.is_empty() => {
                let nums: Vec<usize> = (0..w.len()).filter(|&j| is_num(&w[j])).collect();
                let j = if nums.is_empty() {
                    rng.below(w.len())
                } else {
                    *rng.pick(&nums)
                };
                w[j] = rng.pick(EXTREME).to_string();
                lines[k] = w.join(" ");
            }
            1 if !w.is_empty() => {
                let j = rng.below(w.len());
                w[j] = rng.pick(words).clone();
                lines[k] = w.join(" ");
            }
            2 if lines.len() > 1 => {
                lines.remove(k);
            }
            3 => {
                let l = lines[k].clone();
                lines.insert(k, l);
            }
            4 => {
                let m = rng.below(lines.len());
                lines.swap(k, m);
            }
            5 => lines.insert(k, rng.pick(pool).clone()),
            6 if !w.is_empty() => {
                let j = rng.below(w.len());
                w.truncate(j);
                lines[k] = w.join(" ");
            }
            7 => {
                let s = &lines[k];
                let cut = (0..=s.len())
                    .filter(|&c| s.is_char_boundary(c))
                    .nth(rng.below(s.chars().count() + 1))
                    .unwrap_or(s.len());
                lines[k] = format!("{}{}{}", &s[..cut], rng.pick(SPECIAL), &s[cut..]);
            }
            _ => {
                let m = rng.below(k + 1);
                let l = lines.remove(k);
                lines.insert(m, l);
            }
        }
    }
    // bounded work: long runs are capped (the campaign script runs them whole)
    for l in lines.iter_mut() {
        let w: Vec<&str> = l.split_whitespace().collect();
        if w.first() == Some(&"run") {
            if let Some(n) = w.get(1).and_then(|s| s.parse::<u64>().ok()) {
                if n > RUN_CAP {
                    let mut v: Vec<String> = w.iter().map(|s| s.to_string()).collect();
                    v[1] = RUN_CAP.to_string();
                    *l = v.join(" ");
                }
            }
        }
    }
    lines
}

fn seed_decks(root: &Path) -> Vec<PathBuf> {
    fn walk(d: &Path, out: &mut Vec<PathBuf>) {
        let Ok(rd) = std::fs::read_dir(d) else { return };
        let mut es: Vec<PathBuf> = rd.flatten().map(|e| e.path()).collect();
        es.sort();
        for p in es {
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|e| e == "in") {
                out.push(p);
            }
        }
    }
    let mut v = Vec::new();
    walk(&root.join("tests/decks"), &mut v);
    // left out too: the bad decks that probe the memory guards at their edge (a mutation of
    // `create_atoms` in a 2^31-long box easily asks lmp and dmp alike to fill it for hours)
    v.retain(|p| {
        let t = std::fs::read_to_string(p).unwrap_or_default();
        let name = p.file_name().unwrap_or_default().to_string_lossy();
        let looping = t.contains("jump") || t.contains("label") || t.contains("shell");
        !(looping || name.contains("memory") || name.contains("overflow"))
    });
    v
}

/// Copy the seed deck's folder (files only) and the per-style data into `dir`.
fn stage(root: &Path, deck: &Path, dir: &Path) {
    let mut srcs = vec![deck.parent().unwrap().to_path_buf()];
    if deck.starts_with(root.join("tests/decks/styles")) {
        srcs.push(root.join("tests/decks/styles/data"));
    }
    for s in srcs {
        for e in std::fs::read_dir(&s).unwrap().flatten() {
            let p = e.path();
            if p.is_file() && p.metadata().map(|m| m.len() < 4 << 20).unwrap_or(false) {
                std::fs::copy(&p, dir.join(e.file_name())).unwrap();
            }
        }
    }
}

#[derive(Debug, PartialEq)]
enum Outcome {
    Ok,
    Error,
    Bad(String),
}

fn run_case(exe: &Path, dir: &Path) -> Outcome {
    let out = std::fs::File::create(dir.join(".out")).unwrap();
    let err = out.try_clone().unwrap();
    let mut cmd = Command::new(exe);
    cmd.args(["-in", "case.in", "-log", "none"])
        .current_dir(dir)
        .env("RAYON_NUM_THREADS", "1")
        .env("DMP_PROGRESS", "off")
        .env_remove("DMP_ALLOW_WRITE_ANYWHERE")
        .stdin(Stdio::null())
        .stdout(out)
        .stderr(err);
    // SAFETY: setrlimit is async-signal-safe and touches only the child
    unsafe {
        cmd.pre_exec(|| {
            let r = libc::rlimit {
                rlim_cur: MEM_BYTES,
                rlim_max: MEM_BYTES,
            };
            libc::setrlimit(libc::RLIMIT_AS, &r);
            let f = libc::rlimit {
                rlim_cur: 256 << 20,
                rlim_max: 256 << 20,
            };
            libc::setrlimit(libc::RLIMIT_FSIZE, &f);
            Ok(())
        });
    }
    let mut child = cmd.spawn().expect("spawn dmp");
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break Some(s);
        }
        if t0.elapsed() > LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let mut text = String::new();
    let _ = std::fs::File::open(dir.join(".out")).and_then(|mut f| f.read_to_string(&mut text));
    let tail: String = text
        .chars()
        .rev()
        .take(3000)
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    let Some(st) = status else {
        return Outcome::Bad(format!("hang: still running after {LIMIT:?}"));
    };
    if text.contains("panicked at") || st.code() == Some(101) {
        return Outcome::Bad(format!("panic: {tail}"));
    }
    if let Some(sig) = st.signal() {
        // SIGXFSZ: the deck wrote more than the size limit (a huge dump), not a defect
        if sig == libc::SIGXFSZ {
            return Outcome::Ok;
        }
        return Outcome::Bad(format!("abort: signal {sig}: {tail}"));
    }
    if st.success() {
        return Outcome::Ok;
    }
    let located = text.lines().any(|l| {
        l.trim_start()
            .strip_prefix("--> ")
            .and_then(|r| r.rsplit_once(':'))
            .is_some_and(|(_, n)| {
                // a line, or a range of lines for a command continued over several
                n.starts_with(|c: char| c.is_ascii_digit())
                    && n.chars().all(|c| c.is_ascii_digit() || c == '-')
            })
    });
    if text.contains("ERROR") && located {
        Outcome::Error
    } else {
        Outcome::Bad(format!("error without file:line: {tail}"))
    }
}

#[test]
fn mutated_decks_never_panic_abort_or_hang() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_dmp"));
    let seeds = seed_decks(&root);
    assert!(seeds.len() > 100, "only {} seed decks", seeds.len());
    let texts: Vec<Vec<String>> = seeds
        .iter()
        .map(|p| {
            std::fs::read_to_string(p)
                .unwrap_or_default()
                .lines()
                .map(String::from)
                .collect()
        })
        .collect();
    let pool: Vec<String> = texts
        .iter()
        .flatten()
        .filter(|l| !l.trim().is_empty())
        .cloned()
        .collect();
    let mut words: Vec<String> = pool
        .iter()
        .flat_map(|l| l.split_whitespace().map(String::from))
        .collect();
    words.sort();
    words.dedup();
    let cases: usize = std::env::var("DMP_DECK_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000);
    let scratch = root.join("target/tmp/deck-fuzz");
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&scratch).unwrap();
    let next = AtomicUsize::new(0);
    let bad = Mutex::new(Vec::new());
    let counts = Mutex::new([0usize; 2]);
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= cases {
                    break;
                }
                let mut rng = Rng(0x5EED_0000 + i as u64);
                let d = rng.below(seeds.len());
                let text = mutate(&texts[d], &pool, &words, &mut rng).join("\n") + "\n";
                let dir = scratch.join(format!("c{i}"));
                std::fs::create_dir_all(&dir).unwrap();
                stage(&root, &seeds[d], &dir);
                std::fs::write(dir.join("case.in"), &text).unwrap();
                match run_case(&exe, &dir) {
                    Outcome::Ok => counts.lock().unwrap()[0] += 1,
                    Outcome::Error => counts.lock().unwrap()[1] += 1,
                    Outcome::Bad(why) => bad.lock().unwrap().push(format!(
                        "case {i} from {}:\n{why}\n--- deck ---\n{text}",
                        seeds[d].display()
                    )),
                }
                let _ = std::fs::remove_dir_all(&dir);
            });
        }
    });
    let bad = bad.into_inner().unwrap();
    let [ok, err] = counts.into_inner().unwrap();
    eprintln!(
        "deck fuzz: {cases} cases: {ok} ran, {err} clean errors, {} bad",
        bad.len()
    );
    assert!(bad.is_empty(), "{}", bad.join("\n=====\n"));
    // the mix must exercise both paths
    assert!(ok > cases / 20 && err > cases / 4, "ok {ok} err {err}");
}
