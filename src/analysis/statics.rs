//! Static (steady) deflection: K(motion) q = Q₀(motion) + Q_e, and whether it is small enough
//! for the analyses' linearisation about the undeformed blade.

use crate::linalg::band::BandLu;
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

/// Largest nodal rotation |θ| (rad) and displacement |u| (m) of a deflection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeflectionSize {
    pub rotation: f64,
    pub displacement: f64,
}

pub fn deflection_size(model: &FfrModel, q: &[f64]) -> DeflectionSize {
    let nodes = model.mesh.elements.len() + 1;
    (0..nodes).fold(DeflectionSize { rotation: 0.0, displacement: 0.0 }, |acc, k| {
        let (u, th) = model.node_motion(q, k);
        DeflectionSize { rotation: acc.rotation.max(th.norm()), displacement: acc.displacement.max(u.norm()) }
    })
}

/// Largest steady section rotation (rad) the linearisation about the undeformed blade is
/// trusted for; beyond it the geometric stiffness of the steady stress, taken in the
/// undeformed geometry, no longer describes the blade.
pub const SMALL_ROTATION: f64 = 0.1;
/// Largest steady displacement, as a fraction of the blade length.
pub const SMALL_DISPLACEMENT: f64 = 0.1;

/// A warning when the steady deflection under the hub motion's inertial and gravity loads
/// (and the generalised steady load `external`, e.g. the steady aero loads) is too large for the linearisation about the undeformed blade (e.g. precone without the
/// lift that balances it), None when it is small or cannot be solved.
pub fn linearisation_warning(model: &FfrModel, motion: &HubMotion, external: Option<&[f64]>) -> Option<String> {
    let q = steady_deflection(model, motion, external)?;
    let size = deflection_size(model, &q);
    let length = model.mesh.length;
    (size.rotation > SMALL_ROTATION || size.displacement > SMALL_DISPLACEMENT * length).then(|| {
        format!(
            "the steady deflection is not small (largest section rotation {:.1}°, displacement {:.3} m = {:.0} % of the blade length; trusted up to {:.1}° and {:.0} %): the modes are linearised about the undeformed blade and do not describe it here (precone or sweep without the balancing aero loads? give them with --aero-load)",
            size.rotation.to_degrees(),
            size.displacement,
            100.0 * size.displacement / length,
            SMALL_ROTATION.to_degrees(),
            100.0 * SMALL_DISPLACEMENT
        )
    })
}
