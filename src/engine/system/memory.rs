//! The memory guard: every allocation whose size a deck's numbers decide (type counts, atom
//! counts, lattice points) is checked here first, so a typo such as `create_box 2147483648`
//! or `create_atoms 1 random 10000000000 ...` is an error naming the command instead of an
//! abort, a machine pushed into swap, or a loop that runs for hours.
//!
//! The limit is the memory the operating system reports available now (`MemAvailable` in
//! /proc/meminfo); where that cannot be read it is `FALLBACK_LIMIT`. The check is on what the
//! request alone needs, so it catches requests that cannot fit, not ones that merely fit
//! tightly alongside the rest of the run.

use crate::api::{CmdError, CmdResult};

/// Limit where /proc/meminfo is not readable (not Linux): 64 GiB.
pub const FALLBACK_LIMIT: u64 = 64 << 30;

/// Bytes the operating system can give this process now.
pub fn available_bytes() -> u64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("MemAvailable:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        })
        .map_or(FALLBACK_LIMIT, |kb| kb.saturating_mul(1024))
}

/// The available memory read once, so that a count and its check use the same number (the
/// figure moves while other programs run).
#[derive(Debug, Clone, Copy)]
pub struct Budget {
    pub bytes: u64,
}

impl Budget {
    pub fn now() -> Budget {
        Budget {
            bytes: available_bytes(),
        }
    }

    /// How many items of `bytes_each` fit.
    pub fn max_items(&self, bytes_each: usize) -> u64 {
        self.bytes / (bytes_each.max(1) as u64)
    }

    /// Ok if `count` items of `bytes_each` bytes fit; otherwise an error that says what the
    /// deck asked for (`what`: the command and the thing, e.g. "create_box: per-type
    /// arrays"), how much that is, and how much there is.
    pub fn check(&self, count: u64, bytes_each: usize, what: &str) -> CmdResult {
        let need = count as u128 * bytes_each as u128;
        if need > self.bytes as u128 {
            return Err(CmdError::new(format!(
                "{what}: {count} x {bytes_each} bytes = {} exceeds the available memory ({})",
                gib(need),
                gib(self.bytes as u128)
            )));
        }
        Ok(())
    }
}

fn gib(b: u128) -> String {
    format!("{:.1} GiB", b as f64 / (1u64 << 30) as f64)
}

/// `Budget::now().check(...)`: the one check every deck-sized allocation goes through.
pub fn alloc_guard(count: u64, bytes_each: usize, what: &str) -> CmdResult {
    Budget::now().check(count, bytes_each, what)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_requests_pass_and_impossible_ones_fail() {
        assert!(alloc_guard(1000, 8, "test").is_ok());
        let e = alloc_guard(u64::MAX, 1 << 20, "create_atoms: atoms").unwrap_err();
        assert!(e.to_string().contains("create_atoms: atoms"), "{e}");
        assert!(
            e.to_string().contains("exceeds the available memory"),
            "{e}"
        );
        assert!(available_bytes() > 0);
        let b = Budget::now();
        assert!(b.max_items(8) >= b.max_items(16));
        assert!(b.check(b.max_items(8), 8, "x").is_ok());
        assert!(b.check(b.max_items(8) + 1, 8, "x").is_err());
    }
}
