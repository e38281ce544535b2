//! The steady deflected shape as the reference (issue 24, docs/theory.md §10): the Newton
//! solve against the planar elastica and the hinged-blade closed forms, the prestress, the
//! invariance of straight blades and of a rigid rotation.
//!
//! Closed form of the no-lift coned blade (tests/fixtures/coned_no_lift.toml): the planar
//! inextensible elastica of a blade clamped at hub radius e with the precone β_p, under the
//! centrifugal load m Ω² x (x radial in the shaft frame) and the section's centrifugal moment
//! m_ηη Ω² sin θ cos θ, solved here by shooting with RK4 on
//!   x′ = cos θ, z′ = sin θ, θ′ = −M/EI, M′ = −F sin θ − m_ηη Ω² sin θ cos θ, F′ = −m Ω² x,
//! x(0) = e, z(0) = 0, θ(0) = β_p, F(L) = M(L) = 0 (F the radial force of the outboard part,
//! M its flap moment about the section).

mod common;
use common::*;
use ffr_blade::analysis::modal::{modes_at, ModeKind};
use ffr_blade::analysis::statics::steady_deflection;
use ffr_blade::io::load_blade;
use ffr_blade::model::linearisation::LinearisationCheck;
use ffr_blade::model::reference::steady_reference;
use ffr_blade::model::resultants::InertialMaps;
use ffr_blade::model::*;
use nalgebra::{DMatrix, DVector, Vector3};
use std::f64::consts::PI;
use std::path::Path;

fn coned() -> Blade {
    load_blade(Path::new("tests/fixtures/coned_no_lift.toml")).unwrap()
}

/// The elastica's tip displacement (root frame: x along the undeformed coned axis, z flapwise)
/// and the root force and flap moment the blade exerts on the hub (root frame).
struct Elastica {
    tip: Vector3<f64>,
    root_force: Vector3<f64>,
    root_moment_y: f64,
}

/// The elastica on `segments` straight segments, the angle θ_k of each the unknown: the
/// loads lumped at the segment midpoints, the moment M at the nodes from everything
/// outboard, θ_k = β_p − ∫₀^{s_k} M/EI ds (trapezoids to the midpoint), solved by Newton
/// with a finite-difference Jacobian. Second order in the segment length.
fn elastica_on(segments: usize, l: f64, e: f64, sec: &Section, om: f64, beta: f64) -> Elastica {
    let (n, h, w2) = (segments, l / segments as f64, om * om);
    let (m, m_eta, ei, ea) = (sec.mass, sec.m_etaeta, sec.ei_flap, sec.ea);
    // the segments stretched by the tension N = F cos θ at their midpoints (F from the
    // previous shape: the outer Newton converges the two together)
    let shape = |th: &DVector<f64>| {
        let (mut x, mut z) = (vec![e; n + 1], vec![0.0; n + 1]);
        for _ in 0..3 {
            let mut tension = vec![0.0; n];
            let mut outer = 0.0;
            for i in (0..n).rev() {
                let fi = m * w2 * 0.5 * (x[i] + x[i + 1]) * h;
                tension[i] = (outer + 0.5 * fi) * th[i].cos();
                outer += fi;
            }
            for i in 0..n {
                let hs = h * (1.0 + tension[i] / ea);
                x[i + 1] = x[i] + hs * th[i].cos();
                z[i + 1] = z[i] + hs * th[i].sin();
            }
        }
        (x, z)
    };
    // node moments M_i = Σ_{j ≥ i} (z̄_j − z_i) f_j + m_j, and the radial force at the root
    let moments = |th: &DVector<f64>| -> (Vec<f64>, f64, Vec<f64>, Vec<f64>) {
        let (x, z) = shape(th);
        let f: Vec<f64> = (0..n).map(|j| m * w2 * 0.5 * (x[j] + x[j + 1]) * h).collect();
        let my: Vec<f64> = (0..n).map(|j| m_eta * w2 * th[j].sin() * th[j].cos() * h).collect();
        let mut mm = vec![0.0; n + 1];
        let (mut sf, mut szf, mut smy) = (0.0, 0.0, 0.0);
        for i in (0..n).rev() {
            sf += f[i];
            szf += 0.5 * (z[i] + z[i + 1]) * f[i];
            smy += my[i];
            mm[i] = szf - z[i] * sf + smy;
        }
        (mm, sf, x, z)
    };
    let residual = |th: &DVector<f64>| -> DVector<f64> {
        let (mm, ..) = moments(th);
        let mut r = DVector::zeros(n);
        let mut acc = 0.0;
        for k in 0..n {
            let mid = 0.5 * (mm[k] + mm[k + 1]);
            r[k] = th[k] - (beta - (acc + 0.25 * h * (mm[k] + mid)) / ei);
            acc += 0.5 * h * (mm[k] + mm[k + 1]);
        }
        r
    };
    let mut th = DVector::from_element(n, beta);
    for _ in 0..40 {
        let r0 = residual(&th);
        if r0.amax() < 1e-14 {
            break;
        }
        let mut jac = DMatrix::zeros(n, n);
        for j in 0..n {
            let mut t = th.clone();
            t[j] += 1e-7;
            jac.set_column(j, &((residual(&t) - &r0) / 1e-7));
        }
        th -= jac.lu().solve(&r0).unwrap();
    }
    let (mm, f0, x, z) = moments(&th);
    let (sb, cb) = beta.sin_cos();
    // shaft-frame (radial, up) → root frame (x along the cone, z flapwise)
    let to_root = |v: [f64; 2]| Vector3::new(v[0] * cb + v[1] * sb, 0.0, -v[0] * sb + v[1] * cb);
    Elastica { tip: to_root([x[n] - (e + l * cb), z[n] - l * sb]), root_force: to_root([f0, 0.0]), root_moment_y: mm[0] }
}

/// The elastica Richardson-extrapolated from 400 and 800 segments, and the change it made.
fn elastica(blade: &Blade) -> (Elastica, f64) {
    let sec = &blade.stations[0].section;
    let r = &blade.rotor;
    let l = blade.station_arc_lengths().last().copied().unwrap();
    let run = |k| elastica_on(k, l, r.hub_radius, sec, r.nominal_speed, r.precone);
    let (a, b) = (run(400), run(800));
    let x = |p: f64, q: f64| (4.0 * q - p) / 3.0;
    let ex = Elastica {
        tip: (4.0 * b.tip - a.tip) / 3.0,
        root_force: (4.0 * b.root_force - a.root_force) / 3.0,
        root_moment_y: x(a.root_moment_y, b.root_moment_y),
    };
    let change = (ex.tip - b.tip).norm();
    (ex, change)
}

/// The root force and moment of the steady state q = 0 (no station loads): minus the
/// inertial resultant of the motion's field.
fn steady_root_loads(model: &FfrModel, motion: &HubMotion) -> (Vector3<f64>, Vector3<f64>) {
    let maps = InertialMaps::new(model);
    let c = motion.field().coefficients();
    let r: Vec<f64> = (0..6).map(|k| -c.iter().zip(&maps.zeroth).map(|(cb, z)| cb * z[k]).sum::<f64>()).collect();
    (Vector3::new(r[0], r[1], r[2]), Vector3::new(r[3], r[4], r[5]))
}

#[test]
fn coned_blade_without_lift_flattens_to_the_elastica() {
    let blade = coned();
    let (exact, change) = elastica(&blade);
    assert!(change < 1e-5 * exact.tip.norm(), "elastica not converged in its segments: {change:e}");
    let motion = steady_rotation(&blade.rotor, blade.rotor.nominal_speed);
    // the FE solution converges to the elastica at second order in the element length
    let mut errors = Vec::new();
    for ne in [40, 80] {
        let mut b = blade.clone();
        b.discretisation = Discretisation::Uniform(ne);
        let model = steady_reference(&b, ModelOptions::default(), &motion, &[]).unwrap();
        let shape = model.reference.as_ref().unwrap();
        let (force, moment) = steady_root_loads(&model, &motion);
        let tip_err = (shape.tip.0 - exact.tip).norm() / exact.tip.norm();
        let force_err = (force - exact.root_force).norm() / exact.root_force.norm();
        let moment_err = (moment.y - exact.root_moment_y).abs() / exact.root_moment_y;
        eprintln!(
            "{ne} elements, {} Newton iterations: tip {:?} mm (elastica {:?}), root force {:.1} N ({:.1}), flap moment {:.1} N·m ({:.1})",
            shape.iterations,
            shape.tip.0 * 1e3,
            exact.tip * 1e3,
            force.x,
            exact.root_force.x,
            moment.y,
            exact.root_moment_y
        );
        assert!(shape.iterations <= 8, "{} Newton iterations", shape.iterations);
        assert!(moment.x.abs() < 1e-6 * moment.y && moment.z.abs() < 1e-6 * moment.y && force.y.abs() < 1e-6 * force.x);
        errors.push((tip_err, force_err, moment_err));
    }
    let (e40, e80) = (errors[0], errors[1]);
    // 40 elements: tip 0.04 %, root force 1e-5, flap moment 0.5 % (a small difference of
    // large lever arms); 80: a quarter of each
    assert!(e40.0 < 1e-3 && e40.1 < 1e-4 && e40.2 < 1e-2, "{e40:?}");
    assert!(e80.0 < 0.35 * e40.0 && e80.2 < 0.35 * e40.2, "not second order: {e40:?} → {e80:?}");
}

#[test]
fn the_reference_is_the_steady_state_of_its_own_motion() {
    let blade = coned();
    let motion = steady_rotation(&blade.rotor, blade.rotor.nominal_speed);
    let model = steady_reference(&blade, ModelOptions::default(), &motion, &[]).unwrap();
    // q = 0 at the reference motion, any other speed a perturbation about it
    let q = steady_deflection(&model, &motion, None).unwrap();
    let largest = q.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    assert!(largest < 1e-6 * 5.0, "steady deflection about the reference {largest:e}");
    let slower = steady_rotation(&blade.rotor, 0.9 * blade.rotor.nominal_speed);
    let q = steady_deflection(&model, &slower, None).unwrap();
    let largest = q.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    assert!(largest > 1e-3, "a slower rotor must move the blade off the reference ({largest:e})");
}

/// A rigid blade on a flap hinge with a spring K_β at e, coned β_p: its steady flap angle β
/// (from the rotor plane) solves K_β(β − β_p) + Ω² sin β (e S + I_r cos β) = 0, and its flap
/// frequency about it is ω² = [K_β + Ω² (e S cos β + I_r cos 2β)] / I_r (S = mL²/2,
/// I_r = mL³/3, section inertias negligible). The undeformed reference has the couplings of
/// the cone β_p instead.
#[test]
fn hinged_blade_flaps_about_its_steady_cone() {
    let u = Uniform { length: 5.0, mass: 10.0, ei_flap: 1e9, ei_lag: 4e9, gj: 1e8, ea: 1e11, m_xixi: 1e-6, m_etaeta: 1e-6, elements: 20 };
    let (e, k, beta_p, omega) = (0.5, 2.0e4, 8f64.to_radians(), 30.0);
    let mut blade = uniform_blade(&u);
    blade.rotor.hub_radius = e;
    blade.rotor.precone = beta_p;
    blade.root = RootCondition::Hinged { flap: Hinge { stiffness: k, damping: 0.0 }, lag: Hinge { stiffness: 1e6, damping: 0.0 } };
    let (m, l) = (u.mass, u.length);
    let (s, ir) = (m * l * l / 2.0, m * l * l * l / 3.0);
    let w2 = omega * omega;
    let mut beta = beta_p;
    for _ in 0..50 {
        let r = k * (beta - beta_p) + w2 * beta.sin() * (e * s + ir * beta.cos());
        let dr = k + w2 * (e * s * beta.cos() + ir * (2.0 * beta).cos());
        beta -= r / dr;
    }
    let exact = ((k + w2 * (e * s * beta.cos() + ir * (2.0 * beta).cos())) / ir).sqrt();
    let motion = steady_rotation(&blade.rotor, omega);
    let flap = |model: &FfrModel| {
        let modes = modes_at(model, &motion, 4).unwrap();
        modes.iter().find(|md| md.kind == ModeKind::Flap).unwrap().frequency_hz * 2.0 * PI
    };
    let model = steady_reference(&blade, ModelOptions::default(), &motion, &[]).unwrap();
    let shape = model.reference.as_ref().unwrap();
    let hinge = nalgebra::Rotation3::from_matrix_unchecked(shape.configuration.rot[0]).scaled_axis();
    // the hinge turns the blade down by β_p − β (rotation about the root y axis, + tip down)
    assert!((hinge.y - (beta_p - beta)).abs() < 1e-4 * beta_p, "hinge angle {} vs {}", hinge.y, beta_p - beta);
    let ours = flap(&model);
    let undeformed = flap(&FfrModel::new(&blade, ModelOptions::default()));
    eprintln!("β = {:.4}°, flap {ours:.5} rad/s deflected, {undeformed:.5} undeformed, closed form {exact:.5}", beta.to_degrees());
    assert!(rel(ours, exact) < 2e-4, "deflected {ours} vs {exact}");
    assert!(rel(undeformed, exact) > 5e-3, "the undeformed reference should be off: {undeformed} vs {exact}");
}

/// Exudyn 1.13.6 (ObjectBeamGeometricallyExact, 40/80 elements extrapolated;
/// tests/peers/coned_blade_exudyn.py cases S and M, 2026-12-20): the static state of the
/// fixture and its rotating-frame frequencies linearised about it.
const EXUDYN_TIP_MM: [f64; 2] = [-6.0239, -242.549];
const EXUDYN_ROOT_MOMENT: f64 = 4351.61;
/// flap 1, lag 1, flap 2, flap 3 (Hz; linearised, ≤ 0.3 % mesh uncertainty); torsion 1 from
/// Exudyn's time domain, 24.92–25.14 Hz (its linearisation, 24.73 Hz, is known to be low)
const EXUDYN_MODES: [(ModeKind, usize, f64); 4] =
    [(ModeKind::Flap, 1, 7.1078), (ModeKind::Lag, 1, 10.2885), (ModeKind::Flap, 2, 18.5703), (ModeKind::Flap, 3, 35.1878)];

#[test]
fn static_state_and_modes_about_it_match_the_geometrically_exact_beam() {
    let blade = coned();
    let motion = steady_rotation(&blade.rotor, blade.rotor.nominal_speed);
    let model = steady_reference(&blade, ModelOptions::default(), &motion, &[]).unwrap();
    let tip = model.reference.as_ref().unwrap().tip.0 * 1e3;
    let exu = Vector3::new(EXUDYN_TIP_MM[0], 0.0, EXUDYN_TIP_MM[1]);
    assert!((tip - exu).norm() < 0.01 * exu.norm(), "tip {tip:?} mm, Exudyn {exu:?}");
    let (_, moment) = steady_root_loads(&model, &motion);
    assert!(rel(moment.y, EXUDYN_ROOT_MOMENT) < 0.01, "root flap moment {} vs {EXUDYN_ROOT_MOMENT}", moment.y);
    let modes = modes_at(&model, &motion, 8).unwrap();
    let nth = |kind: ModeKind, k: usize| modes.iter().filter(|m| m.kind == kind).nth(k - 1).unwrap().frequency_hz;
    for (kind, k, f) in EXUDYN_MODES {
        let ours = nth(kind, k);
        eprintln!("{kind:?} {k}: {ours:.4} Hz, Exudyn {f:.4}");
        assert!(rel(ours, f) < 0.01, "{kind:?} {k}: {ours} Hz vs Exudyn {f}");
    }
    let torsion = nth(ModeKind::Torsion, 1);
    assert!((24.92 * 0.99..=25.14 * 1.01).contains(&torsion), "torsion 1 {torsion} Hz");
}

/// The balancing lift f_z(s) = m Ω² (e + s cos β_p) sin β_p (root frame) at the stations.
fn balancing_lift(blade: &Blade, fraction: f64) -> Vec<f64> {
    let (sec, r) = (&blade.stations[0].section, &blade.rotor);
    let w2 = r.nominal_speed * r.nominal_speed;
    let mut l = vec![0.0; 6 * blade.aero.stations.len()];
    for (j, st) in blade.aero.stations.iter().enumerate() {
        l[6 * j + 2] = fraction * sec.mass * w2 * (r.hub_radius + st.s * r.precone.cos()) * r.precone.sin();
    }
    l
}

#[test]
fn the_check_fires_without_lift_and_is_quiet_with_the_balancing_lift() {
    let blade = coned();
    let motion = steady_rotation(&blade.rotor, blade.rotor.nominal_speed);
    let model = FfrModel::new(&blade, ModelOptions::default());
    let check = |loads: &[f64]| {
        let q = steady_deflection(&model, &motion, Some(&model.aero.project(loads))).unwrap();
        LinearisationCheck::new(&model, &motion.omega, &q)
    };
    let none = check(&balancing_lift(&blade, 0.0));
    assert!(none.exceeded() && (none.flap_ratio - 1.0).abs() < 0.05, "no lift: {}", none.describe());
    let balanced = check(&balancing_lift(&blade, 1.0));
    assert!(!balanced.exceeded() && balanced.flap_ratio < 0.05, "balancing lift: {}", balanced.describe());
    // about the deflected reference the no-lift state is the reference itself
    let deflected = steady_reference(&blade, ModelOptions::default(), &motion, &[]).unwrap();
    let q = steady_deflection(&deflected, &motion, None).unwrap();
    assert!(!LinearisationCheck::new(&deflected, &motion.omega, &q).exceeded());
}

#[test]
fn the_check_is_quiet_on_the_validation_cases() {
    // every fixture blade and reference deck at its nominal speed about the undeformed blade,
    // except those made to be coned without lift (the warning is theirs to give: this one,
    // the Wright deck at 10° and the free-shaft blade, 2° flattened by 0.7 × the floor)
    let coned_without_lift = ["coned_no_lift.toml", "precone_blade.bmi", "free_shaft.toml"];
    let mut paths: Vec<std::path::PathBuf> = std::fs::read_dir("tests/fixtures").unwrap().map(|f| f.unwrap().path()).collect();
    for d in ["tests/fixtures/bmodes", "tests/fixtures/bmodes_tip_mass"] {
        paths.extend(std::fs::read_dir(d).unwrap().map(|f| f.unwrap().path()));
    }
    let mut checked = 0;
    for p in paths {
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if !(name.ends_with(".toml") || name.ends_with(".bmi")) || coned_without_lift.contains(&name.as_str()) {
            continue;
        }
        let Ok(blade) = load_blade(&p) else { continue };
        let motion = steady_rotation(&blade.rotor, blade.rotor.nominal_speed);
        let model = FfrModel::new(&blade, ModelOptions::default());
        let Some(q) = steady_deflection(&model, &motion, None) else { continue };
        let c = LinearisationCheck::new(&model, &motion.omega, &q);
        assert!(!c.exceeded(), "{name}: {}", c.describe());
        checked += 1;
    }
    assert!(checked >= 8, "{checked} cases checked");
}

#[test]
fn straight_blades_are_unchanged_by_the_deflected_reference() {
    // no cone, no sweep: the deflected reference is the stretched blade (axial only)
    let u =
        Uniform { length: 5.0, mass: 10.0, ei_flap: 3e4, ei_lag: 1.9e6, gj: 2.4e4, ea: 1e10, m_xixi: 0.1, m_etaeta: 2e-3, elements: 20 };
    let blade = uniform_blade(&u);
    let motion = steady_rotation(&blade.rotor, 40.0);
    let a = modes_at(&FfrModel::new(&blade, ModelOptions::default()), &motion, 6).unwrap();
    let model = steady_reference(&blade, ModelOptions::default(), &motion, &[]).unwrap();
    let b = modes_at(&model, &motion, 6).unwrap();
    // the frequencies move by the order of the axial strain at the root, N/EA, the stretch
    // that moves the mass outward (the one geometry change of a straight blade)
    let (force, _) = steady_root_loads(&model, &motion);
    let strain = force.norm() / u.ea;
    for (x, y) in a.iter().zip(&b) {
        assert!(rel(x.frequency_hz, y.frequency_hz) < 2.0 * strain, "{} vs {} Hz (strain {strain:e})", x.frequency_hz, y.frequency_hz);
    }
    let tip = model.reference.as_ref().unwrap().tip.0;
    assert!(tip.y.abs() < 1e-12 && tip.z.abs() < 1e-12 && tip.x > 0.0 && tip.x < strain * u.length, "tip {tip:?}");
}
