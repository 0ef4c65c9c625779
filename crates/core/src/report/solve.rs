//! The report of one solved pose: what `cdpr solve --json` prints and Python's `Robot.solve`
//! returns.
//!
//! [`SolveReport::new`] reads an [`Assessment`] whose kinematics and tensions ran and the cable
//! model's statics; every field is a plain number or list, serialised by serde (a number that is
//! not finite, an unbounded limit, becomes `null`). The sagging statics (`catenary`) replaces the
//! straight-cable `tensions` and `status` with its own and keeps the straight ones as
//! `ideal_tensions`.

use serde::Serialize;

use super::vec3;
use crate::cable::{CableModel, ModelStatics};
use crate::room::Collision;
use crate::stiffness::stiffness_at;
use crate::Assessment;

/// One solved pose (keys of `cdpr solve --json`).
#[derive(Debug, Clone, Serialize)]
pub struct SolveReport {
    /// The robot's name.
    pub robot: String,
    /// Platform position, m, world.
    pub position: [f64; 3],
    /// Platform orientation: roll, pitch, yaw, degrees (fixed axes X, Y, Z).
    pub rpy_deg: [f64; 3],
    /// The same orientation as a unit quaternion w, x, y, z.
    pub quaternion: [f64; 4],
    /// The external wrench on the platform that the tensions hold (the load rule applied; the
    /// weight included where it is), N and N·m, world, about the platform origin.
    pub wrench: [f64; 6],
    /// The tension method's name.
    pub method: String,
    /// Cable lengths from exit point to platform point, m.
    pub lengths: Vec<f64>,
    /// Unit vector of each cable, from its exit point towards the platform.
    pub unit_vectors: Vec<[f64; 3]>,
    /// `J_inv`, one row `[l̂_iᵀ, (R s_i × l̂_i)ᵀ]` per cable.
    pub jacobian: Vec<[f64; 6]>,
    /// Condition number of `J_inv` (`null` when singular).
    pub condition_number: f64,
    /// Rank of `J_inv`.
    pub rank: usize,
    /// Cable tensions, N (the catenary model's at the platform when it ran).
    pub tensions: Vec<f64>,
    /// Least tension of each cable, N.
    pub tension_min: Vec<f64>,
    /// Greatest tension of each cable, N (`null`: unbounded).
    pub tension_max: Vec<f64>,
    /// The outcome's kind: `feasible`, `infeasible`, `unbounded-wrench`, ... (the sagging
    /// statics' when it ran).
    pub status: String,
    /// The outcome in words.
    pub status_detail: String,
    /// Cables (1-based) whose tension is outside its limits by more than 1e-7 N.
    pub cables_outside_limits: Vec<usize>,
    /// `‖J_invᵀ τ − w‖`, N.
    pub residual: f64,
    /// The method's objective at the solution.
    pub objective: f64,
    /// The 6×6 cable stiffness matrix at these tensions, rows (N/m, N/rad, N·m/m, N·m/rad).
    pub stiffness: Vec<[f64; 6]>,
    /// Cable speeds `J_inv · twist`, m/s (only when a twist was given).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cable_speeds: Option<Vec<f64>>,
    /// The cable model: `ideal`, `elastic` or `catenary`.
    pub cable_model: String,
    /// Where each cable leaves its pulley, world, m (robots with pulleys).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exit_points: Option<Vec<[f64; 3]>>,
    /// Unstretched lengths `L0`, m (elastic and catenary).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unstretched_lengths: Option<Vec<f64>>,
    /// The catenary statics (catenary only).
    #[serde(flatten)]
    pub sagging: Option<SaggingReport>,
    /// What collides with the obstacles, another cable or the platform: `cable` (1-based) or
    /// `body` (`platform`, `finger 1`, `finger 2`), `obstacle` (its name, `cable J`, or
    /// `platform`), `distance` (m, negative inside); empty when free.
    pub collisions: Vec<Collision>,
    /// The least distance from a cable or body part to an obstacle, m (only with obstacles).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_clearance: Option<f64>,
}

/// The sagging statics' part of a [`SolveReport`] (`--cable-model catenary`).
#[derive(Debug, Clone, Serialize)]
pub struct SaggingReport {
    /// The straight-cable tensions, N.
    pub ideal_tensions: Vec<f64>,
    /// Tension where each cable leaves its exit point, N.
    pub tensions_at_exit: Vec<f64>,
    /// Tension at each platform point, N.
    pub tensions_at_platform: Vec<f64>,
    /// Catenary minus straight-cable tensions, N.
    pub tension_change: Vec<f64>,
    /// Stretched length of each hanging cable along its curve, m.
    pub stretched_lengths: Vec<f64>,
    /// Greatest sag of each cable below its chord, m.
    pub max_sag: Vec<f64>,
    /// How the iteration ended.
    pub sagging: SaggingOutcome,
}

/// How the sagging statics' iteration ended.
#[derive(Debug, Clone, Serialize)]
pub struct SaggingOutcome {
    /// `converged`, `not-converged`, `tensions-failed` or `cable-failed`.
    pub status: String,
    /// The same in words.
    pub status_detail: String,
    /// Iterations taken.
    pub iterations: usize,
    /// Equilibrium residual at the end, N.
    pub residual: f64,
}

impl SolveReport {
    /// The report of `assessment` with the cable model's `statics`; `None` when its kinematics or
    /// tensions did not run (its verdict says why).
    pub fn new(assessment: &Assessment, statics: &ModelStatics) -> Option<Self> {
        let cables = assessment.cables.as_ref()?;
        let cond = assessment.conditioning.as_ref()?;
        let solution = assessment.solution.as_ref()?;
        let Assessment {
            robot,
            pose,
            wrench,
            method,
            ..
        } = assessment;
        let n = robot.n_cables();
        let k = stiffness_at(robot, pose, cables, &solution.tensions);
        let mut report = Self {
            robot: robot.name.clone(),
            position: vec3(&pose.position),
            rpy_deg: pose.rpy_deg(),
            quaternion: pose.quaternion_wxyz(),
            wrench: wrench.to_array(),
            method: method.name().to_string(),
            lengths: cables.lengths.clone(),
            unit_vectors: (0..n).map(|i| vec3(&cables.unit_vector(i))).collect(),
            jacobian: (0..n)
                .map(|i| row6(cables.jacobian.row(i).iter()))
                .collect(),
            condition_number: cond.condition_number,
            rank: cond.rank,
            tensions: solution.tensions.clone(),
            tension_min: robot.tension_min(),
            tension_max: robot.tension_max(),
            status: solution.status.kind().to_string(),
            status_detail: solution.status.to_string(),
            cables_outside_limits: solution.cables_outside_limits(robot, 1e-7),
            residual: solution.residual,
            objective: solution.objective,
            stiffness: (0..6).map(|r| row6(k.row(r).iter())).collect(),
            cable_speeds: (!assessment.speeds.is_empty()).then(|| assessment.speeds.clone()),
            cable_model: statics.model.name().to_string(),
            exit_points: (!cables.exit_points.is_empty())
                .then(|| cables.exit_points.iter().map(vec3).collect()),
            unstretched_lengths: (statics.model != CableModel::Ideal)
                .then(|| statics.unstretched_lengths.clone()),
            sagging: None,
            collisions: assessment
                .collisions
                .as_ref()
                .map_or_else(Vec::new, |c| c.collisions.clone()),
            min_clearance: assessment.collisions.as_ref().map(|c| c.min_clearance),
        };
        if let (CableModel::Catenary, Some(sag)) = (statics.model, &statics.sagging) {
            report.tensions = sag.tensions.clone();
            report.status = sag.tension_status.kind().to_string();
            report.status_detail = sag.tension_status.to_string();
            report.sagging = Some(SaggingReport {
                ideal_tensions: sag.ideal_tensions.clone(),
                tensions_at_exit: sag.tensions_at_exit.clone(),
                tensions_at_platform: sag.tensions_at_platform.clone(),
                tension_change: sag.change_from_ideal(),
                stretched_lengths: sag.stretched_lengths.clone(),
                max_sag: sag.max_sag.clone(),
                sagging: SaggingOutcome {
                    status: sag.status.kind().to_string(),
                    status_detail: sag.status.to_string(),
                    iterations: sag.iterations,
                    residual: sag.residual,
                },
            });
        }
        Some(report)
    }
}

/// The first six entries of a matrix row.
fn row6<'a>(entries: impl Iterator<Item = &'a f64>) -> [f64; 6] {
    let mut a = [0.0; 6];
    for (slot, x) in a.iter_mut().zip(entries) {
        *slot = *x;
    }
    a
}
