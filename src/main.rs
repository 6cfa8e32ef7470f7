//! `dmp`: lmp-compatible command line plus dmp's subcommands (see `dmp::cli`).
fn main() {
    // A closed pipe (`dmp styles | head -1`) ends dmp quietly, as it does other Unix tools,
    // instead of a panic of the next print.
    // SAFETY: setting a signal's disposition to its default before any thread starts
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // The main thread is worker 0 of rayon's global pool (RAYON_NUM_THREADS still sets the
    // count): the serial parts of a step run on it and every parallel split is a local push
    // that the other workers steal, instead of an injection from outside the pool with the
    // main thread asleep and N workers (one too many for N cores) spinning beside it.
    let _ = rayon::ThreadPoolBuilder::new()
        .use_current_thread()
        .build_global();
    let args: Vec<String> = std::env::args().skip(1).collect();
    std::process::exit(dmp::cli::main_with(args));
}
