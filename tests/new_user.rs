//! What a new user meets (issue 16), the parts no other suite holds:
//! - every `dmp …` example in the README's code blocks names a subcommand that exists and
//!   options that its help lists (the README's examples work as written once dmp is on PATH);
//! - a plain deck run from a folder leaves there only names the repository's .gitignore
//!   ignores (outputs of a run from the repository root stay out of the checkout);
//! - `dmp study` writes into its output folder and nowhere else.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn dmp_in(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn temp(label: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dmp-new-user-{label}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn help(path: &[&str]) -> String {
    let mut args: Vec<&str> = path.to_vec();
    args.push("--help");
    let o = dmp_in(&root(), &args);
    assert!(o.status.success(), "dmp {args:?} fails");
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn readme_examples_name_real_subcommands_and_options() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let subs = [
        "run",
        "check",
        "styles",
        "compare",
        "upgrade",
        "analyze",
        "study",
        "restart2data",
        "help",
    ];
    let mut fenced = false;
    let mut n = 0;
    for line in readme.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        let l = line.trim();
        if !fenced || !l.starts_with("dmp ") {
            continue;
        }
        // the comment after the command (two spaces and #)
        let cmd = l.split("  #").next().unwrap();
        let words: Vec<&str> = cmd.split_whitespace().collect();
        let path: Vec<&str> = match words.get(1).copied() {
            Some(s) if subs.contains(&s) => {
                let mut p = vec![s];
                if s == "analyze" {
                    // `release|shear|fit|midplane`: each alternative
                    for a in words.get(2).unwrap_or(&"").split('|') {
                        if !a.is_empty() && !a.starts_with('-') && a != "..." {
                            help(&["analyze", a]);
                        }
                    }
                }
                p.truncate(1);
                p
            }
            Some(w) if w.starts_with('-') || w == "<" => vec![],
            other => panic!("README: `{l}`: {other:?} is no subcommand of dmp"),
        };
        let text = help(&path);
        for w in &words[1..] {
            let opt = w
                .trim_matches(|c| c == '[' || c == ']' || c == '\'' || c == '|')
                .split('=')
                .next()
                .unwrap();
            if opt.len() > 1 && opt.starts_with('-') && !opt.starts_with("-{") {
                let bare = opt.trim_start_matches('-');
                assert!(
                    text.contains(&format!("-{bare}")),
                    "README: `{l}`: dmp {path:?} --help does not list {opt}"
                );
            }
        }
        n += 1;
    }
    assert!(n >= 10, "only {n} dmp examples found in the README");
}

/// The files a plain run leaves in its folder are ignored by the repository's .gitignore
/// (checked with git itself, as a clone would see them).
#[test]
fn a_plain_run_leaves_only_ignored_names() {
    if Command::new("git").arg("--version").output().is_err() {
        eprintln!("skipped: no git");
        return;
    }
    let dir = temp("run");
    std::fs::write(
        dir.join("deck.in"),
        "units lj\natom_style sph\nregion b block 0 4 0 4 0 4\ncreate_box 1 b\n\
         create_atoms 1 random 20 4821 b\nmass 1 1.0\n\
         pair_style zero 1.0\npair_coeff * *\nfix 1 all sph\n\
         thermo 5\nvariable t equal time\ndump 1 all custom 5 dump.out id x y z\n\
         dump 2 all vtk 5 dump.*.vtu id type vx\n\
         fix r all ave/time 5 1 5 v_t file release.txt\nrun 10\nwrite_restart run.restart\n",
    )
    .unwrap();
    let o = dmp_in(&dir, &["-in", "deck.in", "-screen", "none"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "deck.in")
        .collect();
    names.sort();
    for want in ["log.lammps", "dump.out", "release.txt", "run.restart"] {
        assert!(
            names.iter().any(|n| n == want),
            "{want} not written: {names:?}"
        );
    }
    assert!(names.iter().any(|n| n.ends_with(".vtu")), "{names:?}");
    for n in &names {
        let ig = Command::new("git")
            .current_dir(root())
            .args(["check-ignore", "-q", "--no-index", n])
            .status()
            .unwrap();
        assert!(
            ig.success(),
            "{n}, written by a run from the repository root, is not in .gitignore"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `dmp study` run from a folder writes its output folder there and nothing else.
#[test]
fn study_writes_only_into_its_folder() {
    let dir = temp("study");
    let o = dmp_in(&dir, &["study", "--quick", "--no-progress", "--out", "job"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["job"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every repository path the README and docs/ name in backticks exists in a clone, and none
/// points outside it (`../shared/…` is the steering folder, not part of a clone).
#[test]
fn docs_name_only_paths_a_clone_has() {
    let mut docs = vec![root().join("README.md")];
    for e in std::fs::read_dir(root().join("docs")).unwrap().flatten() {
        if e.path().extension().is_some_and(|x| x == "md") {
            docs.push(e.path());
        }
    }
    let tops = [
        "src/",
        "tests/",
        "decks/",
        "scripts/",
        "docs/",
        "reference/",
        "python/",
    ];
    let mut n = 0;
    for d in &docs {
        let text = std::fs::read_to_string(d).unwrap();
        assert!(
            !text.contains("../shared"),
            "{} points outside the clone",
            d.display()
        );
        for (k, quoted) in text.split('`').enumerate() {
            let p = quoted.trim_end_matches(['.', ',', ';', ':', ')']);
            if k % 2 == 0
                || !tops.iter().any(|t| p.starts_with(t))
                || p.contains(char::is_whitespace)
            {
                continue;
            }
            // a pattern names its folder
            let cut = p.find(['*', '{', '<', '|']).unwrap_or(p.len());
            let path = &p[..cut];
            let path = if cut < p.len() {
                &path[..path.rfind('/').map_or(0, |i| i + 1)]
            } else {
                path
            };
            assert!(
                root().join(path).exists(),
                "{}: `{p}` does not exist in the repository",
                d.display()
            );
            n += 1;
        }
    }
    assert!(n > 30, "only {n} paths checked");
}

/// The README's set-up says how dmp gets on PATH, what the tests cost, and that `compare` and
/// `--engine lammps` need the reference LAMMPS installed first, where they are introduced.
#[test]
fn readme_states_setup_and_prerequisites() {
    let r = std::fs::read_to_string(root().join("README.md")).unwrap();
    for want in [
        "cargo install --path .",
        "target/release/dmp",
        "3.3 GB",
        "scripts/test",
    ] {
        assert!(r.contains(want), "README lacks {want:?}");
    }
    for intro in ["dmp compare ", "--engine lammps"] {
        let first = r
            .lines()
            .find(|l| l.contains(intro))
            .unwrap_or_else(|| panic!("README never shows {intro:?}"));
        assert!(
            first.contains("scripts/install-lammps"),
            "README introduces {intro:?} without saying scripts/install-lammps: {first}"
        );
    }
}
