//! The tension colour map: a perceptual gradient (`colorous::TURBO`) over a range of tensions.
//!
//! A [`ColorMap`] maps a tension in N to a colour by normalising it into `[0, 1]` over its range
//! (values outside are clamped to the ends). The renderer colours cables with it and the overlay
//! draws its colour bar from the very same function, so the legend always shows the mapping used.
//! [`ColorMap::default_range`] picks the range from 0 N (or a negative least limit) to the largest
//! cable limit, falling back to the current tensions where it is unbounded (seed8's `[0, inf)`),
//! rounded outwards to a readable number. Starting at 0 rather than at a positive minimum keeps a
//! cable held at its pretension (IPAnema 2's 40 N, CoGiRo's 100 N) in a colour of its own instead
//! of the gradient's first, nearly black one, which would read as slack.
//! Workspace points are coloured by capacity margin with [`crate::palette::margin_color`].

/// A colour as sRGB bytes plus alpha.
pub type Rgba8 = [u8; 4];

/// Tension range and gradient used to colour cables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColorMap {
    /// Tension drawn with the first colour of the gradient, N.
    pub min: f32,
    /// Tension drawn with the last colour of the gradient, N (`> min`).
    pub max: f32,
}

impl ColorMap {
    /// A map over `[min, max]` N; `None` unless both are finite and `max > min`.
    pub fn new(min: f32, max: f32) -> Option<Self> {
        (min.is_finite() && max.is_finite() && max > min).then_some(Self { min, max })
    }

    /// The default range: from 0 (or the least limit, when negative) to the largest finite
    /// limit of the cables, else to the current tensions rounded outwards to a "nice" number;
    /// never empty.
    pub fn default_range(limits: &[(f64, f64)], tensions: &[f64]) -> Self {
        let finite_t: Vec<f64> = tensions.iter().copied().filter(|t| t.is_finite()).collect();
        let t_lo = finite_t.iter().copied().fold(f64::INFINITY, f64::min);
        let t_hi = finite_t.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let lim_lo = limits.iter().map(|l| l.0).fold(f64::INFINITY, f64::min);
        let lim_hi = limits.iter().map(|l| l.1).fold(f64::NEG_INFINITY, f64::max);
        let lo = if lim_lo.is_finite() {
            lim_lo.min(0.0)
        } else if t_lo.is_finite() {
            nice_floor(t_lo)
        } else {
            0.0
        };
        let hi = if lim_hi.is_finite() {
            lim_hi
        } else if t_hi.is_finite() {
            nice_ceil(t_hi * 1.05)
        } else {
            lo + 1.0
        };
        let hi = if hi > lo {
            hi
        } else {
            lo + nice_ceil(lo.abs().max(1.0))
        };
        Self {
            min: lo as f32,
            max: hi as f32,
        }
    }

    /// Where `tension` falls in the range, clamped to `[0, 1]` (NaN maps to 0).
    pub fn normalized(&self, tension: f32) -> f32 {
        let t = (tension - self.min) / (self.max - self.min);
        if t.is_nan() {
            0.0
        } else {
            t.clamp(0.0, 1.0)
        }
    }

    /// The colour of the normalised value `t ∈ [0, 1]`.
    pub fn color_at(t: f32) -> Rgba8 {
        let c = colorous::TURBO.eval_continuous(f64::from(t.clamp(0.0, 1.0)));
        [c.r, c.g, c.b, 255]
    }

    /// The colour of `tension` (N).
    pub fn color(&self, tension: f32) -> Rgba8 {
        Self::color_at(self.normalized(tension))
    }

    /// Tick values for the colour bar, ascending, N: the multiples of a round step (1, 2, 2.5 or
    /// 5 × 10^k, about `n` ticks over the range) within `min` … `max`, and both ends of the range
    /// (an end closer than half a step to a round tick takes its place, so labels never crowd).
    pub fn ticks(&self, n: usize) -> Vec<f32> {
        let (lo, hi) = (f64::from(self.min), f64::from(self.max));
        let step = nice_ceil((hi - lo) / n.max(2).saturating_sub(1) as f64);
        if !(step > 0.0 && lo.is_finite() && hi.is_finite()) {
            return vec![self.min, self.max];
        }
        let eps = 1e-9 * step;
        let first = (lo / step - 1e-9).ceil();
        let mut out: Vec<f64> = (0..)
            .map(|k| (first + f64::from(k)) * step + 0.0)
            .take_while(|t| *t <= hi + eps)
            .take(1000)
            .collect();
        // The ends: added, or in place of a round tick closer than half a step.
        match out.first_mut() {
            Some(t) if *t - lo < 0.5 * step - eps => *t = lo,
            _ => out.insert(0, lo),
        }
        match out.last_mut() {
            Some(t) if hi - *t < 0.5 * step - eps => *t = hi,
            _ => out.push(hi),
        }
        out.dedup();
        out.into_iter().map(|t| t as f32).collect()
    }
}

/// The smallest of 1, 2, 2.5, 5 × 10^k that is ≥ `x` (for `x > 0`; 0 otherwise).
pub fn nice_ceil(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 0.0;
    }
    let p = 10f64.powf(x.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|v| *v >= x * (1.0 - 1e-12))
        .unwrap_or(10.0 * p)
}

/// `x` rounded down to one significant digit's step (0 for `x ≥ 0` small ranges stays 0).
fn nice_floor(x: f64) -> f64 {
    if x >= 0.0 {
        let p = 10f64.powf(x.max(1e-9).log10().floor());
        (x / p).floor() * p
    } else {
        -nice_ceil(-x)
    }
}

/// sRGB byte → linear value in `[0, 1]`.
pub fn srgb_to_linear(c: u8) -> f32 {
    let c = f32::from(c) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// An sRGB colour as linear RGBA floats (alpha kept linear).
pub fn linear_rgba(c: Rgba8) -> [f32; 4] {
    [
        srgb_to_linear(c[0]),
        srgb_to_linear(c[1]),
        srgb_to_linear(c[2]),
        f32::from(c[3]) / 255.0,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_numbers_and_the_ends_of_the_range() {
        let ticks = |lo: f32, hi: f32| ColorMap { min: lo, max: hi }.ticks(5);
        assert_eq!(ticks(0.0, 1000.0), [0.0, 250.0, 500.0, 750.0, 1000.0]);
        assert_eq!(ticks(0.0, 500.0), [0.0, 200.0, 400.0, 500.0]);
        // The 10 / 758 / 1505 / 2252: now round, with the range's ends.
        assert_eq!(ticks(10.0, 3000.0), [10.0, 1000.0, 2000.0, 3000.0]);
        assert_eq!(ticks(50.0, 3000.0), [50.0, 1000.0, 2000.0, 3000.0]);
        assert_eq!(ticks(0.0, 100.0), [0.0, 25.0, 50.0, 75.0, 100.0]);
        assert_eq!(ticks(-0.5, 0.5), [-0.5, -0.25, 0.0, 0.25, 0.5]);
        for (lo, hi) in [(0.0, 419.143), (3.3, 7.9), (100.0, 101.0), (0.0, 1e6)] {
            let t = ticks(lo, hi);
            assert!(t.windows(2).all(|w| w[0] < w[1]), "{t:?}");
            assert!(t.len() >= 2 && t.len() <= 8, "{t:?}");
            assert_eq!((t[0], t[t.len() - 1]), (lo, hi), "{t:?}");
        }
        assert_eq!(ticks(0.0, 419.143), [0.0, 200.0, 419.143]);
        assert_eq!(ticks(5.0, 5.0), [5.0, 5.0]);
    }

    #[test]
    fn default_range_uses_limits_then_tensions() {
        let m = ColorMap::default_range(&[(0.0, 200.0); 8], &[10.0, 50.0]);
        assert_eq!((m.min, m.max), (0.0, 200.0));
        let m = ColorMap::default_range(&[(0.0, f64::INFINITY); 8], &[310.0, 330.0]);
        assert_eq!(m.min, 0.0);
        assert_eq!(m.max, 500.0);
        let m = ColorMap::default_range(&[(5.0, 5.0)], &[5.0]);
        assert!(m.max > m.min);
        // A positive minimum (a pretension) is a colour above the gradient's first.
        let m = ColorMap::default_range(&[(40.0, 200.0); 8], &[40.0, 120.0]);
        assert_eq!((m.min, m.max), (0.0, 200.0));
        assert_ne!(m.color(40.0), ColorMap::color_at(0.0));
    }

    #[test]
    fn colours_are_ordered_and_clamped() {
        let m = ColorMap::new(0.0, 100.0).expect("range");
        assert_eq!(m.color(-5.0), m.color(0.0));
        assert_eq!(m.color(500.0), m.color(100.0));
        assert_ne!(m.color(0.0), m.color(100.0));
        assert_eq!(m.normalized(f32::NAN), 0.0);
        assert!(ColorMap::new(1.0, 1.0).is_none());
    }
}
