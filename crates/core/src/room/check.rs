//! The collision check of one pose: cables, the moving body and the cables among themselves.
//!
//! Each cable is the segment from its exit point (the pulley's leaving point where there is one)
//! to its platform point, thickened by its radius; the body is the platform box and the gripper's
//! two fingers. A cable or body part collides with an obstacle when its distance to it is less
//! than the room's clearance; two cables collide when their axes come closer than the sum of their
//! radii (cables leaving one exit point, or meeting at one platform point, may meet there); a cable
//! collides with the platform when it passes through the platform's box. An axis-aligned bounds
//! test skips the pairs that are far apart before the exact distance (for a mesh, its tree then
//! looks only as far as the clearance: `mesh.rs`).

use nalgebra::Vector3;
use serde::Serialize;

use super::distance::{segment_segment, Cuboid};
use super::Room;
use crate::kinematics::CableState;
use crate::pose::Pose;
use crate::robot::Robot;
use crate::workspace::interference::segment_hits_box;

/// The part of the robot that collides.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// Cable `i`, 1-based.
    Cable(usize),
    /// A part of the moving body: `platform`, `finger 1` or `finger 2`.
    Body(&'static str),
}

/// One collision: which part, with what, and how far apart (negative: inside).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Collision {
    /// The cable, 1-based (absent for a body part).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cable: Option<usize>,
    /// The body part (absent for a cable).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub body: Option<&'static str>,
    /// What it hits: an obstacle's name, `cable J` (two cables), or `platform` (a cable through
    /// the platform's box).
    pub obstacle: String,
    /// Surface distance, m: negative inside (a collision with an obstacle is any distance below
    /// the room's clearance).
    pub distance: f64,
}

impl Collision {
    /// The colliding part.
    pub fn part(&self) -> Part {
        match (self.cable, self.body) {
            (Some(i), _) => Part::Cable(i),
            (None, Some(b)) => Part::Body(b),
            (None, None) => Part::Body("body"),
        }
    }

    /// In words: "cable 3 hits 'rack A' (-0.012 m)", or, outside the obstacle but within the
    /// clearance, "finger 1 is 0.032 m from 'machine'".
    pub fn describe(&self) -> String {
        let who = match self.part() {
            Part::Cable(i) => format!("cable {i}"),
            Part::Body(b) => b.to_string(),
        };
        let what = if self.obstacle == "platform" || self.obstacle.starts_with("cable ") {
            self.obstacle.clone()
        } else {
            format!("'{}'", self.obstacle)
        };
        // Never "-0.000": a distance that rounds to zero is zero.
        let d = if self.distance.abs() < 5e-4 {
            0.0
        } else {
            self.distance
        };
        if d > 0.0 {
            format!("{who} is {d:.3} m from {what}, closer than the clearance")
        } else {
            format!("{who} hits {what} ({d:.3} m)")
        }
    }
}

/// What the check of one pose found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CollisionReport {
    /// Every collision, cables first (in cable order), then the body.
    pub collisions: Vec<Collision>,
    /// The least distance from any cable or body part to any obstacle, m (infinite without
    /// obstacles; negative inside).
    pub min_clearance: f64,
}

impl CollisionReport {
    /// Whether nothing collides.
    pub fn is_free(&self) -> bool {
        self.collisions.is_empty()
    }
}

/// The moving body at `pose`: the platform box and, with a gripper, its two fingers.
pub fn body_boxes(robot: &Robot, pose: &Pose) -> Vec<(&'static str, Cuboid)> {
    let p = &robot.platform;
    let mut out = vec![(
        "platform",
        Cuboid {
            center: pose.world_from_platform(&p.box_center),
            half: p.size / 2.0,
            rotation: pose.rotation,
        },
    )];
    if let Some(g) = &robot.gripper {
        let offset = g.grip_width / 2.0 + g.finger_size.y / 2.0;
        for (name, side) in [("finger 1", 1.0), ("finger 2", -1.0)] {
            let c = g.tool_offset + Vector3::new(0.0, side * offset, 0.0);
            out.push((
                name,
                Cuboid {
                    center: pose.world_from_platform(&c),
                    half: g.finger_size / 2.0,
                    rotation: pose.rotation,
                },
            ));
        }
    }
    out
}

/// Whether the bounds of a segment grown by `margin` meet the bounds `(lo, hi)`.
fn near(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    margin: f64,
    lo: &Vector3<f64>,
    hi: &Vector3<f64>,
) -> bool {
    (0..3).all(|k| p0[k].min(p1[k]) - margin <= hi[k] && p0[k].max(p1[k]) + margin >= lo[k])
}

/// Whether two cables may meet: they leave one exit point or end at one platform point.
fn share_an_end(robot: &Robot, state: &CableState, i: usize, j: usize) -> bool {
    (state.exit_point(robot, i) - state.exit_point(robot, j)).norm() < 1e-9
        || (robot.cables[i].frame_point - robot.cables[j].frame_point).norm() < 1e-9
        || (state.platform_points_world[i] - state.platform_points_world[j]).norm() < 1e-9
}

/// Whether cable `i` passes through the platform's box, leaving out the last millimetre at its
/// attachment point (which lies on the box).
fn through_platform(robot: &Robot, pose: &Pose, state: &CableState, i: usize) -> bool {
    let inv = pose.rotation.inverse();
    let c = robot.platform.box_center;
    let p0 = inv * (state.exit_point(robot, i) - pose.position) - c;
    let p1 = inv * (state.platform_points_world[i] - pose.position) - c;
    let len = (p1 - p0).norm();
    if len < 2e-3 {
        return false;
    }
    let p1 = p1 - (p1 - p0) * (1e-3 / len);
    segment_hits_box(&p0, &p1, &(robot.platform.size / 2.0 * (1.0 - 1e-6)))
}

/// Whether nothing collides at `pose`: the same verdict as [`check`], with bounds tests that
/// skip far pairs and a stop at the first collision (the planner's validity check).
pub fn is_free(robot: &Robot, pose: &Pose, state: &CableState, room: &Room) -> bool {
    slack_up_to(robot, pose, state, room, 0.0).is_some()
}

/// How far beyond the clearance the nearest cable or body part is from an obstacle, up to `cap`
/// (m): `None` when anything collides ([`check`]'s verdict), else `min(slack, cap)` with `slack`
/// [`check`]'s `min_clearance − clearance`. Only distances below the clearance plus the slack
/// found so far are computed (bounds and slab tests skip the rest), and the first collision
/// stops: the sweep's query, which needs the slack only up to the motion of its piece.
pub fn slack_up_to(
    robot: &Robot,
    pose: &Pose,
    state: &CableState,
    room: &Room,
    cap: f64,
) -> Option<f64> {
    let n = robot.n_cables();
    let reach = room.clearance;
    let mut slack = cap.max(0.0);
    for o in &room.obstacles {
        let (lo, hi) = o.bounds(0.0);
        for i in 0..n {
            let (a, b) = (state.exit_point(robot, i), state.platform_points_world[i]);
            let r = robot.cables[i].properties.diameter / 2.0;
            let margin = r + reach + slack;
            if !near(&a, &b, margin, &lo, &hi) {
                continue;
            }
            if let Some(d) = o.segment_distance_below(&a, &b, margin) {
                if d - r < reach {
                    return None;
                }
                slack = slack.min(d - r - reach);
            }
        }
    }
    for (_, part) in body_boxes(robot, pose) {
        for o in &room.obstacles {
            let margin = reach + slack;
            if part.apart_beyond(&o.cuboid, margin) {
                continue;
            }
            let d = o.box_distance(&part, margin);
            if d < reach {
                return None;
            }
            slack = slack.min(d - reach);
        }
    }
    for i in 0..n {
        if through_platform(robot, pose, state, i) {
            return None;
        }
        let (a0, a1) = (state.exit_point(robot, i), state.platform_points_world[i]);
        let ri = robot.cables[i].properties.diameter / 2.0;
        for j in (i + 1)..n {
            if share_an_end(robot, state, i, j) {
                continue;
            }
            let (b0, b1) = (state.exit_point(robot, j), state.platform_points_world[j]);
            let rj = robot.cables[j].properties.diameter / 2.0;
            if segment_segment(&a0, &a1, &b0, &b1) < ri + rj {
                return None;
            }
        }
    }
    Some(slack)
}

/// The least clearance so far, `below` (m), lowered by `pose`'s: `min(below, check's
/// min_clearance)`, with the full report where something collides. A pose that is free costs
/// only the distances below `below` ([`slack_up_to`]), so folding it over the samples of a
/// motion is exact and cheap.
pub fn least_clearance(
    robot: &Robot,
    pose: &Pose,
    state: &CableState,
    room: &Room,
    below: f64,
) -> (f64, Option<CollisionReport>) {
    match slack_up_to(robot, pose, state, room, below - room.clearance) {
        Some(s) => (below.min(room.clearance + s), None),
        None => {
            let report = check(robot, pose, state, room);
            (below.min(report.min_clearance), Some(report))
        }
    }
}

/// Everything that collides at `pose` (`state` its inverse kinematics) in `room`.
pub fn check(robot: &Robot, pose: &Pose, state: &CableState, room: &Room) -> CollisionReport {
    let n = robot.n_cables();
    let mut collisions = Vec::new();
    let mut min_clearance = f64::INFINITY;
    for i in 0..n {
        let (a, b) = (state.exit_point(robot, i), state.platform_points_world[i]);
        let r = robot.cables[i].properties.diameter / 2.0;
        for o in &room.obstacles {
            let d = o.segment_distance(&a, &b, f64::INFINITY) - r;
            min_clearance = min_clearance.min(d);
            if d < room.clearance {
                collisions.push(Collision {
                    cable: Some(i + 1),
                    body: None,
                    obstacle: o.name.clone(),
                    distance: d,
                });
            }
        }
    }
    // Cable against cable: axes closer than the two radii, unless they share an end.
    for i in 0..n {
        let (a0, a1) = (state.exit_point(robot, i), state.platform_points_world[i]);
        let ri = robot.cables[i].properties.diameter / 2.0;
        for j in (i + 1)..n {
            if share_an_end(robot, state, i, j) {
                continue;
            }
            let (b0, b1) = (state.exit_point(robot, j), state.platform_points_world[j]);
            let rj = robot.cables[j].properties.diameter / 2.0;
            let d = segment_segment(&a0, &a1, &b0, &b1) - ri - rj;
            if d < 0.0 {
                collisions.push(Collision {
                    cable: Some(i + 1),
                    body: None,
                    obstacle: format!("cable {}", j + 1),
                    distance: d,
                });
            }
        }
    }
    for i in 0..n {
        if through_platform(robot, pose, state, i) {
            collisions.push(Collision {
                cable: Some(i + 1),
                body: None,
                obstacle: "platform".into(),
                distance: 0.0,
            });
        }
    }
    for (name, part) in body_boxes(robot, pose) {
        for o in &room.obstacles {
            let d = o.box_distance(&part, f64::INFINITY);
            min_clearance = min_clearance.min(d);
            if d < room.clearance {
                collisions.push(Collision {
                    cable: None,
                    body: Some(name),
                    obstacle: o.name.clone(),
                    distance: d,
                });
            }
        }
    }
    CollisionReport {
        collisions,
        min_clearance,
    }
}
