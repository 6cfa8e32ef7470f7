//! Files that cannot be written stop the deck with an error naming them (exit 1), and the write
//! sandbox: a deck writes only inside its working folder unless `--allow-write-anywhere` (or
//! DMP_ALLOW_WRITE_ANYWHERE=1) is given. Each case runs the dmp binary in a fresh folder.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const BOX: &str = "units lj\natom_style atomic\nlattice sc 1.0\nregion box block 0 2 0 2 0 2\ncreate_box 1 box\ncreate_atoms 1 box\nmass 1 1.0\npair_style soft 1.0\npair_coeff * * 1.0\nfix 1 all nve\nthermo 1\n";

fn folder(label: &str) -> PathBuf {
    // not under the system temp folder, where every deck may write (output.rs)
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("dmp-write-{label}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("work/sub")).unwrap();
    d.join("work")
}

fn dmp(dir: &Path, deck: &str, args: &[&str], stdout: Stdio, env_allow: bool) -> Output {
    std::fs::write(dir.join("in.deck"), deck).unwrap();
    let mut c = Command::new(env!("CARGO_BIN_EXE_dmp"));
    c.current_dir(dir)
        .args(["-in", "in.deck"])
        .args(args)
        .stdout(stdout)
        .stderr(Stdio::piped())
        .env_remove("DMP_ALLOW_WRITE_ANYWHERE");
    if env_allow {
        c.env("DMP_ALLOW_WRITE_ANYWHERE", "1");
    }
    let child = c.spawn().expect("run dmp");
    child.wait_with_output().expect("wait dmp")
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// Fails with a message containing every `needles` entry.
fn fails_with(o: &Output, needles: &[&str], what: &str) {
    let t = text(o);
    assert_eq!(o.status.code(), Some(1), "{what}: exit status\n{t}");
    for n in needles {
        assert!(t.contains(n), "{what}: no '{n}' in\n{t}");
    }
}

#[test]
fn unwritable_files_stop_the_deck_with_their_name() {
    let full = "/dev/full";
    if !Path::new(full).exists() {
        return;
    }
    let cases: &[(&str, String, &[&str])] = &[
        ("print", "print \"hi\" file /dev/full\n".to_string(), &[]),
        (
            "print-append",
            "print \"hi\" append /dev/full\n".to_string(),
            &[],
        ),
        (
            "log",
            format!("log /dev/full\n{BOX}run 50\n"),
            &["-log", "none"],
        ),
        ("-log", format!("{BOX}run 50\n"), &["-log", full]),
        (
            "dump",
            format!("{BOX}dump 1 all atom 1 /dev/full\nrun 5\n"),
            &["-log", "none"],
        ),
        (
            "fix-print",
            format!("{BOX}fix p all print 1 \"x\" file /dev/full\nrun 5\n"),
            &["-log", "none"],
        ),
        (
            "write_data",
            format!("{BOX}write_data /dev/full\n"),
            &["-log", "none"],
        ),
        (
            "write_restart",
            format!("{BOX}write_restart /dev/full\n"),
            &["-log", "none"],
        ),
    ];
    for (label, deck, args) in cases {
        let dir = folder(label);
        let mut a = args.to_vec();
        a.push("--allow-write-anywhere");
        let o = dmp(&dir, deck, &a, Stdio::piped(), false);
        fails_with(&o, &["ERROR", full], label);
    }
    // the screen itself
    let dir = folder("stdout");
    let f = std::fs::OpenOptions::new().write(true).open(full).unwrap();
    let o = dmp(
        &dir,
        &format!("{BOX}run 5\n"),
        &["-log", "none"],
        Stdio::from(f),
        false,
    );
    fails_with(&o, &["Cannot write to screen (standard output)"], "stdout");
}

#[test]
fn writes_outside_the_working_folder_are_refused_without_the_flag() {
    let cases: &[(&str, String, &[&str], &str)] = &[
        (
            "print",
            "print \"hi\" append ../out.txt\n".into(),
            &[],
            "../out.txt",
        ),
        ("log", "log ../out.log\n".into(), &[], "../out.log"),
        (
            "-log",
            "print hi\n".into(),
            &["-log", "../out.log"],
            "../out.log",
        ),
        (
            "-screen",
            "print hi\n".into(),
            &["-screen", "../out.txt"],
            "../out.txt",
        ),
        (
            "dump",
            format!("{BOX}dump 1 all atom 1 ../d.txt\n"),
            &[],
            "../d.txt",
        ),
        (
            "fix-print",
            format!("{BOX}fix p all print 1 \"x\" file ../p.txt\n"),
            &[],
            "../p.txt",
        ),
        (
            "write_data",
            format!("{BOX}write_data sub/../../w.data\n"),
            &[],
            "sub/../../w.data",
        ),
        (
            "write_restart",
            format!("{BOX}write_restart ../w.restart\n"),
            &[],
            "../w.restart",
        ),
    ];
    for (label, deck, args, path) in cases {
        let dir = folder(&format!("sandbox{label}"));
        let mut a = args.to_vec();
        if !a.contains(&"-log") {
            a.extend(["-log", "none"]);
        }
        let o = dmp(&dir, deck, &a, Stdio::piped(), false);
        fails_with(&o, &[path, "--allow-write-anywhere"], label);
        let parent = dir.parent().unwrap();
        let leaked: Vec<_> = std::fs::read_dir(parent)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n != "work")
            .collect();
        assert!(leaked.is_empty(), "{label}: wrote {leaked:?} outside");
        // the flag or the environment variable allow it
        let o = dmp(
            &dir,
            deck,
            &[a.clone(), vec!["--allow-write-anywhere"]].concat(),
            Stdio::piped(),
            false,
        );
        assert!(o.status.success(), "{label} with the flag:\n{}", text(&o));
        let o = dmp(&dir, deck, &a, Stdio::piped(), true);
        assert!(
            o.status.success(),
            "{label} with DMP_ALLOW_WRITE_ANYWHERE=1:\n{}",
            text(&o)
        );
    }
    // inside: subfolders and the default log are fine; reading outside is unchanged
    let dir = folder("sandbox-inside");
    std::fs::write(
        dir.parent().unwrap().join("vars.in"),
        "variable a equal 3\n",
    )
    .unwrap();
    let o = dmp(
        &dir,
        &format!("include ../vars.in\n{BOX}dump 1 all atom 1 sub/d.txt\nprint \"a=$a\" file sub/p.txt\nrun 2\nwrite_data sub/w.data\n"),
        &[],
        Stdio::piped(),
        false,
    );
    assert!(o.status.success(), "inside:\n{}", text(&o));
    for f in ["log.lammps", "sub/d.txt", "sub/p.txt", "sub/w.data"] {
        assert!(dir.join(f).exists(), "{f} not written");
    }
}
