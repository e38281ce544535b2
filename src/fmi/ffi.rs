//! The FMI 2.0 co-simulation C API. Every entry point checks its pointers, runs inside
//! `catch_unwind` (a panic never crosses `extern "C"`), checks the allowed states, and turns
//! the `Result` of the safe code in `instance.rs` into an fmi2Status with one log line.
#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals, clippy::missing_safety_doc)]

use super::instance::Instance;
use super::status::{self as st, Escalation, Failure, State, Status};
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2String = *const c_char;
pub type fmi2Byte = c_char;
pub type fmi2Status = c_int;
pub type fmi2Type = c_int;
pub type fmi2StatusKind = c_int;

pub const fmi2OK: fmi2Status = 0;
pub const fmi2Warning: fmi2Status = 1;
pub const fmi2Discard: fmi2Status = 2;
pub const fmi2Error: fmi2Status = 3;
pub const fmi2Fatal: fmi2Status = 4;
pub const fmi2CoSimulation: fmi2Type = 1;

pub type fmi2CallbackLogger = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);

#[repr(C)]
pub struct fmi2CallbackFunctions {
    pub logger: Option<fmi2CallbackLogger>,
    pub allocateMemory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub freeMemory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub stepFinished: Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

const INSTANCE_MAGIC: u64 = 0x4646_5242_4c41_4445; // "FFRBLADE"
const STATE_MAGIC: u64 = 0x4646_5253_5441_5445;

/// `repr(C)`: the magic is the first word, so a foreign handle is read only that far (Rust's
/// own layout may put it after the instance, beyond the end of whatever the handle points to).
#[repr(C)]
struct Boxed {
    magic: u64,
    inst: Instance,
}

#[repr(C)]
struct StateBox {
    magic: u64,
    bytes: Vec<u8>,
}

/// The importer's logger, callable from the instance.
struct CLogger {
    logger: fmi2CallbackLogger,
    env: fmi2ComponentEnvironment,
    name: CString,
}
// SAFETY: the FMI standard lets the importer's logger be called from the thread that calls
// into the instance; the pointers are only passed back to the importer.
unsafe impl Send for CLogger {}

impl CLogger {
    fn emit(&self, status: Status, category: &str, message: &str) {
        let cat = CString::new(category).unwrap_or_default();
        let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
        // SAFETY: a valid logger from fmi2Instantiate; the message goes through "%s".
        unsafe { (self.logger)(self.env, self.name.as_ptr(), status as fmi2Status, cat.as_ptr(), c"%s".as_ptr(), msg.as_ptr()) }
    }
}

fn status_code(s: Status) -> fmi2Status {
    s as fmi2Status
}

unsafe fn instance<'a>(c: fmi2Component) -> Option<&'a mut Instance> {
    if c.is_null() {
        return None;
    }
    let b = &mut *(c as *mut Boxed);
    (b.magic == INSTANCE_MAGIC).then_some(&mut b.inst)
}

/// Runs `f` on the instance behind `c`: null check, panic barrier, allowed-state guard,
/// status and log line. What a failure does to the instance is its [`Escalation`]: errors
/// move it to the FMI error state; an illegal call sequence and a discarded step leave it
/// where it was.
unsafe fn call(c: fmi2Component, function: &str, mask: u32, f: impl FnOnce(&mut Instance) -> Result<(), Failure>) -> fmi2Status {
    let Some(inst) = instance(c) else { return fmi2Error };
    let r = catch_unwind(AssertUnwindSafe(|| {
        inst.allowed(mask, function)?;
        f(inst)
    }));
    match r {
        Ok(Ok(())) => fmi2OK,
        Ok(Err(fail)) => {
            inst.log(fail.status, &fail.message);
            if fail.escalation == Escalation::ErrorState {
                inst.state = State::Error;
            }
            status_code(fail.status)
        }
        Err(_) => {
            inst.log(Status::Fatal, &format!("{function}: internal error (panic caught); the instance cannot be used any more"));
            inst.state = State::Error;
            fmi2Fatal
        }
    }
}

unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(Failure::error(format!("argument `{what}` must not be NULL")));
    }
    Ok(std::slice::from_raw_parts(p, n))
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(Failure::error(format!("argument `{what}` must not be NULL")));
    }
    Ok(std::slice::from_raw_parts_mut(p, n))
}

unsafe fn c_str<'a>(p: fmi2String) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        CStr::from_ptr(p).to_str().ok()
    }
}

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> fmi2String {
    c"2.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let r = catch_unwind(AssertUnwindSafe(|| {
        let name = c_str(instanceName).unwrap_or("");
        let cb = if functions.is_null() { None } else { Some(&*functions) };
        let logger = cb.and_then(|f| {
            f.logger.map(|l| CLogger { logger: l, env: f.componentEnvironment, name: CString::new(name).unwrap_or_default() })
        });
        let fail = |m: String| {
            if let Some(l) = &logger {
                l.emit(Status::Error, "logStatusError", &m);
            }
            std::ptr::null_mut()
        };
        if functions.is_null() {
            return fail("fmi2Instantiate: `functions` must not be NULL".into());
        }
        if instanceName.is_null() || name.is_empty() {
            return fail("fmi2Instantiate: instanceName must be a non-empty string".into());
        }
        if fmuType != fmi2CoSimulation {
            return fail(format!("fmi2Instantiate: fmuType {fmuType}: this FMU supports co-simulation only"));
        }
        let Some(guid) = c_str(fmuGUID) else { return fail("fmi2Instantiate: fmuGUID must not be NULL".into()) };
        let resources = match c_str(fmuResourceLocation) {
            None | Some("") => None,
            Some(uri) => match super::config::resource_dir(uri) {
                Ok(p) => Some(p),
                Err(e) => return fail(format!("fmi2Instantiate: {e}")),
            },
        };
        let log: super::instance::LogFn = match logger {
            Some(l) => Box::new(move |s: Status, c: &str, m: &str| l.emit(s, c, m)),
            None => Box::new(|_: Status, _: &str, _: &str| {}),
        };
        match Instance::new(name, guid, resources.as_deref(), log, loggingOn != 0) {
            Ok(inst) => Box::into_raw(Box::new(Boxed { magic: INSTANCE_MAGIC, inst })) as fmi2Component,
            Err(e) => {
                if let Some(f) = cb.and_then(|f| f.logger) {
                    let n = CString::new(name).unwrap_or_default();
                    CLogger { logger: f, env: cb.map(|x| x.componentEnvironment).unwrap_or(std::ptr::null_mut()), name: n }.emit(
                        Status::Error,
                        "logStatusError",
                        &e.message,
                    );
                }
                std::ptr::null_mut()
            }
        }
    }));
    r.unwrap_or(std::ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if instance(c).is_none() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let mut b = Box::from_raw(c as *mut Boxed);
        b.magic = 0;
        drop(b);
    }));
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    call(c, "fmi2SetDebugLogging", st::ANY, |inst| {
        let cats = slice(categories, nCategories, "categories")?;
        let mut names = Vec::with_capacity(cats.len());
        for p in cats {
            names.push(c_str(*p).ok_or_else(|| Failure::error("fmi2SetDebugLogging: a category is NULL or not UTF-8"))?.to_string());
        }
        inst.set_debug_logging(loggingOn != 0, &names)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    _stopTimeDefined: fmi2Boolean,
    _stopTime: fmi2Real,
) -> fmi2Status {
    call(c, "fmi2SetupExperiment", st::INSTANTIATED, |inst| inst.setup_experiment(startTime))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2EnterInitializationMode", st::INSTANTIATED, |inst| inst.enter_initialization())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2ExitInitializationMode", st::INITIALIZATION, |inst| inst.exit_initialization())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Terminate", st::TERMINATE, |inst| inst.terminate())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Reset", st::ANY, |inst| inst.reset())
}

macro_rules! getter {
    ($fname:ident, $ty:ty, $conv:expr) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fname(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut $ty) -> fmi2Status {
            call(c, stringify!($fname), st::GET_VALUES, |inst| {
                let vrs = slice(vr, nvr, "vr")?;
                let out = slice_mut(value, nvr, "value")?;
                $conv(inst, vrs, out)
            })
        }
    };
}

getter!(fmi2GetReal, fmi2Real, |inst: &mut Instance, vrs: &[u32], out: &mut [f64]| inst.get_real(vrs, out));
getter!(fmi2GetInteger, fmi2Integer, |inst: &mut Instance, vrs: &[u32], out: &mut [i32]| inst.get_integer(vrs, out));
getter!(fmi2GetBoolean, fmi2Boolean, |inst: &mut Instance, vrs: &[u32], out: &mut [c_int]| {
    let mut b = vec![false; vrs.len()];
    inst.get_boolean(vrs, &mut b)?;
    for (o, v) in out.iter_mut().zip(b) {
        *o = v as c_int;
    }
    Ok(())
});

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status {
    call(c, "fmi2GetString", st::GET_VALUES, |_| {
        let vrs = slice(vr, nvr, "vr")?;
        slice_mut(value, nvr, "value")?;
        match vrs.first() {
            None => Ok(()),
            Some(v) => Err(Failure::error(format!("fmi2GetString: value reference {v} is not a String variable (this FMU has none)"))),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status {
    call(c, "fmi2SetReal", st::SET_INPUTS, |inst| inst.set_real(slice(vr, nvr, "vr")?, slice(value, nvr, "value")?))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    call(c, "fmi2SetInteger", st::SET_INPUTS, |inst| inst.set_integer(slice(vr, nvr, "vr")?, slice(value, nvr, "value")?))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2SetBoolean", st::SET_INPUTS, |inst| {
        let v: Vec<bool> = slice(value, nvr, "value")?.iter().map(|x| *x != 0).collect();
        inst.set_boolean(slice(vr, nvr, "vr")?, &v)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    call(c, "fmi2SetString", st::SET_INPUTS, |_| {
        let vrs = slice(vr, nvr, "vr")?;
        slice(value, nvr, "value")?;
        match vrs.first() {
            None => Ok(()),
            Some(v) => Err(Failure::error(format!("fmi2SetString: value reference {v} is not a String variable (this FMU has none)"))),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    call(c, "fmi2GetFMUstate", st::ANY, |inst| {
        if state.is_null() {
            return Err(Failure::error("fmi2GetFMUstate: `FMUstate` must not be NULL"));
        }
        let bytes = inst.snapshot();
        let existing = *state as *mut StateBox;
        if !existing.is_null() && (*existing).magic == STATE_MAGIC {
            (*existing).bytes = bytes;
        } else {
            *state = Box::into_raw(Box::new(StateBox { magic: STATE_MAGIC, bytes })) as fmi2FMUstate;
        }
        Ok(())
    })
}

unsafe fn state_bytes<'a>(state: fmi2FMUstate) -> Result<&'a [u8], Failure> {
    if state.is_null() {
        return Err(Failure::error("`FMUstate` must not be NULL"));
    }
    let b = &*(state as *const StateBox);
    if b.magic != STATE_MAGIC {
        return Err(Failure::error("`FMUstate` was not made by this FMU (or was freed)"));
    }
    Ok(&b.bytes)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    call(c, "fmi2SetFMUstate", st::ANY, |inst| {
        let bytes = state_bytes(state)?.to_vec();
        inst.restore(&bytes).map_err(|e| e.context("fmi2SetFMUstate"))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    call(c, "fmi2FreeFMUstate", st::ANY, |_| {
        if state.is_null() || (*state).is_null() {
            return Ok(());
        }
        state_bytes(*state)?;
        let mut b = Box::from_raw(*state as *mut StateBox);
        b.magic = 0;
        drop(b);
        *state = std::ptr::null_mut();
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    call(c, "fmi2SerializedFMUstateSize", st::ANY, |_| {
        if size.is_null() {
            return Err(Failure::error("fmi2SerializedFMUstateSize: `size` must not be NULL"));
        }
        *size = state_bytes(state)?.len();
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    state: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    call(c, "fmi2SerializeFMUstate", st::ANY, |_| {
        let bytes = state_bytes(state)?;
        if size < bytes.len() {
            return Err(Failure::error(format!("fmi2SerializeFMUstate: buffer of {size} bytes, {} needed", bytes.len())));
        }
        let out = slice_mut(serializedState as *mut u8, bytes.len(), "serializedState")?;
        out.copy_from_slice(bytes);
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2DeSerializeFMUstate", st::ANY, |inst| {
        if state.is_null() {
            return Err(Failure::error("fmi2DeSerializeFMUstate: `FMUstate` must not be NULL"));
        }
        let bytes = slice(serializedState as *const u8, size, "serializedState")?.to_vec();
        inst.decode(&bytes).map_err(|e| e.context("fmi2DeSerializeFMUstate"))?;
        *state = Box::into_raw(Box::new(StateBox { magic: STATE_MAGIC, bytes })) as fmi2FMUstate;
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    z: *const fmi2ValueReference,
    nz: usize,
    u: *const fmi2ValueReference,
    nu: usize,
    dv: *const fmi2Real,
    dz: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetDirectionalDerivative", st::GET_VALUES, |inst| {
        let args = || -> Result<_, Failure> {
            Ok((slice(z, nz, "vUnknown_ref")?, slice(u, nu, "vKnown_ref")?, slice(dv, nu, "dvKnown")?, slice_mut(dz, nz, "dvUnknown")?))
        };
        let (z, u, dv, dz) = args().map_err(|f| f.context("fmi2GetDirectionalDerivative"))?;
        inst.directional_derivative(z, u, dv, dz)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    call(c, "fmi2SetRealInputDerivatives", st::SET_INPUTS, |inst| {
        let args = || -> Result<_, Failure> { Ok((slice(vr, nvr, "vr")?, slice(order, nvr, "order")?, slice(value, nvr, "value")?)) };
        let (vrs, orders, values) = args().map_err(|f| f.context("fmi2SetRealInputDerivatives"))?;
        inst.set_input_derivatives(vrs, orders, values).map_err(|f| f.context("fmi2SetRealInputDerivatives"))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetRealOutputDerivatives", st::GET_DERIVATIVES, |_| {
        Err(Failure::error("fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder = 0)"))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2DoStep", st::DO_STEP, |inst| inst.do_step(currentCommunicationPoint, communicationStepSize))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // allowed only in stepInProgress, a state this FMU never enters (steps are synchronous)
    call(c, "fmi2CancelStep", st::CANCEL_STEP, |_| {
        Err(Failure::error("fmi2CancelStep: steps run synchronously, there is nothing to cancel"))
    })
}

const DO_STEP_STATUS: fmi2StatusKind = 0;
const PENDING_STATUS: fmi2StatusKind = 1;
const LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
const TERMINATED: fmi2StatusKind = 3;

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    call(c, "fmi2GetStatus", st::STATUS, |inst| {
        if value.is_null() {
            return Err(Failure::error("fmi2GetStatus: `value` must not be NULL"));
        }
        match s {
            DO_STEP_STATUS => {
                *value = if inst.state == State::StepFailed { fmi2Discard } else { fmi2OK };
                Ok(())
            }
            _ => Err(Failure::discard(format!("fmi2GetStatus: status kind {s} is not available (no asynchronous steps)"))),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    call(c, "fmi2GetRealStatus", st::STATUS, |inst| {
        if value.is_null() {
            return Err(Failure::error("fmi2GetRealStatus: `value` must not be NULL"));
        }
        if s == LAST_SUCCESSFUL_TIME {
            *value = inst.time;
            Ok(())
        } else {
            Err(Failure::discard(format!("fmi2GetRealStatus: status kind {s} is not available")))
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status {
    call(c, "fmi2GetIntegerStatus", st::STATUS, |_| {
        if value.is_null() {
            return Err(Failure::error("fmi2GetIntegerStatus: `value` must not be NULL"));
        }
        Err(Failure::discard(format!("fmi2GetIntegerStatus: status kind {s} is not available")))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    call(c, "fmi2GetBooleanStatus", st::STATUS, |_| {
        if value.is_null() {
            return Err(Failure::error("fmi2GetBooleanStatus: `value` must not be NULL"));
        }
        if s == TERMINATED {
            *value = 0;
            Ok(())
        } else {
            Err(Failure::discard(format!("fmi2GetBooleanStatus: status kind {s} is not available")))
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status {
    call(c, "fmi2GetStringStatus", st::STATUS, |_| {
        if value.is_null() {
            return Err(Failure::error("fmi2GetStringStatus: `value` must not be NULL"));
        }
        if s == PENDING_STATUS {
            *value = c"".as_ptr();
            Err(Failure::discard("fmi2GetStringStatus: no step is pending"))
        } else {
            Err(Failure::discard(format!("fmi2GetStringStatus: status kind {s} is not available")))
        }
    })
}
