//! What a master needs to couple the blade to a hub that moves because of it (issue 21,
//! docs/theory.md §9): the blade's instantaneous interface mass at the root and at the hub
//! centre, the loads with that inertia taken out, and the exact change of the loads and of
//! the shaft-frame outputs for a change of any input (the FMU's directional derivatives).
//!
//! At a communication point the root loads are those of the consistent acceleration
//! ([`Simulator::outputs`]) and so, at the state held, affine in the accelerations of the
//! root: [F; M]_P = free_P − M_P [a₀; ω̇]_P, M_P = [`Simulator::interface_mass`]. In the shaft
//! frame, with T the map of the hub centre's acceleration and the shaft frame's angular
//! acceleration (a_S, α_S) onto (a₀, ω̇)_P, [F; M]_S = Tᵀ [F; M]_P and M_S = Tᵀ M_P T.
//!
//! Packed layout of [`InterfaceOutputs`] (what the FMU's `root.mass_*`, `root.*_free`,
//! `shaft.mass_*`, `shaft.*_free` address; each 3 × 3 block row by row):
//!
//! ```text
//! M_P: tt (9) | tr (9) | rt (9) | rr (9) | F_P free (3) | M_P free (3) | the same for S
//! ```

use super::rotor::{RotorInputs, ShaftOutputs, ROTOR_INPUTS};
use super::signals::{Inputs, Outputs};
use super::Simulator;
use crate::linalg::tilde;
use crate::model::kinematics::RootFrame;
use crate::model::loads::AeroModel;
use crate::model::{HubMotion, Rotor};
use nalgebra::{Matrix3, Matrix6, Rotation3, Vector3, Vector6};

/// Packed interface outputs: two 6 × 6 masses and two free load pairs.
pub const INTERFACE_OUTPUTS: usize = 84;

/// The blade's interface inertia and its inertia-free loads.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct InterfaceOutputs {
    /// −∂[F; M]_P/∂[a₀; ω̇]_P at the root origin, root frame (kg, kg·m, kg·m²).
    pub root_mass: Matrix6<f64>,
    /// [F; M]_P + M_P [a₀; ω̇]_P: the root loads of the root motion without its
    /// accelerations (its velocities, gravity and the station loads kept).
    pub root_free: Vector6<f64>,
    /// Tᵀ M_P T about the hub centre, shaft frame, on (a_S, α_S).
    pub shaft_mass: Matrix6<f64>,
    /// [F; M]_S + M_S [a_S; α_S]: the shaft loads with the hub centre's acceleration and the
    /// shaft frame's angular acceleration taken out (the blade's own pitch acceleration kept).
    pub shaft_free: Vector6<f64>,
}

/// T: (a_S, α_S) ↦ (a₀, ω̇)_P, [[Rᵀ, −Rᵀ r̃], [0, Rᵀ]] with R = P → S and r the root in S.
pub fn shaft_to_root(frame: &RootFrame) -> Matrix6<f64> {
    block_map(&frame.shaft_from_root.transpose(), &frame.root_in_shaft)
}

/// [[A, −A r̃], [0, A]].
fn block_map(rt: &Matrix3<f64>, r: &Vector3<f64>) -> Matrix6<f64> {
    let mut t = Matrix6::zeros();
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(rt);
    t.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-rt * tilde(r)));
    t.fixed_view_mut::<3, 3>(3, 3).copy_from(rt);
    t
}

fn stack(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a[0], a[1], a[2], b[0], b[1], b[2])
}

impl InterfaceOutputs {
    /// The interface outputs at the simulator's state and inputs, its root-frame outputs
    /// `out` and shaft-frame outputs `shaft` of a blade standing in `frame` (`hub_moves`:
    /// whether the frame's hub accelerations are the motion's, rotor mode; else a hub at rest).
    /// Six load tangents and one 6 × 6 product; no allocation.
    pub fn evaluate(&mut self, sim: &mut Simulator, frame: &RootFrame, hub_moves: bool, out: &Outputs, shaft: &ShaftOutputs) {
        let m = sim.interface_mass();
        let mp = Matrix6::from_fn(|r, k| m[r][k]);
        self.set(mp, &sim.inputs().motion, frame, hub_moves, out, shaft);
    }

    fn set(&mut self, mp: Matrix6<f64>, motion: &HubMotion, frame: &RootFrame, hub_moves: bool, out: &Outputs, shaft: &ShaftOutputs) {
        let t = shaft_to_root(frame);
        self.root_mass = mp;
        self.root_free = stack(&out.root_force, &out.root_moment) + mp * stack(&motion.acc, &motion.omega_dot);
        self.shaft_mass = t.transpose() * mp * t;
        let (a, w) = if hub_moves { (frame.shaft_acc, frame.shaft_omega_dot) } else { (Vector3::zeros(), Vector3::zeros()) };
        self.shaft_free = stack(&shaft.force, &shaft.moment) + self.shaft_mass * stack(&a, &w);
    }

    /// The value at packed index `index` (see the module documentation).
    pub fn get(&self, index: usize) -> Option<f64> {
        if index >= INTERFACE_OUTPUTS {
            return None;
        }
        let (half, k) = (index / 42, index % 42);
        let (m, free) = if half == 0 { (&self.root_mass, &self.root_free) } else { (&self.shaft_mass, &self.shaft_free) };
        Some(if k < 36 {
            // blocks tt, tr, rt, rr, each row by row
            let (block, e) = (k / 9, k % 9);
            let (r0, c0) = [(0, 0), (0, 3), (3, 0), (3, 3)][block];
            m[(r0 + e / 3, c0 + e % 3)]
        } else {
            free[k - 36]
        })
    }
}

/// The root frame's change for a change of the rotor inputs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameTangent {
    pub motion: HubMotion,
    pub shaft_from_root: Matrix3<f64>,
    pub omega_from_hub: Vector3<f64>,
    pub shaft_acc: Vector3<f64>,
    pub shaft_omega_dot: Vector3<f64>,
}

impl FrameTangent {
    fn add(&mut self, s: f64, a: &RootFrame, b: &RootFrame) {
        let m = &mut self.motion;
        m.omega += s * (a.motion.omega - b.motion.omega);
        m.omega_dot += s * (a.motion.omega_dot - b.motion.omega_dot);
        m.acc += s * (a.motion.acc - b.motion.acc);
        m.gravity += s * (a.motion.gravity - b.motion.gravity);
        self.shaft_from_root += s * (a.shaft_from_root - b.shaft_from_root);
        self.omega_from_hub += s * (a.omega_from_hub - b.omega_from_hub);
        self.shaft_acc += s * (a.shaft_acc - b.shaft_acc);
        self.shaft_omega_dot += s * (a.shaft_omega_dot - b.shaft_omega_dot);
    }
}

/// Number of samples of the angle derivative: exact for trigonometric polynomials of degree 3.
const ANGLE_SAMPLES: usize = 7;

/// The exact change of `r.frame(rotor)` for a change `d` of the rotor inputs, input by input.
/// Every quantity of the frame is a polynomial of degree ≤ 2 in each rate and acceleration
/// input (ω linear in Ω, θ̇ and ω_H; a₀ quadratic through ω × (ω × r)), so a central difference
/// of any step is its exact derivative; and a trigonometric polynomial of degree ≤ 2 in each of
/// the two angles (ψ, θ), so the derivative of its trigonometric interpolant on 7 equally
/// spaced samples is (Trefethen, Spectral Methods in MATLAB, ch. 3). No allocation.
pub fn frame_tangent(rotor: &Rotor, r: &RotorInputs, d: &RotorInputs) -> FrameTangent {
    let mut t = FrameTangent::default();
    for k in 0..ROTOR_INPUTS {
        let dk = d.get(k).unwrap_or(0.0);
        if dk == 0.0 {
            continue;
        }
        let u = r.get(k).unwrap_or(0.0);
        let at = |x: f64| {
            let mut q = *r;
            q.set(k, x);
            q.frame(rotor)
        };
        let angle = k == 0 || k == 3;
        if angle {
            let h = 2.0 * std::f64::consts::PI / ANGLE_SAMPLES as f64;
            let base = at(u);
            for j in 1..ANGLE_SAMPLES {
                let w = 0.5 * if j % 2 == 1 { 1.0 } else { -1.0 } / (j as f64 * h / 2.0).sin();
                t.add(dk * w, &at(u + j as f64 * h), &base);
            }
        } else {
            let s = u.abs().max(1.0);
            t.add(dk / (2.0 * s), &at(u + s), &at(u - s));
        }
    }
    t
}

/// The exact change of the shaft-frame outputs for a change `dp` of the root-frame loads and
/// `df` of the frame (the deformation held): F_S = R F_P, M_S = R M_P + r × F_S, and each
/// station's position, velocity and axes of [`ShaftOutputs::evaluate`]. Into `ds`.
pub fn shaft_tangent(
    frame: &RootFrame,
    df: &FrameTangent,
    out: &Outputs,
    dp: (Vector3<f64>, Vector3<f64>),
    aero: &AeroModel,
    ds: &mut ShaftOutputs,
) {
    let (r, dr) = (frame.shaft_from_root, df.shaft_from_root);
    ds.force = dr * out.root_force + r * dp.0;
    ds.moment = dr * out.root_moment + r * dp.1 + frame.root_in_shaft.cross(&ds.force);
    for (j, s) in ds.stations.iter_mut().enumerate() {
        let sf = aero.station_frame(j);
        let p = sf.point + out.aero_disp[j];
        let rho = r.transpose() * frame.root_in_shaft + p;
        let drho = dr.transpose() * frame.root_in_shaft;
        let w = frame.omega_from_hub;
        let axes = Rotation3::new(out.aero_rot[j]).matrix() * sf.axes;
        let daxes = dr * axes;
        s.position = dr * p;
        s.velocity = dr * (w.cross(&rho) + out.aero_vel[j]) + r * (df.omega_from_hub.cross(&rho) + w.cross(&drho));
        s.chord = daxes.column(1).into_owned();
        s.normal = daxes.column(2).into_owned();
    }
}

/// The exact change of the interface outputs for a change `dmotion` of the root motion, `df`
/// of the frame, `dp` of the root loads and `dshaft` of the shaft loads (`hub_moves` as in
/// [`InterfaceOutputs::evaluate`]): M_P depends on the state alone, M_S = Tᵀ M_P T on the
/// frame, the free loads on both. Into `di`.
#[allow(clippy::too_many_arguments)]
pub fn interface_tangent(
    now: &InterfaceOutputs,
    frame: &RootFrame,
    hub_moves: bool,
    dmotion: &HubMotion,
    df: &FrameTangent,
    dp: (Vector3<f64>, Vector3<f64>),
    dshaft: &ShaftOutputs,
    di: &mut InterfaceOutputs,
) {
    let mp = now.root_mass;
    let t = shaft_to_root(frame);
    // T is linear in R (r is fixed in S)
    let dt = block_map(&df.shaft_from_root.transpose(), &frame.root_in_shaft);
    di.root_mass = Matrix6::zeros();
    di.root_free = stack(&dp.0, &dp.1) + mp * stack(&dmotion.acc, &dmotion.omega_dot);
    di.shaft_mass = dt.transpose() * mp * t + t.transpose() * mp * dt;
    let (a, w, da, dw) = if hub_moves {
        (frame.shaft_acc, frame.shaft_omega_dot, df.shaft_acc, df.shaft_omega_dot)
    } else {
        (Vector3::zeros(), Vector3::zeros(), Vector3::zeros(), Vector3::zeros())
    };
    di.shaft_free = stack(&dshaft.force, &dshaft.moment) + di.shaft_mass * stack(&a, &w) + now.shaft_mass * stack(&da, &dw);
}

/// The root-frame station loads' change when they are given in the shaft frame (v_P = Rᵀ v_S):
/// dv_P = dRᵀ v_S + Rᵀ dv_S, in place on `dl` (which holds dv_S), `l` the values in S.
pub fn turned_load_tangent(frame: &RootFrame, df: &FrameTangent, l: &Inputs, dl: &mut Inputs) {
    let (rt, drt) = (frame.shaft_from_root.transpose(), df.shaft_from_root.transpose());
    for (d, v) in dl.aero_force.iter_mut().zip(&l.aero_force).chain(dl.aero_moment.iter_mut().zip(&l.aero_moment)) {
        *d = drt * v + rt * *d;
    }
}
