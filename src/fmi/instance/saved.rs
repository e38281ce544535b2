//! The instance's state bytes: what fmi2GetFMUstate / fmi2SerializeFMUstate keep of it and how
//! a state is put back (`state.rs` holds the byte format).

use super::{Instance, R};
use crate::fmi::state::{self, Snapshot};
use crate::fmi::status::Failure;
use crate::model::reference::Reference;
use crate::sim::rotor::pitch_in_range;
use crate::sim::{DynamicsError, Inputs, Simulator};

impl Instance {
    /// What the state bytes hold of this instance.
    pub(super) fn snapshot_of(&self) -> Snapshot {
        let sim = self.sim.as_ref().filter(|_| self.sim_initialised).map(|s| {
            let (x, v, a) = s.state();
            (x.to_vec(), v.to_vec(), a.to_vec())
        });
        Snapshot {
            stations: self.stations(),
            params: self.params,
            state: self.state,
            start_time: self.start_time,
            time: self.time,
            inputs: (0..self.inputs.len()).map(|i| self.inputs.get(i).unwrap_or(0.0)).collect(),
            rotor: self.rotor,
            reference: self
                .sim_reference
                .as_ref()
                .filter(|_| sim.is_some())
                .map(|u| (0..u.len()).map(|i| u.get(i).unwrap_or(0.0)).collect()),
            sim,
        }
    }

    /// The serialised state (see `state.rs`).
    pub fn snapshot(&self) -> Vec<u8> {
        state::encode(&self.snapshot_of(), &self.fmu.guid)
    }

    /// Decodes state bytes meant for this instance, without applying them.
    pub fn decode(&self, bytes: &[u8]) -> R<Snapshot> {
        state::decode(bytes, &self.fmu.guid, self.stations(), self.inputs.len()).map_err(Failure::error)
    }

    /// Restores a serialised state.
    pub fn restore(&mut self, bytes: &[u8]) -> R<()> {
        let s = self.decode(bytes)?;
        // Everything that can fail is done or checked before the instance changes, so bytes
        // that cannot be applied (a model that cannot be built with the stored parameters,
        // vectors that do not fit it, inputs it refuses) leave it exactly as it was.
        let mut inputs = self.inputs.clone();
        for (i, x) in s.inputs.iter().enumerate() {
            inputs.set(i, *x);
        }
        let rotor = s.rotor;
        if !rotor.is_finite() || !pitch_in_range(&self.fmu.blade.rotor, rotor.pitch) {
            return Err(Failure::error("the state's rotor inputs are not finite or its pitch is beyond ±90°"));
        }
        // the deflected reference the state was integrated about
        let reference = s.reference.as_ref().map(|packed| {
            let mut u = Inputs::new(self.stations(), Default::default());
            for (i, x) in packed.iter().enumerate() {
                u.set(i, *x);
            }
            u
        });
        if s.params.reference == Reference::Undeformed && reference.is_some() {
            return Err(Failure::error("the state has a deflected reference but structure.reference = 2 (undeformed)"));
        }
        // Some(None): keep the current simulator (same parameters and reference); Some(Some(new)): replace it
        let replacement: Option<Option<Simulator>> = match &s.sim {
            None => None,
            Some((x, v, a)) => {
                let same = self.sim.is_some() && self.sim_params == Some(s.params) && self.sim_reference == reference;
                let built = if same { None } else { Some(self.build_sim(&s.params, reference.as_ref())?) };
                let sim = built.as_ref().or(self.sim.as_ref()).ok_or_else(|| Failure::error("no simulator"))?;
                sim.check_state(s.time, x, v, a).map_err(|e| {
                    Failure::error(format!("the state does not fit this instance's model of {} coordinates: {e}", sim.coordinates()))
                })?;
                inputs.check().map_err(|e| Failure::error(DynamicsError::Input(e).to_string()))?;
                Some(built)
            }
        };
        self.params = s.params;
        self.start_time = s.start_time;
        self.inputs = inputs;
        self.rotor = rotor;
        self.rotor_now = rotor;
        self.inputs_now.copy_from(&self.inputs);
        self.fed_through = false;
        self.outputs_valid = false;
        self.clear_derivatives();
        match (replacement, &s.sim) {
            (Some(built), Some((x, v, a))) => {
                if let Some(sim) = built {
                    self.sim = Some(sim);
                    self.sim_params = Some(self.params);
                    self.sim_reference = reference;
                }
                let held = self.sim_inputs();
                if let Some(sim) = self.sim.as_mut() {
                    // checked above: neither can fail
                    sim.set_inputs(&held).map_err(|e| Failure::error(e.to_string()))?;
                    sim.set_state(s.time, x, v, a).map_err(|e| Failure::error(e.to_string()))?;
                }
                self.sim_initialised = true;
            }
            _ => {
                self.sim = None;
                self.sim_params = None;
                self.sim_reference = None;
                self.sim_initialised = false;
            }
        }
        self.time = s.time;
        self.state = s.state;
        Ok(())
    }
}
