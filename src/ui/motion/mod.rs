//! The viewer's motion state: waypoints and timing settings (a [`Task`]), the trajectory and the
//! simulation computed in the background, and the timeline that plays them.
//!
//! The waypoints and settings are a core [`Task`], so the panel edits exactly what a task file
//! holds and [`MotionView::save_task`] / [`load_task`] round-trip it (saved atomically).
//! [`MotionView::start_plan`] plans and samples the task ([`Task::run`], what `cdpr trajectory
//! --task` computes) as a background [`super::job::Job`] for the viewer's robot with its panel limits and payload,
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
//! hanging ([`MotionView::simulation_layers`]). The path is a scene layer coloured by margin.
//! The timeline's side is in `playback.rs`, the jobs' work in `work.rs`.

use std::path::Path as FsPath;

use crate::core::executable::{sim_winch_limits, SimulationCheck};
use crate::core::sim::{Controller, Gains, SimResult, DEFAULT_DAMPING_RATIO};
use crate::core::trajectory::{Samples, Summary, Task, TimeOptimalReport, Trajectory, Via};
use crate::core::{Robot, TensionMethod};
use crate::render::path::PathPoint;

mod playback;
mod work;
use work::{plan_job, sim_job, sim_outcome};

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
