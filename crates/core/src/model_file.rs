//! Robot model files: TOML ⇄ [`Robot`], and the built-in robots.
//!
//! The file mirrors [`Robot`] with SI units (m, kg, N, m/s²) and optional keys for everything that
//! has a sensible default. Unknown keys are errors (a typo must not silently change a robot). Parse
//! errors carry the file name and the line and column the TOML parser points at; model errors name
//! the cable. The schema is documented in docs/reference.md ("Robot files").

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::input_file::{exact, exact_opt};

use super::cable::pulley::{Pulley, PulleySide};
use super::error::{Error, Result};
use super::input_file::TomlProblem;
use super::robot::{Cable, CableProperties, Gripper, Platform, Robot, TensionLimits};

/// The built-in robots: `(name, TOML text)`. The first is the default everywhere.
pub const BUILTIN_ROBOTS: &[(&str, &str)] = &[
    ("seed8", include_str!("../../../assets/robots/seed8.toml")),
    ("seed6", include_str!("../../../assets/robots/seed6.toml")),
    (
        "ipanema2",
        include_str!("../../../assets/robots/ipanema2.toml"),
    ),
    ("cogiro", include_str!("../../../assets/robots/cogiro.toml")),
];

/// Name of the default robot.
pub const DEFAULT_ROBOT: &str = "seed8";

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    source: String,
    #[serde(default = "default_gravity")]
    #[serde(deserialize_with = "exact")]
    gravity: [f64; 3],
    #[serde(default)]
    #[serde(deserialize_with = "exact")]
    home_position: [f64; 3],
    #[serde(default)]
    payload_mass: f64,
    /// Payload Ixx, Iyy, Izz about its centre of mass, kg·m².
    #[serde(default)]
    #[serde(deserialize_with = "exact")]
    payload_inertia_diagonal: [f64; 3],
    /// Payload Ixy, Ixz, Iyz, kg·m².
    #[serde(default)]
    #[serde(deserialize_with = "exact")]
    payload_inertia_products: [f64; 3],
    #[serde(default)]
    tension_limits: LimitsFile,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    cable_properties: Option<CablePropertiesFile>,
    #[serde(default)]
    platform: PlatformFile,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    gripper: Option<GripperFile>,
    #[serde(rename = "cable", default)]
    cables: Vec<CableFile>,
}

fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LimitsFile {
    #[serde(default)]
    min: f64,
    #[serde(default = "infinity")]
    max: f64,
}

impl Default for LimitsFile {
    fn default() -> Self {
        Self {
            min: 0.0,
            max: f64::INFINITY,
        }
    }
}

fn infinity() -> f64 {
    f64::INFINITY
}

#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlatformFile {
    #[serde(default)]
    mass: f64,
    #[serde(default)]
    #[serde(deserialize_with = "exact")]
    center_of_mass: [f64; 3],
    /// Ixx, Iyy, Izz about the centre of mass, kg·m².
    #[serde(default)]
    #[serde(deserialize_with = "exact")]
    inertia_diagonal: [f64; 3],
    /// Ixy, Ixz, Iyz, kg·m².
    #[serde(default)]
    #[serde(deserialize_with = "exact")]
    inertia_products: [f64; 3],
    /// Box edge lengths for drawing; default: the bounding box of the attachment points.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "exact_opt")]
    size: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "exact_opt")]
    box_center: Option<[f64; 3]>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct GripperFile {
    #[serde(deserialize_with = "exact")]
    finger_size: [f64; 3],
    grip_width: f64,
    #[serde(deserialize_with = "exact")]
    contact_size: [f64; 2],
    #[serde(deserialize_with = "exact")]
    tool_offset: [f64; 3],
    #[serde(default = "one")]
    mu: f64,
    #[serde(default = "one")]
    gamma: f64,
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CableFile {
    #[serde(deserialize_with = "exact")]
    frame_point: [f64; 3],
    #[serde(deserialize_with = "exact")]
    platform_point: [f64; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    tension_min: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    tension_max: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    diameter: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    linear_density: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    axial_stiffness: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    youngs_modulus: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pulley_radius: Option<f64>,
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "exact_opt"
    )]
    pulley_axis: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pulley_side: Option<String>,
}

impl CableFile {
    fn properties(&self) -> CablePropertiesFile {
        CablePropertiesFile {
            diameter: self.diameter,
            linear_density: self.linear_density,
            axial_stiffness: self.axial_stiffness,
            youngs_modulus: self.youngs_modulus,
            pulley_radius: self.pulley_radius,
            pulley_axis: self.pulley_axis,
            pulley_side: self.pulley_side.clone(),
        }
    }
}

/// Cable material keys, as the `[cable_properties]` default or on one `[[cable]]`. `axial_stiffness`
/// (EA, N) or `youngs_modulus` (E, Pa, with the diameter: EA = E π d² / 4), not both. The exit
/// pulley: `pulley_radius` (m), `pulley_axis` (the swivel axis, world, default `[0, 0, 1]`) and
/// `pulley_side` (`over`, default, or `under`: see `core::cable::pulley`).
#[derive(Debug, Default, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CablePropertiesFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    diameter: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    linear_density: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    axial_stiffness: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    youngs_modulus: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pulley_radius: Option<f64>,
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "exact_opt"
    )]
    pulley_axis: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pulley_side: Option<String>,
}

impl CablePropertiesFile {
    /// These keys over `base`; `what` names the place in errors.
    fn apply(&self, base: CableProperties, what: &str) -> Result<CableProperties> {
        let mut p = base;
        if let Some(d) = self.diameter {
            p.diameter = d;
        }
        if let Some(rho) = self.linear_density {
            p.linear_density = rho;
        }
        match (self.axial_stiffness, self.youngs_modulus) {
            (Some(_), Some(_)) => {
                return Err(Error::Invalid(format!(
                    "{what}: give axial_stiffness (EA, N) or youngs_modulus (E, Pa), not both"
                )))
            }
            (Some(ea), None) => p.axial_stiffness = ea,
            (None, Some(e)) => {
                if !(e.is_finite() && e > 0.0) {
                    return Err(Error::Invalid(format!(
                        "{what}: youngs_modulus must be a positive number of Pa, got {e}"
                    )));
                }
                p.axial_stiffness = e * std::f64::consts::PI * p.diameter * p.diameter / 4.0;
            }
            (None, None) => {}
        }
        if self.pulley_radius.is_some() || self.pulley_axis.is_some() || self.pulley_side.is_some()
        {
            let base = p.pulley;
            let radius = match (self.pulley_radius, base) {
                (Some(r), _) => r,
                (None, Some(b)) => b.radius,
                (None, None) => {
                    return Err(Error::Invalid(format!(
                        "{what}: pulley_axis and pulley_side need a pulley_radius"
                    )))
                }
            };
            let axis = self
                .pulley_axis
                .map(v3)
                .or(base.map(|b| b.axis))
                .unwrap_or_else(Vector3::z);
            let side = match &self.pulley_side {
                Some(s) => s
                    .parse::<PulleySide>()
                    .map_err(|e| Error::Invalid(format!("{what}: {e}")))?,
                None => base.map_or(PulleySide::Over, |b| b.side),
            };
            p.pulley = Some(
                Pulley::new(radius, axis, side)
                    .map_err(|e| Error::Invalid(format!("{what}: {e}")))?,
            );
        }
        Ok(p)
    }
}

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn a3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Parses a robot from TOML text; `origin` names the text in errors (a file name, `builtin:seed8`).
pub fn robot_from_toml(text: &str, origin: &str) -> Result<Robot> {
    let file: RobotFile = toml::from_str(text).map_err(|e| {
        let problem = TomlProblem::new(text, &e);
        Error::Model {
            location: Some(match problem.at {
                Some((line, col)) => format!("{origin}, line {line}, column {col}"),
                None => origin.to_string(),
            }),
            message: problem.message,
        }
    })?;
    robot_from_file(file).map_err(|e| match e {
        Error::Model { message, .. } => Error::Model {
            location: Some(origin.to_string()),
            message,
        },
        other => Error::Model {
            location: Some(origin.to_string()),
            message: other.to_string(),
        },
    })
}

fn robot_from_file(f: RobotFile) -> Result<Robot> {
    // The defaults are checked as given, even where every cable overrides them.
    let default_limits = TensionLimits::new(f.tension_limits.min, f.tension_limits.max)
        .map_err(|e| Error::Invalid(format!("[tension_limits]: {e}")))?;
    let default_properties = f
        .cable_properties
        .clone()
        .unwrap_or_default()
        .apply(CableProperties::default(), "[cable_properties]")?;
    let cables: Vec<Cable> = f
        .cables
        .iter()
        .enumerate()
        .map(|(k, c)| {
            Ok(Cable {
                frame_point: v3(c.frame_point),
                platform_point: v3(c.platform_point),
                limits: TensionLimits {
                    min: c.tension_min.unwrap_or(default_limits.min),
                    max: c.tension_max.unwrap_or(default_limits.max),
                },
                properties: c
                    .properties()
                    .apply(default_properties, &format!("cable {}", k + 1))?,
            })
        })
        .collect::<Result<_>>()?;
    let payload_inertia = inertia_matrix(f.payload_inertia_diagonal, f.payload_inertia_products);
    let (size, box_center) = match (f.platform.size, f.platform.box_center) {
        (Some(s), c) => (v3(s), v3(c.unwrap_or_default())),
        (None, c) => {
            let (size, center) = attachment_box(&cables);
            (size, c.map_or(center, v3))
        }
    };
    let robot = Robot {
        name: f.name,
        description: f.description,
        source: f.source,
        cables,
        platform: Platform {
            mass: f.platform.mass,
            center_of_mass: v3(f.platform.center_of_mass),
            inertia: inertia_matrix(f.platform.inertia_diagonal, f.platform.inertia_products),
            size,
            box_center,
        },
        payload_mass: f.payload_mass,
        payload_inertia,
        gravity: v3(f.gravity),
        gripper: f.gripper.map(|g| Gripper {
            finger_size: v3(g.finger_size),
            grip_width: g.grip_width,
            contact_size: g.contact_size,
            tool_offset: v3(g.tool_offset),
            mu: g.mu,
            gamma: g.gamma,
        }),
        home_position: v3(f.home_position),
    };
    robot.validated()
}

/// The symmetric inertia matrix from `[Ixx, Iyy, Izz]` and `[Ixy, Ixz, Iyz]`, kg·m².
fn inertia_matrix(diagonal: [f64; 3], products: [f64; 3]) -> Matrix3<f64> {
    let [ixx, iyy, izz] = diagonal;
    let [ixy, ixz, iyz] = products;
    Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
}

/// `[Ixx, Iyy, Izz]` and `[Ixy, Ixz, Iyz]` of an inertia matrix.
fn inertia_parts(m: &Matrix3<f64>) -> ([f64; 3], [f64; 3]) {
    (
        [m[(0, 0)], m[(1, 1)], m[(2, 2)]],
        [m[(0, 1)], m[(0, 2)], m[(1, 2)]],
    )
}

/// The bounding box of the platform attachment points `(size, centre)`, at least 5 cm thick.
fn attachment_box(cables: &[Cable]) -> (Vector3<f64>, Vector3<f64>) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for c in cables {
        lo = lo.inf(&c.platform_point);
        hi = hi.sup(&c.platform_point);
    }
    if cables.is_empty() || !lo.iter().all(|x| x.is_finite()) {
        return (Vector3::repeat(0.1), Vector3::zeros());
    }
    ((hi - lo).map(|x| x.max(0.05)), (hi + lo) / 2.0)
}

/// Writes a robot as TOML text that [`robot_from_toml`] reads back to the same robot.
pub fn robot_to_toml(robot: &Robot) -> String {
    let p = &robot.platform;
    let (inertia_diagonal, inertia_products) = inertia_parts(&p.inertia);
    let (payload_inertia_diagonal, payload_inertia_products) =
        inertia_parts(&robot.payload_inertia);
    let file = RobotFile {
        name: robot.name.clone(),
        description: robot.description.clone(),
        source: robot.source.clone(),
        gravity: a3(&robot.gravity),
        home_position: a3(&robot.home_position),
        payload_mass: robot.payload_mass,
        payload_inertia_diagonal,
        payload_inertia_products,
        tension_limits: LimitsFile::default(),
        cable_properties: None,
        platform: PlatformFile {
            mass: p.mass,
            center_of_mass: a3(&p.center_of_mass),
            inertia_diagonal,
            inertia_products,
            size: Some(a3(&p.size)),
            box_center: Some(a3(&p.box_center)),
        },
        gripper: robot.gripper.map(|g| GripperFile {
            finger_size: a3(&g.finger_size),
            grip_width: g.grip_width,
            contact_size: g.contact_size,
            tool_offset: a3(&g.tool_offset),
            mu: g.mu,
            gamma: g.gamma,
        }),
        cables: robot
            .cables
            .iter()
            .map(|c| CableFile {
                frame_point: a3(&c.frame_point),
                platform_point: a3(&c.platform_point),
                tension_min: Some(c.limits.min),
                tension_max: Some(c.limits.max),
                diameter: Some(c.properties.diameter),
                linear_density: Some(c.properties.linear_density),
                axial_stiffness: Some(c.properties.axial_stiffness),
                youngs_modulus: None,
                pulley_radius: c.properties.pulley.map(|p| p.radius),
                pulley_axis: c.properties.pulley.map(|p| a3(&p.axis)),
                pulley_side: c.properties.pulley.map(|p| p.side.name().to_string()),
            })
            .collect(),
    };
    // Serialising plain numbers and arrays cannot fail; fall back to an explanatory comment anyway.
    toml::to_string(&file).unwrap_or_else(|e| format!("# could not write robot: {e}\n"))
}

/// One of the built-in robots by name.
pub fn builtin_robot(name: &str) -> Option<Robot> {
    BUILTIN_ROBOTS
        .iter()
        .find(|(n, _)| *n == name)
        .and_then(|(n, text)| robot_from_toml(text, &format!("builtin:{n}")).ok())
}

/// Loads a robot by built-in name, or by path to a TOML file, a CASPR cables `.xml` or a WireX
/// `.wcrfx` file (see [`super::model_import`]).
pub fn load_robot(name_or_path: &str) -> Result<Robot> {
    if let Some(robot) = builtin_robot(name_or_path) {
        return Ok(robot);
    }
    let path = Path::new(name_or_path);
    if path.exists() {
        if let Some(imported) = super::model_import::import_robot(path) {
            return imported;
        }
    }
    if !path.exists() {
        let names: Vec<&str> = BUILTIN_ROBOTS.iter().map(|(n, _)| *n).collect();
        return Err(Error::Invalid(format!(
            "no built-in robot and no file named '{name_or_path}' (built-in robots: {})",
            names.join(", ")
        )));
    }
    let text = crate::input_file::read_text(path, "robot file")?;
    robot_from_toml(&text, &path.display().to_string())
}
