use super::*;
use core::f64::consts::TAU;

const C: f64 = 0.25e-3;
const FS: f64 = 10e3;

/// A detector that has run 0.3 s of a backward whirl at 1.05 c about an offset centre: its
/// bore geometry has been fitted.
fn whirled() -> (Detector, impl Fn(usize) -> (f64, f64)) {
    let sample = |i: usize| {
        let a = -TAU * 300.0 * i as f64 / FS;
        (C * (0.1 + 1.05 * a.cos()), C * (-0.1 + 1.05 * a.sin()))
    };
    let mut det = Detector::new(Settings::derived(C, FS)).unwrap();
    for i in 0..3000 {
        let (x, y) = sample(i);
        det.push(x, y);
    }
    assert!(det.decision().bore.valid, "{:?}", det.decision().bore);
    (det, sample)
}

#[test]
fn another_format_is_refused_by_its_number_before_anything_else_is_read() {
    let (det, _) = whirled();
    // Whatever follows the number (here nothing a detector could be read from).
    let v = serde_json::json!({"format": 2, "settings": [1, 2], "state": "a format 2 state"});
    let e = serde_json::from_value::<Detector>(v)
        .unwrap_err()
        .to_string();
    assert!(e.contains("format 2") && e.contains("expected 5"), "{e}");
    let mut v = serde_json::to_value(&det).unwrap();
    v["format"] = serde_json::json!(6);
    let e = serde_json::from_value::<Detector>(v)
        .unwrap_err()
        .to_string();
    assert!(e.contains("format 6") && e.contains("expected 5"), "{e}");
    // Binary: postcard keeps no message, but the refusal is the detector's own (a custom
    // error), not a decoding failure further on.
    let mut bytes = postcard::to_stdvec(&det).unwrap();
    assert_eq!(bytes[0], SNAPSHOT_FORMAT as u8, "one-byte varint");
    bytes[0] = 2;
    bytes.truncate(3);
    let e = postcard::from_bytes::<Detector>(&bytes).unwrap_err();
    assert_eq!(e, postcard::Error::SerdeDeCustom);
    let e = postcard::from_bytes::<Detector>(&[SNAPSHOT_FORMAT as u8, 0xff]).unwrap_err();
    assert_ne!(e, postcard::Error::SerdeDeCustom, "{e}");
}

#[test]
fn the_bore_geometry_is_refitted_on_restore_and_continues_bit_identically() {
    let (mut det, sample) = whirled();
    let v = serde_json::to_value(&det).unwrap();
    let bore = v["state"]["bore"].as_object().unwrap();
    assert!(
        bore.contains_key("sectors") && bore["kept"].is_null(),
        "{bore:?}"
    );
    assert_eq!(bore.len(), 2, "{:?}", bore.keys());
    let mut back: Detector = serde_json::from_value(v).unwrap();
    assert_eq!(back.state(), det.state());
    assert_eq!(back.bore(), det.bore());
    for i in 3000..6000 {
        let (x, y) = sample(i);
        assert_eq!(det.push(x, y), back.push(x, y));
        let (p, q) = (det.decision(), back.decision());
        assert_eq!(p, q);
        assert_eq!(p.bore.radius.to_bits(), q.bore.radius.to_bits());
        assert_eq!(p.bore.centre_x.to_bits(), q.bore.centre_x.to_bits());
    }
}
