//! Time integration of the flexible DOFs under prescribed hub motion and aero loads.
//!
//! Generalised-α (Chung & Hulbert 1993) with spectral radius ρ∞ at infinite frequency:
//! α_m = (2ρ∞ − 1)/(ρ∞ + 1), α_f = ρ∞/(ρ∞ + 1), γ = ½ − α_m + α_f, β = ¼(1 − α_m + α_f)².
//! Inputs are held constant over a communication step (zero-order hold), so K, C and the
//! load are assembled once per communication step from the precomputed invariants; the
//! step is cut into equal internal steps h ≤ h_max that land exactly on its end, and the
//! iteration matrix S = (1 − α_m) M + (1 − α_f) γ h C + (1 − α_f) β h² K is factorised only
//! when the hub motion or h changes. An internal step does three matrix–vector products and
//! one solve, all in preallocated storage: no allocation.
//!
//! Two forms share the code: nodal (band matrices of all free DOFs) and modal (q = Φ η with
//! the first N undamped modes at a reference speed; dense N × N). Root loads use the force
//! summation (external loads minus the inertial resultant), which stays right with few modes.

use super::aero::AeroModel;
use super::band::{Band, BandLu, SingularPivot};
use super::blade::Blade;
use super::dense::{Dense, DenseLu};
use super::ffr::{DampingMatrix, FfrModel, HubMotion, ModelOptions};
use super::outputs::{project, OutputMap};
use super::section::{tilde, N_FIELD_BASIS};
use nalgebra::Vector3;

/// Nodal or modal equations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Form {
    Nodal,
    /// The first `modes` undamped modes at `reference_speed` (rad/s).
    Modal { modes: usize, reference_speed: f64 },
}

/// State at the start time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InitialState {
    /// q = q̇ = 0.
    Rest,
    /// The steady deflection under the initial inputs, q̇ = 0 (no ringing at nominal speed).
    Steady,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicsOptions {
    /// Spectral radius at infinite frequency, 0 ≤ ρ∞ ≤ 1 (1: no numerical damping).
    pub rho_inf: f64,
    /// Largest internal step (s).
    pub h_max: f64,
    pub form: Form,
    pub initial: InitialState,
    pub model: ModelOptions,
}

impl Default for DynamicsOptions {
    fn default() -> Self {
        DynamicsOptions { rho_inf: 0.8, h_max: 1e-3, form: Form::Nodal, initial: InitialState::Rest, model: ModelOptions::default() }
    }
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    #[error("rho_inf must be in [0, 1], got {0}")]
    RhoInf(f64),
    #[error("the internal step h_max must be positive and finite, got {0} s")]
    Step(f64),
    #[error("the modal form needs between 1 and {max} modes, got {got}")]
    Modes { got: usize, max: usize },
    #[error("modal damping in the nodal form is not supported: use the modal form or stiffness-proportional damping")]
    ModalDampingNodal,
    #[error("communication step must be positive and finite, got {0} s")]
    CommunicationStep(f64),
    #[error("an input is not finite: {0}")]
    Input(String),
    #[error("the step diverged (state no longer finite or beyond {limit:e}) at t = {time} s")]
    Diverged { time: f64, limit: f64 },
    #[error("singular system: {0}")]
    Singular(#[from] SingularPivot),
    #[error("modal analysis at the reference speed failed: {0}")]
    Modal(String),
}

/// Inputs over one communication step.
#[derive(Clone, Debug, PartialEq)]
pub struct Inputs {
    pub motion: HubMotion,
    /// Per aero station: force per length (N/m), root frame.
    pub aero_force: Vec<Vector3<f64>>,
    /// Per aero station: moment per length (N·m/m), root frame.
    pub aero_moment: Vec<Vector3<f64>>,
}

impl Inputs {
    pub fn new(stations: usize, motion: HubMotion) -> Inputs {
        Inputs { motion, aero_force: vec![Vector3::zeros(); stations], aero_moment: vec![Vector3::zeros(); stations] }
    }
    /// Copies another set of inputs of the same size in place (no allocation).
    pub fn copy_from(&mut self, o: &Inputs) {
        self.motion = o.motion;
        self.aero_force.copy_from_slice(&o.aero_force);
        self.aero_moment.copy_from_slice(&o.aero_moment);
    }

    /// Refuses non-finite hub motion or loads.
    pub fn check(&self) -> Result<(), DynamicsError> {
        let m = &self.motion;
        for (name, v) in [("hub.omega", m.omega), ("hub.omega_dot", m.omega_dot), ("hub.acc", m.acc), ("hub.gravity", m.gravity)] {
            if !v.iter().all(|x| x.is_finite()) {
                return Err(DynamicsError::Input(name.into()));
            }
        }
        for (i, (f, mm)) in self.aero_force.iter().zip(&self.aero_moment).enumerate() {
            if !f.iter().chain(mm.iter()).all(|x| x.is_finite()) {
                return Err(DynamicsError::Input(format!("aero[{}]", i + 1)));
            }
        }
        Ok(())
    }
}

/// Outputs at the current time.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Outputs {
    /// Force the blade exerts on the hub at the root (N), root frame.
    pub root_force: Vector3<f64>,
    /// Moment the blade exerts on the hub about the root origin (N·m), root frame.
    pub root_moment: Vector3<f64>,
    /// Tip displacement (m) and rotation (rad).
    pub tip_disp: Vector3<f64>,
    pub tip_rot: Vector3<f64>,
    /// Per aero station: load-point displacement (m), velocity (m/s), rotation (rad).
    pub aero_disp: Vec<Vector3<f64>>,
    pub aero_vel: Vec<Vector3<f64>>,
    pub aero_rot: Vec<Vector3<f64>>,
}

impl Outputs {
    pub fn new(stations: usize) -> Outputs {
        Outputs { aero_disp: vec![Vector3::zeros(); stations], aero_vel: vec![Vector3::zeros(); stations], aero_rot: vec![Vector3::zeros(); stations], ..Default::default() }
    }
}

/// Matrix storage the integrator works with.
trait Matrix: Clone {
    fn combine(&mut self, terms: &[(f64, &Self)]);
    fn apply(&self, x: &[f64], y: &mut [f64]);
}
trait Factor<M> {
    fn factor_from(&mut self, a: &M) -> Result<(), SingularPivot>;
    fn solve_in_place(&self, x: &mut [f64]);
}
impl Matrix for Band {
    fn combine(&mut self, t: &[(f64, &Self)]) {
        self.set_combination(t)
    }
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        self.mul_vec(x, y)
    }
}
impl Factor<Band> for BandLu {
    fn factor_from(&mut self, a: &Band) -> Result<(), SingularPivot> {
        self.factor(a)
    }
    fn solve_in_place(&self, x: &mut [f64]) {
        self.solve(x)
    }
}
impl Matrix for Dense {
    fn combine(&mut self, t: &[(f64, &Self)]) {
        self.set_combination(t)
    }
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        self.mul_vec(x, y)
    }
}
impl Factor<Dense> for DenseLu {
    fn factor_from(&mut self, a: &Dense) -> Result<(), SingularPivot> {
        self.factor(a)
    }
    fn solve_in_place(&self, x: &mut [f64]) {
        self.solve(x)
    }
}

/// The invariants in the integrator's coordinates (nodal q or modal η).
#[derive(Clone)]
struct Invariants<M> {
    mass: M,
    k_s: M,
    p: Vec<M>,
    k_geo: Vec<M>,
    damping: Option<M>,
    q_field: Vec<Vec<f64>>,
    /// Aero projection (m × 6N, column-major).
    b: Vec<f64>,
}

/// Generalised-α core over one storage type.
#[derive(Clone)]
struct Core<M, F> {
    inv: Invariants<M>,
    m: usize,
    k: M,
    c: M,
    s: M,
    lu: F,
    mass_lu: F,
    /// Steady load Q₀ of the current motion.
    f0: Vec<f64>,
    /// Total load f = Q₀ + B loads.
    f: Vec<f64>,
    x: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    r: Vec<f64>,
    t1: Vec<f64>,
    t2: Vec<f64>,
    saved: (Vec<f64>, Vec<f64>, Vec<f64>),
}

#[derive(Clone, Copy, Debug)]
struct Params {
    am: f64,
    af: f64,
    gamma: f64,
    beta: f64,
}

impl Params {
    fn new(rho: f64) -> Params {
        let am = (2.0 * rho - 1.0) / (rho + 1.0);
        let af = rho / (rho + 1.0);
        let gamma = 0.5 - am + af;
        Params { am, af, gamma, beta: 0.25 * (1.0 - am + af).powi(2) }
    }
}

impl<M: Matrix, F: Factor<M> + Clone> Core<M, F> {
    /// K, C and the steady load Q₀ of a hub motion.
    fn set_motion(&mut self, motion: &HubMotion) {
        let field = motion.field();
        let c = field.coefficients();
        let w = tilde(&motion.omega);
        // K = K_s + Σ cₖ K_geo,k + Σ Ãᵢⱼ Pᵢⱼ
        let mut terms: [(f64, &M); 1 + N_FIELD_BASIS + 9] = [(1.0, &self.inv.k_s); 1 + N_FIELD_BASIS + 9];
        for k in 0..N_FIELD_BASIS {
            terms[1 + k] = (c[k], &self.inv.k_geo[k]);
        }
        for i in 0..3 {
            for j in 0..3 {
                terms[1 + N_FIELD_BASIS + 3 * i + j] = (field.a[(i, j)], &self.inv.p[3 * i + j]);
            }
        }
        self.k.combine(&terms);
        let mut gt: [(f64, &M); 10] = [(0.0, &self.inv.k_s); 10];
        for i in 0..3 {
            for j in 0..3 {
                gt[3 * i + j] = (2.0 * w[(i, j)], &self.inv.p[3 * i + j]);
            }
        }
        if let Some(d) = &self.inv.damping {
            gt[9] = (1.0, d);
        }
        self.c.combine(&gt);
        self.f0.iter_mut().for_each(|x| *x = 0.0);
        for (k, ck) in c.iter().enumerate() {
            if *ck != 0.0 {
                for (x, q) in self.f0.iter_mut().zip(&self.inv.q_field[k]) {
                    *x += ck * q;
                }
            }
        }
    }

    /// f = Q₀ + B loads.
    fn set_loads(&mut self, loads: &[f64]) {
        self.f.copy_from_slice(&self.f0);
        let m = self.m;
        for (col, l) in loads.iter().enumerate() {
            if *l != 0.0 {
                for (x, b) in self.f.iter_mut().zip(&self.inv.b[col * m..(col + 1) * m]) {
                    *x += l * b;
                }
            }
        }
    }

    fn factor(&mut self, p: &Params, h: f64) -> Result<(), SingularPivot> {
        let terms = [(1.0 - p.am, &self.inv.mass), ((1.0 - p.af) * p.gamma * h, &self.c), ((1.0 - p.af) * p.beta * h * h, &self.k)];
        self.s.combine(&terms);
        self.lu.factor_from(&self.s)
    }

    /// a = M⁻¹ (f − C v − K x).
    fn consistent_acceleration(&mut self) {
        self.k.apply(&self.x, &mut self.t1);
        self.c.apply(&self.v, &mut self.t2);
        for i in 0..self.m {
            self.a[i] = self.f[i] - self.t1[i] - self.t2[i];
        }
        self.mass_lu.solve_in_place(&mut self.a);
    }

    fn step(&mut self, p: &Params, h: f64) {
        let (am, af, g, b) = (p.am, p.af, p.gamma, p.beta);
        // x̃ = x + (1 − α_f)(h v + h²(½ − β) a), ṽ = v + (1 − α_f) h (1 − γ) a
        for i in 0..self.m {
            self.t1[i] = self.x[i] + (1.0 - af) * (h * self.v[i] + h * h * (0.5 - b) * self.a[i]);
            self.t2[i] = self.v[i] + (1.0 - af) * h * (1.0 - g) * self.a[i];
        }
        // r = f − α_m M a − C ṽ − K x̃
        self.k.apply(&self.t1, &mut self.r);
        for i in 0..self.m {
            self.t1[i] = self.r[i];
        }
        self.c.apply(&self.t2, &mut self.r);
        for i in 0..self.m {
            self.t1[i] += self.r[i];
        }
        self.inv.mass.apply(&self.a, &mut self.r);
        for i in 0..self.m {
            self.r[i] = self.f[i] - am * self.r[i] - self.t1[i];
        }
        self.lu.solve_in_place(&mut self.r);
        for i in 0..self.m {
            let an = self.r[i];
            self.x[i] += h * self.v[i] + h * h * ((0.5 - b) * self.a[i] + b * an);
            self.v[i] += h * ((1.0 - g) * self.a[i] + g * an);
            self.a[i] = an;
        }
    }
}

enum Backend {
    Nodal(Core<Band, BandLu>),
    Modal { core: Core<Dense, DenseLu>, phi: Vec<f64> },
}

/// The blade's time integrator.
pub struct Simulator {
    pub model: FfrModel,
    pub aero: AeroModel,
    pub options: DynamicsOptions,
    params: Params,
    backend: Backend,
    /// Time (s).
    pub time: f64,
    loads: Vec<f64>,
    assembled_motion: Option<HubMotion>,
    assembled_loads: Vec<f64>,
    loads_current: bool,
    factored: Option<(HubMotion, f64)>,
    inputs: Inputs,
    /// Outputs as linear maps of the integrator's coordinates.
    out_map: OutputMap,
}

/// Packs the station loads as [f₁; m₁; …; f_N; m_N].
fn pack(loads: &mut [f64], inputs: &Inputs) {
    for j in 0..inputs.aero_force.len().min(loads.len() / 6) {
        for k in 0..3 {
            loads[6 * j + k] = inputs.aero_force[j][k];
            loads[6 * j + 3 + k] = inputs.aero_moment[j][k];
        }
    }
}

/// m × m projection Φᵀ A Φ of a band matrix.
fn project_band(a: &Band, phi: &[f64], n: usize, m: usize) -> Dense {
    let mut out = Dense::zeros(m);
    let mut col = vec![0.0; n];
    let mut acol = vec![0.0; n];
    for j in 0..m {
        col.copy_from_slice(&phi[j * n..(j + 1) * n]);
        a.mul_vec(&col, &mut acol);
        for i in 0..m {
            let v: f64 = phi[i * n..(i + 1) * n].iter().zip(&acol).map(|(x, y)| x * y).sum();
            out.set(i, j, v);
        }
    }
    out
}

impl Simulator {
    pub fn new(blade: &Blade, options: DynamicsOptions) -> Result<Simulator, DynamicsError> {
        if !(0.0..=1.0).contains(&options.rho_inf) {
            return Err(DynamicsError::RhoInf(options.rho_inf));
        }
        if !(options.h_max.is_finite() && options.h_max > 0.0) {
            return Err(DynamicsError::Step(options.h_max));
        }
        let model = FfrModel::new(blade, options.model);
        let aero = AeroModel::new(&model, &blade.aero);
        let n = model.n;
        let ns = aero.station_count();
        let backend = match options.form {
            Form::Nodal => {
                let damping = match &model.damping {
                    DampingMatrix::None => None,
                    DampingMatrix::Band(d) => Some(d.clone()),
                    DampingMatrix::Dense(_) => return Err(DynamicsError::ModalDampingNodal),
                };
                let inv = Invariants {
                    mass: model.mass.clone(),
                    k_s: model.k_s.clone(),
                    p: model.p.clone(),
                    k_geo: model.k_geo.clone(),
                    damping,
                    q_field: model.q_field.clone(),
                    b: aero.matrix().to_vec(),
                };
                let mut mass_lu = BandLu::new(n, model.mass.kd());
                mass_lu.factor(&model.mass)?;
                Backend::Nodal(Core::new(inv, n, Band::zeros(n, model.mass.kd()), BandLu::new(n, model.mass.kd()), mass_lu))
            }
            Form::Modal { modes, reference_speed } => {
                if modes == 0 || modes > n {
                    return Err(DynamicsError::Modes { got: modes, max: n });
                }
                let motion = super::ffr::steady_rotation(&blade.rotor, reference_speed);
                let k = model.stiffness(&motion).to_dense();
                let ks = faer::Mat::from_fn(n, n, |i, j| 0.5 * (k[(i, j)] + k[(j, i)]));
                let (_, phi_m) = super::modal::symmetric_eigen(&ks, &model.mass.to_dense()).map_err(|e| DynamicsError::Modal(e.to_string()))?;
                let mut phi = vec![0.0; n * modes];
                for j in 0..modes {
                    for i in 0..n {
                        phi[j * n + i] = phi_m[(i, j)];
                    }
                }
                let pr = |a: &Band| project_band(a, &phi, n, modes);
                let damping = match &model.damping {
                    DampingMatrix::None => None,
                    DampingMatrix::Band(d) => Some(pr(d)),
                    DampingMatrix::Dense(d) => {
                        let mut out = Dense::zeros(modes);
                        let dp = d * &phi_m.subcols(0, modes);
                        for i in 0..modes {
                            for j in 0..modes {
                                out.set(i, j, (0..n).map(|r| phi_m[(r, i)] * dp[(r, j)]).sum());
                            }
                        }
                        Some(out)
                    }
                };
                // Φᵀ of every n-long column of B (stored one after the other) and of each Q_k
                let b = project(aero.matrix(), n, &phi, modes);
                let inv = Invariants {
                    mass: pr(&model.mass),
                    k_s: pr(&model.k_s),
                    p: model.p.iter().map(pr).collect(),
                    k_geo: model.k_geo.iter().map(pr).collect(),
                    damping,
                    q_field: model.q_field.iter().map(|v| project(v, n, &phi, modes)).collect(),
                    b,
                };
                let mut mass_lu = DenseLu::new(modes);
                mass_lu.factor(&inv.mass)?;
                Backend::Modal { core: Core::new(inv, modes, Dense::zeros(modes), DenseLu::new(modes), mass_lu), phi }
            }
        };
        let nodal_map = OutputMap::new(&model, &aero);
        let out_map = match &backend {
            Backend::Nodal(_) => nodal_map,
            Backend::Modal { core, phi } => nodal_map.projected(phi, core.m),
        };
        Ok(Simulator {
            params: Params::new(options.rho_inf),
            backend,
            out_map,
            time: 0.0,
            loads: vec![0.0; 6 * ns],
            assembled_motion: None,
            assembled_loads: vec![0.0; 6 * ns],
            loads_current: false,
            factored: None,
            inputs: Inputs::new(ns, HubMotion::default()),
            model,
            aero,
            options,
        })
    }

    /// Number of integrator coordinates (n nodal DOFs or N modes).
    pub fn coordinates(&self) -> usize {
        match &self.backend {
            Backend::Nodal(c) => c.m,
            Backend::Modal { core, .. } => core.m,
        }
    }

    fn pack_loads(&mut self, inputs: &Inputs) {
        pack(&mut self.loads, inputs);
    }

    /// Brings K, C and f up to date with the inputs, recomputing only what changed.
    fn assemble(&mut self, inputs: &Inputs) {
        let motion_changed = self.assembled_motion != Some(inputs.motion);
        if motion_changed {
            match &mut self.backend {
                Backend::Nodal(c) => c.set_motion(&inputs.motion),
                Backend::Modal { core, .. } => core.set_motion(&inputs.motion),
            }
            self.assembled_motion = Some(inputs.motion);
        }
        if motion_changed || !self.loads_current || self.assembled_loads != self.loads {
            match &mut self.backend {
                Backend::Nodal(c) => c.set_loads(&self.loads),
                Backend::Modal { core, .. } => core.set_loads(&self.loads),
            }
            self.assembled_loads.copy_from_slice(&self.loads);
            self.loads_current = true;
        }
    }

    /// Sets the initial state at time t0 for the given inputs.
    pub fn initialize(&mut self, t0: f64, inputs: &Inputs) -> Result<(), DynamicsError> {
        inputs.check()?;
        if inputs.aero_force.len() != self.aero.station_count() || inputs.aero_moment.len() != self.aero.station_count() {
            return Err(DynamicsError::Input(format!("expected {} aero stations", self.aero.station_count())));
        }
        self.time = t0;
        self.pack_loads(inputs);
        self.assembled_motion = None;
        self.loads_current = false;
        self.factored = None;
        self.assemble(inputs);
        let steady = self.options.initial == InitialState::Steady;
        fn init<M: Matrix, F: Factor<M> + Clone>(c: &mut Core<M, F>, steady: bool) -> Result<(), SingularPivot> {
            c.x.iter_mut().for_each(|x| *x = 0.0);
            c.v.iter_mut().for_each(|x| *x = 0.0);
            if steady {
                let mut lu = c.lu.clone();
                lu.factor_from(&c.k)?;
                c.x.copy_from_slice(&c.f);
                lu.solve_in_place(&mut c.x);
            }
            c.consistent_acceleration();
            Ok(())
        }
        match &mut self.backend {
            Backend::Nodal(c) => init(c, steady)?,
            Backend::Modal { core, .. } => init(core, steady)?,
        }
        self.inputs = inputs.clone();
        Ok(())
    }

    /// Advances by `dt` with the inputs held over the step. On failure the state is left as
    /// it was before the call.
    pub fn step(&mut self, inputs: &Inputs, dt: f64) -> Result<(), DynamicsError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(DynamicsError::CommunicationStep(dt));
        }
        inputs.check()?;
        self.pack_loads(inputs);
        self.assemble(inputs);
        let nsub = ((dt / self.options.h_max) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
        let h = dt / nsub as f64;
        let refactor = !matches!(&self.factored, Some((m, hh)) if *m == inputs.motion && *hh == h);
        let p = self.params;
        let limit = 1e6 * self.model.mesh.length.max(1.0);
        let time = self.time;
        fn run<M: Matrix, F: Factor<M> + Clone>(c: &mut Core<M, F>, p: &Params, h: f64, nsub: usize, refactor: bool, limit: f64, time: f64) -> Result<(), DynamicsError> {
            c.saved.0.copy_from_slice(&c.x);
            c.saved.1.copy_from_slice(&c.v);
            c.saved.2.copy_from_slice(&c.a);
            let restore = |c: &mut Core<M, F>| {
                c.x.copy_from_slice(&c.saved.0);
                c.v.copy_from_slice(&c.saved.1);
                c.a.copy_from_slice(&c.saved.2);
            };
            if refactor {
                if let Err(e) = c.factor(p, h) {
                    restore(c);
                    return Err(e.into());
                }
            }
            for _ in 0..nsub {
                c.step(p, h);
            }
            if !c.x.iter().chain(&c.v).all(|x| x.is_finite() && x.abs() < limit) {
                restore(c);
                return Err(DynamicsError::Diverged { time, limit });
            }
            Ok(())
        }
        let r = match &mut self.backend {
            Backend::Nodal(c) => run(c, &p, h, nsub, refactor, limit, time),
            Backend::Modal { core, .. } => run(core, &p, h, nsub, refactor, limit, time),
        };
        match r {
            Ok(()) => {
                self.factored = Some((inputs.motion, h));
                self.time += dt;
                self.inputs.copy_from(inputs);
                Ok(())
            }
            Err(e) => {
                self.factored = None;
                Err(e)
            }
        }
    }

    /// Nodal deflection q, velocity q̇ and acceleration q̈ (free DOFs), computed on request
    /// (q = Φη in modal form; the time step and the outputs never need them).
    pub fn nodal_state(&self) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        match &self.backend {
            Backend::Nodal(c) => (c.x.clone(), c.v.clone(), c.a.clone()),
            Backend::Modal { core, phi } => {
                let n = self.model.n;
                let expand = |eta: &[f64]| -> Vec<f64> {
                    let mut q = vec![0.0; n];
                    for (j, e) in eta.iter().enumerate() {
                        q.iter_mut().zip(&phi[j * n..(j + 1) * n]).for_each(|(x, p)| *x += p * e);
                    }
                    q
                };
                (expand(&core.x), expand(&core.v), expand(&core.a))
            }
        }
    }

    /// Integrator state (x, v, a) in its own coordinates.
    pub fn state(&self) -> (&[f64], &[f64], &[f64]) {
        match &self.backend {
            Backend::Nodal(c) => (&c.x, &c.v, &c.a),
            Backend::Modal { core, .. } => (&core.x, &core.v, &core.a),
        }
    }

    /// Restores an integrator state (x, v, a) and the time; inputs are those of the last
    /// step (use [`Simulator::set_inputs`] to change them).
    pub fn set_state(&mut self, time: f64, x: &[f64], v: &[f64], a: &[f64]) -> Result<(), DynamicsError> {
        self.check_state(time, x, v, a)?;
        let c: (&mut Vec<f64>, &mut Vec<f64>, &mut Vec<f64>) = match &mut self.backend {
            Backend::Nodal(c) => (&mut c.x, &mut c.v, &mut c.a),
            Backend::Modal { core, .. } => (&mut core.x, &mut core.v, &mut core.a),
        };
        c.0.copy_from_slice(x);
        c.1.copy_from_slice(v);
        c.2.copy_from_slice(a);
        self.time = time;
        Ok(())
    }

    /// Refuses a state [`Self::set_state`] would refuse: vectors not of the coordinate count,
    /// or not finite.
    pub fn check_state(&self, time: f64, x: &[f64], v: &[f64], a: &[f64]) -> Result<(), DynamicsError> {
        let m = self.coordinates();
        if x.len() != m || v.len() != m || a.len() != m {
            return Err(DynamicsError::Input(format!("state vectors of length {m} expected")));
        }
        if !x.iter().chain(v).chain(a).all(|z| z.is_finite()) || !time.is_finite() {
            return Err(DynamicsError::Input("state is not finite".into()));
        }
        Ok(())
    }

    /// Sets position and velocity and the acceleration consistent with them under the held
    /// inputs, a = M⁻¹ (f − K x − C v).
    pub fn set_state_consistent(&mut self, time: f64, x: &[f64], v: &[f64]) -> Result<(), DynamicsError> {
        let zero = vec![0.0; x.len()];
        self.set_state(time, x, v, &zero)?;
        let inputs = self.inputs.clone();
        self.assemble(&inputs);
        match &mut self.backend {
            Backend::Nodal(c) => c.consistent_acceleration(),
            Backend::Modal { core, .. } => core.consistent_acceleration(),
        }
        Ok(())
    }

    /// The inputs of the last step (or of the initialisation).
    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// Replaces the held inputs (for outputs at the current time).
    pub fn set_inputs(&mut self, inputs: &Inputs) -> Result<(), DynamicsError> {
        inputs.check()?;
        if inputs.aero_force.len() != self.inputs.aero_force.len() || inputs.aero_moment.len() != self.inputs.aero_moment.len() {
            return Err(DynamicsError::Input(format!("expected {} aero stations", self.inputs.aero_force.len())));
        }
        self.inputs.copy_from(inputs);
        Ok(())
    }

    /// Outputs at the current time and inputs, into preallocated `out`.
    pub fn outputs(&mut self, out: &mut Outputs) {
        pack(&mut self.loads, &self.inputs);
        let (x, v, a) = self.state();
        self.out_map.evaluate(&self.inputs.motion, &self.loads, x, v, a, out);
    }
}

impl<M: Matrix, F: Factor<M> + Clone> Core<M, F> {
    fn new(inv: Invariants<M>, m: usize, zero: M, lu: F, mass_lu: F) -> Self {
        Core {
            m,
            k: zero.clone(),
            c: zero.clone(),
            s: zero,
            lu,
            mass_lu,
            f0: vec![0.0; m],
            f: vec![0.0; m],
            x: vec![0.0; m],
            v: vec![0.0; m],
            a: vec![0.0; m],
            r: vec![0.0; m],
            t1: vec![0.0; m],
            t2: vec![0.0; m],
            saved: (vec![0.0; m], vec![0.0; m], vec![0.0; m]),
            inv,
        }
    }
}
