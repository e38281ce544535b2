//! The FMU's parameters: their values, their ranges (checked in one place, for fmi2Set* and
//! for restored state bytes alike) and the simulation options they make. Which parameters
//! there are, their types and the codes of the choice parameters come from
//! modelDescription/variables.toml (`Param`, `PARAMS`, the [`Choice`] tables, by build.rs).

use super::variables::{Access, Choice, Param, PARAMS};
use crate::model::reference::Reference;
use crate::model::{GeometricStiffness, ModelOptions, Projection};
use crate::sim::rotor::{AeroFrame, HubFrame};
use crate::sim::{DynamicsOptions, Form, InitialState};

/// A parameter value as the FMI accessors carry it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl Value {
    /// The accessor family of this value.
    pub fn access(self) -> Access {
        match self {
            Value::Real(_) => Access::Real,
            Value::Integer(_) => Access::Integer,
            Value::Boolean(_) => Access::Boolean,
        }
    }
}

/// Solver and model parameters (FMI parameters, fixed after initialisation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FmuParams {
    pub projection: Projection,
    pub h_max: f64,
    pub rho_inf: f64,
    pub modal: bool,
    pub modes: usize,
    pub damping_scale: f64,
    pub initial: InitialState,
    pub geometric_stiffness: GeometricStiffness,
    /// `hub.frame`: what the hub inputs are.
    pub hub_frame: HubFrame,
    /// `aero.frame`: the components of the station loads.
    pub aero_frame: AeroFrame,
    /// `structure.reference`: what the blade is linearised about.
    pub reference: Reference,
}

impl Default for FmuParams {
    fn default() -> Self {
        FmuParams {
            projection: Projection::Complemented,
            h_max: 1e-3,
            rho_inf: 0.8,
            modal: false,
            modes: 20,
            damping_scale: 1.0,
            initial: InitialState::Steady,
            geometric_stiffness: GeometricStiffness::Full,
            hub_frame: HubFrame::Root,
            aero_frame: AeroFrame::Root,
            reference: Reference::Undeformed,
        }
    }
}

/// The value of code `c` of a choice parameter named `name`, or why not.
fn choice<T: Choice>(name: &str, c: i32) -> Result<T, String> {
    T::from_code(c).ok_or_else(|| format!("{name} = {c}: {}", T::codes()))
}

impl FmuParams {
    /// The value of parameter `p`.
    pub fn get(&self, p: Param) -> Value {
        match p {
            Param::Projection => Value::Integer(self.projection.code()),
            Param::HMax => Value::Real(self.h_max),
            Param::RhoInf => Value::Real(self.rho_inf),
            Param::Modal => Value::Boolean(self.modal),
            Param::Modes => Value::Integer(self.modes as i32),
            Param::DampingScale => Value::Real(self.damping_scale),
            Param::InitialState => Value::Integer(self.initial.code()),
            Param::GeometricStiffness => Value::Integer(self.geometric_stiffness.code()),
            Param::HubFrame => Value::Integer(self.hub_frame.code()),
            Param::AeroFrame => Value::Integer(self.aero_frame.code()),
            Param::Reference => Value::Integer(self.reference.code()),
        }
    }

    /// Sets parameter `p` (named `name` in messages) if `v` has its type and is in its
    /// range; otherwise says why and changes nothing. The one range check of every parameter.
    pub fn set(&mut self, p: Param, name: &str, v: Value) -> Result<(), String> {
        let range = |ok: bool, rule: &str, shown: String| if ok { Ok(()) } else { Err(format!("{name} = {shown} {rule}")) };
        match (p, v) {
            (Param::HMax, Value::Real(x)) => {
                range(x.is_finite() && x > 0.0, "must be positive", x.to_string())?;
                self.h_max = x;
            }
            (Param::RhoInf, Value::Real(x)) => {
                range((0.0..=1.0).contains(&x), "must be in [0, 1]", x.to_string())?;
                self.rho_inf = x;
            }
            (Param::DampingScale, Value::Real(x)) => {
                range(x.is_finite() && x >= 0.0, "must be non-negative", x.to_string())?;
                self.damping_scale = x;
            }
            (Param::Projection, Value::Integer(c)) => self.projection = choice(name, c)?,
            (Param::InitialState, Value::Integer(c)) => self.initial = choice(name, c)?,
            (Param::GeometricStiffness, Value::Integer(c)) => self.geometric_stiffness = choice(name, c)?,
            (Param::HubFrame, Value::Integer(c)) => self.hub_frame = choice(name, c)?,
            (Param::AeroFrame, Value::Integer(c)) => self.aero_frame = choice(name, c)?,
            (Param::Reference, Value::Integer(c)) => self.reference = choice(name, c)?,
            // the upper bound (the model's DOF count) is checked when the model is built
            (Param::Modes, Value::Integer(c)) => {
                range(c >= 1, "must be at least 1", c.to_string())?;
                self.modes = c as usize;
            }
            (Param::Modal, Value::Boolean(b)) => self.modal = b,
            (p, v) => return Err(format!("{name}: {v:?} is not a value of parameter {p:?}")),
        }
        Ok(())
    }

    /// Every parameter in its range (for parameters read from state bytes).
    pub fn check(&self) -> Result<(), String> {
        let mut copy = *self;
        for p in PARAMS {
            copy.set(*p, p.def().name, self.get(*p))?;
        }
        self.consistent()
    }

    /// The rules between parameters (checked when the model is built, whatever order the
    /// parameters were set in).
    pub fn consistent(&self) -> Result<(), String> {
        if self.aero_frame == AeroFrame::Shaft && self.hub_frame != HubFrame::Rotor {
            return Err("aero.frame = 2 (shaft) needs hub.frame = 2 (rotor): in root mode the FMU knows no shaft frame".into());
        }
        Ok(())
    }

    /// The simulation options these parameters make for a blade of this nominal speed.
    pub fn options(&self, nominal_speed: f64) -> DynamicsOptions {
        DynamicsOptions {
            rho_inf: self.rho_inf,
            h_max: self.h_max,
            form: if self.modal { Form::Modal { modes: self.modes, reference_speed: nominal_speed } } else { Form::Nodal },
            initial: self.initial,
            model: ModelOptions { projection: self.projection, geometric_stiffness: self.geometric_stiffness },
        }
    }
}
