//! Editing one cable in the 3D view: a click opens its limits editor (a module of `tests/ui.rs`,
//! so it shares its harnesses and link).

use super::{harness, on_screen, tall_harness, tensions};
use cdpr::core::{Stage, Verdict};
use cdpr::ui::cable_editor::{MAX_FIELD, MIN_FIELD, SHARED_BUTTON};
use cdpr::ui::inputs::CableLimitsInput;
use cdpr::ui::ViewerState;
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;

fn click(h: &mut Harness<'static, ViewerState>, at: egui::Pos2) {
    let button = |pressed| super::primary(at, pressed);
    h.event(egui::Event::PointerMoved(at));
    h.run();
    h.event(button(true));
    h.step();
    h.event(button(false));
    h.run();
}

/// Clicking cable 2 opens its editor; a minimum 100 N above its tension is in effect for that
/// cable alone (the exact solver meets it, the others keep the robot file's 0 … ∞), starred in
/// the table, one undo step; min above max is named at the fields and is the verdict (no panic);
/// a negative typed value is cut to 0; *Use the shared limits* drops them.
#[test]
fn clicking_a_cable_edits_its_own_limits() {
    let mut h = harness(ViewerState::seed());
    h.run();
    let mid = {
        let s = h.state();
        on_screen(s, s.scene.as_ref().expect("scene").cables[1].midpoint())
    };
    click(&mut h, mid);
    assert_eq!(h.state().view.cable_editor, Some(2));
    // It opens beside the click: its left edge 12 points right of it, its top near its height.
    let window = h.get_by_label("cable 2").rect();
    assert!(
        (window.left() - mid.x - 12.0).abs() < 2.0 && (window.top() - mid.y).abs() < 40.0,
        "{window:?} {mid:?}"
    );
    assert!(h.query_by_label("cable 2").is_some(), "the editor's title");
    let t2 = tensions(h.state())[1];
    let undo_before = h.state().history.undo_len();
    h.get_by_label(MIN_FIELD).set_value_accesskit(t2 + 100.0);
    h.run();
    let s = h.state();
    assert_eq!(
        s.inputs.cable_limits,
        [CableLimitsInput {
            cable: 2,
            min: t2 + 100.0,
            max: f64::INFINITY
        }]
    );
    assert_eq!(s.assessment.verdict, Verdict::Feasible);
    assert_eq!(s.assessment.robot.cables[1].limits.min, t2 + 100.0);
    assert!(s
        .assessment
        .robot
        .cables
        .iter()
        .enumerate()
        .all(|(i, c)| i == 1 || (c.limits.min, c.limits.max) == (0.0, f64::INFINITY)));
    let t = tensions(s);
    assert!(t[1] >= t2 + 100.0 - 1e-6, "{t:?}");
    assert_eq!(s.history.undo_len(), undo_before + 1, "one undo step");
    assert!(h.query_by_label("2*").is_some(), "starred in the table");
    assert!(h
        .query_by_label("own limits: cable 2 (click a cable to edit)")
        .is_some());
    // Bounded at 500 N, then a minimum above it: said at the fields, and the verdict.
    h.get_by_label("bounded").click();
    h.run();
    assert!(h
        .state()
        .inputs
        .own_limits(2)
        .is_some_and(|c| c.max.is_finite()));
    h.get_by_label(MAX_FIELD).set_value_accesskit(500.0);
    h.run();
    h.get_by_label(MIN_FIELD).set_value_accesskit(800.0);
    h.run();
    assert!(h
        .query_by_label("min 800 N must not be above max 500 N")
        .is_some());
    assert!(matches!(
        h.state().assessment.verdict,
        Verdict::Failed {
            stage: Stage::Limits,
            ..
        }
    ));
    // Never negative: cut to 0.
    h.get_by_label(MIN_FIELD).set_value_accesskit(-5.0);
    h.run();
    assert_eq!(h.state().inputs.own_limits(2).map(|c| c.min), Some(0.0));
    assert_eq!(h.state().assessment.verdict, Verdict::Feasible);
    // Undo goes back one edit at a time: to min 800 N.
    h.state_mut().undo();
    h.run();
    assert_eq!(h.state().inputs.own_limits(2).map(|c| c.min), Some(800.0));
    h.state_mut().redo();
    h.run();
    h.get_by_label(SHARED_BUTTON).click();
    h.run();
    assert!(h.state().inputs.cable_limits.is_empty());
    assert_eq!(h.state().assessment.robot.cables[1].limits.min, 0.0);
    assert!(h.query_by_label("2*").is_none());
    // Esc closes the editor.
    h.key_press(egui::Key::Escape);
    h.run();
    assert_eq!(h.state().view.cable_editor, None);
}

/// A cable's own limits go with a robot switch only where the new robot has that cable; the
/// numbers in the table open the editor too.
#[test]
fn own_limits_survive_a_robot_switch_where_the_cable_exists() {
    let mut h = tall_harness(ViewerState::seed());
    h.run();
    for cable in [3, 7] {
        h.state_mut().inputs.set_own_limits(CableLimitsInput {
            cable,
            min: 20.0,
            max: 2500.0,
        });
    }
    h.run();
    h.get_by_label("7*").click();
    h.run();
    assert_eq!(h.state().view.cable_editor, Some(7));
    let six = cdpr::core::model_file::load_robot("seed6").expect("seed6");
    h.state_mut().set_robot(six, "seed6");
    h.run();
    let s = h.state();
    let kept: Vec<usize> = s.inputs.cable_limits.iter().map(|c| c.cable).collect();
    assert_eq!(kept, [3]);
    assert_eq!(s.assessment.robot.cables[2].limits.max, 2500.0);
    assert_eq!(s.view.cable_editor, None, "seed6 has no cable 7");
}

/// Under the catenary model the results table shows the sagging statics' tensions (the larger end
/// force of each cable, what the verdict judges), not the straight-cable ones.
#[test]
fn the_table_shows_the_sagging_tensions_under_catenary_cables() {
    let mut s = ViewerState::seed();
    s.inputs.cable_model = cdpr::core::cable::CableModel::Catenary;
    let mut h = tall_harness(s);
    h.run();
    let st = h.state();
    let ideal = tensions(st);
    let shown = st.assessment.tensions().expect("tensions").to_vec();
    let sag = st
        .assessment
        .cable_statics
        .as_ref()
        .and_then(|m| m.sagging.as_ref())
        .expect("sagging statics");
    assert_eq!(shown, sag.tensions);
    let differs: Vec<usize> = (0..8)
        .filter(|&i| format!("{:.1}", shown[i]) != format!("{:.1}", ideal[i]))
        .collect();
    assert!(!differs.is_empty(), "{shown:?} {ideal:?}");
    for i in differs {
        let label = format!("{:.1}", shown[i]);
        assert!(
            h.query_all_by_label(&label).next().is_some(),
            "cable {}: {label}",
            i + 1
        );
        let old = format!("{:.1}", ideal[i]);
        assert!(
            shown.iter().any(|t| format!("{t:.1}") == old)
                || h.query_all_by_label(&old).next().is_none(),
            "the ideal {old} N is not shown"
        );
    }
    assert!(h
        .query_all_by_label_contains("sagging cables: the larger end force of each")
        .next()
        .is_some());
}
