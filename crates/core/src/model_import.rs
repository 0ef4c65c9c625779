//! Import of robot models from the two research tools CDPR people use most.
//!
//! - **CASPR** (`<robot>_cables.xml`, optionally with `<robot>_bodies.xml` beside it): the cable
//!   set named by `default_cable_set` (or the first); per cable the attachment on link 0 is the
//!   frame exit point `u_i`, the one on link 1 the platform point `s_i`, and `force_min` /
//!   `force_max` the tension limits. The bodies file gives the platform's mass, centre of mass,
//!   inertia and `q_initial` (its first three numbers become the home position).
//! - **WireX / WireLib** (`.wcrfx`): each `<chain>` has a `base` (frame point) and a `platform`
//!   point in m; the platform's `mass` and `centerofgravity`; the application's
//!   `min_cable_load` / `max_cable_load` become the tension limits; a base's `radius` is its exit
//!   pulley (swivel axis: the base frame's z axis) and the `<cable>` element's `weight`,
//!   `radius` and `elasticity` the cable material.
//!
//! CASPR's `cable_ideal` cables carry no material or pulley data (the published IPAnema 2,
//! CoGiRo and SEGESTA files have only `force_min` / `force_max`): they get the default material.
//!
//! Both give a [`Robot`] that is validated like a TOML model; errors name the file and what is
//! missing or malformed.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use roxmltree::{Document, Node};

use super::cable::pulley::{Pulley, PulleySide};
use super::error::{Error, Result};
use super::robot::{Cable, CableProperties, Platform, Robot, TensionLimits};

fn err(origin: &str, message: impl Into<String>) -> Error {
    Error::Model {
        location: Some(origin.to_string()),
        message: message.into(),
    }
}

fn parse_doc<'a>(text: &'a str, origin: &str) -> Result<Document<'a>> {
    crate::input_file::check_xml_depth(text, origin)?;
    // CASPR's files declare a DTD (`<!DOCTYPE cables SYSTEM ...>`); it is not fetched or used.
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    Document::parse_with_options(text, options)
        .map_err(|e| err(origin, format!("not valid XML: {e}")))
}

/// A finite number (NaN and infinities are refused: no published file writes them, and a
/// default must never stand in for a value that is there).
fn number(text: &str, origin: &str, what: &str) -> Result<f64> {
    let t = text.trim();
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(err(origin, format!("{what}: '{t}' is not a finite number"))),
        Err(_) => Err(err(origin, format!("{what}: '{t}' is not a number"))),
    }
}

/// A WireX quantity where 0 means "not given" (the writer puts 0 in every unset field): `None`
/// for 0, the value when positive, an error when negative.
fn unset_or_positive(v: f64, origin: &str, what: &str) -> Result<Option<f64>> {
    if v < 0.0 {
        return Err(err(
            origin,
            format!("{what} must be positive (0: not given), got {v}"),
        ));
    }
    Ok((v > 0.0).then_some(v))
}

fn numbers(text: &str, origin: &str, what: &str) -> Result<Vec<f64>> {
    text.split_whitespace()
        .map(|t| number(t, origin, what))
        .collect()
}

fn vec3(text: &str, origin: &str, what: &str) -> Result<Vector3<f64>> {
    let v = numbers(text, origin, what)?;
    if v.len() != 3 {
        return Err(err(
            origin,
            format!("{what} needs 3 numbers, got {}", v.len()),
        ));
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}

fn child<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|c| c.has_tag_name(name))
}

/// The text of child `name`: all its text, with comments and processing instructions left out
/// (`2<!-- x -->50` is `250`, as XML defines an element's character data).
fn child_text(node: Node<'_, '_>, name: &str) -> Option<String> {
    child(node, name).map(|c| {
        c.descendants()
            .filter(|d| d.is_text())
            .filter_map(|d| d.text())
            .collect()
    })
}

fn stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "imported".into())
}

/// The robot an importer builds: what the file gave, plus what neither format carries (no
/// payload, standard gravity along −z, no gripper).
fn imported_robot(
    name: &str,
    format: &str,
    origin: &str,
    cables: Vec<Cable>,
    platform: Platform,
    home_position: Vector3<f64>,
) -> Robot {
    Robot {
        name: name.to_string(),
        description: format!("imported from {format} ({} cables)", cables.len()),
        source: origin.to_string(),
        cables,
        platform,
        payload_mass: 0.0,
        payload_inertia: Matrix3::zeros(),
        gravity: Vector3::new(0.0, 0.0, -9.81),
        gripper: None,
        home_position,
    }
}

fn platform_from_cables(cables: &[Cable]) -> Platform {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for c in cables {
        lo = lo.inf(&c.platform_point);
        hi = hi.sup(&c.platform_point);
    }
    let (size, box_center) = if cables.is_empty() {
        (Vector3::repeat(0.1), Vector3::zeros())
    } else {
        ((hi - lo).map(|x| x.max(0.05)), (hi + lo) / 2.0)
    };
    Platform {
        mass: 0.0,
        center_of_mass: Vector3::zeros(),
        inertia: Matrix3::zeros(),
        size,
        box_center,
    }
}

/// A robot from CASPR's cables XML text and, optionally, its bodies XML text.
pub fn robot_from_caspr(
    name: &str,
    cables_xml: &str,
    bodies_xml: Option<&str>,
    origin: &str,
) -> Result<Robot> {
    let doc = parse_doc(cables_xml, origin)?;
    let root = doc.root_element();
    if !root.has_tag_name("cables") {
        return Err(err(
            origin,
            "a CASPR cables file has a <cables> root element",
        ));
    }
    let wanted = root.attribute("default_cable_set");
    let sets: Vec<Node> = root
        .children()
        .filter(|c| c.has_tag_name("cable_set"))
        .collect();
    let set = match wanted {
        Some(w) => sets
            .iter()
            .find(|s| s.attribute("id") == Some(w))
            .ok_or_else(|| {
                let ids: Vec<&str> = sets.iter().filter_map(|s| s.attribute("id")).collect();
                err(
                    origin,
                    format!(
                        "default_cable_set '{w}' names no <cable_set> (the file has: {})",
                        if ids.is_empty() {
                            "none".to_string()
                        } else {
                            ids.join(", ")
                        }
                    ),
                )
            })?,
        None => sets
            .first()
            .ok_or_else(|| err(origin, "no <cable_set> in the file"))?,
    };
    let mut cables = Vec::new();
    for (k, cable) in set
        .children()
        .filter(|c| c.is_element() && c.tag_name().name().starts_with("cable_"))
        .enumerate()
    {
        let i = k + 1;
        let props = child(cable, "properties");
        let limit = |tag: &str, default: f64| -> Result<f64> {
            match props.and_then(|p| child_text(p, tag)) {
                Some(t) => number(&t, origin, &format!("cable {i}: {tag}")),
                None => Ok(default),
            }
        };
        let limits = TensionLimits {
            min: limit("force_min", 0.0)?,
            max: limit("force_max", f64::INFINITY)?,
        };
        let mut frame_point = None;
        let mut platform_point = None;
        let attachments = child(cable, "attachments")
            .ok_or_else(|| err(origin, format!("cable {i} has no <attachments>")))?;
        for a in attachments
            .children()
            .filter(|c| c.has_tag_name("attachment"))
        {
            let link = child_text(a, "link");
            let loc = child_text(a, "location").ok_or_else(|| {
                err(
                    origin,
                    format!("cable {i}: an attachment has no <location>"),
                )
            })?;
            let p = vec3(&loc, origin, &format!("cable {i} location"))?;
            let slot = match link.as_deref().map(str::trim) {
                Some("0") => &mut frame_point,
                Some("1") => &mut platform_point,
                other => {
                    return Err(err(
                        origin,
                        format!("cable {i}: attachment on link {other:?}; only single-body robots (links 0 and 1) are supported"),
                    ))
                }
            };
            if slot.replace(p).is_some() {
                return Err(err(
                    origin,
                    format!(
                        "cable {i} has two attachments on link {}; give one on link 0 (frame) and one on link 1 (platform)",
                        link.as_deref().map_or("", str::trim)
                    ),
                ));
            }
        }
        let (Some(frame_point), Some(platform_point)) = (frame_point, platform_point) else {
            return Err(err(
                origin,
                format!("cable {i} needs attachments on link 0 (frame) and link 1 (platform)"),
            ));
        };
        cables.push(Cable {
            frame_point,
            platform_point,
            limits,
            properties: CableProperties::default(),
        });
    }
    let mut platform = platform_from_cables(&cables);
    let mut home = None;
    if let Some(text) = bodies_xml {
        let bdoc = parse_doc(text, origin)?;
        if let Some(link) = bdoc.descendants().find(|n| n.has_tag_name("link_rigid")) {
            if let Some(phys) = child(link, "physical") {
                if let Some(m) = child_text(phys, "mass") {
                    platform.mass = number(&m, origin, "bodies: mass")?;
                }
                if let Some(c) = child_text(phys, "com_location") {
                    platform.center_of_mass = vec3(&c, origin, "bodies: com_location")?;
                }
                if let Some(inertia) = child(phys, "inertia") {
                    let get = |tag: &str| -> Result<f64> {
                        child_text(inertia, tag)
                            .map_or(Ok(0.0), |t| number(&t, origin, &format!("bodies: {tag}")))
                    };
                    let (ixx, iyy, izz) = (get("Ixx")?, get("Iyy")?, get("Izz")?);
                    let (ixy, ixz, iyz) = (get("Ixy")?, get("Ixz")?, get("Iyz")?);
                    platform.inertia = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
                }
            }
            if let Some(joint) = child(link, "joint") {
                if let Some(q) = joint.attribute("q_initial") {
                    let q = numbers(q, origin, "bodies: q_initial")?;
                    // The joint's coordinates: 3 positions, then 3 Euler angles or a quaternion.
                    let kind = joint.attribute("type").unwrap_or("SPATIAL_EULER_XYZ");
                    let expected = match kind {
                        "TRANSLATIONAL_XYZ" => 3,
                        "SPATIAL_QUATERNION" => 7,
                        k if k.starts_with("SPATIAL_EULER") => 6,
                        other => {
                            return Err(err(
                                origin,
                                format!("bodies: joint type '{other}' is not supported (SPATIAL_EULER_XYZ, SPATIAL_QUATERNION, TRANSLATIONAL_XYZ)"),
                            ))
                        }
                    };
                    if q.len() != expected {
                        return Err(err(
                            origin,
                            format!(
                                "bodies: q_initial of a {kind} joint needs {expected} numbers, got {}",
                                q.len()
                            ),
                        ));
                    }
                    home = Some(Vector3::new(q[0], q[1], q[2]));
                }
            }
        }
    }
    let mut robot = imported_robot(
        name,
        "CASPR",
        origin,
        cables,
        platform,
        home.unwrap_or_default(),
    );
    if home.is_none() && !robot.cables.is_empty() {
        // No start pose in the files: the middle of the frame's box (floor to top), as for WireX.
        let (lo, hi) = robot.frame_bounds();
        robot.home_position = (lo + hi) / 2.0;
        robot.description += "; no q_initial: home position at the centre of the frame's box";
    }
    robot.validated().map_err(|e| match e {
        Error::Model { message, .. } => err(origin, message),
        other => other,
    })
}

/// A robot from a WireX `.wcrfx` file's text.
pub fn robot_from_wirex(name: &str, text: &str, origin: &str) -> Result<Robot> {
    let doc = parse_doc(text, origin)?;
    let robot = doc
        .descendants()
        .find(|n| n.has_tag_name("robot"))
        .ok_or_else(|| err(origin, "no <robot> element"))?;
    let attr = |node: Node, key: &str, what: &str| -> Result<f64> {
        let t = node
            .attribute(key)
            .ok_or_else(|| err(origin, format!("{what}: no attribute '{key}'")))?;
        number(t, origin, &format!("{what}: {key}"))
    };
    let point = |node: Node, what: &str| -> Result<Vector3<f64>> {
        Ok(Vector3::new(
            attr(node, "x", what)?,
            attr(node, "y", what)?,
            attr(node, "z", what)?,
        ))
    };
    let app = robot.descendants().find(|n| n.has_tag_name("application"));
    // An attribute that is there must be a number; one that is not takes the default.
    let opt_attr = |node: Option<Node>, key: &str, what: &str| -> Result<Option<f64>> {
        match node.and_then(|a| a.attribute(key)) {
            Some(_) => node.map(|n| attr(n, key, what)).transpose(),
            None => Ok(None),
        }
    };
    let limits = TensionLimits {
        min: opt_attr(app, "min_cable_load", "application")?.unwrap_or(0.0),
        max: opt_attr(app, "max_cable_load", "application")?.unwrap_or(f64::INFINITY),
    };
    // A winch's `f_max` (0: not given) also bounds the tension of every chain it drives.
    let winch_f_max = |winch: &str| -> Result<Option<f64>> {
        let Some(w) = doc
            .descendants()
            .find(|n| n.has_tag_name("winch") && n.attribute("name") == Some(winch))
        else {
            return Ok(None);
        };
        let what = format!("winch '{winch}' cable: f_max");
        match opt_attr(child(w, "cable"), "f_max", &what)? {
            Some(f) => unset_or_positive(f, origin, &what),
            None => Ok(None),
        }
    };
    // The orientation a11…a33 of a base or platform frame: nine numbers forming a rotation.
    let orientation = |node: Node, what: &str| -> Result<()> {
        let mut m = Matrix3::identity();
        for r in 0..3 {
            for c in 0..3 {
                if let Some(v) = opt_attr(Some(node), &format!("a{}{}", r + 1, c + 1), what)? {
                    m[(r, c)] = v;
                }
            }
        }
        let off = (m.transpose() * m - Matrix3::identity()).abs().max();
        if !(off <= 1e-3 && m.determinant() > 0.0) {
            return Err(err(
                origin,
                format!("{what}: a11…a33 must form a rotation matrix (orthonormal, determinant 1)"),
            ));
        }
        Ok(())
    };
    let properties = wirex_cable_properties(&doc, origin)?;
    let mut cables = Vec::new();
    for (k, chain) in robot
        .descendants()
        .filter(|n| n.has_tag_name("chain"))
        .enumerate()
    {
        let i = k + 1;
        let base =
            child(chain, "base").ok_or_else(|| err(origin, format!("chain {i} has no <base>")))?;
        let plat = child(chain, "platform")
            .ok_or_else(|| err(origin, format!("chain {i} has no <platform>")))?;
        let mut properties = properties;
        // The base's `radius` is the exit pulley's; its swivel axis is the base frame's z axis
        // (the third column a13, a23, a33 of its orientation; vertical when absent).
        if let Some(r) = base.attribute("radius") {
            let what = format!("chain {i} base: radius");
            let radius = number(r, origin, &what)?;
            if unset_or_positive(radius, origin, &what)?.is_some() {
                let column = |key: &str, default: f64| -> Result<f64> {
                    base.attribute(key)
                        .map_or(Ok(default), |_| attr(base, key, &format!("chain {i} base")))
                };
                let axis = Vector3::new(
                    column("a13", 0.0)?,
                    column("a23", 0.0)?,
                    column("a33", 1.0)?,
                );
                properties.pulley = Some(
                    Pulley::new(radius, axis, PulleySide::Over)
                        .map_err(|e| err(origin, format!("chain {i} base: {e}")))?,
                );
            }
        }
        orientation(base, &format!("chain {i} base"))?;
        orientation(plat, &format!("chain {i} platform"))?;
        let mut limits = limits;
        if let Some(f) = chain
            .attribute("winchtype")
            .map(winch_f_max)
            .transpose()?
            .flatten()
        {
            limits.max = limits.max.min(f);
        }
        cables.push(Cable {
            frame_point: point(base, &format!("chain {i} base"))?,
            platform_point: point(plat, &format!("chain {i} platform"))?,
            limits,
            properties,
        });
    }
    let mut platform = platform_from_cables(&cables);
    if let Some(p) = robot.children().find(|n| n.has_tag_name("platform")) {
        if p.attribute("mass").is_some() {
            platform.mass = attr(p, "mass", "platform")?;
        }
        if let Some(cog) = child(p, "centerofgravity") {
            platform.center_of_mass = point(cog, "platform centerofgravity")?;
        }
        if let Some(t) = child(p, "inertiatensor") {
            platform.inertia = wirex_inertia(t, &opt_attr)?;
        }
    }
    let mut robot = imported_robot(name, "WireX", origin, cables, platform, Vector3::zeros());
    // The application's load is the payload (a point mass at the platform origin).
    if let Some(m) = opt_attr(app, "load_mass", "application")? {
        robot.payload_mass = m;
    }
    // WireX files carry no start pose: the middle of the frame's box (floor to top) is one.
    if !robot.cables.is_empty() {
        let (lo, hi) = robot.frame_bounds();
        robot.home_position = (lo + hi) / 2.0;
    }
    robot.validated().map_err(|e| match e {
        Error::Model { message, .. } => err(origin, message),
        other => other,
    })
}

/// The cable material of a WireX file's `<cable>` element (the one after `<robot>`): `weight` is
/// the linear density (kg/m), `radius` the cable's radius (m; the diameter is twice it) and
/// `elasticity` Young's modulus (Pa), so EA = E π radius². What it lacks stays at the default
/// (6 mm Dyneema); with no `<cable>` element the default is used.
fn wirex_cable_properties(doc: &Document, origin: &str) -> Result<CableProperties> {
    let mut p = CableProperties::default();
    let Some(cable) = doc
        .root_element()
        .children()
        .find(|n| n.has_tag_name("cable"))
    else {
        return Ok(p);
    };
    // 0 is WireX's "not given"; a negative value or NaN is an error, never the default.
    let get = |key: &str| -> Result<Option<f64>> {
        let what = format!("cable: {key}");
        cable.attribute(key).map_or(Ok(None), |t| {
            unset_or_positive(number(t, origin, &what)?, origin, &what)
        })
    };
    if let Some(w) = get("weight")? {
        p.linear_density = w;
    }
    let elasticity = get("elasticity")?;
    if let Some(r) = get("radius")? {
        p.diameter = 2.0 * r;
        if let Some(e) = elasticity {
            p.axial_stiffness = e * std::f64::consts::PI * r * r;
        }
    }
    p.validate(1).map_err(|e| err(origin, e.to_string()))?;
    Ok(p)
}

/// The platform inertia of a WireX `<inertiatensor>` (kg·m², about the centre of gravity):
/// `Ixx Iyy Izz Ixy Ixz Iyz`. The published files give `Ixx` alone: a missing diagonal moment takes
/// the mean of those given (so `Ixx="14"` reads as 14 kg·m² about every axis), a missing product 0.
// `opt_attr` is the importer's reader of an optional numeric attribute (node, key, what).
#[allow(clippy::type_complexity)]
fn wirex_inertia<'a, 'i>(
    t: Node<'a, 'i>,
    opt_attr: &dyn Fn(Option<Node<'a, 'i>>, &str, &str) -> Result<Option<f64>>,
) -> Result<Matrix3<f64>> {
    let get = |k: &str| opt_attr(Some(t), k, "platform inertiatensor");
    let diagonal = [get("Ixx")?, get("Iyy")?, get("Izz")?];
    let given: Vec<f64> = diagonal.iter().flatten().copied().collect();
    let mean = if given.is_empty() {
        0.0
    } else {
        given.iter().sum::<f64>() / given.len() as f64
    };
    let [ixx, iyy, izz] = diagonal.map(|d| d.unwrap_or(mean));
    let (ixy, ixz, iyz) = (
        get("Ixy")?.unwrap_or(0.0),
        get("Ixz")?.unwrap_or(0.0),
        get("Iyz")?.unwrap_or(0.0),
    );
    Ok(Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz))
}

/// Loads a CASPR (`.xml`) or WireX (`.wcrfx`) file; `None` when the extension is neither.
/// For `<robot>_cables.xml`, a `<robot>_bodies.xml` beside it is read too when it exists.
pub fn import_robot(path: &Path) -> Option<Result<Robot>> {
    let ext = path.extension()?.to_str()?.to_ascii_lowercase();
    if ext != "xml" && ext != "wcrfx" {
        return None;
    }
    let origin = path.display().to_string();
    let read = |p: &Path| crate::input_file::read_text(p, "model file");
    Some((|| {
        let text = read(path)?;
        if ext == "wcrfx" {
            return robot_from_wirex(&stem(path), &text, &origin);
        }
        let stem_name = stem(path);
        let (name, bodies) = match stem_name.strip_suffix("_cables") {
            Some(base) => {
                let bodies_path = path.with_file_name(format!("{base}_bodies.xml"));
                let bodies = if bodies_path.exists() {
                    Some(read(&bodies_path)?)
                } else {
                    None
                };
                (base.to_string(), bodies)
            }
            None => (stem_name, None),
        };
        robot_from_caspr(&name, &text, bodies.as_deref(), &origin)
    })())
}
