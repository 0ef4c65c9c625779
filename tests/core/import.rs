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

fn caspr_cables() -> String {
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

const BODIES: &str = r#"<?xml version="1.0"?>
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

#[test]
fn wirex_chains_become_a_robot() {
    let mut s = String::from("<models version=\"0.31\"><robot name=\"w\"><geometry>\n");
    for (i, (u, p)) in corners().iter().enumerate() {
        s += &format!(
            "<chain id=\"{}\"><base x=\"{}\" y=\"{}\" z=\"{}\" radius=\"0.1\"/><platform x=\"{}\" y=\"{}\" z=\"{}\"/></chain>\n",
            i + 1, u[0], u[1], u[2], p[0], p[1], p[2]
        );
    }
    s += "</geometry><platform mass=\"7\"><centerofgravity x=\"0\" y=\"0\" z=\"0.05\"/></platform><application min_cable_load=\"10\" max_cable_load=\"900\"/></robot></models>";
    let r = robot_from_wirex("w", &s, "w.wcrfx").expect("import");
    assert_eq!(r.n_cables(), 8);
    assert_eq!(r.platform.mass, 7.0);
    assert_eq!(
        (r.cables[5].limits.min, r.cables[5].limits.max),
        (10.0, 900.0)
    );
    assert_eq!(r.home_position.as_slice(), &[0.0, 0.0, 1.5]);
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
