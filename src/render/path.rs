//! The motion layers of a scene: the path of a trajectory, the planned platform as a ghost, and
//! slack cables.
//!
//! A [`PathLayer`] is the platform origin's path as plain points, each with the least capacity
//! margin of its sample's tensions and whether the sample is feasible; [`path_points`] makes them
//! from a sampled trajectory, evenly thinned to at most [`MAX_PATH_POINTS`]. [`path_rods`] turns
//! them into rods (no heads) coloured by margin on viridis, the colours of the workspace points
//! ([`crate::palette::margin_color`]), from 0 N to the layer's `margin_scale`; a stretch whose
//! either end is infeasible is drawn red and twice as thick; [`via_markers`] puts a white sphere
//! at each via. [`slack_curve`] draws a slack cable
//! as a parabola hanging below its chord, as long as the unstretched cable
//! (`L ≈ c + 8 d² / (3 c)` for a sag `d` over a chord `c`). Plain data in, f32 rods out; nothing
//! here knows the UI or a GPU.

use glam::Vec3;

use crate::core::trajectory::Samples;
use crate::core::Robot;
use crate::palette::margin_color;

use super::colormap::Rgba8;
use super::primitives::{SceneArrow, SceneSphere};

/// Most points of a drawn path (more samples are thinned evenly; the last is always kept).
pub const MAX_PATH_POINTS: usize = 400;
/// Colour of an infeasible stretch of the path.
pub const PATH_INFEASIBLE: Rgba8 = [235, 40, 40, 255];

/// One point of a path: where the platform origin is, its least margin, and whether it is
/// feasible.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// Platform origin, world, m.
    pub position: [f64; 3],
    /// Least capacity margin of the sample's tensions to their limits, N (negative: outside).
    pub margin: f64,
    /// The sample is feasible (tensions within the limits, winch limits kept, inside the frame).
    pub feasible: bool,
}

/// A path drawn as rods coloured by margin, with a marker at every via.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathLayer<'a> {
    /// The points, in time order.
    pub points: &'a [PathPoint],
    /// The vias (platform origins, world, m), drawn as white spheres.
    pub vias: &'a [[f64; 3]],
    /// The margin drawn brightest, N.
    pub margin_scale: f64,
}

/// The points of a sampled trajectory for `robot` (its limits give the margins), at most
/// [`MAX_PATH_POINTS`] of them, evenly thinned; an infeasible sample in a thinned stretch marks
/// the point that stands for it, so no infeasible stretch disappears.
pub fn path_points(samples: &Samples, robot: &Robot) -> Vec<PathPoint> {
    let n = samples.len();
    if n == 0 {
        return Vec::new();
    }
    let stride = n.div_ceil(MAX_PATH_POINTS).max(1);
    let margin = |k: usize| {
        samples
            .tensions_at(k)
            .iter()
            .zip(&robot.cables)
            .map(|(t, c)| c.limits.margin(*t))
            .fold(f64::INFINITY, f64::min)
    };
    let mut out = Vec::with_capacity(n / stride + 2);
    let mut k = 0;
    while k < n {
        let end = (k + stride).min(n);
        let p = samples.states[k].pose.position;
        out.push(PathPoint {
            position: [p.x, p.y, p.z],
            margin: (k..end).map(margin).fold(f64::INFINITY, f64::min),
            feasible: samples.status[k..end].iter().all(|s| s.is_feasible()),
        });
        k = end;
    }
    if stride > 1 {
        let p = samples.states[n - 1].pose.position;
        out.push(PathPoint {
            position: [p.x, p.y, p.z],
            margin: margin(n - 1),
            feasible: samples.status[n - 1].is_feasible(),
        });
    }
    out
}

/// Colour of the via markers.
pub const VIA_MARKER: Rgba8 = [250, 250, 250, 255];

/// The vias of a trajectory's path: where the platform origin rests.
pub fn via_points(trajectory: &crate::core::trajectory::Trajectory) -> Vec<[f64; 3]> {
    trajectory
        .path()
        .poses()
        .iter()
        .map(|p| [p.position.x, p.position.y, p.position.z])
        .collect()
}

/// A margin scale for a path: its largest finite margin rounded up to 1, 2 or 5 × 10^k N (at
/// least 1 N).
pub fn path_margin_scale(points: &[PathPoint]) -> f64 {
    let top = points
        .iter()
        .map(|p| p.margin)
        .filter(|m| m.is_finite())
        .fold(1.0, f64::max);
    let p = 10f64.powf(top.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|v| *v >= top)
        .unwrap_or(10.0 * p)
}

fn v3(p: &[f64; 3]) -> Vec3 {
    Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32)
}

/// The rods of `layer`, `radius` thick (infeasible stretches twice as thick, red); points that are
/// not finite are left out.
pub fn path_rods(layer: &PathLayer<'_>, radius: f32, out: &mut Vec<SceneArrow>) {
    for w in layer.points.windows(2) {
        let (a, b) = (v3(&w[0].position), v3(&w[1].position));
        if !(a.is_finite() && b.is_finite()) || a.distance(b) < 1e-6 {
            continue;
        }
        let feasible = w[0].feasible && w[1].feasible;
        let (color, r) = if feasible {
            let m = w[0].margin.min(w[1].margin);
            (margin_color(m, layer.margin_scale), radius)
        } else {
            (PATH_INFEASIBLE, 2.0 * radius)
        };
        out.push(SceneArrow {
            start: a,
            end: b,
            radius: r,
            color,
            head: false,
            head_length: None,
            on_top: false,
        });
    }
}

/// A white sphere of `radius` at each via of `layer` (those that are finite).
pub fn via_markers(layer: &PathLayer<'_>, radius: f32, out: &mut Vec<SceneSphere>) {
    for v in layer.vias {
        let center = v3(v);
        if center.is_finite() {
            out.push(SceneSphere {
                center,
                radius,
                color: VIA_MARKER,
            });
        }
    }
}

/// Rods along a slack cable from `a` to `b` whose unstretched length exceeds the chord by
/// `excess` m: a parabola hanging below the chord (perpendicular to it, in the vertical plane
/// through it; sideways for a vertical chord) with the sag that gives it that length, at most
/// half the chord.
pub fn slack_curve(
    a: Vec3,
    b: Vec3,
    excess: f32,
    radius: f32,
    color: Rgba8,
    out: &mut Vec<SceneArrow>,
) {
    const SEGMENTS: usize = 16;
    let d = b - a;
    let c = d.length();
    if c < 1e-6 || !excess.is_finite() {
        return;
    }
    let sag = (3.0 * c * excess.max(0.0) / 8.0).sqrt().min(0.5 * c);
    let along = d / c;
    let down = -Vec3::Z + along * along.z;
    let down = if down.length() > 1e-3 {
        down.normalize()
    } else {
        along.any_orthonormal_vector()
    };
    let at = |s: f32| a + d * s + down * (4.0 * sag * s * (1.0 - s));
    let points: Vec<Vec3> = (0..=SEGMENTS)
        .map(|k| at(k as f32 / SEGMENTS as f32))
        .collect();
    polyline_rods(&points, radius, color, out);
}

/// Rods of `radius` and `color` joining consecutive `points` (a curved cable, a pulley's rim);
/// pairs with a non-finite point are left out.
pub fn polyline_rods(points: &[Vec3], radius: f32, color: Rgba8, out: &mut Vec<SceneArrow>) {
    for w in points.windows(2) {
        if w[0].is_finite() && w[1].is_finite() {
            out.push(SceneArrow {
                start: w[0],
                end: w[1],
                radius,
                color,
                head: false,
                head_length: None,
                on_top: false,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_slack_curve_hangs_below_its_chord_with_the_extra_length() {
        let (a, b) = (Vec3::new(0.0, 0.0, 3.0), Vec3::new(4.0, 0.0, 1.0));
        let mut rods = Vec::new();
        slack_curve(a, b, 0.05, 0.01, [1, 2, 3, 255], &mut rods);
        assert_eq!(rods.len(), 16);
        assert_eq!(rods[0].start, a);
        assert!((rods[15].end - b).length() < 1e-5);
        let length: f32 = rods.iter().map(|r| r.start.distance(r.end)).sum();
        let chord = a.distance(b);
        // The parabola's length formula holds to a few per cent for a shallow sag.
        assert!(
            ((length - chord) / 0.05 - 1.0).abs() < 0.05,
            "{length} {chord}"
        );
        // Every inner point lies below the chord.
        let mid = rods[8].start;
        assert!(mid.z < 0.5 * (a.z + b.z) && mid.y.abs() < 1e-6, "{mid}");
        // No extra length: straight.
        let mut straight = Vec::new();
        slack_curve(a, b, 0.0, 0.01, [1, 2, 3, 255], &mut straight);
        assert!((straight[8].start - (a + b) / 2.0).length() < 1e-5);
    }

    #[test]
    fn path_rods_are_coloured_by_margin_and_infeasible_stretches_marked() {
        let p = |x: f64, margin: f64, feasible: bool| PathPoint {
            position: [x, 0.0, 1.0],
            margin,
            feasible,
        };
        let points = [
            p(0.0, 100.0, true),
            p(1.0, 50.0, true),
            p(2.0, -5.0, false),
            p(f64::NAN, 1.0, true),
        ];
        let layer = PathLayer {
            points: &points,
            vias: &[[0.0, 0.0, 1.0], [f64::NAN, 0.0, 0.0]],
            margin_scale: 100.0,
        };
        let mut spheres = Vec::new();
        via_markers(&layer, 0.05, &mut spheres);
        assert_eq!(spheres.len(), 1);
        assert_eq!(spheres[0].color, VIA_MARKER);
        let mut rods = Vec::new();
        path_rods(&layer, 0.02, &mut rods);
        assert_eq!(rods.len(), 2, "the NaN point is left out");
        assert_eq!(rods[0].color, margin_color(50.0, 100.0));
        assert_eq!(rods[0].radius, 0.02);
        assert_eq!(rods[1].color, PATH_INFEASIBLE);
        assert_eq!(rods[1].radius, 0.04);
        assert_eq!(path_margin_scale(&points), 100.0);
        assert_eq!(path_margin_scale(&points[1..]), 50.0);
        assert_eq!(path_margin_scale(&[p(0.0, 130.0, true)]), 200.0);
    }
}
