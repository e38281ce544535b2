//! Rotating uniform blades against published tables and closed forms
//! (../shared/reference/README.md §3 and §5).

mod common;
use common::*;
use ffr_blade::analysis::modal::{modes_at, ModeKind};
use ffr_blade::analysis::statics::steady_deflection;
use ffr_blade::model::*;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

fn omegas(model: &FfrModel, rotor: &Rotor, speed: f64, kind: ModeKind, count: usize) -> Vec<f64> {
    let modes = modes_at(model, &steady_rotation(rotor, speed), 40).unwrap();
    modes.iter().filter(|m| m.kind == kind).take(count).map(|m| m.frequency_hz * 2.0 * PI).collect()
}

/// Wright, Smith, Thresher & Wang (1982) as tabulated by Bir (AIAA 2009-1035) Table 3a:
/// λ, then the first three flap frequencies ω̄ (= rad/s for this deck).
const WRIGHT: [(f64, [f64; 3]); 13] = [
    (0.0, [3.516, 22.035, 61.697]),
    (1.0, [3.682, 22.181, 61.842]),
    (2.0, [4.137, 22.615, 62.273]),
    (3.0, [4.797, 23.320, 62.985]),
    (4.0, [5.585, 24.273, 63.967]),
    (5.0, [6.450, 25.446, 65.205]),
    (6.0, [7.360, 26.809, 66.684]),
    (7.0, [8.300, 28.334, 68.386]),
    (8.0, [9.257, 29.995, 70.293]),
    (9.0, [10.226, 31.771, 72.387]),
    (10.0, [11.202, 33.640, 74.649]),
    (11.0, [12.184, 35.589, 77.064]),
    (12.0, [13.170, 37.603, 79.615]),
];

#[test]
fn wright_table_all_speeds_three_flap_modes_within_half_a_percent() {
    let blade = ffr_blade::io::load_blade(&fixture("bmodes/03_rotating_uniform_blade/rotating_blade.bmi")).unwrap();
    let model = FfrModel::new(&blade, ModelOptions::default());
    for (lambda, expected) in WRIGHT {
        let flap = omegas(&model, &blade.rotor, lambda, ModeKind::Flap, 3);
        for (w, e) in flap.iter().zip(expected) {
            assert!(rel(*w, e) < 5e-3, "λ = {lambda}: flap {w} vs Wright {e}");
        }
    }
}

#[test]
fn wright_table_fails_without_geometric_stiffness() {
    // The same deck without the centrifugal preload stiffness stays at the non-rotating
    // values: the Wright test above can fail.
    let blade = ffr_blade::io::load_blade(&fixture("bmodes/03_rotating_uniform_blade/rotating_blade.bmi")).unwrap();
    let model = FfrModel::new(&blade, ModelOptions { projection: Projection::Complemented, geometric_stiffness: GeometricStiffness::None });
    let flap = omegas(&model, &blade.rotor, 6.0, ModeKind::Flap, 1);
    assert!(rel(flap[0], 7.360) > 0.3, "flap 1 without stiffening: {}", flap[0]);
}

#[test]
fn lag_equals_flap_minus_one_per_rev_squared() {
    // EI_lag = EI_flap, stiff axis: in-plane operator = flap operator − mΩ², so
    // ω_lag² = ω_flap² − Ω² for every mode.
    let u = Uniform { ei_lag: 1e8, ea: 1e13, ..Uniform::default() };
    let blade = uniform_blade(&u);
    let model = FfrModel::new(&blade, ModelOptions::default());
    for speed in [2.0, 6.0, 12.0] {
        let flap = omegas(&model, &blade.rotor, speed, ModeKind::Flap, 3);
        let lag = omegas(&model, &blade.rotor, speed, ModeKind::Lag, 3);
        for n in 0..3 {
            let expected = (flap[n] * flap[n] - speed * speed).sqrt();
            assert!(rel(lag[n], expected) < 5e-3, "Ω = {speed}, mode {}: lag {} vs sqrt(flap² − Ω²) {}", n + 1, lag[n], expected);
        }
    }
}

#[test]
fn spinning_pinned_cable_within_one_percent() {
    // Bir 2009 eq. 8: ω_k = Ω sqrt(k (2k − 1)).
    let blade = ffr_blade::io::load_blade(&fixture("bmodes/04_pinned_free_cable/cable.bmi")).unwrap();
    assert_eq!(blade.root, RootCondition::FREE_HINGES);
    let model = FfrModel::new(&blade, ModelOptions::default());
    for speed in [2.0, 10.0, 30.0] {
        let flap = omegas(&model, &blade.rotor, speed, ModeKind::Flap, 3);
        for (k, w) in flap.iter().enumerate() {
            let k = (k + 1) as f64;
            let expected = speed * (k * (2.0 * k - 1.0)).sqrt();
            assert!(rel(*w, expected) < 1e-2, "Ω = {speed}, k = {k}: {w} vs {expected}");
        }
    }
}

#[test]
fn steady_centrifugal_root_force_within_half_a_percent() {
    // F_x = Ω² [∫ m (e + x) dx + m_tip (e + L)], hub radius e.
    let u = Uniform { length: 6.0, mass: 8.0, ei_flap: 3e4, ei_lag: 4e5, gj: 1e4, ea: 2e8, m_xixi: 0.04, m_etaeta: 0.001, elements: 20 };
    let mut blade = uniform_blade(&u);
    blade.rotor.hub_radius = 0.7;
    let m_tip = 1.5;
    blade.point_masses.push(PointMass { s: u.length, mass: m_tip, offset: Vector3::zeros(), inertia: Matrix3::zeros() });
    let model = FfrModel::new(&blade, ModelOptions::default());
    let speed = 40.0;
    let motion = steady_rotation(&blade.rotor, speed);
    let q = steady_deflection(&model, &motion, None).unwrap();
    let z = vec![0.0; model.n];
    let f = oracle::root_force(&model, &motion, &q, &z, &z, Vector3::zeros());
    let e = blade.rotor.hub_radius;
    let l = u.length;
    let expected = speed * speed * (u.mass * (e * l + 0.5 * l * l) + m_tip * (e + l));
    assert!(rel(f.x, expected) < 5e-3, "root force {} vs {}", f.x, expected);
    assert!(f.y.abs() < 1e-6 * expected && f.z.abs() < 1e-6 * expected, "no side force: {f:?}");
}
