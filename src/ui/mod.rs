//! The interactive viewer's user interface (egui): inputs, state, panels, gizmo, undo, scene files.
//!
//! [`viewer_ui`] draws one frame into any `egui::Ui`: keyboard shortcuts, the side panel
//! ([`panels`], [`workspace_panel`], [`sweep_panel`], [`motion_panel`]), the motion timeline
//! under the 3D view once a trajectory exists ([`motion_panel::timeline_ui`]), the 3D view
//! ([`view3d`]), the help window and a clicked cable's limits editor ([`cable_editor`]), then records the pose in the undo [`history`]. Input handlers edit only the
//! [`Inputs`]; [`ViewerState::update`] runs after them (before the panels read the results, after
//! the 3D view's drag, and once more at the end) and is the one place that calls the core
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
pub use file_actions::{load_scene, save_scene};
pub use host::ViewHost;
pub use inputs::{Inputs, PoseInput};
pub use scene_file::SceneFile;
pub use state::ViewerState;

use egui::{Key, Modifiers, Ui};

use crate::render::ViewPreset;

/// Width of the side panel, points.
pub const PANEL_WIDTH: f32 = 370.0;

/// One frame of the viewer in `ui`.
pub fn viewer_ui(ui: &mut Ui, s: &mut ViewerState) {
    shortcuts(ui.ctx(), s);
    let now = ui.input(|i| i.time);
    s.motion.tick(now, &s.inputs.pose);
    if s.workspace.repaint.is_none() {
        s.workspace.repaint = Some(ui.ctx().clone());
    }
    let mut changed = s.update();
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
    panels::help_window(ui.ctx(), &mut s.view.show_help, &mut s.view.gizmo_scale);
    cable_editor::cable_editor_ui(ui.ctx(), s);
    file_actions::dialog_ui(ui.ctx(), s);
    file_actions::prompt_ui(ui.ctx(), s);
    // The panels' edits of this frame: assessed now, so the host draws this frame's state.
    changed |= s.update();
    if changed {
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

/// One arrow-key nudge of the platform, m.
pub const NUDGE_M: f64 = 0.01;
/// One Shift+arrow-key nudge of the platform, m.
pub const NUDGE_LARGE_M: f64 = 0.1;

/// The world axis and sense an arrow or Page key nudges the platform along.
fn nudge_axis(key: Key) -> Option<(usize, f64)> {
    match key {
        Key::ArrowRight => Some((0, 1.0)),
        Key::ArrowLeft => Some((0, -1.0)),
        Key::ArrowUp => Some((1, 1.0)),
        Key::ArrowDown => Some((1, -1.0)),
        Key::PageUp => Some((2, 1.0)),
        Key::PageDown => Some((2, -1.0)),
        _ => None,
    }
}

/// The keyboard shortcuts (none while the unsaved-changes prompt asks; only Ctrl+Q and Ctrl+S
/// while a text field has the keyboard).
pub fn shortcuts(ctx: &egui::Context, s: &mut ViewerState) {
    if s.session.prompt.is_some() {
        return;
    }
    let pressed = |m: Modifiers, k: Key| ctx.input_mut(|i| i.consume_key(m, k));
    if pressed(Modifiers::COMMAND, Key::Q) {
        s.request(session::Action::Quit);
    }
    if pressed(Modifiers::COMMAND | Modifiers::SHIFT, Key::S) {
        file_actions::open_dialog(s, file_dialog::Purpose::SaveSceneAs);
    }
    if pressed(Modifiers::COMMAND, Key::S) {
        file_actions::save_action(s);
    }
    if ctx.egui_wants_keyboard_input() {
        return;
    }
    if pressed(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z) || pressed(Modifiers::COMMAND, Key::Y)
    {
        s.redo();
    }
    if pressed(Modifiers::COMMAND, Key::Z) {
        s.undo();
    }
    if pressed(Modifiers::COMMAND, Key::O) {
        file_actions::load_action(s);
    }
    if pressed(Modifiers::NONE, Key::H) {
        s.reset_home();
    }
    // Arrow keys nudge the platform along x and y, Page Up / Page Down along z (Shift: larger).
    // Every press counts, with the Shift it was pressed with (several can come in one frame).
    let nudges: Vec<(usize, f64)> = ctx.input_mut(|i| {
        let mut out = Vec::new();
        i.events.retain(|e| match e {
            egui::Event::Key {
                key,
                pressed: true,
                modifiers,
                ..
            } if !modifiers.command && !modifiers.alt => match nudge_axis(*key) {
                Some((axis, sign)) => {
                    let step = if modifiers.shift {
                        NUDGE_LARGE_M
                    } else {
                        NUDGE_M
                    };
                    out.push((axis, sign * step));
                    false
                }
                None => true,
            },
            _ => true,
        });
        out
    });
    for (axis, by) in nudges {
        s.nudge(axis, by);
    }
    if pressed(Modifiers::NONE, Key::F) {
        let a = aspect(s);
        s.fit_camera(a);
    }
    for (key, preset) in [
        (Key::Num1, ViewPreset::Iso),
        (Key::Num2, ViewPreset::Front),
        (Key::Num3, ViewPreset::Top),
        (Key::Num4, ViewPreset::Side),
    ] {
        if pressed(Modifiers::NONE, key) {
            let a = aspect(s);
            s.set_preset(preset, a);
        }
    }
    if pressed(Modifiers::NONE, Key::Num5) {
        s.toggle_projection();
    }
    if pressed(Modifiers::NONE, Key::F1)
        || pressed(Modifiers::SHIFT, Key::Questionmark)
        || pressed(Modifiers::NONE, Key::Questionmark)
    {
        s.view.show_help = !s.view.show_help;
    }
    if pressed(Modifiers::NONE, Key::Space) && s.motion.samples().is_some() {
        let pose = s.inputs.pose;
        s.motion.toggle_play(&pose);
    }
    if pressed(Modifiers::NONE, Key::G) {
        s.view.show_gizmo = !s.view.show_gizmo;
        s.view.drag = None;
    }
    // [ and ] shrink and grow the gizmo by one step, within its range.
    for (key, factor) in [
        (Key::OpenBracket, 1.0 / gizmo::GIZMO_SCALE_STEP),
        (Key::CloseBracket, gizmo::GIZMO_SCALE_STEP),
    ] {
        if pressed(Modifiers::NONE, key) {
            s.view.gizmo_scale = gizmo::clamp_gizmo_scale(s.view.gizmo_scale * factor);
        }
    }
    if pressed(Modifiers::NONE, Key::F3) {
        s.view.show_debug = !s.view.show_debug;
    }
    // Esc closes an open file dialog first (the dialog takes it).
    if !s.session.dialog.is_open() && pressed(Modifiers::NONE, Key::Escape) {
        s.view.drag = None;
        s.view.show_help = false;
        s.view.cable_editor = None;
    }
}
