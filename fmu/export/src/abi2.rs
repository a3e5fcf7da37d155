//! What only the FMI 2.0 co-simulation C ABI has, over the shared one (`abi`): instantiation
//! with the callback struct, the fmuType and a resource URI; `fmi2EnterInitializationMode` (the
//! experiment is set up before); the input-derivative and status functions.

use std::ffi::c_char;

use crate::abi::{self, Handle, Text, call, check_token, slice, slice_mut};
use crate::ffi::*;
use crate::instance::{Call, Failure, Instance};
use crate::logger::Callback;
use crate::plant::Plant;
use crate::version::Fmi2;

pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// # Safety
/// FMI 2.0 `fmi2Instantiate` contract.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<P: Plant>(
    d: &abi::Described,
    instance_name: Text,
    fmu_type: Fmi2Type,
    guid: Text,
    resource_location: Text,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Handle {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-null and provided by the importer for the lifetime of the instance.
    let callbacks = Callback::Fmi2(unsafe { *functions });
    unsafe {
        abi::instantiate::<Fmi2, P>(d, callbacks, instance_name, logging_on != FMI2_FALSE, |d| {
            if fmu_type != FMI2_CO_SIMULATION {
                return Err(format!(
                    "this FMU supports only co-simulation (fmi2CoSimulation = 1), got fmuType {fmu_type}"
                ));
            }
            check_token::<Fmi2>(d, guid)?;
            Ok(abi::text(resource_location).and_then(|uri| crate::resources::path_from_uri(&uri)))
        })
    }
}

/// # Safety
/// `c` is null or an instance of this plant.
pub unsafe fn enter_initialization_mode<P: Plant>(c: Handle) -> Fmi2Status {
    unsafe {
        call::<Fmi2, P>(c, "fmi2EnterInitializationMode", Call::EnterInitializationMode, |i| i.enter_initialization())
    }
}

/// # Safety
/// `c` is null or an instance of this plant; the arrays hold `n` elements.
pub unsafe fn set_real_input_derivatives<P: Plant>(
    c: Handle,
    vr: *const u32,
    n: usize,
    order: *const Fmi2Integer,
    value: *const f64,
) -> Fmi2Status {
    unsafe {
        call::<Fmi2, P>(c, "fmi2SetRealInputDerivatives", Call::SetInputDerivatives, |inst| {
            inst.set_input_derivatives(slice(vr, n, "vr")?, slice(order, n, "order")?, slice(value, n, "value")?)
        })
    }
}

/// # Safety
/// `c` is null or an instance of this plant.
pub unsafe fn do_step<P: Plant>(c: Handle, t: f64, h: f64, _no_prior: Fmi2Boolean) -> Fmi2Status {
    unsafe { call::<Fmi2, P>(c, "fmi2DoStep", Call::DoStep, |inst| inst.do_step(t, h)) }
}

/// # Safety
/// `c` is null or an instance of this plant.
pub unsafe fn cancel_step<P: Plant>(c: Handle) -> Fmi2Status {
    unsafe { call::<Fmi2, P>(c, "fmi2CancelStep", Call::CancelStep, |_| Ok(())) }
}

/// The status functions: only `fmi2LastSuccessfulTime` and `fmi2Terminated` have values,
/// since steps are never asynchronous; other kinds return `fmi2Discard` as the standard says.
///
/// # Safety
/// `c` is null or an instance of this plant; `value` is NULL or writable.
pub unsafe fn get_status<P: Plant, T>(
    c: Handle,
    name: &str,
    kind: Fmi2StatusKind,
    value: *mut T,
    read: fn(&Instance<P>, Fmi2StatusKind) -> Option<T>,
) -> Fmi2Status {
    unsafe {
        call::<Fmi2, P>(c, name, Call::GetStatus, |inst| {
            let out = slice_mut(value, 1, "value")?;
            match read(inst, kind) {
                Some(v) => {
                    out[0] = v;
                    Ok(())
                }
                None => Err(Failure::discard(format!("status kind {kind} is not available from {name}"))),
            }
        })
    }
}

pub fn real_status<P: Plant>(inst: &Instance<P>, kind: Fmi2StatusKind) -> Option<f64> {
    (kind == FMI2_LAST_SUCCESSFUL_TIME).then(|| inst.time())
}

pub fn boolean_status<P: Plant>(_: &Instance<P>, kind: Fmi2StatusKind) -> Option<Fmi2Boolean> {
    (kind == FMI2_TERMINATED).then_some(FMI2_FALSE)
}

pub fn no_status<P: Plant, T>(_: &Instance<P>, _: Fmi2StatusKind) -> Option<T> {
    None
}
