//! The reference LAMMPS binary: finding it, asking it (`lmp -h`) which packages and styles it
//! was built with, and a static scan of a deck for the styles it needs, so that `dmp compare`
//! can refuse with a plain explanation instead of a LAMMPS error halfway through.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The pinned reference version (scripts/install-lammps).
pub const PINNED_VERSION: &str = "22 Jul 2025 - Update 4";

/// Finds `lmp`: `explicit` (--lmp), `$DMP_LMP`, `<repo-or-cwd>/.lammps/bin/lmp`, then `PATH`.
pub fn find_lmp(explicit: Option<&str>) -> Result<PathBuf, String> {
    if let Some(p) = explicit {
        let p = PathBuf::from(p);
        return if p.is_file() {
            Ok(p)
        } else {
            Err(format!("--lmp {}: no such file", p.display()))
        };
    }
    if let Ok(p) = std::env::var("DMP_LMP") {
        if !p.is_empty() {
            let p = PathBuf::from(p);
            return if p.is_file() {
                Ok(p)
            } else {
                Err(format!("$DMP_LMP={}: no such file", p.display()))
            };
        }
    }
    let mut roots = Vec::new();
    if let Ok(cwd) = std::env::current_dir() {
        roots.extend(cwd.ancestors().map(Path::to_path_buf));
    }
    if let Ok(exe) = std::env::current_exe() {
        roots.extend(exe.ancestors().skip(1).map(Path::to_path_buf));
    }
    roots.push(PathBuf::from(env!("CARGO_MANIFEST_DIR")));
    for r in roots {
        let c = r.join(".lammps/bin/lmp");
        if c.is_file() {
            return Ok(c);
        }
    }
    if let Some(path) = std::env::var_os("PATH") {
        for d in std::env::split_paths(&path) {
            let c = d.join("lmp");
            if c.is_file() {
                return Ok(c);
            }
        }
    }
    Err("no LAMMPS binary found (tried --lmp, $DMP_LMP, .lammps/bin/lmp, PATH).\n\
         Install the pinned reference with scripts/install-lammps (creates .lammps/ with LAMMPS 22 Jul 2025)."
        .into())
}

/// `mpirun` for a given `lmp`: the one beside it (the venv's), else `mpirun` on PATH.
pub fn mpirun_for(lmp: &Path) -> PathBuf {
    let beside = lmp.parent().map(|d| d.join("mpirun"));
    match beside {
        Some(b) if b.is_file() => b,
        _ => PathBuf::from("mpirun"),
    }
}

/// What `lmp -h` says the binary contains.
#[derive(Debug, Clone, Default)]
pub struct Capabilities {
    /// The banner line (`Large-scale Atomic/Molecular Massively Parallel Simulator - 22 Jul 2025 - Update 4`).
    pub banner: String,
    pub packages: BTreeSet<String>,
    /// Style kind (`atom`, `pair`, `bond`, `fix`, `compute`, `dump`, `region`, `command`, …) → names.
    pub styles: BTreeMap<String, BTreeSet<String>>,
}

impl Capabilities {
    /// The version part of the banner (`22 Jul 2025 - Update 4`).
    pub fn version(&self) -> &str {
        self.banner
            .split_once(" - ")
            .map(|(_, v)| v)
            .unwrap_or(&self.banner)
    }

    pub fn has(&self, kind: &str, name: &str) -> bool {
        self.styles.get(kind).is_some_and(|s| s.contains(name))
    }
}

/// Parses `lmp -h` output.
pub fn parse_help(text: &str) -> Capabilities {
    let mut caps = Capabilities::default();
    let mut section: Option<String> = None;
    let mut in_packages = false;
    for line in text.lines() {
        let t = line.trim();
        if caps.banner.is_empty() && t.starts_with("Large-scale Atomic/Molecular") {
            caps.banner = t.to_string();
        }
        if t == "Installed packages:" {
            in_packages = true;
            section = None;
            continue;
        }
        if let Some(rest) = t.strip_prefix("* ") {
            in_packages = false;
            let kind = rest.trim_end_matches(':').trim().to_ascii_lowercase();
            let kind = kind
                .trim_end_matches(" styles")
                .trim_end_matches(" style")
                .to_string();
            section = Some(kind);
            continue;
        }
        if in_packages {
            if t.starts_with("List of") {
                in_packages = false;
            } else {
                caps.packages
                    .extend(t.split_whitespace().map(str::to_string));
            }
            continue;
        }
        if let Some(s) = &section {
            if t.starts_with("Large-scale") || t.starts_with("List of") {
                section = None;
                continue;
            }
            caps.styles
                .entry(s.clone())
                .or_default()
                .extend(t.split_whitespace().map(str::to_string));
        }
    }
    caps
}

/// Runs `lmp -h` (with a clean environment for OpenMP) and parses it.
pub fn query(lmp: &Path) -> Result<Capabilities, String> {
    let out = Command::new(lmp)
        .arg("-h")
        .env("OMP_NUM_THREADS", "1")
        .output()
        .map_err(|e| format!("cannot run {} -h: {e}", lmp.display()))?;
    let text = String::from_utf8_lossy(&out.stdout);
    let caps = parse_help(&text);
    if caps.styles.is_empty() {
        return Err(format!(
            "{} -h did not list any styles (exit {}); is it a LAMMPS binary?\n{}",
            lmp.display(),
            out.status.code().unwrap_or(-1),
            tail_lines(
                &format!("{text}{}", String::from_utf8_lossy(&out.stderr)),
                10
            )
        ));
    }
    Ok(caps)
}

/// The last `n` lines of a text.
pub fn tail_lines(text: &str, n: usize) -> String {
    let v: Vec<&str> = text.lines().collect();
    v[v.len().saturating_sub(n)..].join("\n")
}

/// Commands LAMMPS's input parser runs itself (not listed by `-h` under "Command styles").
const BUILTIN_COMMANDS: &[&str] = &[
    "clear",
    "echo",
    "if",
    "include",
    "jump",
    "label",
    "log",
    "next",
    "partition",
    "print",
    "python",
    "quit",
    "shell",
    "variable",
    "angle_coeff",
    "angle_style",
    "atom_modify",
    "atom_style",
    "bond_coeff",
    "bond_style",
    "bond_write",
    "boundary",
    "comm_modify",
    "comm_style",
    "compute",
    "compute_modify",
    "dielectric",
    "dihedral_coeff",
    "dihedral_style",
    "dimension",
    "dump",
    "dump_modify",
    "fix",
    "fix_modify",
    "group",
    "improper_coeff",
    "improper_style",
    "kspace_modify",
    "kspace_style",
    "labelmap",
    "lattice",
    "mass",
    "min_modify",
    "min_style",
    "molecule",
    "neigh_modify",
    "neighbor",
    "newton",
    "package",
    "pair_coeff",
    "pair_modify",
    "pair_style",
    "pair_write",
    "processors",
    "region",
    "reset_timestep",
    "restart",
    "run_style",
    "special_bonds",
    "suffix",
    "thermo",
    "thermo_modify",
    "thermo_style",
    "timestep",
    "timer",
    "uncompute",
    "undump",
    "unfix",
    "units",
];

/// Styles outside the core that SPH/LSM decks use, with the package providing them, to name the
/// package in explanations (and to recognise sub-style names among hybrid arguments).
const STYLE_PACKAGES: &[(&str, &str, &str)] = &[
    ("atom", "sph", "SPH"),
    ("pair", "sph/taitwater", "SPH"),
    ("pair", "sph/taitwater/morris", "SPH"),
    ("pair", "sph/rhosum", "SPH"),
    ("pair", "sph/heatconduction", "SPH"),
    ("pair", "sph/idealgas", "SPH"),
    ("pair", "sph/lj", "SPH"),
    ("fix", "sph", "SPH"),
    ("fix", "sph/stationary", "SPH"),
    ("compute", "sph/rho/atom", "SPH"),
    ("compute", "sph/e/atom", "SPH"),
    ("compute", "sph/t/atom", "SPH"),
    ("atom", "bond", "MOLECULE"),
    ("atom", "angle", "MOLECULE"),
    ("atom", "molecular", "MOLECULE"),
    ("atom", "full", "MOLECULE"),
    ("bond", "harmonic", "MOLECULE"),
    ("bond", "fene", "MOLECULE"),
    ("bond", "morse", "MOLECULE"),
    ("command", "create_bonds", "MOLECULE"),
    ("fix", "bond/break", "MC"),
    ("fix", "bond/create", "MC"),
    ("fix", "bond/swap", "MC"),
    ("fix", "rigid", "RIGID"),
    ("fix", "rigid/small", "RIGID"),
    ("fix", "rigid/nve", "RIGID"),
    ("fix", "rigid/nvt", "RIGID"),
    ("fix", "rigid/nve/small", "RIGID"),
    ("fix", "rigid/meso", "DPD-SMOOTH"),
    ("fix", "dt/reset", "EXTRA-FIX"),
    ("pair", "soft", "core"),
];

/// Which package provides a style, when known.
pub fn package_of(kind: &str, name: &str) -> Option<&'static str> {
    STYLE_PACKAGES
        .iter()
        .find(|(k, n, _)| *k == kind && *n == name)
        .map(|(_, _, p)| *p)
}

/// One style the deck needs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Need {
    pub kind: &'static str,
    pub name: String,
    pub file: String,
    pub line: usize,
}

fn split_words(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quote: Option<char> = None;
    for c in line.chars() {
        match quote {
            Some(q) => {
                if c == q {
                    quote = None;
                    out.push(std::mem::take(&mut cur));
                } else {
                    cur.push(c);
                }
            }
            None => {
                if c == '#' {
                    break;
                } else if c == '"' || c == '\'' {
                    quote = Some(c);
                    // mark quoted words so they are not taken for style names
                    cur.push('\u{1}');
                } else if c.is_whitespace() {
                    if !cur.is_empty() {
                        out.push(std::mem::take(&mut cur));
                    }
                } else {
                    cur.push(c);
                }
            }
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

fn is_plain_word(w: &str) -> bool {
    !w.is_empty()
        && !w.contains('$')
        && !w.contains('\u{1}')
        && w.parse::<f64>().is_err()
        && !w.contains('*')
        && w.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
}

/// Statically lists the styles a deck asks for (command words; styles of atom_style, pair_style,
/// bond_style, angle_style, fix, compute, dump, region, run_style; hybrid sub-styles), following
/// `include` files whose names are literal. Lines built from `$` substitutions are skipped.
pub fn scan_deck(text: &str, file: &str, dir: &Path) -> Vec<Need> {
    let mut needs = Vec::new();
    let mut seen_includes = BTreeSet::new();
    scan_into(text, file, dir, &mut needs, &mut seen_includes, 0);
    needs
}

fn scan_into(
    text: &str,
    file: &str,
    dir: &Path,
    needs: &mut Vec<Need>,
    seen: &mut BTreeSet<PathBuf>,
    depth: usize,
) {
    let mut logical = String::new();
    let mut first_line = 0;
    for (i, raw) in text.lines().enumerate() {
        if logical.is_empty() {
            first_line = i + 1;
        }
        let t = raw.trim_end();
        if let Some(s) = t.strip_suffix('&') {
            logical.push_str(s);
            logical.push(' ');
            continue;
        }
        logical.push_str(t);
        let w = split_words(&logical);
        logical.clear();
        let Some(cmd) = w.first() else { continue };
        let line = first_line;
        let mut push = |kind: &'static str, name: &str| {
            if is_plain_word(name) {
                needs.push(Need {
                    kind,
                    name: name.to_string(),
                    file: file.to_string(),
                    line,
                });
            }
        };
        if !is_plain_word(cmd) {
            continue;
        }
        push("command", cmd);
        let hybrid_kind =
            |k: &'static str, needs_push: &mut dyn FnMut(&'static str, &str), args: &[String]| {
                if let Some(st) = args.first() {
                    needs_push(k, st);
                    if st.starts_with("hybrid") {
                        for a in &args[1..] {
                            if package_of(k, a).is_some() {
                                needs_push(k, a);
                            }
                        }
                    }
                }
            };
        match cmd.as_str() {
            "atom_style" => hybrid_kind("atom", &mut push, &w[1..]),
            "pair_style" => hybrid_kind("pair", &mut push, &w[1..]),
            "bond_style" => hybrid_kind("bond", &mut push, &w[1..]),
            "angle_style" => hybrid_kind("angle", &mut push, &w[1..]),
            "fix" if w.len() > 3 => push("fix", &w[3]),
            "compute" if w.len() > 3 => push("compute", &w[3]),
            "dump" if w.len() > 3 => push("dump", &w[3]),
            "region" if w.len() > 2 => push("region", &w[2]),
            "run_style" if w.len() > 1 => push("integrate", &w[1]),
            "include"
                if w.len() > 1 && depth < 8 && !w[1].contains('$') && !w[1].contains('\u{1}') =>
            {
                let p = dir.join(&w[1]);
                if seen.insert(p.clone()) {
                    if let Ok(t) = std::fs::read_to_string(&p) {
                        scan_into(&t, &p.display().to_string(), dir, needs, seen, depth + 1);
                    }
                }
            }
            _ => {}
        }
    }
}

/// The needs this binary lacks, explained; empty when it can run the deck.
pub fn missing(caps: &Capabilities, needs: &[Need]) -> Vec<String> {
    let mut out = Vec::new();
    let mut reported = BTreeSet::new();
    for n in needs {
        let ok = match n.kind {
            "command" => {
                BUILTIN_COMMANDS.contains(&n.name.as_str())
                    || !caps.styles.contains_key("command")
                    || caps.has("command", &n.name)
            }
            k => !caps.styles.contains_key(k) || caps.has(k, &n.name),
        };
        if ok || !reported.insert((n.kind, n.name.clone())) {
            continue;
        }
        let pkg = package_of(n.kind, &n.name)
            .filter(|p| *p != "core")
            .map(|p| {
                if caps.packages.contains(p) {
                    format!(" (package {p})")
                } else {
                    format!(" (package {p}, not installed in this binary)")
                }
            })
            .unwrap_or_default();
        let what = if n.kind == "command" {
            "command".to_string()
        } else {
            format!("{} style", n.kind)
        };
        out.push(format!("{}:{}: {what} '{}'{pkg}", n.file, n.line, n.name));
    }
    out
}

/// The full refusal text for a binary that lacks what a deck needs.
pub fn explain_missing(lmp: &Path, caps: &Capabilities, lacks: &[String]) -> String {
    let mut s = format!(
        "the LAMMPS binary {} ({}) cannot run this deck; it lacks:\n",
        lmp.display(),
        if caps.banner.is_empty() {
            "unknown version"
        } else {
            caps.version()
        }
    );
    for l in lacks {
        s.push_str(&format!("  {l}\n"));
    }
    if !caps.packages.contains("SPH") {
        s.push_str(
            "This binary has no SPH package. Debian's `lammps` package (apt install lammps: /usr/bin/lmp, \
             LAMMPS 29 Sep 2021 packaged in 2022) is built without it; it can run the input-language and \
             bond-only decks, not SPH ones.\n",
        );
    }
    let absent: Vec<&str> = ["MOLECULE", "MC", "RIGID"]
        .into_iter()
        .filter(|p| !caps.packages.contains(*p))
        .collect();
    if !absent.is_empty() {
        s.push_str(&format!(
            "It also lacks the package(s) {} that DMP decks use.\n",
            absent.join(", ")
        ));
    }
    s.push_str(&format!(
        "Install the pinned reference (LAMMPS {PINNED_VERSION}, PyPI lammps[mpi]==2025.7.22.4.0) with scripts/install-lammps,\n\
         which puts it in .lammps/bin/lmp where dmp finds it, or point --lmp / $DMP_LMP at a binary that has these styles."
    ));
    s
}
