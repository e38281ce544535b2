//! Rotor kinematics: the motion of the blade-root (floating) frame from what a rotor code
//! has — shaft speed, azimuth, blade pitch and the motion of the non-rotating hub — and the
//! blade file's hub radius, precone and pitch. The one derivation used by the analyses
//! ([`steady_rotation`]), the time integration and the FMU's `rotor` mode
//! (docs/theory.md §1, figure docs/frames.svg).
//!
//! Frames, each a rotation of the one before:
//! - H, the non-rotating hub frame: origin at the hub centre, z up the shaft; it may move
//!   (fuselage motion: acceleration of its origin, angular velocity and acceleration);
//! - S, the shaft frame of this blade: H turned about z by the azimuth ψ, x toward the blade;
//! - C, the coned frame: S turned about −y by the precone β_p (x along the coned blade axis);
//! - P, the root frame the blade model lives in: C turned about x (the feathering axis) by
//!   θ − θ_file, the blade pitch θ minus the pitch already built into the blade geometry
//!   (`Rotor::pitch`, `pitch_deg` of the blade file). Its origin is the blade root, at hub
//!   radius e along x_S; the feathering axis passes through it.

use super::blade::Rotor;
use super::hub::HubMotion;
use nalgebra::{Matrix3, Rotation3, Vector3};

/// The rotor's state as a rotor code knows it (SI units, angles in rad).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RotorMotion {
    /// Azimuth ψ of this blade, about the hub z axis (rad).
    pub azimuth: f64,
    /// Shaft speed Ω = ψ̇ (rad/s) and its rate Ω̇ (rad/s²).
    pub speed: f64,
    pub speed_dot: f64,
    /// Blade pitch θ (total: collective + cyclic, positive leading edge up) and its first
    /// and second rates.
    pub pitch: f64,
    pub pitch_rate: f64,
    pub pitch_acc: f64,
    /// Acceleration of the hub centre (m/s²), angular velocity (rad/s) and angular
    /// acceleration (rad/s²) of the non-rotating hub frame, and gravity (m/s²), all in H.
    pub hub_acc: Vector3<f64>,
    pub hub_omega: Vector3<f64>,
    pub hub_omega_dot: Vector3<f64>,
    pub gravity: Vector3<f64>,
}

impl RotorMotion {
    /// Steady rotation at speed Ω with the blade file's pitch, the hub at rest, no gravity.
    pub fn steady(rotor: &Rotor, speed: f64) -> RotorMotion {
        RotorMotion { speed, pitch: rotor.pitch, ..Default::default() }
    }
}

/// The root frame's motion and orientation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RootFrame {
    /// ω, ω̇, a₀ and g in root-frame (P) components: the model's input.
    pub motion: HubMotion,
    /// Rotation from P to S components (v_S = R v_P) and from P to H.
    pub shaft_from_root: Matrix3<f64>,
    pub hub_from_root: Matrix3<f64>,
    /// The root point in S (e along x_S) (m).
    pub root_in_shaft: Vector3<f64>,
    /// Angular velocity of P relative to the non-rotating hub frame H, P components (rad/s):
    /// Ω about z_S plus the pitch rate about x_P.
    pub omega_from_hub: Vector3<f64>,
    /// The acceleration of the hub centre (m/s²) and the angular acceleration of the shaft
    /// frame S (rad/s²), both in S components: what a hub's equations of motion hold.
    pub shaft_acc: Vector3<f64>,
    pub shaft_omega_dot: Vector3<f64>,
}

/// A material point of the blade seen from the rotating shaft frame S.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ShaftPoint {
    /// Position from the hub centre (m), S components.
    pub position: Vector3<f64>,
    /// Velocity relative to the non-rotating hub frame H (what the air sees in hover, the
    /// hub's own translation velocity aside) (m/s), S components.
    pub velocity: Vector3<f64>,
}

impl RootFrame {
    /// The point at `r` from the blade root moving at `v` relative to the root frame (both
    /// in P components), from the hub centre in S: ρ = e x_S + R r and
    /// ρ̇|_H = R (ω_P/H × (Rᵀ e x_S + r) + v).
    pub fn point_in_shaft(&self, r: Vector3<f64>, v: Vector3<f64>) -> ShaftPoint {
        let rho = self.shaft_from_root.transpose() * self.root_in_shaft + r;
        ShaftPoint {
            position: self.root_in_shaft + self.shaft_from_root * r,
            velocity: self.shaft_from_root * (self.omega_from_hub.cross(&rho) + v),
        }
    }
}

/// Rotation about y by the angle a, as a matrix.
fn rot_y(a: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::y_axis(), a).matrix()
}
fn rot_x(a: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::x_axis(), a).matrix()
}
fn rot_z(a: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::z_axis(), a).matrix()
}

/// The root-frame motion of a blade in a rotor in motion `m`.
pub fn root_frame(rotor: &Rotor, m: &RotorMotion) -> RootFrame {
    root_frame_turned(rotor, m, m.pitch - rotor.pitch)
}

/// The same with the turn of P about x_C given as such: θ − θ_file, the pitch on top of the
/// blade file's (what the FMU's `rotor.pitch` input is), exactly as given (`m.pitch` unused).
pub fn root_frame_turned(rotor: &Rotor, m: &RotorMotion, turn: f64) -> RootFrame {
    let ez = Vector3::z();
    let ex = Vector3::x();
    let r_hs = rot_z(m.azimuth);
    let r_sc = rot_y(-rotor.precone);
    let r_cp = rot_x(turn);
    // S: absolute angular velocity and acceleration, S components
    let w_hub = r_hs.transpose() * m.hub_omega;
    let w_s = w_hub + m.speed * ez;
    let a_s = r_hs.transpose() * m.hub_omega_dot - (m.speed * ez).cross(&w_hub) + m.speed_dot * ez;
    // the root point, fixed in S
    let r = rotor.hub_radius * ex;
    let acc_s = r_hs.transpose() * m.hub_acc + a_s.cross(&r) + w_s.cross(&w_s.cross(&r));
    // C (constant rotation), then P (pitch about x)
    let (w_c, a_c, acc_c) = (r_sc.transpose() * w_s, r_sc.transpose() * a_s, r_sc.transpose() * acc_s);
    let w_cp = r_cp.transpose() * w_c;
    let omega = w_cp + m.pitch_rate * ex;
    let omega_dot = r_cp.transpose() * a_c - (m.pitch_rate * ex).cross(&w_cp) + m.pitch_acc * ex;
    let shaft_from_root = r_sc * r_cp;
    let hub_from_root = r_hs * shaft_from_root;
    let omega_from_hub = r_cp.transpose() * (r_sc.transpose() * (m.speed * ez)) + m.pitch_rate * ex;
    RootFrame {
        motion: HubMotion { omega, omega_dot, acc: r_cp.transpose() * acc_c, gravity: hub_from_root.transpose() * m.gravity },
        shaft_from_root,
        hub_from_root,
        root_in_shaft: r,
        omega_from_hub,
        shaft_acc: r_hs.transpose() * m.hub_acc,
        shaft_omega_dot: a_s,
    }
}

/// Steady rotation about the shaft at speed Ω (rad/s): ω = Ω (sin β_p, 0, cos β_p) in the
/// coned root frame, and the centripetal acceleration of the root at hub radius e
/// ([`root_frame`] of [`RotorMotion::steady`]).
pub fn steady_rotation(rotor: &Rotor, speed: f64) -> HubMotion {
    root_frame(rotor, &RotorMotion::steady(rotor, speed)).motion
}
