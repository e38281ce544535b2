//! The reduced modal basis used for the gyroscopic and damped eigenproblem against the full
//! state-space solution (an independent computation of the same linear model).

use ffr_blade::model::modal::{default_basis, modes_with_basis};
use ffr_blade::model::*;

#[test]
fn reduced_basis_matches_full_state_space() {
    let mut blade = ffr_blade::io::default_blade();
    blade.discretisation = Discretisation::Uniform(12);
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
