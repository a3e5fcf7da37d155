//! The C ABI FMI 2.0 and 3.0 share, generic over the version ([`Fmi`]) and the plant: the
//! instance behind the opaque pointer, the panic guard, the state-machine check and logging of
//! every call, instantiation, variable access and FMU state. [`fmi2`] (below) and `abi3` add
//! what only one version has; with `abi3`, the only module with raw pointers.
//!
//! Every entry point checks its pointers and lengths, runs its body under `catch_unwind`
//! (a panic becomes the fatal status and never unwinds into the importer), checks the call
//! against the state machine, and logs failures through the importer's callback.

use std::ffi::{CStr, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use crate::description::Description;
use crate::instance::{Call, Failure, Instance, Outcome, Phase, Snapshot};
use crate::logger::{Callback, Category, Logger};
use crate::plant::Plant;
use crate::variable::VarType;
use crate::version::{Fmi, Status};

const COMPONENT_MAGIC: u64 = 0x5249_4746_4d55_3230; // "RIGFMU20"
const STATE_MAGIC: u64 = 0x5249_4746_5354_3230;

/// `fmi2Component` and `fmi3Instance`.
pub type Handle = *mut c_void;
/// `fmi2FMUstate` and `fmi3FMUState`.
pub type FmuState = *mut c_void;
/// `fmi2String` and `fmi3String`.
pub type Text = *const c_char;

#[repr(C)]
struct Component<P: Plant> {
    magic: u64,
    instance: Instance<P>,
}

#[repr(C)]
struct StateBox {
    magic: u64,
    snapshot: Snapshot,
}

/// The description, or the reason the declaration is invalid.
pub type Described = Result<Description, String>;

/// The description of version `V` for the generated `described()`; a panic becomes the reason.
pub fn describe<V: Fmi, P: Plant>() -> Described {
    catch_unwind(V::describe::<P>).unwrap_or_else(|_| Err("panic while generating the model description".into()))
}

pub fn model_description(d: &Described) -> *const c_char {
    match d {
        Ok(d) => d.xml_c.as_ptr(),
        Err(_) => std::ptr::null(),
    }
}

/// `fmi2GetVersion`, `fmi3GetVersion`.
pub fn version<V: Fmi>() -> *const c_char {
    V::VERSION.as_ptr()
}

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// # Safety
/// `c` must be null or a pointer returned by [`instantiate`] for the same plant and not yet freed.
unsafe fn component<'a, P: Plant>(c: Handle) -> Option<&'a mut Component<P>> {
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
pub(crate) unsafe fn call<V: Fmi, P: Plant>(
    c: Handle,
    name: &str,
    kind: Call,
    body: impl FnOnce(&mut Instance<P>) -> Outcome,
) -> V::Status {
    let Some(comp) = (unsafe { component::<P>(c) }) else { return V::status(Status::Error) };
    let inst = &mut comp.instance;
    let result = catch_unwind(AssertUnwindSafe(|| {
        if inst.logger.calls_enabled() {
            log_call(inst, name);
        }
        inst.check(kind, name)?;
        body(inst)
    }));
    match result {
        Ok(Ok(())) => V::status(Status::Ok),
        failed => V::status(fail(inst, name, failed)),
    }
}

#[cold]
#[inline(never)]
fn log_call<P: Plant>(inst: &Instance<P>, name: &str) {
    inst.logger.log(Status::Ok, Category::CALLS, name);
}

/// A failed or panicking call: logs it, moves the instance to the error or fatal state and
/// returns the status.
#[cold]
#[inline(never)]
fn fail<P: Plant>(inst: &mut Instance<P>, name: &str, result: std::thread::Result<Outcome>) -> Status {
    let status = match result {
        Ok(Ok(())) => return Status::Ok,
        Ok(Err(f)) => {
            let _ = catch_unwind(AssertUnwindSafe(|| inst.logger.error(&format!("{name}: {}", f.message()))));
            f.status()
        }
        Err(p) => {
            let msg = format!("{name}: internal error (panic: {})", panic_text(p.as_ref()));
            let _ = catch_unwind(AssertUnwindSafe(|| inst.logger.log(Status::Fatal, Category::STATUS_ERROR, &msg)));
            Status::Fatal
        }
    };
    match status {
        Status::Error if inst.phase != Phase::Fatal => inst.phase = Phase::Error,
        Status::Fatal => inst.phase = Phase::Fatal,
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
    // SAFETY: the importer promises `n` readable elements at `p` (the FMI calling convention).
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

pub(crate) unsafe fn text(p: Text) -> Option<String> {
    // SAFETY: a non-null FMI string is a NUL-terminated C string.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// What the instantiation functions share: the instance name, the logger, the checks of the
/// name, the declaration and the token, the resources and the instance. `accept` checks the
/// version's own arguments (calling [`check_token`] where the version checks the token) and
/// returns the resource directory.
///
/// # Safety
/// `instance_name` is NULL or NUL-terminated; `callback` is valid for the instance's lifetime.
pub(crate) unsafe fn instantiate<V: Fmi, P: Plant>(
    d: &Described,
    callback: Callback,
    instance_name: Text,
    logging_on: bool,
    accept: impl FnOnce(&Description) -> Result<Option<PathBuf>, String>,
) -> Handle {
    let r = catch_unwind(AssertUnwindSafe(|| {
        let name = unsafe { text(instance_name) }.unwrap_or_default();
        let logger = Logger::new(callback, &name, P::INFO.log_categories, logging_on);
        let fail = |msg: String| {
            Logger::new(callback, &name, P::INFO.log_categories, true).error(&format!("{}: {msg}", V::INSTANTIATE));
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return fail("instanceName must be a non-empty string".into());
        }
        let d = match d {
            Ok(d) => d,
            Err(e) => return fail(format!("the plant's variable declaration is invalid: {e}")),
        };
        let resources = match accept(d) {
            Ok(resources) => resources,
            Err(e) => return fail(e),
        };
        let mut instance = Instance::<P>::new(logger);
        instance.step_mode = V::STEP_MODE;
        if let Err(e) = instance.load_resources(resources.as_deref()) {
            return fail(format!("loading resources: {e}"));
        }
        Box::into_raw(Box::new(Component::<P> { magic: COMPONENT_MAGIC, instance })) as Handle
    }));
    r.unwrap_or(std::ptr::null_mut())
}

/// The GUID (FMI 2.0) or instantiation token (3.0) the importer passed, against this binary's.
///
/// # Safety
/// `token` is NULL or NUL-terminated.
pub(crate) unsafe fn check_token<V: Fmi>(d: &Description, token: Text) -> Result<(), String> {
    match unsafe { text(token) } {
        Some(g) if g == d.guid => Ok(()),
        Some(g) => Err(format!("{} mismatch: the importer passed {g}, this binary is {}", V::TOKEN, d.guid)),
        None => Err(format!("{} is NULL", V::TOKEN_ARGUMENT)),
    }
}

/// # Safety
/// `c` is null or an instance of this plant that is not used again.
pub unsafe fn free_instance<P: Plant>(c: Handle) {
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

/// # Safety
/// `c` is null or an instance of this plant; `categories` holds `n` strings.
pub unsafe fn set_debug_logging<V: Fmi, P: Plant>(
    name: &str,
    c: Handle,
    on: V::Boolean,
    n: usize,
    categories: *const Text,
) -> V::Status {
    unsafe {
        call::<V, P>(c, name, Call::SetDebugLogging, |inst| {
            let cats = slice(categories, n, "categories")?;
            let names = cats
                .iter()
                .map(|&p| text(p).ok_or_else(|| Failure::error("a category name is NULL")))
                .collect::<Outcome<Vec<_>>>()?;
            inst.logger.set(V::is_true(on), &names).map_err(Failure::error)
        })
    }
}

/// `fmi2SetupExperiment`, and `fmi3EnterInitializationMode`, which takes the same arguments and
/// enters initialization mode as well ([`Fmi::EXPERIMENT_ENTERS_INITIALIZATION`]).
///
/// # Safety
/// `c` is null or an instance of this plant.
pub unsafe fn setup_experiment<V: Fmi, P: Plant>(
    name: &str,
    c: Handle,
    _tol_defined: V::Boolean,
    _tol: f64,
    start: f64,
    stop_defined: V::Boolean,
    stop: f64,
) -> V::Status {
    let kind = if V::EXPERIMENT_ENTERS_INITIALIZATION { Call::EnterInitializationMode } else { Call::SetupExperiment };
    unsafe {
        call::<V, P>(c, name, kind, |inst| {
            inst.setup_experiment(start, V::is_true(stop_defined).then_some(stop))?;
            if V::EXPERIMENT_ENTERS_INITIALIZATION { inst.enter_initialization() } else { Ok(()) }
        })
    }
}

/// # Safety
/// `c` is null or an instance of this plant.
pub unsafe fn exit_initialization_mode<V: Fmi, P: Plant>(name: &str, c: Handle) -> V::Status {
    unsafe { call::<V, P>(c, name, Call::ExitInitializationMode, |i| i.exit_initialization()) }
}

/// # Safety
/// `c` is null or an instance of this plant.
pub unsafe fn terminate<V: Fmi, P: Plant>(name: &str, c: Handle) -> V::Status {
    unsafe { call::<V, P>(c, name, Call::Terminate, |i| i.terminate()) }
}

/// # Safety
/// `c` is null or an instance of this plant.
pub unsafe fn reset<V: Fmi, P: Plant>(name: &str, c: Handle) -> V::Status {
    unsafe {
        call::<V, P>(c, name, Call::Reset, |i| {
            i.reset();
            Ok(())
        })
    }
}

/// Scalar variables only: `nValues` (FMI 3.0) must equal `nValueReferences`. FMI 2.0 has one
/// length for both arrays and passes it twice.
#[inline(always)]
pub(crate) fn scalar(name: &str, nvr: usize, nvalues: usize) -> Outcome {
    if nvr == nvalues { Ok(()) } else { Err(not_scalar(name, nvr, nvalues)) }
}

#[cold]
#[inline(never)]
fn not_scalar(name: &str, nvr: usize, nvalues: usize) -> Failure {
    Failure::error_fmt(format_args!(
        "{name}: nValues = {nvalues} differs from nValueReferences = {nvr} (this model has no arrays)"
    ))
}

/// Gets the plant's variables of type `ty` (FMI 2.0 Real, Integer and Boolean; FMI 3.0 Int32
/// and Boolean), each value converted by `conv`.
///
/// # Safety
/// `c` is null or an instance of this plant; the arrays hold `nvr` and `nvalues` elements.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub unsafe fn get<V: Fmi, P: Plant, T>(
    c: Handle,
    name: &str,
    ty: VarType,
    vr: *const u32,
    nvr: usize,
    values: *mut T,
    nvalues: usize,
    conv: impl Fn(f64) -> T,
) -> V::Status {
    unsafe {
        call::<V, P>(c, name, Call::Get, |inst| {
            scalar(name, nvr, nvalues)?;
            let vrs = slice(vr, nvr, V::VALUE_REFERENCES)?;
            let out = slice_mut(values, nvr, V::VALUES)?;
            inst.get(ty, vrs, |i, v| out[i] = conv(v))
        })
    }
}

/// Sets the plant's variables of type `ty`, as [`get`].
///
/// # Safety
/// As for [`get`].
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub unsafe fn set<V: Fmi, P: Plant, T: Copy>(
    c: Handle,
    name: &str,
    ty: VarType,
    vr: *const u32,
    nvr: usize,
    values: *const T,
    nvalues: usize,
    conv: impl Fn(T) -> f64,
) -> V::Status {
    unsafe {
        call::<V, P>(c, name, Call::Set, |inst| {
            scalar(name, nvr, nvalues)?;
            let vrs = slice(vr, nvr, V::VALUE_REFERENCES)?;
            let values = slice(values, nvr, V::VALUES)?;
            inst.set(ty, vrs, |i| conv(values[i]))
        })
    }
}

/// A get or set of a type the plant declares no variables of (String; in FMI 3.0 also the other
/// integer and float widths, Binary and Clock): legal only for no value references.
///
/// # Safety
/// `c` is null or an instance of this plant; `vr` holds `nvr` elements.
pub unsafe fn no_variables<V: Fmi, P: Plant>(
    c: Handle,
    name: &str,
    kind: Call,
    type_name: &str,
    vr: *const u32,
    nvr: usize,
) -> V::Status {
    unsafe {
        call::<V, P>(c, name, kind, |_| match slice(vr, nvr, V::VALUE_REFERENCES)?.first() {
            None => Ok(()),
            Some(vr) => Err(Failure::error(format!(
                "unknown {type_name} value reference {vr} (this model has no {type_name} variables)"
            ))),
        })
    }
}

/// A function of a capability this FMU does not declare (derivatives; in FMI 3.0 also event
/// mode, clocks, …): the error status, saying which.
///
/// # Safety
/// `c` is null or an instance of this plant.
pub unsafe fn unsupported<V: Fmi, P: Plant>(c: Handle, name: &str, kind: Call, why: &str) -> V::Status {
    unsafe { call::<V, P>(c, name, kind, |_| Err(Failure::error(why.to_owned()))) }
}

unsafe fn state_box<'a>(s: FmuState) -> Outcome<&'a mut StateBox> {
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

/// Stores `snapshot` in `*state`: a new state where it is NULL, else the one there.
///
/// # Safety
/// `state` is non-null and `*state` NULL or a state of this FMU.
unsafe fn store(state: *mut FmuState, snapshot: Snapshot) -> Outcome {
    unsafe {
        if (*state).is_null() {
            *state = Box::into_raw(Box::new(StateBox { magic: STATE_MAGIC, snapshot })) as FmuState;
        } else {
            state_box(*state)?.snapshot = snapshot;
        }
    }
    Ok(())
}

/// # Safety
/// `c` is null or an instance of this plant; `state` is NULL or points to NULL or a state.
pub unsafe fn get_fmu_state<V: Fmi, P: Plant>(name: &str, c: Handle, state: *mut FmuState) -> V::Status {
    unsafe {
        call::<V, P>(c, name, Call::FmuState, |inst| {
            if state.is_null() {
                return Err(Failure::error("FMUstate pointer is NULL"));
            }
            store(state, inst.snapshot())
        })
    }
}

/// # Safety
/// `c` is null or an instance of this plant; `state` is NULL or a state of this FMU.
pub unsafe fn set_fmu_state<V: Fmi, P: Plant>(name: &str, c: Handle, state: FmuState) -> V::Status {
    unsafe { call::<V, P>(c, name, Call::FmuState, |inst| inst.restore(&state_box(state)?.snapshot)) }
}

/// # Safety
/// As for [`get_fmu_state`].
pub unsafe fn free_fmu_state<V: Fmi, P: Plant>(name: &str, c: Handle, state: *mut FmuState) -> V::Status {
    unsafe {
        call::<V, P>(c, name, Call::FmuState, |_| {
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

/// # Safety
/// As for [`set_fmu_state`]; `size` is NULL or writable.
pub unsafe fn serialized_fmu_state_size<V: Fmi, P: Plant>(
    name: &str,
    d: &Described,
    c: Handle,
    state: FmuState,
    size: *mut usize,
) -> V::Status {
    unsafe {
        call::<V, P>(c, name, Call::FmuState, |_| {
            let hash = guid_hash(d)?;
            let len = state_box(state)?.snapshot.serialize(hash).len();
            *slice_mut(size, 1, "size")?.first_mut().expect("one") = len;
            Ok(())
        })
    }
}

/// # Safety
/// As for [`set_fmu_state`]; `bytes` holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<V: Fmi, P: Plant>(
    name: &str,
    d: &Described,
    c: Handle,
    state: FmuState,
    bytes: *mut V::Byte,
    size: usize,
) -> V::Status {
    unsafe {
        call::<V, P>(c, name, Call::FmuState, |_| {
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

/// # Safety
/// As for [`get_fmu_state`]; `bytes` holds `size` readable bytes.
pub unsafe fn de_serialize_fmu_state<V: Fmi, P: Plant>(
    name: &str,
    d: &Described,
    c: Handle,
    bytes: *const V::Byte,
    size: usize,
    state: *mut FmuState,
) -> V::Status {
    unsafe {
        call::<V, P>(c, name, Call::FmuState, |_| {
            if state.is_null() {
                return Err(Failure::error("FMUstate pointer is NULL"));
            }
            let data = slice(bytes as *const u8, size, "serializedState")?;
            let snapshot = Snapshot::deserialize(data, guid_hash(d)?).map_err(Failure::error)?;
            if P::VARIABLES.len() != snapshot.values.len() {
                return Err(Failure::error("serialized state has the wrong number of variables"));
            }
            store(state, snapshot)
        })
    }
}

fn guid_hash(d: &Described) -> Outcome<u64> {
    d.as_ref().map(|d| d.guid_hash).map_err(|e| Failure::error(e.clone()))
}

/// What only the FMI 2.0 co-simulation C ABI has, over the shared one (`abi`): instantiation
/// with the callback struct, the fmuType and a resource URI; `fmi2EnterInitializationMode` (the
/// experiment is set up before); the input-derivative and status functions.
pub mod fmi2 {
    use std::ffi::c_char;

    use super::{Described, Handle, Text, call, check_token, slice, slice_mut, text};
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
        d: &Described,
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
            super::instantiate::<Fmi2, P>(d, callbacks, instance_name, logging_on != FMI2_FALSE, |d| {
                if fmu_type != FMI2_CO_SIMULATION {
                    return Err(format!(
                        "this FMU supports only co-simulation (fmi2CoSimulation = 1), got fmuType {fmu_type}"
                    ));
                }
                check_token::<Fmi2>(d, guid)?;
                Ok(text(resource_location).and_then(|uri| crate::resources::path_from_uri(&uri)))
            })
        }
    }

    /// # Safety
    /// `c` is null or an instance of this plant.
    pub unsafe fn enter_initialization_mode<P: Plant>(c: Handle) -> Fmi2Status {
        unsafe {
            call::<Fmi2, P>(c, "fmi2EnterInitializationMode", Call::EnterInitializationMode, |i| {
                i.enter_initialization()
            })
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
}
