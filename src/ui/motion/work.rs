//! The motion state's background work, run on the jobs' threads: the trajectory (planned,
//! sampled and, when asked, verified in simulation, as `cdpr trajectory` does) and the
//! simulation of a computed trajectory (as `cdpr simulate` does, at a stable step), each
//! returning what the panel shows.

use nalgebra::UnitQuaternion;

use super::{PlanMessage, PlanOutcome, SimMessage, SimOutcome, SimSettings, SIM_SAMPLE_DT};
use crate::core::executable::{run_task, task_verify_options};
use crate::core::sim::{
    simulate, stable_step, Controller, Damping, IntegratorKind, Plan as SimPlan, RunOptions,
    SimModel, SimOptions, SimResult, WinchLimits as SimWinchLimits, DEFAULT_DT,
};
use crate::core::trajectory::{Task, TaskRun, Trajectory};
use crate::core::{PlannedMotion, Robot, TensionMethod, Wrench};
use crate::render::path::{path_margin_scale, path_points, via_points};

pub(super) fn plan_job(task: &Task, robot: &Robot) -> PlanMessage {
    let opts = task_verify_options(task)?;
    let (run, check) = run_task(task, robot, &opts)?;
    match run {
        TaskRun::Timed {
            trajectory,
            report,
            samples,
            summary,
        } => {
            let path = path_points(&samples, robot);
            let margin_scale = path_margin_scale(&path);
            Ok(PlanOutcome::Timed {
                vias: via_points(&trajectory),
                trajectory,
                report,
                samples,
                summary,
                path,
                margin_scale,
                check,
            })
        }
        TaskRun::Untimed(inf) => Ok(PlanOutcome::Untimed(inf.reason)),
    }
}

/// The robots of a simulation: the planned one, and the one that really moves (EA and payload
/// of the settings).
fn sim_robots(planned: &Robot, s: &SimSettings) -> crate::core::Result<(Robot, Robot)> {
    let mut planned = planned.clone();
    if let Some(ea) = s.stiffness {
        if !(ea.is_finite() && (1.0..=1e12).contains(&ea)) {
            return Err(crate::core::Error::Invalid(format!(
                "the cable stiffness EA must be within 1 … 1e12 N, got {ea}"
            )));
        }
        for c in &mut planned.cables {
            c.properties.axial_stiffness = ea;
        }
    }
    let actual = match s.actual_payload {
        Some(m) => planned.with_payload_mass(m)?,
        None => planned.clone(),
    };
    Ok((planned, actual))
}

/// Runs the simulation of `trajectory` (planned for `robot` with `method`) as `cdpr simulate`
/// would, with the task's `winch` limits: RK4 at 0.5 ms, or at a smaller step where the stiffest cable needs one; returns the
/// result and the step used.
pub(super) fn sim_job(
    robot: &Robot,
    trajectory: &Trajectory,
    method: TensionMethod,
    settings: &SimSettings,
    winch: SimWinchLimits,
) -> SimMessage {
    let (planned, actual) = sim_robots(robot, settings)?;
    let controller = settings.controller.controller();
    let options = |dt: f64| SimOptions {
        dt,
        integrator: IntegratorKind::Rk4,
        damping: Damping::Ratio(settings.damping_ratio),
        winch,
        applied: Wrench::zero(),
    };
    let model = SimModel::new(&actual, options(DEFAULT_DT))?;
    let mut plan = SimPlan::new(trajectory, &planned, Wrench::zero(), method);
    let stable = stable_step(&model, &mut plan, 50)?;
    let dt = if DEFAULT_DT <= stable.dt_max {
        DEFAULT_DT
    } else {
        0.8 * stable.dt_max
    };
    if dt < 1e-6 {
        return Err(crate::core::Error::Invalid(format!(
            "the cables are too stiff to simulate here (highest natural frequency {:.0} rad/s); lower EA",
            stable.omega_max
        )));
    }
    let model = if dt == DEFAULT_DT {
        model
    } else {
        SimModel::new(&actual, options(dt))?
    };
    let control_dt = match controller {
        Controller::ComputedTorque(_) => 1e-3_f64.max(dt),
        _ => dt,
    };
    let result = simulate(
        &model,
        &mut plan,
        &controller,
        &RunOptions {
            duration: trajectory.duration(),
            sample_dt: SIM_SAMPLE_DT.max(dt),
            control_dt,
            initial: None,
        },
    )?;
    Ok((result, dt))
}

pub(super) fn sim_outcome(
    result: SimResult,
    plan_generation: u64,
    settings: SimSettings,
    dt: f64,
) -> SimOutcome {
    let times = result.samples.iter().map(|s| s.t).collect();
    let (mut pe, mut oe) = (Vec::new(), Vec::new());
    for s in &result.samples {
        pe.push((s.state.position - s.planned_position).norm());
        let [w, x, y, z] = s.planned_quaternion;
        let planned = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        oe.push(s.state.pose().rotation.angle_to(&planned).to_degrees());
    }
    SimOutcome {
        plan_generation,
        settings,
        dt,
        result,
        times,
        position_errors: pe,
        orientation_errors_deg: oe,
    }
}
