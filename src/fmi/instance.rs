//! One FMU instance: the FMI 2.0 co-simulation state machine around the time integrator.
//! Safe Rust; the C boundary is in `ffi.rs`. Every operation returns `Result<_, Failure>`;
//! `ffi.rs` turns a failure into an fmi2Status and one log line.
//!
//! The instance keeps its input and output variables in the simulator's own typed signals
//! ([`Inputs`], [`Outputs`]), addressed by the packed index a value reference resolves to
//! (`variables.rs`): nothing is copied between representations.

use super::config::{self, FmuBlade};
use super::log::Logger;
use super::params::{FmuParams, Value};
use super::status::{Failure, State, Status};
use super::variables::{resolve, Access, Resolved, Slot};
use crate::model::reference::{steady_reference, Reference};
use crate::model::{Damping, FfrModel};
use crate::sim::coupling::InterfaceOutputs;
use crate::sim::rotor::{self, pitch_in_range, taylor, HubFrame, RotorInputs, ShaftOutputs};
use crate::sim::{DynamicsError, Inputs, Outputs, Simulator};

mod coupling;
mod linear;
mod saved;

type R<T> = Result<T, Failure>;

pub use super::log::LogFn;

pub struct Instance {
    pub name: String,
    logger: Logger,
    pub state: State,
    pub fmu: FmuBlade,
    pub params: FmuParams,
    pub start_time: f64,
    pub time: f64,
    /// The input variables.
    pub inputs: Inputs,
    /// First and second time derivatives of the inputs over the next communication step
    /// (fmi2SetRealInputDerivatives), packed like `inputs`; zero after every step.
    derivatives: [Vec<f64>; 2],
    /// The rotor-mode inputs (`rotor.*`, hub.frame = 2) and their first and second time
    /// derivatives over the next communication step (zero after every step).
    rotor: RotorInputs,
    rotor_derivatives: [RotorInputs; 2],
    /// The shaft-frame outputs (`shaft.*`, `aero[i].shaft_*`), valid with the outputs.
    shaft: ShaftOutputs,
    /// The rotor-mode inputs at the time the model stands at (the values set, carried over
    /// the last step with their derivatives): what the shaft-frame outputs are seen with.
    rotor_now: RotorInputs,
    /// The input variables at the time the model stands at (the values set, carried over the
    /// last step with their derivatives, overwritten by every value set since): what the
    /// outputs are evaluated with (their direct feedthrough, docs/fmu.md).
    inputs_now: Inputs,
    /// An input was set since the model reached its time (the outputs then see `inputs_now`,
    /// else the inputs the step ended with, bit for bit).
    fed_through: bool,
    /// The simulator's inputs of `inputs_now` (scratch, allocated once).
    now_buf: Inputs,
    /// The output variables, valid when `outputs_valid`.
    outputs: Outputs,
    outputs_valid: bool,
    /// The interface mass and inertia-free loads, valid when `interface_valid`.
    interface: InterfaceOutputs,
    interface_valid: bool,
    tangents: coupling::Tangents,
    pub sim: Option<Simulator>,
    sim_params: Option<FmuParams>,
    sim_initialised: bool,
    /// The simulator's inputs the deflected reference was solved at (None: undeformed).
    sim_reference: Option<Inputs>,
    /// The linearisation check is beyond its limits (warned once per crossing).
    lin_warned: bool,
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
        Ok(Self::with_blade(name, fmu, log, logging_on))
    }

    /// An instance of a blade already in memory (the Python API's in-process time
    /// integration: the FMU's own state machine without a shared library or resources).
    pub fn with_blade(name: &str, fmu: FmuBlade, log: LogFn, logging_on: bool) -> Instance {
        let ns = fmu.blade.aero.stations.len();
        let inputs = Inputs::new(ns, Default::default());
        let packed = inputs.len();
        let inst = Instance {
            name: name.to_string(),
            logger: Logger::new(log, logging_on),
            state: State::Instantiated,
            params: FmuParams::default(),
            start_time: 0.0,
            time: 0.0,
            inputs,
            derivatives: [vec![0.0; packed], vec![0.0; packed]],
            rotor: RotorInputs::default(),
            rotor_derivatives: [RotorInputs::default(); 2],
            shaft: ShaftOutputs::new(ns),
            rotor_now: RotorInputs::default(),
            inputs_now: Inputs::new(ns, Default::default()),
            fed_through: false,
            now_buf: Inputs::new(ns, Default::default()),
            outputs: Outputs::new(ns),
            outputs_valid: false,
            interface: InterfaceOutputs::default(),
            interface_valid: false,
            tangents: coupling::Tangents::new(ns),
            sim: None,
            sim_params: None,
            sim_initialised: false,
            sim_reference: None,
            lin_warned: false,
            fmu,
        };
        inst.debug(&format!("instantiated {} ({} aero stations, GUID {})", inst.fmu.blade.name, ns, inst.fmu.guid));
        for w in &inst.fmu.warnings {
            inst.log(Status::Warning, &format!("fmi2Instantiate: {w}"));
        }
        inst
    }

    pub fn stations(&self) -> usize {
        self.fmu.blade.aero.stations.len()
    }

    /// Logs a message of a status (see [`Logger::log`]).
    pub fn log(&self, status: Status, message: &str) {
        self.logger.log(status, message);
    }

    fn debug(&self, m: &str) {
        self.log(Status::Ok, m);
    }

    /// The allowed-state guard every entry point starts with.
    pub fn allowed(&self, mask: u32, function: &str) -> R<()> {
        if self.state as u32 & mask == 0 {
            Err(Failure::illegal_call(function, self.state))
        } else {
            Ok(())
        }
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> R<()> {
        self.logger.set(on, categories)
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

    /// A simulator of this FMU's blade for `params`, linearised about the steady deflected
    /// shape under the simulator inputs `reference` where given (the instance is not touched).
    fn build_sim(&self, params: &FmuParams, reference: Option<&Inputs>) -> R<Simulator> {
        let mut blade = self.fmu.blade.clone();
        blade.damping = match blade.damping {
            Damping::None => Damping::None,
            Damping::StiffnessProportional { beta } => Damping::StiffnessProportional { beta: beta * params.damping_scale },
            Damping::Modal { ratio } => Damping::Modal { ratio: ratio * params.damping_scale },
        };
        let options = params.options(blade.rotor.nominal_speed);
        // where no steady deflected shape is found (a load the blade cannot carry at rest, a
        // divergence) the undeformed blade, said in a warning; the linearisation check then
        // reports how far the blade is from it
        let model = match reference.map(|u| steady_reference(&blade, options.model, &u.motion, &u.packed_loads().collect::<Vec<_>>())) {
            None => FfrModel::new(&blade, options.model),
            Some(Ok(model)) => model,
            Some(Err(e)) => {
                self.log(
                    Status::Warning,
                    &format!("structure.reference = 1 (deflected): {e}; the blade is linearised about the undeformed blade instead"),
                );
                FfrModel::new(&blade, options.model)
            }
        };
        Simulator::from_model(model, &blade.rotor, options).map_err(|e| Failure::error(format!("cannot set up the blade model: {e}")))
    }

    /// The simulator's inputs now: the input variables, with the root motion derived from
    /// the rotor-mode inputs when hub.frame = 2 (and the station loads turned from the shaft
    /// frame when aero.frame = 2).
    fn sim_inputs(&self) -> Inputs {
        let mut u = self.inputs.clone();
        if self.params.hub_frame == HubFrame::Rotor {
            rotor::drive(&self.fmu.blade.rotor, &self.rotor, self.params.aero_frame, &mut u);
        }
        u
    }

    /// An input or parameter changed: the outputs are stale and, before initialisation ends,
    /// so is the initial state computed from the old value.
    fn input_changed(&mut self) {
        self.outputs_valid = false;
        if self.state != State::StepComplete {
            self.sim_initialised = false;
        }
    }

    /// The input derivatives apply to one step only.
    fn clear_derivatives(&mut self) {
        self.derivatives.iter_mut().for_each(|d| d.iter_mut().for_each(|x| *x = 0.0));
        self.rotor_derivatives = [RotorInputs::default(); 2];
    }

    /// Builds the simulator if the parameters changed, and (re)initialises it with the
    /// current inputs while in initialisation.
    fn ensure_sim(&mut self) -> R<()> {
        self.params.consistent().map_err(Failure::error)?;
        // a deflected reference is solved at the inputs the initial state is computed with
        let reference = (self.params.reference == Reference::Deflected).then(|| self.sim_inputs());
        let moved = !self.sim_initialised && reference != self.sim_reference;
        if self.sim.is_none() || self.sim_params != Some(self.params) || moved {
            let sim = self.build_sim(&self.params, reference.as_ref())?;
            self.sim = Some(sim);
            self.sim_params = Some(self.params);
            self.sim_reference = reference;
            self.sim_initialised = false;
        }
        if !self.sim_initialised {
            let t0 = self.start_time;
            let inputs = self.sim_inputs();
            let sim = self.sim.as_mut().ok_or_else(|| Failure::error("no simulator"))?;
            sim.initialize(t0, &inputs).map_err(|e| Failure::error(format!("cannot compute the initial state: {e}")))?;
            self.rotor_now = self.rotor;
            self.inputs_now.copy_from(&self.inputs);
            self.fed_through = false;
            self.time = t0;
            self.sim_initialised = true;
            self.outputs_valid = false;
        }
        Ok(())
    }

    pub fn exit_initialization(&mut self) -> R<()> {
        self.ensure_sim()?;
        self.state = State::StepComplete;
        self.debug(&format!(
            "initialised at t = {} s ({} coordinates, reference {})",
            self.time,
            self.sim.as_ref().map(|s| s.coordinates()).unwrap_or(0),
            self.params.reference
        ));
        self.lin_warned = false;
        self.check_linearisation(false)
    }

    pub fn terminate(&mut self) -> R<()> {
        self.state = State::Terminated;
        Ok(())
    }

    pub fn reset(&mut self) -> R<()> {
        let ns = self.stations();
        self.params = FmuParams::default();
        self.inputs = Inputs::new(ns, Default::default());
        self.sim = None;
        self.sim_params = None;
        self.sim_reference = None;
        self.lin_warned = false;
        self.sim_initialised = false;
        self.outputs_valid = false;
        self.clear_derivatives();
        self.rotor = RotorInputs::default();
        self.rotor_now = RotorInputs::default();
        self.inputs_now = Inputs::new(ns, Default::default());
        self.fed_through = false;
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
        if self.fed_through {
            self.now_buf.copy_from(&self.inputs_now);
            if self.params.hub_frame == HubFrame::Rotor {
                rotor::drive(&self.fmu.blade.rotor, &self.rotor_now, self.params.aero_frame, &mut self.now_buf);
            }
            sim.set_inputs(&self.now_buf).map_err(|e| Failure::error(format!("the outputs at the inputs set: {e}")))?;
        }
        self.interface_valid = false;
        sim.outputs(&mut self.outputs);
        // in root mode: a hub at rest with the blade file's pitch
        let frame = self.rotor_now.frame(&self.fmu.blade.rotor);
        self.shaft.evaluate(&frame, &self.outputs, &sim.model.aero);
        self.outputs_valid = true;
        Ok(())
    }

    /// The error for a value reference of another type than the accessor's.
    fn wrong_type(function: &str, r: &Resolved, vr: u32) -> Failure {
        let what = match function {
            "fmi2GetReal" | "fmi2SetReal" => "a Real variable",
            "fmi2GetInteger" | "fmi2SetInteger" => "an Integer or Enumeration",
            _ => "a Boolean",
        };
        Failure::error(format!("{function}: `{}` (value reference {vr}) is not {what}", r.name()))
    }

    /// The value of a parameter or calculated parameter for the accessor `access`.
    fn parameter(&self, function: &str, r: &Resolved, vr: u32, access: Access) -> R<Value> {
        if r.def.ty.access() != access {
            return Err(Self::wrong_type(function, r, vr));
        }
        Ok(match r.slot {
            Slot::Param(p) => self.params.get(p),
            Slot::StationCount => Value::Integer(self.stations() as i32),
            Slot::StationS(i) => Value::Real(self.fmu.blade.aero.stations[i].s),
            Slot::StationOffset(i, k) => Value::Real(self.fmu.blade.aero.stations[i].offset[k]),
            Slot::Input(_) | Slot::Output(_) | Slot::RotorInput(_) | Slot::RotorOutput(_) | Slot::InterfaceOutput(_) => {
                return Err(Self::wrong_type(function, r, vr))
            }
        })
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> R<()> {
        for (vr, out) in vrs.iter().zip(values.iter_mut()) {
            let r = self.lookup(*vr)?;
            *out = match r.slot {
                Slot::Input(i) if r.def.ty.access() == Access::Real => {
                    self.inputs.get(i).ok_or_else(|| Failure::error(format!("no input {i}")))?
                }
                Slot::Output(i) if r.def.ty.access() == Access::Real => {
                    self.update_outputs()?;
                    self.outputs.get(i).ok_or_else(|| Failure::error(format!("no output {i}")))?
                }
                Slot::RotorInput(k) => self.rotor.get(k).ok_or_else(|| Failure::error(format!("no rotor input {k}")))?,
                Slot::RotorOutput(k) => {
                    self.update_outputs()?;
                    self.shaft.get(k).ok_or_else(|| Failure::error(format!("no shaft output {k}")))?
                }
                Slot::InterfaceOutput(k) => {
                    self.update_interface()?;
                    self.interface.get(k).ok_or_else(|| Failure::error(format!("no interface output {k}")))?
                }
                _ => match self.parameter("fmi2GetReal", &r, *vr, Access::Real)? {
                    Value::Real(x) => x,
                    _ => return Err(Self::wrong_type("fmi2GetReal", &r, *vr)),
                },
            };
        }
        Ok(())
    }

    /// Refuses to set what cannot be set now: outputs, calculated parameters, and fixed
    /// parameters after initialisation.
    fn check_settable(&self, r: &Resolved, vr: u32) -> R<()> {
        if r.def.causality == "calculatedParameter" || r.def.causality == "output" {
            return Err(Failure::error(format!("`{}` (value reference {vr}) is {} and cannot be set", r.name(), r.def.causality)));
        }
        if r.variability() == "fixed" && !matches!(self.state, State::Instantiated | State::InitializationMode) {
            return Err(Failure::error(format!("`{}` is a fixed parameter: it can only be set before initialisation ends", r.name())));
        }
        Ok(())
    }

    /// Sets a parameter through the one range check of `FmuParams::set`. A change invalidates
    /// the outputs (and, before initialisation ends, the initial state computed from the old
    /// value): the next fmi2GetReal recomputes them.
    fn set_parameter(&mut self, function: &str, r: &Resolved, vr: u32, access: Access, v: Value) -> R<()> {
        match r.slot {
            Slot::Param(p) if r.def.ty.access() == access => {
                let before = self.params;
                self.params.set(p, &r.name(), v).map_err(|e| Failure::error(format!("{function}: {e}")))?;
                if self.params != before {
                    self.input_changed();
                }
                Ok(())
            }
            _ => Err(Self::wrong_type(function, r, vr)),
        }
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> R<()> {
        for (vr, v) in vrs.iter().zip(values) {
            let r = self.lookup(*vr)?;
            if !v.is_finite() {
                return Err(Failure::error(format!("fmi2SetReal: `{}` = {v} refused: inputs and parameters must be finite", r.name())));
            }
            self.check_settable(&r, *vr)?;
            match r.slot {
                Slot::Input(i) if r.def.ty.access() == Access::Real => {
                    if self.inputs_now.get(i) != Some(*v) {
                        self.inputs_now.set(i, *v);
                        self.fed_through = true;
                        self.outputs_valid = false;
                    }
                    if self.inputs.get(i) != Some(*v) {
                        self.inputs.set(i, *v);
                        self.input_changed();
                    }
                }
                Slot::RotorInput(k) => {
                    let mut next = self.rotor;
                    next.set(k, *v);
                    if !pitch_in_range(&self.fmu.blade.rotor, next.pitch) {
                        return Err(Failure::error(format!(
                            "fmi2SetReal: `{}` = {v} rad refused: the blade pitch (with the blade file's {:.4} rad) must stay within ±90°",
                            r.name(),
                            self.fmu.blade.rotor.pitch
                        )));
                    }
                    if self.rotor_now.get(k) != Some(*v) {
                        self.rotor_now.set(k, *v);
                        self.fed_through = true;
                        self.outputs_valid = false;
                    }
                    if next != self.rotor {
                        self.rotor = next;
                        self.input_changed();
                    }
                }
                _ => self.set_parameter("fmi2SetReal", &r, *vr, Access::Real, Value::Real(*v))?,
            }
        }
        Ok(())
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> R<()> {
        for (vr, out) in vrs.iter().zip(values.iter_mut()) {
            let r = self.lookup(*vr)?;
            *out = match self.parameter("fmi2GetInteger", &r, *vr, Access::Integer)? {
                Value::Integer(x) => x,
                _ => return Err(Self::wrong_type("fmi2GetInteger", &r, *vr)),
            };
        }
        Ok(())
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> R<()> {
        for (vr, v) in vrs.iter().zip(values) {
            let r = self.lookup(*vr)?;
            self.check_settable(&r, *vr)?;
            self.set_parameter("fmi2SetInteger", &r, *vr, Access::Integer, Value::Integer(*v))?;
        }
        Ok(())
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> R<()> {
        for (vr, out) in vrs.iter().zip(values.iter_mut()) {
            let r = self.lookup(*vr)?;
            *out = match self.parameter("fmi2GetBoolean", &r, *vr, Access::Boolean)? {
                Value::Boolean(x) => x,
                _ => return Err(Self::wrong_type("fmi2GetBoolean", &r, *vr)),
            };
        }
        Ok(())
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> R<()> {
        for (vr, v) in vrs.iter().zip(values) {
            let r = self.lookup(*vr)?;
            self.check_settable(&r, *vr)?;
            self.set_parameter("fmi2SetBoolean", &r, *vr, Access::Boolean, Value::Boolean(*v))?;
        }
        Ok(())
    }

    /// fmi2SetRealInputDerivatives: the `order`-th time derivative (1 or 2) of Real inputs,
    /// used to interpolate them over the next communication step only.
    pub fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> R<()> {
        // checked in full before anything is stored (a refused call changes nothing), then
        // stored in a second pass (no allocation: the call is made at every step)
        for ((vr, order), v) in vrs.iter().zip(orders).zip(values) {
            let r = self.lookup(*vr)?;
            let (Slot::Input(_) | Slot::RotorInput(_)) = r.slot else {
                return Err(Failure::error(format!("`{}` (value reference {vr}) is not a Real input", r.name())));
            };
            if !(1..=2).contains(order) {
                return Err(Failure::error(format!(
                    "derivative order {order} of `{}` refused: this FMU interpolates with orders 1 and 2",
                    r.name()
                )));
            }
            if !v.is_finite() {
                return Err(Failure::error(format!("`{}` derivative of order {order} = {v} refused: must be finite", r.name())));
            }
        }
        for ((vr, order), v) in vrs.iter().zip(orders).zip(values) {
            match resolve(*vr, self.stations()) {
                Some(Resolved { slot: Slot::Input(i), .. }) => self.derivatives[(*order - 1) as usize][i] = *v,
                Some(Resolved { slot: Slot::RotorInput(k), .. }) => {
                    self.rotor_derivatives[(*order - 1) as usize].set(k, *v);
                }
                _ => {}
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
        let sim = self.sim.as_mut().ok_or_else(|| Failure::error("fmi2DoStep: not initialised"))?;
        let interpolated = self.derivatives.iter().any(|d| d.iter().any(|x| *x != 0.0));
        let rotor_mode = self.params.hub_frame == HubFrame::Rotor;
        let result = if interpolated || rotor_mode {
            // u(t) = u + u̇ (t − t_n) + ½ ü (t − t_n)² over the step; in rotor mode the root
            // motion of the rotor inputs at t (interpolated alike)
            let (u, [d1, d2]) = (&self.inputs, &self.derivatives);
            let (rotor, ru, rd) = (&self.fmu.blade.rotor, &self.rotor, &self.rotor_derivatives);
            let aero_frame = self.params.aero_frame;
            sim.step_varying(h, &mut |time, buf| {
                let dt = time - t;
                buf.copy_from(u);
                for i in 0..d1.len() {
                    if d1[i] != 0.0 || d2[i] != 0.0 {
                        buf.set(i, taylor(u.get(i).unwrap_or(0.0), d1[i], d2[i], dt));
                    }
                }
                if rotor_mode {
                    rotor::drive(rotor, &ru.advanced(rd, dt), aero_frame, buf);
                }
            })
        } else {
            sim.step(&self.inputs, h)
        };
        match result {
            Ok(()) => {
                self.time = t + h;
                self.outputs_valid = false;
                self.rotor_now = self.rotor.advanced(&self.rotor_derivatives, h);
                self.inputs_now.copy_from(&self.inputs);
                let [d1, d2] = &self.derivatives;
                for i in 0..d1.len() {
                    if d1[i] != 0.0 || d2[i] != 0.0 {
                        self.inputs_now.set(i, taylor(self.inputs.get(i).unwrap_or(0.0), d1[i], d2[i], h));
                    }
                }
                self.fed_through = false;
                self.clear_derivatives();
                self.check_linearisation(true)
            }
            Err(e @ (DynamicsError::Diverged { .. } | DynamicsError::Singular(_))) => {
                self.state = State::StepFailed;
                Err(Failure::discard(format!(
                    "fmi2DoStep: step from t = {t} s discarded, {e}; the state stays at the last successful time {} s",
                    self.time
                )))
            }
            Err(e) => Err(Failure::error(format!("fmi2DoStep: {e}"))),
        }
    }
}
