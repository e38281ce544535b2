//! Geometry: mesh convergence, invariance of the description, vanishing sweep.

mod common;
use common::*;
use ffr_blade::analysis::modal::modes_at;
use ffr_blade::model::*;
use nalgebra::{Matrix3, Rotation3, Vector3};

fn freqs(blade: &Blade, speed: f64, count: usize) -> Vec<f64> {
    let model = FfrModel::new(blade, ModelOptions::default());
    modes_at(&model, &steady_rotation(&blade.rotor, speed), count).unwrap().iter().map(|m| m.frequency_hz).collect()
}

#[test]
fn frequencies_converge_as_elements_are_added() {
    let mut blade = ffr_blade::io::default_blade();
    let speed = blade.rotor.nominal_speed;
    let runs: Vec<Vec<f64>> = [5, 10, 20, 40, 80]
        .iter()
        .map(|&n| {
            blade.discretisation = Discretisation::Uniform(n);
            freqs(&blade, speed, 6)
        })
        .collect();
    for k in 0..6 {
        let d: Vec<f64> = runs.windows(2).map(|w| (w[1][k] - w[0][k]).abs() / w[1][k]).collect();
        // changes shrink with refinement (second order: roughly 4× per halving)
        assert!(d[3] < d[1], "mode {}: change 40→80 {} not below 10→20 {}", k + 1, d[3], d[1]);
        assert!(d[3] < 2e-3, "mode {}: not converged at 80 elements ({})", k + 1, d[3]);
    }
}

/// The default blade (swept, twisted, offsets, tip mass) without pitch, so that the
/// description can be rotated as a whole.
fn rich_blade() -> Blade {
    let mut b = ffr_blade::io::default_blade();
    b.rotor.pitch = 0.0;
    for (i, st) in b.stations.iter_mut().enumerate() {
        st.point.z = 0.01 * (i as f64) * st.point.x; // some droop too
        st.section.m_xieta = 0.2 * (st.section.m_xixi * st.section.m_etaeta).sqrt();
        st.section.tc = [-0.01, 0.001];
        st.section.sc = [0.005, 0.0];
    }
    b.point_masses[0].inertia = Matrix3::new(2e-4, 1e-5, 0.0, 1e-5, 1e-4, 0.0, 0.0, 0.0, 1.5e-4);
    b
}

#[test]
fn rotated_or_shifted_description_gives_the_same_frequencies() {
    let base = rich_blade();
    let f0 = freqs(&base, 0.0, 10);
    let rot = Rotation3::from_euler_angles(0.3, -0.5, 0.7);
    let shift = Vector3::new(1.0, -2.0, 0.5);
    let mut moved = base.clone();
    for st in &mut moved.stations {
        st.point = rot * st.point + shift;
    }
    moved.chord_reference = rot * base.chord_reference;
    let f1 = freqs(&moved, 0.0, 10);
    for (a, b) in f0.iter().zip(&f1) {
        assert!(rel(*b, *a) < 1e-9, "rotated description: {b} vs {a}");
    }
    // shifted only: also under rotation (the root is the first point)
    let mut shifted = base.clone();
    for st in &mut shifted.stations {
        st.point += shift;
    }
    let (fa, fb) = (freqs(&base, 40.0, 10), freqs(&shifted, 40.0, 10));
    for (a, b) in fa.iter().zip(&fb) {
        assert!(rel(*b, *a) < 1e-9, "shifted description: {b} vs {a}");
    }
    // the test can fail: rotating the axis but not the chord reference is another blade
    let mut half = moved.clone();
    half.chord_reference = base.chord_reference;
    let f2 = freqs(&half, 0.0, 10);
    assert!(f0.iter().zip(&f2).any(|(a, b)| rel(*b, *a) > 1e-3), "{f0:?} vs {f2:?}");
}

#[test]
fn a_vanishing_sweep_gives_the_straight_blade() {
    let swept = ffr_blade::io::default_blade();
    let speed = swept.rotor.nominal_speed;
    let scaled = |eps: f64| {
        let mut b = swept.clone();
        for st in &mut b.stations {
            st.point.y *= eps;
        }
        b
    };
    let straight = freqs(&scaled(0.0), speed, 8);
    let tiny = freqs(&scaled(1e-7), speed, 8);
    let full = freqs(&swept, speed, 8);
    for (a, b) in straight.iter().zip(&tiny) {
        assert!(rel(*b, *a) < 1e-6, "sweep 1e-7: {b} vs straight {a}");
    }
    assert!(straight.iter().zip(&full).any(|(a, b)| rel(*b, *a) > 2e-3), "the real sweep should matter");
}
