//! Random FMI call sequences with random values on one FMU (feature `orbit` or `rotor`),
//! through the exported C API.
//!
//! A finding is: a panic anywhere (libFuzzer aborts on it, even where the export layer would
//! have caught it and returned fmi2Fatal), a status outside fmi2OK..fmi2Error, a non-finite
//! Real output after a successful step, or an FMU state that does not survive a
//! serialize/deserialize round trip byte for byte.
#![no_main]

mod common;

use common::{Bytes, UNIT, instantiate};
use fmu_export::harness::FmuState;
use fmu_export::{Causality, VarType};
use libfuzzer_sys::fuzz_target;

const OK: i32 = 0;
const ERROR: i32 = 3;

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes::new(data);
    let unit = UNIT;
    let f = instantiate(&unit, b.u8() % 2 == 1);
    let vars = unit.info.variables;
    let mut states: Vec<FmuState> = Vec::new();
    let mut time = 0.0f64;
    let mut ops = 0;
    while !b.is_empty() && ops < 64 {
        ops += 1;
        let v = &vars[b.u8() as usize % vars.len()];
        let status = match b.u8() % 20 {
            0 => {
                let start = [0.0, 1.0, -1.0, f64::NAN][(b.u8() % 4) as usize];
                let stop = match b.u8() % 3 {
                    0 => None,
                    1 => Some(start + 0.01),
                    _ => Some(b.f64_raw()),
                };
                let tol = if b.u8() % 2 == 0 { None } else { Some(b.value(Some(0.0), Some(1.0))) };
                let s = f.setup_experiment(tol, start, stop);
                if s == OK {
                    time = start;
                }
                s
            }
            1 => f.enter_initialization_mode(),
            2 => {
                let s = f.exit_initialization_mode();
                if s == OK {
                    time = f.last_successful_time().unwrap_or(time);
                }
                s
            }
            3..=5 => match v.var_type {
                VarType::Real => f.set_real(&[v.value_reference], &[b.value(v.min, v.max)]),
                VarType::Integer => {
                    let x = b.value(v.min, v.max);
                    let i = if x.is_finite() { x.clamp(-2.1e9, 2.1e9) as i32 } else { b.u32() as i32 };
                    f.set_integer(&[v.value_reference], &[i])
                }
                VarType::Boolean => f.set_boolean(&[v.value_reference], &[b.u8() % 2 == 1]),
                VarType::String => f.set_string(&[v.value_reference], &["fuzz"]),
            },
            6..=9 => {
                let h = b.step(unit.long_step);
                let skew = if b.u8() % 8 == 0 { b.f64_raw() } else { 0.0 };
                let s = f.do_step(time + skew, h);
                if s == OK {
                    time = f.last_successful_time().expect("time after a step");
                    check_outputs(&f, &unit);
                }
                s
            }
            10 => f.terminate(),
            11 => {
                let s = f.reset();
                if s == OK {
                    time = 0.0;
                }
                s
            }
            12 => match f.get_fmu_state(None) {
                Ok(s) => {
                    states.push(s);
                    OK
                }
                Err(s) => s,
            },
            13 if !states.is_empty() => {
                let s = states[b.u8() as usize % states.len()];
                let r = f.set_fmu_state(s);
                if r == OK {
                    time = f.last_successful_time().unwrap_or(0.0);
                }
                r
            }
            14 if !states.is_empty() => {
                let i = b.u8() as usize % states.len();
                let s = states.swap_remove(i);
                f.free_fmu_state(s)
            }
            15 if !states.is_empty() => {
                let s = states[b.u8() as usize % states.len()];
                match f.serialize_fmu_state(s) {
                    Ok(bytes) => {
                        let d = f.deserialize_fmu_state(&bytes).expect("own bytes deserialize");
                        let again = f.serialize_fmu_state(d).expect("serializes again");
                        assert_eq!(bytes, again, "round trip changed the state");
                        states.push(d);
                        OK
                    }
                    Err(s) => s,
                }
            }
            16 => {
                let vr = if b.u8() % 4 == 0 { b.u32() } else { v.value_reference };
                match v.var_type {
                    VarType::Real => f.get_real(&[vr]).map_or_else(|s| s, |_| OK),
                    VarType::Integer => f.get_integer(&[vr]).map_or_else(|s| s, |_| OK),
                    VarType::Boolean => f.get_boolean(&[vr]).map_or_else(|s| s, |_| OK),
                    VarType::String => f.get_string(&[vr]).map_or_else(|s| s, |_| OK),
                }
            }
            17 => {
                let _ = f.terminated();
                let _ = f.do_step_status();
                f.last_successful_time().map_or_else(|s| s, |_| OK)
            }
            18 => {
                let cats: &[&str] = match b.u8() % 3 {
                    0 => &[],
                    1 => &["logEvents", "logStatusDiscard"],
                    _ => &["nonsense"],
                };
                f.set_debug_logging(b.u8() % 2 == 1, cats)
            }
            _ => {
                for (_, s) in f.unsupported_calls() {
                    assert_eq!(s, ERROR);
                }
                ERROR
            }
        };
        assert!((OK..=ERROR).contains(&status), "status {status}: {:?}", f.last_message());
    }
    for s in states {
        let _ = f.free_fmu_state(s);
    }
});

/// After a successful step every Real output is finite.
fn check_outputs(f: &fmu_export::harness::Fmu, unit: &common::Unit) {
    for v in unit.info.variables {
        if v.causality == Causality::Output && v.var_type == VarType::Real {
            let x = f.get_real(&[v.value_reference]).expect("outputs readable")[0];
            assert!(x.is_finite(), "output `{}` = {x} after a successful step", v.name);
        }
    }
}
