//! The `cdpr` command line: one file per subcommand, each a thin layer over [`crate::core`].
//!
//! Every command parses its flags into core types, calls the core, and prints a table (default) or
//! JSON (`--json`, keys documented in docs/reference.md). Bad input — a malformed number, a wrong count, NaN,
//! an unknown robot or file, an infeasible problem — ends with one line on stderr and exit status 2;
//! an internal failure with status 1.

pub mod args;
mod cable;
mod cable_model;
mod fk;
mod grasp;
pub(crate) mod output;
mod plan;
mod robot;
pub mod simulate;
#[cfg(feature = "gui")]
mod snapshot;
pub mod solve;
mod sweep;
pub mod task_args;
pub mod trajectory;
#[cfg(feature = "gui")]
mod view;
mod workspace;
mod workspace_merge;
#[cfg(feature = "gui")]
mod workspace_png;

use std::fmt;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub use args::{parse_list, RobotArg};

/// Cable-driven parallel robots: kinematics, tensions, grasping, workspace, 3D view.
#[derive(Debug, Parser)]
#[command(name = "cdpr", version, about, long_about = None)]
pub struct Cli {
    /// What to do (no subcommand: open the viewer on the seed robot).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Inverse kinematics and tension distribution at one pose.
    Solve(solve::SolveArgs),
    /// Forward kinematics: the pose for given cable lengths.
    Fk(fk::FkArgs),
    /// Contact forces of the parallel gripper holding an object.
    Grasp(grasp::GraspArgs),
    /// Every cable's tension along a line through a pose (x, y or z sweep).
    Sweep(sweep::SweepArgs),
    /// Time a path of poses (quintic, trapezoid, s-curve or time-optimal) and sample it.
    Trajectory(Box<trajectory::TrajectoryArgs>),
    /// The wrench-feasible workspace over a grid (CSV, PLY or JSON; optional PNG).
    Workspace(workspace::WorkspaceArgs),
    /// Join the CSV shards of `workspace --shard K/N` into the one unsharded CSV.
    WorkspaceMerge(workspace_merge::WorkspaceMergeArgs),
    /// Forward dynamics on elastic cables under a winch controller (a planned trajectory or a held pose).
    Simulate(Box<simulate::SimulateArgs>),
    /// One cable on its own: Irvine's elastic catenary between two points.
    Cable(cable::CableArgs),
    /// A collision-free path among obstacles from a start to a goal, timed time-optimal.
    Plan(Box<plan::PlanCommandArgs>),
    /// List, show or check robot models.
    #[command(subcommand)]
    Robot(robot::RobotCommand),
    /// Write the 3D picture of the robot at a pose to a PNG (no window needed).
    #[cfg(feature = "gui")]
    Snapshot(snapshot::SnapshotArgs),
    /// Open the interactive viewer window (the default when no subcommand is given).
    #[cfg(feature = "gui")]
    View(view::ViewArgs),
}

/// A failure of a command: what to print and which exit status to give.
#[derive(Debug)]
pub struct CliError {
    /// 2 for bad input or an infeasible problem, 1 for an internal failure.
    pub code: u8,
    /// One line for stderr.
    pub message: String,
}

impl CliError {
    /// Bad input (exit status 2).
    pub fn input(message: impl Into<String>) -> Self {
        Self {
            code: 2,
            message: message.into(),
        }
    }

    /// Internal failure (exit status 1).
    pub fn internal(message: impl Into<String>) -> Self {
        Self {
            code: 1,
            message: message.into(),
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl From<crate::core::Error> for CliError {
    fn from(e: crate::core::Error) -> Self {
        Self::input(e.to_string())
    }
}

/// Result of a command.
pub type CliResult = Result<(), CliError>;

/// Runs a parsed command line.
pub fn run(cli: Cli) -> CliResult {
    match cli.command {
        Some(Command::Solve(a)) => solve::run(&a),
        Some(Command::Fk(a)) => fk::run(&a),
        Some(Command::Grasp(a)) => grasp::run(&a),
        Some(Command::Robot(c)) => robot::run(&c),
        Some(Command::Workspace(a)) => workspace::run(&a),
        Some(Command::WorkspaceMerge(a)) => workspace_merge::run(&a),
        Some(Command::Sweep(a)) => sweep::run(&a),
        Some(Command::Simulate(a)) => simulate::run(&a),
        Some(Command::Trajectory(a)) => trajectory::run(&a),
        Some(Command::Cable(a)) => cable::run(&a),
        Some(Command::Plan(a)) => plan::run(&a),
        #[cfg(feature = "gui")]
        Some(Command::Snapshot(a)) => snapshot::run(&a),
        #[cfg(feature = "gui")]
        Some(Command::View(a)) => view::run(&a),
        #[cfg(feature = "gui")]
        None => view::run(&view::ViewArgs::default()),
        #[cfg(not(feature = "gui"))]
        None => Err(CliError::input(
            "no command given; try `cdpr solve --position 0,0,1 --wrench 0,0,-1470,0,0,0` or `cdpr --help`",
        )),
    }
}

/// A fresh private (0700) runtime folder set as `XDG_RUNTIME_DIR` when none usable is set;
/// dropping it removes the folder. Called before any thread starts.
fn private_runtime_dir() -> Option<tempfile::TempDir> {
    let usable = std::env::var_os("XDG_RUNTIME_DIR")
        .map(std::path::PathBuf::from)
        .is_some_and(|p| p.is_absolute() && p.is_dir());
    if usable {
        return None;
    }
    let dir = tempfile::Builder::new()
        .prefix("cdpr-runtime-")
        .tempdir()
        .ok()?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        std::fs::set_permissions(dir.path(), std::fs::Permissions::from_mode(0o700)).ok()?;
    }
    std::env::set_var("XDG_RUNTIME_DIR", dir.path());
    Some(dir)
}

/// Parses `std::env::args`, runs, prints an error line, and returns the exit status.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return parse_error(&e),
    };
    // The viewer handles SIGINT/SIGTERM itself (it writes its frame statistics and closes); every
    // other command removes its temporary files and exits with 128 + the signal.
    #[cfg(feature = "gui")]
    let viewer = matches!(cli.command, None | Some(Command::View(_)));
    #[cfg(not(feature = "gui"))]
    let viewer = cli.command.is_none();
    if viewer {
        crate::atomic_file::signals_handled_by_caller();
    } else {
        crate::atomic_file::remove_on_signal();
    }
    // Mesa's Vulkan drivers print "XDG_RUNTIME_DIR is invalid or not set" when it is missing
    // (headless servers, CI, cron): give this process a private one (removed at exit) so that
    // stderr holds nothing but the command's own words.
    let _runtime_dir = private_runtime_dir();
    let result = run(cli);
    // Whatever the command printed must have reached stdout: a lost table is a failure.
    let result = match (result, output::stdout_error()) {
        (Err(e), _) => Err(e),
        (Ok(()), Some(io)) => Err(CliError::internal(format!("cannot write to stdout: {io}"))),
        (Ok(()), None) => Ok(()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.code)
        }
    }
}

/// An error of the argument parser as one line (what is wrong, which flag, where to read more),
/// exit status 2; `--help` and `--version` print as usual and exit 0.
fn parse_error(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp
        | ErrorKind::DisplayVersion
        | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            let _ = e.print();
            return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
        }
        _ => {}
    }
    let text = e.render().to_string();
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("invalid arguments");
    let first = first.strip_prefix("error: ").unwrap_or(first);
    // A heading such as "the following required arguments were not provided:" has its items on
    // the indented lines below it: keep them on the one line.
    let items: Vec<&str> = text
        .lines()
        .skip_while(|l| l.trim().is_empty())
        .skip(1)
        .take_while(|l| l.starts_with(char::is_whitespace) && !l.trim().is_empty())
        .map(str::trim)
        .collect();
    let first = if first.ends_with(':') && !items.is_empty() {
        format!("{first} {}", items.join(", "))
    } else {
        first.to_string()
    };
    let tip = text
        .lines()
        .map(str::trim)
        .find_map(|l| l.strip_prefix("tip: "))
        .map(|t| format!(" ({t})"))
        .unwrap_or_default();
    let help = match std::env::args().nth(1) {
        Some(sub) if !sub.starts_with('-') && Cli::command_has(&sub) => {
            format!("cdpr {sub} --help")
        }
        _ => "cdpr --help".to_string(),
    };
    eprintln!("error: {first}{tip}; {help} for more");
    ExitCode::from(2)
}

impl Cli {
    fn command_has(name: &str) -> bool {
        use clap::CommandFactory;
        Cli::command()
            .get_subcommands()
            .any(|c| c.get_name() == name)
    }
}
