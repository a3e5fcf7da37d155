//! [`export_fmi3!`](crate::export_fmi3): the FMI 3.0 co-simulation entry points of a plant.

/// Generates the 62 FMI 3.0 co-simulation functions (`fmi3_types::CO_SIMULATION_FUNCTIONS`) and
/// the 13 of the other interface types (`fmi3_types::OTHER_INTERFACE_FUNCTIONS`, refusing) for a
/// [`Plant`](crate::Plant) type, plus `fmu_export_model_description` (the 3.0 XML).
/// A plant calls it under a feature of its own (`export-fmi3`), so that one library holds one
/// FMI version's symbols.
#[macro_export]
macro_rules! export_fmi3 {
    ($plant:ty) => {
        /// The generated FMI 3.0 entry points and the C types they take (callable from Rust for
        /// in-process tests). The only place in a plant crate where `unsafe` is allowed.
        #[doc(hidden)]
        #[allow(unsafe_code)]
        #[allow(clippy::too_many_arguments)]
        pub mod __fmi3_exports {
            use super::*;
            use $crate::abi;
            use $crate::abi3;
            pub use $crate::fmi3::*;
            use $crate::{Call, Fmi3, VarType};
            type P = $plant;

            $crate::__export_shared! {
                version: Fmi3,
                types: (instance: Fmi3Instance, status: Fmi3Status, boolean: Fmi3Boolean, string: Fmi3String,
                    fmu_state: Fmi3FmuState, byte: Fmi3Byte),
                get_version: fmi3GetVersion,
                set_debug_logging: fmi3SetDebugLogging,
                free_instance: fmi3FreeInstance,
                exit_initialization_mode: fmi3ExitInitializationMode,
                terminate: fmi3Terminate,
                reset: fmi3Reset,
                get_fmu_state: fmi3GetFMUState,
                set_fmu_state: fmi3SetFMUState,
                free_fmu_state: fmi3FreeFMUState,
                serialized_fmu_state_size: fmi3SerializedFMUStateSize,
                serialize_fmu_state: fmi3SerializeFMUState,
                deserialize_fmu_state: fmi3DeserializeFMUState,
            }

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
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: Fmi3Instance,
                tol_def: Fmi3Boolean,
                tol: Fmi3Float64,
                start: Fmi3Float64,
                stop_def: Fmi3Boolean,
                stop: Fmi3Float64,
            ) -> Fmi3Status {
                unsafe { abi3::enter_initialization_mode::<P>(c, tol_def, tol, start, stop_def, stop) }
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
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFloat32(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *mut Fmi3Float32,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3GetFloat32", Call::Get, "Float32", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFloat32(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *const Fmi3Float32,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3SetFloat32", Call::Set, "Float32", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt8(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *mut Fmi3Int8,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3GetInt8", Call::Get, "Int8", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt8(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *const Fmi3Int8,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3SetInt8", Call::Set, "Int8", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetUInt8(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *mut Fmi3UInt8,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3GetUInt8", Call::Get, "UInt8", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetUInt8(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *const Fmi3UInt8,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3SetUInt8", Call::Set, "UInt8", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt16(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *mut Fmi3Int16,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3GetInt16", Call::Get, "Int16", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt16(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *const Fmi3Int16,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3SetInt16", Call::Set, "Int16", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetUInt16(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *mut Fmi3UInt16,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3GetUInt16", Call::Get, "UInt16", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetUInt16(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *const Fmi3UInt16,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3SetUInt16", Call::Set, "UInt16", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetUInt32(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *mut Fmi3UInt32,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3GetUInt32", Call::Get, "UInt32", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetUInt32(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *const Fmi3UInt32,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3SetUInt32", Call::Set, "UInt32", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt64(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *mut Fmi3Int64,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3GetInt64", Call::Get, "Int64", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt64(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *const Fmi3Int64,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3SetInt64", Call::Set, "Int64", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetUInt64(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *mut Fmi3UInt64,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3GetUInt64", Call::Get, "UInt64", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetUInt64(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *const Fmi3UInt64,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3SetUInt64", Call::Set, "UInt64", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetString(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *mut Fmi3String,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3GetString", Call::Get, "String", vr, nvr) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetString(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _v: *const Fmi3String,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe { abi::no_variables::<Fmi3, P>(c, "fmi3SetString", Call::Set, "String", vr, nvr) }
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
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _orders: *const Fmi3Int32,
                _v: *mut Fmi3Float64,
                _nv: usize,
            ) -> Fmi3Status {
                unsafe {
                    abi3::unsupported::<P>(c, "fmi3GetOutputDerivatives", "output derivatives are not provided (maxOutputDerivativeOrder=\"0\")")
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterEventMode(c: Fmi3Instance) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3EnterEventMode", "this FMU has no event mode (hasEventMode=\"false\")") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterStepMode(c: Fmi3Instance) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3EnterStepMode", "Step Mode is entered from Event Mode, which this FMU does not have (hasEventMode=\"false\"); fmi3ExitInitializationMode enters Step Mode") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(c: Fmi3Instance) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3EvaluateDiscreteStates", "discrete states are not evaluated (providesEvaluateDiscreteStates=\"false\")") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(c: Fmi3Instance) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3EnterConfigurationMode", "this FMU has no structural parameters, so no configuration mode") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(c: Fmi3Instance) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3ExitConfigurationMode", "this FMU has no structural parameters, so no configuration mode") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                c: Fmi3Instance,
                _a: *mut Fmi3Boolean,
                _b: *mut Fmi3Boolean,
                _c: *mut Fmi3Boolean,
                _d: *mut Fmi3Boolean,
                _e: *mut Fmi3Boolean,
                _f: *mut Fmi3Float64,
            ) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3UpdateDiscreteStates", "this FMU has no event mode (hasEventMode=\"false\")") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                c: Fmi3Instance,
                _vr: Fmi3ValueReference,
                _n: *mut usize,
            ) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3GetNumberOfVariableDependencies", "variable dependencies are given in the model description only (providesPerElementDependencies=\"false\")") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                c: Fmi3Instance,
                _dependent: Fmi3ValueReference,
                _a: *mut usize,
                _b: *mut Fmi3ValueReference,
                _c: *mut usize,
                _d: *mut Fmi3DependencyKind,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3GetVariableDependencies", "variable dependencies are given in the model description only (providesPerElementDependencies=\"false\")") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                c: Fmi3Instance,
                _u: *const Fmi3ValueReference,
                _nu: usize,
                _k: *const Fmi3ValueReference,
                _nk: usize,
                _seed: *const Fmi3Float64,
                _ns: usize,
                _sens: *mut Fmi3Float64,
                _nsens: usize,
            ) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3GetDirectionalDerivative", "directional derivatives are not provided (providesDirectionalDerivatives=\"false\")") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                c: Fmi3Instance,
                _u: *const Fmi3ValueReference,
                _nu: usize,
                _k: *const Fmi3ValueReference,
                _nk: usize,
                _seed: *const Fmi3Float64,
                _ns: usize,
                _sens: *mut Fmi3Float64,
                _nsens: usize,
            ) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3GetAdjointDerivative", "adjoint derivatives are not provided (providesAdjointDerivatives=\"false\")") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _a: *mut Fmi3Float64, _q: *mut std::ffi::c_int,
            ) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3GetIntervalDecimal", "this FMU has no clocks") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _a: *mut Fmi3UInt64, _b: *mut Fmi3UInt64, _q: *mut std::ffi::c_int,
            ) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3GetIntervalFraction", "this FMU has no clocks") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _a: *mut Fmi3Float64,
            ) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3GetShiftDecimal", "this FMU has no clocks") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetShiftFraction(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _a: *mut Fmi3UInt64, _b: *mut Fmi3UInt64,
            ) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3GetShiftFraction", "this FMU has no clocks") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _a: *const Fmi3Float64,
            ) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3SetIntervalDecimal", "this FMU has no clocks") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _a: *const Fmi3UInt64, _b: *const Fmi3UInt64,
            ) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3SetIntervalFraction", "this FMU has no clocks") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _a: *const Fmi3Float64,
            ) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3SetShiftDecimal", "this FMU has no clocks") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetShiftFraction(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _a: *const Fmi3UInt64, _b: *const Fmi3UInt64,
            ) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3SetShiftFraction", "this FMU has no clocks") }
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
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: Fmi3Instance) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3EnterContinuousTimeMode", "this FMU supports only Co-Simulation") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                c: Fmi3Instance,
                _no_prior: Fmi3Boolean,
                _event: *mut Fmi3Boolean,
                _terminate: *mut Fmi3Boolean,
            ) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3CompletedIntegratorStep", "this FMU supports only Co-Simulation") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetTime(c: Fmi3Instance, _t: Fmi3Float64) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3SetTime", "this FMU supports only Co-Simulation") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetContinuousStates(c: Fmi3Instance, _x: *const Fmi3Float64, _n: usize) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3SetContinuousStates", "this FMU supports only Co-Simulation") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(c: Fmi3Instance, _x: *mut Fmi3Float64, _n: usize) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3GetContinuousStateDerivatives", "this FMU supports only Co-Simulation") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetEventIndicators(c: Fmi3Instance, _x: *mut Fmi3Float64, _n: usize) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3GetEventIndicators", "this FMU supports only Co-Simulation") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetContinuousStates(c: Fmi3Instance, _x: *mut Fmi3Float64, _n: usize) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3GetContinuousStates", "this FMU supports only Co-Simulation") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(c: Fmi3Instance, _x: *mut Fmi3Float64, _n: usize) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3GetNominalsOfContinuousStates", "this FMU supports only Co-Simulation") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(c: Fmi3Instance, _n: *mut usize) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3GetNumberOfEventIndicators", "this FMU supports only Co-Simulation") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(c: Fmi3Instance, _n: *mut usize) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3GetNumberOfContinuousStates", "this FMU supports only Co-Simulation") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(c: Fmi3Instance, _clock: Fmi3ValueReference, _t: Fmi3Float64) -> Fmi3Status {
                unsafe { abi3::unsupported::<P>(c, "fmi3ActivateModelPartition", "this FMU supports only Co-Simulation") }
            }

            // Each definition above has the signature the importer binds (fmi3-types).
            const _: () = {
                let _: Fmi3GetVersionFn = fmi3GetVersion;
                let _: Fmi3SetDebugLoggingFn = fmi3SetDebugLogging;
                let _: Fmi3InstantiateCoSimulationFn = fmi3InstantiateCoSimulation;
                let _: Fmi3FreeInstanceFn = fmi3FreeInstance;
                let _: Fmi3EnterInitializationModeFn = fmi3EnterInitializationMode;
                let _: Fmi3InstanceFn = fmi3ExitInitializationMode;
                let _: Fmi3InstanceFn = fmi3EnterEventMode;
                let _: Fmi3InstanceFn = fmi3Terminate;
                let _: Fmi3InstanceFn = fmi3Reset;
                let _: Fmi3GetFn<Fmi3Float64> = fmi3GetFloat64;
                let _: Fmi3SetFn<Fmi3Float64> = fmi3SetFloat64;
                let _: Fmi3GetFn<Fmi3Int32> = fmi3GetInt32;
                let _: Fmi3SetFn<Fmi3Int32> = fmi3SetInt32;
                let _: Fmi3GetFn<Fmi3Boolean> = fmi3GetBoolean;
                let _: Fmi3SetFn<Fmi3Boolean> = fmi3SetBoolean;
                let _: Fmi3GetFn<Fmi3Float32> = fmi3GetFloat32;
                let _: Fmi3SetFn<Fmi3Float32> = fmi3SetFloat32;
                let _: Fmi3GetFn<Fmi3Int8> = fmi3GetInt8;
                let _: Fmi3SetFn<Fmi3Int8> = fmi3SetInt8;
                let _: Fmi3GetFn<Fmi3UInt8> = fmi3GetUInt8;
                let _: Fmi3SetFn<Fmi3UInt8> = fmi3SetUInt8;
                let _: Fmi3GetFn<Fmi3Int16> = fmi3GetInt16;
                let _: Fmi3SetFn<Fmi3Int16> = fmi3SetInt16;
                let _: Fmi3GetFn<Fmi3UInt16> = fmi3GetUInt16;
                let _: Fmi3SetFn<Fmi3UInt16> = fmi3SetUInt16;
                let _: Fmi3GetFn<Fmi3UInt32> = fmi3GetUInt32;
                let _: Fmi3SetFn<Fmi3UInt32> = fmi3SetUInt32;
                let _: Fmi3GetFn<Fmi3Int64> = fmi3GetInt64;
                let _: Fmi3SetFn<Fmi3Int64> = fmi3SetInt64;
                let _: Fmi3GetFn<Fmi3UInt64> = fmi3GetUInt64;
                let _: Fmi3SetFn<Fmi3UInt64> = fmi3SetUInt64;
                let _: Fmi3GetFn<Fmi3String> = fmi3GetString;
                let _: Fmi3SetFn<Fmi3String> = fmi3SetString;
                let _: Fmi3GetBinaryFn = fmi3GetBinary;
                let _: Fmi3SetBinaryFn = fmi3SetBinary;
                let _: Fmi3GetClockFn = fmi3GetClock;
                let _: Fmi3SetClockFn = fmi3SetClock;
                let _: Fmi3GetNumberOfVariableDependenciesFn = fmi3GetNumberOfVariableDependencies;
                let _: Fmi3GetVariableDependenciesFn = fmi3GetVariableDependencies;
                let _: Fmi3GetFmuStateFn = fmi3GetFMUState;
                let _: Fmi3SetFmuStateFn = fmi3SetFMUState;
                let _: Fmi3FreeFmuStateFn = fmi3FreeFMUState;
                let _: Fmi3SerializedFmuStateSizeFn = fmi3SerializedFMUStateSize;
                let _: Fmi3SerializeFmuStateFn = fmi3SerializeFMUState;
                let _: Fmi3DeserializeFmuStateFn = fmi3DeserializeFMUState;
                let _: Fmi3DerivativeFn = fmi3GetDirectionalDerivative;
                let _: Fmi3DerivativeFn = fmi3GetAdjointDerivative;
                let _: Fmi3InstanceFn = fmi3EnterConfigurationMode;
                let _: Fmi3InstanceFn = fmi3ExitConfigurationMode;
                let _: Fmi3GetIntervalDecimalFn = fmi3GetIntervalDecimal;
                let _: Fmi3GetIntervalFractionFn = fmi3GetIntervalFraction;
                let _: Fmi3GetShiftDecimalFn = fmi3GetShiftDecimal;
                let _: Fmi3GetShiftFractionFn = fmi3GetShiftFraction;
                let _: Fmi3SetDecimalFn = fmi3SetIntervalDecimal;
                let _: Fmi3SetFractionFn = fmi3SetIntervalFraction;
                let _: Fmi3SetDecimalFn = fmi3SetShiftDecimal;
                let _: Fmi3SetFractionFn = fmi3SetShiftFraction;
                let _: Fmi3InstanceFn = fmi3EvaluateDiscreteStates;
                let _: Fmi3UpdateDiscreteStatesFn = fmi3UpdateDiscreteStates;
                let _: Fmi3InstanceFn = fmi3EnterStepMode;
                let _: Fmi3GetOutputDerivativesFn = fmi3GetOutputDerivatives;
                let _: Fmi3DoStepFn = fmi3DoStep;
                let _: Fmi3InstantiateModelExchangeFn = fmi3InstantiateModelExchange;
                let _: Fmi3InstantiateScheduledExecutionFn = fmi3InstantiateScheduledExecution;
                let _: Fmi3InstanceFn = fmi3EnterContinuousTimeMode;
                let _: Fmi3CompletedIntegratorStepFn = fmi3CompletedIntegratorStep;
                let _: Fmi3SetTimeFn = fmi3SetTime;
                let _: Fmi3SetContinuousStatesFn = fmi3SetContinuousStates;
                let _: Fmi3GetArrayFn = fmi3GetContinuousStateDerivatives;
                let _: Fmi3GetArrayFn = fmi3GetEventIndicators;
                let _: Fmi3GetArrayFn = fmi3GetContinuousStates;
                let _: Fmi3GetArrayFn = fmi3GetNominalsOfContinuousStates;
                let _: Fmi3GetCountFn = fmi3GetNumberOfEventIndicators;
                let _: Fmi3GetCountFn = fmi3GetNumberOfContinuousStates;
                let _: Fmi3ActivateModelPartitionFn = fmi3ActivateModelPartition;
            };
        }
    };
}
