//! Entry points shared by the fuzz targets (fuzz/) and the corpus regression test
//! (tests/fuzz_corpus.rs): each takes arbitrary bytes and must return without panicking.

use crate::fmi::instance::Instance;
use crate::model::{FfrModel, ModelOptions};

/// Elements above which an accepted blade is not also assembled (keeps each input fast).
const ASSEMBLE_UP_TO: usize = 60;

fn assemble(blade: &crate::model::Blade) {
    let n = match &blade.discretisation {
        crate::model::Discretisation::Uniform(n) => *n,
        crate::model::Discretisation::Boundaries(b) => b.len(),
    };
    if n <= ASSEMBLE_UP_TO && blade.stations.len() <= 200 {
        let m = FfrModel::new(blade, ModelOptions::default());
        let _ = crate::analysis::modal::modes_at(&m, &crate::model::steady_rotation(&blade.rotor, blade.rotor.nominal_speed), 3);
    }
}

/// A TOML blade file: parsed and validated; an accepted blade is assembled and solved.
pub fn toml_blade(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(b) = crate::io::toml_blade::parse(&text, "fuzz.toml") {
        assemble(&b);
    }
}

/// A BModes deck: the bytes before the first 0x00 are the .bmi, the rest the section file.
pub fn bmodes(data: &[u8]) {
    let cut = data.iter().position(|b| *b == 0).unwrap_or(data.len());
    let bmi = String::from_utf8_lossy(&data[..cut]).to_string();
    let dat = String::from_utf8_lossy(data.get(cut + 1..).unwrap_or(&[])).to_string();
    if let Ok(b) = crate::io::bmodes::parse_deck(&bmi, "fuzz.bmi", |_| Ok(("fuzz.dat".into(), dat.clone()))) {
        assemble(&b);
    }
}

thread_local! {
    static INSTANCE: std::cell::RefCell<Option<Instance>> = const { std::cell::RefCell::new(None) };
}

/// FMU state bytes: decoded and, when accepted, applied to an instance.
pub fn fmu_state(data: &[u8]) {
    INSTANCE.with(|cell| {
        let mut slot = cell.borrow_mut();
        if slot.is_none() {
            let guid = crate::fmi::config::embedded(None).map(|b| b.guid).unwrap_or_default();
            *slot = Instance::new("fuzz", &guid, None, Box::new(|_, _, _| {}), false).ok();
        }
        if let Some(inst) = slot.as_mut() {
            let _ = inst.restore(data);
        }
    });
}
