//! The scene: everything the renderer and the overlay draw, in f32, built from the core's state.
//!
//! [`Scene::build`] is the one place where the solver core's f64 nalgebra types (robot, pose, cable
//! state, tension solution) become f32 glam data: positions of the frame members, pulleys, cables,
//! platform box and gripper fingers; each cable's tension, colour and whether it is outside its
//! limits; the colour map; the status line. The frame is derived from the exit points alone: their
//! bounding box with vertical pillars at its corners down to the floor, beams along its top edges,
//! and a ring of beams at every lower exit height. Sizes of members, pulleys and cables scale with
//! the frame, so any robot gets a sensible picture. Nothing here touches a GPU; tests check it.

use glam::{Quat, Vec2, Vec3};

use crate::core::kinematics::CableState;
use crate::core::tension::{TensionSolution, TensionStatus, LIMIT_TOLERANCE};
use crate::core::{Pose, Robot};

use super::colormap::{ColorMap, Rgba8};
use super::RenderError;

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

/// What a box of the scene is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoxKind {
    /// A pillar or beam of the frame.
    FrameMember,
    /// The end-effector box.
    Platform,
    /// A gripper finger.
    Finger,
}

/// A box: centre, orientation, edge lengths (world frame, m) and colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneBox {
    /// What it is.
    pub kind: BoxKind,
    /// Centre, world frame, m.
    pub center: Vec3,
    /// `world_from_box` rotation.
    pub rotation: Quat,
    /// Edge lengths along the box's own axes, m.
    pub size: Vec3,
    /// sRGB colour.
    pub color: Rgba8,
}

/// A sphere (pulley or cable attachment point).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneSphere {
    /// Centre, world frame, m.
    pub center: Vec3,
    /// Radius, m.
    pub radius: f32,
    /// sRGB colour.
    pub color: Rgba8,
}

/// One cable as drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneCable {
    /// Cable number, 1..N.
    pub number: usize,
    /// Frame exit point `u_i`, world, m.
    pub start: Vec3,
    /// Platform point `R s_i + o`, world, m.
    pub end: Vec3,
    /// Tension, N (0 where the solver gave a non-finite number; then `outside_limits` is set).
    pub tension: f32,
    /// Colour from the scene's colour map, sRGB.
    pub color: Rgba8,
    /// True when the tension is outside the cable's limits: drawn dashed with a bright outline.
    pub outside_limits: bool,
}

impl SceneCable {
    /// The middle of the cable, where its number is written.
    pub fn midpoint(&self) -> Vec3 {
        0.5 * (self.start + self.end)
    }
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
    /// True when the tension distribution is feasible.
    pub feasible: bool,
    /// The status kind: `feasible`, `outside-limits`, `infeasible`, `singular`, `solver-failed`.
    pub kind: &'static str,
    /// The status in words (`feasible`, `infeasible: …`, `singular: …`).
    pub text: String,
    /// `‖J_invᵀ τ − w‖`.
    pub residual: f32,
    /// Cables (1-based) drawn in the outside-limits style.
    pub outside_limits: Vec<usize>,
    /// Platform position, m.
    pub position: Vec3,
    /// Platform roll, pitch, yaw, degrees.
    pub rpy_deg: Vec3,
}

impl SceneStatus {
    /// True when the status line must be drawn in the warning colour.
    pub fn is_warning(&self) -> bool {
        !self.feasible || !self.outside_limits.is_empty()
    }
}

/// Colours of the parts, sRGB.
pub mod palette {
    use super::Rgba8;
    /// Frame pillars and beams.
    pub const FRAME: Rgba8 = [152, 160, 172, 255];
    /// Pulleys at the exit points.
    pub const PULLEY: Rgba8 = [58, 64, 74, 255];
    /// The end-effector box.
    pub const PLATFORM: Rgba8 = [112, 132, 162, 255];
    /// Gripper fingers.
    pub const FINGER: Rgba8 = [62, 66, 76, 255];
    /// Cable attachment points on the platform.
    pub const ATTACHMENT: Rgba8 = [36, 38, 44, 255];
    /// Thin rim around every cable.
    pub const CABLE_RIM: Rgba8 = [34, 38, 46, 255];
    /// Outline of a cable outside its limits.
    pub const OUTSIDE_LIMITS: Rgba8 = [255, 0, 200, 255];
    /// Warning text.
    pub const WARNING: Rgba8 = [255, 96, 64, 255];
}

/// Everything drawn: geometry, colours, labels, status.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Frame members, platform box and fingers.
    pub boxes: Vec<SceneBox>,
    /// Pulleys and attachment points.
    pub spheres: Vec<SceneSphere>,
    /// The cables 1..N.
    pub cables: Vec<SceneCable>,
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

fn v3(v: &nalgebra::Vector3<f64>) -> Vec3 {
    Vec3::new(v.x as f32, v.y as f32, v.z as f32)
}

fn quat(q: &nalgebra::UnitQuaternion<f64>) -> Quat {
    Quat::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize()
}

impl Scene {
    /// Builds the scene for `robot` at `pose` with the cable state `cables` (from `ik`) and the
    /// tension `solution`. Fails only on non-finite geometry or a cable count that does not match.
    pub fn build(
        robot: &Robot,
        pose: &Pose,
        cables: &CableState,
        solution: &TensionSolution,
        style: &SceneStyle,
    ) -> Result<Self, RenderError> {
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

        let rotation = quat(&pose.rotation);
        let p = &robot.platform;
        boxes.push(SceneBox {
            kind: BoxKind::Platform,
            center: v3(&pose.world_from_platform(&p.box_center)),
            rotation,
            size: v3(&p.size),
            color: palette::PLATFORM,
        });
        if let Some(g) = &robot.gripper {
            let offset = g.grip_width / 2.0 + g.finger_size.y / 2.0;
            for side in [1.0, -1.0] {
                let c = g.tool_offset + nalgebra::Vector3::new(0.0, side * offset, 0.0);
                boxes.push(SceneBox {
                    kind: BoxKind::Finger,
                    center: v3(&pose.world_from_platform(&c)),
                    rotation,
                    size: v3(&g.finger_size),
                    color: palette::FINGER,
                });
            }
        }

        let mut spheres: Vec<SceneSphere> = Vec::new();
        for c in &robot.cables {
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

        let mut outside = solution.cables_outside_limits(robot, LIMIT_TOLERANCE);
        if let TensionStatus::OutsideLimits { cables } = &solution.status {
            outside.extend(cables.iter().copied());
        }
        for (i, t) in solution.tensions.iter().enumerate() {
            if !t.is_finite() {
                outside.push(i + 1);
            }
        }
        outside.sort_unstable();
        outside.dedup();

        let limits: Vec<(f64, f64)> = robot
            .cables
            .iter()
            .map(|c| (c.limits.min, c.limits.max))
            .collect();
        let color_map = style
            .color_range
            .unwrap_or_else(|| ColorMap::default_range(&limits, &solution.tensions));

        let cables_vis: Vec<SceneCable> = (0..n)
            .map(|i| {
                let t = solution.tensions[i];
                let tension = if t.is_finite() { t as f32 } else { 0.0 };
                SceneCable {
                    number: i + 1,
                    start: v3(&robot.cables[i].frame_point),
                    end: v3(&cables.platform_points_world[i]),
                    tension,
                    color: color_map.color(tension),
                    outside_limits: outside.contains(&(i + 1)),
                }
            })
            .collect();

        // Bounds of everything drawn.
        let mut blo = lo - Vec3::splat(member);
        let mut bhi = hi + Vec3::splat(member);
        for b in &boxes {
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
            feasible: solution.status.is_feasible(),
            kind: solution.status.kind(),
            text: solution.status.to_string(),
            residual: solution.residual as f32,
            outside_limits: outside,
            position: v3(&pose.position),
            // `+ 0.0` turns −0 into 0, so the status line never shows "-0.0".
            rpy_deg: Vec3::new(r as f32 + 0.0, pch as f32 + 0.0, y as f32 + 0.0),
        };
        let scene = Scene {
            boxes,
            spheres,
            cables: cables_vis,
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
        for b in &self.boxes {
            if !(b.center.is_finite() && b.size.is_finite() && b.rotation.is_finite()) {
                return bad("a box of the scene");
            }
        }
        for s in &self.spheres {
            if !(s.center.is_finite() && s.radius.is_finite()) {
                return bad("a pulley or attachment point");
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

/// Pillars at the corners of the exit points' box, beams along its top edges, and a ring of beams at
/// every lower height where exit points sit.
fn frame_members(robot: &Robot, lo: Vec3, hi: Vec3, member: f32, out: &mut Vec<SceneBox>) {
    let mut push = |a: Vec3, b: Vec3| {
        let d = b - a;
        let len = d.length();
        if len < member {
            return;
        }
        let size = Vec3::new(member, member, len + member);
        out.push(SceneBox {
            kind: BoxKind::FrameMember,
            center: 0.5 * (a + b),
            rotation: Quat::from_rotation_arc(Vec3::Z, d / len),
            size,
            color: palette::FRAME,
        });
    };
    let corners = [
        Vec2::new(lo.x, lo.y),
        Vec2::new(hi.x, lo.y),
        Vec2::new(hi.x, hi.y),
        Vec2::new(lo.x, hi.y),
    ];
    let top = hi.z;
    for c in corners {
        push(c.extend(lo.z), c.extend(top));
    }
    let mut heights: Vec<f32> = vec![top];
    for c in &robot.cables {
        let z = c.frame_point.z as f32;
        if z > lo.z + member && heights.iter().all(|h| (h - z).abs() > member) {
            heights.push(z);
        }
    }
    for z in heights {
        for k in 0..4 {
            push(corners[k].extend(z), corners[(k + 1) % 4].extend(z));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::kinematics::ik;
    use crate::core::model_file::load_robot;
    use crate::core::tension::{TensionMethod, TensionSolver};
    use crate::core::{gravity_wrench, Wrench};
    use crate::render::Camera;

    fn scene(
        robot: &str,
        pos: [f64; 3],
        rpy: [f64; 3],
        extra: [f64; 6],
        method: TensionMethod,
    ) -> Scene {
        let robot = load_robot(robot).expect("robot");
        let pose = Pose::from_rpy_deg(pos, rpy).expect("pose");
        let w = Wrench::from_array(extra).expect("wrench") + gravity_wrench(&robot, &pose);
        let cables = ik(&robot, &pose).expect("ik");
        let sol = TensionSolver::new()
            .solve(&robot, &cables, &w, method)
            .expect("solve");
        Scene::build(&robot, &pose, &cables, &sol, &SceneStyle::default()).expect("scene")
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
        let robot = load_robot("seed8").expect("robot");
        let pose = Pose::from_rpy_deg([0.0, 0.0, 1.0], [0.0; 3]).expect("pose");
        let cables = ik(&robot, &pose).expect("ik");
        let w = gravity_wrench(&robot, &pose);
        let sol = TensionSolver::new()
            .solve(&robot, &cables, &w, TensionMethod::Qp)
            .expect("solve");
        let style = SceneStyle {
            color_range: ColorMap::new(100.0, 200.0),
            ..SceneStyle::default()
        };
        let s = Scene::build(&robot, &pose, &cables, &sol, &style).expect("scene");
        assert_eq!((s.color_map.min, s.color_map.max), (100.0, 200.0));
    }
}
