//! What the integration tests share.

use std::path::Path;

/// A run's `log.lammps` without the lines that carry timings, the thread count (the banner)
/// or the memory use: what two runs that must agree byte for byte are compared on.
pub fn log_body(dir: &Path) -> String {
    let s = std::fs::read_to_string(dir.join("log.lammps")).expect("log");
    s.lines()
        .filter(|l| {
            let t = l.trim_start();
            !(l.starts_with("Loop time")
                || (l.starts_with("dmp ") && l.contains("not LAMMPS"))
                || l.contains("CPU =")
                || l.contains("Performance")
                || l.contains("CPU use")
                || l.contains("Total wall time")
                || l.contains('|')
                || t.starts_with("Per MPI rank memory"))
        })
        .collect::<Vec<_>>()
        .join("\n")
}
