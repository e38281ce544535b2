//! Springs and viscous dampers on the root hinges (`[rotor] flap_hinge`, `lag_hinge`)
//! against the closed forms of a rigid hinged blade, and the blade-file rules for them.
//!
//! The blade is uniform (m, L) and so stiff that its elastic modes lie ~500 times above the
//! rigid ones (EI_lag ≠ EI_flap keeps the elastic flap and lag modes apart), hinged at hub radius e, no precone, no pitch. About the hinge, with r from
//! the hinge, S = mL²/2 and I_r = mL³/3; the section mass moments add J_ξ L = m_ξξ L to the
//! lag inertia (rotation about z) and J_η L = m_ηη L to the flap inertia (about y). The
//! centrifugal potential −½Ω²|R|² of the rotated blade gives, to second order in the hinge
//! angle,
//!
//!   lag:  I_ζ ζ̈ + C_ζ ζ̇ + (K_ζ + e S Ω²) ζ = 0,                  I_ζ = I_r + J_ξ L,
//!   flap: I_β β̈ + C_β β̇ + (K_β + (e S + I_r − J_η L) Ω²) β = 0,  I_β = I_r + J_η L,
//!
//! (ω_β² = K_β/I + Ω²(1 + eS/I) for J → 0), so each rigid mode has ω_n² = K_eff/I, damping
//! ratio C/(2 I ω_n) and damped frequency ω_n √(1 − ζ²).

mod common;
use common::*;
use ffr_blade::analysis::campbell::campbell;
use ffr_blade::analysis::modal::{modes_at, Mode, ModeKind};
use ffr_blade::io::{load_blade, toml_blade};
use ffr_blade::model::invariants::DampingTerm;
use ffr_blade::model::*;
use ffr_blade::sim::{DynamicsOptions, Form, InitialState, Inputs, Simulator};
use nalgebra::Vector3;
use std::f64::consts::PI;

const U: Uniform =
    Uniform { length: 5.0, mass: 10.0, ei_flap: 1e9, ei_lag: 4e9, gj: 1e8, ea: 1e11, m_xixi: 2e-3, m_etaeta: 1e-3, elements: 20 };
const E: f64 = 0.5;
const FLAP: Hinge = Hinge { stiffness: 2.0e4, damping: 500.0 };
const LAG: Hinge = Hinge { stiffness: 5.0e3, damping: 300.0 };

fn blade(flap: Hinge, lag: Hinge) -> Blade {
    let mut b = uniform_blade(&U);
    b.rotor.hub_radius = E;
    b.root = RootCondition::Hinged { flap, lag };
    b
}

/// Natural frequency (rad/s) and damping ratio of the rigid flap and lag modes.
struct Rigid {
    flap: (f64, f64),
    lag: (f64, f64),
}

fn closed_form(flap: Hinge, lag: Hinge, speed: f64) -> Rigid {
    let (m, l) = (U.mass, U.length);
    let s = m * l * l / 2.0;
    let ir = m * l * l * l / 3.0;
    let (i_beta, i_zeta) = (ir + U.m_etaeta * l, ir + U.m_xixi * l);
    let w2 = speed * speed;
    let w_beta = ((flap.stiffness + (E * s + ir - U.m_etaeta * l) * w2) / i_beta).sqrt();
    let w_zeta = ((lag.stiffness + E * s * w2) / i_zeta).sqrt();
    Rigid { flap: (w_beta, flap.damping / (2.0 * i_beta * w_beta)), lag: (w_zeta, lag.damping / (2.0 * i_zeta * w_zeta)) }
}

fn lowest(modes: &[Mode], kind: ModeKind) -> &Mode {
    modes.iter().find(|m| m.kind == kind).unwrap_or_else(|| panic!("no {kind:?} mode"))
}

/// (natural frequency rad/s, damping ratio) of the lowest flap and lag modes of the
/// damped eigen-analysis, each checked: the damped frequency is ω_n √(1 − ζ²).
fn eigen(model: &FfrModel, speed: f64) -> Rigid {
    let modes = modes_at(model, &steady_rotation(&blade(FLAP, LAG).rotor, speed), 6).unwrap();
    let pick = |kind| {
        let m = lowest(&modes, kind);
        let (wn, z) = (m.natural_hz * 2.0 * PI, m.damping_ratio);
        assert!(rel(m.frequency_hz * 2.0 * PI, wn * (1.0 - z * z).sqrt()) < 1e-9, "{kind:?}: damped vs natural frequency");
        (wn, z)
    };
    Rigid { flap: pick(ModeKind::Flap), lag: pick(ModeKind::Lag) }
}

fn check(what: &str, got: (f64, f64), want: (f64, f64), ratio_tol: f64) {
    eprintln!(
        "{what}: ω {:.5} rad/s (closed form {:.5}, {:.1e}), ζ {:.5} (closed form {:.5}, {:.1e})",
        got.0,
        want.0,
        rel(got.0, want.0),
        got.1,
        want.1,
        if want.1 == 0.0 { got.1.abs() } else { rel(got.1, want.1) }
    );
    assert!(rel(got.0, want.0) < 1e-2, "{what}: ω {} vs {}", got.0, want.0);
    if want.1 == 0.0 {
        assert!(got.1.abs() < 1e-6, "{what}: ζ {} vs 0", got.1);
    } else {
        assert!(rel(got.1, want.1) < ratio_tol, "{what}: ζ {} vs {}", got.1, want.1);
    }
}

#[test]
fn springs_alone_give_the_rigid_frequencies_undamped() {
    let (flap, lag) = (Hinge { damping: 0.0, ..FLAP }, Hinge { damping: 0.0, ..LAG });
    let model = FfrModel::new(&blade(flap, lag), ModelOptions::default());
    assert!(model.inv.damping.is_none(), "springs alone add no damping");
    for speed in [0.0, 10.0, 25.0] {
        let got = eigen(&model, speed);
        let want = closed_form(flap, lag, speed);
        check(&format!("springs, Ω = {speed}, flap"), got.flap, want.flap, 0.0);
        check(&format!("springs, Ω = {speed}, lag"), got.lag, want.lag, 0.0);
    }
}

#[test]
fn dampers_give_the_rigid_damping_ratios_in_the_eigen_analysis() {
    // no damping model: the dampers alone are the damping matrix
    let model = FfrModel::new(&blade(FLAP, LAG), ModelOptions::default());
    assert!(matches!(model.inv.damping, DampingTerm::Matrix(_)));
    for speed in [0.0, 10.0, 25.0] {
        let got = eigen(&model, speed);
        let want = closed_form(FLAP, LAG, speed);
        check(&format!("dampers, Ω = {speed}, flap"), got.flap, want.flap, 1e-2);
        check(&format!("dampers, Ω = {speed}, lag"), got.lag, want.lag, 1e-2);
    }
}

#[test]
fn beta_k_s_leaves_the_hinge_springs_undamped() {
    // D = β K_s of the beam: a rigid hinge rotation strains nothing, so its damping stays
    // C/(2Iω) (β·K_β would add 4 % here on flap, 2 % on lag)
    let mut b = blade(FLAP, LAG);
    b.damping = Damping::StiffnessProportional { beta: 1e-3 };
    let model = FfrModel::new(&b, ModelOptions::default());
    let got = eigen(&model, 10.0);
    let want = closed_form(FLAP, LAG, 10.0);
    check("β K_s + dampers, Ω = 10, flap", got.flap, want.flap, 5e-3);
    check("β K_s + dampers, Ω = 10, lag", got.lag, want.lag, 5e-3);
}

#[test]
fn modal_damping_takes_the_dampers_as_extra_columns() {
    // modal damping of the beam's (K_s, M): the rigid hinge modes have ω = 0 there and get
    // none of it; the dampers are added to its low-rank form
    let mut b = blade(FLAP, LAG);
    b.damping = Damping::Modal { ratio: 0.02 };
    let model = FfrModel::new(&b, ModelOptions::default());
    assert!(matches!(model.inv.damping, DampingTerm::LowRank(_)), "{:?}", model.inv.damping.is_none());
    let got = eigen(&model, 10.0);
    let want = closed_form(FLAP, LAG, 10.0);
    check("modal ζ + dampers, Ω = 10, flap", got.flap, want.flap, 1e-2);
    check("modal ζ + dampers, Ω = 10, lag", got.lag, want.lag, 1e-2);
    // with springs but no dampers the elastic modes keep their 2 % (the dampers add to it:
    // the hinged elastic modes turn the root)
    b.root = RootCondition::Hinged { flap: Hinge { damping: 0.0, ..FLAP }, lag: Hinge { damping: 0.0, ..LAG } };
    let model = FfrModel::new(&b, ModelOptions::default());
    let modes = modes_at(&model, &steady_rotation(&b.rotor, 0.0), 4).unwrap();
    let elastic = modes.iter().filter(|m| m.kind == ModeKind::Flap).nth(1).unwrap();
    assert!(rel(elastic.damping_ratio, 0.02) < 1e-3, "flap 2 (elastic): ζ {}", elastic.damping_ratio);
}

#[test]
fn campbell_lines_follow_the_closed_forms() {
    let b = blade(FLAP, LAG);
    let model = FfrModel::new(&b, ModelOptions::default());
    let speeds = [0.0, 5.0, 10.0, 20.0, 30.0];
    let c = campbell(&model, &b.rotor, &speeds, 4).unwrap();
    for (label, pick) in [("flap 1", 0), ("lag 1", 1)] {
        let line = c.lines.iter().find(|l| l.label == label).unwrap_or_else(|| panic!("no line {label}"));
        for (speed, p) in speeds.iter().zip(&line.points) {
            let cf = closed_form(FLAP, LAG, *speed);
            let (wn, z) = if pick == 0 { cf.flap } else { cf.lag };
            // the line gives the damped frequency
            let want = (wn * (1.0 - z * z).sqrt(), z);
            check(&format!("Campbell {label}, Ω = {speed}"), (p.frequency_hz * 2.0 * PI, p.damping_ratio), want, 1e-2);
        }
    }
}

/// Free decay from the steady deflection under a tip-region load released at t = 0: the
/// hinge angles' peaks give the damped frequency (their spacing) and the damping ratio
/// (log decrement δ, ζ = δ / √(4π² + δ²)).
fn free_decay(b: &Blade, form: Form, speed: f64) -> Rigid {
    let options = DynamicsOptions { form, initial: InitialState::Steady, h_max: 1e-3, ..DynamicsOptions::default() };
    let mut sim = Simulator::new(b, options).unwrap();
    let ns = sim.model.aero.station_count();
    let motion = steady_rotation(&b.rotor, speed);
    let mut loaded = Inputs::new(ns, motion);
    loaded.aero_force.iter_mut().for_each(|f| *f = Vector3::new(0.0, 50.0, 200.0));
    sim.initialize(0.0, &loaded).unwrap();
    let free = Inputs::new(ns, motion);
    let (i_flap, i_lag) = (sim.model.dof[4].unwrap(), sim.model.dof[5].unwrap());
    let dt = 2e-3;
    let (mut flap, mut lag) = (Vec::new(), Vec::new());
    for _ in 0..5000 {
        sim.step(&free, dt).unwrap();
        let (q, _, _) = sim.nodal_state();
        flap.push(q[i_flap]);
        lag.push(q[i_lag]);
    }
    let fit = |x: &[f64]| -> (f64, f64) {
        // peaks of the signal, refined by a parabola through the three samples
        let mut peaks = Vec::new();
        for k in 1..x.len() - 1 {
            if x[k] > x[k - 1] && x[k] >= x[k + 1] && x[k] > 0.0 {
                let (a, b0, c) = (x[k - 1], x[k], x[k + 1]);
                let d = 0.5 * (a - c) / (a - 2.0 * b0 + c);
                peaks.push(((k as f64 + 1.0 + d) * dt, b0 - 0.25 * (a - c) * d));
            }
        }
        assert!(peaks.len() >= 4, "too few peaks: {}", peaks.len());
        let n = (peaks.len() - 1).min(6);
        let period = (peaks[n].0 - peaks[0].0) / n as f64;
        let delta = (peaks[0].1 / peaks[n].1).ln() / n as f64;
        let z = delta / (4.0 * PI * PI + delta * delta).sqrt();
        // natural frequency from the damped one
        (2.0 * PI / period / (1.0 - z * z).sqrt(), z)
    };
    Rigid { flap: fit(&flap), lag: fit(&lag) }
}

#[test]
fn free_decay_nodal_and_modal() {
    let b = blade(FLAP, LAG);
    for speed in [0.0, 10.0] {
        let want = closed_form(FLAP, LAG, speed);
        let got = free_decay(&b, Form::Nodal, speed);
        check(&format!("decay, nodal, Ω = {speed}, flap"), got.flap, want.flap, 1.5e-2);
        check(&format!("decay, nodal, Ω = {speed}, lag"), got.lag, want.lag, 1.5e-2);
    }
    // the modal form carries the dampers through Φᵀ D Φ, also with modal damping added
    let mut b = blade(FLAP, LAG);
    b.damping = Damping::Modal { ratio: 0.02 };
    let want = closed_form(FLAP, LAG, 10.0);
    let got = free_decay(&b, Form::Modal { modes: 8, reference_speed: 10.0 }, 10.0);
    check("decay, modal form + modal ζ, Ω = 10, flap", got.flap, want.flap, 1.5e-2);
    check("decay, modal form + modal ζ, Ω = 10, lag", got.lag, want.lag, 1.5e-2);
}

#[test]
fn bmodes_hinged_decks_have_free_hinges() {
    let blade = load_blade(&fixture("bmodes/04_pinned_free_cable/cable.bmi")).unwrap();
    assert_eq!(blade.root, RootCondition::FREE_HINGES);
    let model = FfrModel::new(&blade, ModelOptions::default());
    assert!(model.inv.damping.is_none());
    // the spinning pinned cable's first flap frequency is Ω (Bir 2009 eq. 8), no spring
    let modes = modes_at(&model, &steady_rotation(&blade.rotor, 10.0), 6).unwrap();
    let w = lowest(&modes, ModeKind::Flap).frequency_hz * 2.0 * PI;
    assert!(rel(w, 10.0) < 1e-2, "cable flap 1: {w} rad/s vs 10");
}

const FILE: &str = "hinge.toml";

fn text(root: &str, rotor_extra: &str) -> String {
    format!(
        r#"name = "hinge test"

[rotor]
hub_radius = 0.5
nominal_speed = 10.0
root = "{root}"
{rotor_extra}

[discretisation]
elements = 4

[[station]]
x = 0.0
mass = 10.0
m_xixi = 0.002
m_etaeta = 0.001
ea = 1.0e11
ei_flap = 1.0e9
ei_lag = 1.0e9
gj = 1.0e8

[[station]]
x = 5.0
mass = 10.0
m_xixi = 0.002
m_etaeta = 0.001
ea = 1.0e11
ei_flap = 1.0e9
ei_lag = 1.0e9
gj = 1.0e8
"#
    )
}

fn error(t: &str) -> String {
    match toml_blade::parse(t, FILE) {
        Ok(_) => panic!("accepted:\n{t}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_file_sets_the_hinges() {
    let b =
        toml_blade::parse(&text("hinged", "flap_hinge = { stiffness = 2.0e4, damping = 500.0 }\nlag_hinge = { damping = 300.0 }"), FILE)
            .unwrap();
    let want = RootCondition::Hinged { flap: FLAP, lag: Hinge { stiffness: 0.0, damping: 300.0 } };
    assert_eq!(b.root, want);
    // the tables are optional, and so is each key
    assert_eq!(toml_blade::parse(&text("hinged", ""), FILE).unwrap().root, RootCondition::FREE_HINGES);
    // a sub-table works as well as an inline one
    let b = toml_blade::parse(&text("hinged", "\n[rotor.lag_hinge]\nstiffness = 5.0e3\ndamping = 300.0"), FILE).unwrap();
    assert_eq!(b.root, RootCondition::Hinged { flap: Hinge::default(), lag: LAG });
}

#[test]
fn hinge_tables_need_a_hinged_root() {
    // line 7 holds the table
    let e = error(&text("cantilevered", "lag_hinge = { stiffness = 5.0e3 }"));
    assert!(e.contains("hinge.toml:7:") && e.contains("lag_hinge") && e.contains("root = \"hinged\""), "{e}");
    let e = error(&text("cantilevered", "\n[rotor.flap_hinge]\ndamping = 1.0"));
    assert!(e.contains("hinge.toml:") && e.contains("flap_hinge") && e.contains("root = \"hinged\""), "{e}");
}

#[test]
fn hinge_values_must_be_non_negative_and_finite() {
    let e = error(&text("hinged", "flap_hinge = { stiffness = -1.0 }"));
    assert!(
        e.contains(FILE) && e.contains("`rotor.flap_hinge.stiffness`") && e.contains("non-negative and finite") && e.contains("-1"),
        "{e}"
    );
    let e = error(&text("hinged", "lag_hinge = { damping = nan }"));
    assert!(e.contains("`rotor.lag_hinge.damping`") && e.contains("NaN"), "{e}");
    let e = error(&text("hinged", "lag_hinge = { stiffness = inf }"));
    assert!(e.contains("`rotor.lag_hinge.stiffness`") && e.contains("finite"), "{e}");
    // an unknown key names its line
    let e = error(&text("hinged", "lag_hinge = { stifness = 1.0 }"));
    assert!(e.contains("hinge.toml:7:") && e.contains("stifness"), "{e}");
}
