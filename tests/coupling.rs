//! Two-way coupling (issue 21): the outputs' acceleration and the blade's interface inertia.
//! Expected values from closed forms: the particular solution of the semi-discrete equations
//! under a sinusoidal root acceleration, the effective modal masses of a uniform cantilever
//! (φ_i = cosh βx − cos βx − σ(sinh βx − sin βx): m_eff,i / m = (2σ_i / β_i L)²) and the
//! linearity of the loads in the root accelerations.

#![allow(clippy::needless_range_loop)] // 6 × 6 index loops read as the matrices they check
mod common;
use common::*;
use ffr_blade::linalg::{Band, BandLu};
use ffr_blade::model::*;
use ffr_blade::sim::*;
use nalgebra::Vector3;
use std::f64::consts::PI;

fn options(form: Form, h: f64) -> DynamicsOptions {
    DynamicsOptions { rho_inf: 0.8, h_max: h, form, initial: InitialState::Rest, model: ModelOptions::default() }
}

fn lag_blade() -> Blade {
    let u = Uniform { length: 5.0, mass: 7.0, ei_flap: 2e5, ei_lag: 2e4, gj: 1e4, ea: 1e8, m_xixi: 1e-3, m_etaeta: 1e-3, elements: 16 };
    uniform_blade(&u)
}

/// Largest |root load − its value on the particular solution| over 0.4 s of a root
/// acceleration a₀ = A sin(ωt) ŷ (the lag force), or with `spin` of an angular acceleration
/// ω̇ = A sin(ωt) ẑ from rest (the lag moment), integrated at step h (communication step h).
fn particular_solution_error(h: f64, spin: bool) -> (f64, f64) {
    let blade = lag_blade();
    let (amp, w) = (1e-3, 2.0 * PI * 2.0);
    let mut sim = Simulator::new(&blade, options(Form::Nodal, h)).unwrap();
    let mut oracle = Simulator::new(&blade, options(Form::Nodal, h)).unwrap();
    let ns = sim.model.aero.station_count();
    let n = sim.model.n;
    // q_p(t) = −A sin(ωt) Z, (K_s − ω² M) Z = Q (the steady load of β = e_y, or of Ã = −ẽ_z:
    // Ã = ω̇̃ + ω̃ω̃ with the O(A²) ω̃ω̃ left out, as the O(A²) stress stiffening and Coriolis
    // terms are: A = 1e-3)
    let inv = &sim.model.inv;
    let mut a = Band::zeros(n, inv.mass.kd());
    a.set_combination(&[(1.0, &inv.k_s), (-w * w, &inv.mass)]);
    let mut lu = BandLu::new(n, inv.mass.kd());
    lu.factor(&a).unwrap();
    let mut z = if spin {
        // ẽ_z = [[0, −1, 0], [1, 0, 0], [0, 0, 0]]: Ã = A sin(ωt) ẽ_z, Q = −(Q_Ã01 − Q_Ã10) per unit
        inv.q_field[3 + 1].iter().zip(&inv.q_field[3 + 3]).map(|(q01, q10)| q01 - q10).collect::<Vec<f64>>()
    } else {
        inv.q_field[1].clone()
    };
    lu.solve(&mut z);
    let motion = |t: f64| {
        if spin {
            HubMotion {
                omega: Vector3::new(0.0, 0.0, amp / w * (1.0 - (w * t).cos())),
                omega_dot: Vector3::new(0.0, 0.0, amp * (w * t).sin()),
                ..Default::default()
            }
        } else {
            HubMotion { acc: Vector3::new(0.0, amp * (w * t).sin(), 0.0), ..Default::default() }
        }
    };
    let exact = |t: f64| -> (Vec<f64>, Vec<f64>) {
        (z.iter().map(|zi| -amp * (w * t).sin() * zi).collect(), z.iter().map(|zi| -amp * w * (w * t).cos() * zi).collect())
    };
    let u0 = Inputs::new(ns, motion(0.0));
    sim.initialize(0.0, &u0).unwrap();
    let (x0, v0) = exact(0.0);
    sim.set_state_consistent(0.0, &x0, &v0).unwrap();
    oracle.initialize(0.0, &u0).unwrap();
    let (mut out, mut want) = (Outputs::new(ns), Outputs::new(ns));
    let (mut err, mut peak) = (0.0f64, 0.0f64);
    let steps = (0.4 / h).round() as usize;
    for k in 1..=steps {
        sim.step_varying(h, &mut |t, buf| buf.motion = motion(t)).unwrap();
        let t = k as f64 * h;
        sim.outputs(&mut out);
        let (x, v) = exact(t);
        oracle.set_inputs(&Inputs::new(ns, motion(t))).unwrap();
        oracle.set_state_consistent(t, &x, &v).unwrap();
        oracle.outputs(&mut want);
        let (got, exact) = if spin { (out.root_moment[2], want.root_moment[2]) } else { (out.root_force[1], want.root_force[1]) };
        err = err.max((got - exact).abs());
        peak = peak.max(exact.abs());
    }
    (err, peak)
}

#[test]
fn the_root_loads_converge_at_second_order_on_a_smooth_root_acceleration() {
    for spin in [false, true] {
        let e: Vec<(f64, f64)> = [2e-3, 1e-3, 5e-4].iter().map(|h| particular_solution_error(*h, spin)).collect();
        for (k, pair) in e.windows(2).enumerate() {
            let ratio = pair[0].0 / pair[1].0;
            eprintln!("spin {spin}, h/{}: error {:.3e} of peak {:.3e}, ratio {ratio:.2}", 1 << k, pair[0].0, pair[0].1);
            assert!(ratio > 3.2, "spin {spin}: halving h divides the root-load error by {ratio:.2}, not ~4 (second order): {e:?}");
        }
        assert!(e[1].0 < 1e-2 * e[1].1, "spin {spin}: error {:.3e} of peak {:.3e} at h = 1 ms", e[1].0, e[1].1);
    }
}

#[test]
fn after_a_jump_in_the_root_angular_acceleration_the_moment_opposes_it_from_the_first_step() {
    let blade = lag_blade();
    let mut sim = Simulator::new(&blade, options(Form::Nodal, 1e-3)).unwrap();
    let ns = sim.model.aero.station_count();
    sim.initialize(0.0, &Inputs::new(ns, HubMotion::default())).unwrap();
    let jump = HubMotion { omega_dot: Vector3::new(0.0, 0.0, 10.0), ..Default::default() };
    let inputs = Inputs::new(ns, jump);
    // rigid inertia about the root lag axis, closed form: m L³ / 3
    let i_b = 7.0 * 5f64.powi(3) / 3.0;
    let mut out = Outputs::new(ns);
    let mut last = 0.0;
    for k in 0..6 {
        sim.step(&inputs, 1e-3).unwrap();
        sim.outputs(&mut out);
        let mz = out.root_moment[2];
        eprintln!("step {k}: root moment z {mz:.4} N·m (rigid −I Ω̇ = {:.1})", -i_b * 10.0);
        assert!(mz < 0.0 && mz <= last, "step {k}: the root moment {mz} does not grow against the acceleration (before it: {last})");
        if k == 0 {
            assert!(mz.abs() < 0.05 * i_b * 10.0, "the first answer {mz} is not the small instantaneous inertia's");
        }
        last = mz;
    }
}

/// A uniform cantilever whose five lowest modes are its flap bending modes (lag, torsion and
/// axial far above): L = 5 m, m = 7 kg/m.
fn flap_blade(elements: usize) -> Blade {
    let u = Uniform { length: 5.0, mass: 7.0, ei_flap: 2e4, ei_lag: 1e8, gj: 1e4, ea: 1e8, m_xixi: 1e-3, m_etaeta: 1e-3, elements };
    uniform_blade(&u)
}

/// Mode i (1-based) of a uniform clamped-free Euler–Bernoulli beam: β_i L and
/// φ(ξ) = cosh βξ − cos βξ − σ (sinh βξ − sin βξ), ξ = x / L (∫₀¹ φ² dξ = 1).
fn cantilever_mode(i: usize) -> (f64, impl Fn(f64) -> f64) {
    // roots of cos βL cosh βL = −1 by Newton from the asymptote (2i − 1)π/2
    let mut b = if i == 1 { 1.875 } else { (2 * i - 1) as f64 * PI / 2.0 };
    for _ in 0..50 {
        let f = b.cos() * b.cosh() + 1.0;
        let df = -b.sin() * b.cosh() + b.cos() * b.sinh();
        b -= f / df;
    }
    let sigma = (b.sinh() - b.sin()) / (b.cosh() + b.cos());
    (b, move |x: f64| (b * x).cosh() - (b * x).cos() - sigma * ((b * x).sinh() - (b * x).sin()))
}

/// ∫₀¹ g dξ by composite Simpson on 2000 panels.
fn integrate(g: impl Fn(f64) -> f64) -> f64 {
    let n = 2000;
    let h = 1.0 / n as f64;
    (0..=n)
        .map(|k| {
            g(k as f64 * h)
                * if k == 0 || k == n {
                    1.0
                } else if k % 2 == 1 {
                    4.0
                } else {
                    2.0
                }
        })
        .sum::<f64>()
        * h
        / 3.0
}

#[test]
fn the_modal_interface_mass_is_the_rigid_mass_less_the_kept_modes_effective_masses() {
    // M_I = M_RR − Σ_i L_i L_iᵀ over the kept modes: flap translation m L (1 − Σ (2σ_i/β_iL)²),
    // flap rotation about the root m L³/3 − Σ (m L² ∫ξφ_i)² / (m L) (closed-form mode shapes)
    let (l, m) = (5.0, 7.0);
    let blade = flap_blade(16);
    for modes in [1usize, 2, 4] {
        let form = Form::Modal { modes, reference_speed: 0.0 };
        let mut sim = Simulator::new(&blade, options(form, 1e-3)).unwrap();
        let ns = sim.model.aero.station_count();
        sim.initialize(0.0, &Inputs::new(ns, HubMotion::default())).unwrap();
        let mi = sim.interface_mass();
        let (mut kept_t, mut kept_r) = (0.0, 0.0);
        for i in 1..=modes {
            let (_, phi) = cantilever_mode(i);
            let (a, b) = (integrate(&phi), integrate(|x| x * phi(x)));
            kept_t += m * l * a * a;
            kept_r += m * l * l * l * b * b;
        }
        let (want_t, want_r) = (m * l - kept_t, m * l.powi(3) / 3.0 - kept_r);
        eprintln!("{modes} modes: M_I zz {:.5} (closed form {want_t:.5}), θyθy {:.5} ({want_r:.5})", mi[2][2], mi[4][4]);
        assert!(rel(mi[2][2], want_t) < 2e-3, "{modes} modes: flap translation {} against {want_t}", mi[2][2]);
        assert!(rel(mi[4][4], want_r) < 5e-3, "{modes} modes: flap rotation {} against {want_r}", mi[4][4]);
        // lag, axial and torsion modes are not kept: their rigid masses stay whole
        assert!(rel(mi[0][0], m * l) < 1e-9 && rel(mi[1][1], m * l) < 1e-9, "{:?}", mi);
        assert!(rel(mi[5][5], m * l.powi(3) / 3.0 + 1e-3 * l) < 1e-6, "lag rotation {}", mi[5][5]);
    }
}

#[test]
fn the_nodal_interface_mass_converges_to_the_rigid_mass_less_the_resolved_modes_effective_masses() {
    // at the resolution of the internal step the outputs answer an input change through the
    // modes below 0.3 / h_max (300 rad/s at 1 ms: flap 1–4 at 7.5, 47, 132, 259 rad/s; flap 5 at
    // 427, lag 1 at 531 and the rest above), the others carried rigidly: the nodal model's
    // interface mass converges under refinement to m L (1 − Σ_{i≤4} (2σ_i/β_iL)²) in flap
    // translation, to the whole rigid mass where no mode is resolved; symmetric and positive
    let (l, m) = (5.0, 7.0);
    let (mut kept_t, mut kept_r) = (0.0, 0.0);
    for i in 1..=4 {
        let (_, phi) = cantilever_mode(i);
        let (a, b) = (integrate(&phi), integrate(|x| x * phi(x)));
        kept_t += m * l * a * a;
        kept_r += m * l.powi(3) * b * b;
    }
    let (want_t, want_r) = (m * l - kept_t, m * l.powi(3) / 3.0 - kept_r);
    let mut errors = vec![];
    for elements in [8usize, 16, 32] {
        let mut sim = Simulator::new(&flap_blade(elements), options(Form::Nodal, 1e-3)).unwrap();
        assert_eq!(sim.soft_modes(), 4, "{elements} elements: the modes below 300 rad/s are flap 1–4");
        let ns = sim.model.aero.station_count();
        sim.initialize(0.0, &Inputs::new(ns, HubMotion::default())).unwrap();
        let mi = sim.interface_mass();
        let scale = mi.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
        for r in 0..6 {
            for c in 0..6 {
                assert!((mi[r][c] - mi[c][r]).abs() < 1e-9 * scale, "M_I[{r}][{c}] {} vs {}", mi[r][c], mi[c][r]);
            }
            assert!(mi[r][r] > 0.0, "{elements} elements: diagonal {r} = {}", mi[r][r]);
        }
        eprintln!("{elements} elements: M_I zz {:.5} (closed form {want_t:.5}), θyθy {:.5} ({want_r:.5})", mi[2][2], mi[4][4]);
        assert!(rel(mi[0][0], m * l) < 1e-9 && rel(mi[1][1], m * l) < 1e-9, "{mi:?}");
        assert!(rel(mi[5][5], m * l.powi(3) / 3.0 + 1e-3 * l) < 1e-6, "lag rotation {}", mi[5][5]);
        errors.push(rel(mi[2][2], want_t));
        assert!(rel(mi[4][4], want_r) < 2e-2, "{elements} elements: flap rotation {} against {want_r}", mi[4][4]);
    }
    assert!(errors[2] < 2e-3 && errors[2] <= errors[0], "flap translation against the closed form: {errors:?}");
}
