//! The steady deflected shape as the reference configuration (docs/theory.md §10).
//!
//! The FFR model is linear in the deformation about the configuration it is built on. Where
//! the steady deflection is of the order of the geometry that makes the loads (a coned blade
//! the centrifugal load flattens, a swept tip), the model of the undeformed blade has the
//! steady stress resultants and the Coriolis and centrifugal couplings of the wrong shape. A
//! deflected reference solves the geometrically nonlinear steady equilibrium under the steady
//! loads and builds the model on that shape ([`Mesh::deformed`]) with the prestress that holds
//! it there, so the steady motion and loads leave q = 0 and every perturbation is about it.
//!
//! The solve is Newton with an updated reference: at each iterate the model is rebuilt on the
//! current configuration and its stiffness K = K_s + K_geo + K_in (+ K_load) is the tangent,
//! the external load F is the body forces at the current positions plus the station loads at
//! the current points, and the internal force is corotational: each element's end rotations
//! and stretch relative to its chord frame through its linear stiffness. At convergence the
//! tangent is the model linearised about the equilibrium, which is the model returned.

use super::blade::{Blade, RootCondition};
use super::configuration::{Configuration, ReferenceShape};
use super::element::Vec12;
use super::ffr::{FfrModel, GeometricFields, LoadStiffness, ModelOptions};
use super::hub::HubMotion;
use super::mesh::Mesh;
use crate::linalg::band::BandLu;
use nalgebra::{Matrix3, Rotation3, Vector3};

/// The configuration the model is linearised about (no default here: the analyses take
/// `Deflected`, the FMU `Undeformed`, each says why).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reference {
    /// The undeformed blade (the blade file's geometry with precone and pitch).
    Undeformed,
    /// The steady deflected shape under the steady motion and loads (the operating state).
    Deflected,
}

impl std::str::FromStr for Reference {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "deflected" => Ok(Reference::Deflected),
            "undeformed" => Ok(Reference::Undeformed),
            o => Err(format!("unknown reference `{o}` (expected deflected or undeformed)")),
        }
    }
}

impl std::fmt::Display for Reference {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Reference::Undeformed => "undeformed",
            Reference::Deflected => "deflected",
        })
    }
}

/// Why no steady deflected shape was found.
#[derive(Clone, Debug, PartialEq)]
pub enum ReferenceError {
    /// The tangent stiffness is singular or has negative pivots: no stable steady state
    /// (a hinged blade at rest, buckling, divergence).
    Unstable { iteration: usize, negative_pivots: usize },
    /// Newton did not converge.
    NotConverged { iterations: usize, residual: f64 },
    /// The steady station loads do not fit the blade's aero stations.
    Loads(String),
}

impl std::fmt::Display for ReferenceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReferenceError::Unstable { iteration, negative_pivots } => write!(
                f,
                "no stable steady deflected shape: the tangent stiffness is singular or indefinite ({negative_pivots} negative pivots at Newton iteration {iteration}); use the undeformed reference"
            ),
            ReferenceError::NotConverged { iterations, residual } => {
                write!(f, "the steady deflected shape did not converge in {iterations} Newton iterations (relative residual {residual:.1e})")
            }
            ReferenceError::Loads(why) => write!(f, "steady aero loads: {why}"),
        }
    }
}

impl std::error::Error for ReferenceError {}

/// Newton iterations before giving up.
pub const MAX_ITERATIONS: usize = 60;
/// The largest section rotation (rad) of one Newton step, and of node displacement over L.
pub const MAX_TURN: f64 = 0.2;
/// Converged when the residual is below this fraction of the steady load, or when the last
/// Newton step moved no node by more than `STEP_TOLERANCE` of the blade length and turned
/// none by more than that (rad): with a nearly inextensible blade (EA/EI·L² ~ 1e7) the
/// residual's axial part stalls at the rounding of the positions times EA/ℓ.
pub const TOLERANCE: f64 = 1e-10;
pub const STEP_TOLERANCE: f64 = 1e-8;
/// A step this small that reduced the residual by less than 4× ends the iteration too.
pub const STALL_STEP: f64 = 1e-6;

/// The model of `blade` linearised about the configuration `choice` under the steady hub
/// motion `motion` and station loads `loads` (packed [f₁; m₁; …], root frame; empty: none).
/// With `Undeformed` the loads are only the ones the geometric stiffness is taken at.
pub fn model_about(
    blade: &Blade,
    options: ModelOptions,
    choice: Reference,
    motion: &HubMotion,
    loads: &[f64],
) -> Result<FfrModel, ReferenceError> {
    let mut model = model_about_from(blade, options, choice, motion, loads, None, GeometricFields::Basis)?;
    // a model for any later use (a simulation's station loads among them)
    model = model.completed(LoadStiffness::Build, GeometricFields::Basis);
    Ok(model)
}

/// [`model_about`] with the Newton solve of a deflected reference started from `start` (a
/// neighbouring speed's converged configuration, say) instead of the undeformed blade. The
/// station loads' geometric stiffness is assembled only where there are station loads (an
/// analysis never reads it otherwise); that of the body forces for the basis fields or
/// `motion`'s alone, as `fields` says.
pub fn model_about_from(
    blade: &Blade,
    options: ModelOptions,
    choice: Reference,
    motion: &HubMotion,
    loads: &[f64],
    start: Option<&Configuration>,
    fields: GeometricFields,
) -> Result<FfrModel, ReferenceError> {
    let load_stiffness = if loads.is_empty() { LoadStiffness::Skip } else { LoadStiffness::Build };
    match choice {
        Reference::Undeformed => {
            let mut model = FfrModel::on_mesh_for(blade, options, Mesh::new(blade), load_stiffness, fields);
            if !loads.is_empty() {
                model.set_steady_loads(loads.to_vec()).map_err(ReferenceError::Loads)?;
            }
            Ok(model)
        }
        Reference::Deflected => steady_reference_from(blade, options, motion, loads, start, load_stiffness, fields),
    }
}

/// Solves the geometrically nonlinear steady equilibrium of the blade under the steady hub
/// motion and station loads and returns the model built on that shape, with its prestress
/// and reference shape set (module documentation).
pub fn steady_reference(blade: &Blade, options: ModelOptions, motion: &HubMotion, loads: &[f64]) -> Result<FfrModel, ReferenceError> {
    steady_reference_from(blade, options, motion, loads, None, LoadStiffness::Build, GeometricFields::Basis)
}

/// [`steady_reference`] from the configuration `start` (None: the undeformed blade), the
/// returned model with the station loads' geometric stiffness as `load_stiffness` says and the
/// body forces' as `fields` says. The iterates are models of `motion` alone, with the station
/// loads' stiffness only where there are station loads (what the tangent needs).
pub fn steady_reference_from(
    blade: &Blade,
    options: ModelOptions,
    motion: &HubMotion,
    loads: &[f64],
    start: Option<&Configuration>,
    load_stiffness: LoadStiffness,
    fields: GeometricFields,
) -> Result<FfrModel, ReferenceError> {
    let own = GeometricFields::Motion(motion.field());
    let mesh0 = Mesh::new(blade);
    let iterates = if loads.is_empty() { LoadStiffness::Skip } else { LoadStiffness::Build };
    let mut config = match start {
        Some(c) if c.pos.len() == mesh0.nodes.len() => c.clone(),
        _ => Configuration::undeformed(&mesh0),
    };
    let first_mesh = if start.is_some() { mesh0.deformed(&config) } else { mesh0.clone() };
    let mut model = FfrModel::on_mesh_for(blade, options, first_mesh, iterates, own);
    let undeformed_stations = FfrModel::station_frames_on(blade, options, &mesh0);
    let length = mesh0.length;
    let mut residual = f64::INFINITY;
    let mut last_step = f64::INFINITY;
    let mut previous = f64::INFINITY;
    for iteration in 0..=MAX_ITERATIONS {
        if !loads.is_empty() {
            model.set_steady_loads(loads.to_vec()).map_err(ReferenceError::Loads)?;
        }
        let mut external = model.steady_load(motion);
        if !loads.is_empty() {
            external.iter_mut().zip(model.aero.project(loads)).for_each(|(a, b)| *a += b);
        }
        let internal = internal_force(&mesh0, &config, &model, blade.root);
        let scale = external.iter().chain(&internal).fold(0.0_f64, |m, x| m.max(x.abs()));
        let mut r: Vec<f64> = external.iter().zip(&internal).map(|(f, g)| f - g).collect();
        residual = if scale > 0.0 { r.iter().fold(0.0_f64, |m, x| m.max(x.abs())) / scale } else { 0.0 };
        // converged, or stalled at the rounding floor: a small step that no longer reduces
        // the residual
        let stalled = last_step < STALL_STEP && residual > 0.25 * previous;
        previous = residual;
        if residual <= TOLERANCE || last_step < STEP_TOLERANCE || stalled {
            // (a warm start that is converged as it stands is checked too)
            if iteration > 0 || start.is_some() {
                let k = model.stiffness(motion);
                let mut lu = BandLu::new(model.n, k.kd());
                match lu.factor(&k).map(|_| lu.negative_pivots()) {
                    Ok(0) => {}
                    Ok(negative_pivots) => return Err(ReferenceError::Unstable { iteration, negative_pivots }),
                    Err(_) => return Err(ReferenceError::Unstable { iteration, negative_pivots: 0 }),
                }
            }
            model = model.completed(load_stiffness, fields);
            return Ok(finish(model, config, external, undeformed_stations, iteration, residual, &mesh0));
        }
        if iteration == MAX_ITERATIONS {
            break;
        }
        // the tangent may be indefinite on the way (the undeformed coned blade's spurious
        // divergence is what the reference removes): only the converged one must be stable
        let k = model.stiffness(motion);
        let mut lu = BandLu::new(model.n, k.kd());
        if lu.factor(&k).is_err() {
            return Err(ReferenceError::Unstable { iteration, negative_pivots: 0 });
        }
        lu.solve(&mut r);
        if !r.iter().all(|x| x.is_finite()) {
            return Err(ReferenceError::Unstable { iteration, negative_pivots: 0 });
        }
        // a step that would turn a section by more than MAX_TURN (or move a node by more than
        // MAX_TURN × L) is shortened to it: a large deflection is reached in several steps
        let largest = (0..config.pos.len()).fold(0.0_f64, |m, k| {
            let (du, dth) = model.node_motion(&r, k);
            m.max(du.norm() / length).max(dth.norm())
        });
        let scale = if largest > MAX_TURN { MAX_TURN / largest } else { 1.0 };
        for k in 0..config.pos.len() {
            let (du, dth) = model.node_motion(&r, k);
            config.advance(k, scale * du, scale * dth);
        }
        model = FfrModel::on_mesh_for(blade, options, mesh0.deformed(&config), iterates, own);
        last_step = scale * largest;
    }
    Err(ReferenceError::NotConverged { iterations: MAX_ITERATIONS, residual })
}

/// Sets the prestress (the steady load at the reference, so that q = 0 is its equilibrium)
/// and the reference shape the outputs add back.
fn finish(
    mut model: FfrModel,
    configuration: Configuration,
    external: Vec<f64>,
    undeformed_stations: Vec<super::loads::StationFrame>,
    iterations: usize,
    residual: f64,
    mesh0: &Mesh,
) -> FfrModel {
    let last = configuration.pos.len() - 1;
    let tip = (configuration.pos[last] - mesh0.nodes[last], configuration.rot[last]);
    // each station's section turns as the nodes' rotations interpolated along the geodesic
    // at its place in the element, R_a exp(σ log(R_aᵀ R_b)) (the element frame has their mean)
    let stations = undeformed_stations
        .iter()
        .enumerate()
        .map(|(j, und)| {
            let def = model.aero.station_frame(j);
            let (e, sigma) = mesh0.locate(model.aero.layout.stations[j].s);
            let [a, b] = mesh0.elements[e].nodes;
            let (ra, rb) = (configuration.rot[a], configuration.rot[b]);
            let rel = Rotation3::from_matrix_unchecked(ra.transpose() * rb).scaled_axis();
            (def.point - und.point, ra * Rotation3::new(sigma * rel).matrix())
        })
        .collect();
    model.aero.set_station_frames(undeformed_stations);
    model.inv.prestress = external;
    let undeformed_nodes = mesh0.nodes.clone();
    model.reference = Some(ReferenceShape { configuration, tip, stations, undeformed_nodes, iterations, residual });
    model
}

/// The corotational internal force of configuration `c` on the free DOFs of `model` (built on
/// `mesh0.deformed(c)`): per element, its stretch ℓ − ℓ₀ and the rotations ψ of its end
/// sections relative to its chord frame E (Eᵀ R E₀ = exp ψ̃) through its linear stiffness of
/// the current chord, turned back by E; plus the root hinge springs on the root rotation.
pub fn internal_force(mesh0: &Mesh, c: &Configuration, model: &FfrModel, root: RootCondition) -> Vec<f64> {
    let mut f = vec![0.0; model.n];
    for (e, el0) in mesh0.elements.iter().enumerate() {
        // the stiffness on the current chord, so that the local forces are in equilibrium in
        // the element's current geometry (on ℓ₀ the end moments' shear would miss ℓ − ℓ₀,
        // and the soft hinge of a stiff blade sees that imbalance)
        let frame0 = el0.frame(mesh0.section_at(el0.arc(0.5)).twist);
        let (kl, frame) = model.mesh.element_stiffness(e);
        let el = &model.mesh.elements[e];
        let psi = |node: usize| -> Vector3<f64> {
            let rel = frame.transpose() * c.rot[node] * frame0;
            Rotation3::from_matrix_unchecked(rel).scaled_axis()
        };
        let mut d = Vec12::zeros();
        d.fixed_rows_mut::<3>(3).copy_from(&psi(el.nodes[0]));
        d[6] = el.length - el0.length;
        d.fixed_rows_mut::<3>(9).copy_from(&psi(el.nodes[1]));
        // local forces, turned into the root frame block by block (the transpose of the
        // global-to-local map of matrix_global)
        let local = kl * d;
        let map = model.map(e);
        for blk in 0..4 {
            let v = frame * local.fixed_rows::<3>(3 * blk);
            for k in 0..3 {
                if let Some(i) = map[3 * blk + k] {
                    f[i] += v[k];
                }
            }
        }
    }
    if let RootCondition::Hinged { flap, lag } = root {
        let th = Rotation3::from_matrix_unchecked(c.rot[0]).scaled_axis();
        for (d, h, v) in [(4, flap, th.y), (5, lag, th.z)] {
            if let Some(i) = model.dof[d] {
                f[i] += h.stiffness * v;
            }
        }
    }
    f
}

/// The total displacement and rotation (root frame, from the undeformed blade) of a point of
/// the reference shape moved elastically by `disp` and turned by `rot` about it:
/// u_ref + disp and log(exp(θ̃) R_ref).
pub fn compose(reference: &(Vector3<f64>, Matrix3<f64>), disp: Vector3<f64>, rot: Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let total = Rotation3::new(rot).matrix() * reference.1;
    (reference.0 + disp, Rotation3::from_matrix_unchecked(total).scaled_axis())
}
