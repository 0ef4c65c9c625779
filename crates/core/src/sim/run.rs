//! One simulation run: the loop over fixed steps, the control instants, the samples, the slack
//! events and the divergence check.
//!
//! Per step `k` (time `t_k = k dt`): at a control instant the controller commands the period
//! ahead (force control at every step instead replays the plan's tensions exactly: the parabola
//! through them at the step's three RK4 times, the step split at the plan's breakpoints, where
//! its acceleration jumps, so that no integration step straddles a jump); the winches pick their
//! speed for the step, following a reference that runs linearly over each control period from the
//! last command to the new one (`winch.rs`); the stages are evaluated at `(t_k, x_k)` (the
//! forces reported for `t_k`, and RK4's first stage); the integrator advances the body. A state
//! that is not finite, a platform origin outside the frame's box or a stage that cannot be
//! evaluated (a cable of zero length) ends the run: what was computed up to there is kept, with
//! the status [`SimStatus::Diverged`], its time and why.

use nalgebra::Vector3;

use super::control::{command, Command, Controller};
use super::forward::{Drive, DriveMode, SimData};
use super::integrator::{step, Divergence, Dynamics};
use super::model::SimModel;
use super::plan::Plan;
use super::state::BodyState;
use super::winch::CommandStats;
use super::winch::Winches;
use crate::error::{Error, Result};

/// How long to run and how often to control and sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// Simulated time, s (rounded to whole steps).
    pub duration: f64,
    /// Time between recorded samples, s (rounded to whole steps, at least one).
    pub sample_dt: f64,
    /// Control period, s (rounded to whole steps, at least one).
    pub control_dt: f64,
    /// The state to start from (default: the plan's state at `t = 0`).
    pub initial: Option<BodyState>,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum SimStatus {
    /// It ran for the whole duration.
    Completed,
    /// It stopped at `t`: the state left the frame, became non-finite, or a stage failed.
    Diverged {
        /// Time of the last good state, s.
        t: f64,
        /// Why, in words.
        reason: String,
    },
}

impl SimStatus {
    /// `completed` or `diverged`.
    pub fn kind(&self) -> &'static str {
        match self {
            SimStatus::Completed => "completed",
            SimStatus::Diverged { .. } => "diverged",
        }
    }
}

/// A cable that went slack.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlackEvent {
    /// When, s.
    pub t: f64,
    /// Which cable, 1-based.
    pub cable: usize,
}

/// One recorded instant.
#[derive(Debug, Clone, PartialEq)]
pub struct SimSample {
    /// Time, s.
    pub t: f64,
    /// The simulated body.
    pub state: BodyState,
    /// The planned pose position, m.
    pub planned_position: Vector3<f64>,
    /// The planned orientation `[w, x, y, z]`.
    pub planned_quaternion: [f64; 4],
    /// Cable lengths, m.
    pub lengths: Vec<f64>,
    /// Unstretched lengths the winches hold, m.
    pub unstretched_lengths: Vec<f64>,
    /// Tensions from the stretch (or the applied ones in force control), N.
    pub tensions: Vec<f64>,
    /// Inverse-dynamics tensions of the plan, N.
    pub planned_tensions: Vec<f64>,
}

/// What a run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct SimResult {
    /// Completed, or where and why it stopped.
    pub status: SimStatus,
    /// Time reached, s.
    pub end_time: f64,
    /// Integration steps taken.
    pub steps: usize,
    /// Recorded samples (every `sample_dt`, and the last state).
    pub samples: Vec<SimSample>,
    /// Every cable that went from taut to slack, and when (a cable slack at the start: t = 0).
    pub slack_events: Vec<SlackEvent>,
    /// Greatest tension of each cable over the run, N.
    pub peak_tensions: Vec<f64>,
    /// When each cable's greatest tension was reached, s (every step counts, not only samples).
    pub peak_times: Vec<f64>,
    /// Least tension of each cable over the run, N (0 once it went slack).
    pub least_tensions: Vec<f64>,
    /// What the winches were told (winch drive): their references' greatest speed, acceleration
    /// and jerk (the references' own, not what the limits let the winches do).
    pub commands: CommandStats,
    /// Greatest distance of the platform origin from the planned one, m.
    pub max_position_error: f64,
    /// Greatest angle between the simulated and the planned orientation, rad.
    pub max_orientation_error: f64,
    /// Position error at the end, m.
    pub final_position_error: f64,
    /// Orientation error at the end, rad.
    pub final_orientation_error: f64,
    /// The first time the plan's tension distribution was not feasible (checked at the control
    /// instants), if ever.
    pub plan_infeasible_at: Option<f64>,
    /// The last good state.
    pub final_state: BodyState,
}

fn steps_of(what: &str, seconds: f64, dt: f64) -> Result<usize> {
    if !(seconds.is_finite() && seconds > 0.0) {
        return Err(Error::Invalid(format!(
            "the {what} must be a positive number of s, got {seconds}"
        )));
    }
    let n = (seconds / dt).round().max(1.0);
    if n > 1e9 {
        return Err(Error::Invalid(format!(
            "the {what} ({seconds} s) is more than 1e9 steps of {dt} s"
        )));
    }
    Ok(n as usize)
}

/// Runs `controller` on `model` following `plan`.
pub fn simulate(
    model: &SimModel,
    plan: &mut Plan,
    controller: &Controller,
    options: &RunOptions,
) -> Result<SimResult> {
    let dt = model.options.dt;
    let n_steps = steps_of("duration", options.duration, dt)?;
    let sample_every = steps_of("sample interval", options.sample_dt, dt)?;
    let control_every = steps_of("control period", options.control_dt, dt)?;
    let n = model.n_cables();
    // A sample holds the state and four per-cable lists (lengths, unstretched lengths, tensions,
    // planned tensions): about 400 bytes and 32 a cable.
    crate::limits::fits_in_memory(
        "simulation samples",
        n_steps / sample_every + 2,
        400 + 32 * n as u64,
        "use a larger --sample-dt or a shorter --duration",
    )?;
    if plan.robot.n_cables() != n {
        return Err(Error::WrongCount {
            what: "cables of the plan".into(),
            expected: n,
            got: plan.robot.n_cables(),
        });
    }
    let ea = model.axial_stiffness.clone();
    let start = plan.at(0.0)?.clone();
    let mut x = options
        .initial
        .unwrap_or_else(|| BodyState::of_motion(&start.state));
    let mode = controller.drive_mode();
    // The winches start at the command for t = 0.
    let initial_values = match mode {
        DriveMode::Winches => super::control::unstretched(&start.lengths, &start.tensions, &ea),
        DriveMode::Tensions => start.tensions.clone(),
    };
    let mut reference = super::control::DampedStretch::new(
        model.options.damping,
        model.mass_share,
        &start.lengths,
        &initial_values,
    );
    let mut data = SimData::new(
        model,
        Drive {
            mode,
            t0: 0.0,
            values: initial_values,
            rates: vec![0.0; n],
            curvatures: vec![0.0; n],
        },
    );
    // Force control at every step replays the plan's tensions exactly: at each RK4 time, with the
    // steps split where the plan's acceleration jumps.
    let exact = mode == DriveMode::Tensions && control_every == 1;
    let breaks: Vec<f64> = if exact {
        plan.motion.breakpoints()
    } else {
        Vec::new()
    };
    let mut next_break = 0;
    let mut winches = Winches::new(&data.drive.values);
    let mut planned_tensions = start.tensions.clone();
    let mut max_tension_rate: f64 = 0.0;
    let mut result = SimResult {
        status: SimStatus::Completed,
        end_time: 0.0,
        steps: 0,
        samples: Vec::with_capacity(n_steps / sample_every + 2),
        slack_events: Vec::new(),
        peak_tensions: vec![0.0; n],
        peak_times: vec![0.0; n],
        least_tensions: vec![f64::INFINITY; n],
        commands: CommandStats::default(),
        max_position_error: 0.0,
        max_orientation_error: 0.0,
        final_position_error: 0.0,
        final_orientation_error: 0.0,
        plan_infeasible_at: None,
        final_state: x,
    };
    let mut taut = vec![true; n];

    for k in 0..=n_steps {
        let t = k as f64 * dt;
        let t1 = (k + 1) as f64 * dt;
        // The plan's breakpoints inside this step (none unless `exact`).
        let gap = 1e-6 * dt;
        while next_break < breaks.len() && breaks[next_break] <= t + gap {
            next_break += 1;
        }
        let inner: Vec<f64> = breaks[next_break..]
            .iter()
            .copied()
            .take_while(|&b| b < t1 - gap)
            .collect();
        if exact {
            let end = inner.first().copied().unwrap_or(t1);
            exact_tensions(&mut data.drive, plan, t, end)?;
        }
        if k < n_steps && k % control_every == 0 {
            let t_end = ((k + control_every).min(n_steps)) as f64 * dt;
            if !plan.at(t)?.feasible && result.plan_infeasible_at.is_none() {
                result.plan_infeasible_at = Some(t);
            }
            let cmd = if exact {
                None
            } else {
                Some(command(
                    controller,
                    plan,
                    &mut reference,
                    &ea,
                    t,
                    t_end,
                    &x,
                )?)
            };
            match cmd {
                None => {}
                Some(Command::Lengths(l0)) => {
                    winches.command(t, t_end, l0);
                    if *controller == Controller::Lengths {
                        let next = &plan.at(t_end)?.tensions;
                        for (a, b) in planned_tensions.iter_mut().zip(next) {
                            max_tension_rate = max_tension_rate.max((b - *a).abs() / (t_end - t));
                            *a = *b;
                        }
                    }
                    if k == 0 {
                        // The body starts in the plan's state, the winches on their reference.
                        winches.start_on_reference(t, dt, &model.options.winch);
                    }
                }
                Some(Command::Tensions(from, to)) => {
                    let h = t_end - t;
                    data.drive.t0 = t;
                    data.drive.rates = from.iter().zip(&to).map(|(a, b)| (b - a) / h).collect();
                    data.drive.values = from;
                }
            }
        }
        if mode == DriveMode::Winches {
            data.drive.t0 = t;
            let speeds =
                winches.step_speeds(&data.drive.values, t, dt, &model.options.winch, k < n_steps);
            data.drive.rates.copy_from_slice(speeds);
            data.start_step();
        }
        let k1 = match data.rate(t, &x) {
            Ok(r) => r,
            Err(reason) => {
                result.status = SimStatus::Diverged {
                    t,
                    reason: reason.to_string(),
                };
                break;
            }
        };
        // The forces at t_k: slack events, peaks, errors, samples.
        for (i, (&tension, (peak, was_taut))) in data
            .tensions
            .iter()
            .zip(result.peak_tensions.iter_mut().zip(taut.iter_mut()))
            .enumerate()
        {
            if tension > *peak {
                *peak = tension;
                result.peak_times[i] = t;
            }
            result.least_tensions[i] = result.least_tensions[i].min(tension);
            let now_taut = tension > 0.0;
            if *was_taut && !now_taut {
                result.slack_events.push(SlackEvent { t, cable: i + 1 });
            }
            *was_taut = now_taut;
        }
        let planned = plan.motion.state_at(t);
        let pose = data.pose;
        let e_p = (pose.position - planned.pose.position).norm();
        let e_r = pose.rotation.angle_to(&planned.pose.rotation);
        result.max_position_error = result.max_position_error.max(e_p);
        result.max_orientation_error = result.max_orientation_error.max(e_r);
        result.final_position_error = e_p;
        result.final_orientation_error = e_r;
        result.final_state = x;
        result.end_time = t;
        if k % sample_every == 0 || k == n_steps {
            result.samples.push(sample(t, &x, &data, plan)?);
        }
        if k == n_steps {
            break;
        }
        let stepped = if inner.is_empty() {
            step(model.options.integrator, &mut data, t, dt, &x, &k1)
        } else {
            split_step(model, &mut data, plan, t, t1, &inner, &x, &k1)?
        };
        let next = match stepped {
            Ok(next) => next,
            Err(reason) => {
                result.status = SimStatus::Diverged {
                    t,
                    reason: reason.to_string(),
                };
                break;
            }
        };
        if let Some(reason) = leaves(model, &next) {
            result.status = SimStatus::Diverged {
                t,
                reason: reason.to_string(),
            };
            break;
        }
        if mode == DriveMode::Winches {
            for (l0, v) in data.drive.values.iter_mut().zip(winches.speeds()) {
                *l0 += v * dt;
            }
        }
        x = next;
        result.steps = k + 1;
    }
    result.commands = CommandStats {
        max_tension_rate,
        ..winches.command_stats()
    };
    if let SimStatus::Diverged { t, .. } = result.status {
        // The last good state is the one the failing step started from: sample it (its forces
        // evaluated again, the failed stages overwrote them) unless it is sampled already or its
        // forces are what failed.
        if result.samples.last().is_some_and(|s| s.t < t) && data.rate(t, &x).is_ok() {
            // (The drive still holds the failing step's values, which start at t.)
            result.samples.push(sample(t, &x, &data, plan)?);
        }
    }
    Ok(result)
}

/// Sets the drive to the parabola through the plan's tensions just after `a`, at `(a + b)/2` and
/// just before `b`: RK4's three times on the step `[a, b]`, with the one-sided limits where `a` or
/// `b` is a breakpoint (a motion's state at a jump, and at its start, is not the one its
/// neighbourhood integrates to).
fn exact_tensions(drive: &mut Drive, plan: &mut Plan, a: f64, b: f64) -> Result<()> {
    let h = b - a;
    let v0 = plan.at(a + 1e-9 * h)?.tensions.clone();
    let mid = plan.at(a + 0.5 * h)?.tensions.clone();
    let end = plan.at(b - 1e-9 * h)?.tensions.clone();
    drive.t0 = a;
    for i in 0..v0.len() {
        let c = 2.0 * (end[i] + v0[i] - 2.0 * mid[i]) / (h * h);
        drive.values[i] = v0[i];
        drive.rates[i] = (4.0 * mid[i] - 3.0 * v0[i] - end[i]) / h;
        drive.curvatures[i] = c;
    }
    Ok(())
}

/// One step from `(t, x)` to `t1` in pieces ending at the `inner` breakpoints, each with the
/// drive [`exact_tensions`] gives it; `k1` is the rate at `(t, x)` for the first piece. A plan that
/// cannot be evaluated is an error; a stage that fails, the integrator's `Err(reason)`.
#[allow(clippy::too_many_arguments)]
fn split_step(
    model: &SimModel,
    data: &mut SimData,
    plan: &mut Plan,
    t: f64,
    t1: f64,
    inner: &[f64],
    x: &BodyState,
    k1: &super::state::BodyRate,
) -> Result<std::result::Result<BodyState, Divergence>> {
    let kind = model.options.integrator;
    let (mut a, mut x, mut k) = (t, *x, *k1);
    for (j, &b) in inner.iter().chain(std::iter::once(&t1)).enumerate() {
        if j > 0 {
            exact_tensions(&mut data.drive, plan, a, b)?;
            k = match data.rate(a, &x) {
                Ok(k) => k,
                Err(reason) => return Ok(Err(reason)),
            };
        }
        x = match step(kind, data, a, b - a, &x, &k) {
            Ok(x) => x,
            Err(reason) => return Ok(Err(reason)),
        };
        a = b;
    }
    Ok(Ok(x))
}

/// The sample at `t` of the state `x` whose forces `data` holds.
fn sample(t: f64, x: &BodyState, data: &SimData, plan: &mut Plan) -> Result<SimSample> {
    let planned = plan.motion.state_at(t);
    Ok(SimSample {
        t,
        state: *x,
        planned_position: planned.pose.position,
        planned_quaternion: planned.pose.quaternion_wxyz(),
        lengths: data.cables.lengths.clone(),
        unstretched_lengths: data.unstretched.clone(),
        tensions: data.tensions.clone(),
        planned_tensions: plan.at(t)?.tensions.clone(),
    })
}

/// Why a state cannot be kept, if it cannot.
fn leaves(model: &SimModel, x: &BodyState) -> Option<Divergence> {
    if !x.is_finite() {
        return Some(Divergence::NonFinite);
    }
    let (lo, hi) = model.bounds;
    let p = x.position;
    if (0..3).any(|k| p[k] < lo[k] || p[k] > hi[k]) {
        return Some(Divergence::LeftFrame([p.x, p.y, p.z]));
    }
    None
}

impl SimResult {
    /// Whether sample `k` has every cable slack while the samples before and after it have
    /// every cable taut ([`momentary_slack`]).
    pub fn momentary_slack(&self, k: usize) -> bool {
        momentary_slack(|j| self.samples.get(j).map(|s| &s.tensions[..]), k)
    }
}

/// Whether sample `k` (its tensions from `tensions`) has every cable slack while the samples
/// before and after it have every cable taut: a momentary event, not a lasting state.
pub fn momentary_slack<'a>(tensions: impl Fn(usize) -> Option<&'a [f64]>, k: usize) -> bool {
    let all = |j: usize, f: fn(f64) -> bool| tensions(j).is_some_and(|t| t.iter().all(|x| f(*x)));
    k > 0 && all(k, |t| t <= 0.0) && all(k - 1, |t| t > 0.0) && all(k + 1, |t| t > 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Verdict;

    /// Issue #25 item 1: every cable slack at one sample between taut ones is a moment, said so;
    /// a slack run, or a sample with some cable taut, is not.
    #[test]
    fn one_slack_sample_between_taut_ones_is_momentary() {
        let rows: Vec<Vec<f64>> = vec![
            vec![405.0, 378.0],
            vec![0.0, 0.0],
            vec![237.0, 221.0],
            vec![0.0, 0.0],
            vec![0.0, 0.0],
            vec![10.0, 0.0],
        ];
        let at = |j: usize| rows.get(j).map(|r| &r[..]);
        assert!(momentary_slack(at, 1));
        assert!(!momentary_slack(at, 0));
        assert!(!momentary_slack(at, 3));
        assert!(!momentary_slack(at, 4));
        assert!(!momentary_slack(at, 5));
        let v = Verdict::SimulatedOutsideLimits {
            cables: vec![1, 2],
            momentary: true,
        };
        assert!(
            v.text().contains("slack at this sample only"),
            "{}",
            v.text()
        );
    }
}
