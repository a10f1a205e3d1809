//! RotorTdb: bad values for every input and parameter, absurd parameters, bad communication
//! steps, steps past the stop time and integrations that cannot proceed, through the exported
//! C API. Each is refused at the right moment — at fmi2Set* when the XML's range or
//! finiteness rules it out, at fmi2ExitInitializationMode when only the plant can tell — with
//! fmi2Error and a message naming the variable and the value; a plant that cannot integrate
//! returns fmi2Discard with fmi2Terminated true (or fmi2Error), quickly, never hanging.

use std::time::{Duration, Instant};

use fmu_export::harness::Fmu;
use fmu_export::harness::checks::{self, assert_names, set, shown};
use fmu_export::{Causality, VarType, VariableInfo};
use rotor_tdb::fmi2::API;
use rotor_tdb::model_description::{GUID, MODEL_INFO, vr};

const OK: i32 = 0;
const DISCARD: i32 = 2;
const ERROR: i32 = 3;

fn instance() -> Fmu {
    Fmu::instantiate(API, "bad", GUID).expect("instantiates")
}

fn settable() -> impl Iterator<Item = &'static VariableInfo> {
    checks::settable(&MODEL_INFO)
}

fn message(f: &Fmu) -> String {
    f.last_message().unwrap_or_default()
}

/// Initialised with the given Real parameters, ready to step.
fn plant(stop: Option<f64>, reals: &[(u32, f64)], ints: &[(u32, i32)]) -> Fmu {
    let f = instance();
    assert_eq!(f.setup_experiment(None, 0.0, stop), OK);
    assert_eq!(f.enter_initialization_mode(), OK);
    for (r, x) in reals {
        assert_eq!(f.set_real(&[*r], &[*x]), OK, "{}", message(&f));
    }
    for (r, x) in ints {
        assert_eq!(f.set_integer(&[*r], &[*x]), OK, "{}", message(&f));
    }
    assert_eq!(f.exit_initialization_mode(), OK, "{}", message(&f));
    f
}

#[test]
fn non_finite_reals_are_refused_at_set_in_every_settable_state() {
    let checked = checks::non_finite_reals_are_refused(API, GUID, &MODEL_INFO, 1e-4);
    let reals = settable().filter(|v| v.var_type == VarType::Real).count();
    assert_eq!(checked, 3 * reals);
}

#[test]
fn values_outside_the_xml_range_are_refused_at_set_with_name_and_value() {
    let checked = checks::out_of_range_values_are_refused(API, GUID, &MODEL_INFO);
    assert!(checked > 100, "{checked}");
}

/// Huge, negative and zero values the XML does not rule out (no range, or inside it): either
/// the plant accepts them (and then steps) or fmi2ExitInitializationMode refuses them naming
/// the parameter and the value.
#[test]
fn values_the_xml_allows_are_accepted_or_refused_by_name_at_initialisation() {
    let mut refused = 0;
    for v in settable().filter(|v| v.causality == Causality::Parameter) {
        let mut tries: Vec<f64> = vec![0.0];
        tries.extend(v.min);
        tries.extend(v.max);
        if v.min.is_none() {
            tries.extend([-1.0, -1e308]);
        }
        if v.max.is_none() {
            tries.extend([1e308]);
        }
        for x in tries {
            if v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m) {
                continue;
            }
            if v.var_type == VarType::Integer && x.abs() > 2e9 {
                continue;
            }
            let f = instance();
            assert_eq!(f.setup_experiment(None, 0.0, Some(1.0)), OK);
            assert_eq!(f.enter_initialization_mode(), OK);
            assert_eq!(set(&f, v, x), OK, "{} = {x}: {}", v.name, message(&f));
            match f.exit_initialization_mode() {
                OK => {
                    // A few short steps must end (any outcome but Fatal), and quickly.
                    let start = Instant::now();
                    let mut t = 0.0;
                    for _ in 0..5 {
                        match f.do_step(t, 1e-3) {
                            OK => t += 1e-3,
                            DISCARD => {
                                assert_eq!(f.terminated(), Ok(true));
                                break;
                            }
                            ERROR => break,
                            s => panic!("{} = {x}: step status {s}: {}", v.name, message(&f)),
                        }
                    }
                    assert!(
                        start.elapsed() < Duration::from_secs(20),
                        "{} = {x}: {:?}",
                        v.name,
                        start.elapsed()
                    );
                }
                ERROR => {
                    let m = message(&f);
                    let named = settable().any(|p| m.contains(&format!("`{}`", p.name)));
                    assert!(named, "{} = {x}: {m}", v.name);
                    refused += 1;
                }
                s => panic!("{} = {x}: status {s}", v.name),
            }
        }
    }
    assert!(refused > 0);
}

#[test]
fn absurd_parameters_are_refused_with_name_and_value() {
    // Ruled out by the XML range at fmi2SetReal.
    for (r, name, x) in [
        (vr::ROTOR_MASS, "rotor_mass", -10.0),
        (vr::ROTOR_MASS, "rotor_mass", 0.0),
        (vr::CLEARANCE, "clearance", 0.0),
        (vr::CLEARANCE, "clearance", -2.5e-4),
        (vr::ROTOR_POLAR_INERTIA, "rotor_polar_inertia", -0.02),
        (vr::RACE_INERTIA, "race_inertia", -1.0),
        (vr::TDB_MASS, "tdb_mass", 0.0),
        (vr::CONTACT_STIFFNESS, "contact_stiffness", -1.0),
        (vr::MAX_STEP, "max_step", 0.0),
        (vr::AMBIENT_TEMPERATURE, "ambient_temperature", -273.15),
    ] {
        let f = instance();
        assert_eq!(f.set_real(&[r], &[x]), ERROR, "{name} = {x}");
        assert_names(&f, name, &shown(x));
    }
    // Allowed by the XML, refused by the plant at fmi2ExitInitializationMode.
    let c = 2.5e-4;
    let cases: &[(&[(u32, f64)], &str, &str)] = &[
        (
            &[(vr::ROTOR_POLAR_INERTIA, 0.0)],
            "rotor_polar_inertia",
            "= 0",
        ),
        // (The plant prints 1e308 in full: the name and "invalid" are checked.)
        (&[(vr::INITIAL_X, 1e308)], "initial_x", "invalid"),
        (&[(vr::INITIAL_Y, -1.0)], "initial_y", "-1"),
        (
            &[(vr::INITIAL_X, 0.9 * c), (vr::INITIAL_Y, -0.9 * c)],
            "initial_x",
            "clearance",
        ),
        (&[(vr::MIN_STEP, 1e-6), (vr::MAX_STEP, 1e-7)], "step", "1e-"),
    ];
    for (reals, name, value) in cases {
        let f = instance();
        assert_eq!(f.setup_experiment(None, 0.0, None), OK);
        assert_eq!(f.enter_initialization_mode(), OK);
        for (r, x) in *reals {
            assert_eq!(f.set_real(&[*r], &[*x]), OK, "{}", message(&f));
        }
        assert_eq!(f.exit_initialization_mode(), ERROR, "{reals:?} accepted");
        let m = message(&f);
        assert!(m.contains(name) && m.contains(value), "{name} {value}: {m}");
        assert_eq!(f.reset(), OK, "Reset leads out of Error");
        assert_eq!(f.initialize(0.0, None, &[]), OK);
    }
}

#[test]
fn bad_communication_steps_are_refused_with_the_value() {
    let f = plant(Some(0.01), &[], &[]);
    for h in [
        0.0,
        -1e-4,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        -1e308,
    ] {
        assert_eq!(f.do_step(0.0, h), ERROR, "h = {h}");
        let m = message(&f);
        assert!(
            m.contains("communicationStepSize") && m.contains(&shown(h)),
            "{m}"
        );
    }
    for h in [0.01 + 1e-6, 1.0, 1e300, f64::MAX] {
        assert_eq!(f.do_step(0.0, h), ERROR, "h = {h}");
        let m = message(&f);
        assert!(m.contains("stop time") && m.contains(&shown(h)), "{m}");
    }
    for k in 0..100 {
        assert_eq!(f.do_step(k as f64 * 1e-4, 1e-4), OK, "{}", message(&f));
    }
    assert_eq!(f.do_step(0.01, 1e-4), ERROR, "past the stop time");
    assert!(message(&f).contains("stop time"));
}

/// Inputs that are finite but absurd: the plant reports that it cannot go on, it does not
/// hang or crash.
#[test]
fn absurd_forces_stop_the_plant_with_a_message() {
    for force in [1e308, -1e308, 1e30] {
        let f = plant(None, &[], &[]);
        assert_eq!(
            f.set_real(&[vr::AMB_FORCE_X, vr::AMB_FORCE_Y], &[force, force]),
            OK
        );
        let start = Instant::now();
        let s = f.do_step(0.0, 1e-3);
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "{:?}",
            start.elapsed()
        );
        let m = message(&f);
        match s {
            DISCARD => assert_eq!(f.terminated(), Ok(true), "{m}"),
            ERROR => assert!(!m.is_empty()),
            s => panic!("force {force}: status {s}: {m}"),
        }
    }
}

#[test]
fn an_integration_that_cannot_proceed_is_discard_and_terminated() {
    // The error control cannot reach the tolerance without steps below min_step.
    let f = plant(
        None,
        &[
            (vr::REL_TOL, 1e-12),
            (vr::ABS_TOL, 1e-15),
            (vr::MIN_STEP, 1e-6),
            (vr::MAX_STEP, 1e-3),
            (vr::INITIAL_VY, -10.0),
        ],
        &[],
    );
    let start = Instant::now();
    let mut t = 0.0;
    let mut outcome = OK;
    for _ in 0..200 {
        outcome = f.do_step(t, 1e-3);
        if outcome != OK {
            break;
        }
        t += 1e-3;
    }
    assert!(start.elapsed() < Duration::from_secs(20));
    assert_eq!(outcome, DISCARD, "{}", message(&f));
    assert_eq!(f.terminated(), Ok(true));
    assert_eq!(f.last_successful_time(), Ok(t));
    assert_eq!(f.do_step(t, 1e-3), ERROR, "no step after the plant stopped");
    assert_eq!(f.terminate(), OK);

    // Too many integrator steps in one communication step.
    let f = plant(None, &[], &[(vr::MAX_STEPS, 3)]);
    assert_eq!(f.do_step(0.0, 0.1), DISCARD);
    assert_eq!(f.terminated(), Ok(true));
    assert!(message(&f).is_empty() || message(&f).contains("step"));
}

/// Without a stop time, an enormous step cannot take fewer than step / max_step integrator
/// steps: when that is more than max_steps, the plant says so at once instead of integrating
/// for minutes before giving up.
#[test]
fn an_enormous_step_is_discarded_at_once() {
    for h in [1e300, f64::MAX, 1e6] {
        let mut args = fmu_export::harness::InstantiateArgs::new("huge", GUID);
        args.logging_on = true;
        let f = Fmu::instantiate_with(API, args).unwrap();
        assert_eq!(f.initialize(0.0, None, &[]), OK);
        let start = Instant::now();
        let s = f.do_step(0.0, h);
        assert!(
            start.elapsed() < Duration::from_secs(2),
            "h = {h}: {:?}",
            start.elapsed()
        );
        assert_eq!(s, DISCARD, "h = {h}");
        assert_eq!(f.terminated(), Ok(true));
        let m = message(&f);
        assert!(m.contains("max_steps") && m.contains(&shown(h)), "{m}");
        assert_eq!(f.last_successful_time(), Ok(0.0));
    }
}

/// Regression (found by fuzzing DeSerializeFMUstate): a well-sealed state whose plant
/// parameters were altered (here min_step 1e-300) was accepted, and stepping it then ran for
/// minutes. The restored plant's parameters are now validated and compared with the
/// parameter variables.
#[test]
fn a_deserialized_state_with_altered_plant_parameters_is_refused() {
    let marker = 3.21e-13;
    let f = plant(None, &[(vr::MIN_STEP, marker)], &[]);
    assert_eq!(f.do_step(0.0, 1e-3), OK);
    let s = f.get_fmu_state(None).unwrap();
    let bytes = f.serialize_fmu_state(s).unwrap();
    let mut payload = fmu_export::serial::open(GUID, &bytes).unwrap().to_vec();
    let pattern = marker.to_le_bytes();
    let at: Vec<usize> = payload
        .windows(8)
        .enumerate()
        .filter(|(_, w)| *w == pattern)
        .map(|(i, _)| i)
        .collect();
    assert!(
        at.len() >= 2,
        "the variables and the plant both hold min_step: {at:?}"
    );
    // The first is the variable; the others are the plant's copy.
    for i in &at[1..] {
        payload[*i..*i + 8].copy_from_slice(&1e-300f64.to_le_bytes());
    }
    let sealed = fmu_export::serial::seal(GUID, &payload);
    assert_eq!(f.deserialize_fmu_state(&sealed), Err(ERROR));
    let m = message(&f);
    assert!(
        m.contains("inconsistent FMU state") && m.contains("min_step"),
        "{m}"
    );
    // The untouched bytes still deserialize.
    assert!(f.deserialize_fmu_state(&bytes).is_ok());
}
