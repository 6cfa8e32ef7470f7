//! Pre-2020 USER-SPH ("meso") names and their current SPH-package names (spec §0), and the
//! rewrite `dmp upgrade` applies to a deck. LAMMPS 22Jul2025 rejects every old name, so decks
//! written for older versions must be upgraded before the reference binary can run them.
//! The table is public so the native engine can accept the old names as aliases.

use std::ops::Range;

/// Where in a command an old name may appear.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegacyKind {
    /// `atom_style NAME` (also a sub-style of `atom_style hybrid`).
    AtomStyle,
    /// `fix ID group NAME`.
    Fix,
    /// `compute ID group NAME`.
    Compute,
    /// A keyword of `set style ID keyword value …`.
    SetKeyword,
}

/// (kind, old name, current name). Both old spellings (`meso_rho`, `meso/rho`) are listed.
pub const LEGACY_SPH_NAMES: &[(LegacyKind, &str, &str)] = &[
    (LegacyKind::AtomStyle, "meso", "sph"),
    (LegacyKind::Fix, "meso", "sph"),
    (LegacyKind::Fix, "meso/stationary", "sph/stationary"),
    (LegacyKind::Compute, "meso/rho/atom", "sph/rho/atom"),
    (LegacyKind::Compute, "meso_rho/atom", "sph/rho/atom"),
    (LegacyKind::Compute, "meso/e/atom", "sph/e/atom"),
    (LegacyKind::Compute, "meso_e/atom", "sph/e/atom"),
    (LegacyKind::Compute, "meso/t/atom", "sph/t/atom"),
    (LegacyKind::Compute, "meso_t/atom", "sph/t/atom"),
    (LegacyKind::SetKeyword, "meso/rho", "sph/rho"),
    (LegacyKind::SetKeyword, "meso_rho", "sph/rho"),
    (LegacyKind::SetKeyword, "meso/e", "sph/e"),
    (LegacyKind::SetKeyword, "meso_e", "sph/e"),
    (LegacyKind::SetKeyword, "meso/cv", "sph/cv"),
    (LegacyKind::SetKeyword, "meso_cv", "sph/cv"),
];

/// The current name for an old one, if `name` is a legacy name of this kind.
pub fn current_name(kind: LegacyKind, name: &str) -> Option<&'static str> {
    LEGACY_SPH_NAMES
        .iter()
        .find(|(k, old, _)| *k == kind && *old == name)
        .map(|(_, _, new)| *new)
}

/// One rename made by [`upgrade_deck`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rename {
    /// 1-based line number.
    pub line: usize,
    pub old: String,
    pub new: String,
}

/// Result of upgrading a deck: the new text (layout and comments kept) and what changed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Upgraded {
    pub text: String,
    pub renames: Vec<Rename>,
}

/// Splits a physical line into word byte ranges, stopping at a `#` outside quotes and
/// leaving quoted words out (they are arguments, never style names here).
fn words(line: &str) -> Vec<(Range<usize>, bool)> {
    let b = line.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        while i < b.len() && b[i].is_ascii_whitespace() {
            i += 1;
        }
        if i >= b.len() || b[i] == b'#' {
            break;
        }
        let start = i;
        if b[i] == b'"' || b[i] == b'\'' {
            let q = if line[i..].starts_with("\"\"\"") {
                "\"\"\""
            } else {
                &line[i..i + 1]
            };
            let close = line[i + q.len()..]
                .find(q)
                .map(|p| i + q.len() + p + q.len())
                .unwrap_or(b.len());
            out.push((start..close, true));
            i = close;
            continue;
        }
        while i < b.len() && !b[i].is_ascii_whitespace() {
            i += 1;
        }
        out.push((start..i, false));
    }
    out
}

/// Rewrites legacy names in deck text. Lines ending in `&` are joined for the analysis,
/// edits land in place, so comments, spacing and line breaks are preserved.
pub fn upgrade_deck(text: &str) -> Upgraded {
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let mut edits: Vec<(usize, Range<usize>, &'static str)> = Vec::new();
    let mut renames = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        // gather one logical line: (physical line index, word range, quoted)
        let mut ws: Vec<(usize, Range<usize>, bool)> = Vec::new();
        loop {
            let l = lines[i].trim_end_matches(['\n', '\r']);
            let mut lw = words(l);
            let cont = lw
                .last()
                .is_some_and(|(r, q)| !q && l[r.clone()].ends_with('&'));
            if cont {
                let (r, _) = lw.pop().unwrap_or((0..0, false));
                if r.len() > 1 {
                    lw.push((r.start..r.end - 1, false));
                }
            }
            ws.extend(lw.into_iter().map(|(r, q)| (i, r, q)));
            i += 1;
            if !cont || i >= lines.len() {
                break;
            }
        }
        let word = |k: usize| -> Option<&str> {
            ws.get(k)
                .and_then(|(li, r, q)| (!q).then(|| &lines[*li][r.clone()]))
        };
        let Some(cmd) = word(0) else { continue };
        let mut targets: Vec<(usize, LegacyKind)> = Vec::new();
        match cmd {
            "atom_style" => {
                if word(1) == Some("hybrid") {
                    targets.extend((2..ws.len()).map(|k| (k, LegacyKind::AtomStyle)));
                } else {
                    targets.push((1, LegacyKind::AtomStyle));
                }
            }
            "fix" => targets.push((3, LegacyKind::Fix)),
            "compute" => targets.push((3, LegacyKind::Compute)),
            "set" => targets.extend((3..ws.len()).map(|k| (k, LegacyKind::SetKeyword))),
            _ => {}
        }
        for (k, kind) in targets {
            if let Some(new) = word(k).and_then(|w| current_name(kind, w)) {
                let (li, r, _) = &ws[k];
                renames.push(Rename {
                    line: li + 1,
                    old: lines[*li][r.clone()].to_string(),
                    new: new.to_string(),
                });
                edits.push((*li, r.clone(), new));
            }
        }
    }
    let mut out = String::with_capacity(text.len() + 16);
    for (li, l) in lines.iter().enumerate() {
        let mut line_edits: Vec<&(usize, Range<usize>, &str)> =
            edits.iter().filter(|e| e.0 == li).collect();
        line_edits.sort_by_key(|e| e.1.start);
        let mut pos = 0;
        for (_, r, new) in line_edits {
            out.push_str(&l[pos..r.start]);
            out.push_str(new);
            pos = r.end;
        }
        out.push_str(&l[pos..]);
    }
    Upgraded { text: out, renames }
}

/// `dmp upgrade deck.in [-o out.in]`.
pub fn upgrade_main(args: &[String]) -> i32 {
    let mut input: Option<&str> = None;
    let mut output: Option<&str> = None;
    let mut k = 0;
    while k < args.len() {
        match args[k].as_str() {
            "-o" | "--output" => {
                k += 1;
                match args.get(k) {
                    Some(o) => output = Some(o),
                    None => {
                        eprintln!("dmp upgrade: -o needs a file name");
                        return 2;
                    }
                }
            }
            "-h" | "--help" => {
                println!("usage: dmp upgrade deck.in [-o out.in]\n\nRewrites pre-2020 USER-SPH names (atom_style meso, fix meso, fix meso/stationary,\nset ... meso/rho|meso/e|meso/cv, compute meso/rho/atom ...) to the current SPH names,\nkeeping comments and layout. Writes to stdout unless -o is given.");
                return 0;
            }
            a if input.is_none() && !a.starts_with('-') => input = Some(a),
            a => {
                eprintln!("dmp upgrade: unexpected argument '{a}' (usage: dmp upgrade deck.in [-o out.in])");
                return 2;
            }
        }
        k += 1;
    }
    let Some(input) = input else {
        eprintln!("usage: dmp upgrade deck.in [-o out.in]");
        return 2;
    };
    let text = match std::fs::read_to_string(input) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("dmp upgrade: cannot read {input}: {e}");
            return 2;
        }
    };
    let up = upgrade_deck(&text);
    for r in &up.renames {
        eprintln!("{input}:{}: {} -> {}", r.line, r.old, r.new);
    }
    if up.renames.is_empty() {
        eprintln!("{input}: no legacy USER-SPH names found");
    }
    match output {
        Some(o) => {
            if let Err(e) = std::fs::write(o, &up.text) {
                eprintln!("dmp upgrade: cannot write {o}: {e}");
                return 2;
            }
        }
        None => print!("{}", up.text),
    }
    0
}
