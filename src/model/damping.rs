//! The damping matrix of the flexible DOFs from the blade's damping model.
//!
//! - Stiffness-proportional: D = β K_s (banded like K_s).
//! - Modal: D = M Φ diag(2ζωᵢ) Φᵀ M from the non-rotating modes (K_s, M), so that every
//!   non-rotating mode gets the damping ratio ζ. D is full, so it is kept factored as
//!   U diag(c) Uᵀ with U = MΦ ([`LowRank`]).
//!
//! A zero coefficient is no damping: the modal analysis then takes the conservative path
//! (and its smaller basis).

use super::blade::Damping as DampingModel;
use super::invariants::Damping;
use crate::linalg::eigen::symmetric_eigen;
use crate::linalg::{Band, LowRank};

/// The damping of the model with structural stiffness `k_s` and mass `mass`.
pub fn damping(model: &DampingModel, k_s: &Band, mass: &Band) -> Damping<Band> {
    match *model {
        DampingModel::None | DampingModel::StiffnessProportional { beta: 0.0 } | DampingModel::Modal { ratio: 0.0 } => Damping::None,
        DampingModel::StiffnessProportional { beta } => {
            let mut d = k_s.clone();
            d.scale(beta);
            Damping::Matrix(d)
        }
        DampingModel::Modal { ratio } => Damping::LowRank(modal_damping(k_s, mass, ratio)),
    }
}

/// D = (MΦ) diag(2ζωᵢ) (MΦ)ᵀ from the modes of (K_s, M); no damping if they cannot be found.
fn modal_damping(k_s: &Band, mass: &Band, ratio: f64) -> LowRank {
    let n = k_s.n();
    let m = mass.to_dense();
    match symmetric_eigen(&k_s.to_dense(), &m) {
        Ok((lam, phi)) => {
            let mphi = &m * &phi;
            let u: Vec<f64> = (0..n * n).map(|k| mphi[(k % n, k / n)]).collect();
            let c: Vec<f64> = lam.iter().map(|l| 2.0 * ratio * l.max(0.0).sqrt()).collect();
            LowRank::new(n, u, c)
        }
        Err(_) => LowRank::new(n, Vec::new(), Vec::new()),
    }
}
