//! Static (steady) deflection about the model's reference: K(motion) q = Q₀(motion) + Q_e,
//! and whether it is small enough for the linearisation about that reference.

use crate::linalg::band::BandLu;
use crate::model::linearisation::LinearisationCheck;
use crate::model::{FfrModel, HubMotion};

/// Solves the linearised steady equations for the deflection q (free DOFs), band LU of K.
/// Returns None when the stiffness is singular (e.g. a hinged blade at rest).
pub fn steady_deflection(model: &FfrModel, motion: &HubMotion, external: Option<&[f64]>) -> Option<Vec<f64>> {
    let k = model.stiffness(motion);
    let mut q = model.steady_load(motion);
    if let Some(e) = external {
        q.iter_mut().zip(e).for_each(|(a, b)| *a += b);
    }
    let mut lu = BandLu::new(model.n, k.kd());
    lu.factor(&k).ok()?;
    lu.solve(&mut q);
    q.iter().all(|x| x.is_finite()).then_some(q)
}

/// The linearisation check ([`LinearisationCheck`]) of the steady deflection about the
/// model's reference under the hub motion's inertial and gravity loads and the generalised
/// steady load `external` (e.g. the steady aero loads); None when it cannot be solved.
/// About a deflected reference at its own motion and loads the deflection is zero.
pub fn linearisation_check(model: &FfrModel, motion: &HubMotion, external: Option<&[f64]>) -> Option<LinearisationCheck> {
    let q = steady_deflection(model, motion, external)?;
    Some(LinearisationCheck::new(model, &motion.omega, &q))
}
