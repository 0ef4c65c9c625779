//! The grid of a workspace run: cell centres of a box (by default the frame's box), by count or
//! by step, with a cap on the number of points; and the orientation set of a total-orientation
//! workspace (every combination of roll and pitch offsets within a tilt).

use nalgebra::{UnitQuaternion, Vector3};

use crate::error::{Error, Result};
use crate::pose::rotation_from_rpy;
use crate::robot::Robot;

/// A box of grid points (cell centres), world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceGrid {
    /// Lower corner of the box, m.
    pub lo: Vector3<f64>,
    /// Upper corner of the box, m.
    pub hi: Vector3<f64>,
    /// Points along x, y, z.
    pub counts: [usize; 3],
}

/// Most points a grid may have (2³²: a 1625³ grid).
pub const MAX_GRID_POINTS: usize = 1 << 32;

impl WorkspaceGrid {
    /// `n` points along each axis of `robot`'s frame box.
    pub fn with_resolution(robot: &Robot, n: usize) -> Result<Self> {
        if n == 0 {
            return Err(Error::Invalid(
                "the grid resolution must be at least 1".into(),
            ));
        }
        let (lo, hi) = robot.frame_bounds();
        Self::new(lo, hi, [n; 3])
    }

    /// Points `step` m apart over `robot`'s frame box.
    pub fn with_step(robot: &Robot, step: f64) -> Result<Self> {
        if !(step.is_finite() && step > 0.0) {
            return Err(Error::Invalid(format!(
                "the grid step must be a positive length in m, got {step}"
            )));
        }
        let (lo, hi) = robot.frame_bounds();
        let counts = [0, 1, 2].map(|k| (((hi[k] - lo[k]) / step).round() as usize).max(1));
        Self::new(lo, hi, counts)
    }

    /// A grid over `[lo, hi]` with `counts` points per axis.
    pub fn new(lo: Vector3<f64>, hi: Vector3<f64>, counts: [usize; 3]) -> Result<Self> {
        if !(lo.iter().chain(hi.iter()).all(|x| x.is_finite())) || (0..3).any(|k| hi[k] < lo[k]) {
            return Err(Error::Invalid(
                "the grid box must be finite with lo ≤ hi".into(),
            ));
        }
        let total = counts.iter().try_fold(1usize, |acc, &c| acc.checked_mul(c));
        if !total.is_some_and(|t| t > 0 && t <= MAX_GRID_POINTS) {
            return Err(Error::Invalid(format!(
                "a grid of {counts:?} points is empty or too large (at most {MAX_GRID_POINTS})"
            )));
        }
        Ok(Self { lo, hi, counts })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.counts.iter().product()
    }

    /// True when the grid has no points (never, once built).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Cell edge lengths, m.
    pub fn spacing(&self) -> Vector3<f64> {
        Vector3::from_fn(|k, _| (self.hi[k] - self.lo[k]) / self.counts[k] as f64)
    }

    /// Volume of one cell, m³.
    pub fn cell_volume(&self) -> f64 {
        self.spacing().product()
    }

    /// The point with flat index `i` (x fastest, then y, then z).
    pub fn point(&self, i: usize) -> Vector3<f64> {
        let [nx, ny, _] = self.counts;
        let idx = [i % nx, (i / nx) % ny, i / (nx * ny)];
        let d = self.spacing();
        Vector3::from_fn(|k, _| self.lo[k] + (idx[k] as f64 + 0.5) * d[k])
    }
}

/// Orientations that must all be feasible: the base `rpy` (radians) and, with `tilt > 0`, every
/// combination of roll and pitch offsets in `{−tilt, …, +tilt}` (`samples` values each, ≥ 2).
pub fn tilt_orientations(rpy: [f64; 3], tilt: f64, samples: usize) -> Vec<UnitQuaternion<f64>> {
    if tilt <= 0.0 || samples < 2 {
        return vec![rotation_from_rpy(rpy[0], rpy[1], rpy[2])];
    }
    let offsets: Vec<f64> = (0..samples)
        .map(|k| -tilt + 2.0 * tilt * k as f64 / (samples - 1) as f64)
        .collect();
    let mut out = Vec::with_capacity(samples * samples);
    for &a in &offsets {
        for &b in &offsets {
            out.push(rotation_from_rpy(rpy[0] + a, rpy[1] + b, rpy[2]));
        }
    }
    out
}
