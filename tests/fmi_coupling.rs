//! The FMU's two-way coupling interface through the C API (issue 21): the direct feedthrough
//! declared in the ModelStructure against a perturbation of every input, and
//! fmi2GetDirectionalDerivative against central differences of every output on every input,
//! in root mode and in rotor mode.
#![cfg(target_arch = "x86_64")]

use ffr_blade::fmi::ffi::*;
use ffr_blade::fmi::variables::*;

mod common;
use common::fmu::Fmu;

/// Every Real input and every output of the FMU (value references).
fn all_inputs_and_outputs() -> (Vec<u32>, Vec<u32>) {
    let ns = common::fmu::stations();
    let (mut inputs, mut outputs) = (vec![], vec![]);
    for d in VARIABLES {
        let vrs = (0..d.components()).map(|k| d.vr + k);
        match d.causality {
            "input" => inputs.extend(vrs),
            "output" => outputs.extend(vrs),
            _ => {}
        }
    }
    for i in 0..ns {
        for d in STATION_VARIABLES {
            let vrs = (0..d.components()).map(|k| station_vr(d, i, k));
            match d.causality {
                "input" => inputs.extend(vrs),
                "output" => outputs.extend(vrs),
                _ => {}
            }
        }
    }
    (inputs, outputs)
}

fn read_all(f: &Fmu, vrs: &[u32]) -> Vec<f64> {
    let mut v = vec![f64::NAN; vrs.len()];
    assert_eq!(unsafe { fmi2GetReal(f.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) }, fmi2OK);
    v
}

fn declared(output: u32, input: u32) -> bool {
    let ns = common::fmu::stations();
    let (o, i) = (resolve(output, ns).unwrap(), resolve(input, ns).unwrap());
    o.def.depends_on.contains(&i.def.id)
}

/// An instance at a communication point of a run with everything moving: shaft speed and its
/// rate, a cyclic pitch with its rates, hub translation and rotation, gravity, station loads;
/// in `hub_frame` 1 (root) or 2 (rotor), station loads in shaft components with `aero_frame` 2.
fn moving(hub_frame: i32, aero_frame: i32) -> Fmu {
    let f = Fmu::new("coupling", false);
    unsafe {
        assert_eq!(fmi2SetInteger(f.c, &VR_HUB_FRAME, 1, &hub_frame), fmi2OK);
        assert_eq!(fmi2SetInteger(f.c, &VR_AERO_FRAME, 1, &aero_frame), fmi2OK);
    }
    f.enter_initialization();
    let ns = common::fmu::stations();
    let set = |vr: u32, v: f64| assert_eq!(f.set_real(vr, v), fmi2OK);
    let values: Vec<(u32, f64)> = vec![
        (VR_HUB_OMEGA, 0.3),
        (VR_HUB_OMEGA + 1, -0.2),
        (VR_HUB_OMEGA + 2, 40.0),
        (VR_HUB_OMEGA_DOT + 2, 3.0),
        (VR_HUB_ACC, -700.0),
        (VR_HUB_ACC + 1, 5.0),
        (VR_HUB_GRAVITY + 2, -9.81),
        (VR_ROTOR_AZIMUTH, 0.7),
        (VR_ROTOR_SPEED, 44.0),
        (VR_ROTOR_SPEED_DOT, 4.0),
        (VR_ROTOR_PITCH, 0.05),
        (VR_ROTOR_PITCH_RATE, 1.5),
        (VR_ROTOR_PITCH_ACC, -30.0),
        (VR_ROTOR_HUB_ACC, 2.0),
        (VR_ROTOR_HUB_ACC + 1, -1.0),
        (VR_ROTOR_HUB_OMEGA, 0.2),
        (VR_ROTOR_HUB_OMEGA + 1, 0.1),
        (VR_ROTOR_HUB_OMEGA_DOT, 1.0),
        (VR_ROTOR_HUB_OMEGA_DOT + 1, -0.5),
        (VR_ROTOR_GRAVITY, 0.5),
        (VR_ROTOR_GRAVITY + 2, -9.8),
    ];
    for (vr, v) in values {
        set(vr, v);
    }
    for i in 0..ns {
        let s = (i + 1) as f64 / ns as f64;
        let def = |id: &str| STATION_VARIABLES.iter().find(|d| d.id == id).unwrap();
        set(station_vr(def("AERO_FORCE"), i, 2), 600.0 * s * s);
        set(station_vr(def("AERO_FORCE"), i, 1), -30.0 * s);
        set(station_vr(def("AERO_MOMENT"), i, 0), -20.0 * s);
    }
    f.exit_initialization();
    for n in 0..5 {
        assert_eq!(unsafe { fmi2DoStep(f.c, n as f64 * 2e-3, 2e-3, 0) }, fmi2OK);
    }
    f
}

/// A perturbation of input `vr` from `x` the blade takes (a few % of a speed, an
/// acceleration, a load per length, a small angle).
fn perturbed(x: f64) -> f64 {
    x + 0.05 + 0.1 * x.abs()
}

#[test]
fn declared_dependencies_match_a_perturbation_of_every_input() {
    // an output not declared dependent on an input does not change when that input is set at a
    // communication point; one declared dependent changes for the inputs of the active hub
    // frame (declared for both: the XML does not know hub.frame)
    let (inputs, outputs) = all_inputs_and_outputs();
    let ns = common::fmu::stations();
    for (hub_frame, aero_frame) in [(1, 1), (2, 1), (2, 2)] {
        let f = moving(hub_frame, aero_frame);
        let before = read_all(&f, &outputs);
        let ymax = before.iter().fold(1.0f64, |m, y| m.max(y.abs()));
        let mut changed = 0;
        for &vr in &inputs {
            let x = f.get_real(vr);
            assert_eq!(f.set_real(vr, perturbed(x)), fmi2OK);
            let after = read_all(&f, &outputs);
            let input = resolve(vr, ns).unwrap();
            let active = match input.slot {
                Slot::RotorInput(_) => hub_frame == 2,
                Slot::Input(_) => hub_frame == 1 || input.station.is_some(),
                _ => unreachable!(),
            };
            for ((o, a), b) in outputs.iter().zip(&after).zip(&before) {
                let name = resolve(*o, ns).unwrap().name();
                // (an inertia-free load is the load plus M a: independent of a to the rounding of
                // the largest load)
                if !declared(*o, vr) {
                    assert!(
                        (a - b).abs() <= 1e-12 * ymax,
                        "hub.frame {hub_frame}: {} changes {name} from {b} to {a}, declared independent of it",
                        input.name()
                    );
                } else if a != b {
                    changed += 1;
                }
            }
            // the root loads see every input of the active frame at once
            if active {
                let (r0, r1) = (
                    outputs.iter().position(|o| *o == VR_ROOT_FORCE).unwrap(),
                    outputs.iter().position(|o| *o == VR_SHAFT_MOMENT + 2).unwrap(),
                );
                assert!((r0..=r1).any(|k| after[k] != before[k]), "hub.frame {hub_frame}: {} changes no load", input.name());
            }
            assert_eq!(f.set_real(vr, x), fmi2OK);
            assert_eq!(read_all(&f, &outputs), before, "restoring {} does not restore the outputs", input.name());
        }
        assert!(changed > 1000, "hub.frame {hub_frame}: only {changed} declared pairs change");
    }
}

#[test]
fn directional_derivatives_equal_central_differences_of_every_declared_pair() {
    let (inputs, outputs) = all_inputs_and_outputs();
    let ns = common::fmu::stations();
    for (hub_frame, aero_frame) in [(1, 1), (2, 1), (2, 2)] {
        let f = moving(hub_frame, aero_frame);
        let y = read_all(&f, &outputs);
        let ymax = y.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        let (mut checked, mut worst, mut worst_angle) = (0, (0.0f64, String::new()), (0.0f64, String::new()));
        for &vr in &inputs {
            let mut dz = vec![f64::NAN; outputs.len()];
            let st = unsafe { fmi2GetDirectionalDerivative(f.c, outputs.as_ptr(), outputs.len(), &vr, 1, &1.0, dz.as_mut_ptr()) };
            assert_eq!(st, fmi2OK);
            let x = f.get_real(vr);
            // the outputs are polynomials of degree 2 in each rate, acceleration, load and in
            // gravity (docs/theory.md §9), so a wide step differences them exactly and keeps
            // the rounding small; the two angles get narrow ones, Richardson-extrapolated
            // (error O(d⁶))
            let angle = vr == VR_ROTOR_AZIMUTH || vr == VR_ROTOR_PITCH;
            let d = if angle { 2e-2 } else { x.abs().max(1.0) };
            let central = |d: f64| {
                f.set_real(vr, x + d);
                let up = read_all(&f, &outputs);
                f.set_real(vr, x - d);
                let down = read_all(&f, &outputs);
                f.set_real(vr, x);
                up.iter().zip(&down).map(|(u, w)| (u - w) / (2.0 * d)).collect::<Vec<f64>>()
            };
            let diff: Vec<f64> = if angle {
                // two Richardson levels: error O(d⁶)
                let (a, b, c) = (central(d), central(d / 2.0), central(d / 4.0));
                (0..a.len()).map(|k| (16.0 * (4.0 * c[k] - b[k]) / 3.0 - (4.0 * b[k] - a[k]) / 3.0) / 15.0).collect()
            } else {
                central(d)
            };
            let d = if angle { d / 4.0 } else { d };
            for (k, o) in outputs.iter().enumerate() {
                let fd = diff[k];
                let name = || {
                    format!(
                        "hub.frame {hub_frame}, aero.frame {aero_frame}: ∂{}/∂{}",
                        resolve(*o, ns).unwrap().name(),
                        resolve(vr, ns).unwrap().name()
                    )
                };
                if !declared(*o, vr) {
                    assert_eq!(dz[k], 0.0, "{} is not declared, but the derivative is {}", name(), dz[k]);
                    continue;
                }
                // rounding of the difference quotient: the loads are sums of terms of the size of
                // the largest (the centrifugal force), rounded to ~1e-14 of it
                // the largest (the centrifugal force), rounded to ~1e-13 of it; the inertial
                // derivatives are the small difference M_RR − H M_ff⁻¹ H of the blade's rigid
                // inertia and its elastic share, to ~1e-10 of M_RR (the mass solve's rounding)
                let floor = 1e-12 * ymax / d + 1e-12 * ymax;
                let err = (dz[k] - fd).abs();
                assert!(err <= 1e-6 * fd.abs().max(dz[k].abs()) + floor, "{}: {} against the central difference {fd}", name(), dz[k]);
                if fd.abs() > 1e5 * floor {
                    let w = if angle { &mut worst_angle } else { &mut worst };
                    if err / fd.abs() > w.0 {
                        *w = (err / fd.abs(), name());
                    }
                    checked += 1;
                }
            }
        }
        eprintln!(
            "{checked} pairs 1e5 × above the rounding floor, worst relative difference {:.2e} ({}); on an angle {:.2e} ({})",
            worst.0, worst.1, worst_angle.0, worst_angle.1
        );
        assert!(checked > 150, "only {checked} pairs well above the rounding floor compared");
        assert!(worst.0 < 1e-6, "pairs well above the rounding floor differ by {:.2e}: {}", worst.0, worst.1);
        // the difference quotient on an angle carries the loads' rounding (1e-11 of them)
        // through three narrow steps: good to a few 1e-6 (measured: the quotients at d = 2.5, 5,
        // 10 mrad converge as d², their extrapolations agree to 2e-6)
        assert!(worst_angle.0 < 5e-6, "angle pairs differ by {:.2e}: {}", worst_angle.0, worst_angle.1);
    }
}
