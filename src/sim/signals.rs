//! The signals of a simulation: its inputs (hub motion, station loads) and outputs (root
//! loads, tip and station motion), typed, with one packed index for each value.
//!
//! The packed layouts are what the FMU's value references address (`fmi::variables`):
//!
//! ```text
//! inputs:  ω (3) | ω̇ (3) | a₀ (3) | g (3) | per station j: f_j (3) | m_j (3)
//! outputs: F (3) | M (3) | tip d (3) | tip θ (3) | per station j: d_j (3) | v_j (3) | θ_j (3)
//! ```
//!
//! so the FMU keeps its variables in an [`Inputs`] and an [`Outputs`] and reads and writes
//! them by packed index: no flat copy, no conversion at every step.

use crate::model::HubMotion;
use nalgebra::Vector3;

/// Packed inputs before the first station: ω, ω̇, a₀, g.
pub const HUB_INPUTS: usize = 12;
/// Packed inputs per station: force and moment per length.
pub const STATION_INPUTS: usize = 6;
/// Packed outputs before the first station: root force, root moment, tip d, tip θ.
pub const FIXED_OUTPUTS: usize = 12;
/// Packed outputs per station: displacement, velocity, rotation of the load point.
pub const STATION_OUTPUTS: usize = 9;

/// Inputs over one communication step.
#[derive(Clone, Debug, PartialEq)]
pub struct Inputs {
    pub motion: HubMotion,
    /// Per aero station: force per length (N/m), root frame.
    pub aero_force: Vec<Vector3<f64>>,
    /// Per aero station: moment per length (N·m/m), root frame.
    pub aero_moment: Vec<Vector3<f64>>,
}

impl Inputs {
    pub fn new(stations: usize, motion: HubMotion) -> Inputs {
        Inputs { motion, aero_force: vec![Vector3::zeros(); stations], aero_moment: vec![Vector3::zeros(); stations] }
    }

    pub fn stations(&self) -> usize {
        self.aero_force.len()
    }

    /// Number of packed values, 12 + 6N.
    pub fn len(&self) -> usize {
        HUB_INPUTS + STATION_INPUTS * self.stations()
    }

    pub fn is_empty(&self) -> bool {
        false
    }

    /// Every value zero (no allocation).
    pub fn clear(&mut self) {
        self.motion = HubMotion::default();
        self.aero_force.iter_mut().chain(self.aero_moment.iter_mut()).for_each(|v| *v = Vector3::zeros());
    }

    /// Copies another set of inputs of the same size in place (no allocation).
    pub fn copy_from(&mut self, o: &Inputs) {
        self.motion = o.motion;
        self.aero_force.copy_from_slice(&o.aero_force);
        self.aero_moment.copy_from_slice(&o.aero_moment);
    }

    /// The station loads packed as [f₁; m₁; …; f_N; m_N] (6N values).
    pub fn packed_loads(&self) -> impl Iterator<Item = f64> + '_ {
        self.aero_force.iter().zip(&self.aero_moment).flat_map(|(f, m)| f.iter().chain(m.iter())).copied()
    }

    /// Whether the station loads equal another set's.
    pub fn same_loads(&self, o: &Inputs) -> bool {
        self.aero_force == o.aero_force && self.aero_moment == o.aero_moment
    }

    fn slot(&mut self, index: usize) -> Option<&mut f64> {
        let m = &mut self.motion;
        Some(match index {
            0..=2 => &mut m.omega[index],
            3..=5 => &mut m.omega_dot[index - 3],
            6..=8 => &mut m.acc[index - 6],
            9..=11 => &mut m.gravity[index - 9],
            _ => {
                let (j, k) = ((index - HUB_INPUTS) / STATION_INPUTS, (index - HUB_INPUTS) % STATION_INPUTS);
                let v = if k < 3 { self.aero_force.get_mut(j)? } else { self.aero_moment.get_mut(j)? };
                &mut v[k % 3]
            }
        })
    }

    /// The value at packed index `index` (see the module documentation).
    pub fn get(&self, index: usize) -> Option<f64> {
        let m = &self.motion;
        Some(match index {
            0..=2 => m.omega[index],
            3..=5 => m.omega_dot[index - 3],
            6..=8 => m.acc[index - 6],
            9..=11 => m.gravity[index - 9],
            _ => {
                let (j, k) = ((index - HUB_INPUTS) / STATION_INPUTS, (index - HUB_INPUTS) % STATION_INPUTS);
                let v = if k < 3 { self.aero_force.get(j)? } else { self.aero_moment.get(j)? };
                v[k % 3]
            }
        })
    }

    /// Sets the value at packed index `index`; false if there is no such index.
    pub fn set(&mut self, index: usize, value: f64) -> bool {
        match self.slot(index) {
            Some(x) => {
                *x = value;
                true
            }
            None => false,
        }
    }

    /// Refuses non-finite hub motion or loads; the error names the first input at fault.
    pub fn check(&self) -> Result<(), String> {
        let m = &self.motion;
        for (name, v) in [("hub.omega", m.omega), ("hub.omega_dot", m.omega_dot), ("hub.acc", m.acc), ("hub.gravity", m.gravity)] {
            if !v.iter().all(|x| x.is_finite()) {
                return Err(name.into());
            }
        }
        for (i, (f, mm)) in self.aero_force.iter().zip(&self.aero_moment).enumerate() {
            if !f.iter().chain(mm.iter()).all(|x| x.is_finite()) {
                return Err(format!("aero[{}]", i + 1));
            }
        }
        Ok(())
    }
}

/// Outputs at the current time.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Outputs {
    /// Force the blade exerts on the hub at the root (N), root frame.
    pub root_force: Vector3<f64>,
    /// Moment the blade exerts on the hub about the root origin (N·m), root frame.
    pub root_moment: Vector3<f64>,
    /// Tip displacement (m) and rotation (rad).
    pub tip_disp: Vector3<f64>,
    pub tip_rot: Vector3<f64>,
    /// Per aero station: load-point displacement (m), velocity (m/s), rotation (rad).
    pub aero_disp: Vec<Vector3<f64>>,
    pub aero_vel: Vec<Vector3<f64>>,
    pub aero_rot: Vec<Vector3<f64>>,
}

impl Outputs {
    pub fn new(stations: usize) -> Outputs {
        Outputs {
            aero_disp: vec![Vector3::zeros(); stations],
            aero_vel: vec![Vector3::zeros(); stations],
            aero_rot: vec![Vector3::zeros(); stations],
            ..Default::default()
        }
    }

    /// Every value zero (no allocation).
    pub fn clear(&mut self) {
        (self.root_force, self.root_moment, self.tip_disp, self.tip_rot) = Default::default();
        self.aero_disp.iter_mut().chain(self.aero_vel.iter_mut()).chain(self.aero_rot.iter_mut()).for_each(|v| *v = Vector3::zeros());
    }

    /// The value at packed index `index` (see the module documentation).
    pub fn get(&self, index: usize) -> Option<f64> {
        let fixed = [&self.root_force, &self.root_moment, &self.tip_disp, &self.tip_rot];
        if index < FIXED_OUTPUTS {
            return Some(fixed[index / 3][index % 3]);
        }
        let (j, k) = ((index - FIXED_OUTPUTS) / STATION_OUTPUTS, (index - FIXED_OUTPUTS) % STATION_OUTPUTS);
        let v = [&self.aero_disp, &self.aero_vel, &self.aero_rot][k / 3].get(j)?;
        Some(v[k % 3])
    }
}

/// Station loads as the outputs read them: force (N/m) and moment (N·m/m) per length of
/// station j. Implemented by [`Inputs`] and by a packed [f₁; m₁; …; f_N; m_N] slice.
pub trait StationLoads {
    fn station(&self, j: usize) -> (Vector3<f64>, Vector3<f64>);
}

impl StationLoads for Inputs {
    fn station(&self, j: usize) -> (Vector3<f64>, Vector3<f64>) {
        (self.aero_force[j], self.aero_moment[j])
    }
}

impl StationLoads for [f64] {
    fn station(&self, j: usize) -> (Vector3<f64>, Vector3<f64>) {
        let l = &self[6 * j..6 * j + 6];
        (Vector3::new(l[0], l[1], l[2]), Vector3::new(l[3], l[4], l[5]))
    }
}

impl StationLoads for Vec<f64> {
    fn station(&self, j: usize) -> (Vector3<f64>, Vector3<f64>) {
        self.as_slice().station(j)
    }
}
