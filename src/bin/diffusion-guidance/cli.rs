//! Argument parsing (clap) and the error convention; `main.rs` dispatches.

use std::fmt;
use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use diffusion_guidance::format::field_grid::FieldGrid;
use diffusion_guidance::format::grid::{Grid, DEFAULT_AIC2, DEFAULT_XI0};

/// What went wrong, and which exit status it gets.
#[derive(Debug)]
pub enum CliError {
    /// Bad input: a missing file, malformed JSON, an invalid field or option. Exit status 2.
    Input(String),
    /// A computation or an output file failed. Exit status 1.
    Failed(String),
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Input(m) | CliError::Failed(m) => f.write_str(m),
        }
    }
}

impl CliError {
    /// A library error met while working on `what` (a file name or a description): input
    /// errors (the scenario, a guidance length) are bad input, the rest are failures.
    pub fn library(what: &str, e: diffusion_guidance::Error) -> CliError {
        use diffusion_guidance::Error as E;
        let message = format!("{what}: {e}");
        match e {
            E::Json { .. }
            | E::InvalidField { .. }
            | E::UnknownField { .. }
            | E::GuidanceLength { .. } => CliError::Input(message),
            E::NonFinite { .. } | E::EigenNotConverged { .. } | E::Optimizer { .. } => {
                CliError::Failed(message)
            }
        }
    }

    /// An output file that could not be written.
    pub fn write(path: &std::path::Path, e: std::io::Error) -> CliError {
        CliError::Failed(format!("cannot write {}: {e}", path.display()))
    }
}

/// Result alias of the tool.
pub type CliResult<T> = std::result::Result<T, CliError>;

/// Optimal guidance of mobile actuators controlling a 1D diffusion process with unknown
/// initial condition.
///
/// A scenario is a JSON file whose fields are all optional ({} is the paper's example);
/// a result file written by `solve` or `compare` is also accepted as a scenario. Where a
/// scenario argument is optional, leaving it out means the paper's example; `-` reads
/// standard input.
#[derive(Debug, Parser)]
#[command(name = "diffusion-guidance", version, about, long_about = None)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Solve AP (unknown initial condition), or P1 with the scenario's initial condition.
    Solve(SolveArgs),
    /// The paper's experiment: AP, then P1 at AP's worst-case initial condition.
    Compare(CompareArgs),
    /// The data of Figure 1: V(AP), V(P1) and the parked cost against ξ0 and a_IC².
    Sweep(SweepArgs),
    /// The closed loop under a result: t, ‖Z(t)‖, u(t), ξ(t) and z(x, t).
    Simulate(SimulateArgs),
    /// Recompute and draw the paper's Figures 1–3 as SVG; for a 2D scenario, the paths, field
    /// snapshots and ‖Z(t)‖ of its AP solution.
    ///
    /// A 1D scenario gets the paper's Figs. 1–3: fig1.svg (V(AP) and V(P1) against ξ0, from a
    /// sweep also written as CSV), fig2.svg (‖Z(t)‖ and ξ(t) at --at) and fig3.svg (z(x, t) at
    /// --at). A 2D scenario ("dimension": 2, any number of actuators) is solved as it is (AP
    /// from its own starts, with its own a_IC²) and gets fig2d-paths.svg (the paths and
    /// footprints over the worst-case z0), fig2d-field.svg (z(x, y, t) at t = 0, t_f/4, t_f/2
    /// and t_f on one colour scale) and fig2d-norm.svg (‖Z(t)‖ and the distance each actuator
    /// has travelled), with fig2d-result.json, the result drawn (as `solve --out` writes it,
    /// for `simulate`); --csv, --from-csv, --xi0, --aic2 and --at are for 1D only.
    Figures(FiguresArgs),
    /// The paper's method (fixed-step gradient descent) against ours, from the same start.
    Bench(BenchArgs),
    /// Print the scenario format as JSON: every field's key, symbol, meaning, unit, default
    /// and allowed range, the size limits and the sweep's default grid (what the page reads);
    /// with --results, the result files' fields instead.
    Schema(SchemaArgs),
}

#[derive(Debug, Args)]
pub struct SchemaArgs {
    /// Print the schema of the result files (solve, compare, sweep rows): every field's
    /// path, meaning and kind (absolute cost, relative, count, flag, …).
    #[arg(long)]
    pub results: bool,
}

/// Edits of the scenario read (`--set`, repeatable).
#[derive(Debug, Args, Clone, Default)]
pub struct Edits {
    /// Set a field of the scenario before it is used: PATH=VALUE with a JSON value, e.g.
    /// `--set modes=6 --set 'actuators[1].start=0.7' --set 'advection=[0.5,0]'` (an index one
    /// past a list's end appends; for a result file, its scenario). Repeatable, applied in
    /// order; the edited scenario is validated as any other.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
}

#[derive(Debug, Args)]
pub struct SolveArgs {
    /// Scenario or result JSON file; `-` for standard input; the paper's example if omitted.
    pub scenario: Option<String>,
    /// Solve P1 with the scenario's `initial_condition` instead of AP.
    #[arg(long)]
    pub known_ic: bool,
    /// Double the modes N (up to 64) and solve again until the mode error of the cost is at
    /// most --mode-tolerance relative.
    #[arg(long)]
    pub converged: bool,
    /// The relative mode error --converged asks for.
    #[arg(long, value_name = "REL", default_value_t = diffusion_guidance::analysis::accuracy::MODE_TOLERANCE, value_parser = positive)]
    pub mode_tolerance: f64,
    /// Run every start, also those that a symmetry of the scenario maps onto an earlier one
    /// (by default their solutions are the earlier ones' mapped): the baseline.
    #[arg(long)]
    pub every_start: bool,
    /// Stop a run when its cost changes by at most REL·(1 + |cost|) twice in a row (default
    /// 1e-10; the paper's rule is 1e-6 once).
    #[arg(long, value_name = "REL")]
    pub tolerance: Option<f64>,
    /// Stop a run after this many L-BFGS iterations (default 1000).
    #[arg(long, value_name = "N")]
    pub max_iterations: Option<usize>,
    /// Also start from the guidance of this result file (of `solve`, or the page's export; the
    /// same problem, intervals, actuators and dimension), labelled "warm start".
    #[arg(long, value_name = "RESULT.json")]
    pub warm_start: Option<String>,
    /// Write the result as JSON to this file (`-`: standard output, the summary then goes to
    /// standard error).
    #[arg(long, value_name = "RESULT.json")]
    pub out: Option<PathBuf>,
    /// Edits of the scenario.
    #[command(flatten)]
    pub edits: Edits,
}

/// A positive finite number.
fn positive(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err(format!("got {text:?}; allowed: a positive number")),
    }
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Scenario or result JSON file; `-` for standard input; the paper's example if omitted.
    pub scenario: Option<String>,
    /// Write both results and the gap as JSON to this file (`-`: standard output).
    #[arg(long, value_name = "FILE.json")]
    pub out: Option<PathBuf>,
    /// Edits of the scenario.
    #[command(flatten)]
    pub edits: Edits,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Base scenario (one actuator unless --grid) whose start and a_IC² are swept; the paper's example if
    /// omitted.
    pub scenario: Option<String>,
    /// Initial positions ξ0 as START:STOP:STEP (STOP included), or a comma-separated list.
    #[arg(long, value_name = "START:STOP:STEP", default_value = DEFAULT_XI0, value_parser = Grid::parse_xi0)]
    pub xi0: Grid,
    /// Values of a_IC², comma separated.
    #[arg(long, value_name = "LIST", default_value = DEFAULT_AIC2, value_parser = Grid::parse_aic2)]
    pub aic2: Grid,
    /// Sweep over fields instead of ξ0 and a_IC²: PATH=START:STOP:STEP (STOP included) or
    /// PATH=a,b,c, repeatable, the points the product of the grids (the first outermost),
    /// e.g. `--grid 'actuators[1].start=0.5:0.9:0.1' --grid ic_norm_squared=1,10`; on the
    /// square, `actuators[0].start[0]` and `actuators[0].start[1]`. Any team. The CSV has a
    /// column per grid, headed by its path, then v_ap,v_p1,v_stationary,iterations,seconds.
    #[arg(long, value_name = "PATH=GRID", value_parser = FieldGrid::parse, conflicts_with_all = ["xi0", "aic2"])]
    pub grid: Vec<FieldGrid>,
    /// Write the CSV to this file instead of standard output.
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Points solved at once, each on one thread [default: the number of cores]; 1 solves
    /// one point at a time with its starts spread over every core.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=256))]
    pub jobs: Option<u16>,
    /// Edits of the scenario.
    #[command(flatten)]
    pub edits: Edits,
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// A result of `solve` (or `compare`), `-` for standard input.
    pub result: String,
    /// For a `compare` result: which solution to simulate.
    #[arg(long, value_enum, default_value = "ap")]
    pub which: Which,
    /// Number of x points of the field z(x, t).
    #[arg(long, default_value_t = 51, value_name = "POINTS")]
    pub grid: usize,
    /// Output file; `.json` gives JSON, anything else CSV. Standard output (CSV) if omitted.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Edits of the scenario.
    #[command(flatten)]
    pub edits: Edits,
}

/// The default initial position of Figs. 2 and 3 (`figures --at`).
pub const DEFAULT_AT: f64 = 0.5;

#[derive(Debug, Args)]
pub struct FiguresArgs {
    /// Base scenario (one actuator in 1D); the paper's example if omitted.
    pub scenario: Option<String>,
    /// Directory for the figures (created if missing): fig1.svg, fig2.svg and fig3.svg, or
    /// for a 2D scenario fig2d-paths.svg, fig2d-field.svg, fig2d-norm.svg and
    /// fig2d-result.json.
    #[arg(long, value_name = "DIR", default_value = ".")]
    pub out_dir: PathBuf,
    /// Where to write the sweep behind Fig. 1 [default: DIR/sweep.csv].
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    /// Draw Fig. 1 from an existing sweep CSV instead of recomputing it.
    #[arg(long, value_name = "FILE.csv", conflicts_with = "csv")]
    pub from_csv: Option<PathBuf>,
    /// Initial positions ξ0 of the sweep, as for `sweep`.
    #[arg(long, value_name = "START:STOP:STEP", default_value = DEFAULT_XI0, value_parser = Grid::parse_xi0)]
    pub xi0: Grid,
    /// Values of a_IC², as for `sweep`; Fig. 2 shows each of them.
    #[arg(long, value_name = "LIST", default_value = DEFAULT_AIC2, value_parser = Grid::parse_aic2)]
    pub aic2: Grid,
    /// Initial position of Figs. 2 and 3.
    #[arg(long, default_value_t = DEFAULT_AT, value_name = "XI0")]
    pub at: f64,
    /// Edits of the scenario.
    #[command(flatten)]
    pub edits: Edits,
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Scenario; the paper's example if omitted.
    pub scenario: Option<String>,
    /// Iteration cap of the paper's method (each iteration costs K·m directional derivatives,
    /// about 0.15 s on the paper's example; it had not met its stopping rule after 20000).
    #[arg(long, default_value_t = 2_000, value_name = "N")]
    pub max_iterations: usize,
    /// Also write the measurements as JSON to this file.
    #[arg(long, value_name = "FILE.json")]
    pub out: Option<std::path::PathBuf>,
    /// Edits of the scenario.
    #[command(flatten)]
    pub edits: Edits,
}

/// Which solution of a `compare` result to simulate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Which {
    /// AP's optimum.
    Ap,
    /// P1's optimum.
    P1,
}
