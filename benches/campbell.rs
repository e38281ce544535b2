//! Campbell sweep cost: 13 speeds, 10 modes, 12-element default blade (issue goal: well
//! under 0.1 s in release), and one Campbell point against element count.

use criterion::{criterion_group, criterion_main, Criterion};
use ffr_blade::analysis::campbell::campbell;
use ffr_blade::analysis::modal::modes_at;
use ffr_blade::model::{steady_rotation, Discretisation, FfrModel, ModelOptions};
use std::hint::black_box;

fn sweep(c: &mut Criterion) {
    let mut blade = ffr_blade::io::default_blade();
    blade.discretisation = Discretisation::Uniform(12);
    let speeds: Vec<f64> = (0..13).map(|i| 1.2 * blade.rotor.nominal_speed * i as f64 / 12.0).collect();
    c.bench_function("campbell 13 speeds x 10 modes, 12 elements (model build included)", |b| {
        b.iter(|| {
            let model = FfrModel::new(&blade, ModelOptions::default());
            black_box(campbell(&model, &blade.rotor, &speeds, 10).unwrap())
        })
    });
    let mut g = c.benchmark_group("campbell point vs elements");
    for n in [10, 20, 40, 80] {
        blade.discretisation = Discretisation::Uniform(n);
        let model = FfrModel::new(&blade, ModelOptions::default());
        let motion = steady_rotation(&blade.rotor, blade.rotor.nominal_speed);
        g.bench_function(format!("{n} elements"), |b| b.iter(|| black_box(modes_at(&model, &motion, 10).unwrap())));
    }
    g.finish();
}

criterion_group!(benches, sweep);
criterion_main!(benches);
