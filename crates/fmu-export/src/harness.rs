//! A safe in-process importer of an FMU's exported C API, for tests (feature `harness`).
//!
//! It calls the very `extern "C"` functions the `cdylib` exports (through the [`Api`] table
//! that [`export_fmu!`](crate::export_fmu) builds), with a logger that records every message,
//! so tests of the C boundary are written in safe Rust.

use core::ffi::{c_char, c_int};
use std::ffi::{CStr, CString};
use std::sync::Mutex;

use crate::Api;
use crate::types::*;

/// One message the FMU sent to the logger.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRecord {
    pub instance: String,
    pub status: i32,
    pub category: String,
    pub message: String,
    /// The format string the FMU passed; the export layer always passes `"%s"`.
    pub format: String,
}

#[derive(Default)]
struct LogBuffer {
    records: Mutex<Vec<LogRecord>>,
}

/// # Safety
/// Called by the FMU with the environment pointer given at instantiation (a live `LogBuffer`)
/// and NUL-terminated strings (or NULL).
unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    arg: *const c_char,
) {
    let read = |p: *const c_char| {
        if p.is_null() {
            "<NULL>".to_owned()
        } else {
            // SAFETY: non-NULL strings from the FMU are NUL-terminated.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let format_text = read(format);
    let message = if format_text == "%s" {
        read(arg)
    } else {
        format_text.clone()
    };
    let rec = LogRecord {
        instance: read(instance),
        status,
        category: read(category),
        message,
        format: format_text,
    };
    if env.is_null() {
        return;
    }
    // SAFETY: `env` is the `LogBuffer` owned by the `Fmu` that instantiated this component,
    // alive as long as the component.
    let buf = unsafe { &*(env as *const LogBuffer) };
    buf.records
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .push(rec);
}

#[cfg(not(any(
    all(
        target_os = "linux",
        any(target_arch = "x86_64", target_arch = "aarch64")
    ),
    all(target_os = "windows", target_arch = "x86_64")
)))]
compile_error!(
    "the test harness's logger relies on the Linux x86_64/aarch64 or Windows x64 calling convention"
);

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
    // SAFETY: stable Rust cannot define a C-variadic function. On Linux x86_64 (System V) and
    // aarch64 (AAPCS64) a pointer passed as the first variadic argument travels in the same
    // register as a sixth fixed pointer parameter, and on Windows x64 in the same stack slot
    // (variadic arguments take the places fixed ones would); the FMU always calls the logger
    // with exactly one variadic argument (the "%s" text), so `record` reads what was passed.
    Some(unsafe {
        core::mem::transmute::<
            Fixed,
            unsafe extern "C" fn(
                fmi2ComponentEnvironment,
                fmi2String,
                fmi2Status,
                fmi2String,
                fmi2String,
                ...
            ),
        >(f)
    })
}

/// An FMU state handle, as the importer holds it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FmuState(usize);

impl FmuState {
    /// A handle the FMU never gave out.
    pub const fn bogus(value: usize) -> Self {
        FmuState(value)
    }
    fn ptr(self) -> fmi2FMUstate {
        self.0 as fmi2FMUstate
    }
}

/// Arguments of `fmi2Instantiate`; `None` passes NULL.
pub struct InstantiateArgs<'a> {
    pub name: Option<&'a str>,
    pub fmu_type: i32,
    pub guid: Option<&'a str>,
    pub resource_location: Option<&'a str>,
    pub logging_on: bool,
    /// Pass a NULL logger callback.
    pub null_logger: bool,
    /// Pass NULL instead of the callback struct.
    pub null_functions: bool,
}

impl<'a> InstantiateArgs<'a> {
    pub fn new(name: &'a str, guid: &'a str) -> Self {
        InstantiateArgs {
            name: Some(name),
            fmu_type: FMI2_CO_SIMULATION,
            guid: Some(guid),
            resource_location: Some("file:///nonexistent/resources"),
            logging_on: false,
            null_logger: false,
            null_functions: false,
        }
    }
}

/// One live instance of an FMU, freed on drop.
pub struct Fmu {
    api: Api,
    c: fmi2Component,
    log: Box<LogBuffer>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

// SAFETY: the export layer keeps no thread-affine or global state; an `Fmu` owns its instance
// exclusively, so moving it to another thread moves the only way to reach that instance.
unsafe impl Send for Fmu {}

fn cstring(s: &str) -> CString {
    CString::new(s).expect("test strings have no NUL")
}

impl Fmu {
    /// `fmi2Instantiate` with the given arguments: the instance, or the messages logged when
    /// it was refused.
    pub fn instantiate_with(api: Api, args: InstantiateArgs<'_>) -> Result<Fmu, Vec<LogRecord>> {
        let log = Box::new(LogBuffer::default());
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: if args.null_logger { None } else { logger() },
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &*log as *const LogBuffer as *mut _,
        });
        let name = args.name.map(cstring);
        let guid = args.guid.map(cstring);
        let res = args.resource_location.map(cstring);
        let p = |s: &Option<CString>| s.as_ref().map_or(core::ptr::null(), |s| s.as_ptr());
        let functions: *const fmi2CallbackFunctions = if args.null_functions {
            core::ptr::null()
        } else {
            &*callbacks
        };
        // SAFETY: every string is NULL or a live CString; `functions` is NULL or points to the
        // boxed callbacks, which live as long as the returned `Fmu`.
        let c = unsafe {
            (api.instantiate)(
                p(&name),
                args.fmu_type,
                p(&guid),
                p(&res),
                functions,
                FMI2_FALSE,
                fmi2Boolean::from(args.logging_on),
            )
        };
        if c.is_null() {
            return Err(std::mem::take(&mut *log.records.lock().unwrap()));
        }
        Ok(Fmu {
            api,
            c,
            log,
            _callbacks: callbacks,
        })
    }

    /// `fmi2Instantiate` for Co-Simulation with logging off.
    pub fn instantiate(api: Api, name: &str, guid: &str) -> Result<Fmu, Vec<LogRecord>> {
        Self::instantiate_with(api, InstantiateArgs::new(name, guid))
    }

    /// Messages logged so far (kept).
    pub fn log(&self) -> Vec<LogRecord> {
        self.log.records.lock().unwrap().clone()
    }

    /// Messages logged so far, cleared.
    pub fn take_log(&self) -> Vec<LogRecord> {
        std::mem::take(&mut *self.log.records.lock().unwrap())
    }

    /// The last message logged, if any.
    pub fn last_message(&self) -> Option<String> {
        self.log
            .records
            .lock()
            .unwrap()
            .last()
            .map(|r| r.message.clone())
    }

    pub fn version(&self) -> String {
        // SAFETY: returns a static NUL-terminated string.
        unsafe { CStr::from_ptr((self.api.get_version)()) }
            .to_string_lossy()
            .into_owned()
    }

    pub fn types_platform(&self) -> String {
        // SAFETY: returns a static NUL-terminated string.
        unsafe { CStr::from_ptr((self.api.get_types_platform)()) }
            .to_string_lossy()
            .into_owned()
    }

    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> i32 {
        let owned: Vec<CString> = categories.iter().map(|c| cstring(c)).collect();
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: `c` is live; `ptrs` holds `len` live strings.
        unsafe {
            (self.api.set_debug_logging)(self.c, fmi2Boolean::from(on), ptrs.len(), ptrs.as_ptr())
        }
    }

    pub fn setup_experiment(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> i32 {
        // SAFETY: `c` is live.
        unsafe {
            (self.api.setup_experiment)(
                self.c,
                fmi2Boolean::from(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                fmi2Boolean::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter_initialization_mode(&self) -> i32 {
        // SAFETY: `c` is live.
        unsafe { (self.api.enter_initialization_mode)(self.c) }
    }
    pub fn exit_initialization_mode(&self) -> i32 {
        // SAFETY: `c` is live.
        unsafe { (self.api.exit_initialization_mode)(self.c) }
    }
    pub fn terminate(&self) -> i32 {
        // SAFETY: `c` is live.
        unsafe { (self.api.terminate)(self.c) }
    }
    pub fn reset(&self) -> i32 {
        // SAFETY: `c` is live.
        unsafe { (self.api.reset)(self.c) }
    }
    pub fn cancel_step(&self) -> i32 {
        // SAFETY: `c` is live.
        unsafe { (self.api.cancel_step)(self.c) }
    }

    /// Setup, initialisation with the given Real start values, ready to step.
    pub fn initialize(&self, start: f64, stop: Option<f64>, reals: &[(u32, f64)]) -> i32 {
        let s = self.setup_experiment(None, start, stop);
        if s != 0 {
            return s;
        }
        let s = self.enter_initialization_mode();
        if s != 0 {
            return s;
        }
        let (vr, v): (Vec<u32>, Vec<f64>) = reals.iter().copied().unzip();
        let s = self.set_real(&vr, &v);
        if s != 0 {
            return s;
        }
        self.exit_initialization_mode()
    }

    pub fn get_real_into(&self, vr: &[u32], out: &mut [f64]) -> i32 {
        assert_eq!(vr.len(), out.len());
        // SAFETY: `c` is live; both arrays have `vr.len()` elements.
        unsafe { (self.api.get_real)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) }
    }
    pub fn get_real(&self, vr: &[u32]) -> Result<Vec<f64>, i32> {
        let mut out = vec![0.0; vr.len()];
        match self.get_real_into(vr, &mut out) {
            0 => Ok(out),
            s => Err(s),
        }
    }
    pub fn set_real(&self, vr: &[u32], v: &[f64]) -> i32 {
        assert_eq!(vr.len(), v.len());
        // SAFETY: `c` is live; both arrays have `vr.len()` elements.
        unsafe { (self.api.set_real)(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }
    pub fn get_integer(&self, vr: &[u32]) -> Result<Vec<i32>, i32> {
        let mut out = vec![0; vr.len()];
        // SAFETY: `c` is live; both arrays have `vr.len()` elements.
        match unsafe { (self.api.get_integer)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) } {
            0 => Ok(out),
            s => Err(s),
        }
    }
    pub fn set_integer(&self, vr: &[u32], v: &[i32]) -> i32 {
        assert_eq!(vr.len(), v.len());
        // SAFETY: `c` is live; both arrays have `vr.len()` elements.
        unsafe { (self.api.set_integer)(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }
    pub fn get_boolean(&self, vr: &[u32]) -> Result<Vec<bool>, i32> {
        let mut out = vec![0; vr.len()];
        // SAFETY: `c` is live; both arrays have `vr.len()` elements.
        match unsafe { (self.api.get_boolean)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) } {
            0 => Ok(out.iter().map(|b| *b != 0).collect()),
            s => Err(s),
        }
    }
    pub fn set_boolean(&self, vr: &[u32], v: &[bool]) -> i32 {
        assert_eq!(vr.len(), v.len());
        let raw: Vec<fmi2Boolean> = v.iter().map(|b| fmi2Boolean::from(*b)).collect();
        // SAFETY: `c` is live; both arrays have `vr.len()` elements.
        unsafe { (self.api.set_boolean)(self.c, vr.as_ptr(), vr.len(), raw.as_ptr()) }
    }
    pub fn get_string(&self, vr: &[u32]) -> Result<Vec<String>, i32> {
        let mut out = vec![core::ptr::null(); vr.len()];
        // SAFETY: `c` is live; both arrays have `vr.len()` elements; returned strings are
        // valid until the next call, and are copied at once.
        unsafe {
            match (self.api.get_string)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) {
                0 => Ok(out
                    .iter()
                    .map(|p| CStr::from_ptr(*p).to_string_lossy().into_owned())
                    .collect()),
                s => Err(s),
            }
        }
    }
    pub fn set_string(&self, vr: &[u32], v: &[&str]) -> i32 {
        let owned: Vec<CString> = v.iter().map(|s| cstring(s)).collect();
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: `c` is live; both arrays have `vr.len()` elements.
        unsafe { (self.api.set_string)(self.c, vr.as_ptr(), vr.len(), ptrs.as_ptr()) }
    }

    /// `fmi2GetReal` with a NULL value array (misuse).
    pub fn get_real_null_out(&self, vr: &[u32]) -> i32 {
        // SAFETY: `c` is live; NULL is what is being tested, and the FMU must check it.
        unsafe { (self.api.get_real)(self.c, vr.as_ptr(), vr.len(), core::ptr::null_mut()) }
    }

    pub fn do_step(&self, t: f64, h: f64) -> i32 {
        // SAFETY: `c` is live.
        unsafe { (self.api.do_step)(self.c, t, h, FMI2_TRUE) }
    }

    pub fn last_successful_time(&self) -> Result<f64, i32> {
        let mut t = f64::NAN;
        // SAFETY: `c` is live; `t` is writable.
        match unsafe { (self.api.get_real_status)(self.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) } {
            0 => Ok(t),
            s => Err(s),
        }
    }
    pub fn terminated(&self) -> Result<bool, i32> {
        let mut b = -1;
        // SAFETY: `c` is live; `b` is writable.
        match unsafe { (self.api.get_boolean_status)(self.c, FMI2_TERMINATED, &mut b) } {
            0 => Ok(b != 0),
            s => Err(s),
        }
    }
    pub fn do_step_status(&self) -> i32 {
        let mut s: c_int = -1;
        // SAFETY: `c` is live; `s` is writable.
        unsafe { (self.api.get_status)(self.c, FMI2_DO_STEP_STATUS, &mut s) }
    }

    pub fn get_fmu_state(&self, existing: Option<FmuState>) -> Result<FmuState, i32> {
        let mut p = existing.map_or(core::ptr::null_mut(), FmuState::ptr);
        // SAFETY: `c` is live; `p` is writable.
        match unsafe { (self.api.get_fmu_state)(self.c, &mut p) } {
            0 => Ok(FmuState(p as usize)),
            s => Err(s),
        }
    }
    pub fn set_fmu_state(&self, state: FmuState) -> i32 {
        // SAFETY: `c` is live; the state handle is opaque to the caller and checked by the FMU.
        unsafe { (self.api.set_fmu_state)(self.c, state.ptr()) }
    }
    pub fn free_fmu_state(&self, state: FmuState) -> i32 {
        let mut p = state.ptr();
        // SAFETY: `c` is live; `p` is writable.
        unsafe { (self.api.free_fmu_state)(self.c, &mut p) }
    }
    pub fn serialize_fmu_state(&self, state: FmuState) -> Result<Vec<u8>, i32> {
        let mut n = 0usize;
        // SAFETY: `c` is live; `n` is writable; the buffer has `n` bytes.
        unsafe {
            let s = (self.api.serialized_fmu_state_size)(self.c, state.ptr(), &mut n);
            if s != 0 {
                return Err(s);
            }
            let mut buf = vec![0u8; n];
            match (self.api.serialize_fmu_state)(self.c, state.ptr(), buf.as_mut_ptr().cast(), n) {
                0 => Ok(buf),
                s => Err(s),
            }
        }
    }
    /// `fmi2SerializeFMUstate` into a buffer of the given size (misuse when it differs).
    pub fn serialize_fmu_state_sized(&self, state: FmuState, size: usize) -> i32 {
        let mut buf = vec![0u8; size];
        // SAFETY: `c` is live; the buffer has `size` bytes.
        unsafe {
            (self.api.serialize_fmu_state)(self.c, state.ptr(), buf.as_mut_ptr().cast(), size)
        }
    }
    pub fn deserialize_fmu_state(&self, bytes: &[u8]) -> Result<FmuState, i32> {
        let mut p = core::ptr::null_mut();
        // SAFETY: `c` is live; `bytes` has `len` readable bytes; `p` is writable.
        match unsafe {
            (self.api.de_serialize_fmu_state)(self.c, bytes.as_ptr().cast(), bytes.len(), &mut p)
        } {
            0 => Ok(FmuState(p as usize)),
            s => Err(s),
        }
    }

    /// Calls every function that is not supported (directional derivatives, input/output
    /// derivatives, the Model Exchange functions) and returns their statuses.
    pub fn unsupported_calls(&self) -> Vec<(&'static str, i32)> {
        let a = &self.api;
        let c = self.c;
        let mut x = [0.0f64; 1];
        let mut b = [0 as fmi2Boolean; 2];
        let vr = [0u32];
        let order = [1 as fmi2Integer];
        let mut event_info = [0u8; 64];
        // SAFETY: `c` is live; every array passed is valid for the length given; the FMU
        // refuses all these calls without touching their arguments.
        unsafe {
            vec![
                (
                    "fmi2GetDirectionalDerivative",
                    (a.get_directional_derivative)(
                        c,
                        vr.as_ptr(),
                        1,
                        vr.as_ptr(),
                        1,
                        x.as_ptr(),
                        x.as_mut_ptr(),
                    ),
                ),
                (
                    "fmi2SetRealInputDerivatives",
                    (a.set_real_input_derivatives)(c, vr.as_ptr(), 1, order.as_ptr(), x.as_ptr()),
                ),
                (
                    "fmi2GetRealOutputDerivatives",
                    (a.get_real_output_derivatives)(
                        c,
                        vr.as_ptr(),
                        1,
                        order.as_ptr(),
                        x.as_mut_ptr(),
                    ),
                ),
                ("fmi2EnterEventMode", (a.enter_event_mode)(c)),
                (
                    "fmi2NewDiscreteStates",
                    (a.new_discrete_states)(c, event_info.as_mut_ptr().cast()),
                ),
                (
                    "fmi2EnterContinuousTimeMode",
                    (a.enter_continuous_time_mode)(c),
                ),
                (
                    "fmi2CompletedIntegratorStep",
                    (a.completed_integrator_step)(c, FMI2_TRUE, &mut b[0], &mut b[1]),
                ),
                ("fmi2SetTime", (a.set_time)(c, 0.0)),
                (
                    "fmi2SetContinuousStates",
                    (a.set_continuous_states)(c, x.as_ptr(), 1),
                ),
                (
                    "fmi2GetDerivatives",
                    (a.get_derivatives)(c, x.as_mut_ptr(), 1),
                ),
                (
                    "fmi2GetEventIndicators",
                    (a.get_event_indicators)(c, x.as_mut_ptr(), 1),
                ),
                (
                    "fmi2GetContinuousStates",
                    (a.get_continuous_states)(c, x.as_mut_ptr(), 1),
                ),
                (
                    "fmi2GetNominalsOfContinuousStates",
                    (a.get_nominals_of_continuous_states)(c, x.as_mut_ptr(), 1),
                ),
            ]
        }
    }

    /// Frees the instance, returning the messages it logged.
    pub fn free(self) -> Vec<LogRecord> {
        let log = self.take_log();
        drop(self);
        log
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: `c` is live and never used after this.
        unsafe { (self.api.free_instance)(self.c) }
    }
}

/// Calls every instance function with a NULL component; each must return `fmi2Error`.
pub fn null_component_calls(api: &Api) -> Vec<(&'static str, i32)> {
    let n = core::ptr::null_mut();
    let vr = [0u32];
    let mut x = [0.0f64];
    let mut i = [0 as fmi2Integer];
    let mut s: fmi2FMUstate = core::ptr::null_mut();
    let mut size = 0usize;
    // SAFETY: NULL components must be refused before anything else is touched; every other
    // argument is valid anyway.
    unsafe {
        vec![
            (
                "fmi2SetupExperiment",
                (api.setup_experiment)(n, 0, 0.0, 0.0, 0, 0.0),
            ),
            (
                "fmi2EnterInitializationMode",
                (api.enter_initialization_mode)(n),
            ),
            (
                "fmi2ExitInitializationMode",
                (api.exit_initialization_mode)(n),
            ),
            ("fmi2Terminate", (api.terminate)(n)),
            ("fmi2Reset", (api.reset)(n)),
            (
                "fmi2GetReal",
                (api.get_real)(n, vr.as_ptr(), 1, x.as_mut_ptr()),
            ),
            ("fmi2SetReal", (api.set_real)(n, vr.as_ptr(), 1, x.as_ptr())),
            (
                "fmi2GetInteger",
                (api.get_integer)(n, vr.as_ptr(), 1, i.as_mut_ptr()),
            ),
            (
                "fmi2SetInteger",
                (api.set_integer)(n, vr.as_ptr(), 1, i.as_ptr()),
            ),
            ("fmi2DoStep", (api.do_step)(n, 0.0, 1.0, 1)),
            ("fmi2GetFMUstate", (api.get_fmu_state)(n, &mut s)),
            ("fmi2SetFMUstate", (api.set_fmu_state)(n, s)),
            ("fmi2FreeFMUstate", (api.free_fmu_state)(n, &mut s)),
            (
                "fmi2SerializedFMUstateSize",
                (api.serialized_fmu_state_size)(n, s, &mut size),
            ),
            (
                "fmi2GetRealStatus",
                (api.get_real_status)(n, FMI2_LAST_SUCCESSFUL_TIME, x.as_mut_ptr()),
            ),
            (
                "fmi2SetDebugLogging",
                (api.set_debug_logging)(n, 1, 0, core::ptr::null()),
            ),
        ]
    }
}

/// `fmi2FreeInstance(NULL)` must be a harmless no-op.
pub fn free_null(api: &Api) {
    // SAFETY: NULL must be refused without being dereferenced.
    unsafe { (api.free_instance)(core::ptr::null_mut()) }
}

/// Checks every FMU's variable table calls for, written once for all of them.
pub mod checks {
    use super::Fmu;
    use crate::vars::Number;
    use crate::{Api, Causality, ModelInfo, VarType, VariableInfo};

    const OK: i32 = 0;
    const WARNING: i32 = 1;
    const DISCARD: i32 = 2;
    const ERROR: i32 = 3;

    /// The inputs and parameters: the variables `fmi2Set*` may write.
    pub fn settable(info: &'static ModelInfo) -> impl Iterator<Item = &'static VariableInfo> {
        info.variables
            .iter()
            .filter(|v| matches!(v.causality, Causality::Input | Causality::Parameter))
    }

    /// The text the export layer shows a Real value with.
    pub fn shown(x: f64) -> String {
        format!("{x:e}")
    }

    /// Sets `x` into `v` as its type (Integer truncated, Boolean `x != 0`); the status.
    pub fn set(f: &Fmu, v: &VariableInfo, x: f64) -> i32 {
        match v.var_type {
            VarType::Real => f.set_real(&[v.value_reference], &[x]),
            VarType::Integer => f.set_integer(&[v.value_reference], &[x as i32]),
            VarType::Boolean => f.set_boolean(&[v.value_reference], &[x != 0.0]),
            VarType::String => unreachable!("no String variables"),
        }
    }

    /// Where the 8 bytes of `marker` (an `f64` as the state codec writes it, little-endian)
    /// sit in the payload of the serialized FMU state `bytes`: the places a test alters.
    pub fn places_of(guid: &str, bytes: &[u8], marker: f64) -> Vec<usize> {
        let payload = crate::serial::open(guid, bytes).expect("a state of this FMU");
        let pattern = marker.to_le_bytes();
        payload
            .windows(8)
            .enumerate()
            .filter(|(_, w)| *w == pattern)
            .map(|(i, _)| i)
            .collect()
    }

    /// The serialized FMU state `bytes` with the `f64` at each of `places` of its payload
    /// replaced by `value`, sealed again: a well-formed state whose contents were altered.
    pub fn altered_state(guid: &str, bytes: &[u8], places: &[usize], value: f64) -> Vec<u8> {
        let mut payload = crate::serial::open(guid, bytes)
            .expect("a state of this FMU")
            .to_vec();
        for i in places {
            payload[*i..*i + 8].copy_from_slice(&value.to_le_bytes());
        }
        crate::serial::seal(guid, &payload)
    }

    /// What the export layer says when it refuses `value` for `v` (after the name of the call):
    /// the one format of every refused value, whatever the FMU, written out here from the
    /// variable table on its own (not by calling the export layer), so that the walk tests it.
    pub fn refusal(v: &VariableInfo, value: f64) -> String {
        let integer = v.var_type == VarType::Integer;
        let shown = |x: f64| {
            if integer {
                format!("{}", x as i64)
            } else {
                Number(x).to_string()
            }
        };
        let unit = v
            .unit
            .filter(|u| *u != "1")
            .map(|u| format!(" {u}"))
            .unwrap_or_default();
        let (low, high) = match (integer, v.min, v.max) {
            (true, min, max) => (
                format!("[{}", shown(min.unwrap_or(f64::from(i32::MIN)))),
                format!("{}]", shown(max.unwrap_or(f64::from(i32::MAX)))),
            ),
            (false, min, max) => (
                min.map_or("(-inf".to_owned(), |m| format!("[{}", shown(m))),
                max.map_or("inf)".to_owned(), |m| format!("{}]", shown(m))),
            ),
        };
        let what = if integer {
            "an integer"
        } else {
            "a finite value"
        };
        format!(
            "`{}` (valueReference {}) = {}{unit} refused: expected {what} in {low}, {high}{unit}",
            v.name,
            v.value_reference,
            shown(value)
        )
    }

    /// The values just outside `v`'s limits: for a Real the next representable ones
    /// (`f64::next_down` of the lower, `next_up` of the upper; ±Inf beyond ±`f64::MAX`), ±Inf
    /// and NaN; for an Integer the one below and the one above, where they exist.
    pub fn just_outside(v: &VariableInfo) -> Vec<f64> {
        let Some((low, high)) = v.limits() else {
            return Vec::new();
        };
        match v.var_type {
            VarType::Real => {
                let mut x = vec![low.next_down(), high.next_up()];
                for y in [f64::NEG_INFINITY, f64::INFINITY, f64::NAN] {
                    if !x.iter().any(|x| x.to_bits() == y.to_bits()) {
                        x.push(y);
                    }
                }
                x
            }
            _ => [low - 1.0, high + 1.0]
                .into_iter()
                .filter(|x| (f64::from(i32::MIN)..=f64::from(i32::MAX)).contains(x))
                .collect(),
        }
    }

    fn get_number(f: &Fmu, v: &VariableInfo) -> f64 {
        match v.var_type {
            VarType::Real => f.get_real(&[v.value_reference]).expect("readable")[0],
            _ => f64::from(f.get_integer(&[v.value_reference]).expect("readable")[0]),
        }
    }

    /// Counts of [`every_range_is_enforced`].
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub struct RangeWalk {
        /// Settable Real and Integer variables walked.
        pub variables: usize,
        /// Limit values set and accepted (two per variable and state).
        pub accepted: usize,
        /// Values just outside set and refused.
        pub refused: usize,
    }

    /// Walks every settable Real and Integer of the table, in Instantiated and
    /// InitializationMode and, for inputs, in StepComplete: both limits of its range
    /// ([`VariableInfo::limits`]: the XML's `min`/`max`, else the type's) are accepted by
    /// `fmi2Set*` (and read back bit for bit where `fmi2Get*` is allowed); each value
    /// [`just_outside`] is refused with `fmi2Error` and exactly the message [`refusal`] says,
    /// and leaves the value as it was. The variable is put back to its start value before
    /// initialisation, which must succeed.
    pub fn every_range_is_enforced(api: Api, guid: &str, info: &'static ModelInfo) -> RangeWalk {
        let mut walk = RangeWalk {
            variables: 0,
            accepted: 0,
            refused: 0,
        };
        for v in settable(info) {
            let Some((low, high)) = v.limits() else {
                continue;
            };
            walk.variables += 1;
            // fmi2Get* is not allowed in Instantiated: values are read back in the other states.
            let mut check = |f: &Fmu, state: &str, read_back: bool| {
                for x in [low, high] {
                    let status = set(f, v, x);
                    assert_eq!(
                        status,
                        OK,
                        "{} = {x} in {state}: {:?}",
                        v.name,
                        f.last_message()
                    );
                    if read_back {
                        assert_eq!(get_number(f, v).to_bits(), x.to_bits(), "{}", v.name);
                    }
                    walk.accepted += 1;
                }
                for x in just_outside(v) {
                    assert_eq!(set(f, v, x), ERROR, "{} = {x} in {state}", v.name);
                    let call = match v.var_type {
                        VarType::Integer => "fmi2SetInteger",
                        _ => "fmi2SetReal",
                    };
                    assert_eq!(
                        f.last_message().unwrap_or_default(),
                        format!("{call}: {}", refusal(v, x))
                    );
                    if read_back {
                        assert_eq!(
                            get_number(f, v),
                            high,
                            "{}: a refused value is taken",
                            v.name
                        );
                    }
                    walk.refused += 1;
                }
            };
            let f = Fmu::instantiate(api, "limits", guid).expect("instantiates");
            check(&f, "Instantiated", false);
            let f = Fmu::instantiate(api, "limits", guid).expect("instantiates");
            assert_eq!(f.setup_experiment(None, 0.0, None), OK);
            assert_eq!(f.enter_initialization_mode(), OK);
            let start = get_number(&f, v);
            check(&f, "InitializationMode", true);
            assert_eq!(set(&f, v, start), OK);
            assert_eq!(f.exit_initialization_mode(), OK, "{:?}", f.last_message());
            if v.causality == Causality::Input {
                check(&f, "StepComplete", true);
            }
        }
        walk
    }

    /// Each parameter alone at each limit of its range, the others at their start values:
    /// `fmi2ExitInitializationMode` either accepts it, and then `steps` communication steps
    /// of `step` seconds end within 20 s (each fmi2OK, or fmi2Discard with fmi2Terminated,
    /// after which the plant has stopped, or fmi2Error, after which it has too), or refuses it
    /// with fmi2Error. Returns the refused ones and those a step refused as (name, value,
    /// message), for the caller to compare with the relations between parameters its model
    /// checks and the bounds it sets on a step: nothing else may refuse a value inside the
    /// ranges.
    pub fn parameter_limits_initialise(
        api: Api,
        guid: &str,
        info: &'static ModelInfo,
        step: f64,
        steps: usize,
    ) -> Vec<(&'static str, f64, String)> {
        let mut refused = Vec::new();
        for v in settable(info).filter(|v| v.causality == Causality::Parameter) {
            let Some((low, high)) = v.limits() else {
                continue;
            };
            for x in [low, high] {
                let f = Fmu::instantiate(api, "limits", guid).expect("instantiates");
                assert_eq!(f.setup_experiment(None, 0.0, None), OK);
                assert_eq!(f.enter_initialization_mode(), OK);
                assert_eq!(set(&f, v, x), OK, "{} = {x}", v.name);
                match f.exit_initialization_mode() {
                    OK => {
                        let begin = std::time::Instant::now();
                        for k in 0..steps {
                            match f.do_step(k as f64 * step, step) {
                                // A parameter at a limit may take the model beyond the range
                                // of its laws: it warns and goes on.
                                OK | WARNING => {}
                                DISCARD => {
                                    assert_eq!(f.terminated(), Ok(true), "{} = {x}", v.name);
                                    break;
                                }
                                ERROR => {
                                    let m = f.last_message().unwrap_or_default();
                                    refused.push((v.name, x, m));
                                    break;
                                }
                                s => panic!(
                                    "{} = {x}: step status {s}: {:?}",
                                    v.name,
                                    f.last_message()
                                ),
                            }
                        }
                        let took = begin.elapsed();
                        assert!(took.as_secs() < 20, "{} = {x}: {took:?}", v.name);
                    }
                    ERROR => refused.push((v.name, x, f.last_message().unwrap_or_default())),
                    s => panic!("{} = {x}: status {s}", v.name),
                }
            }
        }
        refused
    }
}
