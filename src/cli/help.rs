//! The help of every subcommand, derived by clap from the declarations below: each option with
//! its value, default and units, and an example per subcommand. The subcommands parse their
//! own arguments (`dmp run` takes lmp's single-dash options, `-var NAME V1 V2 …`, which clap
//! cannot express), so these declarations only render help; `tests` below checks that they
//! name exactly the options each parser accepts.
#![allow(dead_code)]

use clap::{Args, CommandFactory, Parser, Subcommand};

const TOP_AFTER: &str = "\
Without a subcommand dmp takes lmp's command line (single dash, as lmp):
  dmp -in deck.in [-var NAME V1 V2 ...] [-log FILE|none] [-screen FILE|none]
      [-echo none|screen|log|both] [-sf opt] [-skiprun] [-nocite] [--allow-shell]
      [--allow-write-anywhere]
  dmp < deck.in                         the deck from stdin
  dmp -restart2data in.restart out.data
  -in/-i FILE              input deck (default: stdin)
  -var/-v NAME V1 V2 ...   an index-style variable defined before the deck runs
  -log/-l FILE|none        log file (default log.lammps)
  -screen/-sc FILE|none    screen output to a file, or none (default: stdout)
  -echo/-e none|screen|log|both   echo input lines (default log)
  -sf/-suffix opt          the fast (SIMD) engine for every pair style with an opt loop
  -pk/-package NAME ...    accepted (no package options apply to dmp)
  -nocite/-nc              accepted and ignored (dmp prints no citations)
  -skiprun/-sr             run and minimize do nothing
  --allow-shell            let the deck run the shell command
  --allow-write-anywhere   let the deck write files outside the working folder (logs, dumps,
                           print files, write_data, write_restart); also DMP_ALLOW_WRITE_ANYWHERE=1
  -help/-h/--help          this text
Every lmp option is also accepted with two dashes (--var, --log, ...).

Examples:
  dmp -in decks/examples/cavity_flow.in -var nsteps 200 -log none
  dmp run decks/examples/cavity_flow.in      the same, modern form
  dmp check my.in                            what dmp would refuse, with file:line
  dmp study miniusp2 --quick                 the main job in its test setting (seconds)
  dmp help run                               the options of one subcommand
  dmp help pair                              the pair styles dmp knows (also: bond fix compute
                                             command input)";

/// The `dmp` command line, as clap renders its help.
#[derive(Parser, Debug)]
#[command(
    name = "dmp",
    version,
    about = "Runs LAMMPS input decks (SPH + lattice-spring solids) on a native engine, and checks itself against LAMMPS",
    after_help = TOP_AFTER,
    disable_help_subcommand = true
)]
pub struct Cli {
    #[command(subcommand)]
    pub cmd: Cmd,
}

#[derive(Subcommand, Debug)]
pub enum Cmd {
    /// Run a deck on the native engine (or on the reference LAMMPS with --engine lammps)
    Run(RunHelp),
    /// Check a deck without running it: unknown commands and styles, wrong argument counts,
    /// undefined variables, each with file:line
    Check(CheckHelp),
    /// List every supported command, style, fix and compute with a one-line doc
    Styles(StylesHelp),
    /// Run a deck on both engines (or read outputs you have) and compare thermo and dumps
    Compare(CompareHelp),
    /// Rewrite pre-2020 USER-SPH names (atom_style meso, fix meso, ...) to current ones
    Upgrade(UpgradeHelp),
    /// Post-process a study run: release profile, shear rate, phi* fits, mid-plane velocity
    #[command(subcommand)]
    Analyze(AnalyzeHelp),
    /// The main job: the coarse mini-USP II tablet dissolution end to end, with analysis
    Study(StudyHelp),
    /// Convert a binary restart file (dmp's or lmp's) to a data file
    Restart2data(Restart2dataHelp),
    /// Help on a subcommand, or the styles of one kind (pair bond fix compute command input)
    Help(TopicHelp),
}

#[derive(Args, Debug)]
#[command(after_help = "\
The lmp spellings -var/-v, -log/-l, -screen/-sc, -echo/-e, -sf/-suffix, -skiprun/-sr,
-nocite/-nc and -in/-i work too. Outputs (log.lammps, dumps, fix files) go where the deck
names them, relative to the current folder, as with lmp. A run longer than a few seconds
prints a progress line (step, % done, atom-steps/s, ETA) to stderr every 10 s when stderr
is not a terminal (DMP_PROGRESS=SECONDS sets the interval, DMP_PROGRESS=off silences it).

Examples:
  dmp run decks/examples/cavity_flow.in -var nsteps 200
  dmp run deck.in --var scale 2 --log none -sf opt
  dmp run --engine lammps --np 4 deck.in -var scale 1     (needs scripts/install-lammps)
  dmp run --engine lammps --launcher 'srun -n @n@' --np 144 deck.in")]
pub struct RunHelp {
    /// The input deck (or -in DECK)
    #[arg(value_name = "DECK")]
    deck: Option<String>,
    /// Define an index-style variable before the deck runs (repeatable; lmp: -var, -v)
    #[arg(long, value_names = ["NAME", "VALUE"], num_args = 2..)]
    var: Vec<String>,
    /// Log file, or none [default: log.lammps]
    #[arg(long, value_name = "FILE|none")]
    log: Option<String>,
    /// Screen output to a file, or none [default: stdout]
    #[arg(long, value_name = "FILE|none")]
    screen: Option<String>,
    /// Echo input lines to none, screen, log or both [default: log]
    #[arg(long, value_name = "WHERE")]
    echo: Option<String>,
    /// Accelerator suffix: opt runs every pair style that has one on the SIMD loop
    /// [default: none, the exact LAMMPS-order loops] (lmp: -sf)
    #[arg(long, value_name = "opt")]
    suffix: Option<String>,
    /// run and minimize commands do nothing (lmp: -skiprun)
    #[arg(long)]
    skiprun: bool,
    /// Accepted and ignored (lmp: -nocite)
    #[arg(long)]
    nocite: bool,
    /// Let the deck run the shell command (off by default: a deck may come from anyone)
    #[arg(long)]
    allow_shell: bool,
    /// native: this program; lammps: the reference LAMMPS on the same deck (needs
    /// scripts/install-lammps, or --lmp) [default: native]
    #[arg(long, value_name = "native|lammps")]
    engine: Option<String>,
    /// With --engine lammps: MPI ranks (under the venv's mpirun, or --launcher) [default: 1,
    /// no mpirun]
    #[arg(long, value_name = "N")]
    np: Option<u32>,
    /// With --engine lammps: launcher template, @n@ replaced by --np (e.g. 'srun -n @n@')
    /// [default: the venv's mpirun -np @n@]
    #[arg(long, value_name = "TEMPLATE")]
    launcher: Option<String>,
    /// With --engine lammps: the lmp binary [default: $DMP_LMP, then .lammps/bin/lmp, then
    /// lmp on PATH]
    #[arg(long, value_name = "PATH")]
    lmp: Option<String>,
}

#[derive(Args, Debug)]
#[command(after_help = "\
Reads every deck as a run would (variables, loops, include files, if/jump) but creates no
atoms and runs nothing. Reports each command or style dmp does not support, a wrong number
of arguments, a variable used before it is defined, an unknown hybrid sub-style, with the
file, line and offending word, and a suggestion where a known name is close.
Exit: 0 when every deck is OK, 1 when a problem was found.

Example:
  dmp check decks/miniusp2/miniusp2.in tests/decks/equiv/cavity.in
  dmp check deck.in -var scale 2")]
pub struct CheckHelp {
    /// One or more decks
    #[arg(value_name = "DECK", required = true)]
    decks: Vec<String>,
    /// A variable the command line would define (repeatable; also -var, -v): its name then
    /// counts as defined
    #[arg(long, value_names = ["NAME", "VALUE"], num_args = 2..)]
    var: Vec<String>,
}

#[derive(Args, Debug)]
#[command(after_help = "Example:\n  dmp styles | grep sph")]
pub struct StylesHelp {}

#[derive(Args, Debug)]
#[command(after_help = "\
Runs the deck on the native engine and on the reference LAMMPS (install it once with
scripts/install-lammps, or give --lmp), each in a temporary copy of the deck's folder, and
compares every thermo column of every run and every dump file both wrote (atoms matched by
id). A value passes if |a-b| <= atol or |a-b| <= rtol * (the column's largest magnitude:
over the run for thermo, over the snapshot for dumps). Pre-2020 USER-SPH decks are upgraded
for LAMMPS on the fly. Exit: 0 within tolerance, 1 not, 2 when an engine failed or the
outputs cannot be compared.

Examples:
  dmp compare tests/decks/equiv/cavity.in
  dmp compare deck.in --np 2 --rtol 1e-8 --json report.json
  dmp compare deck.in --var-lmp nsteps 100 --var-native nsteps 100
  dmp compare --logs a/log.lammps b/log.lammps --dumps 'a/dump.*' 'b/dump.*'
  dmp compare long.in --stats --windows 8          (chaotic runs: window means)
  dmp compare --logs a/log.lammps b/log.lammps --window-time 0.5
                                                   (many short runs: windows of 0.5 time units)
  dmp compare deck.in --sf opt                     (the fast engine against lmp)")]
pub struct CompareHelp {
    /// The deck to run on both engines (or -in DECK)
    #[arg(value_name = "DECK")]
    deck: Option<String>,
    /// A variable for both engines (repeatable; also -var, -v)
    #[arg(long, value_names = ["NAME", "VALUE"], num_args = 2..)]
    var: Vec<String>,
    /// A variable for the native engine only (repeatable)
    #[arg(long, value_names = ["NAME", "VALUE"], num_args = 2..)]
    var_native: Vec<String>,
    /// A variable for LAMMPS only (repeatable)
    #[arg(long, value_names = ["NAME", "VALUE"], num_args = 2..)]
    var_lmp: Vec<String>,
    /// The reference lmp [default: $DMP_LMP, then .lammps/bin/lmp, then lmp on PATH]
    #[arg(long, value_name = "PATH")]
    lmp: Option<String>,
    /// The native binary [default: $DMP_NATIVE, else this dmp]
    #[arg(long, value_name = "PATH")]
    native: Option<String>,
    /// MPI ranks for LAMMPS (under the venv's mpirun) [default: 1, no mpirun]
    #[arg(long, value_name = "N")]
    np: Option<u32>,
    /// Relative tolerance, of the column's largest magnitude [default: 1e-10]
    #[arg(long, value_name = "R")]
    rtol: Option<f64>,
    /// Absolute tolerance, in the column's units [default: 0]
    #[arg(long, value_name = "A")]
    atol: Option<f64>,
    /// Also write the report as JSON to FILE
    #[arg(long, value_name = "FILE")]
    json: Option<String>,
    /// Compare window means and standard deviations instead of step by step
    #[arg(long)]
    stats: bool,
    /// With --stats: windows per run [default: 4]
    #[arg(long, value_name = "W")]
    windows: Option<usize>,
    /// Join the thermo rows of all runs (the repeated row at each run boundary dropped; a
    /// reset_timestep back starts a new part) and compare means and standard deviations in
    /// windows of N steps, aligned to multiples of N, over the steps both logs cover
    #[arg(long, value_name = "N", conflicts_with = "window_time")]
    window_steps: Option<u64>,
    /// As --window-steps, in windows of T time units (the Time column: thermo keyword time)
    #[arg(long, value_name = "T")]
    window_time: Option<f64>,
    /// With --window-steps/--window-time: a window's mean or sd agrees within tolerance or
    /// within K pooled standard deviations, |a-b| <= K*sqrt((sd_a^2+sd_b^2)/2) [default: 2]
    #[arg(long, value_name = "K")]
    spread: Option<f64>,
    /// Keep both run folders in DIR (must be new or empty) [default: temporary, removed]
    #[arg(long, value_name = "DIR")]
    keep: Option<String>,
    /// Compare two logs you already have (no deck)
    #[arg(long, value_names = ["A", "B"], num_args = 2)]
    logs: Vec<String>,
    /// Compare two dumps or dump patterns ('dump.*'); repeatable
    #[arg(long, value_names = ["A", "B"], num_args = 2)]
    dumps: Vec<String>,
    /// Run the native side on the opt engine (dmp -sf opt): agreement to rounding, so the
    /// default rtol becomes 1e-8 [default: the exact engine]
    #[arg(long, value_name = "opt")]
    sf: Option<String>,
}

#[derive(Args, Debug)]
#[command(after_help = "\
Renames (each printed to stderr with its line): atom_style meso -> sph, fix meso -> sph,
fix meso/stationary -> sph/stationary, set meso/rho|meso/e|meso/cv -> sph/rho|sph/e|sph/cv,
compute meso/rho/atom -> sph/rho/atom (and meso_rho/atom, meso_e/atom, ...). Comments and
layout are kept.

Example:
  dmp upgrade old.in -o new.in")]
pub struct UpgradeHelp {
    /// The deck to upgrade
    #[arg(value_name = "DECK")]
    deck: String,
    /// Write the upgraded deck to FILE [default: stdout]
    #[arg(short, long, value_name = "FILE")]
    output: Option<String>,
}

#[derive(Subcommand, Debug)]
#[command(after_help = "\
FILE: a fix ave/time file, a log (log.lammps of lmp or dmp) or a CSV with a header line.
Every analysis writes CSV and PNG + SVG plots into --out (default: the current folder).")]
pub enum AnalyzeHelp {
    /// Released fraction, released mass and undissolved particles against t and tau = t/t0,
    /// and the paper's four release stages
    Release(Analysis<ReleaseHelp>),
    /// Shear rate on the tablet particles from the SPH velocity gradient of the fluid around
    Shear(Analysis<ShearHelp>),
    /// Mass flow phi* per run, phi* = eps D^alpha per X, Pe = N d^2/D, the X that matches an
    /// experiment
    Fit(Analysis<FitHelp>),
    /// Time-averaged fluid velocity on the vertical mid-plane of the stirred vessel
    Midplane(Analysis<MidplaneHelp>),
    /// Time to the same released fraction against a reference (colon / mini-USP II), on one
    /// tau axis
    Ratio(Analysis<RatioHelp>),
}

// An analysis: its own options (`T`, with its after-help), then `--out`, which every one has.
#[derive(Args, Debug)]
pub struct Analysis<T: Args> {
    #[command(flatten)]
    own: T,
    /// Output folder [default: .]
    #[arg(long, value_name = "DIR")]
    out: Option<String>,
}

/// `--mass` of the analyses that turn released fractions into kg.
#[derive(Args, Debug)]
pub struct DrugMass {
    /// Drug mass of the tablet, in kg [default: 566e-6]
    #[arg(long, value_name = "KG")]
    mass: Option<f64>,
}

#[derive(Args, Debug)]
#[command(after_help = "\
FILEs as for dmp analyze release. t0 (of tau = t/t0) is the reference's: the time it
reaches 95 %, or --t0. --at-tau T compares at the reference's released fraction at tau = T
(the paper: tau = 1, about 13.5x for PEG and 20x for Maltose). Writes ratio.csv and
ratio.png/.svg (every curve against tau, log axis, the ratios marked).

Example:
  dmp analyze ratio --ref mini-USP usp/release.txt --run PEG peg/release.txt \\
                    --run Maltose mal/release.txt --at 0.5 --out ratio")]
pub struct RatioHelp {
    /// The reference release (the mini-USP II): a name and a file
    #[arg(long = "ref", value_names = ["NAME", "FILE"], num_args = 2)]
    reference: Vec<String>,
    /// A release to compare (repeatable): a name and a file
    #[arg(long, value_names = ["NAME", "FILE"], num_args = 2)]
    run: Vec<String>,
    /// Released fractions to compare at (comma list) [default: 0.5]
    #[arg(long, value_name = "F")]
    at: Option<String>,
    /// Compare at the reference's released fraction at this tau instead
    #[arg(long, value_name = "T")]
    at_tau: Option<f64>,
    /// t0 of tau = t/t0, in s [default: the reference's 95 % time, else its end]
    #[arg(long, value_name = "S")]
    t0: Option<f64>,
}

#[derive(Args, Debug)]
#[command(after_help = "\
Columns are found by name: time (v_time, Time, time, t, t_s), released fraction
(v_released, released, released_fraction), undissolved count (c_ntab, ntab, undissolved).
The paper's four release stages (linear; slower linear; detachment burst; fragments) are
found from changes of the release rate by 25 % (src/analyze/release.rs): their start times
are printed, marked on the plot and written as release.csv's stage column. The plot's
subtitle names the run's parameters from a command.txt beside FILE (dmp study writes one).

Example:
  dmp analyze release study-miniusp2-20260101-120000/release.txt --out plots")]
pub struct ReleaseHelp {
    /// The release series (fix ave/time file, log or CSV)
    #[arg(value_name = "FILE")]
    file: String,
    /// t0 of tau = t/t0, in s [default: the time 95 % is released, else the end of the run]
    #[arg(long, value_name = "S")]
    t0: Option<f64>,
    #[command(flatten)]
    mass: DrugMass,
}

#[derive(Args, Debug)]
#[command(after_help = "\
The dump needs id, type, x y z and vx vy vz columns (dump custom).

Example:
  dmp analyze shear 'shear.dump' --tablet-type 4 --fluid-type 1 --dt 1.8e-4 --out plots")]
pub struct ShearHelp {
    /// Text dumps (a pattern with * is allowed)
    #[arg(value_name = "DUMP", required = true)]
    dumps: Vec<String>,
    /// Atom type(s) of the tablet, comma-separated [default: 4]
    #[arg(long, value_name = "T[,T]")]
    tablet_type: Option<String>,
    /// Atom type(s) of the fluid, comma-separated [default: 1]
    #[arg(long, value_name = "T[,T]")]
    fluid_type: Option<String>,
    /// Kernel support, in the dump's length units [default: the run's fluid/fluid SPH h, from
    /// the pair_coeff in the log.lammps beside the dump or the study deck's hF = 2.45e-3 x scale
    /// of its command.txt; without either, 2.45 x the first snapshot's median fluid spacing]
    #[arg(long, value_name = "H")]
    h: Option<f64>,
    /// Tablet particles with fewer fluid neighbours are skipped [default: 6]
    #[arg(long, value_name = "N")]
    min_neigh: Option<usize>,
    /// Timestep, in s, for dumps without a time column [default: none]
    #[arg(long, value_name = "S")]
    dt: Option<f64>,
    /// t0, in s, for the tau = t/t0 column [default: none]
    #[arg(long, value_name = "S")]
    t0: Option<f64>,
}

#[derive(Args, Debug)]
#[command(after_help = "\
Every run's mass flow phi* and Pe = N d^2/D are printed and written (fit_points.csv), a
single --run included. The fit phi* = eps D^alpha is made per X with runs at two or more
different D (fit.csv, fit.png); an X with one D only is said to have no fit.

Example:
  dmp analyze fit --run 0.35 1e-4 a/release.txt --run 0.35 1e-5 b/release.txt --out fit")]
pub struct FitHelp {
    /// One run: its X, its D in m^2/s and its release file (repeatable)
    #[arg(long, value_names = ["X", "D", "FILE"], num_args = 3)]
    run: Vec<String>,
    /// A CSV of points with X, D and phi (kg/s) columns
    #[arg(long, value_name = "CSV")]
    points: Option<String>,
    #[command(flatten)]
    mass: DrugMass,
    /// Paddle speed, in rev/min [default: 50]
    #[arg(long, value_name = "N")]
    rpm: Option<f64>,
    /// Paddle diameter, in m [default: 0.03]
    #[arg(long, value_name = "M")]
    d: Option<f64>,
    /// The experimental point: Peclet number and mass flow in kg/s [default: 9.15e5 8.29e-9]
    #[arg(long, value_names = ["PE", "PHI"], num_args = 2)]
    exp: Vec<f64>,
}

#[derive(Args, Debug)]
#[command(after_help = "\
Example:
  dmp analyze midplane 'midplane.dump' --from 2.0 --bin 0.003 --out piv")]
pub struct MidplaneHelp {
    /// Text dumps of the mid-plane fluid particles (midplane.dump of decks/validation/stirred.in)
    #[arg(value_name = "DUMP", required = true)]
    dumps: Vec<String>,
    /// Average the snapshots from this time, in s [default: the second half of the snapshots]
    #[arg(long, value_name = "S")]
    from: Option<f64>,
    /// Bin size of the (r, z) grid, in m [default: 0.003]
    #[arg(long, value_name = "M")]
    bin: Option<f64>,
    /// Timestep, in s, for dumps without a time column [default: none]
    #[arg(long, value_name = "S")]
    dt: Option<f64>,
}

#[derive(Args, Debug)]
#[command(after_help = "\
Runs the embedded deck (decks/miniusp2/miniusp2.in) in a child dmp with a progress bar on a
terminal, or a progress line every 10 s otherwise, and writes into DIR only: release.csv/.png/
.svg, shear.csv/.png/.svg, ovito.dump (OVITO), paraview/ovito.pvd (the same snapshots as VTK
files for ParaView), shear.dump, release.txt, summary.txt, command.txt, the deck and
log.lammps. The default run takes about 4-5 minutes on 2 cores (after the
build); --quick a few seconds. Restart files go into DIR/restart at the spin-up's end and at
every chunk's start; a job stopped by SIGTERM/SIGINT (exit status 3), a crash or a kill goes
on with --resume DIR and ends with the outputs of an uninterrupted job (one stopped in its
spin-up, before the first restart file, is run again from the beginning). It runs on the fast
engine (-sf opt) unless --exact. `dmp study batch` runs a series of such jobs (every
combination of --scales, --D, --X, --rpm lists) with a summary table: dmp study batch --help.

Examples:
  dmp study miniusp2
  dmp study miniusp2 --quick --out /tmp/q
  dmp study batch --scales 4,3 --D 1e-4,2e-4,4e-4 --X 0.35,0.85 --until-released 0.9 --out series
  dmp study miniusp2 --scale 2 --time 8 --rpm 100 --var lost error
  dmp study miniusp2 --resume study-miniusp2-20260101-120000")]
pub struct StudyHelp {
    /// The study to run (the only one embedded) [default: miniusp2]
    #[arg(value_name = "STUDY")]
    study: Option<String>,
    /// Output folder [default: study-miniusp2-YYYYMMDD-HHMMSS]
    #[arg(long, value_name = "DIR")]
    out: Option<String>,
    /// The test-suite setting: scale 4, 0.01 s spin-up, 0.02 s dissolution
    #[arg(long)]
    quick: bool,
    /// Particle spacing as a multiple of the paper's (2 mm x S); the timestep is 6e-5 s x S
    /// [default: 3, about 21,000 particles]
    #[arg(long, value_name = "S")]
    scale: Option<f64>,
    /// Time with the tablet, in s [default: 4]
    #[arg(long, value_name = "T")]
    time: Option<f64>,
    /// Spin-up time of the fluid before the tablet is added, in s [default: 0.5]
    #[arg(long, value_name = "T")]
    spinup: Option<f64>,
    /// Diffusion coefficient of the drug, in m^2/s [default: 1e-4]
    #[arg(long = "D", value_name = "D")]
    d: Option<f64>,
    /// Solubility threshold X: tablet bonds break below this concentration [default: 0.35]
    #[arg(long = "X", value_name = "X")]
    x: Option<f64>,
    /// Paddle speed, in rev/min [default: 50]
    #[arg(long, value_name = "N")]
    rpm: Option<f64>,
    /// Stop after the chunk at which this fraction of the drug is released (--time is then
    /// the longest the run may go)
    #[arg(long, value_name = "F")]
    until_released: Option<f64>,
    /// Another deck variable (repeatable; also -var)
    #[arg(long, value_names = ["NAME", "VALUE"], num_args = 2)]
    var: Vec<String>,
    /// No progress bar or progress lines
    #[arg(long)]
    no_progress: bool,
    /// The exact (LAMMPS-order) engine instead of the fast one
    #[arg(long)]
    exact: bool,
    /// The fast engine (-sf opt) [the default]
    #[arg(long)]
    opt: bool,
    /// Continue the stopped job in DIR from its latest restart file, with its own settings
    #[arg(long, value_name = "DIR")]
    resume: Option<String>,
    /// Test hook: stop the run as SIGTERM does once the dissolution reaches this step
    #[arg(long, value_name = "STEPS")]
    stop_after: Option<u64>,
}

#[derive(Args, Debug)]
#[command(after_help = "Example:\n  dmp restart2data run.restart run.data")]
pub struct Restart2dataHelp {
    /// The binary restart file
    #[arg(value_name = "IN")]
    input: String,
    /// The data file to write
    #[arg(value_name = "OUT")]
    output: String,
}

#[derive(Args, Debug)]
pub struct TopicHelp {
    /// A subcommand (run, check, compare, ..., analyze release) or a style kind (pair, bond,
    /// fix, compute, command, input)
    #[arg(value_name = "TOPIC")]
    topic: Vec<String>,
}

/// The subcommand names, for dispatch and suggestions.
pub fn subcommands() -> Vec<String> {
    Cli::command()
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .collect()
}

/// The analyses of `dmp analyze`.
pub fn analyses() -> Vec<String> {
    Cli::command()
        .find_subcommand("analyze")
        .map(|a| {
            a.get_subcommands()
                .map(|c| c.get_name().to_string())
                .collect()
        })
        .unwrap_or_default()
}

/// The long help of `dmp` (path empty) or of a subcommand path (`["analyze", "release"]`).
/// None when the path names no subcommand.
pub fn render(path: &[&str]) -> Option<String> {
    let mut cmd = Cli::command();
    cmd.build();
    let mut c = &mut cmd;
    for p in path {
        c = c.find_subcommand_mut(p)?;
    }
    Some(wrap(&c.render_long_help().to_string(), 96).replace("@n@", "{n}"))
}

/// Wrap lines longer than `width` at spaces, continuing with the line's own indent, or under
/// the description of a `  name   description` list entry (clap wraps only with its
/// terminal-size feature).
fn wrap(text: &str, width: usize) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let lead = line.len() - line.trim_start().len();
        // a list entry: an indented word, then two or more spaces, then its description
        let body = &line[lead..];
        let hang = body
            .find("  ")
            .filter(|&k| lead > 0 && !body[..k].contains(' '))
            .and_then(|k| body[k..].find(|c| c != ' ').map(|d| lead + k + d))
            .filter(|&h| h < width / 2);
        let mut indent = lead;
        let mut cur = String::new();
        let mut first = true;
        for w in line.trim_start().split(' ') {
            if !cur.is_empty() && indent + cur.len() + 1 + w.len() > width {
                out.push_str(&format!("{:indent$}{cur}\n", ""));
                cur.clear();
                if first {
                    first = false;
                    if let Some(h) = hang {
                        indent = h;
                    }
                }
            }
            if !cur.is_empty() {
                cur.push(' ');
            }
            cur.push_str(w);
        }
        out.push_str(&format!("{:indent$}{cur}\n", ""));
    }
    out
}

/// The long options (`--name`) a subcommand declares.
pub fn long_options(path: &[&str]) -> Vec<String> {
    let mut cmd = Cli::command();
    cmd.build();
    let mut c = &cmd;
    for p in path {
        match c.find_subcommand(p) {
            Some(s) => c = s,
            None => return vec![],
        }
    }
    c.get_arguments()
        .filter_map(|a| a.get_long())
        .filter(|l| !matches!(*l, "help" | "version"))
        .map(String::from)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    fn sorted(mut v: Vec<String>) -> Vec<String> {
        v.sort();
        v
    }
    fn names(o: &[(&str, usize)]) -> Vec<String> {
        sorted(o.iter().map(|x| x.0.to_string()).collect())
    }
    #[test]
    fn declarations_match_the_parsers() {
        Cli::command().debug_assert();
        use crate::analyze as an;
        let parsers: [(&[&str], &[(&str, usize)]); 6] = [
            (&["study"], an::study::OPTIONS),
            (&["analyze", "release"], an::release::OPTIONS),
            (&["analyze", "shear"], an::shear::OPTIONS),
            (&["analyze", "fit"], an::fit::OPTIONS),
            (&["analyze", "midplane"], an::midplane::OPTIONS),
            (&["analyze", "ratio"], an::ratio::OPTIONS),
        ];
        for (path, options) in parsers {
            assert_eq!(sorted(long_options(path)), names(options), "{path:?}");
        }
        assert_eq!(
            sorted(long_options(&["compare"])),
            sorted(
                crate::compare::cli::OPTIONS
                    .iter()
                    .filter_map(|o| o.strip_prefix("--"))
                    .map(String::from)
                    .collect()
            )
        );
        // dmp run: lmp's options in their two-dash form, and --engine's
        let mut run: Vec<String> = super::super::LMP_LONG
            .iter()
            .map(|s| s.to_string())
            .collect();
        run.extend(
            crate::compare::run_lammps::OPTIONS
                .iter()
                .map(|s| s.trim_start_matches('-').to_string()),
        );
        assert_eq!(sorted(long_options(&["run"])), sorted(run));
        assert_eq!(analyses(), ["release", "shear", "fit", "midplane", "ratio"]);
    }
    #[test]
    fn every_option_has_a_doc() {
        let mut cmd = Cli::command();
        cmd.build();
        fn walk(c: &clap::Command, path: &str) {
            for a in c.get_arguments() {
                if a.get_id() == "help" || a.get_id() == "version" {
                    continue;
                }
                assert!(a.get_help().is_some(), "{path} {}: no help", a.get_id());
            }
            for s in c.get_subcommands() {
                if s.get_name() != "help" {
                    assert!(s.get_about().is_some(), "{path} {}: no about", s.get_name());
                    walk(s, &format!("{path} {}", s.get_name()));
                }
            }
        }
        walk(&cmd, "dmp");
    }
}
