//! Two-node spatial Euler–Bernoulli beam element: shape functions and stiffness.
//!
//! Local DOFs per node, in the element frame (e₁ along the element, e₂ chordwise, e₃
//! flapwise): [u, v, w, φ, θ_y, θ_z]. Axial u and torsion φ are linear; v and w are cubic
//! Hermite with v′ = θ_z and w′ = −θ_y. The section rotation is (φ, −w′, v′).

use nalgebra::{Matrix3, SMatrix, SVector};

pub type Mat12 = SMatrix<f64, 12, 12>;
pub type Mat6x12 = SMatrix<f64, 6, 12>;
pub type Mat3x12 = SMatrix<f64, 3, 12>;

/// Gauss–Legendre points and weights on [0, 1] (4 points: exact to degree 7).
pub const GAUSS: [(f64, f64); 4] = [
    (0.069_431_844_202_973_71, 0.173_927_422_568_726_93),
    (0.330_009_478_207_571_9, 0.326_072_577_431_273_07),
    (0.669_990_521_792_428_1, 0.326_072_577_431_273_07),
    (0.930_568_155_797_026_3, 0.173_927_422_568_726_93),
];

/// Hermite functions and their first and second x-derivatives at s ∈ [0, 1], length l.
fn hermite(s: f64, l: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let (s2, s3) = (s * s, s * s * s);
    let h = [1.0 - 3.0 * s2 + 2.0 * s3, l * (s - 2.0 * s2 + s3), 3.0 * s2 - 2.0 * s3, l * (-s2 + s3)];
    let d = [(-6.0 * s + 6.0 * s2) / l, 1.0 - 4.0 * s + 3.0 * s2, (6.0 * s - 6.0 * s2) / l, -2.0 * s + 3.0 * s2];
    let dd = [(-6.0 + 12.0 * s) / (l * l), (-4.0 + 6.0 * s) / l, (6.0 - 12.0 * s) / (l * l), (-2.0 + 6.0 * s) / l];
    (h, d, dd)
}

/// Local [S_tra; S_rot] (6×12) at s.
pub fn shape_local(s: f64, l: f64) -> Mat6x12 {
    let (h, d, _) = hermite(s, l);
    let mut m = Mat6x12::zeros();
    let (n1, n2) = (1.0 - s, s);
    // translations
    m[(0, 0)] = n1;
    m[(0, 6)] = n2;
    for (k, (cv, cw)) in [(1, 2), (5, 4), (7, 8), (11, 10)].iter().enumerate() {
        let sign = if k % 2 == 1 { -1.0 } else { 1.0 };
        m[(1, *cv)] = h[k];
        m[(2, *cw)] = sign * h[k];
        // rotations: θ_y = −w′, θ_z = v′
        m[(4, *cw)] = -sign * d[k];
        m[(5, *cv)] = d[k];
    }
    m[(3, 3)] = n1;
    m[(3, 9)] = n2;
    m
}

/// Rows of the local strain operator at s: ε = u′, κ_φ = φ′, κ_w = w″, κ_v = v″ (4×12).
fn strain_local(s: f64, l: f64) -> SMatrix<f64, 4, 12> {
    let (_, _, dd) = hermite(s, l);
    let mut b = SMatrix::<f64, 4, 12>::zeros();
    b[(0, 0)] = -1.0 / l;
    b[(0, 6)] = 1.0 / l;
    b[(1, 3)] = -1.0 / l;
    b[(1, 9)] = 1.0 / l;
    for (k, (cv, cw)) in [(1, 2), (5, 4), (7, 8), (11, 10)].iter().enumerate() {
        let sign = if k % 2 == 1 { -1.0 } else { 1.0 };
        b[(2, *cw)] = sign * dd[k];
        b[(3, *cv)] = dd[k];
    }
    b
}

/// Slopes used by the geometric stiffness: v′, w′, φ′ (3×12).
fn slopes_local(s: f64, l: f64) -> Mat3x12 {
    let (_, d, _) = hermite(s, l);
    let mut g = Mat3x12::zeros();
    for (k, (cv, cw)) in [(1, 2), (5, 4), (7, 8), (11, 10)].iter().enumerate() {
        let sign = if k % 2 == 1 { -1.0 } else { 1.0 };
        g[(0, *cv)] = d[k];
        g[(1, *cw)] = sign * d[k];
    }
    g[(2, 3)] = -1.0 / l;
    g[(2, 9)] = 1.0 / l;
    g
}

/// Section stiffness at one Gauss point, in the section's own (twisted) axes.
#[derive(Clone, Copy, Debug)]
pub struct SectionStiffness {
    pub ea: f64,
    pub gj: f64,
    pub ei_flap: f64,
    pub ei_lag: f64,
    pub ei_flap_lag: f64,
    /// Tension-centre offset (ξ, η) relative to the element's elastic (shear-centre) line.
    pub tc: [f64; 2],
    /// Twist of the section relative to the element frame δ (rad).
    pub delta: f64,
}

impl SectionStiffness {
    /// D on (ε, φ′, w″, v″) in the element frame. Energy ½ EA (ε − ξ_t v_s″ − η_t w_s″)² +
    /// ½ EI_f w_s″² + ½ EI_l v_s″² + EI_fl v_s″ w_s″ + ½ GJ φ′², with (v_s, w_s) the
    /// displacements in the section axes.
    fn d(&self) -> SMatrix<f64, 4, 4> {
        let (xt, et) = (self.tc[0], self.tc[1]);
        let ea = self.ea;
        let dsec = SMatrix::<f64, 4, 4>::new(
            ea,
            0.0,
            -ea * et,
            -ea * xt,
            0.0,
            self.gj,
            0.0,
            0.0,
            -ea * et,
            0.0,
            self.ei_flap + ea * et * et,
            self.ei_flap_lag + ea * xt * et,
            -ea * xt,
            0.0,
            self.ei_flap_lag + ea * xt * et,
            self.ei_lag + ea * xt * xt,
        );
        let (sn, cs) = self.delta.sin_cos();
        // (ε, φ′, w_s″, v_s″) = Q (ε, φ′, w″, v″)
        let q = SMatrix::<f64, 4, 4>::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, cs, -sn, 0.0, 0.0, sn, cs);
        q.transpose() * dsec * q
    }
}

/// Local stiffness ∫ Bᵀ D B dx, with the section stiffness sampled at the Gauss points, then
/// moved from the elastic line at offset `sc` (element-frame ξ, η) to the reference-axis
/// nodes by rigid links.
pub fn stiffness_local(l: f64, sections: &[SectionStiffness; 4], sc: [f64; 2]) -> Mat12 {
    let mut k = Mat12::zeros();
    for ((s, w), sec) in GAUSS.iter().zip(sections) {
        let b = strain_local(*s, l);
        k += (w * l) * b.transpose() * sec.d() * b;
    }
    on_elastic_line(&k, sc)
}

/// A matrix k written on the DOFs of a line at offset `sc` (element-frame ξ, η) from the
/// reference axis, moved to the reference-axis nodes by rigid links: Tᵀ k T.
pub fn on_elastic_line(k: &Mat12, sc: [f64; 2]) -> Mat12 {
    if sc == [0.0, 0.0] {
        return *k;
    }
    let t = rigid_link(sc);
    t.transpose() * k * t
}

/// u_sc = u + θ × r_s at each node, r_s = (0, ξ_s, η_s); rotations unchanged.
fn rigid_link(sc: [f64; 2]) -> Mat12 {
    let mut t = Mat12::identity();
    let r = nalgebra::Vector3::new(0.0, sc[0], sc[1]);
    let rt = crate::linalg::tilde(&r);
    for n in 0..2 {
        let o = 6 * n;
        // θ × r = −r̃ θ
        t.fixed_view_mut::<3, 3>(o, o + 3).copy_from(&(-rt));
    }
    t
}

/// Geometric stiffness ∫ N (v′² + w′² + k_A² φ′²) dx of the axial force N (sampled at the
/// Gauss points with k_A² there).
pub fn geometric_local(l: f64, n_k: &[(f64, f64); 4]) -> Mat12 {
    let mut k = Mat12::zeros();
    for ((s, w), (n, ka2)) in GAUSS.iter().zip(n_k) {
        let g = slopes_local(*s, l);
        let d = nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(*n, *n, *n * ka2));
        k += (w * l) * g.transpose() * d * g;
    }
    k
}

/// Rows of the operator the steady-stress geometric stiffness acts on at s:
/// g = (v′, w′, φ′, v″, w″, φ) (6×12).
fn stress_rows(s: f64, l: f64) -> Mat6x12 {
    let sl = slopes_local(s, l);
    let b = strain_local(s, l);
    let sh = shape_local(s, l);
    let mut g = Mat6x12::zeros();
    g.fixed_view_mut::<3, 12>(0, 0).copy_from(&sl);
    g.row_mut(3).copy_from(&b.row(3));
    g.row_mut(4).copy_from(&b.row(2));
    g.row_mut(5).copy_from(&sh.row(3));
    g
}

/// Steady stress resultants at a section, element frame: force (N, V₂, V₃) and moment
/// (M₁, M₂, M₃) the outboard part exerts on the inboard part, about the reference-axis point.
pub type Resultants = [f64; 6];

/// Geometric stiffness of the whole steady stress state, sampled at the Gauss points (with
/// k_A² there): the second variation of ∫ (F·Γ⁽²⁾ + M·K⁽²⁾) dx with the second-order parts of
/// the beam strains under small rotations θ = (φ, −w′, v′) (docs/theory.md §6.1),
///
///   Γ⁽²⁾ = (½(v′² + w′²), ½ φ w′, −½ φ v′),   K⁽²⁾ = −½ θ × θ′,
///
/// plus the tension–torsion term ½ N k_A² φ′². With only N this is [`geometric_local`].
pub fn geometric_full_local(l: f64, res: &[Resultants; 4], ka2: &[f64; 4]) -> Mat12 {
    let mut k = Mat12::zeros();
    for g in 0..4 {
        k += geometric_point_local(l, g, &res[g], ka2[g]);
    }
    k
}

/// The part of [`geometric_full_local`] from Gauss point g alone with the unit resultant
/// component c (0 … 5 over N, V₂, V₃, M₁, M₂, M₃): the element is linear in the sampled
/// resultants, so these 24 matrices span it.
pub fn geometric_unit_local(l: f64, g: usize, c: usize, ka2: f64) -> Mat12 {
    let mut r = [0.0; 6];
    r[c] = 1.0;
    geometric_point_local(l, g, &r, ka2)
}

/// The local geometric stiffness at sampling point g of the resultants `r` (its share of
/// the element's: [`geometric_unit_local`] is it for a unit component).
pub fn geometric_point_local(l: f64, g: usize, r: &Resultants, ka2: f64) -> Mat12 {
    let (s, w) = GAUSS[g];
    let [n, v2, v3, m1, m2, m3] = *r;
    // indices of the operator rows: 0 v′, 1 w′, 2 φ′, 3 v″, 4 w″, 5 φ
    let mut d = SMatrix::<f64, 6, 6>::zeros();
    d[(0, 0)] = n;
    d[(1, 1)] = n;
    d[(2, 2)] = n * ka2;
    let mut pair = |i: usize, j: usize, v: f64| {
        d[(i, j)] += v;
        d[(j, i)] += v;
    };
    pair(5, 1, 0.5 * v2); // ½ V₂ φ w′
    pair(5, 0, -0.5 * v3); // −½ V₃ φ v′
    pair(0, 4, -0.5 * m1); // −½ M₁ (v′ w″ − w′ v″)
    pair(1, 3, 0.5 * m1);
    pair(0, 2, -0.5 * m2); // −½ M₂ (v′ φ′ − φ v″)
    pair(5, 3, 0.5 * m2);
    pair(1, 2, -0.5 * m3); // −½ M₃ (w′ φ′ − φ w″)
    pair(5, 4, 0.5 * m3);
    let op = stress_rows(s, l);
    // ½ gᵀ D g with the pairs entered once each side: the quadratic form is gᵀ D g / 2
    (w * l) * op.transpose() * d * op
}

/// Transforms a local 6×12 shape matrix to the root frame: rows rotated by R, node DOF
/// blocks mapped from global to local by Rᵀ.
pub fn shape_global(local: &Mat6x12, r: &Matrix3<f64>) -> Mat6x12 {
    let mut g = Mat6x12::zeros();
    for row in 0..2 {
        for blk in 0..4 {
            let b = local.fixed_view::<3, 3>(3 * row, 3 * blk);
            g.fixed_view_mut::<3, 3>(3 * row, 3 * blk).copy_from(&(r * b * r.transpose()));
        }
    }
    g
}

/// Transforms a local 12×12 matrix to the root frame: Tᵀ K T with T = diag(Rᵀ, Rᵀ, Rᵀ, Rᵀ).
pub fn matrix_global(local: &Mat12, r: &Matrix3<f64>) -> Mat12 {
    // T = diag(Rᵀ, Rᵀ, Rᵀ, Rᵀ) is block diagonal: (Tᵀ K T)_ab = R K_ab Rᵀ per 3 × 3 block,
    // a quarter of the work of the full 12 × 12 products
    let mut out = Mat12::zeros();
    let rt = r.transpose();
    for a in 0..4 {
        for b in 0..4 {
            let block: Matrix3<f64> = local.fixed_view::<3, 3>(3 * a, 3 * b).into_owned();
            out.fixed_view_mut::<3, 3>(3 * a, 3 * b).copy_from(&(r * block * rt));
        }
    }
    out
}

pub type Vec12 = SVector<f64, 12>;
