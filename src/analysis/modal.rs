//! Eigen-analysis of the linearised blade around a steady hub motion.
//!
//! 1. Undamped problem K φ = λ M φ with the full stiffness at this speed (structural +
//!    geometric + inertial): Cholesky M = L Lᵀ, symmetric eigenproblem of L⁻¹ K L⁻ᵀ.
//! 2. Gyroscopic and damping coupling: the state-space problem of the m lowest modes,
//!    ż = [[0, I], [−Λ, −Φᵀ(G + D)Φ]] z, whose complex eigenvalues s give the damped
//!    frequency |Im s| / 2π and the damping ratio −Re s / |s|. Where G and D vanish the
//!    undamped result is exact and the state space is skipped.

use crate::linalg::eigen::{undamped_basis, EigenError, ScaledFactor};
use crate::linalg::Band;
use crate::model::invariants::DampingTerm;
use crate::model::{FfrModel, HubMotion};
use faer::linalg::solvers::Solve;
use faer::linalg::triangular_solve::solve_lower_triangular_in_place;
use faer::{c64, Mat, Par, Side};

#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum ModalError {
    #[error("the mass matrix is not positive definite: check mass and polar mass moments")]
    MassNotPositive,
    #[error("the eigen-solver did not converge")]
    NoConvergence,
    #[error("the model has no free degrees of freedom")]
    Empty,
    #[error("{wanted} modes asked for, but the model has only {available} degrees of freedom (at most {available} modes)")]
    TooManyModes { wanted: usize, available: usize },
    #[error("{0}")]
    Damping(String),
    #[error("at rotor speed {speed:.4} rad/s ({rpm:.2} rpm): {source}", rpm = speed * 30.0 / std::f64::consts::PI)]
    Basis { speed: f64, source: EigenError },
    /// No model about the reference asked for (the steady deflected shape not found).
    #[error("{0}")]
    Reference(String),
}

/// Dominant character of a mode shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ModeKind {
    Flap,
    Lag,
    Torsion,
    Axial,
}

impl ModeKind {
    pub fn name(self) -> &'static str {
        match self {
            ModeKind::Flap => "flap",
            ModeKind::Lag => "lag",
            ModeKind::Torsion => "torsion",
            ModeKind::Axial => "axial",
        }
    }
}

/// Share of the mode's kinetic energy in flap, lag, torsion and axial motion (sums to 1).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Fractions {
    pub flap: f64,
    pub lag: f64,
    pub torsion: f64,
    pub axial: f64,
}

impl Fractions {
    pub fn kind(&self) -> ModeKind {
        let v = [(self.flap, ModeKind::Flap), (self.lag, ModeKind::Lag), (self.torsion, ModeKind::Torsion), (self.axial, ModeKind::Axial)];
        v.iter().fold(v[0], |a, b| if b.0 > a.0 { *b } else { a }).1
    }
}

/// One mode of the linearised blade.
#[derive(Clone, Debug)]
pub struct Mode {
    /// Damped frequency |Im s| / 2π (Hz).
    pub frequency_hz: f64,
    /// Undamped natural frequency |s| / 2π (Hz); modes are sorted by it.
    pub natural_hz: f64,
    /// Damping ratio −Re s / |s| (negative: unstable).
    pub damping_ratio: f64,
    /// Eigenvalue s (1/s).
    pub eigenvalue: c64,
    /// Mode shape over the free DOFs, scaled so its largest entry is 1.
    pub shape: Vec<c64>,
    pub fractions: Fractions,
    pub kind: ModeKind,
}

/// Kinetic-energy shares of a mode shape, from nodal translations in the local frames and
/// the rotation about the axis.
pub fn fractions(model: &FfrModel, shape: &[c64]) -> Fractions {
    let mut f = [0.0; 4];
    for k in 0..model.mesh.nodes.len() {
        let g = |d: usize| model.dof[6 * k + d].map(|i| shape[i]).unwrap_or(c64::new(0.0, 0.0));
        let fr = model.node_frames[k];
        let t = [g(0), g(1), g(2)];
        let r = [g(3), g(4), g(5)];
        let proj = |col: usize, v: &[c64; 3]| -> f64 {
            let a = fr.column(col);
            (v[0] * a[0] + v[1] * a[1] + v[2] * a[2]).norm_sqr()
        };
        f[3] += model.node_mass[k] * proj(0, &t);
        f[1] += model.node_mass[k] * proj(1, &t);
        f[0] += model.node_mass[k] * proj(2, &t);
        f[2] += model.node_polar[k] * proj(0, &r);
    }
    let s: f64 = f.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    Fractions { flap: f[0] / s, lag: f[1] / s, torsion: f[2] / s, axial: f[3] / s }
}

/// A complex shape with its mass-weighted copy M·shape, for cheap MAC evaluations.
#[derive(Clone, Debug)]
pub struct Weighted {
    pub shape: Vec<c64>,
    pub m_shape: Vec<c64>,
    /// shapeᴴ M shape
    pub norm: f64,
}

impl Weighted {
    pub fn new(m: &Band, shape: &[c64]) -> Weighted {
        let n = shape.len();
        let re: Vec<f64> = shape.iter().map(|z| z.re).collect();
        let im: Vec<f64> = shape.iter().map(|z| z.im).collect();
        let (mut mre, mut mim) = (vec![0.0; n], vec![0.0; n]);
        m.mul_vec(&re, &mut mre);
        m.mul_vec(&im, &mut mim);
        let m_shape: Vec<c64> = mre.iter().zip(&mim).map(|(a, b)| c64::new(*a, *b)).collect();
        let norm = shape.iter().zip(&m_shape).map(|(x, y)| (x.conj() * y).re).sum();
        Weighted { shape: shape.to_vec(), m_shape, norm }
    }
}

/// M-weighted modal assurance criterion |aᴴ M b|² / (aᴴ M a · bᴴ M b) of two shapes.
pub fn mac(a: &Weighted, b: &Weighted) -> f64 {
    let ab: c64 = a.shape.iter().zip(&b.m_shape).map(|(x, y)| x.conj() * y).sum();
    if a.norm <= 0.0 || b.norm <= 0.0 {
        0.0
    } else {
        ab.norm_sqr() / (a.norm * b.norm)
    }
}

/// Size of the undamped modal basis used for the gyroscopic/damped problem when `count`
/// modes of `model` are wanted. With the quasi-static correction for the truncated modes
/// this changes the wanted frequencies by < 1e-5 and, with damping, the damping ratios by
/// < 1e-3 (checked against the full basis in tests/modal_basis.rs). Damping couples the
/// modes more widely than the gyroscopic terms alone, hence the larger basis for it.
pub fn default_basis(model: &FfrModel, count: usize) -> usize {
    let wanted = match model.inv.damping {
        DampingTerm::None => (count + 4).max(14),
        _ => (count + 12).max(20),
    };
    model.n.min(wanted)
}

/// The `count` lowest modes of the blade linearised around the steady hub motion (ω̇ = 0).
/// Damping ratio below which a mode is reported unstable (round-off gives ±1e-15).
pub const UNSTABLE_DAMPING: f64 = -1e-6;

/// Says how a mode is unstable, or None: a divergence (a real positive eigenvalue, listed
/// with frequency 0 and damping ratio −1) or a growing oscillation (flutter).
pub fn instability(name: &str, frequency_hz: f64, damping_ratio: f64) -> Option<String> {
    if damping_ratio <= -1.0 + 1e-9 {
        Some(format!("{name} diverges (a real positive eigenvalue, listed as 0 Hz with damping ratio −1): the blade is statically unstable about the state it is linearised about"))
    } else if damping_ratio < UNSTABLE_DAMPING {
        Some(format!(
            "{name} is unstable: it oscillates at {frequency_hz:.4} Hz with a growing amplitude (damping ratio {damping_ratio:.3e})"
        ))
    } else {
        None
    }
}

pub fn modes_at(model: &FfrModel, motion: &HubMotion, count: usize) -> Result<Vec<Mode>, ModalError> {
    modes_with_basis(model, motion, count, default_basis(model, count))
}

/// As [`modes_at`] with an explicit basis size `basis` (clamped to 1..=n); `basis = n` solves
/// the full state-space problem.
///
/// The basis comes from [`undamped_basis`] (band Lanczos, or the dense solver
/// on small models), every pair checked against the band matrices; where no path can vouch
/// for the basis the error names the speed, the mode and why. More modes than DOFs is an
/// error ([`ModalError::TooManyModes`]).
pub fn modes_with_basis(model: &FfrModel, motion: &HubMotion, count: usize, basis: usize) -> Result<Vec<Mode>, ModalError> {
    let n = model.n;
    if n == 0 {
        return Err(ModalError::Empty);
    }
    if count > n {
        return Err(ModalError::TooManyModes { wanted: count, available: n });
    }
    if let DampingTerm::Unavailable(why) = &model.inv.damping {
        return Err(ModalError::Damping(why.clone()));
    }
    let nb = basis.clamp(1, n);
    let k = model.stiffness(motion);
    let mut ks = k.clone();
    ks.scale(0.5);
    ks.axpy_transposed(0.5, &k);
    let g = model.gyroscopic(&motion.omega);
    let undamped = model.inv.damping.is_none();
    let speed = motion.omega.norm();
    let basis_err = |source| ModalError::Basis { speed, source };
    let low = undamped_basis(&ks, &model.inv.mass, nb).map_err(basis_err)?;
    if let Some(k_factor) = &low.k_factor {
        let (chat, mr) = banded_coupling(model, &g, &low.lam, &low.phi, k_factor);
        return gyroscopic_stage(model, &low.lam, low.phi.as_ref(), &chat, &mr, undamped, count);
    }
    // K not positive definite: the quasi-static correction takes the truncated modes
    // themselves (n is small here: the dense path answered)
    let (lam, phi) = if nb == n {
        (low.lam, low.phi)
    } else {
        let all = undamped_basis(&ks, &model.inv.mass, n).map_err(basis_err)?;
        (all.lam, all.phi)
    };
    let mut c = g.to_dense();
    match &model.inv.damping {
        DampingTerm::None => {}
        DampingTerm::Matrix(d) => c += d.to_dense(),
        DampingTerm::LowRank(d) => c += d.to_dense(),
        DampingTerm::Unavailable(_) => {}
    }
    let pb = phi.subcols(0, nb);
    let chat = pb.transpose() * &c * pb;
    let mut mr = Mat::<f64>::identity(nb, nb);
    if nb < n {
        // Quasi-static correction for the truncated modes T: they follow the retained ones
        // as η_T ≈ −s Λ_T⁻¹ Ĉ_TR η_R, which adds the mass ΔM = −Ĉ_RT Λ_T⁻¹ Ĉ_TR to the
        // retained equations: s² (I + ΔM) η + s Ĉ η + Λ η = 0.
        let pt = phi.subcols(nb, n - nb);
        let (c_rt, c_tr) = (pb.transpose() * &c * pt, pt.transpose() * &c * pb);
        for t in 0..n - nb {
            let l = lam[nb + t];
            if l > 0.0 {
                for i in 0..nb {
                    let a = c_rt[(i, t)] / l;
                    if a != 0.0 {
                        for k in 0..nb {
                            mr[(i, k)] -= a * c_tr[(t, k)];
                        }
                    }
                }
            }
        }
    }
    gyroscopic_stage(model, &lam[..nb], pb, &chat, &mr, undamped, count)
}

/// Ĉ = Φᵀ C Φ and I + ΔM on the Lanczos basis, C = G + D. The truncated modes enter
/// ΔM = −Ĉ_RT Λ_T⁻¹ Ĉ_TR only through Φ_T Λ_T⁻¹ Φ_Tᵀ = K⁻¹ − Φ Λ⁻¹ Φᵀ (K positive definite
/// here), so ΔM = −(Cᵀ Φ)ᵀ K⁻¹ (C Φ) + Ĉ Λ⁻¹ Ĉ, exactly the full-basis value, from nb band
/// solves.
fn banded_coupling(model: &FfrModel, g: &Band, lam: &[f64], phi: &Mat<f64>, k_factor: &ScaledFactor) -> (Mat<f64>, Mat<f64>) {
    let n = model.n;
    let nb = lam.len();
    // all nb columns at once, stored row by row
    let phi_rows: Vec<f64> = (0..n * nb).map(|k| phi[(k / nb, k % nb)]).collect();
    let (mut cphi, mut ctphi, mut tmp) = (vec![0.0; n * nb], vec![0.0; n * nb], vec![0.0; n * nb]);
    g.mul_rows(&phi_rows, &mut cphi, nb, false);
    g.mul_rows(&phi_rows, &mut ctphi, nb, true);
    match &model.inv.damping {
        DampingTerm::None => {}
        DampingTerm::Matrix(d) => {
            d.mul_rows(&phi_rows, &mut tmp, nb, false);
            cphi.iter_mut().zip(&tmp).for_each(|(a, b)| *a += b);
            d.mul_rows(&phi_rows, &mut tmp, nb, true);
            ctphi.iter_mut().zip(&tmp).for_each(|(a, b)| *a += b);
        }
        DampingTerm::LowRank(d) => {
            // symmetric: D Φ = Dᵀ Φ
            let dphi = d.mul_mat(phi.as_ref());
            for k in 0..n * nb {
                cphi[k] += dphi[(k / nb, k % nb)];
                ctphi[k] += dphi[(k / nb, k % nb)];
            }
        }
        DampingTerm::Unavailable(_) => {}
    }
    let view = |v: &[f64]| faer::MatRef::from_row_major_slice(v, n, nb).to_owned();
    let c_phi = view(&cphi);
    let chat = phi.transpose() * &c_phi;
    k_factor.solve_rows(&mut cphi, nb); // K⁻¹ C Φ
    let wy = view(&ctphi).transpose() * view(&cphi);
    let mr = Mat::from_fn(nb, nb, |i, k| {
        let back: f64 = (0..nb).map(|t| chat[(i, t)] * chat[(t, k)] / lam[t]).sum();
        (if i == k { 1.0 } else { 0.0 }) - (wy[(i, k)] - back)
    });
    (chat, mr)
}

/// The gyroscopic/damped stage on a basis of undamped modes: `lam` the eigenvalues of the
/// basis, `phi` its shapes (n × nb), Ĉ = Φᵀ(G + D)Φ, `mr` = I + ΔM the basis mass with the
/// quasi-static correction for the truncated modes. Returns the `count` lowest modes.
#[allow(clippy::too_many_arguments)]
fn gyroscopic_stage(
    model: &FfrModel,
    lam: &[f64],
    phi: faer::MatRef<'_, f64>,
    chat: &Mat<f64>,
    mr: &Mat<f64>,
    undamped: bool,
    count: usize,
) -> Result<Vec<Mode>, ModalError> {
    let n = phi.nrows();
    let nb = phi.ncols();
    let scale: f64 = lam[..nb].iter().map(|l| l.abs()).fold(0.0, f64::max).sqrt().max(1e-300);
    let coupled = (0..nb).any(|i| (0..nb).any(|j| chat[(i, j)].abs() > 1e-13 * scale));
    // candidates: (eigenvalue, natural frequency ω_n (rad/s), damping ratio, η)
    let mut raw: Vec<StageMode> = Vec::new();
    if !coupled {
        for i in 0..nb {
            let mut eta = vec![c64::new(0.0, 0.0); nb];
            eta[i] = c64::new(1.0, 0.0);
            if lam[i] >= 0.0 {
                raw.push((c64::new(0.0, lam[i].sqrt()), lam[i].sqrt(), 0.0, eta));
            } else {
                raw.push((c64::new((-lam[i]).sqrt(), 0.0), (-lam[i]).sqrt(), -1.0, eta));
            }
        }
    } else if undamped && lam[..nb].iter().all(|l| *l > 1e-12 * scale * scale) {
        raw = conservative_gyroscopic(&lam[..nb], chat, mr)?;
    } else {
        // Balanced state u = d η, v = η̇ with dᵢ = sqrt|λᵢ| (all entries of the order of the
        // frequencies, which the QR iteration needs far fewer sweeps for):
        // u̇ = d v,  v̇ = −M_r⁻¹ (Λ d⁻¹ u + Ĉ v).
        let floor = 1e-12 * scale;
        let d: Vec<f64> = lam[..nb].iter().map(|l| l.abs().sqrt().max(floor)).collect();
        let rhs = Mat::from_fn(nb, 2 * nb, |i, j| {
            if j < nb {
                if i == j {
                    lam[j] / d[j]
                } else {
                    0.0
                }
            } else {
                chat[(i, j - nb)]
            }
        });
        let minv_rhs = mr.partial_piv_lu().solve(&rhs);
        let a = Mat::from_fn(2 * nb, 2 * nb, |i, j| match (i < nb, j < nb) {
            (true, true) => 0.0,
            (true, false) => {
                if j - nb == i {
                    d[i]
                } else {
                    0.0
                }
            }
            (false, _) => -minv_rhs[(i - nb, j)],
        });
        let eig = a.eigen().map_err(|_| ModalError::NoConvergence)?;
        let s_all = eig.S();
        let u = eig.U();
        let tol = 1e-9 * scale;
        let mut real_ones: Vec<(f64, Vec<c64>)> = Vec::new();
        for idx in 0..2 * nb {
            let s = s_all[idx];
            let eta: Vec<c64> = (0..nb).map(|r| u[(r, idx)] / d[r]).collect();
            if s.im > tol {
                raw.push((s, s.norm(), -s.re / s.norm(), eta));
            } else if s.im.abs() <= tol {
                real_ones.push((s.re, eta));
            }
        }
        // Real eigenvalues: a zero-frequency (double root), overdamped or divergent mode
        // gives two of them with parallel η; pair those, keep the rest single.
        let cosine = |a: &[c64], b: &[c64]| {
            let d: c64 = a.iter().zip(b).map(|(x, y)| x.conj() * y).sum();
            let na: f64 = a.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
            let nb_: f64 = b.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
            d.norm() / (na * nb_).max(f64::MIN_POSITIVE)
        };
        let mut used = vec![false; real_ones.len()];
        for i in 0..real_ones.len() {
            if used[i] {
                continue;
            }
            used[i] = true;
            let partner = (i + 1..real_ones.len())
                .filter(|&j| !used[j])
                .max_by(|&x, &y| cosine(&real_ones[i].1, &real_ones[x].1).total_cmp(&cosine(&real_ones[i].1, &real_ones[y].1)));
            let s1 = real_ones[i].0;
            match partner.filter(|&j| cosine(&real_ones[i].1, &real_ones[j].1) > 0.95) {
                Some(j) => {
                    used[j] = true;
                    let s2 = real_ones[j].0;
                    let p = s1 * s2;
                    let wn = p.abs().sqrt();
                    let zeta = if p > 0.0 {
                        -(s1 + s2) / (2.0 * wn)
                    } else if p < 0.0 {
                        -1.0
                    } else {
                        0.0
                    };
                    // shape of the slower root
                    let (s, eta) = if s1.abs() <= s2.abs() { (s1, real_ones[i].1.clone()) } else { (s2, real_ones[j].1.clone()) };
                    raw.push((c64::new(s, 0.0), wn, zeta, eta));
                }
                None => raw.push((c64::new(s1, 0.0), s1.abs(), if s1 > 0.0 { -1.0 } else { 1.0 }, real_ones[i].1.clone())),
            }
        }
    }
    // lowest natural frequency first
    raw.sort_by(|a, b| a.1.total_cmp(&b.1));
    raw.truncate(count.min(raw.len()));
    // shapes Φ η of all modes at once, real and imaginary parts as two real products
    let m_out = raw.len();
    let eta_re = Mat::<f64>::from_fn(nb, m_out, |j, c| raw[c].3[j].re);
    let eta_im = Mat::<f64>::from_fn(nb, m_out, |j, c| raw[c].3[j].im);
    let (sh_re, sh_im) = (phi * &eta_re, phi * &eta_im);
    let modes: Vec<Mode> = raw
        .into_iter()
        .enumerate()
        .map(|(c, (s, wn, damping_ratio, _))| {
            let mut shape: Vec<c64> = (0..n).map(|r| c64::new(sh_re[(r, c)], sh_im[(r, c)])).collect();
            let (imax, _) = shape.iter().enumerate().fold((0, 0.0), |a, (i, z)| if z.norm() > a.1 { (i, z.norm()) } else { a });
            let piv = shape[imax];
            if piv.norm() > 0.0 {
                shape.iter_mut().for_each(|z| *z /= piv);
            }
            let fr = fractions(model, &shape);
            Mode {
                frequency_hz: s.im.abs() / (2.0 * std::f64::consts::PI),
                natural_hz: wn / (2.0 * std::f64::consts::PI),
                damping_ratio,
                eigenvalue: s,
                shape,
                fractions: fr,
                kind: fr.kind(),
            }
        })
        .collect();
    Ok(modes)
}

/// The undamped gyroscopic problem (I + ΔM) η̈ + Ĝ η̇ + Λ η = 0 with Ĝ skew, Λ > 0 and
/// I + ΔM = L Lᵀ positive definite (a conservative rotating blade): with D = √Λ, the state
/// u = D η, v = Lᵀ η̇ obeys ż = A z with
/// A = [[0, D L⁻ᵀ], [−L⁻¹ D, −L⁻¹ Ĝ L⁻ᵀ]] real skew-symmetric, whose eigenvalues are ±iμ.
///
/// −A² is symmetric positive semi-definite with every μ² twice, and each of its eigenspaces
/// is invariant under A (A commutes with A²). So one real symmetric eigen-decomposition of
/// −A² (several times cheaper than the complex Hermitian one of −iA, twice the size in real
/// terms) gives the spaces, and A restricted to each (2 × 2 for a simple μ:
/// [[0, −μ], [μ, 0]] in its basis v₀, v₁, eigenvector v₀ − i v₁) gives μ and the complex
/// shape exactly. Nearly equal μ² are grouped and resolved together by a small Hermitian
/// solve, so crossing modes are not mixed.
/// One mode of the gyroscopic stage: eigenvalue, frequency, damping ratio, shape.
type StageMode = (c64, f64, f64, Vec<c64>);

fn conservative_gyroscopic(lam: &[f64], g: &Mat<f64>, mr: &Mat<f64>) -> Result<Vec<StageMode>, ModalError> {
    let nb = lam.len();
    let ms = Mat::from_fn(nb, nb, |i, j| 0.5 * (mr[(i, j)] + mr[(j, i)]));
    let llt = ms.llt(Side::Lower).map_err(|_| ModalError::MassNotPositive)?;
    let l = llt.L();
    let d: Vec<f64> = lam.iter().map(|x| x.max(0.0).sqrt()).collect();
    // B = L⁻¹ D (lower triangular solve on a diagonal), G' = L⁻¹ Ĝ L⁻ᵀ = L⁻¹ (L⁻¹ Ĝᵀ)ᵀ
    let mut b = Mat::<f64>::from_fn(nb, nb, |i, j| if i == j { d[i] } else { 0.0 });
    solve_lower_triangular_in_place(l, b.as_mut(), Par::Seq);
    let mut x = g.transpose().to_owned();
    solve_lower_triangular_in_place(l, x.as_mut(), Par::Seq);
    let mut gp = x.transpose().to_owned();
    solve_lower_triangular_in_place(l, gp.as_mut(), Par::Seq);
    let a = Mat::<f64>::from_fn(2 * nb, 2 * nb, |i, j| match (i < nb, j < nb) {
        (true, true) => 0.0,
        (true, false) => b[(j - nb, i)],
        (false, true) => -b[(i - nb, j)],
        (false, false) => -0.5 * (gp[(i - nb, j - nb)] - gp[(j - nb, i - nb)]),
    });
    let a2 = &a * &a;
    let neg_a2 = Mat::from_fn(2 * nb, 2 * nb, |i, j| -0.5 * (a2[(i, j)] + a2[(j, i)]));
    let se = neg_a2.self_adjoint_eigen(Side::Lower).map_err(|_| ModalError::NoConvergence)?;
    let v = se.U();
    let mu2 = se.S();
    let top = mu2[2 * nb - 1].max(f64::MIN_POSITIVE);
    let scale = d.iter().fold(0.0f64, |m, x| m.max(*x));
    // (μ, z) pairs with A z = iμ z, μ > 0
    let mut found: Vec<(f64, Vec<c64>)> = Vec::with_capacity(nb);
    let av = &a * v;
    let mut i = 0;
    while i < 2 * nb {
        let mut j = i + 1;
        while j < 2 * nb && mu2[j] - mu2[j - 1] <= 1e-8 * top {
            j += 1;
        }
        if j - i == 2 {
            // w = v₁ᵀ A v₀
            let w: f64 = (0..2 * nb).map(|r| v[(r, i + 1)] * av[(r, i)]).sum();
            let sgn = if w > 0.0 { -1.0 } else { 1.0 };
            let z: Vec<c64> = (0..2 * nb).map(|r| c64::new(v[(r, i)], sgn * v[(r, i + 1)])).collect();
            found.push((w.abs(), z));
        } else {
            let vc = v.subcols(i, j - i);
            let ac = vc.transpose() * &a * vc;
            let h = Mat::<c64>::from_fn(j - i, j - i, |r, c| c64::new(0.0, -0.5 * (ac[(r, c)] - ac[(c, r)])));
            let he = h.self_adjoint_eigen(Side::Lower).map_err(|_| ModalError::NoConvergence)?;
            for k in 0..j - i {
                let mu = he.S()[k].re;
                if mu > 0.0 {
                    let z: Vec<c64> = (0..2 * nb).map(|r| (0..j - i).map(|c| he.U()[(c, k)] * vc[(r, c)]).sum()).collect();
                    found.push((mu, z));
                }
            }
        }
        i = j;
    }
    let mut out = Vec::with_capacity(found.len());
    for (mu, z) in found {
        if mu <= 1e-9 * scale {
            continue;
        }
        // η = D⁻¹ u
        let eta: Vec<c64> = (0..nb).map(|r| z[r] / d[r].max(f64::MIN_POSITIVE)).collect();
        out.push((c64::new(0.0, mu), mu, 0.0, eta));
    }
    Ok(out)
}
