//! (create: placeholder; owned by the geometry work).
use super::CmdEntry;

pub static COMMANDS: &[CmdEntry] = &[];
