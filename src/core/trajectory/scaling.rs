//! Time scalings `s(t)`, rest to rest, from `s = 0` to `s = 1`.
//!
//! - quintic: `s = 10τ³ − 15τ⁴ + 6τ⁵`, `τ = t/T`: zero speed and acceleration at both ends; peak
//!   speed `15/8 · 1/T` at `τ = ½`, peak acceleration `10/√3 · 1/T²`.
//! - trapezoid: constant acceleration `A`, cruise at `V`, constant deceleration `A` (a triangle
//!   when `V` is not reached: `A t² = 1` at the peak).
//! - s-curve (double S, jerk-limited as in NC interpolation): seven phases of constant jerk
//!   `±J` or zero; the acceleration ramps to `A` (or less when `V` or the distance is reached
//!   first), the speed to `V` (or less).
//! - time-optimal: one phase of constant `s̈` per grid interval (see `time_optimal.rs`).
//!
//! All but the quintic are stored the same way: a list of [`Phase`]s of constant jerk, each with
//! its start state, evaluated in closed form.

/// A stretch of constant jerk: starts at `t0` in the state `(s0, v0, a0)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phase {
    /// Start time within the segment, s.
    pub t0: f64,
    /// `s` at the start.
    pub s0: f64,
    /// `ṡ` at the start, 1/s.
    pub v0: f64,
    /// `s̈` at the start, 1/s².
    pub a0: f64,
    /// `s⃛` during the phase, 1/s³.
    pub jerk: f64,
}

/// How `s` runs from 0 to 1 over one segment.
#[derive(Debug, Clone, PartialEq)]
pub enum TimeScaling {
    /// Fifth-order polynomial over `duration` s.
    Quintic {
        /// Segment duration, s.
        duration: f64,
    },
    /// Piecewise constant jerk.
    Phases {
        /// The phases in time order (the first at `t0 = 0`).
        phases: Vec<Phase>,
        /// Segment duration, s.
        duration: f64,
    },
}

/// `(s, ṡ, s̈)` at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScalingState {
    /// Path parameter.
    pub s: f64,
    /// `ṡ`, 1/s.
    pub ds: f64,
    /// `s̈`, 1/s².
    pub dds: f64,
}

impl TimeScaling {
    /// The segment's duration, s.
    pub fn duration(&self) -> f64 {
        match self {
            TimeScaling::Quintic { duration } | TimeScaling::Phases { duration, .. } => *duration,
        }
    }

    /// `(s, ṡ, s̈)` at time `t` (clamped to `[0, duration]`; at rest outside).
    pub fn at(&self, t: f64) -> ScalingState {
        let total = self.duration();
        if !(t > 0.0) {
            return ScalingState {
                s: 0.0,
                ds: 0.0,
                dds: 0.0,
            };
        }
        if t >= total {
            return ScalingState {
                s: 1.0,
                ds: 0.0,
                dds: 0.0,
            };
        }
        match self {
            TimeScaling::Quintic { duration } => {
                let x = t / duration;
                let (x2, x3) = (x * x, x * x * x);
                ScalingState {
                    s: x3 * (10.0 - 15.0 * x + 6.0 * x2),
                    ds: 30.0 * x2 * (1.0 - x) * (1.0 - x) / duration,
                    dds: 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (duration * duration),
                }
            }
            TimeScaling::Phases { phases, .. } => {
                // The last phase starting at or before t.
                let k = phases.partition_point(|p| p.t0 <= t).saturating_sub(1);
                let p = &phases[k];
                let h = t - p.t0;
                ScalingState {
                    s: (p.s0 + h * (p.v0 + h * (p.a0 / 2.0 + h * p.jerk / 6.0))).clamp(0.0, 1.0),
                    ds: (p.v0 + h * (p.a0 + h * p.jerk / 2.0)).max(0.0),
                    dds: p.a0 + h * p.jerk,
                }
            }
        }
    }

    /// The quintic over `duration` s.
    pub fn quintic(duration: f64) -> Self {
        TimeScaling::Quintic { duration }
    }

    /// Trapezoidal speed: acceleration `a`, top speed `v` (both in s-units, > 0).
    pub fn trapezoid(v: f64, a: f64) -> Self {
        // Reaching v takes v/a and covers v²/a of s for acceleration and deceleration together.
        let (ta, tc) = if v * v / a >= 1.0 {
            (1.0 / a.sqrt(), 0.0)
        } else {
            (v / a, 1.0 / v - v / a)
        };
        from_jerk_phases(&[(ta, 0.0, a), (tc, 0.0, 0.0), (ta, 0.0, -a)])
    }

    /// Double-S (jerk-limited) profile: top speed `v`, acceleration `a`, jerk `j` (s-units, > 0).
    pub fn s_curve(v: f64, a: f64, j: f64) -> Self {
        // Acceleration phase: jerk time tj, total ta; peak speed vp = a_peak (ta − tj).
        let (mut tj, mut ta) = if v * j >= a * a {
            (a / j, a / j + v / a)
        } else {
            ((v / j).sqrt(), 2.0 * (v / j).sqrt())
        };
        let mut tv = 1.0 / v - ta;
        if tv < 0.0 {
            // No cruise: the distance is covered before v is reached.
            tv = 0.0;
            tj = a / j;
            ta = 0.5 * (tj + (tj * tj + 4.0 / a).sqrt());
            if ta < 2.0 * tj {
                // Not even a: pure jerk phases, 1 = 2 j tj³.
                tj = (0.5 / j).cbrt();
                ta = 2.0 * tj;
            }
        }
        let ap = j * tj;
        let tc = ta - 2.0 * tj;
        from_jerk_phases(&[
            (tj, j, 0.0),
            (tc, 0.0, ap),
            (tj, -j, ap),
            (tv, 0.0, 0.0),
            (tj, -j, 0.0),
            (tc, 0.0, -ap),
            (tj, j, -ap),
        ])
    }

    /// Peak `ṡ` over the segment (1/s): exact for the quintic and the phases.
    pub fn peak_speed(&self) -> f64 {
        match self {
            TimeScaling::Quintic { duration } => 15.0 / (8.0 * duration),
            TimeScaling::Phases { phases, duration } => {
                let mut best = 0.0f64;
                for (k, p) in phases.iter().enumerate() {
                    let end = phases.get(k + 1).map_or(*duration, |q| q.t0);
                    let h = end - p.t0;
                    best = best.max(p.v0).max(p.v0 + h * (p.a0 + h * p.jerk / 2.0));
                    // An interior maximum where s̈ = a0 + jerk·h crosses zero.
                    if p.jerk != 0.0 {
                        let hz = -p.a0 / p.jerk;
                        if hz > 0.0 && hz < h {
                            best = best.max(p.v0 + hz * (p.a0 + hz * p.jerk / 2.0));
                        }
                    }
                }
                best
            }
        }
    }
}

/// Builds phases from `(duration, jerk, start acceleration)` triples, integrating the state from
/// rest at `s = 0`. Phases of zero duration are dropped.
fn from_jerk_phases(parts: &[(f64, f64, f64)]) -> TimeScaling {
    let mut phases = Vec::with_capacity(parts.len());
    let (mut t, mut s, mut v) = (0.0, 0.0, 0.0);
    for &(dur, jerk, a0) in parts {
        if !(dur > 0.0) {
            continue;
        }
        phases.push(Phase {
            t0: t,
            s0: s,
            v0: v,
            a0,
            jerk,
        });
        s += dur * (v + dur * (a0 / 2.0 + dur * jerk / 6.0));
        v += dur * (a0 + dur * jerk / 2.0);
        t += dur;
    }
    TimeScaling::Phases {
        phases,
        duration: t,
    }
}
