//! The `ffr-blade` command line, run as a user would.

use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ffr-blade"))
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("ffr-blade-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn campbell_writes_csv_and_svg_for_the_embedded_blade() {
    // output directories that do not exist yet are created
    let (csv, svg) = (tmp("new/dir/c.csv"), tmp("new/other/c.svg"));
    let out = bin()
        .args(["campbell", "--rpm", "0:500:6", "--modes", "6", "--compare", "--csv"])
        .arg(&csv)
        .arg("--plot")
        .arg(&svg)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in ["rpm", "mode", "frequency_hz", "damping_ratio", "label"] {
        assert!(header.contains(&col), "column {col} missing: {header:?}");
    }
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // 6 speeds × 6 modes × 2 projections
    assert_eq!(rows.len(), 72);
    let fcol = header.iter().position(|c| *c == "frequency_hz").unwrap();
    assert!(rows.iter().all(|r| r[fcol].parse::<f64>().unwrap() > 0.0));
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        svg_text.starts_with("<svg")
            && svg_text.contains("rotor speed (rpm)")
            && svg_text.contains("1/rev")
            && svg_text.contains("torsion")
    );
    assert!(svg_text.contains("S = translational"), "comparison legend missing");
}

#[test]
fn campbell_of_a_bmodes_deck_reproduces_wright_at_6_rad_s() {
    let deck = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/bmodes/03_rotating_uniform_blade/rotating_blade.bmi");
    // 57.29578 rpm = 6 rad/s; Wright/Bir flap 1 = 7.360 rad/s = 1.17138 Hz
    let out = bin().arg("campbell").arg(&deck).args(["--rpm", "57.29578:57.29578:1", "--modes", "3"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let first = text.lines().nth(1).unwrap();
    let f: f64 = first.split(',').nth(3).unwrap().parse().unwrap();
    assert!((f * 2.0 * std::f64::consts::PI - 7.360).abs() < 0.005 * 7.360, "{first}");
    assert!(first.contains("flap 1"));
}

#[test]
fn modes_prints_a_table() {
    let out = bin().args(["modes", "--rpm", "424", "--modes", "5"]).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("freq (Hz)") && text.contains("flap 1") && text.contains("lag 1"), "{text}");
    assert_eq!(text.lines().filter(|l| l.trim_start().chars().next().is_some_and(|c| c.is_ascii_digit())).count(), 5, "{text}");
}

#[test]
fn bad_arguments_and_files_fail_with_a_message() {
    for args in [
        vec!["campbell", "--rpm", "500:0:3"],
        vec!["campbell", "--rpm", "a:b:c"],
        vec!["campbell", "--inertial-loads", "sideways"],
        vec!["modes", "--modes", "0"],
        vec!["modes", "--elements", "0"],
        vec!["modes", "/nonexistent/blade.toml"],
    ] {
        let out = bin().args(&args).output().unwrap();
        assert!(!out.status.success(), "{args:?} should fail");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.is_empty() && !err.contains("panicked"), "{args:?}: {err}");
    }
    let bad = tmp("bad.toml");
    std::fs::write(&bad, ffr_blade::io::DEFAULT_BLADE_TOML.replacen("mass = 11.0", "mass = -11.0", 1)).unwrap();
    let out = bin().arg("check").arg(&bad).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.toml") && err.contains("station 1") && err.contains("`mass`"), "{err}");
}

#[test]
fn simulate_writes_time_histories() {
    let (csv, svg) = (tmp("sim/g.csv"), tmp("sim/g.svg"));
    let out =
        bin().args(["simulate", "--scenario", "gust", "--duration", "0.4", "--csv"]).arg(&csv).arg("--plot").arg(&svg).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    for col in ["time", "root_force_x", "root_moment_y", "tip_disp_z", "tip_rot_x"] {
        assert!(header.split(',').any(|c| c == col), "{col} missing");
    }
    assert_eq!(text.lines().count(), 1 + 401);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("tip deflection"));
    for args in [
        vec!["simulate", "--duration", "-1"],
        vec!["simulate", "--rho-inf", "2"],
        vec!["simulate", "--modes", "0"],
        vec!["simulate", "--scenario", "hover"],
    ] {
        let out = bin().args(&args).output().unwrap();
        assert!(!out.status.success(), "{args:?}");
        assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
    }
}

#[test]
fn modes_about_a_steady_aero_load() {
    let fixture = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/aero_load_default.toml");
    let plain = bin().args(["modes", "--modes", "6"]).output().unwrap();
    let loaded = bin().args(["modes", "--modes", "6", "--aero-load"]).arg(&fixture).output().unwrap();
    assert!(plain.status.success() && loaded.status.success(), "{}", String::from_utf8_lossy(&loaded.stderr));
    assert_ne!(plain.stdout, loaded.stdout, "the steady stress of the lift changes the modes");
    // a file for another station count names the file and the rule
    let bad = tmp("bad_aero_load.toml");
    std::fs::write(&bad, "[[station]]\nforce = [0.0, 0.0, 1.0]\n").unwrap();
    let out = bin().args(["modes", "--aero-load"]).arg(&bad).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad_aero_load.toml") && err.contains("10 aero stations"), "{err}");
    // an unknown key names the line
    std::fs::write(&bad, "[[station]]\nlift = 3.0\n").unwrap();
    let out = bin().args(["modes", "--aero-load"]).arg(&bad).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("bad_aero_load.toml:2"), "{err}");
}

#[test]
fn modes_and_campbell_warn_where_the_linearisation_does_not_hold() {
    let deck = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/bmodes_precone/precone_blade.bmi");
    // at 40 rpm the 10° precone without lift deflects the soft blade by several degrees and
    // a mode listed with damping ratio −1 (a divergence): both must be said
    // about the undeformed blade (issue 24: about the deflected shape the divergence is gone)
    let out = bin().arg("modes").arg(&deck).args(["--rpm", "40", "--reference", "undeformed"]).output().unwrap();
    assert!(out.status.success());
    let (table, err) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(table.contains("-1.00000"), "no divergent mode in the table:\n{table}");
    assert!(
        err.contains("diverges") && err.contains("beyond what the linearisation about the undeformed blade vouches for"),
        "stderr: {err}"
    );
    assert!(err.contains("--reference deflected"), "stderr: {err}");
    // at 10 rpm the deflection is small and every mode stable: nothing to say
    let out = bin().arg("modes").arg(&deck).args(["--rpm", "10"]).output().unwrap();
    assert!(out.status.success() && !String::from_utf8_lossy(&out.stderr).contains("warning"), "{}", String::from_utf8_lossy(&out.stderr));
    // the Campbell diagram names the speeds
    let csv = tmp("precone.csv");
    let out = bin()
        .arg("campbell")
        .arg(&deck)
        .args(["--rpm", "0:60:7", "--modes", "6", "--reference", "undeformed", "--csv"])
        .arg(&csv)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() && err.contains("at 40.00 rpm") && err.contains("diverges") && !err.contains("at 10.00 rpm"),
        "stderr: {err}"
    );
    // about the steady deflected shape (the default) no mode diverges up to 60 rpm and
    // nothing is beyond the linearisation (issue 24)
    let out = bin().arg("campbell").arg(&deck).args(["--rpm", "0:60:13", "--modes", "6", "--csv"]).arg(&csv).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && !err.contains("warning"), "stderr: {err}");
    let table = std::fs::read_to_string(&csv).unwrap();
    for row in table.lines().skip(1) {
        let damping: f64 = row.split(',').nth(5).unwrap().parse().unwrap();
        assert!(damping > -1e-9, "deflected reference: an unstable mode {row}");
    }
    // the embedded blade at nominal speed is fine
    let out = bin().arg("modes").output().unwrap();
    assert!(out.status.success() && !String::from_utf8_lossy(&out.stderr).contains("warning"), "{}", String::from_utf8_lossy(&out.stderr));
}

/// Runs the binary; (exit code, stdout, stderr).
fn run(args: &[&str]) -> (i32, String, String) {
    let out = bin().args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn edge_cases_of_the_command_line_give_their_message_and_exit_code() {
    // (arguments, exit code, a fragment of stderr)
    let cases: &[(&[&str], i32, &str)] = &[
        // negative numbers reach our own checks instead of clap's "unexpected argument"
        (&["campbell", "--rpm", "-10:100:3"], 1, "START -10 rpm is negative"),
        (&["modes", "--rpm", "-5"], 1, "--rpm -5: must be a non-negative number"),
        (&["simulate", "--duration", "-1"], 1, "--duration -1: must be a positive number of seconds"),
        (&["simulate", "--dt", "0"], 1, "--dt 0: must be a positive number of seconds"),
        (&["simulate", "--rho-inf", "2"], 1, "--rho-inf 2: must be in [0, 1]"),
        // one speed cannot span a range
        (&["campbell", "--rpm", "0:100:1"], 1, "one speed (N = 1) cannot span START to STOP; give 0:0:1"),
        (&["campbell", "--rpm", "100:0:3"], 1, "STOP must be above START"),
        (&["campbell", "--rpm", "0:100:0"], 1, "N = 0 speeds"),
        (&["campbell", "--rpm", "0:100"], 1, "expected START:STOP:N"),
        // the values of a choice are listed
        (&["modes", "--inertial-loads", "sideways"], 2, "[possible values: complemented, translational]"),
        (&["modes", "--geometric-stiffness", "some"], 2, "[possible values: full, axial]"),
        (&["simulate", "--scenario", "hover"], 2, "[possible values: spin-up, steady, gust]"),
        // the kink rule overrides a requested element count: said on stderr, the run goes on
        (
            &["modes", "--elements", "1", "--modes", "2"],
            0,
            "--elements 1: the blade axis has kinks, and every straight run between them needs at least one element: using 5 elements",
        ),
        (&["package", "--stations", "0"], 1, "--stations must be between 1 and"),
        // the sweep is the Python package's: the binary says where it is
        (&["sweep", "cases.csv", "--out", "r.parquet"], 1, "runs on Dask, in the Python package"),
    ];
    for (args, code, fragment) in cases {
        let (c, _, err) = run(args);
        assert_eq!(c, *code, "{args:?}: exit code {c}, stderr: {err}");
        assert!(err.contains(fragment), "{args:?}: stderr should contain `{fragment}`:\n{err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    // one speed given as START:START:1 works
    let (c, out, err) = run(&["campbell", "--rpm", "300:300:1", "--modes", "2"]);
    assert_eq!(c, 0, "{err}");
    assert!(out.lines().nth(1).is_some_and(|l| l.starts_with("300.000000,")), "{out}");
    // a negative lift is a load, not an option
    let (c, _, err) = run(&["simulate", "--lift", "-100", "--duration", "0.005", "--csv", tmp("neg.csv").to_str().unwrap()]);
    assert_eq!(c, 0, "{err}");
}

#[test]
fn check_prints_a_tidy_summary() {
    let (c, out, err) = run(&["check"]);
    assert_eq!(c, 0, "{err}");
    // embedded blade (src/io/default_blade.toml): 9 stations, one point mass, 10 aero stations
    assert!(out.contains("9 stations, 1 point mass, 10 aero stations"), "{out}");
    assert!(out.contains("root cantilevered"), "{out}");
    assert!(out.contains("hub radius 0.4000 m, precone 2.500°, pitch 6.000°, nominal speed 44.4000 rad/s (423.99 rpm)"), "{out}");
    // no number printed with more digits than it was given
    assert!(!out.split(|ch: char| !(ch.is_ascii_digit() || ch == '.')).any(|w| w.len() > 12), "{out}");
}

#[test]
fn every_option_of_every_command_has_help_text() {
    for cmd in ["campbell", "modes", "simulate", "package", "check", "sweep"] {
        let (c, out, _) = run(&[cmd, "--help"]);
        assert_eq!(c, 0);
        let lines: Vec<&str> = out.lines().collect();
        for (i, l) in lines.iter().enumerate() {
            let t = l.trim_start();
            if t.starts_with("--") || (t.starts_with('-') && t.chars().nth(1).is_some_and(|c| c.is_ascii_alphabetic())) {
                // clap puts the description on the same line after the option (two spaces or
                // more) or, when it is long, on the next, more indented line
                let same_line = t.split_once("  ").is_some_and(|(_, rest)| !rest.trim().is_empty());
                let next = lines.get(i + 1).map(|n| n.trim_start()).unwrap_or("");
                let below = lines.get(i + 1).is_some_and(|n| n.len() - n.trim_start().len() > l.len() - t.len()) && !next.is_empty();
                let described = same_line || below;
                assert!(described, "`{cmd} --help`: option `{t}` has no help text");
            }
        }
    }
}
