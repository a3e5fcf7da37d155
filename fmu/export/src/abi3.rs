//! What only the FMI 3.0 co-simulation C ABI has, over the shared one (`abi`): instantiation
//! with the log callback and its capability flags, the refused other interface types, Float64
//! access to the time and the input slopes (`layout3`), and `fmi3DoStep`'s output flags.
//! Functions of capabilities the description does not advertise (event mode, clocks,
//! configuration mode, intermediate update, derivatives, variable dependencies) exist, as the
//! standard requires, and return `fmi3Error` with a log message ([`unsupported`]).

use std::panic::{AssertUnwindSafe, catch_unwind};

use fmi3_types::*;

use crate::abi::{self, Described, Handle, Text, call, check_token, scalar, slice, slice_mut, text};
use crate::instance::{Call, Failure, Outcome};
use crate::layout3::Layout3;
use crate::logger::{Callback, Logger};
use crate::plant::Plant;
use crate::variable::VarType;
use crate::version::Fmi3;

fn layout(d: &Described) -> Outcome<&Layout3> {
    match d {
        Ok(d) => d.layout3.as_ref().ok_or_else(|| Failure::error("not an FMI 3.0 description")),
        Err(e) => Err(Failure::error(e.clone())),
    }
}

/// # Safety
/// FMI 3.0 `fmi3InstantiateCoSimulation` contract.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<P: Plant>(
    d: &Described,
    instance_name: Text,
    token: Text,
    resource_path: Text,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    _early_return_allowed: Fmi3Boolean,
    _required_intermediate: *const Fmi3ValueReference,
    n_required_intermediate: usize,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
    _intermediate_update: Option<Fmi3IntermediateUpdateCallback>,
) -> Handle {
    let callback = Callback::Fmi3 { log_message, environment };
    unsafe {
        abi::instantiate::<Fmi3, P>(d, callback, instance_name, logging_on != FMI3_FALSE, |d| {
            check_token::<Fmi3>(d, token)?;
            if event_mode_used != FMI3_FALSE {
                return Err("eventModeUsed is true, but this FMU has no event mode (hasEventMode=\"false\")".into());
            }
            if n_required_intermediate > 0 {
                return Err(format!(
                    "{n_required_intermediate} required intermediate variables were requested, but this FMU provides \
                     no intermediate update (providesIntermediateUpdate=\"false\")"
                ));
            }
            // FMI 3.0 passes a native path (with a trailing separator), not a URI
            Ok(text(resource_path).filter(|p| !p.is_empty()).map(std::path::PathBuf::from))
        })
    }
}

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution`: NULL, logged.
///
/// # Safety
/// The strings are NULL or NUL-terminated; `log_message` is NULL or a valid callback.
pub unsafe fn refuse_instantiation<P: Plant>(
    function: &str,
    instance_name: Text,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
) -> Handle {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let name = unsafe { text(instance_name) }.unwrap_or_default();
        Logger::new(Callback::Fmi3 { log_message, environment }, &name, P::INFO.log_categories, true)
            .error(&format!("{function}: this FMU supports only Co-Simulation (fmi3InstantiateCoSimulation)"));
    }));
    std::ptr::null_mut()
}

/// The plant's Real variables and the time and input slopes the 3.0 description adds.
///
/// # Safety
/// `c` is null or an instance of this plant; the arrays hold `nvr`/`nvalues` elements.
pub unsafe fn get_float64<P: Plant>(
    d: &Described,
    c: Handle,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut f64,
    nvalues: usize,
) -> Fmi3Status {
    unsafe {
        call::<Fmi3, P>(c, "fmi3GetFloat64", Call::Get, |inst| {
            scalar("fmi3GetFloat64", nvr, nvalues)?;
            let layout = layout(d)?;
            let vrs = slice(vr, nvr, "valueReferences")?;
            let out = slice_mut(values, nvr, "values")?;
            inst.get_extended(VarType::Real, vrs, |vr| layout.extra(vr), |i, v| out[i] = v)
        })
    }
}

/// # Safety
/// As for [`get_float64`].
pub unsafe fn set_float64<P: Plant>(
    d: &Described,
    c: Handle,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const f64,
    nvalues: usize,
) -> Fmi3Status {
    unsafe {
        call::<Fmi3, P>(c, "fmi3SetFloat64", Call::Set, |inst| {
            scalar("fmi3SetFloat64", nvr, nvalues)?;
            let layout = layout(d)?;
            let vrs = slice(vr, nvr, "valueReferences")?;
            let values = slice(values, nvr, "values")?;
            inst.set_extended(VarType::Real, vrs, |vr| layout.extra(vr), |i| values[i])
        })
    }
}

/// A function of a capability this FMU does not declare: `fmi3Error` in any state but the fatal
/// one, saying which.
///
/// # Safety
/// `c` is null or an instance of this plant.
pub unsafe fn unsupported<P: Plant>(c: Handle, name: &str, why: &str) -> Fmi3Status {
    unsafe { abi::unsupported::<Fmi3, P>(c, name, Call::Unsupported, why) }
}

/// # Safety
/// `c` is null or an instance of this plant; the four output pointers are writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<P: Plant>(
    c: Handle,
    t: f64,
    h: f64,
    _no_prior: Fmi3Boolean,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut f64,
) -> Fmi3Status {
    unsafe {
        call::<Fmi3, P>(c, "fmi3DoStep", Call::DoStep, |inst| {
            let flags = [event_handling_needed, terminate_simulation, early_return];
            if flags.iter().any(|p| p.is_null()) || last_successful_time.is_null() {
                return Err(Failure::error(
                    "an output argument (eventHandlingNeeded, terminateSimulation, earlyReturn or \
                     lastSuccessfulTime) is NULL",
                ));
            }
            let result = inst.do_step(t, h);
            for p in flags {
                *p = FMI3_FALSE;
            }
            *last_successful_time = inst.time();
            result
        })
    }
}
