//! `dmp check`: a static pass over a deck and the files it includes, running nothing. Each
//! finding names file, line and the offending word:
//!
//! - an unknown command, or a style dmp does not have, in the words `dmp run` uses
//!   ([`super::unsupported`]: a LAMMPS style it lacks is said to be one, with no misleading
//!   "did you mean": `fix nvt` is no typo of `nve`);
//! - a wrong number of arguments for the commands and styles of [`ARGC`];
//! - an unknown sub-style of `pair_style hybrid`/`hybrid/overlay` or `bond_style hybrid`, and
//!   a `pair_coeff` naming a sub-style the hybrid does not have;
//! - a variable (`${name}`, `$x`, `v_name`) defined nowhere in the deck, its includes or the
//!   command line, or (in a deck without `jump`, whose order is then the order of the file)
//!   used before its definition;
//! - quoting errors (non-ASCII bytes are replaced as LAMMPS replaces them, not errors).
//!
//! Old USER-SPH names (`fix meso`, `compute meso_rho/atom`, ...) are styles as `dmp run`
//! takes them. A line whose words hold a `$` is not counted (a substitution may give several
//! words).

use super::lexer::{decode_line, split_words, strip_comment, Word};
use super::{names, DeckError, Interpreter, Source};
use crate::api::{CmdError, StyleDoc};
use std::collections::HashSet;

/// (command or `command style`, fewest words after the command, most words or None).
/// For `fix`/`compute`/`dump` the words are `ID group style args…`, for `region` `ID style
/// args…`, for `pair_style`/`bond_style` `style args…`, for `pair_coeff` (keyed by the pair
/// style in force, `pair_coeff STYLE`) `I J args…`, for `bond_coeff STYLE` `N args…`.
pub const ARGC: &[(&str, usize, Option<usize>)] = &[
    ("units", 1, Some(1)),
    ("dimension", 1, Some(1)),
    ("boundary", 3, Some(3)),
    ("atom_style", 1, None),
    ("lattice", 2, None),
    ("create_box", 2, None),
    ("create_atoms", 2, None),
    ("mass", 2, Some(2)),
    ("timestep", 1, Some(1)),
    ("neighbor", 2, Some(2)),
    ("thermo", 1, Some(1)),
    ("thermo_style", 1, None),
    ("run", 1, None),
    ("pair_style", 1, None),
    ("pair_coeff", 2, None),
    ("bond_style", 1, None),
    ("bond_coeff", 1, None),
    ("fix", 3, None),
    ("unfix", 1, Some(1)),
    ("compute", 3, None),
    ("uncompute", 1, Some(1)),
    ("dump", 5, None),
    ("undump", 1, Some(1)),
    ("dump_modify", 2, None),
    ("velocity", 2, None),
    ("group", 2, None),
    ("set", 4, None),
    ("region", 2, None),
    ("read_data", 1, None),
    ("write_data", 1, None),
    ("write_restart", 1, None),
    ("read_restart", 1, None),
    ("reset_timestep", 1, None),
    ("delete_atoms", 2, None),
    ("displace_atoms", 3, None),
    ("include", 1, Some(1)),
    ("label", 1, Some(1)),
    ("jump", 1, Some(2)),
    ("print", 1, None),
    ("quit", 0, Some(1)),
    ("clear", 0, Some(0)),
    // styles
    ("fix sph", 3, Some(3)),
    ("fix sph/stationary", 3, Some(3)),
    ("fix meso", 3, Some(3)),
    ("fix meso/stationary", 3, Some(3)),
    ("fix nve", 3, Some(3)),
    ("fix enforce2d", 3, Some(3)),
    ("fix gravity", 5, None),
    ("fix setforce", 6, None),
    ("fix addforce", 6, None),
    ("fix aveforce", 6, None),
    ("fix viscous", 4, None),
    ("fix spring/self", 4, Some(5)),
    ("fix momentum", 4, None),
    ("fix print", 5, None),
    ("fix ave/time", 7, None),
    ("fix ave/atom", 7, None),
    ("fix store/state", 5, None),
    ("fix move", 4, None),
    ("fix dt/reset", 7, None),
    ("fix bond/break", 6, None),
    ("compute sph/rho/atom", 3, Some(3)),
    ("compute sph/e/atom", 3, Some(3)),
    ("compute sph/t/atom", 3, Some(3)),
    ("compute meso/rho/atom", 3, Some(3)),
    ("compute meso/e/atom", 3, Some(3)),
    ("compute meso/t/atom", 3, Some(3)),
    ("compute meso_rho/atom", 3, Some(3)),
    ("compute meso_e/atom", 3, Some(3)),
    ("compute meso_t/atom", 3, Some(3)),
    ("compute ke", 3, Some(3)),
    ("compute ke/atom", 3, Some(3)),
    ("compute com", 3, Some(3)),
    ("compute reduce", 5, None),
    ("compute reduce/region", 6, None),
    ("compute property/atom", 4, None),
    ("compute count/type", 4, Some(4)),
    ("dump atom", 5, None),
    ("dump custom", 6, None),
    ("dump vtk", 6, None),
    ("region block", 8, None),
    ("region sphere", 6, None),
    ("region cylinder", 8, None),
    ("region cone", 9, None),
    ("region plane", 8, None),
    ("pair_style sph/taitwater", 1, Some(1)),
    ("pair_style sph/taitwater/morris", 1, Some(1)),
    ("pair_style sph/heatconduction", 1, Some(1)),
    ("pair_style sph/lj", 1, Some(1)),
    ("pair_style sph/idealgas", 1, Some(2)),
    ("pair_style sph/rhosum", 2, Some(2)),
    ("pair_style soft", 2, Some(2)),
    ("pair_style zero", 2, Some(4)),
    ("pair_style hybrid", 2, None),
    ("pair_style hybrid/overlay", 2, None),
    ("pair_coeff sph/taitwater", 6, Some(6)),
    ("pair_coeff sph/taitwater/morris", 6, Some(6)),
    ("pair_coeff sph/heatconduction", 4, Some(4)),
    ("pair_coeff sph/idealgas", 4, Some(4)),
    ("pair_coeff sph/lj", 4, Some(4)),
    ("pair_coeff sph/rhosum", 3, Some(3)),
    ("pair_coeff soft", 3, Some(4)),
    ("pair_coeff zero", 2, Some(3)),
    ("bond_coeff harmonic", 3, Some(3)),
];

/// One line of the deck, with where it came from.
struct Line {
    file: String,
    lineno: usize,
    text: String,
    words: Vec<Word>,
}

impl Interpreter {
    /// Static pass for `dmp check`: every finding of the module doc, with file and line.
    /// Runs nothing.
    pub fn check_file(&mut self, path: &str) -> Vec<DeckError> {
        self.check_file_with(path, &[])
    }

    /// `check_file` with the names the command line defines (`-var NAME …`).
    pub fn check_file_with(&mut self, path: &str, cmdline_vars: &[String]) -> Vec<DeckError> {
        let mut errs = Vec::new();
        let mut lines = Vec::new();
        let mut seen = HashSet::new();
        let mut written = HashSet::new();
        read_lines(path, &mut lines, &mut errs, (&mut seen, &mut written));
        let styles = self.engine.styles();
        let mut known: Vec<&str> = names::INPUT_COMMANDS.iter().map(|(n, _)| *n).collect();
        known.push("run");
        let eng = self.engine.command_names();
        known.extend(eng.iter().copied());
        let mut c = Checker {
            styles,
            defined: definitions(&lines),
            has_jump: lines.iter().any(|l| first(l) == Some("jump")),
            seen_defs: cmdline_vars.iter().cloned().collect(),
            pair: vec![],
            pair_hybrid: false,
            bond: vec![],
            bond_hybrid: false,
            opaque: lines
                .iter()
                .any(|l| first(l) == Some("include") && l.w(1).is_some_and(|f| f.contains('$'))),
            errs: vec![],
        };
        c.defined.extend(cmdline_vars.iter().cloned());
        for l in &lines {
            let Some(cmd) = first(l) else { continue };
            if cmd.contains('$') {
                c.variables(l);
                continue;
            }
            if !known.contains(&cmd) {
                c.errs.push(l.err(self.unknown_command(cmd)));
                continue;
            }
            c.line(l);
        }
        errs.extend(c.errs);
        errs
    }
}

fn first(l: &Line) -> Option<&str> {
    l.words.first().map(|w| w.text.as_str())
}

impl Line {
    fn err(&self, e: CmdError) -> DeckError {
        DeckError::from_cmd(e, &self.file, self.lineno, &self.text)
    }
    fn w(&self, k: usize) -> Option<&str> {
        self.words.get(k).map(|w| w.text.as_str())
    }
}

/// The lines of `path` and of the files it includes (once each), in order. `written`: the
/// files the lines so far write (`print … file|append NAME`, `fix … print … file|append
/// NAME`): an include of one that does not exist yet is no error (the run writes it first).
fn read_lines(
    path: &str,
    lines: &mut Vec<Line>,
    errs: &mut Vec<DeckError>,
    (seen, written): (&mut HashSet<String>, &mut HashSet<String>),
) {
    if !seen.insert(path.to_string()) {
        return;
    }
    let mut reader = match Source::open(path) {
        Ok(s) => s.reader,
        Err(e) => {
            let mut d = DeckError::bare(format!("Cannot open input script {path}: {e}"));
            d.file = path.to_string();
            errs.push(d);
            return;
        }
    };
    while let Some(raw) = reader.next_line() {
        let lineno = raw.lineno;
        let mk = |e: CmdError, text: &str| DeckError::from_cmd(e, path, lineno, text);
        // non-ASCII bytes: LAMMPS substitutes them and goes on (lexer::decode_line)
        let (text, cut) = decode_line(raw.bytes);
        let cmd = match cut.as_deref() {
            Some(c) => Ok(c),
            None => strip_comment(&text),
        };
        let words = match cmd.and_then(split_words) {
            Ok(w) => w,
            Err(m) => {
                errs.push(mk(CmdError::new(m), &text));
                continue;
            }
        };
        let include = (words.first().map(|w| w.text.as_str()) == Some("include"))
            .then(|| words.get(1).map(|w| w.text.clone()))
            .flatten();
        let prints = words.first().map(|w| w.text.as_str()) == Some("print")
            || (words.first().map(|w| w.text.as_str()) == Some("fix")
                && words.get(3).map(|w| w.text.as_str()) == Some("print"));
        if prints {
            for k in 1..words.len().saturating_sub(1) {
                if !words[k].quoted && matches!(words[k].text.as_str(), "file" | "append") {
                    written.insert(words[k + 1].text.clone());
                }
            }
        }
        lines.push(Line {
            file: path.to_string(),
            lineno,
            text: text.clone(),
            words,
        });
        if let Some(f) = include.filter(|f| !f.contains('$')) {
            if std::path::Path::new(&f).exists() {
                read_lines(&f, lines, errs, (&mut *seen, &mut *written));
            } else if !written.contains(&f) {
                errs.push(mk(
                    CmdError::at(format!("Cannot open input script {f}"), &f),
                    &text,
                ));
            }
        }
    }
}

/// Every name a `variable` command defines, also inside `if` strings.
fn definitions(lines: &[Line]) -> HashSet<String> {
    let mut d = HashSet::new();
    for l in lines {
        defs_of(&l.words, &mut d, 0);
    }
    d
}

fn defs_of(words: &[Word], d: &mut HashSet<String>, depth: usize) {
    if words.first().map(|w| w.text.as_str()) == Some("variable") {
        if let Some(n) = words.get(1) {
            d.insert(n.text.clone());
        }
    }
    if depth < 4 {
        // the commands of `if "…" then "cmd" "cmd"`, `run N every M "cmd"`, `fix print`
        for w in words.iter().filter(|w| w.quoted) {
            if let Ok(inner) = split_words(&w.text) {
                defs_of(&inner, d, depth + 1);
            }
        }
    }
}

/// The variable names a text refers to, each with whether it is substituted when the line
/// is read (`${name}`, `$x`, a `v_name` inside `$(…)`) or read when evaluated (`v_name`).
fn var_refs_when(text: &str) -> Vec<(String, bool)> {
    // the spans of `$(…)`, balanced parentheses
    let b = text.as_bytes();
    let mut inside = vec![false; b.len()];
    let mut i = 0;
    while i + 1 < b.len() {
        if b[i] == b'$' && b[i + 1] == b'(' {
            let mut depth = 0;
            let mut j = i + 1;
            while j < b.len() {
                match b[j] {
                    b'(' => depth += 1,
                    b')' => {
                        depth -= 1;
                        if depth == 0 {
                            break;
                        }
                    }
                    _ => {}
                }
                j += 1;
            }
            for f in &mut inside[i..j.min(b.len() - 1) + 1] {
                *f = true;
            }
            i = j;
        }
        i += 1;
    }
    var_refs_at(text)
        .into_iter()
        .map(|(r, at, dollar)| (r, dollar || inside[at]))
        .collect()
}

/// The variable names a text refers to: `${name}`, `$x`, `v_name` (also in `$(…)`), each
/// with the byte it starts at and whether it is a `$` substitution.
fn var_refs_at(text: &str) -> Vec<(String, usize, bool)> {
    let b = text.as_bytes();
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'$' && i + 1 < b.len() {
            if b[i + 1] == b'{' {
                if let Some(end) = text[i + 2..].find('}') {
                    out.push((text[i + 2..i + 2 + end].to_string(), i, true));
                    i += 3 + end;
                    continue;
                }
            } else if word(b[i + 1]) {
                out.push(((b[i + 1] as char).to_string(), i, true));
                i += 2;
                continue;
            }
        }
        if b[i] == b'v' && b.get(i + 1) == Some(&b'_') && (i == 0 || !word(b[i - 1])) {
            let s = i + 2;
            let mut e = s;
            while e < b.len() && word(b[e]) {
                e += 1;
            }
            if e > s {
                out.push((text[s..e].to_string(), i, false));
            }
            i = e;
            continue;
        }
        i += 1;
    }
    out
}

struct Checker {
    styles: Vec<StyleDoc>,
    defined: HashSet<String>,
    has_jump: bool,
    /// Names defined so far, in file order.
    seen_defs: HashSet<String>,
    /// The sub-styles of the pair style in force (one for a plain style), and whether it
    /// is a hybrid.
    pair: Vec<String>,
    pair_hybrid: bool,
    bond: Vec<String>,
    bond_hybrid: bool,
    /// The deck includes a file whose name holds a substitution (`include ${name}.inc`):
    /// any name may be defined there, so none is said to be defined nowhere.
    opaque: bool,
    errs: Vec<DeckError>,
}

impl Checker {
    fn of_kind(&self, kind: &str) -> Vec<&'static str> {
        self.styles
            .iter()
            .filter(|s| s.kind == kind)
            .map(|s| s.name)
            .collect()
    }

    /// Undefined variables; then this line's definitions join the ones seen. A `$`
    /// substitution (`${name}`, `$x`, `$(…)`) is made when the line is read, and LAMMPS looks
    /// up the `v_name` of most commands then too (thermo_style custom, fix and compute
    /// inputs), so such a name must be defined before (in a deck without `jump`); a `v_name`
    /// in a variable's formula is read when the formula is evaluated, so it need only be
    /// defined somewhere. In `print` and `fix print` text a bare `v_name` is words, not a
    /// reference. The commands quoted in an `if` define their variables before the ones after
    /// them read them.
    fn variables(&mut self, l: &Line) {
        let is_def = first(l) == Some("variable");
        let printing =
            first(l) == Some("print") || (first(l) == Some("fix") && l.w(3) == Some("print"));
        if first(l) == Some("if") {
            defs_of(&l.words, &mut self.seen_defs, 0);
        }
        let mut done: HashSet<String> = HashSet::new();
        for (k, w) in l.words.iter().enumerate() {
            // the name a variable command defines is no reference; a dump's file name neither
            if (is_def && k == 1) || (first(l) == Some("dump") && k == 5) {
                continue;
            }
            for (r, in_expr) in var_refs_when(&w.text) {
                if printing && !in_expr {
                    continue;
                }
                let now = in_expr || !is_def;
                if !done.insert(r.clone()) {
                    continue;
                }
                if !self.defined.contains(&r) {
                    if self.opaque {
                        continue;
                    }
                    let e = CmdError::at(format!("variable '{r}' is not defined"), r.as_str())
                        .hint("define it with a variable command, or -var on the command line");
                    self.errs.push(l.err(with_near(e, &r, &self.defined)));
                } else if now && !self.has_jump && !self.seen_defs.contains(&r) {
                    let e = CmdError::at(
                        format!("variable '{r}' is used before it is defined"),
                        r.as_str(),
                    );
                    self.errs.push(l.err(e));
                }
            }
        }
        let mut d = HashSet::new();
        defs_of(&l.words, &mut d, 0);
        self.seen_defs.extend(d);
    }

    fn line(&mut self, l: &Line) {
        self.variables(l);
        let Some(cmd) = first(l) else { return };
        let nargs = l.words.len() - 1;
        let dollar = l.words.iter().any(|w| w.text.contains('$'));
        if !dollar {
            if let Some(e) = argc(cmd, cmd, nargs) {
                self.errs.push(l.err(e));
                return;
            }
        }
        let (kind, at) = match cmd {
            "atom_style" | "pair_style" | "bond_style" => (cmd, 1),
            "fix" | "compute" | "dump" => (cmd, 3),
            "region" => (cmd, 2),
            "pair_coeff" => return self.pair_coeff(l, dollar),
            "bond_coeff" => return self.bond_coeff(l, dollar),
            _ => return,
        };
        let Some(style) = l.w(at).filter(|s| !s.contains('$')) else {
            return;
        };
        if !self.style_ok(l, kind, style, at) {
            return;
        }
        if !dollar {
            if let Some(e) = argc(&format!("{cmd} {style}"), cmd, nargs) {
                self.errs.push(l.err(e));
                return;
            }
        }
        match (cmd, style) {
            ("pair_style", "hybrid" | "hybrid/overlay") => {
                self.pair = self.substyles(l, "pair_style", 2);
                self.pair_hybrid = true;
            }
            ("pair_style", s) => {
                self.pair = vec![s.to_string()];
                self.pair_hybrid = false;
            }
            ("bond_style", "hybrid") => {
                self.bond = self.substyles(l, "bond_style", 2);
                self.bond_hybrid = true;
            }
            ("bond_style", s) => {
                self.bond = vec![s.to_string()];
                self.bond_hybrid = false;
            }
            _ => {}
        }
    }

    /// Whether `style` is one of `kind`; a finding when not.
    fn style_ok(&mut self, l: &Line, kind: &str, style: &str, _at: usize) -> bool {
        let of_kind = self.of_kind(kind);
        if of_kind.is_empty() || of_kind.contains(&style) {
            return true;
        }
        // the same message as `dmp run` gives (one function for both)
        let e = super::unsupported::unsupported_style(kind, style, of_kind.iter().copied());
        self.errs.push(l.err(e));
        false
    }

    /// The sub-style words of a hybrid from word `from` on (words that are no number);
    /// each must be a style of the kind.
    fn substyles(&mut self, l: &Line, kind: &str, from: usize) -> Vec<String> {
        let mut subs = Vec::new();
        for w in l.words.iter().skip(from) {
            let t = w.text.as_str();
            if t.contains('$') || t.parse::<f64>().is_ok() || is_keyword(t) {
                continue;
            }
            if t == "hybrid" || t == "hybrid/overlay" {
                let e = CmdError::at(
                    format!("{kind} hybrid cannot have hybrid as a sub-style"),
                    t,
                );
                self.errs.push(l.err(e));
                continue;
            }
            if self.style_ok(l, kind, t, 0) {
                subs.push(t.to_string());
            }
        }
        subs
    }

    fn pair_coeff(&mut self, l: &Line, dollar: bool) {
        let Some(style) = self
            .pair
            .first()
            .cloned()
            .or(self.pair_hybrid.then(String::new))
        else {
            return;
        };
        let nargs = l.words.len() - 1;
        if self.pair_hybrid {
            // pair_coeff I J SUB args…: SUB one of the hybrid's sub-styles
            let Some(sub) = l.w(3).filter(|s| !s.contains('$')) else {
                return;
            };
            if sub == "none" {
                return;
            }
            if !self.pair.iter().any(|s| s == sub) {
                let mut e = CmdError::at(
                    format!("pair_coeff names '{sub}', which is no sub-style of the pair_style hybrid in force ({})", self.pair.join(" ")),
                    sub,
                );
                if let Some(s) = crate::api::suggest(sub, self.pair.iter().map(String::as_str)) {
                    e = e.hint(format!("did you mean '{s}'?"));
                }
                self.errs.push(l.err(e));
                return;
            }
            // a sub-style used more than once takes an index after its name
            let twice = self.pair.iter().filter(|s| *s == sub).count() > 1;
            if !dollar && !twice {
                if let Some(e) = argc(&format!("pair_coeff {sub}"), "pair_coeff", nargs - 1) {
                    self.errs.push(l.err(e));
                }
            }
        } else if !dollar {
            if let Some(e) = argc(&format!("pair_coeff {style}"), "pair_coeff", nargs) {
                self.errs.push(l.err(e));
            }
        }
    }

    fn bond_coeff(&mut self, l: &Line, dollar: bool) {
        let Some(style) = self
            .bond
            .first()
            .cloned()
            .or(self.bond_hybrid.then(String::new))
        else {
            return;
        };
        let nargs = l.words.len() - 1;
        if self.bond_hybrid {
            let Some(sub) = l.w(2).filter(|s| !s.contains('$')) else {
                return;
            };
            if sub != "none" && !self.bond.iter().any(|s| s == sub) {
                let e = CmdError::at(
                    format!("bond_coeff names '{sub}', which is no sub-style of the bond_style hybrid in force ({})", self.bond.join(" ")),
                    sub,
                );
                self.errs.push(l.err(e));
            } else if !dollar && sub != "none" {
                if let Some(e) = argc(&format!("bond_coeff {sub}"), "bond_coeff", nargs - 1) {
                    self.errs.push(l.err(e));
                }
            }
        } else if !dollar {
            if let Some(e) = argc(&format!("bond_coeff {style}"), "bond_coeff", nargs) {
                self.errs.push(l.err(e));
            }
        }
    }
}

/// Hybrid settings keywords that are no sub-style.
fn is_keyword(t: &str) -> bool {
    matches!(
        t,
        "nocoeff" | "full" | "dmp_symmetric" | "special" | "compute_tally" | "lj" | "coul" | "INF"
    )
}

/// A finding for `key` (a table entry) given `n` words after `cmd`; None when within.
fn argc(key: &str, cmd: &str, n: usize) -> Option<CmdError> {
    let (_, lo, hi) = ARGC.iter().find(|e| e.0 == key)?;
    let say = |what: &str, want: String| {
        CmdError::new(format!(
            "Illegal {key} command: {what} ({n} word{} after {cmd}; it takes {want})",
            if n == 1 { "" } else { "s" }
        ))
    };
    if n < *lo {
        let want = match hi {
            Some(h) if h == lo => format!("{lo}"),
            Some(h) => format!("{lo} to {h}"),
            None => format!("at least {lo}"),
        };
        return Some(say("missing argument(s)", want));
    }
    if let Some(h) = hi.filter(|h| n > *h) {
        let want = if h == *lo {
            format!("{lo}")
        } else {
            format!("{lo} to {h}")
        };
        return Some(say("too many arguments", want));
    }
    None
}

/// Add "did you mean" for a name close to a defined one.
fn with_near(e: CmdError, name: &str, defined: &HashSet<String>) -> CmdError {
    let mut names: Vec<&str> = defined.iter().map(String::as_str).collect();
    names.sort();
    match crate::api::suggest(name, names) {
        Some(s) => e.hint(format!("did you mean '{s}'?")),
        None => e,
    }
}

/// The doc of `ARGC`'s style keys must name registered styles (tests/cli_check.rs checks).
pub fn argc_keys() -> impl Iterator<Item = &'static str> {
    ARGC.iter().map(|e| e.0)
}
