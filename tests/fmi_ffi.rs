//! The C API in-process: state machine, error paths, state bytes, equality with the library's
//! time integration, several instances. (The importers' view is in tests/python.)
#![cfg(target_arch = "x86_64")]

use ffr_blade::fmi::config;
use ffr_blade::fmi::ffi::*;
use ffr_blade::fmi::variables::*;
use ffr_blade::sim::{DynamicsOptions, Inputs, Outputs, Simulator};
use nalgebra::Vector3;
use std::ffi::{CStr, CString};

mod common;
use common::fmu::{blade_resources, callbacks, logged, since, unique, Fmu};

fn guid() -> CString {
    common::fmu::guid().to_owned()
}

fn instantiate(guid: &CStr) -> Option<Fmu> {
    Fmu::instantiate(&unique("test"), guid, None, callbacks(), false)
}

fn initialised() -> Fmu {
    Fmu::initialised("test")
}

fn set(f: &Fmu, vr: u32, v: f64) -> fmi2Status {
    f.set_real(vr, v)
}

fn get(f: &Fmu, vr: u32) -> f64 {
    f.get_real(vr)
}

fn aero_force_z(i: usize) -> u32 {
    STATION_BASE + STATION_STRIDE * i as u32 + OFF_AERO_FORCE + 2
}

#[test]
fn outputs_equal_the_library_time_integration_bitwise() {
    let f = instantiate(&guid()).unwrap();
    let blade = config::embedded(None).unwrap().blade;
    let ns = blade.aero.stations.len();
    unsafe {
        fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0);
        fmi2EnterInitializationMode(f.c);
    }
    set(&f, VR_HUB_OMEGA + 2, 44.4);
    set(&f, VR_HUB_GRAVITY + 2, -9.81);
    f.exit_initialization();
    // the FMU's default parameters: nodal, h_max 1 ms, ρ∞ 0.8, steady initial state, the
    // undeformed reference
    let opts = DynamicsOptions { initial: ffr_blade::sim::InitialState::Steady, ..DynamicsOptions::default() };
    let mut sim = Simulator::new(&blade, opts).unwrap();
    let mut inputs = Inputs::new(ns, Default::default());
    inputs.motion.omega = Vector3::new(0.0, 0.0, 44.4);
    inputs.motion.gravity = Vector3::new(0.0, 0.0, -9.81);
    sim.initialize(0.0, &inputs).unwrap();
    let mut out = Outputs::new(ns);
    let (mut t, h) = (0.0, 0.0025);
    for k in 0..200 {
        let load = 800.0 * (0.05 * k as f64).sin();
        for i in 0..ns {
            set(&f, aero_force_z(i), load * (i + 1) as f64 / ns as f64);
            inputs.aero_force[i].z = load * (i + 1) as f64 / ns as f64;
        }
        // (fmi2Warning where the loads carry the blade back across the linearisation check)
        let s = unsafe { fmi2DoStep(f.c, t, h, 1) };
        assert!(s == fmi2OK || s == fmi2Warning, "{s}");
        sim.step(&inputs, h).unwrap();
        t += h;
        sim.outputs(&mut out);
        for k3 in 0..3 {
            assert_eq!(get(&f, VR_ROOT_FORCE + k3), out.root_force[k3 as usize]);
            assert_eq!(get(&f, VR_ROOT_MOMENT + k3), out.root_moment[k3 as usize]);
            assert_eq!(get(&f, VR_TIP_DISP + k3), out.tip_disp[k3 as usize]);
            assert_eq!(get(&f, STATION_BASE + STATION_STRIDE * 3 + OFF_AERO_ROT + k3), out.aero_rot[3][k3 as usize]);
        }
    }
    let mut last = 0.0;
    assert_eq!(unsafe { fmi2GetRealStatus(f.c, 2, &mut last) }, fmi2OK);
    assert!((last - t).abs() < 1e-12);
}

#[test]
fn null_pointers_and_foreign_handles_are_errors_not_crashes() {
    unsafe {
        let null = std::ptr::null_mut();
        assert_eq!(fmi2SetupExperiment(null, 0, 0.0, 0.0, 0, 0.0), fmi2Error);
        assert_eq!(fmi2EnterInitializationMode(null), fmi2Error);
        assert_eq!(fmi2DoStep(null, 0.0, 1e-3, 0), fmi2Error);
        assert_eq!(fmi2GetReal(null, std::ptr::null(), 0, std::ptr::null_mut()), fmi2Error);
        assert_eq!(fmi2Reset(null), fmi2Error);
        fmi2FreeInstance(null);
        let mut garbage = [0u64; 8];
        assert_eq!(fmi2Terminate(garbage.as_mut_ptr() as fmi2Component), fmi2Error);
        // instantiate with NULL arguments
        let g = guid();
        assert!(fmi2Instantiate(std::ptr::null(), fmi2CoSimulation, g.as_ptr(), std::ptr::null(), &callbacks(), 0, 0).is_null());
        let name = CString::new("x").unwrap();
        assert!(fmi2Instantiate(name.as_ptr(), fmi2CoSimulation, std::ptr::null(), std::ptr::null(), &callbacks(), 0, 0).is_null());
        assert!(fmi2Instantiate(name.as_ptr(), fmi2CoSimulation, g.as_ptr(), std::ptr::null(), std::ptr::null(), 0, 0).is_null());
        assert!(fmi2Instantiate(name.as_ptr(), 0, g.as_ptr(), std::ptr::null(), &callbacks(), 0, 0).is_null(), "model exchange is refused");
    }
    let f = initialised();
    unsafe {
        let mut v = 0.0;
        assert_eq!(fmi2GetReal(f.c, std::ptr::null(), 1, &mut v), fmi2Error);
    }
    assert!(logged("must not be NULL"));
}

#[test]
fn wrong_guid_is_refused() {
    let bad = CString::new("{00000000-0000-4000-8000-000000000000}").unwrap();
    assert!(instantiate(&bad).is_none());
    assert!(logged("does not match"));
}

#[test]
fn illegal_call_sequences() {
    let f = instantiate(&guid()).unwrap();
    unsafe {
        assert_eq!(fmi2DoStep(f.c, 0.0, 1e-3, 0), fmi2Error);
        assert_eq!(fmi2ExitInitializationMode(f.c), fmi2Error);
        let (vr, mut v) = (VR_ROOT_FORCE, 0.0);
        assert_eq!(fmi2GetReal(f.c, &vr, 1, &mut v), fmi2Error);
        // the illegal calls did not spoil the instance
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2Error);
        assert_eq!(fmi2ExitInitializationMode(f.c), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), fmi2Error);
        assert_eq!(fmi2DoStep(f.c, 0.0, 1e-3, 0), fmi2OK);
        assert_eq!(fmi2Terminate(f.c), fmi2OK);
        assert_eq!(fmi2DoStep(f.c, 1e-3, 1e-3, 0), fmi2Error);
        assert_eq!(fmi2Reset(f.c), fmi2OK);
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
    }
    assert!(logged("Illegal call sequence"));
}

#[test]
fn bad_values_and_references() {
    let f = initialised();
    unsafe {
        let (vr, mut v) = (99_999u32, 0.0);
        assert_eq!(fmi2GetReal(f.c, &vr, 1, &mut v), fmi2Error);
        assert!(logged("unknown value reference 99999"));
    }
    let f = initialised();
    assert_eq!(set(&f, VR_HUB_OMEGA + 2, f64::NAN), fmi2Error);
    assert!(logged("hub.omega[3]"));
    let f = initialised();
    assert_eq!(set(&f, aero_force_z(4), f64::INFINITY), fmi2Error);
    assert!(logged("aero[5].force[3]"));
    let f = initialised();
    unsafe {
        let (vr, mut i) = (VR_ROOT_FORCE, 0i32);
        assert_eq!(fmi2GetInteger(f.c, &vr, 1, &mut i), fmi2Error);
        assert!(logged("is not an Integer"));
    }
    let f = initialised();
    assert_eq!(set(&f, VR_H_MAX, 1e-4), fmi2Error, "fixed parameter after initialisation");
    let f = initialised();
    assert_eq!(set(&f, VR_ROOT_FORCE, 1.0), fmi2Error, "outputs cannot be set");
    let f = initialised();
    unsafe {
        assert_eq!(fmi2DoStep(f.c, 0.0, 0.0, 0), fmi2Error);
    }
    let f = initialised();
    unsafe {
        assert_eq!(fmi2DoStep(f.c, 0.0, -1e-3, 0), fmi2Error);
    }
    let f = initialised();
    unsafe {
        assert_eq!(fmi2DoStep(f.c, 0.5, 1e-3, 0), fmi2Error, "communication point mismatch");
    }
    assert!(logged("but the FMU is at t = 0"));
}

#[test]
fn truncated_corrupt_and_foreign_state_bytes_are_refused() {
    let f = initialised();
    set(&f, VR_HUB_OMEGA + 2, 30.0);
    unsafe { fmi2DoStep(f.c, 0.0, 0.01, 0) };
    let good = f.snapshot();
    let mut refused = 0;
    for n in 0..good.len() {
        let g = initialised();
        assert_ne!(g.load_state(&good[..n]), fmi2OK, "a {n}-byte prefix was accepted");
        refused += 1;
    }
    for i in (0..good.len()).step_by(7) {
        let g = initialised();
        let mut b = good.clone();
        b[i] ^= 0x5a;
        assert_ne!(g.load_state(&b), fmi2OK, "flipping byte {i} was accepted");
        refused += 1;
    }
    // foreign: a well-formed state (valid checksum) carrying another FMU's GUID hash
    let mut foreign = good.clone();
    foreign[12] ^= 1; // GUID hash field, checksum fixed below
    let body = foreign.len() - 8;
    let sum = config::fnv1a(0xcbf2_9ce4_8422_2325, &foreign[..body]);
    foreign[body..].copy_from_slice(&sum.to_le_bytes());
    let g = initialised();
    assert_eq!(g.load_state(&foreign), fmi2Error);
    assert!(logged("belongs to another FMU"));
    assert!(refused > 100);
    // and the good bytes still work, resuming exactly
    let g = initialised();
    assert_eq!(g.load_state(&good), fmi2OK);
    unsafe {
        assert_eq!(fmi2DoStep(g.c, 0.01, 0.01, 0), fmi2OK);
        assert_eq!(fmi2DoStep(f.c, 0.01, 0.01, 0), fmi2OK);
    }
    assert_eq!(get(&g, VR_TIP_DISP + 2), get(&f, VR_TIP_DISP + 2));
}

#[test]
fn instances_do_not_share_state() {
    let run = |omega: f64, load: f64, interleave: Option<&Fmu>| -> f64 {
        let f = initialised();
        set(&f, VR_HUB_OMEGA + 2, omega);
        set(&f, aero_force_z(9), load);
        let mut t = 0.0;
        for _ in 0..100 {
            unsafe { assert_eq!(fmi2DoStep(f.c, t, 2e-3, 0), fmi2OK) };
            if let Some(o) = interleave {
                let tt = get(o, VR_TIP_DISP + 2);
                assert!(tt.is_finite());
            }
            t += 2e-3;
        }
        get(&f, VR_TIP_DISP + 2)
    };
    let a = run(40.0, 500.0, None);
    let b = run(20.0, -300.0, None);
    let other = initialised();
    set(&other, VR_HUB_OMEGA + 2, 20.0);
    let a2 = run(40.0, 500.0, Some(&other));
    assert_eq!(a, a2);
    assert_ne!(a, b);
}

#[test]
fn a_diverging_step_is_discarded_and_the_instance_recovers_from_a_saved_state() {
    let f = initialised();
    set(&f, VR_HUB_OMEGA + 2, 44.4);
    unsafe { assert_eq!(fmi2DoStep(f.c, 0.0, 1e-3, 0), fmi2OK) };
    let saved = f.snapshot();
    let before = get(&f, VR_TIP_DISP + 2);
    for i in 0..10 {
        set(&f, aero_force_z(i), 1e14);
    }
    unsafe {
        assert_eq!(fmi2DoStep(f.c, 1e-3, 1e-3, 0), fmi2Discard);
        let mut t = 0.0;
        assert_eq!(fmi2GetRealStatus(f.c, 2, &mut t), fmi2OK);
        assert!((t - 1e-3).abs() < 1e-15, "last successful time {t}");
        assert_eq!(fmi2DoStep(f.c, 1e-3, 1e-3, 0), fmi2Error, "no stepping after a discard without a restore");
    }
    assert!(logged("discarded"));
    assert_eq!(f.load_state(&saved), fmi2OK);
    assert_eq!(get(&f, VR_TIP_DISP + 2), before);
    unsafe { assert_eq!(fmi2DoStep(f.c, 1e-3, 1e-3, 0), fmi2OK) };
}

#[test]
fn modal_form_and_projection_parameters() {
    let run = |modal: bool, projection: i32| -> f64 {
        let f = instantiate(&guid()).unwrap();
        unsafe {
            fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0);
            fmi2EnterInitializationMode(f.c);
            let (vm, b) = (VR_MODAL, modal as i32);
            assert_eq!(fmi2SetBoolean(f.c, &vm, 1, &b), fmi2OK);
            let (vp, p) = (VR_PROJECTION, projection);
            assert_eq!(fmi2SetInteger(f.c, &vp, 1, &p), fmi2OK);
        }
        set(&f, VR_HUB_OMEGA + 2, 44.4);
        for i in 0..10 {
            set(&f, aero_force_z(i), 500.0);
        }
        unsafe { assert_eq!(fmi2ExitInitializationMode(f.c), fmi2OK) };
        let mut t = 0.0;
        for _ in 0..50 {
            unsafe { assert_eq!(fmi2DoStep(f.c, t, 2e-3, 0), fmi2OK) };
            t += 2e-3;
        }
        get(&f, VR_TIP_DISP + 2)
    };
    let nodal = run(false, 1);
    let modal = run(true, 1);
    assert!((nodal - modal).abs() < 1e-2 * nodal.abs(), "nodal {nodal} vs modal {modal}");
    let f = instantiate(&guid()).unwrap();
    unsafe {
        let (vp, p) = (VR_PROJECTION, 3);
        assert_eq!(fmi2SetInteger(f.c, &vp, 1, &p), fmi2Error);
    }
}

#[test]
fn resource_locations() {
    use config::resource_dir;
    use std::path::PathBuf;
    assert_eq!(resource_dir("file:///tmp/a%20b/res/").unwrap(), PathBuf::from("/tmp/a b/res/"));
    assert_eq!(resource_dir("file:///tmp/a%20b/res").unwrap(), PathBuf::from("/tmp/a b/res"));
    assert_eq!(resource_dir("file:/tmp/x/res").unwrap(), PathBuf::from("/tmp/x/res"));
    assert_eq!(resource_dir("file://localhost/tmp/x").unwrap(), PathBuf::from("/tmp/x"));
    assert_eq!(resource_dir("file:///tmp/100%25/r").unwrap(), PathBuf::from("/tmp/100%/r"));
    assert_eq!(resource_dir("/plain/path").unwrap(), PathBuf::from("/plain/path"));
    assert!(resource_dir("file://otherhost/tmp").is_err());
    assert!(resource_dir("http://example.org/x").is_err());
    assert!(resource_dir("file:///bad%zz").is_err());
}

#[test]
fn a_packaged_blade_loads_from_a_resources_directory_with_spaces_and_percent() {
    let dir = std::env::temp_dir().join(format!("ffr blade %41 {}", std::process::id())).join("resources");
    std::fs::create_dir_all(&dir).unwrap();
    let blade = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/fmu_uniform.toml");
    std::fs::copy(&blade, dir.join("fmu_uniform.toml")).unwrap();
    let cfg = config::config_text(Some("fmu_uniform.toml"), None, Some(5));
    std::fs::write(dir.join(config::CONFIG_FILE), &cfg).unwrap();
    let expected = config::load(Some(&dir)).unwrap();
    assert_eq!(expected.blade.aero.stations.len(), 5);
    // percent-encode the path as an importer would, with and without a trailing slash
    let enc: String = dir
        .to_str()
        .unwrap()
        .bytes()
        .map(|b| match b {
            b'/' | b'a'..=b'z' | b'A'..=b'Z' | b'0'..=b'9' | b'-' | b'_' | b'.' => (b as char).to_string(),
            o => format!("%{o:02X}"),
        })
        .collect();
    for uri in [format!("file://{enc}"), format!("file://{enc}/"), format!("file:{enc}")] {
        let g = CString::new(expected.guid.clone()).unwrap();
        let f = Fmu::instantiate(&unique("res"), &g, Some(&uri), callbacks(), false).unwrap_or_else(|| panic!("{uri}"));
        let mut n = 0;
        let vr = VR_STATIONS;
        unsafe {
            fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0);
            fmi2EnterInitializationMode(f.c);
            assert_eq!(fmi2GetInteger(f.c, &vr, 1, &mut n), fmi2OK);
        }
        assert_eq!(n, 5);
    }
    // the embedded blade's GUID does not open these resources
    assert!(instantiate_at(&guid(), &format!("file://{enc}")).is_none());
}

fn instantiate_at(guid: &CStr, uri: &str) -> Option<Fmu> {
    Fmu::instantiate(&unique("at"), guid, Some(uri), callbacks(), false)
}

#[test]
fn logging_on_is_honoured() {
    let count = |on: i32, name: &str| {
        let f = Fmu::instantiate(name, &guid(), None, callbacks(), on != 0).unwrap();
        unsafe {
            fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0);
            fmi2EnterInitializationMode(f.c);
            fmi2ExitInitializationMode(f.c);
            // an error is logged whatever loggingOn says
            assert_eq!(fmi2DoStep(f.c, 0.0, -1.0, 0), fmi2Error);
        }
        drop(f);
        let mine = since(name, 0);
        (mine.iter().filter(|l| l.status == fmi2OK).count(), mine.iter().filter(|l| l.status == fmi2Error).count())
    };
    let (info_off, err_off) = count(0, "logging-off");
    let (info_on, err_on) = count(1, "logging-on");
    assert_eq!(info_off, 0);
    assert!(info_on >= 2, "instantiation and initialisation are logged");
    assert_eq!((err_off, err_on), (1, 1));
}

#[test]
fn outputs_read_in_initialization_mode_follow_a_later_parameter_change() {
    // issue 13 (a): a first fmi2GetReal computes the initial outputs; a parameter set after
    // it (initial_state, inertial_loads) must be seen by the next read, exactly as if it had
    // been set first
    let enter = |f: &Fmu| unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
    };
    let tip = VR_TIP_DISP + 2;
    for (vr, value) in [(VR_INITIAL_STATE, 1), (VR_PROJECTION, 2)] {
        let f = instantiate(&guid()).unwrap();
        enter(&f);
        assert_eq!(set(&f, VR_HUB_OMEGA + 2, 44.4), fmi2OK);
        assert_eq!(set(&f, aero_force_z(9), 800.0), fmi2OK);
        let first = get(&f, tip);
        assert_eq!(unsafe { fmi2SetInteger(f.c, &vr, 1, &value) }, fmi2OK);
        let after = get(&f, tip);
        let fresh = instantiate(&guid()).unwrap();
        assert_eq!(unsafe { fmi2SetInteger(fresh.c, &vr, 1, &value) }, fmi2OK);
        enter(&fresh);
        assert_eq!(set(&fresh, VR_HUB_OMEGA + 2, 44.4), fmi2OK);
        assert_eq!(set(&fresh, aero_force_z(9), 800.0), fmi2OK);
        let expected = get(&fresh, tip);
        assert!(first != expected, "vr {vr}: the parameter should change the initial tip deflection ({first})");
        assert_eq!(after, expected, "vr {vr}: stale output after the parameter change");
    }
}

/// Value references of every input and every output of the default FMU.
fn inputs_and_outputs() -> (Vec<u32>, Vec<u32>) {
    let ns = common::fmu::stations() as u32;
    let mut inputs: Vec<u32> = (0..3).flat_map(|k| [VR_HUB_OMEGA + k, VR_HUB_OMEGA_DOT + k, VR_HUB_ACC + k, VR_HUB_GRAVITY + k]).collect();
    let mut outputs: Vec<u32> = (0..3).flat_map(|k| [VR_ROOT_FORCE + k, VR_ROOT_MOMENT + k, VR_TIP_DISP + k, VR_TIP_ROT + k]).collect();
    for i in 0..ns {
        let base = STATION_BASE + STATION_STRIDE * i;
        inputs.extend((0..3).flat_map(|k| [base + OFF_AERO_FORCE + k, base + OFF_AERO_MOMENT + k]));
        outputs.extend((0..3).flat_map(|k| [base + OFF_AERO_DISP + k, base + OFF_AERO_VEL + k, base + OFF_AERO_ROT + k]));
    }
    (inputs, outputs)
}

/// Value references of every output of an FMU of `ns` stations, the shaft-frame ones too.
fn inputs_and_outputs_of(ns: u32) -> (Vec<u32>, Vec<u32>) {
    let mut outputs: Vec<u32> = (0..3)
        .flat_map(|k| [VR_ROOT_FORCE + k, VR_ROOT_MOMENT + k, VR_TIP_DISP + k, VR_TIP_ROT + k, VR_SHAFT_FORCE + k, VR_SHAFT_MOMENT + k])
        .collect();
    for i in 0..ns {
        let base = STATION_BASE + STATION_STRIDE * i;
        let offs = [
            OFF_AERO_DISP,
            OFF_AERO_VEL,
            OFF_AERO_ROT,
            OFF_AERO_SHAFT_POS,
            OFF_AERO_SHAFT_VEL,
            OFF_AERO_SHAFT_CHORD,
            OFF_AERO_SHAFT_NORMAL,
        ];
        outputs.extend((0..3).flat_map(|k| offs.map(|o| base + o + k)));
    }
    (vec![], outputs)
}

fn read_all(f: &Fmu, vrs: &[u32]) -> Vec<f64> {
    let mut v = vec![f64::NAN; vrs.len()];
    assert_eq!(unsafe { fmi2GetReal(f.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) }, fmi2OK);
    v
}

/// A perturbation of input `vr` from `x` that the blade can take (a few % of a rotor speed,
/// an acceleration, or a load per length).
fn perturbed(x: f64) -> f64 {
    x + 0.5 + 0.1 * x.abs()
}

#[test]
fn declared_initial_dependencies_match_a_perturbation_of_every_input() {
    // issue 13 (c): in Initialization Mode every input changes every initial load and
    // deflection (declared so) and no station velocity (declared none); the dependencies at a
    // communication point are checked in tests/fmi_coupling.rs
    let (inputs, outputs) = inputs_and_outputs();
    let base = |f: &Fmu| {
        assert_eq!(set(f, VR_HUB_OMEGA + 2, 40.0), fmi2OK);
        assert_eq!(set(f, VR_HUB_GRAVITY + 2, -9.81), fmi2OK);
        assert_eq!(set(f, aero_force_z(5), 300.0), fmi2OK);
    };
    // Initialization Mode
    let f = instantiate(&guid()).unwrap();
    unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
    }
    base(&f);
    let reference = read_all(&f, &outputs);
    let ns = common::fmu::stations() as u32;
    let is_velocity = |vr: u32| {
        vr >= STATION_BASE
            && vr < STATION_BASE + STATION_STRIDE * ns
            && (OFF_AERO_VEL..OFF_AERO_VEL + 3).contains(&((vr - STATION_BASE) % STATION_STRIDE))
    };
    for &vr in &inputs {
        let x = get(&f, vr);
        assert_eq!(set(&f, vr, perturbed(x)), fmi2OK);
        let after = read_all(&f, &outputs);
        for ((o, a), b) in outputs.iter().zip(&after).zip(&reference) {
            if is_velocity(*o) {
                assert_eq!(a, b, "input vr {vr} changes the initial station velocity vr {o}, declared independent");
            } else {
                assert_ne!(a, b, "input vr {vr} does not change the initial output vr {o}, declared dependent");
            }
        }
        assert_eq!(set(&f, vr, x), fmi2OK);
        assert_eq!(read_all(&f, &outputs), reference, "restoring input vr {vr} does not restore the initial outputs");
    }
}

/// Root flap force, root lag moment and tip flap deflection every 10 ms of a 1 − cos flap
/// gust (q₀ on every station, length T) at 44.4 rad/s, communication step `comm`, internal
/// step 0.1 ms; with `derivatives` the gust's first and second derivatives are given at every
/// communication point (fmi2SetRealInputDerivatives).
fn gust_run(comm: f64, derivatives: bool) -> Vec<[f64; 3]> {
    let (q0, gust, end) = (2000.0, 0.4, 0.6);
    let q = |t: f64| if t < gust { 0.5 * q0 * (1.0 - (2.0 * std::f64::consts::PI * t / gust).cos()) } else { 0.0 };
    let dq = |t: f64| if t < gust { q0 * std::f64::consts::PI / gust * (2.0 * std::f64::consts::PI * t / gust).sin() } else { 0.0 };
    let ddq = |t: f64| {
        if t < gust {
            2.0 * q0 * (std::f64::consts::PI / gust).powi(2) * (2.0 * std::f64::consts::PI * t / gust).cos()
        } else {
            0.0
        }
    };
    let f = instantiate(&guid()).unwrap();
    let ns = common::fmu::stations();
    unsafe {
        assert_eq!(fmi2SetReal(f.c, &VR_H_MAX, 1, &1e-4), fmi2OK);
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
        assert_eq!(set(&f, VR_HUB_OMEGA + 2, 44.4), fmi2OK);
    }
    f.exit_initialization();
    let steps = (end / comm).round() as usize;
    let every = (0.01 / comm).round() as usize;
    let mut out = Vec::new();
    for n in 0..steps {
        let t = n as f64 * comm;
        for i in 0..ns {
            assert_eq!(set(&f, aero_force_z(i), q(t)), fmi2OK);
            if derivatives {
                let vr = aero_force_z(i);
                let (orders, values) = ([1, 2], [dq(t), ddq(t)]);
                assert_eq!(unsafe { fmi2SetRealInputDerivatives(f.c, [vr, vr].as_ptr(), 2, orders.as_ptr(), values.as_ptr()) }, fmi2OK);
            }
        }
        // the 2 kN/m gust flaps the blade beyond the linearisation check's limits: one warning
        let status = unsafe { fmi2DoStep(f.c, t, comm, 0) };
        assert!(status == fmi2OK || status == fmi2Warning, "fmi2DoStep returned {status}");
        if (n + 1) % every == 0 {
            out.push([get(&f, VR_ROOT_FORCE + 2), get(&f, VR_ROOT_MOMENT + 2), get(&f, VR_TIP_DISP + 2)]);
        }
    }
    out
}

#[test]
fn input_derivatives_make_a_long_communication_step_follow_a_smooth_gust() {
    // issue 13: held inputs at a 10 ms step err by several % of peak on a 1 − cos gust; with
    // the derivatives the inputs are interpolated over the step and the run follows the
    // converged solution within 0.2 %. The converged solution: the 0.1 ms run with
    // derivatives, which the 0.1 ms run with held inputs approaches to its own (100× smaller)
    // hold error
    let reference = gust_run(1e-4, true);
    let fine_held = gust_run(1e-4, false);
    let held = gust_run(1e-2, false);
    let interpolated = gust_run(1e-2, true);
    assert_eq!(reference.len(), held.len());
    for (k, name) in ["root.force[3]", "root.moment[3]", "tip.disp[3]"].iter().enumerate() {
        let peak = reference.iter().fold(0.0f64, |m, r| m.max(r[k].abs()));
        let err = |run: &[[f64; 3]]| run.iter().zip(&reference).fold(0.0f64, |m, (a, b)| m.max((a[k] - b[k]).abs())) / peak;
        let (e_fine, e_held, e_interp) = (err(&fine_held), err(&held), err(&interpolated));
        println!(
            "{name}: peak {peak:.4e}; against the converged run: 0.1 ms held {:.4} %, 10 ms held {:.3} %, 10 ms with derivatives {:.4} %",
            100.0 * e_fine,
            100.0 * e_held,
            100.0 * e_interp
        );
        assert!(e_fine < 0.1 * e_held, "{name}: the fine held run ({e_fine}) does not approach the reference");
        assert!(e_interp < 2e-3, "{name}: {e_interp} of peak with derivatives");
        assert!(e_held > 3.0 * e_interp, "{name}: held {e_held} is not worse than interpolated {e_interp}: the test could not fail");
    }
}

// ------------------------------------------------------------------------------------------
// Rotor mode (hub.frame = 2)
// ------------------------------------------------------------------------------------------

/// An instance in Initialization Mode with `hub.frame` set.
fn in_init(frame: i32) -> Fmu {
    let f = instantiate(&guid()).unwrap();
    // root and rotor mode must agree to rounding: about the undeformed blade (two deflected
    // references of inputs equal to rounding agree only to the Newton solve's 1e-9)
    f.set_reference(2);
    unsafe {
        assert_eq!(fmi2SetInteger(f.c, &VR_HUB_FRAME, 1, &frame), fmi2OK);
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
    }
    f
}

fn run_steps(f: &Fmu, steps: usize, load: impl Fn(usize) -> f64) -> Vec<Vec<f64>> {
    let (_, outputs) = inputs_and_outputs();
    // about the undeformed blade the default blade at speed without lift is beyond the
    // linearisation check: a warning at initialisation (issue 24)
    let ok = |s: fmi2Status| assert!(s == fmi2OK || s == fmi2Warning, "status {s}");
    unsafe { ok(fmi2ExitInitializationMode(f.c)) };
    let mut rows = vec![read_all(f, &outputs)];
    for n in 0..steps {
        assert_eq!(set(f, aero_force_z(7), load(n)), fmi2OK);
        unsafe { ok(fmi2DoStep(f.c, n as f64 * 2e-3, 2e-3, 0)) };
        rows.push(read_all(f, &outputs));
    }
    rows
}

#[test]
fn rotor_mode_equals_root_mode_fed_the_hand_derived_kinematics() {
    // default blade: e = 0.4 m, β_p = 2.5°, pitch_deg = 6; constant Ω, a pitch input δ on
    // top of the file's pitch, gravity down the (vertical) shaft
    let (w, delta, g) = (44.4, 0.05, 9.81);
    let (e, b) = (0.4, 2.5f64.to_radians());
    let load = |n: usize| 800.0 * (n as f64 * 0.2).sin();
    let rotor = in_init(2);
    for (vr, v) in [(VR_ROTOR_SPEED, w), (VR_ROTOR_PITCH, delta), (VR_ROTOR_GRAVITY + 2, -g), (VR_ROTOR_AZIMUTH, 0.7)] {
        assert_eq!(set(&rotor, vr, v), fmi2OK);
    }
    let by_rotor = run_steps(&rotor, 60, load);
    // the same by hand, root frame P = Rx(δ)ᵀ applied to the coned frame's components
    let (sb, cb, sd, cd) = (b.sin(), b.cos(), delta.sin(), delta.cos());
    let to_p = |v: [f64; 3]| [v[0], cd * v[1] + sd * v[2], -sd * v[1] + cd * v[2]];
    let omega = to_p([w * sb, 0.0, w * cb]);
    let acc = to_p([-w * w * e * cb, 0.0, w * w * e * sb]);
    let grav = to_p([-g * sb, 0.0, -g * cb]);
    let root = in_init(1);
    for k in 0..3u32 {
        assert_eq!(set(&root, VR_HUB_OMEGA + k, omega[k as usize]), fmi2OK);
        assert_eq!(set(&root, VR_HUB_ACC + k, acc[k as usize]), fmi2OK);
        assert_eq!(set(&root, VR_HUB_GRAVITY + k, grav[k as usize]), fmi2OK);
    }
    let by_root = run_steps(&root, 60, load);
    // 1e-9 of each output's peak, and round-off (1e-12 in SI units) for outputs near zero
    let mut worst = 0.0f64;
    for j in 0..by_rotor[0].len() {
        let peak = by_root.iter().fold(0.0f64, |m, r| m.max(r[j].abs()));
        for (a, r) in by_rotor.iter().zip(&by_root) {
            worst = worst.max((a[j] - r[j]).abs() / peak.max(1e-300));
            assert!((a[j] - r[j]).abs() <= 1e-9 * peak + 1e-12, "output {j}: rotor mode {} vs root mode {} (peak {peak})", a[j], r[j]);
        }
    }
    println!("rotor vs root mode: largest difference {worst:.2e} of an output's peak");
}

#[test]
fn rotor_mode_root_loads_in_the_shaft_frame_hold_the_centrifugal_force() {
    // steady rotation: the blade pulls the hub outward along x_S with Ω² ∫ m (e + x cos β_p)
    // dx (the radius of each particle from the shaft), to within the elastic stretch and the
    // small in-plane deflection (0.5 %)
    let w = 44.4;
    let f = in_init(2);
    assert_eq!(set(&f, VR_ROTOR_SPEED, w), fmi2OK);
    let radial = get(&f, VR_SHAFT_FORCE);
    let vertical_moment_arm = get(&f, VR_SHAFT_FORCE + 2);
    let blade = ffr_blade::io::default_blade();
    let model = ffr_blade::model::FfrModel::new(&blade, Default::default());
    let expected = w * w * (model.total_mass * blade.rotor.hub_radius + model.first_moment.x * blade.rotor.precone.cos());
    println!("shaft.force[1] = {radial:.1} N, Ω² ∫ m r dx = {expected:.1} N");
    assert!((radial - expected).abs() < 5e-3 * expected, "shaft.force[1] = {radial} N, Ω² ∫ m r dx = {expected} N");
    // and the shaft-frame force is the root-frame one turned by the precone and the pitch
    let (fx, fz) = (get(&f, VR_ROOT_FORCE), get(&f, VR_ROOT_FORCE + 2));
    // (no pitch input: P = C, so S = Ry(−β_p) P)
    let b = blade.rotor.precone;
    assert!((radial - (b.cos() * fx - b.sin() * fz)).abs() < 1e-9 * radial.abs());
    assert!((vertical_moment_arm - (b.sin() * fx + b.cos() * fz)).abs() < 1e-9 * radial.abs());
}

#[test]
fn rotor_mode_refuses_a_pitch_beyond_90_degrees_and_keeps_its_state() {
    let f = in_init(2);
    assert_eq!(set(&f, VR_ROTOR_SPEED, 30.0), fmi2OK);
    assert_eq!(set(&f, VR_ROTOR_PITCH, 0.2), fmi2OK);
    let m = f.mark();
    assert_eq!(set(&f, VR_ROTOR_PITCH, 1.6), fmi2Error);
    assert!(f.since(m).iter().any(|l| l.message.contains("rotor.pitch") && l.message.contains("90")), "{:?}", f.since(m));
    assert_eq!(get(&f, VR_ROTOR_PITCH), 0.2, "the refused value must not stick");
    let f = in_init(2);
    assert_eq!(set(&f, VR_ROTOR_GRAVITY, f64::NAN), fmi2Error);
}

#[test]
fn rotor_mode_gravity_on_a_horizontal_blade_at_rest_gives_its_weight_and_moment() {
    // tests/fixtures/fmu_uniform.toml: 5 m, 7 kg/m, no precone, no pitch. At rest with
    // gravity down the shaft (hub frame), whatever the azimuth, the blade exerts its weight
    // W = 35 kg · g on the hub and about the hub centre the moment W · (0.5 + 2.5) m (hub
    // radius and mass centre; its droop does not move its particles along the span to
    // first order)
    let dir = std::env::temp_dir().join(format!("ffr-blade-gravity-{}", std::process::id())).join("resources");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/fmu_uniform.toml"), dir.join("fmu_uniform.toml"))
        .unwrap();
    std::fs::write(dir.join(config::CONFIG_FILE), config::config_text(Some("fmu_uniform.toml"), None, Some(5))).unwrap();
    let guid = CString::new(config::load(Some(&dir)).unwrap().guid).unwrap();
    let g = 9.81;
    let (weight, moment) = (35.0 * g, 35.0 * g * 3.0);
    for psi in [0.0, 2.0] {
        let f = instantiate_at(&guid, &format!("file://{}", dir.display())).unwrap();
        unsafe {
            assert_eq!(fmi2SetInteger(f.c, &VR_HUB_FRAME, 1, &2), fmi2OK);
            assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
            // the rigid closed form is the undeformed blade's (about the sagged shape the moment is
            // 0.1 % lower: its particles move inward by the droop's second order)
            f.set_reference(2);
            assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
        }
        assert_eq!(set(&f, VR_ROTOR_GRAVITY + 2, -g), fmi2OK);
        assert_eq!(set(&f, VR_ROTOR_AZIMUTH, psi), fmi2OK);
        let (fz, my) = (get(&f, VR_SHAFT_FORCE + 2), get(&f, VR_SHAFT_MOMENT + 1));
        println!("ψ = {psi}: shaft.force[3] = {fz:.9} N (−W = {:.9}), shaft.moment[2] = {my:.9} N·m (W x_cg = {moment:.9})", -weight);
        assert!((fz + weight).abs() < 1e-6 * weight, "shaft.force[3] = {fz}, −W = {}", -weight);
        assert!((my - moment).abs() < 1e-6 * moment, "shaft.moment[2] = {my}, W x_cg = {moment}");
    }
}

/// Resources of an FMU of tests/fixtures/fmu_uniform.toml with `stations` aero stations, and
/// its GUID.
fn uniform_resources(tag: &str, stations: usize) -> (std::path::PathBuf, CString) {
    let dir = std::env::temp_dir().join(format!("ffr-blade-{tag}-{}", std::process::id())).join("resources");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/fmu_uniform.toml"), dir.join("fmu_uniform.toml"))
        .unwrap();
    std::fs::write(dir.join(config::CONFIG_FILE), config::config_text(Some("fmu_uniform.toml"), None, Some(stations))).unwrap();
    let guid = CString::new(config::load(Some(&dir)).unwrap().guid).unwrap();
    (dir, guid)
}

#[test]
fn a_closed_aeroelastic_loop_diverges_in_torsion_where_the_closed_form_says() {
    // ../shared/reference/README.md §8: a uniform cantilever (fmu_uniform.toml: L = 5 m,
    // GJ = 1e4 N·m²) in a uniform flow, strip theory, the aero centre e ahead of the shear
    // centre: the aero torque per length is e Q (α₀ + φ) with Q = q c a. GJ φ″ + e Q (α₀ + φ) = 0,
    // φ(0) = 0, φ′(L) = 0 diverges at e Q_D = GJ (π / 2L)², and below it
    // φ(x) = α₀ [cos(k(L − x)) / cos(kL) − 1], k² = e Q / GJ. The loop is closed through the
    // FMU's Initialization Mode (the initial outputs are the steady deflection under the
    // inputs set): the aero partner reads every station's twist and sets its torque, until
    // the twist stops changing.
    let (l, gj, e, alpha0, ns) = (5.0, 1.0e4, 0.1, 0.02, 20);
    let (dir, guid) = uniform_resources("divergence", ns);
    let q_d = gj * (std::f64::consts::PI / (2.0 * l)).powi(2) / e;
    let twist_vr = |i: usize| STATION_BASE + STATION_STRIDE * i as u32 + OFF_AERO_ROT;
    let torque_vr = |i: usize| STATION_BASE + STATION_STRIDE * i as u32 + OFF_AERO_MOMENT;
    let s_vr = |i: usize| STATION_BASE + STATION_STRIDE * i as u32 + OFF_AERO_S;
    let closed_loop = |ratio: f64, iterations: usize| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let f = instantiate_at(&guid, &format!("file://{}", dir.display())).unwrap();
        // the closed form is the linear one: about the undeformed blade (about the deflected
        // shape of the inputs the loop would solve the nonlinear equilibrium at every pass)
        f.set_reference(2);
        unsafe {
            assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
        }
        let q = ratio * q_d;
        let mut twist = vec![0.0; ns];
        let mut tips = Vec::new();
        for _ in 0..iterations {
            for (i, phi) in twist.iter().enumerate() {
                assert_eq!(set(&f, torque_vr(i), e * q * (alpha0 + phi)), fmi2OK);
            }
            twist = (0..ns).map(|i| get(&f, twist_vr(i))).collect();
            tips.push(twist[ns - 1]);
        }
        let s = (0..ns).map(|i| get(&f, s_vr(i))).collect();
        (s, twist, tips)
    };
    // below divergence: the loop converges to the closed form
    let ratio = 0.5;
    let (s, twist, tips_below) = closed_loop(ratio, 60);
    let tips = &tips_below;
    let k = (e * ratio * q_d / gj).sqrt();
    let exact = |x: f64| alpha0 * ((k * (l - x)).cos() / (k * l).cos() - 1.0);
    let tip_exact = exact(s[ns - 1]);
    assert!((tips[59] - tips[58]).abs() < 1e-9 * tip_exact, "not converged: {:?}", &tips[55..]);
    for (x, phi) in s.iter().zip(&twist) {
        assert!((phi - exact(*x)).abs() < 0.01 * tip_exact, "twist {phi} at s = {x}, closed form {}", exact(*x));
    }
    println!("q = {ratio} q_D: twist at the outer station {:.6} rad, closed form {tip_exact:.6} rad", twist[ns - 1]);
    // above divergence: every pass makes the twist larger, without bound
    let (_, _, tips) = closed_loop(1.2, 40);
    assert!(
        tips.windows(2).all(|w| w[1] > w[0]) && tips[39] > 100.0 * alpha0,
        "above q_D the twist should grow without bound: {:?}",
        &tips[30..]
    );
    // the divergence pressure of the model itself: each pass of the loop multiplies the
    // remaining error by q / q_D (the loop's operator has the divergence mode's eigenvalue)
    let d: Vec<f64> = tips_below.windows(2).map(|w| w[1] - w[0]).collect();
    let r = d[12] / d[11];
    let q_d_model = ratio * q_d / r;
    println!("divergence: e Q_D = {:.3} N·m/m from the loop's contraction, closed form {:.3}", e * q_d_model, e * q_d);
    assert!((q_d_model - q_d).abs() < 5e-3 * q_d, "Q_D = {q_d_model}, closed form {q_d}");
}

/// tests/fixtures/fmu_uniform.toml with hub radius 0.5 m, precone 3°, pitch 4°, a built-in
/// twist from 10° at the root to 0 at the tip and the load points 3 cm ahead of and 1 cm
/// above the axis.
fn coned_twisted_uniform() -> String {
    let base = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/fmu_uniform.toml")).unwrap();
    let t = base.replacen("root = \"cantilevered\"", "root = \"cantilevered\"\nprecone_deg = 3.0\npitch_deg = 4.0", 1).replacen(
        "count = 8",
        "count = 8\noffset = [0.03, 0.01]",
        1,
    );
    let t = t.replacen("x = 0.0\n", "x = 0.0\ntwist_deg = 10.0\n", 1);
    assert!(t.contains("precone_deg") && t.contains("offset = [0.03") && t.contains("twist_deg"));
    t
}

/// Rotation about x, y by the angle a.
fn rx(a: f64) -> nalgebra::Matrix3<f64> {
    *nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), a).matrix()
}
fn ry(a: f64) -> nalgebra::Matrix3<f64> {
    *nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), a).matrix()
}

fn in_init_at(dir: &std::path::Path, guid: &CStr, hub_frame: i32, aero_frame: i32) -> Fmu {
    let f = instantiate_at(guid, &format!("file://{}", dir.display())).unwrap();
    unsafe {
        assert_eq!(fmi2SetInteger(f.c, &VR_HUB_FRAME, 1, &hub_frame), fmi2OK);
        assert_eq!(fmi2SetInteger(f.c, &VR_AERO_FRAME, 1, &aero_frame), fmi2OK);
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
    }
    f
}

fn get3(f: &Fmu, vr: u32) -> Vector3<f64> {
    Vector3::new(get(f, vr), get(f, vr + 1), get(f, vr + 2))
}

#[test]
fn rotor_mode_station_motion_in_the_shaft_frame_is_the_root_frame_motion_carried_by_the_rotor() {
    // Written out by hand for a straight blade: the undeformed load point of a station at
    // arc length s is (s, 0, 0) + ξ c + η n with the section axes c = (0, cos a, sin a),
    // n = (0, −sin a, cos a), a = pitch_deg + twist(s); the shaft frame sees the root frame
    // turned by the pitch input δ about x and by the precone about −y, its origin at e x_S:
    // ρ = e x_S + Ry(−β_p) Rx(δ) (point + d). The velocity relative to the non-rotating hub is
    // R (ω × Rᵀρ + v) with ω = Ω z_S + δ̇ x_P in root-frame components, and the deformed chord
    // and normal are R exp(θ̃) (c, n).
    let (e, b, pitch, ns) = (0.5, 3f64.to_radians(), 4f64.to_radians(), 8);
    let (w, delta, delta_rate) = (40.0, 0.05, 0.3);
    let (dir, guid) = blade_resources("shaft-motion", &coned_twisted_uniform(), ns);
    let f = in_init_at(&dir, &guid, 2, 1);
    for (vr, v) in [(VR_ROTOR_SPEED, w), (VR_ROTOR_PITCH, delta), (VR_ROTOR_PITCH_RATE, delta_rate), (VR_ROTOR_AZIMUTH, 1.1)] {
        assert_eq!(set(&f, vr, v), fmi2OK);
    }
    let r = ry(-b) * rx(delta);
    let omega = r.transpose() * Vector3::new(0.0, 0.0, w) + Vector3::new(delta_rate, 0.0, 0.0);
    let station = |i: u32, off: u32| STATION_BASE + STATION_STRIDE * i + off;
    let mut worst: f64 = 0.0;
    let mut check = |f: &Fmu| {
        for i in 0..ns as u32 {
            let s = get(f, station(i, OFF_AERO_S));
            let a = pitch + 10f64.to_radians() * (1.0 - s / 5.0);
            let (c, n) = (Vector3::new(0.0, a.cos(), a.sin()), Vector3::new(0.0, -a.sin(), a.cos()));
            let point = Vector3::new(s, 0.0, 0.0) + 0.03 * c + 0.01 * n;
            let (d, v, th) = (get3(f, station(i, OFF_AERO_DISP)), get3(f, station(i, OFF_AERO_VEL)), get3(f, station(i, OFF_AERO_ROT)));
            let rho = Vector3::new(e, 0.0, 0.0) + r * (point + d);
            let vel = r * (omega.cross(&(r.transpose() * rho)) + v);
            let turn = nalgebra::Rotation3::new(th);
            for (vr, want, scale) in [
                (station(i, OFF_AERO_SHAFT_POS), rho, 5.5),
                (station(i, OFF_AERO_SHAFT_VEL), vel, w * 5.5),
                (station(i, OFF_AERO_SHAFT_CHORD), r * (turn * c), 1.0),
                (station(i, OFF_AERO_SHAFT_NORMAL), r * (turn * n), 1.0),
            ] {
                let got = get3(f, vr);
                let err = (got - want).norm() / scale;
                worst = worst.max(err);
                assert!(err < 1e-12, "station {}: vr {vr} = {got:?}, by hand {want:?}", i + 1);
            }
        }
    };
    // the steady deflection (Initialization Mode), then a load history that sets the blade
    // vibrating (non-zero elastic velocities)
    check(&f);
    f.exit_initialization();
    for n in 0..20 {
        assert_eq!(set(&f, aero_force_z(5), 300.0 * (n as f64 * 0.7).sin()), fmi2OK);
        unsafe { assert_eq!(fmi2DoStep(f.c, n as f64 * 2e-3, 2e-3, 0), fmi2OK) };
        check(&f);
    }
    assert!(get3(&f, station(5, OFF_AERO_VEL)).norm() > 1e-4, "the test needs elastic velocities");
    println!("shaft-frame station motion: largest difference from the hand derivation {worst:.1e} (of the blade's radius or tip speed)");
}

#[test]
fn station_loads_in_the_shaft_frame_act_as_the_same_loads_in_the_root_frame() {
    // aero.frame = shaft: a load given in S components acts as Rᵀ of it in P (R = Ry(−β_p)
    // Rx(δ)); the two instances must agree on every output to round-off
    let (b, delta, ns) = (3f64.to_radians(), 0.08, 8);
    let (dir, guid) = blade_resources("shaft-loads", &coned_twisted_uniform(), ns);
    let r = ry(-b) * rx(delta);
    let load_s = |n: usize| Vector3::new(20.0, -150.0 * (n as f64 * 0.3).cos(), 400.0 + 200.0 * (n as f64 * 0.5).sin());
    let moment_s = Vector3::new(-12.0, 3.0, 1.0);
    let run = |aero_frame: i32| -> Vec<Vec<f64>> {
        let f = in_init_at(&dir, &guid, 2, aero_frame);
        assert_eq!(set(&f, VR_ROTOR_SPEED, 40.0), fmi2OK);
        assert_eq!(set(&f, VR_ROTOR_PITCH, delta), fmi2OK);
        let (_, outputs) = inputs_and_outputs_of(ns as u32);
        let mut rows = vec![];
        for n in 0..30 {
            let (fl, ml) = if aero_frame == 2 { (load_s(n), moment_s) } else { (r.transpose() * load_s(n), r.transpose() * moment_s) };
            for k in 0..3u32 {
                assert_eq!(set(&f, STATION_BASE + STATION_STRIDE * 6 + OFF_AERO_FORCE + k, fl[k as usize]), fmi2OK);
                assert_eq!(set(&f, STATION_BASE + STATION_STRIDE * 6 + OFF_AERO_MOMENT + k, ml[k as usize]), fmi2OK);
            }
            if n == 0 {
                f.exit_initialization();
            }
            unsafe { assert_eq!(fmi2DoStep(f.c, n as f64 * 2e-3, 2e-3, 0), fmi2OK) };
            rows.push(read_all(&f, &outputs));
        }
        rows
    };
    let (shaft, root) = (run(2), run(1));
    for j in 0..shaft[0].len() {
        let peak = root.iter().fold(0.0f64, |m, r| m.max(r[j].abs()));
        for (a, c) in shaft.iter().zip(&root) {
            assert!((a[j] - c[j]).abs() <= 1e-10 * peak + 1e-13, "output {j}: aero.frame = shaft {} vs root {} (peak {peak})", a[j], c[j]);
        }
    }
    // and in root mode there is no shaft frame to give loads in
    let f = in_init_at(&dir, &guid, 1, 2);
    let m = f.mark();
    unsafe { assert_eq!(fmi2ExitInitializationMode(f.c), fmi2Error) };
    assert!(f.since(m).iter().any(|l| l.message.contains("aero.frame") && l.message.contains("hub.frame")), "{:?}", f.since(m));
}
