//! The instance's side of two-way coupling: the interface outputs (evaluated when read) and
//! fmi2GetDirectionalDerivative, the exact change of the outputs for a change of the inputs
//! at the state the model stands at (`sim::coupling`, docs/theory.md §9).

use super::{Instance, R};
use crate::fmi::status::{Failure, State};
use crate::fmi::variables::{Access, Resolved, Slot};
use crate::sim::coupling::{frame_tangent, interface_tangent, shaft_tangent, turned_load_tangent, InterfaceOutputs};
use crate::sim::options::InitialState;
use crate::sim::rotor::{AeroFrame, HubFrame, RotorInputs, ShaftOutputs};
use crate::sim::{Inputs, Outputs};

/// Work space of the directional derivatives (allocated at instantiation).
pub(super) struct Tangents {
    inputs: Inputs,
    outputs: Outputs,
    shaft: ShaftOutputs,
    interface: InterfaceOutputs,
}

impl Tangents {
    pub(super) fn new(stations: usize) -> Tangents {
        Tangents {
            inputs: Inputs::new(stations, Default::default()),
            outputs: Outputs::new(stations),
            shaft: ShaftOutputs::new(stations),
            interface: InterfaceOutputs::default(),
        }
    }
}

impl Instance {
    /// Brings the interface outputs up to date with the outputs.
    pub(super) fn update_interface(&mut self) -> R<()> {
        self.update_outputs()?;
        if self.interface_valid {
            return Ok(());
        }
        let Some(sim) = self.sim.as_mut() else { return Ok(()) };
        let frame = self.rotor_now.frame(&self.fmu.blade.rotor);
        let hub_moves = self.params.hub_frame == HubFrame::Rotor;
        self.interface.evaluate(sim, &frame, hub_moves, &self.outputs, &self.shaft);
        self.interface_valid = true;
        Ok(())
    }

    /// fmi2GetDirectionalDerivative: dz = (∂ unknowns / ∂ knowns) dv at the current state and
    /// inputs, the knowns being Real inputs and the unknowns outputs. Exact (the outputs are
    /// affine in the loads and accelerations at the state held, the frame's dependence on the
    /// rotor inputs differentiated exactly: `sim::coupling::frame_tangent`); zero for every pair
    /// the ModelStructure does not list. No allocation.
    pub fn directional_derivative(&mut self, unknowns: &[u32], knowns: &[u32], dv: &[f64], dz: &mut [f64]) -> R<()> {
        const F: &str = "fmi2GetDirectionalDerivative";
        for vr in knowns {
            let r = self.lookup(*vr)?;
            if !matches!(r.slot, Slot::Input(_) | Slot::RotorInput(_)) || r.def.ty.access() != Access::Real {
                return Err(Failure::error(format!("{F}: known `{}` (value reference {vr}) is not a Real input", r.name())));
            }
        }
        for vr in unknowns {
            let r = self.lookup(*vr)?;
            if !matches!(r.slot, Slot::Output(_) | Slot::RotorOutput(_) | Slot::InterfaceOutput(_)) {
                return Err(Failure::error(format!("{F}: unknown `{}` (value reference {vr}) is not an output", r.name())));
            }
        }
        if let Some(x) = dv.iter().find(|x| !x.is_finite()) {
            return Err(Failure::error(format!("{F}: dvKnown = {x} refused: must be finite")));
        }
        if self.state == State::InitializationMode && self.params.initial == InitialState::Steady {
            return Err(Failure::error(format!(
                "{F}: not in Initialization Mode with initial_state = steady (the initial deflection itself depends on the inputs); \
                 call it at a communication point"
            )));
        }
        self.update_interface()?;
        let Some(sim) = self.sim.as_mut() else { return Err(Failure::error(format!("{F}: no model (not initialised)"))) };
        // the direction, in the FMU's input variables
        let t = &mut self.tangents;
        let ns = t.inputs.stations();
        t.inputs.clear();
        let mut dr = RotorInputs::default();
        for (vr, d) in knowns.iter().zip(dv) {
            match crate::fmi::variables::resolve(*vr, ns) {
                Some(Resolved { slot: Slot::Input(i), .. }) => {
                    let now = t.inputs.get(i).unwrap_or(0.0);
                    t.inputs.set(i, now + d);
                }
                Some(Resolved { slot: Slot::RotorInput(k), .. }) => {
                    let now = dr.get(k).unwrap_or(0.0);
                    dr.set(k, now + d);
                }
                _ => {}
            }
        }
        // the simulator's direction: the root motion and the root-frame station loads
        let rotor = &self.fmu.blade.rotor;
        let frame = self.rotor_now.frame(rotor);
        let df = frame_tangent(rotor, &self.rotor_now, &dr);
        let rotor_mode = self.params.hub_frame == HubFrame::Rotor;
        let dmotion = if rotor_mode { df.motion } else { t.inputs.motion };
        if rotor_mode && self.params.aero_frame == AeroFrame::Shaft {
            turned_load_tangent(&frame, &df, &self.inputs_now, &mut t.inputs);
        }
        let dp = sim.root_load_tangent(&dmotion, &t.inputs);
        t.outputs.clear();
        (t.outputs.root_force, t.outputs.root_moment) = dp;
        shaft_tangent(&frame, &df, &self.outputs, dp, &sim.model.aero, &mut t.shaft);
        interface_tangent(&self.interface, &frame, rotor_mode, &dmotion, &df, dp, &t.shaft, &mut t.interface);
        for (vr, z) in unknowns.iter().zip(dz.iter_mut()) {
            let Some(r) = crate::fmi::variables::resolve(*vr, ns) else { continue };
            // exactly zero where no known it depends on moves (not a rounding residue)
            let moved = knowns
                .iter()
                .zip(dv)
                .any(|(k, d)| *d != 0.0 && crate::fmi::variables::resolve(*k, ns).is_some_and(|u| r.def.depends_on.contains(&u.def.id)));
            *z = match r.slot {
                _ if !moved => Some(0.0),
                Slot::Output(i) => t.outputs.get(i),
                Slot::RotorOutput(k) => t.shaft.get(k),
                Slot::InterfaceOutput(k) => t.interface.get(k),
                _ => None,
            }
            .unwrap_or(0.0);
        }
        Ok(())
    }
}
