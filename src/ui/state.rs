//! The viewer's state: what the user set ([`Inputs`]), what the core made of it ([`Solved`]), and
//! the view (camera, drag, history, messages).
//!
//! Data flows one way. Panels, the gizmo, shortcuts and scene files only edit [`Inputs`] (plain
//! numbers, cheap to compare). [`ViewerState::solve`] runs once per frame after the UI: when the
//! inputs differ from those last solved it builds the effective robot (file limits or the
//! override, payload mass), the pose, the wrench, runs `ik`, the frame check, the one persistent
//! [`TensionSolver`], the conditioning, the cable speeds and the grasp, and builds the render
//! [`Scene`]. Any failure (IK error, singular `J_inv`, outside the frame, infeasible, bad limits)
//! becomes a [`Verdict`] shown in the panel and the 3D view; the last good scene stays on screen
//! marked stale, so the UI never stops and no NaN reaches the GPU.

use std::time::Instant;

use glam::{Quat, Vec3};
use nalgebra::{Vector3, Vector6};
use serde::{Deserialize, Serialize};

use crate::core::grasp::{solve_grasp, GraspMethod, GraspRequest, GraspSolution};
use crate::core::kinematics::{ik, points_outside_frame, CableState};
use crate::core::model_file::{load_robot, DEFAULT_ROBOT};
use crate::core::tension::{TensionMethod, TensionSolution, TensionSolver, TensionStatus};
use crate::core::{gravity_wrench, Pose, Robot, Wrench};
use crate::render::{Camera, Scene, SceneStyle, ViewPreset};

use super::gizmo::{Drag, GizmoPose};
use super::history::History;
use super::workspace::{SweepView, WorkspaceView};

/// Platform pose as the panel edits it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PoseInput {
    /// Position x, y, z, world, m.
    pub position: [f64; 3],
    /// Roll, pitch, yaw, degrees.
    pub rpy_deg: [f64; 3],
}

impl PoseInput {
    /// The robot's home pose (home position, level).
    pub fn home(robot: &Robot) -> Self {
        let h = robot.home_position;
        Self {
            position: [h.x, h.y, h.z],
            rpy_deg: [0.0; 3],
        }
    }

    /// The core pose, or why not.
    pub fn to_pose(&self) -> crate::core::Result<Pose> {
        Pose::from_rpy_deg(self.position, self.rpy_deg)
    }

    /// The gizmo's f32 form.
    pub fn to_gizmo(&self) -> Option<GizmoPose> {
        let pose = self.to_pose().ok()?;
        let q = pose.rotation;
        let p = GizmoPose {
            position: Vec3::new(
                self.position[0] as f32,
                self.position[1] as f32,
                self.position[2] as f32,
            ),
            rotation: Quat::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize(),
        };
        (p.position.is_finite() && p.rotation.is_finite()).then_some(p)
    }

    /// From the gizmo's f32 form; `None` for anything non-finite.
    pub fn from_gizmo(g: &GizmoPose) -> Option<Self> {
        let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            f64::from(g.rotation.w),
            f64::from(g.rotation.x),
            f64::from(g.rotation.y),
            f64::from(g.rotation.z),
        ));
        let pose = Pose {
            position: Vector3::new(
                f64::from(g.position.x),
                f64::from(g.position.y),
                f64::from(g.position.z),
            ),
            rotation: q,
        };
        if !pose.is_finite() {
            return None;
        }
        // Round to µm and 1e-4° so the panel shows tidy numbers and undo compares exactly.
        let r = |v: f64, k: f64| (v * k).round() / k + 0.0;
        let [a, b, c] = pose.rpy_deg();
        Some(Self {
            position: [
                r(pose.position.x, 1e6),
                r(pose.position.y, 1e6),
                r(pose.position.z, 1e6),
            ],
            rpy_deg: [r(a, 1e4), r(b, 1e4), r(c, 1e4)],
        })
    }

    /// Replaces non-finite numbers by `fallback`'s; returns true when something was replaced.
    pub fn sanitise(&mut self, fallback: &PoseInput) -> bool {
        let mut bad = false;
        for k in 0..3 {
            if !self.position[k].is_finite() {
                self.position[k] = fallback.position[k];
                bad = true;
            }
            if !self.rpy_deg[k].is_finite() {
                self.rpy_deg[k] = fallback.rpy_deg[k];
                bad = true;
            }
        }
        bad
    }
}

/// The external load.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WrenchInput {
    /// Payload mass, kg (replaces the model's).
    pub payload_mass: f64,
    /// Extra force on the platform, world, N.
    pub force: [f64; 3],
    /// Extra moment on the platform, world, N·m.
    pub moment: [f64; 3],
    /// Add the weight of platform and payload.
    pub gravity: bool,
}

/// Tension limits: the model's, or one pair for every cable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LimitsInput {
    /// Use `min` and `max` for every cable instead of the model's limits.
    pub override_model: bool,
    /// Least tension, N.
    pub min: f64,
    /// Greatest tension, N.
    pub max: f64,
}

/// The twist for which cable speeds are shown.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TwistInput {
    /// Linear velocity, world, m/s.
    pub linear: [f64; 3],
    /// Angular velocity, world, rad/s.
    pub angular: [f64; 3],
}

/// The grasp problem.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GraspInput {
    /// Solve the grasp (needs a robot with a gripper).
    pub enabled: bool,
    /// Object mass, kg.
    pub object_mass: f64,
    /// Friction coefficient μ.
    pub mu: f64,
    /// Torsional friction coefficient γ.
    pub gamma: f64,
    /// Squeeze force per finger, N.
    pub squeeze: f64,
    /// Method.
    pub method: GraspMethod,
}

/// Everything the solve depends on.
#[derive(Debug, Clone, PartialEq)]
pub struct Inputs {
    /// The pose.
    pub pose: PoseInput,
    /// The load.
    pub wrench: WrenchInput,
    /// The tension method.
    pub method: TensionMethod,
    /// The limits.
    pub limits: LimitsInput,
    /// The twist for cable speeds.
    pub twist: TwistInput,
    /// The grasp.
    pub grasp: GraspInput,
}

impl Inputs {
    /// Defaults for `robot`: home pose, its payload and limits, gravity on, exact-qp.
    pub fn for_robot(robot: &Robot) -> Self {
        let (min, max) = robot
            .cables
            .first()
            .map_or((0.0, 1000.0), |c| (c.limits.min, c.limits.max));
        let g = robot.gripper;
        Self {
            pose: PoseInput::home(robot),
            wrench: WrenchInput {
                payload_mass: robot.payload_mass,
                force: [0.0; 3],
                moment: [0.0; 3],
                gravity: true,
            },
            method: TensionMethod::DEFAULT,
            limits: LimitsInput {
                override_model: false,
                min,
                max: if max.is_finite() { max } else { 1e4 },
            },
            twist: TwistInput {
                linear: [0.1, 0.0, 0.0],
                angular: [0.0; 3],
            },
            grasp: GraspInput {
                enabled: g.is_some(),
                object_mass: 1.0,
                mu: g.map_or(0.5, |g| g.mu),
                gamma: g.map_or(0.01, |g| g.gamma),
                squeeze: 30.0,
                method: GraspMethod::Socp,
            },
        }
    }
}

/// What the viewer says about the current pose, worst first.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Feasible tensions within the limits, platform inside the frame.
    Feasible,
    /// The pseudo-inverse (or another method) puts these cables outside their limits.
    OutsideLimits(Vec<usize>),
    /// No tensions within the limits (or the method failed / unbounded); the reason.
    Infeasible(String),
    /// `J_inv` is singular here.
    Singular(String),
    /// These cable attachment points (1-based) are outside the frame's box.
    OutsideFrame(Vec<usize>),
    /// The inputs could not be solved at all (IK failed, bad limits); the error.
    Failed(String),
}

impl Verdict {
    /// True only for [`Verdict::Feasible`].
    pub fn is_ok(&self) -> bool {
        matches!(self, Verdict::Feasible)
    }

    /// A short word: feasible, outside-limits, infeasible, singular, outside-frame, failed.
    pub fn kind(&self) -> &'static str {
        match self {
            Verdict::Feasible => "feasible",
            Verdict::OutsideLimits(_) => "outside-limits",
            Verdict::Infeasible(_) => "infeasible",
            Verdict::Singular(_) => "singular",
            Verdict::OutsideFrame(_) => "outside-frame",
            Verdict::Failed(_) => "failed",
        }
    }

    /// One line for the status bar.
    pub fn text(&self) -> String {
        let list = |v: &[usize]| {
            v.iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        };
        match self {
            Verdict::Feasible => "feasible: every tension within its limits".into(),
            Verdict::OutsideLimits(c) => {
                format!("not feasible: cables {} outside their limits", list(c))
            }
            Verdict::Infeasible(r) => format!("infeasible: {r}"),
            Verdict::Singular(r) => format!("singular: {r}"),
            Verdict::OutsideFrame(p) => format!(
                "outside the frame: attachment points {} are outside the frame's box",
                list(p)
            ),
            Verdict::Failed(e) => format!("cannot solve: {e}"),
        }
    }
}

/// The core's answer for the current inputs.
#[derive(Debug, Clone)]
pub struct Solved {
    /// Inverse kinematics (`None` when it failed).
    pub cables: Option<CableState>,
    /// The tension distribution (`None` when IK failed).
    pub solution: Option<TensionSolution>,
    /// The condition number of `J_inv` (∞ when singular).
    pub condition_number: Option<f64>,
    /// Cable speeds for the twist, m/s.
    pub speeds: Vec<f64>,
    /// The grasp, or why it could not be solved; `None` when off or no gripper.
    pub grasp: Option<Result<GraspSolution, String>>,
    /// The verdict.
    pub verdict: Verdict,
    /// The picture (the last good one when this state has none).
    pub scene: Option<Scene>,
    /// True when `scene` belongs to an earlier state (this one could not be pictured).
    pub scene_stale: bool,
    /// The external wrench used, world.
    pub wrench: Wrench,
    /// Time of the last solve (IK + tensions + grasp + scene), ms.
    pub solve_ms: f64,
    /// Spheres of `scene` that belong to the robot; workspace points follow them.
    pub scene_base_spheres: usize,
    /// The [`WorkspaceView::drawn_generation`] whose points `scene` holds, if any.
    pub workspace_drawn: Option<u64>,
}

impl Default for Solved {
    fn default() -> Self {
        Self {
            cables: None,
            solution: None,
            condition_number: None,
            speeds: Vec::new(),
            grasp: None,
            verdict: Verdict::Failed("not solved yet".into()),
            scene: None,
            scene_stale: false,
            wrench: Wrench::zero(),
            solve_ms: 0.0,
            scene_base_spheres: 0,
            workspace_drawn: None,
        }
    }
}

/// A message for the user (robot and scene files, saving).
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    /// The words.
    pub text: String,
    /// Shown in the error colour.
    pub is_error: bool,
}

/// Frame timing, filled in by the host (the window or a test).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FrameStats {
    /// CPU time of the last frame (UI, solve, 3D and egui rendering submitted), ms.
    pub frame_ms: f64,
    /// Smoothed frame time, ms.
    pub frame_ms_avg: f64,
    /// Of the frame: the egui pass (UI and solve), ms.
    pub ui_ms: f64,
    /// Of the frame: 3D draw, egui tessellation and painting, submit and present, ms.
    pub render_ms: f64,
    /// Time between the last two frames, ms.
    pub interval_ms: f64,
    /// The adapter in words.
    pub adapter: String,
    /// Frames drawn so far.
    pub frames: u64,
}

/// Things that only the view needs.
#[derive(Debug, Clone)]
pub struct ViewState {
    /// Show the help window.
    pub show_help: bool,
    /// Show the frame-time overlay.
    pub show_debug: bool,
    /// Text of the robot file field.
    pub robot_path: String,
    /// Text of the scene file field.
    pub scene_path: String,
    /// The last message.
    pub message: Option<Message>,
    /// The drag in progress, if any.
    pub drag: Option<Drag>,
    /// Handle under the cursor.
    pub hovered: Option<super::gizmo::Handle>,
    /// Fit the camera to the scene at the next frame.
    pub fit_pending: bool,
    /// The 3D view's rectangle, points (set by the UI each frame; the host renders at its size).
    pub viewport: Option<egui::Rect>,
    /// The texture holding the rendered 3D view (set by the host).
    pub texture: Option<egui::TextureId>,
    /// Timing.
    pub stats: FrameStats,
}

impl Default for ViewState {
    fn default() -> Self {
        Self {
            show_help: false,
            show_debug: false,
            robot_path: String::new(),
            scene_path: "scene.toml".into(),
            message: None,
            drag: None,
            hovered: None,
            fit_pending: true,
            viewport: None,
            texture: None,
            stats: FrameStats::default(),
        }
    }
}

/// The whole viewer state.
pub struct ViewerState {
    /// The robot as loaded (its own limits and payload).
    pub robot_file: Robot,
    /// Where it came from: a built-in name or a path.
    pub robot_source: String,
    /// The robot with the panel's limits and payload applied (rebuilt by `solve`).
    pub robot: Robot,
    /// What the user set.
    pub inputs: Inputs,
    /// The camera.
    pub camera: Camera,
    /// The one tension solver (keeps its set-up between frames).
    pub solver: TensionSolver,
    /// The answer for `solved_for`.
    pub solved: Solved,
    solved_for: Option<Inputs>,
    /// Undo/redo of the pose.
    pub history: History<PoseInput>,
    /// View-only state.
    pub view: ViewState,
    /// The workspace toggle (background computation and its points).
    pub workspace: WorkspaceView,
    /// The tensions-along-a-line plot.
    pub sweep: SweepView,
    /// Bumped whenever the robot is replaced or edited in place (results depending on it go stale).
    pub robot_generation: u64,
}

impl ViewerState {
    /// The state for `robot` loaded from `source`, at home, solved.
    pub fn new(robot: Robot, source: &str) -> Self {
        let inputs = Inputs::for_robot(&robot);
        let mut s = Self {
            robot: robot.clone(),
            robot_file: robot,
            robot_source: source.to_owned(),
            history: History::new(inputs.pose),
            inputs,
            camera: Camera::default(),
            solver: TensionSolver::new(),
            solved: Solved::default(),
            solved_for: None,
            view: ViewState::default(),
            workspace: WorkspaceView::default(),
            sweep: SweepView::default(),
            robot_generation: 0,
        };
        s.fit_camera(16.0 / 9.0);
        s.solve();
        s
    }

    /// The state for a built-in robot name or a TOML path.
    pub fn load(source: &str) -> crate::core::Result<Self> {
        Ok(Self::new(load_robot(source)?, source))
    }

    /// The seed robot (`seed8`).
    pub fn seed() -> Self {
        match Self::load(DEFAULT_ROBOT) {
            Ok(s) => s,
            // The built-in models are embedded and tested; this cannot fail in practice.
            Err(e) => panic!("built-in robot {DEFAULT_ROBOT}: {e}"),
        }
    }

    /// Switches to the robot `source` (built-in name or path). On failure the current robot stays
    /// and the error is shown and returned.
    pub fn open_robot(&mut self, source: &str) -> Result<(), String> {
        match load_robot(source.trim()) {
            Ok(robot) => {
                self.set_robot(robot, source.trim());
                self.say(format!("opened robot '{}'", self.robot_file.name), false);
                Ok(())
            }
            Err(e) => {
                let text = format!("could not open robot '{}': {e}", source.trim());
                self.say(text.clone(), true);
                Err(text)
            }
        }
    }

    /// Replaces the robot, resets the inputs to its defaults and the history.
    pub fn set_robot(&mut self, robot: Robot, source: &str) {
        self.inputs = Inputs::for_robot(&robot);
        self.robot = robot.clone();
        self.robot_file = robot;
        self.robot_source = source.to_owned();
        self.history.reset(self.inputs.pose);
        self.view.drag = None;
        self.view.fit_pending = true;
        self.solver = TensionSolver::new();
        self.solved_for = None;
        self.solved = Solved::default();
        self.robot_generation += 1;
        self.workspace.reset();
    }

    /// Shows a message.
    pub fn say(&mut self, text: impl Into<String>, is_error: bool) {
        self.view.message = Some(Message {
            text: text.into(),
            is_error,
        });
    }

    /// Fits the camera to the robot for a viewport of `aspect`, keeping its direction.
    pub fn fit_camera(&mut self, aspect: f32) {
        let (lo, hi) = match &self.solved.scene {
            Some(s) => s.bounds,
            None => {
                let (lo, hi) = self.robot_file.frame_bounds();
                (
                    Vec3::new(lo.x as f32, lo.y as f32, lo.z as f32),
                    Vec3::new(hi.x as f32, hi.y as f32, hi.z as f32),
                )
            }
        };
        if lo.is_finite() && hi.is_finite() {
            self.camera.fit(lo, hi, aspect);
        }
    }

    /// Turns the camera to a preset and fits the robot.
    pub fn set_preset(&mut self, preset: ViewPreset, aspect: f32) {
        self.camera.set_preset(preset);
        self.fit_camera(aspect);
    }

    /// Puts the platform back at the robot's home pose (one undo step).
    pub fn reset_home(&mut self) {
        self.inputs.pose = PoseInput::home(&self.robot_file);
    }

    /// Undoes the last pose edit.
    pub fn undo(&mut self) {
        if let Some(p) = self.history.undo(&self.inputs.pose) {
            self.inputs.pose = p;
            self.view.drag = None;
        }
    }

    /// Redoes the last undone pose edit.
    pub fn redo(&mut self) {
        if let Some(p) = self.history.redo() {
            self.inputs.pose = p;
            self.view.drag = None;
        }
    }

    /// A box positions are kept in: the frame's box grown by half its diagonal.
    pub fn position_bounds(&self) -> (Vec3, Vec3) {
        let (lo, hi) = self.robot_file.frame_bounds();
        let lo = Vec3::new(lo.x as f32, lo.y as f32, lo.z as f32);
        let hi = Vec3::new(hi.x as f32, hi.y as f32, hi.z as f32);
        let m = 0.5 * (hi - lo).length().max(0.1);
        (lo - Vec3::splat(m), hi + Vec3::splat(m))
    }

    /// Solves the current inputs if they changed since the last solve. Returns true when it solved.
    pub fn solve(&mut self) -> bool {
        let home = PoseInput::home(&self.robot_file);
        if self.inputs.pose.sanitise(&home) {
            self.say("a pose value was not a finite number; it was reset", true);
        }
        // Keep positions inside the generous box around the frame.
        let (lo, hi) = self.position_bounds();
        for k in 0..3 {
            self.inputs.pose.position[k] =
                self.inputs.pose.position[k].clamp(f64::from(lo[k]), f64::from(hi[k]));
        }
        if self.solved_for.as_ref() == Some(&self.inputs) {
            return false;
        }
        let t0 = Instant::now();
        let previous_scene = self.solved.scene.take();
        let previous_base = self.solved.scene_base_spheres;
        self.solved = self.compute();
        if self.solved.scene.is_none() {
            self.solved.scene = previous_scene;
            self.solved.scene_base_spheres = previous_base;
            self.solved.scene_stale = self.solved.scene.is_some();
        }
        self.solved.solve_ms = t0.elapsed().as_secs_f64() * 1e3;
        self.solved_for = Some(self.inputs.clone());
        true
    }

    fn effective_robot(&self) -> Result<Robot, String> {
        let mut robot = self.robot_file.clone();
        let w = &self.inputs.wrench;
        if !(w.payload_mass.is_finite() && w.payload_mass >= 0.0) {
            return Err(format!(
                "the payload mass must be a number >= 0 kg, got {}",
                w.payload_mass
            ));
        }
        robot.payload_mass = w.payload_mass;
        let l = &self.inputs.limits;
        if l.override_model {
            robot
                .set_all_limits(Some(l.min), Some(l.max))
                .map_err(|e| format!("tension limits: {e}"))?;
        }
        Ok(robot)
    }

    fn compute(&mut self) -> Solved {
        let mut out = Solved::default();
        let robot = match self.effective_robot() {
            Ok(r) => r,
            Err(e) => {
                out.verdict = Verdict::Failed(e);
                return out;
            }
        };
        self.robot = robot;
        let robot = &self.robot;
        let pose = match self.inputs.pose.to_pose() {
            Ok(p) => p,
            Err(e) => {
                out.verdict = Verdict::Failed(e.to_string());
                return out;
            }
        };
        let w = &self.inputs.wrench;
        let extra = Wrench {
            force: Vector3::from(w.force),
            moment: Vector3::from(w.moment),
        };
        let wrench = if w.gravity {
            extra + gravity_wrench(robot, &pose)
        } else {
            extra
        };
        out.wrench = wrench;
        let cables = match ik(robot, &pose) {
            Ok(c) => c,
            Err(e) => {
                out.verdict = Verdict::Failed(format!("inverse kinematics: {e}"));
                return out;
            }
        };
        let cond = cables.conditioning();
        out.condition_number = Some(cond.condition_number);
        let t = &self.inputs.twist;
        let twist = Vector6::new(
            t.linear[0],
            t.linear[1],
            t.linear[2],
            t.angular[0],
            t.angular[1],
            t.angular[2],
        );
        out.speeds = cables.cable_speeds(&twist);
        let solution = match self
            .solver
            .solve(robot, &cables, &wrench, self.inputs.method)
        {
            Ok(s) => s,
            Err(e) => {
                out.verdict = Verdict::Failed(format!("tension distribution: {e}"));
                out.cables = Some(cables);
                return out;
            }
        };
        let outside_frame = points_outside_frame(robot, &pose);
        out.verdict = match &solution.status {
            TensionStatus::Singular { rank } => Verdict::Singular(format!(
                "J_inv has rank {rank} < 6; the cables cannot hold a general load here"
            )),
            _ if !outside_frame.is_empty() => Verdict::OutsideFrame(outside_frame),
            TensionStatus::Feasible => {
                let bad =
                    solution.cables_outside_limits(robot, crate::core::tension::LIMIT_TOLERANCE);
                if bad.is_empty() {
                    Verdict::Feasible
                } else {
                    Verdict::OutsideLimits(bad)
                }
            }
            TensionStatus::OutsideLimits { cables } => Verdict::OutsideLimits(cables.clone()),
            other => Verdict::Infeasible(
                other
                    .to_string()
                    .trim_start_matches("infeasible: ")
                    .to_owned(),
            ),
        };
        if self.inputs.grasp.enabled && robot.gripper.is_some() {
            let g = &self.inputs.grasp;
            let request = GraspRequest {
                object_mass: g.object_mass,
                com_offset: Vector3::zeros(),
                mu: g.mu,
                gamma: g.gamma,
                squeeze: Some(g.squeeze),
                method: g.method,
            };
            out.grasp = Some(solve_grasp(robot, &pose, &request).map_err(|e| e.to_string()));
        }
        match Scene::build(robot, &pose, &cables, &solution, &SceneStyle::default()) {
            Ok(scene) => {
                out.scene_base_spheres = scene.spheres.len();
                out.scene = Some(scene);
            }
            Err(e) => {
                out.verdict = Verdict::Failed(format!("picture: {e}"));
            }
        }
        out.cables = Some(cables);
        out.solution = Some(solution);
        out
    }

    /// Marks the state as needing a new solve (after editing the robot in place).
    pub fn invalidate(&mut self) {
        self.solved_for = None;
        self.robot_generation += 1;
    }
}
