//! Statuses, states and failures of the FMU, in one table.
//!
//! Every entry point starts with an allowed-state guard (a mask of [`State`]s, the masks
//! below follow the FMI 2.0 state table, §4.2.4) and ends in one place (`ffi::call`) that
//! turns a [`Failure`] into an fmi2Status and one log line. What happens to the instance
//! after a failure is decided by its [`Escalation`], never by its message text.

/// fmi2Status values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// States of the FMI 2.0 co-simulation state machine (bit flags for allowed-state masks).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    Instantiated = 1 << 1,
    InitializationMode = 1 << 2,
    StepComplete = 1 << 5,
    StepFailed = 1 << 7,
    Terminated = 1 << 9,
    /// The FMI "error" state, after an fmi2Error or fmi2Fatal: only fmi2Reset,
    /// fmi2FreeInstance, the FMU-state functions and the getters (for debugging) are allowed.
    Error = 1 << 10,
}

/// Any state.
pub const ANY: u32 = State::Instantiated as u32
    | State::InitializationMode as u32
    | State::StepComplete as u32
    | State::StepFailed as u32
    | State::Terminated as u32
    | State::Error as u32;
/// fmi2SetReal/Integer/Boolean/String, fmi2SetRealInputDerivatives.
pub const SET_INPUTS: u32 = State::Instantiated as u32 | State::InitializationMode as u32 | State::StepComplete as u32;
/// fmi2GetReal/Integer/Boolean/String, fmi2GetDirectionalDerivative.
pub const GET_VALUES: u32 = State::InitializationMode as u32
    | State::StepComplete as u32
    | State::StepFailed as u32
    | State::Terminated as u32
    | State::Error as u32;
/// fmi2GetRealOutputDerivatives.
pub const GET_DERIVATIVES: u32 = State::StepComplete as u32 | State::StepFailed as u32 | State::Terminated as u32 | State::Error as u32;
/// fmi2GetStatus and its typed variants.
pub const STATUS: u32 = State::StepComplete as u32 | State::StepFailed as u32 | State::Terminated as u32;
/// fmi2DoStep.
pub const DO_STEP: u32 = State::StepComplete as u32;
/// fmi2CancelStep: only while a step is pending, a state this FMU never enters.
pub const CANCEL_STEP: u32 = 0;
pub const INSTANTIATED: u32 = State::Instantiated as u32;
pub const INITIALIZATION: u32 = State::InitializationMode as u32;
/// fmi2Terminate.
pub const TERMINATE: u32 = State::StepComplete as u32 | State::StepFailed as u32;

/// What a failure does to the instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Escalation {
    /// The call was refused and changed nothing (an illegal call sequence, a discarded step).
    KeepState,
    /// The instance can no longer be trusted: it moves to the error state.
    ErrorState,
}

/// A failed call: its status, what it does to the instance, and the message to log.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    pub status: Status,
    pub escalation: Escalation,
    pub message: String,
}

impl Failure {
    /// fmi2Error; the instance moves to the error state.
    pub fn error(m: impl Into<String>) -> Failure {
        Failure { status: Status::Error, escalation: Escalation::ErrorState, message: m.into() }
    }
    /// fmi2Error for a call in a state that does not allow it; the state is kept.
    pub fn illegal_call(function: &str, state: State) -> Failure {
        let message = match state {
            State::Error => format!("{function}: Illegal call sequence (the instance is in the error state after an earlier fmi2Error or fmi2Fatal: only fmi2Reset, fmi2FreeInstance, the FMU-state functions and the getters are allowed)."),
            _ => format!("{function}: Illegal call sequence (the instance is {state:?})."),
        };
        Failure { status: Status::Error, escalation: Escalation::KeepState, message }
    }
    /// fmi2Warning: the call did what it was asked, and the log line says what to look at.
    pub fn warning(m: impl Into<String>) -> Failure {
        Failure { status: Status::Warning, escalation: Escalation::KeepState, message: m.into() }
    }
    /// fmi2Discard: the request could not be served, the instance is as it was.
    pub fn discard(m: impl Into<String>) -> Failure {
        Failure { status: Status::Discard, escalation: Escalation::KeepState, message: m.into() }
    }
    /// The same failure with a prefix on its message.
    pub fn context(mut self, prefix: &str) -> Failure {
        self.message = format!("{prefix}: {}", self.message);
        self
    }
}
