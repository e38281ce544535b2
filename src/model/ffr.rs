//! The FFR blade model: precomputed invariants of the flexible equations.
//!
//! With the frame's motion prescribed (ω, ω̇, a₀, g in the root frame), the flexible DOFs q
//! obey (docs/theory.md)
//!
//!   M_ff q̈ + (G(ω) + D) q̇ + (K_s + K_geo(β, Ã) + K_in(Ã)) q = Q₀(β, Ã) + Q_e,
//!
//! with β = g − a₀ and Ã = ω̇̃ + ω̃ω̃. Everything is linear in ω (G), in (β, Ã) (K_geo, Q₀) and
//! in Ã (K_in), so the model stores one band matrix or vector per basis field and evaluates a
//! new hub motion as a weighted sum, never a reassembly:
//!
//!   G(ω) = 2 Σᵢⱼ ω̃ᵢⱼ Pᵢⱼ,  K_in(Ã) = Σᵢⱼ Ãᵢⱼ Pᵢⱼ,  Pᵢⱼ = ∫ρ Sᵢᵀ Sⱼ dV (rows i, j of S),
//!   K_geo = Σₖ cₖ (K_σ,k + K_θ,k),  Q₀ = Σₖ cₖ Q_k,  cₖ the coefficients of (β, Ã).

use super::band::Band;
use super::blade::{Blade, Damping, RootCondition};
use super::element::{self, Mat6x12, GAUSS};
use super::mesh::Mesh;
use super::section::{tilde, Field, MassPoint, Projection, N_FIELD_BASIS};
use nalgebra::{Matrix3, Vector3, Vector6};

/// Half bandwidth of every matrix: two nodes of six DOFs.
pub const KD: usize = 11;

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
}

/// Options fixed when the model is built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelOptions {
    /// Projection of the inertial loads (and of the offset geometric stiffness).
    pub projection: Projection,
    /// Include the geometric stiffness of the preload (centrifugal stiffening, K_θ).
    pub geometric_stiffness: bool,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions { projection: Projection::Complemented, geometric_stiffness: true }
    }
}

/// One mass sample: a Gauss point of an element (weights w·l) or a concentrated mass.
#[derive(Clone, Debug)]
struct MassSample {
    element: usize,
    /// Arc length (m).
    s: f64,
    weight: f64,
    mp: MassPoint,
    shape: Mat6x12,
    /// A concentrated mass (not a Gauss point of the distributed mass).
    concentrated: bool,
}

/// Damping matrix of the flexible DOFs.
#[derive(Clone, Debug)]
pub enum DampingMatrix {
    None,
    Band(Band),
    Dense(faer::Mat<f64>),
}

/// The assembled FFR blade model.
#[derive(Clone, Debug)]
pub struct FfrModel {
    pub mesh: Mesh,
    pub root: RootCondition,
    pub options: ModelOptions,
    /// Number of free DOFs n.
    pub n: usize,
    /// Free-DOF index of each nodal DOF (6 per node, root frame), None where constrained.
    pub dof: Vec<Option<usize>>,
    /// M_ff = ∫ρ SᵀS dV (complemented S).
    pub mass: Band,
    /// Structural stiffness K_s.
    pub k_s: Band,
    /// Pᵢⱼ (index 3i + j) with the chosen projection.
    pub p: Vec<Band>,
    /// Q_k, steady load of basis field k.
    pub q_field: Vec<Vec<f64>>,
    /// K_σ,k + K_θ,k, geometric stiffness of basis field k.
    pub k_geo: Vec<Band>,
    /// S̄ = ∫ρ S dV (3 × n, complemented), rows x, y, z.
    pub s_bar: [Vec<f64>; 3],
    /// S_t = ∫ρ u₀ dV, the first moment of the undeformed blade about the root (kg·m).
    pub first_moment: Vector3<f64>,
    /// Total mass (kg).
    pub total_mass: f64,
    pub damping: DampingMatrix,
    /// Per node: frame (columns: along the axis, chordwise, flapwise), tributary mass (kg)
    /// and tributary polar mass moment (kg·m²), for classifying mode shapes.
    pub node_frames: Vec<Matrix3<f64>>,
    pub node_mass: Vec<f64>,
    pub node_polar: Vec<f64>,
    samples: Vec<MassSample>,
}

/// Basis field coefficients of a hub motion.
pub fn field_coefficients(motion: &HubMotion) -> [f64; N_FIELD_BASIS] {
    motion.field().coefficients()
}

impl FfrModel {
    /// Builds the model. The blade must be valid ([`Blade::validate`] returned nothing).
    pub fn new(blade: &Blade, options: ModelOptions) -> FfrModel {
        let mesh = Mesh::new(blade);
        let nn = mesh.nodes.len();
        let mut dof = vec![None; 6 * nn];
        let mut n = 0;
        for (g, d) in dof.iter_mut().enumerate() {
            let (node, k) = (g / 6, g % 6);
            let fixed = node == 0
                && match blade.root {
                    RootCondition::Cantilevered => true,
                    RootCondition::Hinged => k < 4,
                };
            if !fixed {
                *d = Some(n);
                n += 1;
            }
        }
        let proj = options.projection;
        let mut model = FfrModel {
            mesh,
            root: blade.root,
            options,
            n,
            dof,
            mass: Band::zeros(n, KD),
            k_s: Band::zeros(n, KD),
            p: (0..9).map(|_| Band::zeros(n, KD)).collect(),
            q_field: vec![vec![0.0; n]; N_FIELD_BASIS],
            k_geo: (0..N_FIELD_BASIS).map(|_| Band::zeros(n, KD)).collect(),
            s_bar: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            first_moment: Vector3::zeros(),
            total_mass: 0.0,
            damping: DampingMatrix::None,
            node_frames: vec![Matrix3::identity(); nn],
            node_mass: vec![0.0; nn],
            node_polar: vec![0.0; nn],
            samples: Vec::new(),
        };
        model.collect_samples(blade);
        model.assemble_inertia(proj);
        model.assemble_stiffness();
        if options.geometric_stiffness {
            model.assemble_geometric(proj);
        }
        model.damping = match blade.damping {
            // a zero coefficient is no damping: the modal analysis then takes the
            // conservative path (and its smaller basis)
            Damping::None | Damping::StiffnessProportional { beta: 0.0 } | Damping::Modal { ratio: 0.0 } => DampingMatrix::None,
            Damping::StiffnessProportional { beta } => {
                let mut d = model.k_s.clone();
                d.scale(beta);
                DampingMatrix::Band(d)
            }
            Damping::Modal { ratio } => DampingMatrix::Dense(super::modal::modal_damping(&model, ratio)),
        };
        model
    }

    /// Mass samples: 4 Gauss points per element and the concentrated masses.
    fn collect_samples(&mut self, blade: &Blade) {
        let mesh = &self.mesh;
        let mut samples = Vec::new();
        for (e, el) in mesh.elements.iter().enumerate() {
            for (sig, w) in GAUSS {
                let s = el.arc(sig);
                let sec = mesh.section_at(s);
                let f = el.frame(sec.twist);
                let (e2, e3) = (f.column(1).into_owned(), f.column(2).into_owned());
                let c = sec.cg[0] * e2 + sec.cg[1] * e3;
                let j = sec.m_xixi * e2 * e2.transpose()
                    + sec.m_etaeta * e3 * e3.transpose()
                    + sec.m_xieta * (e2 * e3.transpose() + e3 * e2.transpose());
                let mp = MassPoint { r: el.point(sig), m: sec.mass, c, j };
                let shape = element::shape_global(&element::shape_local(sig, el.length), &el.frame0);
                samples.push(MassSample { element: e, s, weight: w * el.length, mp, shape, concentrated: false });
            }
        }
        for pm in &blade.point_masses {
            let (e, sig) = mesh.locate(pm.s);
            let el = &mesh.elements[e];
            let sec = mesh.section_at(pm.s);
            let f = el.frame(sec.twist);
            let o = f * pm.offset;
            let inertia = f * pm.inertia * f.transpose();
            let j_cm = 0.5 * inertia.trace() * Matrix3::identity() - inertia;
            let mp = MassPoint { r: el.point(sig), m: pm.mass, c: o, j: pm.mass * o * o.transpose() + j_cm };
            let shape = element::shape_global(&element::shape_local(sig, el.length), &el.frame0);
            samples.push(MassSample { element: e, s: pm.s, weight: 1.0, mp, shape, concentrated: true });
        }
        // node data for mode classification
        let ne = mesh.elements.len();
        for (k, frame) in self.node_frames.iter_mut().enumerate() {
            let e = k.min(ne - 1);
            let sec = mesh.section_at(mesh.node_s[k]);
            *frame = mesh.elements[e].frame(sec.twist);
        }
        for smp in &samples {
            let el = &mesh.elements[smp.element];
            let sig = ((smp.s - el.s[0]) / (el.s[1] - el.s[0])).clamp(0.0, 1.0);
            let ip = smp.mp.j.trace() * smp.weight;
            let m = smp.mp.m * smp.weight;
            for (node, share) in [(el.nodes[0], 1.0 - sig), (el.nodes[1], sig)] {
                self.node_mass[node] += share * m;
                self.node_polar[node] += share * ip;
            }
        }
        self.samples = samples;
    }

    /// Element DOF → free index.
    pub fn map(&self, e: usize) -> [Option<usize>; 12] {
        let el = &self.mesh.elements[e];
        let mut m = [None; 12];
        for a in 0..2 {
            for k in 0..6 {
                m[6 * a + k] = self.dof[6 * el.nodes[a] + k];
            }
        }
        m
    }

    fn scatter(band: &mut Band, map: &[Option<usize>; 12], k: &element::Mat12) {
        for a in 0..12 {
            let Some(i) = map[a] else { continue };
            for b in 0..12 {
                if let Some(j) = map[b] {
                    band.add(i, j, k[(a, b)]);
                }
            }
        }
    }

    fn scatter_vec(v: &mut [f64], map: &[Option<usize>; 12], x: &element::Vec12) {
        for a in 0..12 {
            if let Some(i) = map[a] {
                v[i] += x[a];
            }
        }
    }

    fn assemble_inertia(&mut self, proj: Projection) {
        let samples = std::mem::take(&mut self.samples);
        let bases: Vec<Field> = (0..N_FIELD_BASIS).map(Field::basis).collect();
        for smp in &samples {
            let map = self.map(smp.element);
            let sh = &smp.shape;
            let w = smp.weight;
            let mm = sh.transpose() * smp.mp.w_mass() * sh * w;
            Self::scatter(&mut self.mass, &map, &mm);
            for i in 0..3 {
                for j in 0..3 {
                    let mut a = Matrix3::zeros();
                    a[(i, j)] = 1.0;
                    let pij = sh.transpose() * smp.mp.w(&a, proj) * sh * w;
                    Self::scatter(&mut self.p[3 * i + j], &map, &pij);
                }
            }
            for (k, f) in bases.iter().enumerate() {
                let q = sh.transpose() * smp.mp.load(f, proj) * w;
                Self::scatter_vec(&mut self.q_field[k], &map, &q);
            }
            // S̄ = ∫ρ [I, −ũ_A] Ŝ dV
            let mp = &smp.mp;
            let mut b = nalgebra::SMatrix::<f64, 3, 6>::zeros();
            b.fixed_view_mut::<3, 3>(0, 0).copy_from(&(mp.m * Matrix3::identity()));
            b.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-tilde(&(mp.m * mp.c))));
            let sb = b * sh * w;
            for a in 0..12 {
                if let Some(i) = map[a] {
                    for r in 0..3 {
                        self.s_bar[r][i] += sb[(r, a)];
                    }
                }
            }
            self.first_moment += w * mp.m * (mp.r + mp.c);
            self.total_mass += w * mp.m;
        }
        self.samples = samples;
    }

    fn assemble_stiffness(&mut self) {
        for (e, el) in self.mesh.elements.iter().enumerate() {
            let mid = self.mesh.section_at(el.arc(0.5));
            let secs: [element::SectionStiffness; 4] = GAUSS.map(|(sig, _)| {
                let s = self.mesh.section_at(el.arc(sig));
                element::SectionStiffness {
                    ea: s.ea,
                    gj: s.gj,
                    ei_flap: s.ei_flap,
                    ei_lag: s.ei_lag,
                    ei_flap_lag: s.ei_flap_lag,
                    tc: [s.tc[0] - mid.sc[0], s.tc[1] - mid.sc[1]],
                    delta: s.twist - mid.twist,
                }
            });
            let kl = element::stiffness_local(el.length, &secs, mid.sc);
            let kg = element::matrix_global(&kl, &el.frame(mid.twist));
            let map = self.map(e);
            Self::scatter(&mut self.k_s, &map, &kg);
        }
    }

    fn assemble_geometric(&mut self, proj: Projection) {
        let ne = self.mesh.elements.len();
        // Field-independent geometry, computed once for the 12 basis fields:
        // - per element and axial-force sampling point σ_g, the mass points of the element's
        //   own part outboard of σ_g, [σ_g, 1], with their quadrature weights;
        // - per element, the geometric stiffness of a unit axial force at each σ_g in the
        //   root frame (the element matrix is linear in the four sampled forces);
        // - per element, its mass samples (for K_θ).
        let mut outboard: Vec<[Vec<(f64, MassPoint)>; 4]> = Vec::with_capacity(ne);
        let mut unit: Vec<[element::Mat12; 4]> = Vec::with_capacity(ne);
        for el in &self.mesh.elements {
            outboard.push(GAUSS.map(|(sigma, _)| {
                let l = el.length * (1.0 - sigma);
                GAUSS
                    .iter()
                    .map(|(g, w)| {
                        let sg = sigma + g * (1.0 - sigma);
                        let sec = self.mesh.section_at(el.arc(sg));
                        let fr = el.frame(sec.twist);
                        let c = sec.cg[0] * fr.column(1) + sec.cg[1] * fr.column(2);
                        (w * l, MassPoint { r: el.point(sg), m: sec.mass, c, j: Matrix3::zeros() })
                    })
                    .collect()
            }));
            let tt: [f64; 4] = GAUSS.map(|(sig, _)| self.mesh.section_at(el.arc(sig)).tension_torsion);
            unit.push(std::array::from_fn(|g| {
                let nk: [(f64, f64); 4] = std::array::from_fn(|i| (if i == g { 1.0 } else { 0.0 }, tt[i]));
                element::matrix_global(&element::geometric_local(el.length, &nk), &el.frame0)
            }));
        }
        let mut by_element: Vec<Vec<usize>> = vec![Vec::new(); ne];
        for (i, smp) in self.samples.iter().enumerate() {
            by_element[smp.element].push(i);
        }
        for k in 0..N_FIELD_BASIS {
            let f = Field::basis(k);
            // body force of each element's distributed mass, and of the point masses
            let mut per_el = vec![Vector3::zeros(); ne];
            let mut pm_forces = Vec::new();
            for smp in &self.samples {
                let bf = smp.weight * smp.mp.body_force(&f);
                if smp.concentrated {
                    pm_forces.push((smp.s, bf));
                } else {
                    per_el[smp.element] += bf;
                }
            }
            // suffix[e] = force of elements e.. plus point masses beyond element e's start
            let mut suffix = vec![Vector3::zeros(); ne + 1];
            for e in (0..ne).rev() {
                let el = &self.mesh.elements[e];
                let pm: Vector3<f64> = pm_forces.iter().filter(|(s, _)| *s > el.s[0] && *s <= el.s[1]).map(|(_, v)| *v).sum();
                suffix[e] = suffix[e + 1] + per_el[e] + pm;
            }
            for e in 0..ne {
                let el = &self.mesh.elements[e];
                let t = el.frame0.column(0).into_owned();
                let mut kg = element::Mat12::zeros();
                for (g, (sigma, _)) in GAUSS.iter().enumerate() {
                    // resultant body force on everything outboard of σ_g: the elements beyond
                    // this one, its own mass over [σ_g, 1] and the point masses in between
                    let mut force = suffix[e + 1];
                    for (w, mp) in &outboard[e][g] {
                        force += *w * mp.body_force(&f);
                    }
                    let s_here = el.arc(*sigma);
                    for (s, pf) in &pm_forces {
                        if *s > s_here && *s <= el.s[1] {
                            force += pf;
                        }
                    }
                    kg += t.dot(&force) * unit[e][g];
                }
                if proj == Projection::Complemented {
                    for &i in &by_element[e] {
                        let smp = &self.samples[i];
                        let sr = smp.shape.fixed_view::<3, 12>(3, 0).into_owned();
                        kg += sr.transpose() * smp.mp.k_theta(&f) * sr * smp.weight;
                    }
                }
                let map = self.map(e);
                Self::scatter(&mut self.k_geo[k], &map, &kg);
            }
        }
    }

    /// K = K_s + K_geo + K_in for the motion: the stiffness of the linearised equations.
    pub fn stiffness(&self, motion: &HubMotion) -> Band {
        let c = field_coefficients(motion);
        let mut k = self.k_s.clone();
        for (ck, kg) in c.iter().zip(&self.k_geo) {
            k.axpy(*ck, kg);
        }
        let a = motion.field().a;
        for i in 0..3 {
            for j in 0..3 {
                k.axpy(a[(i, j)], &self.p[3 * i + j]);
            }
        }
        k
    }

    /// G(ω) = 2 ∫ρ Sᵀ ω̃ S dV (skew-symmetric).
    pub fn gyroscopic(&self, omega: &Vector3<f64>) -> Band {
        let w = tilde(omega);
        let mut g = Band::zeros(self.n, KD);
        for i in 0..3 {
            for j in 0..3 {
                g.axpy(2.0 * w[(i, j)], &self.p[3 * i + j]);
            }
        }
        g
    }

    /// Steady load Q₀ = ∫ρ Sᵀ b(u₀) dV of the hub motion's body-force field.
    pub fn steady_load(&self, motion: &HubMotion) -> Vec<f64> {
        let c = field_coefficients(motion);
        let mut q = vec![0.0; self.n];
        for (ck, qk) in c.iter().zip(&self.q_field) {
            for (x, y) in q.iter_mut().zip(qk) {
                *x += ck * y;
            }
        }
        q
    }

    /// Projection of a force f (N) and moment m (N·m) applied at arc length s, at offset
    /// (ξ, η) in the section axes: Q = Ŝᵀ [f; u_e × f + m]. With the translational
    /// projection the offset is ignored.
    pub fn point_load(&self, s: f64, offset: [f64; 2], force: Vector3<f64>, moment: Vector3<f64>) -> Vec<f64> {
        let mut q = vec![0.0; self.n];
        self.add_point_load(&mut q, s, offset, force, moment);
        q
    }

    /// Adds the projection of a point load to q (see [`FfrModel::point_load`]).
    pub fn add_point_load(&self, q: &mut [f64], s: f64, offset: [f64; 2], force: Vector3<f64>, moment: Vector3<f64>) {
        let (e, sig) = self.mesh.locate(s);
        let el = &self.mesh.elements[e];
        let sh = element::shape_global(&element::shape_local(sig, el.length), &el.frame0);
        let fr = el.frame(self.mesh.section_at(s).twist);
        let u = offset[0] * fr.column(1) + offset[1] * fr.column(2);
        let arm = if self.options.projection == Projection::Complemented { u.cross(&force) } else { Vector3::zeros() };
        let mut v = nalgebra::Vector6::zeros();
        v.fixed_rows_mut::<3>(0).copy_from(&force);
        v.fixed_rows_mut::<3>(3).copy_from(&(arm + moment));
        let x = sh.transpose() * v;
        Self::scatter_vec(q, &self.map(e), &x);
    }

    /// Projection of distributed loads: `load(s)` returns the force (N/m) and moment (N·m/m)
    /// per length at arc length s, applied at section offset `offset(s)`.
    pub fn distributed_load(&self, load: impl Fn(f64) -> (Vector3<f64>, Vector3<f64>), offset: impl Fn(f64) -> [f64; 2]) -> Vec<f64> {
        let mut q = vec![0.0; self.n];
        for el in &self.mesh.elements {
            for (sig, w) in GAUSS {
                let s = el.arc(sig);
                let (f, m) = load(s);
                self.add_point_load(&mut q, s, offset(s), f * (w * el.length), m * (w * el.length));
            }
        }
        q
    }

    /// Force the blade exerts on the hub at the root, in the root frame (N):
    /// −[m (a₀ − g) + Ã (S_t + S̄ q) + 2 ω̃ S̄ q̇ + S̄ q̈] + F_ext, F_ext the resultant of the
    /// external loads.
    pub fn root_force(&self, motion: &HubMotion, q: &[f64], qd: &[f64], qdd: &[f64], f_ext: Vector3<f64>) -> Vector3<f64> {
        let dot = |r: usize, x: &[f64]| self.s_bar[r].iter().zip(x).map(|(a, b)| a * b).sum::<f64>();
        let sq = Vector3::new(dot(0, q), dot(1, q), dot(2, q));
        let sqd = Vector3::new(dot(0, qd), dot(1, qd), dot(2, qd));
        let sqdd = Vector3::new(dot(0, qdd), dot(1, qdd), dot(2, qdd));
        let f = motion.field();
        let inertial = self.total_mass * (motion.acc - motion.gravity) + f.a * (self.first_moment + sq) + 2.0 * tilde(&motion.omega) * sqd + sqdd;
        f_ext - inertial
    }

    /// Inertial resultant of the blade about the root origin, ∫ρ [a_P; ū × a_P] dV with
    /// a₀ − g in place of a₀ (gravity as an inertial field), to first order in the section
    /// rotations. The load the blade exerts on the hub is the external resultant minus this.
    pub fn inertial_resultant(&self, motion: &HubMotion, q: &[f64], qd: &[f64], qdd: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
        let f = motion.field();
        let w2 = 2.0 * tilde(&motion.omega);
        let a0 = motion.acc - motion.gravity;
        let mut force = Vector3::zeros();
        let mut moment = Vector3::zeros();
        for smp in &self.samples {
            let map = self.map(smp.element);
            let (mut x, mut xd, mut xdd) = (Vector6::zeros(), Vector6::zeros(), Vector6::zeros());
            for a in 0..12 {
                if let Some(i) = map[a] {
                    let col = smp.shape.column(a);
                    x += col * q[i];
                    xd += col * qd[i];
                    xdd += col * qdd[i];
                }
            }
            let (fs, ms) = sample_inertia(&smp.mp, &a0, &f.a, &w2, &x, &xd, &xdd);
            force += smp.weight * fs;
            moment += smp.weight * ms;
        }
        (force, moment)
    }

    /// The inertial resultant as precomputed linear maps, exact to first order in
    /// (q, q̇, q̈): its coefficients are linear in the field basis (β, Ã) for the terms
    /// in 1 and q, in ω (through 2ω̃) for q̇, and constant for q̈. Each coefficient is taken
    /// from [`sample_inertia`] itself, as (R(+e) − R(−e))/2 for a unit coordinate e (exactly
    /// the linear part, R being quadratic), so maps and summation cannot disagree.
    pub fn inertial_maps(&self) -> InertialMaps {
        let n = self.n;
        let mut maps = InertialMaps { n, zeroth: [[0.0; 6]; N_FIELD_BASIS], q: vec![0.0; N_FIELD_BASIS * 6 * n], qd: vec![0.0; 3 * 6 * n], qdd: vec![0.0; 6 * n] };
        let z6 = Vector6::zeros();
        let z3 = Matrix3::zeros();
        let zv = Vector3::zeros();
        let fields: Vec<(Vector3<f64>, Matrix3<f64>)> = (0..N_FIELD_BASIS).map(|b| {
            let fb = Field::basis(b);
            (-fb.beta, fb.a)
        }).collect();
        let spins: Vec<Matrix3<f64>> = (0..3).map(|k| 2.0 * tilde(&Vector3::ith(k, 1.0))).collect();
        let add = |dst: &mut [f64], i: usize, w: f64, plus: (Vector3<f64>, Vector3<f64>), minus: (Vector3<f64>, Vector3<f64>)| {
            for r in 0..3 {
                dst[r * n + i] += 0.5 * w * (plus.0[r] - minus.0[r]);
                dst[(r + 3) * n + i] += 0.5 * w * (plus.1[r] - minus.1[r]);
            }
        };
        for smp in &self.samples {
            let w = smp.weight;
            let mp = &smp.mp;
            for (b, (a0, fa)) in fields.iter().enumerate() {
                let (f0, m0) = sample_inertia(mp, a0, fa, &z3, &z6, &z6, &z6);
                for r in 0..3 {
                    maps.zeroth[b][r] += w * f0[r];
                    maps.zeroth[b][r + 3] += w * m0[r];
                }
            }
            let map = self.map(smp.element);
            for a in 0..12 {
                let Some(i) = map[a] else { continue };
                let e: Vector6<f64> = smp.shape.column(a).into_owned();
                for (b, (a0, fa)) in fields.iter().enumerate() {
                    let dst = &mut maps.q[b * 6 * n..(b + 1) * 6 * n];
                    add(dst, i, w, sample_inertia(mp, a0, fa, &z3, &e, &z6, &z6), sample_inertia(mp, a0, fa, &z3, &(-e), &z6, &z6));
                }
                for (k, w2) in spins.iter().enumerate() {
                    let dst = &mut maps.qd[k * 6 * n..(k + 1) * 6 * n];
                    add(dst, i, w, sample_inertia(mp, &zv, &z3, w2, &z6, &e, &z6), sample_inertia(mp, &zv, &z3, w2, &z6, &(-e), &z6));
                }
                add(&mut maps.qdd, i, w, sample_inertia(mp, &zv, &z3, &z3, &z6, &z6, &e), sample_inertia(mp, &zv, &z3, &z3, &z6, &z6, &(-e)));
            }
        }
        maps
    }

    /// Nodal displacement (3) and rotation (3) of node k in the root frame from q.
    pub fn node_motion(&self, q: &[f64], k: usize) -> (Vector3<f64>, Vector3<f64>) {
        let g = |d: usize| self.dof[6 * k + d].map(|i| q[i]).unwrap_or(0.0);
        (Vector3::new(g(0), g(1), g(2)), Vector3::new(g(3), g(4), g(5)))
    }
}

/// Inertial resultant of one mass sample (per unit weight): force and moment about the root
/// origin for the root acceleration a₀ − g, field matrix Ã, 2ω̃, and the sample's axis
/// displacement/rotation x = [d; θ] with its rates, to first order in θ.
fn sample_inertia(mp: &MassPoint, a0: &Vector3<f64>, fa: &Matrix3<f64>, w2: &Matrix3<f64>, x: &Vector6<f64>, xd: &Vector6<f64>, xdd: &Vector6<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let cross_moment = super::section::cross_moment;
    let (d, th) = (Vector3::new(x[0], x[1], x[2]), Vector3::new(x[3], x[4], x[5]));
    let (dd, thd) = (Vector3::new(xd[0], xd[1], xd[2]), Vector3::new(xd[3], xd[4], xd[5]));
    let (ddd, thdd) = (Vector3::new(xdd[0], xdd[1], xdd[2]), Vector3::new(xdd[3], xdd[4], xdd[5]));
    let p = mp.r + d;
    let c1 = mp.c + th.cross(&mp.c);
    let j1 = mp.j + tilde(&th) * mp.j - mp.j * tilde(&th);
    // acceleration of the axis point
    let ap = a0 + fa * p + w2 * dd + ddd;
    let fs = mp.m * (ap + fa * c1 + w2 * thd.cross(&mp.c) + thdd.cross(&mp.c));
    let ms = p.cross(&fs) + (mp.m * c1).cross(&ap) + cross_moment(&j1, fa) + cross_moment(&mp.j, &(w2 * tilde(&thd))) + cross_moment(&mp.j, &tilde(&thdd));
    (fs, ms)
}

/// The inertial resultant [force; moment] (6 rows) to first order as linear maps of n
/// columns, row-major: Σ_b c_b (zeroth_b + Q_b q) + Σ_k ω_k G_k q̇ + H q̈ with c the field
/// coefficients of the motion ([`field_coefficients`]).
#[derive(Clone, Debug)]
pub struct InertialMaps {
    pub n: usize,
    pub zeroth: [[f64; 6]; N_FIELD_BASIS],
    /// Q_b, block b of 6 × n.
    pub q: Vec<f64>,
    /// G_k (ω = e_k), block k of 6 × n.
    pub qd: Vec<f64>,
    /// H, 6 × n.
    pub qdd: Vec<f64>,
}

/// Steady rotation about the shaft at speed Ω (rad/s): ω = Ω (sin β_p, 0, cos β_p) in the
/// coned root frame, and the centripetal acceleration of the root at hub radius e.
pub fn steady_rotation(rotor: &super::blade::Rotor, speed: f64) -> HubMotion {
    let (sb, cb) = rotor.precone.sin_cos();
    let omega = speed * Vector3::new(sb, 0.0, cb);
    let p_root = rotor.hub_radius * Vector3::new(cb, 0.0, -sb);
    HubMotion { omega, omega_dot: Vector3::zeros(), acc: omega.cross(&omega.cross(&p_root)), gravity: Vector3::zeros() }
}
