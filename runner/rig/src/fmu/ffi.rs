//! The FMI 2.0 C types under the importer's short names. They are declared once, in the
//! `fmi2-types` crate that the exporter uses too; see there why not the `fmi` crate's bindings.
//! [`Status`] is an integer wrapper, never a Rust enum: a vendor library may return any value.

pub use fmi2_types::{
    FMI2_CO_SIMULATION as CO_SIMULATION, FMI2_DISCARD as DISCARD, FMI2_ERROR as ERROR, FMI2_FALSE, FMI2_OK as OK,
    FMI2_TRUE, FMI2_WARNING as WARNING, Fmi2Boolean as Boolean, Fmi2CallbackFunctions as CallbackFunctions,
    Fmi2Component as Component, Fmi2ComponentEnvironment as ComponentEnvironment, Fmi2ComponentFn as ComponentFn,
    Fmi2DeSerializeFmuStateFn as DeSerializeFmuState, Fmi2DoStepFn as DoStep, Fmi2FreeFmuStateFn as FreeFmuState,
    Fmi2FreeInstanceFn as FreeInstance, Fmi2GetBooleanFn as GetBoolean, Fmi2GetBooleanStatusFn as GetBooleanStatus,
    Fmi2GetDirectionalDerivativeFn as GetDirectionalDerivative, Fmi2GetFmuStateFn as GetFmuState,
    Fmi2GetIntegerFn as GetInteger, Fmi2GetIntegerStatusFn as GetIntegerStatus, Fmi2GetRealFn as GetReal,
    Fmi2GetRealOutputDerivativesFn as GetRealOutputDerivatives, Fmi2GetRealStatusFn as GetRealStatus,
    Fmi2GetStatusFn as GetStatus, Fmi2GetStringFn as GetString, Fmi2GetStringStatusFn as GetStringStatus,
    Fmi2GetTypesPlatformFn as GetTypesPlatform, Fmi2GetVersionFn as GetVersion, Fmi2InstantiateFn as Instantiate,
    Fmi2SerializeFmuStateFn as SerializeFmuState, Fmi2SerializedFmuStateSizeFn as SerializedFmuStateSize,
    Fmi2SetBooleanFn as SetBoolean, Fmi2SetDebugLoggingFn as SetDebugLogging, Fmi2SetFmuStateFn as SetFmuState,
    Fmi2SetIntegerFn as SetInteger, Fmi2SetRealFn as SetReal, Fmi2SetRealInputDerivativesFn as SetRealInputDerivatives,
    Fmi2SetStringFn as SetString, Fmi2SetupExperimentFn as SetupExperiment, Fmi2Status as Status, Fmi2String as Str,
};
