//! Long runs and concurrency through the C API (issue 5).
#![cfg(target_arch = "x86_64")]

use ffr_blade::fmi::ffi::*;
use ffr_blade::fmi::variables::*;

mod common;
use common::fmu::{guid, silent_callbacks, unique, Fmu};

/// The tests of this binary run one at a time: the memory test reads the resident set size of
/// the whole process, which another test's instances would change.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn start(modal: bool, omega: f64) -> Fmu {
    let f = Fmu::instantiate(&unique("r"), guid(), None, silent_callbacks(), false).unwrap();
    f.enter_initialization();
    assert_eq!(f.set_boolean(VR_MODAL, modal), fmi2OK);
    assert_eq!(f.set_real(VR_HUB_OMEGA + 2, omega), fmi2OK);
    // the default blade at speed without lift is beyond the undeformed linearisation: warned
    let s = unsafe { fmi2ExitInitializationMode(f.c) };
    assert!(s == fmi2OK || s == fmi2Warning, "{s}");
    f
}

fn run(f: &Fmu, steps: usize, seed: f64) -> Vec<f64> {
    let vr_a = STATION_BASE + STATION_STRIDE * 9 + OFF_AERO_FORCE + 2;
    let outs = [VR_ROOT_FORCE, VR_ROOT_MOMENT + 1, VR_TIP_DISP + 2, VR_TIP_ROT];
    let mut v = [0.0; 4];
    let mut t = 0.0;
    let mut res = Vec::new();
    for k in 0..steps {
        let load = 800.0 * (seed + 0.01 * k as f64).sin();
        unsafe {
            fmi2SetReal(f.c, &vr_a, 1, &load);
            // (fmi2Warning where the load carries the blade across the linearisation check)
            let s = fmi2DoStep(f.c, t, 1e-3, 0);
            assert!(s == fmi2OK || s == fmi2Warning, "{s}");
            fmi2GetReal(f.c, outs.as_ptr(), 4, v.as_mut_ptr());
        }
        t += 1e-3;
        res.extend_from_slice(&v);
    }
    res
}

#[test]
fn eight_instances_in_eight_threads_equal_eight_serial_runs() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let serial: Vec<Vec<f64>> = (0..8).map(|i| run(&start(i % 2 == 1, 30.0 + i as f64), 400, i as f64)).collect();
    let handles: Vec<_> = (0..8)
        .map(|i| {
            std::thread::spawn(move || {
                let f = start(i % 2 == 1, 30.0 + i as f64);
                run(&f, 400, i as f64)
            })
        })
        .collect();
    for (i, h) in handles.into_iter().enumerate() {
        assert_eq!(h.join().unwrap(), serial[i], "thread {i}");
    }
}

fn rss_kib() -> usize {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| s.lines().find(|l| l.starts_with("VmRSS:")).and_then(|l| l.split_whitespace().nth(1)?.parse().ok()))
        .unwrap_or(0)
}

#[test]
fn a_million_steps_without_time_drift_or_memory_growth() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let f = start(true, 44.4);
    let vr_tip = VR_TIP_DISP + 2;
    let h = 1e-3;
    let mut t = 0.0f64;
    let mut v = 0.0;
    let mut rss_100k = 0;
    for k in 0..1_000_000u64 {
        // the host accumulates time in floating point; the FMU follows its communication points
        unsafe { assert_eq!(fmi2DoStep(f.c, t, h, 0), fmi2OK, "step {k} at t = {t}") };
        t += h;
        if k == 100_000 {
            rss_100k = rss_kib();
        }
    }
    unsafe {
        fmi2GetReal(f.c, &vr_tip, 1, &mut v);
        let mut last = 0.0;
        fmi2GetRealStatus(f.c, 2, &mut last);
        assert_eq!(last, t, "the FMU's time is the host's last communication point");
        // and a host on an exact integer grid finds the FMU there too
        assert!((last - 1000.0).abs() < 1e-6, "t = {last} after 10⁶ steps of 1 ms");
    }
    assert!(v.is_finite());
    let grown = rss_kib().saturating_sub(rss_100k);
    assert!(grown < 1024, "resident memory grew by {grown} KiB over 900 000 steps");
}
