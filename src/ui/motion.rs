//! The viewer's motion state: waypoints and timing settings (a [`Task`]), the trajectory and the
//! simulation computed in the background, and the timeline that plays them.
//!
//! The waypoints and settings are a core [`Task`], so the panel edits exactly what a task file
//! holds and [`MotionView::save_task`] / [`load_task`] round-trip it (saved atomically).
//! [`MotionView::start_plan`] plans and samples the task ([`Task::run`], what `cdpr trajectory
//! --task` computes) on a `std::thread` for the viewer's robot with its panel limits and payload,
//! the task's own payload and limits laid over them ([`Task::apply_to`]); [`MotionView::start_simulation`] runs
//! [`crate::core::sim::simulate`] on the computed trajectory (controller, EA, damping ratio, the
//! payload really carried) on another. The UI polls both once a frame ([`MotionView::poll`]) and
//! never waits; a result remembers what it was computed for and is marked stale when that
//! changes. Cancel stops waiting for a job (the thread finishes on its own and its answer is
//! dropped).
//!
//! The timeline has a time, a play flag and a speed factor ([`MotionView::tick`] advances it by
//! the frame's time). While the 3D view shows the motion ([`MotionView::showing`]: after Compute,
//! Play or a scrub, until the pose is edited or *Show the pose* is pressed), the state assesses
//! [`MotionView::scenario`] instead of the panel's inputs: the sample at the timeline's time
//! ([`sample_index`]), with its dynamic wrench and twist, through the same `assess → scene` path as
//! a static pose. Playing the simulation shows the simulated pose with the cables' simulated
//! tensions ([`MotionView::adjust`]), the planned platform as a translucent ghost and slack cables
//! hanging ([`MotionView::layers`]). The path is a scene layer coloured by margin.

use std::path::Path as FsPath;

use nalgebra::UnitQuaternion;

use crate::core::executable::{run_task, sim_winch_limits, task_verify_options, SimulationCheck};
use crate::core::sim::{
    simulate, stable_step, Controller, Damping, Gains, IntegratorKind, Plan as SimPlan, RunOptions,
    SimModel, SimOptions, SimResult, WinchLimits as SimWinchLimits, DEFAULT_DAMPING_RATIO,
    DEFAULT_DT,
};
use crate::core::tension::LIMIT_TOLERANCE;
use crate::core::trajectory::{
    Samples, Summary, Task, TaskRun, TimeOptimalReport, Trajectory, Via,
};
use crate::core::{
    Assessment, PlannedMotion, Pose, Robot, Scenario, TensionMethod, TensionStatus, Verdict, Wrench,
};
use crate::render::path::{path_margin_scale, path_points, via_points, PathLayer, PathPoint};

use super::inputs::PoseInput;
pub use super::job::JobStatus;
use super::job::{Job, JobError};

/// Time between recorded simulation samples, s: 0 records every integration step (the full-rate
/// series: a one-step spike is in the plots and on the timeline).
pub const SIM_SAMPLE_DT: f64 = 0.0;
/// Speed factors the timeline offers.
pub const SPEEDS: [f64; 6] = [0.1, 0.25, 0.5, 1.0, 2.0, 4.0];

/// The index of the sample shown at time `t` among increasing sample `times` (the core's
/// [`crate::core::trajectory::index_at`]: the last at or before `t`, clamped).
pub use crate::core::trajectory::index_at as sample_index;

/// Moves a via within the list (the core's).
pub use crate::core::trajectory::move_via;

/// A via at `pose`, named `name`.
pub fn via_at(pose: &PoseInput, name: String) -> Via {
    Via {
        name: Some(name),
        position: pose.position,
        rpy: pose.rpy_deg,
        duration: None,
        stop: None,
        blend: None,
    }
}

/// Reads a task file; the error says which file and what is wrong.
pub fn load_task(path: &FsPath) -> crate::core::Result<Task> {
    Task::read(path)
}

/// What a trajectory was computed for: the planning robot and the task.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanKey {
    /// The robot planned for (the panel's limits and payload, then the task's).
    pub robot: Robot,
    /// The waypoints and settings.
    pub task: Task,
}

/// A computed trajectory.
#[derive(Debug, Clone)]
pub struct PlanResult {
    /// What it was computed for.
    pub key: PlanKey,
    /// The tension method of the samples.
    pub method: TensionMethod,
    /// The timing, or why there is none (time-optimal).
    pub outcome: PlanOutcome,
}

/// A timed trajectory and its samples, or why no timing exists.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub enum PlanOutcome {
    /// Timed.
    Timed {
        /// The trajectory.
        trajectory: Trajectory,
        /// The time-optimal report.
        report: Option<TimeOptimalReport>,
        /// The samples.
        samples: Samples,
        /// Peaks, margins, first infeasible sample.
        summary: Summary,
        /// The path layer's points.
        path: Vec<PathPoint>,
        /// The vias' positions.
        vias: Vec<[f64; 3]>,
        /// The path's colour scale, N.
        margin_scale: f64,
        /// What simulating it showed (the task's `verify_simulation`), with the rigid optimum's
        /// duration.
        check: Option<SimulationCheck>,
    },
    /// No timing (time-optimal only): why.
    Untimed(String),
}

/// Which controller the simulation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControllerChoice {
    /// Open-loop winch lengths (the CLI's default).
    Lengths,
    /// Force control.
    Tensions,
    /// Task-space PD + inverse dynamics (default gains).
    ComputedTorque,
}

impl ControllerChoice {
    /// All of them.
    pub const ALL: [ControllerChoice; 3] = [
        ControllerChoice::Lengths,
        ControllerChoice::Tensions,
        ControllerChoice::ComputedTorque,
    ];

    /// The core's controller.
    pub fn controller(self) -> Controller {
        match self {
            ControllerChoice::Lengths => Controller::Lengths,
            ControllerChoice::Tensions => Controller::Tensions,
            ControllerChoice::ComputedTorque => Controller::ComputedTorque(Gains::default()),
        }
    }

    /// Its name (as on the command line).
    pub fn name(self) -> &'static str {
        self.controller().name()
    }
}

/// The simulation's settings (the CLI's defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimSettings {
    /// The controller.
    pub controller: ControllerChoice,
    /// Axial stiffness EA of every cable, N; `None`: the robot file's.
    pub stiffness: Option<f64>,
    /// Cable damping ratio ζ.
    pub damping_ratio: f64,
    /// The payload the body really carries, kg; `None`: the planned one.
    pub actual_payload: Option<f64>,
}

impl Default for SimSettings {
    fn default() -> Self {
        Self {
            controller: ControllerChoice::Lengths,
            stiffness: None,
            damping_ratio: DEFAULT_DAMPING_RATIO,
            actual_payload: None,
        }
    }
}

/// A finished simulation of a trajectory.
#[derive(Debug, Clone)]
pub struct SimOutcome {
    /// The plan generation it followed.
    pub plan_generation: u64,
    /// Its settings.
    pub settings: SimSettings,
    /// The integration step used, s.
    pub dt: f64,
    /// The core's result.
    pub result: SimResult,
    /// Sample times, s.
    pub times: Vec<f64>,
    /// Distance of the simulated platform origin from the planned one at each sample, m.
    pub position_errors: Vec<f64>,
    /// Angle between the simulated and planned orientation at each sample, degrees.
    pub orientation_errors_deg: Vec<f64>,
}

/// Where the timeline's pose comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The planned trajectory.
    Plan,
    /// The simulation of it.
    Simulation,
}

/// What the assessment shown depends on beyond the inputs ([`MotionView::display_key`]).
pub type DisplayKey = Option<(u64, Source, usize)>;

type PlanMessage = crate::core::Result<PlanOutcome>;
type SimMessage = crate::core::Result<(SimResult, f64)>;

/// The Motion section's state.
pub struct MotionView {
    /// Waypoints (`task.vias`) and timing settings.
    pub task: Task,
    /// The task file field.
    pub task_path: String,
    /// The waypoint being edited.
    pub selected: Option<usize>,
    /// The trajectory job.
    pub plan_status: JobStatus,
    /// The last computed trajectory.
    pub plan: Option<PlanResult>,
    plan_job: Option<(PlanKey, TensionMethod, Job<PlanMessage>)>,
    /// Bumped whenever `plan` changes.
    pub plan_generation: u64,
    /// The simulation's settings.
    pub sim: SimSettings,
    /// The simulation job.
    pub sim_status: JobStatus,
    /// The last simulation.
    pub simulation: Option<SimOutcome>,
    sim_job: Option<(u64, SimSettings, Job<SimMessage>)>,
    /// The *Plan around obstacles* job.
    pub route_status: JobStatus,
    route_job: Option<Job<crate::core::Result<Vec<Via>>>>,
    /// A planned route replaced the waypoints: compute its trajectory at the next frame.
    pub route_ready: bool,
    /// The timeline's time, s.
    pub time: f64,
    /// Playing.
    pub playing: bool,
    /// Speed factor of playback.
    pub speed: f64,
    /// What the timeline plays.
    pub source: Source,
    /// Draw the path in the 3D view.
    pub show_path: bool,
    /// The second plot shows cable speeds (else lengths).
    pub plot_speeds: bool,
    /// The cable whose simulated and planned tensions are plotted (0-based).
    pub plot_cable: usize,
    /// The 3D view shows the timeline (the inputs' pose when it was engaged).
    showing: Option<PoseInput>,
    /// Engage the timeline at the next tick (a new result came).
    engage_pending: bool,
    /// Open the panel section at the next frame (`cdpr view --task`).
    pub open_section: bool,
    last_tick: Option<f64>,
    /// Bumped whenever a layer or the displayed source changes.
    generation: u64,
}

impl Default for MotionView {
    fn default() -> Self {
        Self {
            task: Task {
                profile: Some("quintic".into()),
                duration: Some(2.0),
                dt: Some(0.001),
                ..Task::default()
            },
            task_path: "task.toml".into(),
            selected: None,
            plan_status: JobStatus::Idle,
            plan: None,
            plan_job: None,
            plan_generation: 0,
            sim: SimSettings::default(),
            sim_status: JobStatus::Idle,
            route_status: JobStatus::Idle,
            route_job: None,
            route_ready: false,
            simulation: None,
            sim_job: None,
            time: 0.0,
            playing: false,
            speed: 1.0,
            source: Source::Plan,
            show_path: true,
            plot_speeds: false,
            plot_cable: 0,
            showing: None,
            engage_pending: false,
            open_section: false,
            last_tick: None,
            generation: 0,
        }
    }
}

impl MotionView {
    /// Adds a via at `pose` after the selected one (or at the end) and selects it.
    pub fn add_via(&mut self, pose: &PoseInput) {
        let k = self
            .selected
            .map_or(self.task.vias.len(), |s| (s + 1).min(self.task.vias.len()));
        let name = format!("via {}", self.task.vias.len() + 1);
        self.task.vias.insert(k, via_at(pose, name));
        self.selected = Some(k);
    }

    /// Deletes the selected via.
    pub fn delete_selected(&mut self) {
        if let Some(k) = self.selected.filter(|k| *k < self.task.vias.len()) {
            self.task.vias.remove(k);
            self.selected = if self.task.vias.is_empty() {
                None
            } else {
                Some(k.min(self.task.vias.len() - 1))
            };
        }
    }

    /// Moves the selected via up (`-1`) or down (`+1`).
    pub fn move_selected(&mut self, by: isize) {
        if let Some(k) = self.selected.filter(|k| *k < self.task.vias.len()) {
            let to = k.saturating_add_signed(by);
            self.selected = Some(move_via(&mut self.task.vias, k, to));
        }
    }

    /// Saves the task, naming `robot_source` as its robot, to `path` atomically.
    pub fn save_task(
        &self,
        path: &FsPath,
        robot_source: &str,
    ) -> Result<(), crate::atomic_file::FileError> {
        let task = Task {
            robot: Some(robot_source.to_owned()),
            ..self.task.clone()
        };
        crate::atomic_file::write_atomic(path, task.to_toml().as_bytes())
    }

    /// The robot a task is planned for: `robot` (the panel's limits and payload applied) with the
    /// task's payload and limits laid over it.
    pub fn planning_robot(&self, robot: &Robot) -> crate::core::Result<Robot> {
        self.task.apply_to(robot)
    }

    /// True while the trajectory is being computed.
    pub fn plan_running(&self) -> bool {
        self.plan_job.is_some()
    }

    /// True while the simulation runs.
    pub fn sim_running(&self) -> bool {
        self.sim_job.is_some()
    }

    /// Starts computing the trajectory of the task for `robot` (the panel's limits and payload
    /// applied); the answer comes through [`MotionView::poll`].
    pub fn start_plan(&mut self, robot: &Robot) {
        self.plan_job = None;
        let prepared = self.planning_robot(robot).and_then(|robot| {
            let method = self.task.sample_options()?.method;
            Ok((robot, method))
        });
        let (robot, method) = match prepared {
            Ok(r) => r,
            Err(e) => {
                self.plan_status = JobStatus::Failed(e.into());
                return;
            }
        };
        let key = PlanKey {
            robot: robot.clone(),
            task: self.task.clone(),
        };
        let task = self.task.clone();
        match Job::spawn("trajectory", move |_| plan_job(&task, &robot)) {
            Ok(job) => {
                self.plan_job = Some((key, method, job));
                self.plan_status = JobStatus::RUNNING;
            }
            Err(e) => self.plan_status = JobStatus::Failed(e),
        }
    }

    /// True while a route among the obstacles is being planned.
    pub fn route_running(&self) -> bool {
        self.route_job.is_some()
    }

    /// Starts planning a collision-free route through the waypoints in `room`
    /// (`core::request::planning::route`: leg by leg, seed 1, 10 s, through the planner's
    /// waypoints on blended corners unless the profile is trapezoid or s-curve); the waypoints it
    /// finds replace the task's (the legs' ends keep their names) when [`MotionView::poll`] takes
    /// them, and `route_ready` asks for their trajectory.
    pub fn start_route(&mut self, robot: &Robot, room: &crate::core::room::Room) {
        self.route_job = None;
        let robot = match self.planning_robot(robot) {
            Ok(r) => r,
            Err(e) => {
                self.route_status = JobStatus::Failed(e.into());
                return;
            }
        };
        let vias = self.task.vias.clone();
        if vias.len() < 2 {
            self.route_status =
                JobStatus::Failed(JobError::NotReady("add two or more waypoints first"));
            return;
        }
        let room = room.clone();
        // Trapezoid and s-curve limits hold on straight lines only: those stop at every waypoint.
        let blend = !matches!(
            self.task.profile_kind(),
            Ok(crate::core::trajectory::ProfileKind::Trapezoid
                | crate::core::trajectory::ProfileKind::SCurve)
        );
        let work = move |_: &_| crate::core::request::planning::route(&robot, &room, &vias, blend);
        match Job::spawn("route", work) {
            Ok(job) => {
                self.route_job = Some(job);
                self.route_status = JobStatus::RUNNING;
            }
            Err(e) => self.route_status = JobStatus::Failed(e),
        }
    }

    /// Stops waiting for the trajectory job.
    pub fn cancel_plan(&mut self) {
        if self.plan_job.take().is_some() {
            self.plan_status = JobStatus::Cancelled;
        }
    }

    /// Starts simulating the computed trajectory with [`MotionView::sim`]; fails (in the status)
    /// without one.
    pub fn start_simulation(&mut self) {
        self.sim_job = None;
        let Some(PlanResult {
            key,
            method,
            outcome: PlanOutcome::Timed { trajectory, .. },
        }) = &self.plan
        else {
            self.sim_status = JobStatus::Failed(JobError::NotReady("compute a trajectory first"));
            return;
        };
        let (robot, method, trajectory) = (key.robot.clone(), *method, trajectory.clone());
        // The task's winch limits bound the winches (as `cdpr simulate` applies them).
        let winch = sim_winch_limits(&key.task.winch_limits());
        let settings = self.sim;
        let work = move |_: &_| sim_job(&robot, &trajectory, method, &settings, winch);
        match Job::spawn("simulation", work) {
            Ok(job) => {
                self.sim_job = Some((self.plan_generation, settings, job));
                self.sim_status = JobStatus::RUNNING;
            }
            Err(e) => self.sim_status = JobStatus::Failed(e),
        }
    }

    /// Stops waiting for the simulation job.
    pub fn cancel_simulation(&mut self) {
        if self.sim_job.take().is_some() {
            self.sim_status = JobStatus::Cancelled;
        }
    }

    /// Takes the jobs' answers if they have come. Never blocks. Returns true when something new
    /// came (the UI should draw again).
    pub fn poll(&mut self) -> bool {
        let mut changed = false;
        if let Some(answer) = self.route_job.as_ref().and_then(Job::poll) {
            self.route_job = None;
            changed = true;
            match answer.and_then(|run| Ok(run?)) {
                Ok(vias) => {
                    self.task.vias = vias;
                    self.selected = None;
                    self.route_status = JobStatus::Done;
                    self.route_ready = true;
                }
                Err(e) => self.route_status = JobStatus::Failed(e),
            }
        }
        if let Some((key, method, job)) = &self.plan_job {
            if let Some(answer) = job.poll() {
                let (key, method) = (key.clone(), *method);
                self.plan_job = None;
                changed = true;
                match answer.and_then(|run| Ok(run?)) {
                    Ok(outcome) => self.take_plan(key, method, outcome),
                    Err(e) => self.plan_status = JobStatus::Failed(e),
                }
            }
        }
        if let Some((generation, settings, job)) = &self.sim_job {
            if let Some(answer) = job.poll() {
                let (generation, settings) = (*generation, *settings);
                self.sim_job = None;
                changed = true;
                match answer.and_then(|run| Ok(run?)) {
                    Ok((result, dt)) => {
                        self.sim_status = JobStatus::Done;
                        if generation == self.plan_generation {
                            self.simulation = Some(sim_outcome(result, generation, settings, dt));
                            self.source = Source::Simulation;
                            self.engage_pending = true;
                            self.generation += 1;
                        }
                    }
                    Err(e) => self.sim_status = JobStatus::Failed(e),
                }
            }
        }
        changed
    }

    /// A trajectory has come: it replaces the last one (and its simulation) and plays from 0.
    fn take_plan(&mut self, key: PlanKey, method: TensionMethod, outcome: PlanOutcome) {
        let timed = matches!(outcome, PlanOutcome::Timed { .. });
        self.plan = Some(PlanResult {
            key,
            method,
            outcome,
        });
        self.plan_generation += 1;
        self.plan_status = JobStatus::Done;
        self.simulation = None;
        self.sim_job = None;
        self.sim_status = JobStatus::Idle;
        self.source = Source::Plan;
        self.time = 0.0;
        self.playing = false;
        self.showing = None;
        if timed {
            self.engage_pending = true;
        }
        self.generation += 1;
    }

    /// Forgets everything computed (a new robot): drops the jobs, the trajectory and the
    /// simulation, and shows the pose again. The waypoints and settings stay.
    pub fn reset(&mut self) {
        self.plan_job = None;
        self.sim_job = None;
        self.plan = None;
        self.simulation = None;
        self.plan_status = JobStatus::Idle;
        self.sim_status = JobStatus::Idle;
        self.plan_generation += 1;
        self.playing = false;
        self.showing = None;
        self.engage_pending = false;
        self.generation += 1;
    }

    /// The timed trajectory's samples, if one was computed.
    pub fn samples(&self) -> Option<&Samples> {
        match &self.plan {
            Some(PlanResult {
                outcome: PlanOutcome::Timed { samples, .. },
                ..
            }) => Some(samples),
            _ => None,
        }
    }

    /// The timeline's length, s: the trajectory's duration (0 without one).
    pub fn duration(&self) -> f64 {
        match &self.plan {
            Some(PlanResult {
                outcome: PlanOutcome::Timed { trajectory, .. },
                ..
            }) => trajectory.duration(),
            _ => 0.0,
        }
    }

    /// True when the trajectory was computed for another robot or other settings than these.
    pub fn plan_is_stale(&self, robot: &Robot) -> bool {
        self.plan.as_ref().is_some_and(|p| {
            self.planning_robot(robot)
                .map_or(true, |r| r != p.key.robot || self.task != p.key.task)
        })
    }

    /// True when the simulation was run with other settings than these.
    pub fn simulation_is_stale(&self) -> bool {
        self.simulation
            .as_ref()
            .is_some_and(|s| s.settings != self.sim)
    }

    /// Shows the timeline in the 3D view from now on (until the pose is edited), the panel's pose
    /// being `pose`.
    pub fn engage(&mut self, pose: &PoseInput) {
        if self.samples().is_some() && self.showing.is_none() {
            self.showing = Some(*pose);
            self.generation += 1;
        }
    }

    /// Shows the panel's pose again.
    pub fn disengage(&mut self) {
        if self.showing.take().is_some() {
            self.playing = false;
            self.generation += 1;
        }
    }

    /// True while the 3D view shows the timeline.
    pub fn showing(&self) -> bool {
        self.showing.is_some() && self.samples().is_some()
    }

    /// Starts or pauses playback (from the start when at the end).
    pub fn toggle_play(&mut self, pose: &PoseInput) {
        self.playing = !self.playing;
        if self.playing && self.time >= self.duration() {
            self.time = 0.0;
        }
        self.engage(pose);
    }

    /// Once a frame, before the state assesses: engages the timeline after a new result,
    /// disengages it when the panel's pose was edited, and advances a playing timeline to `now`
    /// (s, the UI's clock) at the speed factor, stopping at the end.
    pub fn tick(&mut self, now: f64, pose: &PoseInput) {
        if self.engage_pending {
            self.engage_pending = false;
            self.showing = None;
            self.engage(pose);
        }
        if self.showing.is_some_and(|p| p != *pose) {
            self.disengage();
        }
        let last = self.last_tick.replace(now);
        if !self.playing {
            return;
        }
        let step = last.map_or(0.0, |l| (now - l).clamp(0.0, 0.25));
        let d = self.duration();
        self.time = (self.time + step * self.speed).clamp(0.0, d);
        if self.time >= d {
            self.playing = false;
        }
    }

    /// The simulation being played, when the source is the simulation and it follows the
    /// current trajectory.
    pub fn played_simulation(&self) -> Option<&SimOutcome> {
        (self.source == Source::Simulation)
            .then_some(self.simulation.as_ref())
            .flatten()
            .filter(|s| s.plan_generation == self.plan_generation && !s.times.is_empty())
    }

    /// What the assessment shown now depends on, beyond the inputs: `None` when the pose is
    /// shown, else the results' generation, the source and the sample index.
    pub fn display_key(&self) -> DisplayKey {
        if !self.showing() {
            return None;
        }
        // The results' generation (a new plan or a new simulation of the same plan), not only
        // the plan's: a simulation run again at the same instant is another assessment.
        Some(match self.played_simulation() {
            Some(sim) => (
                self.generation,
                Source::Simulation,
                sample_index(&sim.times, self.time),
            ),
            None => (
                self.generation,
                Source::Plan,
                sample_index(&self.samples()?.times, self.time),
            ),
        })
    }

    /// The planned sample index at the timeline's time.
    pub fn plan_index(&self) -> Option<usize> {
        self.samples().map(|s| sample_index(&s.times, self.time))
    }

    /// The scenario the 3D view shows while the timeline is engaged: the planned sample at the
    /// timeline's time (its pose, its dynamic wrench, its twist for the cable speeds, the plan's
    /// robot and method), or, playing the simulation, the simulated pose at the simulation
    /// sample with the plan's wrench at that time. `None` when the pose is shown.
    pub fn scenario(&self) -> Option<Scenario> {
        let (_, source, k) = self.display_key()?;
        let plan = self.plan.as_ref()?;
        let samples = self.samples()?;
        let (pose, j) = match (source, self.played_simulation()) {
            (Source::Simulation, Some(sim)) => {
                let s = sim.result.samples.get(k)?;
                (s.state.pose(), sample_index(&samples.times, s.t))
            }
            _ => (samples.states.get(k)?.pose, k),
        };
        Some(Scenario {
            pose,
            ..samples.scenario_at(j, &plan.key.robot, plan.method)?
        })
    }

    /// Playing the simulation: replaces the assessment's tensions by the simulated ones (what
    /// the stretched cables carry), and judges those: cables outside their limits (a slack cable
    /// below its minimum) make the status "outside limits" and the verdict
    /// [`Verdict::SimulatedOutsideLimits`], whose advice is about the cables and the plan.
    ///
    /// Showing a plan whose simulation check failed: the verdict is
    /// [`Verdict::PlanNotExecutable`], never feasible.
    pub fn adjust(&self, assessment: &mut Assessment) {
        if let Some((_, Source::Plan, _)) = self.display_key() {
            if let Some(PlanResult {
                outcome: PlanOutcome::Timed { check: Some(c), .. },
                ..
            }) = &self.plan
            {
                if !c.passed && matches!(assessment.verdict, Verdict::Feasible) {
                    assessment.verdict = Verdict::PlanNotExecutable {
                        why: c.failure.clone().unwrap_or_default(),
                    };
                }
            }
            return;
        }
        let Some((_, Source::Simulation, k)) = self.display_key() else {
            return;
        };
        let (Some(sim), Some(sol)) = (self.played_simulation(), assessment.solution.as_mut())
        else {
            return;
        };
        let Some(s) = sim.result.samples.get(k) else {
            return;
        };
        if s.tensions.len() != sol.tensions.len() || !s.tensions.iter().all(|t| t.is_finite()) {
            return;
        }
        sol.tensions.clone_from(&s.tensions);
        let outside = sol.cables_outside_limits(&assessment.robot, LIMIT_TOLERANCE);
        if !outside.is_empty() {
            sol.status = TensionStatus::OutsideLimits {
                cables: outside.clone(),
            };
            if matches!(assessment.verdict, Verdict::Feasible) {
                let momentary = sim.result.momentary_slack(k);
                assessment.verdict = Verdict::SimulatedOutsideLimits {
                    cables: outside,
                    momentary,
                };
            }
        }
    }

    /// The layers' generation: changes whenever what [`MotionView::layers`] gives may change.
    pub fn layer_generation(&self) -> (u64, u64, bool, DisplayKey) {
        (
            self.generation,
            self.plan_generation,
            self.show_path,
            self.display_key(),
        )
    }

    /// The path layer (when shown and computed).
    pub fn path_layer(&self) -> Option<PathLayer<'_>> {
        match &self.plan {
            Some(PlanResult {
                outcome:
                    PlanOutcome::Timed {
                        path,
                        vias,
                        margin_scale,
                        ..
                    },
                ..
            }) if self.show_path => Some(PathLayer {
                points: path,
                vias,
                margin_scale: *margin_scale,
            }),
            _ => None,
        }
    }

    /// Playing the simulation: the planned pose at the simulation sample (the ghost) and, per
    /// cable, how much longer than its chord a slack cable is (m; 0 for a taut one).
    pub fn simulation_layers(&self) -> Option<(Pose, Vec<f64>)> {
        let Some((_, Source::Simulation, k)) = self.display_key() else {
            return None;
        };
        let s = self.played_simulation()?.result.samples.get(k)?;
        let [w, x, y, z] = s.planned_quaternion;
        let ghost = Pose {
            position: s.planned_position,
            rotation: UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z)),
        };
        let slack = s
            .tensions
            .iter()
            .zip(s.lengths.iter().zip(&s.unstretched_lengths))
            .map(|(t, (l, l0))| {
                if *t > 0.0 {
                    0.0
                } else {
                    // A slack cable under force control has no unstretched length of its own:
                    // draw it a little longer than its chord.
                    (l0 - l).max(1e-3 * l)
                }
            })
            .collect();
        Some((ghost, slack))
    }
}

fn plan_job(task: &Task, robot: &Robot) -> PlanMessage {
    let opts = task_verify_options(task)?;
    let (run, check) = run_task(task, robot, &opts)?;
    match run {
        TaskRun::Timed {
            trajectory,
            report,
            samples,
            summary,
        } => {
            let path = path_points(&samples, robot);
            let margin_scale = path_margin_scale(&path);
            Ok(PlanOutcome::Timed {
                vias: via_points(&trajectory),
                trajectory,
                report,
                samples,
                summary,
                path,
                margin_scale,
                check,
            })
        }
        TaskRun::Untimed(inf) => Ok(PlanOutcome::Untimed(inf.reason)),
    }
}

/// The robots of a simulation: the planned one, and the one that really moves (EA and payload
/// of the settings).
fn sim_robots(planned: &Robot, s: &SimSettings) -> crate::core::Result<(Robot, Robot)> {
    let mut planned = planned.clone();
    if let Some(ea) = s.stiffness {
        if !(ea.is_finite() && (1.0..=1e12).contains(&ea)) {
            return Err(crate::core::Error::Invalid(format!(
                "the cable stiffness EA must be within 1 … 1e12 N, got {ea}"
            )));
        }
        for c in &mut planned.cables {
            c.properties.axial_stiffness = ea;
        }
    }
    let actual = match s.actual_payload {
        Some(m) => planned.with_payload_mass(m)?,
        None => planned.clone(),
    };
    Ok((planned, actual))
}

/// Runs the simulation of `trajectory` (planned for `robot` with `method`) as `cdpr simulate`
/// would, with the task's `winch` limits: RK4 at 0.5 ms, or at a smaller step where the stiffest cable needs one; returns the
/// result and the step used.
fn sim_job(
    robot: &Robot,
    trajectory: &Trajectory,
    method: TensionMethod,
    settings: &SimSettings,
    winch: SimWinchLimits,
) -> SimMessage {
    let (planned, actual) = sim_robots(robot, settings)?;
    let controller = settings.controller.controller();
    let options = |dt: f64| SimOptions {
        dt,
        integrator: IntegratorKind::Rk4,
        damping: Damping::Ratio(settings.damping_ratio),
        winch,
        applied: Wrench::zero(),
    };
    let model = SimModel::new(&actual, options(DEFAULT_DT))?;
    let mut plan = SimPlan::new(trajectory, &planned, Wrench::zero(), method);
    let stable = stable_step(&model, &mut plan, 50)?;
    let dt = if DEFAULT_DT <= stable.dt_max {
        DEFAULT_DT
    } else {
        0.8 * stable.dt_max
    };
    if dt < 1e-6 {
        return Err(crate::core::Error::Invalid(format!(
            "the cables are too stiff to simulate here (highest natural frequency {:.0} rad/s); lower EA",
            stable.omega_max
        )));
    }
    let model = if dt == DEFAULT_DT {
        model
    } else {
        SimModel::new(&actual, options(dt))?
    };
    let control_dt = match controller {
        Controller::ComputedTorque(_) => 1e-3_f64.max(dt),
        _ => dt,
    };
    let result = simulate(
        &model,
        &mut plan,
        &controller,
        &RunOptions {
            duration: trajectory.duration(),
            sample_dt: SIM_SAMPLE_DT.max(dt),
            control_dt,
            initial: None,
        },
    )?;
    Ok((result, dt))
}

fn sim_outcome(
    result: SimResult,
    plan_generation: u64,
    settings: SimSettings,
    dt: f64,
) -> SimOutcome {
    let times = result.samples.iter().map(|s| s.t).collect();
    let (mut pe, mut oe) = (Vec::new(), Vec::new());
    for s in &result.samples {
        pe.push((s.state.position - s.planned_position).norm());
        let [w, x, y, z] = s.planned_quaternion;
        let planned = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        oe.push(s.state.pose().rotation.angle_to(&planned).to_degrees());
    }
    SimOutcome {
        plan_generation,
        settings,
        dt,
        result,
        times,
        position_errors: pe,
        orientation_errors_deg: oe,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn via(x: f64) -> Via {
        Via {
            name: Some(format!("{x}")),
            position: [x, 0.0, 1.0],
            rpy: [0.0; 3],
            duration: None,
            stop: None,
            blend: None,
        }
    }

    #[test]
    fn timeline_times_map_to_the_last_sample_at_or_before() {
        let times = [0.0, 0.1, 0.2, 0.25];
        assert_eq!(sample_index(&times, -1.0), 0);
        assert_eq!(sample_index(&times, 0.0), 0);
        assert_eq!(sample_index(&times, 0.099), 0);
        assert_eq!(sample_index(&times, 0.1), 1);
        assert_eq!(sample_index(&times, 0.2499), 2);
        assert_eq!(sample_index(&times, 0.25), 3);
        assert_eq!(sample_index(&times, 9.0), 3);
        assert_eq!(sample_index(&times, f64::NAN), 0);
        assert_eq!(sample_index(&[], 1.0), 0);
        // Every sample time maps to its own sample.
        let many: Vec<f64> = (0..=1000).map(|k| f64::from(k) * 1e-3).collect();
        for (k, t) in many.iter().enumerate() {
            assert_eq!(sample_index(&many, *t), k);
        }
    }

    #[test]
    fn vias_reorder_add_and_delete() {
        let mut m = MotionView::default();
        m.task.vias = vec![via(0.0), via(1.0), via(2.0)];
        let names = |m: &MotionView| -> Vec<String> {
            m.task
                .vias
                .iter()
                .map(|v| v.name.clone().unwrap_or_default())
                .collect()
        };
        m.selected = Some(0);
        m.move_selected(1);
        assert_eq!(names(&m), ["1", "0", "2"]);
        assert_eq!(m.selected, Some(1));
        m.move_selected(1);
        m.move_selected(1);
        assert_eq!(names(&m), ["1", "2", "0"], "clamped at the end");
        m.selected = Some(0);
        m.move_selected(-1);
        assert_eq!(names(&m), ["1", "2", "0"], "clamped at the start");
        assert_eq!(move_via(&mut m.task.vias, 2, 0), 0);
        assert_eq!(names(&m), ["0", "1", "2"]);
        // Added after the selected one, named by the count.
        m.selected = Some(0);
        m.add_via(&PoseInput {
            position: [0.5, 0.5, 1.5],
            rpy_deg: [0.0, 0.0, 10.0],
        });
        assert_eq!(m.selected, Some(1));
        assert_eq!(m.task.vias[1].position, [0.5, 0.5, 1.5]);
        assert_eq!(m.task.vias[1].rpy, [0.0, 0.0, 10.0]);
        assert_eq!(names(&m), ["0", "via 4", "1", "2"]);
        m.selected = Some(3);
        m.delete_selected();
        assert_eq!(names(&m), ["0", "via 4", "1"]);
        assert_eq!(m.selected, Some(2));
        for _ in 0..3 {
            m.delete_selected();
        }
        assert!(m.task.vias.is_empty() && m.selected.is_none());
    }

    #[test]
    fn a_saved_task_loads_back_with_the_same_waypoints_and_settings() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("t.toml");
        let mut m = MotionView::default();
        m.task.vias = vec![via(-1.0), via(0.5), via(1.0)];
        m.task.vias[1].rpy = [1.0, -2.0, 30.0];
        m.task.vias[2].duration = Some(1.25);
        m.task.profile = Some("time-optimal".into());
        m.task.payload = Some(120.0);
        m.task.tension_min = Some(10.0);
        m.task.tension_max = Some(f64::INFINITY);
        m.task.cable_speed_max = Some(1.5);
        m.task.grid = Some(200);
        m.task.method = Some("exact-lp".into());
        m.save_task(&path, "seed8").expect("saved");
        let back = load_task(&path).expect("loaded");
        assert_eq!(back.robot.as_deref(), Some("seed8"));
        assert_eq!(
            Task {
                robot: None,
                ..back
            },
            m.task
        );
        // No temporary is left beside it; a bad file is an error naming it.
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .expect("dir")
            .map(|e| e.expect("entry").file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
        std::fs::write(&path, "[[via]]\nposition = [1, 2]\n").expect("write");
        let e = load_task(&path).expect_err("bad file").to_string();
        assert!(e.contains("t.toml"), "{e}");
    }

    #[test]
    fn playback_advances_at_the_speed_factor_and_stops_at_the_end() {
        let robot = crate::core::load_robot("seed8").expect("seed8");
        let mut m = MotionView::default();
        m.task.vias = vec![via(0.0), via(0.5)];
        m.task.duration = Some(1.0);
        m.task.dt = Some(0.01);
        m.start_plan(&robot);
        let start = std::time::Instant::now();
        while m.plan_running() {
            assert!(start.elapsed().as_secs() < 60);
            m.poll();
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        assert_eq!(m.plan_status, JobStatus::Done);
        assert_eq!(m.duration(), 1.0);
        let pose = PoseInput::home(&robot);
        m.tick(0.0, &pose);
        assert!(m.showing(), "a new trajectory is shown");
        m.speed = 0.5;
        m.toggle_play(&pose);
        m.tick(0.2, &pose);
        assert!((m.time - 0.1).abs() < 1e-12, "{}", m.time);
        m.tick(10.0, &pose);
        assert!(m.playing, "a long frame is clamped to 0.25 s");
        for k in 0..20 {
            m.tick(10.0 + 0.25 * f64::from(k + 1), &pose);
        }
        assert_eq!(m.time, 1.0);
        assert!(!m.playing);
        // The scenario is the last sample's pose; editing the pose shows the pose again.
        let k = m.plan_index().expect("index");
        let s = m.scenario().expect("scenario");
        assert_eq!(s.pose, m.samples().expect("samples").states[k].pose);
        let moved = PoseInput {
            position: [0.1, 0.0, 1.0],
            ..pose
        };
        m.tick(20.0, &moved);
        assert!(!m.showing() && m.scenario().is_none());
    }

    #[test]
    fn a_simulation_that_arrives_while_playing_keeps_playing() {
        let robot = crate::core::load_robot("seed8").expect("seed8");
        let mut m = MotionView::default();
        m.task.vias = vec![via(0.0), via(0.5)];
        m.task.duration = Some(1.0);
        m.start_plan(&robot);
        while m.plan_running() {
            m.poll();
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        let pose = PoseInput::home(&robot);
        m.tick(0.0, &pose);
        m.toggle_play(&pose);
        m.start_simulation();
        let mut now = 0.0;
        while m.sim_running() {
            m.poll();
            now += 0.001;
            m.tick(now, &pose);
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        m.poll();
        now += 0.001;
        m.tick(now, &pose);
        assert_eq!(m.sim_status, JobStatus::Done);
        assert!(
            m.playing || m.time >= m.duration(),
            "{} {}",
            m.playing,
            m.time
        );
        assert!(m.showing() && m.played_simulation().is_some());
    }
}
