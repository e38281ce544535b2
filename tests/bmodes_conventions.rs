//! BModes sign conventions (docs/blade-format.md): for a blade deck BModes negates the
//! structural twist, the pitch and the chordwise offsets, because its input chord axis points
//! to the trailing edge. The importer maps them onto our frame (y toward the leading edge,
//! twist positive nose up). On a deck where the signs change the answer, the imported blade
//! must equal the same blade written in our convention, and flipping one sign must change it.
//!
//! Mirror symmetry hides most sign errors: flipping the chordwise axis (offset and all
//! angles) or the flapwise axis (all angles) leaves the frequencies unchanged at zero precone.
//! So the deck has twist and pitch together (their relative sign matters) and precone (which
//! breaks the flapwise mirror and makes the offset's sign visible).
//!
//! Fixture `tests/fixtures/bmodes_signs/` was written for this test from the Wright deck.

mod common;
use common::*;
use ffr_blade::analysis::modal::modes_at;
use ffr_blade::model::*;

fn freqs(b: &Blade) -> Vec<f64> {
    let model = FfrModel::new(b, ModelOptions::default());
    modes_at(&model, &steady_rotation(&b.rotor, 6.0), 8).unwrap().iter().map(|m| m.frequency_hz).collect()
}

fn ours(cg_xi: f64, pitch_deg: f64) -> Blade {
    let u = Uniform { m_xixi: 1.0, m_etaeta: 0.05, ..Uniform::default() };
    let mut b = uniform_blade(&u);
    for st in &mut b.stations {
        st.section.twist = (-20f64).to_radians();
        st.section.cg = [cg_xi, 0.0];
    }
    b.rotor.pitch = pitch_deg.to_radians();
    b.rotor.precone = 2f64.to_radians();
    b.discretisation = Discretisation::Uniform(20);
    b
}

#[test]
fn imported_deck_equals_the_blade_in_our_convention_and_the_sign_matters() {
    let deck = ffr_blade::io::load_blade(&fixture("bmodes_signs/offset_twist.bmi")).unwrap();
    assert!((deck.stations[1].section.twist - (-20f64).to_radians()).abs() < 1e-12);
    assert!((deck.rotor.pitch - (-5f64).to_radians()).abs() < 1e-12);
    let fd = freqs(&deck);
    let same = freqs(&ours(-0.05, -5.0));
    for (a, b) in fd.iter().zip(&same) {
        assert!(rel(*a, *b) < 1e-9, "deck {a} vs our convention {b}");
    }
    for (what, other) in [("offset", ours(0.05, -5.0)), ("pitch", ours(-0.05, 5.0))] {
        let f = freqs(&other);
        let worst = fd.iter().zip(&f).map(|(a, b)| rel(*a, *b)).fold(0.0, f64::max);
        assert!(worst > 1e-4, "flipping the {what} sign should change the frequencies (max change {worst})");
    }
}
