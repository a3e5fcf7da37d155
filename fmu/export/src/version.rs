//! What differs between FMI 2.0 and FMI 3.0 where the two standards otherwise agree: the
//! status, boolean and byte types, the version string, and the names the messages use. The
//! shared C ABI (`abi`) is generic over [`Fmi`]; `abi::fmi2` and `abi3` hold what only one
//! version has.

use std::ffi::CStr;

use fmi2_types::{FMI2_FALSE, Fmi2Boolean, Fmi2Byte, Fmi2Status};
use fmi3_types::{FMI3_FALSE, Fmi3Boolean, Fmi3Byte, Fmi3Status};

use crate::description::Description;
use crate::plant::Plant;

/// The statuses this FMU returns, numbered alike in FMI 2.0 and 3.0 (OK 0, Discard 2, Error 3,
/// Fatal 4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Ok = 0,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// One FMI version's side of the shared C ABI.
pub trait Fmi: 'static {
    /// `fmi2Status` or `fmi3Status`.
    type Status: Copy;
    /// `fmi2Boolean` (an int) or `fmi3Boolean` (a byte).
    type Boolean: Copy;
    /// The element of a serialized FMU state: `fmi2Byte` (a char) or `fmi3Byte`.
    type Byte;
    /// What `fmi2GetVersion` or `fmi3GetVersion` returns.
    const VERSION: &'static CStr;
    /// FMI 3.0 names the state after initialization Step Mode, FMI 2.0 StepComplete.
    const STEP_MODE: bool;
    /// `fmi3EnterInitializationMode` takes the experiment that FMI 2.0 sets up before, in
    /// `fmi2SetupExperiment` (the same arguments).
    const EXPERIMENT_ENTERS_INITIALIZATION: bool;
    /// The function that instantiates a co-simulation instance.
    const INSTANTIATE: &'static str;
    /// The identity the importer passes, as the mismatch message names it (`GUID mismatch`)…
    const TOKEN: &'static str;
    /// … and as the argument is named (`fmuGUID is NULL`).
    const TOKEN_ARGUMENT: &'static str;
    /// The names of the value-reference and value arrays of the get and set functions.
    const VALUE_REFERENCES: &'static str;
    const VALUES: &'static str;

    fn status(s: Status) -> Self::Status;
    fn is_true(b: Self::Boolean) -> bool;
    /// The model description of this version for plant `P`.
    fn describe<P: Plant>() -> Result<Description, String>;
}

/// FMI 2.0 (`export_fmu!`).
pub enum Fmi2 {}

/// FMI 3.0 (`export_fmi3!`).
pub enum Fmi3 {}

impl Fmi for Fmi2 {
    type Status = Fmi2Status;
    type Boolean = Fmi2Boolean;
    type Byte = Fmi2Byte;
    const VERSION: &'static CStr = c"2.0";
    const STEP_MODE: bool = false;
    const EXPERIMENT_ENTERS_INITIALIZATION: bool = false;
    const INSTANTIATE: &'static str = "fmi2Instantiate";
    const TOKEN: &'static str = "GUID";
    const TOKEN_ARGUMENT: &'static str = "fmuGUID";
    const VALUE_REFERENCES: &'static str = "vr";
    const VALUES: &'static str = "value";

    #[inline(always)]
    fn status(s: Status) -> Fmi2Status {
        Fmi2Status(s as i32)
    }
    #[inline(always)]
    fn is_true(b: Fmi2Boolean) -> bool {
        b != FMI2_FALSE
    }
    fn describe<P: Plant>() -> Result<Description, String> {
        Description::of::<P>()
    }
}

impl Fmi for Fmi3 {
    type Status = Fmi3Status;
    type Boolean = Fmi3Boolean;
    type Byte = Fmi3Byte;
    const VERSION: &'static CStr = c"3.0";
    const STEP_MODE: bool = true;
    const EXPERIMENT_ENTERS_INITIALIZATION: bool = true;
    const INSTANTIATE: &'static str = "fmi3InstantiateCoSimulation";
    const TOKEN: &'static str = "instantiationToken";
    const TOKEN_ARGUMENT: &'static str = "instantiationToken";
    const VALUE_REFERENCES: &'static str = "valueReferences";
    const VALUES: &'static str = "values";

    #[inline(always)]
    fn status(s: Status) -> Fmi3Status {
        Fmi3Status(s as i32)
    }
    #[inline(always)]
    fn is_true(b: Fmi3Boolean) -> bool {
        b != FMI3_FALSE
    }
    fn describe<P: Plant>() -> Result<Description, String> {
        Description::of_fmi3::<P>()
    }
}
