//! Helpers for the engine's unit tests.

use crate::output::{Output, SharedBuf};

/// Run a deck's text on a fresh engine (`input::Interpreter::run_string`, the name "t" for
/// error locations) and return everything it printed; panics if the deck fails. For unit
/// tests that check a command's output against lmp's.
pub fn run_captured(text: &str) -> String {
    let buf = SharedBuf::default();
    {
        let out = Output::capture(buf.clone());
        let mut it = crate::input::Interpreter::new(super::new_engine(), out);
        it.run_string("t", text).expect("deck runs");
        it.finish();
    }
    buf.text()
}
