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

#[test]
fn print_checks() {
    use ffr_blade::model::linearisation::LinearisationCheck;
    let mut paths: Vec<_> = std::fs::read_dir("tests/fixtures").unwrap().map(|f| f.unwrap().path()).collect();
    for d in ["tests/fixtures/bmodes", "tests/fixtures/bmodes_precone", "tests/fixtures/bmodes_tip_mass", "tests/fixtures/bmodes_signs"] {
        paths.extend(std::fs::read_dir(d).unwrap().map(|f| f.unwrap().path()));
    }
    paths.push("src/io/default_blade.toml".into());
    for p in paths {
        if p.extension().map(|e| e == "toml" || e == "bmi").unwrap_or(false) {
            let Ok(blade) = load_blade(&p) else { continue };
            let motion = steady_rotation(&blade.rotor, blade.rotor.nominal_speed);
            let model = FfrModel::new(&blade, ModelOptions::default());
            let Some(q) = steady_deflection(&model, &motion, None) else { continue };
            let c = LinearisationCheck::new(&model, &motion.omega, &q);
            eprintln!("{}: {} {}", p.display(), c.exceeded(), c.describe());
        }
    }
}

#[test]
fn print_default_gust() {
    use ffr_blade::model::linearisation::LinearisationCheck;
    let blade = load_blade(Path::new("src/io/default_blade.toml")).unwrap();
    let motion = steady_rotation(&blade.rotor, 44.4);
    let model = steady_reference(&blade, ModelOptions::default(), &motion, &[]).unwrap();
    let ns = blade.aero.stations.len();
    for f in [30.0, 100.0, 300.0] {
        let mut l = vec![0.0; 6 * ns];
        for j in 0..ns {
            l[6 * j + 2] = f;
        }
        let q = steady_deflection(&model, &motion, Some(&model.aero.project(&l))).unwrap();
        let c = LinearisationCheck::new(&model, &motion.omega, &q);
        eprintln!("{f} N/m: {}", c.describe());
    }
    eprintln!("precone {}", blade.rotor.precone.to_degrees());
}
