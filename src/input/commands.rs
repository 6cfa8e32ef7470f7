//! The commands of the input language itself (`variable print label jump next if include log
//! echo clear quit shell partition`, and the `every` form of `run`), with their docs.

use super::lexer::Word;
use super::{Interpreter, Origin, Source, Stop, R};
use crate::api::{logical, CmdError};
use std::io::Write;

pub use super::names::INPUT_COMMANDS;

fn illegal(cmd: &str, why: impl Into<String>) -> Stop {
    Stop::Err(CmdError::at(
        format!("Illegal {cmd} command: {}", why.into()),
        cmd,
    ))
}

impl Interpreter {
    /// Handle `name` if it is an input-language command; Ok(false) otherwise.
    pub(crate) fn input_command(&mut self, name: &str, args: &[String], words: &[Word]) -> R<bool> {
        match name {
            "clear" => {
                if !args.is_empty() {
                    return Err(illegal("clear", "takes no arguments"));
                }
                self.engine.clear();
            }
            "echo" => {
                if args.len() != 1 {
                    return Err(illegal(
                        "echo",
                        format!("expected 1 argument but found {}", args.len()),
                    ));
                }
                self.echo_mode(&args[0])
                    .map_err(|m| Stop::Err(CmdError::at(m, args[0].as_str())))?;
            }
            "if" => self.if_command(args)?,
            "include" => {
                if args.len() != 1 {
                    return Err(illegal(
                        "include",
                        format!("expected 1 argument but found {}", args.len()),
                    ));
                }
                if self.files.len() > 1000 {
                    return Err(Stop::Err(
                        CmdError::at("include nesting deeper than 1000 files", args[0].as_str())
                            .hint("does a file include itself?"),
                    ));
                }
                let src = Source::open(&args[0]).map_err(|e| {
                    CmdError::at(
                        format!("Cannot open input script {}: {e}", args[0]),
                        args[0].as_str(),
                    )
                })?;
                self.files.push(src);
            }
            "jump" => self.jump(args)?,
            "label" => {
                if args.len() != 1 {
                    return Err(illegal(
                        "label",
                        format!("expected 1 argument but found {}", args.len()),
                    ));
                }
                if self.label.as_deref() == Some(args[0].as_str()) {
                    self.label = None;
                }
            }
            "log" => {
                if args.is_empty() || args.len() > 2 {
                    return Err(illegal(
                        "log",
                        format!("expected 1 or 2 arguments but found {}", args.len()),
                    ));
                }
                let append = match args.get(1).map(String::as_str) {
                    None => false,
                    Some("append") => true,
                    Some(o) => {
                        return Err(Stop::Err(
                            CmdError::at(format!("Unknown log keyword: {o}"), o)
                                .hint("expected 'append'"),
                        ))
                    }
                };
                self.out.open_log(&args[0], append).map_err(|e| {
                    CmdError::at(
                        format!("Cannot open logfile {}: {e}", args[0]),
                        args[0].as_str(),
                    )
                })?;
            }
            "next" => {
                let (exhausted, msgs) = self.vars.next_with_messages(args)?;
                for m in msgs {
                    self.out.both(&format!("{m}\n"));
                }
                if exhausted {
                    self.jump_skip = true;
                }
            }
            "partition" => {
                return Err(Stop::Err(
                    CmdError::at(
                        "partition is not supported: dmp runs a single partition",
                        "partition",
                    )
                    .hint("run the command without 'partition yes|no N'"),
                ));
            }
            "python" => {
                return Err(Stop::Err(CmdError::at(
                    "python is not supported by dmp: decks must be plain LAMMPS input",
                    "python",
                )));
            }
            "print" => self.print(args)?,
            "quit" => {
                let code = match args.first() {
                    None => 0,
                    Some(s) => s.parse::<i32>().map_err(|_| {
                        CmdError::at(
                            format!("Expected integer parameter instead of '{s}' in input script or data file"),
                            s.as_str(),
                        )
                    })?,
                };
                if args.len() > 1 {
                    return Err(illegal("quit", "expected 0 or 1 arguments"));
                }
                return Err(Stop::Quit(code));
            }
            "shell" => self.shell(args)?,
            "variable" => self.variable(args)?,
            "run" => return self.run_every(args, words),
            _ => return Ok(false),
        }
        Ok(true)
    }

    fn variable(&mut self, args: &[String]) -> R {
        // no echo while a jump skips to its label
        let skipping = self.label.is_some();
        let (vars, out, env, es, el) = self.echo_parts();
        let (es, el) = (es && !skipping, el && !skipping);
        vars.define(args, env, &mut |s, vars, env| {
            super::subst::substitute(s, vars, env, &mut |p| out.echo_line(p, es, el))
        })?;
        Ok(())
    }

    fn print(&mut self, args: &[String]) -> R {
        if args.is_empty() {
            return Err(illegal("print", "expected at least 1 argument"));
        }
        let text = self.substitute_quiet(&args[0])?;
        let mut file: Option<(std::fs::File, String)> = None;
        let mut screen = true;
        let mut universe = false;
        let mut i = 1;
        while i < args.len() {
            let kw = args[i].as_str();
            match kw {
                "file" | "append" | "screen" | "universe" => {
                    let Some(v) = args.get(i + 1) else {
                        return Err(illegal("print", format!("missing argument after '{kw}'")));
                    };
                    match kw {
                        "file" | "append" => {
                            let f = crate::output::create_file(v, kw == "append");
                            file = Some((
                                f.map_err(|e| {
                                    CmdError::at(
                                        format!("Cannot open print file {v}: {e}"),
                                        v.as_str(),
                                    )
                                })?,
                                v.clone(),
                            ));
                        }
                        "screen" => screen = logical(v)?,
                        _ => universe = logical(v)?,
                    }
                    i += 2;
                }
                _ => {
                    let mut e = CmdError::at(format!("Unknown print keyword: {kw}"), kw);
                    if args.len() > 1 && !["file", "append", "screen", "universe"].contains(&kw) {
                        e = e.hint("print takes one (quoted) text; quote text with spaces");
                    }
                    return Err(Stop::Err(e));
                }
            }
        }
        let line = format!("{text}\n");
        if screen {
            self.out.both(&line);
        } else {
            self.out.log(&line);
        }
        if let Some((mut f, v)) = file {
            f.write_all(line.as_bytes()).map_err(|e| {
                CmdError::at(format!("Cannot write print file {v}: {e}"), v.as_str())
            })?;
        }
        if universe {
            self.out.both(&line);
        }
        Ok(())
    }

    fn if_command(&mut self, args: &[String]) -> R {
        if args.len() < 3 {
            return Err(illegal("if", "usage: if \"cond\" then \"command\" …"));
        }
        let cond = self.substitute_quiet(&args[0])?;
        let mut test = super::expr::eval_boolean(&cond)?;
        if args[1] != "then" {
            return Err(Stop::Err(CmdError::at(
                "Illegal if command: expected 'then'",
                args[1].as_str(),
            )));
        }
        let is_kw = |s: &str| s == "elif" || s == "else";
        let mut first = 2;
        loop {
            let mut last = first;
            while last < args.len() && !is_kw(&args[last]) {
                last += 1;
            }
            if test != 0.0 {
                if last == first {
                    return Err(illegal("if", "no commands in a branch"));
                }
                let cmds: Vec<String> = args[first..last].to_vec();
                for c in &cmds {
                    if c.is_empty() {
                        return Err(illegal("if", "empty command"));
                    }
                }
                for c in &cmds {
                    self.one(c)?;
                }
                return Ok(());
            }
            if last == args.len() {
                return Ok(());
            }
            if last + 2 > args.len() {
                return Err(illegal("if", format!("nothing after '{}'", args[last])));
            }
            if args[last] == "elif" {
                let c = self.substitute_quiet(&args[last + 1])?;
                test = super::expr::eval_boolean(&c)?;
                first = last + 2;
            } else {
                test = 1.0;
                first = last + 1;
            }
        }
    }

    fn jump(&mut self, args: &[String]) -> R {
        if args.is_empty() || args.len() > 2 {
            return Err(illegal(
                "jump",
                format!("expected 1 or 2 argument(s) but found {}", args.len()),
            ));
        }
        if self.jump_skip {
            self.jump_skip = false;
            return Ok(());
        }
        let top = self.files.len() - 1;
        if args[0] == "SELF" {
            // a file is rewound in place (one seek per jump of a loop, as lmp's rewind)
            if self.files[top].reader.rewind() {
                if let Some(l) = args.get(1) {
                    self.label = Some(l.clone());
                    self.jump_from =
                        Some((self.cur_file.clone(), self.cur_line, self.cur_text.clone()));
                }
                return Ok(());
            }
            let src = &self.files[top];
            let fresh = match &src.origin {
                Origin::File(p) => {
                    let p = p.to_string_lossy().into_owned();
                    let mut s = Source::open(&p)
                        .map_err(|e| CmdError::new(format!("Cannot open input script {p}: {e}")))?;
                    s.name = src.name.clone();
                    s
                }
                Origin::Text(t) => Source::text(&src.name, t.clone()),
                Origin::Stream => {
                    return Err(Stop::Err(
                        CmdError::at("Cannot use jump SELF with input from a stream", "SELF")
                            .hint("run the deck with -in file"),
                    ))
                }
            };
            let (trusted, ran) = (self.files[top].trusted, self.files[top].ran);
            self.files[top] = Source {
                trusted,
                ran,
                ..fresh
            };
        } else {
            let s = Source::open(&args[0]).map_err(|e| {
                CmdError::at(
                    format!("Cannot open input script {}: {e}", args[0]),
                    args[0].as_str(),
                )
            })?;
            self.files[top] = s;
        }
        if let Some(l) = args.get(1) {
            self.label = Some(l.clone());
            self.jump_from = Some((self.cur_file.clone(), self.cur_line, self.cur_text.clone()));
        }
        Ok(())
    }

    fn shell(&mut self, args: &[String]) -> R {
        if !self.allow_shell {
            return Err(Stop::Err(
                CmdError::at(
                    "shell is disabled: it runs programs outside the deck",
                    "shell",
                )
                .hint("pass --allow-shell to dmp if you trust this deck"),
            ));
        }
        if args.is_empty() {
            return Err(illegal("shell", "expected a command"));
        }
        let rest = &args[1..];
        let warn =
            |out: &mut crate::output::Output, m: String| out.both(&format!("WARNING: {m}\n"));
        match args[0].as_str() {
            "cd" => {
                if rest.len() != 1 {
                    return Err(illegal("shell", "cd takes one directory"));
                }
                if let Err(e) = std::env::set_current_dir(&rest[0]) {
                    warn(
                        &mut self.out,
                        format!("Shell command 'cd {}' failed with error '{e}'", rest[0]),
                    );
                }
            }
            "mkdir" => {
                for d in rest {
                    if let Err(e) = std::fs::create_dir_all(d) {
                        warn(
                            &mut self.out,
                            format!("Shell command 'mkdir {d}' failed with error '{e}'"),
                        );
                    }
                }
            }
            "rm" => {
                for f in rest {
                    if let Err(e) = std::fs::remove_file(f) {
                        warn(
                            &mut self.out,
                            format!("Shell command 'rm {f}' failed with error '{e}'"),
                        );
                    }
                }
            }
            "rmdir" => {
                for d in rest {
                    if let Err(e) = std::fs::remove_dir(d) {
                        warn(
                            &mut self.out,
                            format!("Shell command 'rmdir {d}' failed with error '{e}'"),
                        );
                    }
                }
            }
            "mv" => {
                if rest.len() != 2 {
                    return Err(illegal("shell", "mv takes two names"));
                }
                if let Err(e) = std::fs::rename(&rest[0], &rest[1]) {
                    warn(
                        &mut self.out,
                        format!(
                            "Shell command 'mv {} {}' failed with error '{e}'",
                            rest[0], rest[1]
                        ),
                    );
                }
            }
            "putenv" => {
                for kv in rest {
                    let (k, v) = kv.split_once('=').unwrap_or((kv.as_str(), ""));
                    // SAFETY: dmp is single-threaded while it reads input.
                    unsafe { std::env::set_var(k, v) };
                }
            }
            _ => {
                self.out.flush();
                let cmd = args.join(" ");
                match std::process::Command::new("sh")
                    .arg("-c")
                    .arg(&cmd)
                    .status()
                {
                    Ok(s) if s.success() => {}
                    Ok(s) => warn(
                        &mut self.out,
                        format!(
                            "Shell command returned with non-zero status {}",
                            s.code().unwrap_or(-1)
                        ),
                    ),
                    Err(e) => warn(&mut self.out, format!("Shell command '{cmd}' failed: {e}")),
                }
            }
        }
        Ok(())
    }

    /// `run N … every M "cmd" …`: split into runs of M steps, each followed by the commands,
    /// as LAMMPS's Run::command does. Other forms of `run` go to the engine unchanged (it
    /// checks the box first and parses them with the same `run_args::parse`).
    fn run_every(&mut self, args: &[String], _words: &[Word]) -> R<bool> {
        if !args.iter().skip(1).any(|a| a == "every") || !self.engine.env().box_exists() {
            return Ok(false);
        }
        let step = self.engine.env().ntimestep();
        let parsed = super::run_args::parse(args, step).map_err(Stop::Err)?;
        let Some((nevery, cmds)) = parsed.every else {
            return Ok(false); // `every` was the value of start/stop/pre/post: the engine errs
        };
        let (pre, post) = (parsed.pre, parsed.post);
        let mut passthru: Vec<String> = Vec::new();
        for (kw, v) in [("start", parsed.start), ("stop", parsed.stop)] {
            if let Some(v) = v {
                passthru.push(kw.to_string());
                passthru.push(v.to_string());
            }
        }
        let nsteps = parsed.nsteps;
        let mut nleft = nsteps;
        let mut iter = 0;
        while nleft > 0 || iter == 0 {
            let chunk = nleft.min(nevery);
            let mut a = vec![
                chunk.to_string(),
                "pre".to_string(),
                if pre || iter == 0 { "yes" } else { "no" }.to_string(),
                "post".to_string(),
                if post || nleft <= chunk { "yes" } else { "no" }.to_string(),
            ];
            a.extend(passthru.iter().cloned());
            if !self.engine_command("run", &a)? {
                return Err(Stop::Err(self.unknown_command("run")));
            }
            if self.skiprun {
                break;
            }
            for c in &cmds {
                self.one(c)?;
            }
            nleft -= chunk;
            iter += 1;
        }
        Ok(true)
    }
}
