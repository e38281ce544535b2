//! The FMU's own computation through its C API, in-process: real-time factor of fmi2DoStep
//! for the default blade with a 1 ms internal step and 10 ms communication steps, nodal and
//! modal (10 and 20 modes), with the full and the axial geometric stiffness; and in rotor mode
//! (hub.frame = 2, the root motion derived at every internal step), at constant pitch and
//! with a 1/rev cyclic pitch (the root frame turns, so K and the load follow it). Used by
//! packaging/bench. NO_OUTPUTS=1 skips fmi2GetReal, to separate the
//! cost of the outputs (linear maps of the coordinates, src/model/outputs.rs) from the step.

use ffr_blade::fmi::config;
use ffr_blade::fmi::ffi::*;
use ffr_blade::fmi::variables::*;
use std::ffi::CString;
use std::time::Instant;

/// What drives the blade: root-frame motion, rotor inputs at constant pitch, or with a 1/rev
/// cyclic pitch of 2° (with its rate as the input and as its derivative).
#[derive(Clone, Copy, PartialEq)]
enum Drive {
    Root,
    Rotor,
    Cyclic,
}

fn run(modal: bool, modes: i32, geometric: i32, drive: Drive) -> f64 {
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let guid = CString::new(config::embedded(None).unwrap().guid).unwrap();
    let name = CString::new("speed").unwrap();
    unsafe {
        let c = fmi2Instantiate(name.as_ptr(), fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &cb, 0, 0);
        fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
        fmi2EnterInitializationMode(c);
        let (vm, b) = (VR_MODAL, modal as i32);
        fmi2SetBoolean(c, &vm, 1, &b);
        let vn = VR_MODES;
        fmi2SetInteger(c, &vn, 1, &modes);
        let vg = VR_GEOMETRIC_STIFFNESS;
        fmi2SetInteger(c, &vg, 1, &geometric);
        let w = 44.4;
        if drive == Drive::Root {
            let vw = VR_HUB_OMEGA + 2;
            fmi2SetReal(c, &vw, 1, &w);
        } else {
            let (vf, two) = (VR_HUB_FRAME, 2);
            fmi2SetInteger(c, &vf, 1, &two);
            let vs = VR_ROTOR_SPEED;
            fmi2SetReal(c, &vs, 1, &w);
        }
        let rotor_vr = [VR_ROTOR_AZIMUTH, VR_ROTOR_PITCH, VR_ROTOR_PITCH_RATE];
        let order = [1; 3];
        let amp = 2f64.to_radians();
        fmi2ExitInitializationMode(c);
        let vr_a: Vec<u32> = (0..10).map(|i| STATION_BASE + STATION_STRIDE * i + OFF_AERO_FORCE + 2).collect();
        let mut loads = [0.0; 10];
        let outs: Vec<u32> = (0..3).map(|k| VR_ROOT_FORCE + k).chain((0..3).map(|k| VR_TIP_DISP + k)).collect();
        let mut vals = vec![0.0; 6];
        let (h, steps) = (0.01, 3000);
        let t0 = Instant::now();
        let mut t = 0.0;
        for k in 0..steps {
            loads.iter_mut().enumerate().for_each(|(i, l)| *l = 100.0 * i as f64 * (1.0 + 0.2 * (0.1 * k as f64).sin()));
            fmi2SetReal(c, vr_a.as_ptr(), 10, loads.as_ptr());
            if drive == Drive::Cyclic {
                let psi = w * t;
                let rotor = [psi, amp * psi.sin(), amp * w * psi.cos()];
                fmi2SetReal(c, rotor_vr.as_ptr(), 3, rotor.as_ptr());
                let rates = [w, amp * w * psi.cos(), -amp * w * w * psi.sin()];
                fmi2SetRealInputDerivatives(c, rotor_vr.as_ptr(), 3, order.as_ptr(), rates.as_ptr());
            }
            fmi2DoStep(c, t, h, 0);
            if std::env::var_os("NO_OUTPUTS").is_none() {
                fmi2GetReal(c, outs.as_ptr(), 6, vals.as_mut_ptr());
            }
            t += h;
        }
        let wall = t0.elapsed().as_secs_f64();
        fmi2FreeInstance(c);
        t / wall
    }
}

fn main() {
    if let Ok(only) = std::env::var("FMU_SPEED_ONLY") {
        // one case for a profiler: cyclic-nodal, cyclic-modal, rotor-nodal, ...
        let (d, form) = only.split_once('-').unwrap_or((&only, "nodal"));
        let drive = match d {
            "root" => Drive::Root,
            "rotor" => Drive::Rotor,
            _ => Drive::Cyclic,
        };
        let r = run(form == "modal", 20, 1, drive);
        println!("{only}: {r:.0} times real time");
        return;
    }
    println!("FMU computation (fmi2SetReal + fmi2DoStep + fmi2GetReal, 10 ms communication step, 1 ms internal step), 5 runs, times faster than real time (min / median / max):");
    // the station loads change at every communication step: with the full geometric
    // stiffness K follows them (and the iteration matrix is refactorised), with `axial` not
    for (geometric, gname) in [(1, "full"), (2, "axial")] {
        for (label, modal, modes) in [("nodal, 20 elements", false, 20), ("modal, 10 modes", true, 10), ("modal, 20 modes", true, 20)] {
            let mut r: Vec<f64> = (0..5).map(|_| run(modal, modes, geometric, Drive::Root)).collect();
            r.sort_by(|a, b| a.total_cmp(b));
            println!("  {label}, geometric stiffness {gname}: {:.0} / {:.0} / {:.0}", r[0], r[2], r[4]);
        }
    }
    // rotor mode against root mode, same scenario otherwise (full geometric stiffness)
    println!("rotor mode (hub.frame = 2), geometric stiffness full, median of 5, as a ratio to root mode:");
    for (label, modal, modes) in [("nodal, 20 elements", false, 20), ("modal, 20 modes", true, 20)] {
        let median = |d: Drive| {
            let mut r: Vec<f64> = (0..5).map(|_| run(modal, modes, 1, d)).collect();
            r.sort_by(|a, b| a.total_cmp(b));
            r[2]
        };
        let root = median(Drive::Root);
        let (rotor, cyclic) = (median(Drive::Rotor), median(Drive::Cyclic));
        println!("  {label}: root {root:.0}, rotor at constant pitch {rotor:.0} ({:.2} of root), rotor with 1/rev cyclic pitch {cyclic:.0} ({:.2} of root) times real time", rotor / root, cyclic / root);
    }
}
