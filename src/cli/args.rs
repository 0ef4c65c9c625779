//! Parsing of the shared command-line arguments: comma-separated number lists and the robot.

use clap::Args;

use crate::core::model_file::{load_robot, DEFAULT_ROBOT};
use crate::core::{Assessment, LimitsOverride, Robot, Scenario, Verdict};

use super::CliError;

/// Parses `"a,b,c"` into numbers; `what` names the flag in errors. Every entry must be a finite
/// number unless `allow_inf` (then `inf` is accepted, for tension limits).
pub fn parse_list(what: &str, text: &str, expected: Option<usize>) -> Result<Vec<f64>, CliError> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let mut values = Vec::with_capacity(parts.len());
    for (i, p) in parts.iter().enumerate() {
        let v: f64 = p.parse().map_err(|_| {
            CliError::input(format!(
                "{what}: '{p}' (entry {}) is not a number; write comma-separated numbers such as 0,0,1",
                i + 1
            ))
        })?;
        if !v.is_finite() {
            return Err(CliError::input(format!(
                "{what}: entry {} is {p}; only finite numbers are allowed",
                i + 1
            )));
        }
        values.push(v);
    }
    if let Some(n) = expected {
        if values.len() != n {
            return Err(CliError::input(format!(
                "{what} needs {n} comma-separated numbers, got {} ('{text}')",
                values.len()
            )));
        }
    }
    Ok(values)
}

/// One number from a flag's text within `[lo, hi]`.
pub fn parse_in(what: &str, text: &str, lo: f64, hi: f64) -> Result<f64, CliError> {
    let v = parse_list(what, text, Some(1))?[0];
    if !(lo..=hi).contains(&v) {
        return Err(CliError::input(format!(
            "{what}: {} is outside {lo:e}..{hi:e}",
            crate::core::error::Short(v)
        )));
    }
    Ok(v)
}

/// A fixed-size list.
pub fn parse_array<const N: usize>(what: &str, text: &str) -> Result<[f64; N], CliError> {
    let v = parse_list(what, text, Some(N))?;
    let mut out = [0.0; N];
    out.copy_from_slice(&v);
    Ok(out)
}

/// `--robot` and the limit overrides shared by the solver commands.
#[derive(Debug, Clone, Args)]
pub struct RobotArg {
    /// A built-in robot (seed8, seed6, ipanema2) or a robot TOML file.
    #[arg(long, default_value = DEFAULT_ROBOT, value_name = "NAME|FILE")]
    pub robot: String,
}

impl RobotArg {
    /// Loads the robot.
    pub fn load(&self) -> Result<Robot, CliError> {
        Ok(load_robot(&self.robot)?)
    }
}

/// Parses a tension limit given on the command line (`inf` allowed for the maximum).
pub fn parse_limit(what: &str, text: &str, allow_inf: bool) -> Result<f64, CliError> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| CliError::input(format!("{what}: '{text}' is not a number of N")))?;
    if v.is_nan() || (!allow_inf && v.is_infinite()) || v == f64::NEG_INFINITY {
        return Err(CliError::input(format!(
            "{what}: '{text}' is not allowed here"
        )));
    }
    Ok(v)
}

/// Applies `--tension-min` / `--tension-max` to every cable of `robot` (commands that work on a
/// robot directly rather than through a [`Scenario`]).
pub fn apply_limits(
    robot: &mut Robot,
    min: Option<&str>,
    max: Option<&str>,
) -> Result<(), CliError> {
    let min = min
        .map(|t| parse_limit("--tension-min", t, false))
        .transpose()?;
    let max = max
        .map(|t| parse_limit("--tension-max", t, true))
        .transpose()?;
    if let (Some(lo), Some(hi)) = (min, max) {
        crate::core::TensionLimits::new(lo, hi)
            .map_err(|e| CliError::input(format!("tension limits: {e}")))?;
    }
    robot
        .set_all_limits(min, max)
        .map_err(|e| CliError::input(format!("tension limits: {e}")))
}

/// `--position`, `--rpy`, `--quat`: the platform pose.
#[derive(Debug, Clone, Default, Args)]
pub struct PoseArg {
    /// Platform position X,Y,Z in m (default: the robot's home position).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub position: Option<String>,
    /// Orientation as roll,pitch,yaw in degrees, R = Rz(yaw)·Ry(pitch)·Rx(roll).
    #[arg(
        long,
        value_name = "R,P,Y",
        allow_hyphen_values = true,
        conflicts_with = "quat"
    )]
    pub rpy: Option<String>,
    /// Orientation as a quaternion W,X,Y,Z (normalised).
    #[arg(long, value_name = "W,X,Y,Z", allow_hyphen_values = true)]
    pub quat: Option<String>,
}

impl PoseArg {
    /// The pose, with the robot's home position when none is given.
    pub fn pose(&self, robot: &Robot) -> Result<crate::core::Pose, CliError> {
        let position = match &self.position {
            Some(p) => parse_array::<3>("--position", p)?,
            None => [
                robot.home_position.x,
                robot.home_position.y,
                robot.home_position.z,
            ],
        };
        let pose = match (&self.rpy, &self.quat) {
            (_, Some(q)) => {
                crate::core::Pose::from_quaternion(position, parse_array::<4>("--quat", q)?)?
            }
            (Some(r), None) => {
                crate::core::Pose::from_rpy_deg(position, parse_array::<3>("--rpy", r)?)?
            }
            (None, None) => crate::core::Pose::from_rpy_deg(position, [0.0; 3])?,
        };
        Ok(pose)
    }
}

/// The load flags of every command that balances a load (solve, snapshot, sweep, workspace):
/// `--wrench`, `--gravity`, `--no-gravity`, with one convention everywhere:
///
/// - no load flag: the weight of platform and payload;
/// - `--wrench W`: exactly W;
/// - `--wrench W --gravity`: W plus the weight;
/// - `--no-gravity` (without `--wrench`): no load at all.
#[derive(Debug, Clone, Args)]
pub struct LoadArg {
    /// External wrench on the platform FX,FY,FZ,MX,MY,MZ (N, N·m; world frame, about the platform
    /// origin). Alone it is the whole load; with --gravity the weight is added. Without any load
    /// flag the load is the weight of platform and payload.
    #[arg(long, value_name = "FX,FY,FZ,MX,MY,MZ", allow_hyphen_values = true)]
    pub wrench: Option<String>,
    /// Add the weight of platform and payload (the default when --wrench is not given).
    #[arg(long, conflicts_with = "no_gravity")]
    pub gravity: bool,
    /// No weight: with no --wrench the load is zero.
    #[arg(long)]
    pub no_gravity: bool,
}

impl LoadArg {
    /// The fixed external wrench of `--wrench` (zero without it).
    pub fn external(&self) -> Result<crate::core::Wrench, CliError> {
        Ok(match &self.wrench {
            Some(t) => crate::core::Wrench::from_array(parse_array::<6>("--wrench", t)?)?,
            None => crate::core::Wrench::zero(),
        })
    }

    /// `--gravity` / `--no-gravity` as the load rule takes them (`None`: neither).
    fn gravity_flag(&self) -> Option<bool> {
        match (self.gravity, self.no_gravity) {
            (true, _) => Some(true),
            (false, true) => Some(false),
            (false, false) => None,
        }
    }

    /// Whether the weight of platform and payload is part of the load: the core's load rule
    /// ([`crate::core::weight_included`]).
    pub fn with_weight(&self) -> bool {
        crate::core::weight_included(self.wrench.is_some(), self.gravity_flag())
    }

    /// The load as the workspace module takes it.
    pub fn load(&self) -> Result<crate::core::workspace::WorkspaceWrench, CliError> {
        let wrench = match &self.wrench {
            Some(t) => Some(crate::core::Wrench::from_array(parse_array::<6>(
                "--wrench", t,
            )?)?),
            None => None,
        };
        Ok(crate::core::workspace::WorkspaceWrench::from_rule(
            wrench,
            self.gravity_flag(),
        ))
    }
}

/// `--twist VX,VY,VZ,WX,WY,WZ`: m/s and rad/s, each within the physical range of
/// [`crate::core::limits`].
pub fn parse_twist(text: &str) -> Result<nalgebra::Vector6<f64>, CliError> {
    use crate::core::limits::{within, MAX_ANGULAR_SPEED, MAX_SPEED};
    let v = parse_array::<6>("--twist", text)?;
    for (k, (name, x)) in ["vx", "vy", "vz", "wx", "wy", "wz"]
        .iter()
        .zip(v)
        .enumerate()
    {
        let (max, unit) = if k < 3 {
            (MAX_SPEED, "m/s")
        } else {
            (MAX_ANGULAR_SPEED, "rad/s")
        };
        within(&format!("--twist {name}"), x, max, unit)?;
    }
    Ok(nalgebra::Vector6::from_column_slice(&v))
}

/// A count flag checked against `min ..= max`; `bytes_each` sizes the memory a refused request
/// would need (0: not stated).
pub fn check_count(
    flag: &str,
    value: usize,
    min: usize,
    max: usize,
    bytes_each: u128,
) -> Result<usize, CliError> {
    Ok(crate::core::limits::count(
        flag, value, min, max, bytes_each,
    )?)
}

/// Everything that defines one solved state: robot, limit overrides, pose, wrench and method.
/// Shared by `solve` and `snapshot`, so both read the same flags the same way.
#[derive(Debug, Clone, Args)]
pub struct StateArg {
    #[command(flatten)]
    pub robot: RobotArg,
    #[command(flatten)]
    pub pose: PoseArg,
    #[command(flatten)]
    pub wrench: LoadArg,
    /// exact-qp (default), exact-lp, barycentric, closed-form, improved-closed-form, pinv, qp, lp.
    #[arg(long, default_value = "exact-qp", value_name = "METHOD")]
    pub method: String,
    /// Least tension for every cable, N (overrides the model).
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub tension_min: Option<String>,
    /// Greatest tension for every cable, N, or inf (overrides the model).
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub tension_max: Option<String>,
    #[command(flatten)]
    pub room: RoomArg,
}

/// `--obstacles FILE.toml` (repeatable; all add up) and `--clearance M`: the room around the robot.
#[derive(Debug, Clone, Default, Args)]
pub struct RoomArg {
    /// An obstacles file (TOML `[[obstacle]]` boxes and meshes; docs/reference.md); repeat to add more.
    #[arg(long = "obstacles", value_name = "FILE.toml")]
    pub obstacles: Vec<std::path::PathBuf>,
    /// Least distance kept from every obstacle, m (overrides the files' `clearance`).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub clearance: Option<String>,
}

impl RoomArg {
    /// The obstacles of every file together, with the clearance.
    pub fn room(&self) -> Result<crate::core::room::Room, CliError> {
        let mut room = crate::core::room::Room::default();
        for path in &self.obstacles {
            room.merge(crate::core::room::Room::read(path)?);
        }
        if let Some(t) = &self.clearance {
            if self.obstacles.is_empty() {
                return Err(CliError::input(
                    "--clearance is the distance kept from obstacles; give --obstacles FILE.toml",
                ));
            }
            room.clearance = parse_in("--clearance", t, 0.0, 10.0)?;
        }
        Ok(room)
    }
}

impl StateArg {
    /// Reads the flags into a [`Scenario`]: the robot, the pose (checked to be inside the frame:
    /// on the command line a pose outside it is bad input), the load, the method, the limits.
    pub fn scenario(&self) -> Result<Scenario, CliError> {
        let robot = self.robot.load()?;
        let method: crate::core::TensionMethod = self.method.parse()?;
        let pose = self.pose.pose(&robot)?;
        crate::core::kinematics::check_inside_frame(&robot, &pose)?;
        let wrench = self.wrench.external()?;
        let limits = LimitsOverride {
            min: self
                .tension_min
                .as_deref()
                .map(|t| parse_limit("--tension-min", t, false))
                .transpose()?,
            max: self
                .tension_max
                .as_deref()
                .map(|t| parse_limit("--tension-max", t, true))
                .transpose()?,
        };
        Ok(Scenario {
            wrench,
            gravity: self.wrench.with_weight(),
            method,
            limits,
            room: self.room.room()?,
            ..Scenario::new(robot, pose)
        })
    }

    /// Reads the flags and assesses them with [`crate::core::assess()`]. A stage that could not run
    /// (bad limits, inverse kinematics) is an error; an infeasible distribution is not (the caller
    /// prints it, then exits with its status).
    pub fn assess(&self, twist: Option<nalgebra::Vector6<f64>>) -> Result<Assessment, CliError> {
        self.assess_model(twist, crate::core::cable::CableModel::Ideal)
    }

    /// [`StateArg::assess`] with a cable model in the scenario (its statics and verdict in the
    /// assessment).
    pub fn assess_model(
        &self,
        twist: Option<nalgebra::Vector6<f64>>,
        cable_model: crate::core::cable::CableModel,
    ) -> Result<Assessment, CliError> {
        let scenario = Scenario {
            twist,
            cable_model,
            ..self.scenario()?
        };
        let a = crate::core::assess(&scenario);
        match &a.verdict {
            Verdict::Failed { stage, error } => Err(CliError::input(format!("{stage}: {error}"))),
            _ => Ok(a),
        }
    }
}

/// `--cable-model` (solve, sweep, workspace, snapshot).
#[derive(Debug, Clone, Args)]
pub struct CableModelArg {
    /// Cable model: ideal (massless straight lines, the default), elastic (they stretch: also the
    /// unstretched lengths) or catenary (they sag under their weight: Irvine's elastic catenary).
    #[arg(
        long = "cable-model",
        default_value = "ideal",
        value_name = "ideal|elastic|catenary"
    )]
    pub cable_model: String,
}

impl CableModelArg {
    /// The model.
    pub fn model(&self) -> Result<crate::core::cable::CableModel, CliError> {
        Ok(self.cable_model.parse()?)
    }
}
