//! `dmp`: lmp-compatible command line plus dmp's subcommands (see `dmp::cli`).
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    std::process::exit(dmp::cli::main_with(args));
}
