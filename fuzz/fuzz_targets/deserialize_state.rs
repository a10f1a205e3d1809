//! fmi2DeSerializeFMUstate on arbitrary bytes, for one FMU (feature `orbit` or `rotor`), in
//! three modes:
//! 0. the bytes as they come (the envelope: marker, version, GUID, lengths, checksum);
//! 1. the bytes sealed in a valid envelope (so the fuzzer reaches the payload decoder);
//! 2. a real state of a running instance with the bytes as edits to its payload, resealed
//!    (so the fuzzer reaches states that decode but may be inconsistent).
//! Whatever decodes is set into an instance, which then steps and is read: none of it may
//! panic, and a failure must be a status with a message, not a crash.
#![no_main]

mod common;

use std::sync::OnceLock;

use common::{Bytes, UNIT, Unit, instantiate};
use fmu_export::serial;
use libfuzzer_sys::fuzz_target;

const OK: i32 = 0;

/// A serialized payload of the FMU after a short run (taken once).
fn sample_payload() -> &'static [u8] {
    static PAYLOAD: OnceLock<Vec<u8>> = OnceLock::new();
    PAYLOAD.get_or_init(|| {
        {
            let unit = &UNIT;
            let f = instantiate(unit, false);
            assert_eq!(f.initialize(0.0, None, &[]), OK);
            let mut t = 0.0;
            for _ in 0..20 {
                assert_eq!(f.do_step(t, unit.long_step / 4.0), OK);
                t += unit.long_step / 4.0;
            }
            let s = f.get_fmu_state(None).unwrap();
            let bytes = f.serialize_fmu_state(s).unwrap();
            serial::open(unit.guid, &bytes).unwrap().to_vec()
        }
    })
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes::new(data);
    let unit = UNIT;
    let bytes = match b.u8() % 3 {
        0 => b.rest().to_vec(),
        1 => serial::seal(unit.guid, b.rest()),
        _ => {
            let mut payload = sample_payload().to_vec();
            while !b.is_empty() {
                let at = b.u32() as usize % payload.len().max(1);
                match b.u8() % 4 {
                    0 => payload[at] ^= b.u8().max(1),
                    1 => payload[at] = b.u8(),
                    2 => {
                        let n = (b.u8() % 16) as usize;
                        let end = (at + n).min(payload.len());
                        payload.drain(at..end);
                    }
                    _ => {
                        let chunk = b.take(8).to_vec();
                        payload.splice(at..at, chunk);
                    }
                }
                if payload.is_empty() {
                    break;
                }
            }
            serial::seal(unit.guid, &payload)
        }
    };
    exercise(&unit, &bytes);
});

fn exercise(unit: &Unit, bytes: &[u8]) {
    let f = instantiate(unit, false);
    let Ok(state) = f.deserialize_fmu_state(bytes) else {
        assert!(f.last_message().is_some(), "a refusal without a message");
        return;
    };
    if f.set_fmu_state(state) != OK {
        return;
    }
    // Whatever state that is, every call must come back with a status.
    let _ = f.serialize_fmu_state(state);
    for v in unit.info.variables {
        let _ = f.get_real(&[v.value_reference]);
    }
    let t = f.last_successful_time().unwrap_or(0.0);
    let mut t = t;
    for _ in 0..3 {
        if f.do_step(t, unit.long_step / 8.0) != OK {
            break;
        }
        t += unit.long_step / 8.0;
    }
    let _ = f.get_fmu_state(None);
    let _ = f.reset();
}
