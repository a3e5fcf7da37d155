//! The FMI 3.0 C types and function signatures (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`)
//! of the functions a co-simulation FMU exports, declared once for both sides: `fmu-export`
//! defines the functions with them (each definition checked against the signature here at
//! compile time), and the runner binds a vendor library's functions with them. No dependencies,
//! for the reasons given in `fmi2-types`.
//!
//! `fmi3Status` is a C enum a vendor library may return as any `int`, so [`Fmi3Status`] is a
//! transparent integer wrapper, never a Rust enum. `fmi3Boolean` is C's `bool` (one byte), so it
//! is a `u8` here: a library may store any byte in it, and only 0 is false.
#![no_std]
#![deny(unsafe_code)]

use core::ffi::{c_char, c_int, c_void};
use core::fmt;

pub type Fmi3Instance = *mut c_void;
pub type Fmi3InstanceEnvironment = *mut c_void;
pub type Fmi3FmuState = *mut c_void;
pub type Fmi3ValueReference = u32;
pub type Fmi3Float32 = f32;
pub type Fmi3Float64 = f64;
pub type Fmi3Int8 = i8;
pub type Fmi3UInt8 = u8;
pub type Fmi3Int16 = i16;
pub type Fmi3UInt16 = u16;
pub type Fmi3Int32 = i32;
pub type Fmi3UInt32 = u32;
pub type Fmi3Int64 = i64;
pub type Fmi3UInt64 = u64;
/// C `bool`: one byte; any nonzero value is true.
pub type Fmi3Boolean = u8;
pub type Fmi3String = *const c_char;
pub type Fmi3Byte = u8;
pub type Fmi3Binary = *const Fmi3Byte;
/// C `bool`, like [`Fmi3Boolean`].
pub type Fmi3Clock = u8;

pub const FMI3_TRUE: Fmi3Boolean = 1;
pub const FMI3_FALSE: Fmi3Boolean = 0;

/// `fmi3Status`: any integer, so that whatever a library returns is a valid value.
#[repr(transparent)]
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Fmi3Status(pub c_int);

pub const FMI3_OK: Fmi3Status = Fmi3Status(0);
pub const FMI3_WARNING: Fmi3Status = Fmi3Status(1);
pub const FMI3_DISCARD: Fmi3Status = Fmi3Status(2);
pub const FMI3_ERROR: Fmi3Status = Fmi3Status(3);
pub const FMI3_FATAL: Fmi3Status = Fmi3Status(4);

impl Fmi3Status {
    /// The C name of a standard status; `None` for a value outside the standard.
    pub fn name(self) -> Option<&'static str> {
        Some(match self {
            FMI3_OK => "fmi3OK",
            FMI3_WARNING => "fmi3Warning",
            FMI3_DISCARD => "fmi3Discard",
            FMI3_ERROR => "fmi3Error",
            FMI3_FATAL => "fmi3Fatal",
            _ => return None,
        })
    }
}

/// The C name, so that a failed `assert_eq!` on statuses reads `fmi3Error`, not `3`.
impl fmt::Debug for Fmi3Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.name() {
            Some(name) => f.write_str(name),
            None => write!(f, "fmi3Status({})", self.0),
        }
    }
}

/// `fmi3DependencyKind` (a C enum: an int).
pub type Fmi3DependencyKind = c_int;

/// `fmi3LogMessageCallback`: not variadic in FMI 3.0, the message is already formatted.
pub type Fmi3LogMessageCallback = unsafe extern "C" fn(Fmi3InstanceEnvironment, Fmi3Status, Fmi3String, Fmi3String);
/// `fmi3IntermediateUpdateCallback`.
pub type Fmi3IntermediateUpdateCallback = unsafe extern "C" fn(
    Fmi3InstanceEnvironment,
    Fmi3Float64,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Float64,
);

// The functions, one signature per `fmi3…TYPE` of fmi3FunctionTypes.h (common and co-simulation).
pub type Fmi3GetVersionFn = unsafe extern "C" fn() -> *const c_char;
pub type Fmi3SetDebugLoggingFn =
    unsafe extern "C" fn(Fmi3Instance, Fmi3Boolean, usize, *const Fmi3String) -> Fmi3Status;
pub type Fmi3InstantiateCoSimulationFn = unsafe extern "C" fn(
    Fmi3String,
    Fmi3String,
    Fmi3String,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    *const Fmi3ValueReference,
    usize,
    Fmi3InstanceEnvironment,
    Option<Fmi3LogMessageCallback>,
    Option<Fmi3IntermediateUpdateCallback>,
) -> Fmi3Instance;
pub type Fmi3FreeInstanceFn = unsafe extern "C" fn(Fmi3Instance);
pub type Fmi3EnterInitializationModeFn =
    unsafe extern "C" fn(Fmi3Instance, Fmi3Boolean, Fmi3Float64, Fmi3Float64, Fmi3Boolean, Fmi3Float64) -> Fmi3Status;
/// The shape of every function that takes only the instance: `fmi3ExitInitializationMode`,
/// `fmi3EnterEventMode`, `fmi3Terminate`, `fmi3Reset`, `fmi3EnterConfigurationMode`,
/// `fmi3ExitConfigurationMode`, `fmi3EvaluateDiscreteStates`, `fmi3EnterStepMode`.
pub type Fmi3InstanceFn = unsafe extern "C" fn(Fmi3Instance) -> Fmi3Status;
/// `fmi3Get<Type>` for a scalar type `T`.
pub type Fmi3GetFn<T> =
    unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut T, usize) -> Fmi3Status;
/// `fmi3Set<Type>` for a scalar type `T`.
pub type Fmi3SetFn<T> =
    unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const T, usize) -> Fmi3Status;
pub type Fmi3GetBinaryFn = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *mut usize,
    *mut Fmi3Binary,
    usize,
) -> Fmi3Status;
pub type Fmi3SetBinaryFn = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *const usize,
    *const Fmi3Binary,
    usize,
) -> Fmi3Status;
pub type Fmi3GetClockFn =
    unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut Fmi3Clock) -> Fmi3Status;
pub type Fmi3SetClockFn =
    unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const Fmi3Clock) -> Fmi3Status;
pub type Fmi3GetNumberOfVariableDependenciesFn =
    unsafe extern "C" fn(Fmi3Instance, Fmi3ValueReference, *mut usize) -> Fmi3Status;
pub type Fmi3GetVariableDependenciesFn = unsafe extern "C" fn(
    Fmi3Instance,
    Fmi3ValueReference,
    *mut usize,
    *mut Fmi3ValueReference,
    *mut usize,
    *mut Fmi3DependencyKind,
    usize,
) -> Fmi3Status;
pub type Fmi3GetFmuStateFn = unsafe extern "C" fn(Fmi3Instance, *mut Fmi3FmuState) -> Fmi3Status;
pub type Fmi3SetFmuStateFn = unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState) -> Fmi3Status;
pub type Fmi3FreeFmuStateFn = unsafe extern "C" fn(Fmi3Instance, *mut Fmi3FmuState) -> Fmi3Status;
pub type Fmi3SerializedFmuStateSizeFn = unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState, *mut usize) -> Fmi3Status;
pub type Fmi3SerializeFmuStateFn = unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState, *mut Fmi3Byte, usize) -> Fmi3Status;
pub type Fmi3DeserializeFmuStateFn =
    unsafe extern "C" fn(Fmi3Instance, *const Fmi3Byte, usize, *mut Fmi3FmuState) -> Fmi3Status;
/// `fmi3GetDirectionalDerivative` and `fmi3GetAdjointDerivative`.
pub type Fmi3DerivativeFn = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *const Fmi3ValueReference,
    usize,
    *const Fmi3Float64,
    usize,
    *mut Fmi3Float64,
    usize,
) -> Fmi3Status;
/// `fmi3GetIntervalDecimal`: intervals and qualifiers.
pub type Fmi3GetIntervalDecimalFn =
    unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut Fmi3Float64, *mut c_int) -> Fmi3Status;
/// `fmi3GetIntervalFraction`: counters, resolutions and qualifiers.
pub type Fmi3GetIntervalFractionFn = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *mut Fmi3UInt64,
    *mut Fmi3UInt64,
    *mut c_int,
) -> Fmi3Status;
/// `fmi3GetShiftDecimal`.
pub type Fmi3GetShiftDecimalFn =
    unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut Fmi3Float64) -> Fmi3Status;
/// `fmi3GetShiftFraction`.
pub type Fmi3GetShiftFractionFn = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *mut Fmi3UInt64,
    *mut Fmi3UInt64,
) -> Fmi3Status;
/// `fmi3SetIntervalDecimal` and `fmi3SetShiftDecimal`.
pub type Fmi3SetDecimalFn =
    unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const Fmi3Float64) -> Fmi3Status;
/// `fmi3SetIntervalFraction` and `fmi3SetShiftFraction`.
pub type Fmi3SetFractionFn = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *const Fmi3UInt64,
    *const Fmi3UInt64,
) -> Fmi3Status;
pub type Fmi3UpdateDiscreteStatesFn = unsafe extern "C" fn(
    Fmi3Instance,
    *mut Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Float64,
) -> Fmi3Status;
pub type Fmi3GetOutputDerivativesFn = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *const Fmi3Int32,
    *mut Fmi3Float64,
    usize,
) -> Fmi3Status;
pub type Fmi3DoStepFn = unsafe extern "C" fn(
    Fmi3Instance,
    Fmi3Float64,
    Fmi3Float64,
    Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Float64,
) -> Fmi3Status;

// Model Exchange and Scheduled Execution, which a co-simulation FMU need not have but exports
// anyway (see OTHER_INTERFACE_FUNCTIONS).
pub type Fmi3InstantiateModelExchangeFn = unsafe extern "C" fn(
    Fmi3String,
    Fmi3String,
    Fmi3String,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3InstanceEnvironment,
    Option<Fmi3LogMessageCallback>,
) -> Fmi3Instance;
pub type Fmi3ClockUpdateCallback = unsafe extern "C" fn(Fmi3InstanceEnvironment);
pub type Fmi3PreemptionCallback = unsafe extern "C" fn();
pub type Fmi3InstantiateScheduledExecutionFn = unsafe extern "C" fn(
    Fmi3String,
    Fmi3String,
    Fmi3String,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3InstanceEnvironment,
    Option<Fmi3LogMessageCallback>,
    Option<Fmi3ClockUpdateCallback>,
    Option<Fmi3PreemptionCallback>,
    Option<Fmi3PreemptionCallback>,
) -> Fmi3Instance;
pub type Fmi3CompletedIntegratorStepFn =
    unsafe extern "C" fn(Fmi3Instance, Fmi3Boolean, *mut Fmi3Boolean, *mut Fmi3Boolean) -> Fmi3Status;
pub type Fmi3SetTimeFn = unsafe extern "C" fn(Fmi3Instance, Fmi3Float64) -> Fmi3Status;
pub type Fmi3SetContinuousStatesFn = unsafe extern "C" fn(Fmi3Instance, *const Fmi3Float64, usize) -> Fmi3Status;
/// `fmi3GetContinuousStateDerivatives`, `fmi3GetEventIndicators`, `fmi3GetContinuousStates`,
/// `fmi3GetNominalsOfContinuousStates`.
pub type Fmi3GetArrayFn = unsafe extern "C" fn(Fmi3Instance, *mut Fmi3Float64, usize) -> Fmi3Status;
/// `fmi3GetNumberOfEventIndicators`, `fmi3GetNumberOfContinuousStates`.
pub type Fmi3GetCountFn = unsafe extern "C" fn(Fmi3Instance, *mut usize) -> Fmi3Status;
pub type Fmi3ActivateModelPartitionFn =
    unsafe extern "C" fn(Fmi3Instance, Fmi3ValueReference, Fmi3Float64) -> Fmi3Status;

/// The functions of the other interface types (Model Exchange, Scheduled Execution). The
/// standard does not require them of a co-simulation FMU, so the importer does not; but
/// importers such as fmpy bind every function of `fmi3Functions.h` when they load a library, so
/// the exporter defines them too (instantiation returns NULL, the others `fmi3Error`).
pub const OTHER_INTERFACE_FUNCTIONS: [&str; 13] = [
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateScheduledExecution",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3ActivateModelPartition",
];

/// Every function an FMI 3.0 co-simulation FMU must export: the common functions of
/// `fmi3Functions.h` and those of co-simulation (`fmi3InstantiateModelExchange`,
/// `fmi3InstantiateScheduledExecution` and the Model Exchange and Scheduled Execution functions
/// belong to those interface types). The importer requires exactly these.
pub const CO_SIMULATION_FUNCTIONS: [&str; 62] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateCoSimulation",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
];

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::format;

    #[test]
    fn any_status_value_has_a_readable_name() {
        assert_eq!(format!("{:?}", FMI3_FATAL), "fmi3Fatal");
        assert_eq!(Fmi3Status(5).name(), None);
        assert_eq!(format!("{:?}", Fmi3Status(-1)), "fmi3Status(-1)");
    }

    #[test]
    fn the_function_list_has_no_duplicates() {
        let mut names = CO_SIMULATION_FUNCTIONS.to_vec();
        names.extend(OTHER_INTERFACE_FUNCTIONS);
        names.sort();
        names.dedup();
        assert_eq!(names.len(), CO_SIMULATION_FUNCTIONS.len() + OTHER_INTERFACE_FUNCTIONS.len());
    }
}
