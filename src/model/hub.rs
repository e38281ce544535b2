//! The motion of the floating frame and the body-force field it puts on the blade.
//!
//! All in the blade root frame: angular velocity ω, angular acceleration ω̇, acceleration of
//! the frame origin a₀ and gravity g. Every steady load and every motion-dependent stiffness
//! of the model is linear in the field b(u) = (g − a₀) − (ω̇̃ + ω̃ω̃) u, so the model stores one
//! invariant per basis field ([`Field::basis`], 3 for β = g − a₀ and 9 for the entries of
//! Ã = ω̇̃ + ω̃ω̃) and evaluates a motion through its [`Field::coefficients`].

use crate::linalg::tilde;
use nalgebra::{Matrix3, Vector3};

/// Hub (floating-frame) motion, all in the blade root frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HubMotion {
    /// Angular velocity ω (rad/s).
    pub omega: Vector3<f64>,
    /// Angular acceleration ω̇ (rad/s²).
    pub omega_dot: Vector3<f64>,
    /// Linear acceleration of the frame origin a₀ (m/s²).
    pub acc: Vector3<f64>,
    /// Gravity g (m/s²).
    pub gravity: Vector3<f64>,
}

impl HubMotion {
    /// The body-acceleration field b(u) = (g − a₀) − (ω̇̃ + ω̃ω̃) u.
    pub fn field(&self) -> Field {
        let w = tilde(&self.omega);
        Field { beta: self.gravity - self.acc, a: tilde(&self.omega_dot) + w * w }
    }

    /// The change of [`Self::field`] for a change `d` of the motion (its derivative along
    /// `d`): dβ = dg − da₀, dÃ = dω̇̃ + dω̃ ω̃ + ω̃ dω̃.
    pub fn field_tangent(&self, d: &HubMotion) -> Field {
        let (w, dw) = (tilde(&self.omega), tilde(&d.omega));
        Field { beta: d.gravity - d.acc, a: tilde(&d.omega_dot) + dw * w + w * dw }
    }
}

/// A uniform body-acceleration field b(u) = β − Ã u per unit mass, the steady load of the
/// floating frame: β = g − a₀, Ã = ω̇̃ + ω̃ω̃.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Field {
    pub beta: Vector3<f64>,
    pub a: Matrix3<f64>,
}

/// Number of basis fields: 3 for β, 9 for the entries of Ã.
pub const N_FIELD_BASIS: usize = 12;

impl Field {
    /// The basis field k: β = e_k for k < 3, Ã = e_i e_jᵀ with (i, j) = ((k−3)/3, (k−3)%3).
    pub fn basis(k: usize) -> Field {
        let mut f = Field { beta: Vector3::zeros(), a: Matrix3::zeros() };
        if k < 3 {
            f.beta[k] = 1.0;
        } else {
            f.a[((k - 3) / 3, (k - 3) % 3)] = 1.0;
        }
        f
    }
    /// Coefficients of this field in the basis of [`Field::basis`].
    pub fn coefficients(&self) -> [f64; N_FIELD_BASIS] {
        let mut c = [0.0; N_FIELD_BASIS];
        c[..3].copy_from_slice(self.beta.as_slice());
        for i in 0..3 {
            for j in 0..3 {
                c[3 + 3 * i + j] = self.a[(i, j)];
            }
        }
        c
    }
}

/// Basis field coefficients of a hub motion.
pub fn field_coefficients(motion: &HubMotion) -> [f64; N_FIELD_BASIS] {
    motion.field().coefficients()
}
