//! Readable pictures and CAD views (a module of `tests/ui.rs`, so it shares its harnesses and
//! link): numbers never show as "-0.00".

use cdpr::ui::ViewerState;
use egui_kittest::kittest::{NodeT, Queryable};

use super::tall_harness;

/// The grasp's contact forces include values a hair below zero (the friction components of a
/// straight hang); the panel writes them as 0.00, never "-0.00", like every other number.
#[test]
fn no_number_in_the_panel_reads_minus_zero() {
    let mut s = ViewerState::seed();
    s.inputs.grasp.enabled = true;
    s.inputs.grasp.object_mass = 1.0;
    s.inputs.grasp.squeeze = 6.0;
    let mut h = tall_harness(s);
    h.run();
    h.get_by_label("Grasp").click();
    h.run();
    let forces: Vec<f64> = match &h.state().assessment.grasp {
        Some(Ok(g)) => g.contact_forces.iter().flatten().copied().collect(),
        other => panic!("a grasp: {other:?}"),
    };
    // `format!("{:.2}")` would have written one of these as -0.00.
    assert!(forces.iter().any(|f| *f < 0.0 && *f > -0.005), "{forces:?}");
    assert!(h.query_all_by_label("0.00").count() > 0);
    for bad in ["-0.0", "-0 "] {
        let found: Vec<String> = h
            .query_all_by_label_contains(bad)
            .filter_map(|n| {
                // A label's text is its accesskit value; other widgets have a label.
                let node = n.accesskit_node();
                node.value().or_else(|| node.label())
            })
            .collect();
        assert!(found.is_empty(), "{bad}: {found:?}");
    }
}
