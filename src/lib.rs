//! # cdpr — cable-driven parallel robots
//!
//! Kinematics, tension distribution, grasping and workspace analysis for platforms held by six or
//! more cables, with a 3D viewer, offscreen PNG snapshots and a command line.
//!
//! - [`core`]: the solver core, the `cdpr-core` crate (pure Rust + nalgebra + clarabel; no GPU, UI
//!   or CLI crate).
//! - [`cli`]: the `cdpr` command line, a thin layer over the core.
//! - [`ui`] and [`app`] (feature `gui`): the interactive viewer — egui panels, gizmo, undo, scene
//!   files, and the winit window that hosts them.
//!
//! Conventions: SI units; cable `i` goes from the frame exit point `u_i` (world) to the platform
//! point `s_i` (platform frame), `l_i = R s_i + o − u_i`; `J_inv` rows `[l̂_iᵀ, (R s_i × l̂_i)ᵀ]`;
//! statics `J_invᵀ τ = w` with `w` the external wrench on the platform; orientations roll, pitch,
//! yaw (degrees at the interface), `R = Rz(yaw)·Ry(pitch)·Rx(roll)`.

#[cfg(feature = "gui")]
pub mod app;
pub mod atomic_file;
pub mod cli;
pub mod fixed_text;
pub mod numbers;
pub mod palette;
#[cfg(feature = "gui")]
pub mod render;
#[cfg(feature = "gui")]
pub mod ui;
pub mod workspace_export;

/// The solver core, the `cdpr-core` crate (`crates/core/`): re-exported so that `cdpr::core::...`
/// names it as before.
pub use cdpr_core as core;
