//! The damping matrix of the flexible DOFs from the blade's damping model.
//!
//! - Stiffness-proportional: D = β K_s (banded like K_s).
//! - Modal: D = M Φ diag(2ζωᵢ) Φᵀ M from the non-rotating modes (K_s, M), so that each of
//!   them gets the damping ratio ζ. D is full, so it is kept factored as U diag(c) Uᵀ with
//!   U = MΦ ([`LowRank`], n × r). Φ are the lowest r = min(n/3, [`MODAL_DAMPING_MODES`])
//!   modes, the ones a mesh resolves, from the checked solver
//!   (`linalg::eigen::undamped_basis`); the upper part of the FE spectrum carries no
//!   structural damping (the integrator's numerical damping, ρ∞ < 1, acts there), and no
//!   n × n array is needed. Where the modes cannot be vouched for, the damping is
//!   [`DampingTerm::Unavailable`] and every analysis and simulation refuses with the reason.
//!
//! A zero coefficient is no damping: the modal analysis then takes the conservative path
//! (and its smaller basis).

use super::blade::Damping as DampingModel;
use super::dofs::KD;
use super::invariants::DampingTerm;
use crate::linalg::eigen::undamped_basis;
use crate::linalg::{Band, LowRank};

/// Most modes that carry the modal damping.
pub const MODAL_DAMPING_MODES: usize = 100;

/// The damping of the model with structural stiffness `k_s` and mass `mass`.
pub fn damping(model: &DampingModel, k_s: &Band, mass: &Band) -> DampingTerm<Band> {
    match *model {
        DampingModel::None | DampingModel::StiffnessProportional { beta: 0.0 } | DampingModel::Modal { ratio: 0.0 } => DampingTerm::None,
        DampingModel::StiffnessProportional { beta } => {
            let mut d = k_s.clone();
            d.scale(beta);
            DampingTerm::Matrix(d)
        }
        DampingModel::Modal { ratio } => match modal_damping(k_s, mass, ratio) {
            Ok(d) => DampingTerm::LowRank(d),
            Err(e) => DampingTerm::Unavailable(format!("modal damping: the non-rotating modes could not be found: {e}")),
        },
    }
}

/// Adds c at (i, i) of the damping of `n` free DOFs (a discrete damper on one DOF, e.g. a
/// hinge's): no damping becomes the band matrix c eᵢ eᵢᵀ; a matrix takes it on its diagonal;
/// the modal damping's U diag(c) Uᵀ takes eᵢ as one more column; an unavailable damping
/// stays unavailable.
pub fn add_diagonal(d: &mut DampingTerm<Band>, n: usize, i: usize, c: f64) {
    match d {
        DampingTerm::None => {
            let mut b = Band::zeros(n, KD);
            b.add(i, i, c);
            *d = DampingTerm::Matrix(b);
        }
        DampingTerm::Matrix(b) => b.add(i, i, c),
        DampingTerm::LowRank(l) => l.push_unit(i, c),
        DampingTerm::Unavailable(_) => {}
    }
}

/// D = (MΦ) diag(2ζωᵢ) (MΦ)ᵀ from the modes of (K_s, M).
fn modal_damping(k_s: &Band, mass: &Band, ratio: f64) -> Result<LowRank, String> {
    let n = k_s.n();
    let count = (n / 3).clamp(1, MODAL_DAMPING_MODES);
    let basis = undamped_basis(k_s, mass, count).map_err(|e| e.to_string())?;
    let r = basis.lam.len();
    let mut u = vec![0.0; n * r];
    let mut col = vec![0.0; n];
    for j in 0..r {
        for (i, x) in col.iter_mut().enumerate() {
            *x = basis.phi[(i, j)];
        }
        mass.mul_vec(&col, &mut u[j * n..(j + 1) * n]);
    }
    let c: Vec<f64> = basis.lam.iter().map(|l| 2.0 * ratio * l.max(0.0).sqrt()).collect();
    Ok(LowRank::new(n, u, c))
}
