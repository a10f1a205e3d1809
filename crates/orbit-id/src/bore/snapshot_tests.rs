//! A snapshot of the estimator holds its map; the geometry is refitted on restore.

use super::*;
use core::f64::consts::TAU;

const TOLERANCE: f64 = 0.3;

/// An estimator that has learnt a circle of radius 1.1 about (0.1, −0.05) all round.
fn learnt() -> (BoreState, BoreScratch) {
    let mut scratch = BoreScratch::default();
    let mut b = BoreState::default();
    let points = (0..640).map(|i| {
        let a = TAU * i as f64 / 640.0;
        (0.1 + 1.1 * a.cos(), -0.05 + 1.1 * a.sin())
    });
    assert!(b.learn(points, Update::Contact, 0.0, 0.0, TOLERANCE, &mut scratch));
    b.fit(TOLERANCE, &scratch);
    assert!(!b.kept && b.geometry.valid, "{:?}", b.geometry);
    assert!((b.radius() - 1.1).abs() < 0.01, "{:?}", b.geometry);
    (b, scratch)
}

fn geometry_bits(b: &BoreState) -> Vec<u64> {
    let g = &b.geometry;
    [g.cu, g.cv, g.radius, g.quality]
        .iter()
        .chain(&g.local)
        .map(|v| v.to_bits())
        .collect()
}

#[test]
fn the_snapshot_holds_the_map_and_the_restore_refits_the_same_geometry() {
    let (b, scratch) = learnt();
    let v = serde_json::to_value(&b).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    assert_eq!(keys, ["kept", "sectors"]);
    assert!(v["kept"].is_null());
    let mut back: BoreState = serde_json::from_value(v).unwrap();
    assert_ne!(back, b, "the geometry is not in the snapshot");
    back.restore(TOLERANCE, &scratch).unwrap();
    assert_eq!(back, b);
    assert_eq!(geometry_bits(&back), geometry_bits(&b));
    let mut back: BoreState = postcard::from_bytes(&postcard::to_stdvec(&b).unwrap()).unwrap();
    back.restore(TOLERANCE, &scratch).unwrap();
    assert_eq!(geometry_bits(&back), geometry_bits(&b));
}

#[test]
fn a_map_that_took_no_points_restores_to_the_prior() {
    let scratch = BoreScratch::default();
    let mut b = BoreState::default();
    // Envelope points are remembered without entering the moments: no fit yet.
    b.sectors[7].eu = -0.2;
    b.sectors[7].ev = -0.9;
    let mut back: BoreState = serde_json::from_value(serde_json::to_value(&b).unwrap()).unwrap();
    back.restore(TOLERANCE, &scratch).unwrap();
    assert_eq!(back, b);
    assert_eq!(back.geometry, Geometry::default());
}

#[test]
fn a_map_that_determines_no_circle_keeps_its_geometry_and_the_snapshot_carries_it() {
    let (mut b, scratch) = learnt();
    let before = b.geometry.clone();
    // Noise-corrected moments need not be those of real points: one far below zero leaves
    // the fit without a circle.
    b.sectors[5].m.uu = -1e12;
    assert_eq!(b.fit(TOLERANCE, &scratch), 0.0);
    assert!(b.kept);
    assert_eq!(b.geometry, before);
    let v = serde_json::to_value(&b).unwrap();
    assert!(v["kept"].is_object(), "{}", v["kept"]);
    let mut back: BoreState = serde_json::from_value(v.clone()).unwrap();
    back.restore(TOLERANCE, &scratch).unwrap();
    assert_eq!(back, b);
    assert_eq!(geometry_bits(&back), geometry_bits(&b));
    // The same map without the geometry cannot be restored.
    let mut v = v;
    v["kept"] = serde_json::Value::Null;
    let mut back: BoreState = serde_json::from_value(v).unwrap();
    let e = back.restore(TOLERANCE, &scratch).unwrap_err();
    assert!(e.contains("no circle"), "{e}");
    // A later fit that finds a circle again makes the geometry the map's.
    b.sectors[5].m.uu = 0.0;
    b.fit(TOLERANCE, &scratch);
    assert!(!b.kept);
    assert!(serde_json::to_value(&b).unwrap()["kept"].is_null());
}

#[test]
fn a_kept_geometry_outside_the_tolerance_is_refused() {
    let (mut b, scratch) = learnt();
    b.sectors[5].m.uu = -1e12;
    b.fit(TOLERANCE, &scratch);
    let mut v = serde_json::to_value(&b).unwrap();
    v["kept"]["radius"] = serde_json::json!(1.5);
    let mut back: BoreState = serde_json::from_value(v).unwrap();
    let e = back.restore(TOLERANCE, &scratch).unwrap_err();
    assert!(
        e.contains("radius 1.5") && e.contains("tolerance 0.3"),
        "{e}"
    );
}
