//! Cross-section integrals of the complemented shape function matrix.
//!
//! A particle at offset u_A from the reference axis moves with ū̇ = S q̇, where
//! S = S_tra − ũ_A S_rot = B(u_A) Ŝ with B(u_A) = [I, −ũ_A] (3×6) and Ŝ = [S_tra; S_rot] (6×n).
//! Every section integral ∫ρ Sᵀ A S dA (A any 3×3 matrix) is then Ŝᵀ W(A) Ŝ with the 6×6
//!
//!   W(A) = ∫ρ Bᵀ A B dA = [[m A, −m A c̃], [m c̃ A, −Σᵢⱼ Jᵢⱼ ẽᵢ A ẽⱼ]],
//!
//! which needs only the mass m, the first moment m c and the second moments J = ∫ρ u_A u_Aᵀ dA.
//! No quadrature over the section is needed.

use super::hub::Field;
use crate::linalg::tilde;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// How inertial loads are projected onto the flexible DOFs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Projection {
    /// S = S_tra − ũ_A S_rot (the seed paper's proposal): gives the propeller moment.
    #[default]
    Complemented,
    /// S = S_tra: inertial loads act on the reference axis (classic FFR beam).
    Translational,
}

impl std::str::FromStr for Projection {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "complemented" => Ok(Projection::Complemented),
            "translational" => Ok(Projection::Translational),
            o => Err(format!("unknown inertial-load projection `{o}` (expected complemented or translational)")),
        }
    }
}

impl std::fmt::Display for Projection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Projection::Complemented => "complemented",
            Projection::Translational => "translational",
        })
    }
}

/// Mass properties of a section (per length) or of a concentrated mass (absolute), about a
/// reference-axis point, resolved in the root frame.
#[derive(Clone, Copy, Debug)]
pub struct MassPoint {
    /// Position of the reference-axis point in the root frame, r (m).
    pub r: Vector3<f64>,
    /// Mass m (kg or kg/m).
    pub m: f64,
    /// Mass-centre offset c, so that ∫ρ u_A dA = m c (m).
    pub c: Vector3<f64>,
    /// Second moments J = ∫ρ u_A u_Aᵀ dA (kg·m² or kg·m).
    pub j: Matrix3<f64>,
}

/// ∫ρ u × (L u) dA = Σᵢⱼ Jᵢⱼ eᵢ × (L eⱼ) for symmetric J: with N = L J this is
/// Σᵢ eᵢ × N₍:,ᵢ₎ = (N₃₂ − N₂₃, N₁₃ − N₃₁, N₂₁ − N₁₂).
pub fn cross_moment(j: &Matrix3<f64>, l: &Matrix3<f64>) -> Vector3<f64> {
    let m = l * j;
    Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)])
}

/// Σᵢⱼ Jᵢⱼ ẽᵢ A ẽⱼ = ∫ρ ũ A ũ dA.
fn tilde_quad(j: &Matrix3<f64>, a: &Matrix3<f64>) -> Matrix3<f64> {
    let e = [Vector3::x(), Vector3::y(), Vector3::z()].map(|v| tilde(&v));
    let mut out = Matrix3::zeros();
    for i in 0..3 {
        for k in 0..3 {
            if j[(i, k)] != 0.0 {
                out += j[(i, k)] * e[i] * a * e[k];
            }
        }
    }
    out
}

impl MassPoint {
    /// W(A) of the module docs. With `Translational` the offsets are dropped from the
    /// projection: W = [[m A, 0], [0, 0]].
    pub fn w(&self, a: &Matrix3<f64>, proj: Projection) -> Matrix6<f64> {
        let mut w = Matrix6::zeros();
        w.fixed_view_mut::<3, 3>(0, 0).copy_from(&(self.m * a));
        if proj == Projection::Complemented {
            let mc = tilde(&(self.m * self.c));
            w.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-a * mc));
            w.fixed_view_mut::<3, 3>(3, 0).copy_from(&(mc * a));
            w.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-tilde_quad(&self.j, a)));
        }
        w
    }

    /// The mass matrix density W(I), always complemented.
    pub fn w_mass(&self) -> Matrix6<f64> {
        self.w(&Matrix3::identity(), Projection::Complemented)
    }

    /// ∫ρ Bᵀ b(u₀) dA for the field b(u₀) = β − Ã u₀, u₀ = r + u_A: the 6-vector whose
    /// projection with Ŝᵀ is the steady load on the flexible DOFs.
    pub fn load(&self, f: &Field, proj: Projection) -> Vector6<f64> {
        let b0 = f.beta - f.a * self.r;
        let mut v = Vector6::zeros();
        v.fixed_rows_mut::<3>(0).copy_from(&(self.m * (b0 - f.a * self.c)));
        if proj == Projection::Complemented {
            // ∫ρ u_A × (b0 − Ã u_A) = m c × b0 − Σᵢⱼ Jᵢⱼ eᵢ × (Ã eⱼ)
            let mom = (self.m * self.c).cross(&b0) - cross_moment(&self.j, &f.a);
            v.fixed_rows_mut::<3>(3).copy_from(&mom);
        }
        v
    }

    /// Resultant body force m (b0 − Ã c) of the field on this section (N/m or N).
    pub fn body_force(&self, f: &Field) -> Vector3<f64> {
        self.m * (f.beta - f.a * self.r - f.a * self.c)
    }

    /// Resultant moment of the field's body forces on this section about its reference-axis
    /// point, ∫ρ u_A × b(r + u_A) dA = m c × b₀ − Σᵢⱼ Jᵢⱼ eᵢ × (Ã eⱼ) (N·m/m or N·m).
    pub fn body_moment(&self, f: &Field) -> Vector3<f64> {
        let b0 = f.beta - f.a * self.r;
        (self.m * self.c).cross(&b0) - cross_moment(&self.j, &f.a)
    }

    /// Geometric stiffness on the section rotation from the second-order motion of the offset
    /// particles about the point `o` of the section (offset from the reference axis) whose
    /// line carries the beam's second-order kinematics, u = u_A − o → u + θ̃u + ½θ̃θ̃u, under
    /// the body force f = ρ b(u₀): K_θ = (∫f·u) I − sym(∫f uᵀ) (acts on θ = S_rot q).
    pub fn k_theta(&self, f: &Field, o: &Vector3<f64>) -> Matrix3<f64> {
        let b0 = f.beta - f.a * self.r;
        let force = self.body_force(f);
        let fu = self.m * self.c.dot(&b0) - (f.a * self.j).trace() - force.dot(o);
        let fut = self.m * b0 * self.c.transpose() - f.a * self.j - force * o.transpose();
        fu * Matrix3::identity() - 0.5 * (fut + fut.transpose())
    }
}
