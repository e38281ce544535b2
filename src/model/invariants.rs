//! The invariants of the flexible equations and their one evaluation for a hub motion.
//!
//! With the frame's motion prescribed, the flexible DOFs obey (docs/theory.md §5–6)
//!
//!   M_ff q̈ + (G(ω) + D) q̇ + K(ω, ω̇, a₀, g) q = Q₀ + Q_e,
//!
//!   K  = K_s + Σₖ cₖ K_geo,k + Σᵢⱼ Ãᵢⱼ Pᵢⱼ,   G = 2 Σᵢⱼ ω̃ᵢⱼ Pᵢⱼ,   Q₀ = Σₖ cₖ Q_k,
//!
//! Pᵢⱼ = ∫ρ Sᵢᵀ Sⱼ dV (rows i, j of the complemented S), cₖ the coefficients of the body-force
//! field in its basis ([`super::hub::Field`]). Everything a new motion changes is a weighted
//! sum of stored matrices: [`Invariants`] holds them in any [`Matrix`] storage (band for the
//! nodal model, dense for its modal reduction), and these functions are the only place where
//! K, G + D and Q₀ are formed — for the analyses and for the time integration alike.

use super::hub::{Field, HubMotion, N_FIELD_BASIS};
use crate::linalg::{tilde, LowRank, Matrix};
use nalgebra::Vector3;

/// The damping term of the flexible DOFs in an evaluation (the blade file's damping model is
/// `blade::Damping`).
#[derive(Clone, Debug, PartialEq)]
pub enum DampingTerm<M> {
    None,
    /// A matrix in the invariants' own storage (stiffness-proportional β K_s, or a modal
    /// damping projected on a reduced basis).
    Matrix(M),
    /// Modal damping of the nodal model, U diag(c) Uᵀ: full, not banded, so it is kept
    /// factored and applied by the analyses through its own products.
    LowRank(LowRank),
    /// The damping model asked for could not be formed (the reason): every analysis and
    /// simulation of the model refuses rather than run undamped.
    Unavailable(String),
}

impl<M> DampingTerm<M> {
    pub fn is_none(&self) -> bool {
        matches!(self, DampingTerm::None)
    }
}

/// The invariants of the flexible equations in one storage.
#[derive(Clone, Debug)]
pub struct Invariants<M> {
    /// M_ff = ∫ρ SᵀS dV (complemented S).
    pub mass: M,
    /// Structural stiffness K_s.
    pub k_s: M,
    /// Pᵢⱼ (index 3i + j) with the chosen projection.
    pub p: Vec<M>,
    /// K_σ,k + K_θ,k, geometric stiffness of basis field k; or, where `k_geo_of` names a
    /// field, the one matrix of that field.
    pub k_geo: Vec<M>,
    /// None: `k_geo` holds the basis fields' matrices (the model serves any motion). Some(f):
    /// `k_geo` holds f's alone and the model serves only motions whose field is f (a model
    /// built for one operating point, [`crate::model::ffr::GeometricFields::Motion`]).
    pub k_geo_of: Option<Field>,
    /// Q_k, steady load of basis field k.
    pub q_field: Vec<Vec<f64>>,
    pub damping: DampingTerm<M>,
    /// Geometric stiffness of the steady stress of each packed station load value
    /// [f₁; m₁; …; f_N; m_N] (`AeroModel::load_stiffness`); empty where the loads' steady
    /// stress is not modelled.
    pub k_load: Vec<M>,
    /// The prestress of a deflected reference: the internal force that holds the blade in its
    /// reference shape, taken off every steady load so that the reference motion and loads
    /// leave it there (q = 0). Empty for the undeformed blade.
    pub prestress: Vec<f64>,
}

/// K and G as short sums for the time step, where the motion changes at every internal step:
/// K = K_s + Σₗ lₗ K_load,l + Σₖ cₖ Kₖ with Kₖ = K_geo,k (+ Pᵢⱼ for the 9 entries of Ã, which
/// multiply both), 12 terms instead of 21; G = Σᵢ ωᵢ Gᵢ with Gᵢ = 2 (Pⱼₖ − Pₖⱼ) of the three
/// independent entries of the antisymmetric ω̃, 3 terms instead of 9. The same K and G as
/// [`Invariants::stiffness_into`] and [`Invariants::coupling_into`], summed in another order.
#[derive(Clone, Debug)]
pub struct MotionPieces<M> {
    /// Kₖ per basis field k ([`super::hub::Field::basis`]).
    pub field: Vec<M>,
    /// Gᵢ per component of ω.
    pub gyroscopic: Vec<M>,
}

impl<M: Matrix> Invariants<M> {
    /// K = K_s + Σ cₖ K_geo,k + Σ Ãᵢⱼ Pᵢⱼ for the motion, into `k` (no allocation).
    /// Panics for invariants built for another motion's field (`k_geo_of`).
    pub fn stiffness_into(&self, motion: &HubMotion, k: &mut M) {
        let field = motion.field();
        let mut c = field.coefficients();
        if let Some(own) = &self.k_geo_of {
            assert!(*own == field, "invariants built for one motion's field evaluated at another");
            c = [0.0; N_FIELD_BASIS];
            c[0] = 1.0;
        }
        let mut terms: [(f64, &M); 1 + N_FIELD_BASIS + 9] = [(0.0, &self.k_s); 1 + N_FIELD_BASIS + 9];
        terms[0] = (1.0, &self.k_s);
        for (t, (ck, kg)) in terms[1..=N_FIELD_BASIS].iter_mut().zip(c.iter().zip(&self.k_geo)) {
            *t = (*ck, kg);
        }
        for i in 0..3 {
            for j in 0..3 {
                terms[1 + N_FIELD_BASIS + 3 * i + j] = (field.a[(i, j)], &self.p[3 * i + j]);
            }
        }
        k.set_combination(&terms);
    }

    /// K with the station loads: `k_motion` ([`Self::stiffness_into`] of the motion) plus
    /// Σᵢ lᵢ K_load,i over the packed load values `loads`, into `k` (no allocation).
    pub fn add_load_stiffness(&self, k_motion: &M, loads: impl Iterator<Item = f64>, k: &mut M) {
        k.set_combination(&[(1.0, k_motion)]);
        for (l, kl) in loads.zip(&self.k_load) {
            if l != 0.0 {
                k.axpy(l, kl);
            }
        }
    }

    /// The pieces K and G are formed of in the time step ([`MotionPieces`]).
    pub fn motion_pieces(&self) -> MotionPieces<M> {
        assert!(self.k_geo_of.is_none(), "the time step needs the basis fields' geometric stiffness");
        let field = (0..N_FIELD_BASIS)
            .map(|k| {
                let mut q = self.k_geo[k].clone();
                if k >= 3 {
                    q.axpy(1.0, &self.p[k - 3]);
                }
                q
            })
            .collect();
        // G = 2 Σ ω̃ᵢⱼ Pᵢⱼ with ω̃₂₁ = −ω̃₁₂ = ω₀, ω̃₀₂ = −ω̃₂₀ = ω₁, ω̃₁₀ = −ω̃₀₁ = ω₂
        let gyroscopic = [(2, 1), (0, 2), (1, 0)]
            .iter()
            .map(|&(i, j)| {
                let mut g = self.k_s.zeros_like();
                g.set_combination(&[(2.0, &self.p[3 * i + j]), (-2.0, &self.p[3 * j + i])]);
                g
            })
            .collect();
        MotionPieces { field, gyroscopic }
    }

    /// Whether the stiffness depends on the station loads.
    pub fn load_dependent(&self) -> bool {
        !self.k_load.is_empty()
    }

    /// G(ω) = 2 Σ ω̃ᵢⱼ Pᵢⱼ, plus D where `with_damping` and the damping is a matrix of this
    /// storage (a [`DampingTerm::LowRank`] term is the caller's to add), into `c`.
    pub fn coupling_into(&self, omega: &Vector3<f64>, with_damping: bool, c: &mut M) {
        let w = tilde(omega);
        let mut terms: [(f64, &M); 10] = [(0.0, &self.k_s); 10];
        for i in 0..3 {
            for j in 0..3 {
                terms[3 * i + j] = (2.0 * w[(i, j)], &self.p[3 * i + j]);
            }
        }
        if let (true, DampingTerm::Matrix(d)) = (with_damping, &self.damping) {
            terms[9] = (1.0, d);
        }
        c.set_combination(&terms);
    }

    /// Q₀ = Σ cₖ Q_k − Q_pre, the steady load of the motion's body-force field less the
    /// prestress of a deflected reference, into `q`.
    pub fn steady_load_into(&self, motion: &HubMotion, q: &mut [f64]) {
        self.field_load_into(motion, q);
        q.iter_mut().zip(&self.prestress).for_each(|(x, p)| *x -= p);
    }

    /// Σ cₖ Q_k alone, the body forces of the motion on the reference shape, into `q`.
    pub fn field_load_into(&self, motion: &HubMotion, q: &mut [f64]) {
        let c = motion.field().coefficients();
        q.iter_mut().for_each(|x| *x = 0.0);
        for (ck, qk) in c.iter().zip(&self.q_field) {
            if *ck != 0.0 {
                q.iter_mut().zip(qk).for_each(|(x, y)| *x += ck * y);
            }
        }
    }

    /// K of the motion in new storage.
    pub fn stiffness(&self, motion: &HubMotion) -> M {
        let mut k = self.k_s.zeros_like();
        self.stiffness_into(motion, &mut k);
        k
    }

    /// G(ω) in new storage (no damping).
    pub fn gyroscopic(&self, omega: &Vector3<f64>) -> M {
        let mut g = self.k_s.zeros_like();
        self.coupling_into(omega, false, &mut g);
        g
    }

    /// Q₀ of the motion in a new vector.
    pub fn steady_load(&self, motion: &HubMotion) -> Vec<f64> {
        let mut q = vec![0.0; self.q_field.first().map(|v| v.len()).unwrap_or(0)];
        self.steady_load_into(motion, &mut q);
        q
    }

    /// The same invariants in another storage: every matrix through `matrix`, every load
    /// vector through `vector`, the damping through `damping` (e.g. Φᵀ · Φ for a modal basis).
    pub fn map<N>(
        &self,
        matrix: impl Fn(&M) -> N,
        vector: impl Fn(&[f64]) -> Vec<f64>,
        damping: impl Fn(&DampingTerm<M>) -> DampingTerm<N>,
    ) -> Invariants<N> {
        Invariants {
            mass: matrix(&self.mass),
            k_s: matrix(&self.k_s),
            p: self.p.iter().map(&matrix).collect(),
            k_geo: self.k_geo.iter().map(&matrix).collect(),
            k_geo_of: self.k_geo_of,
            q_field: self.q_field.iter().map(|v| vector(v)).collect(),
            damping: damping(&self.damping),
            k_load: self.k_load.iter().map(&matrix).collect(),
            prestress: if self.prestress.is_empty() { Vec::new() } else { vector(&self.prestress) },
        }
    }
}
