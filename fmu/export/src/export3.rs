//! [`export_fmi3!`](crate::export_fmi3): the FMI 3.0 co-simulation entry points of a plant.

/// Generates the 62 FMI 3.0 co-simulation functions (`fmi3_types::CO_SIMULATION_FUNCTIONS`) and
/// the 13 of the other interface types (`fmi3_types::OTHER_INTERFACE_FUNCTIONS`, refusing) for a
/// [`Plant`](crate::Plant) type, plus `fmu_export_model_description` (the 3.0 XML).
/// A plant calls it under a feature of its own (`export-fmi3`), so that one library holds one
/// FMI version's symbols.
#[macro_export]
macro_rules! export_fmi3 {
    ($plant:ty) => {
        $crate::__export_module! { Fmi3, __fmi3_exports, $plant, fmi3, {
            use $crate::{Call, Fmi3, VarType, abi, abi3};

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: Fmi3String,
                token: Fmi3String,
                resources: Fmi3String,
                visible: Fmi3Boolean,
                logging: Fmi3Boolean,
                event_mode_used: Fmi3Boolean,
                early_return_allowed: Fmi3Boolean,
                required: *const Fmi3ValueReference,
                n_required: usize,
                env: Fmi3InstanceEnvironment,
                log: Option<Fmi3LogMessageCallback>,
                intermediate: Option<Fmi3IntermediateUpdateCallback>,
            ) -> Fmi3Instance {
                unsafe {
                    abi3::instantiate_co_simulation::<P>(
                        described(),
                        name,
                        token,
                        resources,
                        visible,
                        logging,
                        event_mode_used,
                        early_return_allowed,
                        required,
                        n_required,
                        env,
                        log,
                        intermediate,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFloat64(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                v: *mut Fmi3Float64,
                nv: usize,
            ) -> Fmi3Status {
                unsafe { abi3::get_float64::<P>(described(), c, vr, nvr, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFloat64(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                v: *const Fmi3Float64,
                nv: usize,
            ) -> Fmi3Status {
                unsafe { abi3::set_float64::<P>(described(), c, vr, nvr, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt32(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                v: *mut Fmi3Int32,
                nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::get::<Fmi3, P, Fmi3Int32>(c, "fmi3GetInt32", VarType::Integer, vr, nvr, v, nv, |x| x as Fmi3Int32) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt32(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                v: *const Fmi3Int32,
                nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::set::<Fmi3, P, Fmi3Int32>(c, "fmi3SetInt32", VarType::Integer, vr, nvr, v, nv, |x| x as f64) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBoolean(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                v: *mut Fmi3Boolean,
                nv: usize,
            ) -> Fmi3Status {
                unsafe {
                    abi::get::<Fmi3, P, Fmi3Boolean>(c, "fmi3GetBoolean", VarType::Boolean, vr, nvr, v, nv, |x| (x != 0.0) as Fmi3Boolean)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBoolean(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                v: *const Fmi3Boolean,
                nv: usize,
            ) -> Fmi3Status {
                unsafe {
                    abi::set::<Fmi3, P, Fmi3Boolean>(c, "fmi3SetBoolean", VarType::Boolean, vr, nvr, v, nv, |x| (x != FMI3_FALSE) as i32 as f64)
                }
            }
            $crate::__fmi3_no_variables! {
                [fmi3GetFloat32 fmi3SetFloat32 Fmi3Float32 "Float32"]
                [fmi3GetInt8 fmi3SetInt8 Fmi3Int8 "Int8"]
                [fmi3GetUInt8 fmi3SetUInt8 Fmi3UInt8 "UInt8"]
                [fmi3GetInt16 fmi3SetInt16 Fmi3Int16 "Int16"]
                [fmi3GetUInt16 fmi3SetUInt16 Fmi3UInt16 "UInt16"]
                [fmi3GetUInt32 fmi3SetUInt32 Fmi3UInt32 "UInt32"]
                [fmi3GetInt64 fmi3SetInt64 Fmi3Int64 "Int64"]
                [fmi3GetUInt64 fmi3SetUInt64 Fmi3UInt64 "UInt64"]
                [fmi3GetString fmi3SetString Fmi3String "String"]
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBinary(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _sizes: *mut usize,
                _v: *mut Fmi3Binary,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3GetBinary", Call::Get, "Binary", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBinary(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _sizes: *const usize,
                _v: *const Fmi3Binary,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3SetBinary", Call::Set, "Binary", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetClock(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *mut Fmi3Clock,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3GetClock", Call::Get, "Clock", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetClock(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *const Fmi3Clock,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3SetClock", Call::Set, "Clock", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DoStep(
                c: Fmi3Instance,
                t: Fmi3Float64,
                h: Fmi3Float64,
                no_prior: Fmi3Boolean,
                event: *mut Fmi3Boolean,
                terminate: *mut Fmi3Boolean,
                early: *mut Fmi3Boolean,
                last: *mut Fmi3Float64,
            ) -> Fmi3Status {
                unsafe { abi3::do_step::<P>(c, t, h, no_prior, event, terminate, early, last) }
            }
            $crate::__fmi3_unsupported! {
                "output derivatives are not provided (maxOutputDerivativeOrder=\"0\")" => {
                    fmi3GetOutputDerivatives(
                        _vr: *const Fmi3ValueReference,
                        _nvr: usize,
                        _orders: *const Fmi3Int32,
                        _v: *mut Fmi3Float64,
                        _nv: usize,
                    ): Fmi3GetOutputDerivativesFn;
                }
                "this FMU has no event mode (hasEventMode=\"false\")" => {
                    fmi3EnterEventMode(): Fmi3InstanceFn;
                    fmi3UpdateDiscreteStates(
                        _need_update: *mut Fmi3Boolean,
                        _terminate: *mut Fmi3Boolean,
                        _nominals_changed: *mut Fmi3Boolean,
                        _values_changed: *mut Fmi3Boolean,
                        _next_time_defined: *mut Fmi3Boolean,
                        _next_time: *mut Fmi3Float64,
                    ): Fmi3UpdateDiscreteStatesFn;
                }
                "Step Mode is entered from Event Mode, which this FMU does not have (hasEventMode=\"false\"); fmi3ExitInitializationMode enters Step Mode" => {
                    fmi3EnterStepMode(): Fmi3InstanceFn;
                }
                "discrete states are not evaluated (providesEvaluateDiscreteStates=\"false\")" => {
                    fmi3EvaluateDiscreteStates(): Fmi3InstanceFn;
                }
                "this FMU has no structural parameters, so no configuration mode" => {
                    fmi3EnterConfigurationMode(): Fmi3InstanceFn;
                    fmi3ExitConfigurationMode(): Fmi3InstanceFn;
                }
                "variable dependencies are given in the model description only (providesPerElementDependencies=\"false\")" => {
                    fmi3GetNumberOfVariableDependencies(
                        _vr: Fmi3ValueReference,
                        _n: *mut usize,
                    ): Fmi3GetNumberOfVariableDependenciesFn;
                    fmi3GetVariableDependencies(
                        _dependent: Fmi3ValueReference,
                        _dependent_elements: *mut usize,
                        _independents: *mut Fmi3ValueReference,
                        _independent_elements: *mut usize,
                        _kinds: *mut Fmi3DependencyKind,
                        _n: usize,
                    ): Fmi3GetVariableDependenciesFn;
                }
                "directional derivatives are not provided (providesDirectionalDerivatives=\"false\")" => {
                    fmi3GetDirectionalDerivative(
                        _u: *const Fmi3ValueReference,
                        _nu: usize,
                        _k: *const Fmi3ValueReference,
                        _nk: usize,
                        _seed: *const Fmi3Float64,
                        _ns: usize,
                        _sens: *mut Fmi3Float64,
                        _nsens: usize,
                    ): Fmi3DerivativeFn;
                }
                "adjoint derivatives are not provided (providesAdjointDerivatives=\"false\")" => {
                    fmi3GetAdjointDerivative(
                        _u: *const Fmi3ValueReference,
                        _nu: usize,
                        _k: *const Fmi3ValueReference,
                        _nk: usize,
                        _seed: *const Fmi3Float64,
                        _ns: usize,
                        _sens: *mut Fmi3Float64,
                        _nsens: usize,
                    ): Fmi3DerivativeFn;
                }
                "this FMU has no clocks" => {
                    fmi3GetIntervalDecimal(
                        _vr: *const Fmi3ValueReference,
                        _nvr: usize,
                        _a: *mut Fmi3Float64,
                        _q: *mut std::ffi::c_int,
                    ): Fmi3GetIntervalDecimalFn;
                    fmi3GetIntervalFraction(
                        _vr: *const Fmi3ValueReference,
                        _nvr: usize,
                        _a: *mut Fmi3UInt64,
                        _b: *mut Fmi3UInt64,
                        _q: *mut std::ffi::c_int,
                    ): Fmi3GetIntervalFractionFn;
                    fmi3GetShiftDecimal(
                        _vr: *const Fmi3ValueReference,
                        _nvr: usize,
                        _a: *mut Fmi3Float64,
                    ): Fmi3GetShiftDecimalFn;
                    fmi3GetShiftFraction(
                        _vr: *const Fmi3ValueReference,
                        _nvr: usize,
                        _a: *mut Fmi3UInt64,
                        _b: *mut Fmi3UInt64,
                    ): Fmi3GetShiftFractionFn;
                    fmi3SetIntervalDecimal(
                        _vr: *const Fmi3ValueReference,
                        _nvr: usize,
                        _a: *const Fmi3Float64,
                    ): Fmi3SetDecimalFn;
                    fmi3SetIntervalFraction(
                        _vr: *const Fmi3ValueReference,
                        _nvr: usize,
                        _a: *const Fmi3UInt64,
                        _b: *const Fmi3UInt64,
                    ): Fmi3SetFractionFn;
                    fmi3SetShiftDecimal(
                        _vr: *const Fmi3ValueReference,
                        _nvr: usize,
                        _a: *const Fmi3Float64,
                    ): Fmi3SetDecimalFn;
                    fmi3SetShiftFraction(
                        _vr: *const Fmi3ValueReference,
                        _nvr: usize,
                        _a: *const Fmi3UInt64,
                        _b: *const Fmi3UInt64,
                    ): Fmi3SetFractionFn;
                }
                "this FMU supports only Co-Simulation" => {
                    fmi3EnterContinuousTimeMode(): Fmi3InstanceFn;
                    fmi3CompletedIntegratorStep(
                        _no_prior: Fmi3Boolean,
                        _event: *mut Fmi3Boolean,
                        _terminate: *mut Fmi3Boolean,
                    ): Fmi3CompletedIntegratorStepFn;
                    fmi3SetTime(_t: Fmi3Float64): Fmi3SetTimeFn;
                    fmi3SetContinuousStates(_x: *const Fmi3Float64, _n: usize): Fmi3SetContinuousStatesFn;
                    fmi3GetContinuousStateDerivatives(_x: *mut Fmi3Float64, _n: usize): Fmi3GetArrayFn;
                    fmi3GetEventIndicators(_x: *mut Fmi3Float64, _n: usize): Fmi3GetArrayFn;
                    fmi3GetContinuousStates(_x: *mut Fmi3Float64, _n: usize): Fmi3GetArrayFn;
                    fmi3GetNominalsOfContinuousStates(_x: *mut Fmi3Float64, _n: usize): Fmi3GetArrayFn;
                    fmi3GetNumberOfEventIndicators(_n: *mut usize): Fmi3GetCountFn;
                    fmi3GetNumberOfContinuousStates(_n: *mut usize): Fmi3GetCountFn;
                    fmi3ActivateModelPartition(
                        _clock: Fmi3ValueReference,
                        _t: Fmi3Float64,
                    ): Fmi3ActivateModelPartitionFn;
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                name: Fmi3String,
                _token: Fmi3String,
                _resources: Fmi3String,
                _visible: Fmi3Boolean,
                _logging: Fmi3Boolean,
                env: Fmi3InstanceEnvironment,
                log: Option<Fmi3LogMessageCallback>,
            ) -> Fmi3Instance {
                unsafe { abi3::refuse_instantiation::<P>("fmi3InstantiateModelExchange", name, env, log) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                name: Fmi3String,
                _token: Fmi3String,
                _resources: Fmi3String,
                _visible: Fmi3Boolean,
                _logging: Fmi3Boolean,
                env: Fmi3InstanceEnvironment,
                log: Option<Fmi3LogMessageCallback>,
                _clock_update: Option<Fmi3ClockUpdateCallback>,
                _lock: Option<Fmi3PreemptionCallback>,
                _unlock: Option<Fmi3PreemptionCallback>,
            ) -> Fmi3Instance {
                unsafe { abi3::refuse_instantiation::<P>("fmi3InstantiateScheduledExecution", name, env, log) }
            }
            // Each definition here has the signature the importer binds (fmi3-types).
            const _: () = {
                let _: Fmi3InstantiateCoSimulationFn = fmi3InstantiateCoSimulation;
                let _: Fmi3GetFn<Fmi3Float64> = fmi3GetFloat64;
                let _: Fmi3SetFn<Fmi3Float64> = fmi3SetFloat64;
                let _: Fmi3GetFn<Fmi3Int32> = fmi3GetInt32;
                let _: Fmi3SetFn<Fmi3Int32> = fmi3SetInt32;
                let _: Fmi3GetFn<Fmi3Boolean> = fmi3GetBoolean;
                let _: Fmi3SetFn<Fmi3Boolean> = fmi3SetBoolean;
                let _: Fmi3GetBinaryFn = fmi3GetBinary;
                let _: Fmi3SetBinaryFn = fmi3SetBinary;
                let _: Fmi3GetClockFn = fmi3GetClock;
                let _: Fmi3SetClockFn = fmi3SetClock;
                let _: Fmi3DoStepFn = fmi3DoStep;
                let _: Fmi3InstantiateModelExchangeFn = fmi3InstantiateModelExchange;
                let _: Fmi3InstantiateScheduledExecutionFn = fmi3InstantiateScheduledExecution;
            };
        }}
    };
}

/// Generates, inside `export_fmi3!`, the get and set functions of the scalar types a plant has no
/// variables of ([`abi::no_variables`](crate::abi::no_variables)): per row the getter, the
/// setter, the C type and its name in messages; with their signature checks.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_variables {
    ($([$get:ident $set:ident $T:ident $name:literal])*) => {
        $(
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $get(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *mut $T,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { $crate::abi::no_variables::<$crate::Fmi3, P>(c, stringify!($get), $crate::Call::Get, $name, vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $set(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *const $T,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { $crate::abi::no_variables::<$crate::Fmi3, P>(c, stringify!($set), $crate::Call::Set, $name, vr, nvr) }
            }
            const _: () = {
                let _: Fmi3GetFn<$T> = $get;
                let _: Fmi3SetFn<$T> = $set;
            };
        )*
    };
}

/// Generates, inside `export_fmi3!`, the functions of capabilities this FMU does not declare
/// ([`abi3::unsupported`](crate::abi3::unsupported)), grouped by the reason they log: per row
/// the name, the arguments after the instance, and the signature type it is checked against.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_unsupported {
    ($($why:literal => { $($name:ident($($arg:ident: $ty:ty),* $(,)?): $Signature:ty;)* })*) => {
        $($(
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name(c: Fmi3Instance, $($arg: $ty),*) -> Fmi3Status {
                unsafe { $crate::abi3::unsupported::<P>(c, stringify!($name), $why) }
            }
            const _: () = {
                let _: $Signature = $name;
            };
        )*)*
    };
}
