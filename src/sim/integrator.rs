//! The generalised-α integrator (Chung & Hulbert 1993) over any matrix storage.
//!
//! With spectral radius ρ∞ at infinite frequency: α_m = (2ρ∞ − 1)/(ρ∞ + 1),
//! α_f = ρ∞/(ρ∞ + 1), γ = ½ − α_m + α_f, β = ¼(1 − α_m + α_f)². The iteration matrix
//! S = (1 − α_m) M + (1 − α_f) γ h C + (1 − α_f) β h² K is factorised when h changes or the
//! motion and loads have drifted far enough from those of its factorisation to move it
//! ([`super::drift`]); K, C and f are formed exactly at every change, so the residual is
//! exact and the step solves for the change of acceleration from the last one (increment
//! form, the same step when S is current). A step does three matrix–vector products and one
//! solve in preallocated storage.
//!
//! The state (x, v, a) is kept apart from the scratch vectors, so that saving, restoring and
//! serialising a state touch nothing else. K, C and the steady load come from the one
//! evaluation of the invariants ([`Invariants`]); the integrator only holds their values.

use super::drift::{power_estimate, Drift, Sensitivity};
use super::soft::{Band, SoftModes};
use crate::linalg::{combine_into, tilde, Factor, Matrix, SingularPivot};
use crate::model::hub::N_FIELD_BASIS;
use crate::model::invariants::{DampingTerm, Invariants, MotionPieces};
use crate::model::HubMotion;
use nalgebra::Vector3;

/// Generalised-α coefficients.
#[derive(Clone, Copy, Debug)]
pub struct AlphaCoefficients {
    pub am: f64,
    pub af: f64,
    pub gamma: f64,
    pub beta: f64,
}

impl AlphaCoefficients {
    /// The weights of M, C and K in the iteration matrix S of step h:
    /// (1 − α_m, (1 − α_f) γ h, (1 − α_f) β h²).
    pub fn weights(&self, h: f64) -> (f64, f64, f64) {
        (1.0 - self.am, (1.0 - self.af) * self.gamma * h, (1.0 - self.af) * self.beta * h * h)
    }
    pub fn new(rho: f64) -> AlphaCoefficients {
        let am = (2.0 * rho - 1.0) / (rho + 1.0);
        let af = rho / (rho + 1.0);
        let gamma = 0.5 - am + af;
        AlphaCoefficients { am, af, gamma, beta: 0.25 * (1.0 - am + af).powi(2) }
    }
}

/// Coordinates x, their rates v and accelerations a.
#[derive(Clone, Debug, PartialEq)]
pub struct Coordinates {
    pub x: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
}

impl Coordinates {
    pub fn zeros(m: usize) -> Coordinates {
        Coordinates { x: vec![0.0; m], v: vec![0.0; m], a: vec![0.0; m] }
    }
    pub fn copy_from(&mut self, o: &Coordinates) {
        self.x.copy_from_slice(&o.x);
        self.v.copy_from_slice(&o.v);
        self.a.copy_from_slice(&o.a);
    }
}

/// Work vectors of a step.
#[derive(Clone, Debug)]
struct Scratch {
    r: Vec<f64>,
    t1: Vec<f64>,
    t2: Vec<f64>,
    /// The residual of a correction ([`Core::step`]).
    d: Vec<f64>,
}

/// The consistent acceleration of the outputs and the work vectors of its tangents, apart
/// from the state (the next step needs the algorithmic acceleration `state.a`).
#[derive(Clone, Debug)]
struct OutputScratch {
    a: Vec<f64>,
    t: Vec<f64>,
    /// r = f − C v − K x at the end of the last step, and M⁻¹ r.
    r_end: Vec<f64>,
    a_end: Vec<f64>,
}

/// The integrator over one storage type: the current K, C and loads, the factorisations,
/// the state and the scratch.
#[derive(Clone)]
pub struct Core<M, F> {
    pub m: usize,
    /// The pieces K and G are formed of; K_s + Σ lₗ K_load,l of the current station loads
    /// `loads` (empty where K does not depend on them); the current motion's field
    /// coefficients and ω.
    pieces: MotionPieces<M>,
    k_base: M,
    loads: Vec<f64>,
    coef: [f64; N_FIELD_BASIS],
    omega: Vector3<f64>,
    /// K of the motion and the station loads.
    k: M,
    c: M,
    s: M,
    lu: F,
    mass_lu: F,
    /// Steady load Q₀ of the current motion.
    f0: Vec<f64>,
    /// The station loads' part B loads, and the total load f = Q₀ + B loads.
    f_loads: Vec<f64>,
    f: Vec<f64>,
    pub state: Coordinates,
    /// A copy of the state to return to when a step fails.
    saved: Coordinates,
    scratch: Scratch,
    out: OutputScratch,
    /// What S was factorised for, and how far that may drift; `current`: neither K nor C
    /// has been formed since (S is exactly that of the step).
    drift: Drift,
    current: bool,
}

impl<M: Matrix, F: Factor<M>> Core<M, F> {
    /// Storage for the invariants `inv` of m coordinates, with M factorised.
    pub fn new(inv: &Invariants<M>, m: usize) -> Result<Self, SingularPivot> {
        let mut mass_lu = F::for_matrix(&inv.mass);
        mass_lu.factor_from(&inv.mass)?;
        Ok(Core {
            m,
            pieces: inv.motion_pieces(),
            k_base: inv.k_s.clone(),
            loads: vec![0.0; inv.k_load.len()],
            coef: [0.0; N_FIELD_BASIS],
            omega: Vector3::zeros(),
            k: inv.mass.zeros_like(),
            c: inv.mass.zeros_like(),
            s: inv.mass.zeros_like(),
            lu: F::for_matrix(&inv.mass),
            mass_lu,
            f0: vec![0.0; m],
            f_loads: vec![0.0; m],
            f: vec![0.0; m],
            state: Coordinates::zeros(m),
            saved: Coordinates::zeros(m),
            scratch: Scratch { r: vec![0.0; m], t1: vec![0.0; m], t2: vec![0.0; m], d: vec![0.0; m] },
            out: OutputScratch { a: vec![0.0; m], t: vec![0.0; m], r_end: vec![0.0; m], a_end: vec![0.0; m] },
            drift: Drift::new(inv.k_load.len()),
            current: false,
        })
    }

    /// Keeps a copy of the state (no allocation).
    pub fn save(&mut self) {
        self.saved.copy_from(&self.state);
    }

    /// Returns to the state of the last [`Self::save`].
    pub fn restore(&mut self) {
        self.state.copy_from(&self.saved);
    }

    /// C = G + D and the steady load Q₀ of a hub motion, and its field coefficients for K
    /// ([`Self::form_stiffness`]).
    pub fn set_motion(&mut self, inv: &Invariants<M>, motion: &HubMotion) {
        self.current = false;
        self.coef = motion.field().coefficients();
        self.omega = motion.omega;
        let g = &self.pieces.gyroscopic;
        let d = match &inv.damping {
            DampingTerm::Matrix(d) => (1.0, d),
            _ => (0.0, &inv.k_s),
        };
        self.c.set_combination(&[(motion.omega[0], &g[0]), (motion.omega[1], &g[1]), (motion.omega[2], &g[2]), d]);
        inv.steady_load_into(motion, &mut self.f0);
    }

    /// K_s with the steady stress of the packed station loads, Σ lₗ K_load,l (where K depends
    /// on them), the part of K the motion does not change.
    pub fn set_load_stiffness(&mut self, inv: &Invariants<M>, loads: impl Iterator<Item = f64>) {
        self.current = false;
        self.k_base.set_combination(&[(1.0, &inv.k_s)]);
        for ((l, kl), kept) in loads.zip(&inv.k_load).zip(self.loads.iter_mut()) {
            *kept = l;
            if l != 0.0 {
                self.k_base.axpy(l, kl);
            }
        }
    }

    /// K = K_s + Σ lₗ K_load,l + Σₖ cₖ Kₖ of the loads and motion as last set, in one pass.
    pub fn form_stiffness(&mut self) {
        self.current = false;
        let (base, field, coef) = (&self.k_base, &self.pieces.field, &self.coef);
        combine_into(self.k.entries_mut(), 1 + N_FIELD_BASIS, |t| {
            if t == 0 {
                (1.0, base.entries())
            } else {
                (coef[t - 1], field[t - 1].entries())
            }
        });
    }

    /// Whether S must be factorised for step h under the current K and C: by the drift
    /// tolerance while the motion moves from step to step (`moving`), at any change of K or C
    /// when it holds still (a change of the held loads, say), where S will serve many steps
    /// ([`super::drift`]).
    pub fn stale(&self, h: f64, tolerance: f64, moving: bool) -> bool {
        let exact = self.current && self.drift.h == Some(h);
        if exact || tolerance == 0.0 || !moving {
            return !exact;
        }
        self.drift.stale(h, tolerance, &self.coef, &self.omega, &self.loads)
    }

    /// Σ loadᵢ bᵢ for the load columns bᵢ (each m long, one after the other) and their
    /// values: the station loads' part of f, kept apart from Q₀, which the motion changes.
    pub fn set_loads(&mut self, columns: &[f64], loads: impl Iterator<Item = f64>) {
        self.f_loads.iter_mut().for_each(|x| *x = 0.0);
        crate::linalg::add_columns(&mut self.f_loads, columns, loads);
    }

    /// f = Q₀ + Σ loadᵢ bᵢ of the motion and loads as last set.
    pub fn total_load(&mut self) {
        for ((f, q), l) in self.f.iter_mut().zip(&self.f0).zip(&self.f_loads) {
            *f = q + l;
        }
    }

    /// No factorisation of S is valid any more (the next step factorises).
    pub fn invalidate(&mut self) {
        self.drift.h = None;
    }

    /// Factorises S for the step h under the current K and C and records what for.
    pub fn factor(&mut self, inv: &Invariants<M>, p: &AlphaCoefficients, h: f64) -> Result<(), SingularPivot> {
        self.drift.h = None;
        self.factor_only(inv, p, h)?;
        self.drift.record(h, &self.coef, &self.omega, &self.loads);
        self.current = true;
        Ok(())
    }

    fn factor_only(&mut self, inv: &Invariants<M>, p: &AlphaCoefficients, h: f64) -> Result<(), SingularPivot> {
        let (wm, wc, wk) = p.weights(h);
        let terms = [(wm, &inv.mass), (wc, &self.c), (wk, &self.k)];
        self.s.set_combination(&terms);
        self.lu.factor_from(&self.s)
    }

    /// Estimates every piece's sensitivity νₚ ≈ ‖S⁻¹ sₚ Xₚ‖ with S of the motion `reference`,
    /// no station loads and step h ([`super::drift`]): once, at set-up, so that when S is
    /// factorised again depends on the run's inputs alone. Leaves no factorisation valid
    /// and K, C, f to be assembled again.
    pub fn estimate_sensitivity(
        &mut self,
        inv: &Invariants<M>,
        p: &AlphaCoefficients,
        h: f64,
        reference: &HubMotion,
    ) -> Result<(), SingularPivot> {
        self.set_motion(inv, reference);
        self.set_load_stiffness(inv, std::iter::repeat(0.0));
        self.form_stiffness();
        self.factor_only(inv, p, h)?;
        let (_, sg, sk) = p.weights(h);
        let (y, work, lu) = (&mut self.scratch.t1, &mut self.scratch.t2, &self.lu);
        let mut nu = |x: &M, s: f64| {
            s * power_estimate(y, |y| {
                x.mul_vec(y, work);
                lu.solve_in_place(work);
                y.copy_from_slice(work);
            })
        };
        let mut field = [0.0; N_FIELD_BASIS];
        for (f, x) in field.iter_mut().zip(&self.pieces.field) {
            *f = nu(x, sk);
        }
        let mut gyroscopic = [0.0; 3];
        for (g, x) in gyroscopic.iter_mut().zip(&self.pieces.gyroscopic) {
            *g = nu(x, sg);
        }
        self.drift.sensitivity = Some(Sensitivity { field, gyroscopic });
        self.drift.h = None;
        Ok(())
    }

    /// x = K⁻¹ f, v = 0: the steady deflection under the current loads (the factor of S is
    /// left as it was).
    pub fn steady(&mut self) -> Result<(), SingularPivot> {
        let mut lu = self.lu.clone();
        lu.factor_from(&self.k)?;
        self.state.x.copy_from_slice(&self.f);
        lu.solve_in_place(&mut self.state.x);
        self.state.v.iter_mut().for_each(|x| *x = 0.0);
        Ok(())
    }

    /// a = M⁻¹ (f − C v − K x).
    pub fn consistent_acceleration(&mut self) {
        Self::residual(&self.k, &self.c, &self.f, &self.state, &mut self.scratch, &mut self.out.t);
        self.state.a.copy_from_slice(&self.out.t);
        self.mass_lu.solve_in_place(&mut self.state.a);
    }

    /// r = f − C v − K x under the current K, C and f, into `r` (no allocation).
    fn residual(k: &M, c: &M, f: &[f64], st: &Coordinates, sc: &mut Scratch, r: &mut [f64]) {
        k.mul_vec(&st.x, &mut sc.t1);
        c.mul_vec(&st.v, &mut sc.t2);
        for i in 0..r.len() {
            r[i] = f[i] - sc.t1[i] - sc.t2[i];
        }
    }

    /// Keeps the residual r of the current K, C and f (those of the inputs the state now
    /// stands at: the end of a step) and the acceleration of the outputs there: consistent
    /// with r in the soft modes, the integrator's own in the others,
    /// a_end = a + Φ_s Φ_sᵀ (r − M a) (all modes soft: M⁻¹ r). A stiff mode (ω h ≫ 1) is
    /// quasi-static in the integrator (its algorithmic acceleration ~ Δf / (ω h)²) but rings
    /// at −ρ∞ per step about its equilibrium, which M⁻¹ (f − K x) amplifies by ω²: in the loads
    /// that ringing is an inertia handed back to a master one step late ([`SoftModes`]).
    pub fn mark_end(&mut self, inv: &Invariants<M>, soft: &mut SoftModes) {
        let o = &mut self.out;
        Self::residual(&self.k, &self.c, &self.f, &self.state, &mut self.scratch, &mut o.r_end);
        inv.mass.mul_vec(&self.state.a, &mut o.t);
        o.t.iter_mut().zip(&o.r_end).for_each(|(t, r)| *t = r - *t);
        o.a_end.copy_from_slice(&self.state.a);
        soft.add_projection(Band::End, &o.t, &mut o.a_end);
    }

    /// The acceleration of the outputs (docs/theory.md §9). At the inputs of the step's end
    /// (`at_end`) the one kept by [`Self::mark_end`]: in the modes the step resolves the
    /// consistent one, M⁻¹ (f − C v − K x) (the generalised-α algorithmic acceleration lags the
    /// communication point by (α_f − α_m) h and overshoots a jump of the load by 1/(1 − α_m)).
    /// At other inputs (set since, K, C and f assembled for them) the change of the residual
    /// answered by the soft modes only: a_end + Φ_f Φ_fᵀ (r − r_end) ([`SoftModes`]). Read it
    /// with [`Self::consistent`]; no allocation.
    pub fn output_acceleration(&mut self, soft: &mut SoftModes, at_end: bool) {
        let o = &mut self.out;
        o.a.copy_from_slice(&o.a_end);
        if !at_end {
            Self::residual(&self.k, &self.c, &self.f, &self.state, &mut self.scratch, &mut o.t);
            o.t.iter_mut().zip(&o.r_end).for_each(|(t, r)| *t -= r);
            soft.add_projection(Band::Feedthrough, &o.t, &mut o.a);
        }
    }

    /// The last [`Self::output_acceleration`].
    pub fn consistent(&self) -> &[f64] {
        &self.out.a
    }

    /// The change of the outputs' acceleration at the current state for a change of the
    /// motion's field coefficients `dc`, of the angular velocity `dw` and of the packed station
    /// loads `dl` (load columns `columns`, as [`Self::set_loads`]):
    /// da = M⁻¹ (Σ dc_b (Q_b − K'_b x) − G(dω) v + Σ dl_i (b_i − K_load,i x)), K'_b = K_geo,b (+ P_ij
    /// for the entries of Ã): exact, the consistent acceleration being affine in (c, ω, l). Into
    /// `da`, answered by the soft modes as [`Self::output_acceleration`]; no allocation.
    #[allow(clippy::too_many_arguments)]
    pub fn acceleration_tangent(
        &mut self,
        soft: &mut SoftModes,
        inv: &Invariants<M>,
        columns: &[f64],
        dc: &[f64; N_FIELD_BASIS],
        dw: &Vector3<f64>,
        dl: &[f64],
        da: &mut [f64],
    ) {
        let (st, o) = (&self.state, &mut self.out);
        da.iter_mut().for_each(|x| *x = 0.0);
        let m = self.m;
        let mut sub = |mat: &M, y: &[f64], scale: f64, da: &mut [f64]| {
            mat.mul_vec(y, &mut o.t);
            da.iter_mut().zip(&o.t).for_each(|(d, t)| *d -= scale * t);
        };
        for (b, &cb) in dc.iter().enumerate() {
            if cb == 0.0 {
                continue;
            }
            da.iter_mut().zip(&inv.q_field[b]).for_each(|(d, q)| *d += cb * q);
            sub(&inv.k_geo[b], &st.x, cb, da);
            if b >= 3 {
                sub(&inv.p[b - 3], &st.x, cb, da);
            }
        }
        let w = tilde(dw);
        for i in 0..3 {
            for j in 0..3 {
                if w[(i, j)] != 0.0 {
                    sub(&inv.p[3 * i + j], &st.v, 2.0 * w[(i, j)], da);
                }
            }
        }
        for (i, &l) in dl.iter().enumerate() {
            if l == 0.0 {
                continue;
            }
            da.iter_mut().zip(&columns[i * m..(i + 1) * m]).for_each(|(d, b)| *d += l * b);
            if let Some(kl) = inv.k_load.get(i) {
                sub(kl, &st.x, l, da);
            }
        }
        o.t.copy_from_slice(da);
        da.iter_mut().for_each(|x| *x = 0.0);
        soft.add_projection(Band::Feedthrough, &o.t, da);
    }

    /// One step of length h (S factorised for h, perhaps at an earlier motion).
    ///
    /// In increment form: with the predictor a⁺ = a the generalised-α balance at the step's
    /// α points, R = f − M a − C v_α − K x_α with x_α = x + (1 − α_f)(h v + ½ h² a) and
    /// v_α = v + (1 − α_f) h a, is exact, and a⁺ = a + S⁻¹ R (the balance is linear in a⁺, so
    /// with S current this is the step itself).
    pub fn step(&mut self, inv: &Invariants<M>, p: &AlphaCoefficients, h: f64) {
        let (af, g, b) = (p.af, p.gamma, p.beta);
        let (st, sc) = (&mut self.state, &mut self.scratch);
        for i in 0..self.m {
            sc.t1[i] = st.x[i] + (1.0 - af) * (h * st.v[i] + 0.5 * h * h * st.a[i]);
            sc.t2[i] = st.v[i] + (1.0 - af) * h * st.a[i];
        }
        self.k.mul_vec(&sc.t1, &mut sc.r);
        sc.t1.copy_from_slice(&sc.r);
        self.c.mul_vec(&sc.t2, &mut sc.r);
        for i in 0..self.m {
            sc.t1[i] += sc.r[i];
        }
        inv.mass.mul_vec(&st.a, &mut sc.r);
        for i in 0..self.m {
            sc.r[i] = self.f[i] - sc.r[i] - sc.t1[i];
        }
        if !self.current {
            sc.d.copy_from_slice(&sc.r);
        }
        self.lu.solve_in_place(&mut sc.r);
        if !self.current {
            // S₀ is not S: one modified-Newton correction, Δ += S₀⁻¹ (R − S Δ), which
            // takes the unsatisfied balance from δS Δ to δS S₀⁻¹ δS Δ
            let (wm, wc, wk) = p.weights(h);
            inv.mass.mul_vec(&sc.r, &mut sc.t1);
            self.c.mul_vec(&sc.r, &mut sc.t2);
            for i in 0..self.m {
                sc.d[i] -= wm * sc.t1[i] + wc * sc.t2[i];
            }
            self.k.mul_vec(&sc.r, &mut sc.t1);
            for i in 0..self.m {
                sc.d[i] -= wk * sc.t1[i];
            }
            self.lu.solve_in_place(&mut sc.d);
            sc.r.iter_mut().zip(&sc.d).for_each(|(r, d)| *r += d);
        }
        for i in 0..self.m {
            let an = st.a[i] + sc.r[i];
            st.x[i] += h * st.v[i] + h * h * ((0.5 - b) * st.a[i] + b * an);
            st.v[i] += h * ((1.0 - g) * st.a[i] + g * an);
            st.a[i] = an;
        }
    }
}
