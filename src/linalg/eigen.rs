//! Dense symmetric eigen-solutions: the generalised problem K φ = λ M φ with M positive
//! definite, by a Cholesky factor of M and the symmetric eigen-solver of faer.

use faer::linalg::triangular_solve::{solve_lower_triangular_in_place, solve_upper_triangular_in_place};
use super::band::{Band, BandLu};
use faer::{Mat, Par, Side};

#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum EigenError {
    #[error("the mass matrix is not positive definite: check mass and polar mass moments")]
    MassNotPositive,
    #[error("the eigen-solver did not converge")]
    NoConvergence,
    #[error("the model has no free degrees of freedom")]
    Empty,
}

/// Generalised symmetric eigenproblem K φ = λ M φ (M positive definite): eigenvalues
/// ascending and M-orthonormal eigenvectors as columns.
pub fn symmetric_eigen(k: &Mat<f64>, m: &Mat<f64>) -> Result<(Vec<f64>, Mat<f64>), EigenError> {
    let n = k.nrows();
    if n == 0 {
        return Err(EigenError::Empty);
    }
    let llt = m.llt(Side::Lower).map_err(|_| EigenError::MassNotPositive)?;
    let l = llt.L();
    // C = L⁻¹ K L⁻ᵀ
    let mut c = k.clone();
    solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
    let mut ct = c.transpose().to_owned();
    solve_lower_triangular_in_place(l, ct.as_mut(), Par::Seq);
    let cs = Mat::from_fn(n, n, |i, j| 0.5 * (ct[(i, j)] + ct[(j, i)]));
    let eig = cs.self_adjoint_eigen(Side::Lower).map_err(|_| EigenError::NoConvergence)?;
    let lam: Vec<f64> = (0..n).map(|i| eig.S()[i]).collect();
    let mut phi = eig.U().to_owned();
    solve_upper_triangular_in_place(l.transpose(), phi.as_mut(), Par::Seq);
    Ok((lam, phi))
}


/// The lowest undamped modes of a band pencil (K, M): the one source of the modal basis for
/// the analyses and for the modal form of the integrator.
pub struct UndampedBasis {
    /// Eigenvalues λ ascending: the `count` wanted on the Lanczos path, all n on the dense
    /// path (whose callers use the rest for the static correction of truncated modes).
    pub lam: Vec<f64>,
    /// M-orthonormal eigenvectors as columns, one per eigenvalue.
    pub phi: Mat<f64>,
    /// The band factor of K when Lanczos found the modes (K positive definite): what the
    /// static correction of the truncated modes solves with.
    pub k_factor: Option<BandLu>,
}

/// The `count` lowest modes of K φ = λ M φ for symmetric band K and M: band shift-invert
/// Lanczos where it can vouch for its answer ([`super::lanczos`]), else the dense solver
/// (then every mode is returned).
pub fn undamped_basis(k: &Band, m: &Band, count: usize) -> Result<UndampedBasis, EigenError> {
    let n = k.n();
    if n == 0 {
        return Err(EigenError::Empty);
    }
    if 3 * count <= n {
        if let Some(low) = super::lanczos::lowest_modes(k, m, count) {
            return Ok(UndampedBasis { lam: low.lam, phi: low.phi, k_factor: Some(low.k_factor) });
        }
    }
    let (lam, phi) = symmetric_eigen(&k.to_dense(), &m.to_dense())?;
    Ok(UndampedBasis { lam, phi, k_factor: None })
}
