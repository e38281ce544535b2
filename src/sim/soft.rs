//! The modes the time step resolves, and the outputs' response to an input changed since the
//! step: through them alone (docs/theory.md §9).
//!
//! When a master sets an input at a communication point and reads the loads (direct
//! feedthrough), the consistent acceleration M⁻¹ (f − C v − K x) would let every mode answer at
//! once, the stiffest included. But over a communication step a mode with ω h ≫ 1 follows its
//! loads quasi-statically: it does not ring against a change of the input, it is carried. Left
//! in the instantaneous response, such modes drop out of the interface mass a master sees and
//! come back one step late through the state (the step's quasi-static answer to the input it
//! was given), which destabilises an explicit master on a light hub (issue 21: the delayed
//! inertia of the stiff modes against J_h + M_I). So the outputs answer a change of the inputs
//! since the end of the last step, Δr = r(u) − r(u_end) with r = f − C v − K x, through the
//! modes below ω_c = 1 / h_max only: a = M⁻¹ r(u_end) + Φ_s Φ_sᵀ Δr (Φ_s M-orthonormal); the
//! others stay in the static equilibrium of the step's end, rigidly carried, so their mass is
//! part of the interface mass M_RR − H Φ_s Φ_sᵀ H. At the step's own inputs nothing changes.

use super::options::DynamicsError;
use crate::linalg::eigen::{symmetric_eigen, undamped_basis};
use crate::linalg::{dot, Dense};
use crate::model::invariants::Invariants;
use crate::model::{FfrModel, HubMotion};

/// The soft modes Φ_s of a form (M-orthonormal columns of its coordinates).
#[derive(Clone, Debug)]
pub struct SoftModes {
    m: usize,
    /// Modes below the cutoff of the step's end, and the first `feedthrough` of them, below
    /// the feedthrough cutoff.
    count: usize,
    feedthrough: usize,
    phi: Vec<f64>,
    weights: Vec<f64>,
}

/// Which soft modes a projection uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Band {
    /// Those the outputs at the step's end answer consistently (below `end` of [`SoftModes::nodal`]).
    End,
    /// Those an input set since the step reaches (below `feedthrough`).
    Feedthrough,
}

impl SoftModes {
    /// The nodal model's modes below `end` (rad/s) at the `reference` motion, the first of
    /// them below `feedthrough` (≤ `end`).
    pub fn nodal(model: &FfrModel, reference: &HubMotion, feedthrough: f64, end: f64) -> Result<SoftModes, DynamicsError> {
        let cutoff = end;
        let n = model.n;
        let k = model.stiffness(reference);
        let mut ks = k.clone();
        ks.scale(0.5);
        ks.axpy_transposed(0.5, &k);
        let mut count = n.min(24);
        loop {
            let basis = undamped_basis(&ks, &model.inv.mass, count).map_err(|e| DynamicsError::Modal(e.to_string()))?;
            let below = basis.lam.iter().take_while(|l| **l < cutoff * cutoff).count();
            if below < count || count == n {
                let mut phi = Vec::with_capacity(n * below);
                for j in 0..below {
                    phi.extend((0..n).map(|i| basis.phi[(i, j)]));
                }
                let ft = basis.lam.iter().take_while(|l| **l < feedthrough * feedthrough).count().min(below);
                return Ok(SoftModes { m: n, count: below, feedthrough: ft, phi, weights: vec![0.0; below] });
            }
            count = (2 * count).min(n);
        }
    }

    /// The same of a reduced (dense) form's invariants.
    pub fn dense(inv: &Invariants<Dense>, reference: &HubMotion, feedthrough: f64, end: f64) -> Result<SoftModes, DynamicsError> {
        let cutoff = end;
        let k = inv.stiffness(reference);
        let m = inv.mass.n();
        let ks = faer::Mat::from_fn(m, m, |i, j| 0.5 * (k.get(i, j) + k.get(j, i)));
        let mm = faer::Mat::from_fn(m, m, |i, j| 0.5 * (inv.mass.get(i, j) + inv.mass.get(j, i)));
        let (lam, vecs) = symmetric_eigen(&ks, &mm).map_err(|e| DynamicsError::Modal(e.to_string()))?;
        let mut keep: Vec<usize> = (0..m).filter(|j| lam[*j] < cutoff * cutoff).collect();
        keep.sort_by(|a, b| lam[*a].total_cmp(&lam[*b]));
        let ft = keep.iter().filter(|j| lam[**j] < feedthrough * feedthrough).count();
        let mut phi = Vec::with_capacity(m * keep.len());
        for j in &keep {
            phi.extend((0..m).map(|i| vecs[(i, *j)]));
        }
        Ok(SoftModes { m, count: keep.len(), feedthrough: ft, phi, weights: vec![0.0; keep.len()] })
    }

    /// Number of soft modes of a band.
    pub fn count(&self, band: Band) -> usize {
        match band {
            Band::End => self.count,
            Band::Feedthrough => self.feedthrough,
        }
    }

    /// out += Φ_s Φ_sᵀ r over the modes of `band` (no allocation).
    pub fn add_projection(&mut self, band: Band, r: &[f64], out: &mut [f64]) {
        let m = self.m;
        let k = self.count(band);
        for (j, w) in self.weights[..k].iter_mut().enumerate() {
            *w = dot(&self.phi[j * m..(j + 1) * m], r);
        }
        for (j, w) in self.weights[..k].iter().enumerate() {
            out.iter_mut().zip(&self.phi[j * m..(j + 1) * m]).for_each(|(o, p)| *o += w * p);
        }
    }
}
