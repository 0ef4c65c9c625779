//! Robot models as JSON: the `robot show --json` document, and back.
//!
//! [`robot_to_json`] writes every field of a [`Robot`] with SI units (an unbounded `tension_max` is
//! `null`); [`robot_from_json`] reads that document back to the same robot, validated. The Python
//! package ships robots to Dask workers as this dict, so the two must round-trip exactly (a test
//! checks every built-in).

use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;
use serde_json::{json, Value};

use super::cable::pulley::Pulley;
use super::error::{Error, Result};
use super::robot::{Cable, CableProperties, Gripper, Platform, Robot, TensionLimits};

fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

fn nums(xs: &[f64]) -> Value {
    Value::Array(xs.iter().map(|&x| num(x)).collect())
}

fn matrix3(m: &Matrix3<f64>) -> Value {
    Value::Array(
        (0..3)
            .map(|i| nums(&[m[(i, 0)], m[(i, 1)], m[(i, 2)]]))
            .collect(),
    )
}

/// The model as the `robot show --json` document.
pub fn robot_to_json(r: &Robot) -> Value {
    json!({
        "name": r.name,
        "description": r.description,
        "source": r.source,
        "gravity": nums(r.gravity.as_slice()),
        "home_position": nums(r.home_position.as_slice()),
        "payload_mass": num(r.payload_mass),
        "payload_inertia": matrix3(&r.payload_inertia),
        "platform": {
            "mass": num(r.platform.mass),
            "center_of_mass": nums(r.platform.center_of_mass.as_slice()),
            "inertia": matrix3(&r.platform.inertia),
            "size": nums(r.platform.size.as_slice()),
            "box_center": nums(r.platform.box_center.as_slice()),
        },
        "cables": r.cables.iter().map(|c| json!({
            "frame_point": nums(c.frame_point.as_slice()),
            "platform_point": nums(c.platform_point.as_slice()),
            "tension_min": num(c.limits.min),
            "tension_max": num(c.limits.max),
            "diameter": num(c.properties.diameter),
            "linear_density": num(c.properties.linear_density),
            "axial_stiffness": num(c.properties.axial_stiffness),
            "pulley": c.properties.pulley.map(|p| json!({
                "radius": num(p.radius),
                "axis": nums(p.axis.as_slice()),
                "side": p.side.name(),
            })),
        })).collect::<Vec<_>>(),
        "gripper": r.gripper.map(|g| json!({
            "finger_size": nums(g.finger_size.as_slice()),
            "grip_width": num(g.grip_width),
            "contact_size": nums(&g.contact_size),
            "tool_offset": nums(g.tool_offset.as_slice()),
            "mu": num(g.mu),
            "gamma": num(g.gamma),
        })),
    })
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotDoc {
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    source: String,
    gravity: [f64; 3],
    home_position: [f64; 3],
    payload_mass: f64,
    #[serde(default)]
    payload_inertia: Option<[[f64; 3]; 3]>,
    platform: PlatformDoc,
    cables: Vec<CableDoc>,
    #[serde(default)]
    gripper: Option<GripperDoc>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlatformDoc {
    mass: f64,
    center_of_mass: [f64; 3],
    #[serde(default)]
    inertia: Option<[[f64; 3]; 3]>,
    size: [f64; 3],
    #[serde(default)]
    box_center: Option<[f64; 3]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CableDoc {
    frame_point: [f64; 3],
    platform_point: [f64; 3],
    tension_min: f64,
    /// `null` (or absent) for an unbounded cable.
    #[serde(default)]
    tension_max: Option<f64>,
    #[serde(default)]
    diameter: Option<f64>,
    #[serde(default)]
    linear_density: Option<f64>,
    #[serde(default)]
    axial_stiffness: Option<f64>,
    #[serde(default)]
    pulley: Option<PulleyDoc>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PulleyDoc {
    radius: f64,
    axis: [f64; 3],
    side: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GripperDoc {
    finger_size: [f64; 3],
    grip_width: f64,
    contact_size: [f64; 2],
    tool_offset: [f64; 3],
    mu: f64,
    gamma: f64,
}

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn m3(rows: Option<[[f64; 3]; 3]>) -> Matrix3<f64> {
    rows.map_or_else(Matrix3::zeros, |r| Matrix3::from_fn(|i, j| r[i][j]))
}

/// Reads a `robot show --json` document back into a validated [`Robot`].
pub fn robot_from_json(value: &Value) -> Result<Robot> {
    let doc = RobotDoc::deserialize(value).map_err(|e| Error::Model {
        location: Some("robot dict".into()),
        message: e.to_string(),
    })?;
    let defaults = CableProperties::default();
    let mut pulleys = Vec::with_capacity(doc.cables.len());
    for (k, c) in doc.cables.iter().enumerate() {
        let bad = |e: Error| Error::Model {
            location: Some("robot dict".into()),
            message: format!("cable {}: {e}", k + 1),
        };
        pulleys.push(match &c.pulley {
            Some(p) => {
                Some(Pulley::new(p.radius, v3(p.axis), p.side.parse().map_err(bad)?).map_err(bad)?)
            }
            None => None,
        });
    }
    let robot = Robot {
        name: doc.name,
        description: doc.description,
        source: doc.source,
        cables: doc
            .cables
            .iter()
            .zip(pulleys)
            .map(|(c, pulley)| Cable {
                frame_point: v3(c.frame_point),
                platform_point: v3(c.platform_point),
                limits: TensionLimits {
                    min: c.tension_min,
                    max: c.tension_max.unwrap_or(f64::INFINITY),
                },
                properties: CableProperties {
                    diameter: c.diameter.unwrap_or(defaults.diameter),
                    linear_density: c.linear_density.unwrap_or(defaults.linear_density),
                    axial_stiffness: c.axial_stiffness.unwrap_or(defaults.axial_stiffness),
                    pulley,
                },
            })
            .collect(),
        platform: Platform {
            mass: doc.platform.mass,
            center_of_mass: v3(doc.platform.center_of_mass),
            inertia: m3(doc.platform.inertia),
            size: v3(doc.platform.size),
            box_center: doc.platform.box_center.map_or_else(Vector3::zeros, v3),
        },
        payload_mass: doc.payload_mass,
        payload_inertia: m3(doc.payload_inertia),
        gravity: v3(doc.gravity),
        gripper: doc.gripper.map(|g| Gripper {
            finger_size: v3(g.finger_size),
            grip_width: g.grip_width,
            contact_size: g.contact_size,
            tool_offset: v3(g.tool_offset),
            mu: g.mu,
            gamma: g.gamma,
        }),
        home_position: v3(doc.home_position),
    };
    robot.validated().map_err(|e| match e {
        Error::Model { message, .. } => Error::Model {
            location: Some("robot dict".into()),
            message,
        },
        other => other,
    })
}
