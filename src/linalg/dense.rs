//! Small dense matrices for the modal form (N ≤ a few dozen): row-major storage, LU with
//! partial pivoting into preallocated storage, no allocation after construction.

use super::band::SingularPivot;

#[derive(Clone, Debug, PartialEq)]
pub struct Dense {
    n: usize,
    data: Vec<f64>,
}

impl Dense {
    pub fn zeros(n: usize) -> Dense {
        Dense { n, data: vec![0.0; n * n] }
    }
    /// The stored entries, row by row.
    pub fn data(&self) -> &[f64] {
        &self.data
    }
    pub fn data_mut(&mut self) -> &mut [f64] {
        &mut self.data
    }
    pub fn n(&self) -> usize {
        self.n
    }
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.data[i * self.n + j]
    }
    #[inline]
    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        self.data[i * self.n + j] = v;
    }
    pub fn axpy(&mut self, a: f64, o: &Dense) {
        if a != 0.0 {
            for (x, y) in self.data.iter_mut().zip(&o.data) {
                *x += a * y;
            }
        }
    }
    pub fn set_combination(&mut self, terms: &[(f64, &Dense)]) {
        super::combine_into(&mut self.data, terms.len(), |t| (terms[t].0, &terms[t].1.data[..]));
    }
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        for (i, yi) in y.iter_mut().enumerate().take(self.n) {
            *yi = super::dot(&self.data[i * self.n..(i + 1) * self.n], &x[..self.n]);
        }
    }
}

/// LU with partial pivoting.
#[derive(Clone, Debug)]
pub struct DenseLu {
    lu: Dense,
    piv: Vec<usize>,
}

impl DenseLu {
    pub fn new(n: usize) -> DenseLu {
        DenseLu { lu: Dense::zeros(n), piv: vec![0; n] }
    }
    pub fn factor(&mut self, a: &Dense) -> Result<(), SingularPivot> {
        let n = a.n;
        self.lu.data.copy_from_slice(&a.data);
        let scale = a.data.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let d = &mut self.lu.data;
        for k in 0..n {
            let (p, _) = (k..n).map(|i| (i, d[i * n + k].abs())).fold((k, -1.0), |b, x| if x.1 > b.1 { x } else { b });
            self.piv[k] = p;
            if p != k {
                for j in 0..n {
                    d.swap(k * n + j, p * n + j);
                }
            }
            let piv = d[k * n + k];
            if !(piv.abs() > 1e-14 * scale) || !piv.is_finite() {
                return Err(SingularPivot { index: k, value: piv });
            }
            let (top, below) = d.split_at_mut((k + 1) * n);
            let pivot_row = &top[k * n + k + 1..];
            for row in below.chunks_exact_mut(n) {
                let l = row[k] / piv;
                row[k] = l;
                if l != 0.0 {
                    row[k + 1..].iter_mut().zip(pivot_row).for_each(|(a, b)| *a -= l * b);
                }
            }
        }
        Ok(())
    }
    pub fn solve(&self, x: &mut [f64]) {
        let n = self.lu.n;
        let d = &self.lu.data;
        for k in 0..n {
            x.swap(k, self.piv[k]);
        }
        for i in 0..n {
            x[i] -= super::dot(&d[i * n..i * n + i], &x[..i]);
        }
        for i in (0..n).rev() {
            x[i] = (x[i] - super::dot(&d[i * n + i + 1..(i + 1) * n], &x[i + 1..n])) / d[i * n + i];
        }
    }
}
