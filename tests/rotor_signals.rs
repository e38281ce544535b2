//! The typed rotor signals (src/sim/rotor.rs) and the paths that use them:
//!
//! 1. every `rotor.*` input variable addresses the `RotorInputs` field it names, and every
//!    shaft-frame output the `ShaftOutputs` quantity it names (variables.toml against the
//!    typed layout);
//! 2. `ffr-blade simulate --rotor` at constant speed (no cyclic) has the root loads of the
//!    root-mode run (the same constant root motion), and its shaft-frame loads are those root
//!    loads turned by the precone, the moment taken about the hub centre: F_S = R F_P,
//!    M_S = R M_P + e x_S × F_S with R = Ry(−β_p), written out here;
//! 3. a pitch input δ turns the root frame by δ itself, however small beside the file's pitch;
//! 4. `ffr-blade simulate --rotor --cyclic 2` (the CLI evaluates the cyclic pitch at each
//!    internal step) against the FMU state machine driven through its variables with the
//!    pitch and its first and second derivatives at each communication point
//!    (fmi2SetRealInputDerivatives): two independent ways of feeding a 1/rev pitch, equal to
//!    the third-order Taylor remainder (2e-5 of peak; the FMU without the derivatives fails it).

use ffr_blade::cli::simulate::{run, Scenario, SimulateArgs};
use ffr_blade::fmi::config::FmuBlade;
use ffr_blade::fmi::instance::Instance;
use ffr_blade::fmi::variables::*;
use ffr_blade::io::default_blade;
use ffr_blade::model::{GeometricStiffness, Projection};
use ffr_blade::sim::rotor::{RotorInputs, ShaftOutputs, ShaftStation, ROTOR_INPUTS};
use nalgebra::{Matrix3, Vector3};

fn args(scenario: Scenario, rotor: bool, cyclic: f64, duration: f64) -> SimulateArgs {
    SimulateArgs {
        blade: None,
        scenario,
        duration,
        dt: 1e-3,
        h_max: 1e-3,
        rho_inf: 0.8,
        modes: None,
        inertial_loads: Projection::Complemented,
        geometric_stiffness: GeometricStiffness::Full,
        lift: 2500.0,
        rotor,
        collective: 0.0,
        cyclic,
        csv: None,
        plot: None,
    }
}

#[test]
fn rotor_variables_address_the_fields_they_name() {
    type Field = (&'static str, fn(&RotorInputs) -> f64);
    let fields: [Field; 10] = [
        ("rotor.azimuth", |r| r.azimuth),
        ("rotor.speed", |r| r.speed),
        ("rotor.speed_dot", |r| r.speed_dot),
        ("rotor.pitch", |r| r.pitch),
        ("rotor.pitch_rate", |r| r.pitch_rate),
        ("rotor.pitch_acc", |r| r.pitch_acc),
        ("rotor.hub_acc", |r| r.hub_acc.sum()),
        ("rotor.hub_omega", |r| r.hub_omega.sum()),
        ("rotor.hub_omega_dot", |r| r.hub_omega_dot.sum()),
        ("rotor.gravity", |r| r.gravity.sum()),
    ];
    let mut seen = 0;
    for d in VARIABLES.iter().filter(|d| matches!(d.slot, SlotDef::RotorInput(_))) {
        let SlotDef::RotorInput(o) = d.slot else { unreachable!() };
        let read = fields.iter().find(|(n, _)| *n == d.name).unwrap_or_else(|| panic!("{} is no rotor input field", d.name)).1;
        for k in 0..d.components() as usize {
            let mut r = RotorInputs::default();
            assert!(r.set(o + k, 1.0));
            assert_eq!(read(&r), 1.0, "{}[{}] sets another field", d.name, k + 1);
            seen += 1;
        }
    }
    assert_eq!(seen, ROTOR_INPUTS);
    // the shaft-frame outputs, root loads and station quantities alike
    let mut s = ShaftOutputs::new(2);
    s.force = Vector3::new(1.0, 2.0, 3.0);
    s.moment = Vector3::new(4.0, 5.0, 6.0);
    let v = |a: f64| Vector3::new(a, a + 1.0, a + 2.0);
    s.stations[1] = ShaftStation { position: v(10.0), velocity: v(20.0), chord: v(30.0), normal: v(40.0) };
    let want = |name: &str, k: usize| -> f64 {
        let x = match name {
            "shaft.force" => s.force,
            "shaft.moment" => s.moment,
            "shaft_pos" => s.stations[1].position,
            "shaft_vel" => s.stations[1].velocity,
            "shaft_chord" => s.stations[1].chord,
            "shaft_normal" => s.stations[1].normal,
            o => panic!("unknown shaft output {o}"),
        };
        x[k]
    };
    for d in VARIABLES.iter().filter(|d| matches!(d.slot, SlotDef::RotorOutput(_))) {
        for k in 0..3 {
            let r = resolve(d.vr + k, 2).unwrap();
            let Slot::RotorOutput(i) = r.slot else { panic!() };
            assert_eq!(s.get(i), Some(want(d.name, k as usize)), "{}[{}]", d.name, k + 1);
        }
    }
    for d in STATION_VARIABLES.iter().filter(|d| matches!(d.slot, SlotDef::RotorOutput(_))) {
        for k in 0..3 {
            let r = resolve(station_vr(d, 1, k), 2).unwrap();
            let Slot::RotorOutput(i) = r.slot else { panic!() };
            assert_eq!(s.get(i), Some(want(d.name, k as usize)), "aero[2].{}[{}]", d.name, k + 1);
        }
    }
}

fn peak(rows: &[[f64; 3]]) -> f64 {
    rows.iter().flat_map(|r| r.iter()).fold(0.0_f64, |m, x| m.max(x.abs()))
}

#[test]
fn rotor_mode_of_the_cli_turns_the_root_loads_into_the_shaft_frame() {
    let blade = default_blade();
    let root = run(&blade, &args(Scenario::Steady, false, 0.0, 0.05), |_| {}).unwrap();
    let rotor = run(&blade, &args(Scenario::Steady, true, 0.0, 0.05), |_| {}).unwrap();
    assert_eq!(root.len(), rotor.len());
    // R = Ry(−β_p): x_S = cos β x_P − sin β z_P (the coned blade axis tilts up)
    let b = blade.rotor.precone;
    let r = Matrix3::new(b.cos(), 0.0, -b.sin(), 0.0, 1.0, 0.0, b.sin(), 0.0, b.cos());
    let e = Vector3::new(blade.rotor.hub_radius, 0.0, 0.0);
    let (fp, mp) = (
        peak(&root.iter().map(|x| x.out.root_force.into()).collect::<Vec<_>>()),
        peak(&root.iter().map(|x| x.out.root_moment.into()).collect::<Vec<_>>()),
    );
    for (a, b) in root.iter().zip(&rotor) {
        assert!(
            (a.out.root_force - b.out.root_force).norm() < 1e-9 * fp,
            "t = {}: root force {} vs {}",
            a.time,
            a.out.root_force,
            b.out.root_force
        );
        assert!((a.out.root_moment - b.out.root_moment).norm() < 1e-9 * mp, "t = {}: root moment", a.time);
        let (fs, ms) = b.shaft.expect("shaft loads with --rotor");
        let f_want = r * b.out.root_force;
        let m_want = r * b.out.root_moment + e.cross(&f_want);
        assert!((fs - f_want).norm() < 1e-12 * fp, "t = {}: shaft force {fs} vs {f_want}", b.time);
        assert!((ms - m_want).norm() < 1e-12 * (mp + fp * e.x), "t = {}: shaft moment {ms} vs {m_want}", b.time);
    }
}

#[test]
fn cyclic_pitch_of_the_cli_equals_the_fmu_fed_with_input_derivatives() {
    let blade = default_blade();
    let c = 2f64.to_radians();
    let w = blade.rotor.nominal_speed;
    let cli = run(&blade, &args(Scenario::Steady, true, 2.0, 0.2), |_| {}).unwrap();
    // the FMU of the same blade, rotor mode, the same lift, pitch θ_c cos ψ with ψ = Ω t
    let fmu = FmuBlade { blade: blade.clone(), guid: String::new(), warnings: vec![] };
    let mut inst = Instance::with_blade("rotor", fmu, Box::new(|_, _, _| {}), false);
    inst.set_integer(&[VR_HUB_FRAME], &[2]).unwrap();
    // the CLI's simulate runs the undeformed blade
    inst.set_integer(&[VR_REFERENCE], &[2]).unwrap();
    inst.setup_experiment(0.0).unwrap();
    inst.enter_initialization().unwrap();
    let length = blade.length();
    let mut vrs = vec![];
    let mut lift = vec![];
    for (j, st) in blade.aero.stations.iter().enumerate() {
        let f = STATION_VARIABLES.iter().find(|d| d.name == "force").unwrap();
        let l = 2500.0 * (st.s / length).powi(2);
        vrs.extend([station_vr(f, j, 1), station_vr(f, j, 2)]);
        lift.extend([-0.05 * l, l]);
    }
    inst.set_real(&vrs, &lift).unwrap();
    let rotor_vrs = [VR_ROTOR_AZIMUTH, VR_ROTOR_SPEED, VR_ROTOR_PITCH, VR_ROTOR_PITCH_RATE, VR_ROTOR_PITCH_ACC];
    let set_rotor = |inst: &mut Instance, t: f64| {
        let psi = w * t;
        let (sin, cos) = psi.sin_cos();
        // θ and its derivatives up to the fourth
        let d = [c * cos, -c * w * sin, -c * w * w * cos, c * w.powi(3) * sin, c * w.powi(4) * cos];
        inst.set_real(&rotor_vrs, &[psi, w, d[0], d[1], d[2]]).unwrap();
        // the azimuth, the pitch, its rate and acceleration over the step: their Taylor terms
        let vr = [
            VR_ROTOR_AZIMUTH,
            VR_ROTOR_PITCH,
            VR_ROTOR_PITCH,
            VR_ROTOR_PITCH_RATE,
            VR_ROTOR_PITCH_RATE,
            VR_ROTOR_PITCH_ACC,
            VR_ROTOR_PITCH_ACC,
        ];
        inst.set_input_derivatives(&vr, &[1, 1, 2, 1, 2, 1, 2], &[w, d[1], d[2], d[2], d[3], d[3], d[4]]).unwrap();
    };
    set_rotor(&mut inst, 0.0);
    // a warning of the linearisation check is not a failure
    if let Err(e) = inst.exit_initialization() {
        assert_eq!(e.status, ffr_blade::fmi::status::Status::Warning, "{}", e.message);
    }
    let out = [VR_SHAFT_FORCE, VR_SHAFT_FORCE + 1, VR_SHAFT_FORCE + 2, VR_SHAFT_MOMENT, VR_SHAFT_MOMENT + 1, VR_SHAFT_MOMENT + 2];
    let mut got = vec![];
    let mut v = [0.0; 6];
    inst.get_real(&out, &mut v).unwrap();
    got.push(v);
    for k in 0..cli.len() - 1 {
        set_rotor(&mut inst, k as f64 * 1e-3);
        if let Err(e) = inst.do_step(k as f64 * 1e-3, 1e-3) {
            assert_eq!(e.status, ffr_blade::fmi::status::Status::Warning, "{}", e.message);
        }
        inst.get_real(&out, &mut v).unwrap();
        got.push(v);
    }
    for q in 0..2 {
        let series: Vec<[f64; 3]> =
            cli.iter().map(|r| if q == 0 { r.shaft.unwrap().0.into() } else { r.shaft.unwrap().1.into() }).collect();
        let p = peak(&series);
        // the 1/rev part of the loads, what the cyclic adds: at least 1 % of the peak, so the
        // comparison below is one of the cyclic response and not of the steady part alone
        let mean: Vector3<f64> = series.iter().map(|x| Vector3::from(*x)).sum::<Vector3<f64>>() / series.len() as f64;
        let swing = series.iter().map(|x| (Vector3::from(*x) - mean).norm()).fold(0.0, f64::max);
        assert!(swing > 1e-3 * p, "the cyclic pitch moves the {} by {swing} of {p}", ["force", "moment"][q]);
        for (k, (a, b)) in series.iter().zip(&got).enumerate() {
            let d = (Vector3::from(*a) - Vector3::new(b[3 * q], b[3 * q + 1], b[3 * q + 2])).norm();
            assert!(
                d < 2e-5 * p,
                "t = {} ms: shaft {} CLI {a:?} vs FMU {:?} ({d} of peak {p})",
                k,
                ["force", "moment"][q],
                &b[3 * q..3 * q + 3]
            );
        }
    }
}

#[test]
fn a_small_pitch_input_turns_the_root_frame_by_itself() {
    // P = C turned about x by the pitch input δ: S = Ry(−β_p) Rx(δ), whose (y, z) entry is
    // −sin δ exactly (Ry does not mix y). A δ far below the file's pitch's last digit (6°,
    // an ulp of 1.4e-17) must still turn the frame by δ, not by (θ_file + δ) − θ_file.
    let blade = default_blade();
    for delta in [1e-15, -3e-16, 2e-9, 0.3] {
        let f = RotorInputs { pitch: delta, ..RotorInputs::steady(40.0) }.frame(&blade.rotor);
        let got = -f.shaft_from_root[(1, 2)];
        assert!((got - delta.sin()).abs() <= 1e-14 * delta.abs(), "δ = {delta:e}: the frame turned by {got:e}");
    }
}
