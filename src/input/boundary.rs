//! The interface the interpreter drives: `Engine` (every command the input layer does not
//! handle itself) and `CommandCtx` (what such a command may reach of the interpreter). The
//! input layer owns the interface it calls; `engine::NativeEngine` implements it, so the
//! engine depends on the input layer and never the other way round.

use crate::api::{CmdResult, EvalEnv, StyleDoc};
use crate::input::variables::Variables;
use crate::output::Output;

/// What a command executed by the engine can reach of the interpreter.
pub struct CommandCtx<'a> {
    pub vars: &'a mut Variables,
    pub out: &'a mut Output,
    /// Current input file name and line, for messages the engine prints.
    pub file: &'a str,
    pub line: usize,
    /// `-skiprun`: `run` and `minimize` do nothing.
    pub skiprun: bool,
}

/// The engine side of the boundary: every command the input layer does not handle itself.
pub trait Engine {
    /// Execute `name args...` (words already substituted and unquoted).
    /// Return `Ok(false)` when `name` is not an engine command (the interpreter then reports
    /// an unknown command with suggestions).
    fn command(&mut self, name: &str, args: &[String], ctx: &mut CommandCtx) -> CmdResult<bool>;
    /// `clear`: back to the state before the first command.
    fn clear(&mut self);
    /// The formula environment over the engine's current state.
    fn env(&mut self) -> &mut dyn EvalEnv;
    /// Every engine command name, for "did you mean".
    fn command_names(&self) -> Vec<&'static str>;
    /// Every style the engine supports, with a one-line doc (for `dmp styles`, `dmp check`).
    fn styles(&self) -> Vec<StyleDoc> {
        Vec::new()
    }
    /// A command-line switch that configures the engine before the deck (`-sf opt`).
    fn command_line_switch(&mut self, name: &str, args: &[String]) -> CmdResult {
        let _ = args;
        Err(crate::api::CmdError::new(format!(
            "this engine does not take -{name}"
        )))
    }
    /// How the engine runs, for the banner line that names dmp (`exact engine, 2 threads`).
    fn describe(&self) -> String {
        String::new()
    }
    /// Called once when the input ends (flush dumps, close files).
    fn finish(&mut self, out: &mut Output) {
        let _ = out;
    }
}

/// An engine that knows no commands (input-language tests, `dmp check` of the input layer).
#[derive(Default)]
pub struct NullEngine {
    env: NoEngineEnv,
}
#[derive(Default)]
struct NoEngineEnv;
impl EvalEnv for NoEngineEnv {}

impl Engine for NullEngine {
    fn command(&mut self, _: &str, _: &[String], _: &mut CommandCtx) -> CmdResult<bool> {
        Ok(false)
    }
    fn clear(&mut self) {}
    fn env(&mut self) -> &mut dyn EvalEnv {
        &mut self.env
    }
    fn command_names(&self) -> Vec<&'static str> {
        Vec::new()
    }
}
