//! What the panel's numbers refer to, said in words: which instant of which series (the pose
//! being edited, a planned sample, a simulated sample) the Tensions table, its bars and the 3D
//! view show, and whose tension limits their margins use.
//!
//! Both come from the same place as the numbers: the series from the motion view's display key
//! (the timeline's source and sample), the limits from the assessment's robot (the plan's robot,
//! with the task's limits, while the timeline is shown; the panel's otherwise). Nothing here
//! edits state.

use crate::core::Robot;
use crate::render::ColorMap;

use super::motion::Source;
use super::state::ViewerState;

/// The series and instant the panel shows, when it is not the pose being edited: e.g.
/// `planned sample 1 of 3527 at t = 0.0000 s` or `simulated sample 12 of 706 at t = 0.0550 s
/// (simulated tensions)`.
pub fn series_line(s: &ViewerState) -> Option<String> {
    let (_, source, k) = s.motion.display_key()?;
    match source {
        Source::Simulation => {
            let sim = s.motion.played_simulation()?;
            let n = sim.times.len();
            let t = sim.times.get(k).copied()?;
            Some(format!(
                "simulated sample {} of {n} at t = {t:.4} s (simulated tensions)",
                k + 1
            ))
        }
        Source::Plan => {
            let samples = s.motion.samples()?;
            let n = samples.times.len();
            let t = samples.times.get(k).copied()?;
            Some(format!("planned sample {} of {n} at t = {t:.4} s", k + 1))
        }
    }
}

/// The tension limits the margins use, and whose they are: the task's while the timeline is
/// shown, the robot file's (or the cables' own) otherwise.
pub fn limits_line(s: &ViewerState) -> String {
    let task = &s.motion.task;
    let whose = match (s.motion.showing(), s.inputs.limits.override_model) {
        (true, _) if task.tension_min.is_some() || task.tension_max.is_some() => {
            "the task's limits (Motion)"
        }
        (true, _) => "the plan's limits (the panel's when it was computed)",
        (false, true) => "the panel's limits",
        (false, false) => "the robot file's limits",
    };
    format!("{whose}: {}", limits_span(&s.assessment.robot))
}

/// `min A, max B` over the robot's cables (`A … B` where they differ; ∞ for no upper limit).
pub fn limits_span(robot: &Robot) -> String {
    let span = |f: fn(&crate::core::Cable) -> f64| {
        let lo = robot.cables.iter().map(f).fold(f64::INFINITY, f64::min);
        let hi = robot.cables.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
        let one = |v: f64| {
            if v.is_finite() {
                format!("{} N", super::fields::fmt_value(v))
            } else {
                "∞".to_owned()
            }
        };
        if lo == hi {
            one(lo)
        } else {
            format!("{} … {}", one(lo), one(hi))
        }
    };
    format!(
        "min {}, max {}",
        span(|c| c.limits.min),
        span(|c| c.limits.max)
    )
}

/// The colour map of the Tensions bar chart: the 3D view's own (held still during a drag), so a
/// bar and its cable always have one colour; the default range before a scene exists.
pub fn bar_colors(s: &ViewerState, limits: &[(f64, f64)], tensions: &[f64]) -> ColorMap {
    s.scene.as_ref().map_or_else(
        || ColorMap::default_range(limits, tensions),
        |scene| scene.color_map,
    )
}
