//! The robot model: frame exit points, platform attachment points, tension limits, masses, gripper.
//!
//! Cable `i` (numbered 1..N at the interface, index `i - 1` here) leaves the frame at the exit point
//! `u_i` (world frame, m) and is attached to the platform at `s_i` (platform frame, m). A [`Robot`]
//! is only built through [`Robot::validated`], so every robot the solvers see has at least six
//! cables, finite numbers, distinct points, consistent limits and non-negative masses.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::cable::pulley::Pulley;
use super::error::{Error, Result};
use super::limits::{
    MAX_ACCELERATION, MAX_AXIAL_STIFFNESS, MAX_CABLE_DIAMETER, MAX_FORCE, MAX_INERTIA, MAX_LENGTH,
    MAX_LINEAR_DENSITY, MAX_MASS,
};

/// The least number of cables that can hold a 6-DOF platform.
pub const MIN_CABLES: usize = 6;

/// Bounds on one cable's tension, N. `max` may be `+inf`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TensionLimits {
    /// Least tension, N (≥ 0 for a cable that must stay taut).
    pub min: f64,
    /// Greatest tension, N (`f64::INFINITY` when unbounded).
    pub max: f64,
}

impl Default for TensionLimits {
    fn default() -> Self {
        Self {
            min: 0.0,
            max: f64::INFINITY,
        }
    }
}

impl TensionLimits {
    /// Limits `[min, max]`, checked: `0 ≤ min ≤ 1e9 N` (a cable cannot push), `max ≥ min`,
    /// `max` at most 1e9 N or `inf` (see [`super::limits`]).
    pub fn new(min: f64, max: f64) -> Result<Self> {
        if !(min.is_finite() && (0.0..=MAX_FORCE).contains(&min)) {
            return Err(Error::Invalid(format!(
                "the minimum tension must be a number of N from 0 to {MAX_FORCE:e} (a cable cannot push), got {min}"
            )));
        }
        if max.is_finite() && max > MAX_FORCE {
            return Err(Error::Invalid(format!(
                "the maximum tension must be at most {MAX_FORCE:e} N or inf, got {max}"
            )));
        }
        if max.is_nan() || max < min {
            return Err(Error::Invalid(format!(
                "the maximum tension ({max} N) must not be below the minimum ({min} N)"
            )));
        }
        Ok(Self { min, max })
    }

    /// True when `t` lies within the limits up to `tol` (N).
    pub fn contains(&self, t: f64, tol: f64) -> bool {
        t >= self.min - tol && t <= self.max + tol
    }

    /// Distance of `t` to the nearer limit (N), negative when outside.
    pub fn margin(&self, t: f64) -> f64 {
        (t - self.min).min(self.max - t)
    }
}

/// One cable: where it leaves the frame and where it holds the platform.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cable {
    /// Exit point `u_i` on the frame (pulley), world frame, m.
    pub frame_point: Vector3<f64>,
    /// Attachment point `s_i` on the platform, platform frame, m.
    pub platform_point: Vector3<f64>,
    /// Tension limits of this cable, N.
    pub limits: TensionLimits,
    /// What the cable is made of (diameter, weight, stiffness): used by the elastic and sagging
    /// cable models and the simulation; the ideal model ignores it.
    pub properties: CableProperties,
}

/// The material of one cable. The defaults are a 6 mm Dyneema (UHMWPE) braid as CDPRs use it
/// (typical manufacturer data, e.g. LIROS D-Pro 6 mm: 2.4 kg per 100 m, about 36 kN breaking load
/// and 0.4 % elongation at 10 % of it, so EA ≈ 3.6 kN / 0.004 ≈ 0.9 MN; rounded to 1 MN).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CableProperties {
    /// Cable diameter, m.
    pub diameter: f64,
    /// Mass per unit (unstretched) length, kg/m.
    pub linear_density: f64,
    /// Axial stiffness EA (Young's modulus times the cross-section), N: a cable of unstretched
    /// length L0 under tension T stretches by T L0 / EA.
    pub axial_stiffness: f64,
    /// The swivelling pulley the cable leaves the frame over, if any (`None`: the cable leaves
    /// from the frame point itself, the point model). See [`crate::cable::pulley`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pulley: Option<Pulley>,
}

impl CableProperties {
    /// 6 mm Dyneema braid: diameter 0.006 m, 0.024 kg/m, EA = 1.0e6 N (see the type's doc).
    pub const DYNEEMA_6MM: CableProperties = CableProperties {
        diameter: 0.006,
        linear_density: 0.024,
        axial_stiffness: 1.0e6,
        pulley: None,
    };

    /// 4 mm steel wire rope as on CoGiRo (Lamaury, Gouttefarde et al.: 0.064 kg/m, metallic
    /// cross-section 8.2e-6 m²) with a rope modulus of 100 GPa: EA = 8.2e5 N.
    pub const STEEL_4MM: CableProperties = CableProperties {
        diameter: 0.004,
        linear_density: 0.064,
        axial_stiffness: 8.2e5,
        pulley: None,
    };

    /// Checks that every property is a positive finite number; names cable `i` (1-based).
    pub fn validate(&self, i: usize) -> Result<()> {
        for (name, v, unit, max) in [
            ("diameter", self.diameter, "m", MAX_CABLE_DIAMETER),
            (
                "linear_density",
                self.linear_density,
                "kg/m",
                MAX_LINEAR_DENSITY,
            ),
            (
                "axial_stiffness",
                self.axial_stiffness,
                "N",
                MAX_AXIAL_STIFFNESS,
            ),
        ] {
            if !(v.is_finite() && v > 0.0 && v <= max) {
                return Err(Error::Model {
                    location: None,
                    message: format!(
                        "cable {i}: {name} must be a positive number of {unit} up to {max:e}, got {v}"
                    ),
                });
            }
        }
        if let Some(p) = &self.pulley {
            p.validate().map_err(|e| Error::Model {
                location: None,
                message: format!("cable {i}: {e}"),
            })?;
        }
        Ok(())
    }
}

impl Default for CableProperties {
    fn default() -> Self {
        Self::DYNEEMA_6MM
    }
}

/// The moving platform (end-effector) as a rigid body.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Platform {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass, platform frame, m.
    pub center_of_mass: Vector3<f64>,
    /// Inertia about the centre of mass, platform axes, kg·m².
    pub inertia: Matrix3<f64>,
    /// Edge lengths of the box drawn for the platform, m (for pictures; the cables attach at `s_i`).
    pub size: Vector3<f64>,
    /// Centre of that box, platform frame, m.
    pub box_center: Vector3<f64>,
}

/// The parallel gripper under the platform (seed §3, §4.5).
///
/// Tool frame: axes parallel to the platform's, origin at `tool_offset` (platform frame), which is
/// the centre of the grasped handle. The two fingers close along the tool y axis; finger 1 touches
/// the handle at `y = +grip_width/2`, finger 2 at `y = −grip_width/2`. Each finger touches over a
/// rectangle of `contact_size[0]` (along x) by `contact_size[1]` (along z); the soft-finger contacts
/// sit at its four corners.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Gripper {
    /// Finger box edge lengths (x, y, z), m. The seed's fingers are 0.6 × 0.1 × 0.2 (x × thickness × height).
    pub finger_size: Vector3<f64>,
    /// Distance between the two contact planes (the handle's thickness), m.
    pub grip_width: f64,
    /// Contact rectangle (along x, along z), m.
    pub contact_size: [f64; 2],
    /// Origin of the tool frame in the platform frame, m.
    pub tool_offset: Vector3<f64>,
    /// Coulomb friction coefficient μ at the contacts.
    pub mu: f64,
    /// Torsional friction coefficient γ (soft finger: |f4| ≤ γ f3), m.
    pub gamma: f64,
}

impl Gripper {
    /// The seed's gripper under its 0.6 m cube: two 0.6 × 0.2 × 0.1 m fingers, μ = γ = 1.
    pub fn seed() -> Self {
        Self {
            finger_size: Vector3::new(0.6, 0.1, 0.2),
            grip_width: 0.1,
            contact_size: [0.6, 0.2],
            tool_offset: Vector3::new(0.0, 0.0, -0.4),
            mu: 1.0,
            gamma: 1.0,
        }
    }
}

/// A cable-driven parallel robot. Build it with [`Robot::validated`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Robot {
    /// Short name (e.g. `seed8`).
    pub name: String,
    /// One line on what it is.
    pub description: String,
    /// Where the numbers come from.
    pub source: String,
    /// The cables, in the order 1..N.
    pub cables: Vec<Cable>,
    /// The platform.
    pub platform: Platform,
    /// Mass of a payload carried by the platform, kg (its centre at the tool origin, or at the
    /// platform origin without a gripper).
    pub payload_mass: f64,
    /// Inertia of the payload about its own centre of mass, platform axes, kg·m² (zero for a
    /// point mass). [`Robot::with_payload_mass`] scales it with the mass (same shape).
    pub payload_inertia: Matrix3<f64>,
    /// Gravity, world frame, m/s².
    pub gravity: Vector3<f64>,
    /// The gripper, when the robot has one.
    pub gripper: Option<Gripper>,
    /// The pose the robot starts in, m and degrees (roll, pitch, yaw).
    pub home_position: Vector3<f64>,
}

impl Robot {
    /// Checks a robot and returns it, or the first thing wrong with it.
    pub fn validated(self) -> Result<Self> {
        self.validate()?;
        Ok(self)
    }

    /// Checks every rule a model must follow; `Error::Model` names the cable and the problem.
    pub fn validate(&self) -> Result<()> {
        let err = |message: String| Error::Model {
            location: None,
            message,
        };
        let n = self.cables.len();
        if n < MIN_CABLES {
            return Err(err(format!(
                "the robot has {n} cables; a platform with 6 degrees of freedom needs at least {MIN_CABLES}"
            )));
        }
        // Every length within ±MAX_LENGTH (so squares and products stay finite: see `limits`).
        let finite3 = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite() && x.abs() <= MAX_LENGTH);
        let length3 = |what: &str, v: &Vector3<f64>| -> Result<()> {
            if finite3(v) {
                Ok(())
            } else if !v.iter().all(|x| x.is_finite()) {
                Err(err(format!("{what} has a non-finite coordinate")))
            } else {
                Err(err(format!(
                    "{what} ({:e}, {:e}, {:e}) m has a coordinate outside the physical range ±{MAX_LENGTH:e} m",
                    v.x, v.y, v.z
                )))
            }
        };
        for (k, c) in self.cables.iter().enumerate() {
            let i = k + 1;
            length3(&format!("cable {i}: frame_point"), &c.frame_point)?;
            length3(&format!("cable {i}: platform_point"), &c.platform_point)?;
            if !c.limits.min.is_finite() || c.limits.max.is_nan() {
                return Err(err(format!(
                    "cable {i}: tension limits must be numbers (tension_max may be inf)"
                )));
            }
            if c.limits.min < 0.0 {
                return Err(err(format!(
                    "cable {i}: tension_min is {} N; a cable cannot push, so it must be at least 0",
                    c.limits.min
                )));
            }
            if c.limits.min > MAX_FORCE || (c.limits.max.is_finite() && c.limits.max > MAX_FORCE) {
                return Err(err(format!(
                    "cable {i}: tension limits must be at most {MAX_FORCE:e} N (tension_max may be inf)"
                )));
            }
            c.properties.validate(i)?;
            if c.limits.min > c.limits.max {
                return Err(err(format!(
                    "cable {i}: tension_min ({} N) is greater than tension_max ({} N)",
                    c.limits.min, c.limits.max
                )));
            }
            for (kk, other) in self.cables.iter().enumerate().take(k) {
                if (other.frame_point - c.frame_point).norm() < 1e-9
                    && (other.platform_point - c.platform_point).norm() < 1e-9
                {
                    return Err(err(format!(
                        "cables {} and {i} coincide (same frame point and platform point)",
                        kk + 1
                    )));
                }
            }
        }
        let p = &self.platform;
        if !(p.mass.is_finite() && (0.0..=MAX_MASS).contains(&p.mass)) {
            return Err(err(format!(
                "platform mass must be a number of kg from 0 to {MAX_MASS:e}, got {}",
                p.mass
            )));
        }
        if !(self.payload_mass.is_finite() && (0.0..=MAX_MASS).contains(&self.payload_mass)) {
            return Err(err(format!(
                "payload mass must be a number of kg from 0 to {MAX_MASS:e}, got {}",
                self.payload_mass
            )));
        }
        length3("platform center_of_mass", &p.center_of_mass)?;
        for (what, m) in [
            ("platform inertia", &p.inertia),
            ("payload inertia", &self.payload_inertia),
        ] {
            if !m.iter().all(|x| x.is_finite() && x.abs() <= MAX_INERTIA) {
                return Err(err(format!(
                    "{what} must have entries that are numbers within ±{MAX_INERTIA:e} kg·m²"
                )));
            }
        }
        check_inertia("platform inertia", &p.inertia).map_err(|e| err(e.to_string()))?;
        check_inertia("payload inertia", &self.payload_inertia).map_err(|e| err(e.to_string()))?;
        if !finite3(&p.size) || p.size.iter().any(|&x| x <= 0.0) || !finite3(&p.box_center) {
            return Err(err(
                "platform size must be three positive lengths in m".into()
            ));
        }
        if !self
            .gravity
            .iter()
            .all(|x| x.is_finite() && x.abs() <= MAX_ACCELERATION)
        {
            return Err(err(format!(
                "gravity must have components that are numbers within ±{MAX_ACCELERATION:e} m/s²"
            )));
        }
        length3("home position", &self.home_position)?;
        let (lo, hi) = self.frame_bounds();
        let h = &self.home_position;
        if (0..3).any(|k| h[k] < lo[k] || h[k] > hi[k]) {
            return Err(err(format!(
                "home position ({}, {}, {}) m lies outside the frame's box x {:.3}..{:.3}, y {:.3}..{:.3}, z {:.3}..{:.3} m; give one inside it",
                super::error::Short(h.x),
                super::error::Short(h.y),
                super::error::Short(h.z),
                lo.x, hi.x, lo.y, hi.y, lo.z, hi.z
            )));
        }
        if let Some(g) = &self.gripper {
            if !(g.mu.is_finite()
                && (0.0..=1e3).contains(&g.mu)
                && g.gamma.is_finite()
                && (0.0..=MAX_LENGTH).contains(&g.gamma))
            {
                return Err(err(
                    "gripper mu must be a number from 0 to 1e3 and gamma from 0 to 1e4 m".into(),
                ));
            }
            if !(g.grip_width.is_finite() && g.grip_width > 0.0 && g.grip_width <= MAX_LENGTH)
                || g.contact_size
                    .iter()
                    .any(|&x| !(x.is_finite() && x > 0.0 && x <= MAX_LENGTH))
                || !finite3(&g.finger_size)
                || g.finger_size.iter().any(|&x| x <= 0.0)
                || !finite3(&g.tool_offset)
            {
                return Err(err("gripper sizes must be positive lengths in m".into()));
            }
        }
        Ok(())
    }

    /// Number of cables N.
    pub fn n_cables(&self) -> usize {
        self.cables.len()
    }

    /// Degree of redundancy r = N − 6.
    pub fn redundancy(&self) -> usize {
        self.cables.len().saturating_sub(6)
    }

    /// Lower tension limits, N, cables 1..N.
    pub fn tension_min(&self) -> Vec<f64> {
        self.cables.iter().map(|c| c.limits.min).collect()
    }

    /// Upper tension limits, N, cables 1..N.
    pub fn tension_max(&self) -> Vec<f64> {
        self.cables.iter().map(|c| c.limits.max).collect()
    }

    /// Sets the same limits on every cable (the CLI's `--tension-min/--tension-max`).
    pub fn set_all_limits(&mut self, min: Option<f64>, max: Option<f64>) -> Result<()> {
        for c in &mut self.cables {
            let lo = min.unwrap_or(c.limits.min);
            let hi = max.unwrap_or(c.limits.max);
            c.limits = TensionLimits::new(lo, hi)?;
        }
        Ok(())
    }

    /// Axis-aligned box around the frame exit points: `(min corner, max corner)`, world, m.
    pub fn frame_bounds(&self) -> (Vector3<f64>, Vector3<f64>) {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for c in &self.cables {
            lo = lo.inf(&c.frame_point);
            hi = hi.sup(&c.frame_point);
        }
        // A frame whose exit points are all at one height still has a floor: the ground plane z = 0,
        // or below the lowest point.
        lo.z = lo.z.min(0.0);
        (lo, hi)
    }

    /// True when some cable leaves the frame over a pulley.
    pub fn has_pulleys(&self) -> bool {
        self.cables.iter().any(|c| c.properties.pulley.is_some())
    }

    /// Total mass hanging on the cables: platform plus payload, kg.
    pub fn total_mass(&self) -> f64 {
        self.platform.mass + self.payload_mass
    }

    /// Where the payload's centre of mass sits, platform frame, m: the tool origin with a gripper,
    /// else the platform origin.
    pub fn payload_center(&self) -> Vector3<f64> {
        self.gripper.map_or(Vector3::zeros(), |g| g.tool_offset)
    }

    /// The same robot carrying a payload of `mass` kg of the same shape: the payload inertia
    /// scales with the mass (a payload that had none gets none).
    pub fn with_payload_mass(&self, mass: f64) -> Result<Robot> {
        if !(mass.is_finite() && (0.0..=1.0e6).contains(&mass)) {
            return Err(Error::Invalid(format!(
                "the payload must be a mass between 0 and 1e6 kg, got {mass}"
            )));
        }
        let mut robot = self.clone();
        robot.payload_inertia = if self.payload_mass > 0.0 {
            self.payload_inertia * (mass / self.payload_mass)
        } else {
            Matrix3::zeros()
        };
        robot.payload_mass = mass;
        Ok(robot)
    }
}

/// An inertia matrix must be symmetric and positive semi-definite, and satisfy the triangle
/// inequalities of its principal moments (I1 + I2 ≥ I3): any real body's does.
fn check_inertia(what: &str, inertia: &Matrix3<f64>) -> Result<()> {
    if !inertia.iter().all(|x| x.is_finite()) {
        return Err(Error::Invalid(format!("{what} must be finite")));
    }
    let scale = inertia.abs().max().max(1e-300);
    if (inertia - inertia.transpose()).abs().max() > 1e-9 * scale {
        return Err(Error::Invalid(format!("{what} must be symmetric")));
    }
    if inertia.abs().max() == 0.0 {
        return Ok(());
    }
    let eig = inertia.symmetric_eigenvalues();
    let tol = 1e-9 * scale;
    if eig.iter().any(|&e| e < -tol) {
        return Err(Error::Invalid(format!(
            "{what} must be positive semi-definite (its principal moments are {:.6}, {:.6}, {:.6} kg·m²)",
            eig[0], eig[1], eig[2]
        )));
    }
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    if a + b < c - tol || a + c < b - tol || b + c < a - tol {
        return Err(Error::Invalid(format!(
            "{what}: the principal moments {a:.6}, {b:.6}, {c:.6} kg·m² break the triangle inequality (no real body has them)"
        )));
    }
    Ok(())
}
