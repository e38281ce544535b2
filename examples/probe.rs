use ffr_blade::model::*;
use ffr_blade::model::modal::modes_at;
fn main() {
    let path = std::env::args().nth(1);
    let blade = ffr_blade::io::blade_or_default(path.as_deref().map(std::path::Path::new)).unwrap();
    let speed: f64 = std::env::args().nth(2).map(|s| s.parse().unwrap()).unwrap_or(blade.rotor.nominal_speed);
    let proj: Projection = std::env::args().nth(3).map(|s| s.parse().unwrap()).unwrap_or_default();
    let model = FfrModel::new(&blade, ModelOptions { projection: proj, geometric_stiffness: true });
    let t = std::time::Instant::now();
    let modes = modes_at(&model, &steady_rotation(&blade.rotor, speed), 12).unwrap();
    println!("n = {}, {:?}", model.n, t.elapsed());
    for m in &modes {
        println!("{:10.4} Hz  {:10.4} rad/s  {:8.4}/rev z={:.4} {:?} f={:.2} l={:.2} t={:.2} a={:.2}", m.frequency_hz, m.frequency_hz*2.0*std::f64::consts::PI, m.frequency_hz*2.0*std::f64::consts::PI/speed, m.damping_ratio, m.kind, m.fractions.flap, m.fractions.lag, m.fractions.torsion, m.fractions.axial);
    }
}
