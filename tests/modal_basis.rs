//! The reduced modal basis used for the gyroscopic and damped eigenproblem against the full
//! state-space solution (an independent computation of the same linear model).

use ffr_blade::model::modal::{default_basis, modes_with_basis};
use ffr_blade::model::*;

#[test]
fn reduced_basis_matches_full_state_space() {
    // damped (general eigensolver) and undamped (Hermitian path for the conservative
    // gyroscopic problem)
    for damped in [true, false] {
        check(damped);
    }
}

fn check(damped: bool) {
    let mut blade = ffr_blade::io::default_blade();
    blade.discretisation = Discretisation::Uniform(12);
    if !damped {
        blade.damping = Damping::None;
    }
    for proj in [Projection::Complemented, Projection::Translational] {
        let model = FfrModel::new(&blade, ModelOptions { projection: proj, geometric_stiffness: true });
        for speed in [0.0, 0.6 * blade.rotor.nominal_speed, 1.2 * blade.rotor.nominal_speed] {
            let motion = steady_rotation(&blade.rotor, speed);
            let count = 10;
            let full = modes_with_basis(&model, &motion, count, model.n).unwrap();
            let red = modes_with_basis(&model, &motion, count, default_basis(model.n, count)).unwrap();
            for (a, b) in full.iter().zip(&red) {
                assert!((a.frequency_hz - b.frequency_hz).abs() < 1e-5 * a.frequency_hz, "Ω = {speed}: full {} vs reduced {}", a.frequency_hz, b.frequency_hz);
                assert!((a.damping_ratio - b.damping_ratio).abs() < 1e-3 * a.damping_ratio.abs().max(1e-3), "Ω = {speed}: damping full {} vs reduced {}", a.damping_ratio, b.damping_ratio);
            }
        }
    }
}

#[test]
fn hermitian_path_for_the_conservative_problem_matches_the_general_eigensolver() {
    // a vanishing damping sends the same problem through the general (nonsymmetric) solver
    let mut a = ffr_blade::io::default_blade();
    a.discretisation = Discretisation::Uniform(12);
    a.damping = Damping::None;
    let mut b = a.clone();
    b.damping = Damping::StiffnessProportional { beta: 1e-15 };
    for speed in [10.0, 44.4, 60.0] {
        let fa = ffr_blade::model::modal::modes_at(&FfrModel::new(&a, ModelOptions::default()), &steady_rotation(&a.rotor, speed), 12).unwrap();
        let fb = ffr_blade::model::modal::modes_at(&FfrModel::new(&b, ModelOptions::default()), &steady_rotation(&b.rotor, speed), 12).unwrap();
        for (x, y) in fa.iter().zip(&fb) {
            assert!((x.frequency_hz - y.frequency_hz).abs() < 1e-9 * x.frequency_hz, "Ω = {speed}: {} vs {}", x.frequency_hz, y.frequency_hz);
            assert_eq!(x.kind, y.kind);
        }
    }
}
