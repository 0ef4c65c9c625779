//! CASPR and WireX import, on small fixtures of our own in those formats.

use cdpr::core::model_file::load_robot;
use cdpr::core::model_import::{robot_from_caspr, robot_from_wirex};

fn corners() -> Vec<([f64; 3], [f64; 3])> {
    // Eight cables of a 4 × 4 × 3 m frame to the corners of a 0.4 m cube (crossed like seed8).
    let mut v = Vec::new();
    for (k, (x, y)) in [(-2.0f64, -2.0f64), (2.0, -2.0), (2.0, 2.0), (-2.0, 2.0)]
        .iter()
        .enumerate()
    {
        for (j, z) in [0.0, 3.0].iter().enumerate() {
            let s = if (k + j) % 2 == 0 { 0.2 } else { -0.2 };
            v.push(([*x, *y, *z], [-x.signum() * 0.2, -y.signum() * 0.2, s]));
        }
    }
    v
}

pub fn caspr_cables() -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<!DOCTYPE cables SYSTEM \"cables.dtd\">\n<cables default_cable_set=\"b\">\n<cable_set id=\"a\"></cable_set>\n<cable_set id=\"b\">\n",
    );
    for (i, (u, p)) in corners().iter().enumerate() {
        s += &format!(
            "<cable_ideal name=\"cable {}\" attachment_reference=\"joint\"><properties><force_min>5</force_min><force_max>500</force_max></properties><attachments><attachment><link>0</link><location>{} {} {}</location></attachment><attachment><link>1</link><location>{} {} {}</location></attachment></attachments></cable_ideal>\n",
            i + 1, u[0], u[1], u[2], p[0], p[1], p[2]
        );
    }
    s + "</cable_set>\n</cables>\n"
}

pub const BODIES: &str = r#"<?xml version="1.0"?>
<bodies_system><links><link_rigid num="1" name="p">
<joint type="SPATIAL_EULER_XYZ" q_initial="0.1 0.2 1.5 0 0 0"/>
<physical><mass>12.5</mass><com_location>0.0 0.0 0.1</com_location>
<inertia ref="com"><Ixx>1.0</Ixx><Iyy>2.0</Iyy><Izz>3.0</Izz><Ixy>0.0</Ixy><Ixz>0.0</Ixz><Iyz>0.0</Iyz></inertia>
</physical></link_rigid></links></bodies_system>"#;

#[test]
fn caspr_cables_and_bodies_become_a_robot() {
    let r = robot_from_caspr(
        "fixture",
        &caspr_cables(),
        Some(BODIES),
        "fixture_cables.xml",
    )
    .expect("import");
    assert_eq!(r.n_cables(), 8);
    assert_eq!(r.cables[0].frame_point.as_slice(), &corners()[0].0);
    assert_eq!(r.cables[7].platform_point.as_slice(), &corners()[7].1);
    assert_eq!(
        (r.cables[3].limits.min, r.cables[3].limits.max),
        (5.0, 500.0)
    );
    assert_eq!(r.platform.mass, 12.5);
    assert_eq!(r.platform.center_of_mass.z, 0.1);
    assert_eq!(r.platform.inertia[(2, 2)], 3.0);
    assert_eq!(r.home_position.as_slice(), &[0.1, 0.2, 1.5]);
}

/// A WireX file of the fixture robot: chains with orientations, platform with inertia, the
/// application's load and limits, and a winch whose f_max (600 N) is below the application's.
pub fn wirex_text() -> String {
    let mut s = String::from("<models version=\"0.31\"><robot name=\"w\"><geometry>\n");
    let rot =
        "a11=\"1\" a21=\"0\" a31=\"0\" a12=\"0\" a22=\"1\" a32=\"0\" a13=\"0\" a23=\"0\" a33=\"1\"";
    for (i, (u, p)) in corners().iter().enumerate() {
        let winch = if i < 4 { "W" } else { "none" };
        s += &format!(
            "<chain id=\"{}\" winchtype=\"{winch}\"><base x=\"{}\" y=\"{}\" z=\"{}\" {rot} radius=\"0.1\"/><platform x=\"{}\" y=\"{}\" z=\"{}\" {rot}/></chain>\n",
            i + 1, u[0], u[1], u[2], p[0], p[1], p[2]
        );
    }
    s += "</geometry><platform mass=\"7\"><inertiatensor Ixx=\"2\"/><centerofgravity x=\"0\" y=\"0\" z=\"0.05\"/></platform><application min_cable_load=\"10\" max_cable_load=\"900\" load_mass=\"3\"/></robot>";
    s += "<winch name=\"W\"><cable nr_cables=\"1\" f_max=\"600\"/></winch></models>";
    s
}

#[test]
fn wirex_chains_become_a_robot() {
    let r = robot_from_wirex("w", &wirex_text(), "w.wcrfx").expect("import");
    assert_eq!(r.n_cables(), 8);
    assert_eq!(r.platform.mass, 7.0);
    assert_eq!(
        (r.cables[5].limits.min, r.cables[5].limits.max),
        (10.0, 900.0)
    );
    // The winch's f_max bounds the chains it drives.
    assert_eq!(
        (r.cables[2].limits.min, r.cables[2].limits.max),
        (10.0, 600.0)
    );
    assert_eq!(r.home_position.as_slice(), &[0.0, 0.0, 1.5]);
    // Ixx alone: isotropic; the application's load is the payload.
    assert_eq!(r.platform.inertia, nalgebra::Matrix3::identity() * 2.0);
    assert_eq!(r.payload_mass, 3.0);
}

#[test]
fn wirex_refuses_garbage_orientations_and_negative_loads() {
    let e = robot_from_wirex(
        "w",
        &wirex_text().replacen("a22=\"1\"", "a22=\"x\"", 1),
        "w.wcrfx",
    )
    .expect_err("garbage a22")
    .to_string();
    assert!(e.contains("chain 1 base") && e.contains("a22"), "{e}");
    let e = robot_from_wirex(
        "w",
        &wirex_text().replacen("a22=\"1\"", "a22=\"3\"", 1),
        "w.wcrfx",
    )
    .expect_err("not a rotation")
    .to_string();
    assert!(e.contains("rotation matrix"), "{e}");
    let e = robot_from_wirex(
        "w",
        &wirex_text().replace("min_cable_load=\"10\"", "min_cable_load=\"-1\""),
        "w.wcrfx",
    )
    .expect_err("negative minimum")
    .to_string();
    assert!(e.contains("cannot push"), "{e}");
    let e = robot_from_wirex(
        "w",
        &wirex_text().replace("load_mass=\"3\"", "load_mass=\"lots\""),
        "w.wcrfx",
    )
    .expect_err("garbage load")
    .to_string();
    assert!(e.contains("load_mass"), "{e}");
}

#[test]
fn caspr_comments_duplicates_q_initial_and_home() {
    // A comment inside a number is not a separator: 2<!-- x -->50 is 250.
    let text = caspr_cables().replacen(
        "<force_max>500</force_max>",
        "<force_max>2<!-- x -->50</force_max>",
        1,
    );
    let r = robot_from_caspr("f", &text, Some(BODIES), "f.xml").expect("import");
    assert_eq!(r.cables[0].limits.max, 250.0);
    // A second link-1 attachment is an error, not a silent winner.
    let dup = caspr_cables().replacen(
        "</attachments>",
        "<attachment><link>1</link><location>0 0 0</location></attachment></attachments>",
        1,
    );
    let e = robot_from_caspr("f", &dup, None, "f.xml")
        .expect_err("duplicate")
        .to_string();
    assert!(e.contains("cable 1 has two attachments on link 1"), "{e}");
    let short = BODIES.replace(
        "q_initial=\"0.1 0.2 1.5 0 0 0\"",
        "q_initial=\"0.1 0.2 1.5\"",
    );
    let e = robot_from_caspr("f", &caspr_cables(), Some(&short), "f.xml")
        .expect_err("q_initial")
        .to_string();
    assert!(
        e.contains("q_initial") && e.contains("needs 6 numbers, got 3"),
        "{e}"
    );
    // Without a bodies file: the centre of the frame's box (0..3 m high), said in the description.
    let r = robot_from_caspr("f", &caspr_cables(), None, "f.xml").expect("import");
    assert_eq!(r.home_position.as_slice(), &[0.0, 0.0, 1.5]);
    assert!(
        r.description.contains("centre of the frame's box"),
        "{}",
        r.description
    );
    let neg = caspr_cables().replacen("<force_min>5</force_min>", "<force_min>-1</force_min>", 1);
    let e = robot_from_caspr("f", &neg, None, "f.xml")
        .expect_err("negative")
        .to_string();
    assert!(e.contains("cable 1") && e.contains("cannot push"), "{e}");
}

#[test]
fn import_errors_name_the_problem_and_files_load_by_extension() {
    let bad = caspr_cables().replacen(
        "<location>-2 -2 0</location>",
        "<location>-2 x 0</location>",
        1,
    );
    let e = robot_from_caspr("f", &bad, None, "f.xml")
        .expect_err("bad number")
        .to_string();
    assert!(
        e.contains("cable 1") && e.contains("'x' is not a number"),
        "{e}"
    );
    let e = robot_from_caspr("f", "<cables><cable_set/>", None, "f.xml")
        .expect_err("bad xml")
        .to_string();
    assert!(e.contains("not valid XML"), "{e}");
    let six = caspr_cables()
        .split("<cable_ideal")
        .take(6)
        .collect::<Vec<_>>()
        .join("<cable_ideal")
        + "</cable_set></cables>";
    let e = robot_from_caspr("f", &six, None, "f.xml")
        .expect_err("5 cables")
        .to_string();
    assert!(e.contains("5 cables"), "{e}");
    let dir = tempfile::tempdir().expect("dir");
    let cables = dir.path().join("fix_cables.xml");
    std::fs::write(&cables, caspr_cables()).expect("write");
    std::fs::write(dir.path().join("fix_bodies.xml"), BODIES).expect("write");
    let r = load_robot(&cables.to_string_lossy()).expect("load by extension");
    assert_eq!((r.name.as_str(), r.platform.mass), ("fix", 12.5));
}

/// Issue #23 item 7, the class: a value that is there is used or refused, never replaced by a
/// default. Every numeric attribute of the WireX fixture set to NaN is refused naming it; the
/// quantities where WireX writes 0 for "not given" (a base's pulley radius, a winch's f_max, the
/// cable's weight, radius and elasticity) refuse a negative value and treat 0 as unset; a CASPR
/// `default_cable_set` naming no set and a TOML `[tension_limits]` default that no cable uses
/// are refused all the same.
#[test]
fn no_default_stands_in_for_a_bad_value() {
    let cable = "<cable name=\"c\" elasticity=\"1e11\" radius=\"0.003\" weight=\"0.02\"/>";
    let text = wirex_text().replacen("<winch ", &format!("{cable}<winch "), 1);
    let base = robot_from_wirex("w", &text, "w.wcrfx").expect("the fixture with a cable");
    let ea = base.cables[0].properties.axial_stiffness;
    assert!(
        (ea - 1e11 * std::f64::consts::PI * 0.003f64.powi(2)).abs() < 1e-3,
        "{ea}"
    );
    // Every numeric attribute the importer reads, one at a time, as NaN (the file's version,
    // the chains' ids and a winch's cable count are not read).
    let attrs: Vec<(String, String)> = regex_free_attributes(&text)
        .into_iter()
        .filter(|(k, _)| !["version", "id", "nr_cables"].contains(&k.as_str()))
        .collect();
    assert!(attrs.len() > 20, "{attrs:?}");
    for (key, value) in &attrs {
        let bad = text.replacen(&format!("{key}=\"{value}\""), &format!("{key}=\"nan\""), 1);
        let e = robot_from_wirex("w", &bad, "w.wcrfx")
            .expect_err(&format!("{key} = nan"))
            .to_string();
        assert!(e.contains(key.as_str()), "{key}: {e}");
    }
    for key in [
        "radius=\"0.1\"",
        "f_max=\"600\"",
        "weight=\"0.02\"",
        "radius=\"0.003\"",
        "elasticity=\"1e11\"",
    ] {
        let name = key.split('=').next().unwrap_or_default();
        let e = robot_from_wirex(
            "w",
            &text.replacen(key, &format!("{name}=\"-1\""), 1),
            "w.wcrfx",
        )
        .expect_err(key)
        .to_string();
        assert!(e.contains("must be positive (0: not given)"), "{key}: {e}");
        let unset = robot_from_wirex(
            "w",
            &text.replacen(key, &format!("{name}=\"0\""), 1),
            "w.wcrfx",
        );
        assert!(unset.is_ok(), "{key} = 0 is unset: {unset:?}");
    }
    // 0 means unset: no pulley at that base, no winch bound, the default material.
    let r = robot_from_wirex(
        "w",
        &text.replacen("radius=\"0.1\"", "radius=\"0\"", 1),
        "w.wcrfx",
    )
    .expect("radius 0");
    assert!(r.cables[0].properties.pulley.is_none() && r.cables[1].properties.pulley.is_some());
    let e = robot_from_caspr(
        "c",
        &caspr_cables().replace("default_cable_set=\"b\"", "default_cable_set=\"z\""),
        None,
        "c_cables.xml",
    )
    .expect_err("no set z")
    .to_string();
    assert!(
        e.contains("default_cable_set 'z' names no <cable_set> (the file has: a, b)"),
        "{e}"
    );
    let dir = tempfile::tempdir().expect("temp dir");
    let toml = dir.path().join("r.toml");
    let seed = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/robots/seed8.toml"
    ))
    .expect("seed8.toml");
    // Every cable overrides the minimum: the default is still checked.
    let edited = seed
        .replacen("min = 0.0", "min = -10.0", 1)
        .replace("[[cable]]", "[[cable]]\ntension_min = 5.0");
    assert!(edited.contains("min = -10.0"));
    std::fs::write(&toml, edited).expect("write");
    let e = load_robot(toml.to_str().unwrap_or_default())
        .expect_err("min -10")
        .to_string();
    assert!(
        e.contains("[tension_limits]") && e.contains("cannot push"),
        "{e}"
    );
}

/// The `key="value"` pairs of `text` whose value is a number.
fn regex_free_attributes(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for part in text.split('"').collect::<Vec<_>>().chunks(2) {
        if let [before, value] = part {
            let key = before
                .trim_end_matches('=')
                .rsplit([' ', '<'])
                .next()
                .unwrap_or("");
            if before.ends_with('=') && value.parse::<f64>().is_ok() && !key.is_empty() {
                out.push((key.to_string(), value.to_string()));
            }
        }
    }
    out
}
