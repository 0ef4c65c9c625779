//! The picture of `cdpr workspace --png`: the robot at its home pose with the feasible grid points
//! drawn as small spheres coloured by capacity margin (viridis, 0 N dark to the largest margin
//! bright), rendered offscreen by the project's renderer: the robot is assessed with
//! [`crate::core::assess`] and the points go into [`Scene::build`] as a point layer; with
//! `--png-surface` the closed surface of the feasible grid points goes in instead, as the
//! viewer's surface layer (the home position marked).

use std::path::Path;
use std::sync::Arc;

use nalgebra::Vector3;

use crate::core::workspace::{SurfaceMesh, WorkspaceOptions};
use crate::core::{assess, Pose, Robot, Scenario, TensionMethod};
use crate::palette::margin_color;
use crate::render::offscreen::SnapshotView;
use crate::render::scene::{surface_mesh, LayerPoint, Layers, PointLayer};
use crate::render::{write_png_atomic, Offscreen, Scene, SceneStyle, ViewPreset};

use super::snapshot::render_error;
use super::CliError;

/// Picture size, pixels.
const SIZE: [u32; 2] = [1280, 720];

/// Renders `points` (feasible positions with their margins, N, and whether something collides
/// there: red) and the room's obstacles, and writes the PNG atomically.
pub fn write(
    robot: &Robot,
    options: &WorkspaceOptions,
    points: &[(Vector3<f64>, f64, bool)],
    surface: Option<&SurfaceMesh>,
    margin_scale: f64,
    path: &Path,
) -> Result<(), CliError> {
    let pose = Pose {
        position: robot.home_position,
        rotation: options.orientations.first().copied().unwrap_or_default(),
    };
    let assessment = assess(&Scenario {
        gravity: true,
        method: TensionMethod::ExactQp,
        room: options.room.clone(),
        ..Scenario::new(robot.clone(), pose)
    });
    if let crate::core::Verdict::Failed { stage, error } = &assessment.verdict {
        return Err(CliError::input(format!("{stage}: {error}")));
    }
    let (lo, hi) = robot.frame_bounds();
    let extent = (hi - lo).max();
    let marked: Vec<LayerPoint> = points
        .iter()
        .map(|(p, margin, collides)| LayerPoint {
            position: [p.x, p.y, p.z],
            color: if *collides {
                crate::workspace_export::COLLISION_COLOR
            } else {
                margin_color(*margin, margin_scale)
            },
        })
        .collect();
    let mesh = surface.map(|m| Arc::new(surface_mesh(m)));
    let layers = Layers {
        workspace: mesh.is_none().then_some(PointLayer {
            points: &marked,
            radius: extent / 160.0,
        }),
        surface: mesh.as_ref(),
        ..Layers::default()
    };
    let scene = Scene::build(&assessment, &layers, &SceneStyle::default()).map_err(render_error)?;
    let mut offscreen = Offscreen::new().map_err(render_error)?;
    let camera =
        SnapshotView::Preset(ViewPreset::Iso).camera(&scene, SIZE[0] as f32 / SIZE[1] as f32);
    let image = offscreen
        .render(&scene, &camera, SIZE, false)
        .map_err(render_error)?;
    write_png_atomic(path, &image).map_err(render_error)
}
