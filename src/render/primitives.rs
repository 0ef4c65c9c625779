//! The primitives of a scene, a leaf module that the scene and its layers share: boxes,
//! spheres, cables and arrows in f32 world coordinates with their colours, the palette, and the
//! conversions from the core's f64 types.

use glam::{Quat, Vec3};

use super::colormap::Rgba8;

/// What a box of the scene is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoxKind {
    /// A pillar or beam of the frame.
    FrameMember,
    /// The end-effector box.
    Platform,
    /// A gripper finger.
    Finger,
    /// The object the gripper holds (drawn when the grasp was solved).
    Object,
    /// An obstacle of the room (drawn translucent, red when something hits it).
    Obstacle,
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
    /// Where the cable leaves the frame, world, m: the frame point `u_i`, or its pulley's
    /// tangent point.
    pub start: Vec3,
    /// Platform point `R s_i + o`, world, m.
    pub end: Vec3,
    /// Tension, N (0 where the solver gave a non-finite number; then `outside_limits` is set).
    pub tension: f32,
    /// Colour from the scene's colour map, sRGB.
    pub color: Rgba8,
    /// True when the tension is outside the cable's limits: drawn dashed with a bright outline.
    pub outside_limits: bool,
    /// True when the cable is slack: it carries no tension (at most [`super::scene::SLACK_TENSION`]) or the
    /// simulation says it is longer than its chord. Not drawn straight: thin grey rods among the
    /// arrows, dashed along the chord or, when simulated, hanging ([`crate::render::scene::slack_rods`]), so a slack
    /// cable never looks like a taut one at its minimum (drawn in the colour map's first colour).
    pub slack: bool,
    /// True when the cable model gave it a curve (catenary): not drawn straight (its curve is
    /// among the arrows, [`super::cables::curve_rods`]).
    pub curved: bool,
    /// True when the cable hits an obstacle, another cable or the platform: a fat red outline.
    pub colliding: bool,
}

impl SceneCable {
    /// True when the cable is drawn as a straight segment (neither slack nor curved).
    pub fn is_straight(&self) -> bool {
        !self.slack && !self.curved
    }

    /// The middle of the cable, where its number is written.
    pub fn midpoint(&self) -> Vec3 {
        0.5 * (self.start + self.end)
    }
}

/// An arrow (or a plain rod) in the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneArrow {
    /// Tail, world, m.
    pub start: Vec3,
    /// Tip, world, m.
    pub end: Vec3,
    /// Shaft radius, m.
    pub radius: f32,
    /// sRGB colour.
    pub color: Rgba8,
    /// Draw a cone at the tip.
    pub head: bool,
    /// The cone's length, m (none: the renderer's share of the arrow's length); a short arrow,
    /// such as the end of the moment's arc, needs a head longer than that share to read as one.
    pub head_length: Option<f32>,
    /// Drawn over everything (not hidden by the fingers it starts in).
    pub on_top: bool,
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
    /// A slack cable (no tension, or simulated slack).
    pub const SLACK: Rgba8 = [150, 154, 162, 255];
    /// Outline of a cable outside its limits.
    pub const OUTSIDE_LIMITS: Rgba8 = [255, 0, 200, 255];
    /// Warning text.
    pub const WARNING: Rgba8 = [255, 96, 64, 255];
    /// Contact forces of a grasp that holds.
    pub const GRASP_HOLDS: Rgba8 = [60, 230, 120, 255];
    /// Contact forces of a grasp that slips.
    pub const GRASP_SLIPS: Rgba8 = [255, 110, 90, 255];
    /// Fingers of a grasp that holds.
    pub const FINGER_HOLDS: Rgba8 = [46, 120, 72, 255];
    /// Fingers of a grasp that slips.
    pub const FINGER_SLIPS: Rgba8 = [176, 62, 50, 255];
    /// The grasped object.
    pub const OBJECT: Rgba8 = [196, 156, 98, 255];
    /// The sweep line.
    pub const SWEEP_LINE: Rgba8 = [250, 250, 250, 255];
    /// Where feasibility changes along the sweep.
    pub const SWEEP_CHANGE: Rgba8 = [240, 180, 60, 255];
    /// The planned platform drawn as a ghost (translucent: alpha).
    pub const GHOST: Rgba8 = [250, 250, 255, 90];
    /// An obstacle: translucent, so that the cables behind it stay visible.
    pub const OBSTACLE: Rgba8 = [176, 150, 110, 120];
    /// An obstacle something hits, and the cable or body part that hits it.
    pub const COLLISION: Rgba8 = [226, 58, 46, 255];
    /// An obstacle something hits: translucent red.
    pub const OBSTACLE_HIT: Rgba8 = [226, 70, 56, 150];
    /// The workspace surface (translucent: alpha).
    pub const SURFACE: Rgba8 = [70, 190, 150, 105];
    /// The cross marking the platform's position on the workspace surface.
    pub const POSE_MARK: Rgba8 = [255, 225, 40, 255];
}

/// A world point or vector in f32.
pub fn v3(v: &nalgebra::Vector3<f64>) -> Vec3 {
    Vec3::new(v.x as f32, v.y as f32, v.z as f32)
}

pub fn quat(q: &nalgebra::UnitQuaternion<f64>) -> Quat {
    Quat::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize()
}
