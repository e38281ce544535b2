//! The blade's time integrator under prescribed hub motion and aero loads.
//!
//! K, C and the load are evaluated from the invariants when the inputs change (only what
//! changed: K and C when the hub motion does, the station loads' part when they do): once per
//! communication step for held inputs, at every internal step where the root motion varies
//! within it. The step is cut into equal internal steps h ≤ h_max that land exactly on its
//! end; the iteration matrix is made current at the first of them and otherwise factorised
//! again only when the motion has drifted ([`super::drift`], docs/theory.md §9.3). An
//! internal step allocates nothing.
//!
//! Two forms share the code: nodal (band matrices of all free DOFs) and modal (q = Φ η with
//! the first N undamped modes at a reference speed; dense N × N, [`super::reduction`]). Root
//! loads use the force summation (external loads minus the inertial resultant), evaluated
//! through precomputed maps ([`super::outputs`]), which stays right with few modes.

use super::drift::DEFAULT_REFACTOR_TOLERANCE;
use super::integrator::{AlphaCoefficients, Core};
use super::options::{DynamicsError, DynamicsOptions, Form, InitialState};
use super::outputs::OutputMap;
use super::reduction::Reduction;
use super::signals::{Inputs, Outputs};
use super::soft::SoftModes;
use crate::linalg::{Band, BandLu, Dense, DenseLu};
use crate::model::invariants::DampingTerm;
use crate::model::linearisation::LinearisationCheck;
use crate::model::{steady_rotation, Blade, FfrModel, GeometricFields, HubMotion, LoadStiffness, Rotor};
use nalgebra::Vector3;

// one per simulator, so the modal variant's size costs nothing worth a box
#[allow(clippy::large_enum_variant)]
enum Backend {
    Nodal(Core<Band, BandLu>),
    Modal {
        core: Core<Dense, DenseLu>,
        reduced: Reduction,
        /// Φᵀ B, the aero projection in modal coordinates.
        b: Vec<f64>,
    },
}

/// Runs `$body` with `$core` the integrator, `$inv` its invariants and `$b` its aero
/// projection, whichever the form.
macro_rules! with_form {
    ($self:ident, $core:ident, $inv:ident, $b:ident => $body:expr) => {
        match &mut $self.backend {
            Backend::Nodal($core) => {
                let $inv = &$self.model.inv;
                let $b = $self.model.aero.matrix();
                $body
            }
            Backend::Modal { core: $core, reduced, b } => {
                let $inv = &reduced.inv;
                let $b = &b[..];
                $body
            }
        }
    };
}

/// ω h_max below which an input set since the step reaches a mode through the outputs, and
/// below which the outputs at the step's end use a mode's consistent acceleration
/// ([`super::soft`]).
pub const FEEDTHROUGH_CUTOFF: f64 = 0.3;
pub const END_CUTOFF: f64 = 1.0;

/// The blade's time integrator.
pub struct Simulator {
    /// The model with its aero stations (`model.aero`).
    pub model: FfrModel,
    pub options: DynamicsOptions,
    params: AlphaCoefficients,
    backend: Backend,
    /// Time (s).
    pub time: f64,
    /// The inputs K, C and the load were last evaluated for (None: not evaluated).
    assembled: Option<Inputs>,
    /// How far the motion and loads may drift before the iteration matrix is factorised
    /// again ([`super::drift`]), and the factorisations so far.
    refactor_tolerance: f64,
    factorisations: u64,
    /// The motion changed at the last assembly (it moves from step to step).
    moving: bool,
    /// The inputs held over the last step (or since the initialisation).
    inputs: Inputs,
    /// Scratch inputs of [`Simulator::step_varying`] (allocated once).
    varying: Inputs,
    /// Outputs as linear maps of the integrator's coordinates.
    out_map: OutputMap,
    /// Work vectors of the tangents: the acceleration change, the packed station loads'.
    tangent: Vec<f64>,
    dl: Vec<f64>,
    /// Station loads all zero (of this blade's station count).
    zero_loads: Inputs,
    /// The modes the step resolves, through which the outputs answer an input changed since
    /// the step ([`super::soft`]).
    soft: SoftModes,
    /// The inputs at the end of the last step (or of the initialisation, or when a state was
    /// set), for which the integrator kept its residual ([`Core::mark_end`]); `end_valid`
    /// false: to be taken from the current inputs.
    end_inputs: Inputs,
    end_valid: bool,
    /// The shaft axis in the root frame (the rotor plane's normal, for the linearisation
    /// check) and the nodal deformation of a modal state, its work vector.
    axis: Vector3<f64>,
    q_nodal: Vec<f64>,
    /// The integrator coordinates of the undeformed blade about a deflected reference (the
    /// state "at rest"); empty about the undeformed blade (zero).
    rest: Vec<f64>,
}

impl Simulator {
    pub fn new(blade: &Blade, options: DynamicsOptions) -> Result<Simulator, DynamicsError> {
        // refused before the model is built
        check_options(&options)?;
        Simulator::from_model(FfrModel::new(blade, options.model), &blade.rotor, options)
    }

    /// The simulator of a model already built, e.g. on a deflected reference
    /// ([`crate::model::reference::model_about`]); `rotor` is its blade's.
    pub fn from_model(model: FfrModel, rotor: &Rotor, options: DynamicsOptions) -> Result<Simulator, DynamicsError> {
        check_options(&options)?;
        if model.inv.k_geo_of.is_some() {
            return Err(DynamicsError::Input("the model was built for one motion's body-force field (GeometricFields::Motion); the time integration needs the basis fields'".into()));
        }
        // the station loads' steady stress where an analysis' model left it out
        let model = model.completed(LoadStiffness::Build, GeometricFields::Basis);
        if let DampingTerm::Unavailable(why) = &model.inv.damping {
            return Err(DynamicsError::Damping(why.clone()));
        }
        let n = model.n;
        let ns = model.aero.station_count();
        let nodal_map = OutputMap::new(&model);
        // the modes an input set since the step reaches, and those the outputs at the step's
        // end see with their consistent acceleration (src/sim/soft.rs)
        let (feedthrough, end) = (FEEDTHROUGH_CUTOFF / options.h_max, END_CUTOFF / options.h_max);
        let (backend, out_map, soft) = match options.form {
            Form::Nodal => {
                if matches!(model.inv.damping, DampingTerm::LowRank(_)) {
                    return Err(DynamicsError::ModalDampingNodal);
                }
                let soft = SoftModes::nodal(&model, &steady_rotation(rotor, rotor.nominal_speed), feedthrough, end)?;
                (Backend::Nodal(Core::new(&model.inv, n)?), nodal_map, soft)
            }
            Form::Modal { modes, reference_speed } => {
                let reference = steady_rotation(rotor, reference_speed);
                let reduced = Reduction::new(&model, &reference, modes)?;
                let b = reduced.project_columns(model.aero.matrix(), n);
                let core = Core::new(&reduced.inv, reduced.modes)?;
                let out_map = nodal_map.projected(&reduced.phi, reduced.modes);
                let soft = SoftModes::dense(&reduced.inv, &reference, feedthrough, end)?;
                (Backend::Modal { core, reduced, b }, out_map, soft)
            }
        };
        // the pieces' sensitivities for the drift tolerance, at the nominal speed
        let mut backend = backend;
        let params = AlphaCoefficients::new(options.rho_inf);
        let nominal = steady_rotation(rotor, rotor.nominal_speed);
        match &mut backend {
            Backend::Nodal(core) => core.estimate_sensitivity(&model.inv, &params, options.h_max, &nominal)?,
            Backend::Modal { core, reduced, .. } => core.estimate_sensitivity(&reduced.inv, &params, options.h_max, &nominal)?,
        }
        let m_coords = match &backend {
            Backend::Nodal(c) => c.m,
            Backend::Modal { core, .. } => core.m,
        };
        let rest = match (&model.reference, &backend) {
            (None, _) => Vec::new(),
            (Some(r), Backend::Nodal(_)) => undeformed_coordinates(&model, r),
            (Some(r), Backend::Modal { reduced, .. }) => {
                // the M-orthogonal projection on the (M-orthonormal) basis: η = Φᵀ M q
                let q = undeformed_coordinates(&model, r);
                let mut mq = vec![0.0; n];
                model.inv.mass.mul_vec(&q, &mut mq);
                reduced.project_columns(&mq, n)
            }
        };
        Ok(Simulator {
            params,
            backend,
            out_map,
            time: 0.0,
            assembled: None,
            refactor_tolerance: DEFAULT_REFACTOR_TOLERANCE,
            factorisations: 0,
            moving: false,
            inputs: Inputs::new(ns, HubMotion::default()),
            varying: Inputs::new(ns, HubMotion::default()),
            tangent: vec![0.0; m_coords],
            dl: vec![0.0; 6 * ns],
            zero_loads: Inputs::new(ns, HubMotion::default()),
            soft,
            end_inputs: Inputs::new(ns, HubMotion::default()),
            end_valid: false,
            axis: steady_rotation(rotor, 1.0).omega,
            q_nodal: vec![0.0; n],
            rest,
            model,
            options,
        })
    }

    /// The drift of the motion and loads beyond which the iteration matrix is factorised
    /// again ([`super::drift`]); 0 factorises at every change of K or C (negative or not
    /// finite: refused, the tolerance is left as it was).
    pub fn set_refactor_tolerance(&mut self, tolerance: f64) -> Result<(), DynamicsError> {
        if !(tolerance.is_finite() && tolerance >= 0.0) {
            return Err(DynamicsError::Input(format!("refactorisation tolerance must be finite and not negative, got {tolerance}")));
        }
        self.refactor_tolerance = tolerance;
        Ok(())
    }

    /// Factorisations of the iteration matrix so far.
    pub fn factorisations(&self) -> u64 {
        self.factorisations
    }

    /// Number of integrator coordinates (n nodal DOFs or N modes).
    pub fn coordinates(&self) -> usize {
        match &self.backend {
            Backend::Nodal(c) => c.m,
            Backend::Modal { core, .. } => core.m,
        }
    }

    /// Refuses inputs that are not finite or not of this blade's station count.
    fn check_inputs(&self, inputs: &Inputs) -> Result<(), DynamicsError> {
        inputs.check().map_err(DynamicsError::Input)?;
        let stations = self.model.aero.station_count();
        if inputs.stations() != stations || inputs.aero_moment.len() != stations {
            return Err(DynamicsError::Input(format!("expected {stations} aero stations")));
        }
        Ok(())
    }

    /// Brings K, C and f up to date with the inputs, recomputing only what changed.
    fn assemble(&mut self, inputs: &Inputs) {
        let motion_changed = self.assembled.as_ref().is_none_or(|a| a.motion != inputs.motion);
        let loads_changed = self.assembled.as_ref().is_none_or(|a| !a.same_loads(inputs));
        let load_stiffness = (loads_changed && self.model.inv.load_dependent()) || self.assembled.is_none();
        self.moving = motion_changed;
        if motion_changed {
            with_form!(self, core, inv, _b => core.set_motion(inv, &inputs.motion));
        }
        if load_stiffness {
            with_form!(self, core, inv, _b => core.set_load_stiffness(inv, inputs.packed_loads()));
        }
        if motion_changed || load_stiffness {
            with_form!(self, core, _inv, _b => core.form_stiffness());
        }
        if loads_changed {
            with_form!(self, core, _inv, b => core.set_loads(b, inputs.packed_loads()));
        }
        if motion_changed || loads_changed {
            with_form!(self, core, _inv, _b => core.total_load());
        }
        match &mut self.assembled {
            Some(a) => a.copy_from(inputs),
            None => self.assembled = Some(inputs.clone()),
        }
    }

    /// Sets the initial state at time t0 for the given inputs.
    pub fn initialize(&mut self, t0: f64, inputs: &Inputs) -> Result<(), DynamicsError> {
        self.check_inputs(inputs)?;
        self.time = t0;
        self.assembled = None;
        with_form!(self, core, _inv, _b => core.invalidate());
        self.assemble(inputs);
        let steady = self.options.initial == InitialState::Steady;
        let rest = &self.rest;
        with_form!(self, core, _inv, _b => {
            core.state.x.iter_mut().for_each(|x| *x = 0.0);
            if !steady && !rest.is_empty() {
                core.state.x.copy_from_slice(rest);
            }
            core.state.v.iter_mut().for_each(|x| *x = 0.0);
            if steady {
                core.steady()?;
            }
            core.consistent_acceleration();
        });
        self.inputs = inputs.clone();
        self.end_valid = false;
        Ok(())
    }

    /// Advances by `dt` with the inputs held over the step. On failure the state is left as
    /// it was before the call.
    pub fn step(&mut self, inputs: &Inputs, dt: f64) -> Result<(), DynamicsError> {
        self.check_inputs(inputs)?;
        self.step_varying(dt, &mut |_, buf: &mut Inputs| buf.copy_from(inputs))
    }

    /// Advances by `dt` with inputs that vary over the step: `inputs_at(t, buf)` writes the
    /// inputs at time t into `buf` (preallocated, of this blade's station count). Each internal
    /// step of length h from t_k takes them at t_k + (1 − α_f) h, where the generalised-α
    /// balance is taken (second order for smooth inputs); K and C follow them and the
    /// iteration matrix is factorised again as [`super::drift`] says. The held inputs afterwards are those
    /// at the end of the step (for the outputs). On failure the state is left as it was.
    pub fn step_varying(&mut self, dt: f64, inputs_at: &mut dyn FnMut(f64, &mut Inputs)) -> Result<(), DynamicsError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(DynamicsError::CommunicationStep(dt));
        }
        let nsub = ((dt / self.options.h_max) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
        let h = dt / nsub as f64;
        let p = self.params;
        let limit = 1e6 * self.model.mesh.length.max(1.0);
        let time = self.time;
        with_form!(self, core, _inv, _b => core.save());
        // (an empty Inputs does not allocate)
        let mut buf = std::mem::replace(&mut self.varying, Inputs::new(0, HubMotion::default()));
        let mut run = || -> Result<(), DynamicsError> {
            for k in 0..nsub {
                inputs_at(time + (k as f64 + 1.0 - p.af) * h, &mut buf);
                self.check_inputs(&buf)?;
                self.assemble(&buf);
                // S current at the start of every communication step, so that a step's
                // result depends on its state and inputs alone (a state set or restored
                // between steps is continued exactly as the run it came from)
                let tolerance = if k == 0 { 0.0 } else { self.refactor_tolerance };
                let moving = self.moving;
                if with_form!(self, core, _inv, _b => core.stale(h, tolerance, moving)) {
                    with_form!(self, core, inv, _b => core.factor(inv, &p, h))?;
                    self.factorisations += 1;
                }
                with_form!(self, core, inv, _b => core.step(inv, &p, h));
            }
            let st = with_form!(self, core, _inv, _b => core.state.x.iter().chain(&core.state.v).all(|x| x.is_finite() && x.abs() < limit));
            if !st {
                return Err(DynamicsError::Diverged { time, limit });
            }
            inputs_at(time + dt, &mut buf);
            self.check_inputs(&buf)?;
            Ok(())
        };
        let r = run();
        match r {
            Ok(()) => {
                self.time += dt;
                self.inputs.copy_from(&buf);
                self.varying = buf;
                self.mark_end();
                Ok(())
            }
            Err(e) => {
                self.varying = buf;
                with_form!(self, core, _inv, _b => {
                    core.restore();
                    core.invalidate()
                });
                Err(e)
            }
        }
    }

    /// Nodal deflection q, velocity q̇ and acceleration q̈ (free DOFs), computed on request
    /// (q = Φη in modal form; the time step and the outputs never need them).
    pub fn nodal_state(&self) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        match &self.backend {
            Backend::Nodal(c) => (c.state.x.clone(), c.state.v.clone(), c.state.a.clone()),
            Backend::Modal { core, reduced, .. } => {
                let n = self.model.n;
                (reduced.expand(&core.state.x, n), reduced.expand(&core.state.v, n), reduced.expand(&core.state.a, n))
            }
        }
    }

    /// Integrator state (x, v, a) in its own coordinates.
    pub fn state(&self) -> (&[f64], &[f64], &[f64]) {
        let s = match &self.backend {
            Backend::Nodal(c) => &c.state,
            Backend::Modal { core, .. } => &core.state,
        };
        (&s.x, &s.v, &s.a)
    }

    /// The linearisation check of the current deformation about the model's reference
    /// ([`LinearisationCheck`]); allocates nothing.
    pub fn linearisation_check(&mut self) -> LinearisationCheck {
        match &self.backend {
            Backend::Nodal(c) => LinearisationCheck::new(&self.model, &self.axis, &c.state.x),
            Backend::Modal { core, reduced, .. } => {
                reduced.expand_into(&core.state.x, &mut self.q_nodal);
                LinearisationCheck::new(&self.model, &self.axis, &self.q_nodal)
            }
        }
    }

    /// Restores an integrator state (x, v, a) and the time; inputs are those of the last
    /// step (use [`Simulator::set_inputs`] to change them).
    pub fn set_state(&mut self, time: f64, x: &[f64], v: &[f64], a: &[f64]) -> Result<(), DynamicsError> {
        self.check_state(time, x, v, a)?;
        let s = match &mut self.backend {
            Backend::Nodal(c) => &mut c.state,
            Backend::Modal { core, .. } => &mut core.state,
        };
        s.x.copy_from_slice(x);
        s.v.copy_from_slice(v);
        s.a.copy_from_slice(a);
        self.time = time;
        self.end_valid = false;
        with_form!(self, core, _inv, _b => core.invalidate());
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
        with_form!(self, core, _inv, _b => core.consistent_acceleration());
        Ok(())
    }

    /// The inputs of the last step (or of the initialisation).
    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// Replaces the held inputs (for outputs at the current time).
    pub fn set_inputs(&mut self, inputs: &Inputs) -> Result<(), DynamicsError> {
        self.check_inputs(inputs)?;
        self.inputs.copy_from(inputs);
        Ok(())
    }

    /// Outputs at the current time and inputs, into preallocated `out`. The root loads use
    /// the acceleration consistent with the state and these inputs, M⁻¹ (f − C v − K x), not
    /// the integrator's algorithmic one (docs/theory.md §9): K, C and f are brought up to
    /// date with the inputs first (nothing to do when they are those of the last internal
    /// step). No allocation.
    pub fn outputs(&mut self, out: &mut Outputs) {
        if !self.end_valid {
            self.mark_end();
        }
        let at_end = self.inputs == self.end_inputs;
        self.assemble_held();
        let (map, u, soft) = (&self.out_map, &self.inputs, &mut self.soft);
        with_form!(self, core, _inv, _b => {
            core.output_acceleration(soft, at_end);
            let (x, v, a) = (&core.state.x, &core.state.v, core.consistent());
            map.evaluate(&u.motion, u, x, v, a, out);
        });
    }

    /// K, C and f of the held inputs.
    fn assemble_held(&mut self) {
        let inputs = std::mem::replace(&mut self.inputs, Inputs::new(0, HubMotion::default()));
        self.assemble(&inputs);
        self.inputs = inputs;
    }

    /// The held inputs are those the state stands at: the integrator keeps its residual for
    /// the outputs' answer to inputs set later.
    fn mark_end(&mut self) {
        self.assemble_held();
        let soft = &mut self.soft;
        with_form!(self, core, inv, _b => core.mark_end(inv, soft));
        self.end_inputs.copy_from(&self.inputs);
        self.end_valid = true;
    }

    /// Number of modes through which the outputs answer an input changed since the step
    /// (those below 1 / h_max, [`super::soft`]).
    pub fn soft_modes(&self) -> usize {
        self.soft.count(super::soft::Band::Feedthrough)
    }

    /// The change of the root force and moment (root frame, about the root origin) at the
    /// current state and inputs for a change `dmotion` of the root motion and `dloads` of the
    /// station loads (its motion part unused; of this blade's station count): the exact derivative of [`Self::outputs`]'
    /// root loads along that direction (the state held). No allocation.
    pub fn root_load_tangent(&mut self, dmotion: &HubMotion, dloads: &Inputs) -> (Vector3<f64>, Vector3<f64>) {
        let dc = self.inputs.motion.field_tangent(dmotion).coefficients();
        debug_assert_eq!(dloads.stations(), self.model.aero.station_count());
        let mut da = std::mem::take(&mut self.tangent);
        for (d, l) in self.dl.iter_mut().zip(dloads.packed_loads()) {
            *d = l;
        }
        let (map, dl, soft) = (&self.out_map, &self.dl, &mut self.soft);
        let r = with_form!(self, core, inv, b => {
            core.acceleration_tangent(soft, inv, b, &dc, &dmotion.omega, dl, &mut da);
            map.root_loads(&dc, &dmotion.omega, dloads, &core.state.x, &core.state.v, &da)
        });
        self.tangent = da;
        r
    }

    /// The blade's interface mass at the root, root frame, about the root origin:
    /// M_I = −∂[F; M]/∂[a₀; ω̇] of the root loads at the current state (6 × 6, row r, column k),
    /// M_RR − H Φ_f Φ_fᵀ M_fR to first order in the deformation: the rigid mass less the
    /// effective masses of the modes an input change reaches ([`super::soft`]), the inertia a
    /// hub feels at once (docs/theory.md §9.1). No allocation.
    pub fn interface_mass(&mut self) -> [[f64; 6]; 6] {
        let mut m = [[0.0; 6]; 6];
        let zero = std::mem::replace(&mut self.zero_loads, Inputs::new(0, HubMotion::default()));
        for k in 0..6 {
            let mut d = HubMotion::default();
            if k < 3 {
                d.acc[k] = 1.0;
            } else {
                d.omega_dot[k - 3] = 1.0;
            }
            let (f, mo) = self.root_load_tangent(&d, &zero);
            for (row, c) in m.iter_mut().zip(f.iter().chain(mo.iter())) {
                row[k] = -c;
            }
        }
        self.zero_loads = zero;
        m
    }
}

/// ρ∞ in [0, 1] and a positive, finite h_max.
fn check_options(options: &DynamicsOptions) -> Result<(), DynamicsError> {
    if !(0.0..=1.0).contains(&options.rho_inf) {
        return Err(DynamicsError::RhoInf(options.rho_inf));
    }
    if !(options.h_max.is_finite() && options.h_max > 0.0) {
        return Err(DynamicsError::Step(options.h_max));
    }
    Ok(())
}

/// The coordinates of the undeformed blade about the deflected reference `r`, to first order:
/// at each node the displacement X − x_ref and the rotation −log R_ref.
fn undeformed_coordinates(model: &FfrModel, r: &crate::model::configuration::ReferenceShape) -> Vec<f64> {
    let undeformed = &r.undeformed_nodes;
    let mut q = vec![0.0; model.n];
    for (k, (x, rot)) in r.configuration.pos.iter().zip(&r.configuration.rot).enumerate() {
        let u = undeformed[k] - x;
        let th = -nalgebra::Rotation3::from_matrix_unchecked(*rot).scaled_axis();
        for d in 0..3 {
            if let Some(i) = model.dof[6 * k + d] {
                q[i] = u[d];
            }
            if let Some(i) = model.dof[6 * k + 3 + d] {
                q[i] = th[d];
            }
        }
    }
    q
}
