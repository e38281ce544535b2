//! Static (steady) deflection: K(motion) q = Q₀(motion) + Q_e.

use crate::model::{FfrModel, HubMotion};
use faer::linalg::solvers::Solve;
use faer::Mat;

/// Solves the linearised steady equations for the deflection q (free DOFs).
/// Returns None when the stiffness is singular (e.g. a hinged blade at rest).
pub fn steady_deflection(model: &FfrModel, motion: &HubMotion, external: Option<&[f64]>) -> Option<Vec<f64>> {
    let n = model.n;
    let k = model.stiffness(motion).to_dense();
    let mut rhs = model.steady_load(motion);
    if let Some(e) = external {
        rhs.iter_mut().zip(e).for_each(|(a, b)| *a += b);
    }
    let lu = k.partial_piv_lu();
    let mut b = Mat::from_fn(n, 1, |i, _| rhs[i]);
    lu.solve_in_place(b.as_mut());
    let q: Vec<f64> = (0..n).map(|i| b[(i, 0)]).collect();
    q.iter().all(|x| x.is_finite()).then_some(q)
}
