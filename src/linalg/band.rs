//! A square band matrix: entries (i, j) with |i − j| ≤ kd, stored row by row.
//!
//! Neighbouring beam nodes couple only with each other, so every FFR invariant of the blade
//! is banded with kd = 11 (two nodes of six DOFs). Linear combinations of invariants, the
//! operation evaluated for every new hub motion, cost O(n·kd).

use super::small::dot;
use faer::Mat;

#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    n: usize,
    kd: usize,
    data: Vec<f64>,
}

impl Band {
    pub fn zeros(n: usize, kd: usize) -> Band {
        Band { n, kd, data: vec![0.0; n * (2 * kd + 1)] }
    }
    /// The diagonal matrix of `values` with half bandwidth kd.
    pub fn from_diagonal(values: &[f64], kd: usize) -> Band {
        let mut b = Band::zeros(values.len(), kd);
        for (i, v) in values.iter().enumerate() {
            b.add(i, i, *v);
        }
        b
    }
    /// The stored entries, row by row (for a band, the 2 kd + 1 diagonals of each row).
    pub fn data(&self) -> &[f64] {
        &self.data
    }
    pub fn data_mut(&mut self) -> &mut [f64] {
        &mut self.data
    }
    pub fn n(&self) -> usize {
        self.n
    }
    pub fn kd(&self) -> usize {
        self.kd
    }
    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        debug_assert!(i.abs_diff(j) <= self.kd, "({i}, {j}) outside the band {}", self.kd);
        i * (2 * self.kd + 1) + (j + self.kd - i)
    }
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        if i.abs_diff(j) > self.kd {
            0.0
        } else {
            self.data[self.idx(i, j)]
        }
    }
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let k = self.idx(i, j);
        self.data[k] += v;
    }
    /// self += a · other (same shape).
    pub fn axpy(&mut self, a: f64, other: &Band) {
        debug_assert_eq!((self.n, self.kd), (other.n, other.kd));
        if a != 0.0 {
            for (x, y) in self.data.iter_mut().zip(&other.data) {
                *x += a * y;
            }
        }
    }
    /// self += a · otherᵀ.
    pub fn axpy_transposed(&mut self, a: f64, other: &Band) {
        if a == 0.0 {
            return;
        }
        for i in 0..self.n {
            let lo = i.saturating_sub(self.kd);
            let hi = (i + self.kd).min(self.n - 1);
            for j in lo..=hi {
                let v = other.get(j, i);
                self.add(i, j, a * v);
            }
        }
    }
    pub fn scale(&mut self, a: f64) {
        self.data.iter_mut().for_each(|x| *x *= a);
    }
    /// y = self · x.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        let (n, kd) = (self.n, self.kd);
        let w = 2 * kd + 1;
        for (i, (yi, row)) in y[..n].iter_mut().zip(self.data.chunks_exact(w)).enumerate() {
            if i >= kd && i + kd < n {
                // an interior row: all 2 kd + 1 diagonals against x[i − kd ..= i + kd]
                *yi = row_dot(row, &x[i - kd..i + kd + 1]);
            } else {
                let lo = i.saturating_sub(kd);
                let hi = (i + kd).min(n - 1);
                *yi = dot(&row[lo + kd - i..hi + kd - i + 1], &x[lo..=hi]);
            }
        }
    }
    /// Y = self · X for p vectors stored row by row (see [`BandLu::solve_rows`]); with
    /// `transposed`, Y = selfᵀ · X.
    pub fn mul_rows(&self, x: &[f64], y: &mut [f64], p: usize, transposed: bool) {
        let w = 2 * self.kd + 1;
        let n = self.n;
        y[..n * p].iter_mut().for_each(|v| *v = 0.0);
        for i in 0..n {
            let lo = i.saturating_sub(self.kd);
            let hi = (i + self.kd).min(n - 1);
            for j in lo..=hi {
                let a = self.data[i * w + (j + self.kd - i)];
                if a == 0.0 {
                    continue;
                }
                // (i, j) entry: y_i += a x_j, or transposed y_j += a x_i
                let (dst, src) = if transposed { (j, i) } else { (i, j) };
                for c in 0..p {
                    y[dst * p + c] += a * x[src * p + c];
                }
            }
        }
    }
    pub fn to_dense(&self) -> Mat<f64> {
        Mat::from_fn(self.n, self.n, |i, j| self.get(i, j))
    }
    /// Largest |A − Aᵀ| entry relative to the largest |A| entry.
    pub fn asymmetry(&self) -> f64 {
        let mut big: f64 = 0.0;
        let mut diff: f64 = 0.0;
        for i in 0..self.n {
            for j in i.saturating_sub(self.kd)..=(i + self.kd).min(self.n - 1) {
                big = big.max(self.get(i, j).abs());
                diff = diff.max((self.get(i, j) - self.get(j, i)).abs());
            }
        }
        if big == 0.0 {
            0.0
        } else {
            diff / big
        }
    }
}

/// In-place LU factorisation of a band matrix without pivoting (L and U share the band).
/// Safe for the iteration matrices of the time integrator, whose symmetric part is positive
/// definite (mass-dominated); a pivot that is not clearly non-zero is reported.
#[derive(Clone, Debug)]
pub struct BandLu {
    lu: Band,
    /// 1 / pivot (back substitution multiplies instead of dividing)
    inv_pivot: Vec<f64>,
    /// Largest |diagonal entry| of the factorised matrix.
    scale: f64,
}

/// A pivot of the band LU was (nearly) zero: the iteration matrix is singular.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("singular iteration matrix (pivot {index} is {value:e})")]
pub struct SingularPivot {
    pub index: usize,
    pub value: f64,
}

impl BandLu {
    /// Storage for an n × n factorisation with half bandwidth kd.
    pub fn new(n: usize, kd: usize) -> BandLu {
        BandLu { lu: Band::zeros(n, kd), inv_pivot: vec![0.0; n], scale: 0.0 }
    }
    /// Factorises `a` into this storage (no allocation).
    pub fn factor(&mut self, a: &Band) -> Result<(), SingularPivot> {
        debug_assert_eq!((a.n, a.kd), (self.lu.n, self.lu.kd));
        self.lu.data.copy_from_slice(&a.data);
        let (n, kd) = (self.lu.n, self.lu.kd);
        let w = 2 * kd + 1;
        let mut scale: f64 = 0.0;
        for i in 0..n {
            scale = scale.max(self.lu.data[i * w + kd].abs());
        }
        self.scale = scale;
        for k in 0..n {
            let piv = self.lu.data[k * w + kd];
            if !(piv.abs() > 1e-13 * scale) || !piv.is_finite() {
                return Err(SingularPivot { index: k, value: piv });
            }
            self.inv_pivot[k] = 1.0 / piv;
            let hi = (k + kd).min(n - 1);
            // row k's entries right of the pivot, columns k+1..=hi, and below it rows
            // k+1..=hi, whose entry (i, j) sits at i·w + j + kd − i
            let (top, below) = self.lu.data.split_at_mut((k + 1) * w);
            let pivot_row = &top[k * w + kd + 1..k * w + kd + 1 + (hi - k)];
            for (r, row) in below.chunks_exact_mut(w).take(hi - k).enumerate() {
                let i = k + 1 + r;
                let ik = k + kd - i;
                let l = row[ik] * self.inv_pivot[k];
                row[ik] = l;
                if l != 0.0 {
                    row[ik + 1..ik + 1 + (hi - k)].iter_mut().zip(pivot_row).for_each(|(a, b)| *a -= l * b);
                }
            }
        }
        Ok(())
    }
    /// Solves A X = B in place for p right-hand sides stored row by row (x[i·p + c] is row i
    /// of column c): the inner loops run over the columns, so they vectorise and the
    /// substitution's dependency chain is shared by all of them.
    pub fn solve_rows(&self, x: &mut [f64], p: usize) {
        let (n, kd) = (self.lu.n, self.lu.kd);
        let w = 2 * kd + 1;
        let d = &self.lu.data;
        for i in 0..n {
            let lo = i.saturating_sub(kd);
            for j in lo..i {
                let l = d[i * w + (j + kd - i)];
                if l != 0.0 {
                    let (head, tail) = x.split_at_mut(i * p);
                    tail[..p].iter_mut().zip(&head[j * p..j * p + p]).for_each(|(a, b)| *a -= l * b);
                }
            }
        }
        for i in (0..n).rev() {
            let hi = (i + kd).min(n - 1);
            for j in i + 1..=hi {
                let u = d[i * w + (j + kd - i)];
                if u != 0.0 {
                    let (head, tail) = x.split_at_mut(j * p);
                    head[i * p..i * p + p].iter_mut().zip(&tail[..p]).for_each(|(a, b)| *a -= u * b);
                }
            }
            let r = self.inv_pivot[i];
            x[i * p..i * p + p].iter_mut().for_each(|a| *a *= r);
        }
    }
    /// Element growth of the factorisation: max over rows of (|L| |D| |Lᵀ|)ᵢᵢ = Σₖ lᵢₖ² |dₖ|
    /// relative to the largest |diagonal entry| of the factorised matrix. For a symmetric
    /// matrix the computed L D Lᵀ is the exact factorisation of A + E with
    /// |E| ≤ γ_{kd+1} |L| |D| |Lᵀ| (Higham, *Accuracy and Stability*, §10.4), and every entry of
    /// |L| |D| |Lᵀ| is bounded by the geometric mean of two of these diagonal values, so
    /// ‖E‖_max ≤ γ_{kd+1} · growth · max|Aᵢᵢ|. It is 1 for a positive definite matrix with
    /// unit diagonal and becomes large only where a small pivot was divided by.
    pub fn growth(&self) -> f64 {
        let (n, kd) = (self.lu.n, self.lu.kd);
        let w = 2 * kd + 1;
        let d = &self.lu.data;
        let mut big: f64 = 0.0;
        for i in 0..n {
            let mut s = d[i * w + kd].abs();
            for k in i.saturating_sub(kd)..i {
                let l = d[i * w + (k + kd - i)];
                s += l * l * d[k * w + kd].abs();
            }
            big = big.max(s);
        }
        if self.scale > 0.0 {
            big / self.scale
        } else {
            f64::INFINITY
        }
    }
    /// xᵀ |L| |D| |Lᵀ| x for |x| (Σₖ |dₖ| (Σᵢ |lᵢₖ| |xᵢ|)², lₖₖ = 1): with the componentwise
    /// backward error |E| ≤ γ_{kd+1} |L| |D| |Lᵀ| of the factorisation, γ_{kd+1} times this
    /// bounds |xᵀ E x|.
    pub fn abs_quadratic(&self, x: &[f64]) -> f64 {
        let (n, kd) = (self.lu.n, self.lu.kd);
        let w = 2 * kd + 1;
        let d = &self.lu.data;
        let mut y: Vec<f64> = x.iter().map(|v| v.abs()).collect();
        // y = |L|ᵀ |x|: yₖ = |xₖ| + Σ_{i>k} |lᵢₖ| |xᵢ|
        for i in 0..n {
            for k in i.saturating_sub(kd)..i {
                y[k] += d[i * w + (k + kd - i)].abs() * x[i].abs();
            }
        }
        (0..n).map(|k| d[k * w + kd].abs() * y[k] * y[k]).sum()
    }
    /// The pivots dₖ (the D of L D Lᵀ).
    pub fn pivots(&self) -> Vec<f64> {
        let w = 2 * self.lu.kd + 1;
        (0..self.lu.n).map(|k| self.lu.data[k * w + self.lu.kd]).collect()
    }
    /// Number of negative pivots. For a symmetric matrix this LU is LDLᵀ with D the pivots,
    /// so by Sylvester's law of inertia this is the number of negative eigenvalues.
    pub fn negative_pivots(&self) -> usize {
        let w = 2 * self.lu.kd + 1;
        (0..self.lu.n).filter(|&k| self.lu.data[k * w + self.lu.kd] < 0.0).count()
    }
    /// Solves A x = b in place.
    pub fn solve(&self, x: &mut [f64]) {
        let (n, kd) = (self.lu.n, self.lu.kd);
        let w = 2 * kd + 1;
        let d = &self.lu.data;
        for i in 0..n {
            let lo = i.saturating_sub(kd);
            let row = &d[i * w + (lo + kd - i)..i * w + kd];
            x[i] -= dot(row, &x[lo..i]);
        }
        for i in (0..n).rev() {
            let hi = (i + kd).min(n - 1);
            let row = &d[i * w + kd + 1..i * w + kd + 1 + (hi - i)];
            x[i] = (x[i] - dot(row, &x[i + 1..=hi])) * self.inv_pivot[i];
        }
    }
}

/// Σ aᵢ bᵢ of two slices of the same length, in two accumulators of pairs (the products are
/// summed in another order than [`dot`]'s).
#[inline(always)]
fn row_dot(a: &[f64], b: &[f64]) -> f64 {
    let mut s = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let mut tail = 0.0;
    for (x, y) in ca.remainder().iter().zip(cb.remainder()) {
        tail += x * y;
    }
    for (x, y) in ca.zip(cb) {
        s[0] += x[0] * y[0];
        s[1] += x[1] * y[1];
        s[2] += x[2] * y[2];
        s[3] += x[3] * y[3];
    }
    (s[0] + s[2]) + (s[1] + s[3]) + tail
}

impl Band {
    /// self = Σ aᵢ Bᵢ (all the same shape), without allocating.
    pub fn set_combination(&mut self, terms: &[(f64, &Band)]) {
        super::combine_into(&mut self.data, terms.len(), |t| (terms[t].0, &terms[t].1.data[..]));
    }
}
