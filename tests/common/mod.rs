//! Shared builders for the test blades. Each blade is defined here from the closed-form
//! problem it checks (../shared/reference/README.md), not from model output.
#![allow(dead_code)]

#[cfg(target_arch = "x86_64")]
pub mod fmu;

use ffr_blade::model::{Blade, Damping, Discretisation, RootCondition, Rotor, Section, Station};
use nalgebra::Vector3;

pub struct Uniform {
    pub length: f64,
    pub mass: f64,
    pub ei_flap: f64,
    pub ei_lag: f64,
    pub gj: f64,
    pub ea: f64,
    pub m_xixi: f64,
    pub m_etaeta: f64,
    pub elements: usize,
}

impl Default for Uniform {
    fn default() -> Self {
        // Wright et al. / BModes case 01: L = 31.623 m, m = 100 kg/m, EI = 1e8 N·m²
        Uniform { length: 31.623, mass: 100.0, ei_flap: 1e8, ei_lag: 1e9, gj: 1e5, ea: 1e10, m_xixi: 1e-3, m_etaeta: 1e-3, elements: 20 }
    }
}

pub fn section(u: &Uniform) -> Section {
    Section {
        mass: u.mass,
        cg: [0.0, 0.0],
        m_xixi: u.m_xixi,
        m_etaeta: u.m_etaeta,
        m_xieta: 0.0,
        ea: u.ea,
        ei_flap: u.ei_flap,
        ei_lag: u.ei_lag,
        ei_flap_lag: 0.0,
        gj: u.gj,
        sc: [0.0, 0.0],
        tc: [0.0, 0.0],
        tension_torsion: 0.0,
        twist: 0.0,
    }
}

pub fn uniform_blade(u: &Uniform) -> Blade {
    let sec = section(u);
    Blade {
        name: "uniform".into(),
        stations: vec![
            Station { point: Vector3::zeros(), section: sec.clone() },
            Station { point: Vector3::new(u.length, 0.0, 0.0), section: sec },
        ],
        point_masses: vec![],
        rotor: Rotor { hub_radius: 0.0, nominal_speed: 0.0, precone: 0.0, pitch: 0.0 },
        root: RootCondition::Cantilevered,
        discretisation: Discretisation::Uniform(u.elements),
        damping: Damping::None,
        chord_reference: Vector3::y(),
        aero: ffr_blade::model::AeroLayout::strips(10, u.length, [0.0, 0.0]),
    }
}

pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

pub fn fixture(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(path)
}
