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
    /// self = Σ aᵢ Bᵢ (all of the same shape), without allocating: one pass over the entries
    /// ([`combine_into`]), not one per term.
    fn set_combination(&mut self, terms: &[(f64, &Self)]) {
        combine_into(self.entries_mut(), terms.len(), |t| (terms[t].0, terms[t].1.entries()));
    }
    /// The stored entries (every matrix of a shape stores the same ones, in the same order).
    fn entries(&self) -> &[f64];
    fn entries_mut(&mut self) -> &mut [f64];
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

/// out = Σₜ aₜ Bₜ for `count` terms (aₜ, entries of Bₜ) = `term(t)`, each as long as `out`:
/// in runs of [`LANES`] entries summed over every term in registers and stored once, where
/// adding term by term reads and writes `out` once per term. Each entry sums its terms in
/// order, so the result is that of the term-by-term sum; zero coefficients are skipped. No
/// allocation (up to [`MAX_TERMS`] terms at a time on the stack).
pub fn combine_into<'a>(out: &mut [f64], count: usize, term: impl Fn(usize) -> (f64, &'a [f64])) {
    if count == 0 {
        out.iter_mut().for_each(|x| *x = 0.0);
        return;
    }
    let mut first = true;
    let mut t = 0;
    while t < count {
        // the next batch of nonzero terms
        let mut batch: [(f64, &[f64]); MAX_TERMS] = [(0.0, &[]); MAX_TERMS];
        let mut len = 0;
        while t < count && len < MAX_TERMS {
            let (a, src) = term(t);
            if a != 0.0 {
                debug_assert_eq!(src.len(), out.len());
                batch[len] = (a, src);
                len += 1;
            }
            t += 1;
        }
        combine_batch(out, &batch[..len], !first);
        first = false;
    }
}

/// Entries summed together in [`combine_into`].
pub const LANES: usize = 8;
/// Terms [`combine_into`] sums in one pass.
pub const MAX_TERMS: usize = 24;

fn combine_batch(out: &mut [f64], terms: &[(f64, &[f64])], accumulate: bool) {
    let n = out.len();
    let whole = n - n % LANES;
    for lo in (0..whole).step_by(LANES) {
        let mut acc = [0.0; LANES];
        if accumulate {
            acc.copy_from_slice(&out[lo..lo + LANES]);
        }
        for (a, src) in terms {
            let s: &[f64; LANES] = src[lo..lo + LANES].try_into().expect("a run of LANES entries");
            for k in 0..LANES {
                acc[k] += a * s[k];
            }
        }
        out[lo..lo + LANES].copy_from_slice(&acc);
    }
    for i in whole..n {
        let mut acc = if accumulate { out[i] } else { 0.0 };
        for (a, src) in terms {
            acc += a * src[i];
        }
        out[i] = acc;
    }
}

impl Matrix for Band {
    fn entries(&self) -> &[f64] {
        self.data()
    }
    fn entries_mut(&mut self) -> &mut [f64] {
        self.data_mut()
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
    fn entries(&self) -> &[f64] {
        self.data()
    }
    fn entries_mut(&mut self) -> &mut [f64] {
        self.data_mut()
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
