//! The room around the robot: obstacles (racks, pallets, machines, pillars as boxes), the
//! clearance kept from them, and the collision checks of a pose and of a motion.
//!
//! An obstacles file (TOML, also the `[[obstacle]]` tables of a task file):
//!
//! ```toml
//! clearance = 0.05          # m, optional: least distance kept from every obstacle
//! [[obstacle]]
//! name = "rack A"           # optional; used in messages (default "obstacle K")
//! center = [0.0, -2.4, 0.9] # m, world
//! size = [4.0, 1.0, 1.8]    # m, full edge lengths
//! rpy = [0.0, 0.0, 0.0]     # deg, optional
//! ```
//!
//! What collides with what ([`check`]): every cable, a cylinder of its diameter from its exit
//! point to its platform point, against every obstacle grown by the clearance; the moving body
//! (the platform box and the gripper's fingers) against every obstacle grown by the clearance;
//! two cables closer than the sum of their radii (cables leaving one exit point, or meeting at
//! one platform point, may meet there); and a cable through the platform's own box. Distances
//! are exact ([`distance`]: closest points of segments and boxes, the box's signed distance
//! inside); the motion between two poses is checked with a certified bound on how far any
//! cable point can move ([`sweep`]), not only at samples.

pub mod check;
pub mod distance;
pub mod plan;
pub mod sweep;

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::limits::{within, MAX_ANGLE_DEG, MAX_LENGTH};

pub use check::{body_boxes, check, is_free, Collision, CollisionReport, Part};
pub use distance::Cuboid;

/// One box obstacle in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Its name in messages.
    pub name: String,
    /// Its box.
    pub cuboid: Cuboid,
}

impl Obstacle {
    /// A box from its centre, full edge lengths and roll, pitch, yaw (degrees); `name` in
    /// messages.
    pub fn new(name: &str, center: [f64; 3], size: [f64; 3], rpy_deg: [f64; 3]) -> Result<Self> {
        for (axis, c) in ["x", "y", "z"].iter().zip(center) {
            within(
                &format!("obstacle '{name}' center {axis}"),
                c,
                MAX_LENGTH,
                "m",
            )?;
        }
        for (axis, s) in ["x", "y", "z"].iter().zip(size) {
            if !(s.is_finite() && s > 0.0 && s <= MAX_LENGTH) {
                return Err(Error::Invalid(format!(
                    "obstacle '{name}': size {axis} must be a positive length up to {MAX_LENGTH:e} m, got {s}"
                )));
            }
        }
        for r in rpy_deg {
            within(&format!("obstacle '{name}' rpy"), r, MAX_ANGLE_DEG, "deg")?;
        }
        let [r, p, y] = rpy_deg.map(f64::to_radians);
        Ok(Self {
            name: name.to_string(),
            cuboid: Cuboid {
                center: Vector3::from(center),
                half: Vector3::from(size) / 2.0,
                rotation: UnitQuaternion::from_euler_angles(r, p, y),
            },
        })
    }

    /// The world axis-aligned bounds of the box, grown by `margin`.
    pub fn bounds(&self, margin: f64) -> (Vector3<f64>, Vector3<f64>) {
        let c = &self.cuboid;
        let r = c.rotation.to_rotation_matrix().matrix().abs() * c.half + Vector3::repeat(margin);
        (c.center - r, c.center + r)
    }
}

/// The obstacles of a room and the clearance kept from them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Room {
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
    /// Least distance kept from every obstacle, m (cables and body).
    pub clearance: f64,
}

/// One `[[obstacle]]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// Its name in messages.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Centre, m, world.
    pub center: [f64; 3],
    /// Full edge lengths, m.
    pub size: [f64; 3],
    /// Roll, pitch, yaw, degrees.
    #[serde(default)]
    pub rpy: [f64; 3],
}

/// An obstacles file.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RoomFile {
    #[serde(default)]
    clearance: Option<f64>,
    #[serde(default)]
    obstacle: Vec<ObstacleSpec>,
}

impl Room {
    /// Whether there is nothing to collide with.
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty()
    }

    /// A room from `[[obstacle]]` tables and a clearance (m, default 0); `first` numbers the
    /// unnamed ones ("obstacle K", 1-based).
    pub fn from_specs(
        specs: &[ObstacleSpec],
        clearance: Option<f64>,
        first: usize,
    ) -> Result<Self> {
        let clearance = clearance.unwrap_or(0.0);
        if !(clearance.is_finite() && (0.0..=10.0).contains(&clearance)) {
            return Err(Error::Invalid(format!(
                "clearance must lie in 0..10 m, got {clearance}"
            )));
        }
        let obstacles = specs
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let name = s
                    .name
                    .clone()
                    .unwrap_or_else(|| format!("obstacle {}", first + k + 1));
                Obstacle::new(&name, s.center, s.size, s.rpy)
            })
            .collect::<Result<_>>()?;
        Ok(Self {
            obstacles,
            clearance,
        })
    }

    /// Reads an obstacles file's text; `source` names it in errors.
    pub fn from_toml(text: &str, source: &str) -> Result<Self> {
        let file: RoomFile = toml::from_str(text)
            .map_err(|e| Error::Invalid(format!("obstacles file '{source}': {}", e.message())))?;
        Self::from_specs(&file.obstacle, file.clearance, 0)
            .map_err(|e| Error::Invalid(format!("obstacles file '{source}': {e}")))
    }

    /// Reads an obstacles file.
    pub fn read(path: &std::path::Path) -> Result<Self> {
        let text = crate::input_file::read_text(path, "obstacles file")?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// This room and `other`'s obstacles together; the larger clearance of the two.
    pub fn merge(&mut self, other: Room) {
        let first = self.obstacles.len();
        for (k, mut o) in other.obstacles.into_iter().enumerate() {
            // Unnamed obstacles keep numbers that are unique in the merged room.
            if o.name == format!("obstacle {}", k + 1) {
                o.name = format!("obstacle {}", first + k + 1);
            }
            self.obstacles.push(o);
        }
        self.clearance = self.clearance.max(other.clearance);
    }
}
