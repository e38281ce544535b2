//! A symmetric matrix in factored form U diag(c) Uᵀ (U n × r, column-major): modal damping
//! D = (MΦ) diag(2ζωᵢ) (MΦ)ᵀ is one. Applying it costs O(n r) and its projection on a basis
//! Ψ is (UᵀΨ)ᵀ diag(c) (UᵀΨ), so it never needs an n × n array.

use faer::Mat;

#[derive(Clone, Debug, PartialEq)]
pub struct LowRank {
    n: usize,
    /// Columns of U, one after the other.
    u: Vec<f64>,
    c: Vec<f64>,
}

impl LowRank {
    /// U diag(c) Uᵀ from U (n × r, `u[j·n + i]` is U_ij) and c (r).
    pub fn new(n: usize, u: Vec<f64>, c: Vec<f64>) -> LowRank {
        debug_assert_eq!(u.len(), n * c.len());
        LowRank { n, u, c }
    }
    /// Adds c eᵢ eᵢᵀ: one more column, the unit vector eᵢ, with coefficient c.
    pub fn push_unit(&mut self, i: usize, c: f64) {
        let start = self.u.len();
        self.u.resize(start + self.n, 0.0);
        self.u[start + i] = 1.0;
        self.c.push(c);
    }
    pub fn n(&self) -> usize {
        self.n
    }
    pub fn rank(&self) -> usize {
        self.c.len()
    }
    /// Uᵀ Ψ (r × m) for Ψ (n × m).
    fn ut(&self, psi: faer::MatRef<'_, f64>) -> Mat<f64> {
        Mat::from_fn(self.rank(), psi.ncols(), |j, k| (0..self.n).map(|i| self.u[j * self.n + i] * psi[(i, k)]).sum())
    }
    /// Ψᵀ (U diag(c) Uᵀ) Ψ (m × m).
    pub fn project(&self, psi: faer::MatRef<'_, f64>) -> Mat<f64> {
        let w = self.ut(psi);
        let cw = Mat::from_fn(w.nrows(), w.ncols(), |j, k| self.c[j] * w[(j, k)]);
        w.transpose() * &cw
    }
    /// (U diag(c) Uᵀ) Ψ (n × m).
    pub fn mul_mat(&self, psi: faer::MatRef<'_, f64>) -> Mat<f64> {
        let w = self.ut(psi);
        Mat::from_fn(self.n, psi.ncols(), |i, k| (0..self.rank()).map(|j| self.u[j * self.n + i] * self.c[j] * w[(j, k)]).sum())
    }
    /// The full n × n matrix (for the dense solver on small models).
    pub fn to_dense(&self) -> Mat<f64> {
        let eye = Mat::<f64>::identity(self.n, self.n);
        self.mul_mat(eye.as_ref())
    }
}
