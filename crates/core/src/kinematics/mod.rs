//! Inverse and forward kinematics (seed §4.3).
//!
//! Inverse position kinematics: `l_i = R s_i + o − u_i`, cable length `q_i = ‖l_i‖`, unit vector
//! `l̂_i = l_i / q_i` (pointing from the frame to the platform). Inverse velocity kinematics: the
//! N×6 matrix `J_inv` with rows `[l̂_iᵀ, (R s_i × l̂_i)ᵀ]`, so that `q̇ = J_inv ξ` for a twist
//! `ξ = [v; ω]` in the world frame. Its transpose is the structure matrix of statics.
//!
//! Inverse kinematics runs on [`PackedCables`], the cable points regrouped four cables to a SIMD
//! vector (at the best instruction set of the processor, chosen at run time: AVX2, SSE4.2 or
//! scalar, all giving the same bits; `crate::lanes`), and stores `J_inv` N×6
//! column-major, so that each group's results leave as four-wide stores; [`ik`] and [`ik_into`]
//! pack the robot on the way, a hot loop packs it once.
//!
//! A robot whose cables leave over swivelling pulleys (`CableProperties::pulley`) takes the
//! pulley path of [`crate::cable::pulley`] instead: the lengths are wrapped arc plus free
//! segment, `J_inv` uses the free segments' directions, and the tangent points are the exit points
//! (`CableState::exit_points`). The formula `J_inv` rows `[l̂_iᵀ, (R s_i × l̂_i)ᵀ]` stays, with `l̂_i`
//! the free segment's direction; it is still the exact Jacobian of the lengths, so FK and the
//! workspace need no change. Robots without pulleys never enter that path.
//!
//! Forward kinematics solves `q(pose) = q_measured` by Levenberg–Marquardt over the pose, stepping
//! the position by `δx` and the rotation by `exp(δθ)` on the left (world frame); the Jacobian of the
//! lengths for exactly that step is `J_inv`, so no finite differences are needed.

use nalgebra::{DMatrix, DVector, Matrix6, Vector3, Vector6};

pub mod pulley;
pub(crate) mod simd;

use crate::error::{Error, Result};
use crate::lanes::{self, dispatch, f64x4, Level, Simd, SimdBase, SimdFloat, SimdMask};
use crate::pose::Pose;
use crate::robot::Robot;
use pulley::PackedPulleyCables;
pub(crate) use simd::{pack_points, store_group, GroupLanes, VisitGroup};

pub use crate::limits::MIN_CABLE_LENGTH;
/// `J_inv` counts as singular (rank < 6) when σ_min < this × σ_max.
pub const SINGULAR_RATIO: f64 = 1e-10;
/// A platform point may stick out of the frame's box by this much before it counts as outside (m).
pub const FRAME_TOLERANCE: f64 = 1e-9;

/// Everything inverse kinematics gives for one pose.
///
/// `J_inv` is stored as an N×6 column-major matrix: each of its six columns holds one
/// component for all N cables, contiguously, which is the layout [`PackedCables::ik_into`]
/// writes four cables at a time and the one the fast tension solver reads.
#[derive(Debug, Clone, PartialEq)]
pub struct CableState {
    /// Cable lengths `q_i`, m, cables 1..N.
    pub lengths: Vec<f64>,
    /// Platform points in the world frame `R s_i + o`, m.
    pub platform_points_world: Vec<Vector3<f64>>,
    /// `J_inv`, N×6, rows `[l̂_iᵀ, (R s_i × l̂_i)ᵀ]`.
    pub jacobian: DMatrix<f64>,
    /// Where each cable leaves the frame, world, m: the pulleys' tangent points for a robot
    /// with pulleys; **empty** for a robot without (then they are the frame points `u_i`, and
    /// the fast path does not copy them). Read them with [`CableState::exit_point`].
    pub exit_points: Vec<Vector3<f64>>,
}

impl CableState {
    /// An empty state with room for `n` cables (fill it with [`ik_into`]).
    pub fn with_capacity(n: usize) -> Self {
        Self {
            lengths: vec![0.0; n],
            platform_points_world: vec![Vector3::zeros(); n],
            jacobian: DMatrix::zeros(n, 6),
            exit_points: Vec::new(),
        }
    }

    /// Exit point of cable `i` (0-based) of `robot`: its pulley's tangent point, or its frame
    /// point when the robot has no pulleys.
    pub fn exit_point(&self, robot: &Robot, i: usize) -> Vector3<f64> {
        self.exit_points
            .get(i)
            .copied()
            .unwrap_or(robot.cables[i].frame_point)
    }

    /// Number of cables.
    pub fn n_cables(&self) -> usize {
        self.lengths.len()
    }

    /// Unit vector `l̂_i` of cable `i` (0-based), from its frame exit point to the platform.
    pub fn unit_vector(&self, i: usize) -> Vector3<f64> {
        Vector3::new(
            self.jacobian[(i, 0)],
            self.jacobian[(i, 1)],
            self.jacobian[(i, 2)],
        )
    }

    /// The structure matrix `A = J_invᵀ` (6×N) of statics: `A τ = w` (a transposed copy).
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

/// Singular values, rank and condition number of `J_inv` (N×6) or of its transpose `A` (6×N):
/// both have the same singular values.
///
/// A matrix with a non-finite entry is reported as rank 0 without running the SVD (whose
/// iteration would not end on NaN).
pub fn conditioning(matrix: &DMatrix<f64>) -> Conditioning {
    if !matrix.iter().all(|x| x.is_finite()) {
        return Conditioning {
            sigma_max: f64::NAN,
            sigma_min: f64::NAN,
            rank: 0,
            condition_number: f64::INFINITY,
        };
    }
    // An SVD of the matrix itself (not of the Gram matrix JᵀJ, whose σ² would lose half the digits).
    let svd = matrix.clone().svd(false, false);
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

/// Inverse kinematics into a reused [`CableState`] (no allocation when its size matches, apart
/// from packing the geometry: a hot loop keeps a [`PackedCables`] and calls its `ik_into`).
pub fn ik_into(robot: &Robot, pose: &Pose, state: &mut CableState) -> Result<()> {
    PackedCables::new(robot).ik_into(pose, state)
}

use simd::LANES;

/// A robot's cable points packed for fast inverse kinematics: groups of 4 cables, each
/// coordinate of each point in its own 4-lane vector (structure of arrays), so that every step
/// of `ik_into` is one SIMD operation over the group instead of a scalar one per cable, at the
/// best instruction set of the processor (`crate::lanes`). Build it once per robot and
/// reuse it; it holds copies, so rebuild it after editing the robot.
#[derive(Debug, Clone)]
pub struct PackedCables {
    n: usize,
    groups: Vec<CableGroup>,
    /// The pulley path (module [`crate::cable::pulley`]) for a robot with pulleys.
    pulleys: Option<Box<PackedPulleyCables>>,
    /// The SIMD level the kernels run at.
    level: Level,
}

/// Up to 4 cables' points, `[axis][lane]`. Unused lanes repeat the group's first cable, so
/// that they compute finite numbers (which are not stored).
#[derive(Debug, Clone, Copy, PartialEq)]
struct CableGroup {
    len: usize,
    platform_points: [[f64; LANES]; 3],
    frame_points: [[f64; LANES]; 3],
}

impl PackedCables {
    /// Packs the cable points of `robot`.
    pub fn new(robot: &Robot) -> Self {
        let groups = robot
            .cables
            .chunks(LANES)
            .map(|chunk| {
                let s: Vec<_> = chunk.iter().map(|c| c.platform_point).collect();
                let f: Vec<_> = chunk.iter().map(|c| c.frame_point).collect();
                CableGroup {
                    len: chunk.len(),
                    platform_points: pack_points(&s),
                    frame_points: pack_points(&f),
                }
            })
            .collect();
        Self {
            n: robot.n_cables(),
            groups,
            pulleys: robot
                .has_pulleys()
                .then(|| Box::new(PackedPulleyCables::new(robot))),
            level: lanes::level(),
        }
    }

    /// The same cables at another SIMD level (tests compare the levels).
    #[cfg(test)]
    pub(crate) fn at_level(mut self, level: Level) -> Self {
        self.level = level;
        self
    }

    /// Number of cables.
    pub fn n_cables(&self) -> usize {
        self.n
    }

    /// The SIMD level the kernels run at (a caller that runs its own kernel around
    /// [`PackedCables::ik_simd`] dispatches on it).
    pub(crate) fn level(&self) -> Level {
        self.level
    }

    /// Inverse kinematics at `pose` into `state` (no allocation when its size matches).
    ///
    /// Errors when the pose is not finite or a cable has zero length (its direction is
    /// undefined).
    pub fn ik_into(&self, pose: &Pose, state: &mut CableState) -> Result<()> {
        let r = pose.rotation.to_rotation_matrix().into_inner();
        let level = self.level;
        dispatch!(level, simd => self.ik_simd(simd, pose, &r, state, &mut ()))
    }

    /// [`PackedCables::ik_into`] at the SIMD level `simd`, given the pose's rotation matrix `r`
    /// (a caller that needs it too computes it once), handing each group's results as lanes to
    /// `visit` right after they are stored: a hot loop that goes on with them (the simulation's
    /// cable speeds and tensions) reads them from registers instead of reloading them from
    /// `state`. Called inside `dispatch!` on [`PackedCables::level`].
    #[inline(always)]
    pub(crate) fn ik_simd<S: Simd>(
        &self,
        simd: S,
        pose: &Pose,
        r: &nalgebra::Matrix3<f64>,
        state: &mut CableState,
        visit: &mut impl VisitGroup<S>,
    ) -> Result<()> {
        if !pose.is_finite() {
            return Err(Error::Pose(
                "the pose has a non-finite number (NaN or infinity)".into(),
            ));
        }
        if state.n_cables() != self.n {
            *state = CableState::with_capacity(self.n);
        }
        if let Some(pulleys) = &self.pulleys {
            return pulleys.ik_simd(simd, r, &pose.position, state, visit);
        }
        if !state.exit_points.is_empty() {
            state.exit_points.clear();
        }
        let rr = |a: usize, b: usize| f64x4::splat(simd, r[(a, b)]);
        let (r00, r01, r02) = (rr(0, 0), rr(0, 1), rr(0, 2));
        let (r10, r11, r12) = (rr(1, 0), rr(1, 1), rr(1, 2));
        let (r20, r21, r22) = (rr(2, 0), rr(2, 1), rr(2, 2));
        let o = pose.position;
        let (ox, oy, oz) = (
            f64x4::splat(simd, o.x),
            f64x4::splat(simd, o.y),
            f64x4::splat(simd, o.z),
        );
        let load = |v: &[f64; LANES]| f64x4::from_slice(simd, v);
        let mut first = 0;
        for g in &self.groups {
            let [sx, sy, sz] = [
                load(&g.platform_points[0]),
                load(&g.platform_points[1]),
                load(&g.platform_points[2]),
            ];
            let [fx, fy, fz] = [
                load(&g.frame_points[0]),
                load(&g.frame_points[1]),
                load(&g.frame_points[2]),
            ];
            // R s_i, l_i = R s_i + o − u_i, q_i and 1/q_i: four cables per operation.
            let rsx = r00 * sx + r01 * sy + r02 * sz;
            let rsy = r10 * sx + r11 * sy + r12 * sz;
            let rsz = r20 * sx + r21 * sy + r22 * sz;
            let (px, py, pz) = (rsx + ox, rsy + oy, rsz + oz);
            let (lx, ly, lz) = (px - fx, py - fy, pz - fz);
            // The square root and the division both start from q_i², so they run side by side
            // rather than one after the other: 1/q_i = q_i / q_i².
            let q2 = lx * lx + ly * ly + lz * lz;
            let q = q2.sqrt();
            let inv = q * (f64x4::splat(simd, 1.0) / q2);
            // l̂_i = l_i / q_i and R s_i × l̂_i.
            let (ux, uy, uz) = (lx * inv, ly * inv, lz * inv);
            let mx = rsy * uz - rsz * uy;
            let my = rsz * ux - rsx * uz;
            let mz = rsx * uy - rsy * ux;
            let k = g.len;
            // One vector test for the whole group (unused lanes repeat lane 0; `!(q ≥ min)`
            // also catches NaN), the search for the culprit only when it fails.
            if !q.simd_ge(MIN_CABLE_LENGTH).all_true() {
                let q = lanes::to_array(q);
                let j = (0..k)
                    .find(|&j| q[j] < MIN_CABLE_LENGTH || q[j].is_nan())
                    .unwrap_or(0);
                let fj = [
                    g.frame_points[0][j],
                    g.frame_points[1][j],
                    g.frame_points[2][j],
                ];
                return Err(zero_length(first + j, fj));
            }
            let columns = [ux, uy, uz, mx, my, mz];
            store_group(state, first, k, q, columns, [px, py, pz]);
            visit.visit(&GroupLanes {
                first,
                len: k,
                lengths: q,
                columns,
            });
            first += k;
        }
        Ok(())
    }
}

#[cold]
fn zero_length(i: usize, frame_point: [f64; 3]) -> Error {
    Error::Pose(format!(
        "cable {} has zero length: its platform point reaches its frame exit point; move the platform away from ({:.3}, {:.3}, {:.3})",
        i + 1,
        frame_point[0],
        frame_point[1],
        frame_point[2]
    ))
}

/// Cables (1-based) whose platform point lies outside the frame's box
/// ([`Robot::frame_bounds`]) at `pose`.
pub fn points_outside_frame(robot: &Robot, pose: &Pose) -> Vec<usize> {
    let bounds = robot.frame_bounds();
    robot
        .cables
        .iter()
        .enumerate()
        .filter(|(_, c)| outside_box(&bounds, &pose.world_from_platform(&c.platform_point)))
        .map(|(i, _)| i + 1)
        .collect()
}

/// True when the world point `p` lies outside the box `bounds` ([`Robot::frame_bounds`]) by
/// more than [`FRAME_TOLERANCE`]: the test of [`points_outside_frame`], for a hot loop that
/// has the platform points already (a [`CableState`]'s `platform_points_world`) and the bounds
/// computed once.
pub fn outside_box(bounds: &(Vector3<f64>, Vector3<f64>), p: &Vector3<f64>) -> bool {
    let (lo, hi) = bounds;
    (0..3).any(|k| p[k] < lo[k] - FRAME_TOLERANCE || p[k] > hi[k] + FRAME_TOLERANCE)
}

/// Errors when any platform point is outside the frame (the CLI's check of a user's pose).
pub fn check_inside_frame(robot: &Robot, pose: &Pose) -> Result<()> {
    let outside = points_outside_frame(robot, pose);
    if outside.is_empty() {
        return Ok(());
    }
    Err(Error::Pose(outside_frame_text(robot, &outside)))
}

/// The words for platform points `outside` (1-based cables) that leave the frame's box.
pub fn outside_frame_text(robot: &Robot, outside: &[usize]) -> String {
    let (lo, hi) = robot.frame_bounds();
    format!(
        "the platform is outside the frame: the attachment point of cable{} {} leaves the box x {:.3}..{:.3}, y {:.3}..{:.3}, z {:.3}..{:.3} m; choose a position inside it",
        if outside.len() > 1 { "s" } else { "" },
        outside
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(", "),
        lo.x, hi.x, lo.y, hi.y, lo.z, hi.z
    )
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
/// The lengths-residual can have local minima (a pose a few degrees off with millimetres of
/// residual, seen near the frame's corners at large tilts): when the run from `initial` stops
/// short of the tolerance, it restarts from the best pose found turned by ±[`FK_RESTART_ANGLE`]
/// about each axis and keeps the first run that converges, else the one with the least residual.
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
        if !q.is_finite() || q <= 0.0 || q > 4.0 * super::limits::MAX_LENGTH {
            return Err(Error::Invalid(format!(
                "cable length {} must be a positive number of m up to {:e}, got {q}",
                i + 1,
                4.0 * super::limits::MAX_LENGTH
            )));
        }
    }
    if !initial.is_finite() {
        return Err(Error::Pose("the initial guess is not finite".into()));
    }
    let packed = PackedCables::new(robot);
    let target = DVector::from_column_slice(lengths);
    let mut best = levenberg_marquardt(&packed, &target, initial, options)?;
    if best.converged {
        return Ok(best);
    }
    let stuck = best.pose;
    let mut iterations = best.iterations;
    for axis in 0..6 {
        let mut dtheta = Vector3::zeros();
        dtheta[axis % 3] = if axis < 3 {
            FK_RESTART_ANGLE
        } else {
            -FK_RESTART_ANGLE
        };
        let start = stuck.perturbed(&Vector3::zeros(), &dtheta);
        // A restart that cannot even evaluate its start (a zero-length cable) is skipped.
        let Ok(run) = levenberg_marquardt(&packed, &target, &start, options) else {
            continue;
        };
        iterations += run.iterations;
        if run.residual < best.residual {
            best = run;
        }
        if best.converged {
            break;
        }
    }
    best.iterations = iterations;
    Ok(best)
}

/// Rotation (rad) of the restarts of [`fk`] about each axis: 0.15 rad ≈ 8.6°.
pub const FK_RESTART_ANGLE: f64 = 0.15;

/// One Levenberg–Marquardt run of [`fk`] from `initial` (inputs already checked).
fn levenberg_marquardt(
    packed: &PackedCables,
    target: &DVector<f64>,
    initial: &Pose,
    options: &FkOptions,
) -> Result<FkSolution> {
    let n = packed.n_cables();
    let mut pose = *initial;
    let mut state = CableState::with_capacity(n);
    let residual_of = |state: &CableState| DVector::from_column_slice(&state.lengths) - target;
    packed.ik_into(&pose, &mut state)?;
    let mut r = residual_of(&state);
    let mut cost = r.norm_squared();
    let mut lambda = 1e-3;
    let mut iterations = 0;
    while iterations < options.max_iterations && cost.sqrt() > options.tolerance {
        iterations += 1;
        let j = &state.jacobian;
        let jtj: Matrix6<f64> = j.tr_mul(j).fixed_view::<6, 6>(0, 0).into_owned();
        let jtr: Vector6<f64> = j.tr_mul(&r).fixed_rows::<6>(0).into_owned();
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
            if packed.ik_into(&candidate, &mut cand_state).is_err() {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cable::{Pulley, PulleySide};
    use crate::lanes::levels;
    use crate::model_file::builtin_robot;

    fn bits(state: &CableState) -> Vec<u64> {
        let points = state
            .platform_points_world
            .iter()
            .chain(&state.exit_points)
            .flat_map(|p| p.iter().copied());
        state
            .lengths
            .iter()
            .copied()
            .chain(state.jacobian.iter().copied())
            .chain(points)
            .map(f64::to_bits)
            .collect()
    }

    /// The packed inverse kinematics gives the same bits at every SIMD level (AVX2, SSE4.2 and
    /// the scalar fallback where this processor has them): point model and pulleys, eight cables
    /// (two full groups) and six (a short group).
    #[test]
    fn every_simd_level_gives_the_same_inverse_kinematics() {
        assert!(
            levels().len() >= 2,
            "at least the best level and the fallback"
        );
        for name in ["seed8", "seed6"] {
            for pulleys in [false, true] {
                let mut robot = builtin_robot(name).expect("built-in robot");
                if pulleys {
                    for c in &mut robot.cables {
                        let pulley = Pulley::new(0.05, Vector3::z(), PulleySide::Over);
                        c.properties.pulley = Some(pulley.expect("pulley"));
                    }
                }
                let packed = PackedCables::new(&robot);
                for k in 0..20 {
                    let f = k as f64;
                    let pose = Pose::from_rpy_deg(
                        [
                            (0.7 * f).sin(),
                            (1.3 * f).cos(),
                            1.2 + 0.4 * (0.5 * f).sin(),
                        ],
                        [
                            9.0 * (0.9 * f).sin(),
                            -7.0 * (0.4 * f).cos(),
                            25.0 * (0.3 * f).sin(),
                        ],
                    )
                    .expect("finite pose");
                    let all: Vec<Vec<u64>> = levels()
                        .into_iter()
                        .map(|level| {
                            let mut state = CableState::with_capacity(robot.n_cables());
                            let packed = packed.clone().at_level(level);
                            packed.ik_into(&pose, &mut state).expect("ik");
                            bits(&state)
                        })
                        .collect();
                    for other in &all[1..] {
                        assert!(other == &all[0], "{name}, pulleys {pulleys}, pose {k}");
                    }
                }
            }
        }
    }
}
