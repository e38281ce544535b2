//! The FFR blade model: assembly of the invariants of the flexible equations, once.
//!
//! With the frame's motion prescribed (ω, ω̇, a₀, g in the root frame), the flexible DOFs q
//! obey (docs/theory.md)
//!
//!   M_ff q̈ + (G(ω) + D) q̇ + (K_s + K_geo(β, Ã) + K_in(Ã)) q = Q₀(β, Ã) + Q_e,
//!
//! with β = g − a₀ and Ã = ω̇̃ + ω̃ω̃. Everything is linear in ω (G), in (β, Ã) (K_geo, Q₀) and
//! in Ã (K_in), so the model assembles one band matrix or vector per basis field
//! ([`Invariants`]) and every later hub motion is a weighted sum of them
//! ([`super::invariants`], the one evaluation), never a reassembly:
//!
//!   G(ω) = 2 Σᵢⱼ ω̃ᵢⱼ Pᵢⱼ,  K_in(Ã) = Σᵢⱼ Ãᵢⱼ Pᵢⱼ,  Pᵢⱼ = ∫ρ Sᵢᵀ Sⱼ dV (rows i, j of S),
//!   K_geo = Σₖ cₖ (K_σ,k + K_θ,k),  Q₀ = Σₖ cₖ Q_k,  cₖ the coefficients of (β, Ã).
//!
//! The blade's aero stations belong to it: the model builds their projection ([`AeroModel`])
//! and K_load,i, the geometric stiffness of the steady stress of each packed station load
//! value, through the same unit-resultant element matrices as K_geo, formed once
//! ([`super::geometric`]). Nothing outside the constructor writes an invariant.
//!
//! Besides the invariants the model keeps what the outputs and the mode classification need:
//! S̄, the first moment and mass of the undeformed blade, the node frames and tributary
//! masses, and the mass samples (Gauss points and point masses).

use super::blade::{Blade, RootCondition};
use super::configuration::ReferenceShape;
use super::dofs::{self, scatter, scatter_vec, Assembly, KD};
use super::element::{self, Mat6x12, GAUSS};
use super::geometric::{elastic_offset, GeometricStiffness, UnitResultants};
use super::hub::{Field, HubMotion, N_FIELD_BASIS};
use super::invariants::{DampingTerm, Invariants};
use super::loads::AeroModel;
use super::mesh::Mesh;
use super::section::{MassPoint, Projection};
use crate::linalg::{tilde, Band};
use nalgebra::{Matrix3, Vector3};

/// Options fixed when the model is built.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ModelOptions {
    /// Projection of the inertial loads (and of the offset geometric stiffness).
    pub projection: Projection,
    /// The steady stress resultants in the geometric stiffness of the preload (centrifugal
    /// stiffening, K_θ).
    pub geometric_stiffness: GeometricStiffness,
}

/// For which body-force fields a model assembles the geometric stiffness: the basis fields
/// (the model of any hub motion, the time integration's), or one motion's field (a model of
/// that operating point alone, e.g. one speed of a Campbell diagram about its deflected shape;
/// [`Invariants::stiffness_into`] refuses other motions).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GeometricFields {
    Basis,
    Motion(Field),
}

/// Whether a model assembles the geometric stiffness of its station loads (K_load, one matrix
/// per packed load value): the time integration and an analysis about steady station loads
/// need it; without it the model's stiffness ignores the station loads' steady stress.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoadStiffness {
    Build,
    Skip,
}

/// One mass sample: a Gauss point of an element (weights w·l) or a concentrated mass.
#[derive(Clone, Debug)]
pub(crate) struct MassSample {
    pub(crate) element: usize,
    /// Arc length (m).
    pub(crate) s: f64,
    pub(crate) weight: f64,
    pub(crate) mp: MassPoint,
    pub(crate) shape: Mat6x12,
    /// A concentrated mass (not a Gauss point of the distributed mass).
    pub(crate) concentrated: bool,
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
    /// M_ff, K_s, Pᵢⱼ, K_geo,k, Q_k, K_load,i and the damping, in band storage.
    pub inv: Invariants<Band>,
    /// The projection and output rows of the blade's aero stations (its `[aero]` layout),
    /// whose loads' steady stress is `inv.k_load`.
    pub aero: AeroModel,
    /// S̄ = ∫ρ S dV (3 × n, complemented), rows x, y, z.
    pub s_bar: [Vec<f64>; 3],
    /// S_t = ∫ρ u₀ dV, the first moment of the undeformed blade about the root (kg·m).
    pub first_moment: Vector3<f64>,
    /// Total mass (kg).
    pub total_mass: f64,
    /// Per node: frame (columns: along the axis, chordwise, flapwise), tributary mass (kg)
    /// and tributary polar mass moment (kg·m²), for classifying mode shapes.
    pub node_frames: Vec<Matrix3<f64>>,
    pub node_mass: Vec<f64>,
    pub node_polar: Vec<f64>,
    pub(crate) samples: Vec<MassSample>,
    /// Steady station loads the analyses linearise about, packed [f₁; m₁; …] (N/m, N·m/m;
    /// empty: none), stiffening through `inv.k_load` ([`FfrModel::set_steady_loads`]).
    pub steady_loads: Vec<f64>,
    /// The steady deflected shape the model is built on and linearised about, None for the
    /// undeformed blade ([`super::reference::steady_reference`]).
    pub reference: Option<ReferenceShape>,
}

impl FfrModel {
    /// Builds the model of the undeformed blade. The blade must be valid
    /// ([`Blade::validate`] returned nothing).
    pub fn new(blade: &Blade, options: ModelOptions) -> FfrModel {
        FfrModel::on_mesh(blade, options, Mesh::new(blade))
    }

    /// Builds the model on `mesh`, the blade's own ([`Mesh::new`]) or one on a deformed
    /// configuration of it ([`Mesh::deformed`]), stress-free: [`super::reference`] adds the
    /// prestress and the reference shape of a deflected reference.
    pub fn on_mesh(blade: &Blade, options: ModelOptions, mesh: Mesh) -> FfrModel {
        FfrModel::on_mesh_for(blade, options, mesh, LoadStiffness::Build, GeometricFields::Basis)
    }

    /// [`Self::on_mesh`], with the station loads' geometric stiffness K_load only where asked
    /// (an analysis without station loads never reads it, and it is a third of the set-up),
    /// and the geometric stiffness of the body forces for the basis fields (a model of any
    /// motion) or for one motion's field only (a model of one operating point: a twelfth of
    /// that part of the set-up, and the model refuses other motions).
    pub fn on_mesh_for(
        blade: &Blade,
        options: ModelOptions,
        mesh: Mesh,
        load_stiffness: LoadStiffness,
        fields: GeometricFields,
    ) -> FfrModel {
        let nn = mesh.nodes.len();
        let (dof, n) = dofs::number(nn, blade.root);
        let aero = AeroModel::new(&Assembly { mesh: &mesh, dof: &dof, n, projection: options.projection }, &blade.aero);
        let mut model = FfrModel {
            mesh,
            root: blade.root,
            options,
            n,
            dof,
            inv: Invariants {
                mass: Band::zeros(n, KD),
                k_s: Band::zeros(n, KD),
                p: (0..9).map(|_| Band::zeros(n, KD)).collect(),
                k_geo: (0..N_FIELD_BASIS).map(|_| Band::zeros(n, KD)).collect(),
                k_geo_of: None,
                q_field: vec![vec![0.0; n]; N_FIELD_BASIS],
                damping: DampingTerm::None,
                k_load: Vec::new(),
                prestress: Vec::new(),
            },
            aero,
            s_bar: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            first_moment: Vector3::zeros(),
            total_mass: 0.0,
            node_frames: vec![Matrix3::identity(); nn],
            node_mass: vec![0.0; nn],
            node_polar: vec![0.0; nn],
            samples: Vec::new(),
            steady_loads: Vec::new(),
            reference: None,
        };
        model.collect_samples(blade);
        model.assemble_inertia(options.projection);
        model.assemble_stiffness();
        if options.geometric_stiffness.includes_stress() {
            // the unit-resultant element matrices, once for the fields and the station loads
            // the unit-resultant matrices where they serve many loads (the basis fields or
            // the stations'), the element matrices formed directly for one motion's field
            let unit = match (fields, load_stiffness) {
                (GeometricFields::Motion(_), LoadStiffness::Skip) => UnitResultants::direct(&model.mesh, options.geometric_stiffness),
                _ => UnitResultants::new(&model.mesh, options.geometric_stiffness),
            };
            match fields {
                GeometricFields::Basis => {
                    let basis: Vec<Field> = (0..N_FIELD_BASIS).map(Field::basis).collect();
                    model.inv.k_geo = model.geometric_of_fields(&basis, &unit);
                }
                GeometricFields::Motion(f) => {
                    model.inv.k_geo = model.geometric_of_fields(&[f], &unit);
                    model.inv.k_geo_of = Some(f);
                }
            }
            if load_stiffness == LoadStiffness::Build {
                model.inv.k_load = model.aero.load_stiffness(&model.assembly(), &unit);
            }
        }
        // the damping model of the beam's own K_s, then the hinges' discrete springs and dampers
        model.inv.damping = super::damping::damping(&blade.damping, &model.inv.k_s, &model.inv.mass);
        model.add_hinges();
        model
    }

    /// The aero stations' frames on `mesh` (those a model on it would have), without the
    /// model.
    pub fn station_frames_on(blade: &Blade, options: ModelOptions, mesh: &Mesh) -> Vec<super::loads::StationFrame> {
        let (dof, n) = dofs::number(mesh.nodes.len(), blade.root);
        let aero = AeroModel::new(&Assembly { mesh, dof: &dof, n, projection: options.projection }, &blade.aero);
        (0..aero.station_count()).map(|j| aero.station_frame(j)).collect()
    }

    /// The model with what `load_stiffness` and `fields` ask for that it lacks, assembled now
    /// from one set of unit-resultant matrices: K_load where it was skipped
    /// ([`LoadStiffness::Skip`]) and Build is asked, the basis fields' K_geo where it was built
    /// for one motion's field ([`GeometricFields::Motion`]) and Basis is asked; unchanged
    /// otherwise, and where the steady stress is not modelled.
    pub fn completed(mut self, load_stiffness: LoadStiffness, fields: GeometricFields) -> FfrModel {
        let choice = self.options.geometric_stiffness;
        let loads = load_stiffness == LoadStiffness::Build && self.inv.k_load.is_empty();
        let basis = fields == GeometricFields::Basis && self.inv.k_geo_of.is_some();
        if !choice.includes_stress() || !(loads || basis) {
            return self;
        }
        let unit = UnitResultants::new(&self.mesh, choice);
        if basis {
            let basis: Vec<Field> = (0..N_FIELD_BASIS).map(Field::basis).collect();
            self.inv.k_geo = self.geometric_of_fields(&basis, &unit);
            self.inv.k_geo_of = None;
        }
        if loads {
            self.inv.k_load = self.aero.load_stiffness(&self.assembly(), &unit);
        }
        self
    }

    /// The root hinges' springs on K_s and dampers on the damping term, at the free DOFs of
    /// the root rotations about y (flap) and z (lag). Zero springs and dampers change nothing.
    fn add_hinges(&mut self) {
        let RootCondition::Hinged { flap, lag } = self.root else { return };
        for (k, h) in [(4, flap), (5, lag)] {
            let Some(i) = self.dof[k] else { continue };
            if h.stiffness != 0.0 {
                self.inv.k_s.add(i, i, h.stiffness);
            }
            if h.damping != 0.0 {
                super::damping::add_diagonal(&mut self.inv.damping, self.n, i, h.damping);
            }
        }
    }

    /// Mass samples: 4 Gauss points per element and the concentrated masses.
    fn collect_samples(&mut self, blade: &Blade) {
        let mesh = &self.mesh;
        let mut samples = Vec::new();
        for (e, el) in mesh.elements.iter().enumerate() {
            for (sig, w) in GAUSS {
                let s = el.arc(sig);
                let mp = section_mass_point(mesh, el, sig);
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

    /// The mesh, free DOFs and projection, for assembling into them.
    pub fn assembly(&self) -> Assembly<'_> {
        Assembly { mesh: &self.mesh, dof: &self.dof, n: self.n, projection: self.options.projection }
    }

    /// Element DOF → free index.
    pub fn map(&self, e: usize) -> [Option<usize>; 12] {
        self.assembly().map(e)
    }

    fn assemble_inertia(&mut self, proj: Projection) {
        let samples = std::mem::take(&mut self.samples);
        let bases: Vec<Field> = (0..N_FIELD_BASIS).map(Field::basis).collect();
        for smp in &samples {
            let map = self.map(smp.element);
            let sh = &smp.shape;
            let w = smp.weight;
            let mm = sh.transpose() * smp.mp.w_mass() * sh * w;
            scatter(&mut self.inv.mass, &map, &mm);
            for i in 0..3 {
                for j in 0..3 {
                    let mut a = Matrix3::zeros();
                    a[(i, j)] = 1.0;
                    let pij = sh.transpose() * smp.mp.w(&a, proj) * sh * w;
                    scatter(&mut self.inv.p[3 * i + j], &map, &pij);
                }
            }
            for (k, f) in bases.iter().enumerate() {
                let q = sh.transpose() * smp.mp.load(f, proj) * w;
                scatter_vec(&mut self.inv.q_field[k], &map, &q);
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
        for e in 0..self.mesh.elements.len() {
            let (kl, frame) = self.mesh.element_stiffness(e);
            let kg = element::matrix_global(&kl, &frame);
            let map = self.map(e);
            scatter(&mut self.inv.k_s, &map, &kg);
        }
    }

    /// The geometric stiffness of one body-force field assembled directly (not as a weighted
    /// sum of the basis matrices): what tests hold the invariant form against.
    pub fn geometric_of_field(&self, f: &Field) -> Band {
        let choice = self.options.geometric_stiffness;
        if !choice.includes_stress() {
            return Band::zeros(self.n, KD);
        }
        let mut k = self.geometric_of_fields(std::slice::from_ref(f), &UnitResultants::new(&self.mesh, choice));
        k.pop().unwrap_or_else(|| Band::zeros(self.n, KD))
    }

    /// The geometric stiffness of the steady stress resultants each field's body forces put
    /// on the blade (those of `unit`), plus K_θ of the offset mass particles; one band matrix
    /// per field.
    fn geometric_of_fields(&self, fields: &[Field], unit: &UnitResultants) -> Vec<Band> {
        let ne = self.mesh.elements.len();
        let mut out: Vec<Band> = fields.iter().map(|_| Band::zeros(self.n, KD)).collect();
        // Field-independent geometry, computed once for the 12 basis fields: per element and
        // resultant sampling point σ_g, the mass points of the element's own part outboard of
        // σ_g, [σ_g, 1], with their quadrature weights; per element, its mass samples (for K_θ).
        let outboard: Vec<[Vec<(f64, MassPoint)>; 4]> = self
            .mesh
            .elements
            .iter()
            .map(|el| {
                GAUSS.map(|(sigma, _)| {
                    let l = el.length * (1.0 - sigma);
                    GAUSS.iter().map(|(g, w)| (w * l, section_mass_point(&self.mesh, el, sigma + g * (1.0 - sigma)))).collect()
                })
            })
            .collect();
        let mut by_element: Vec<Vec<usize>> = vec![Vec::new(); ne];
        for (i, smp) in self.samples.iter().enumerate() {
            by_element[smp.element].push(i);
        }
        // load of a mass point in the field: its force and its moment about the root origin
        let load = |w: f64, mp: &MassPoint, f: &Field| -> (Vector3<f64>, Vector3<f64>) {
            let force = w * mp.body_force(f);
            (force, mp.r.cross(&force) + w * mp.body_moment(f))
        };
        for (k, f) in fields.iter().enumerate() {
            let f = *f;
            // load of each element's distributed mass, and of the point masses
            let mut per_el = vec![(Vector3::zeros(), Vector3::zeros()); ne];
            let mut pm_loads = Vec::new();
            for smp in &self.samples {
                let l = load(smp.weight, &smp.mp, &f);
                if smp.concentrated {
                    pm_loads.push((smp.s, l));
                } else {
                    per_el[smp.element].0 += l.0;
                    per_el[smp.element].1 += l.1;
                }
            }
            // suffix[e] = load of elements e.. plus point masses beyond element e's start
            let mut suffix = vec![(Vector3::zeros(), Vector3::zeros()); ne + 1];
            for e in (0..ne).rev() {
                let el = &self.mesh.elements[e];
                let mut acc = (suffix[e + 1].0 + per_el[e].0, suffix[e + 1].1 + per_el[e].1);
                for (_, (pf, pm)) in pm_loads.iter().filter(|(s, _)| *s > el.s[0] && *s <= el.s[1]) {
                    acc.0 += pf;
                    acc.1 += pm;
                }
                suffix[e] = acc;
            }
            for e in 0..ne {
                let el = &self.mesh.elements[e];
                // resultant load on everything outboard of σ_g: the elements beyond this one,
                // its own mass over [σ_g, 1] and the point masses in between
                let mut kg = unit.element(&self.mesh, e, |g| {
                    let (mut force, mut moment) = suffix[e + 1];
                    for (w, mp) in &outboard[e][g] {
                        let l = load(*w, mp, &f);
                        force += l.0;
                        moment += l.1;
                    }
                    let s_here = el.arc(GAUSS[g].0);
                    for (s, (pf, pm)) in &pm_loads {
                        if *s > s_here && *s <= el.s[1] {
                            force += pf;
                            moment += pm;
                        }
                    }
                    (force, moment)
                });
                if self.options.projection == Projection::Complemented {
                    let offset = elastic_offset(&self.mesh, e);
                    for &i in &by_element[e] {
                        let smp = &self.samples[i];
                        let sr = smp.shape.fixed_view::<3, 12>(3, 0).into_owned();
                        kg += sr.transpose() * smp.mp.k_theta(&f, &offset) * sr * smp.weight;
                    }
                }
                let map = self.map(e);
                scatter(&mut out[k], &map, &kg);
            }
        }
        out
    }

    /// K = K_s + K_geo + K_in for the motion ([`Invariants::stiffness_into`]), plus the
    /// geometric stiffness of the steady station loads where they are set.
    pub fn stiffness(&self, motion: &HubMotion) -> Band {
        let k = self.inv.stiffness(motion);
        if self.steady_loads.is_empty() {
            return k;
        }
        let mut out = k.clone();
        self.inv.add_load_stiffness(&k, self.steady_loads.iter().copied(), &mut out);
        out
    }

    /// G(ω) = 2 ∫ρ Sᵀ ω̃ S dV (skew-symmetric).
    pub fn gyroscopic(&self, omega: &Vector3<f64>) -> Band {
        self.inv.gyroscopic(omega)
    }

    /// Steady load Q₀ = ∫ρ Sᵀ b(u₀) dV of the hub motion's body-force field.
    pub fn steady_load(&self, motion: &HubMotion) -> Vec<f64> {
        self.inv.steady_load(motion)
    }

    /// Sets steady station loads (packed [f₁; m₁; …; f_N; m_N], N/m and N·m/m, root frame)
    /// that the analyses linearise about: their steady stress (`inv.k_load`, built with the
    /// model) enters the stiffness of every speed ([`FfrModel::stiffness`]). Refused where
    /// the count does not fit the blade's aero stations.
    pub fn set_steady_loads(&mut self, loads: Vec<f64>) -> Result<(), String> {
        let stations = self.aero.station_count();
        if loads.len() != 6 * stations {
            return Err(format!("{} load values for {stations} aero stations (6 each expected)", loads.len()));
        }
        if !loads.iter().all(|x| x.is_finite()) {
            return Err("steady aero loads must be finite".into());
        }
        if self.inv.k_load.is_empty() && self.options.geometric_stiffness.includes_stress() && loads.iter().any(|x| *x != 0.0) {
            return Err("the model was built without the station loads' geometric stiffness (LoadStiffness::Skip)".into());
        }
        self.steady_loads = loads;
        Ok(())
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
        scatter_vec(q, &self.map(e), &x);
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

    /// Nodal displacement (3) and rotation (3) of node k in the root frame from q.
    pub fn node_motion(&self, q: &[f64], k: usize) -> (Vector3<f64>, Vector3<f64>) {
        let g = |d: usize| self.dof[6 * k + d].map(|i| q[i]).unwrap_or(0.0);
        (Vector3::new(g(0), g(1), g(2)), Vector3::new(g(3), g(4), g(5)))
    }
}

/// The mass properties per length of the section at σ of element `el`, in the root frame.
fn section_mass_point(mesh: &Mesh, el: &super::mesh::ElementGeom, sigma: f64) -> MassPoint {
    let sec = mesh.section_at(el.arc(sigma));
    let f = el.frame(sec.twist);
    let (e2, e3) = (f.column(1).into_owned(), f.column(2).into_owned());
    let c = sec.cg[0] * e2 + sec.cg[1] * e3;
    let j =
        sec.m_xixi * e2 * e2.transpose() + sec.m_etaeta * e3 * e3.transpose() + sec.m_xieta * (e2 * e3.transpose() + e3 * e2.transpose());
    MassPoint { r: el.point(sigma), m: sec.mass, c, j }
}
