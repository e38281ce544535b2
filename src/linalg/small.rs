//! Small helpers shared by the model, the analyses and the integrator: dot products, the
//! cross-product matrix, and rows times a basis Φ.

use nalgebra::{Matrix3, Vector3};

/// Dot product with four independent partial sums: the compiler can vectorise it, which it
/// may not do for a single running sum (floating-point addition is not associative).
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca.remainder().iter().zip(cb.remainder()).map(|(x, y)| x * y).sum();
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// Cross-product matrix ṽ with ṽ w = v × w.
pub fn tilde(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// out += Σ_c w_c column_c, the columns (each out.len() long) stored one after the other;
/// zero weights are skipped (most station loads are zero).
pub fn add_columns(out: &mut [f64], columns: &[f64], weights: impl Iterator<Item = f64>) {
    let m = out.len();
    for (c, w) in weights.enumerate() {
        if w != 0.0 {
            out.iter_mut().zip(&columns[c * m..(c + 1) * m]).for_each(|(x, b)| *x += w * b);
        }
    }
}

/// Rows (each n long, row-major) times Φ (n × m, column-major): the same rows, m long.
pub fn project_rows(rows: &[f64], n: usize, phi: &[f64], m: usize) -> Vec<f64> {
    let count = rows.len() / n;
    let mut out = vec![0.0; count * m];
    for r in 0..count {
        let row = &rows[r * n..(r + 1) * n];
        for j in 0..m {
            out[r * m + j] = dot(row, &phi[j * n..(j + 1) * n]);
        }
    }
    out
}
