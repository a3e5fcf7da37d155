//! Exporter for FMI 2.0 and FMI 3.0 co-simulation FMUs written as safe Rust plants.
//!
//! A plant crate implements [`Plant`], declares its variables once as [`Var`] constants and calls
//! [`export_fmu!`] (FMI 2.0) and [`export_fmi3!`] (FMI 3.0), each under a feature of its own, so
//! one library holds one version's symbols. This crate holds all `unsafe` and `extern "C"` code;
//! plant crates hold physics. `unsafe` is denied here except in the raw C ABIs (`abi`, `abi3`)
//! and the call of the importer's logger (`logger`); the code the macros generate carries its own
//! allow, so a plant crate can deny `unsafe` for all of its own code.
#![deny(unsafe_code)]

#[doc(hidden)]
#[allow(unsafe_code)]
pub mod abi;
#[doc(hidden)]
#[allow(unsafe_code)]
pub mod abi3;
mod description;
mod description3;
mod export3;
#[doc(hidden)]
pub mod ffi;
/// The FMI 3.0 C types, declared once in `fmi3-types`, for the generated entry points and tests.
#[doc(hidden)]
pub mod fmi3 {
    pub use fmi3_types::*;
}
mod instance;
pub mod integrate;
mod io;
mod layout3;
#[allow(unsafe_code)]
mod logger;
pub mod parameters;
mod plant;
mod resources;
pub mod snapshot;
mod variable;

pub use description::Description;
#[doc(hidden)]
pub use instance::Call;
pub use io::Io;
pub use layout3::Layout3;
pub use plant::{DefaultExperiment, ModelInfo, Plant};
pub use variable::{Causality, Initial, Var, VarType, Variability, check_declaration};

/// Name of the extra exported symbol that returns `modelDescription.xml` (NUL-terminated,
/// or NULL if the declaration is invalid). The packaging tool reads the XML through it, so the
/// archive's description always comes from the built library.
pub const MODEL_DESCRIPTION_SYMBOL: &str = "fmu_export_model_description";

/// Generates the 34 FMI 2.0 co-simulation functions (25 common, 9 co-simulation) for a
/// [`Plant`] type, plus `fmu_export_model_description`.
#[macro_export]
macro_rules! export_fmu {
    ($plant:ty) => {
        /// The generated FMI 2.0 entry points and the C types they take (callable from Rust for
        /// in-process tests). The only place in a plant crate where `unsafe` is allowed.
        #[doc(hidden)]
        #[allow(unsafe_code)]
        pub mod __fmi2_exports {
            use super::*;
            use std::ffi::c_char;
            use $crate::abi;
            pub use $crate::ffi::*;
            type P = $plant;

            fn described() -> &'static abi::Described {
                static D: std::sync::OnceLock<abi::Described> = std::sync::OnceLock::new();
                D.get_or_init(|| {
                    std::panic::catch_unwind(|| $crate::Description::of::<P>())
                        .unwrap_or_else(|_| Err("panic while generating the model description".into()))
                })
            }

            #[unsafe(no_mangle)]
            pub extern "C" fn fmu_export_model_description() -> *const c_char {
                abi::model_description(described())
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                abi::types_platform()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                abi::version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Fmi2Component,
                on: Fmi2Boolean,
                n: usize,
                cats: *const Fmi2String,
            ) -> Fmi2Status {
                unsafe { abi::set_debug_logging::<P>("fmi2SetDebugLogging", c, on, n, cats) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: Fmi2String,
                ty: Fmi2Type,
                guid: Fmi2String,
                res: Fmi2String,
                f: *const Fmi2CallbackFunctions,
                visible: Fmi2Boolean,
                logging: Fmi2Boolean,
            ) -> Fmi2Component {
                unsafe { abi::instantiate::<P>(described(), name, ty, guid, res, f, visible, logging) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
                unsafe { abi::free_instance::<P>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: Fmi2Component,
                tol_def: Fmi2Boolean,
                tol: Fmi2Real,
                start: Fmi2Real,
                stop_def: Fmi2Boolean,
                stop: Fmi2Real,
            ) -> Fmi2Status {
                unsafe { abi::setup_experiment::<P>(c, tol_def, tol, start, stop_def, stop) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { abi::enter_initialization_mode::<P>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { abi::exit_initialization_mode::<P>("fmi2ExitInitializationMode", c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
                unsafe { abi::terminate::<P>("fmi2Terminate", c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
                unsafe { abi::reset::<P>("fmi2Reset", c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe { abi::get_real::<P>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Integer,
            ) -> Fmi2Status {
                unsafe { abi::get_integer::<P>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { abi::get_boolean::<P>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2String,
            ) -> Fmi2Status {
                unsafe { abi::get_string::<P>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Real,
            ) -> Fmi2Status {
                unsafe { abi::set_real::<P>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Integer,
            ) -> Fmi2Status {
                unsafe { abi::set_integer::<P>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { abi::set_boolean::<P>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2String,
            ) -> Fmi2Status {
                unsafe { abi::set_string::<P>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, s: *mut Fmi2FmuState) -> Fmi2Status {
                unsafe { abi::get_fmu_state::<P>("fmi2GetFMUstate", c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, s: Fmi2FmuState) -> Fmi2Status {
                unsafe { abi::set_fmu_state::<P>("fmi2SetFMUstate", c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, s: *mut Fmi2FmuState) -> Fmi2Status {
                unsafe { abi::free_fmu_state::<P>("fmi2FreeFMUstate", c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Fmi2Component,
                s: Fmi2FmuState,
                size: *mut usize,
            ) -> Fmi2Status {
                unsafe { abi::serialized_fmu_state_size::<P>("fmi2SerializedFMUstateSize", described(), c, s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Fmi2Component,
                s: Fmi2FmuState,
                bytes: *mut Fmi2Byte,
                size: usize,
            ) -> Fmi2Status {
                unsafe { abi::serialize_fmu_state::<P>("fmi2SerializeFMUstate", described(), c, s, bytes, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Fmi2Component,
                bytes: *const Fmi2Byte,
                size: usize,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe { abi::de_serialize_fmu_state::<P>("fmi2DeSerializeFMUstate", described(), c, bytes, size, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Fmi2Component,
                _u: *const Fmi2ValueReference,
                _nu: usize,
                _k: *const Fmi2ValueReference,
                _nk: usize,
                _dk: *const Fmi2Real,
                _du: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe { abi::get_directional_derivative::<P>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                order: *const Fmi2Integer,
                v: *const Fmi2Real,
            ) -> Fmi2Status {
                unsafe { abi::set_real_input_derivatives::<P>(c, vr, n, order, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                _n: usize,
                _order: *const Fmi2Integer,
                _v: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe { abi::get_real_output_derivatives::<P>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Fmi2Component,
                t: Fmi2Real,
                h: Fmi2Real,
                no_prior: Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { abi::do_step::<P>(c, t, h, no_prior) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
                unsafe { abi::cancel_step::<P>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: Fmi2Component,
                k: Fmi2StatusKind,
                v: *mut Fmi2Status,
            ) -> Fmi2Status {
                unsafe { abi::get_status::<P, Fmi2Status>(c, "fmi2GetStatus", k, v, abi::no_status::<P, Fmi2Status>) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: Fmi2Component,
                k: Fmi2StatusKind,
                v: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe { abi::get_status::<P, Fmi2Real>(c, "fmi2GetRealStatus", k, v, abi::real_status::<P>) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: Fmi2Component,
                k: Fmi2StatusKind,
                v: *mut Fmi2Integer,
            ) -> Fmi2Status {
                unsafe {
                    abi::get_status::<P, Fmi2Integer>(c, "fmi2GetIntegerStatus", k, v, abi::no_status::<P, Fmi2Integer>)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Fmi2Component,
                k: Fmi2StatusKind,
                v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { abi::get_status::<P, Fmi2Boolean>(c, "fmi2GetBooleanStatus", k, v, abi::boolean_status::<P>) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: Fmi2Component,
                k: Fmi2StatusKind,
                v: *mut Fmi2String,
            ) -> Fmi2Status {
                unsafe {
                    abi::get_status::<P, Fmi2String>(c, "fmi2GetStringStatus", k, v, abi::no_status::<P, Fmi2String>)
                }
            }

            // Each definition above has the signature the importer binds (fmi2-types).
            const _: () = {
                let _: Fmi2GetTypesPlatformFn = fmi2GetTypesPlatform;
                let _: Fmi2GetVersionFn = fmi2GetVersion;
                let _: Fmi2SetDebugLoggingFn = fmi2SetDebugLogging;
                let _: Fmi2InstantiateFn = fmi2Instantiate;
                let _: Fmi2FreeInstanceFn = fmi2FreeInstance;
                let _: Fmi2SetupExperimentFn = fmi2SetupExperiment;
                let _: Fmi2EnterInitializationModeFn = fmi2EnterInitializationMode;
                let _: Fmi2ExitInitializationModeFn = fmi2ExitInitializationMode;
                let _: Fmi2TerminateFn = fmi2Terminate;
                let _: Fmi2ResetFn = fmi2Reset;
                let _: Fmi2GetRealFn = fmi2GetReal;
                let _: Fmi2GetIntegerFn = fmi2GetInteger;
                let _: Fmi2GetBooleanFn = fmi2GetBoolean;
                let _: Fmi2GetStringFn = fmi2GetString;
                let _: Fmi2SetRealFn = fmi2SetReal;
                let _: Fmi2SetIntegerFn = fmi2SetInteger;
                let _: Fmi2SetBooleanFn = fmi2SetBoolean;
                let _: Fmi2SetStringFn = fmi2SetString;
                let _: Fmi2GetFmuStateFn = fmi2GetFMUstate;
                let _: Fmi2SetFmuStateFn = fmi2SetFMUstate;
                let _: Fmi2FreeFmuStateFn = fmi2FreeFMUstate;
                let _: Fmi2SerializedFmuStateSizeFn = fmi2SerializedFMUstateSize;
                let _: Fmi2SerializeFmuStateFn = fmi2SerializeFMUstate;
                let _: Fmi2DeSerializeFmuStateFn = fmi2DeSerializeFMUstate;
                let _: Fmi2GetDirectionalDerivativeFn = fmi2GetDirectionalDerivative;
                let _: Fmi2SetRealInputDerivativesFn = fmi2SetRealInputDerivatives;
                let _: Fmi2GetRealOutputDerivativesFn = fmi2GetRealOutputDerivatives;
                let _: Fmi2DoStepFn = fmi2DoStep;
                let _: Fmi2CancelStepFn = fmi2CancelStep;
                let _: Fmi2GetStatusFn = fmi2GetStatus;
                let _: Fmi2GetRealStatusFn = fmi2GetRealStatus;
                let _: Fmi2GetIntegerStatusFn = fmi2GetIntegerStatus;
                let _: Fmi2GetBooleanStatusFn = fmi2GetBooleanStatus;
                let _: Fmi2GetStringStatusFn = fmi2GetStringStatus;
            };
        }
    };
}
