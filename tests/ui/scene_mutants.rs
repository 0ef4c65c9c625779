//! Seeded mutation of scene files (#23): 1,000 mutants of saved scenes (seed8 with a cable's own
//! limits, a grasp and the catenary model; seed6 with a payload), each read and loaded into a
//! viewer as `view --scene` and the Load button do. Each must load into a state whose numbers and
//! picture are finite (the tensions, the scene's bounds, the camera's matrix), or be refused with
//! a one-line error that leaves the state as it was; never a panic or a hang.

use std::time::Duration;

use cdpr::core::cable::CableModel;
use cdpr::ui::file_actions::apply_scene;
use cdpr::ui::inputs::CableLimitsInput;
use cdpr::ui::scene_file::SceneFileError;
use cdpr::ui::{save_scene, SceneFile, ViewerState};

use super::mutate::{mutate, run_mutants, with_deadline, Syntax};

/// Saved scenes to mutate.
fn bases() -> Vec<String> {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut a = ViewerState::seed();
    a.inputs.cable_limits.push(CableLimitsInput {
        cable: 3,
        min: 20.0,
        max: 900.0,
    });
    a.inputs.cable_model = CableModel::Catenary;
    a.inputs.grasp.squeeze = 40.0;
    a.update();
    let mut b = ViewerState::load("seed6").expect("seed6");
    b.inputs.wrench.payload_mass = 40.0;
    b.update();
    [a, b]
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let path = dir.path().join(format!("{k}.toml"));
            save_scene(s, &path).expect("saved");
            std::fs::read_to_string(&path).expect("read")
        })
        .collect()
}

/// Reads and loads `text` into a fresh viewer; on an error the state must be unchanged.
fn load(text: &str) -> Result<ViewerState, SceneFileError> {
    let mut state = ViewerState::seed();
    let before = state.inputs.clone();
    let loaded = SceneFile::from_toml(text).and_then(|f| apply_scene(&mut state, &f, None));
    match loaded {
        Ok(_) => Ok(state),
        Err(e) => {
            assert_eq!(
                state.inputs, before,
                "a refused scene changed the state: {e}"
            );
            Err(e)
        }
    }
}

/// What a loaded scene shows is finite.
fn look(state: &ViewerState) {
    if let Some(sol) = &state.assessment.solution {
        assert!(
            sol.tensions.iter().all(|t| t.is_finite()),
            "{:?}",
            sol.tensions
        );
    }
    if let Some(scene) = &state.scene {
        let (lo, hi) = scene.bounds;
        assert!(lo.is_finite() && hi.is_finite(), "{lo} {hi}");
    }
    let m = state.camera.view_projection(1.6);
    assert!(m.is_finite(), "{:?} gives {m}", state.camera);
}

#[test]
fn scene_mutants_load_or_give_a_clear_error() {
    let tally = with_deadline(Duration::from_secs(300), || {
        let bases = bases();
        run_mutants(
            "scene",
            25,
            1000,
            move |rng| mutate(&bases[rng.below(2)], rng, Syntax::Plain { sep: ", " }),
            |text| load(text),
            look,
        )
    });
    tally.assert_both("scene", 200, 200);
}
