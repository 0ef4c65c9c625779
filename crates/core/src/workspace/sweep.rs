//! Tensions along a line: the position's x, y or z coordinate runs over a range, the orientation
//! and the wrench fixed, for the sweep plot and `cdpr sweep`; with a cable model, the sagging
//! statics for `catenary`.

use nalgebra::Vector3;

use super::point::PointEvaluator;
use super::WorkspaceWrench;
use crate::cable::CableModel;
use crate::error::{Error, Result};
use crate::kinematics::FRAME_TOLERANCE;
use crate::pose::Pose;
use crate::robot::Robot;
use crate::tension::fast::{FastMethod, FastStatus};
use crate::tension::TensionMethod;

/// Every platform point of `robot` at `pose` lies in the box `[lo, hi]`.
fn inside_box(robot: &Robot, pose: &Pose, lo: &Vector3<f64>, hi: &Vector3<f64>) -> bool {
    robot.cables.iter().all(|c| {
        let p = pose.world_from_platform(&c.platform_point);
        (0..3).all(|k| p[k] >= lo[k] - FRAME_TOLERANCE && p[k] <= hi[k] + FRAME_TOLERANCE)
    })
}

/// One sample of a sweep along a line.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSample {
    /// The coordinate along the swept axis, m.
    pub coordinate: f64,
    /// Tensions (`exact-qp`), N; the minimum-norm solution where infeasible, empty where the pose
    /// cannot be served at all (outside the frame, zero-length cable).
    pub tensions: Vec<f64>,
    /// Wrench feasible there.
    pub feasible: bool,
}

/// Tensions along a line through `pose`: the position's `axis` coordinate (0 = x, 1 = y, 2 = z)
/// runs over `[from, to]` in `samples` steps, orientation fixed, wrench from `wrench`.
pub fn sweep(
    robot: &Robot,
    pose: &Pose,
    axis: usize,
    from: f64,
    to: f64,
    samples: usize,
    wrench: WorkspaceWrench,
) -> Result<Vec<SweepSample>> {
    sweep_with_cable_model(
        robot,
        pose,
        axis,
        [from, to],
        samples,
        wrench,
        CableModel::Ideal,
    )
}

/// [`sweep`] with a cable model: for `catenary` the tensions are the sagging statics' larger end
/// forces and feasibility is theirs (`elastic` has the ideal tensions).
pub fn sweep_with_cable_model(
    robot: &Robot,
    pose: &Pose,
    axis: usize,
    [from, to]: [f64; 2],
    samples: usize,
    wrench: WorkspaceWrench,
    model: CableModel,
) -> Result<Vec<SweepSample>> {
    if axis > 2 {
        return Err(Error::Invalid(format!(
            "sweep axis must be 0, 1 or 2 (x, y, z), got {axis}"
        )));
    }
    if !(from.is_finite() && to.is_finite()) || samples < 2 {
        return Err(Error::Invalid(
            "a sweep needs a finite range and at least 2 samples".into(),
        ));
    }
    let (lo, hi) = robot.frame_bounds();
    let mut ev = PointEvaluator::new(robot);
    let mut out = Vec::with_capacity(samples);
    for k in 0..samples {
        let c = from + (to - from) * k as f64 / (samples - 1) as f64;
        let mut p = *pose;
        p.position[axis] = c;
        if !inside_box(robot, &p, &lo, &hi) || ev.packed.ik_into(&p, &mut ev.state).is_err() {
            out.push(SweepSample {
                coordinate: c,
                tensions: Vec::new(),
                feasible: false,
            });
            continue;
        }
        let w = wrench.at(robot, &p);
        let (status, _) = ev.fast.solve_into(
            &ev.state.jacobian,
            &w,
            &ev.t_min,
            &ev.t_max,
            FastMethod::ExactQp,
            &mut ev.tensions,
        );
        if model == CableModel::Catenary {
            let sag = ev.sagging.solve(
                robot,
                &ev.state,
                &p.position,
                &w,
                TensionMethod::ExactQp,
                &ev.tensions,
            );
            let feasible = sag.is_feasible();
            out.push(SweepSample {
                coordinate: c,
                tensions: if sag.tensions.len() == robot.n_cables() {
                    sag.tensions
                } else {
                    Vec::new()
                },
                feasible,
            });
            continue;
        }
        out.push(SweepSample {
            coordinate: c,
            tensions: ev.tensions.clone(),
            feasible: status == FastStatus::Feasible,
        });
    }
    Ok(out)
}
