//! The misuse matrix: every exported `fmi2*` function called in every state an instance can
//! reach (and after an error, after a refused call, after a reset, after another instance was
//! freed), checked against the FMI 2.0 Co-Simulation state table written out independently
//! here from the standard (FMI 2.0.4, section 4.2.4), not taken from `Call::allowed`.
//!
//! For each (scenario, function) pair a fresh instance is driven into the scenario, the
//! function is called once with valid arguments and the test checks:
//! - the status: `fmi2OK` where the standard allows the call and the FMU supports it,
//!   `fmi2Discard` where a status value is not available, `fmi2Error` otherwise;
//! - a refusal logs a message naming the function (and, for a state refusal, the state);
//! - a refused call changes nothing (state, time, variables, model, FMU states held);
//! - an accepted call leads to the state the standard's transition prescribes.
//!
//! It prints the counts: calls tried, accepted, discarded, refused.
//!
//! The test calls the C functions through raw pointers (instead of the safe harness) so that
//! it reaches every one of them and can look at the instance behind the `fmi2Component`.

use core::ffi::{CStr, c_char, c_void};
use std::ffi::CString;
use std::sync::Mutex;

use fmu_export::export::Component;
use fmu_export::types::*;
use fmu_export::{Api, State};

use fmu_test_model::{GUID, Integrator, fmi2, vr};

const OK: i32 = 0;
const DISCARD: i32 = 2;
const ERROR: i32 = 3;
const FATAL: i32 = 4;

// ----- a minimal raw importer ------------------------------------------------------------------

#[derive(Default)]
struct Log(Mutex<Vec<(i32, String)>>);

/// # Safety
/// Called by the FMU with `env` = the `Log` of the instance and NUL-terminated strings.
unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    _instance: fmi2String,
    status: fmi2Status,
    _category: fmi2String,
    format: fmi2String,
    arg: *const c_char,
) {
    // SAFETY: the FMU passes "%s" and one NUL-terminated string argument.
    let text = unsafe {
        assert_eq!(CStr::from_ptr(format).to_bytes(), b"%s");
        CStr::from_ptr(arg).to_string_lossy().into_owned()
    };
    // SAFETY: `env` is the boxed `Log` owned by the `Raw` that instantiated the component.
    let log = unsafe { &*(env as *const Log) };
    log.0.lock().unwrap().push((status, text));
}

fn logger() -> fmi2CallbackLogger {
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        *const c_char,
    );
    let f: Fixed = record;
    // SAFETY: on Linux x86_64 and aarch64 the first variadic pointer argument is passed where a
    // sixth fixed pointer parameter is, and the FMU passes exactly one ("%s" and its text).
    Some(unsafe { core::mem::transmute::<Fixed, _>(f) })
}

struct Raw {
    c: fmi2Component,
    log: Box<Log>,
    _callbacks: Box<fmi2CallbackFunctions>,
    freed: bool,
}

const API: Api = fmi2::API;

impl Raw {
    fn new(name: &str) -> Raw {
        let log = Box::new(Log::default());
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: logger(),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &*log as *const Log as *mut c_void,
        });
        let name = CString::new(name).unwrap();
        let guid = CString::new(GUID).unwrap();
        // SAFETY: live strings and callbacks that outlive the component.
        let c = unsafe {
            (API.instantiate)(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                core::ptr::null(),
                &*callbacks,
                FMI2_FALSE,
                FMI2_TRUE,
            )
        };
        assert!(!c.is_null(), "instantiates");
        Raw {
            c,
            log,
            _callbacks: callbacks,
            freed: false,
        }
    }

    fn comp(&self) -> &Component<Integrator> {
        assert!(!self.freed);
        // SAFETY: `c` was returned by fmi2Instantiate of this model and is not freed.
        unsafe { &*(self.c as *const Component<Integrator>) }
    }

    fn state(&self) -> State {
        self.comp().instance.state()
    }

    fn time(&self) -> f64 {
        self.comp().instance.time()
    }

    /// Everything a refused call must leave as it was.
    fn fingerprint(&self) -> (State, u64, Vec<u8>, Vec<u8>, usize) {
        let i = &self.comp().instance;
        (
            i.state(),
            i.time().to_bits(),
            postcard::to_allocvec(i.vars()).unwrap(),
            postcard::to_allocvec(&i.model()).unwrap(),
            i.fmu_state_count(),
        )
    }

    fn take_log(&self) -> Vec<(i32, String)> {
        std::mem::take(&mut *self.log.0.lock().unwrap())
    }

    // A few calls used to drive instances into a scenario.
    fn setup(&self) -> i32 {
        // SAFETY: live component.
        unsafe { (API.setup_experiment)(self.c, FMI2_FALSE, 0.0, 0.0, FMI2_TRUE, 10.0) }
    }
    fn enter(&self) -> i32 {
        // SAFETY: live component.
        unsafe { (API.enter_initialization_mode)(self.c) }
    }
    fn exit(&self) -> i32 {
        // SAFETY: live component.
        unsafe { (API.exit_initialization_mode)(self.c) }
    }
    fn set_real(&self, vr: u32, v: f64) -> i32 {
        // SAFETY: live component, one value.
        unsafe { (API.set_real)(self.c, &vr, 1, &v) }
    }
    fn step(&self, h: f64) -> i32 {
        let t = self.time();
        // SAFETY: live component.
        unsafe { (API.do_step)(self.c, t, h, FMI2_TRUE) }
    }
    fn get_state(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = core::ptr::null_mut();
        // SAFETY: live component, writable handle.
        assert_eq!(unsafe { (API.get_fmu_state)(self.c, &mut s) }, OK);
        s
    }
    fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        // SAFETY: live component; the buffer has `n` bytes.
        unsafe {
            assert_eq!((API.serialized_fmu_state_size)(self.c, s, &mut n), OK);
            let mut buf = vec![0u8; n];
            assert_eq!(
                (API.serialize_fmu_state)(self.c, s, buf.as_mut_ptr().cast(), n),
                OK
            );
            buf
        }
    }
    fn initialize(&self) {
        assert_eq!(self.setup(), OK);
        assert_eq!(self.enter(), OK);
        assert_eq!(self.set_real(vr::U, 1.0), OK);
        assert_eq!(self.exit(), OK);
    }
}

impl Drop for Raw {
    fn drop(&mut self) {
        if !self.freed {
            // SAFETY: live component, not used after this.
            unsafe { (API.free_instance)(self.c) }
        }
    }
}

// ----- the standard's state table ----------------------------------------------------------------

/// Every function the FMU exports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum F {
    GetTypesPlatform,
    GetVersion,
    SetDebugLogging,
    Instantiate,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
}

const ALL: [F; 44] = {
    use F::*;
    [
        GetTypesPlatform,
        GetVersion,
        SetDebugLogging,
        Instantiate,
        FreeInstance,
        SetupExperiment,
        EnterInitializationMode,
        ExitInitializationMode,
        Terminate,
        Reset,
        GetReal,
        GetInteger,
        GetBoolean,
        GetString,
        SetReal,
        SetInteger,
        SetBoolean,
        SetString,
        GetFMUstate,
        SetFMUstate,
        FreeFMUstate,
        SerializedFMUstateSize,
        SerializeFMUstate,
        DeSerializeFMUstate,
        GetDirectionalDerivative,
        SetRealInputDerivatives,
        GetRealOutputDerivatives,
        DoStep,
        CancelStep,
        GetStatus,
        GetRealStatus,
        GetIntegerStatus,
        GetBooleanStatus,
        GetStringStatus,
        EnterEventMode,
        NewDiscreteStates,
        EnterContinuousTimeMode,
        CompletedIntegratorStep,
        SetTime,
        SetContinuousStates,
        GetDerivatives,
        GetEventIndicators,
        GetContinuousStates,
        GetNominalsOfContinuousStates,
    ]
};

impl F {
    fn name(self) -> String {
        let n = format!("{self:?}");
        format!("fmi2{n}")
    }

    fn is_model_exchange(self) -> bool {
        use F::*;
        matches!(
            self,
            EnterEventMode
                | NewDiscreteStates
                | EnterContinuousTimeMode
                | CompletedIntegratorStep
                | SetTime
                | SetContinuousStates
                | GetDerivatives
                | GetEventIndicators
                | GetContinuousStates
                | GetNominalsOfContinuousStates
        )
    }
}

/// The FMI 2.0 Co-Simulation state table (FMI 2.0.4, 4.2.4): whether `f` may be called in
/// state `s`. Model Exchange functions are not part of a Co-Simulation FMU's table.
fn standard_allows(f: F, s: State) -> bool {
    use F::*;
    use State::*;
    let any_but_fatal = !matches!(s, Fatal);
    let settled = matches!(
        s,
        Instantiated
            | InitializationMode
            | StepComplete
            | StepFailed
            | StepCanceled
            | Terminated
            | Error
    );
    let after_init = matches!(
        s,
        InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error
    );
    let settable = matches!(s, Instantiated | InitializationMode | StepComplete);
    match f {
        GetTypesPlatform | GetVersion => true,
        Instantiate => true, // creates another instance; the current one is not involved
        SetDebugLogging => any_but_fatal,
        FreeInstance | Reset => settled,
        SetupExperiment | EnterInitializationMode => matches!(s, Instantiated),
        ExitInitializationMode => matches!(s, InitializationMode),
        Terminate => matches!(s, StepComplete | StepFailed),
        GetReal | GetInteger | GetBoolean | GetString => after_init,
        SetReal | SetInteger | SetBoolean | SetString => settable,
        GetFMUstate
        | SetFMUstate
        | FreeFMUstate
        | SerializedFMUstateSize
        | SerializeFMUstate
        | DeSerializeFMUstate => settled,
        GetDirectionalDerivative => after_init,
        SetRealInputDerivatives => settable,
        GetRealOutputDerivatives => matches!(
            s,
            StepComplete | StepFailed | StepCanceled | Terminated | Error
        ),
        DoStep => matches!(s, StepComplete),
        CancelStep => matches!(s, StepInProgress),
        GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
            matches!(
                s,
                StepComplete | StepInProgress | StepFailed | StepCanceled | Terminated
            )
        }
        _ if f.is_model_exchange() => false,
        _ => unreachable!(),
    }
}

/// What the standard (and this FMU's capability flags) prescribe for an allowed call made with
/// valid arguments.
#[derive(Debug, PartialEq)]
enum Outcome {
    /// fmi2OK, and the instance then is in this state (None: freed; Some(s) unchanged = s).
    Ok(Option<State>),
    /// fmi2Discard: the status asked for is not available (no asynchronous fmi2DoStep).
    Discard,
    /// fmi2Error with a message: a feature the capability flags declare absent, or a fixed
    /// parameter set after initialisation.
    Refused(&'static str),
}

fn allowed_outcome(f: F, s: State) -> Outcome {
    use F::*;
    match f {
        FreeInstance => Outcome::Ok(None),
        EnterInitializationMode => Outcome::Ok(Some(State::InitializationMode)),
        ExitInitializationMode => Outcome::Ok(Some(State::StepComplete)),
        Terminate => Outcome::Ok(Some(State::Terminated)),
        Reset => Outcome::Ok(Some(State::Instantiated)),
        DoStep => Outcome::Ok(Some(State::StepComplete)),
        // canInterpolateInputs, maxOutputDerivativeOrder, providesDirectionalDerivative false.
        GetDirectionalDerivative | SetRealInputDerivatives | GetRealOutputDerivatives => {
            Outcome::Refused("not supported")
        }
        // No fmi2Pending ever, so the asynchronous statuses are not available.
        GetStatus | GetIntegerStatus | GetStringStatus => Outcome::Discard,
        // `mode` and `label` are fixed parameters.
        SetInteger | SetString if s == State::StepComplete => {
            Outcome::Refused("before initialisation ends")
        }
        _ => Outcome::Ok(Some(s)),
    }
}

// ----- scenarios -----------------------------------------------------------------------------------

/// An instance driven into a scenario, with an FMU state taken in it (or before it, where
/// that is not possible) and that state's serialized bytes.
struct Prepared {
    raw: Raw,
    handle: fmi2FMUstate,
    bytes: Vec<u8>,
    /// Kept alive while the scenario runs (the sibling instances of some scenarios).
    _others: Vec<Raw>,
}

const SCENARIOS: [&str; 13] = [
    "Instantiated",
    "InitializationMode",
    "StepComplete",
    "StepFailed (Discard, terminated)",
    "Terminated",
    "Error (model failure in DoStep)",
    "Error (failure at ExitInitializationMode)",
    "Fatal (panic in DoStep)",
    "Instantiated after Reset from Error",
    "StepComplete after refused calls",
    "StepComplete after another instance was freed",
    "StepComplete restored from a deserialized state",
    "Terminated after Reset and a second run",
];

fn prepare(scenario: usize) -> Prepared {
    let raw = Raw::new("matrix");
    let mut others = Vec::new();
    let mut pre = None;
    match scenario {
        0 => {}
        1 => {
            assert_eq!(raw.setup(), OK);
            assert_eq!(raw.enter(), OK);
        }
        2 => {
            raw.initialize();
            assert_eq!(raw.step(0.1), OK);
        }
        3 => {
            assert_eq!(raw.setup(), OK);
            assert_eq!(raw.enter(), OK);
            assert_eq!(raw.set_real(vr::U, 1.0), OK);
            assert_eq!(raw.set_real(vr::LIMIT, 0.15), OK);
            assert_eq!(raw.exit(), OK);
            assert_eq!(raw.step(0.1), OK);
            assert_eq!(raw.step(0.1), DISCARD);
        }
        4 => {
            raw.initialize();
            assert_eq!(raw.step(0.1), OK);
            // SAFETY: live component.
            assert_eq!(unsafe { (API.terminate)(raw.c) }, OK);
        }
        5 => {
            assert_eq!(raw.setup(), OK);
            assert_eq!(raw.enter(), OK);
            assert_eq!(raw.set_real(vr::FAIL_AT, 0.1), OK);
            assert_eq!(raw.exit(), OK);
            assert_eq!(raw.step(0.1), OK);
            assert_eq!(raw.step(0.1), ERROR);
        }
        6 => {
            assert_eq!(raw.setup(), OK);
            assert_eq!(raw.enter(), OK);
            assert_eq!(raw.set_real(vr::LIMIT, -1.0), OK);
            assert_eq!(raw.exit(), ERROR);
        }
        7 => {
            assert_eq!(raw.setup(), OK);
            assert_eq!(raw.enter(), OK);
            assert_eq!(raw.set_real(vr::PANIC_AT, 0.1), OK);
            assert_eq!(raw.exit(), OK);
            assert_eq!(raw.step(0.1), OK);
            let h = raw.get_state();
            pre = Some((h, raw.serialize(h)));
            assert_eq!(raw.step(0.1), FATAL);
        }
        8 => {
            assert_eq!(raw.setup(), OK);
            assert_eq!(raw.enter(), OK);
            assert_eq!(raw.set_real(vr::FAIL_AT, 0.0), OK);
            assert_eq!(raw.exit(), OK);
            assert_eq!(raw.step(0.1), ERROR);
            // SAFETY: live component.
            assert_eq!(unsafe { (API.reset)(raw.c) }, OK);
        }
        9 => {
            raw.initialize();
            assert_eq!(raw.step(0.1), OK);
            // A refused call of each kind: wrong state, wrong argument, wrong variable.
            assert_eq!(raw.enter(), ERROR);
            // SAFETY: live component.
            assert_eq!(unsafe { (API.do_step)(raw.c, 0.0, 0.1, 1) }, ERROR);
            assert_eq!(raw.set_real(vr::Y, 1.0), ERROR);
            assert_eq!(raw.set_real(vr::U, f64::NAN), ERROR);
            assert_eq!(raw.step(-1.0), ERROR);
        }
        10 => {
            let sibling = Raw::new("sibling");
            sibling.initialize();
            assert_eq!(sibling.step(0.1), OK);
            raw.initialize();
            let late = Raw::new("late");
            late.initialize();
            drop(sibling);
            assert_eq!(raw.step(0.1), OK);
            drop(late);
            others.push(Raw::new("survivor"));
        }
        11 => {
            let donor = Raw::new("donor");
            donor.initialize();
            assert_eq!(donor.step(0.1), OK);
            let h = donor.get_state();
            let bytes = donor.serialize(h);
            drop(donor);
            let mut s: fmi2FMUstate = core::ptr::null_mut();
            // SAFETY: live component, `bytes` readable, `s` writable.
            unsafe {
                assert_eq!(
                    (API.de_serialize_fmu_state)(raw.c, bytes.as_ptr().cast(), bytes.len(), &mut s),
                    OK
                );
                assert_eq!((API.set_fmu_state)(raw.c, s), OK);
            }
            assert_eq!(raw.state(), State::StepComplete);
            assert_eq!(raw.step(0.1), OK);
        }
        12 => {
            raw.initialize();
            assert_eq!(raw.step(0.5), OK);
            // SAFETY: live component.
            unsafe {
                assert_eq!((API.reset)(raw.c), OK);
            }
            raw.initialize();
            assert_eq!(raw.step(0.5), OK);
            // SAFETY: live component.
            unsafe {
                assert_eq!((API.terminate)(raw.c), OK);
            }
        }
        _ => unreachable!(),
    }
    let (handle, bytes) = match pre {
        Some(p) => p,
        None => {
            let h = raw.get_state();
            let b = raw.serialize(h);
            (h, b)
        }
    };
    raw.take_log();
    Prepared {
        raw,
        handle,
        bytes,
        _others: others,
    }
}

/// Calls `f` once with valid arguments; returns its status (OK for functions without one).
fn call(p: &mut Prepared, f: F) -> i32 {
    let c = p.raw.c;
    let mut x = [0.0f64; 2];
    let mut i = [0 as fmi2Integer; 2];
    let mut b = [0 as fmi2Boolean; 2];
    let mut st: fmi2Status = -1;
    let mut sp: fmi2String = core::ptr::null();
    let mut handle: fmi2FMUstate = core::ptr::null_mut();
    let order = [1 as fmi2Integer];
    let mut event_info = [0u8; 64];
    let category = c"logEvents";
    let cats = [category.as_ptr()];
    let label = c"matrix";
    let labels = [label.as_ptr()];
    let time = p.raw.time();
    // SAFETY: `c` is live; every pointer passed is valid for the length given.
    unsafe {
        match f {
            F::GetTypesPlatform => {
                assert_eq!(CStr::from_ptr((API.get_types_platform)()), c"default");
                OK
            }
            F::GetVersion => {
                assert_eq!(CStr::from_ptr((API.get_version)()), c"2.0");
                OK
            }
            F::Instantiate => {
                drop(Raw::new("another"));
                OK
            }
            F::SetDebugLogging => (API.set_debug_logging)(c, FMI2_TRUE, 1, cats.as_ptr()),
            F::FreeInstance => {
                let before = p.raw.state();
                (API.free_instance)(c);
                // fmi2FreeInstance returns nothing: whether it freed shows in the tag, which
                // the export layer clears; a refused free leaves a live instance.
                let refused = standard_refuses_free(before);
                if refused {
                    ERROR
                } else {
                    p.raw.freed = true;
                    OK
                }
            }
            F::SetupExperiment => (API.setup_experiment)(c, FMI2_TRUE, 1e-6, 0.0, FMI2_TRUE, 10.0),
            F::EnterInitializationMode => (API.enter_initialization_mode)(c),
            F::ExitInitializationMode => (API.exit_initialization_mode)(c),
            F::Terminate => (API.terminate)(c),
            F::Reset => (API.reset)(c),
            F::GetReal => (API.get_real)(c, &vr::Y, 1, x.as_mut_ptr()),
            F::GetInteger => (API.get_integer)(c, &vr::STEPS, 1, i.as_mut_ptr()),
            F::GetBoolean => (API.get_boolean)(c, &vr::POSITIVE, 1, b.as_mut_ptr()),
            F::GetString => (API.get_string)(c, &vr::LABEL, 1, &mut sp),
            F::SetReal => (API.set_real)(c, &vr::U, 1, &0.5),
            F::SetInteger => (API.set_integer)(c, &vr::MODE, 1, &1),
            // No settable Boolean in the test model: an empty call tests the state check.
            F::SetBoolean => (API.set_boolean)(c, &vr::POSITIVE, 0, b.as_ptr()),
            F::SetString => (API.set_string)(c, &vr::LABEL, 1, labels.as_ptr()),
            F::GetFMUstate => (API.get_fmu_state)(c, &mut handle),
            F::SetFMUstate => (API.set_fmu_state)(c, p.handle),
            F::FreeFMUstate => {
                let mut h = p.handle;
                (API.free_fmu_state)(c, &mut h)
            }
            F::SerializedFMUstateSize => {
                let mut n = 0usize;
                (API.serialized_fmu_state_size)(c, p.handle, &mut n)
            }
            F::SerializeFMUstate => {
                let mut buf = vec![0u8; p.bytes.len()];
                (API.serialize_fmu_state)(c, p.handle, buf.as_mut_ptr().cast(), buf.len())
            }
            F::DeSerializeFMUstate => {
                (API.de_serialize_fmu_state)(c, p.bytes.as_ptr().cast(), p.bytes.len(), &mut handle)
            }
            F::GetDirectionalDerivative => {
                let (known, unknown) = (x[0], &mut x[1]);
                (API.get_directional_derivative)(c, &vr::Y, 1, &vr::U, 1, &known, unknown)
            }
            F::SetRealInputDerivatives => {
                (API.set_real_input_derivatives)(c, &vr::U, 1, order.as_ptr(), x.as_ptr())
            }
            F::GetRealOutputDerivatives => {
                (API.get_real_output_derivatives)(c, &vr::Y, 1, order.as_ptr(), x.as_mut_ptr())
            }
            F::DoStep => (API.do_step)(c, time, 0.1, FMI2_TRUE),
            F::CancelStep => (API.cancel_step)(c),
            F::GetStatus => (API.get_status)(c, FMI2_DO_STEP_STATUS, &mut st),
            F::GetRealStatus => (API.get_real_status)(c, FMI2_LAST_SUCCESSFUL_TIME, &mut x[0]),
            F::GetIntegerStatus => (API.get_integer_status)(c, FMI2_DO_STEP_STATUS, &mut i[0]),
            F::GetBooleanStatus => (API.get_boolean_status)(c, FMI2_TERMINATED, &mut b[0]),
            F::GetStringStatus => (API.get_string_status)(c, FMI2_PENDING_STATUS, &mut sp),
            F::EnterEventMode => (API.enter_event_mode)(c),
            F::NewDiscreteStates => (API.new_discrete_states)(c, event_info.as_mut_ptr().cast()),
            F::EnterContinuousTimeMode => (API.enter_continuous_time_mode)(c),
            F::CompletedIntegratorStep => {
                let (a, z) = b.split_at_mut(1);
                (API.completed_integrator_step)(c, FMI2_TRUE, &mut a[0], &mut z[0])
            }
            F::SetTime => (API.set_time)(c, time),
            F::SetContinuousStates => (API.set_continuous_states)(c, x.as_ptr(), 0),
            F::GetDerivatives => (API.get_derivatives)(c, x.as_mut_ptr(), 0),
            F::GetEventIndicators => (API.get_event_indicators)(c, x.as_mut_ptr(), 0),
            F::GetContinuousStates => (API.get_continuous_states)(c, x.as_mut_ptr(), 0),
            F::GetNominalsOfContinuousStates => {
                (API.get_nominals_of_continuous_states)(c, x.as_mut_ptr(), 0)
            }
        }
    }
}

/// fmi2FreeInstance is refused only where the standard refuses it and the layer does too. The
/// layer frees in Fatal as well (so the importer can reclaim the memory): an extension the
/// standard leaves open, as it allows no call at all after fmi2Fatal.
fn standard_refuses_free(s: State) -> bool {
    !standard_allows(F::FreeInstance, s) && s != State::Fatal
}

/// The Fatal scenario panics on purpose: keep those panics out of the test output.
fn quiet_model_panics() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let text = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .unwrap_or("");
        if !text.starts_with("matrix panic") {
            default(info);
        }
    }));
}

#[derive(Default, Debug)]
struct Counts {
    tried: usize,
    accepted: usize,
    discarded: usize,
    refused: usize,
}

#[test]
fn every_function_in_every_state() {
    quiet_model_panics();
    let mut counts = Counts::default();
    let mut failures = Vec::new();
    let mut seen_states = Vec::new();
    for (k, scenario) in SCENARIOS.iter().enumerate() {
        for f in ALL {
            let mut p = prepare(k);
            let state = p.raw.state();
            if !seen_states.contains(&state) {
                seen_states.push(state);
            }
            let before = p.raw.fingerprint();
            let status = call(&mut p, f);
            counts.tried += 1;
            let log = if p.raw.freed {
                Vec::new()
            } else {
                p.raw.take_log()
            };
            let mut fail = |what: String| {
                failures.push(format!("[{scenario}] {}: {what}", f.name()));
            };
            let allowed =
                standard_allows(f, state) || (f == F::FreeInstance && state == State::Fatal);
            let expected = if matches!(
                f,
                F::GetDirectionalDerivative
                    | F::SetRealInputDerivatives
                    | F::GetRealOutputDerivatives
            ) {
                // Declared absent by the capability flags: refused as such in every state.
                Outcome::Refused("not supported")
            } else if allowed {
                allowed_outcome(f, state)
            } else if f.is_model_exchange() {
                // Not in a Co-Simulation FMU's table at all: refused in every state as such.
                Outcome::Refused("Co-Simulation only")
            } else {
                Outcome::Refused("not allowed in state")
            };
            match (&expected, status) {
                (Outcome::Ok(next), OK) => {
                    counts.accepted += 1;
                    if let Some(next) = next {
                        let now = p.raw.state();
                        if now != *next {
                            fail(format!("accepted, state is {now:?}, expected {next:?}"));
                        }
                    } else if !p.raw.freed {
                        fail("accepted but not freed".into());
                    }
                }
                (Outcome::Discard, DISCARD) | (Outcome::Refused(_), ERROR) => {
                    if status == DISCARD {
                        counts.discarded += 1;
                    } else {
                        counts.refused += 1;
                    }
                    if p.raw.fingerprint() != before {
                        fail(format!("status {status} but the instance changed"));
                    }
                    let needle = match &expected {
                        Outcome::Refused(n) => *n,
                        _ => "",
                    };
                    let named = log.iter().any(|(s, m)| {
                        *s == status
                            && (m.contains(&f.name())
                                || (f.is_model_exchange() && m.contains("Model Exchange")))
                            && m.contains(needle)
                    });
                    if !named {
                        fail(format!(
                            "status {status}: no message naming the call and {needle:?}: {log:?}"
                        ));
                    }
                    if needle == "not allowed in state" {
                        let with_state = log.iter().any(|(_, m)| m.contains(state.name()));
                        if !with_state {
                            fail(format!(
                                "refusal does not name state {}: {log:?}",
                                state.name()
                            ));
                        }
                    }
                }
                (e, s) => fail(format!("status {s}, expected {e:?}")),
            }
        }
    }
    println!(
        "misuse matrix: {} scenarios x {} functions: tried {}, accepted {}, discarded {}, refused {}",
        SCENARIOS.len(),
        ALL.len(),
        counts.tried,
        counts.accepted,
        counts.discarded,
        counts.refused
    );
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
    // StepInProgress and StepCanceled are never entered (fmi2DoStep is synchronous).
    for s in [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepFailed,
        State::Terminated,
        State::Error,
        State::Fatal,
    ] {
        assert!(seen_states.contains(&s), "no scenario reaches {s:?}");
    }
    assert_eq!(counts.tried, SCENARIOS.len() * ALL.len());
}

/// The layer's own table agrees with the standard's in every state, for every instance call.
#[test]
fn the_layers_table_is_the_standards() {
    use fmu_export::Call;
    let pairs: [(F, Call); 31] = [
        (F::SetDebugLogging, Call::SetDebugLogging),
        (F::SetupExperiment, Call::SetupExperiment),
        (F::EnterInitializationMode, Call::EnterInitializationMode),
        (F::ExitInitializationMode, Call::ExitInitializationMode),
        (F::Terminate, Call::Terminate),
        (F::Reset, Call::Reset),
        (F::GetReal, Call::GetReal),
        (F::GetInteger, Call::GetInteger),
        (F::GetBoolean, Call::GetBoolean),
        (F::GetString, Call::GetString),
        (F::SetReal, Call::SetReal),
        (F::SetInteger, Call::SetInteger),
        (F::SetBoolean, Call::SetBoolean),
        (F::SetString, Call::SetString),
        (F::GetFMUstate, Call::GetFmuState),
        (F::SetFMUstate, Call::SetFmuState),
        (F::FreeFMUstate, Call::FreeFmuState),
        (F::SerializedFMUstateSize, Call::SerializedFmuStateSize),
        (F::SerializeFMUstate, Call::SerializeFmuState),
        (F::DeSerializeFMUstate, Call::DeSerializeFmuState),
        (F::GetDirectionalDerivative, Call::GetDirectionalDerivative),
        (F::SetRealInputDerivatives, Call::SetRealInputDerivatives),
        (F::GetRealOutputDerivatives, Call::GetRealOutputDerivatives),
        (F::DoStep, Call::DoStep),
        (F::CancelStep, Call::CancelStep),
        (F::GetStatus, Call::GetStatus),
        (F::GetRealStatus, Call::GetRealStatus),
        (F::GetIntegerStatus, Call::GetIntegerStatus),
        (F::GetBooleanStatus, Call::GetBooleanStatus),
        (F::GetStringStatus, Call::GetStringStatus),
        (F::EnterEventMode, Call::ModelExchange),
    ];
    for (f, call) in pairs {
        for s in State::ALL {
            assert_eq!(
                call.allowed_in(s),
                standard_allows(f, s),
                "{} in {s:?}",
                f.name()
            );
        }
    }
    assert!(!Call::FreeInstance.allowed_in(State::Fatal));
    for s in State::ALL {
        if s != State::Fatal {
            assert_eq!(
                Call::FreeInstance.allowed_in(s),
                standard_allows(F::FreeInstance, s),
                "{s:?}"
            );
        }
    }
}

/// Regression: an FMU state taken in Error after a failed fmi2ExitInitializationMode (no
/// model yet) serialized but did not deserialize ("state Error without a model").
#[test]
fn a_state_taken_after_failed_initialisation_round_trips() {
    let raw = Raw::new("failed-init");
    assert_eq!(raw.setup(), OK);
    assert_eq!(raw.enter(), OK);
    assert_eq!(raw.set_real(vr::LIMIT, -1.0), OK);
    assert_eq!(raw.exit(), ERROR);
    let h = raw.get_state();
    let bytes = raw.serialize(h);
    let other = Raw::new("other");
    let mut s: fmi2FMUstate = core::ptr::null_mut();
    // SAFETY: live component, readable bytes, writable handle.
    unsafe {
        assert_eq!(
            (API.de_serialize_fmu_state)(other.c, bytes.as_ptr().cast(), bytes.len(), &mut s),
            OK,
            "{:?}",
            other.take_log()
        );
        assert_eq!((API.set_fmu_state)(other.c, s), OK);
        assert_eq!(other.state(), State::Error);
        assert_eq!((API.reset)(other.c), OK);
    }
    other.initialize();
    assert_eq!(other.step(0.1), OK);
}

/// A status the FMU cannot provide is fmi2Discard (FMI 2.0.4, 2.1.3), logged when asked.
#[test]
fn unavailable_statuses_are_discard() {
    let raw = Raw::new("status");
    raw.initialize();
    let mut st: fmi2Status = -1;
    let mut x = 0.0;
    let mut b: fmi2Boolean = 0;
    // SAFETY: live component, writable values.
    unsafe {
        assert_eq!(
            (API.get_status)(raw.c, FMI2_DO_STEP_STATUS, &mut st),
            DISCARD
        );
        assert_eq!(
            (API.get_real_status)(raw.c, FMI2_TERMINATED, &mut x),
            DISCARD
        );
        assert_eq!(
            (API.get_boolean_status)(raw.c, FMI2_DO_STEP_STATUS, &mut b),
            DISCARD
        );
        assert_eq!(
            (API.get_real_status)(raw.c, FMI2_LAST_SUCCESSFUL_TIME, &mut x),
            OK
        );
    }
    let log = raw.take_log();
    assert!(
        log.iter()
            .filter(|(s, _)| *s == DISCARD)
            .all(|(_, m)| m.contains("status kind")),
        "{log:?}"
    );
    assert_eq!(
        log.iter().filter(|(s, _)| *s == DISCARD).count(),
        3,
        "{log:?}"
    );
}

/// Regression (found by fuzzing DeSerializeFMUstate): a well-sealed state whose recorded
/// state is StepInProgress, StepCanceled or Fatal was accepted; set, it left an instance that
/// fmi2FreeInstance refused to free (a leak) or that nothing could use.
#[test]
fn deserialized_states_in_states_never_entered_are_refused() {
    let raw = Raw::new("crafted");
    raw.initialize();
    assert_eq!(raw.step(0.1), OK);
    let h = raw.get_state();
    let bytes = raw.serialize(h);
    let payload = fmu_export::serial::open(GUID, &bytes).unwrap().to_vec();
    // postcard writes the state first, as its variant index.
    assert_eq!(payload[0], 2, "StepComplete");
    for (index, name) in [(3u8, "StepInProgress"), (5, "StepCanceled"), (8, "Fatal")] {
        let mut crafted = payload.clone();
        crafted[0] = index;
        let sealed = fmu_export::serial::seal(GUID, &crafted);
        let mut s: fmi2FMUstate = core::ptr::null_mut();
        // SAFETY: live component, readable bytes, writable handle.
        let status = unsafe {
            (API.de_serialize_fmu_state)(raw.c, sealed.as_ptr().cast(), sealed.len(), &mut s)
        };
        assert_eq!(status, ERROR, "{name} accepted");
        let log = raw.take_log();
        assert!(log.iter().any(|(_, m)| m.contains(name)), "{log:?}");
    }
    assert_eq!(raw.state(), State::StepComplete);
}
