//! The `ffr_blade._ffr_blade` extension module: the library's blades, modes, Campbell
//! diagrams, in-process time integration and FMU packaging for Python (numpy arrays in and
//! out, the GIL released while the library computes). The Python face with its docstrings
//! and type hints is python/ffr_blade/__init__.py; this file only converts.

use ffr_blade::analysis::campbell::{campbell_about, label_modes};
use ffr_blade::analysis::modal::modes_at;
use ffr_blade::fmi::config::FmuBlade;
use ffr_blade::fmi::instance::Instance;
use ffr_blade::fmi::params::Value;
use ffr_blade::fmi::variables::{resolve, Access, Slot};
use ffr_blade::fmi::xml::scalars;
use ffr_blade::io::BladeFileError;
use ffr_blade::model::reference::{model_about_from, Reference};
use ffr_blade::model::GeometricFields;
use ffr_blade::model::{steady_rotation, Blade as BladeData, Discretisation, GeometricStiffness, ModelOptions, Projection};
use numpy::ndarray::{Array2, Array3};
use numpy::{Complex64, IntoPyArray, PyReadonlyArray1};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

mod rotor;

create_exception!(
    _ffr_blade,
    BladeError,
    PyValueError,
    "A blade file that is not a valid blade: `file`, `line`, `field` of the first problem, `problems` all of them."
);
create_exception!(
    _ffr_blade,
    SimulationError,
    PyRuntimeError,
    "A time integration that failed: a step diverged, an FMI call refused its arguments."
);

/// The exception of a blade-file error, with the file, line and field of its first problem
/// as attributes (the field: the first `name` the message quotes).
fn blade_error(py: Python<'_>, e: &BladeFileError) -> PyErr {
    let err = BladeError::new_err(e.to_string());
    let value = err.value(py);
    let first = e.problems.first();
    let field = first.and_then(|p| p.message.split('`').nth(1)).map(str::to_string);
    let problems: Vec<(String, Option<usize>, String)> =
        e.problems.iter().map(|p| (p.file.clone().unwrap_or_else(|| e.file.clone()), p.line, p.message.clone())).collect();
    let _ = value.setattr("file", first.and_then(|p| p.file.clone()).unwrap_or_else(|| e.file.clone()));
    let _ = value.setattr("line", first.and_then(|p| p.line));
    let _ = value.setattr("field", field);
    let _ = value.setattr("problems", problems);
    err
}

fn projection(s: &str) -> PyResult<Projection> {
    s.parse().map_err(|e: String| PyValueError::new_err(format!("inertial_loads: {e}")))
}

fn reference_of(s: &str) -> PyResult<Reference> {
    s.parse().map_err(|e: String| PyValueError::new_err(format!("reference: {e}")))
}

fn geometric(s: &str) -> PyResult<GeometricStiffness> {
    s.parse().map_err(|e: String| PyValueError::new_err(format!("geometric_stiffness: {e}")))
}

/// A blade: its data and the file it came from (None: the embedded default blade).
#[pyclass(module = "ffr_blade._ffr_blade", frozen)]
#[derive(Clone)]
pub struct Blade {
    data: BladeData,
    path: Option<PathBuf>,
    warnings: Vec<String>,
}

impl Blade {
    fn with_elements(&self, elements: Option<usize>) -> PyResult<BladeData> {
        let mut b = self.data.clone();
        if let Some(n) = elements {
            b.discretisation = Discretisation::Uniform(n);
            let v = b.validate();
            if !v.is_empty() {
                return Err(PyValueError::new_err(v.iter().map(|x| format!("elements: {x}")).collect::<Vec<_>>().join("\n")));
            }
        }
        Ok(b)
    }
}

#[pymethods]
impl Blade {
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Blade> {
        let (data, warnings) = ffr_blade::io::blade_or_default_with_warnings(Some(&path)).map_err(|e| blade_error(py, &e))?;
        Ok(Blade { data, path: Some(path), warnings })
    }

    #[staticmethod]
    fn default() -> Blade {
        Blade { data: ffr_blade::io::default_blade(), path: None, warnings: vec![] }
    }

    #[getter]
    fn name(&self) -> String {
        self.data.name.clone()
    }
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.path.clone()
    }
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }
    #[getter]
    fn nominal_speed(&self) -> f64 {
        self.data.rotor.nominal_speed
    }
    #[getter]
    fn hub_radius(&self) -> f64 {
        self.data.rotor.hub_radius
    }
    #[getter]
    fn precone(&self) -> f64 {
        self.data.rotor.precone
    }
    #[getter]
    fn pitch(&self) -> f64 {
        self.data.rotor.pitch
    }
    #[getter]
    fn aero_stations(&self) -> usize {
        self.data.aero.stations.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Blade({:?}, {})",
            self.data.name,
            self.path.as_ref().map(|p| format!("{:?}", p.display().to_string())).unwrap_or_else(|| "embedded".into())
        )
    }

    /// Modes at one speed: see ffr_blade.Blade.modes.
    #[pyo3(signature = (speed, n, inertial_loads, geometric_stiffness, elements, reference))]
    #[allow(clippy::too_many_arguments)]
    fn _modes<'py>(
        &self,
        py: Python<'py>,
        speed: f64,
        n: usize,
        inertial_loads: &str,
        geometric_stiffness: &str,
        elements: Option<usize>,
        reference: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let reference = reference_of(reference)?;
        if !(speed.is_finite() && speed >= 0.0) {
            return Err(PyValueError::new_err(format!("rotor speed {speed} rad/s: must be a non-negative number")));
        }
        if n == 0 {
            return Err(PyValueError::new_err("n: at least 1 mode"));
        }
        let options = ModelOptions { projection: projection(inertial_loads)?, geometric_stiffness: geometric(geometric_stiffness)? };
        let blade = self.with_elements(elements)?;
        let (model, modes) = py
            .detach(|| {
                let motion = steady_rotation(&blade.rotor, speed);
                // a model of this speed's analysis: no station loads, so no K_load
                let model =
                    model_about_from(&blade, options, reference, &motion, &[], None, GeometricFields::Basis).map_err(|e| e.to_string())?;
                let modes = modes_at(&model, &motion, n).map_err(|e| e.to_string());
                modes.map(|m| (model, m))
            })
            .map_err(PyRuntimeError::new_err)?;
        let labels = label_modes(&modes);
        let nodes = model.mesh.nodes.len();
        let mut shapes = Array3::<Complex64>::zeros((modes.len(), nodes, 6));
        for (k, m) in modes.iter().enumerate() {
            for node in 0..nodes {
                for d in 0..6 {
                    if let Some(i) = model.dof[6 * node + d] {
                        shapes[(k, node, d)] = Complex64::new(m.shape[i].re, m.shape[i].im);
                    }
                }
            }
        }
        let fractions = Array2::from_shape_fn((modes.len(), 4), |(k, j)| {
            let f = &modes[k].fractions;
            [f.flap, f.lag, f.torsion, f.axial][j]
        });
        let d = PyDict::new(py);
        d.set_item("speed", speed)?;
        d.set_item("frequency_hz", modes.iter().map(|m| m.frequency_hz).collect::<Vec<_>>().into_pyarray(py))?;
        d.set_item("natural_hz", modes.iter().map(|m| m.natural_hz).collect::<Vec<_>>().into_pyarray(py))?;
        d.set_item("damping_ratio", modes.iter().map(|m| m.damping_ratio).collect::<Vec<_>>().into_pyarray(py))?;
        d.set_item("labels", labels)?;
        d.set_item("fractions", fractions.into_pyarray(py))?;
        d.set_item("shapes", shapes.into_pyarray(py))?;
        d.set_item("node_position", Array2::from_shape_fn((nodes, 3), |(i, k)| model.mesh.nodes[i][k]).into_pyarray(py))?;
        Ok(d)
    }

    /// The FMU of this blade: see ffr_blade.Blade.package_fmu.
    #[pyo3(signature = (out, stations, binary))]
    fn _package_fmu(&self, py: Python<'_>, out: PathBuf, stations: Option<usize>, binary: PathBuf) -> PyResult<String> {
        let spec = ffr_blade::fmi::package::PackageSpec { blade: self.path.as_deref(), stations, binary: &binary, out: &out };
        py.detach(|| ffr_blade::fmi::package::package(&spec)).map(|(guid, _)| guid).map_err(PyRuntimeError::new_err)
    }
}

/// Campbell diagram: see ffr_blade.campbell.
#[pyfunction]
#[pyo3(signature = (blade, speeds, n, inertial_loads, geometric_stiffness, elements, reference))]
#[allow(clippy::too_many_arguments)]
fn _campbell<'py>(
    py: Python<'py>,
    blade: &Blade,
    speeds: PyReadonlyArray1<'py, f64>,
    n: usize,
    inertial_loads: &str,
    geometric_stiffness: &str,
    elements: Option<usize>,
    reference: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let reference = reference_of(reference)?;
    let speeds: Vec<f64> = speeds.as_slice()?.to_vec();
    if speeds.is_empty() || speeds.iter().any(|w| !(w.is_finite() && *w >= 0.0)) || speeds.windows(2).any(|w| w[1] <= w[0]) {
        return Err(PyValueError::new_err("rpm: one or more non-negative speeds in increasing order"));
    }
    if n == 0 {
        return Err(PyValueError::new_err("modes: at least 1"));
    }
    let options = ModelOptions { projection: projection(inertial_loads)?, geometric_stiffness: geometric(geometric_stiffness)? };
    let data = blade.with_elements(elements)?;
    let c = py.detach(|| campbell_about(&data, options, reference, &[], &speeds, n)).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    let (l, s) = (c.lines.len(), c.speeds.len());
    let at = |f: &dyn Fn(&ffr_blade::analysis::campbell::LinePoint) -> f64| {
        Array2::from_shape_fn((l, s), |(i, j)| c.lines[i].points.get(j).map(f).unwrap_or(f64::NAN))
    };
    let d = PyDict::new(py);
    d.set_item("speed", c.speeds.clone().into_pyarray(py))?;
    d.set_item("frequency_hz", at(&|p| p.frequency_hz).into_pyarray(py))?;
    d.set_item("damping_ratio", at(&|p| p.damping_ratio).into_pyarray(py))?;
    d.set_item("mac", at(&|p| p.mac).into_pyarray(py))?;
    let fr = Array3::from_shape_fn((l, s, 4), |(i, j, k)| {
        c.lines[i].points.get(j).map(|p| [p.fractions.flap, p.fractions.lag, p.fractions.torsion, p.fractions.axial][k]).unwrap_or(f64::NAN)
    });
    d.set_item("fractions", fr.into_pyarray(py))?;
    d.set_item("lines", c.lines.iter().map(|x| x.label.clone()).collect::<Vec<_>>())?;
    d.set_item("labels", c.lines.iter().map(|x| x.points.iter().map(|p| p.label.clone()).collect::<Vec<_>>()).collect::<Vec<_>>())?;
    Ok(d)
}

/// The FMU's own state machine in-process: see ffr_blade.simulate.
#[pyfunction]
#[pyo3(signature = (blade, stations, time, inputs, parameters, outputs))]
fn _simulate<'py>(
    py: Python<'py>,
    blade: &Blade,
    stations: Option<usize>,
    time: PyReadonlyArray1<'py, f64>,
    inputs: Vec<(String, PyReadonlyArray1<'py, f64>)>,
    parameters: Vec<(String, Bound<'py, PyAny>)>,
    outputs: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut data = blade.data.clone();
    if let Some(n) = stations {
        if n == 0 || n > ffr_blade::model::blade::MAX_AERO_STATIONS {
            return Err(PyValueError::new_err(format!("stations = {n}: between 1 and {}", ffr_blade::model::blade::MAX_AERO_STATIONS)));
        }
        ffr_blade::fmi::config::apply_stations(&mut data, Some(n));
    }
    let ns = data.aero.stations.len();
    let time: Vec<f64> = time.as_slice()?.to_vec();
    if time.len() < 2 || time.iter().any(|t| !t.is_finite()) || time.windows(2).any(|w| w[1] <= w[0]) {
        return Err(PyValueError::new_err("time: two or more finite communication points in increasing order"));
    }
    // names → value references through the FMU's own variable table
    let table = scalars(ns, &data.aero.stations.iter().map(|s| s.s).collect::<Vec<_>>());
    let vr_of = |name: &str| {
        table.iter().find(|s| s.name == name).map(|s| s.vr).ok_or_else(|| PyValueError::new_err(format!("no FMU variable `{name}`")))
    };
    let mut series = Vec::new();
    for (name, values) in &inputs {
        let vr = vr_of(name)?;
        let v = values.as_slice()?.to_vec();
        if v.len() != time.len() {
            return Err(PyValueError::new_err(format!("input `{name}`: {} values for {} communication points", v.len(), time.len())));
        }
        series.push((vr, v));
    }
    let mut params = Vec::new();
    for (name, value) in &parameters {
        let vr = vr_of(name)?;
        let r = resolve(vr, ns).ok_or_else(|| PyValueError::new_err(format!("no FMU variable `{name}`")))?;
        let v = match r.def.ty.access() {
            Access::Real => Value::Real(value.extract()?),
            Access::Integer => Value::Integer(value.extract()?),
            Access::Boolean => Value::Boolean(value.extract()?),
        };
        params.push((vr, v));
    }
    let out_names: Vec<String> = match outputs {
        Some(o) => o,
        None => table.iter().filter(|s| s.def.causality == "output").map(|s| s.name.clone()).collect(),
    };
    let out_vrs = out_names.iter().map(|n| vr_of(n)).collect::<PyResult<Vec<u32>>>()?;
    for (n, vr) in out_names.iter().zip(&out_vrs) {
        if !matches!(resolve(*vr, ns).map(|r| r.slot), Some(Slot::Output(_) | Slot::RotorOutput(_) | Slot::InterfaceOutput(_))) {
            return Err(PyValueError::new_err(format!("`{n}` is not an output")));
        }
    }
    let fmu = FmuBlade { blade: data, guid: String::new(), warnings: vec![] };
    let (time_in, out_in) = (&time, &out_vrs);
    let result = py.detach(move || -> Result<Vec<f64>, String> {
        let (time, out_vrs) = (time_in, out_in);
        let log: ffr_blade::fmi::instance::LogFn = Box::new(|_, _, _| {});
        let mut inst = Instance::with_blade("python", fmu, log, false);
        let fail = |what: &str, e: ffr_blade::fmi::status::Failure| format!("{what}: {}", e.message);
        // an fmi2Warning (the linearisation check) is no failure of the run
        let warned = |r: Result<(), ffr_blade::fmi::status::Failure>| match r {
            Err(e) if e.status == ffr_blade::fmi::status::Status::Warning => Ok(()),
            r => r,
        };
        for (vr, v) in &params {
            match v {
                Value::Real(x) => inst.set_real(&[*vr], &[*x]),
                Value::Integer(x) => inst.set_integer(&[*vr], &[*x]),
                Value::Boolean(x) => inst.set_boolean(&[*vr], &[*x]),
            }
            .map_err(|e| fail("parameter", e))?;
        }
        inst.setup_experiment(time[0]).map_err(|e| fail("setup", e))?;
        inst.enter_initialization().map_err(|e| fail("initialisation", e))?;
        let (vrs, mut u): (Vec<u32>, Vec<f64>) = (series.iter().map(|s| s.0).collect(), vec![0.0; series.len()]);
        let mut rows = vec![0.0; out_vrs.len() * time.len()];
        // the inputs of point k are set there and held over the step that starts there (as
        // fmpy's simulate_fmu does); the outputs of point k are those after the step to it
        for k in 0..time.len() {
            if k > 0 {
                warned(inst.do_step(time[k - 1], time[k] - time[k - 1]))
                    .map_err(|e| fail(&format!("step from t = {} s", time[k - 1]), e))?;
            }
            for (j, s) in series.iter().enumerate() {
                u[j] = s.1[k];
            }
            inst.set_real(&vrs, &u).map_err(|e| fail(&format!("inputs at t = {} s", time[k]), e))?;
            if k == 0 {
                warned(inst.exit_initialization()).map_err(|e| fail("initialisation", e))?;
            }
            inst.get_real(out_vrs, &mut rows[k * out_vrs.len()..(k + 1) * out_vrs.len()]).map_err(|e| fail("outputs", e))?;
        }
        Ok(rows)
    });
    let rows = result.map_err(SimulationError::new_err)?;
    let d = PyDict::new(py);
    d.set_item("time", time.clone().into_pyarray(py))?;
    let m = out_vrs.len();
    for (j, n) in out_names.iter().enumerate() {
        d.set_item(n, (0..time.len()).map(|k| rows[k * m + j]).collect::<Vec<_>>().into_pyarray(py))?;
    }
    Ok(d)
}

/// The `ffr-blade` command line with these arguments (argv[0] first); its exit code.
#[pyfunction]
fn _run_cli(py: Python<'_>, argv: Vec<String>) -> u8 {
    py.detach(|| ffr_blade::cli::run_with(argv))
}

#[pymodule]
fn _ffr_blade(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Blade>()?;
    m.add_function(wrap_pyfunction!(_campbell, m)?)?;
    m.add_function(wrap_pyfunction!(_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(rotor::_simulate_rotor, m)?)?;
    m.add_function(wrap_pyfunction!(rotor::_lift_loads, m)?)?;
    m.add_function(wrap_pyfunction!(_run_cli, m)?)?;
    m.add("BladeError", m.py().get_type::<BladeError>())?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    Ok(())
}
