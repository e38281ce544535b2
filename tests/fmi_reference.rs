//! The FMU's reference configuration (issue 24, docs/fmu.md "Reference configuration"):
//! `structure.reference`, the linearisation check's fmi2Warning at initialisation and once per
//! crossing, and the state bytes of a deflected reference. The blade is
//! tests/fixtures/coned_no_lift.toml (3° precone, flattened by 4.9 % of its length at 40 rad/s).
#![cfg(target_arch = "x86_64")]

use ffr_blade::fmi::config;
use ffr_blade::fmi::ffi::*;
use ffr_blade::fmi::variables::*;
use std::ffi::CString;

mod common;
use common::fmu::{callbacks, unique, Fmu};

const SPEED: f64 = 40.0;

fn resources() -> (std::path::PathBuf, CString) {
    // one directory per instance: the tests run in parallel
    let dir = std::env::temp_dir().join(format!("ffr-blade-{}-{}", unique("reference"), std::process::id())).join("resources");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/coned_no_lift.toml"), dir.join("coned.toml"))
        .unwrap();
    std::fs::write(dir.join(config::CONFIG_FILE), config::config_text(Some("coned.toml"), None, Some(10))).unwrap();
    let guid = CString::new(config::load(Some(&dir)).unwrap().guid).unwrap();
    (dir, guid)
}

/// A rotor-mode instance of the coned blade in Initialization Mode at `speed`, logging on.
fn coned(reference: i32, speed: f64) -> Fmu {
    let (dir, guid) = resources();
    let f = Fmu::instantiate(&unique("coned"), &guid, Some(&format!("file://{}", dir.display())), callbacks(), true).unwrap();
    f.set_reference(reference);
    unsafe {
        assert_eq!(fmi2SetInteger(f.c, &VR_HUB_FRAME, 1, &2), fmi2OK);
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
    }
    assert_eq!(f.set_real(VR_ROTOR_SPEED, speed), fmi2OK);
    f
}

fn warnings(f: &Fmu, from: usize) -> Vec<String> {
    f.since(from).into_iter().filter(|l| l.status == fmi2Warning && l.message.contains("vouches for")).map(|l| l.message).collect()
}

/// Steps of 1 ms from step `from` with the shaft speed `speed(t)` (no gravity: the azimuth
/// does not matter); the statuses of the steps.
fn run(f: &Fmu, from: usize, steps: usize, speed: impl Fn(f64) -> f64) -> Vec<fmi2Status> {
    let h = 1e-3;
    (from..from + steps)
        .map(|n| {
            let t = n as f64 * h;
            assert_eq!(f.set_real(VR_ROTOR_SPEED, speed(t)), fmi2OK);
            unsafe { fmi2DoStep(f.c, t, h, 0) }
        })
        .collect()
}

#[test]
fn the_undeformed_reference_warns_at_initialisation_and_the_deflected_one_does_not() {
    let f = coned(2, SPEED);
    let m = f.mark();
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, fmi2Warning);
    let w = warnings(&f, m);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].contains("undeformed blade") && w[0].contains("structure.reference = 1"), "{}", w[0]);
    // the blade stays beyond the limits: no second warning
    let m = f.mark();
    assert!(run(&f, 0, 200, |_| SPEED).iter().all(|s| *s == fmi2OK));
    assert!(warnings(&f, m).is_empty());
    // its linear steady tip deflection has no foreshortening (the elastica's is −6.02 mm)
    assert!(f.get_real(VR_TIP_DISP).abs() < 1e-3);

    let g = coned(1, SPEED);
    let m = g.mark();
    assert_eq!(unsafe { fmi2ExitInitializationMode(g.c) }, fmi2OK);
    // the steady state is the deflected reference: the elastica's tip (tests/deflected_reference.rs)
    let (x, z) = (g.get_real(VR_TIP_DISP), g.get_real(VR_TIP_DISP + 2));
    assert!((x + 6.025e-3).abs() < 5e-5 && (z + 0.24264).abs() < 5e-4, "tip ({x}, {z})");
    assert!(run(&g, 0, 200, |_| SPEED).iter().all(|s| *s == fmi2OK));
    assert!(warnings(&g, m).is_empty());
    // it holds still there: the reference is the steady state of the initial inputs
    assert!((g.get_real(VR_TIP_DISP + 2) - z).abs() < 1e-6 * z.abs());
}

#[test]
fn a_run_up_beyond_the_reference_warns_once_when_it_crosses() {
    // the deflected reference at rest; a smooth run-up to 40 rad/s over 2 s flattens the blade
    // far from it: one fmi2Warning at the crossing, none before or after
    let f = coned(1, 0.0);
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, fmi2OK);
    let m = f.mark();
    let ramp = |t: f64| if t < 2.0 { SPEED * (t / 2.0 - (std::f64::consts::PI * t).sin() / std::f64::consts::PI / 2.0) } else { SPEED };
    let statuses = run(&f, 0, 3000, ramp);
    let warned: Vec<usize> = statuses.iter().enumerate().filter(|(_, s)| **s == fmi2Warning).map(|(k, _)| k).collect();
    assert_eq!(warned.len(), 1, "warned at steps {warned:?}");
    assert!(statuses.iter().all(|s| *s == fmi2OK || *s == fmi2Warning));
    let w = warnings(&f, m);
    assert_eq!(w.len(), 1);
    assert!(w[0].contains("fmi2DoStep") && w[0].contains("deflected reference"), "{}", w[0]);
    // the crossing is on the way up, not at rest
    assert!(warned[0] > 300 && warned[0] < 2000, "warned at step {}", warned[0]);
}

#[test]
fn a_deflected_reference_survives_its_state_bytes() {
    let f = coned(1, SPEED);
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, fmi2OK);
    run(&f, 0, 100, |_| SPEED);
    let bytes = f.snapshot();
    let after: Vec<f64> = {
        run(&f, 100, 100, |_| SPEED);
        (0..3).map(|k| f.get_real(VR_TIP_DISP + k)).chain((0..3).map(|k| f.get_real(VR_SHAFT_MOMENT + k))).collect()
    };
    // a fresh instance with the undeformed reference takes the whole state, its reference too
    let g = coned(2, 0.0);
    assert_eq!(unsafe { fmi2ExitInitializationMode(g.c) }, fmi2OK);
    assert_eq!(g.load_state(&bytes), fmi2OK);
    let mut reference = 0;
    assert_eq!(unsafe { fmi2GetInteger(g.c, &VR_REFERENCE, 1, &mut reference) }, fmi2OK);
    assert_eq!(reference, 1);
    run(&g, 100, 100, |_| SPEED);
    let again: Vec<f64> = (0..3).map(|k| g.get_real(VR_TIP_DISP + k)).chain((0..3).map(|k| g.get_real(VR_SHAFT_MOMENT + k))).collect();
    assert_eq!(after, again);
}
