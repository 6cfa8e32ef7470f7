//! The native particle engine.
use crate::api::{Engine, NullEngine};

/// The engine `dmp` runs decks on.
pub fn new_engine() -> Box<dyn Engine> {
    Box::new(NullEngine::default())
}
