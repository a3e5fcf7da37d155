//! Raw FMI 2.0 C types and function-pointer signatures (fmi2TypesPlatform.h, fmi2FunctionTypes.h).

use std::ffi::{c_char, c_int, c_uint, c_void};

pub type Component = *mut c_void;
pub type ComponentEnvironment = *mut c_void;
pub type FmuState = *mut c_void;
pub type ValueReference = c_uint;
pub type Real = f64;
pub type Integer = c_int;
pub type Boolean = c_int;
pub type Str = *const c_char;
pub type Byte = c_char;

pub const FMI2_TRUE: Boolean = 1;
pub const FMI2_FALSE: Boolean = 0;

/// fmi2Status as an integer: a vendor library may return any value, so it is never transmuted
/// into a Rust enum.
pub type Status = c_int;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;
pub const PENDING: Status = 5;

/// fmi2Type
pub const CO_SIMULATION: c_int = 1;

/// The variadic logger, implemented by the C shim `logger.c`.
pub type Logger = unsafe extern "C" fn(ComponentEnvironment, Str, Status, Str, Str, ...);
pub type AllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
pub type FreeMemory = unsafe extern "C" fn(*mut c_void);
pub type StepFinished = unsafe extern "C" fn(ComponentEnvironment, Status);

/// fmi2CallbackFunctions; the FMU may keep the pointer, so it must outlive the instance.
#[repr(C)]
pub struct CallbackFunctions {
    pub logger: Option<Logger>,
    pub allocate_memory: Option<AllocateMemory>,
    pub free_memory: Option<FreeMemory>,
    pub step_finished: Option<StepFinished>,
    pub component_environment: ComponentEnvironment,
}

pub type GetTypesPlatform = unsafe extern "C" fn() -> Str;
pub type GetVersion = unsafe extern "C" fn() -> Str;
pub type SetDebugLogging = unsafe extern "C" fn(Component, Boolean, usize, *const Str) -> Status;
pub type Instantiate =
    unsafe extern "C" fn(Str, c_int, Str, Str, *const CallbackFunctions, Boolean, Boolean) -> Component;
pub type FreeInstance = unsafe extern "C" fn(Component);
pub type SetupExperiment = unsafe extern "C" fn(Component, Boolean, Real, Real, Boolean, Real) -> Status;
pub type ComponentFn = unsafe extern "C" fn(Component) -> Status;
pub type GetReal = unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Real) -> Status;
pub type GetInteger = unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Integer) -> Status;
pub type GetBoolean = unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Boolean) -> Status;
pub type GetString = unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Str) -> Status;
pub type SetReal = unsafe extern "C" fn(Component, *const ValueReference, usize, *const Real) -> Status;
pub type SetInteger = unsafe extern "C" fn(Component, *const ValueReference, usize, *const Integer) -> Status;
pub type SetBoolean = unsafe extern "C" fn(Component, *const ValueReference, usize, *const Boolean) -> Status;
pub type SetString = unsafe extern "C" fn(Component, *const ValueReference, usize, *const Str) -> Status;
pub type GetFmuState = unsafe extern "C" fn(Component, *mut FmuState) -> Status;
pub type SetFmuState = unsafe extern "C" fn(Component, FmuState) -> Status;
pub type FreeFmuState = unsafe extern "C" fn(Component, *mut FmuState) -> Status;
pub type SerializedFmuStateSize = unsafe extern "C" fn(Component, FmuState, *mut usize) -> Status;
pub type SerializeFmuState = unsafe extern "C" fn(Component, FmuState, *mut Byte, usize) -> Status;
pub type DeSerializeFmuState = unsafe extern "C" fn(Component, *const Byte, usize, *mut FmuState) -> Status;
pub type GetDirectionalDerivative = unsafe extern "C" fn(
    Component,
    *const ValueReference,
    usize,
    *const ValueReference,
    usize,
    *const Real,
    *mut Real,
) -> Status;
pub type SetRealInputDerivatives =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *const Integer, *const Real) -> Status;
pub type GetRealOutputDerivatives =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *const Integer, *mut Real) -> Status;
pub type DoStep = unsafe extern "C" fn(Component, Real, Real, Boolean) -> Status;
pub type GetStatus = unsafe extern "C" fn(Component, c_int, *mut Status) -> Status;
pub type GetRealStatus = unsafe extern "C" fn(Component, c_int, *mut Real) -> Status;
pub type GetIntegerStatus = unsafe extern "C" fn(Component, c_int, *mut Integer) -> Status;
pub type GetBooleanStatus = unsafe extern "C" fn(Component, c_int, *mut Boolean) -> Status;
pub type GetStringStatus = unsafe extern "C" fn(Component, c_int, *mut Str) -> Status;
