//! `fix ID group print N "text" [file f | append f] [screen yes|no] [title t]`: every N steps
//! (also at run setup when the step is a multiple of N) the text, with variables substituted
//! now, goes to screen+log and/or a file (title line "# Fix print output for fix ID").
#![allow(clippy::needless_range_loop)] // per-dimension physics reads best indexed

use super::api::{hook, Fix, FixBase};
use super::common::{arg, base, base_methods, min_args, positive_int, unknown_keyword};
use crate::api::{CmdError, CmdResult};
use crate::engine::Sim;
use std::io::Write;

pub struct FixPrint {
    b: FixBase,
    nevery: u64,
    text: String,
    screen: bool,
    file: Option<std::fs::File>,
    path: Option<String>,
}

pub fn create(sim: &mut Sim, id: &str, group: &str, args: &[String]) -> CmdResult<Box<dyn Fix>> {
    let st = "print";
    min_args(args, 2, st, "N \"text\" [keywords]")?;
    let n = positive_int(&args[0], "Illegal fix print nevery value; must be > 0")?;
    let mut f = FixPrint {
        b: base(sim, id, group, st)?,
        nevery: n as u64,
        text: args[1].clone(),
        screen: true,
        file: None,
        path: None,
    };
    let mut title: Option<String> = None;
    let mut open: Option<(String, bool)> = None;
    let mut i = 2;
    while i < args.len() {
        match args[i].as_str() {
            "file" | "append" => {
                let w = arg(args, i + 1, st, "file name")?;
                open = Some((w.clone(), args[i] == "append"));
                i += 2;
            }
            "screen" => {
                let w = arg(args, i + 1, st, "screen value")?;
                f.screen = crate::engine::parse_bool(w)?;
                i += 2;
            }
            "title" => {
                title = Some(arg(args, i + 1, st, "title text")?.clone());
                i += 2;
            }
            _ => return Err(unknown_keyword(st, &args[i])),
        }
    }
    if let Some((path, append)) = open {
        let file = crate::output::create_file(&path, append)
            .map_err(|e| CmdError::new(format!("Cannot open fix print file {path}: {e}")))?;
        f.file = Some(file);
        f.path = Some(path);
        let t = title.unwrap_or_else(|| format!("# Fix print output for fix {id}"));
        if let Some(fp) = &mut f.file {
            writeln!(fp, "{t}").map_err(|e| {
                CmdError::new(format!(
                    "Error writing fix print file {}: {e}",
                    f.path.as_deref().unwrap_or("")
                ))
            })?;
        }
    }
    Ok(Box::new(f))
}

impl FixPrint {
    fn emit(&mut self, sim: &mut Sim) -> CmdResult {
        let mut vars = sim.vars.clone();
        let s = vars.substitute(&self.text, sim)?;
        if self.screen {
            sim.print(&format!("{s}\n"));
        }
        if let Some(fp) = &mut self.file {
            let path = self.path.as_deref().unwrap_or("");
            writeln!(fp, "{s}")
                .and_then(|_| fp.flush())
                .map_err(|e| CmdError::new(format!("Error writing fix print file {path}: {e}")))?;
        }
        Ok(())
    }
}

impl Fix for FixPrint {
    base_methods!();
    fn hooks(&self) -> u32 {
        hook::END_OF_STEP | hook::SETUP
    }
    fn nevery(&self) -> u64 {
        self.nevery
    }
    fn setup(&mut self, sim: &mut Sim) -> CmdResult {
        if sim.ntimestep.is_multiple_of(self.nevery) {
            self.emit(sim)?;
        }
        Ok(())
    }
    fn end_of_step(&mut self, sim: &mut Sim) -> CmdResult {
        self.emit(sim)
    }
}
