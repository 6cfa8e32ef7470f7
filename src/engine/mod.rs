//! The native particle engine.
