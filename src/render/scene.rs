//! The scene: everything the renderer and the overlay draw, in f32, built from an assessment.
//!
//! [`Scene::build`] is the one place where the solver core's f64 nalgebra types become f32 glam
//! data. It reads a [`crate::core::Assessment`] (robot with its overrides, pose, cable state,
//! tension solution, grasp) and the optional [`Layers`] given as plain data (workspace points,
//! grasp arrows, load arrows ([`super::load`]), sweep marks, a motion path, the planned platform as a translucent ghost, slack
//! cables; see [`super::path`]; the workspace's feasible region as a translucent surface,
//! [`surface_mesh`], with the platform's position marked), and makes: the frame
//! members, pulleys, cables, platform box and gripper fingers; each cable's tension, colour and
//! whether it is outside its limits; the colour map; the status line (the assessment's verdict); and one list per layer. The
//! frame is derived from the exit points alone: their bounding box with vertical pillars at its
//! corners down to the floor, beams along its top edges, and a ring of beams at every lower exit
//! height. Sizes of members, pulleys, cables and arrows scale with the frame, so any robot gets a
//! sensible picture. A built scene is never edited: a change of state or layers builds a new one.
//! Nothing here touches a GPU; tests check it.

use std::sync::Arc;

use glam::{Vec2, Vec3};

use nalgebra::Vector3;

use crate::core::grasp::contacts;
use crate::core::workspace::SurfaceMesh;
use crate::core::{Assessment, Verdict};

use super::bodies::{frame_members, platform_boxes};
use super::cables::{curve_rods, pulley_wheels};
use super::colormap::{ColorMap, Rgba8};
use super::load::{load_arrows, LoadLayer};
use super::mesh::{Mesh, Vertex};
use super::path::{path_rods, slack_curve, via_markers, PathLayer};
use super::RenderError;

pub use super::primitives::{
    palette, quat, v3, BoxKind, SceneArrow, SceneBox, SceneCable, SceneSphere,
};

/// Choices about the picture that do not come from the robot's state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SceneStyle {
    /// Tension range of the colour map, N; `None`: [`ColorMap::default_range`].
    pub color_range: Option<ColorMap>,
    /// Leave out the world axes.
    pub hide_axes: bool,
    /// Leave out the floor grid.
    pub hide_grid: bool,
}

/// The floor: a rectangle at height `z` with grid lines every `spacing` m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Floor {
    /// Least x, y corner, m.
    pub min: Vec2,
    /// Greatest x, y corner, m.
    pub max: Vec2,
    /// Height, m.
    pub z: f32,
    /// Distance between grid lines, m.
    pub spacing: f32,
}

/// The words of the status line.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneStatus {
    /// Robot name.
    pub robot: String,
    /// Tension method name (`pinv`, `qp`, `lp`).
    pub method: String,
    /// True when the assessment's verdict is feasible.
    pub feasible: bool,
    /// The assessment's verdict: the one the viewer's header and border show too.
    pub verdict: Verdict,
    /// The verdict in words (`feasible: …`, `infeasible: …`, `outside the frame: …`).
    pub text: String,
    /// `‖J_invᵀ τ − w‖`.
    pub residual: f32,
    /// Cables (1-based) drawn in the outside-limits style.
    pub outside_limits: Vec<usize>,
    /// Platform position, m.
    pub position: Vec3,
    /// Platform roll, pitch, yaw, degrees.
    pub rpy_deg: Vec3,
    /// The cable model in words (`cable model catenary (sag ×1): converged, …`), when a cable
    /// layer names one.
    pub cable_model: Option<String>,
}

impl SceneStatus {
    /// True when the status line must be drawn in the warning colour.
    pub fn is_warning(&self) -> bool {
        !self.feasible || !self.outside_limits.is_empty()
    }
}

/// One point of a point layer (a workspace point): where, and its colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LayerPoint {
    /// Position, world, m.
    pub position: [f64; 3],
    /// sRGB colour.
    pub color: Rgba8,
}

/// Points drawn as small spheres of one radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointLayer<'a> {
    /// The points.
    pub points: &'a [LayerPoint],
    /// Sphere radius, m.
    pub radius: f64,
}

/// A sweep through the pose: the line swept and where feasibility changes along it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepLayer<'a> {
    /// The swept axis: 0 = x, 1 = y, 2 = z.
    pub axis: usize,
    /// Where the sweep starts and ends along the axis, m.
    pub range: (f64, f64),
    /// Coordinates along the axis where feasibility changes, m.
    pub changes: &'a [f64],
}

/// Optional things drawn with the robot, as data. `Layers::default()` draws the robot alone.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Layers<'a> {
    /// Workspace points.
    pub workspace: Option<PointLayer<'a>>,
    /// Arrows of the grasp's contact forces (when the assessment has a grasp).
    pub grasp_arrows: bool,
    /// The sweep line and its feasibility changes.
    pub sweep: Option<SweepLayer<'a>>,
    /// A motion path coloured by margin.
    pub path: Option<PathLayer<'a>>,
    /// The planned platform (and fingers), drawn translucent at this pose.
    pub ghost: Option<crate::core::Pose>,
    /// Per cable, how much longer than its chord the slack cable is, m (0 or less: taut); a
    /// slack cable is drawn hanging ([`super::path::slack_curve`]).
    pub slack: Option<&'a [f64]>,
    /// The cable model's curves and its name for the status line.
    pub cables: Option<CableLayer<'a>>,
    /// Arrows of the applied wrench and the weight ([`super::load`]).
    pub load: Option<LoadLayer>,
    /// The workspace's feasible region as a translucent surface ([`surface_mesh`]), with the
    /// platform's position marked by a cross drawn over it.
    pub surface: Option<&'a Arc<Mesh>>,
}

/// A mesh obstacle as drawn: the core's world triangles (shared: the renderer uploads a mesh
/// only when it is a new one) and its colour, translucent.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneMesh {
    /// The obstacle's triangles, world.
    pub mesh: Arc<crate::core::room::TriMesh>,
    /// sRGB colour, alpha for translucency.
    pub color: Rgba8,
}

/// The workspace's feasible region as drawn: a closed mesh, translucent.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSurface {
    /// World-frame triangles (shared: the renderer uploads a mesh only when it is a new one).
    pub mesh: Arc<Mesh>,
    /// sRGB colour, alpha for translucency.
    pub color: Rgba8,
}

/// The core's surface mesh in f32 for the renderer; empty when any number is not finite.
pub fn surface_mesh(m: &SurfaceMesh) -> Mesh {
    let vertices: Vec<Vertex> = m
        .positions
        .iter()
        .zip(&m.normals)
        .map(|(p, n)| Vertex {
            position: v3(p).to_array(),
            normal: v3(n).to_array(),
        })
        .collect();
    let finite = vertices
        .iter()
        .all(|v| v.position.iter().chain(&v.normal).all(|x| x.is_finite()));
    if !finite {
        return Mesh::default();
    }
    Mesh {
        vertices,
        indices: m.triangles.iter().flatten().copied().collect(),
    }
}

/// What a cable model says about the cables' shape: per cable its points from the exit to the
/// platform ([`crate::core::cable::cable_curves`]); a curve of more than two points is drawn as a
/// polyline instead of the straight cable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableLayer<'a> {
    /// The curves, world, m, cables 1..N.
    pub curves: &'a [Vec<Vector3<f64>>],
    /// How many times the sag below the chord is drawn (1: true to scale).
    pub sag_exaggeration: f32,
    /// The model and its outcome in words, for the status line.
    pub status: &'a str,
}

/// A cable carrying at most this tension, N, is drawn slack (the solvers' zero comes out within
/// round-off of 0; a taut cable at a minimum tension above this is drawn in its colour).
pub const SLACK_TENSION: f64 = 1e-3;

/// Dashes along a slack cable's chord.
const SLACK_DASHES: usize = 24;

/// The drawing of a slack cable from `a` to `b`: thin grey rods of a third of the cable radius
/// `r`, hanging by `excess` m of cable beyond the chord when the simulation gives one
/// ([`slack_curve`]), else 24 dashes along the chord, each half its period.
pub fn slack_rods(a: Vec3, b: Vec3, excess: Option<f32>, r: f32, out: &mut Vec<SceneArrow>) {
    let radius = r / 3.0;
    match excess {
        Some(e) => slack_curve(a, b, e, radius, palette::SLACK, out),
        None => {
            let n = SLACK_DASHES as f32;
            for k in 0..SLACK_DASHES {
                let s = k as f32 / n;
                out.push(SceneArrow {
                    start: a.lerp(b, s),
                    end: a.lerp(b, s + 0.5 / n),
                    radius,
                    color: palette::SLACK,
                    head: false,
                    head_length: None,
                    on_top: false,
                });
            }
        }
    }
}

/// Everything drawn: geometry, colours, labels, status.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Frame members, platform box and fingers.
    pub boxes: Vec<SceneBox>,
    /// Translucent boxes drawn after everything opaque (the planned platform's ghost).
    pub ghosts: Vec<SceneBox>,
    /// Pulleys and attachment points.
    pub spheres: Vec<SceneSphere>,
    /// The workspace layer's points.
    pub points: Vec<SceneSphere>,
    /// Arrows and rods of the layers (grasp forces, the sweep line).
    pub arrows: Vec<SceneArrow>,
    /// The cables 1..N.
    pub cables: Vec<SceneCable>,
    /// The workspace surface layer, if drawn.
    pub surface: Option<SceneSurface>,
    /// The mesh obstacles of the room, translucent (the renderer uploads each mesh once).
    pub meshes: Vec<SceneMesh>,
    /// Cable radius, m.
    pub cable_radius: f32,
    /// Length of each world axis arrow, m (0: no axes).
    pub axes_length: f32,
    /// The floor grid, if shown.
    pub floor: Option<Floor>,
    /// Box around everything, world, m (the camera fits it).
    pub bounds: (Vec3, Vec3),
    /// The colour map the cables and the colour bar use.
    pub color_map: ColorMap,
    /// The status line.
    pub status: SceneStatus,
}

impl Scene {
    /// Builds the scene of `assessment` with `layers`. Fails when the assessment has no cable
    /// state or tension solution (a stage could not run), on a cable count that does not match,
    /// and on non-finite geometry.
    pub fn build(
        assessment: &Assessment,
        layers: &Layers<'_>,
        style: &SceneStyle,
    ) -> Result<Self, RenderError> {
        let robot = &assessment.robot;
        let pose = &assessment.pose;
        let (Some(cables), Some(solution)) = (&assessment.cables, &assessment.solution) else {
            return Err(RenderError::Scene(format!(
                "nothing to draw: {}",
                assessment.verdict
            )));
        };
        let n = robot.n_cables();
        if cables.n_cables() != n || solution.tensions.len() != n {
            return Err(RenderError::Scene(format!(
                "the robot has {n} cables but the cable state has {} and the solution {}",
                cables.n_cables(),
                solution.tensions.len()
            )));
        }
        let (flo, fhi) = robot.frame_bounds();
        let (lo, hi) = (v3(&flo), v3(&fhi));
        let diag = (hi - lo).length().max(1e-3);
        let member = 0.008 * diag;
        let cable_radius = 0.0028 * diag;

        let mut boxes = Vec::new();
        frame_members(robot, lo, hi, member, &mut boxes);

        // A solved grasp: the fingers say whether it holds, and the object is between them.
        let holds = match &assessment.grasp {
            Some(Ok(sol)) => Some(sol.holds),
            _ => None,
        };
        platform_boxes(robot, pose, None, holds, &mut boxes);
        let mut ghosts = Vec::new();
        if let Some(ghost) = &layers.ghost {
            platform_boxes(robot, ghost, Some(palette::GHOST), None, &mut ghosts);
        }
        // The room: every obstacle translucent, the ones something hits in red; the body parts
        // that hit one red too.
        let collisions = assessment
            .collisions
            .as_ref()
            .map_or(&[][..], |c| c.collisions.as_slice());
        let mut meshes = Vec::new();
        for o in &assessment.room.obstacles {
            let hit = collisions.iter().any(|c| c.obstacle == o.name);
            let color = if hit {
                palette::OBSTACLE_HIT
            } else {
                palette::OBSTACLE
            };
            if let Some(mesh) = &o.mesh {
                meshes.push(SceneMesh {
                    mesh: mesh.clone(),
                    color,
                });
                continue;
            }
            ghosts.push(SceneBox {
                kind: BoxKind::Obstacle,
                center: v3(&o.cuboid.center),
                rotation: quat(&o.cuboid.rotation),
                size: v3(&(2.0 * o.cuboid.half)),
                color,
            });
        }
        let body_hit = |kind: BoxKind, k: usize| {
            collisions.iter().any(|c| match (c.body, kind) {
                (Some("platform"), BoxKind::Platform) => true,
                (Some(f), BoxKind::Finger) => f == ["finger 1", "finger 2"][k.min(1)],
                _ => false,
            })
        };
        let mut fingers = 0;
        for b in boxes.iter_mut() {
            let k = if b.kind == BoxKind::Finger {
                fingers += 1;
                fingers - 1
            } else {
                0
            };
            if body_hit(b.kind, k) {
                b.color = palette::COLLISION;
            }
        }

        let mut spheres: Vec<SceneSphere> = Vec::new();
        // A cable with a pulley gets a wheel instead ([`super::cables::pulley_wheels`]).
        for c in robot
            .cables
            .iter()
            .filter(|c| c.properties.pulley.is_none())
        {
            let u = v3(&c.frame_point);
            if spheres.iter().all(|s| s.center.distance(u) > 1e-4) {
                spheres.push(SceneSphere {
                    center: u,
                    radius: 1.1 * member,
                    color: palette::PULLEY,
                });
            }
        }
        for w in &cables.platform_points_world {
            spheres.push(SceneSphere {
                center: v3(w),
                radius: 1.9 * cable_radius,
                color: palette::ATTACHMENT,
            });
        }

        let outside = assessment.cables_outside_limits();
        // The tensions the verdict judges: with sagging cables, their larger end forces.
        let tensions = assessment.tensions().unwrap_or(&solution.tensions);

        let limits: Vec<(f64, f64)> = robot
            .cables
            .iter()
            .map(|c| (c.limits.min, c.limits.max))
            .collect();
        let color_map = style
            .color_range
            .unwrap_or_else(|| ColorMap::default_range(&limits, tensions));

        let excess = |i: usize| {
            layers
                .slack
                .and_then(|s| s.get(i).copied())
                .filter(|e| e.is_finite() && *e > 0.0)
        };
        let curve = |i: usize| {
            layers
                .cables
                .and_then(|l| l.curves.get(i))
                .filter(|c| c.len() > 2)
        };
        let cables_vis: Vec<SceneCable> = (0..n)
            .map(|i| {
                let t = tensions[i];
                let tension = if t.is_finite() { t as f32 } else { 0.0 };
                SceneCable {
                    number: i + 1,
                    start: v3(&cables.exit_point(robot, i)),
                    end: v3(&cables.platform_points_world[i]),
                    tension,
                    color: color_map.color(tension),
                    outside_limits: outside.contains(&(i + 1)),
                    slack: excess(i).is_some() || (t.is_finite() && t.abs() <= SLACK_TENSION),
                    curved: curve(i).is_some(),
                    colliding: collisions.iter().any(|c| c.cable == Some(i + 1)),
                }
            })
            .collect();

        // Bounds of everything drawn.
        let mut blo = lo - Vec3::splat(member);
        let mut bhi = hi + Vec3::splat(member);
        for m in &meshes {
            let (lo, hi) = m.mesh.bounds();
            blo = blo.min(v3(&lo));
            bhi = bhi.max(v3(&hi));
        }
        for b in boxes.iter().chain(&ghosts) {
            // Half extents of the rotated box's axis-aligned bounding box: |R| · size / 2.
            let m = glam::Mat3::from_quat(b.rotation);
            let h = 0.5 * b.size;
            let r = m.x_axis.abs() * h.x + m.y_axis.abs() * h.y + m.z_axis.abs() * h.z;
            blo = blo.min(b.center - r);
            bhi = bhi.max(b.center + r);
        }

        let extent = (hi - lo).max_element().max(1e-3);
        let margin = 0.08 * extent;
        let floor = (!style.hide_grid).then(|| Floor {
            min: Vec2::new(lo.x.min(blo.x) - margin, lo.y.min(blo.y) - margin),
            max: Vec2::new(hi.x.max(bhi.x) + margin, hi.y.max(bhi.y) + margin),
            z: lo.z,
            spacing: grid_spacing(extent),
        });
        let [r, pch, y] = pose.rpy_deg();
        let status = SceneStatus {
            robot: robot.name.clone(),
            method: solution.method.name().to_owned(),
            feasible: assessment.verdict.is_ok(),
            verdict: assessment.verdict.clone(),
            text: assessment.verdict.text(),
            residual: solution.residual as f32,
            outside_limits: outside,
            position: v3(&pose.position),
            // `+ 0.0` turns −0 into 0, so the status line never shows "-0.0".
            rpy_deg: Vec3::new(r as f32 + 0.0, pch as f32 + 0.0, y as f32 + 0.0),
            cable_model: layers.cables.map(|l| l.status.to_owned()),
        };
        let mut points = layers
            .workspace
            .map(|w| point_spheres(&w))
            .unwrap_or_default();
        if let Some(path) = &layers.path {
            via_markers(path, 2.4 * cable_radius, &mut points);
        }
        let mut arrows = Vec::new();
        if layers.grasp_arrows {
            grasp_arrows(assessment, diag, &mut arrows);
        }
        if let Some(load) = &layers.load {
            load_arrows(assessment, load, diag, &mut arrows);
        }
        if let Some(sweep) = &layers.sweep {
            sweep_marks(assessment, sweep, cable_radius, &mut arrows);
        }
        if let Some(path) = &layers.path {
            path_rods(path, 1.3 * cable_radius, &mut arrows);
        }
        for c in &cables_vis {
            if c.slack {
                let e = excess(c.number - 1).map(|e| e as f32);
                slack_rods(c.start, c.end, e, cable_radius, &mut arrows);
            } else if let Some(points) = curve(c.number - 1) {
                let f = layers.cables.map_or(1.0, |l| l.sag_exaggeration);
                curve_rods(points, f, cable_radius, c.color, &mut arrows);
            }
        }
        let surface = layers.surface.filter(|m| !m.indices.is_empty()).map(|m| {
            // The platform's position, a cross seen through the surface.
            let o = v3(&pose.position);
            for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
                let half = 0.03 * diag * axis;
                arrows.push(SceneArrow {
                    start: o - half,
                    end: o + half,
                    radius: 0.9 * cable_radius,
                    color: palette::POSE_MARK,
                    head: false,
                    head_length: None,
                    on_top: true,
                });
            }
            SceneSurface {
                mesh: m.clone(),
                color: palette::SURFACE,
            }
        });
        let colors: Vec<Rgba8> = cables_vis.iter().map(|c| c.color).collect();
        pulley_wheels(
            robot,
            &cables.platform_points_world,
            &colors,
            0.45 * member,
            cable_radius,
            &mut arrows,
        );
        let scene = Scene {
            boxes,
            ghosts,
            spheres,
            points,
            arrows,
            cables: cables_vis,
            surface,
            meshes,
            cable_radius,
            axes_length: if style.hide_axes { 0.0 } else { 0.065 * extent },
            floor,
            bounds: (blo, bhi),
            color_map,
            status,
        };
        scene.check_finite()?;
        Ok(scene)
    }

    /// An error naming the first non-finite number, if any.
    fn check_finite(&self) -> Result<(), RenderError> {
        let bad = |what: &str| Err(RenderError::Scene(format!("{what} is not a finite number")));
        for b in self.boxes.iter().chain(&self.ghosts) {
            if !(b.center.is_finite() && b.size.is_finite() && b.rotation.is_finite()) {
                return bad("a box of the scene");
            }
        }
        for s in self.spheres.iter().chain(&self.points) {
            if !(s.center.is_finite() && s.radius.is_finite()) {
                return bad("a pulley, attachment or workspace point");
            }
        }
        for a in &self.arrows {
            if !(a.start.is_finite() && a.end.is_finite() && a.radius.is_finite()) {
                return bad("an arrow of the scene");
            }
        }
        for c in &self.cables {
            if !(c.start.is_finite() && c.end.is_finite() && c.tension.is_finite()) {
                return bad(&format!("cable {}", c.number));
            }
        }
        if !(self.bounds.0.is_finite() && self.bounds.1.is_finite()) {
            return bad("the scene's bounds");
        }
        Ok(())
    }
}

/// The spheres of a point layer (non-finite points are left out).
fn point_spheres(layer: &PointLayer<'_>) -> Vec<SceneSphere> {
    let radius = layer.radius as f32;
    layer
        .points
        .iter()
        .filter_map(|p| {
            let center = Vec3::new(
                p.position[0] as f32,
                p.position[1] as f32,
                p.position[2] as f32,
            );
            (center.is_finite() && radius.is_finite()).then_some(SceneSphere {
                center,
                radius,
                color: p.color,
            })
        })
        .collect()
}

/// One arrow per contact of the grasp, pointing along its force (finger on object) and ending at
/// the contact point; the largest force is drawn 0.8 finger lengths long (at least 2 grip widths),
/// the others in proportion. Green when the grasp holds, red when it slips. Drawn over the fingers.
fn grasp_arrows(a: &Assessment, diag: f32, out: &mut Vec<SceneArrow>) {
    let (Some(Ok(sol)), Some(gripper)) = (&a.grasp, a.robot.gripper) else {
        return;
    };
    let force = |f: &[f64; 4]| Vector3::new(f[0], f[1], f[2]);
    let fmax = sol
        .contact_forces
        .iter()
        .map(|f| force(f).norm())
        .fold(0.0, f64::max);
    if !(fmax.is_finite() && fmax > 1e-9) {
        return;
    }
    let color = if sol.holds {
        palette::GRASP_HOLDS
    } else {
        palette::GRASP_SLIPS
    };
    let longest = (0.8 * gripper.finger_size.x).max(2.0 * gripper.grip_width);
    for (c, f) in contacts(&gripper).iter().zip(&sol.contact_forces) {
        let norm = force(f).norm();
        if norm < 1e-6 * fmax {
            continue;
        }
        let tip = a
            .pose
            .world_from_platform(&(gripper.tool_offset + c.position));
        let dir = a.pose.rotation * (c.rotation * force(f)) / norm;
        let tail = tip - dir * (longest * norm / fmax);
        out.push(SceneArrow {
            start: v3(&tail),
            end: v3(&tip),
            radius: (0.0025 * diag).min(0.06 * longest as f32),
            color,
            head: true,
            head_length: None,
            on_top: true,
        });
    }
}

/// The sweep line through the pose along its axis, and a short thick disc at every coordinate
/// where feasibility changes.
fn sweep_marks(
    a: &Assessment,
    sweep: &SweepLayer<'_>,
    cable_radius: f32,
    out: &mut Vec<SceneArrow>,
) {
    let axis = sweep.axis.min(2);
    let at = |c: f64| {
        let mut p = a.pose.position;
        p[axis] = c;
        v3(&p)
    };
    out.push(SceneArrow {
        start: at(sweep.range.0),
        end: at(sweep.range.1),
        radius: 0.6 * cable_radius,
        color: palette::SWEEP_LINE,
        head: false,
        head_length: None,
        on_top: false,
    });
    let mut unit = Vec3::ZERO;
    unit[axis] = 1.0;
    for c in sweep.changes {
        let p = at(*c);
        out.push(SceneArrow {
            start: p - 1.5 * cable_radius * unit,
            end: p + 1.5 * cable_radius * unit,
            radius: 4.0 * cable_radius,
            color: palette::SWEEP_CHANGE,
            head: false,
            head_length: None,
            on_top: false,
        });
    }
}

/// Grid spacing for a frame of `extent` m: 1, 2 or 5 × 10^k, about 8–20 lines across.
fn grid_spacing(extent: f32) -> f32 {
    let raw = f64::from(extent) / 10.0;
    let p = 10f64.powf(raw.log10().floor());
    let s = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|v| *v >= raw * 0.75)
        .unwrap_or(10.0 * p);
    s as f32
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::grasp::{GraspMethod, GraspRequest};
    use crate::core::model_file::load_robot;
    use crate::core::tension::TensionMethod;
    use crate::core::{assess, Pose, Scenario, Wrench};
    use crate::render::Camera;

    fn scene(
        robot: &str,
        pos: [f64; 3],
        rpy: [f64; 3],
        extra: [f64; 6],
        method: TensionMethod,
    ) -> Scene {
        let a = assessment(robot, pos, rpy, extra, method);
        Scene::build(&a, &Layers::default(), &SceneStyle::default()).expect("scene")
    }

    fn assessment(
        robot: &str,
        pos: [f64; 3],
        rpy: [f64; 3],
        extra: [f64; 6],
        method: TensionMethod,
    ) -> Assessment {
        let robot = load_robot(robot).expect("robot");
        let pose = Pose::from_rpy_deg(pos, rpy).expect("pose");
        assess(&Scenario {
            wrench: Wrench::from_array(extra).expect("wrench"),
            gravity: true,
            method,
            ..Scenario::new(robot, pose)
        })
    }

    /// IPAnema 2 at home: with the robot file's 40 N minimum every cable is taut (the lower ones
    /// at 40 N, in the colour map's first colour, drawn straight); with a 0 N minimum the exact
    /// solver leaves the lower four at 0 N, and they are drawn slack: no straight cable, thin grey
    /// dashes along the chord instead.
    #[test]
    fn cables_at_zero_tension_are_drawn_slack_and_taut_ones_at_their_minimum_are_not() {
        let robot = load_robot("ipanema2").expect("robot");
        assert!(robot.cables.iter().all(|c| c.limits.min == 40.0));
        let pose = Pose::from_position(robot.home_position);
        let scenario = Scenario {
            gravity: true,
            ..Scenario::new(robot, pose)
        };
        let a = assess(&scenario);
        assert_eq!(a.verdict, Verdict::Feasible);
        let s = Scene::build(&a, &Layers::default(), &SceneStyle::default()).expect("scene");
        let t = &a.solution.as_ref().expect("solution").tensions;
        for c in &s.cables {
            assert!(!c.slack && c.is_straight(), "cable {}", c.number);
        }
        let at_min: Vec<&SceneCable> = s.cables.iter().filter(|c| c.number > 4).collect();
        for c in &at_min {
            assert!((t[c.number - 1] - 40.0).abs() < 1e-4, "{t:?}");
            assert_eq!(c.color, s.color_map.color(40.0));
        }
        assert!(s.arrows.iter().all(|r| r.color != palette::SLACK));
        let zero = assess(&Scenario {
            limits: crate::core::LimitsOverride {
                min: Some(0.0),
                max: None,
            },
            ..scenario
        });
        let t = &zero.solution.as_ref().expect("solution").tensions;
        let s = Scene::build(&zero, &Layers::default(), &SceneStyle::default()).expect("scene");
        let slack: Vec<usize> = s
            .cables
            .iter()
            .filter(|c| c.slack)
            .map(|c| c.number)
            .collect();
        let unloaded: Vec<usize> = (1..=8).filter(|i| t[i - 1] <= SLACK_TENSION).collect();
        assert_eq!(slack, unloaded, "{t:?}");
        assert!(!slack.is_empty(), "{t:?}");
        let grey: Vec<&SceneArrow> = s
            .arrows
            .iter()
            .filter(|r| r.color == palette::SLACK)
            .collect();
        assert_eq!(grey.len(), SLACK_DASHES * slack.len());
        // The dashes lie on the chord of their cable, from its exit point, a third as thick.
        let c = &s.cables[slack[0] - 1];
        let first = grey[0];
        assert_eq!(first.start, c.start);
        let along = (c.end - c.start).normalize();
        assert!(((first.end - first.start).normalize() - along).length() < 1e-5);
        assert!((first.radius - s.cable_radius / 3.0).abs() < 1e-9);
    }

    #[test]
    fn cable_colours_follow_tensions() {
        let s = scene(
            "seed8",
            [1.0, -0.8, 1.5],
            [10.0, -5.0, 20.0],
            [0.0; 6],
            TensionMethod::Qp,
        );
        assert_eq!(s.cables.len(), 8);
        assert!(s.status.feasible && s.status.outside_limits.is_empty());
        let mut by_t = s.cables.clone();
        by_t.sort_by(|a, b| a.tension.total_cmp(&b.tension));
        let (lo, hi) = (by_t[0], by_t[7]);
        assert!(hi.tension > lo.tension);
        assert_eq!(lo.color, s.color_map.color(lo.tension));
        assert_ne!(lo.color, hi.color);
        assert!(s.color_map.min <= lo.tension && hi.tension <= s.color_map.max);
    }

    #[test]
    fn outside_limit_cables_are_flagged() {
        let s = scene(
            "seed8",
            [0.0, 0.0, 1.0],
            [0.0; 3],
            [3000.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            TensionMethod::Pinv,
        );
        assert!(!s.status.outside_limits.is_empty());
        assert!(s.status.is_warning());
        for c in &s.cables {
            assert_eq!(c.outside_limits, c.tension < -1e-7, "cable {}", c.number);
        }
    }

    #[test]
    fn frame_members_and_fingers_for_each_robot() {
        let s = scene(
            "ipanema2",
            [0.0, 0.0, 3.0],
            [0.0; 3],
            [0.0; 6],
            TensionMethod::Qp,
        );
        // 4 pillars, 4 top beams, 4 beams at the lower exit height.
        let members = s
            .boxes
            .iter()
            .filter(|b| b.kind == BoxKind::FrameMember)
            .count();
        assert_eq!(members, 12);
        let s = scene(
            "seed8",
            [0.0, 0.0, 1.0],
            [0.0; 3],
            [0.0; 6],
            TensionMethod::Qp,
        );
        let fingers: Vec<&SceneBox> = s
            .boxes
            .iter()
            .filter(|b| b.kind == BoxKind::Finger)
            .collect();
        assert_eq!(fingers.len(), 2);
        // Fingers at y = ±(0.05 + 0.05) around the tool centre, 0.4 m below the platform origin.
        assert!((fingers[0].center - Vec3::new(0.0, 0.1, 0.6)).length() < 1e-5);
        assert!((fingers[1].center - Vec3::new(0.0, -0.1, 0.6)).length() < 1e-5);
        // One pulley per distinct exit point (seed8: 4 corners) plus 8 attachment points.
        assert_eq!(s.spheres.len(), 12);
    }

    #[test]
    fn no_nan_and_the_camera_frames_every_point() {
        for robot in ["seed8", "seed6", "ipanema2"] {
            let home = load_robot(robot).expect("robot").home_position;
            let s = scene(
                robot,
                [home.x, home.y, home.z],
                [0.0; 3],
                [0.0; 6],
                TensionMethod::Qp,
            );
            let size = Vec2::new(640.0, 400.0);
            let cam = Camera::framing(
                super::super::ViewPreset::Iso,
                s.bounds.0,
                s.bounds.1,
                size.x / size.y,
            );
            let mut points: Vec<Vec3> = s.cables.iter().flat_map(|c| [c.start, c.end]).collect();
            points.extend(s.boxes.iter().map(|b| b.center));
            for p in points {
                assert!(p.is_finite());
                let (px, _) = cam.world_to_screen(p, size).expect("visible");
                assert!(
                    px.x >= 0.0 && px.x <= size.x && px.y >= 0.0 && px.y <= size.y,
                    "{robot}: {p} at {px}"
                );
            }
        }
    }

    #[test]
    fn colour_range_can_be_set_by_hand() {
        let a = assessment(
            "seed8",
            [0.0, 0.0, 1.0],
            [0.0; 3],
            [0.0; 6],
            TensionMethod::Qp,
        );
        let style = SceneStyle {
            color_range: ColorMap::new(100.0, 200.0),
            ..SceneStyle::default()
        };
        let s = Scene::build(&a, &Layers::default(), &style).expect("scene");
        assert_eq!((s.color_map.min, s.color_map.max), (100.0, 200.0));
    }

    #[test]
    fn layers_add_their_geometry_and_nothing_else() {
        let mut a = assessment(
            "seed8",
            [0.0, 0.0, 1.0],
            [0.0; 3],
            [0.0; 6],
            TensionMethod::ExactQp,
        );
        let bare = Scene::build(&a, &Layers::default(), &SceneStyle::default()).expect("scene");
        assert!(bare.points.is_empty() && bare.arrows.is_empty());
        // Grasp arrows: none without a grasp; one per contact (8) with one, ending on the contacts.
        let asked = Layers {
            grasp_arrows: true,
            ..Layers::default()
        };
        let s = Scene::build(&a, &asked, &SceneStyle::default()).expect("scene");
        assert!(s.arrows.is_empty());
        let request = GraspRequest {
            object_mass: 1.0,
            com_offset: Vector3::zeros(),
            mu: 1.0,
            gamma: 1.0,
            squeeze: Some(6.0),
            method: GraspMethod::Socp,
        };
        a.grasp = Some(crate::core::grasp::solve_grasp(&a.robot, &a.pose, &request));
        let s = Scene::build(&a, &asked, &SceneStyle::default()).expect("scene");
        assert_eq!(s.arrows.len(), 8);
        let gripper = a.robot.gripper.expect("seed8 has a gripper");
        for (arrow, c) in s.arrows.iter().zip(contacts(&gripper)) {
            let tip = a
                .pose
                .world_from_platform(&(gripper.tool_offset + c.position));
            assert!((arrow.end - v3(&tip)).length() < 1e-5);
            assert!(arrow.on_top && arrow.head && arrow.color == palette::GRASP_HOLDS);
            assert!(arrow.start.distance(arrow.end) > 0.01);
        }
        // The robot itself is the same with or without layers; a solved grasp colours the
        // fingers (green: it holds) and adds the object between them.
        let robot_boxes = |s: &Scene| -> Vec<SceneBox> {
            s.boxes
                .iter()
                .filter(|b| !matches!(b.kind, BoxKind::Finger | BoxKind::Object))
                .copied()
                .collect()
        };
        assert_eq!(
            (robot_boxes(&s), s.cables.clone()),
            (robot_boxes(&bare), bare.cables.clone())
        );
        let colours = |s: &Scene, kind| -> Vec<Rgba8> {
            s.boxes
                .iter()
                .filter(|b| b.kind == kind)
                .map(|b| b.color)
                .collect()
        };
        assert_eq!(colours(&bare, BoxKind::Finger), [palette::FINGER; 2]);
        assert!(colours(&bare, BoxKind::Object).is_empty());
        assert_eq!(colours(&s, BoxKind::Finger), [palette::FINGER_HOLDS; 2]);
        assert_eq!(colours(&s, BoxKind::Object), [palette::OBJECT]);
        let object = s
            .boxes
            .iter()
            .find(|b| b.kind == BoxKind::Object)
            .expect("object");
        // Between the fingers (at y = ±0.1): centred on the tool's y, as thick as the grip.
        assert!((object.size.y - gripper.grip_width as f32).abs() < 1e-6);
        assert!(object.center.y.abs() < 1e-6);
        let mut slips = a.clone();
        let weak = GraspRequest {
            squeeze: Some(3.0),
            ..request
        };
        slips.grasp = Some(crate::core::grasp::solve_grasp(&a.robot, &a.pose, &weak));
        let s2 = Scene::build(&slips, &asked, &SceneStyle::default()).expect("scene");
        assert_eq!(colours(&s2, BoxKind::Finger), [palette::FINGER_SLIPS; 2]);
        // Points and the sweep.
        let points = [
            LayerPoint {
                position: [0.0, 0.0, 2.0],
                color: [1, 2, 3, 255],
            },
            LayerPoint {
                position: [1.0, f64::NAN, 2.0],
                color: [1, 2, 3, 255],
            },
        ];
        let changes = [0.5, 3.0];
        let s = Scene::build(
            &a,
            &Layers {
                workspace: Some(PointLayer {
                    points: &points,
                    radius: 0.05,
                }),
                grasp_arrows: false,
                sweep: Some(SweepLayer {
                    axis: 2,
                    range: (0.0, 3.5),
                    changes: &changes,
                }),
                ..Layers::default()
            },
            &SceneStyle::default(),
        )
        .expect("scene");
        assert_eq!(s.points.len(), 1, "the NaN point is left out");
        assert_eq!(s.points[0].center, Vec3::new(0.0, 0.0, 2.0));
        assert_eq!(s.arrows.len(), 3, "the line and two marks");
        assert_eq!(s.arrows[0].start, Vec3::new(0.0, 0.0, 0.0));
        assert_eq!(s.arrows[0].end, Vec3::new(0.0, 0.0, 3.5));
        assert!((s.arrows[2].start.z + s.arrows[2].end.z) / 2.0 - 3.0 < 1e-6);
    }

    #[test]
    fn motion_layers_add_a_ghost_slack_cables_and_the_path() {
        use super::super::path::{PathPoint, PATH_INFEASIBLE};
        let a = assessment(
            "seed8",
            [0.0, 0.0, 1.0],
            [0.0; 3],
            [0.0; 6],
            TensionMethod::ExactQp,
        );
        let bare = Scene::build(&a, &Layers::default(), &SceneStyle::default()).expect("scene");
        assert!(bare.ghosts.is_empty() && bare.cables.iter().all(|c| !c.slack));
        let ghost = Pose::from_rpy_deg([0.5, 0.2, 1.3], [0.0, 0.0, 30.0]).expect("pose");
        let slack = [0.0, 0.01, 0.0, 0.0, 0.0, 0.0, f64::NAN, -1.0];
        let points = [
            PathPoint {
                position: [0.0, 0.0, 1.0],
                margin: 200.0,
                feasible: true,
            },
            PathPoint {
                position: [0.5, 0.2, 1.3],
                margin: 100.0,
                feasible: true,
            },
            PathPoint {
                position: [1.0, 0.2, 1.3],
                margin: -1.0,
                feasible: false,
            },
        ];
        let layers = Layers {
            ghost: Some(ghost),
            slack: Some(&slack),
            path: Some(PathLayer {
                points: &points,
                vias: &[[0.0, 0.0, 1.0], [1.0, 0.2, 1.3]],
                margin_scale: 200.0,
            }),
            ..Layers::default()
        };
        let s = Scene::build(&a, &layers, &SceneStyle::default()).expect("scene");
        // Platform and two fingers, translucent, at the ghost pose; the solid ones stay put.
        assert_eq!(s.ghosts.len(), 3);
        assert!(s.ghosts.iter().all(|b| b.color[3] < 255));
        assert!((s.ghosts[0].center - Vec3::new(0.5, 0.2, 1.3)).length() < 1e-5);
        assert_eq!(s.boxes, bare.boxes);
        // Only cable 2 is slack (NaN and negative excess are taut): 16 rods of its curve.
        let slack_cables: Vec<usize> = s
            .cables
            .iter()
            .filter(|c| c.slack)
            .map(|c| c.number)
            .collect();
        assert_eq!(slack_cables, vec![2]);
        // Drawn thin and grey: slack, whatever its tension's colour.
        let curve: Vec<&SceneArrow> = s
            .arrows
            .iter()
            .filter(|r| r.color == palette::SLACK)
            .collect();
        assert_eq!(curve.len(), 16);
        assert!(curve
            .iter()
            .all(|r| (r.radius - s.cable_radius / 3.0).abs() < 1e-9));
        assert_eq!(curve[0].start, s.cables[1].start);
        // Two path rods, the second infeasible, and two via markers.
        assert_eq!(s.points.len(), 2);
        assert_eq!(s.arrows.len(), 2 + 16);
        assert_eq!(s.arrows[1].color, PATH_INFEASIBLE);
    }
}
