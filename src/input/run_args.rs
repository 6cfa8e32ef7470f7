//! The arguments of `run` (`N [upto] [start S] [stop S] [pre yes|no] [post yes|no] [every M
//! cmd ...]`), checked in the order and with the messages of LAMMPS 22 Jul 2025's
//! Run::command: the keywords first, then N (at most 2^31-1 steps: LAMMPS counts a run's steps
//! in an int), then start and stop against the current step. Shared by the input layer (which
//! runs the `every` form) and the engine's `run`.

use crate::api::{logical, CmdError, CmdResult};

/// LAMMPS's MAXSMALLINT: the most steps one run may take.
pub const MAX_RUN_STEPS: i64 = i32::MAX as i64;

/// A parsed `run` command.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunArgs {
    /// steps to run (`upto` already subtracted)
    pub nsteps: u64,
    pub start: Option<u64>,
    pub stop: Option<u64>,
    pub pre: bool,
    pub post: bool,
    /// `every M cmd ...`: M and the commands (none for a single `NULL`)
    pub every: Option<(u64, Vec<String>)>,
}

fn is_integer(w: &str) -> bool {
    let digits = w.strip_prefix(['+', '-']).unwrap_or(w);
    !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit())
}

/// LAMMPS's utils::bnumeric: a 64-bit integer, "out of range" beyond it.
pub fn bnumeric(w: &str) -> CmdResult<i64> {
    if w.is_empty() {
        return Err(CmdError::at(
            "Expected integer parameter instead of NULL or empty string in input script or data file",
            w,
        ));
    }
    if !is_integer(w) {
        return Err(CmdError::at(
            format!("Expected integer parameter instead of '{w}' in input script or data file"),
            w,
        ));
    }
    w.parse::<i64>().map_err(|_| {
        CmdError::at(
            format!("Integer {w} in input script or data file is out of range"),
            w,
        )
    })
}

/// LAMMPS's utils::inumeric: a 32-bit integer.
pub fn inumeric(w: &str) -> CmdResult<i64> {
    let v = bnumeric(w)?;
    if i32::try_from(v).is_err() {
        return Err(CmdError::at(
            format!("Integer {w} in input script or data file is out of range"),
            w,
        ));
    }
    Ok(v)
}

fn missing(kw: &str) -> CmdError {
    CmdError::at(format!("Illegal run {kw} command: missing argument(s)"), kw)
}

/// Parse `run`'s arguments (`args` without the command name) at step `ntimestep`.
pub fn parse(args: &[String], ntimestep: u64) -> CmdResult<RunArgs> {
    let Some(n_word) = args.first() else {
        return Err(CmdError::at(
            "Illegal run command: missing argument(s)",
            "run",
        ));
    };
    let n_input = bnumeric(n_word)?;
    let mut upto = false;
    let (mut start, mut stop) = (None, None);
    let (mut pre, mut post) = (true, true);
    let mut every = None;
    let mut i = 1;
    while i < args.len() {
        let kw = args[i].as_str();
        match kw {
            "upto" => {
                upto = true;
                i += 1;
            }
            "start" | "stop" | "pre" | "post" => {
                let Some(v) = args.get(i + 1) else {
                    return Err(missing(kw));
                };
                match kw {
                    "start" => start = Some((bnumeric(v)?, v)),
                    "stop" => stop = Some((bnumeric(v)?, v)),
                    "pre" => pre = logical(v)?,
                    _ => post = logical(v)?,
                }
                i += 2;
            }
            "every" => {
                if i + 3 > args.len() {
                    return Err(missing(kw));
                }
                let m = inumeric(&args[i + 1])?;
                if m <= 0 {
                    return Err(CmdError::at(
                        format!("Invalid run every argument: {m}"),
                        args[i + 1].as_str(),
                    ));
                }
                let mut cmds = args[i + 2..].to_vec();
                if cmds.len() == 1 && cmds[0] == "NULL" {
                    cmds.clear();
                }
                every = Some((m as u64, cmds));
                i = args.len();
            }
            _ => return Err(CmdError::at(format!("Unknown run keyword: {kw}"), kw)),
        }
    }
    let step = ntimestep as i64;
    let nsteps = if upto {
        let delta = n_input.checked_sub(step);
        match delta {
            Some(d) if (0..=MAX_RUN_STEPS).contains(&d) => d,
            _ => {
                return Err(CmdError::at(
                    format!("Invalid run command upto value: {n_input}. Must be >= {step}"),
                    n_word.as_str(),
                ))
            }
        }
    } else {
        if !(0..=MAX_RUN_STEPS).contains(&n_input) {
            return Err(CmdError::at(
                format!("Invalid run command N value: {n_input}"),
                n_word.as_str(),
            ));
        }
        n_input
    };
    if let Some((s, w)) = start {
        if s < 0 {
            return Err(CmdError::at(
                format!("Invalid run command start value: {s}"),
                w.as_str(),
            ));
        }
        if s > step {
            return Err(CmdError::at(
                format!("Run command start value {s} is after start of run at step {step}"),
                w.as_str(),
            ));
        }
    }
    if let Some((s, w)) = stop {
        if s < 0 {
            return Err(CmdError::at(
                format!("Invalid run command stop value: {s}"),
                w.as_str(),
            ));
        }
        let end = step.saturating_add(nsteps);
        if s < end {
            return Err(CmdError::at(
                format!("Run command stop value {s} is before end of run at step {end}"),
                w.as_str(),
            ));
        }
    }
    Ok(RunArgs {
        nsteps: nsteps as u64,
        start: start.map(|(s, _)| s as u64),
        stop: stop.map(|(s, _)| s as u64),
        pre,
        post,
        every,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: &str, step: u64) -> CmdResult<RunArgs> {
        parse(&crate::api::words(s), step)
    }
    fn msg(s: &str, step: u64) -> String {
        p(s, step).unwrap_err().to_string()
    }

    #[test]
    fn lammps_messages() {
        assert!(msg("9223372036854775807", 0)
            .contains("Invalid run command N value: 9223372036854775807"));
        assert!(msg("2147483648", 0).contains("Invalid run command N value: 2147483648"));
        assert!(msg("99999999999999999999", 0)
            .contains("Integer 99999999999999999999 in input script or data file is out of range"));
        assert!(msg("10 upto", 20).contains("Invalid run command upto value: 10. Must be >= 20"));
        assert!(msg("10 start 5", 0)
            .contains("Run command start value 5 is after start of run at step 0"));
        assert!(msg("10 stop 7", 5)
            .contains("Run command stop value 7 is before end of run at step 15"));
        assert!(msg("10 start -1 stop -1", 0).contains("Invalid run command start value: -1"));
        assert!(msg("10 every 0 NULL", 0).contains("Invalid run every argument: 0"));
        assert!(msg("10 every 5", 0).contains("Illegal run every command: missing argument(s)"));
        assert!(msg("10 every 2147483648 NULL", 0).contains("is out of range"));
        assert!(msg("-5 bogus", 0).contains("Unknown run keyword: bogus"));
        assert!(msg("10 pre", 0).contains("Illegal run pre command: missing argument(s)"));
    }

    #[test]
    fn accepted_forms() {
        let a = p("2147483647 every 5 NULL", 0).unwrap();
        assert_eq!(a.nsteps, 2147483647);
        assert_eq!(a.every, Some((5, vec![])));
        let a = p("30 upto start 0 stop 40 pre no post 0", 10).unwrap();
        assert_eq!(
            (a.nsteps, a.start, a.stop, a.pre, a.post),
            (20, Some(0), Some(40), false, false)
        );
        assert_eq!(p("+10", 0).unwrap().nsteps, 10);
        let a = p("10 every 3 NULL upto", 0).unwrap();
        assert_eq!(
            a.every,
            Some((3, vec!["NULL".to_string(), "upto".to_string()]))
        );
    }
}
