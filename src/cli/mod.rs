//! The `ffr-blade` command line: Campbell diagrams, mode tables.

mod plot;
pub mod simulate;

use crate::analysis::campbell::{campbell_about, label_modes, Campbell};
use crate::analysis::modal::{instability, modes_at};
use crate::io::blade_or_default_with_warnings;
use crate::model::reference::{model_about_from, Reference};
use crate::model::GeometricFields;
use crate::model::{steady_rotation, Blade, Discretisation, FfrModel, GeometricStiffness, ModelOptions, Projection};
use clap::{Args, Parser, Subcommand};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "ffr-blade", version, about = "Helicopter rotor blade as a floating-frame FE beam: modes, Campbell diagrams, FMU")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Args)]
struct ModelArgs {
    /// Blade file: TOML (docs/blade-format.md) or a BModes `.bmi` deck. Default: the embedded blade.
    blade: Option<PathBuf>,
    /// Projection of the inertial, gravitational and aero loads onto the flexible DOFs:
    /// complemented S = S_tra − ũ_A S_rot (the propeller moment), or translational S_tra
    /// alone (for comparison).
    #[arg(long, default_value = "complemented", value_parser = projection_parser())]
    inertial_loads: Projection,
    /// Override the blade file's discretisation: N elements of nearly equal length. Every
    /// straight run of the axis between kinks gets at least one (a warning says when that
    /// changes N).
    #[arg(long, value_name = "N")]
    elements: Option<usize>,
    /// Number of modes to compute and show.
    #[arg(long, default_value_t = 10, value_name = "N")]
    modes: usize,
    /// Steady stress resultants in the geometric stiffness: full (axial force, shear forces,
    /// bending moments and torque) or axial (the axial force only, for comparison).
    #[arg(long, default_value = "full", value_parser = geometric_parser())]
    geometric_stiffness: GeometricStiffness,
    /// Steady aero loads to linearise about at every speed: a TOML file with one
    /// `[[station]]` per aero station of the blade, `force = [fx, fy, fz]` (N/m) and
    /// `moment = [mx, my, mz]` (N·m/m), root frame (docs/blade-format.md).
    #[arg(long, value_name = "FILE")]
    aero_load: Option<PathBuf>,
    /// The configuration the blade is linearised about at each speed: deflected (the steady
    /// deflected shape under the centrifugal load and the --aero-load loads, solved
    /// geometrically nonlinear: the operating state) or undeformed (the blade file's geometry,
    /// as BModes does).
    #[arg(long, default_value = "deflected", value_parser = reference_parser())]
    reference: Reference,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct AeroLoadFile {
    station: Vec<AeroLoadStation>,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct AeroLoadStation {
    #[serde(default)]
    force: [f64; 3],
    #[serde(default)]
    moment: [f64; 3],
}

/// The packed station loads of an `--aero-load` file.
fn read_aero_load(path: &std::path::Path, stations: usize) -> Result<Vec<f64>, String> {
    let name = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{name}: cannot read the file: {e}"))?;
    let f: AeroLoadFile = toml::from_str(&text).map_err(|e| {
        let line = e.span().map(|s| text[..s.start].matches('\n').count() + 1);
        match line {
            Some(l) => format!("{name}:{l}: {}", e.message()),
            None => format!("{name}: {}", e.message()),
        }
    })?;
    if f.station.len() != stations {
        return Err(format!("{name}: {} [[station]] tables, but the blade has {stations} aero stations", f.station.len()));
    }
    Ok(f.station.iter().flat_map(|s| s.force.iter().chain(s.moment.iter()).copied()).collect())
}

#[derive(Subcommand)]
enum Command {
    /// Campbell diagram: modes over a range of rotor speeds, tracked by MAC.
    Campbell {
        #[command(flatten)]
        model: ModelArgs,
        /// Rotor speeds START:STOP:N in rpm, N ≥ 2 evenly spaced from START to STOP, or
        /// START:START:1 for one speed (default 0 to 120 % of nominal, 13 speeds).
        #[arg(long, value_name = "START:STOP:N", allow_hyphen_values = true)]
        rpm: Option<String>,
        /// Write the table (one row per speed and mode line) as CSV; without --csv and
        /// --plot the table goes to standard output.
        #[arg(long, value_name = "FILE")]
        csv: Option<PathBuf>,
        /// Write the diagram as SVG.
        #[arg(long, value_name = "FILE")]
        plot: Option<PathBuf>,
        /// Overlay both projections (complemented and translational) in CSV and plot.
        #[arg(long)]
        compare: bool,
        /// Plot the per-rev view (the seed paper's Figure 2): frequency / Ω_nominal against
        /// Ω / Ω_nominal, where a mode's per-rev frequency at nominal speed is read at x = 1.
        #[arg(long)]
        per_rev: bool,
    },
    /// Mode table at one rotor speed.
    Modes {
        #[command(flatten)]
        model: ModelArgs,
        /// Rotor speed in rpm (default: the blade's nominal speed).
        #[arg(long, allow_negative_numbers = true)]
        rpm: Option<f64>,
    },
    /// Time-domain scenario under prescribed hub motion and aero loads.
    Simulate(simulate::SimulateArgs),
    /// The default load scenario (lift growing as r², 5 % drag, 1 − cos gust) at nominal
    /// speed as an FMU input table (rotor mode): what the main job feeds the FMU.
    Scenario(simulate::ScenarioArgs),
    /// Build an FMI 2.0 co-simulation FMU for a blade.
    Package {
        /// Blade file (TOML or .bmi). Default: the embedded blade.
        blade: Option<PathBuf>,
        /// Number of aero stations (centres of equal strips, the first station's offset);
        /// default: the blade file's [aero] layout.
        #[arg(long, value_name = "N")]
        stations: Option<usize>,
        /// The .fmu file to write.
        #[arg(long, default_value = "target/fmu/ffr_blade.fmu", value_name = "FILE")]
        out: PathBuf,
        /// The FMU binary (default: libffr_blade.so next to this executable; packaging/release.sh
        /// passes the portable glibc-2.17 build).
        #[arg(long, value_name = "FILE")]
        binary: Option<PathBuf>,
    },
    /// Load-case sweep on Dask: one time run per row of CASES.csv. Runs in the Python
    /// package's `ffr-blade` (pip install ".[sweep]"; README, section Python).
    Sweep {
        /// CSV of load cases (columns: blade, rpm, collective, lift, gust_amplitude,
        /// gust_start, gust_length, duration, dt, h_max, modes).
        cases: PathBuf,
        /// Parquet file of the per-case statistics.
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// Dask scheduler address (default: a local cluster).
        #[arg(long, value_name = "ADDRESS")]
        scheduler: Option<String>,
    },
    /// Check a blade file and print a summary.
    Check {
        /// Blade file (TOML or .bmi). Default: the embedded blade.
        blade: Option<PathBuf>,
    },
}

/// The values of --inertial-loads, listed in --help.
fn projection_parser() -> impl clap::builder::TypedValueParser<Value = Projection> {
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(["complemented", "translational"]).map(|s| s.parse().unwrap_or(Projection::Complemented))
}

/// The values of --reference, listed in --help.
fn reference_parser() -> impl clap::builder::TypedValueParser<Value = Reference> {
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(["deflected", "undeformed"]).map(|s| s.parse().unwrap_or(Reference::Deflected))
}

/// The values of --geometric-stiffness, listed in --help.
fn geometric_parser() -> impl clap::builder::TypedValueParser<Value = GeometricStiffness> {
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(["full", "axial"]).map(|s| s.parse().unwrap_or(GeometricStiffness::Full))
}

fn rad_per_s(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0
}

/// Parses START:STOP:N (rpm) into speeds in rad/s.
pub fn parse_rpm_range(s: &str) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = s.split(':').collect();
    if parts.len() != 3 {
        return Err(format!("--rpm `{s}`: expected START:STOP:N, e.g. 0:500:13"));
    }
    let a: f64 = parts[0].trim().parse().map_err(|_| format!("--rpm: START `{}` is not a number", parts[0]))?;
    let b: f64 = parts[1].trim().parse().map_err(|_| format!("--rpm: STOP `{}` is not a number", parts[1]))?;
    let n: usize = parts[2].trim().parse().map_err(|_| format!("--rpm: N `{}` is not a positive integer", parts[2]))?;
    if !(a.is_finite() && b.is_finite()) {
        return Err(format!("--rpm `{s}`: START and STOP must be finite"));
    }
    if a < 0.0 {
        return Err(format!(
            "--rpm `{s}`: START {a} rpm is negative (rotor speeds are 0 or more; the sense of rotation is the blade file's)"
        ));
    }
    if b < a || (n > 1 && b == a) {
        return Err(format!("--rpm `{s}`: STOP must be above START"));
    }
    if n == 0 || n > 10_000 {
        return Err(format!("--rpm `{s}`: N = {n} speeds, need 1 to 10000"));
    }
    if n == 1 && b != a {
        return Err(format!(
            "--rpm `{s}`: one speed (N = 1) cannot span START to STOP; give {}:{}:1 for one speed, or N ≥ 2",
            parts[0].trim(),
            parts[0].trim()
        ));
    }
    Ok((0..n).map(|i| rad_per_s(if n == 1 { a } else { a + (b - a) * i as f64 / (n - 1) as f64 })).collect())
}

/// Reads a blade file (or the embedded blade) and reports its warnings on stderr.
fn read_blade(path: Option<&std::path::Path>) -> Result<Blade, String> {
    let (blade, warnings) = blade_or_default_with_warnings(path).map_err(|e| e.to_string())?;
    for w in warnings {
        eprintln!("{w}");
    }
    Ok(blade)
}

fn load(args: &ModelArgs) -> Result<Blade, String> {
    let mut blade = read_blade(args.blade.as_deref())?;
    if let Some(n) = args.elements {
        blade.discretisation = Discretisation::Uniform(n);
        let v = blade.validate();
        if !v.is_empty() {
            return Err(v.iter().map(|x| format!("--elements: {x}")).collect::<Vec<_>>().join("\n"));
        }
    }
    if args.modes == 0 {
        return Err("--modes must be at least 1".into());
    }
    Ok(blade)
}

/// The steady aero loads of `--aero-load` (packed; empty: none).
fn steady_loads(blade: &Blade, m: &ModelArgs) -> Result<Vec<f64>, String> {
    match &m.aero_load {
        Some(path) => read_aero_load(path, blade.aero.stations.len()),
        None => Ok(Vec::new()),
    }
}

/// The model at rotor speed `speed` about `--reference`, with the steady aero loads of
/// `--aero-load` set, and their generalised load.
fn model(blade: &Blade, projection: Projection, m: &ModelArgs, speed: f64) -> Result<(FfrModel, Option<Vec<f64>>), String> {
    let options = ModelOptions { projection, geometric_stiffness: m.geometric_stiffness };
    let loads = steady_loads(blade, m)?;
    let fm = model_about_from(blade, options, m.reference, &steady_rotation(&blade.rotor, speed), &loads, None, GeometricFields::Basis)
        .map_err(|e| {
            let rpm = speed * 30.0 / std::f64::consts::PI;
            format!("{}: at {rpm:.2} rpm: {e}", blade.name)
        })?;
    if let Some(n) = m.elements {
        let used = fm.mesh.elements.len();
        if used != n && projection == m.inertial_loads {
            eprintln!("warning: --elements {n}: the blade axis has kinks, and every straight run between them needs at least one element: using {used} elements");
        }
    }
    let external = (!loads.is_empty()).then(|| fm.aero.project(&loads));
    Ok((fm, external))
}

/// Warns on stderr where the linearisation at a speed is not to be trusted: a steady
/// deflection about the model's reference beyond what it vouches for, unstable modes.
fn warn_linearisation(fm: &FfrModel, external: Option<&[f64]>, rotor: &crate::model::Rotor, speed: f64, unstable: &[String]) {
    let rpm = speed * 30.0 / std::f64::consts::PI;
    if let Some(c) = crate::analysis::statics::linearisation_check(fm, &steady_rotation(rotor, speed), external) {
        if c.exceeded() {
            let about = if fm.reference.is_some() { "the deflected reference" } else { "the undeformed blade" };
            let hint = if fm.reference.is_some() { "" } else { "; linearise about the steady deflected shape with --reference deflected" };
            eprintln!(
                "warning: at {rpm:.2} rpm the steady deflection is beyond what the linearisation about {about} vouches for: {}{hint}",
                c.describe()
            );
        }
    }
    warn_linearisation_modes(speed, unstable);
}

fn warn_linearisation_modes(speed: f64, unstable: &[String]) {
    let rpm = speed * 30.0 / std::f64::consts::PI;
    for u in unstable {
        eprintln!("warning: at {rpm:.2} rpm {u}");
    }
}

/// The CSV of one or more Campbell diagrams (one row per speed and line).
pub fn campbell_csv(sets: &[(Projection, &Campbell)]) -> String {
    let mut out = String::from(
        "rpm,speed_rad_s,mode,frequency_hz,frequency_per_rev,damping_ratio,label,line,flap,lag,torsion,axial,mac,projection\n",
    );
    for (proj, c) in sets {
        for (si, w) in c.speeds.iter().enumerate() {
            for (li, line) in c.lines.iter().enumerate() {
                if let Some(p) = line.points.get(si) {
                    let per_rev = if *w > 0.0 { p.frequency_hz * 2.0 * std::f64::consts::PI / w } else { f64::NAN };
                    let _ = writeln!(
                        out,
                        "{:.6},{:.6},{},{},{},{:e},{},{},{:.4},{:.4},{:.4},{:.4},{:.4},{}",
                        w * 30.0 / std::f64::consts::PI,
                        w,
                        li + 1,
                        p.frequency_hz,
                        if per_rev.is_finite() { format!("{per_rev:.6}") } else { String::new() },
                        p.damping_ratio,
                        p.label,
                        line.label,
                        p.fractions.flap,
                        p.fractions.lag,
                        p.fractions.torsion,
                        p.fractions.axial,
                        p.mac,
                        proj
                    );
                }
            }
        }
    }
    out
}

/// Creates the parent directory of an output file.
fn ensure_parent(path: &std::path::Path) -> Result<(), String> {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => std::fs::create_dir_all(d).map_err(|e| format!("cannot create {}: {e}", d.display())),
        _ => Ok(()),
    }
}

/// Writes a CSV table to `path`, or to standard output when there is no other output.
fn emit_table(text: &str, path: Option<&PathBuf>, to_stdout: bool) -> Result<(), String> {
    match path {
        Some(p) => {
            ensure_parent(p)?;
            std::fs::write(p, text).map_err(|e| format!("cannot write {}: {e}", p.display()))
        }
        None => {
            if to_stdout {
                print!("{text}");
            }
            Ok(())
        }
    }
}

fn run_campbell(
    m: &ModelArgs,
    rpm: Option<&str>,
    csv: Option<&PathBuf>,
    plot_path: Option<&PathBuf>,
    compare: bool,
    per_rev: bool,
) -> Result<(), String> {
    let blade = load(m)?;
    let nominal = blade.rotor.nominal_speed;
    let speeds = match rpm {
        Some(s) => parse_rpm_range(s)?,
        None => {
            let top = if nominal > 0.0 { 1.2 * nominal * 30.0 / std::f64::consts::PI } else { 100.0 };
            parse_rpm_range(&format!("0:{top}:13"))?
        }
    };
    let projections: Vec<Projection> = if compare {
        vec![
            m.inertial_loads,
            if m.inertial_loads == Projection::Complemented { Projection::Translational } else { Projection::Complemented },
        ]
    } else {
        vec![m.inertial_loads]
    };
    let mut results = Vec::new();
    for p in &projections {
        let options = ModelOptions { projection: *p, geometric_stiffness: m.geometric_stiffness };
        let loads = steady_loads(&blade, m)?;
        let c = campbell_about(&blade, options, m.reference, &loads, &speeds, m.modes).map_err(|e| format!("{}: {e}", blade.name))?;
        // the undeformed blade's model is the same at every speed: built once for the checks
        let checked = if Some(p) == projections.first() && m.reference == Reference::Undeformed {
            Some(model(&blade, *p, m, nominal)?)
        } else {
            None
        };
        for (si, w) in c.speeds.iter().enumerate() {
            let unstable: Vec<String> = c
                .lines
                .iter()
                .filter_map(|l| {
                    l.points.get(si).and_then(|pt| {
                        instability(&format!("line {} ({}, inertial loads {p})", l.label, pt.label), pt.frequency_hz, pt.damping_ratio)
                    })
                })
                .collect();
            // the steady deflection does not depend on the projection's Campbell lines: once
            // (about a deflected reference it is zero at every speed: its own)
            if let Some((fm, external)) = &checked {
                warn_linearisation(fm, external.as_deref(), &blade.rotor, *w, &unstable);
            } else {
                warn_linearisation_modes(*w, &unstable);
            }
        }
        results.push((*p, c));
    }
    let table: Vec<(Projection, &Campbell)> = results.iter().map(|(p, c)| (*p, c)).collect();
    emit_table(&campbell_csv(&table), csv, plot_path.is_none())?;
    if let Some(path) = plot_path {
        ensure_parent(path)?;
        let names: Vec<String> = results.iter().map(|(p, _)| p.to_string()).collect();
        let sets: Vec<plot::Curves> =
            results.iter().zip(&names).enumerate().map(|(i, ((_, c), n))| plot::Curves { campbell: c, name: n, dashed: i > 0 }).collect();
        plot::campbell_svg_with(path, &format!("Campbell diagram: {}", blade.name), &sets, nominal, plot::CampbellOptions { per_rev })?;
    }
    Ok(())
}

fn run_modes(m: &ModelArgs, rpm: Option<f64>) -> Result<(), String> {
    let blade = load(m)?;
    let speed = match rpm {
        Some(r) if r.is_finite() && r >= 0.0 => rad_per_s(r),
        Some(r) => return Err(format!("--rpm {r}: must be a non-negative number")),
        None => blade.rotor.nominal_speed,
    };
    let (fm, external) = model(&blade, m.inertial_loads, m, speed)?;
    let modes = modes_at(&fm, &steady_rotation(&blade.rotor, speed), m.modes).map_err(|e| e.to_string())?;
    let labels = label_modes(&modes);
    let unstable: Vec<String> = modes
        .iter()
        .zip(&labels)
        .enumerate()
        .filter_map(|(i, (md, l))| instability(&format!("mode {} ({l})", i + 1), md.frequency_hz, md.damping_ratio))
        .collect();
    warn_linearisation(&fm, external.as_deref(), &blade.rotor, speed, &unstable);
    println!("{}", blade.name);
    println!(
        "rotor speed {:.3} rpm ({:.4} rad/s), {} elements, {} DOFs, inertial loads {}, reference {}",
        speed * 30.0 / std::f64::consts::PI,
        speed,
        fm.mesh.elements.len(),
        fm.n,
        m.inertial_loads,
        m.reference
    );
    println!(
        "{:>4}  {:>12}  {:>10}  {:>10}  {:<11} {:>5} {:>5} {:>5} {:>5}",
        "mode", "freq (Hz)", "per rev", "damping", "label", "flap", "lag", "tors", "axial"
    );
    for (i, (md, l)) in modes.iter().zip(labels).enumerate() {
        let per_rev =
            if speed > 0.0 { format!("{:10.4}", md.frequency_hz * 2.0 * std::f64::consts::PI / speed) } else { format!("{:>10}", "-") };
        println!(
            "{:>4}  {:>12.5}  {}  {:>10.5}  {:<11} {:>5.2} {:>5.2} {:>5.2} {:>5.2}",
            i + 1,
            md.frequency_hz,
            per_rev,
            md.damping_ratio,
            l,
            md.fractions.flap,
            md.fractions.lag,
            md.fractions.torsion,
            md.fractions.axial
        );
    }
    Ok(())
}

fn run_check(path: Option<&PathBuf>) -> Result<(), String> {
    let blade = read_blade(path.map(|p| p.as_path()))?;
    let fm = FfrModel::new(&blade, ModelOptions::default());
    let plural = |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
    let root = match blade.root {
        crate::model::RootCondition::Cantilevered => "cantilevered".to_string(),
        crate::model::RootCondition::Hinged { flap, lag } => {
            let hinge = |name: &str, h: crate::model::Hinge| {
                if h == crate::model::Hinge::default() {
                    String::new()
                } else {
                    format!(", {name} hinge {:.6e} N·m/rad, {:.6e} N·m·s/rad", h.stiffness, h.damping)
                }
            };
            format!("hinged{}{}", hinge("flap", flap), hinge("lag", lag))
        }
    };
    println!("{}: valid", blade.name);
    println!(
        "  length {:.4} m along the axis, {}, {}, {}",
        fm.mesh.length,
        plural(blade.stations.len(), "station", "stations"),
        plural(blade.point_masses.len(), "point mass", "point masses"),
        plural(blade.aero.stations.len(), "aero station", "aero stations")
    );
    println!("  mass {:.4} kg, first moment about the root {:.4} kg·m", fm.total_mass, fm.first_moment.x);
    println!("  {}, {} free DOFs, root {root}", plural(fm.mesh.elements.len(), "element", "elements"), fm.n);
    println!(
        "  hub radius {:.4} m, precone {:.3}°, pitch {:.3}°, nominal speed {:.4} rad/s ({:.2} rpm)",
        blade.rotor.hub_radius,
        blade.rotor.precone.to_degrees(),
        blade.rotor.pitch.to_degrees(),
        blade.rotor.nominal_speed,
        blade.rotor.nominal_speed * 30.0 / std::f64::consts::PI
    );
    Ok(())
}

/// Entry point of the binary.
pub fn run() -> ExitCode {
    ExitCode::from(run_with(std::env::args_os()))
}

/// The command line with these arguments (the first is the program name); the exit code.
/// Bad arguments and --help end the process the way clap does.
pub fn run_with<I: IntoIterator<Item = T>, T: Into<std::ffi::OsString> + Clone>(args: I) -> u8 {
    let cli = Cli::parse_from(args);
    let r = match &cli.command {
        Command::Campbell { model, rpm, csv, plot, compare, per_rev } => run_campbell(model, rpm.as_deref(), csv.as_ref(), plot.as_ref(), *compare, *per_rev),
        Command::Modes { model, rpm } => run_modes(model, *rpm),
        Command::Check { blade } => run_check(blade.as_ref()),
        Command::Sweep { .. } => Err("`ffr-blade sweep` runs on Dask, in the Python package: `pip install \".[sweep]\"` from this repository (or the wheel of packaging/wheel.sh) and run the `ffr-blade` command it installs".into()),
        Command::Package { blade, stations, out, binary } => {
            let bin = match binary.clone().or_else(crate::fmi::package::default_binary) {
                Some(b) => b,
                None => {
                    eprintln!("error: cannot find libffr_blade.so next to this executable: build it with `cargo build --release` or pass --binary");
                    return 1;
                }
            };
            if stations.is_some_and(|n| n == 0 || n > crate::model::blade::MAX_AERO_STATIONS) {
                eprintln!("error: --stations must be between 1 and {}", crate::model::blade::MAX_AERO_STATIONS);
                return 1;
            }
            crate::fmi::package::package(&crate::fmi::package::PackageSpec { blade: blade.as_deref(), stations: *stations, binary: &bin, out }).map(|(guid, warnings)| {
                for w in warnings {
                    eprintln!("{w}");
                }
                println!("{} (GUID {guid})", out.display());
            })
        }
        Command::Simulate(a) => simulate::command(a),
        Command::Scenario(a) => simulate::scenario_command(a),
    };
    match r {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e}");
            1
        }
    }
}
