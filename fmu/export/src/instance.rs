//! One FMU instance: the plant, its variable values, the co-simulation state machine (FMI 2.0
//! section 4.2.4; FMI 3.0 section 4.2 without event mode, whose states map one to one) and the
//! legality rules for getting and setting variables.

use crate::io::Io;
use crate::logger::Logger;
use crate::plant::Plant;
use crate::variable::{Causality, Initial, Var, VarType, Variability};
use crate::version::Status;

/// States of the co-simulation state machine that this FMU can be in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    /// `slaveInitialized`/`stepComplete` (FMI 2.0), Step Mode (FMI 3.0): ready for a step.
    StepComplete,
    Terminated,
    Error,
    Fatal,
}

/// The FMI calls, for checking them against the state machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get,
    Set,
    FmuState,
    DirectionalDerivative,
    SetInputDerivatives,
    GetOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    /// A function of a capability this FMU does not have (FMI 3.0 event mode, clocks, …): it
    /// fails with a message in any state but the fatal one.
    Unsupported,
}

impl Call {
    /// Whether the call is allowed in `phase`, per the table in FMI 2.0 section 4.2.4.
    pub fn allowed_in(self, phase: Phase) -> bool {
        use Phase::*;
        match self {
            Call::SetDebugLogging | Call::Reset | Call::FmuState | Call::Unsupported => phase != Fatal,
            Call::SetupExperiment | Call::EnterInitializationMode => phase == Instantiated,
            Call::ExitInitializationMode => phase == InitializationMode,
            Call::Terminate | Call::DoStep => phase == StepComplete,
            Call::Get | Call::DirectionalDerivative => !matches!(phase, Instantiated | Fatal),
            Call::Set | Call::SetInputDerivatives => matches!(phase, Instantiated | InitializationMode | StepComplete),
            Call::GetOutputDerivatives => matches!(phase, StepComplete | Terminated | Error),
            // fmi2CancelStep is legal only while an asynchronous step is pending, which never happens.
            Call::CancelStep => false,
            Call::GetStatus => matches!(phase, StepComplete | Terminated),
        }
    }
}

/// A failed call: the status to return and the message to log. Boxed, so that an [`Outcome`]
/// is one pointer (null for success) and returns in a register on every call.
#[derive(Debug)]
pub struct Failure(Box<(Status, String)>);

impl Failure {
    #[cold]
    pub fn error(message: impl Into<String>) -> Failure {
        Failure(Box::new((Status::Error, message.into())))
    }
    #[cold]
    pub fn discard(message: impl Into<String>) -> Failure {
        Failure(Box::new((Status::Discard, message.into())))
    }
    /// [`Failure::error`] from `format_args!`, formatted out of line: the call sites on the fast
    /// paths stay small.
    #[cold]
    #[inline(never)]
    pub fn error_fmt(args: std::fmt::Arguments) -> Failure {
        Failure::error(args.to_string())
    }
    pub fn status(&self) -> Status {
        self.0.0
    }
    pub fn message(&self) -> &str {
        &self.0.1
    }
}

pub type Outcome<T = ()> = Result<T, Failure>;

/// A snapshot for `fmi2GetFMUstate`/`fmi2SetFMUstate`, also the unit of serialisation.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    pub values: Vec<f64>,
    pub derivatives: Vec<f64>,
    pub plant: Vec<f64>,
    pub time: f64,
    pub phase: Phase,
    pub dirty: bool,
}

/// When a variable may be set, resolved once per variable from its declaration
/// (FMI 2.0 sections 2.2.7 and 4.2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Access {
    /// In the instantiated state and in initialization mode.
    before_init: bool,
    /// After initialization (inputs and tunable parameters).
    after_init: bool,
    /// A Real input: takes input derivatives.
    real_input: bool,
}

impl Access {
    fn of(var: &Var) -> Access {
        let initial_settable = matches!(var.effective_initial(), Some(Initial::Exact | Initial::Approx));
        let (before_init, after_init) = match (var.causality, var.variability) {
            (_, Variability::Constant) => (false, false),
            (Causality::Input, _) => (true, true),
            (Causality::Parameter, Variability::Tunable) => (true, true),
            (Causality::Parameter, _) => (true, false),
            (Causality::Local, _) => (initial_settable, false),
            _ => (false, false),
        };
        Access { before_init, after_init, real_input: var.causality == Causality::Input && var.ty == VarType::Real }
    }
}

/// A value reference that is not one of the plant's variables but one the FMI 3.0 layer adds
/// (see `layout3`): the independent variable, or the slope (first derivative) of a real input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extra {
    Time,
    /// The slope of the real input at this position of the declaration.
    Slope(usize),
}

pub struct Instance<P: Plant> {
    pub logger: Logger,
    /// Name states as FMI 3.0 does (Step Mode) in messages.
    pub step_mode: bool,
    pub phase: Phase,
    plant: P,
    io: Io,
    /// Per declared variable, in declaration order.
    access: Box<[Access]>,
    time: f64,
    stop_time: Option<f64>,
    /// Inputs or parameters changed since the outputs were last computed.
    dirty: bool,
}

impl<P: Plant> Instance<P> {
    pub fn new(logger: Logger) -> Instance<P> {
        Instance {
            logger,
            step_mode: false,
            phase: Phase::Instantiated,
            plant: P::new(),
            io: Io::new(P::VARIABLES),
            access: P::VARIABLES.iter().map(Access::of).collect(),
            time: 0.0,
            stop_time: None,
            dirty: true,
        }
    }

    pub fn load_resources(&mut self, dir: Option<&std::path::Path>) -> Result<(), String> {
        self.plant.load_resources(dir)
    }

    #[inline]
    pub fn check(&self, call: Call, name: &str) -> Outcome {
        if call.allowed_in(self.phase) { Ok(()) } else { Err(self.not_allowed(name)) }
    }

    #[cold]
    fn not_allowed(&self, name: &str) -> Failure {
        Failure::error(format!("{name} is not allowed in state {}", self.phase_name()))
    }

    /// The current state as the standard of this instance names it.
    pub fn phase_name(&self) -> &'static str {
        match (self.phase, self.step_mode) {
            (Phase::Instantiated, _) => "Instantiated",
            (Phase::InitializationMode, _) => "InitializationMode",
            (Phase::StepComplete, false) => "StepComplete",
            (Phase::StepComplete, true) => "StepMode",
            (Phase::Terminated, _) => "Terminated",
            (Phase::Error, _) => "Error",
            (Phase::Fatal, _) => "Fatal",
        }
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Outcome {
        if !start.is_finite() || stop.is_some_and(|s| s.is_nan() || s < start) {
            return Err(Failure::error(format!("invalid experiment: start {start}, stop {stop:?}")));
        }
        self.time = start;
        self.stop_time = stop;
        Ok(())
    }

    pub fn enter_initialization(&mut self) -> Outcome {
        self.phase = Phase::InitializationMode;
        self.dirty = true;
        Ok(())
    }

    pub fn exit_initialization(&mut self) -> Outcome {
        self.refresh()?;
        self.phase = Phase::StepComplete;
        Ok(())
    }

    pub fn terminate(&mut self) -> Outcome {
        self.phase = Phase::Terminated;
        Ok(())
    }

    pub fn reset(&mut self) {
        self.plant.reset();
        self.io.reset();
        self.time = 0.0;
        self.stop_time = None;
        self.dirty = true;
        self.phase = Phase::Instantiated;
    }

    /// Brings outputs up to date; in initialization mode the plant is (re)initialized first
    /// because parameters may have changed.
    fn refresh(&mut self) -> Outcome {
        if !self.dirty {
            return Ok(());
        }
        if self.phase == Phase::InitializationMode {
            self.plant.initialize(&self.io).map_err(Failure::error)?;
        }
        self.plant.outputs(&mut self.io);
        self.dirty = false;
        Ok(())
    }

    /// Position of a value reference of type `ty` in the declaration: a table lookup.
    #[inline]
    fn lookup(&self, ty: VarType, vr: u32) -> Outcome<usize> {
        match self.io.position(ty, vr) {
            Some(p) => Ok(p),
            None => Err(unknown(ty, vr)),
        }
    }

    #[inline]
    pub fn get(&mut self, ty: VarType, vrs: &[u32], mut out: impl FnMut(usize, f64)) -> Outcome {
        self.refresh()?;
        for (i, &vr) in vrs.iter().enumerate() {
            let pos = self.lookup(ty, vr)?;
            out(i, self.io.value_at(pos));
        }
        Ok(())
    }

    /// Whether the variable at `pos` may be set in the current phase.
    #[inline]
    fn settable(&self, pos: usize) -> Outcome {
        let a = self.access[pos];
        let ok = match self.phase {
            Phase::Instantiated | Phase::InitializationMode => a.before_init,
            _ => a.after_init,
        };
        if ok { Ok(()) } else { Err(self.not_settable(pos)) }
    }

    #[cold]
    fn not_settable(&self, pos: usize) -> Failure {
        let var = &P::VARIABLES[pos];
        Failure::error(format!(
            "variable '{}' ({:?}, {:?}) cannot be set in state {}",
            var.name,
            var.causality,
            var.variability,
            self.phase_name()
        ))
    }

    /// Sets `vrs[i]` to `value(i)`. Everything is checked first, so a rejected call changes
    /// nothing; the second pass only writes, at the positions the first found (no allocation:
    /// beyond [`KEPT_POSITIONS`] references the lookups are repeated instead).
    #[inline]
    pub fn set(&mut self, ty: VarType, vrs: &[u32], value: impl Fn(usize) -> f64) -> Outcome {
        if let &[vr] = vrs {
            // One reference, the per-step case: checked and written at once.
            let pos = self.lookup(ty, vr)?;
            self.settable(pos)?;
            let v = value(0);
            if !v.is_finite() {
                return Err(not_finite(pos, v, P::VARIABLES));
            }
            self.io.set_at(pos, v);
            self.dirty = true;
            return Ok(());
        }
        let mut kept = [0usize; KEPT_POSITIONS];
        for (i, &vr) in vrs.iter().enumerate() {
            let pos = self.lookup(ty, vr)?;
            self.settable(pos)?;
            let v = value(i);
            if !v.is_finite() {
                return Err(not_finite(pos, v, P::VARIABLES));
            }
            if let Some(k) = kept.get_mut(i) {
                *k = pos;
            }
        }
        for (i, &vr) in vrs.iter().enumerate() {
            let pos = match kept.get(i) {
                Some(&pos) => pos,
                None => self.lookup(ty, vr)?,
            };
            self.io.set_at(pos, value(i));
        }
        self.dirty = true;
        Ok(())
    }

    /// As [`Instance::set`], for first-order input derivatives: checked first, then written.
    #[inline]
    pub fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Outcome {
        if let (&[vr], &[order], &[value]) = (vrs, orders, values) {
            let pos = self.lookup(VarType::Real, vr)?;
            if !self.access[pos].real_input || order != 1 || !value.is_finite() {
                return Err(bad_input_derivative(pos, order, self.access[pos].real_input, P::VARIABLES));
            }
            self.io.set_derivative_at(pos, value);
            return Ok(());
        }
        let mut kept = [0usize; KEPT_POSITIONS];
        for (i, ((&vr, &order), &value)) in vrs.iter().zip(orders).zip(values).enumerate() {
            let pos = self.lookup(VarType::Real, vr)?;
            if !self.access[pos].real_input || order != 1 || !value.is_finite() {
                return Err(bad_input_derivative(pos, order, self.access[pos].real_input, P::VARIABLES));
            }
            if let Some(k) = kept.get_mut(i) {
                *k = pos;
            }
        }
        for (i, (&vr, &value)) in vrs.iter().zip(values).enumerate() {
            let pos = match kept.get(i) {
                Some(&pos) => pos,
                None => self.lookup(VarType::Real, vr)?,
            };
            self.io.set_derivative_at(pos, value);
        }
        Ok(())
    }

    /// As [`Instance::get`], where a value reference that is no plant variable may be an
    /// [`Extra`] of the FMI 3.0 layer: the time, or a real input's slope.
    #[inline]
    pub fn get_extended(
        &mut self,
        ty: VarType,
        vrs: &[u32],
        extra: impl Fn(u32) -> Option<Extra>,
        mut out: impl FnMut(usize, f64),
    ) -> Outcome {
        self.refresh()?;
        for (i, &vr) in vrs.iter().enumerate() {
            let v = match (self.io.position(ty, vr), extra(vr)) {
                (Some(pos), _) => self.io.value_at(pos),
                (None, Some(Extra::Time)) => self.time,
                (None, Some(Extra::Slope(pos))) => self.io.derivative_at(pos),
                (None, None) => return Err(unknown(ty, vr)),
            };
            out(i, v);
        }
        Ok(())
    }

    /// As [`Instance::set`], where a value reference may also be a real input's slope (set as
    /// its first derivative, the first-order hold of FMI 2.0's `fmi2SetRealInputDerivatives`);
    /// the time cannot be set. Checked first, then written.
    #[inline]
    pub fn set_extended(
        &mut self,
        ty: VarType,
        vrs: &[u32],
        extra: impl Fn(u32) -> Option<Extra>,
        value: impl Fn(usize) -> f64,
    ) -> Outcome {
        let mut plant_values = false;
        for (i, &vr) in vrs.iter().enumerate() {
            let v = value(i);
            let pos = match (self.io.position(ty, vr), extra(vr)) {
                (Some(pos), _) => {
                    self.settable(pos)?;
                    plant_values = true;
                    pos
                }
                (None, Some(Extra::Slope(pos))) => {
                    self.settable(pos)?;
                    pos
                }
                (None, Some(Extra::Time)) => {
                    return Err(Failure::error("the independent variable 'time' cannot be set"));
                }
                (None, None) => return Err(unknown(ty, vr)),
            };
            if !v.is_finite() {
                return Err(not_finite(pos, v, P::VARIABLES));
            }
        }
        for (i, &vr) in vrs.iter().enumerate() {
            match self.io.position(ty, vr) {
                Some(pos) => self.io.set_at(pos, value(i)),
                None => {
                    if let Some(Extra::Slope(pos)) = extra(vr) {
                        self.io.set_derivative_at(pos, value(i));
                    }
                }
            }
        }
        // a slope changes nothing at the current time: the outputs stay valid
        self.dirty |= plant_values;
        Ok(())
    }

    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Outcome {
        let tol = 1e-9 * self.time.abs().max(h).max(1.0);
        let past_stop = self.stop_time.is_some_and(|stop| t + h > stop + tol);
        // h > 0 and finite, spelled as comparisons (a class test compiles to much longer code)
        if !(h > 0.0 && h <= f64::MAX) || (t - self.time).abs() > tol || past_stop {
            return Err(bad_step(t, h, self.time, self.stop_time));
        }
        if let Err(e) = self.plant.do_step(&self.io, t, h) {
            return Err(step_failed(t, e));
        }
        self.io.advance_inputs(h);
        self.time = t + h;
        self.dirty = true;
        Ok(())
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn snapshot(&self) -> Snapshot {
        let (values, derivatives) = self.io.raw();
        Snapshot {
            values: values.to_vec(),
            derivatives: derivatives.to_vec(),
            plant: self.plant.save(),
            time: self.time,
            phase: self.phase,
            dirty: self.dirty,
        }
    }

    pub fn restore(&mut self, s: &Snapshot) -> Outcome {
        if matches!(s.phase, Phase::Fatal) {
            return Err(Failure::error("cannot restore a state taken in the fatal state"));
        }
        let mut io = self.io.clone();
        if !io.load_raw(&s.values, &s.derivatives) {
            return Err(Failure::error("FMU state does not belong to this model (variable count differs)"));
        }
        self.plant.restore(&s.plant).map_err(Failure::error)?;
        self.io = io;
        self.time = s.time;
        self.phase = s.phase;
        self.dirty = s.dirty;
        Ok(())
    }
}

#[cold]
fn unknown(ty: VarType, vr: u32) -> Failure {
    Failure::error(format!("unknown {ty:?} value reference {vr}"))
}

/// Positions [`Instance::set`] keeps from its check pass for the write pass: plants' calls set
/// a few variables at a time.
const KEPT_POSITIONS: usize = 8;

// The failures of the per-step calls, built out of line from plain values: a hot path that
// formats in place keeps its arguments on the stack for the formatter.

#[cold]
#[inline(never)]
fn not_finite(pos: usize, v: f64, variables: &[Var]) -> Failure {
    Failure::error(format!("variable '{}': value {v} is not finite", variables[pos].name))
}

#[cold]
#[inline(never)]
fn bad_input_derivative(pos: usize, order: i32, input: bool, variables: &[Var]) -> Failure {
    let name = variables[pos].name;
    if !input {
        Failure::error(format!("variable '{name}' is not an input"))
    } else if order != 1 {
        Failure::error(format!("input derivative order {order} is not supported (only 1)"))
    } else {
        Failure::error(format!("input derivative of '{name}' is not finite"))
    }
}

#[cold]
#[inline(never)]
fn bad_step(t: f64, h: f64, time: f64, stop: Option<f64>) -> Failure {
    let tol = 1e-9 * time.abs().max(h).max(1.0);
    if !(h > 0.0 && h.is_finite()) {
        Failure::error(format!("communication step size must be positive, got {h}"))
    } else if (t - time).abs() > tol {
        Failure::error(format!("communication point {t} does not match the FMU time {time}"))
    } else {
        Failure::error(format!("step to {} goes past the stop time {}", t + h, stop.unwrap_or(f64::NAN)))
    }
}

#[cold]
#[inline(never)]
fn step_failed(t: f64, e: String) -> Failure {
    Failure::error(format!("step at t = {t}: {e}"))
}

const MAGIC: &[u8; 8] = b"RIGFMUS1";

impl Snapshot {
    /// Little-endian layout: magic, guid hash, phase, dirty, time, then three length-prefixed f64 arrays.
    pub fn serialize(&self, guid_hash: u64) -> Vec<u8> {
        let mut out = Vec::with_capacity(32 + 8 * (self.values.len() * 2 + self.plant.len() + 3));
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&guid_hash.to_le_bytes());
        out.push(phase_code(self.phase));
        out.push(self.dirty as u8);
        out.extend_from_slice(&self.time.to_le_bytes());
        for arr in [&self.values, &self.derivatives, &self.plant] {
            out.extend_from_slice(&(arr.len() as u64).to_le_bytes());
            arr.iter().for_each(|x| out.extend_from_slice(&x.to_le_bytes()));
        }
        out
    }

    pub fn deserialize(bytes: &[u8], guid_hash: u64) -> Result<Snapshot, String> {
        let mut r = Reader { bytes, at: 0 };
        if r.take(8)? != MAGIC {
            return Err("not a serialized state of this exporter".into());
        }
        if r.u64()? != guid_hash {
            return Err("serialized state belongs to a different model (GUID differs)".into());
        }
        let phase = phase_from(r.take(1)?[0])?;
        let dirty = r.take(1)?[0] != 0;
        let time = f64::from_bits(r.u64()?);
        let mut arrays = Vec::with_capacity(3);
        for _ in 0..3 {
            let n = r.u64()? as usize;
            if n > bytes.len() / 8 {
                return Err("serialized state is truncated".into());
            }
            arrays.push((0..n).map(|_| r.u64().map(f64::from_bits)).collect::<Result<Vec<_>, _>>()?);
        }
        if r.at != bytes.len() {
            return Err("serialized state has trailing bytes".into());
        }
        let plant = arrays.pop().unwrap_or_default();
        let derivatives = arrays.pop().unwrap_or_default();
        let values = arrays.pop().unwrap_or_default();
        Ok(Snapshot { values, derivatives, plant, time, phase, dirty })
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len()).ok_or("serialized state is truncated")?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }
}

fn phase_code(p: Phase) -> u8 {
    match p {
        Phase::Instantiated => 0,
        Phase::InitializationMode => 1,
        Phase::StepComplete => 2,
        Phase::Terminated => 3,
        Phase::Error => 4,
        Phase::Fatal => 5,
    }
}

fn phase_from(c: u8) -> Result<Phase, String> {
    Ok(match c {
        0 => Phase::Instantiated,
        1 => Phase::InitializationMode,
        2 => Phase::StepComplete,
        3 => Phase::Terminated,
        4 => Phase::Error,
        5 => Phase::Fatal,
        _ => return Err(format!("invalid state code {c}")),
    })
}
