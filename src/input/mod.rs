//! The LAMMPS input language (owned by the input layer): line reading, substitution,
//! variables, formulas and flow control, executed one line at a time as `lmp` does.
//! Every command that is not part of the input language goes to the `Engine`.

pub mod boundary;
pub mod check;
pub mod commands;
pub mod error;
pub mod expr;
pub mod lexer;
pub mod names;
pub mod run_args;
pub mod subst;
pub mod unsupported;
pub mod variables;

pub use error::DeckError;

use crate::api::{CmdError, EvalEnv};
use crate::input::boundary::Engine;
use crate::output::Output;
use lexer::{split_words, strip_comment, LineReader, Word};
use std::io::BufRead;
use std::path::PathBuf;
use std::rc::Rc;
use std::time::Instant;
use variables::Variables;

/// The first line `lmp` prints; decks are checked against this LAMMPS version.
pub const BANNER: &str = "LAMMPS (22 Jul 2025 - Update 4)";

/// The first word of dmp's banner line (the line before `BANNER`): log readers that meet it
/// know the log is dmp's.
pub const DMP_NAME: &str = "dmp";

/// How a command stops the current input.
#[derive(Debug)]
pub(crate) enum Stop {
    Err(CmdError),
    Quit(i32),
}

impl From<CmdError> for Stop {
    fn from(e: CmdError) -> Self {
        Stop::Err(e)
    }
}
impl From<String> for Stop {
    fn from(e: String) -> Self {
        Stop::Err(CmdError::new(e))
    }
}

pub(crate) type R<T = ()> = Result<T, Stop>;

pub(crate) enum Origin {
    File(PathBuf),
    Text(Rc<str>),
    Stream,
}

pub(crate) struct Source {
    pub name: String,
    pub reader: LineReader,
    pub origin: Origin,
    /// The deck itself (not a file it includes or jumps to): its lines appear in errors.
    pub trusted: bool,
    /// Whether a command of it has run: a file that `include` or `jump` opens is echoed in
    /// errors only from then on, so that an include of a file that is no deck (a key,
    /// `/etc/passwd`) does not print its content.
    pub ran: bool,
    /// Tells a source from the one `jump` puts in its place.
    pub id: u64,
}

fn next_source_id() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

impl Source {
    fn open(path: &str) -> Result<Source, String> {
        let f = std::fs::File::open(path).map_err(|e| e.to_string())?;
        Ok(Source {
            name: path.to_string(),
            reader: LineReader::from_file(f),
            origin: Origin::File(PathBuf::from(path)),
            trusted: false,
            ran: false,
            id: next_source_id(),
        })
    }
    fn text(name: &str, text: Rc<str>) -> Source {
        let bytes = text.as_bytes().to_vec();
        Source {
            name: name.to_string(),
            reader: LineReader::new(Box::new(std::io::Cursor::new(bytes))),
            origin: Origin::Text(text),
            trusted: true,
            ran: false,
            id: next_source_id(),
        }
    }
}

/// The error for a line of an included file that has run no command yet: file and line
/// only, never its content (see `Source::ran`).
fn withheld(file: &str, line: usize) -> DeckError {
    let mut d = DeckError::bare(format!(
        "{file} line {line} is not a command this input accepts (the line is not shown)"
    ));
    d.file = file.to_string();
    d.line = u32::try_from(line).unwrap_or(u32::MAX);
    d.hint = Some(
        "is it an input deck? Lines of a file that include or jump opened appear in errors \
         only after one of its commands has run"
            .into(),
    );
    d
}

pub struct Interpreter {
    pub vars: Variables,
    pub out: Output,
    engine: Box<dyn Engine>,
    files: Vec<Source>,
    echo_screen: bool,
    echo_log: bool,
    /// `jump file label`: skipping lines until `label <this>`.
    label: Option<String>,
    /// Set when `next` exhausts a variable: the next `jump` is skipped.
    jump_skip: bool,
    skiprun: bool,
    allow_shell: bool,
    banner_done: bool,
    finished: bool,
    quit: Option<i32>,
    start: Instant,
    /// File and line being executed (for commands' messages).
    cur_file: String,
    cur_line: usize,
    cur_text: String,
    /// LAMMPS warns once per run about non-ASCII input (Input::utf8_warn).
    utf8_warned: bool,
    /// Where the active `jump … label` was (its error points there).
    jump_from: Option<(String, usize, String)>,
}

impl Interpreter {
    pub fn new(engine: Box<dyn Engine>, out: Output) -> Self {
        Interpreter {
            vars: Variables::new(),
            out,
            engine,
            files: Vec::new(),
            echo_screen: false,
            echo_log: true,
            label: None,
            jump_skip: false,
            skiprun: false,
            allow_shell: false,
            banner_done: false,
            finished: false,
            quit: None,
            start: Instant::now(),
            cur_file: String::new(),
            cur_line: 0,
            cur_text: String::new(),
            utf8_warned: false,
            jump_from: None,
        }
    }

    /// `-var name v1 v2 …`: an index-style variable defined before the deck runs.
    pub fn set_command_line_var(&mut self, name: &str, values: Vec<String>) {
        self.vars.set_index(name, values);
    }

    /// `-echo none|screen|log|both` (and the `echo` command).
    pub fn set_echo(&mut self, mode: &str) -> Result<(), DeckError> {
        self.echo_mode(mode).map_err(DeckError::bare)
    }

    pub(crate) fn echo_mode(&mut self, mode: &str) -> Result<(), String> {
        let (s, l) = match mode {
            "none" => (false, false),
            "screen" => (true, false),
            "log" => (false, true),
            "both" => (true, true),
            _ => {
                return Err(format!(
                    "Unknown echo setting '{mode}': expected none, screen, log or both"
                ))
            }
        };
        self.echo_screen = s;
        self.echo_log = l;
        Ok(())
    }

    pub fn set_skiprun(&mut self, on: bool) {
        self.skiprun = on;
    }

    pub fn set_allow_shell(&mut self, on: bool) {
        self.allow_shell = on;
    }

    /// Exit status asked for by `quit N` (None: the input ended normally).
    pub fn quit_status(&self) -> Option<i32> {
        self.quit
    }

    pub fn engine(&mut self) -> &mut dyn Engine {
        self.engine.as_mut()
    }

    /// Print the `LAMMPS (…)` banner once (run_* do it on first use).
    pub fn banner(&mut self) {
        if !self.banner_done {
            self.banner_done = true;
            let how = self.engine.describe();
            self.out.both(&format!(
                "{} {}{}{how}: not LAMMPS; the deck language and log format of\n{BANNER}\n",
                DMP_NAME,
                env!("CARGO_PKG_VERSION"),
                if how.is_empty() { "" } else { ", " }
            ));
        }
    }

    /// End of input: let the engine flush, then `Total wall time` (not after `quit`).
    pub fn finish(&mut self) {
        if self.finished {
            return;
        }
        self.finished = true;
        self.engine.finish(&mut self.out);
        if self.quit.is_none() {
            let s = self.start.elapsed().as_secs();
            self.out.both(&format!(
                "Total wall time: {}:{:02}:{:02}\n",
                s / 3600,
                (s / 60) % 60,
                s % 60
            ));
        }
        self.out.flush();
    }

    pub fn run_file(&mut self, path: &str) -> Result<(), DeckError> {
        let mut src = Source::open(path).map_err(|e| {
            let mut d = DeckError::bare(format!("Cannot open input script {path}: {e}"));
            d.file = path.to_string();
            d
        })?;
        src.trusted = true;
        self.run_source(src)
    }

    /// Input from a stream (stdin): `jump SELF` is not possible there.
    pub fn run_reader(
        &mut self,
        name: &str,
        reader: impl BufRead + 'static,
    ) -> Result<(), DeckError> {
        self.run_source(Source {
            name: name.to_string(),
            reader: LineReader::new(Box::new(reader)),
            origin: Origin::Stream,
            trusted: true,
            ran: false,
            id: next_source_id(),
        })
    }

    pub fn run_string(&mut self, name: &str, text: &str) -> Result<(), DeckError> {
        self.run_source(Source::text(name, Rc::from(text)))
    }

    fn run_source(&mut self, src: Source) -> Result<(), DeckError> {
        self.banner();
        if self.quit.is_some() {
            return Ok(());
        }
        let base = self.files.len();
        self.files.push(src);
        let r = self.run_loop(base);
        if r.is_err() {
            self.files.truncate(base);
            self.label = None;
        }
        self.out.flush();
        r?;
        self.out.check().map_err(DeckError::bare)
    }

    fn run_loop(&mut self, base: usize) -> Result<(), DeckError> {
        while self.files.len() > base {
            let top = self.files.len() - 1;
            let Some(raw) = self.files[top].reader.next_line() else {
                if let Some(l) = self.label.take() {
                    let src = &self.files[top];
                    let (file, line, text) = self.jump_from.take().unwrap_or((
                        src.name.clone(),
                        src.reader.physical,
                        String::new(),
                    ));
                    return Err(DeckError {
                        file,
                        line: line as u32,
                        span: 1,
                        text,
                        word: Some(l.clone().into_boxed_str()),
                        msg: "Label wasn't found in input script".into(),
                        hint: Some(format!("no 'label {l}' in {} after the jump", src.name)),
                    });
                }
                self.files.pop();
                continue;
            };
            let name = self.files[top].name.clone();
            let shown = self.files[top].trusted || self.files[top].ran;
            let id = self.files[top].id;
            // LAMMPS reads any bytes: non-ASCII ones it replaces after a warning (Input::parse)
            let (text, cut) = lexer::decode_line(raw.bytes);
            if self.cur_file != name {
                self.cur_file = name.clone();
            }
            self.cur_line = raw.lineno;
            self.cur_text = text.clone();
            // a screen or log that could not be written stops the deck at the command
            let r = self.one_cut(&text, cut.as_deref()).and_then(|()| {
                self.out
                    .check()
                    .map_err(|m| Stop::Err(crate::api::CmdError::new(m)))
            });
            match r {
                Ok(()) => {
                    if let Some(src) = self.files.get_mut(top).filter(|s| s.id == id) {
                        src.ran = true;
                    }
                }
                Err(Stop::Err(_)) if !shown => {
                    return Err(withheld(&name, raw.lineno));
                }
                Err(Stop::Quit(c)) => {
                    self.quit = Some(c);
                    self.files.truncate(base);
                    return Ok(());
                }
                Err(Stop::Err(e)) => {
                    let mut d = DeckError::from_cmd(e, &name, raw.lineno, &text);
                    d.span = raw.span.max(1) as u32;
                    return Err(d);
                }
            }
        }
        Ok(())
    }

    fn echo(&mut self, s: &str) {
        if self.label.is_some() {
            return;
        }
        // two writes instead of a formatted copy: a loop echoes every line it runs
        if self.echo_screen && self.out.screen.is_some() {
            self.out.screen(s);
            self.out.screen("\n");
        }
        if self.echo_log && self.out.log.is_some() {
            self.out.log(s);
            self.out.log("\n");
        }
    }

    /// What a substitution that echoes its steps borrows at once: the variables, the output,
    /// the engine's formula access, and the echo settings (screen, log).
    fn echo_parts(&mut self) -> (&mut Variables, &mut Output, &mut dyn EvalEnv, bool, bool) {
        let (es, el) = (self.echo_screen, self.echo_log);
        (&mut self.vars, &mut self.out, self.engine.env(), es, el)
    }

    /// Substitute a command line, echoing each step as LAMMPS does.
    fn substitute_echo(&mut self, text: &str) -> R<String> {
        let (vars, out, env, es, el) = self.echo_parts();
        let r = subst::substitute(text, vars, env, &mut |s| out.echo_line(s, es, el))?;
        Ok(r)
    }

    /// Substitute without echo (print text, if conditions).
    fn substitute_quiet(&mut self, text: &str) -> R<String> {
        Ok(subst::substitute(
            text,
            &mut self.vars,
            self.engine.env(),
            &mut |_| {},
        )?)
    }

    /// Execute one input line: echo, strip comment, substitute, split, dispatch
    /// (LAMMPS's `Input::one`, also used for the commands of `if` and `run every`).
    pub(crate) fn one(&mut self, line: &str) -> R {
        self.one_cut(line, None)
    }

    /// One line; `cut`: its command part when the line had non-ASCII bytes there (already
    /// without its comment and substituted, lexer::decode_line), after LAMMPS's warning.
    fn one_cut(&mut self, line: &str, cut: Option<&str>) -> R {
        self.echo(line);
        let stripped = match cut {
            Some(c) => {
                if !self.utf8_warned {
                    self.utf8_warned = true;
                    self.out.both(
                        "WARNING: Detected non-ASCII characters in input. Will try to continue by replacing with ASCII equivalents where known.\n",
                    );
                }
                c
            }
            None => strip_comment(line)?,
        };
        let text = if self.label.is_none() {
            self.substitute_echo(stripped)?
        } else {
            stripped.to_string()
        };
        let words = split_words(&text)?;
        let Some(first) = words.first() else {
            return Ok(());
        };
        if self.label.is_some() && first.text != "label" {
            return Ok(());
        }
        self.dispatch(&words)
    }

    fn dispatch(&mut self, words: &[Word]) -> R {
        let name = words[0].text.as_str();
        let args: Vec<String> = words[1..].iter().map(|w| w.text.clone()).collect();
        if self.input_command(name, &args, words)? {
            return Ok(());
        }
        if self.engine_command(name, &args)? {
            return Ok(());
        }
        Err(Stop::Err(self.unknown_command(name)))
    }

    /// Run `name args` on the engine, which sees (and may change) the variables, the output
    /// and where in the deck it is; Ok(false) when the engine does not know the command.
    fn engine_command(&mut self, name: &str, args: &[String]) -> crate::api::CmdResult<bool> {
        let file = self.cur_file.clone();
        let mut ctx = crate::input::boundary::CommandCtx {
            vars: &mut self.vars,
            out: &mut self.out,
            file: &file,
            line: self.cur_line,
            skiprun: self.skiprun,
        };
        self.engine.command(name, args, &mut ctx)
    }

    fn unknown_command(&self, name: &str) -> CmdError {
        let mut names: Vec<&str> = names::INPUT_COMMANDS.iter().map(|(n, _)| *n).collect();
        names.push("run");
        let eng = self.engine.command_names();
        names.extend(eng.iter().copied());
        let mut e = CmdError::at(format!("unknown command '{}'", error::shorten(name)), name);
        if let Some(s) = crate::api::suggest(name, names.iter().copied()) {
            e = e.hint(format!("did you mean '{s}'?"));
        }
        e
    }
}
