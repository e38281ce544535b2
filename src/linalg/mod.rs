//! Linear algebra, free of physics: band and small dense matrices with their
//! factorisations, a symmetric low-rank term, the lowest modes of band pencils by Lanczos,
//! the dense symmetric eigen-solver, and small helpers.
//!
//! [`Matrix`] and [`Factor`] are what the rest of the crate needs of a storage type: a
//! linear combination into preallocated storage, a product with a vector, and a
//! factorisation that solves in place. The band form carries the nodal model, the dense form
//! its modal reduction; code written against the traits (the evaluation of the invariants in
//! `model::invariants`, the integrator in `sim::integrator`) serves both.

pub mod band;
pub mod dense;
pub mod eigen;
pub mod inertia;
pub mod lanczos;
pub mod low_rank;
pub mod small;

pub use band::{Band, BandLu, SingularPivot};
pub use dense::{Dense, DenseLu};
pub use low_rank::LowRank;
pub use small::{add_columns, dot, project_rows, tilde};

/// A square matrix storage the invariants and the integrator work with.
pub trait Matrix: Clone {
    /// self = Σ aᵢ Bᵢ (all of the same shape), without allocating.
    fn set_combination(&mut self, terms: &[(f64, &Self)]);
    /// y = self · x.
    fn mul_vec(&self, x: &[f64], y: &mut [f64]);
    /// A zero matrix of the same shape.
    fn zeros_like(&self) -> Self;
    /// self += a · other (same shape).
    fn axpy(&mut self, a: f64, other: &Self);
}

/// A factorisation of a [`Matrix`] into preallocated storage.
pub trait Factor<M>: Clone {
    /// Storage for factorising matrices shaped like `a`.
    fn for_matrix(a: &M) -> Self;
    fn factor_from(&mut self, a: &M) -> Result<(), SingularPivot>;
    fn solve_in_place(&self, x: &mut [f64]);
}

impl Matrix for Band {
    fn set_combination(&mut self, t: &[(f64, &Self)]) {
        Band::set_combination(self, t)
    }
    fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        Band::mul_vec(self, x, y)
    }
    fn zeros_like(&self) -> Self {
        Band::zeros(self.n(), self.kd())
    }
    fn axpy(&mut self, a: f64, other: &Self) {
        Band::axpy(self, a, other)
    }
}

impl Factor<Band> for BandLu {
    fn for_matrix(a: &Band) -> Self {
        BandLu::new(a.n(), a.kd())
    }
    fn factor_from(&mut self, a: &Band) -> Result<(), SingularPivot> {
        self.factor(a)
    }
    fn solve_in_place(&self, x: &mut [f64]) {
        self.solve(x)
    }
}

impl Matrix for Dense {
    fn set_combination(&mut self, t: &[(f64, &Self)]) {
        Dense::set_combination(self, t)
    }
    fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        Dense::mul_vec(self, x, y)
    }
    fn zeros_like(&self) -> Self {
        Dense::zeros(self.n())
    }
    fn axpy(&mut self, a: f64, other: &Self) {
        Dense::axpy(self, a, other)
    }
}

impl Factor<Dense> for DenseLu {
    fn for_matrix(a: &Dense) -> Self {
        DenseLu::new(a.n())
    }
    fn factor_from(&mut self, a: &Dense) -> Result<(), SingularPivot> {
        self.factor(a)
    }
    fn solve_in_place(&self, x: &mut [f64]) {
        self.solve(x)
    }
}
