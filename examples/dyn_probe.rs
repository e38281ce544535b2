use ffr_blade::model::*;
use ffr_blade::model::dynamics::*;
fn main() {
    let blade = ffr_blade::io::default_blade();
    for form in [Form::Nodal, Form::Modal { modes: 20, reference_speed: 44.4 }] {
    let opts = DynamicsOptions { form, initial: InitialState::Steady, ..Default::default() };
    let mut sim = Simulator::new(&blade, opts).unwrap();
    let ns = sim.aero.station_count();
    let motion = steady_rotation(&blade.rotor, 44.4);
    let mut inp = Inputs::new(ns, motion);
    sim.initialize(0.0, &inp).unwrap();
    let mut out = Outputs::new(ns);
    sim.outputs(&mut out);
    println!("{:?} t=0 root F {:?} M {:?} tip {:?}", form, out.root_force.as_slice(), out.root_moment.as_slice(), out.tip_disp.as_slice());
    let t = std::time::Instant::now();
    let mut steps = 0;
    for k in 0..1000 {
        let tt = k as f64 * 0.001;
        let g = if tt > 0.1 && tt < 0.3 { 0.5 * (1.0 - (2.0*std::f64::consts::PI*(tt-0.1)/0.2).cos()) } else { 0.0 };
        for f in inp.aero_force.iter_mut() { f.z = 800.0 * g; }
        sim.step(&inp, 0.001).unwrap();
        steps += 1;
        if k % 100 == 99 { sim.outputs(&mut out); println!("t={:.3} F {:.1?} M {:.1?} tip {:.4?} rot {:.4?}", sim.time, out.root_force.as_slice(), out.root_moment.as_slice(), out.tip_disp.as_slice(), out.tip_rot.as_slice()); }
    }
    println!("per step {:?}", t.elapsed() / steps);
    }
    let e = 0.4; let l = 4.5;
    println!("expected radial ~ {}", 44.4f64.powi(2) * 6.5 * (e * l + l * l / 2.0));
}
