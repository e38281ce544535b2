//! The fuzzing corpora (fuzz/corpus/, minimised with `cargo fuzz cmin`) as regression tests:
//! every input goes through the same entry points as the fuzz targets and must return
//! without a panic.

fn run(target: &str, f: fn(&[u8])) -> usize {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus").join(target);
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        let data = std::fs::read(&p).unwrap();
        let r = std::panic::catch_unwind(|| f(&data));
        assert!(r.is_ok(), "{} panicked", p.display());
        n += 1;
    }
    n
}

#[test]
fn toml_corpus() {
    assert!(run("toml_blade", ffr_blade::fuzzing::toml_blade) >= 2);
}

#[test]
fn bmodes_corpus() {
    assert!(run("bmodes", ffr_blade::fuzzing::bmodes) >= 2);
}

#[test]
fn fmu_state_corpus() {
    assert!(run("fmu_state", ffr_blade::fuzzing::fmu_state) >= 2);
}
