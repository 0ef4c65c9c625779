//! Every keyboard command of the viewer, in one enum: its keys, its line in the help window and
//! what it does (the model is rerun's `UICommand`).
//!
//! [`shortcuts`] runs the commands whose keys were pressed this frame; the help window
//! ([`help_window`]) lists [`Command::ALL`] with [`Command::key_text`] and [`Command::help`];
//! buttons show the same `key_text` in their tooltips, so a key, its help line and its button
//! cannot drift apart.
//! The arrow and Page keys' platform nudges are not commands: each press counts, with the Shift it
//! came with, so they are read from the frame's events (`nudges`).

use egui::{Key, KeyboardShortcut, ModifierNames, Modifiers, RichText, Ui};

use super::file_actions;
use super::file_dialog::Purpose;
use super::gizmo;
use super::session::Action;
use super::state::ViewerState;
use crate::render::ViewPreset;

/// A keyboard command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Command {
    /// Quit (asking first when changes are unsaved).
    Quit,
    /// Save the scene as… (a file dialog).
    SaveSceneAs,
    /// Save the scene to its file.
    SaveScene,
    /// Load the scene file named in the panel.
    LoadScene,
    /// Redo an undone edit.
    Redo,
    /// Undo an edit.
    Undo,
    /// Platform to home.
    Home,
    /// Fit the robot in view.
    Fit,
    /// Iso view, perspective.
    ViewIso,
    /// Front view, orthographic.
    ViewFront,
    /// Top view, orthographic.
    ViewTop,
    /// Side view, orthographic.
    ViewSide,
    /// Perspective or orthographic.
    ToggleProjection,
    /// Hide or show the pose gizmo.
    ToggleGizmo,
    /// A smaller pose gizmo.
    SmallerGizmo,
    /// A larger pose gizmo.
    LargerGizmo,
    /// Play or pause the motion timeline.
    PlayPause,
    /// This help.
    ToggleHelp,
    /// The frame-time overlay.
    ToggleFrameTimes,
    /// Close the help and a cable's editor; end a drag.
    Close,
}

/// Modifiers by name ("Ctrl+Shift+"), keys by symbol where they have one ("?", "[").
const SHORT_NAMES: ModifierNames<'static> = ModifierNames {
    is_short: true,
    ..ModifierNames::NAMES
};

/// A shortcut as a constant (a literal, so that `&[key!(..)]` is a `'static` slice).
macro_rules! key {
    ($modifiers:expr, $key:expr) => {
        KeyboardShortcut {
            modifiers: $modifiers,
            logical_key: $key,
        }
    };
}

impl Command {
    /// Every command, in the order keys are matched: a shortcut with more modifiers before the
    /// same key with fewer (egui matches Ctrl+S on Ctrl+Shift+S too), and the help's order.
    pub const ALL: [Command; 20] = [
        Command::Fit,
        Command::ViewIso,
        Command::ViewFront,
        Command::ViewTop,
        Command::ViewSide,
        Command::ToggleProjection,
        Command::Home,
        Command::ToggleGizmo,
        Command::SmallerGizmo,
        Command::LargerGizmo,
        Command::Redo,
        Command::Undo,
        Command::SaveSceneAs,
        Command::SaveScene,
        Command::LoadScene,
        Command::PlayPause,
        Command::Quit,
        Command::ToggleHelp,
        Command::ToggleFrameTimes,
        Command::Close,
    ];

    /// Its keys (any of them).
    pub fn keys(self) -> &'static [KeyboardShortcut] {
        const CMD: Modifiers = Modifiers::COMMAND;
        const CMD_SHIFT: Modifiers = Modifiers::COMMAND.plus(Modifiers::SHIFT);
        const NONE: Modifiers = Modifiers::NONE;
        match self {
            Command::Quit => &[key!(CMD, Key::Q)],
            Command::SaveSceneAs => &[key!(CMD_SHIFT, Key::S)],
            Command::SaveScene => &[key!(CMD, Key::S)],
            Command::LoadScene => &[key!(CMD, Key::O)],
            Command::Redo => &[key!(CMD_SHIFT, Key::Z), key!(CMD, Key::Y)],
            Command::Undo => &[key!(CMD, Key::Z)],
            Command::Home => &[key!(NONE, Key::H)],
            Command::Fit => &[key!(NONE, Key::F)],
            Command::ViewIso => &[key!(NONE, Key::Num1)],
            Command::ViewFront => &[key!(NONE, Key::Num2)],
            Command::ViewTop => &[key!(NONE, Key::Num3)],
            Command::ViewSide => &[key!(NONE, Key::Num4)],
            Command::ToggleProjection => &[key!(NONE, Key::Num5)],
            Command::ToggleGizmo => &[key!(NONE, Key::G)],
            Command::SmallerGizmo => &[key!(NONE, Key::OpenBracket)],
            Command::LargerGizmo => &[key!(NONE, Key::CloseBracket)],
            Command::PlayPause => &[key!(NONE, Key::Space)],
            // `?` comes with Shift on most layouts, without on some.
            Command::ToggleHelp => &[
                key!(NONE, Key::F1),
                key!(NONE, Key::Questionmark),
                key!(Modifiers::SHIFT, Key::Questionmark),
            ],
            Command::ToggleFrameTimes => &[key!(NONE, Key::F3)],
            Command::Close => &[key!(NONE, Key::Escape)],
        }
    }

    /// Its keys as the help and the tooltips write them ("Ctrl+S", "F1 or ?"); a Shift variant
    /// of a key that is also listed without it is left out.
    pub fn key_text(self) -> String {
        let keys = self.keys();
        keys.iter()
            .filter(|k| {
                !(k.modifiers.shift
                    && keys
                        .iter()
                        .any(|o| o.logical_key == k.logical_key && o.modifiers == Modifiers::NONE))
            })
            .map(|k| k.format(&SHORT_NAMES, false))
            .collect::<Vec<_>>()
            .join(" or ")
    }

    /// `response` with a tooltip naming the command's keys (made only while it is hovered, not
    /// every frame).
    pub fn tooltip(self, response: egui::Response) -> egui::Response {
        response.on_hover_ui(|ui| {
            ui.label(self.key_text());
        })
    }

    /// Its line in the help window.
    pub fn help(self) -> &'static str {
        match self {
            Command::Quit => "quit (asks first when changes are unsaved)",
            Command::SaveSceneAs => "save the scene as…",
            Command::SaveScene => "save the scene file",
            Command::LoadScene => "load the scene file",
            Command::Redo => "redo",
            Command::Undo => "undo an edit (pose, load, robot, scene loaded)",
            Command::Home => "platform to home",
            Command::Fit => "fit the robot in view",
            Command::ViewIso => "iso view (perspective)",
            Command::ViewFront => "front view (orthographic)",
            Command::ViewTop => "top view (orthographic)",
            Command::ViewSide => "side view (orthographic)",
            Command::ToggleProjection => "perspective / orthographic",
            Command::ToggleGizmo => "hide / show the pose gizmo",
            Command::SmallerGizmo => "smaller pose gizmo (or the slider below)",
            Command::LargerGizmo => "larger pose gizmo",
            Command::PlayPause => "play / pause the motion timeline",
            Command::ToggleHelp => "this help",
            Command::ToggleFrameTimes => "frame-time overlay",
            Command::Close => "close the help and a cable's editor; end a drag",
        }
    }

    /// Whether it runs while a text field has the keyboard (saving and quitting do; the others
    /// are keys the field types).
    fn in_text_fields(self) -> bool {
        matches!(
            self,
            Command::Quit | Command::SaveSceneAs | Command::SaveScene
        )
    }

    /// Whether its keys are taken now: Space plays only with a motion to play (else it stays a
    /// key for the focused widget), Esc is the file dialog's while one is open.
    fn available(self, s: &ViewerState) -> bool {
        match self {
            Command::PlayPause => s.motion.samples().is_some(),
            Command::Close => !s.session.dialog.is_open(),
            _ => true,
        }
    }

    /// Does it to `s` (`aspect`: the 3D view's, for the camera commands).
    pub fn run(self, s: &mut ViewerState, aspect: f32) {
        match self {
            Command::Quit => s.request(Action::Quit),
            Command::SaveSceneAs => file_actions::open_dialog(s, Purpose::SaveSceneAs),
            Command::SaveScene => file_actions::save_action(s),
            Command::LoadScene => file_actions::load_action(s),
            Command::Redo => s.redo(),
            Command::Undo => s.undo(),
            Command::Home => s.reset_home(),
            Command::Fit => s.fit_camera(aspect),
            Command::ViewIso => s.set_preset(ViewPreset::Iso, aspect),
            Command::ViewFront => s.set_preset(ViewPreset::Front, aspect),
            Command::ViewTop => s.set_preset(ViewPreset::Top, aspect),
            Command::ViewSide => s.set_preset(ViewPreset::Side, aspect),
            Command::ToggleProjection => s.toggle_projection(),
            Command::ToggleGizmo => {
                s.view.show_gizmo = !s.view.show_gizmo;
                s.view.drag = None;
            }
            Command::SmallerGizmo => {
                s.view.gizmo_scale =
                    gizmo::clamp_gizmo_scale(s.view.gizmo_scale / gizmo::GIZMO_SCALE_STEP);
            }
            Command::LargerGizmo => {
                s.view.gizmo_scale =
                    gizmo::clamp_gizmo_scale(s.view.gizmo_scale * gizmo::GIZMO_SCALE_STEP);
            }
            Command::PlayPause => {
                let pose = s.inputs.pose;
                s.motion.toggle_play(&pose);
            }
            Command::ToggleHelp => s.view.show_help = !s.view.show_help,
            Command::ToggleFrameTimes => s.view.show_debug = !s.view.show_debug,
            Command::Close => {
                s.view.drag = None;
                s.view.show_help = false;
                s.view.cable_editor = None;
            }
        }
    }
}

/// The help window's lines that are not commands: the mouse, and the nudges.
pub const MOUSE_HELP: &[(&str, &str)] = &[
    (
        "left-drag platform / arrows",
        "move the platform (view plane / one axis)",
    ),
    (
        "left-drag rings",
        "rotate about the platform's x, y, z axes",
    ),
    ("Ctrl + drag", "snap: 5 cm steps, 5° on a ring"),
    ("left-drag empty space", "orbit"),
    ("right- or middle-drag", "pan"),
    ("wheel", "zoom towards the cursor"),
    ("view cube", "click a face: that orthographic view"),
    (
        "arrows / PgUp PgDn",
        "nudge the platform 1 cm along x, y / z (Shift: 10 cm)",
    ),
    ("hover a cable", "its tension, limits and length"),
    ("click a cable", "edit its own min / max tension"),
];

/// The help window, with the gizmo size setting (`gizmo_scale`, times the default).
pub fn help_window(ctx: &egui::Context, open: &mut bool, gizmo_scale: &mut f32) {
    let screen = ctx.content_rect();
    // Side by side where the window is wide enough, else one column that scrolls.
    let wide = screen.width() >= 1100.0;
    egui::Window::new("Help")
        .open(open)
        .order(egui::Order::Tooltip)
        .resizable(false)
        .collapsible(false)
        .default_pos([340.0, 60.0])
        .show(ctx, |ui| {
            let grid = |ui: &mut Ui, id: &str, rows: &mut dyn Iterator<Item = (String, &str)>| {
                egui::Grid::new(id).striped(true).show(ui, |ui| {
                    for (k, v) in rows {
                        ui.label(RichText::new(k).monospace().strong());
                        ui.label(v);
                        ui.end_row();
                    }
                });
            };
            let mouse = |ui: &mut Ui, gizmo_scale: &mut f32| {
                grid(
                    ui,
                    "help mouse",
                    &mut MOUSE_HELP.iter().map(|(k, v)| (k.to_string(), *v)),
                );
                ui.add(
                    egui::Slider::new(gizmo_scale, super::gizmo::GIZMO_SCALE)
                        .logarithmic(true)
                        .max_decimals(2)
                        .text("gizmo size ×"),
                );
            };
            let keys = |ui: &mut Ui| {
                grid(
                    ui,
                    "help keys",
                    &mut Command::ALL.iter().map(|c| (c.key_text(), c.help())),
                );
            };
            if wide {
                ui.horizontal_top(|ui| {
                    ui.vertical(|ui| mouse(ui, gizmo_scale));
                    ui.separator();
                    ui.vertical(keys);
                });
            } else {
                egui::ScrollArea::vertical()
                    .max_height((screen.height() - 120.0).max(120.0))
                    .show(ui, |ui| {
                        mouse(ui, gizmo_scale);
                        ui.separator();
                        keys(ui);
                    });
            }
        });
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

/// The arrow and Page key presses of this frame as (axis, metres), taken from the events: every
/// press counts, with the Shift it was pressed with (several can come in one frame).
fn nudges(ctx: &egui::Context) -> Vec<(usize, f64)> {
    ctx.input_mut(|i| {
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
    })
}

/// Runs the commands whose keys were pressed (none while the unsaved-changes prompt asks; only
/// saving and quitting while a text field has the keyboard; Esc not while a file dialog is open:
/// the dialog takes it), and the nudges. `aspect` is the 3D view's.
pub fn shortcuts(ctx: &egui::Context, s: &mut ViewerState, aspect: f32) {
    if s.session.prompt.is_some() {
        return;
    }
    let typing = ctx.egui_wants_keyboard_input();
    let taken = Command::ALL.map(|c| (!typing || c.in_text_fields()) && c.available(s));
    // The frame's keys taken in one look at the input, in `ALL`'s order (a skipped command's
    // keys stay for the widgets), then the commands run.
    let pressed: [bool; Command::ALL.len()] = ctx.input_mut(|i| {
        std::array::from_fn(|k| {
            taken[k]
                && Command::ALL[k]
                    .keys()
                    .iter()
                    .any(|key| i.consume_shortcut(key))
        })
    });
    for (command, pressed) in Command::ALL.into_iter().zip(pressed) {
        if pressed {
            command.run(s, aspect);
        }
    }
    if typing {
        return;
    }
    for (axis, by) in nudges(ctx) {
        s.nudge(axis, by);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_command_has_keys_help_and_no_key_twice() {
        let mut seen = Vec::new();
        for c in Command::ALL {
            assert!(!c.keys().is_empty() && !c.help().is_empty(), "{c:?}");
            for k in c.keys() {
                assert!(!seen.contains(k), "{c:?}: {k:?} is another command's too");
                seen.push(*k);
            }
        }
        // Each command once in ALL.
        for (i, a) in Command::ALL.iter().enumerate() {
            assert!(!Command::ALL[..i].contains(a), "{a:?} twice");
        }
    }

    #[test]
    fn keys_are_written_as_the_help_shows_them() {
        assert_eq!(Command::SaveScene.key_text(), "Ctrl+S");
        assert_eq!(Command::SaveSceneAs.key_text(), "Ctrl+Shift+S");
        assert_eq!(Command::Redo.key_text(), "Ctrl+Shift+Z or Ctrl+Y");
        assert_eq!(Command::ToggleHelp.key_text(), "F1 or ?");
        assert_eq!(Command::ViewIso.key_text(), "1");
        assert_eq!(Command::SmallerGizmo.key_text(), "[");
    }

    #[test]
    fn a_shortcut_with_more_modifiers_is_matched_first() {
        // egui matches Ctrl+S on Ctrl+Shift+S: the Shift one must come first in ALL.
        let at = |c: Command| Command::ALL.iter().position(|x| *x == c);
        for (a, b) in Command::ALL
            .iter()
            .flat_map(|a| Command::ALL.iter().map(move |b| (a, b)))
        {
            for ka in a.keys() {
                for kb in b.keys() {
                    let wider = ka.logical_key == kb.logical_key
                        && ka.modifiers != kb.modifiers
                        && ka.modifiers.contains(kb.modifiers);
                    if wider && a != b {
                        assert!(at(*a) < at(*b), "{a:?} ({ka:?}) after {b:?} ({kb:?})");
                    }
                }
            }
        }
    }
}
