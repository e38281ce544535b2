//! Rotor mode for Python, typed: a time run through the library's rotor signals
//! (`ffr_blade::sim::rotor`, the same code as the FMU's hub.frame = 2 and `ffr-blade simulate
//! --rotor`), and the default load scenario (`ffr_blade::sim::scenario`). Conversion only.

use crate::{Blade, SimulationError};
use ffr_blade::model::reference::{steady_reference, Reference};
use ffr_blade::model::{FfrModel, ModelOptions};
use ffr_blade::sim::rotor::{self, AeroFrame, RotorInputs, ROTOR_INPUTS};
use ffr_blade::sim::scenario::{span_shares, Gust, LiftScenario};
use ffr_blade::sim::{DynamicsOptions, Form, InitialState, Inputs, Simulator};
use nalgebra::Vector3;
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The default load scenario's station forces at the times `time`: a dict of FMU input names
/// (`aero[i].force[2]`, `aero[i].force[3]`) to arrays.
#[pyfunction]
#[pyo3(signature = (blade, time, lift, gust))]
pub fn _lift_loads<'py>(
    py: Python<'py>,
    blade: &Blade,
    time: PyReadonlyArray1<'py, f64>,
    lift: f64,
    gust: Option<(f64, f64, f64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let scenario = LiftScenario { lift_tip: lift, gust: gust.map(|(start, end, amplitude)| Gust { start, end, amplitude }) };
    let d = PyDict::new(py);
    for (i, r) in span_shares(&blade.data).into_iter().enumerate() {
        let f: Vec<Vector3<f64>> = time.as_slice()?.iter().map(|t| scenario.force(r, *t)).collect();
        d.set_item(format!("aero[{}].force[2]", i + 1), f.iter().map(|v| v.y).collect::<Vec<_>>().into_pyarray(py))?;
        d.set_item(format!("aero[{}].force[3]", i + 1), f.iter().map(|v| v.z).collect::<Vec<_>>().into_pyarray(py))?;
    }
    Ok(d)
}

/// Linear interpolation weight of t between the communication points: (k, w) with
/// t = (1 − w) time[k] + w time[k + 1].
fn locate(time: &[f64], t: f64) -> (usize, f64) {
    if time.len() < 2 {
        return (0, 0.0);
    }
    let k = time.partition_point(|x| *x <= t).saturating_sub(1).min(time.len() - 2);
    (k, ((t - time[k]) / (time[k + 1] - time[k])).clamp(0.0, 1.0))
}

/// A time run in rotor mode: see ffr_blade.simulate_rotor.
#[pyfunction]
#[pyo3(signature = (blade, time, rotor, force, moment, loads_frame, h_max, rho_inf, modes, initial_state, reference))]
#[allow(clippy::too_many_arguments)]
pub fn _simulate_rotor<'py>(
    py: Python<'py>,
    blade: &Blade,
    time: PyReadonlyArray1<'py, f64>,
    rotor: PyReadonlyArray2<'py, f64>,
    force: PyReadonlyArray3<'py, f64>,
    moment: PyReadonlyArray3<'py, f64>,
    loads_frame: &str,
    h_max: f64,
    rho_inf: f64,
    modes: Option<usize>,
    initial_state: &str,
    reference: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let reference: Reference = reference.parse().map_err(|e: String| PyValueError::new_err(format!("reference: {e}")))?;
    let time = time.as_slice()?.to_vec();
    let n = time.len();
    if n < 2 || time.iter().any(|t| !t.is_finite()) || time.windows(2).any(|w| w[1] <= w[0]) {
        return Err(PyValueError::new_err("time: two or more finite communication points in increasing order"));
    }
    let ns = blade.data.aero.stations.len();
    let (rotor, force, moment) = (rotor.as_array().to_owned(), force.as_array().to_owned(), moment.as_array().to_owned());
    if rotor.dim() != (n, ROTOR_INPUTS) || force.dim() != (n, ns, 3) || moment.dim() != (n, ns, 3) {
        return Err(PyValueError::new_err(format!("rotor inputs ({n}, {ROTOR_INPUTS}), force and moment ({n}, {ns}, 3) expected")));
    }
    let loads = match loads_frame {
        "root" => AeroFrame::Root,
        "shaft" => AeroFrame::Shaft,
        o => return Err(PyValueError::new_err(format!("loads_frame = {o:?}: \"root\" or \"shaft\""))),
    };
    let initial = match initial_state {
        "rest" => InitialState::Rest,
        "steady" => InitialState::Steady,
        o => return Err(PyValueError::new_err(format!("initial_state = {o:?}: \"rest\" or \"steady\""))),
    };
    let nominal = blade.data.rotor.nominal_speed;
    let form = modes.map_or(Form::Nodal, |m| Form::Modal { modes: m, reference_speed: nominal });
    let opts = DynamicsOptions { rho_inf, h_max, form, initial, model: ModelOptions::default() };
    let data = blade.data.clone();
    // per point: shaft force, moment, root force, moment, tip disp, rot (18), then per
    // station position, velocity, chord, normal (12)
    let width = 18 + 12 * ns;
    let rows = py
        .detach(|| -> Result<Vec<f64>, String> {
            let mut rows = vec![0.0; n * width];
            let mut inputs_at = |t: f64, r: &mut RotorInputs, u: &mut Inputs| {
                let (k, w) = locate(&time, t);
                let lerp = |a: f64, b: f64| a + w * (b - a);
                for i in 0..ROTOR_INPUTS {
                    r.set(i, lerp(rotor[(k, i)], rotor[(k + 1, i)]));
                }
                for j in 0..ns {
                    u.aero_force[j] = Vector3::from_fn(|c, _| lerp(force[(k, j, c)], force[(k + 1, j, c)]));
                    u.aero_moment[j] = Vector3::from_fn(|c, _| lerp(moment[(k, j, c)], moment[(k + 1, j, c)]));
                }
            };
            // the deflected reference under the root-frame inputs at the first point, as the FMU
            // solves it at initialisation (and, as there, the undeformed blade where none is found)
            let model = match reference {
                Reference::Undeformed => FfrModel::new(&data, opts.model),
                Reference::Deflected => {
                    let (mut r, mut u) = (RotorInputs::default(), Inputs::new(ns, Default::default()));
                    inputs_at(time[0], &mut r, &mut u);
                    rotor::drive(&data.rotor, &r, loads, &mut u);
                    let packed: Vec<f64> = u.packed_loads().collect();
                    steady_reference(&data, opts.model, &u.motion, &packed).unwrap_or_else(|_| FfrModel::new(&data, opts.model))
                }
            };
            let mut sim = Simulator::from_model(model, &data.rotor, opts).map_err(|e| e.to_string())?;
            let mut record = |p: rotor::RotorPoint| {
                let row = &mut rows[p.index * width..(p.index + 1) * width];
                let (o, s) = (p.outputs, p.shaft);
                let fixed = [s.force, s.moment, o.root_force, o.root_moment, o.tip_disp, o.tip_rot];
                let stations = s.stations.iter().flat_map(|st| [st.position, st.velocity, st.chord, st.normal]);
                for (slot, v) in row.chunks_mut(3).zip(fixed.into_iter().chain(stations)) {
                    slot.copy_from_slice(v.as_slice());
                }
            };
            rotor::run(&mut sim, &data.rotor, &time, loads, &mut inputs_at, &mut record).map_err(|e| e.to_string())?;
            Ok(rows)
        })
        .map_err(SimulationError::new_err)?;
    let d = PyDict::new(py);
    d.set_item("time", time.clone().into_pyarray(py))?;
    let names = ["shaft_force", "shaft_moment", "root_force", "root_moment", "tip_disp", "tip_rot"];
    for (q, name) in names.iter().enumerate() {
        d.set_item(*name, Array2::from_shape_fn((n, 3), |(k, c)| rows[k * width + 3 * q + c]).into_pyarray(py))?;
    }
    let station = ["station_position", "station_velocity", "station_chord", "station_normal"];
    for (q, name) in station.iter().enumerate() {
        let a = Array3::from_shape_fn((n, ns, 3), |(k, j, c)| rows[k * width + 18 + 12 * j + 3 * q + c]);
        d.set_item(*name, a.into_pyarray(py))?;
    }
    Ok(d)
}
