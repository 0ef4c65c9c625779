//! The 6×6 stiffness matrix of the cables at a pose: how the cable wrench answers a small motion.
//!
//! Cable `i` pulls the platform towards its exit point with the force `f_i = −T_i l̂_i` at the
//! platform point `p_i = o + r_i` (`r_i = R s_i`), so the cable wrench is `w_c = −J_invᵀ T`. For a
//! small motion `δx = [δo; δθ]` (world frame, the convention of `J_inv` and [`Pose::perturbed`])
//! the stiffness is `K = −∂w_c/∂x`, the sum of two terms:
//!
//! - **elastic**: `J_invᵀ diag(k) J_inv`, the tensions changing with the stretch. An elastic cable
//!   of axial stiffness `EA` and unstretched length `L0` has `k = EA / L0`; at the length `q` that
//!   carries the tension `τ`, `L0 = q / (1 + τ/EA)` and so `k = (EA + τ) / q`.
//! - **geometric**: the cable directions turning at constant tension. With
//!   `P_i = τ_i (I − l̂_i l̂_iᵀ) / q_i` (the lateral stiffness of a taut string) and the moment arm
//!   turning with the platform,
//!   `K_geo,i = [[P_i, −P_i [r_i]×], [[r_i]× P_i, −[r_i]× P_i [r_i]× − [f_i]× [r_i]×]]`.
//!
//! A constant force `f` at a point fixed to the platform (offset `r`, e.g. the weight at the centre
//! of mass) adds `[[0, 0], [0, −[f]× [r]×]]` ([`load_stiffness`]): the pendulum term. A static load
//! that changes by a small `Δw` moves the platform by `δx = (K + K_load)⁻¹ Δw`.

use nalgebra::{Matrix3, Matrix6, Vector3};

use super::dynamics::skew;
use super::kinematics::CableState;
use super::pose::Pose;
use super::robot::Robot;

/// Spring rates `k_i = (EA_i + τ_i) / q_i` (N/m) of elastic cables that carry `tensions` at the
/// lengths of `cables`, with each cable's axial stiffness from `robot`; a slack cable (τ ≤ 0) has
/// `EA / q`.
pub fn elastic_spring_rates(robot: &Robot, cables: &CableState, tensions: &[f64]) -> Vec<f64> {
    robot
        .cables
        .iter()
        .zip(&cables.lengths)
        .zip(tensions)
        .map(|((c, q), t)| (c.properties.axial_stiffness + t.max(0.0)) / q)
        .collect()
}

/// `K` of the cables (see the module doc) at the pose whose inverse kinematics is `cables`
/// (platform origin `position`), with spring rates `spring_rates` (N/m) and tensions `tensions`
/// (N). A cable with zero rate and zero tension (slack) adds nothing.
pub fn cable_stiffness(
    cables: &CableState,
    position: &Vector3<f64>,
    tensions: &[f64],
    spring_rates: &[f64],
) -> Matrix6<f64> {
    let mut k = Matrix6::zeros();
    for i in 0..cables.n_cables() {
        let (t, rate) = (tensions[i], spring_rates[i]);
        if t == 0.0 && rate == 0.0 {
            continue;
        }
        let row = cables.jacobian.row(i);
        let j = nalgebra::Vector6::new(row[0], row[1], row[2], row[3], row[4], row[5]);
        k += j * j.transpose() * rate;
        let u = cables.unit_vector(i);
        let r = cables.platform_points_world[i] - position;
        let p = (Matrix3::identity() - u * u.transpose()) * (t / cables.lengths[i]);
        let s = skew(&r);
        let f = -u * t;
        let mut g = Matrix6::zeros();
        g.fixed_view_mut::<3, 3>(0, 0).copy_from(&p);
        g.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-p * s));
        g.fixed_view_mut::<3, 3>(3, 0).copy_from(&(s * p));
        g.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(-s * p * s - skew(&f) * s));
        k += g;
    }
    k
}

/// `K` of elastic cables carrying `tensions` at `pose`: [`cable_stiffness`] with
/// [`elastic_spring_rates`]. What `cdpr solve` reports.
pub fn stiffness_at(
    robot: &Robot,
    pose: &Pose,
    cables: &CableState,
    tensions: &[f64],
) -> Matrix6<f64> {
    let rates = elastic_spring_rates(robot, cables, tensions);
    cable_stiffness(cables, &pose.position, tensions, &rates)
}

/// The stiffness `−∂w/∂x` of a constant force `force` (world frame) acting at a point fixed to the
/// platform at the world-frame offset `offset` from its origin: only its moment changes, by
/// `[f]× [r]× δθ`.
pub fn load_stiffness(force: &Vector3<f64>, offset: &Vector3<f64>) -> Matrix6<f64> {
    let mut k = Matrix6::zeros();
    k.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(-skew(force) * skew(offset)));
    k
}
