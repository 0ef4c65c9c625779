//! The viewer's state: what the user set ([`Inputs`]), what the core made of it (the
//! [`Assessment`]), the scene built from that, and the view (camera, drag, history, messages).
//!
//! Data flows one way: input → state → assessment → scene → pixels. Panels, the gizmo, shortcuts
//! and scene files only edit [`ViewerState::inputs`] (and the camera, and what the layers show).
//! [`ViewerState::update`] is the one step after them: when the inputs differ from those last
//! assessed it turns them into a [`crate::core::Scenario`] and calls the core's
//! [`crate::core::assess_with`] with the one persistent [`TensionSolver`] (while the motion
//! timeline is shown, the timeline's scenario instead: [`super::motion`]); it polls the workspace
//! and motion jobs, sweeps when the sweep section is open, and rebuilds the [`Scene`] from the
//! assessment and the layers (workspace points, grasp arrows, sweep marks, the motion path, the
//! planned ghost, slack cables) when either changed. It never edits
//! the inputs and nobody edits a built scene. A state the core cannot picture (IK failed, bad
//! limits) keeps the last good scene on screen, marked stale, so the UI never stops and no NaN
//! reaches the GPU. [`ViewerState::scene_generation`] tells the host when the picture must be
//! drawn again.

use std::sync::Arc;
use std::time::Instant;

use glam::Vec3;

use crate::core::cable::cable_curves;
use crate::core::model_file::{load_robot, DEFAULT_ROBOT};
use crate::core::{assess_with, Assessment, Robot, Scenario, TensionSolver};
use crate::render::cables::{model_words as cable_model_words, CURVE_POINTS};
use crate::render::load::LoadLayer;
use crate::render::scene::{CableLayer, Layers, SweepLayer};
use crate::render::{Camera, Scene, SceneStyle, ViewPreset};

use super::gizmo::Drag;
use super::history::History;
use super::inputs::{Inputs, PoseInput};
use super::motion::{DisplayKey, MotionView};
use super::session::{Edit, Session};
use super::stats::FrameStats;
use super::sweep::SweepView;
use super::workspace::WorkspaceView;

/// A message for the user (robot and scene files, saving).
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    /// The words.
    pub text: String,
    /// Shown in the error colour.
    pub is_error: bool,
}

/// Things that only the view needs.
#[derive(Debug, Clone)]
pub struct ViewState {
    /// Show the help window.
    pub show_help: bool,
    /// Show the frame-time overlay.
    pub show_debug: bool,
    /// Draw the applied wrench and the weight as arrows in the 3D view.
    pub show_load: bool,
    /// Show the pose gizmo (G); hidden, the 3D view has no handles and a left-drag orbits.
    pub show_gizmo: bool,
    /// The gizmo's size, times its default ([`super::gizmo::GIZMO_SCALE`]; keys `[` and `]`, the
    /// *gizmo size* slider; kept in the autosave).
    pub gizmo_scale: f32,
    /// Text of the robot file field.
    pub robot_path: String,
    /// Text of the scene file field.
    pub scene_path: String,
    /// The last message.
    pub message: Option<Message>,
    /// Messages at panel fields (a refused or cut value), by field label.
    pub notes: super::fields::Notes,
    /// The drag in progress, if any.
    pub drag: Option<Drag>,
    /// Handle under the cursor.
    pub hovered: Option<super::gizmo::Handle>,
    /// Cable (1..N) under the cursor, when no handle is.
    pub hovered_cable: Option<usize>,
    /// Cable (1..N) whose own limits are being edited ([`super::cable_editor`]).
    pub cable_editor: Option<usize>,
    /// Where it was clicked in the 3D view, points: the editor opens beside it (then taken).
    pub cable_editor_at: Option<egui::Pos2>,
    /// Fit the camera to the scene at the next frame.
    pub fit_pending: bool,
    /// The 3D view's rectangle, points (set by the UI each frame; the host renders at its size).
    pub viewport: Option<egui::Rect>,
    /// A pointer drag in the 3D view is in progress this frame (gizmo, orbit or pan), or the
    /// motion timeline plays (set by the UI): the picture changes every frame, and the host may
    /// draw it the cheap way (a reduced scale, no edge filter) until that stops.
    pub interacting: bool,
    /// The texture holding the rendered 3D view (set by the host).
    pub texture: Option<egui::TextureId>,
    /// Timing.
    pub stats: FrameStats,
    /// With catenary cables: how many times their sag is drawn (1: to scale; the numbers are
    /// not changed).
    pub sag_exaggeration: f32,
}

impl Default for ViewState {
    fn default() -> Self {
        Self {
            show_help: false,
            show_debug: false,
            show_load: true,
            show_gizmo: true,
            gizmo_scale: 1.0,
            robot_path: String::new(),
            scene_path: "scene.toml".into(),
            message: None,
            notes: super::fields::Notes::new(),
            drag: None,
            hovered: None,
            hovered_cable: None,
            cable_editor: None,
            cable_editor_at: None,
            fit_pending: true,
            viewport: None,
            interacting: false,
            texture: None,
            stats: FrameStats::default(),
            sag_exaggeration: 1.0,
        }
    }
}

/// What the current scene was built from: the assessment and the layers' generations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct SceneKey {
    assessment: u64,
    workspace: u64,
    sweep: Option<u64>,
    motion: (u64, u64, bool, DisplayKey),
    /// A gizmo drag is in progress (the colour range is held steady during it).
    dragging: bool,
    /// The sag exaggeration's bits.
    sag_exaggeration: u32,
    /// The load arrows are shown.
    load: bool,
}

/// The whole viewer state.
pub struct ViewerState {
    /// The robot as loaded (its own limits and payload), shared with the undo steps.
    pub robot_file: Arc<Robot>,
    /// Where it came from: a built-in name or a path.
    pub robot_source: String,
    /// What the user set.
    pub inputs: Inputs,
    /// The camera.
    pub camera: Camera,
    /// The one tension solver (keeps its set-up between frames).
    pub solver: TensionSolver,
    /// The core's answer for the inputs last assessed (its `robot` has the panel's limits and
    /// payload applied).
    pub assessment: Assessment,
    assessed_for: Option<(u64, Inputs, DisplayKey)>,
    /// Bumped with every new assessment.
    pub assessment_generation: u64,
    /// Time of the last assessment, ms.
    pub solve_ms: f64,
    /// The picture (the last good one when the current assessment has none).
    pub scene: Option<Scene>,
    /// True when `scene` belongs to an earlier state (this one could not be pictured).
    pub scene_stale: bool,
    /// Bumped whenever `scene` is rebuilt.
    pub scene_generation: u64,
    scene_key: Option<SceneKey>,
    /// Undo/redo of the robot and every input.
    pub history: History<Edit>,
    /// What was saved, the unsaved-changes prompt, quitting, autosave, recent files, dialogs.
    pub session: Session,
    /// View-only state.
    pub view: ViewState,
    /// The workspace toggle (background computation and its points).
    pub workspace: WorkspaceView,
    /// The tensions-along-a-line plot.
    pub sweep: SweepView,
    /// Waypoints, the trajectory and simulation jobs, the timeline.
    pub motion: MotionView,
    /// Bumped whenever the robot is replaced or edited in place (results depending on it go stale).
    pub robot_generation: u64,
}

impl ViewerState {
    /// The state for `robot` loaded from `source`, at home, assessed.
    pub fn new(robot: Robot, source: &str) -> Self {
        let inputs = Inputs::for_robot(&robot);
        let mut solver = TensionSolver::new();
        let pose = crate::core::Pose::from_position(robot.home_position);
        let assessment = assess_with(&mut solver, &Scenario::new(robot.clone(), pose));
        let robot = Arc::new(robot);
        let mut s = Self {
            history: History::new(Edit {
                robot: robot.clone(),
                source: source.to_owned(),
                inputs: inputs.clone(),
            }),
            robot_file: robot,
            robot_source: source.to_owned(),
            inputs,
            camera: Camera::default(),
            solver,
            assessment,
            assessed_for: None,
            assessment_generation: 0,
            solve_ms: 0.0,
            scene: None,
            scene_stale: false,
            scene_generation: 0,
            scene_key: None,
            view: ViewState::default(),
            workspace: WorkspaceView::default(),
            sweep: SweepView::default(),
            motion: MotionView::default(),
            robot_generation: 0,
            session: Session::default(),
        };
        s.mark_saved();
        s.fit_camera(16.0 / 9.0);
        s.update();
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
    pub fn open_robot(&mut self, source: &str) -> crate::core::Result<()> {
        match load_robot(source.trim()) {
            Ok(robot) => {
                self.set_robot(robot, source.trim());
                self.say(
                    format!(
                        "opened robot '{}' at its home pose; the load, method and limits you set are kept (Ctrl+Z goes back)",
                        self.robot_file.name
                    ),
                    false,
                );
                Ok(())
            }
            Err(e) => {
                self.say(
                    format!("could not open robot '{}': {e}", source.trim()),
                    true,
                );
                Err(e)
            }
        }
    }

    /// Replaces the robot, keeping the inputs the user set where they still apply
    /// ([`Inputs::carried_to`]); one undo step.
    pub fn set_robot(&mut self, robot: Robot, source: &str) {
        self.inputs = self.inputs.carried_to(&self.robot_file, &robot);
        self.replace_robot(Arc::new(robot), source);
    }

    /// Replaces the robot and everything computed for the old one; the inputs stay.
    pub(crate) fn replace_robot(&mut self, robot: Arc<Robot>, source: &str) {
        self.robot_file = robot;
        self.robot_source = source.to_owned();
        self.view.drag = None;
        self.view.fit_pending = true;
        self.solver = TensionSolver::new();
        self.assessed_for = None;
        self.scene = None;
        self.scene_stale = false;
        self.robot_generation += 1;
        self.workspace.reset();
        self.motion.reset();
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
        let (lo, hi) = match &self.scene {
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

    /// Turns the camera to a preset with its projection (orthographic for front, top, side…;
    /// perspective for iso) and fits the robot.
    pub fn set_preset(&mut self, preset: ViewPreset, aspect: f32) {
        self.camera.set_view(preset);
        self.fit_camera(aspect);
    }

    /// Switches between perspective and orthographic, keeping the direction and the size of what
    /// is at the target.
    pub fn toggle_projection(&mut self) {
        self.camera.projection = self.camera.projection.toggled();
    }

    /// Puts the platform back at the robot's home pose (one undo step).
    pub fn reset_home(&mut self) {
        self.inputs.pose = PoseInput::home(&self.robot_file);
    }

    /// Moves the platform by `by` m along world axis `axis` (0 = x, 1 = y, 2 = z: the arrow and
    /// Page keys), rounded to µm and kept within [`Self::position_bounds`] (one undo step).
    pub fn nudge(&mut self, axis: usize, by: f64) {
        let (lo, hi) = self.position_bounds();
        let Some(p) = self.inputs.pose.position.get_mut(axis) else {
            return;
        };
        let moved = ((*p + by) * 1e6).round() / 1e6;
        *p = moved.clamp(f64::from(lo[axis]), f64::from(hi[axis]));
    }

    /// Undoes the last edit (of the pose, any other input, the robot or a scene loaded).
    pub fn undo(&mut self) {
        if let Some(e) = self.history.undo(&self.current_edit()) {
            self.restore_edit(e);
        }
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self) {
        if let Some(e) = self.history.redo() {
            self.restore_edit(e);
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

    /// The one step after the input handlers: assesses the inputs if they changed, polls the
    /// workspace job, sweeps when the sweep section is open, and rebuilds the scene when the
    /// assessment or a layer changed. Returns true when anything new came out (the UI should
    /// paint again).
    pub fn update(&mut self) -> bool {
        let mut changed = self.motion.poll();
        let key = (
            self.robot_generation,
            self.inputs.clone(),
            self.motion.display_key(),
        );
        if self.assessed_for.as_ref() != Some(&key) {
            let t0 = Instant::now();
            let scenario = match self.motion.scenario() {
                // The timeline's pose in the same room: a planned or simulated motion that
                // hits an obstacle shows it.
                Some(s) => Ok(crate::core::Scenario {
                    room: self.inputs.room.clone(),
                    ..s
                }),
                None => self.inputs.scenario(&self.robot_file),
            };
            match scenario {
                Ok(scenario) => {
                    self.assessment = assess_with(&mut self.solver, &scenario);
                    self.motion.adjust(&mut self.assessment);
                    self.assessment_generation += 1;
                }
                Err(e) => self.say(format!("cannot assess this pose: {e}"), true),
            }
            self.solve_ms = t0.elapsed().as_secs_f64() * 1e3;
            self.assessed_for = Some(key);
            changed = true;
        }
        let running = self.workspace.is_running();
        self.workspace.poll();
        changed |= running && !self.workspace.is_running();
        self.workspace.refresh();
        if self.sweep.open {
            changed |=
                self.sweep
                    .update(&self.assessment.robot, &self.inputs, self.robot_generation);
        }
        let key = SceneKey {
            assessment: self.assessment_generation,
            workspace: self.workspace.drawn_generation,
            sweep: self.sweep_layer().map(|_| self.sweep.generation()),
            motion: self.motion.layer_generation(),
            dragging: self.view.drag.is_some(),
            sag_exaggeration: self.view.sag_exaggeration.to_bits(),
            load: self.view.show_load,
        };
        if self.scene_key != Some(key) {
            self.rebuild_scene();
            self.scene_key = Some(key);
            changed = true;
        }
        changed
    }

    fn sweep_layer(&self) -> Option<SweepLayer<'_>> {
        (self.sweep.open && !self.sweep.samples.is_empty()).then_some(SweepLayer {
            axis: self.sweep.axis,
            range: self.sweep.range,
            changes: &self.sweep.changes,
        })
    }

    fn rebuild_scene(&mut self) {
        let sim = self.motion.simulation_layers();
        // The cable model's curves and words, as `cdpr snapshot --cable-model` draws them.
        let model = self.assessment.cable_statics.as_ref();
        let curves = match (model, &self.assessment.cables) {
            (Some(m), Some(c)) => cable_curves(&self.assessment.robot, c, Some(m), CURVE_POINTS),
            _ => Vec::new(),
        };
        let model_words = model.map(|m| cable_model_words(m, self.view.sag_exaggeration));
        let layers = Layers {
            workspace: self.workspace.layer(),
            grasp_arrows: true,
            sweep: self.sweep_layer(),
            path: self.motion.path_layer(),
            ghost: sim.as_ref().map(|(ghost, _)| *ghost),
            slack: sim.as_ref().map(|(_, slack)| slack.as_slice()),
            cables: model_words.as_deref().map(|status| CableLayer {
                curves: &curves,
                sag_exaggeration: self.view.sag_exaggeration,
                status,
            }),
            load: self.view.show_load.then(|| LoadLayer {
                applied: self.inputs.extra_wrench(),
                gravity: self.inputs.wrench.gravity,
            }),
            surface: self.workspace.surface_layer(),
        };
        // During a drag the colour range stays that of the picture before it, so colours and the
        // colour bar do not jump mid-drag; the range is worked out again when the drag ends.
        let style = SceneStyle {
            color_range: self.view.drag.and(self.scene.as_ref()).map(|s| s.color_map),
            ..SceneStyle::default()
        };
        match Scene::build(&self.assessment, &layers, &style) {
            Ok(scene) => {
                self.scene = Some(scene);
                self.scene_stale = false;
            }
            // Keep the last good picture, marked stale; the verdict says why.
            Err(_) => self.scene_stale = self.scene.is_some(),
        }
        self.scene_generation += 1;
    }

    /// Starts the workspace job for the current robot and inputs.
    pub fn start_workspace(&mut self) {
        self.workspace
            .start(&self.assessment.robot, &self.inputs, self.robot_generation);
    }

    /// True when the workspace result was computed for other inputs or another robot.
    pub fn workspace_is_stale(&self) -> bool {
        self.workspace.is_stale(&self.inputs, self.robot_generation)
    }
}
