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
        self.data.iter_mut().for_each(|x| *x = 0.0);
        for (a, b) in terms {
            self.axpy(*a, b);
        }
    }
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        for (i, yi) in y.iter_mut().enumerate().take(self.n) {
            let row = &self.data[i * self.n..(i + 1) * self.n];
            *yi = row.iter().zip(x).map(|(a, b)| a * b).sum();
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
            for i in k + 1..n {
                let l = d[i * n + k] / piv;
                d[i * n + k] = l;
                if l != 0.0 {
                    for j in k + 1..n {
                        d[i * n + j] -= l * d[k * n + j];
                    }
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
            let mut acc = x[i];
            for j in 0..i {
                acc -= d[i * n + j] * x[j];
            }
            x[i] = acc;
        }
        for i in (0..n).rev() {
            let mut acc = x[i];
            for j in i + 1..n {
                acc -= d[i * n + j] * x[j];
            }
            x[i] = acc / d[i * n + i];
        }
    }
}
