//! `cdpr plan`: a collision-free path among obstacles from a start to a goal (or through a task's
//! vias), every pose held within the tension limits, shortened and timed with the time-optimal
//! planner. The planning is the core's ([`crate::core::request::planning::compute`]); this file
//! reads the flags and prints the [`PlanReport`], a summary, or writes the task file that
//! `cdpr trajectory --task`, `cdpr simulate --task` and `cdpr view --task` replay.

use std::path::PathBuf;

use clap::Args;

use crate::atomic_file::{check_output, AtomicFile};
use crate::core::report::{PlanReport, TrajectoryReport};
use crate::core::request::planning::{compute, PlanningRequest, PlanningRun};

use super::output::{fixed, fixed_list, fmt_num, print_json, to_json};
use super::task_args::{limit, one, PlanArgs};
use super::{CliError, CliResult};

/// Arguments of `cdpr plan`.
#[derive(Debug, Clone, Args)]
pub struct PlanCommandArgs {
    /// A built-in robot or a robot file (default: the task's, else seed8).
    #[arg(long, value_name = "NAME|FILE")]
    pub robot: Option<String>,
    /// An obstacles file (TOML `[[obstacle]]` boxes); repeat to add more (to the task's own).
    #[arg(long = "obstacles", value_name = "FILE.toml")]
    pub obstacles: Vec<PathBuf>,
    /// Start pose X,Y,Z[,ROLL,PITCH,YAW] (m, degrees).
    #[arg(
        long,
        value_name = "X,Y,Z[,R,P,Y]",
        allow_hyphen_values = true,
        requires = "to"
    )]
    pub from: Option<String>,
    /// Goal pose X,Y,Z[,ROLL,PITCH,YAW].
    #[arg(
        long,
        value_name = "X,Y,Z[,R,P,Y]",
        allow_hyphen_values = true,
        requires = "from"
    )]
    pub to: Option<String>,
    #[command(flatten)]
    pub plan: PlanArgs,
    /// Least distance kept from every obstacle, m (overrides the files').
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub clearance: Option<String>,
    /// Payload mass, kg.
    #[arg(long, value_name = "KG", allow_hyphen_values = true)]
    pub payload: Option<String>,
    /// Least tension for every cable, N.
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub tension_min: Option<String>,
    /// Greatest tension for every cable, N, or inf.
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub tension_max: Option<String>,
    /// Seed of the random search (the same seed, the same path).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub seed: Option<u64>,
    /// Give up after this many seconds (default 10).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub time_limit: Option<String>,
    /// Independent searches (1 to 64, default 4), each shortened, the shortest path kept: a
    /// shorter path for a few times the planning time (the time limit is for all of them).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub restarts: Option<String>,
    /// Sampling step of the timed trajectory, s (default 0.001).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub dt: Option<String>,
    /// Which candidate path to keep: fastest (default: the shortest timed motion, verified when
    /// asked) or shortest (the shortest path).
    #[arg(long, value_name = "fastest|shortest")]
    pub prefer: Option<String>,
    /// Write FILE.toml (a task: the waypoints, obstacles, limits), FILE.json (the --json
    /// document) or FILE.csv (the waypoints).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print JSON (stable keys, docs/reference.md).
    #[arg(long)]
    pub json: bool,
}

impl PlanCommandArgs {
    /// The flags as the core's request.
    pub fn request(&self) -> Result<PlanningRequest, CliError> {
        let pose = |flag: &str, t: &Option<String>| -> Result<_, CliError> {
            t.as_deref()
                .map(|t| {
                    let v = super::parse_list(flag, t, None)?;
                    crate::core::request::plan::via_from(flag, &v)
                        .map_err(|e| CliError::input(format!("{e} ('{t}')")))
                })
                .transpose()
        };
        Ok(PlanningRequest {
            robot: self.robot.clone(),
            from: pose("--from", &self.from)?,
            to: pose("--to", &self.to)?,
            plan: self.plan.settings()?,
            obstacles: self.obstacles.clone(),
            clearance: one("--clearance", &self.clearance)?,
            payload: one("--payload", &self.payload)?,
            tension_min: limit("--tension-min", &self.tension_min, false)?,
            tension_max: limit("--tension-max", &self.tension_max, true)?,
            seed: self.seed,
            time_limit: one("--time-limit", &self.time_limit)?,
            restarts: self
                .restarts
                .as_deref()
                .map(|t| {
                    t.trim().parse::<usize>().map_err(|_| {
                        CliError::input(format!(
                            "--restarts must be a whole number of searches (1 to 64), got '{t}'"
                        ))
                    })
                })
                .transpose()?,
            dt: one("--dt", &self.dt)?,
            prefer: self
                .prefer
                .as_deref()
                .map(str::parse)
                .transpose()?
                .unwrap_or_default(),
        })
    }
}

/// Runs `cdpr plan`.
pub fn run(a: &PlanCommandArgs) -> CliResult {
    if a.plan.profile.is_some() {
        return Err(CliError::input(
            "--profile: a plan is timed time-optimal (its limits apply)",
        ));
    }
    let out = a
        .out
        .as_deref()
        .map(|p| check_output("--out", p, &["toml", "json", "csv"]).map_err(CliError::input))
        .transpose()?;
    let run = compute(&a.request()?, None)?;
    let report = PlanReport::new(&run);
    if let (Some(path), true) = (&out, report.found) {
        write_out(path, &run, &report)?;
    }
    if a.json {
        print_json(&to_json(&report));
    } else {
        print_text(&run, &report, out.as_deref());
    }
    match (&report.reason, &report.trajectory) {
        (Some(why), _) => Err(CliError::input(format!("no path: {why}"))),
        (None, Some(t)) if !t.feasible => Err(CliError::input(format!(
            "the path was found but its timing is not feasible: {}",
            t.infeasible_reason.as_deref().unwrap_or("")
        ))),
        (None, Some(t)) => match &t.simulation_check {
            Some(c) if !c.passed => Err(CliError::input(format!(
                "the path was found but its timing did not pass the simulation check after {} rounds: {} (resting at every waypoint did not pass either)",
                c.rounds,
                c.failure.as_deref().unwrap_or("")
            ))),
            _ => Ok(()),
        },
        _ => Ok(()),
    }
}

fn print_text(run: &PlanningRun, r: &PlanReport, out: Option<&std::path::Path>) {
    crate::outln!(
        "robot {}  {} obstacles, clearance {} m",
        r.robot,
        r.obstacles,
        fixed(r.clearance, 3)
    );
    if !r.found {
        crate::outln!(
            "no path found ({:.2} s, {} validity checks)",
            r.planning_time_s,
            r.validity_checks
        );
        return;
    }
    crate::outln!(
        "path found: {} waypoints, {} m, in {:.3} s ({} validity checks)",
        r.path.len(),
        fixed(r.path_length, 3),
        r.planning_time_s,
        r.validity_checks
    );
    for (k, w) in r.path.iter().enumerate() {
        let name = run.task.vias.get(k).and_then(|v| v.name.as_deref());
        crate::outln!(
            "  {:>2}  ({}) m  rpy ({}) deg{}{}",
            k + 1,
            fixed_list(&w.position, 3),
            fixed_list(&w.rpy_deg, 1),
            w.blend
                .map(|b| format!("  through, blend {} m", fixed(b, 3)))
                .unwrap_or_default(),
            name.map(|n| format!("  {n}")).unwrap_or_default()
        );
    }
    if r.candidates.len() > 1 {
        let said: Vec<String> = r
            .candidates
            .iter()
            .enumerate()
            .map(|(k, c)| {
                format!(
                    "{} {} m {}{}",
                    if k == 0 { "the shortest" } else { "the looser" },
                    fixed(c.path_length, 3),
                    c.duration.map_or("cannot be timed".into(), |d| format!(
                        "takes {} s",
                        fixed(d, 4)
                    )),
                    match c.executable {
                        Some(false) => " (not executable)",
                        _ => "",
                    }
                )
            })
            .collect();
        crate::outln!(
            "{} candidate paths: {}; kept {}",
            r.candidates.len(),
            said.join(", "),
            if r.chosen == 0 {
                "the shortest"
            } else {
                "the looser (faster)"
            }
        );
    }
    if let Some(t) = &r.trajectory {
        let through = r.path.iter().filter(|w| !w.stop).count();
        print_timing(t, through);
    }
    if let Some(c) = r.min_clearance {
        crate::outln!("least clearance over the timed motion {} m", fmt_num(c, 3));
    }
    if let Some(p) = out {
        crate::outln!("wrote {}", p.display());
    }
}

fn print_timing(t: &TrajectoryReport, through: usize) {
    crate::outln!(
        "time-optimal through the waypoints ({}): {} s, {}",
        match through {
            0 => "rest at each".to_string(),
            1 => "rest at the ends, through 1 on a blended corner".to_string(),
            n => format!("rest at the ends, through {n} on blended corners"),
        },
        t.duration.map_or("-".into(), |d| fixed(d, 4)),
        if t.feasible {
            "feasible at every sample".to_string()
        } else {
            format!(
                "NOT feasible: first {}",
                t.infeasible_reason.as_deref().unwrap_or("")
            )
        }
    );
    if let Some(c) = &t.simulation_check {
        crate::outln!("{}", c.line());
    }
}

/// Writes the task (TOML), the document (JSON) or the waypoints (CSV), atomically.
fn write_out(path: &std::path::Path, run: &PlanningRun, report: &PlanReport) -> CliResult {
    use std::io::Write as _;
    let (atomic, mut w) = AtomicFile::create(path).map_err(CliError::input)?;
    let io =
        |e: std::io::Error| CliError::internal(format!("cannot write '{}': {e}", path.display()));
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    match ext.as_str() {
        "json" => {
            serde_json::to_writer_pretty(&mut w, &to_json(report)).map_err(|e| io(e.into()))?;
            writeln!(w).map_err(io)?;
        }
        "csv" => {
            writeln!(w, "x,y,z,roll,pitch,yaw").map_err(io)?;
            for p in &report.path {
                let v: Vec<String> = p
                    .position
                    .iter()
                    .chain(&p.rpy_deg)
                    .map(|x| format!("{x}"))
                    .collect();
                writeln!(w, "{}", v.join(",")).map_err(io)?;
            }
        }
        _ => {
            let mut task = run.task.clone();
            task.robot = Some(run.robot.name.clone());
            task.payload = Some(run.robot.payload_mass);
            writeln!(
                w,
                "# A task planned by `cdpr plan` around the obstacles below: replay it with\n# `cdpr trajectory --task`, `cdpr simulate --task` or `cdpr view --task`.\n{}",
                task.to_toml()
            )
            .map_err(io)?;
        }
    }
    atomic.commit(w).map_err(CliError::internal)
}
