//! The rotor kinematics (src/model/kinematics.rs) against numerical differentiation of the
//! exact positions: a hub that translates and rolls, a shaft speeding up, the pitch
//! oscillating. The root frame's orientation R(t) = R_IH Rz(ψ) Ry(−β_p) Rx(θ − θ_file) and
//! the root position x(t) = x_O + R_IH Rz(ψ) e e_x are written down directly; ω follows from
//! Rᵀ Ṙ = ω̃, ω̇ from differentiating ω, a₀ = Rᵀ ẍ, g = Rᵀ g_I, by central differences.

use ffr_blade::model::kinematics::{root_frame, RotorMotion};
use ffr_blade::model::{steady_rotation, Rotor};
use nalgebra::{Matrix3, Rotation3, Vector3};

fn rot(axis: Vector3<f64>, a: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), a).matrix()
}

const ROTOR: Rotor = Rotor { hub_radius: 0.45, nominal_speed: 40.0, precone: 0.05, pitch: 0.1 };
const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

// the prescribed motion, as functions of time
fn roll(t: f64) -> f64 {
    0.2 * (1.3 * t).sin()
}
fn centre(t: f64) -> Vector3<f64> {
    Vector3::new(3.0 * (0.7 * t).sin(), 0.5 * t * t, -2.0 * (1.1 * t).cos())
}
fn azimuth(t: f64) -> f64 {
    0.3 + 35.0 * t + 0.5 * 4.0 * t * t
}
fn pitch(t: f64) -> f64 {
    0.12 + 0.05 * (9.0 * t).sin()
}

fn hub_orientation(t: f64) -> Matrix3<f64> {
    rot(Vector3::x(), roll(t))
}

fn orientation(t: f64) -> Matrix3<f64> {
    hub_orientation(t) * rot(Vector3::z(), azimuth(t)) * rot(Vector3::y(), -ROTOR.precone) * rot(Vector3::x(), pitch(t) - ROTOR.pitch)
}

fn root_position(t: f64) -> Vector3<f64> {
    centre(t) + hub_orientation(t) * rot(Vector3::z(), azimuth(t)) * (ROTOR.hub_radius * Vector3::x())
}

fn d<T: std::ops::Sub<Output = T> + std::ops::Div<f64, Output = T>>(f: impl Fn(f64) -> T, t: f64, h: f64) -> T {
    (f(t + h) - f(t - h)) / (2.0 * h)
}

/// Body angular velocity from Rᵀ Ṙ = ω̃.
fn body_omega(t: f64) -> Vector3<f64> {
    let w = orientation(t).transpose() * d(orientation, t, 1e-5);
    Vector3::new(0.5 * (w[(2, 1)] - w[(1, 2)]), 0.5 * (w[(0, 2)] - w[(2, 0)]), 0.5 * (w[(1, 0)] - w[(0, 1)]))
}

fn motion_at(t: f64) -> RotorMotion {
    let rh = hub_orientation(t);
    RotorMotion {
        azimuth: azimuth(t),
        speed: d(azimuth, t, 1e-5),
        speed_dot: 4.0,
        pitch: pitch(t),
        pitch_rate: d(pitch, t, 1e-5),
        pitch_acc: (pitch(t + 1e-4) - 2.0 * pitch(t) + pitch(t - 1e-4)) / 1e-8,
        // the hub rolls about its own x axis: ω_H = roll′ e_x in H (and in the ground frame)
        hub_omega: d(roll, t, 1e-5) * Vector3::x(),
        hub_omega_dot: (roll(t + 1e-4) - 2.0 * roll(t) + roll(t - 1e-4)) / 1e-8 * Vector3::x(),
        hub_acc: rh.transpose() * ((centre(t + 1e-4) - 2.0 * centre(t) + centre(t - 1e-4)) / 1e-8),
        gravity: rh.transpose() * G,
    }
}

#[test]
fn root_frame_motion_equals_the_derivatives_of_the_exact_positions() {
    for t in [0.0, 0.37, 1.1] {
        let got = root_frame(&ROTOR, &motion_at(t)).motion;
        let r = orientation(t);
        let omega = body_omega(t);
        let omega_dot = d(body_omega, t, 1e-4);
        let acc = r.transpose() * ((root_position(t + 1e-4) - 2.0 * root_position(t) + root_position(t - 1e-4)) / 1e-8);
        let gravity = r.transpose() * G;
        let close = |a: Vector3<f64>, b: Vector3<f64>, scale: f64, what: &str| {
            assert!((a - b).norm() < 1e-5 * scale, "t = {t}: {what} {a:?}, from the positions {b:?}");
        };
        close(got.omega, omega, omega.norm(), "ω");
        close(got.omega_dot, omega_dot, omega_dot.norm().max(omega.norm_squared()), "ω̇");
        close(got.acc, acc, acc.norm(), "a₀");
        close(got.gravity, gravity, 9.81, "g");
        // the orientations too
        let f = root_frame(&ROTOR, &motion_at(t));
        assert!((hub_orientation(t) * f.hub_from_root - r).norm() < 1e-12);
    }
}

#[test]
fn steady_rotation_is_the_rotor_kinematics_at_constant_speed() {
    // ω = Ω (sin β_p, 0, cos β_p) and a₀ = −Ω² e times the in-plane direction, in the coned
    // frame, whatever the azimuth (no gravity, hub at rest)
    let w = 40.0;
    let m = steady_rotation(&ROTOR, w);
    let (sb, cb) = ROTOR.precone.sin_cos();
    assert!((m.omega - w * Vector3::new(sb, 0.0, cb)).norm() < 1e-12 * w);
    let acc = -w * w * ROTOR.hub_radius * Vector3::new(cb, 0.0, -sb);
    assert!((m.acc - acc).norm() < 1e-12 * acc.norm());
    for psi in [0.0, 1.0, 4.0] {
        let f = root_frame(&ROTOR, &RotorMotion { azimuth: psi, ..RotorMotion::steady(&ROTOR, w) });
        assert!((f.motion.omega - m.omega).norm() < 1e-12 * w && (f.motion.acc - m.acc).norm() < 1e-9);
    }
}
