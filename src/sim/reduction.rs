//! The modal form: q = Φ η with the first N undamped modes at a reference speed plus one
//! static correction vector, and the invariants projected on them, Φᵀ A Φ (dense) and Φᵀ b.
//!
//! The static correction vector is the steady deflection K⁻¹ Q₀ at the reference motion,
//! M-orthogonalised against the modes: the truncated modes' share of the steady deflection,
//! which the coupling of bending and torsion through the steady moments (the full
//! geometric stiffness) makes large on swept blades. With it the reduced basis holds the
//! reference steady state exactly; it is not an eigenvector, so the reduced mass is not the
//! identity (the integrator factorises it).
//!
//! The basis comes from the one source of undamped modes (`linalg::eigen::undamped_basis`),
//! the same as the Campbell analysis uses; the projected invariants are evaluated for a hub
//! motion by the same weighted sums as the nodal ones (`model::invariants`).

use super::options::DynamicsError;
use crate::linalg::eigen::undamped_basis;
use crate::linalg::{dot, project_rows, Band, BandLu, Dense};
use crate::model::invariants::{DampingTerm, Invariants};
use crate::model::FfrModel;
use crate::model::HubMotion;

/// The reduced model: projected invariants and the basis Φ (n × N, column by column).
pub struct Reduction {
    pub inv: Invariants<Dense>,
    pub phi: Vec<f64>,
    /// Number of basis vectors (the modes and the static correction vector).
    pub modes: usize,
}

/// N × N projection Φᵀ A Φ of a band matrix.
/// The basis Φ (n × m, column by column) in the layouts the projections use: row by row for
/// the band products of all columns at once, and as a faer matrix for Φᵀ (A Φ).
struct Basis<'a> {
    n: usize,
    m: usize,
    rows: Vec<f64>,
    mat: faer::MatRef<'a, f64>,
}

impl<'a> Basis<'a> {
    fn new(phi: &'a [f64], n: usize, m: usize) -> Basis<'a> {
        let rows = (0..n * m).map(|k| phi[(k % m) * n + k / m]).collect();
        Basis { n, m, rows, mat: faer::MatRef::from_column_major_slice(phi, n, m) }
    }

    /// Φᵀ A Φ of a band matrix (m × m).
    fn project(&self, a: &Band) -> Dense {
        let (n, m) = (self.n, self.m);
        let mut ap = vec![0.0; n * m];
        a.mul_rows(&self.rows, &mut ap, m, false);
        let p = self.mat.transpose() * faer::MatRef::from_row_major_slice(&ap, n, m);
        let mut out = Dense::zeros(m);
        for i in 0..m {
            for j in 0..m {
                out.set(i, j, p[(i, j)]);
            }
        }
        out
    }
}

impl Reduction {
    /// The first `modes` undamped modes of the model linearised at `reference` and the
    /// invariants projected on them.
    pub fn new(model: &FfrModel, reference: &HubMotion, modes: usize) -> Result<Reduction, DynamicsError> {
        let n = model.n;
        if modes == 0 || modes > n {
            return Err(DynamicsError::Modes { got: modes, max: n });
        }
        let k = model.stiffness(reference);
        let mut ks = k.clone();
        ks.scale(0.5);
        ks.axpy_transposed(0.5, &k);
        let basis = undamped_basis(&ks, &model.inv.mass, modes).map_err(|e| DynamicsError::Modal(e.to_string()))?;
        let mut phi = vec![0.0; n * modes];
        for j in 0..modes {
            for i in 0..n {
                phi[j * n + i] = basis.phi[(i, j)];
            }
        }
        // the static correction vector, where K can be solved and the modes miss a part of
        // the steady deflection
        let mut x = model.steady_load(reference);
        let solved = match &basis.k_factor {
            Some(f) => {
                f.solve(&mut x);
                true
            }
            None => {
                let mut lu = BandLu::new(n, ks.kd());
                lu.factor(&ks).is_ok() && {
                    lu.solve(&mut x);
                    true
                }
            }
        };
        let mut mx = vec![0.0; n];
        let m_norm = |v: &[f64], mv: &mut [f64]| {
            model.inv.mass.mul_vec(v, mv);
            dot(v, mv).max(0.0).sqrt()
        };
        let full = m_norm(&x, &mut mx);
        if solved && full > 0.0 && x.iter().all(|v| v.is_finite()) {
            for _ in 0..2 {
                model.inv.mass.mul_vec(&x, &mut mx);
                for j in 0..modes {
                    let c = dot(&phi[j * n..(j + 1) * n], &mx);
                    x.iter_mut().zip(&phi[j * n..(j + 1) * n]).for_each(|(a, p)| *a -= c * p);
                }
            }
            let rest = m_norm(&x, &mut mx);
            if rest > 1e-6 * full {
                phi.extend(x.iter().map(|v| v / rest));
            }
        }
        let coords = phi.len() / n;
        let psi = faer::MatRef::from_column_major_slice(&phi, n, coords).to_owned();
        let projector = Basis::new(&phi, n, coords);
        let inv = model.inv.map(
            |a| projector.project(a),
            |v| project_rows(v, n, &phi, coords),
            |d| match d {
                DampingTerm::None => DampingTerm::None,
                DampingTerm::Unavailable(why) => DampingTerm::Unavailable(why.clone()),
                DampingTerm::Matrix(b) => DampingTerm::Matrix(projector.project(b)),
                DampingTerm::LowRank(l) => {
                    let p = l.project(psi.as_ref());
                    let mut out = Dense::zeros(coords);
                    for i in 0..coords {
                        for j in 0..coords {
                            out.set(i, j, p[(i, j)]);
                        }
                    }
                    DampingTerm::Matrix(out)
                }
            },
        );
        Ok(Reduction { inv, phi, modes: coords })
    }

    /// Φᵀ of every n-long column stored one after the other (the aero projection B).
    pub fn project_columns(&self, columns: &[f64], n: usize) -> Vec<f64> {
        project_rows(columns, n, &self.phi, self.modes)
    }

    /// q = Φ η.
    pub fn expand(&self, eta: &[f64], n: usize) -> Vec<f64> {
        let mut q = vec![0.0; n];
        self.expand_into(eta, &mut q);
        q
    }

    /// q = Φ η into `q` (of the nodal length; no allocation).
    pub fn expand_into(&self, eta: &[f64], q: &mut [f64]) {
        let n = q.len();
        q.iter_mut().for_each(|x| *x = 0.0);
        for (j, e) in eta.iter().enumerate() {
            q.iter_mut().zip(&self.phi[j * n..(j + 1) * n]).for_each(|(x, p)| *x += p * e);
        }
    }
}
