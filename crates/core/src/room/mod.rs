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
//! [[obstacle]]
//! name = "press"
//! mesh = "press.stl"        # binary/ASCII STL or OBJ, relative to the file
//! position = [2.0, 2.0, 0.0] # m, where the mesh's origin goes (default 0)
//! rpy = [0.0, 0.0, 90.0]    # deg, optional
//! scale = 0.001             # optional: a CAD export in mm
//! ```
//!
//! What collides with what ([`check()`]): every cable, a cylinder of its diameter from its exit
//! point to its platform point, against every obstacle grown by the clearance; the moving body
//! (the platform box and the gripper's fingers) against every obstacle grown by the clearance;
//! two cables closer than the sum of their radii (cables leaving one exit point, or meeting at
//! one platform point, may meet there); and a cable through the platform's own box. Distances
//! are exact ([`distance`]: closest points of segments and boxes, the box's signed distance
//! inside; [`mesh`]: triangles through a bounding-volume tree); the motion between two poses is checked with a certified bound on how far any
//! cable point can move ([`sweep`]), not only at samples.

pub mod check;
pub mod distance;
pub mod mesh;
pub mod plan;
pub mod sweep;

use std::path::Path;
use std::sync::Arc;

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::limits::{within, MAX_ANGLE_DEG, MAX_LENGTH};

pub use check::{
    body_boxes, check, is_free, least_clearance, slack_up_to, Collision, CollisionReport, Part,
};
pub use distance::Cuboid;
pub use mesh::TriMesh;

/// One obstacle in the world: a box, or a triangle mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Its name in messages.
    pub name: String,
    /// Its box (for a mesh: its world axis-aligned bounds as a box).
    pub cuboid: Cuboid,
    /// The mesh, for a mesh obstacle.
    pub mesh: Option<Arc<TriMesh>>,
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
            mesh: None,
        })
    }

    /// A mesh obstacle from its file (STL or OBJ), placed by `position`, roll, pitch, yaw
    /// (degrees) and `scale` (file units to metres).
    pub fn from_mesh(
        name: &str,
        path: &Path,
        position: [f64; 3],
        rpy_deg: [f64; 3],
        scale: f64,
    ) -> Result<Self> {
        for (axis, c) in ["x", "y", "z"].iter().zip(position) {
            within(
                &format!("obstacle '{name}' position {axis}"),
                c,
                MAX_LENGTH,
                "m",
            )?;
        }
        for r in rpy_deg {
            within(&format!("obstacle '{name}' rpy"), r, MAX_ANGLE_DEG, "deg")?;
        }
        if !(scale.is_finite() && scale > 0.0 && scale <= 1e6) {
            return Err(Error::Invalid(format!(
                "obstacle '{name}': scale must be a positive number up to 1e6, got {scale}"
            )));
        }
        let mesh = TriMesh::read(path, position, rpy_deg, scale)
            .map_err(|e| Error::Invalid(format!("obstacle '{name}': {e}")))?;
        let (lo, hi) = mesh.bounds();
        if (0..3).any(|k| !(lo[k].abs() <= MAX_LENGTH && hi[k].abs() <= MAX_LENGTH)) {
            return Err(Error::Invalid(format!(
                "obstacle '{name}': the placed mesh reaches beyond {MAX_LENGTH:e} m; check its scale"
            )));
        }
        Ok(Self {
            name: name.to_string(),
            cuboid: Cuboid {
                center: (lo + hi) / 2.0,
                half: ((hi - lo) / 2.0).map(|h| h.max(1e-9)),
                rotation: UnitQuaternion::identity(),
            },
            mesh: Some(Arc::new(mesh)),
        })
    }

    /// Signed distance from the segment `ab` to the obstacle (negative inside), looking no
    /// farther than `bound` for a mesh (which then answers `bound` when nothing is nearer).
    pub fn segment_distance(&self, a: &Vector3<f64>, b: &Vector3<f64>, bound: f64) -> f64 {
        match &self.mesh {
            Some(m) => m.segment_distance(a, b, bound),
            None => self.cuboid.segment_distance(a, b),
        }
    }

    /// The distance of the segment `ab` to the obstacle where it is below `margin` (the
    /// planner's test: a slab test against the grown box, or the mesh's bounds, before any
    /// distance).
    pub fn segment_distance_below(
        &self,
        a: &Vector3<f64>,
        b: &Vector3<f64>,
        margin: f64,
    ) -> Option<f64> {
        match &self.mesh {
            // The mesh lies in its bounds, the cuboid.
            Some(m) if !self.cuboid.misses_grown(a, b, margin) => {
                let d = m.segment_distance(a, b, margin);
                (d < margin).then_some(d)
            }
            Some(_) => None,
            None => self.cuboid.segment_distance_below(a, b, margin),
        }
    }

    /// Signed distance from the box `part` to the obstacle (negative when they overlap), looking
    /// no farther than `bound` for a mesh.
    pub fn box_distance(&self, part: &Cuboid, bound: f64) -> f64 {
        match &self.mesh {
            Some(m) => m.box_distance(part, bound),
            None => distance::box_box(part, &self.cuboid),
        }
    }

    /// The `[[obstacle]]` table that makes this obstacle again (a mesh by its resolved path).
    pub fn spec(&self) -> ObstacleSpec {
        match &self.mesh {
            Some(m) => ObstacleSpec {
                name: Some(self.name.clone()),
                center: None,
                size: None,
                rpy: m.source.rpy,
                mesh: Some(m.source.path.display().to_string()),
                position: Some(m.source.position),
                scale: (m.source.scale != 1.0).then_some(m.source.scale),
            },
            None => {
                let (r, p, y) = self.cuboid.rotation.euler_angles();
                ObstacleSpec {
                    name: Some(self.name.clone()),
                    center: Some(self.cuboid.center.into()),
                    size: Some((self.cuboid.half * 2.0).into()),
                    rpy: [r.to_degrees(), p.to_degrees(), y.to_degrees()],
                    mesh: None,
                    position: None,
                    scale: None,
                }
            }
        }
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
    /// A box's centre, m, world.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::input_file::exact_opt"
    )]
    pub center: Option<[f64; 3]>,
    /// A box's full edge lengths, m.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::input_file::exact_opt"
    )]
    pub size: Option<[f64; 3]>,
    /// Roll, pitch, yaw, degrees.
    #[serde(default, deserialize_with = "crate::input_file::exact")]
    pub rpy: [f64; 3],
    /// A mesh file (STL or OBJ), relative to the file that names it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<String>,
    /// Where the mesh's origin goes, m, world (default 0).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::input_file::exact_opt"
    )]
    pub position: Option<[f64; 3]>,
    /// The mesh's scale from file units to metres (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<f64>,
}

impl ObstacleSpec {
    /// The obstacle this table describes, named `name`; a mesh path relative to `dir`.
    pub fn obstacle(&self, name: &str, dir: Option<&Path>) -> Result<Obstacle> {
        match (&self.mesh, self.center, self.size) {
            (Some(file), None, None) => {
                let path = Path::new(file);
                let path = match dir {
                    Some(d) if path.is_relative() => d.join(path),
                    _ => path.to_path_buf(),
                };
                Obstacle::from_mesh(
                    name,
                    &path,
                    self.position.unwrap_or([0.0; 3]),
                    self.rpy,
                    self.scale.unwrap_or(1.0),
                )
            }
            (None, Some(center), Some(size)) if self.position.is_none() && self.scale.is_none() => {
                Obstacle::new(name, center, size, self.rpy)
            }
            (None, Some(_), Some(_)) => Err(Error::Invalid(format!(
                "obstacle '{name}': position and scale are for a mesh; a box takes center and size"
            ))),
            (Some(_), _, _) => Err(Error::Invalid(format!(
                "obstacle '{name}': give a box (center and size) or a mesh (mesh, position, scale), not both"
            ))),
            (None, _, _) => Err(Error::Invalid(format!(
                "obstacle '{name}': give center and size (a box) or mesh = \"FILE.stl\" (a mesh)"
            ))),
        }
    }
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
    /// unnamed ones ("obstacle K", 1-based); mesh files are relative to `dir`.
    pub fn from_specs(
        specs: &[ObstacleSpec],
        clearance: Option<f64>,
        first: usize,
        dir: Option<&Path>,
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
                s.obstacle(&name, dir)
            })
            .collect::<Result<_>>()?;
        Ok(Self {
            obstacles,
            clearance,
        })
    }

    /// Reads an obstacles file's text; `source` names it in errors; mesh files are relative
    /// to the working folder.
    pub fn from_toml(text: &str, source: &str) -> Result<Self> {
        Self::from_toml_in(text, source, None)
    }

    /// Reads an obstacles file's text, mesh files relative to `dir`.
    pub fn from_toml_in(text: &str, source: &str, dir: Option<&Path>) -> Result<Self> {
        let file: RoomFile =
            crate::input_file::parse_toml(text, &format!("obstacles file '{source}'"))?;
        Self::from_specs(&file.obstacle, file.clearance, 0, dir)
            .map_err(|e| Error::Invalid(format!("obstacles file '{source}': {e}")))
    }

    /// Reads an obstacles file (mesh files relative to its folder).
    pub fn read(path: &Path) -> Result<Self> {
        let text = crate::input_file::read_text(path, "obstacles file")?;
        Self::from_toml_in(&text, &path.display().to_string(), path.parent())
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
