//! One FMU instance: the FMI 2.0 co-simulation state machine around the time integrator.
//! Safe Rust; the C boundary is in `ffi.rs`. Every operation returns `Result<_, Failure>`;
//! `ffi.rs` turns a failure into an fmi2Status and one log line.

use super::config::{self, FmuBlade};
use super::variables::{resolve, Resolved, Slot, FIXED_OUTPUTS, HUB_INPUTS};
use super::xml::LOG_CATEGORIES;
use crate::sim::{DynamicsError, DynamicsOptions, Form, InitialState, Inputs, Outputs, Simulator};
use crate::model::{Damping, ModelOptions, Projection};
use nalgebra::Vector3;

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
}

pub const ANY: u32 = State::Instantiated as u32 | State::InitializationMode as u32 | State::StepComplete as u32 | State::StepFailed as u32 | State::Terminated as u32;
pub const SET_INPUTS: u32 = State::Instantiated as u32 | State::InitializationMode as u32 | State::StepComplete as u32;
pub const GET_VALUES: u32 = State::InitializationMode as u32 | State::StepComplete as u32 | State::StepFailed as u32 | State::Terminated as u32;

/// A failed call: its status and the message to log.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    pub status: Status,
    pub message: String,
}

impl Failure {
    pub fn error(m: impl Into<String>) -> Failure {
        Failure { status: Status::Error, message: m.into() }
    }
}

type R<T> = Result<T, Failure>;

/// Log sink: (status, category, message).
pub type LogFn = Box<dyn Fn(Status, &str, &str) + Send>;

/// Solver and model parameters (FMI parameters, fixed after initialisation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    pub projection: Projection,
    pub h_max: f64,
    pub rho_inf: f64,
    pub modal: bool,
    pub modes: usize,
    pub damping_scale: f64,
    pub initial: InitialState,
}

impl Default for Params {
    fn default() -> Self {
        Params { projection: Projection::Complemented, h_max: 1e-3, rho_inf: 0.8, modal: false, modes: 20, damping_scale: 1.0, initial: InitialState::Steady }
    }
}

pub struct Instance {
    pub name: String,
    log: LogFn,
    pub logging_on: bool,
    categories: [bool; 5],
    pub state: State,
    pub fmu: FmuBlade,
    pub params: Params,
    pub start_time: f64,
    pub time: f64,
    pub inputs: Vec<f64>,
    outputs: Vec<f64>,
    outputs_valid: bool,
    pub sim: Option<Simulator>,
    sim_params: Option<Params>,
    sim_initialised: bool,
    io_in: Inputs,
    io_out: Outputs,
}

impl Instance {
    /// `resources`: the FMU's resources directory (None: embedded default blade).
    pub fn new(name: &str, guid: &str, resources: Option<&std::path::Path>, log: LogFn, logging_on: bool) -> R<Instance> {
        let fmu = config::load(resources).map_err(|e| Failure::error(format!("fmi2Instantiate: cannot load the blade: {e}")))?;
        if guid != fmu.guid {
            return Err(Failure::error(format!(
                "fmi2Instantiate: GUID {guid} does not match this FMU's {} (the modelDescription.xml belongs to another blade or station count)",
                fmu.guid
            )));
        }
        let ns = fmu.blade.aero.stations.len();
        let inst = Instance {
            name: name.to_string(),
            log,
            logging_on,
            categories: [true; 5],
            state: State::Instantiated,
            params: Params::default(),
            start_time: 0.0,
            time: 0.0,
            inputs: vec![0.0; HUB_INPUTS + 6 * ns],
            outputs: vec![0.0; FIXED_OUTPUTS + 9 * ns],
            outputs_valid: false,
            sim: None,
            sim_params: None,
            sim_initialised: false,
            io_in: Inputs::new(ns, Default::default()),
            io_out: Outputs::new(ns),
            fmu,
        };
        inst.debug(&format!("instantiated {} ({} aero stations, GUID {})", inst.fmu.blade.name, ns, inst.fmu.guid));
        Ok(inst)
    }

    pub fn stations(&self) -> usize {
        self.fmu.blade.aero.stations.len()
    }

    /// Logs a message of a status: discards, errors and fatal errors always (a host must learn
    /// why a call failed), warnings and information when logging is on for their category.
    pub fn log(&self, status: Status, message: &str) {
        let cat = match status {
            Status::Ok => "logAll",
            Status::Warning => "logStatusWarning",
            Status::Discard => "logStatusDiscard",
            Status::Error => "logStatusError",
            Status::Fatal => "logStatusFatal",
        };
        let idx = LOG_CATEGORIES.iter().position(|(c, _)| *c == cat).unwrap_or(4);
        if status >= Status::Discard || (self.logging_on && self.categories[idx]) {
            (self.log)(status, cat, message);
        }
    }

    fn debug(&self, m: &str) {
        self.log(Status::Ok, m);
    }

    /// The allowed-state guard every entry point starts with.
    pub fn allowed(&self, mask: u32, function: &str) -> R<()> {
        if self.state as u32 & mask == 0 {
            Err(Failure::error(format!("{function}: Illegal call sequence (the instance is {:?}).", self.state)))
        } else {
            Ok(())
        }
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> R<()> {
        self.logging_on = on;
        if categories.is_empty() {
            self.categories = [on; 5];
            return Ok(());
        }
        for c in categories {
            match LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                Some(i) => self.categories[i] = on,
                None => return Err(Failure::error(format!("fmi2SetDebugLogging: unknown log category `{c}`"))),
            }
        }
        Ok(())
    }

    pub fn setup_experiment(&mut self, start: f64) -> R<()> {
        if !start.is_finite() {
            return Err(Failure::error(format!("fmi2SetupExperiment: startTime {start} is not finite")));
        }
        self.start_time = start;
        self.time = start;
        Ok(())
    }

    pub fn enter_initialization(&mut self) -> R<()> {
        self.state = State::InitializationMode;
        Ok(())
    }

    fn options(params: &Params, nominal_speed: f64) -> DynamicsOptions {
        let p = params;
        DynamicsOptions {
            rho_inf: p.rho_inf,
            h_max: p.h_max,
            form: if p.modal { Form::Modal { modes: p.modes, reference_speed: nominal_speed } } else { Form::Nodal },
            initial: p.initial,
            model: ModelOptions { projection: p.projection, geometric_stiffness: true },
        }
    }

    /// A simulator of this FMU's blade for `params` (the instance is not touched).
    fn build_sim(&self, params: &Params) -> R<Simulator> {
        let mut blade = self.fmu.blade.clone();
        blade.damping = match blade.damping {
            Damping::None => Damping::None,
            Damping::StiffnessProportional { beta } => Damping::StiffnessProportional { beta: beta * params.damping_scale },
            Damping::Modal { ratio } => Damping::Modal { ratio: ratio * params.damping_scale },
        };
        Simulator::new(&blade, Self::options(params, blade.rotor.nominal_speed)).map_err(|e| Failure::error(format!("cannot set up the blade model: {e}")))
    }

    fn fill_inputs(&mut self) {
        Self::inputs_from(&self.inputs, &mut self.io_in);
    }

    /// The simulator's inputs from the input variables `v` (hub motion, then 6 per station).
    fn inputs_from(v: &[f64], io: &mut Inputs) {
        let m = &mut io.motion;
        m.omega = Vector3::new(v[0], v[1], v[2]);
        m.omega_dot = Vector3::new(v[3], v[4], v[5]);
        m.acc = Vector3::new(v[6], v[7], v[8]);
        m.gravity = Vector3::new(v[9], v[10], v[11]);
        for j in 0..io.aero_force.len() {
            let b = HUB_INPUTS + 6 * j;
            io.aero_force[j] = Vector3::new(v[b], v[b + 1], v[b + 2]);
            io.aero_moment[j] = Vector3::new(v[b + 3], v[b + 4], v[b + 5]);
        }
    }

    /// Builds the simulator if the parameters changed, and (re)initialises it with the
    /// current inputs while in initialisation.
    fn ensure_sim(&mut self) -> R<()> {
        if self.sim.is_none() || self.sim_params != Some(self.params) {
            let sim = self.build_sim(&self.params)?;
            self.sim = Some(sim);
            self.sim_params = Some(self.params);
            self.sim_initialised = false;
        }
        if !self.sim_initialised {
            self.fill_inputs();
            let t0 = self.start_time;
            let sim = self.sim.as_mut().ok_or_else(|| Failure::error("no simulator"))?;
            sim.initialize(t0, &self.io_in).map_err(|e| Failure::error(format!("cannot compute the initial state: {e}")))?;
            self.time = t0;
            self.sim_initialised = true;
            self.outputs_valid = false;
        }
        Ok(())
    }

    pub fn exit_initialization(&mut self) -> R<()> {
        self.ensure_sim()?;
        self.state = State::StepComplete;
        self.debug(&format!("initialised at t = {} s ({} coordinates)", self.time, self.sim.as_ref().map(|s| s.coordinates()).unwrap_or(0)));
        Ok(())
    }

    pub fn terminate(&mut self) -> R<()> {
        self.state = State::Terminated;
        Ok(())
    }

    pub fn reset(&mut self) -> R<()> {
        let ns = self.stations();
        self.params = Params::default();
        self.inputs = vec![0.0; HUB_INPUTS + 6 * ns];
        self.sim = None;
        self.sim_params = None;
        self.sim_initialised = false;
        self.outputs_valid = false;
        self.start_time = 0.0;
        self.time = 0.0;
        self.state = State::Instantiated;
        Ok(())
    }

    fn lookup(&self, vr: u32) -> R<Resolved> {
        resolve(vr, self.stations()).ok_or_else(|| Failure::error(format!("unknown value reference {vr}")))
    }

    fn update_outputs(&mut self) -> R<()> {
        if self.outputs_valid {
            return Ok(());
        }
        if self.state == State::InitializationMode {
            self.ensure_sim()?;
        }
        let Some(sim) = self.sim.as_mut() else { return Ok(()) };
        sim.outputs(&mut self.io_out);
        let o = &self.io_out;
        for (k, v) in [o.root_force, o.root_moment, o.tip_disp, o.tip_rot].iter().enumerate() {
            self.outputs[3 * k..3 * k + 3].copy_from_slice(v.as_slice());
        }
        for j in 0..o.aero_disp.len() {
            let b = FIXED_OUTPUTS + 9 * j;
            self.outputs[b..b + 3].copy_from_slice(o.aero_disp[j].as_slice());
            self.outputs[b + 3..b + 6].copy_from_slice(o.aero_vel[j].as_slice());
            self.outputs[b + 6..b + 9].copy_from_slice(o.aero_rot[j].as_slice());
        }
        self.outputs_valid = true;
        Ok(())
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> R<()> {
        for (vr, out) in vrs.iter().zip(values.iter_mut()) {
            let r = self.lookup(*vr)?;
            *out = match r.slot {
                Slot::Input(i) => self.inputs[i],
                Slot::Output(i) => {
                    self.update_outputs()?;
                    self.outputs[i]
                }
                Slot::HMax => self.params.h_max,
                Slot::RhoInf => self.params.rho_inf,
                Slot::DampingScale => self.params.damping_scale,
                Slot::StationS(i) => self.fmu.blade.aero.stations[i].s,
                Slot::StationOffset(i, k) => self.fmu.blade.aero.stations[i].offset[k],
                _ => return Err(Failure::error(format!("fmi2GetReal: `{}` (value reference {vr}) is not a Real variable", r.name()))),
            };
        }
        Ok(())
    }

    fn check_parameter(&self, r: &Resolved, vr: u32) -> R<()> {
        if r.def.causality == "calculatedParameter" || r.def.causality == "output" {
            return Err(Failure::error(format!("`{}` (value reference {vr}) is {} and cannot be set", r.name(), r.def.causality)));
        }
        if r.variability() == "fixed" && !matches!(self.state, State::Instantiated | State::InitializationMode) {
            return Err(Failure::error(format!("`{}` is a fixed parameter: it can only be set before initialisation ends", r.name())));
        }
        Ok(())
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> R<()> {
        for (vr, v) in vrs.iter().zip(values) {
            let r = self.lookup(*vr)?;
            if !v.is_finite() {
                return Err(Failure::error(format!("fmi2SetReal: `{}` = {v} refused: inputs and parameters must be finite", r.name())));
            }
            self.check_parameter(&r, *vr)?;
            match r.slot {
                Slot::Input(i) => {
                    if self.inputs[i] != *v {
                        self.inputs[i] = *v;
                        self.outputs_valid = false;
                        if self.state != State::StepComplete {
                            self.sim_initialised = false;
                        }
                    }
                }
                Slot::HMax => {
                    if !(*v > 0.0) {
                        return Err(Failure::error(format!("fmi2SetReal: solver.h_max = {v} must be positive")));
                    }
                    self.params.h_max = *v;
                }
                Slot::RhoInf => {
                    if !(0.0..=1.0).contains(v) {
                        return Err(Failure::error(format!("fmi2SetReal: solver.rho_inf = {v} must be in [0, 1]")));
                    }
                    self.params.rho_inf = *v;
                }
                Slot::DampingScale => {
                    if *v < 0.0 {
                        return Err(Failure::error(format!("fmi2SetReal: structure.damping_scale = {v} must be non-negative")));
                    }
                    self.params.damping_scale = *v;
                }
                _ => return Err(Failure::error(format!("fmi2SetReal: `{}` (value reference {vr}) is not a Real variable", r.name()))),
            }
        }
        Ok(())
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> R<()> {
        for (vr, out) in vrs.iter().zip(values.iter_mut()) {
            let r = self.lookup(*vr)?;
            *out = match r.slot {
                Slot::Projection => if self.params.projection == Projection::Complemented { 1 } else { 2 },
                Slot::InitialState => if self.params.initial == InitialState::Rest { 1 } else { 2 },
                Slot::Modes => self.params.modes as i32,
                Slot::StationCount => self.stations() as i32,
                _ => return Err(Failure::error(format!("fmi2GetInteger: `{}` (value reference {vr}) is not an Integer or Enumeration", r.name()))),
            };
        }
        Ok(())
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> R<()> {
        for (vr, v) in vrs.iter().zip(values) {
            let r = self.lookup(*vr)?;
            self.check_parameter(&r, *vr)?;
            match r.slot {
                Slot::Projection => {
                    self.params.projection = match v {
                        1 => Projection::Complemented,
                        2 => Projection::Translational,
                        _ => return Err(Failure::error(format!("fmi2SetInteger: inertial_loads = {v}: 1 (complemented) or 2 (translational)"))),
                    }
                }
                Slot::InitialState => {
                    self.params.initial = match v {
                        1 => InitialState::Rest,
                        2 => InitialState::Steady,
                        _ => return Err(Failure::error(format!("fmi2SetInteger: initial_state = {v}: 1 (rest) or 2 (steady)"))),
                    }
                }
                Slot::Modes => {
                    // the upper bound (the model's DOF count) is checked when the model is built
                    if *v < 1 {
                        return Err(Failure::error(format!("fmi2SetInteger: solver.modes = {v} must be at least 1")));
                    }
                    self.params.modes = *v as usize;
                }
                _ => return Err(Failure::error(format!("fmi2SetInteger: `{}` (value reference {vr}) is not an Integer or Enumeration", r.name()))),
            }
        }
        Ok(())
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> R<()> {
        for (vr, out) in vrs.iter().zip(values.iter_mut()) {
            let r = self.lookup(*vr)?;
            *out = match r.slot {
                Slot::Modal => self.params.modal,
                _ => return Err(Failure::error(format!("fmi2GetBoolean: `{}` (value reference {vr}) is not a Boolean", r.name()))),
            };
        }
        Ok(())
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> R<()> {
        for (vr, v) in vrs.iter().zip(values) {
            let r = self.lookup(*vr)?;
            self.check_parameter(&r, *vr)?;
            match r.slot {
                Slot::Modal => self.params.modal = *v,
                _ => return Err(Failure::error(format!("fmi2SetBoolean: `{}` (value reference {vr}) is not a Boolean", r.name()))),
            }
        }
        Ok(())
    }

    /// fmi2DoStep: advances from the current communication point by h.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), Failure> {
        if !(h.is_finite() && h > 0.0) {
            return Err(Failure::error(format!("fmi2DoStep: communicationStepSize = {h} must be positive and finite")));
        }
        let tol = 1e-9 * (1.0 + self.time.abs());
        if !t.is_finite() || (t - self.time).abs() > tol {
            return Err(Failure::error(format!("fmi2DoStep: currentCommunicationPoint = {t} s, but the FMU is at t = {} s", self.time)));
        }
        self.fill_inputs();
        let sim = self.sim.as_mut().ok_or_else(|| Failure::error("fmi2DoStep: not initialised"))?;
        match sim.step(&self.io_in, h) {
            Ok(()) => {
                self.time = t + h;
                self.outputs_valid = false;
                Ok(())
            }
            Err(e @ (DynamicsError::Diverged { .. } | DynamicsError::Singular(_))) => {
                self.state = State::StepFailed;
                Err(Failure { status: Status::Discard, message: format!("fmi2DoStep: step from t = {t} s discarded, {e}; the state stays at the last successful time {} s", self.time) })
            }
            Err(e) => Err(Failure::error(format!("fmi2DoStep: {e}"))),
        }
    }

    /// The serialised state (see `state.rs`).
    pub fn snapshot(&self) -> Vec<u8> {
        super::state::encode(self)
    }

    /// Restores a serialised state.
    pub fn restore(&mut self, bytes: &[u8]) -> R<()> {
        let s = super::state::decode(bytes, self)?;
        // Everything that can fail is done or checked before the instance changes, so bytes
        // that cannot be applied (a model that cannot be built with the stored parameters,
        // vectors that do not fit it, inputs it refuses) leave it exactly as it was.
        let mut io = self.io_in.clone();
        Self::inputs_from(&s.inputs, &mut io);
        // Some(None): keep the current simulator (same parameters); Some(Some(new)): replace it
        let replacement: Option<Option<Simulator>> = match &s.sim {
            None => None,
            Some((x, v, a)) => {
                let built = if self.sim.is_some() && self.sim_params == Some(s.params) { None } else { Some(self.build_sim(&s.params)?) };
                let sim = built.as_ref().or(self.sim.as_ref()).ok_or_else(|| Failure::error("no simulator"))?;
                sim.check_state(s.time, x, v, a).map_err(|e| Failure::error(format!("the state does not fit this instance's model of {} coordinates: {e}", sim.coordinates())))?;
                io.check().map_err(|e| Failure::error(e.to_string()))?;
                Some(built)
            }
        };
        self.params = s.params;
        self.start_time = s.start_time;
        self.inputs.copy_from_slice(&s.inputs);
        self.outputs_valid = false;
        match (replacement, &s.sim) {
            (Some(built), Some((x, v, a))) => {
                if let Some(sim) = built {
                    self.sim = Some(sim);
                    self.sim_params = Some(self.params);
                }
                self.fill_inputs();
                if let Some(sim) = self.sim.as_mut() {
                    // checked above: neither can fail
                    sim.set_inputs(&self.io_in).map_err(|e| Failure::error(e.to_string()))?;
                    sim.set_state(s.time, x, v, a).map_err(|e| Failure::error(e.to_string()))?;
                }
                self.sim_initialised = true;
            }
            _ => {
                self.sim = None;
                self.sim_params = None;
                self.sim_initialised = false;
            }
        }
        self.time = s.time;
        self.state = s.state;
        Ok(())
    }

    /// Coordinates of the current simulator, if any.
    pub fn sim_state(&self) -> Option<(&[f64], &[f64], &[f64])> {
        self.sim.as_ref().filter(|_| self.sim_initialised).map(|s| s.state())
    }
}
