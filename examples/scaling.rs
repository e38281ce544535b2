//! Prints the cost of one Campbell point (10 modes) and of one internal time step against the
//! element count, with the fitted growth exponents (used by packaging/bench); then the cost of
//! a Campbell point on fine meshes (20 … 2000 elements) with its growth exponent, or the
//! reason a mesh is refused; and the setup of the FMU's modal form (20 modes) against the
//! element count.

use ffr_blade::analysis::modal::modes_at;
use ffr_blade::model::{steady_rotation, Discretisation, FfrModel, ModelOptions};
use ffr_blade::sim::{DynamicsOptions, Form, InitialState, Inputs, Simulator};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn fit(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum::<f64>() / lx.iter().map(|a| (a - mx).powi(2)).sum::<f64>()
}

fn main() {
    let mut blade = ffr_blade::io::default_blade();
    let speed = blade.rotor.nominal_speed;
    let counts = [10usize, 20, 40, 80, 160];
    let (mut tc, mut ts) = (Vec::new(), Vec::new());
    println!("elements  campbell point (ms)  time step (us)");
    for &n in &counts {
        blade.discretisation = Discretisation::Uniform(n);
        let model = FfrModel::new(&blade, ModelOptions::default());
        let motion = steady_rotation(&blade.rotor, speed);
        let reps = (200 / n).max(3);
        let c = median(
            (0..reps)
                .map(|_| {
                    let t = Instant::now();
                    std::hint::black_box(modes_at(&model, &motion, 10).unwrap());
                    t.elapsed().as_secs_f64() * 1e3
                })
                .collect(),
        );
        let opts =
            DynamicsOptions { rho_inf: 0.8, h_max: 1e-3, form: Form::Nodal, initial: InitialState::Steady, model: ModelOptions::default() };
        let mut sim = Simulator::new(&blade, opts).unwrap();
        let inputs = Inputs::new(sim.model.aero.station_count(), motion);
        sim.initialize(0.0, &inputs).unwrap();
        sim.step(&inputs, 0.01).unwrap();
        let s = median(
            (0..7)
                .map(|_| {
                    let t = Instant::now();
                    sim.step(&inputs, 0.2).unwrap(); // 200 internal steps
                    t.elapsed().as_secs_f64() * 1e6 / 200.0
                })
                .collect(),
        );
        println!("{n:8}  {c:19.3}  {s:14.3}");
        tc.push(c);
        ts.push(s);
    }
    let x: Vec<f64> = counts.iter().map(|&n| n as f64).collect();
    println!("fitted growth exponent: campbell point {:.2}, time step {:.2}", fit(&x, &tc), fit(&x, &ts));
    timed("campbell point at nominal speed, 10 modes", &[20, 80, 320, 1280, 2000], |n| {
        blade.discretisation = Discretisation::Uniform(n);
        let model = FfrModel::new(&blade, ModelOptions::default());
        let motion = steady_rotation(&blade.rotor, speed);
        Box::new(move || modes_at(&model, &motion, 10).map(|_| ()).map_err(|e| e.to_string()))
    });
    timed("FMU setup, modal form with 20 modes: model, basis, projections, output maps", &[20, 80, 160, 320, 1280, 2000], |n| {
        blade.discretisation = Discretisation::Uniform(n);
        let opts = DynamicsOptions {
            rho_inf: 0.8,
            h_max: 1e-3,
            form: Form::Modal { modes: 20, reference_speed: speed },
            initial: InitialState::Steady,
            model: ModelOptions::default(),
        };
        let b = blade.clone();
        Box::new(move || Simulator::new(&b, opts).map(|_| ()).map_err(|e| e.to_string()))
    });
    timed("FMU setup, nodal form: model, soft modes, sensitivities, output maps", &[20, 80, 320], |n| {
        blade.discretisation = Discretisation::Uniform(n);
        let opts = DynamicsOptions { initial: InitialState::Steady, ..Default::default() };
        let b = blade.clone();
        Box::new(move || Simulator::new(&b, opts).map(|_| ()).map_err(|e| e.to_string()))
    });
}

type Job = Box<dyn Fn() -> Result<(), String>>;

/// Times `prepare(n)`'s job on each mesh (median of a few runs, ms), prints it or the reason
/// it was refused, and the growth exponent over the answered meshes.
fn timed(what: &str, meshes: &[usize], mut prepare: impl FnMut(usize) -> Job) {
    println!();
    println!("elements  {what} (ms)");
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for &n in meshes {
        let job = prepare(n);
        let reps = if n >= 1280 { 1 } else { 3 };
        let mut refused = None;
        let c = median(
            (0..reps)
                .map(|_| {
                    let t = Instant::now();
                    if let Err(e) = std::hint::black_box(job()) {
                        refused = Some(e);
                    }
                    t.elapsed().as_secs_f64() * 1e3
                })
                .collect(),
        );
        match refused {
            None => {
                println!("{n:8}  {c:10.2}");
                xs.push(n as f64);
                ys.push(c);
            }
            Some(e) => println!("{n:8}  {c:10.2}  refused: {e}"),
        }
    }
    if xs.len() >= 2 {
        println!("fitted growth exponent (answered meshes): {:.2}", fit(&xs, &ys));
    }
}
