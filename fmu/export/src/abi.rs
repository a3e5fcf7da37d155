//! The FMI 2.0 C ABI, generic over the plant, and the parts FMI 3.0 shares (`abi3`): with
//! `abi3`, the only modules with raw pointers.
//!
//! Every entry point checks its pointers and lengths, runs its body under `catch_unwind`
//! (a panic becomes `fmi2Fatal` and never unwinds into the importer), checks the call against
//! the state machine, and logs failures through the importer's callback.

use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::description::Description;
use crate::ffi::*;
use crate::instance::{Call, Failure, Instance, Outcome, Phase, Snapshot};
use crate::logger::{Category, Logger};
use crate::plant::Plant;
use crate::variable::VarType;

pub(crate) const COMPONENT_MAGIC: u64 = 0x5249_4746_4d55_3230; // "RIGFMU20"
const STATE_MAGIC: u64 = 0x5249_4746_5354_3230;

#[repr(C)]
pub(crate) struct Component<P: Plant> {
    pub(crate) magic: u64,
    pub(crate) instance: Instance<P>,
}

#[repr(C)]
struct StateBox {
    magic: u64,
    snapshot: Snapshot,
}

/// The description, or the reason the declaration is invalid.
pub type Described = Result<Description, String>;

pub(crate) fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// # Safety
/// `c` must be null or a pointer returned by [`instantiate`] for the same plant and not yet freed.
pub(crate) unsafe fn component<'a, P: Plant>(c: Fmi2Component) -> Option<&'a mut Component<P>> {
    if c.is_null() {
        return None;
    }
    // SAFETY: per the contract above; the magic number catches some misuse (a pointer from another FMU).
    let comp = unsafe { &mut *(c as *mut Component<P>) };
    (comp.magic == COMPONENT_MAGIC).then_some(comp)
}

/// Runs one FMI call on an instance: state-machine check, panic guard, logging, error state.
/// The success path is inlined into each entry point; failures are handled out of line.
///
/// # Safety
/// As for [`component`]; `body` must only dereference pointers that the caller has checked.
#[inline(always)]
pub(crate) unsafe fn call<P: Plant>(
    c: Fmi2Component,
    name: &str,
    kind: Call,
    body: impl FnOnce(&mut Instance<P>) -> Outcome,
) -> Fmi2Status {
    let Some(comp) = (unsafe { component::<P>(c) }) else { return FMI2_ERROR };
    let inst = &mut comp.instance;
    let result = catch_unwind(AssertUnwindSafe(|| {
        if inst.logger.calls_enabled() {
            log_call(inst, name);
        }
        inst.check(kind, name)?;
        body(inst)
    }));
    match result {
        Ok(Ok(())) => FMI2_OK,
        failed => fail(inst, name, failed),
    }
}

#[cold]
#[inline(never)]
fn log_call<P: Plant>(inst: &Instance<P>, name: &str) {
    inst.logger.log(FMI2_OK, Category::CALLS, name);
}

/// A failed or panicking call: logs it, moves the instance to the error or fatal state and
/// returns the status.
#[cold]
#[inline(never)]
fn fail<P: Plant>(inst: &mut Instance<P>, name: &str, result: std::thread::Result<Outcome>) -> Fmi2Status {
    let status = match result {
        Ok(Ok(())) => return FMI2_OK,
        Ok(Err(f)) => {
            let _ = catch_unwind(AssertUnwindSafe(|| inst.logger.error(&format!("{name}: {}", f.message()))));
            f.status()
        }
        Err(p) => {
            let msg = format!("{name}: internal error (panic: {})", panic_text(p.as_ref()));
            let _ = catch_unwind(AssertUnwindSafe(|| inst.logger.log(FMI2_FATAL, Category::STATUS_ERROR, &msg)));
            FMI2_FATAL
        }
    };
    match status {
        FMI2_ERROR if inst.phase != Phase::Fatal => inst.phase = Phase::Error,
        FMI2_FATAL => inst.phase = Phase::Fatal,
        _ => {}
    }
    status
}

/// A slice from a C array; null is accepted only for length zero.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize, what: &'static str) -> Outcome<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(bad_array(what, n, p.is_null()));
    }
    // SAFETY: the importer promises `n` readable elements at `p` (FMI 2.0 calling convention).
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// An array argument that cannot be read: built out of line from plain values, so the callers'
/// fast paths keep their arguments in registers.
#[cold]
#[inline(never)]
fn bad_array(what: &'static str, n: usize, null: bool) -> Failure {
    if null {
        Failure::error_fmt(format_args!("{what} is NULL but its length is {n}"))
    } else {
        Failure::error_fmt(format_args!("{what}: length {n} is impossible"))
    }
}

pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &'static str) -> Outcome<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(bad_array(what, n, p.is_null()));
    }
    // SAFETY: the importer promises `n` writable elements at `p`.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

pub(crate) unsafe fn text(p: Fmi2String) -> Option<String> {
    // SAFETY: a non-null fmi2String is a NUL-terminated C string.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}

pub fn model_description(d: &Described) -> *const c_char {
    match d {
        Ok(d) => d.xml_c.as_ptr(),
        Err(_) => std::ptr::null(),
    }
}

/// # Safety
/// FMI 2.0 `fmi2Instantiate` contract.
pub unsafe fn instantiate<P: Plant>(
    d: &Described,
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    guid: Fmi2String,
    resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let r = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null and provided by the importer for the lifetime of the instance.
        let callbacks = unsafe { *functions };
        let name = unsafe { text(instance_name) }.unwrap_or_default();
        let logger = Logger::new(callbacks, &name, P::INFO.log_categories, logging_on != FMI2_FALSE);
        let fail = |msg: String| {
            Logger::new(callbacks, &name, P::INFO.log_categories, true).error(&format!("fmi2Instantiate: {msg}"));
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return fail("instanceName must be a non-empty string".into());
        }
        let d = match d {
            Ok(d) => d,
            Err(e) => return fail(format!("the plant's variable declaration is invalid: {e}")),
        };
        if fmu_type != FMI2_CO_SIMULATION {
            return fail(format!(
                "this FMU supports only co-simulation (fmi2CoSimulation = 1), got fmuType {fmu_type}"
            ));
        }
        match unsafe { text(guid) } {
            Some(g) if g == d.guid => {}
            Some(g) => return fail(format!("GUID mismatch: the importer passed {g}, this binary is {}", d.guid)),
            None => return fail("fmuGUID is NULL".into()),
        }
        let resources = unsafe { text(resource_location) }.and_then(|uri| crate::resources::path_from_uri(&uri));
        let mut instance = Instance::<P>::new(logger);
        if let Err(e) = instance.load_resources(resources.as_deref()) {
            return fail(format!("loading resources: {e}"));
        }
        let comp = Box::new(Component::<P> { magic: COMPONENT_MAGIC, instance });
        Box::into_raw(comp) as Fmi2Component
    }));
    r.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` is null or an instance of this plant that is not used again.
pub unsafe fn free_instance<P: Plant>(c: Fmi2Component) {
    if unsafe { component::<P>(c) }.is_none() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: checked above; ownership returns from the importer.
        let mut comp = unsafe { Box::from_raw(c as *mut Component<P>) };
        comp.magic = 0;
        drop(comp);
    }));
}

pub unsafe fn set_debug_logging<P: Plant>(
    name: &str,
    c: Fmi2Component,
    on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    unsafe {
        call::<P>(c, name, Call::SetDebugLogging, |inst| {
            let cats = slice(categories, n, "categories")?;
            let names = cats
                .iter()
                .map(|&p| text(p).ok_or_else(|| Failure::error("a category name is NULL")))
                .collect::<Outcome<Vec<_>>>()?;
            inst.logger.set(on != FMI2_FALSE, &names).map_err(Failure::error)
        })
    }
}

pub unsafe fn setup_experiment<P: Plant>(
    c: Fmi2Component,
    _tol_defined: Fmi2Boolean,
    _tol: f64,
    start: f64,
    stop_defined: Fmi2Boolean,
    stop: f64,
) -> Fmi2Status {
    unsafe {
        call::<P>(c, "fmi2SetupExperiment", Call::SetupExperiment, |inst| {
            inst.setup_experiment(start, (stop_defined != FMI2_FALSE).then_some(stop))
        })
    }
}

pub unsafe fn enter_initialization_mode<P: Plant>(c: Fmi2Component) -> Fmi2Status {
    unsafe { call::<P>(c, "fmi2EnterInitializationMode", Call::EnterInitializationMode, |i| i.enter_initialization()) }
}

pub unsafe fn exit_initialization_mode<P: Plant>(name: &str, c: Fmi2Component) -> Fmi2Status {
    unsafe { call::<P>(c, name, Call::ExitInitializationMode, |i| i.exit_initialization()) }
}

pub unsafe fn terminate<P: Plant>(name: &str, c: Fmi2Component) -> Fmi2Status {
    unsafe { call::<P>(c, name, Call::Terminate, |i| i.terminate()) }
}

pub unsafe fn reset<P: Plant>(name: &str, c: Fmi2Component) -> Fmi2Status {
    unsafe {
        call::<P>(c, name, Call::Reset, |i| {
            i.reset();
            Ok(())
        })
    }
}

#[inline(always)]
unsafe fn get<P: Plant, T>(
    c: Fmi2Component,
    name: &str,
    ty: VarType,
    vr: *const u32,
    n: usize,
    out: *mut T,
    conv: impl Fn(f64) -> T,
) -> Fmi2Status {
    unsafe {
        call::<P>(c, name, Call::Get, |inst| {
            let vrs = slice(vr, n, "vr")?;
            let out = slice_mut(out, n, "value")?;
            inst.get(ty, vrs, |i, v| out[i] = conv(v))
        })
    }
}

#[inline(always)]
unsafe fn set<P: Plant, T: Copy>(
    c: Fmi2Component,
    name: &str,
    ty: VarType,
    vr: *const u32,
    n: usize,
    values: *const T,
    conv: impl Fn(T) -> f64,
) -> Fmi2Status {
    unsafe {
        call::<P>(c, name, Call::Set, |inst| {
            let vrs = slice(vr, n, "vr")?;
            let values = slice(values, n, "value")?;
            inst.set(ty, vrs, |i| conv(values[i]))
        })
    }
}

pub unsafe fn get_real<P: Plant>(c: Fmi2Component, vr: *const u32, n: usize, v: *mut f64) -> Fmi2Status {
    unsafe { get::<P, f64>(c, "fmi2GetReal", VarType::Real, vr, n, v, |x| x) }
}
pub unsafe fn get_integer<P: Plant>(c: Fmi2Component, vr: *const u32, n: usize, v: *mut Fmi2Integer) -> Fmi2Status {
    unsafe { get::<P, Fmi2Integer>(c, "fmi2GetInteger", VarType::Integer, vr, n, v, |x| x as Fmi2Integer) }
}
pub unsafe fn get_boolean<P: Plant>(c: Fmi2Component, vr: *const u32, n: usize, v: *mut Fmi2Boolean) -> Fmi2Status {
    unsafe { get::<P, Fmi2Boolean>(c, "fmi2GetBoolean", VarType::Boolean, vr, n, v, |x| (x != 0.0) as Fmi2Boolean) }
}
pub unsafe fn set_real<P: Plant>(c: Fmi2Component, vr: *const u32, n: usize, v: *const f64) -> Fmi2Status {
    unsafe { set::<P, f64>(c, "fmi2SetReal", VarType::Real, vr, n, v, |x| x) }
}
pub unsafe fn set_integer<P: Plant>(c: Fmi2Component, vr: *const u32, n: usize, v: *const Fmi2Integer) -> Fmi2Status {
    unsafe { set::<P, Fmi2Integer>(c, "fmi2SetInteger", VarType::Integer, vr, n, v, |x| x as f64) }
}
pub unsafe fn set_boolean<P: Plant>(c: Fmi2Component, vr: *const u32, n: usize, v: *const Fmi2Boolean) -> Fmi2Status {
    unsafe {
        set::<P, Fmi2Boolean>(c, "fmi2SetBoolean", VarType::Boolean, vr, n, v, |x| (x != FMI2_FALSE) as i32 as f64)
    }
}

/// Plants declare no String variables, so every value reference is unknown.
pub unsafe fn get_string<P: Plant>(c: Fmi2Component, vr: *const u32, n: usize, _v: *mut Fmi2String) -> Fmi2Status {
    unsafe { call::<P>(c, "fmi2GetString", Call::Get, |_| no_strings(vr, n)) }
}
pub unsafe fn set_string<P: Plant>(c: Fmi2Component, vr: *const u32, n: usize, _v: *const Fmi2String) -> Fmi2Status {
    unsafe { call::<P>(c, "fmi2SetString", Call::Set, |_| no_strings(vr, n)) }
}
unsafe fn no_strings(vr: *const u32, n: usize) -> Outcome {
    match unsafe { slice(vr, n, "vr") }?.first() {
        None => Ok(()),
        Some(vr) => {
            Err(Failure::error(format!("unknown String value reference {vr} (this model has no String variables)")))
        }
    }
}

unsafe fn state_box<'a>(s: Fmi2FmuState) -> Outcome<&'a mut StateBox> {
    if s.is_null() {
        return Err(Failure::error("FMUstate is NULL"));
    }
    // SAFETY: a non-null FMUstate was created by get_fmu_state or de_serialize_fmu_state.
    let b = unsafe { &mut *(s as *mut StateBox) };
    if b.magic != STATE_MAGIC {
        return Err(Failure::error("FMUstate was not created by this FMU"));
    }
    Ok(b)
}

pub unsafe fn get_fmu_state<P: Plant>(name: &str, c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    unsafe {
        call::<P>(c, name, Call::FmuState, |inst| {
            if state.is_null() {
                return Err(Failure::error("FMUstate pointer is NULL"));
            }
            let snapshot = inst.snapshot();
            if (*state).is_null() {
                *state = Box::into_raw(Box::new(StateBox { magic: STATE_MAGIC, snapshot })) as Fmi2FmuState;
            } else {
                state_box(*state)?.snapshot = snapshot;
            }
            Ok(())
        })
    }
}

pub unsafe fn set_fmu_state<P: Plant>(name: &str, c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    unsafe { call::<P>(c, name, Call::FmuState, |inst| inst.restore(&state_box(state)?.snapshot)) }
}

pub unsafe fn free_fmu_state<P: Plant>(name: &str, c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    unsafe {
        call::<P>(c, name, Call::FmuState, |_| {
            if state.is_null() || (*state).is_null() {
                return Ok(());
            }
            let b = state_box(*state)?;
            b.magic = 0;
            drop(Box::from_raw(b as *mut StateBox));
            *state = std::ptr::null_mut();
            Ok(())
        })
    }
}

pub unsafe fn serialized_fmu_state_size<P: Plant>(
    name: &str,
    d: &Described,
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    unsafe {
        call::<P>(c, name, Call::FmuState, |_| {
            let hash = guid_hash(d)?;
            let len = state_box(state)?.snapshot.serialize(hash).len();
            *slice_mut(size, 1, "size")?.first_mut().expect("one") = len;
            Ok(())
        })
    }
}

pub unsafe fn serialize_fmu_state<P: Plant>(
    name: &str,
    d: &Described,
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    unsafe {
        call::<P>(c, name, Call::FmuState, |_| {
            let data = state_box(state)?.snapshot.serialize(guid_hash(d)?);
            if size < data.len() {
                return Err(Failure::error(format!(
                    "buffer of {size} bytes is too small for the state ({} bytes)",
                    data.len()
                )));
            }
            let out = slice_mut(bytes as *mut u8, data.len(), "serializedState")?;
            out.copy_from_slice(&data);
            Ok(())
        })
    }
}

pub unsafe fn de_serialize_fmu_state<P: Plant>(
    name: &str,
    d: &Described,
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    unsafe {
        call::<P>(c, name, Call::FmuState, |_| {
            if state.is_null() {
                return Err(Failure::error("FMUstate pointer is NULL"));
            }
            let data = slice(bytes as *const u8, size, "serializedState")?;
            let snapshot = Snapshot::deserialize(data, guid_hash(d)?).map_err(Failure::error)?;
            if P::VARIABLES.len() != snapshot.values.len() {
                return Err(Failure::error("serialized state has the wrong number of variables"));
            }
            if (*state).is_null() {
                *state = Box::into_raw(Box::new(StateBox { magic: STATE_MAGIC, snapshot })) as Fmi2FmuState;
            } else {
                state_box(*state)?.snapshot = snapshot;
            }
            Ok(())
        })
    }
}

pub(crate) fn guid_hash(d: &Described) -> Outcome<u64> {
    d.as_ref().map(|d| d.guid_hash).map_err(|e| Failure::error(e.clone()))
}

pub unsafe fn get_directional_derivative<P: Plant>(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        call::<P>(c, "fmi2GetDirectionalDerivative", Call::DirectionalDerivative, |_| {
            Err(Failure::error("directional derivatives are not provided (providesDirectionalDerivative=\"false\")"))
        })
    }
}

pub unsafe fn set_real_input_derivatives<P: Plant>(
    c: Fmi2Component,
    vr: *const u32,
    n: usize,
    order: *const Fmi2Integer,
    value: *const f64,
) -> Fmi2Status {
    unsafe {
        call::<P>(c, "fmi2SetRealInputDerivatives", Call::SetInputDerivatives, |inst| {
            inst.set_input_derivatives(slice(vr, n, "vr")?, slice(order, n, "order")?, slice(value, n, "value")?)
        })
    }
}

pub unsafe fn get_real_output_derivatives<P: Plant>(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        call::<P>(c, "fmi2GetRealOutputDerivatives", Call::GetOutputDerivatives, |_| {
            Err(Failure::error("output derivatives are not provided (maxOutputDerivativeOrder=\"0\")"))
        })
    }
}

pub unsafe fn do_step<P: Plant>(c: Fmi2Component, t: f64, h: f64, _no_prior: Fmi2Boolean) -> Fmi2Status {
    unsafe { call::<P>(c, "fmi2DoStep", Call::DoStep, |inst| inst.do_step(t, h)) }
}

pub unsafe fn cancel_step<P: Plant>(c: Fmi2Component) -> Fmi2Status {
    unsafe { call::<P>(c, "fmi2CancelStep", Call::CancelStep, |_| Ok(())) }
}

/// The status functions: only `fmi2LastSuccessfulTime` and `fmi2Terminated` have values,
/// since steps are never asynchronous; other kinds return `fmi2Discard` as the standard says.
pub unsafe fn get_status<P: Plant, T>(
    c: Fmi2Component,
    name: &str,
    kind: Fmi2StatusKind,
    value: *mut T,
    read: fn(&Instance<P>, Fmi2StatusKind) -> Option<T>,
) -> Fmi2Status {
    unsafe {
        call::<P>(c, name, Call::GetStatus, |inst| {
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
