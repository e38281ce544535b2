//! The cost of time-varying root motion (issue 22): the simulator in rotor mode on the default
//! blade, 1 ms internal steps, 10 ms communication steps with station lift changed at each,
//! at constant pitch and speed against a 1/rev cyclic pitch of 2°, a ±5 % shaft-speed swing at
//! 1.5 Hz and a heaving, rolling hub with gravity (the scenarios of tests/frozen_matrix.rs),
//! nodal (20 elements) and modal (20 modes). Each with the iteration matrix frozen within the
//! drift tolerance (src/sim/drift.rs) and, as before issue 22, factorised at every change of
//! K or C (tolerance 0). Prints µs per internal step (min / median / max of the repetitions)
//! and the ratio of each time-varying case to the constant one. Used by packaging/bench;
//! `REPS` sets the repetitions (7), `SECONDS` the simulated time of each (1).

use ffr_blade::sim::rotor::{self, AeroFrame};
use ffr_blade::sim::scenario::RootMotion;
use ffr_blade::sim::{DynamicsOptions, Form, Simulator};
use std::time::Instant;

/// µs per internal step of one run.
fn run(form: Form, d: RootMotion, tolerance: Option<f64>, seconds: f64) -> f64 {
    let blade = ffr_blade::io::default_blade();
    let mut sim = Simulator::new(&blade, DynamicsOptions { form, ..Default::default() }).unwrap();
    if let Some(t) = tolerance {
        sim.set_refactor_tolerance(t).unwrap();
    }
    let w0 = blade.rotor.nominal_speed;
    let points = (seconds / 0.01).round() as usize;
    let time: Vec<f64> = (0..=points).map(|k| 0.01 * k as f64).collect();
    let start = Instant::now();
    rotor::run(
        &mut sim,
        &blade.rotor,
        &time,
        AeroFrame::Root,
        &mut |t, r, u| {
            *r = d.rotor_inputs(w0, t);
            let k = (t / 0.01 + 1e-9).floor();
            for (i, f) in u.aero_force.iter_mut().enumerate() {
                f[2] = 100.0 * i as f64 * (1.0 + 0.2 * (0.1 * k).sin());
            }
        },
        &mut |_| {},
    )
    .unwrap();
    1e6 * start.elapsed().as_secs_f64() / (10 * points) as f64
}

fn stats(mut v: Vec<f64>) -> [f64; 3] {
    v.sort_by(f64::total_cmp);
    [v[0], v[v.len() / 2], v[v.len() - 1]]
}

fn main() {
    let reps: usize = std::env::var("REPS").ok().and_then(|s| s.parse().ok()).unwrap_or(7);
    let seconds: f64 = std::env::var("SECONDS").ok().and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let w0 = ffr_blade::io::default_blade().rotor.nominal_speed;
    if let Ok(one) = std::env::var("ONLY") {
        // one case for a profiler: "modal" or "nodal", cyclic pitch, frozen
        let form = if one.starts_with("modal") { Form::Modal { modes: 20, reference_speed: w0 } } else { Form::Nodal };
        let d = if one.ends_with("constant") { RootMotion::Constant } else { RootMotion::CyclicPitch };
        println!("{one}: {:.2} us per step", run(form, d, None, seconds));
        return;
    }
    println!("time-varying root motion, rotor mode, 1 ms internal / 10 ms communication steps, {reps} runs of {seconds} s: µs per internal step (min / median / max), ratio of medians to constant motion");
    for (label, form) in [("nodal, 20 elements", Form::Nodal), ("modal, 20 modes", Form::Modal { modes: 20, reference_speed: w0 })] {
        for (tname, tol) in [("frozen within the drift tolerance", None), ("factorised at every change (before)", Some(0.0))] {
            let cost = |d: RootMotion| stats((0..reps).map(|_| run(form, d, tol, seconds)).collect());
            let constant = cost(RootMotion::Constant);
            print!("  {label}, {tname}: constant {:.2} / {:.2} / {:.2}", constant[0], constant[1], constant[2]);
            for (dname, d) in
                [("cyclic pitch", RootMotion::CyclicPitch), ("shaft speed", RootMotion::SpeedSwing), ("hub motion", RootMotion::MovingHub)]
            {
                let c = cost(d);
                print!("; {dname} {:.2} / {:.2} / {:.2} ({:.2}x)", c[0], c[1], c[2], c[1] / constant[1]);
            }
            println!();
        }
    }
}
