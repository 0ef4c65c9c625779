//! The interactive viewer's user interface (egui): inputs, state, panels, gizmo, undo, scene files.
//!
//! [`viewer_ui`] draws one frame into any `egui::Ui`: keyboard shortcuts, the side panel
//! ([`panels`], [`workspace_panel`], [`sweep_panel`], [`motion_panel`]), the motion timeline
//! under the 3D view once a trajectory exists ([`motion_panel::timeline_ui`]), the 3D view
//! ([`view3d`]), the help window and a clicked cable's limits editor ([`cable_editor`]), then records the pose in the undo [`history`]. Input handlers edit only the
//! [`Inputs`]. The 3D view's pointer input comes first ([`view3d::view_input`]), so that every
//! panel shows the pose a drag gives in the same frame; [`ViewerState::update`] runs after the
//! input handlers (before the panels read the results, after the panels' edits, and once more at
//! the end) and is the one place that calls the core
//! ([`crate::core::assess_with`]), sweeps, and builds the [`crate::render::Scene`] with its layers.
//! The window ([`crate::app`]), the kittest tests and the benches host the 3D view the same way,
//! through [`host::ViewHost`]. The drag math is pure and tested ([`gizmo`]); frame timing is in
//! [`stats`]. Work is kept by [`session`] (undo over every input, the modified mark, the
//! unsaved-changes prompt before quitting, loading or switching robot), [`autosave`] (the last
//! state, in the user's configuration folder) and [`file_dialog`] (Open / Save As). Module dependencies point one way: `inputs` ← `workspace`, `sweep` ← `state` ←
//! panels and view.

pub mod autosave;
pub mod cable_editor;
pub mod cable_hover;
pub mod command;
pub mod compose;
pub mod fields;
pub mod file_actions;
pub mod file_dialog;
pub mod gizmo;
pub mod history;
pub mod host;
pub mod inputs;
pub mod job;
pub mod motion;
pub mod motion_panel;
pub mod panels;
pub mod plot_axes;
pub mod scene_file;
pub mod session;
pub mod shown;
pub mod state;
pub mod stats;
pub mod style;
pub mod sweep;
pub mod sweep_panel;
pub mod view3d;
pub mod view_cube;
pub mod workspace;
pub mod workspace_panel;

pub use crate::core::Verdict;
pub use command::{NUDGE_LARGE_M, NUDGE_M};
pub use file_actions::{load_scene, save_scene};
pub use host::ViewHost;
pub use inputs::{Inputs, PoseInput};
pub use scene_file::SceneFile;
pub use state::ViewerState;

use egui::Ui;

/// Width of the side panel, points.
pub const PANEL_WIDTH: f32 = 370.0;

/// One frame of the viewer in `ui`.
pub fn viewer_ui(ui: &mut Ui, s: &mut ViewerState) {
    let a = aspect(s);
    command::shortcuts(ui.ctx(), s, a);
    let now = ui.input(|i| i.time);
    s.motion.tick(now, &s.inputs.pose);
    if s.workspace.repaint.is_none() {
        s.workspace.repaint = Some(ui.ctx().clone());
    }
    // The 3D view's drag first: everything laid out below shows the pose it gives.
    view3d::view_input(ui, s);
    s.update();
    egui::Panel::left("cdpr_panel")
        .resizable(true)
        .default_size(PANEL_WIDTH)
        .show(ui, |ui| panels::side_panel_ui(ui, s));
    if s.motion.samples().is_some() {
        egui::Panel::bottom("cdpr_timeline")
            .resizable(false)
            .show(ui, |ui| motion_panel::timeline_ui(ui, s));
    }
    egui::CentralPanel::no_frame().show(ui, |ui| view3d::view3d_ui(ui, s));
    command::help_window(ui.ctx(), &mut s.view.show_help, &mut s.view.gizmo_scale);
    cable_editor::cable_editor_ui(ui.ctx(), s);
    file_actions::dialog_ui(ui.ctx(), s);
    file_actions::prompt_ui(ui.ctx(), s);
    // The panels' and windows' edits of this frame: assessed now, so the host draws this
    // frame's state; what was laid out before them shows it next frame.
    if s.update() {
        ui.ctx().request_repaint();
    }
    if s.workspace.is_running() || s.motion.plan_running() || s.motion.sim_running() {
        ui.ctx()
            .request_repaint_after(std::time::Duration::from_millis(50));
    }
    if s.motion.playing {
        ui.ctx().request_repaint();
    }
    let settled = !ui.input(|i| i.pointer.any_down());
    s.history.observe(&s.current_edit(), settled);
    if settled && !s.autosave(false) && s.session.autosave_pending {
        ui.ctx().request_repaint_after(autosave::AUTOSAVE_INTERVAL);
    }
}

fn aspect(s: &ViewerState) -> f32 {
    s.view
        .viewport
        .map_or(16.0 / 9.0, |r| r.width().max(1.0) / r.height().max(1.0))
}
