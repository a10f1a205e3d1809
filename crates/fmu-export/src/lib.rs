//! The FMI 2.0 Co-Simulation export layer of the touchdown FMUs.
//!
//! A model implements [`FmuModel`] in safe Rust; [`export_fmu!`] then exports every common,
//! Co-Simulation and Model Exchange `fmi2*` function from the FMU's `cdylib` (importers such as
//! fmpy resolve all of them when loading). This crate is the only one in the project with
//! `unsafe` code: it is confined to the C boundary in [`export`] (and the test importer in
//! `harness`), each block with a `// SAFETY:` note.
//!
//! What the layer guarantees, whatever the importer does:
//! - one table of allowed states per call ([`state::Call::allowed`]); a refused call changes
//!   nothing, returns `fmi2Error` and logs the call, the state and the states it is allowed in;
//! - no panic crosses the C boundary: it becomes `fmi2Fatal`, its message sent to the logger;
//! - NULL pointers, unknown value references, wrong types, values outside the XML's
//!   `min`/`max` (or, where it declares none, non-finite Reals), wrong GUID or `fmuType` and
//!   bad `resourceLocation` are refused with a message; every value `fmi2Set*` refuses gets
//!   the same one, naming the variable, its value reference, the value and the range with its
//!   unit ([`VariableInfo::check_value`]);
//! - messages reach the importer's logger through a `"%s"` format; errors always, other
//!   categories as `fmi2SetDebugLogging` asks;
//! - FMU states are opaque handles checked on every use, serialized with a format version, the
//!   GUID and a checksum; a deserialized state's parameters and inputs are checked against the
//!   table like values being set;
//! - no global mutable state: instances are independent, on any thread.

pub mod export;
#[cfg(feature = "harness")]
pub mod harness;
pub mod instance;
pub mod model;
pub mod serial;
pub mod state;
pub mod types;
pub mod vars;

pub use instance::{Instance, LogSink, StateHandle, Status};
pub use model::{Category, Environment, EventLog, FmuModel, LOG_CATEGORIES, StepOutcome};
pub use state::{Call, State};
pub use vars::{Causality, ModelInfo, VarType, Variability, VariableInfo, VariableStore};

/// Re-exported for the code generated from `modelDescription.xml`.
pub use serde;

use types::*;

/// The exported functions of one FMU, as Rust function pointers: what an in-process importer
/// (the test harness) calls. [`export_fmu!`] defines one as `fmi2::API`.
#[derive(Clone, Copy)]
pub struct Api {
    pub get_types_platform: extern "C" fn() -> fmi2String,
    pub get_version: extern "C" fn() -> fmi2String,
    pub set_debug_logging:
        unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status,
    pub instantiate: unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component,
    pub free_instance: unsafe extern "C" fn(fmi2Component),
    pub setup_experiment: unsafe extern "C" fn(
        fmi2Component,
        fmi2Boolean,
        fmi2Real,
        fmi2Real,
        fmi2Boolean,
        fmi2Real,
    ) -> fmi2Status,
    pub enter_initialization_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub exit_initialization_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub terminate: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub reset: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub get_real: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2Real,
    ) -> fmi2Status,
    pub get_integer: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2Integer,
    ) -> fmi2Status,
    pub get_boolean: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2Boolean,
    ) -> fmi2Status,
    pub get_string: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2String,
    ) -> fmi2Status,
    pub set_real: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Real,
    ) -> fmi2Status,
    pub set_integer: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
    ) -> fmi2Status,
    pub set_boolean: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Boolean,
    ) -> fmi2Status,
    pub set_string: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2String,
    ) -> fmi2Status,
    pub get_fmu_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    pub set_fmu_state: unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status,
    pub free_fmu_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    pub serialized_fmu_state_size:
        unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status,
    pub serialize_fmu_state:
        unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status,
    pub de_serialize_fmu_state: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2Byte,
        usize,
        *mut fmi2FMUstate,
    ) -> fmi2Status,
    pub get_directional_derivative: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2ValueReference,
        usize,
        *const fmi2Real,
        *mut fmi2Real,
    ) -> fmi2Status,
    pub set_real_input_derivatives: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
        *const fmi2Real,
    ) -> fmi2Status,
    pub get_real_output_derivatives: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
        *mut fmi2Real,
    ) -> fmi2Status,
    pub do_step: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
    pub cancel_step: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub get_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status,
    pub get_real_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status,
    pub get_integer_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status,
    pub get_boolean_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status,
    pub get_string_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status,
    pub enter_event_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub new_discrete_states:
        unsafe extern "C" fn(fmi2Component, *mut core::ffi::c_void) -> fmi2Status,
    pub enter_continuous_time_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub completed_integrator_step: unsafe extern "C" fn(
        fmi2Component,
        fmi2Boolean,
        *mut fmi2Boolean,
        *mut fmi2Boolean,
    ) -> fmi2Status,
    pub set_time: unsafe extern "C" fn(fmi2Component, fmi2Real) -> fmi2Status,
    pub set_continuous_states:
        unsafe extern "C" fn(fmi2Component, *const fmi2Real, usize) -> fmi2Status,
    pub get_derivatives: unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status,
    pub get_event_indicators:
        unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status,
    pub get_continuous_states:
        unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status,
    pub get_nominals_of_continuous_states:
        unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status,
}

/// Exports the FMI 2.0 C API for the model type `$model` from the calling crate, in a module
/// `fmi2` that also holds `fmi2::API`, the same functions as an [`Api`] table.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        /// The FMI 2.0 C API of this FMU, generated by `fmu_export::export_fmu!`.
        #[allow(unsafe_code, non_snake_case, clippy::missing_safety_doc)]
        pub mod fmi2 {
            #[allow(unused_imports)]
            use super::*;
            use $crate::types::*;
            type M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
                $crate::export::get_types_platform()
            }

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> fmi2String {
                $crate::export::get_version()
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::set_debug_logging::<M>(c, on, n, categories) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                kind: fmi2Type,
                guid: fmi2String,
                resources: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe {
                    $crate::export::instantiate::<M>(
                        name, kind, guid, resources, functions, visible, logging_on,
                    )
                }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::free_instance::<M>(c) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tol_defined: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                stop_defined: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe {
                    $crate::export::setup_experiment::<M>(
                        c,
                        tol_defined,
                        tol,
                        start,
                        stop_defined,
                        stop,
                    )
                }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::simple::<M>(c, $crate::Call::EnterInitializationMode) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::simple::<M>(c, $crate::Call::ExitInitializationMode) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::simple::<M>(c, $crate::Call::Terminate) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::simple::<M>(c, $crate::Call::Reset) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::get_real::<M>(c, vr, n, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::get_integer::<M>(c, vr, n, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::get_boolean::<M>(c, vr, n, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::get_string::<M>(c, vr, n, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::set_real::<M>(c, vr, n, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::set_integer::<M>(c, vr, n, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::set_boolean::<M>(c, vr, n, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::set_string::<M>(c, vr, n, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                state: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::get_fmu_state::<M>(c, state) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                state: fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::set_fmu_state::<M>(c, state) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                state: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::free_fmu_state::<M>(c, state) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                state: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::serialized_fmu_state_size::<M>(c, state, size) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                state: fmi2FMUstate,
                bytes: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::serialize_fmu_state::<M>(c, state, bytes, size) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                bytes: *const fmi2Byte,
                size: usize,
                state: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::deserialize_fmu_state::<M>(c, bytes, size, state) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _unknowns: *const fmi2ValueReference,
                _nu: usize,
                _knowns: *const fmi2ValueReference,
                _nk: usize,
                _dv_known: *const fmi2Real,
                _dv_unknown: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe {
                    $crate::export::unsupported::<M>(
                        c,
                        $crate::Call::GetDirectionalDerivative,
                        "providesDirectionalDerivative is false",
                    )
                }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _nvr: usize,
                _order: *const fmi2Integer,
                _value: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe {
                    $crate::export::unsupported::<M>(
                        c,
                        $crate::Call::SetRealInputDerivatives,
                        "canInterpolateInputs is false",
                    )
                }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _nvr: usize,
                _order: *const fmi2Integer,
                _value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe {
                    $crate::export::unsupported::<M>(
                        c,
                        $crate::Call::GetRealOutputDerivatives,
                        "maxOutputDerivativeOrder is 0",
                    )
                }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_set_prior: fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::do_step::<M>(c, t, h, no_set_prior) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::simple::<M>(c, $crate::Call::CancelStep) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2Status,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::get_status::<M>(c, kind, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::get_real_status::<M>(c, kind, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe {
                    $crate::export::get_other_status::<M>(
                        c,
                        $crate::Call::GetIntegerStatus,
                        kind,
                        value.cast(),
                    )
                }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::get_boolean_status::<M>(c, kind, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe {
                    $crate::export::get_other_status::<M>(
                        c,
                        $crate::Call::GetStringStatus,
                        kind,
                        value.cast(),
                    )
                }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::simple::<M>(c, $crate::Call::ModelExchange) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(
                c: fmi2Component,
                _event_info: *mut ::core::ffi::c_void,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::simple::<M>(c, $crate::Call::ModelExchange) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::simple::<M>(c, $crate::Call::ModelExchange) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: fmi2Component,
                _no_set_prior: fmi2Boolean,
                _enter_event_mode: *mut fmi2Boolean,
                _terminate: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::simple::<M>(c, $crate::Call::ModelExchange) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, _time: fmi2Real) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::simple::<M>(c, $crate::Call::ModelExchange) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: fmi2Component,
                _x: *const fmi2Real,
                _nx: usize,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::simple::<M>(c, $crate::Call::ModelExchange) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDerivatives(
                c: fmi2Component,
                _dx: *mut fmi2Real,
                _nx: usize,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::simple::<M>(c, $crate::Call::ModelExchange) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: fmi2Component,
                _z: *mut fmi2Real,
                _nz: usize,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::simple::<M>(c, $crate::Call::ModelExchange) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: fmi2Component,
                _x: *mut fmi2Real,
                _nx: usize,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::simple::<M>(c, $crate::Call::ModelExchange) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: fmi2Component,
                _x: *mut fmi2Real,
                _nx: usize,
            ) -> fmi2Status {
                // SAFETY: the importer keeps the FMI 2.0 calling contract, which is the
                // contract of the generic function called here.
                unsafe { $crate::export::simple::<M>(c, $crate::Call::ModelExchange) }
            }

            /// The functions above as a table.
            pub const API: $crate::Api = $crate::Api {
                get_types_platform: fmi2GetTypesPlatform,
                get_version: fmi2GetVersion,
                set_debug_logging: fmi2SetDebugLogging,
                instantiate: fmi2Instantiate,
                free_instance: fmi2FreeInstance,
                setup_experiment: fmi2SetupExperiment,
                enter_initialization_mode: fmi2EnterInitializationMode,
                exit_initialization_mode: fmi2ExitInitializationMode,
                terminate: fmi2Terminate,
                reset: fmi2Reset,
                get_real: fmi2GetReal,
                get_integer: fmi2GetInteger,
                get_boolean: fmi2GetBoolean,
                get_string: fmi2GetString,
                set_real: fmi2SetReal,
                set_integer: fmi2SetInteger,
                set_boolean: fmi2SetBoolean,
                set_string: fmi2SetString,
                get_fmu_state: fmi2GetFMUstate,
                set_fmu_state: fmi2SetFMUstate,
                free_fmu_state: fmi2FreeFMUstate,
                serialized_fmu_state_size: fmi2SerializedFMUstateSize,
                serialize_fmu_state: fmi2SerializeFMUstate,
                de_serialize_fmu_state: fmi2DeSerializeFMUstate,
                get_directional_derivative: fmi2GetDirectionalDerivative,
                set_real_input_derivatives: fmi2SetRealInputDerivatives,
                get_real_output_derivatives: fmi2GetRealOutputDerivatives,
                do_step: fmi2DoStep,
                cancel_step: fmi2CancelStep,
                get_status: fmi2GetStatus,
                get_real_status: fmi2GetRealStatus,
                get_integer_status: fmi2GetIntegerStatus,
                get_boolean_status: fmi2GetBooleanStatus,
                get_string_status: fmi2GetStringStatus,
                enter_event_mode: fmi2EnterEventMode,
                new_discrete_states: fmi2NewDiscreteStates,
                enter_continuous_time_mode: fmi2EnterContinuousTimeMode,
                completed_integrator_step: fmi2CompletedIntegratorStep,
                set_time: fmi2SetTime,
                set_continuous_states: fmi2SetContinuousStates,
                get_derivatives: fmi2GetDerivatives,
                get_event_indicators: fmi2GetEventIndicators,
                get_continuous_states: fmi2GetContinuousStates,
                get_nominals_of_continuous_states: fmi2GetNominalsOfContinuousStates,
            };
        }
    };
}
