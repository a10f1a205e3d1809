//! A plant restored from a snapshot is checked against what its parameters imply.

use rotor_dynamics::{Plant, PlantParams};

#[test]
fn altered_derived_constants_are_detected() {
    let mut plant = Plant::new(PlantParams::default()).unwrap();
    plant.advance_to(0.01).unwrap();
    assert!(plant.settings_are_consistent());
    let snapshot = serde_json::to_value(&plant).unwrap();
    let back: Plant = serde_json::from_value(snapshot.clone()).unwrap();
    assert!(
        back.settings_are_consistent(),
        "a faithful round trip stays consistent"
    );
    // The same bytes with one derived constant changed (the clearance the model uses).
    let mut altered = snapshot;
    altered["settings"]["model"]["c"] = serde_json::json!(-1.0);
    let bad: Plant = serde_json::from_value(altered).unwrap();
    assert!(!bad.settings_are_consistent());
}
