//! Issue 5: a systematic, enumerated bad-input sweep over every FMI 2.0 co-simulation
//! function the library exports (src/fmi/ffi.rs), in-process through the C API.
//!
//! Classes: (a) NULL component, (b) NULL array/out pointers (and nvr = 0 with NULL arrays,
//! which is legal), (c) every state of the co-simulation state machine (FMI 2.0 section 4.2.4:
//! forbidden states must give fmi2Error, allowed ones are checked too), (d) unknown value
//! references, (e) wrong type, (f) wrong causality/variability, (g) NaN/±inf and out-of-range
//! values, (h) FMU state functions and state bytes; plus bad fmi2Instantiate/fmi2DoStep/
//! fmi2SetDebugLogging arguments and recovery after errors.
//!
//! Every case checks the returned status, that nothing panicked (a panic across `extern "C"`
//! would abort this process; a caught one is fmi2Fatal + "panic caught"), that a discard or
//! error was logged through the logger callback with "%s", a declared category and the status
//! it returned, also with logging off (src/fmi/instance.rs: discards and errors are always
//! logged), that the message names the offending thing (function, value reference, variable,
//! argument or state) where the implementation does so, and the state afterwards: errors move
//! the instance to the FMI error state, illegal call sequences leave it where it was
//! (src/fmi/ffi.rs). The state is probed with fmi2SetupExperiment, legal only in
//! Instantiated, whose "Illegal call sequence (the instance is X)" line names the state.
//!
//! The FMI "error" state is reached by an error in stepComplete; its "Illegal call sequence"
//! line says that only fmi2Reset, fmi2FreeInstance, the FMU-state functions and the getters
//! are allowed there. Expectations come from the FMI 2.0 standard (state table of
//! section 4.2.4, capability flags, fmi2Status semantics) or the project's documented
//! behaviour, never from what the code returned. Where the implementation disagrees, the case
//! is listed in KNOWN_DEVIATIONS with the reason: it still runs and is reported as XFAIL, and
//! the test fails if it starts passing (then delete the entry).
//!
//! `cargo test --release --test fmi_bad_input -- --nocapture` prints the summary table;
//! FMI_BAD_INPUT_VERBOSE=1 also prints every case.
#![cfg(target_arch = "x86_64")]

use ffr_blade::fmi::config;
use ffr_blade::fmi::ffi::*;
use ffr_blade::fmi::variables::*;
use ffr_blade::fmi::xml::{scalars, LOG_CATEGORIES};
use std::collections::BTreeSet;
use std::ffi::{c_char, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

mod common;
use common::fmu::{callbacks, guid, mark, since, stations, unique, Fmu, Line};

/// Calls whose status the sweep checks (the harness's getters assert success).
trait Probe {
    fn get_real_status(&self, vr: u32) -> (fmi2Status, f64);
    fn last_time(&self) -> (fmi2Status, f64);
}

impl Probe for Fmu {
    fn get_real_status(&self, vr: u32) -> (fmi2Status, f64) {
        let mut v = f64::NAN;
        let s = unsafe { fmi2GetReal(self.c, &vr, 1, &mut v) };
        (s, v)
    }
    fn last_time(&self) -> (fmi2Status, f64) {
        let mut t = f64::NAN;
        let s = unsafe { fmi2GetRealStatus(self.c, LAST_SUCCESSFUL_TIME, &mut t) };
        (s, t)
    }
}

const DO_STEP_STATUS: fmi2StatusKind = 0;
const PENDING_STATUS: fmi2StatusKind = 1;
const LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
const TERMINATED_KIND: fmi2StatusKind = 3;

/// The states of FMI 2.0 section 4.2.4 a synchronous slave can reach (stepInProgress and
/// stepCanceled need asynchronous steps: canRunAsynchronuously = false).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum St {
    I,
    IM,
    SC,
    SF,
    T,
    E,
}

const STATES: [St; 6] = [St::I, St::IM, St::SC, St::SF, St::T, St::E];

impl St {
    /// The standard's name.
    fn label(self) -> &'static str {
        match self {
            St::I => "instantiated",
            St::IM => "initializationMode",
            St::SC => "stepComplete",
            St::SF => "stepFailed",
            St::T => "terminated",
            St::E => "error",
        }
    }
    /// The implementation's name, as its "Illegal call sequence" line gives it.
    fn imp(self) -> &'static str {
        match self {
            St::I => "Instantiated",
            St::IM => "InitializationMode",
            St::SC => "StepComplete",
            St::SF => "StepFailed",
            St::T => "Terminated",
            St::E => "error state",
        }
    }
}

fn req(what: &str, got: fmi2Status, want: fmi2Status, f: &Fmu) {
    assert_eq!(got, want, "setting up a state: {what} returned {}, log {:?}", sname(got), f.since(0));
}

fn aero_vr(i: usize, off: u32, k: u32) -> u32 {
    STATION_BASE + STATION_STRIDE * i as u32 + off + k
}

/// A fresh instance in state `st` (start time 0; stepFailed at t = 1 ms; error: after a
/// refused NaN input in stepComplete).
fn make(st: St, logging: bool) -> Fmu {
    let f = Fmu::new("bad-input", logging);
    if st == St::I {
        return f;
    }
    unsafe {
        req("fmi2SetupExperiment", fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK, &f);
        req("fmi2EnterInitializationMode", fmi2EnterInitializationMode(f.c), fmi2OK, &f);
        if st == St::IM {
            return f;
        }
        req("fmi2ExitInitializationMode", fmi2ExitInitializationMode(f.c), fmi2OK, &f);
        match st {
            St::SF => {
                // the diverging step of tests/fmi_ffi.rs (README: a diverging step is discarded)
                req("hub.omega[3]", f.set_real(VR_HUB_OMEGA + 2, 44.4), fmi2OK, &f);
                req("fmi2DoStep", fmi2DoStep(f.c, 0.0, 1e-3, 0), fmi2OK, &f);
                for i in 0..stations() {
                    req("aero force", f.set_real(aero_vr(i, OFF_AERO_FORCE, 2), 1e14), fmi2OK, &f);
                }
                req("diverging fmi2DoStep", fmi2DoStep(f.c, 1e-3, 1e-3, 0), fmi2Discard, &f);
            }
            St::T => req("fmi2Terminate", fmi2Terminate(f.c), fmi2OK, &f),
            St::E => req("NaN input", f.set_real(VR_HUB_OMEGA, f64::NAN), fmi2Error, &f),
            _ => {}
        }
    }
    f
}

/// The instance's state, from fmi2SetupExperiment(start 0): OK in Instantiated, else an
/// "Illegal call sequence (the instance is X)" line that does not change the state.
fn probe(f: &Fmu) -> String {
    let m = f.mark();
    let s = unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) };
    if s == fmi2OK {
        return "Instantiated".into();
    }
    f.since(m)
        .iter()
        .find_map(|l| {
            let rest = l.message.split("(the instance is ").nth(1)?;
            // "in the error state after …: only fmi2Reset, … are allowed)" names the error state
            Some(if rest.starts_with("in the error state") {
                "error state".to_string()
            } else {
                rest.trim_end_matches(['.', ')']).to_string()
            })
        })
        .unwrap_or_else(|| format!("unknown (probe returned {})", sname(s)))
}

// ------------------------------------------------------------------------------------------
// Cases
// ------------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Class {
    NullComponent,
    NullPointer,
    WrongState,
    AllowedState,
    UnknownVr,
    WrongType,
    Causality,
    NonFinite,
    Range,
    StateData,
    Args,
    Recovery,
}

const CLASSES: [(Class, &str); 12] = [
    (Class::NullComponent, "a NULL comp"),
    (Class::NullPointer, "b NULL ptr"),
    (Class::WrongState, "c wrong state"),
    (Class::AllowedState, "c allowed/legal"),
    (Class::UnknownVr, "d unknown VR"),
    (Class::WrongType, "e wrong type"),
    (Class::Causality, "f causality"),
    (Class::NonFinite, "g NaN/inf"),
    (Class::Range, "g range"),
    (Class::StateData, "h FMU state"),
    (Class::Args, "other args"),
    (Class::Recovery, "recovery"),
];

#[derive(Clone, Copy, Debug, PartialEq)]
enum Expect {
    Status(fmi2Status),
    OkOrDiscard,
}

impl Expect {
    fn label(self) -> String {
        match self {
            Expect::Status(s) => sname(s),
            Expect::OkOrDiscard => "OK or Discard".into(),
        }
    }
    fn accepts(self, s: fmi2Status) -> bool {
        match self {
            Expect::Status(e) => s == e,
            Expect::OkOrDiscard => s == fmi2OK || s == fmi2Discard,
        }
    }
}

fn sname(s: fmi2Status) -> String {
    match s {
        0 => "OK".into(),
        1 => "Warning".into(),
        2 => "Discard".into(),
        3 => "Error".into(),
        4 => "Fatal".into(),
        x => format!("status {x}"),
    }
}

struct Want {
    expect: Expect,
    /// Fragments the discard/error line must contain.
    names: Vec<String>,
    /// The implementation's state afterwards (None: not probed).
    post: Option<&'static str>,
}

impl Want {
    fn error<S: AsRef<str>>(names: &[S], post: &'static str) -> Want {
        Want { expect: Expect::Status(fmi2Error), names: names.iter().map(|s| s.as_ref().to_string()).collect(), post: Some(post) }
    }
    fn ok(post: &'static str) -> Want {
        Want { expect: Expect::Status(fmi2OK), names: vec![], post: Some(post) }
    }
    fn discard<S: AsRef<str>>(names: &[S], post: &'static str) -> Want {
        Want { expect: Expect::Status(fmi2Discard), names: names.iter().map(|s| s.as_ref().to_string()).collect(), post: Some(post) }
    }
    fn ok_or_discard(post: &'static str) -> Want {
        Want { expect: Expect::OkOrDiscard, names: vec![], post: Some(post) }
    }
}

struct Case {
    func: String,
    class: Class,
    desc: String,
    expected: String,
    observed: String,
    log: String,
    problems: Vec<String>,
    deviation: Option<&'static str>,
}

/// Checks the log lines of one call that returned `s`.
fn check_log(lines: &[Line], s: fmi2Status, logging: bool, names: &[String], problems: &mut Vec<String>) {
    for l in lines {
        if l.message.starts_with("<logger called with format") {
            problems.push(l.message.clone());
        }
        if !LOG_CATEGORIES.iter().any(|(c, _)| *c == l.category) {
            problems.push(format!("log category `{}` is not declared in <LogCategories>", l.category));
        }
        if l.status == fmi2Fatal || l.message.contains("panic") {
            problems.push(format!("a panic or fatal error was logged: {}", l.message));
        }
    }
    if s >= fmi2Discard {
        let cat = if s == fmi2Discard {
            "logStatusDiscard"
        } else if s == fmi2Error {
            "logStatusError"
        } else {
            "logStatusFatal"
        };
        let mine: Vec<&Line> = lines.iter().filter(|l| l.status == s).collect();
        if mine.is_empty() {
            problems.push(format!("no log line with status {} (logging {})", sname(s), if logging { "on" } else { "off" }));
            return;
        }
        if !mine.iter().any(|l| l.category == cat) {
            problems.push(format!("the {} line has category `{}`, not `{cat}`", sname(s), mine[0].category));
        }
        if !mine.iter().any(|l| names.iter().all(|n| l.message.contains(n.as_str()))) {
            let missing: Vec<&String> = names.iter().filter(|n| !mine.iter().any(|l| l.message.contains(n.as_str()))).collect();
            problems.push(format!("the log line does not name {missing:?}"));
        }
    } else {
        if let Some(l) = lines.iter().find(|l| l.status >= fmi2Discard) {
            problems.push(format!("a successful call logged a {} line: {}", sname(l.status), l.message));
        }
        if !logging && !lines.is_empty() {
            problems.push(format!("logged with logging off: {}", lines[0].message));
        }
    }
}

fn first_line(lines: &[Line]) -> String {
    let l = lines.iter().find(|l| l.status >= fmi2Discard).or(lines.first());
    l.map(|l| {
        let m: String = l.message.chars().take(110).collect();
        format!("[{}] {m}", sname(l.status))
    })
    .unwrap_or_else(|| "—".into())
}

/// Runs one call on `f` and checks it against `want`.
fn check(f: &Fmu, func: &str, class: Class, desc: impl Into<String>, want: Want, call: impl FnOnce() -> fmi2Status) -> Case {
    let m = f.mark();
    let s = call();
    let lines = f.since(m);
    let mut problems = Vec::new();
    if !want.expect.accepts(s) {
        problems.push(format!("returned {}, expected {}", sname(s), want.expect.label()));
    }
    check_log(&lines, s, f.logging, &want.names, &mut problems);
    if let Some(p) = want.post {
        let got = probe(f);
        if got != p {
            problems.push(format!("the instance is {got} afterwards, expected {p}"));
        }
    }
    Case {
        func: func.to_string(),
        class,
        desc: desc.into(),
        expected: want.expect.label(),
        observed: sname(s),
        log: first_line(&lines),
        problems,
        deviation: None,
    }
}

/// A case without an instance (NULL component, fmi2Instantiate, platform functions).
fn plain(func: &str, class: Class, desc: impl Into<String>, expected: &str, observed: String, log: String, problems: Vec<String>) -> Case {
    Case { func: func.to_string(), class, desc: desc.into(), expected: expected.to_string(), observed, log, problems, deviation: None }
}

// ------------------------------------------------------------------------------------------
// The functions
// ------------------------------------------------------------------------------------------

macro_rules! funcs {
    ($($f:ident),* $(,)?) => {
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        enum Func { $($f),* }
        const FUNCS: &[Func] = &[$(Func::$f),*];
        impl Func {
            fn name(self) -> &'static str {
                match self { $(Func::$f => concat!("fmi2", stringify!($f))),* }
            }
        }
    };
}

funcs!(
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
);

/// FMI 2.0 section 4.2.4, the co-simulation state table (the reachable columns; the same
/// table as the masks of the FMU SDK/Reference FMUs, with their "error" column).
fn spec_allowed(f: Func) -> &'static [St] {
    use Func::*;
    use St::*;
    match f {
        SetDebugLogging
        | Reset
        | GetFMUstate
        | SetFMUstate
        | FreeFMUstate
        | SerializedFMUstateSize
        | SerializeFMUstate
        | DeSerializeFMUstate => &[I, IM, SC, SF, T, E],
        SetupExperiment | EnterInitializationMode => &[I],
        ExitInitializationMode => &[IM],
        Terminate => &[SC, SF],
        GetReal | GetInteger | GetBoolean | GetString | GetDirectionalDerivative => &[IM, SC, SF, T, E],
        SetReal | SetInteger | SetBoolean | SetString | SetRealInputDerivatives => &[I, IM, SC],
        GetRealOutputDerivatives => &[SC, SF, T, E],
        DoStep => &[SC],
        // stepInProgress only, which a synchronous slave never reaches
        CancelStep => &[],
        GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => &[SC, SF, T],
    }
}

/// The outcome of the benign call of `invoke` in an allowed state.
fn allowed_outcome(f: Func, st: St) -> Want {
    use Func::*;
    match f {
        SetupExperiment => Want::ok("Instantiated"),
        EnterInitializationMode => Want::ok("InitializationMode"),
        ExitInitializationMode => Want::ok("StepComplete"),
        Terminate => Want::ok("Terminated"),
        Reset => Want::ok("Instantiated"),
        // in Initialization Mode with the default initial_state = steady the initial deflection
        // depends on the inputs, and the FMU refuses rather than answer with the state held
        // (docs/fmu.md); at a communication point it is provided
        GetDirectionalDerivative if st == St::IM => Want::error(&[f.name()], "error state"),
        GetDirectionalDerivative => Want::ok(st.imp()),
        // not provided: maxOutputDerivativeOrder = 0; an error, so the error state afterwards
        GetRealOutputDerivatives => Want::error(&[f.name()], "error state"),
        // "If a status is required which cannot be retrieved by the slave it returns fmi2Discard"
        GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => Want::ok_or_discard(st.imp()),
        _ => Want::ok(st.imp()),
    }
}

/// FMU states and bytes captured before a call.
struct Res {
    st: fmi2FMUstate,
    bytes: Vec<u8>,
    extra: Vec<fmi2FMUstate>,
}

impl Res {
    fn none() -> Res {
        Res { st: null_mut(), bytes: vec![], extra: vec![] }
    }
}

fn resources(f: &Fmu) -> Res {
    unsafe {
        let mut st: fmi2FMUstate = null_mut();
        req("fmi2GetFMUstate", fmi2GetFMUstate(f.c, &mut st), fmi2OK, f);
        let mut n = 0usize;
        req("fmi2SerializedFMUstateSize", fmi2SerializedFMUstateSize(f.c, st, &mut n), fmi2OK, f);
        let mut bytes = vec![0u8; n];
        req("fmi2SerializeFMUstate", fmi2SerializeFMUstate(f.c, st, bytes.as_mut_ptr() as *mut c_char, n), fmi2OK, f);
        Res { st, bytes, extra: vec![] }
    }
}

fn release(f: &Fmu, mut r: Res) {
    unsafe {
        for mut s in r.extra.drain(..).chain(std::iter::once(r.st)) {
            if !s.is_null() {
                fmi2FreeFMUstate(f.c, &mut s);
            }
        }
    }
}

/// A legal call of `func` with valid arguments (valid for the state where that matters).
unsafe fn invoke(func: Func, c: fmi2Component, st: St, r: &mut Res) -> fmi2Status {
    use Func::*;
    let before_init = matches!(st, St::I | St::IM);
    match func {
        SetDebugLogging => fmi2SetDebugLogging(c, 0, 0, null()),
        SetupExperiment => fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
        EnterInitializationMode => fmi2EnterInitializationMode(c),
        ExitInitializationMode => fmi2ExitInitializationMode(c),
        Terminate => fmi2Terminate(c),
        Reset => fmi2Reset(c),
        GetReal => {
            let vr = [VR_HUB_OMEGA, VR_ROOT_FORCE, VR_H_MAX, aero_vr(0, OFF_AERO_S, 0)];
            let mut v = [f64::NAN; 4];
            fmi2GetReal(c, vr.as_ptr(), vr.len(), v.as_mut_ptr())
        }
        GetInteger => {
            let vr = [VR_PROJECTION, VR_MODES, VR_INITIAL_STATE, VR_STATIONS];
            let mut v = [0; 4];
            fmi2GetInteger(c, vr.as_ptr(), vr.len(), v.as_mut_ptr())
        }
        GetBoolean => {
            let mut v = 7;
            fmi2GetBoolean(c, &VR_MODAL, 1, &mut v)
        }
        GetString => fmi2GetString(c, null(), 0, null_mut()),
        // before initialisation a fixed parameter at its start value, after it an input
        SetReal if before_init => fmi2SetReal(c, &VR_H_MAX, 1, &1e-3),
        SetReal => fmi2SetReal(c, &VR_HUB_OMEGA, 1, &0.0),
        // in stepComplete no Integer or Boolean variable may be set (all are fixed
        // parameters), so the legal call there sets none
        SetInteger if st == St::SC => fmi2SetInteger(c, null(), 0, null()),
        SetInteger => fmi2SetInteger(c, &VR_PROJECTION, 1, &1),
        SetBoolean if st == St::SC => fmi2SetBoolean(c, null(), 0, null()),
        SetBoolean => fmi2SetBoolean(c, &VR_MODAL, 1, &0),
        SetString => fmi2SetString(c, null(), 0, null()),
        GetFMUstate => {
            let mut s: fmi2FMUstate = null_mut();
            let status = fmi2GetFMUstate(c, &mut s);
            r.extra.push(s);
            status
        }
        SetFMUstate => fmi2SetFMUstate(c, r.st),
        FreeFMUstate => fmi2FreeFMUstate(c, &mut r.st),
        SerializedFMUstateSize => {
            let mut n = 0usize;
            fmi2SerializedFMUstateSize(c, r.st, &mut n)
        }
        SerializeFMUstate => {
            let mut b = vec![0u8; r.bytes.len().max(1)];
            fmi2SerializeFMUstate(c, r.st, b.as_mut_ptr() as *mut c_char, r.bytes.len())
        }
        DeSerializeFMUstate => {
            let mut s: fmi2FMUstate = null_mut();
            let status = fmi2DeSerializeFMUstate(c, r.bytes.as_ptr() as *const c_char, r.bytes.len(), &mut s);
            r.extra.push(s);
            status
        }
        GetDirectionalDerivative => {
            let (unknown, known, dv) = ([VR_ROOT_FORCE], [VR_HUB_OMEGA], [1.0]);
            let mut dz = [0.0];
            fmi2GetDirectionalDerivative(c, unknown.as_ptr(), 1, known.as_ptr(), 1, dv.as_ptr(), dz.as_mut_ptr())
        }
        SetRealInputDerivatives => fmi2SetRealInputDerivatives(c, &VR_HUB_OMEGA, 1, &1, &0.0),
        GetRealOutputDerivatives => {
            let mut v = 0.0;
            fmi2GetRealOutputDerivatives(c, &VR_ROOT_FORCE, 1, &1, &mut v)
        }
        DoStep => fmi2DoStep(c, if st == St::SF { 1e-3 } else { 0.0 }, 1e-3, 0),
        CancelStep => fmi2CancelStep(c),
        GetStatus => {
            let mut v = -1;
            fmi2GetStatus(c, DO_STEP_STATUS, &mut v)
        }
        GetRealStatus => {
            let mut v = f64::NAN;
            fmi2GetRealStatus(c, LAST_SUCCESSFUL_TIME, &mut v)
        }
        GetIntegerStatus => {
            let mut v = -1;
            fmi2GetIntegerStatus(c, DO_STEP_STATUS, &mut v)
        }
        GetBooleanStatus => {
            let mut v = -1;
            fmi2GetBooleanStatus(c, TERMINATED_KIND, &mut v)
        }
        GetStringStatus => {
            let mut v: fmi2String = null();
            fmi2GetStringStatus(c, PENDING_STATUS, &mut v)
        }
    }
}

// ------------------------------------------------------------------------------------------
// Get/Set access with raw pointers
// ------------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Acc {
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
}

const ACCS: [Acc; 8] =
    [Acc::GetReal, Acc::GetInteger, Acc::GetBoolean, Acc::GetString, Acc::SetReal, Acc::SetInteger, Acc::SetBoolean, Acc::SetString];

/// The accessor families of FMI 2.0 (Enumeration goes through Integer).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Fam {
    Real,
    Integer,
    Boolean,
    String,
}

impl Acc {
    fn name(self) -> &'static str {
        match self {
            Acc::GetReal => "fmi2GetReal",
            Acc::GetInteger => "fmi2GetInteger",
            Acc::GetBoolean => "fmi2GetBoolean",
            Acc::GetString => "fmi2GetString",
            Acc::SetReal => "fmi2SetReal",
            Acc::SetInteger => "fmi2SetInteger",
            Acc::SetBoolean => "fmi2SetBoolean",
            Acc::SetString => "fmi2SetString",
        }
    }
    fn is_set(self) -> bool {
        matches!(self, Acc::SetReal | Acc::SetInteger | Acc::SetBoolean | Acc::SetString)
    }
    fn fam(self) -> Fam {
        match self {
            Acc::GetReal | Acc::SetReal => Fam::Real,
            Acc::GetInteger | Acc::SetInteger => Fam::Integer,
            Acc::GetBoolean | Acc::SetBoolean => Fam::Boolean,
            Acc::GetString | Acc::SetString => Fam::String,
        }
    }
}

/// Calls accessor `a` with `n` value references at `vr` and values `vals` (None: a NULL value
/// array; getters only use its length). Integers and Booleans are converted from the f64s.
unsafe fn access(a: Acc, c: fmi2Component, vr: *const u32, n: usize, vals: Option<&[f64]>) -> fmi2Status {
    let len = vals.map_or(0, |v| v.len());
    let or_null_mut = |p: *mut u8| if vals.is_none() { null_mut() } else { p };
    let x = c"x";
    match a {
        Acc::GetReal => {
            let mut v = vec![f64::NAN; len];
            fmi2GetReal(c, vr, n, or_null_mut(v.as_mut_ptr().cast()).cast())
        }
        Acc::GetInteger => {
            let mut v = vec![0i32; len];
            fmi2GetInteger(c, vr, n, or_null_mut(v.as_mut_ptr().cast()).cast())
        }
        Acc::GetBoolean => {
            let mut v = vec![0i32; len];
            fmi2GetBoolean(c, vr, n, or_null_mut(v.as_mut_ptr().cast()).cast())
        }
        Acc::GetString => {
            let mut v: Vec<fmi2String> = vec![null(); len];
            fmi2GetString(c, vr, n, or_null_mut(v.as_mut_ptr().cast()).cast())
        }
        Acc::SetReal => {
            let v: Vec<f64> = vals.unwrap_or(&[]).to_vec();
            fmi2SetReal(c, vr, n, if vals.is_none() { null() } else { v.as_ptr() })
        }
        Acc::SetInteger => {
            let v: Vec<i32> = vals.unwrap_or(&[]).iter().map(|x| *x as i32).collect();
            fmi2SetInteger(c, vr, n, if vals.is_none() { null() } else { v.as_ptr() })
        }
        Acc::SetBoolean => {
            let v: Vec<i32> = vals.unwrap_or(&[]).iter().map(|x| (*x != 0.0) as i32).collect();
            fmi2SetBoolean(c, vr, n, if vals.is_none() { null() } else { v.as_ptr() })
        }
        Acc::SetString => {
            let v: Vec<fmi2String> = vec![x.as_ptr(); len];
            fmi2SetString(c, vr, n, if vals.is_none() { null() } else { v.as_ptr() })
        }
    }
}

/// A variable of the right family that may be read or set in state `st`, with a legal value
/// (start values; String: none exist, so some variable).
fn legal_var(a: Acc, st: St) -> (u32, f64) {
    match (a.fam(), a.is_set(), st) {
        (Fam::Real, true, St::SC) => (VR_HUB_OMEGA, 0.0),
        (Fam::Real, true, _) => (VR_H_MAX, 1e-3),
        (Fam::Real, false, _) => (VR_HUB_OMEGA, 0.0),
        (Fam::Integer, true, _) => (VR_PROJECTION, 1.0),
        (Fam::Integer, false, _) => (VR_MODES, 0.0),
        (Fam::Boolean, _, _) => (VR_MODAL, 0.0),
        (Fam::String, _, _) => (VR_HUB_OMEGA, 0.0),
    }
}

/// The states in which accessor `a` is legal (FMI 2.0 section 4.2.4) and that are cheap
/// and representative for argument checks.
fn access_states(a: Acc) -> &'static [St] {
    if a.is_set() {
        &[St::I, St::IM, St::SC]
    } else {
        &[St::IM, St::SC]
    }
}

// ------------------------------------------------------------------------------------------
// Variables (from the model description tables)
// ------------------------------------------------------------------------------------------

struct Var {
    name: String,
    vr: u32,
    fam: Fam,
    causality: &'static str,
    variability: &'static str,
    start: Option<&'static str>,
}

fn vars() -> Vec<Var> {
    scalars(stations(), &[])
        .into_iter()
        .map(|s| Var {
            name: s.name,
            vr: s.vr,
            fam: match s.def.ty.access() {
                Access::Real => Fam::Real,
                Access::Integer => Fam::Integer,
                Access::Boolean => Fam::Boolean,
            },
            causality: s.def.causality,
            variability: s.def.variability,
            start: s.def.start,
        })
        .collect()
}

fn start_value(v: &Var) -> f64 {
    match v.start {
        Some("true") => 1.0,
        Some("false") => 0.0,
        Some(s) => s.parse().unwrap_or_else(|_| panic!("start value {s} of {}", v.name)),
        None => 0.0,
    }
}

fn setter(f: Fam) -> Acc {
    match f {
        Fam::Real => Acc::SetReal,
        Fam::Integer => Acc::SetInteger,
        Fam::Boolean => Acc::SetBoolean,
        Fam::String => Acc::SetString,
    }
}

fn fmt_f(v: f64) -> String {
    if v.is_nan() {
        "NaN".into()
    } else if v.is_infinite() {
        (if v > 0.0 { "+inf" } else { "-inf" }).into()
    } else {
        format!("{v:e}")
    }
}

// ------------------------------------------------------------------------------------------
// Groups
// ------------------------------------------------------------------------------------------

fn g_platform() -> Vec<Case> {
    let p = unsafe { CStr::from_ptr(fmi2GetTypesPlatform()) }.to_string_lossy().into_owned();
    let v = unsafe { CStr::from_ptr(fmi2GetVersion()) }.to_string_lossy().into_owned();
    let mut out = vec![];
    let pr = if p == "default" { vec![] } else { vec![format!("returned {p:?}, fmi2TypesPlatform is \"default\"")] };
    out.push(plain(
        "fmi2GetTypesPlatform",
        Class::Args,
        "callable without an instance, \"default\"",
        "\"default\"",
        format!("{p:?}"),
        "—".into(),
        pr,
    ));
    let pr = if v == "2.0" { vec![] } else { vec![format!("returned {v:?}, fmi2Version is \"2.0\"")] };
    out.push(plain("fmi2GetVersion", Class::Args, "callable without an instance, \"2.0\"", "\"2.0\"", format!("{v:?}"), "—".into(), pr));
    out
}

fn g_instantiate() -> Vec<Case> {
    struct A<'a> {
        desc: &'a str,
        name: Option<CString>,
        ty: fmi2Type,
        guid: Option<CString>,
        res: Option<CString>,
        functions: bool,
        visible: i32,
        logging: i32,
        expect_null: bool,
        names: Vec<String>,
    }
    let uniq = || unique("inst");
    let g = || Some(guid().to_owned());
    let cs = |s: &str| Some(CString::new(s).unwrap());
    let wrong_guid = "{00000000-0000-4000-8000-000000000000}";
    let base = |desc: &'static str| A {
        desc,
        name: cs(&uniq()),
        ty: fmi2CoSimulation,
        guid: g(),
        res: None,
        functions: true,
        visible: 0,
        logging: 0,
        expect_null: true,
        names: vec![],
    };
    let mut list = vec![
        A { name: None, names: vec!["instanceName".into()], ..base("instanceName = NULL") },
        A { name: cs(""), names: vec!["instanceName".into()], ..base("instanceName = \"\"") },
        A { ty: 0, names: vec!["fmuType 0".into()], ..base("fmuType = fmi2ModelExchange (CS-only FMU)") },
        A { ty: 2, names: vec!["fmuType 2".into()], ..base("fmuType = 2 (not an fmi2Type)") },
        A { ty: -1, names: vec!["fmuType -1".into()], ..base("fmuType = -1") },
        A { guid: None, names: vec!["fmuGUID".into()], ..base("fmuGUID = NULL") },
        A { guid: cs(""), names: vec!["does not match".into()], ..base("fmuGUID = \"\"") },
        A { guid: cs(wrong_guid), names: vec![wrong_guid.into(), "does not match".into()], ..base("fmuGUID of another FMU") },
        A {
            guid: cs(&guid().to_string_lossy().to_lowercase().replace('{', "")),
            names: vec!["does not match".into()],
            ..base("fmuGUID without braces")
        },
        A { functions: false, ..base("functions = NULL (no logger to report to)") },
        A {
            res: cs("http://example.org/fmu/resources"),
            names: vec!["fmi2Instantiate".into(), "not a file URI".into()],
            ..base("fmuResourceLocation http:// URI")
        },
        A {
            res: cs("file://otherhost/tmp/resources"),
            names: vec!["fmi2Instantiate".into(), "another host".into()],
            ..base("fmuResourceLocation on another host")
        },
        A {
            res: cs("file:///tmp/bad%zzescape"),
            names: vec!["fmi2Instantiate".into(), "percent escape".into()],
            ..base("fmuResourceLocation with a bad %-escape")
        },
        A {
            res: cs("file:///tmp/%FF%FE"),
            names: vec!["fmi2Instantiate".into(), "UTF-8".into()],
            ..base("fmuResourceLocation not UTF-8 after decoding")
        },
        A { logging: 1, ty: 0, names: vec!["fmuType 0".into()], ..base("fmuType = fmi2ModelExchange, loggingOn") },
        // legal controls
        A { expect_null: false, ..base("valid, loggingOn = false") },
        A { expect_null: false, logging: 1, ..base("valid, loggingOn = true") },
        A { expect_null: false, visible: 1, ..base("valid, visible = true (may be ignored)") },
        A { expect_null: false, res: cs(""), ..base("valid, fmuResourceLocation = \"\" (embedded blade)") },
    ];
    let mut out = vec![];
    for a in list.drain(..) {
        let cb = Box::new(callbacks());
        let key = a.name.as_ref().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let m = mark(&key);
        let c = unsafe {
            fmi2Instantiate(
                a.name.as_ref().map_or(null(), |n| n.as_ptr()),
                a.ty,
                a.guid.as_ref().map_or(null(), |s| s.as_ptr()),
                a.res.as_ref().map_or(null(), |s| s.as_ptr()),
                if a.functions { &*cb } else { null() },
                a.visible,
                a.logging,
            )
        };
        let lines = since(&key, m);
        let mut problems = vec![];
        if c.is_null() != a.expect_null {
            problems.push(format!("returned {}", if c.is_null() { "NULL" } else { "an instance" }));
        }
        if a.expect_null && a.functions {
            check_log(&lines, fmi2Error, a.logging != 0, &a.names, &mut problems);
        } else if a.expect_null {
            if !lines.is_empty() {
                problems.push("logged without callbacks?".into());
            }
        } else {
            check_log(&lines, fmi2OK, a.logging != 0, &[], &mut problems);
        }
        let class = if a.expect_null { Class::Args } else { Class::AllowedState };
        let observed = if c.is_null() { "NULL" } else { "instance" };
        out.push(plain(
            "fmi2Instantiate",
            class,
            a.desc,
            if a.expect_null { "NULL" } else { "instance" },
            observed.into(),
            first_line(&lines),
            problems,
        ));
        if !c.is_null() {
            unsafe { fmi2FreeInstance(c) };
        }
    }
    out
}

fn g_null_component() -> Vec<Case> {
    let mut out = vec![];
    for &func in FUNCS {
        let mut r = Res::none();
        let s = unsafe { invoke(func, null_mut(), St::SC, &mut r) };
        let problems = if s == fmi2Error { vec![] } else { vec![format!("returned {}", sname(s))] };
        out.push(plain(func.name(), Class::NullComponent, "c = NULL", "Error", sname(s), "— (no instance, no logger)".into(), problems));
    }
    // "If a null pointer is provided for c, the function call is ignored"
    unsafe { fmi2FreeInstance(null_mut()) };
    out.push(plain("fmi2FreeInstance", Class::NullComponent, "c = NULL is ignored", "(void)", "(void)".into(), "—".into(), vec![]));
    out
}

fn g_states() -> Vec<Case> {
    let mut out = vec![];
    for (k, &st) in STATES.iter().enumerate() {
        for (j, &func) in FUNCS.iter().enumerate() {
            let f = make(st, (j + k) % 2 == 0);
            let mut r = resources(&f);
            let allowed = spec_allowed(func).contains(&st);
            let (class, want) = if allowed {
                (Class::AllowedState, allowed_outcome(func, st))
            } else {
                (Class::WrongState, Want::error(&[func.name(), "Illegal call sequence", st.imp()], st.imp()))
            };
            let case =
                check(&f, func.name(), class, format!("called in {}", st.label()), want, || unsafe { invoke(func, f.c, st, &mut r) });
            release(&f, r);
            out.push(case);
        }
        // fmi2FreeInstance is legal in every reachable state
        let mut f = make(st, k % 2 == 0);
        let m = f.mark();
        unsafe { fmi2FreeInstance(f.c) };
        f.c = null_mut();
        let lines = f.since(m);
        let mut problems = vec![];
        check_log(&lines, fmi2OK, f.logging, &[], &mut problems);
        out.push(plain(
            "fmi2FreeInstance",
            Class::AllowedState,
            format!("called in {}", st.label()),
            "(void)",
            "(void)".into(),
            first_line(&lines),
            problems,
        ));
    }
    out
}

fn g_null_pointers() -> Vec<Case> {
    let mut out = vec![];
    let mut n = 0;
    for a in ACCS {
        for &st in access_states(a) {
            let (vr, val) = legal_var(a, st);
            let variants: [(&str, bool, usize, bool); 5] = [
                // (description, vr NULL, nvr, value NULL)
                ("vr = NULL, nvr = 1", true, 1, false),
                ("value = NULL, nvr = 1", false, 1, true),
                ("vr = value = NULL, nvr = 1", true, 1, true),
                ("vr = value = NULL, nvr = SIZE_MAX", true, usize::MAX, true),
                ("vr = value = NULL, nvr = 0 (legal)", true, 0, true),
            ];
            for (desc, vr_null, nvr, value_null) in variants {
                n += 1;
                let f = make(st, n % 2 == 0);
                let want = if nvr == 0 {
                    Want::ok(st.imp())
                } else {
                    // which of two NULL arrays is named first is not specified
                    let arg = match (vr_null, value_null) {
                        (true, true) => "argument `",
                        (true, false) => "`vr`",
                        _ => "`value`",
                    };
                    Want::error(&[arg, "must not be NULL"], "error state")
                };
                let vals = [val];
                out.push(check(&f, a.name(), Class::NullPointer, format!("{desc}, in {}", st.label()), want, || unsafe {
                    access(a, f.c, if vr_null { null() } else { &vr }, nvr, if value_null { None } else { Some(&vals) })
                }));
            }
        }
    }
    // fmi2SetDebugLogging categories
    let f = make(St::IM, false);
    out.push(check(
        &f,
        "fmi2SetDebugLogging",
        Class::NullPointer,
        "categories = NULL, nCategories = 1",
        Want::error(&["`categories`", "must not be NULL"], "error state"),
        || unsafe { fmi2SetDebugLogging(f.c, 1, 1, null()) },
    ));
    let f = make(St::IM, true);
    let cats = [null::<c_char>()];
    out.push(check(
        &f,
        "fmi2SetDebugLogging",
        Class::NullPointer,
        "categories[0] = NULL",
        Want::error(&["fmi2SetDebugLogging", "NULL"], "error state"),
        || unsafe { fmi2SetDebugLogging(f.c, 1, 1, cats.as_ptr()) },
    ));
    let f = make(St::IM, false);
    out.push(check(
        &f,
        "fmi2SetDebugLogging",
        Class::NullPointer,
        "categories = NULL, nCategories = 0 (legal: all categories)",
        Want::ok("InitializationMode"),
        || unsafe { fmi2SetDebugLogging(f.c, 1, 0, null()) },
    ));
    // NULL arrays of non-zero length: an error, no crash
    let f = make(St::SC, true);
    out.push(check(
        &f,
        "fmi2GetDirectionalDerivative",
        Class::NullPointer,
        "all arrays NULL, nUnknown = nKnown = 1",
        Want::error(&["fmi2GetDirectionalDerivative"], "error state"),
        || unsafe { fmi2GetDirectionalDerivative(f.c, null(), 1, null(), 1, null(), null_mut()) },
    ));
    let f = make(St::SC, false);
    out.push(check(
        &f,
        "fmi2SetRealInputDerivatives",
        Class::NullPointer,
        "all arrays NULL, nvr = 1",
        Want::error(&["fmi2SetRealInputDerivatives"], "error state"),
        || unsafe { fmi2SetRealInputDerivatives(f.c, null(), 1, null(), null()) },
    ));
    let f = make(St::SC, true);
    out.push(check(
        &f,
        "fmi2GetRealOutputDerivatives",
        Class::NullPointer,
        "all arrays NULL, nvr = 1",
        Want::error(&["fmi2GetRealOutputDerivatives"], "error state"),
        || unsafe { fmi2GetRealOutputDerivatives(f.c, null(), 1, null(), null_mut()) },
    ));
    // status functions with a NULL out pointer, in the states where they are legal
    for (i, &st) in [St::SC, St::SF, St::T].iter().enumerate() {
        type StatusCall = unsafe fn(fmi2Component, fmi2StatusKind) -> fmi2Status;
        let calls: [(&str, fmi2StatusKind, StatusCall); 5] = [
            ("fmi2GetStatus", DO_STEP_STATUS, |c, k| unsafe { fmi2GetStatus(c, k, null_mut()) }),
            ("fmi2GetRealStatus", LAST_SUCCESSFUL_TIME, |c, k| unsafe { fmi2GetRealStatus(c, k, null_mut()) }),
            ("fmi2GetIntegerStatus", DO_STEP_STATUS, |c, k| unsafe { fmi2GetIntegerStatus(c, k, null_mut()) }),
            ("fmi2GetBooleanStatus", TERMINATED_KIND, |c, k| unsafe { fmi2GetBooleanStatus(c, k, null_mut()) }),
            ("fmi2GetStringStatus", PENDING_STATUS, |c, k| unsafe { fmi2GetStringStatus(c, k, null_mut()) }),
        ];
        for (j, (name, kind, call)) in calls.into_iter().enumerate() {
            let f = make(st, (i + j) % 2 == 0);
            out.push(check(
                &f,
                name,
                Class::NullPointer,
                format!("value = NULL, in {}", st.label()),
                Want::error(&[name, "`value`", "must not be NULL"], "error state"),
                || unsafe { call(f.c, kind) },
            ));
        }
    }
    out
}

/// Value references the model description does not define.
fn unknown_vrs() -> Vec<(u32, &'static str)> {
    let ns = stations() as u32;
    let known: BTreeSet<u32> = vars().iter().map(|v| v.vr).collect();
    let max = *known.iter().max().unwrap();
    let list = vec![
        (0, "0 (below the first)"),
        (VR_HUB_GRAVITY + 3, "one past hub.gravity"),
        (VR_ROOT_FORCE - 1, "gap before root.force"),
        (VR_ROTOR_AZIMUTH - 1, "gap before rotor.azimuth"),
        (VR_ROTOR_GRAVITY + 3, "one past rotor.gravity"),
        (VR_SHAFT_MOMENT + 3, "one past shaft.moment"),
        (VR_PROJECTION - 1, "gap before the parameters"),
        (VR_REFERENCE + 1, "one past structure.reference"),
        (VR_STATIONS - 1, "gap before aero.count"),
        (VR_STATIONS + 1, "one past aero.count"),
        (STATION_BASE - 1, "one before the station block"),
        (STATION_BASE + OFF_AERO_SHAFT_NORMAL + 3, "unused offset 30 of station 1"),
        (STATION_BASE + STATION_STRIDE - 1, "unused offset 39 of station 1"),
        (max + 1, "one past the last (offset 30 of the last station)"),
        (STATION_BASE + STATION_STRIDE * ns, "station N+1, offset 0"),
        (STATION_BASE + STATION_STRIDE * ns + OFF_AERO_DISP, "station N+1, disp"),
        (0x7fff_ffff, "i32::MAX"),
        (0x8000_0000, "2^31"),
        (u32::MAX - 1, "u32::MAX - 1"),
        (u32::MAX, "u32::MAX (-1 as int)"),
    ];
    for (vr, d) in &list {
        assert!(!known.contains(vr), "{vr} ({d}) is a known value reference");
    }
    list
}

fn g_unknown_vr() -> Vec<Case> {
    let mut out = vec![];
    let mut n = 0;
    for a in ACCS {
        for (vr, d) in unknown_vrs() {
            n += 1;
            let f = make(St::IM, n % 2 == 0);
            let name = format!("value reference {vr}");
            out.push(check(
                &f,
                a.name(),
                Class::UnknownVr,
                format!("vr {vr} ({d}), in initializationMode"),
                Want::error(&[name.as_str()], "error state"),
                || unsafe { access(a, f.c, &vr, 1, Some(&[0.0])) },
            ));
        }
        // in the other legal states, for the extreme references
        for &st in access_states(a).iter().filter(|s| **s != St::IM) {
            for vr in [u32::MAX, STATION_BASE + STATION_STRIDE * stations() as u32] {
                n += 1;
                let f = make(st, n % 2 == 0);
                let name = format!("value reference {vr}");
                out.push(check(
                    &f,
                    a.name(),
                    Class::UnknownVr,
                    format!("vr {vr}, in {}", st.label()),
                    Want::error(&[name.as_str()], "error state"),
                    || unsafe { access(a, f.c, &vr, 1, Some(&[0.0])) },
                ));
            }
        }
        // an unknown reference after a valid one
        let (good, val) = legal_var(a, St::IM);
        let vrs = [good, u32::MAX];
        n += 1;
        let f = make(St::IM, n % 2 == 0);
        let name = format!("value reference {}", u32::MAX);
        let want = if a.fam() == Fam::String {
            // no String variables: the first reference is already refused
            Want::error(&[format!("value reference {good}")], "error state")
        } else {
            Want::error(&[name.as_str()], "error state")
        };
        out.push(check(&f, a.name(), Class::UnknownVr, format!("[{good}, u32::MAX], in initializationMode"), want, || unsafe {
            access(a, f.c, vrs.as_ptr(), 2, Some(&[val, val]))
        }));
    }
    out
}

fn g_wrong_type() -> Vec<Case> {
    let mut out = vec![];
    let mut n = 0;
    for v in vars() {
        for a in ACCS.iter().copied().filter(|a| a.fam() != v.fam) {
            n += 1;
            let f = make(St::IM, n % 2 == 0);
            let name = format!("value reference {}", v.vr);
            let val = [1.0];
            out.push(check(
                &f,
                a.name(),
                Class::WrongType,
                format!("{:?} `{}` (vr {}), in initializationMode", v.fam, v.name, v.vr),
                Want::error(&[name.as_str()], "error state"),
                || unsafe { access(a, f.c, &v.vr, 1, Some(&val)) },
            ));
        }
    }
    out
}

fn g_causality() -> Vec<Case> {
    let mut out = vec![];
    let mut n = 0;
    for v in vars() {
        let a = setter(v.fam);
        let val = [start_value(&v)];
        match (v.causality, v.variability) {
            // outputs (initial = calculated) and calculated parameters can never be set
            ("output", _) | ("calculatedParameter", _) => {
                for st in [St::I, St::IM, St::SC] {
                    n += 1;
                    let f = make(st, n % 2 == 0);
                    let vrn = format!("value reference {}", v.vr);
                    out.push(check(
                        &f,
                        a.name(),
                        Class::Causality,
                        format!("set {} `{}`, in {}", v.causality, v.name, st.label()),
                        Want::error(&[v.name.as_str(), vrn.as_str(), "cannot be set"], "error state"),
                        || unsafe { access(a, f.c, &v.vr, 1, Some(&val)) },
                    ));
                }
            }
            // fixed parameters: before initialisation ends only (start value: legal there)
            ("parameter", "fixed") => {
                for st in [St::I, St::IM] {
                    n += 1;
                    let f = make(st, n % 2 == 0);
                    out.push(check(
                        &f,
                        a.name(),
                        Class::Causality,
                        format!("set fixed parameter `{}` = start, in {} (legal)", v.name, st.label()),
                        Want::ok(st.imp()),
                        || unsafe { access(a, f.c, &v.vr, 1, Some(&val)) },
                    ));
                }
                n += 1;
                let f = make(St::SC, n % 2 == 0);
                out.push(check(
                    &f,
                    a.name(),
                    Class::Causality,
                    format!("set fixed parameter `{}`, in stepComplete", v.name),
                    Want::error(&[v.name.as_str(), "fixed parameter"], "error state"),
                    || unsafe { access(a, f.c, &v.vr, 1, Some(&val)) },
                ));
            }
            // inputs: legal in initializationMode and stepComplete (one per variable and
            // station for the first station; the NaN sweep covers every input)
            ("input", _) => {
                if v.vr < STATION_BASE + STATION_STRIDE {
                    for st in [St::IM, St::SC] {
                        n += 1;
                        let f = make(st, n % 2 == 0);
                        out.push(check(
                            &f,
                            a.name(),
                            Class::Causality,
                            format!("set input `{}` = start, in {} (legal)", v.name, st.label()),
                            Want::ok(st.imp()),
                            || unsafe { access(a, f.c, &v.vr, 1, Some(&val)) },
                        ));
                    }
                }
            }
            other => panic!("unexpected causality/variability {other:?} of {}", v.name),
        }
    }
    // the independent variable: this model description declares none (no `time` variable)
    assert!(vars().iter().all(|v| v.causality != "independent"));
    out
}

fn g_non_finite() -> Vec<Case> {
    let mut out = vec![];
    let mut n = 0;
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for v in vars().into_iter().filter(|v| v.fam == Fam::Real && (v.causality == "input" || v.causality == "parameter")) {
        let states: &[St] = if v.causality == "input" { &[St::IM, St::SC] } else { &[St::I, St::IM] };
        for &st in states {
            for x in bad {
                n += 1;
                let f = make(st, n % 2 == 0);
                let mut case = check(
                    &f,
                    "fmi2SetReal",
                    Class::NonFinite,
                    format!("`{}` = {}, in {}", v.name, fmt_f(x), st.label()),
                    Want::error(&[v.name.as_str(), "finite"], "error state"),
                    || f.set_real(v.vr, x),
                );
                // refused, so not applied: the start value is still there (GetReal is legal
                // in the error state)
                let (s, got) = f.get_real_status(v.vr);
                if s != fmi2OK || got != start_value(&v) {
                    case.problems.push(format!(
                        "read back {} = {} (status {}), the start value is {}",
                        v.name,
                        got,
                        sname(s),
                        start_value(&v)
                    ));
                }
                out.push(case);
            }
        }
    }
    // startTime
    for x in bad {
        n += 1;
        let f = make(St::I, n % 2 == 0);
        out.push(check(
            &f,
            "fmi2SetupExperiment",
            Class::NonFinite,
            format!("startTime = {}", fmt_f(x)),
            Want::error(&["fmi2SetupExperiment", "startTime"], "error state"),
            || unsafe { fmi2SetupExperiment(f.c, 0, 0.0, x, 0, 0.0) },
        ));
    }
    // fmi2DoStep arguments
    for x in bad {
        for (what, t, h) in [("communicationStepSize", 0.0, x), ("currentCommunicationPoint", x, 1e-3)] {
            n += 1;
            let f = make(St::SC, n % 2 == 0);
            let before = f.get_real_status(VR_TIP_DISP + 2);
            let mut case = check(
                &f,
                "fmi2DoStep",
                Class::NonFinite,
                format!("{what} = {}", fmt_f(x)),
                Want::error(&["fmi2DoStep", what], "error state"),
                || unsafe { fmi2DoStep(f.c, t, h, 0) },
            );
            // the error state allows the getters (not fmi2GetRealStatus): nothing was stepped
            let after = f.get_real_status(VR_TIP_DISP + 2);
            if after != before {
                case.problems.push(format!("tip displacement {after:?} after a refused step, {before:?} before"));
            }
            out.push(case);
        }
    }
    out
}

fn g_range() -> Vec<Case> {
    let mut out = vec![];
    let mut n = 0;
    let mut one = |out: &mut Vec<Case>, a: Acc, vr: u32, name: &str, x: f64, legal: bool, read_back: Option<f64>| {
        n += 1;
        let f = make(St::IM, n % 2 == 0);
        let want = if legal { Want::ok("InitializationMode") } else { Want::error(&[name], "error state") };
        let desc = format!("`{name}` = {}{}", fmt_f(x), if legal { " (legal)" } else { "" });
        let mut case = check(&f, a.name(), Class::Range, desc, want, || unsafe { access(a, f.c, &vr, 1, Some(&[x])) });
        if let (false, Some(start)) = (legal, read_back) {
            let (s, got) = f.get_real_status(vr);
            if s != fmi2OK || got != start {
                case.problems.push(format!("read back {got} (status {}), the start value is {start}", sname(s)));
            }
        }
        out.push(case);
    };
    // solver.h_max: the largest internal step, > 0
    for x in [0.0, -0.0, -1e-3, -1e300, f64::MIN] {
        one(&mut out, Acc::SetReal, VR_H_MAX, "solver.h_max", x, false, Some(1e-3));
    }
    one(&mut out, Acc::SetReal, VR_H_MAX, "solver.h_max", 1e-6, true, None);
    // solver.rho_inf: a spectral radius, in [0, 1]
    for x in [-1e-12, -1.0, 1.0 + 1e-12, 2.0, 1e300, -1e300, f64::MAX] {
        one(&mut out, Acc::SetReal, VR_RHO_INF, "solver.rho_inf", x, false, Some(0.8));
    }
    for x in [0.0, 1.0] {
        one(&mut out, Acc::SetReal, VR_RHO_INF, "solver.rho_inf", x, true, None);
    }
    // structure.damping_scale: a factor on the damping, >= 0 (0: undamped)
    for x in [-1e-300, -1.0, -1e300, f64::MIN] {
        one(&mut out, Acc::SetReal, VR_DAMPING_SCALE, "structure.damping_scale", x, false, Some(1.0));
    }
    one(&mut out, Acc::SetReal, VR_DAMPING_SCALE, "structure.damping_scale", 0.0, true, None);
    // enumerations: the items of <TypeDefinitions> are 1 and 2
    for (vr, name) in
        [(VR_PROJECTION, "inertial_loads"), (VR_INITIAL_STATE, "initial_state"), (VR_GEOMETRIC_STIFFNESS, "structure.geometric_stiffness")]
    {
        for x in [0.0, 3.0, -1.0, i32::MIN as f64, i32::MAX as f64] {
            one(&mut out, Acc::SetInteger, vr, name, x, false, None);
        }
        for x in [1.0, 2.0] {
            one(&mut out, Acc::SetInteger, vr, name, x, true, None);
        }
    }
    // solver.modes: at least 1 ...
    for x in [0.0, -1.0, i32::MIN as f64] {
        one(&mut out, Acc::SetInteger, VR_MODES, "solver.modes", x, false, None);
    }
    // ... and at most the model's DOF count, "checked when the model is built"
    n += 1;
    let f = make(St::IM, n % 2 == 0);
    unsafe {
        req("modal = true", fmi2SetBoolean(f.c, &VR_MODAL, 1, &1), fmi2OK, &f);
    }
    out.push(check(
        &f,
        "fmi2SetInteger",
        Class::Range,
        "`solver.modes` = i32::MAX with modal (legal until the model is built)",
        Want::ok("InitializationMode"),
        || unsafe { fmi2SetInteger(f.c, &VR_MODES, 1, &i32::MAX) },
    ));
    out.push(check(
        &f,
        "fmi2ExitInitializationMode",
        Class::Range,
        "after `solver.modes` = i32::MAX with modal",
        Want::error(&["modes"], "error state"),
        || unsafe { fmi2ExitInitializationMode(f.c) },
    ));
    // fmi2DoStep: the step size must be positive, the communication point the FMU's time
    for (desc, t, h, what) in [
        ("communicationStepSize = 0", 0.0, 0.0, "communicationStepSize"),
        ("communicationStepSize = -0", 0.0, -0.0, "communicationStepSize"),
        ("communicationStepSize = -1 ms", 0.0, -1e-3, "communicationStepSize"),
        ("communicationStepSize = -1e300", 0.0, -1e300, "communicationStepSize"),
        ("communicationStepSize = subnormal negative", 0.0, -5e-324, "communicationStepSize"),
        ("currentCommunicationPoint 0.5 s ahead", 0.5, 1e-3, "currentCommunicationPoint"),
        ("currentCommunicationPoint 1 ms behind", -1e-3, 1e-3, "currentCommunicationPoint"),
        ("currentCommunicationPoint 1e300", 1e300, 1e-3, "currentCommunicationPoint"),
    ] {
        n += 1;
        let f = make(St::SC, n % 2 == 0);
        let before = f.get_real_status(VR_TIP_DISP + 2);
        let mut case = check(&f, "fmi2DoStep", Class::Range, desc, Want::error(&["fmi2DoStep", what], "error state"), || unsafe {
            fmi2DoStep(f.c, t, h, 0)
        });
        let after = f.get_real_status(VR_TIP_DISP + 2);
        if after != before {
            case.problems.push(format!("tip displacement {after:?} after a refused step, {before:?} before"));
        }
        out.push(case);
    }
    // fmi2SetDebugLogging: categories must be those of <LogCategories>
    for (i, cat) in ["logNope", "", "LOGALL", "logStatusError "].iter().enumerate() {
        let f = make(St::SC, i % 2 == 0);
        let c = CString::new(*cat).unwrap();
        let p = [c.as_ptr()];
        let frag = format!("`{cat}`");
        out.push(check(
            &f,
            "fmi2SetDebugLogging",
            Class::Args,
            format!("unknown category {cat:?}"),
            Want::error(&["fmi2SetDebugLogging", frag.as_str()], "error state"),
            || unsafe { fmi2SetDebugLogging(f.c, 1, 1, p.as_ptr()) },
        ));
    }
    let f = make(St::SC, false);
    let owned: Vec<CString> = LOG_CATEGORIES.iter().map(|(c, _)| CString::new(*c).unwrap()).collect();
    let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
    out.push(check(&f, "fmi2SetDebugLogging", Class::Args, "every declared category (legal)", Want::ok("StepComplete"), || unsafe {
        fmi2SetDebugLogging(f.c, 1, ptrs.len(), ptrs.as_ptr())
    }));
    let f = make(St::SC, true);
    let bad = [0xffu8, 0xfe, 0];
    let p = [bad.as_ptr() as *const c_char];
    out.push(check(
        &f,
        "fmi2SetDebugLogging",
        Class::Args,
        "category not UTF-8",
        Want::error(&["fmi2SetDebugLogging"], "error state"),
        || unsafe { fmi2SetDebugLogging(f.c, 1, 1, p.as_ptr()) },
    ));
    out
}

/// Field offsets of the state bytes (src/fmi/state.rs: magic "FFRBLADE" | version u32 |
/// GUID hash u64 | stations u32 | params | state u8 | start time f64 | time f64 | inputs f64
/// | has-sim u8 | m u32 | x, v, a | checksum u64). The state byte is found by comparing the
/// bytes of one instance before and after fmi2Terminate.
struct Layout {
    state: usize,
}

/// Loads state bytes that must be refused (by fmi2DeSerializeFMUstate or, if that accepts
/// them, by fmi2SetFMUstate): which function refused them, its status, the log lines, and the
/// problems found (not fmi2Error, or a log line that does not name `fragment`).
fn load_refused(f: &Fmu, bytes: &[u8], fragment: &str) -> (&'static str, fmi2Status, Vec<Line>, Vec<String>) {
    let m = f.mark();
    let mut st: fmi2FMUstate = null_mut();
    let sd = unsafe { fmi2DeSerializeFMUstate(f.c, bytes.as_ptr() as *const c_char, bytes.len(), &mut st) };
    let (refused_by, s) =
        if sd == fmi2OK { ("fmi2SetFMUstate", unsafe { fmi2SetFMUstate(f.c, st) }) } else { ("fmi2DeSerializeFMUstate", sd) };
    let lines = f.since(m);
    if !st.is_null() {
        unsafe { fmi2FreeFMUstate(f.c, &mut st) };
    }
    let mut problems = vec![];
    if s != fmi2Error {
        problems.push(format!("{refused_by} returned {}, expected Error", sname(s)));
    }
    check_log(&lines, s, f.logging, &[fragment.to_string()], &mut problems);
    (refused_by, s, lines, problems)
}

fn fix_checksum(b: &mut [u8]) {
    let body = b.len() - 8;
    let sum = config::fnv1a(0xcbf2_9ce4_8422_2325, &b[..body]);
    b[body..].copy_from_slice(&sum.to_le_bytes());
}

fn snapshot(f: &Fmu) -> Vec<u8> {
    let r = resources(f);
    let b = r.bytes.clone();
    release(f, r);
    b
}

fn g_state_data() -> Vec<Case> {
    let mut out = vec![];
    // good bytes: stepComplete after one step at 30 rad/s
    let src = make(St::SC, false);
    req("omega", src.set_real(VR_HUB_OMEGA + 2, 30.0), fmi2OK, &src);
    req("step", unsafe { fmi2DoStep(src.c, 0.0, 1e-3, 0) }, fmi2OK, &src);
    let good = snapshot(&src);
    req("terminate", unsafe { fmi2Terminate(src.c) }, fmi2OK, &src);
    let term = snapshot(&src);
    let diff: Vec<usize> = (0..good.len() - 8).filter(|&i| good[i] != term[i]).collect();
    assert_eq!(diff.len(), 1, "the state code is one byte: {diff:?}");
    let lay = Layout { state: diff[0] };
    let ns = stations();
    // the packed inputs, then the rotor-mode inputs
    let n_inputs = 12 + 6 * ns + ROTOR_INPUTS;
    let start_off = lay.state + 1;
    let time_off = start_off + 8;
    let inputs_off = time_off + 8;
    let has_sim_off = inputs_off + 8 * n_inputs;
    let m_off = has_sim_off + 1;
    assert_eq!(&good[time_off..time_off + 8], &1e-3f64.to_le_bytes(), "time field");
    assert_eq!(good[has_sim_off], 1, "has-sim flag");
    let n = good.len();

    // garbage, truncated, corrupt, foreign
    let mut bad: Vec<(String, Vec<u8>)> = vec![];
    for k in [1usize, 7, 8, 19, 20, 24, lay.state, lay.state + 1, has_sim_off, m_off, n / 2, n - 9, n - 8, n - 1] {
        bad.push((format!("truncated to {k} of {n} bytes"), good[..k].to_vec()));
    }
    bad.push(("n zero bytes".into(), vec![0; n]));
    bad.push(("n 0xFF bytes".into(), vec![0xff; n]));
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let mut rnd = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 24) as u8
    };
    bad.push(("n pseudo-random bytes".into(), (0..n).map(|_| rnd()).collect()));
    let mut m = good.clone();
    m[8..].iter_mut().for_each(|b| *b = rnd());
    bad.push(("magic + pseudo-random bytes".into(), m));
    bad.push(("the magic alone".into(), b"FFRBLADE".to_vec()));
    for i in [0usize, 7, 8, 12, 20, 24, 30, lay.state, time_off, inputs_off, has_sim_off, m_off, n / 2, n - 9, n - 1] {
        for bit in [0x01u8, 0x80] {
            let mut b = good.clone();
            b[i] ^= bit;
            bad.push((format!("byte {i} ^ {bit:#04x}"), b));
        }
    }
    let mut b = good.clone();
    b.push(0);
    bad.push(("one trailing byte".into(), b));
    let mut b = good.clone();
    b.extend_from_slice(&good);
    bad.push(("the state twice".into(), b));
    // well-formed (checksum fixed) but wrong contents
    let fixed = |desc: &str, edit: &dyn Fn(&mut Vec<u8>)| -> (String, Vec<u8>) {
        let mut b = good.clone();
        edit(&mut b);
        fix_checksum(&mut b);
        (format!("{desc} (checksum fixed)"), b)
    };
    bad.push(fixed("version 6 (an unknown future version)", &|b| b[8..12].copy_from_slice(&6u32.to_le_bytes())));
    bad.push(fixed("version 3 (before the aero-frame parameter)", &|b| b[8..12].copy_from_slice(&3u32.to_le_bytes())));
    bad.push(fixed("version 2 (before the rotor-mode inputs)", &|b| b[8..12].copy_from_slice(&2u32.to_le_bytes())));
    bad.push(fixed("GUID hash of another FMU", &|b| b[12] ^= 1));
    bad.push(fixed("stations + 1", &|b| b[20..24].copy_from_slice(&(ns as u32 + 1).to_le_bytes())));
    bad.push(fixed("stations 0", &|b| b[20..24].copy_from_slice(&0u32.to_le_bytes())));
    bad.push(fixed("params all 0xFF", &|b| b[24..lay.state].iter_mut().for_each(|x| *x = 0xff)));
    bad.push(fixed("params all 0", &|b| b[24..lay.state].iter_mut().for_each(|x| *x = 0)));
    for code in [0u8, 7, 255] {
        bad.push(fixed(&format!("state code {code}"), &|b| b[lay.state] = code));
    }
    bad.push(fixed("start time NaN", &|b| b[start_off..start_off + 8].copy_from_slice(&f64::NAN.to_le_bytes())));
    bad.push(fixed("time +inf", &|b| b[time_off..time_off + 8].copy_from_slice(&f64::INFINITY.to_le_bytes())));
    bad.push(fixed("input 1 NaN", &|b| b[inputs_off..inputs_off + 8].copy_from_slice(&f64::NAN.to_le_bytes())));
    bad.push(fixed("last input -inf", &|b| b[has_sim_off - 8..has_sim_off].copy_from_slice(&f64::NEG_INFINITY.to_le_bytes())));
    bad.push(fixed("has-sim flag 2", &|b| b[has_sim_off] = 2));
    bad.push(fixed("has-sim flag 0 with coordinates following", &|b| b[has_sim_off] = 0));
    bad.push(fixed("coordinate count 0", &|b| b[m_off..m_off + 4].copy_from_slice(&0u32.to_le_bytes())));
    bad.push(fixed("coordinate count + 1", &|b| {
        let m = u32::from_le_bytes(b[m_off..m_off + 4].try_into().unwrap());
        b[m_off..m_off + 4].copy_from_slice(&(m + 1).to_le_bytes())
    }));
    bad.push(fixed("coordinate count u32::MAX", &|b| b[m_off..m_off + 4].copy_from_slice(&u32::MAX.to_le_bytes())));
    bad.push(fixed("a coordinate NaN", &|b| b[m_off + 4..m_off + 12].copy_from_slice(&f64::NAN.to_le_bytes())));
    bad.push(fixed("last coordinate +inf", &|b| {
        let e = b.len() - 8;
        b[e - 8..e].copy_from_slice(&f64::INFINITY.to_le_bytes())
    }));
    bad.push(fixed("one trailing byte", &|b| b.insert(b.len() - 8, 0)));
    bad.push(fixed("one byte short", &|b| {
        b.remove(b.len() - 9);
    }));

    for (i, (desc, bytes)) in bad.iter().enumerate() {
        // in instantiated (cheap) and, for every third, in stepComplete
        let states: &[St] = if i % 3 == 0 { &[St::I, St::SC] } else { &[St::I] };
        for &st in states {
            let f = make(st, i % 2 == 0);
            let mut out_state: fmi2FMUstate = null_mut();
            let mut case = check(
                &f,
                "fmi2DeSerializeFMUstate",
                Class::StateData,
                format!("{desc}, in {}", st.label()),
                Want::error(&["fmi2DeSerializeFMUstate"], "error state"),
                || unsafe { fmi2DeSerializeFMUstate(f.c, bytes.as_ptr() as *const c_char, bytes.len(), &mut out_state) },
            );
            if !out_state.is_null() {
                case.problems.push("refused bytes still produced an FMUstate".into());
                unsafe { fmi2FreeFMUstate(f.c, &mut out_state) };
            }
            out.push(case);
        }
    }
    // empty and NULL
    let f = make(St::SC, true);
    let mut s: fmi2FMUstate = null_mut();
    out.push(check(
        &f,
        "fmi2DeSerializeFMUstate",
        Class::StateData,
        "serializedState = NULL, size = 0 (empty)",
        Want::error(&["fmi2DeSerializeFMUstate"], "error state"),
        || unsafe { fmi2DeSerializeFMUstate(f.c, null(), 0, &mut s) },
    ));
    let f = make(St::SC, false);
    out.push(check(
        &f,
        "fmi2DeSerializeFMUstate",
        Class::StateData,
        "valid pointer, size = 0 (empty)",
        Want::error(&["fmi2DeSerializeFMUstate"], "error state"),
        || unsafe { fmi2DeSerializeFMUstate(f.c, good.as_ptr() as *const c_char, 0, &mut s) },
    ));
    let f = make(St::SC, true);
    out.push(check(
        &f,
        "fmi2DeSerializeFMUstate",
        Class::StateData,
        "serializedState = NULL, size = n",
        Want::error(&["`serializedState`", "NULL"], "error state"),
        || unsafe { fmi2DeSerializeFMUstate(f.c, null(), n, &mut s) },
    ));
    let f = make(St::SC, false);
    out.push(check(
        &f,
        "fmi2DeSerializeFMUstate",
        Class::StateData,
        "FMUstate out pointer = NULL",
        Want::error(&["fmi2DeSerializeFMUstate", "FMUstate", "NULL"], "error state"),
        || unsafe { fmi2DeSerializeFMUstate(f.c, good.as_ptr() as *const c_char, n, null_mut()) },
    ));
    assert!(s.is_null());
    // the good bytes: legal, in every state but one that does not fit
    for (i, &st) in STATES.iter().enumerate() {
        let f = make(st, i % 2 == 0);
        let mut s: fmi2FMUstate = null_mut();
        out.push(check(
            &f,
            "fmi2DeSerializeFMUstate",
            Class::StateData,
            format!("good bytes, in {} (legal)", st.label()),
            Want::ok(st.imp()),
            || unsafe { fmi2DeSerializeFMUstate(f.c, good.as_ptr() as *const c_char, n, &mut s) },
        ));
        out.push(check(
            &f,
            "fmi2SetFMUstate",
            Class::StateData,
            format!("deserialized good bytes, in {} (legal: restores stepComplete)", st.label()),
            Want::ok("StepComplete"),
            || unsafe { fmi2SetFMUstate(f.c, s) },
        ));
        let (st2, t) = f.last_time();
        let mut case = check(
            &f,
            "fmi2DoStep",
            Class::StateData,
            format!("after restoring good bytes, in {}", st.label()),
            Want::ok("StepComplete"),
            || unsafe { fmi2DoStep(f.c, 1e-3, 1e-3, 0) },
        );
        if st2 != fmi2OK || t != 1e-3 {
            case.problems.push(format!("restored time {t} (status {}), expected 1 ms", sname(st2)));
        }
        out.push(case);
        unsafe { fmi2FreeFMUstate(f.c, &mut s) };
    }

    // the other state functions
    for (i, &st) in [St::I, St::SC, St::SF, St::T].iter().enumerate() {
        let lg = i % 2 == 0;
        let f = make(st, lg);
        out.push(check(
            &f,
            "fmi2GetFMUstate",
            Class::StateData,
            format!("FMUstate = NULL, in {}", st.label()),
            Want::error(&["fmi2GetFMUstate", "FMUstate", "NULL"], "error state"),
            || unsafe { fmi2GetFMUstate(f.c, null_mut()) },
        ));
        let f = make(st, !lg);
        out.push(check(
            &f,
            "fmi2SetFMUstate",
            Class::StateData,
            format!("FMUstate = NULL, in {}", st.label()),
            Want::error(&["FMUstate", "NULL"], "error state"),
            || unsafe { fmi2SetFMUstate(f.c, null_mut()) },
        ));
        let f = make(st, lg);
        out.push(check(
            &f,
            "fmi2FreeFMUstate",
            Class::StateData,
            format!("FMUstate pointer = NULL is ignored, in {}", st.label()),
            Want::ok(st.imp()),
            || unsafe { fmi2FreeFMUstate(f.c, null_mut()) },
        ));
        let mut s: fmi2FMUstate = null_mut();
        out.push(check(
            &f,
            "fmi2FreeFMUstate",
            Class::StateData,
            format!("*FMUstate = NULL is ignored, in {}", st.label()),
            Want::ok(st.imp()),
            || unsafe { fmi2FreeFMUstate(f.c, &mut s) },
        ));
        // freed twice through the same variable: the first free sets it to NULL
        let f = make(st, !lg);
        let mut s: fmi2FMUstate = null_mut();
        req("get", unsafe { fmi2GetFMUstate(f.c, &mut s) }, fmi2OK, &f);
        let mut case =
            check(&f, "fmi2FreeFMUstate", Class::StateData, format!("free, in {} (legal)", st.label()), Want::ok(st.imp()), || unsafe {
                fmi2FreeFMUstate(f.c, &mut s)
            });
        if !s.is_null() {
            case.problems.push("*FMUstate is not NULL after the free".into());
            s = null_mut();
        }
        out.push(case);
        out.push(check(
            &f,
            "fmi2FreeFMUstate",
            Class::StateData,
            format!("the same variable freed again, in {}", st.label()),
            Want::ok(st.imp()),
            || unsafe { fmi2FreeFMUstate(f.c, &mut s) },
        ));
        // fmi2GetFMUstate into a variable holding a state: the state is overwritten in place
        let f = make(st, lg);
        let mut s: fmi2FMUstate = null_mut();
        req("get", unsafe { fmi2GetFMUstate(f.c, &mut s) }, fmi2OK, &f);
        let before = s;
        let mut case = check(
            &f,
            "fmi2GetFMUstate",
            Class::StateData,
            format!("*FMUstate = a previous state, in {} (legal: overwritten)", st.label()),
            Want::ok(st.imp()),
            || unsafe { fmi2GetFMUstate(f.c, &mut s) },
        );
        if s != before {
            case.problems.push("a new FMUstate was allocated instead of overwriting the given one".into());
        }
        out.push(case);
        unsafe { fmi2FreeFMUstate(f.c, &mut s) };
        // size and serialisation
        let f = make(st, !lg);
        let mut r = resources(&f);
        let k = r.bytes.len();
        out.push(check(
            &f,
            "fmi2SerializedFMUstateSize",
            Class::StateData,
            format!("size = NULL, in {}", st.label()),
            Want::error(&["fmi2SerializedFMUstateSize", "`size`", "NULL"], "error state"),
            || unsafe { fmi2SerializedFMUstateSize(f.c, r.st, null_mut()) },
        ));
        release(&f, r);
        let f = make(st, lg);
        let mut sz = 0usize;
        out.push(check(
            &f,
            "fmi2SerializedFMUstateSize",
            Class::StateData,
            format!("FMUstate = NULL, in {}", st.label()),
            Want::error(&["FMUstate", "NULL"], "error state"),
            || unsafe { fmi2SerializedFMUstateSize(f.c, null_mut(), &mut sz) },
        ));
        let mut buf = vec![0u8; k.max(1)];
        let f = make(st, !lg);
        out.push(check(
            &f,
            "fmi2SerializeFMUstate",
            Class::StateData,
            format!("FMUstate = NULL, in {}", st.label()),
            Want::error(&["FMUstate", "NULL"], "error state"),
            || unsafe { fmi2SerializeFMUstate(f.c, null_mut(), buf.as_mut_ptr() as *mut c_char, k) },
        ));
        for (desc, size, null_buf) in [("serializedState = NULL", k, true), ("size = 0", 0, false), ("size one byte short", k - 1, false)] {
            let f = make(st, lg);
            r = resources(&f);
            let want = if null_buf {
                Want::error(&["serializedState", "NULL"], "error state")
            } else {
                Want::error(&["fmi2SerializeFMUstate", "bytes"], "error state")
            };
            out.push(check(&f, "fmi2SerializeFMUstate", Class::StateData, format!("{desc}, in {}", st.label()), want, || unsafe {
                fmi2SerializeFMUstate(f.c, r.st, if null_buf { null_mut() } else { buf.as_mut_ptr() as *mut c_char }, size)
            }));
            release(&f, r);
        }
        let f = make(st, lg);
        r = resources(&f);
        let mut sz = 0usize;
        let mut case = check(
            &f,
            "fmi2SerializedFMUstateSize",
            Class::StateData,
            format!("valid, in {} (legal)", st.label()),
            Want::ok(st.imp()),
            || unsafe { fmi2SerializedFMUstateSize(f.c, r.st, &mut sz) },
        );
        if sz != r.bytes.len() {
            case.problems.push(format!("size {sz}, the serialized state has {}", r.bytes.len()));
        }
        out.push(case);
        release(&f, r);
    }
    out
}

fn g_recovery() -> Vec<Case> {
    let mut out = vec![];
    // FMI 2.0 section 2.1.3, fmi2Error: "it can be tried to restart the simulation from a
    // formerly stored FMU state by calling fmi2SetFMUstate"
    type Fail = Box<dyn Fn(&Fmu) -> fmi2Status>;
    let fails: Vec<(&str, &str, &str, Fail)> = vec![
        ("fmi2SetReal", "hub.omega[1]", "a NaN input", Box::new(|f: &Fmu| f.set_real(VR_HUB_OMEGA, f64::NAN))),
        (
            "fmi2GetReal",
            "value reference 4294967295",
            "an unknown value reference",
            Box::new(|f: &Fmu| unsafe { access(Acc::GetReal, f.c, &u32::MAX, 1, Some(&[0.0])) }),
        ),
        ("fmi2DoStep", "fmi2DoStep", "a communication point mismatch", Box::new(|f: &Fmu| unsafe { fmi2DoStep(f.c, 7.0, 1e-3, 0) })),
        (
            "fmi2DeSerializeFMUstate",
            "fmi2DeSerializeFMUstate",
            "corrupt state bytes",
            Box::new(|f: &Fmu| unsafe {
                let mut s = null_mut();
                fmi2DeSerializeFMUstate(f.c, c"FFRBLADE garbage".as_ptr(), 16, &mut s)
            }),
        ),
    ];
    for (i, (func, named, desc, fail)) in fails.into_iter().enumerate() {
        let f = make(St::SC, i % 2 == 0);
        req("omega", f.set_real(VR_HUB_OMEGA + 2, 30.0), fmi2OK, &f);
        req("step", unsafe { fmi2DoStep(f.c, 0.0, 1e-3, 0) }, fmi2OK, &f);
        let mut saved: fmi2FMUstate = null_mut();
        req("get", unsafe { fmi2GetFMUstate(f.c, &mut saved) }, fmi2OK, &f);
        let (_, tip) = f.get_real_status(VR_TIP_DISP + 2);
        out.push(check(
            &f,
            func,
            Class::Recovery,
            format!("error by {desc}, in stepComplete with a saved state"),
            Want::error(&[named], "error state"),
            || fail(&f),
        ));
        out.push(check(
            &f,
            "fmi2SetFMUstate",
            Class::Recovery,
            format!("restore a saved state after {desc}"),
            Want::ok("StepComplete"),
            || unsafe { fmi2SetFMUstate(f.c, saved) },
        ));
        let mut case =
            check(&f, "fmi2DoStep", Class::Recovery, format!("step after restoring, after {desc}"), Want::ok("StepComplete"), || unsafe {
                fmi2DoStep(f.c, 1e-3, 1e-3, 0)
            });
        let g = make(St::SC, false);
        req("omega", g.set_real(VR_HUB_OMEGA + 2, 30.0), fmi2OK, &g);
        req("step", unsafe { fmi2DoStep(g.c, 0.0, 1e-3, 0) }, fmi2OK, &g);
        req("step", unsafe { fmi2DoStep(g.c, 1e-3, 1e-3, 0) }, fmi2OK, &g);
        let (a, b) = (f.get_real_status(VR_TIP_DISP + 2).1, g.get_real_status(VR_TIP_DISP + 2).1);
        if a != b || !tip.is_finite() {
            case.problems.push(format!("tip displacement {a} after the restored step, {b} without the error"));
        }
        out.push(case);
        unsafe { fmi2FreeFMUstate(f.c, &mut saved) };
    }
    // well-formed state bytes (valid checksum, every field in range) whose parameters cannot
    // build a model: the modal form with more modes than the model has coordinates. They must
    // be refused by fmi2DeSerializeFMUstate or fmi2SetFMUstate, and a good state restored
    // afterwards must leave nothing of them behind. The modal flag and the modes field are
    // found by comparing the bytes of two instances that differ in these parameters only.
    let a = make(St::IM, false);
    let b = make(St::IM, false);
    unsafe {
        req("modal", fmi2SetBoolean(b.c, &VR_MODAL, 1, &1), fmi2OK, &b);
        req("modes", fmi2SetInteger(b.c, &VR_MODES, 1, &7), fmi2OK, &b);
    }
    let (ba, bb) = (snapshot(&a), snapshot(&b));
    assert_eq!(ba.len(), bb.len());
    let diff: Vec<usize> = (0..ba.len() - 8).filter(|&i| ba[i] != bb[i]).collect();
    assert_eq!(diff.len(), 2, "modal flag and the low byte of modes: {diff:?}");
    let f = make(St::SC, true);
    req("omega", f.set_real(VR_HUB_OMEGA + 2, 30.0), fmi2OK, &f);
    req("step", unsafe { fmi2DoStep(f.c, 0.0, 1e-3, 0) }, fmi2OK, &f);
    let mut good: fmi2FMUstate = null_mut();
    req("get", unsafe { fmi2GetFMUstate(f.c, &mut good) }, fmi2OK, &f);
    let tip_before = f.get_real_status(VR_TIP_DISP + 2).1;
    let mut bytes = snapshot(&f);
    bytes[diff[0]] = bb[diff[0]];
    bytes[diff[1]] = 0xff; // 255 modes, more than the model's coordinates
    fix_checksum(&mut bytes);
    let (refused_by, s, lines, mut problems) = load_refused(&f, &bytes, "modes");
    let post = probe(&f);
    if post != "error state" {
        problems.push(format!("the instance is {post} afterwards, expected the error state"));
    }
    // nothing of the refused bytes may stick: parameters and outputs are those from before
    let mut modal_after = -1;
    unsafe { fmi2GetBoolean(f.c, &VR_MODAL, 1, &mut modal_after) };
    let tip_after = f.get_real_status(VR_TIP_DISP + 2).1;
    if modal_after != 0 || tip_after != tip_before {
        problems.push(format!("half applied: modal = {modal_after}, tip displacement {tip_after} (before: {tip_before})"));
    }
    out.push(Case {
        func: "fmi2SetFMUstate".into(),
        class: Class::StateData,
        desc: "well-formed state bytes with 255 modes in the modal form (refused by fmi2DeSerializeFMUstate or fmi2SetFMUstate)".into(),
        expected: "Error".into(),
        observed: format!("{} ({refused_by})", sname(s)),
        log: first_line(&lines),
        problems,
        deviation: None,
    });
    // the same on an instance without a simulator yet: bytes of a stepped modal instance
    // whose modes field says one more mode than its vectors have. The model builds, the
    // vectors do not fit: refused, and no simulator of the refused model may stay behind
    // (the outputs read afterwards are those of an instance that never had one)
    let src = make(St::IM, false);
    unsafe {
        req("modal", fmi2SetBoolean(src.c, &VR_MODAL, 1, &1), fmi2OK, &src);
        req("modes", fmi2SetInteger(src.c, &VR_MODES, 1, &7), fmi2OK, &src);
        req("exit", fmi2ExitInitializationMode(src.c), fmi2OK, &src);
        req("omega", src.set_real(VR_HUB_OMEGA + 2, 30.0), fmi2OK, &src);
        req("step", fmi2DoStep(src.c, 0.0, 1e-3, 0), fmi2OK, &src);
    }
    let mut bytes = snapshot(&src);
    bytes[diff[1]] = 8;
    fix_checksum(&mut bytes);
    let fresh = make(St::I, true);
    let (refused_by, s2, lines, mut problems) = load_refused(&fresh, &bytes, "coordinates");
    // reference: an instance that never had a simulator, terminated by an unrelated error
    let reference = make(St::I, false);
    req("NaN input", reference.set_real(VR_HUB_OMEGA, f64::NAN), fmi2Error, &reference);
    let (a, b) = (fresh.get_real_status(VR_TIP_DISP + 2), reference.get_real_status(VR_TIP_DISP + 2));
    let mut modal_after = -1;
    unsafe { fmi2GetBoolean(fresh.c, &VR_MODAL, 1, &mut modal_after) };
    if a != b || modal_after != 0 {
        problems.push(format!("half applied: modal = {modal_after}, tip displacement {a:?} (an instance without a model: {b:?})"));
    }
    out.push(Case {
        func: "fmi2SetFMUstate".into(),
        class: Class::StateData,
        desc: "state bytes whose vectors do not fit the model they name, on an instance without a simulator".into(),
        expected: "Error".into(),
        observed: format!("{} ({refused_by})", sname(s2)),
        log: first_line(&lines),
        problems,
        deviation: None,
    });
    out.push(check(
        &f,
        "fmi2SetFMUstate",
        Class::Recovery,
        "restore a saved state after refused model-less state bytes",
        Want::ok("StepComplete"),
        || unsafe { fmi2SetFMUstate(f.c, good) },
    ));
    let mut case = check(
        &f,
        "fmi2DoStep",
        Class::Recovery,
        "step after restoring, after refused model-less state bytes",
        Want::ok("StepComplete"),
        || unsafe { fmi2DoStep(f.c, 1e-3, 1e-3, 0) },
    );
    let g = make(St::SC, false);
    req("omega", g.set_real(VR_HUB_OMEGA + 2, 30.0), fmi2OK, &g);
    req("step", unsafe { fmi2DoStep(g.c, 0.0, 1e-3, 0) }, fmi2OK, &g);
    req("step", unsafe { fmi2DoStep(g.c, 1e-3, 1e-3, 0) }, fmi2OK, &g);
    let mut modal = -1;
    unsafe { fmi2GetBoolean(f.c, &VR_MODAL, 1, &mut modal) };
    let (x, y) = (f.get_real_status(VR_TIP_DISP + 2).1, g.get_real_status(VR_TIP_DISP + 2).1);
    if x != y || modal != 0 {
        case.problems.push(format!("after the restore: modal = {modal}, tip displacement {x}, {y} without the refused state"));
    }
    out.push(case);
    unsafe { fmi2FreeFMUstate(f.c, &mut good) };
    // fmi2Error: "... If not, fmi2FreeInstance or fmi2Reset must be called": Reset makes the
    // instance usable again
    let f = make(St::E, true);
    out.push(check(&f, "fmi2Reset", Class::Recovery, "after an error", Want::ok("Instantiated"), || unsafe { fmi2Reset(f.c) }));
    out.push(check(
        &f,
        "fmi2EnterInitializationMode",
        Class::Recovery,
        "after an error and fmi2Reset",
        Want::ok("InitializationMode"),
        || unsafe { fmi2EnterInitializationMode(f.c) },
    ));
    out.push(check(
        &f,
        "fmi2ExitInitializationMode",
        Class::Recovery,
        "after an error and fmi2Reset",
        Want::ok("StepComplete"),
        || unsafe { fmi2ExitInitializationMode(f.c) },
    ));
    out.push(check(&f, "fmi2DoStep", Class::Recovery, "after an error and fmi2Reset", Want::ok("StepComplete"), || unsafe {
        fmi2DoStep(f.c, 0.0, 1e-3, 0)
    }));
    // after a discarded step: restore, then step on
    let f = make(St::SC, false);
    req("omega", f.set_real(VR_HUB_OMEGA + 2, 44.4), fmi2OK, &f);
    req("step", unsafe { fmi2DoStep(f.c, 0.0, 1e-3, 0) }, fmi2OK, &f);
    let mut saved: fmi2FMUstate = null_mut();
    req("get", unsafe { fmi2GetFMUstate(f.c, &mut saved) }, fmi2OK, &f);
    for i in 0..stations() {
        req("force", f.set_real(aero_vr(i, OFF_AERO_FORCE, 2), 1e14), fmi2OK, &f);
    }
    out.push(check(
        &f,
        "fmi2DoStep",
        Class::Recovery,
        "diverging step (discarded)",
        Want::discard(&["fmi2DoStep", "discarded"], "StepFailed"),
        || unsafe { fmi2DoStep(f.c, 1e-3, 1e-3, 0) },
    ));
    let mut t = f64::NAN;
    let mut case =
        check(&f, "fmi2GetRealStatus", Class::Recovery, "fmi2LastSuccessfulTime after a discard", Want::ok("StepFailed"), || unsafe {
            fmi2GetRealStatus(f.c, LAST_SUCCESSFUL_TIME, &mut t)
        });
    if t != 1e-3 {
        case.problems.push(format!("last successful time {t}, expected 1 ms"));
    }
    out.push(case);
    let mut b = -1;
    let mut case = check(
        &f,
        "fmi2GetBooleanStatus",
        Class::Recovery,
        "fmi2Terminated after a discard",
        Want::ok_or_discard("StepFailed"),
        || unsafe { fmi2GetBooleanStatus(f.c, TERMINATED_KIND, &mut b) },
    );
    if b != -1 && b != 0 && b != 1 {
        case.problems.push(format!("fmi2Terminated value {b} is not a fmi2Boolean"));
    }
    out.push(case);
    out.push(check(&f, "fmi2SetFMUstate", Class::Recovery, "restore after a discard", Want::ok("StepComplete"), || unsafe {
        fmi2SetFMUstate(f.c, saved)
    }));
    for i in 0..stations() {
        req("force", f.set_real(aero_vr(i, OFF_AERO_FORCE, 2), 0.0), fmi2OK, &f);
    }
    out.push(check(&f, "fmi2DoStep", Class::Recovery, "step after restoring, after a discard", Want::ok("StepComplete"), || unsafe {
        fmi2DoStep(f.c, 1e-3, 1e-3, 0)
    }));
    unsafe { fmi2FreeFMUstate(f.c, &mut saved) };
    // after illegal call sequences the instance goes on as if they had not happened
    let f = make(St::I, true);
    out.push(check(
        &f,
        "fmi2DoStep",
        Class::Recovery,
        "illegal in instantiated",
        Want::error(&["fmi2DoStep", "Illegal call sequence"], "Instantiated"),
        || unsafe { fmi2DoStep(f.c, 0.0, 1e-3, 0) },
    ));
    out.push(check(
        &f,
        "fmi2ExitInitializationMode",
        Class::Recovery,
        "illegal in instantiated",
        Want::error(&["fmi2ExitInitializationMode", "Illegal call sequence"], "Instantiated"),
        || unsafe { fmi2ExitInitializationMode(f.c) },
    ));
    out.push(check(
        &f,
        "fmi2EnterInitializationMode",
        Class::Recovery,
        "after two illegal calls",
        Want::ok("InitializationMode"),
        || unsafe { fmi2EnterInitializationMode(f.c) },
    ));
    out.push(check(&f, "fmi2ExitInitializationMode", Class::Recovery, "after two illegal calls", Want::ok("StepComplete"), || unsafe {
        fmi2ExitInitializationMode(f.c)
    }));
    out.push(check(&f, "fmi2DoStep", Class::Recovery, "after two illegal calls", Want::ok("StepComplete"), || unsafe {
        fmi2DoStep(f.c, 0.0, 1e-3, 0)
    }));
    // logging switched off by fmi2SetDebugLogging: errors are still logged
    let mut f = make(St::SC, true);
    out.push(check(&f, "fmi2SetDebugLogging", Class::Recovery, "loggingOn = false, all categories", Want::ok("StepComplete"), || unsafe {
        fmi2SetDebugLogging(f.c, 0, 0, null())
    }));
    f.logging = false;
    out.push(check(
        &f,
        "fmi2SetReal",
        Class::Recovery,
        "NaN input after logging was switched off",
        Want::error(&["hub.omega[1]"], "error state"),
        || f.set_real(VR_HUB_OMEGA, f64::NAN),
    ));
    let mut f = make(St::SC, true);
    let cat = [c"logStatusError".as_ptr()];
    out.push(check(
        &f,
        "fmi2SetDebugLogging",
        Class::Recovery,
        "loggingOn = false for logStatusError",
        Want::ok("StepComplete"),
        || unsafe { fmi2SetDebugLogging(f.c, 0, 1, cat.as_ptr()) },
    ));
    f.logging = false;
    out.push(check(
        &f,
        "fmi2DoStep",
        Class::Recovery,
        "error after logStatusError was switched off",
        Want::error(&["fmi2DoStep"], "error state"),
        || unsafe { fmi2DoStep(f.c, 0.0, -1.0, 0) },
    ));
    out
}

// ------------------------------------------------------------------------------------------
// Known deviations from the standard / the documented behaviour
// ------------------------------------------------------------------------------------------

/// (function, case description, why). Remove an entry when src/ is fixed: the test fails on
/// an entry that passes.
const KNOWN_DEVIATIONS: &[(&str, &str, &str)] = &[];

// ------------------------------------------------------------------------------------------
// The sweep
// ------------------------------------------------------------------------------------------

#[test]
fn bad_input_sweep() {
    // warm the caches before the threads start
    let _ = (guid(), stations());
    type Group = fn() -> Vec<Case>;
    let groups: [(&str, Group); 12] = [
        ("platform", g_platform),
        ("instantiate", g_instantiate),
        ("null component", g_null_component),
        ("states", g_states),
        ("null pointers", g_null_pointers),
        ("unknown vr", g_unknown_vr),
        ("wrong type", g_wrong_type),
        ("causality", g_causality),
        ("non-finite", g_non_finite),
        ("range", g_range),
        ("state data", g_state_data),
        ("recovery", g_recovery),
    ];
    let t0 = std::time::Instant::now();
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get()).clamp(1, 4);
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, Vec<Case>)>> = Mutex::new(vec![]);
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some((_, g)) = groups.get(i) else { break };
                let cases = g();
                results.lock().unwrap().push((i, cases));
            });
        }
    });
    let mut results = results.into_inner().unwrap();
    results.sort_by_key(|(i, _)| *i);
    let mut cases: Vec<Case> = results.into_iter().flat_map(|(_, c)| c).collect();

    // known deviations
    let mut used = vec![false; KNOWN_DEVIATIONS.len()];
    for c in cases.iter_mut() {
        if let Some(k) = KNOWN_DEVIATIONS.iter().position(|(f, d, _)| *f == c.func && *d == c.desc) {
            c.deviation = Some(KNOWN_DEVIATIONS[k].2);
            used[k] = true;
        }
    }
    let stale: Vec<String> = KNOWN_DEVIATIONS.iter().zip(&used).filter(|(_, u)| !**u).map(|((f, d, _), _)| format!("{f} | {d}")).collect();

    // the enumerated table
    if std::env::var_os("FMI_BAD_INPUT_VERBOSE").is_some() {
        println!("\n| # | function | class | case | expected | observed | log | result |\n|---|---|---|---|---|---|---|---|");
        for (i, c) in cases.iter().enumerate() {
            let res = match (c.problems.is_empty(), c.deviation.is_some()) {
                (true, false) => "pass".to_string(),
                (false, true) => "XFAIL".to_string(),
                (true, true) => "XPASS".to_string(),
                (false, false) => format!("FAIL: {}", c.problems.join("; ")),
            };
            let class = CLASSES.iter().find(|(k, _)| *k == c.class).unwrap().1;
            println!(
                "| {} | {} | {class} | {} | {} | {} | {} | {res} |",
                i + 1,
                c.func,
                c.desc,
                c.expected,
                c.observed,
                c.log.replace('|', "/")
            );
        }
    }

    // summary: per function, counts per class
    let mut order: Vec<String> =
        vec!["fmi2GetTypesPlatform".into(), "fmi2GetVersion".into(), "fmi2Instantiate".into(), "fmi2FreeInstance".into()];
    order.extend(FUNCS.iter().map(|f| f.name().to_string()));
    for c in &cases {
        if !order.contains(&c.func) {
            order.push(c.func.clone());
        }
    }
    let mut head = String::from("| function |");
    let mut rule = String::from("|---|");
    for (_, l) in CLASSES {
        head.push_str(&format!(" {l} |"));
        rule.push_str("---:|");
    }
    head.push_str(" total | XFAIL | FAIL |");
    rule.push_str("---:|---:|---:|");
    println!("\nFMI 2.0 CS bad-input sweep: {} cases in {:.1} s\n\n{head}\n{rule}", cases.len(), t0.elapsed().as_secs_f64());
    let mut col_tot = [0usize; CLASSES.len()];
    for fname in &order {
        let mine: Vec<&Case> = cases.iter().filter(|c| &c.func == fname).collect();
        let mut row = format!("| {fname} |");
        for (k, (cl, _)) in CLASSES.iter().enumerate() {
            let n = mine.iter().filter(|c| c.class == *cl).count();
            col_tot[k] += n;
            row.push_str(&if n == 0 { " · |".to_string() } else { format!(" {n} |") });
        }
        let xfail = mine.iter().filter(|c| c.deviation.is_some() && !c.problems.is_empty()).count();
        let fail = mine.iter().filter(|c| c.deviation.is_none() && !c.problems.is_empty()).count();
        row.push_str(&format!(" {} | {xfail} | {fail} |", mine.len()));
        println!("{row}");
    }
    let mut row = String::from("| **all** |");
    for n in col_tot {
        row.push_str(&format!(" {n} |"));
    }
    let xfail_all: Vec<&Case> = cases.iter().filter(|c| c.deviation.is_some() && !c.problems.is_empty()).collect();
    let fail_all: Vec<&Case> = cases.iter().filter(|c| c.deviation.is_none() && !c.problems.is_empty()).collect();
    let xpass: Vec<&Case> = cases.iter().filter(|c| c.deviation.is_some() && c.problems.is_empty()).collect();
    row.push_str(&format!(" {} | {} | {} |", cases.len(), xfail_all.len(), fail_all.len()));
    println!("{row}");

    if !xfail_all.is_empty() {
        println!("\nKnown deviations (XFAIL, kept to the standard's / the documented expectation):");
        let mut reasons: Vec<&str> = vec![];
        for c in &xfail_all {
            if !reasons.contains(&c.deviation.unwrap()) {
                reasons.push(c.deviation.unwrap());
            }
        }
        for (k, why) in reasons.iter().enumerate() {
            println!("\n[{}] {why}", k + 1);
            for c in xfail_all.iter().filter(|c| c.deviation == Some(*why)) {
                println!(
                    "  - {} {}: expected {}, observed {}; {} [log: {}]",
                    c.func,
                    c.desc,
                    c.expected,
                    c.observed,
                    c.problems.join("; "),
                    c.log
                );
            }
        }
    }
    let mut msg = String::new();
    for c in &fail_all {
        msg.push_str(&format!(
            "\nFAIL {} | {} | expected {}, observed {} | {} | log: {}",
            c.func,
            c.desc,
            c.expected,
            c.observed,
            c.problems.join("; "),
            c.log
        ));
    }
    for c in &xpass {
        msg.push_str(&format!("\nXPASS {} | {}: conforms now, remove it from KNOWN_DEVIATIONS", c.func, c.desc));
    }
    for s in &stale {
        msg.push_str(&format!("\nSTALE KNOWN_DEVIATIONS entry (no such case): {s}"));
    }
    assert!(msg.is_empty(), "{} failing case(s) of {}:{msg}", fail_all.len() + xpass.len() + stale.len(), cases.len());
}
