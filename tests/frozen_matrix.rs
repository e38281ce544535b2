//! The iteration matrix factorised only when the motion has drifted (src/sim/drift.rs)
//! against the exact per-step refactorisation (tolerance 0: S factorised at every change of
//! K or C, the integrator before issue 22) under time-varying root motion: a 1/rev cyclic
//! pitch, a varying shaft speed and a moving hub, with station loads that change at every
//! communication step, on the default blade, nodal and modal. Every output channel agrees to
//! 1e-6 of its peak over the run; the factorisations the frozen matrix saves are counted
//! (the speed itself is in `bash packaging/bench`, not asserted here).

use ffr_blade::model::Blade;
use ffr_blade::sim::rotor::{self, AeroFrame};
use ffr_blade::sim::scenario::RootMotion;
use ffr_blade::sim::{DynamicsOptions, Form, Inputs, Simulator};
use nalgebra::Vector3;

/// Every output at each communication point of a 0.6 s run with 10 ms steps, and the
/// factorisations it took.
fn run(blade: &Blade, form: Form, s: RootMotion, tolerance: f64) -> (Vec<Vec<f64>>, u64) {
    let options = DynamicsOptions { form, ..Default::default() };
    let mut sim = Simulator::new(blade, options).unwrap();
    sim.set_refactor_tolerance(tolerance).unwrap();
    let ns = sim.model.aero.station_count();
    let w0 = blade.rotor.nominal_speed;
    let time: Vec<f64> = (0..=60).map(|k| 0.01 * k as f64).collect();
    let mut rows = Vec::new();
    // station lift held over each communication step, changed at every point (as a master
    // hands it), so K's load stiffness moves too
    let lift = |t: f64, u: &mut Inputs| {
        let k = (t / 0.01 + 1e-9).floor();
        for (i, f) in u.aero_force.iter_mut().enumerate() {
            *f = Vector3::new(0.0, 5.0 * i as f64, 60.0 * (i + 1) as f64 * (1.0 + 0.2 * (0.7 * k).sin()));
        }
    };
    rotor::run(
        &mut sim,
        &blade.rotor,
        &time,
        AeroFrame::Root,
        &mut |t, r, u| {
            *r = s.rotor_inputs(w0, t);
            lift(t, u);
        },
        &mut |p| {
            let o = p.outputs;
            let mut row: Vec<f64> = [o.root_force, o.root_moment, o.tip_disp, o.tip_rot].iter().flat_map(|v| v.iter().copied()).collect();
            row.extend(o.aero_disp.iter().chain(&o.aero_vel).chain(&o.aero_rot).flat_map(|v| v.iter().copied()));
            row.extend(p.shaft.force.iter().chain(p.shaft.moment.iter()).copied());
            rows.push(row);
        },
    )
    .unwrap();
    assert_eq!(rows[0].len(), 12 + 9 * ns + 6);
    (rows, sim.factorisations())
}

fn check(form: Form, label: &str) {
    let blade = ffr_blade::io::default_blade();
    for s in [RootMotion::CyclicPitch, RootMotion::SpeedSwing, RootMotion::MovingHub] {
        let (exact, n_exact) = run(&blade, form, s, 0.0);
        let (frozen, n_frozen) = run(&blade, form, s, ffr_blade::sim::drift::DEFAULT_REFACTOR_TOLERANCE);
        let mut worst: (f64, usize) = (0.0, 0);
        for c in 0..exact[0].len() {
            let peak = exact.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
            let diff = exact.iter().zip(&frozen).map(|(a, b)| (a[c] - b[c]).abs()).fold(0.0, f64::max);
            if peak > 0.0 && diff / peak > worst.0 {
                worst = (diff / peak, c);
            }
        }
        println!(
            "{label} {s:?}: factorisations {n_exact} exact, {n_frozen} frozen; worst output difference {:.2e} of its peak (channel {})",
            worst.0, worst.1
        );
        assert!(worst.0 <= 1e-6, "{label} {s:?}: channel {} differs by {:.2e} of its peak", worst.1, worst.0);
        // every internal step of the exact run refactorises; the frozen one saves most
        assert!(n_exact >= 590, "{label} {s:?}: the exact run factorised only {n_exact} times");
        assert!(n_frozen * 2 <= n_exact, "{label} {s:?}: {n_frozen} factorisations of {n_exact}");
    }
}

#[test]
fn nodal_outputs_under_time_varying_motion_match_per_step_refactorisation() {
    check(Form::Nodal, "nodal");
}

#[test]
fn modal_outputs_under_time_varying_motion_match_per_step_refactorisation() {
    let blade = ffr_blade::io::default_blade();
    check(Form::Modal { modes: 20, reference_speed: blade.rotor.nominal_speed }, "modal");
}

/// A state saved between communication steps and set again continues exactly as the run it
/// came from, bit for bit, although the iteration matrix is frozen within steps: it is made
/// current at the first internal step of each (theory §9.3). The run being continued had
/// held a matrix factorised at another motion when it reached the saved point.
#[test]
fn a_restored_state_continues_bit_for_bit_under_cyclic_pitch() {
    let blade = ffr_blade::io::default_blade();
    let mut sim = Simulator::new(&blade, DynamicsOptions::default()).unwrap();
    let w0 = blade.rotor.nominal_speed;
    let ns = sim.model.aero.station_count();
    let mut u = Inputs::new(ns, Default::default());
    let mut inputs_at = |t: f64, buf: &mut Inputs| {
        let r = RootMotion::CyclicPitch.rotor_inputs(w0, t);
        for (i, f) in buf.aero_force.iter_mut().enumerate() {
            *f = Vector3::new(0.0, 0.0, 50.0 * (i + 1) as f64);
        }
        rotor::drive(&blade.rotor, &r, AeroFrame::Root, buf);
    };
    inputs_at(0.0, &mut u);
    sim.initialize(0.0, &u).unwrap();
    let mut out = ffr_blade::sim::Outputs::new(ns);
    let mut record = |sim: &mut Simulator| {
        sim.outputs(&mut out);
        [out.root_force, out.root_moment, out.tip_disp, out.tip_rot].map(|v| v.map(f64::to_bits))
    };
    for _ in 0..7 {
        sim.step_varying(0.01, &mut inputs_at).unwrap();
    }
    // saved at t = 0.07 s, mid-window of the frozen matrix
    let (x, v, a) = sim.state();
    let (x, v, a, t) = (x.to_vec(), v.to_vec(), a.to_vec(), sim.time);
    let held = sim.inputs().clone();
    let first: Vec<_> = (0..5)
        .map(|_| {
            sim.step_varying(0.01, &mut inputs_at).unwrap();
            record(&mut sim)
        })
        .collect();
    sim.set_state(t, &x, &v, &a).unwrap();
    sim.set_inputs(&held).unwrap();
    let again: Vec<_> = (0..5)
        .map(|_| {
            sim.step_varying(0.01, &mut inputs_at).unwrap();
            record(&mut sim)
        })
        .collect();
    assert_eq!(first, again, "the restored run differs from the one it was saved from");
}
