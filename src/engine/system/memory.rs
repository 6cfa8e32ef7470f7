//! The memory guard: every allocation whose size a deck's numbers decide (type counts, atom
//! counts, lattice points) is checked here first, so a typo such as `create_box 2147483648`
//! or `create_atoms 1 random 10000000000 ...` is an error naming the command instead of an
//! abort, a machine pushed into swap, or a loop that runs for hours.
//!
//! The limit is the memory the operating system reports available now (`MemAvailable` in
//! /proc/meminfo; where that cannot be read, `FALLBACK_LIMIT`), or the process's address-space
//! limit (`ulimit -v`, RLIMIT_AS) where that is lower. The check is on what the
//! request alone needs, so it catches requests that cannot fit, not ones that merely fit
//! tightly alongside the rest of the run.

use crate::api::{CmdError, CmdResult};

/// Limit where /proc/meminfo is not readable (not Linux): 64 GiB.
pub const FALLBACK_LIMIT: u64 = 64 << 30;

/// Bytes the operating system can give this process now: the available memory, capped by
/// what the address-space limit leaves beside what the process maps already (a process under
/// `ulimit -v` gets an error, not an abort).
pub fn available_bytes() -> u64 {
    let limit = address_space_limit();
    let left = if limit == u64::MAX {
        limit
    } else {
        limit.saturating_sub(mapped_bytes())
    };
    meminfo_available().min(left)
}

/// The process's virtual size now (VmSize: /proc/self/statm's first field, in pages); 0
/// where it cannot be read.
fn mapped_bytes() -> u64 {
    // SAFETY: sysconf only reads a configuration value
    let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) }.max(1) as u64;
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<u64>().ok())
        .map_or(0, |pages| pages.saturating_mul(page))
}

/// RLIMIT_AS (soft), or u64::MAX when unlimited or unreadable.
#[allow(clippy::unnecessary_cast)] // rlim_t is not u64 on every platform
fn address_space_limit() -> u64 {
    let mut r = libc::rlimit {
        rlim_cur: 0,
        rlim_max: 0,
    };
    // SAFETY: getrlimit only writes the struct it is given
    if unsafe { libc::getrlimit(libc::RLIMIT_AS, &mut r) } != 0 || r.rlim_cur == libc::RLIM_INFINITY
    {
        return u64::MAX;
    }
    r.rlim_cur as u64
}

fn meminfo_available() -> u64 {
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

/// LAMMPS NBinStandard's CUT2BIN_RATIO: a bin may be at most this much smaller than the
/// optimal bin size (half the neighbor cutoff).
const CUT2BIN_RATIO: f64 = 100.0;

/// Checked at run setup, before ghosts are made: LAMMPS's "Cannot use neighbor bins - box size
/// << cutoff" (NBinStandard::setup_bins: in some dimension the box is far thinner than half the
/// neighbor cutoff, so one bin is ≫ 100 times smaller than the optimal size), and the memory the
/// periodic images of the atoms within the ghost cutoff would take (a periodic box much thinner
/// than the cutoff makes cutoff/length images per atom: `region box block 0 1e-10 ...`,
/// `pair_style soft 1e6` in a unit box). `binsize_user` 0 means the default (half the cutoff);
/// `cutneighmax` 0 (no pair style) means no bins.
pub fn ghost_guard(
    domain: &crate::engine::system::domain::Domain,
    nlocal: usize,
    cutneighmax: f64,
    cutghost: f64,
    binsize_user: f64,
) -> CmdResult {
    let prd = domain.prd();
    let opt = if binsize_user > 0.0 {
        binsize_user
    } else {
        0.5 * cutneighmax
    };
    let inv = 1.0 / opt;
    // bins exist only with a pair style's neighbor lists (cutneighmax > 0)
    for (d, &len) in prd.iter().enumerate().filter(|_| cutneighmax > 0.0) {
        let nbin = if d == 2 && domain.dimension == 2 {
            1.0
        } else {
            ((len * inv) as i64).max(1) as f64
        };
        if opt * (1.0 / (len / nbin)) > CUT2BIN_RATIO {
            return Err(CmdError::new(format!(
                "Cannot use neighbor bins - box size << cutoff (the box is {len} long in {} and the neighbor cutoff {cutneighmax})",
                ["x", "y", "z"][d]
            )));
        }
    }
    let mut images: u128 = 1;
    for (d, &len) in prd.iter().enumerate().take(domain.dimension) {
        if domain.periodic(d) && len > 0.0 && cutghost > 0.0 {
            let need = (cutghost / len).ceil().min(1e15) as u128;
            images = images.saturating_mul(2 * need + 1);
        }
    }
    let ghosts = (nlocal as u128).saturating_mul(images - 1);
    // a ghost carries an owned atom's arrays and its source, parent and shift (`borders`
    // makes room for exactly its images, so this is what they take)
    alloc_guard(
        ghosts.min(u64::MAX as u128) as u64,
        crate::engine::system::atoms::BYTES_PER_ATOM + crate::engine::system::atoms::GHOST_BYTES,
        "run setup: ghost atoms (periodic images within the ghost cutoff)",
    )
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
