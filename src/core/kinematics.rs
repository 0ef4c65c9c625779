//! Inverse and forward kinematics (seed §4.3).
//!
//! Inverse position kinematics: `l_i = R s_i + o − u_i`, cable length `q_i = ‖l_i‖`, unit vector
//! `l̂_i = l_i / q_i` (pointing from the frame to the platform). Inverse velocity kinematics: the
//! N×6 matrix `J_inv` with rows `[l̂_iᵀ, (R s_i × l̂_i)ᵀ]`, so that `q̇ = J_inv ξ` for a twist
//! `ξ = [v; ω]` in the world frame. Its transpose is the structure matrix of statics.
//!
//! Forward kinematics solves `q(pose) = q_measured` by Levenberg–Marquardt over the pose, stepping
//! the position by `δx` and the rotation by `exp(δθ)` on the left (world frame); the Jacobian of the
//! lengths for exactly that step is `J_inv`, so no finite differences are needed.

use nalgebra::{DMatrix, DVector, Matrix6, Vector3, Vector6};

use super::error::{Error, Result};
use super::pose::Pose;
use super::robot::Robot;

/// Below this, a cable length counts as zero (m).
pub const MIN_CABLE_LENGTH: f64 = 1e-9;
/// `J_inv` counts as singular (rank < 6) when σ_min < this × σ_max.
pub const SINGULAR_RATIO: f64 = 1e-10;
/// A platform point may stick out of the frame's box by this much before it counts as outside (m).
pub const FRAME_TOLERANCE: f64 = 1e-9;

/// Everything inverse kinematics gives for one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct CableState {
    /// Cable lengths `q_i`, m, cables 1..N.
    pub lengths: Vec<f64>,
    /// Cable vectors `l_i` (frame exit point → platform point), world frame, m.
    pub vectors: Vec<Vector3<f64>>,
    /// Unit vectors `l̂_i`.
    pub unit_vectors: Vec<Vector3<f64>>,
    /// Platform points in the world frame `R s_i + o`, m.
    pub platform_points_world: Vec<Vector3<f64>>,
    /// `J_inv`, N×6, rows `[l̂_iᵀ, (R s_i × l̂_i)ᵀ]`.
    pub jacobian: DMatrix<f64>,
}

impl CableState {
    /// An empty state with room for `n` cables (fill it with [`ik_into`]).
    pub fn with_capacity(n: usize) -> Self {
        Self {
            lengths: vec![0.0; n],
            vectors: vec![Vector3::zeros(); n],
            unit_vectors: vec![Vector3::zeros(); n],
            platform_points_world: vec![Vector3::zeros(); n],
            jacobian: DMatrix::zeros(n, 6),
        }
    }

    /// Number of cables.
    pub fn n_cables(&self) -> usize {
        self.lengths.len()
    }

    /// The structure matrix `A = J_invᵀ` (6×N) of statics: `A τ = w`.
    pub fn structure_matrix(&self) -> DMatrix<f64> {
        self.jacobian.transpose()
    }

    /// Cable speeds `q̇ = J_inv ξ`, m/s, for a twist `ξ = [v; ω]` (m/s, rad/s, world frame).
    pub fn cable_speeds(&self, twist: &Vector6<f64>) -> Vec<f64> {
        (&self.jacobian * twist).iter().copied().collect()
    }

    /// Singular values, rank and condition number of `J_inv`.
    pub fn conditioning(&self) -> Conditioning {
        conditioning(&self.jacobian)
    }
}

/// How well `J_inv` is conditioned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditioning {
    /// Largest singular value.
    pub sigma_max: f64,
    /// Smallest of the six singular values.
    pub sigma_min: f64,
    /// Numerical rank (≤ 6).
    pub rank: usize,
    /// `σ_max / σ_min`; `f64::INFINITY` when the rank is below 6.
    pub condition_number: f64,
}

impl Conditioning {
    /// True when `J_inv` has rank < 6.
    pub fn is_singular(&self) -> bool {
        self.rank < 6
    }
}

/// Singular values, rank and condition number of an N×6 matrix.
pub fn conditioning(jacobian: &DMatrix<f64>) -> Conditioning {
    // An SVD of J_inv itself (not of the Gram matrix JᵀJ, whose σ² would lose half the digits).
    let svd = jacobian.clone().svd(false, false);
    let mut s: Vec<f64> = svd.singular_values.iter().copied().collect();
    s.sort_by(|a, b| b.total_cmp(a));
    let sigma_max = s.first().copied().unwrap_or(0.0);
    let sigma_min = if s.len() >= 6 { s[5] } else { 0.0 };
    let rank = s
        .iter()
        .take(6)
        .filter(|&&x| x > SINGULAR_RATIO * sigma_max && x > 0.0)
        .count();
    let condition_number = if rank < 6 {
        f64::INFINITY
    } else {
        sigma_max / sigma_min
    };
    Conditioning {
        sigma_max,
        sigma_min,
        rank,
        condition_number,
    }
}

/// Inverse kinematics of `robot` at `pose`.
///
/// Errors when the pose is not finite or a cable has zero length (its direction is undefined).
pub fn ik(robot: &Robot, pose: &Pose) -> Result<CableState> {
    let mut state = CableState::with_capacity(robot.n_cables());
    ik_into(robot, pose, &mut state)?;
    Ok(state)
}

/// Inverse kinematics into a reused [`CableState`] (no allocation when its size matches).
pub fn ik_into(robot: &Robot, pose: &Pose, state: &mut CableState) -> Result<()> {
    if !pose.is_finite() {
        return Err(Error::Pose(
            "the pose has a non-finite number (NaN or infinity)".into(),
        ));
    }
    let n = robot.n_cables();
    if state.n_cables() != n {
        *state = CableState::with_capacity(n);
    }
    let r = pose.rotation.to_rotation_matrix();
    for (i, cable) in robot.cables.iter().enumerate() {
        let rs = r * cable.platform_point;
        let p = rs + pose.position;
        let l = p - cable.frame_point;
        let q = l.norm();
        if q < MIN_CABLE_LENGTH {
            return Err(Error::Pose(format!(
                "cable {} has zero length: its platform point reaches its frame exit point; move the platform away from ({:.3}, {:.3}, {:.3})",
                i + 1,
                cable.frame_point.x,
                cable.frame_point.y,
                cable.frame_point.z
            )));
        }
        let u = l / q;
        let m = rs.cross(&u);
        state.lengths[i] = q;
        state.vectors[i] = l;
        state.unit_vectors[i] = u;
        state.platform_points_world[i] = p;
        for k in 0..3 {
            state.jacobian[(i, k)] = u[k];
            state.jacobian[(i, k + 3)] = m[k];
        }
    }
    Ok(())
}

/// Cables (1-based) whose platform point lies outside the frame's box
/// ([`Robot::frame_bounds`]) at `pose`.
pub fn points_outside_frame(robot: &Robot, pose: &Pose) -> Vec<usize> {
    let (lo, hi) = robot.frame_bounds();
    robot
        .cables
        .iter()
        .enumerate()
        .filter(|(_, c)| {
            let p = pose.world_from_platform(&c.platform_point);
            (0..3).any(|k| p[k] < lo[k] - FRAME_TOLERANCE || p[k] > hi[k] + FRAME_TOLERANCE)
        })
        .map(|(i, _)| i + 1)
        .collect()
}

/// Errors when any platform point is outside the frame (the CLI's check of a user's pose).
pub fn check_inside_frame(robot: &Robot, pose: &Pose) -> Result<()> {
    let outside = points_outside_frame(robot, pose);
    if outside.is_empty() {
        return Ok(());
    }
    let (lo, hi) = robot.frame_bounds();
    Err(Error::Pose(format!(
        "the platform is outside the frame: the attachment point of cable{} {} leaves the box x {:.3}..{:.3}, y {:.3}..{:.3}, z {:.3}..{:.3} m; choose a position inside it",
        if outside.len() > 1 { "s" } else { "" },
        outside
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(", "),
        lo.x, hi.x, lo.y, hi.y, lo.z, hi.z
    )))
}

/// Options of forward kinematics.
#[derive(Debug, Clone, Copy)]
pub struct FkOptions {
    /// Stop when the length residual ‖q(pose) − q‖ falls below this (m).
    pub tolerance: f64,
    /// Give up after this many iterations.
    pub max_iterations: usize,
}

impl Default for FkOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-12,
            max_iterations: 200,
        }
    }
}

/// The result of forward kinematics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FkSolution {
    /// The pose found.
    pub pose: Pose,
    /// ‖q(pose) − q_measured‖, m.
    pub residual: f64,
    /// Levenberg–Marquardt iterations used.
    pub iterations: usize,
    /// True when the residual reached the tolerance.
    pub converged: bool,
}

/// Forward kinematics: the pose whose cable lengths are `lengths`, starting from `initial`.
///
/// Levenberg–Marquardt with the multiplicative rotation update described in the module docs.
/// Errors on a wrong count or non-finite or negative lengths; a run that does not reach the
/// tolerance returns `converged = false` with the best pose found.
pub fn fk(
    robot: &Robot,
    lengths: &[f64],
    initial: &Pose,
    options: &FkOptions,
) -> Result<FkSolution> {
    let n = robot.n_cables();
    if lengths.len() != n {
        return Err(Error::WrongCount {
            what: "cable lengths".into(),
            expected: n,
            got: lengths.len(),
        });
    }
    for (i, &q) in lengths.iter().enumerate() {
        if !q.is_finite() || q <= 0.0 {
            return Err(Error::Invalid(format!(
                "cable length {} must be a positive number of m, got {q}",
                i + 1
            )));
        }
    }
    if !initial.is_finite() {
        return Err(Error::Pose("the initial guess is not finite".into()));
    }
    let target = DVector::from_column_slice(lengths);
    let mut pose = *initial;
    let mut state = CableState::with_capacity(n);
    let residual_of = |state: &CableState| DVector::from_column_slice(&state.lengths) - &target;
    ik_into(robot, &pose, &mut state)?;
    let mut r = residual_of(&state);
    let mut cost = r.norm_squared();
    let mut lambda = 1e-3;
    let mut iterations = 0;
    while iterations < options.max_iterations && cost.sqrt() > options.tolerance {
        iterations += 1;
        let j = &state.jacobian;
        let jtj: Matrix6<f64> = (j.transpose() * j).fixed_view::<6, 6>(0, 0).into_owned();
        let jtr: Vector6<f64> = (j.transpose() * &r).fixed_rows::<6>(0).into_owned();
        let mut improved = false;
        for _ in 0..30 {
            let mut damped = jtj;
            for k in 0..6 {
                damped[(k, k)] += lambda * (jtj[(k, k)].max(1e-12));
            }
            let Some(step) = damped.cholesky().map(|c| c.solve(&(-jtr))) else {
                lambda *= 10.0;
                continue;
            };
            let dx = Vector3::new(step[0], step[1], step[2]);
            let dtheta = Vector3::new(step[3], step[4], step[5]);
            let candidate = pose.perturbed(&dx, &dtheta);
            let mut cand_state = state.clone();
            if ik_into(robot, &candidate, &mut cand_state).is_err() {
                lambda *= 10.0;
                continue;
            }
            let cand_r = residual_of(&cand_state);
            let cand_cost = cand_r.norm_squared();
            if cand_cost < cost {
                pose = candidate;
                state = cand_state;
                r = cand_r;
                let stalled = cost - cand_cost <= 1e-30 || step.norm() < 1e-15;
                cost = cand_cost;
                lambda = (lambda * 0.1).max(1e-12);
                improved = !stalled;
                break;
            }
            lambda *= 10.0;
            if lambda > 1e12 {
                break;
            }
        }
        if !improved {
            break;
        }
    }
    let residual = cost.sqrt();
    Ok(FkSolution {
        pose,
        residual,
        iterations,
        converged: residual <= options.tolerance.max(1e-9),
    })
}
