//! The report of a motion planned among obstacles: what `cdpr plan --json` prints and Python's
//! `Robot.plan` returns.

use serde::Serialize;

use super::{vec3, TrajectoryReport};
use crate::request::planning::{Candidate, PlanningRun};

/// A planned motion (keys of `cdpr plan --json`).
#[derive(Debug, Clone, Serialize)]
pub struct PlanReport {
    /// The robot's name.
    pub robot: String,
    /// Whether a collision-free path was found.
    pub found: bool,
    /// Why not (`null` when found).
    pub reason: Option<String>,
    /// The waypoints, start first, goal last.
    pub path: Vec<Waypoint>,
    /// Length of the path's positions, m.
    pub path_length: f64,
    /// The least distance from a cable or body part to an obstacle over the timed motion, m.
    pub min_clearance: Option<f64>,
    /// The clearance asked for, m.
    pub clearance: f64,
    /// How many obstacles the room has.
    pub obstacles: usize,
    /// Wall time of the search, s.
    pub planning_time_s: f64,
    /// Poses and moves checked.
    pub validity_checks: usize,
    /// The timed motion: the `cdpr trajectory --json` document (`null` when no path).
    pub trajectory: Option<TrajectoryReport>,
    /// The candidate paths timed, the shortest first (the path before the partial shortcuts
    /// is the second, where they changed it): length, waypoints, duration, executable.
    pub candidates: Vec<Candidate>,
    /// Which candidate the path is (index into `candidates`).
    pub chosen: usize,
}

/// One waypoint of a path.
#[derive(Debug, Clone, Serialize)]
pub struct Waypoint {
    /// Position, m.
    pub position: [f64; 3],
    /// Roll, pitch, yaw, degrees.
    pub rpy_deg: [f64; 3],
    /// Whether the motion rests here (`false`: it passes through on a blended corner).
    pub stop: bool,
    /// The corner's blend distance, m (`null` at a stop).
    pub blend: Option<f64>,
}

impl PlanReport {
    /// The report of `run`.
    pub fn new(run: &PlanningRun) -> Self {
        Self {
            robot: run.robot.name.clone(),
            found: run.plan.found(),
            reason: run.plan.reason.clone(),
            path: run
                .plan
                .path
                .iter()
                .enumerate()
                .map(|(k, p)| {
                    let via = run.task.vias.get(k);
                    Waypoint {
                        position: vec3(&p.position),
                        rpy_deg: p.rpy_deg(),
                        stop: via.and_then(|v| v.stop).unwrap_or(true),
                        blend: via.and_then(|v| v.blend),
                    }
                })
                .collect(),
            path_length: run.plan.length,
            min_clearance: run.min_clearance,
            clearance: run.room.clearance,
            obstacles: run.room.obstacles.len(),
            planning_time_s: run.plan.planning_time,
            validity_checks: run.plan.validity_checks,
            trajectory: run.trajectory.as_ref().map(TrajectoryReport::new),
            candidates: run.candidates.clone(),
            chosen: run.chosen,
        }
    }
}
