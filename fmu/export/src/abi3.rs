//! The FMI 3.0 co-simulation C ABI, generic over the plant: the same instance, state machine,
//! panic guard and logging as FMI 2.0 (`abi`), with the 3.0 names and signatures. Functions of
//! capabilities the description does not advertise (event mode, clocks, configuration mode,
//! intermediate update, derivatives, variable dependencies) exist, as the standard requires,
//! and return `fmi3Error` with a log message.

use std::ffi::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind};

use fmi3_types::*;

use crate::abi::{self, COMPONENT_MAGIC, Component, Described, call, slice, slice_mut, text};
use crate::ffi::Fmi2Status;
use crate::instance::{Call, Failure, Instance, Outcome};
use crate::layout3::Layout3;
use crate::logger::{Callback, Logger};
use crate::plant::Plant;
use crate::variable::VarType;

/// FMI 2.0 and 3.0 number their statuses alike (OK 0 … Fatal 4).
#[inline]
pub fn status(s: Fmi2Status) -> Fmi3Status {
    Fmi3Status(s.0)
}

pub fn version() -> *const c_char {
    c"3.0".as_ptr()
}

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
    instance_name: Fmi3String,
    token: Fmi3String,
    resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    _early_return_allowed: Fmi3Boolean,
    _required_intermediate: *const Fmi3ValueReference,
    n_required_intermediate: usize,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
    _intermediate_update: Option<Fmi3IntermediateUpdateCallback>,
) -> Fmi3Instance {
    let r = catch_unwind(AssertUnwindSafe(|| {
        let callback = Callback::Fmi3 { log_message, environment };
        let name = unsafe { text(instance_name) }.unwrap_or_default();
        let logger = Logger::new(callback, &name, P::INFO.log_categories, logging_on != FMI3_FALSE);
        let fail = |msg: String| {
            Logger::new(callback, &name, P::INFO.log_categories, true)
                .error(&format!("fmi3InstantiateCoSimulation: {msg}"));
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return fail("instanceName must be a non-empty string".into());
        }
        let d = match d {
            Ok(d) => d,
            Err(e) => return fail(format!("the plant's variable declaration is invalid: {e}")),
        };
        match unsafe { text(token) } {
            Some(g) if g == d.guid => {}
            Some(g) => {
                return fail(format!(
                    "instantiationToken mismatch: the importer passed {g}, this binary is {}",
                    d.guid
                ));
            }
            None => return fail("instantiationToken is NULL".into()),
        }
        if event_mode_used != FMI3_FALSE {
            return fail("eventModeUsed is true, but this FMU has no event mode (hasEventMode=\"false\")".into());
        }
        if n_required_intermediate > 0 {
            return fail(format!(
                "{n_required_intermediate} required intermediate variables were requested, but this FMU provides no \
                 intermediate update (providesIntermediateUpdate=\"false\")"
            ));
        }
        // FMI 3.0 passes a native path (with a trailing separator), not a URI
        let resources = unsafe { text(resource_path) }.filter(|p| !p.is_empty()).map(std::path::PathBuf::from);
        let mut instance = Instance::<P>::new(logger);
        instance.fmi3 = true;
        if let Err(e) = instance.load_resources(resources.as_deref()) {
            return fail(format!("loading resources: {e}"));
        }
        Box::into_raw(Box::new(Component::<P> { magic: COMPONENT_MAGIC, instance })) as Fmi3Instance
    }));
    r.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution`: NULL, logged.
///
/// # Safety
/// The strings are NULL or NUL-terminated; `log_message` is NULL or a valid callback.
pub unsafe fn refuse_instantiation<P: Plant>(
    function: &str,
    instance_name: Fmi3String,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
) -> Fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let name = unsafe { text(instance_name) }.unwrap_or_default();
        Logger::new(Callback::Fmi3 { log_message, environment }, &name, P::INFO.log_categories, true)
            .error(&format!("{function}: this FMU supports only Co-Simulation (fmi3InstantiateCoSimulation)"));
    }));
    std::ptr::null_mut()
}

/// # Safety
/// `c` is null or an instance of this plant.
pub unsafe fn set_debug_logging<P: Plant>(
    c: Fmi3Instance,
    on: Fmi3Boolean,
    n: usize,
    categories: *const Fmi3String,
) -> Fmi3Status {
    status(unsafe { abi::set_debug_logging::<P>("fmi3SetDebugLogging", c, (on != FMI3_FALSE) as i32, n, categories) })
}

/// `fmi3EnterInitializationMode`: FMI 2.0's `fmi2SetupExperiment` and
/// `fmi2EnterInitializationMode` in one call.
///
/// # Safety
/// `c` is null or an instance of this plant.
pub unsafe fn enter_initialization_mode<P: Plant>(
    c: Fmi3Instance,
    _tol_defined: Fmi3Boolean,
    _tol: f64,
    start: f64,
    stop_defined: Fmi3Boolean,
    stop: f64,
) -> Fmi3Status {
    status(unsafe {
        call::<P>(c, "fmi3EnterInitializationMode", Call::EnterInitializationMode, |inst| {
            inst.setup_experiment(start, (stop_defined != FMI3_FALSE).then_some(stop))?;
            inst.enter_initialization()
        })
    })
}

/// Scalar variables only: `nValues` must equal `nValueReferences`.
fn scalar(name: &str, nvr: usize, nvalues: usize) -> Outcome {
    if nvr == nvalues {
        Ok(())
    } else {
        Err(Failure::error_fmt(format_args!(
            "{name}: nValues = {nvalues} differs from nValueReferences = {nvr} (this model has no arrays)"
        )))
    }
}

/// # Safety
/// `c` is null or an instance of this plant; the arrays hold `nvr`/`nvalues` elements.
pub unsafe fn get_float64<P: Plant>(
    d: &Described,
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut f64,
    nvalues: usize,
) -> Fmi3Status {
    status(unsafe {
        call::<P>(c, "fmi3GetFloat64", Call::Get, |inst| {
            scalar("fmi3GetFloat64", nvr, nvalues)?;
            let layout = layout(d)?;
            let vrs = slice(vr, nvr, "valueReferences")?;
            let out = slice_mut(values, nvr, "values")?;
            inst.get_extended(VarType::Real, vrs, |vr| layout.extra(vr), |i, v| out[i] = v)
        })
    })
}

/// # Safety
/// As for [`get_float64`].
pub unsafe fn set_float64<P: Plant>(
    d: &Described,
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const f64,
    nvalues: usize,
) -> Fmi3Status {
    status(unsafe {
        call::<P>(c, "fmi3SetFloat64", Call::Set, |inst| {
            scalar("fmi3SetFloat64", nvr, nvalues)?;
            let layout = layout(d)?;
            let vrs = slice(vr, nvr, "valueReferences")?;
            let values = slice(values, nvr, "values")?;
            inst.set_extended(VarType::Real, vrs, |vr| layout.extra(vr), |i| values[i])
        })
    })
}

/// Int32 and Boolean: the plant's Integer and Boolean variables.
///
/// # Safety
/// As for [`get_float64`].
#[inline(always)]
pub unsafe fn get<P: Plant, T>(
    c: Fmi3Instance,
    name: &str,
    ty: VarType,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut T,
    nvalues: usize,
    conv: impl Fn(f64) -> T,
) -> Fmi3Status {
    status(unsafe {
        call::<P>(c, name, Call::Get, |inst| {
            scalar(name, nvr, nvalues)?;
            let vrs = slice(vr, nvr, "valueReferences")?;
            let out = slice_mut(values, nvr, "values")?;
            inst.get(ty, vrs, |i, v| out[i] = conv(v))
        })
    })
}

/// # Safety
/// As for [`get_float64`].
#[inline(always)]
pub unsafe fn set<P: Plant, T: Copy>(
    c: Fmi3Instance,
    name: &str,
    ty: VarType,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const T,
    nvalues: usize,
    conv: impl Fn(T) -> f64,
) -> Fmi3Status {
    status(unsafe {
        call::<P>(c, name, Call::Set, |inst| {
            scalar(name, nvr, nvalues)?;
            let vrs = slice(vr, nvr, "valueReferences")?;
            let values = slice(values, nvr, "values")?;
            inst.set(ty, vrs, |i| conv(values[i]))
        })
    })
}

/// A get or set of a type the plant declares no variables of: legal only for no value references.
///
/// # Safety
/// `c` is null or an instance of this plant; `vr` holds `nvr` elements.
pub unsafe fn no_variables<P: Plant>(
    c: Fmi3Instance,
    name: &str,
    kind: Call,
    type_name: &str,
    vr: *const Fmi3ValueReference,
    nvr: usize,
) -> Fmi3Status {
    status(unsafe {
        call::<P>(c, name, kind, |_| match slice(vr, nvr, "valueReferences")?.first() {
            None => Ok(()),
            Some(vr) => Err(Failure::error(format!(
                "unknown {type_name} value reference {vr} (this model has no {type_name} variables)"
            ))),
        })
    })
}

/// A function of a capability this FMU does not declare: `fmi3Error`, saying which.
///
/// # Safety
/// `c` is null or an instance of this plant.
pub unsafe fn unsupported<P: Plant>(c: Fmi3Instance, name: &str, why: &str) -> Fmi3Status {
    status(unsafe { call::<P>(c, name, Call::Unsupported, |_| Err(Failure::error(why.to_owned()))) })
}

/// # Safety
/// `c` is null or an instance of this plant; the four output pointers are writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<P: Plant>(
    c: Fmi3Instance,
    t: f64,
    h: f64,
    _no_prior: Fmi3Boolean,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut f64,
) -> Fmi3Status {
    status(unsafe {
        call::<P>(c, "fmi3DoStep", Call::DoStep, |inst| {
            let flags = [event_handling_needed, terminate_simulation, early_return];
            if flags.iter().any(|p| p.is_null()) || last_successful_time.is_null() {
                return Err(Failure::error(
                    "an output argument (eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime) is NULL",
                ));
            }
            let result = inst.do_step(t, h);
            for p in flags {
                *p = FMI3_FALSE;
            }
            *last_successful_time = inst.time();
            result
        })
    })
}
