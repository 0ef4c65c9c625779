//! The 3D picture of the robot, shared by the viewer, the `snapshot` command and the tests.
//!
//! Data flows one way: [`Scene::build`] turns the core's [`crate::core::Assessment`] and the
//! optional [`scene::Layers`] (workspace points, grasp arrows, sweep marks, motion paths, a ghost
//! platform, slack cables: [`path`]) into f32 geometry and
//! colours; [`Renderer::draw`] draws a scene from a [`Camera`] into
//! any texture view with wgpu; [`overlay::overlay_ui`] draws the legend (colour bar, cable numbers,
//! status line) with egui on top, in a second pass. [`Offscreen`] puts the two together on a
//! headless device and reads the pixels back as an image, for PNG snapshots. [`egui_paint`] paints
//! the window's egui output with a shader that is cheap on a CPU rasteriser, and
//! [`egui_damage`] says which of its pixels a frame must paint again; [`lean_shapes`] builds the
//! small bordered shapes repainted every drag frame (tags, the gizmo's disc) with few triangles.
//! The renderer itself has no egui import; only `overlay`, `offscreen`, `egui_paint`,
//! `egui_damage` and `lean_shapes` use egui.

pub mod bodies;
pub mod cables;
pub mod camera;
pub mod colormap;
pub mod egui_damage;
pub mod egui_paint;
pub mod gpu;
pub mod layout;
pub mod lean_shapes;
pub mod load;
pub mod mesh;
pub mod offscreen;
pub mod overlay;
pub mod path;
pub mod pixel_rects;
pub mod primitives;
pub mod readback;
pub mod renderer;
pub mod scene;

pub use camera::{Camera, ViewPreset};
pub use colormap::ColorMap;
pub use gpu::Gpu;
pub use offscreen::{encode_png, write_png_atomic, Offscreen, SnapshotRequest};
pub use renderer::Renderer;
pub use scene::{Scene, SceneStyle};

/// Why a picture could not be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// wgpu found no adapter at all.
    #[error("no graphics adapter found ({0}); {hint}", hint = gpu::INSTALL_HINT)]
    NoAdapter(String),
    /// The adapter refused to give a device.
    #[error("the graphics adapter could not open a device: {0}")]
    Device(String),
    /// A width or height of 0.
    #[error("the picture size {0}x{1} has a zero side")]
    ZeroSize(u32, u32),
    /// Larger than the device allows.
    #[error("the picture size {w}x{h} is above this device's largest texture side, {max} pixels")]
    TooLarge {
        /// Width asked for.
        w: u32,
        /// Height asked for.
        h: u32,
        /// The device's `max_texture_dimension_2d`.
        max: u32,
    },
    /// The scene could not be built (non-finite numbers, mismatched counts).
    #[error("scene: {0}")]
    Scene(String),
    /// Reading the picture back from the device failed.
    #[error("reading the picture back failed: {0}")]
    Readback(String),
    /// Encoding the PNG failed.
    #[error("PNG encoding failed: {0}")]
    Encode(#[source] image::ImageError),
    /// Writing the PNG failed.
    #[error(transparent)]
    Io(#[from] crate::atomic_file::FileError),
}
