//! RotorTdb: bad values for every input and parameter, absurd parameters, bad communication
//! steps, steps past the stop time and integrations that cannot proceed, through the exported
//! C API. Each is refused at the right moment — at fmi2Set* when it is outside the XML's range
//! (or not finite), with fmi2Error and the one message of the export layer; at
//! fmi2ExitInitializationMode when only a relation between parameters rules it out — and a
//! plant that cannot integrate returns fmi2Discard with fmi2Terminated true, quickly, never
//! hanging.

use std::time::{Duration, Instant};

use fmu_export::harness::Fmu;
use fmu_export::harness::checks::{self, shown};
use rotor_tdb::fmi2::API;
use rotor_tdb::model_description::{GUID, MODEL_INFO, vr};

const OK: i32 = 0;
const DISCARD: i32 = 2;
const ERROR: i32 = 3;

fn instance() -> Fmu {
    Fmu::instantiate(API, "bad", GUID).expect("instantiates")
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

/// Every input and parameter of modelDescription.xml: its limits accepted, the next values
/// outside refused with fmi2Error and the one message format.
#[test]
fn every_range_of_the_xml_is_enforced_at_set() {
    let walk = checks::every_range_is_enforced(API, GUID, &MODEL_INFO);
    // amb_force_x, amb_force_y and every parameter but the four Booleans.
    assert_eq!(walk.variables, 67, "{walk:?}");
}

/// Every parameter at each limit of its range initialises and steps, but for the limits that
/// a relation between the plant's parameters rules out with the others at their defaults:
/// exactly these, each refused naming the parameter of the relation.
#[test]
fn every_parameter_limit_initialises_unless_a_relation_refuses_it() {
    let refused = checks::parameter_limits_initialise(API, GUID, &MODEL_INFO, 1e-3, 5);
    let got: Vec<(&str, f64, &str)> = refused
        .iter()
        .map(|(name, x, m)| {
            let parameter = m.split('`').nth(1).unwrap_or_default();
            (*name, *x, parameter)
        })
        .collect();
    // The initial position inside the bore, here of the default clearance.
    let expected: &[(&str, f64, &str)] = &[
        ("initial_x", -5e-3, "initial_x"),
        ("initial_x", 5e-3, "initial_x"),
        ("initial_y", -5e-3, "initial_x"),
        ("initial_y", 5e-3, "initial_x"),
    ];
    assert_eq!(got, expected, "{refused:#?}");
}

/// Values each inside its range that together break a relation the plant needs: refused at
/// fmi2ExitInitializationMode naming the parameter and the relation; Reset leads out.
#[test]
fn parameters_that_break_a_relation_are_refused_at_initialisation() {
    const C: f64 = 2.5e-4;
    /// Values set, the parameter the message names, the relation it states.
    type Case = (&'static [(u32, f64)], &'static str, &'static str);
    let cases: &[Case] = &[
        (
            &[(vr::INITIAL_X, 0.9 * C), (vr::INITIAL_Y, -0.9 * C)],
            "initial_x",
            "inside the clearance",
        ),
        (
            &[(vr::INITIAL_Y, -1.2 * C), (vr::CLEARANCE_WEAR, 0.1 * C)],
            "initial_x",
            "clearance + clearance_wear",
        ),
        (
            &[(vr::MIN_STEP, 1e-6), (vr::MAX_STEP, 1e-7)],
            "min_step",
            "below max_step",
        ),
    ];
    for (reals, name, relation) in cases {
        let f = instance();
        assert_eq!(f.setup_experiment(None, 0.0, None), OK);
        assert_eq!(f.enter_initialization_mode(), OK);
        for (r, x) in *reals {
            assert_eq!(f.set_real(&[*r], &[*x]), OK, "{}", message(&f));
        }
        assert_eq!(f.exit_initialization_mode(), ERROR, "{reals:?} accepted");
        let m = message(&f);
        assert!(
            m.contains(&format!("`{name}`")) && m.contains(relation),
            "{name} {relation}: {m}"
        );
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
/// minutes. The restored plant's parameters must now be those of the parameter variables,
/// which the export layer checks against their ranges.
#[test]
fn a_deserialized_state_with_altered_plant_parameters_is_refused() {
    let marker = 3.21e-13;
    let f = plant(None, &[(vr::MIN_STEP, marker)], &[]);
    assert_eq!(f.do_step(0.0, 1e-3), OK);
    let s = f.get_fmu_state(None).unwrap();
    let bytes = f.serialize_fmu_state(s).unwrap();
    let at = checks::places_of(GUID, &bytes, marker);
    assert!(
        at.len() >= 2,
        "the variables and the plant both hold min_step: {at:?}"
    );
    let altered = |places: &[usize]| checks::altered_state(GUID, &bytes, places, 1e-300);
    // The first is the variable; the others are the plant's copy.
    assert_eq!(f.deserialize_fmu_state(&altered(&at[1..])), Err(ERROR));
    assert_eq!(
        message(&f),
        "fmi2DeSerializeFMUstate: inconsistent FMU state: the plant's parameters differ from the parameter variables"
    );
    // Both: the variable is outside its range, refused as fmi2SetReal would refuse it.
    assert_eq!(f.deserialize_fmu_state(&altered(&at)), Err(ERROR));
    let v = MODEL_INFO.by_name("min_step").unwrap();
    assert_eq!(
        message(&f),
        format!(
            "fmi2DeSerializeFMUstate: inconsistent FMU state: {}",
            checks::refusal(v, 1e-300)
        )
    );
    // The untouched bytes still deserialize.
    assert!(f.deserialize_fmu_state(&bytes).is_ok());
}
