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
//! - smoothed: any of the phase scalings filtered by two moving averages of widths `w1`, `w2`
//!   (`Smoothed`): for the winches of elastic cables (`core::executable`).
//!
//! All but the quintic and the smoothed are stored the same way: a list of [`Phase`]s of constant
//! jerk, each with its start state, evaluated in closed form.
//!
//! **Smoothing.** A moving average of width `w` turns `s̈` with jumps into a continuous `s̈` whose
//! jerk is the jump over `w`; a second one makes `s̈` continuously differentiable, with the fourth
//! derivative bounded (jump / (w1 w2)). That is what a winch of an elastic cable needs: the
//! tensions follow `s̈` and `ṡ²`, the stretch `l τ / EA` follows the tensions, so the winch's
//! acceleration `L̈0` follows `s⁗`. The filtered `s` stays monotone, runs from rest at 0 to rest at
//! 1 (the path is unchanged, only its timing), and lasts `T + w1 + w2`. In closed form, with
//! `F = ∫s`, `G = ∫F` of the unfiltered scaling (rest at 0 before it, at 1 after it):
//! `s_f(t) = Δ²G / (w1 w2)`, `ṡ_f = Δ²F / (w1 w2)`, `s̈_f = Δ²s / (w1 w2)`, with
//! `Δ²g = g(t) − g(t − w1) − g(t − w2) + g(t − w1 − w2)`.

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
    /// A phase scaling filtered by two moving averages.
    Smoothed(Box<Smoothed>),
}

/// A phase scaling filtered by two moving averages (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Smoothed {
    phases: Vec<Phase>,
    base_duration: f64,
    /// `∫s` and `∫∫s` at each phase's start, and at the end.
    f0: Vec<f64>,
    g0: Vec<f64>,
    f_end: f64,
    g_end: f64,
    widths: [f64; 2],
}

/// `(G, F, s, ṡ)` of a base scaling at one time.
struct Antiderivatives {
    g: f64,
    f: f64,
    s: f64,
    ds: f64,
}

impl Smoothed {
    /// `phases` (lasting `duration`) filtered by moving averages of `widths` (s, > 0).
    pub fn new(phases: &[Phase], duration: f64, widths: [f64; 2]) -> Self {
        let mut f0 = Vec::with_capacity(phases.len());
        let mut g0 = Vec::with_capacity(phases.len());
        let (mut f, mut g) = (0.0, 0.0);
        for (k, p) in phases.iter().enumerate() {
            f0.push(f);
            g0.push(g);
            let end = phases.get(k + 1).map_or(duration, |q| q.t0);
            let a = Self::within(p, f, g, end - p.t0);
            f = a.f;
            g = a.g;
        }
        Self {
            phases: phases.to_vec(),
            base_duration: duration,
            f0,
            g0,
            f_end: f,
            g_end: g,
            widths,
        }
    }

    /// The widths of the two moving averages, s.
    pub fn widths(&self) -> [f64; 2] {
        self.widths
    }

    /// The duration before smoothing, s.
    pub fn base_duration(&self) -> f64 {
        self.base_duration
    }

    /// The duration, s: the base's and both widths.
    pub fn duration(&self) -> f64 {
        self.base_duration + self.widths[0] + self.widths[1]
    }

    fn within(p: &Phase, f0: f64, g0: f64, h: f64) -> Antiderivatives {
        let (s0, v0, a0, j) = (p.s0, p.v0, p.a0, p.jerk);
        Antiderivatives {
            s: s0 + h * (v0 + h * (a0 / 2.0 + h * j / 6.0)),
            ds: v0 + h * (a0 + h * j / 2.0),
            f: f0 + h * (s0 + h * (v0 / 2.0 + h * (a0 / 6.0 + h * j / 24.0))),
            g: g0 + h * (f0 + h * (s0 / 2.0 + h * (v0 / 6.0 + h * (a0 / 24.0 + h * j / 120.0)))),
        }
    }

    /// The base scaling and its antiderivatives at `t` (rest at 0 before, at 1 after).
    fn base(&self, t: f64) -> Antiderivatives {
        if !(t > 0.0) {
            return Antiderivatives {
                g: 0.0,
                f: 0.0,
                s: 0.0,
                ds: 0.0,
            };
        }
        if t >= self.base_duration {
            let h = t - self.base_duration;
            return Antiderivatives {
                g: self.g_end + h * (self.f_end + h / 2.0),
                f: self.f_end + h,
                s: 1.0,
                ds: 0.0,
            };
        }
        let k = self.phases.partition_point(|p| p.t0 <= t).saturating_sub(1);
        let p = &self.phases[k];
        Self::within(p, self.f0[k], self.g0[k], t - p.t0)
    }

    /// `(s, ṡ, s̈)` and the jerk `s⃛` at `t` within `(0, duration)`.
    pub fn state_and_jerk(&self, t: f64) -> (ScalingState, f64) {
        let [w1, w2] = self.widths;
        let c = 1.0 / (w1 * w2);
        let (mut s, mut ds, mut dds, mut jerk) = (0.0, 0.0, 0.0, 0.0);
        for (shift, sign) in [(0.0, 1.0), (w1, -1.0), (w2, -1.0), (w1 + w2, 1.0)] {
            let b = self.base(t - shift);
            s += sign * b.g;
            ds += sign * b.f;
            dds += sign * b.s;
            jerk += sign * b.ds;
        }
        (
            ScalingState {
                s: (c * s).clamp(0.0, 1.0),
                ds: (c * ds).max(0.0),
                dds: c * dds,
            },
            c * jerk,
        )
    }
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
            TimeScaling::Smoothed(sm) => sm.duration(),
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
            TimeScaling::Smoothed(sm) => sm.state_and_jerk(t).0,
        }
    }

    /// This scaling filtered by moving averages of `widths` (s, each > 0); `None` for the
    /// quintic (already smooth) or a smoothed one.
    pub fn smoothed(&self, widths: [f64; 2]) -> Option<Self> {
        match self {
            TimeScaling::Phases { phases, duration } => Some(TimeScaling::Smoothed(Box::new(
                Smoothed::new(phases, *duration, widths),
            ))),
            _ => None,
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
            // A moving average never exceeds what it averages.
            TimeScaling::Smoothed(sm) => TimeScaling::Phases {
                phases: sm.phases.clone(),
                duration: sm.base_duration,
            }
            .peak_speed(),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The smoothed scaling is the double moving average of its base (against a midpoint sum of
    /// the two averages), its speed, acceleration and jerk the derivatives of `s` (central
    /// differences), monotone, from rest at 0 to rest at 1 in `T + w1 + w2`.
    #[test]
    fn smoothing_is_the_double_moving_average_and_its_derivatives() {
        for base in [
            TimeScaling::trapezoid(1.2, 3.0),
            TimeScaling::s_curve(0.9, 2.0, 30.0),
        ] {
            let widths = [0.1, 0.07];
            let sm = base.smoothed(widths).expect("a phase scaling");
            let TimeScaling::Smoothed(inner) = &sm else {
                panic!("smoothed")
            };
            let d = sm.duration();
            assert!((d - base.duration() - 0.17).abs() < 1e-15);
            let n = 400;
            let mut previous = 0.0;
            for k in 0..=200 {
                let t = d * k as f64 / 200.0;
                let st = sm.at(t);
                // (1 / w1 w2) ∫∫ s(t − a − b) da db by midpoints.
                let mut avg = 0.0;
                for i in 0..n {
                    for j in 0..n {
                        let a = widths[0] * (i as f64 + 0.5) / n as f64;
                        let b = widths[1] * (j as f64 + 0.5) / n as f64;
                        avg += base.at(t - a - b).s;
                    }
                }
                avg /= (n * n) as f64;
                assert!((st.s - avg).abs() < 2e-6, "t = {t}: {} vs {avg}", st.s);
                assert!(st.s >= previous);
                previous = st.s;
                if t > 1e-3 && t < d - 1e-3 {
                    let h = 1e-5;
                    let (a, b) = (sm.at(t - h), sm.at(t + h));
                    assert!((st.ds - (b.s - a.s) / (2.0 * h)).abs() < 1e-7, "t = {t}");
                    assert!((st.dds - (b.ds - a.ds) / (2.0 * h)).abs() < 1e-5, "t = {t}");
                    let (_, jerk) = inner.state_and_jerk(t);
                    assert!((jerk - (b.dds - a.dds) / (2.0 * h)).abs() < 1e-3, "t = {t}");
                }
            }
            let (start, end) = (sm.at(0.0), sm.at(d));
            assert_eq!((start.s, start.ds, start.dds), (0.0, 0.0, 0.0));
            assert_eq!((end.s, end.ds, end.dds), (1.0, 0.0, 0.0));
            // Just inside both ends the state is that rest to rounding.
            let near = sm.at(d - 1e-9);
            assert!((near.s - 1.0).abs() < 1e-12 && near.ds < 1e-6);
            assert!(sm.smoothed(widths).is_none());
        }
    }
}
