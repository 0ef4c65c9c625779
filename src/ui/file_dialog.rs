//! Open and Save As dialogs: the desktop's own where there is one, an egui dialog otherwise.
//!
//! [`super::file_actions::open_dialog`] starts a dialog for a [`Purpose`] (open a scene, save the scene as, open a
//! robot file). With a native dialog available ([`native_available`]) it runs the `rfd` crate's
//! blocking dialog on a thread (the XDG desktop portal over D-Bus on Linux, or `zenity`; the
//! system dialog on macOS and Windows) and the UI goes on; [`super::file_actions::dialog_ui`] polls it each frame. rfd
//! cannot tell "no portal" from "cancelled": a native dialog that comes back empty within
//! [`NATIVE_FAILED_WITHIN`] is taken as unavailable and the egui dialog opens instead, for the
//! rest of the session. The egui dialog lists the folder (folders first, then `.toml` files), has
//! a file name field, Up, and OK / Cancel (Esc); it needs nothing from the desktop, so it works under
//! Xvfb and in CI. `CDPR_FILE_DIALOG=egui|native` forces one. The chosen path goes back to the
//! panel's actions ([`super::file_actions::apply_choice`]): loading and opening a robot go through the unsaved-changes
//! prompt.

use std::path::{Path, PathBuf};
use std::time::Duration;

use super::style::BAD;

use egui::{RichText, Ui};

/// A native dialog answering "nothing chosen" faster than this is taken as unavailable.
pub const NATIVE_FAILED_WITHIN: Duration = Duration::from_millis(400);

/// What the dialog is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// Choose a scene file to load.
    OpenScene,
    /// Choose where to save the scene.
    SaveSceneAs,
    /// Choose a robot TOML file.
    OpenRobot,
}

impl Purpose {
    pub(super) fn title(self) -> &'static str {
        match self {
            Purpose::OpenScene => "Open scene",
            Purpose::SaveSceneAs => "Save scene as",
            Purpose::OpenRobot => "Open robot file",
        }
    }
}

/// The egui dialog's state.
#[derive(Debug, Clone, PartialEq)]
pub struct EguiDialog {
    /// What for.
    pub purpose: Purpose,
    /// The folder shown.
    pub dir: PathBuf,
    /// The file name field.
    pub name: String,
    /// Why the folder cannot be listed, or the name is not usable.
    pub error: Option<String>,
}

/// A native dialog's answer: the path chosen (if any) and how long the dialog took.
type NativeAnswer = super::job::Job<(Option<PathBuf>, Duration)>;

/// An open dialog, if any.
#[derive(Default)]
pub struct DialogState {
    /// A native dialog running on its thread: what for, and its answer with how long it took.
    pub(super) native: Option<(Purpose, NativeAnswer)>,
    /// The egui dialog.
    pub egui: Option<EguiDialog>,
    /// A native dialog failed this session: use the egui one.
    pub native_failed: bool,
}

impl DialogState {
    /// True while a dialog is open.
    pub fn is_open(&self) -> bool {
        self.native.is_some() || self.egui.is_some()
    }
}

/// True when a native dialog can be tried: `CDPR_FILE_DIALOG` says so, or on Linux a D-Bus
/// session (for the desktop portal) or `zenity` is there; always on macOS and Windows.
pub fn native_available() -> bool {
    match std::env::var("CDPR_FILE_DIALOG").as_deref() {
        Ok("egui") => return false,
        Ok("native") => return true,
        _ => {}
    }
    if cfg!(any(target_os = "windows", target_os = "macos")) {
        return true;
    }
    let dbus = std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_some_and(|v| !v.is_empty());
    let zenity = std::env::var_os("PATH")
        .is_some_and(|paths| std::env::split_paths(&paths).any(|d| d.join("zenity").is_file()));
    dbus || zenity
}

/// The folder and file name a dialog starts from: those of `current` (a path typed in the panel).
pub(super) fn start_of(current: &str) -> (PathBuf, String) {
    let p = Path::new(current.trim());
    let cwd = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    let dir = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => cwd.join(d),
        _ => cwd,
    };
    let name = p
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    (dir, name)
}

/// A folder that could not be listed, and why.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", .dir.display())]
pub struct ListError {
    /// The folder.
    pub dir: PathBuf,
    /// Why.
    #[source]
    pub source: std::io::Error,
}

/// Entries of `dir`: folders, then `.toml` files, each sorted by name.
pub fn list_dir(dir: &Path) -> Result<(Vec<String>, Vec<String>), ListError> {
    let entries = std::fs::read_dir(dir).map_err(|source| ListError {
        dir: dir.to_path_buf(),
        source,
    })?;
    let (mut dirs, mut files) = (Vec::new(), Vec::new());
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') {
            continue;
        }
        if e.path().is_dir() {
            dirs.push(name);
        } else if Path::new(&name)
            .extension()
            .is_some_and(|x| x.eq_ignore_ascii_case("toml"))
        {
            files.push(name);
        }
    }
    dirs.sort();
    files.sort();
    Ok((dirs, files))
}

/// The egui dialog's folder, list and name field; returns the path chosen with OK (or a double
/// click on a file).
pub(super) fn egui_dialog_body(ui: &mut Ui, d: &mut EguiDialog) -> Option<PathBuf> {
    let mut chosen = None;
    ui.horizontal(|ui| {
        if ui.button("Up").clicked() {
            if let Some(p) = d.dir.parent() {
                d.dir = p.to_path_buf();
            }
        }
        ui.label(RichText::new(d.dir.display().to_string()).monospace());
    });
    let listing = list_dir(&d.dir);
    egui::ScrollArea::vertical()
        .max_height(220.0)
        .auto_shrink([false, true])
        .show(ui, |ui| match &listing {
            Err(e) => {
                ui.label(RichText::new(e.to_string()).color(BAD));
            }
            Ok((dirs, files)) => {
                for name in dirs {
                    if ui.selectable_label(false, format!("{name}/")).clicked() {
                        d.dir = d.dir.join(name);
                    }
                }
                for name in files {
                    let r = ui.selectable_label(d.name == *name, name.as_str());
                    if r.clicked() {
                        d.name.clone_from(name);
                    }
                    if r.double_clicked() {
                        chosen = Some(d.dir.join(name));
                    }
                }
            }
        });
    ui.horizontal(|ui| {
        ui.label("file");
        let r = ui.add(egui::TextEdit::singleline(&mut d.name).desired_width(260.0));
        r.widget_info(|| egui::WidgetInfo::labeled(egui::Role::TextInput, true, "file name"));
        let enter = r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        let ok = if d.purpose == Purpose::SaveSceneAs {
            "Save"
        } else {
            "Open"
        };
        if ui.button(ok).clicked() || enter {
            let name = d.name.trim();
            if name.is_empty() {
                d.error = Some("type or pick a file name".into());
            } else {
                let p = d.dir.join(name);
                if d.purpose == Purpose::SaveSceneAs || p.is_file() {
                    chosen = Some(p);
                } else {
                    d.error = Some(format!("{} is not a file", p.display()));
                }
            }
        }
    });
    if let Some(e) = &d.error {
        ui.label(RichText::new(e).color(BAD));
    }
    chosen
}

#[cfg(test)]
mod tests {
    use super::*;
    #[allow(unused_imports)]
    use crate::ui::file_actions::*;
    #[allow(unused_imports)]
    use crate::ui::state::ViewerState;

    #[test]
    fn the_listing_has_folders_then_toml_files_and_hides_the_rest() {
        let dir = tempfile::tempdir().expect("tempdir");
        for f in ["b.toml", "a.TOML", "notes.txt", ".hidden.toml"] {
            std::fs::write(dir.path().join(f), "").expect("write");
        }
        std::fs::create_dir(dir.path().join("sub")).expect("mkdir");
        let (dirs, files) = list_dir(dir.path()).expect("list");
        assert_eq!(dirs, ["sub"]);
        assert_eq!(files, ["a.TOML", "b.toml"]);
        assert!(list_dir(&dir.path().join("missing")).is_err());
    }

    #[test]
    fn a_dialog_starts_in_the_folder_of_the_typed_path() {
        let cwd = std::env::current_dir().expect("cwd");
        assert_eq!(start_of("scene.toml"), (cwd.clone(), "scene.toml".into()));
        assert_eq!(start_of("a/b/c.toml"), (cwd.join("a/b"), "c.toml".into()));
        assert_eq!(
            start_of("/tmp/x.toml"),
            (PathBuf::from("/tmp"), "x.toml".into())
        );
        assert_eq!(start_of(""), (cwd, String::new()));
    }
}
