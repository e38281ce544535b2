//! The default load scenario, defined once for the CLI's `simulate`, the main job (through
//! `ffr-blade scenario`, packaging/run_default.py) and the Python sweeps: lift per length
//! growing as r² along the span to `lift_tip` at the tip (r = s / L of each aero station of
//! the blade), a drag of 5 % of it toward the trailing edge (−y), and optionally a 1 − cos
//! gust raising the lift by `amplitude` at its peak. And the time-varying root motions the
//! frozen iteration matrix is measured on ([`RootMotion`]).

use super::rotor::RotorInputs;
use super::signals::Inputs;
use crate::model::Blade;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// A 1 − cos gust over the window [start, end) (s): the lift factor
/// 1 + ½ a (1 − cos(2π (t − start) / (end − start))), 1 + a at its middle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gust {
    pub start: f64,
    pub end: f64,
    pub amplitude: f64,
}

impl Default for Gust {
    /// 50 % more lift at the peak, over t = 0.2–0.3 s.
    fn default() -> Self {
        Gust { start: 0.2, end: 0.3, amplitude: 0.5 }
    }
}

/// The lift distribution and its gust.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LiftScenario {
    /// Lift per length at the tip (N/m).
    pub lift_tip: f64,
    pub gust: Option<Gust>,
}

/// Drag as a share of the lift.
pub const DRAG_RATIO: f64 = 0.05;

/// Where the blade's aero stations are, as shares r = s / L of its length: where the
/// scenario's lift is taken.
pub fn span_shares(blade: &Blade) -> Vec<f64> {
    let length = blade.length();
    blade.aero.stations.iter().map(|x| x.s / length).collect()
}

impl LiftScenario {
    /// The lift factor at time t: 1, raised by the gust within its window.
    pub fn factor(&self, t: f64) -> f64 {
        let rise = match self.gust {
            Some(g) if t >= g.start && t < g.end => 0.5 * g.amplitude * (1.0 - (2.0 * PI * (t - g.start) / (g.end - g.start)).cos()),
            _ => 0.0,
        };
        1.0 + rise
    }

    /// Force per length at span share r = s / L at time t (root-frame components: lift +z,
    /// drag −y).
    pub fn force(&self, r: f64, t: f64) -> Vector3<f64> {
        let lift = self.lift_tip * r * r * self.factor(t);
        Vector3::new(0.0, -DRAG_RATIO * lift, lift)
    }

    /// Sets the station forces of `u` at time t for stations at span shares `r` (no moments).
    pub fn loads_into(&self, r: &[f64], t: f64, u: &mut Inputs) {
        for (f, r) in u.aero_force.iter_mut().zip(r) {
            *f = self.force(*r, t);
        }
    }
}

/// Time-varying root motion in rotor mode, the cases the frozen iteration matrix is measured
/// on (tests/frozen_matrix.rs for its accuracy, examples/varying_motion for its cost): every
/// one at the nominal speed Ω₀ with the blade file's pitch, azimuth ψ = Ω₀ t unless said.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RootMotion {
    /// Constant pitch and speed, the hub at rest, no gravity.
    Constant,
    /// 2° of 1/rev cyclic pitch, with its rate and acceleration.
    CyclicPitch,
    /// Ω(t) = Ω₀ (1 + 0.05 sin 2π·1.5 t), a governed shaft speed's swing, with its Ω̇ and ψ.
    SpeedSwing,
    /// The hub heaving and rolling at 3 Hz and 0.9 Hz: hub acceleration 2 m/s², a roll rate
    /// of 0.05 rad/s amplitude, gravity on.
    MovingHub,
}

impl RootMotion {
    /// The rotor inputs at time t for nominal speed `w0` (rad/s).
    pub fn rotor_inputs(self, w0: f64, t: f64) -> RotorInputs {
        let mut r = RotorInputs::steady(w0);
        r.azimuth = w0 * t;
        match self {
            RootMotion::Constant => {}
            RootMotion::CyclicPitch => {
                let (amp, psi) = (2f64.to_radians(), w0 * t);
                r.pitch = amp * psi.sin();
                r.pitch_rate = amp * w0 * psi.cos();
                r.pitch_acc = -amp * w0 * w0 * psi.sin();
            }
            RootMotion::SpeedSwing => {
                let (e, nu) = (0.05, 2.0 * PI * 1.5);
                r.speed = w0 * (1.0 + e * (nu * t).sin());
                r.speed_dot = w0 * e * nu * (nu * t).cos();
                r.azimuth = w0 * (t + e * (1.0 - (nu * t).cos()) / nu);
            }
            RootMotion::MovingHub => {
                let (nh, nr) = (2.0 * PI * 3.0, 2.0 * PI * 0.9);
                r.hub_acc = Vector3::new(0.0, 0.0, 2.0 * (nh * t).sin());
                r.hub_omega = Vector3::new(0.05 * (nr * t).sin(), 0.0, 0.0);
                r.hub_omega_dot = Vector3::new(0.05 * nr * (nr * t).cos(), 0.0, 0.0);
                r.gravity = Vector3::new(0.0, 0.0, -9.81);
            }
        }
        r
    }
}
