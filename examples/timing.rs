use ffr_blade::model::*;
use ffr_blade::model::modal::modes_at;
fn main() {
    let mut blade = ffr_blade::io::default_blade();
    blade.discretisation = Discretisation::Uniform(12);
    let t = std::time::Instant::now();
    for _ in 0..10 { std::hint::black_box(FfrModel::new(&blade, ModelOptions::default())); }
    println!("build {:?}", t.elapsed()/10);
    let model = FfrModel::new(&blade, ModelOptions::default());
    let m = steady_rotation(&blade.rotor, 44.0);
    let t = std::time::Instant::now();
    for _ in 0..10 { std::hint::black_box(modes_at(&model, &m, 15).unwrap()); }
    println!("modes_at(15) {:?}", t.elapsed()/10);
    let k = model.stiffness(&m).to_dense(); let mm = model.mass.to_dense();
    let t = std::time::Instant::now();
    for _ in 0..10 { std::hint::black_box(ffr_blade::model::modal::symmetric_eigen(&k, &mm).unwrap()); }
    println!("sym eig {:?}", t.elapsed()/10);
    let a = faer::Mat::<f64>::from_fn(110, 110, |i, j| ((i * 7 + j * 13) % 17) as f64 - 8.0);
    let t = std::time::Instant::now();
    for _ in 0..10 { std::hint::black_box(a.eigen().unwrap()); }
    println!("eigen 110 {:?}", t.elapsed()/10);
    let a = faer::Mat::<f64>::from_fn(80, 80, |i, j| ((i * 7 + j * 13) % 17) as f64 - 8.0);
    let t = std::time::Instant::now();
    for _ in 0..10 { std::hint::black_box(a.eigen().unwrap()); }
    println!("eigen 80 {:?}", t.elapsed()/10);
}
