//! [`export_fmu!`](crate::export_fmu): the FMI 2.0 co-simulation entry points of a plant.

/// Generates the 34 FMI 2.0 co-simulation functions (25 common, 9 co-simulation) for a
/// [`Plant`](crate::Plant) type, plus `fmu_export_model_description`.
#[macro_export]
macro_rules! export_fmu {
    ($plant:ty) => {
        $crate::__export_module! { Fmi2, __fmi2_exports, $plant, ffi, {
            use std::ffi::c_char;
            use $crate::{Call, Fmi2, VarType, abi, abi2};

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                abi2::types_platform()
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
                unsafe { abi2::instantiate::<P>(described(), name, ty, guid, res, f, visible, logging) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { abi2::enter_initialization_mode::<P>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe { abi::get::<Fmi2, P, Fmi2Real>(c, "fmi2GetReal", VarType::Real, vr, n, v, n, |x| x) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Integer,
            ) -> Fmi2Status {
                unsafe {
                    abi::get::<Fmi2, P, Fmi2Integer>(c, "fmi2GetInteger", VarType::Integer, vr, n, v, n, |x| {
                        x as Fmi2Integer
                    })
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe {
                    abi::get::<Fmi2, P, Fmi2Boolean>(c, "fmi2GetBoolean", VarType::Boolean, vr, n, v, n, |x| {
                        (x != 0.0) as Fmi2Boolean
                    })
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                _v: *mut Fmi2String,
            ) -> Fmi2Status {
                unsafe { abi::no_variables::<Fmi2, P>(c, "fmi2GetString", Call::Get, "String", vr, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Real,
            ) -> Fmi2Status {
                unsafe { abi::set::<Fmi2, P, Fmi2Real>(c, "fmi2SetReal", VarType::Real, vr, n, v, n, |x| x) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Integer,
            ) -> Fmi2Status {
                unsafe {
                    abi::set::<Fmi2, P, Fmi2Integer>(c, "fmi2SetInteger", VarType::Integer, vr, n, v, n, |x| x as f64)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe {
                    abi::set::<Fmi2, P, Fmi2Boolean>(c, "fmi2SetBoolean", VarType::Boolean, vr, n, v, n, |x| {
                        (x != FMI2_FALSE) as i32 as f64
                    })
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                _v: *const Fmi2String,
            ) -> Fmi2Status {
                unsafe { abi::no_variables::<Fmi2, P>(c, "fmi2SetString", Call::Set, "String", vr, n) }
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
                let why = "directional derivatives are not provided (providesDirectionalDerivative=\"false\")";
                unsafe {
                    abi::unsupported::<Fmi2, P>(c, "fmi2GetDirectionalDerivative", Call::DirectionalDerivative, why)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                order: *const Fmi2Integer,
                v: *const Fmi2Real,
            ) -> Fmi2Status {
                unsafe { abi2::set_real_input_derivatives::<P>(c, vr, n, order, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                _n: usize,
                _order: *const Fmi2Integer,
                _v: *mut Fmi2Real,
            ) -> Fmi2Status {
                let why = "output derivatives are not provided (maxOutputDerivativeOrder=\"0\")";
                unsafe {
                    abi::unsupported::<Fmi2, P>(c, "fmi2GetRealOutputDerivatives", Call::GetOutputDerivatives, why)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Fmi2Component,
                t: Fmi2Real,
                h: Fmi2Real,
                no_prior: Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { abi2::do_step::<P>(c, t, h, no_prior) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
                unsafe { abi2::cancel_step::<P>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: Fmi2Component,
                k: Fmi2StatusKind,
                v: *mut Fmi2Status,
            ) -> Fmi2Status {
                unsafe { abi2::get_status::<P, Fmi2Status>(c, "fmi2GetStatus", k, v, abi2::no_status::<P, Fmi2Status>) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: Fmi2Component,
                k: Fmi2StatusKind,
                v: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe { abi2::get_status::<P, Fmi2Real>(c, "fmi2GetRealStatus", k, v, abi2::real_status::<P>) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: Fmi2Component,
                k: Fmi2StatusKind,
                v: *mut Fmi2Integer,
            ) -> Fmi2Status {
                unsafe {
                    abi2::get_status::<P, Fmi2Integer>(
                        c,
                        "fmi2GetIntegerStatus",
                        k,
                        v,
                        abi2::no_status::<P, Fmi2Integer>,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Fmi2Component,
                k: Fmi2StatusKind,
                v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe {
                    abi2::get_status::<P, Fmi2Boolean>(c, "fmi2GetBooleanStatus", k, v, abi2::boolean_status::<P>)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: Fmi2Component,
                k: Fmi2StatusKind,
                v: *mut Fmi2String,
            ) -> Fmi2Status {
                unsafe {
                    abi2::get_status::<P, Fmi2String>(c, "fmi2GetStringStatus", k, v, abi2::no_status::<P, Fmi2String>)
                }
            }

            // Each definition here has the signature the importer binds (fmi2-types).
            const _: () = {
                let _: Fmi2GetTypesPlatformFn = fmi2GetTypesPlatform;
                let _: Fmi2InstantiateFn = fmi2Instantiate;
                let _: Fmi2EnterInitializationModeFn = fmi2EnterInitializationMode;
                let _: Fmi2GetRealFn = fmi2GetReal;
                let _: Fmi2GetIntegerFn = fmi2GetInteger;
                let _: Fmi2GetBooleanFn = fmi2GetBoolean;
                let _: Fmi2GetStringFn = fmi2GetString;
                let _: Fmi2SetRealFn = fmi2SetReal;
                let _: Fmi2SetIntegerFn = fmi2SetInteger;
                let _: Fmi2SetBooleanFn = fmi2SetBoolean;
                let _: Fmi2SetStringFn = fmi2SetString;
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
        }}
    };
}
