//! The names of the input language's own commands with their one-line docs: read by the
//! interpreter (dispatch, "did you mean"), by formulas (`is_available(command,…)`) and by
//! `dmp styles`, so it sits below all of them.

/// Input-language commands with their one-line docs (for `dmp styles` and "did you mean").
pub const INPUT_COMMANDS: &[(&str, &str)] = &[
    (
        "clear",
        "delete the simulation (variables survive) and start over",
    ),
    ("echo", "echo input lines to none, screen, log or both"),
    (
        "if",
        "if \"cond\" then \"cmd\"… [elif \"cond\" \"cmd\"…]… [else \"cmd\"…]",
    ),
    (
        "include",
        "read and execute another input file, then continue",
    ),
    (
        "jump",
        "jump SELF|file [label]: continue reading from a file (at a label)",
    ),
    ("label", "mark a place in the input for jump"),
    (
        "log",
        "log file [append]: switch the log file (none closes it)",
    ),
    (
        "next",
        "advance index, loop, world, universe and file variables",
    ),
    (
        "partition",
        "run a command on some partitions (refused: dmp runs one partition)",
    ),
    (
        "print",
        "print \"text\" [file f|append f] [screen yes|no] [universe yes|no]",
    ),
    ("quit", "quit [status]: stop reading input now"),
    ("shell", "run a shell command (only with --allow-shell)"),
    (
        "variable",
        "define, redefine or delete a variable of any style",
    ),
];
