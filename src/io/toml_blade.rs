//! The TOML blade format (docs/blade-format.md). SI units; angles in degrees where the key
//! ends in `_deg`. Unknown keys are errors, so a misspelt or wrongly-unitted key is caught.

use super::BladeFileError;
use crate::model::blade::{
    AeroLayout, AeroStation, Blade, Damping, Discretisation, Hinge, PointMass, RootCondition, Rotor, Section, Station,
};
use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    name: String,
    #[serde(default)]
    #[allow(dead_code)]
    description: Option<String>,
    rotor: RotorToml,
    discretisation: DiscToml,
    #[serde(default)]
    damping: Option<DampingToml>,
    #[serde(default)]
    axis: Option<AxisToml>,
    #[serde(default)]
    aero: Option<AeroToml>,
    station: Vec<Spanned<StationToml>>,
    #[serde(default)]
    point_mass: Vec<Spanned<PointMassToml>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RotorToml {
    hub_radius: f64,
    nominal_speed: f64,
    #[serde(default)]
    precone_deg: f64,
    #[serde(default)]
    pitch_deg: f64,
    root: RootToml,
    /// Spring and damper on the flap hinge (root = "hinged" only).
    #[serde(default)]
    flap_hinge: Option<Spanned<HingeToml>>,
    /// Spring and damper on the lag hinge (root = "hinged" only).
    #[serde(default)]
    lag_hinge: Option<Spanned<HingeToml>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HingeToml {
    /// N·m/rad.
    #[serde(default)]
    stiffness: f64,
    /// N·m·s/rad.
    #[serde(default)]
    damping: f64,
}

/// The root condition of `[rotor]`: hinge tables are refused, naming their line, unless the
/// root is hinged.
fn root(r: &RotorToml, text: &str, file: &str) -> Result<RootCondition, BladeFileError> {
    let hinge = |h: &Option<Spanned<HingeToml>>| {
        h.as_ref().map(|h| Hinge { stiffness: h.get_ref().stiffness, damping: h.get_ref().damping }).unwrap_or_default()
    };
    match r.root {
        RootToml::Hinged => Ok(RootCondition::Hinged { flap: hinge(&r.flap_hinge), lag: hinge(&r.lag_hinge) }),
        RootToml::Cantilevered => {
            for (key, h) in [("flap_hinge", &r.flap_hinge), ("lag_hinge", &r.lag_hinge)] {
                if let Some(h) = h {
                    return Err(BladeFileError::single(
                        file,
                        Some(line_of(text, h.span().start)),
                        format!("[rotor] {key}: a hinge spring or damper needs root = \"hinged\" (root = \"cantilevered\" has no hinges)"),
                    ));
                }
            }
            Ok(RootCondition::Cantilevered)
        }
    }
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum RootToml {
    Cantilevered,
    Hinged,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DiscToml {
    #[serde(default)]
    elements: Option<usize>,
    #[serde(default)]
    boundaries: Option<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DampingToml {
    model: String,
    #[serde(default)]
    beta: Option<f64>,
    #[serde(default)]
    ratio: Option<f64>,
}

fn damping(d: Option<DampingToml>, file: &str) -> Result<Damping, BladeFileError> {
    let Some(d) = d else { return Ok(Damping::None) };
    let e = |m: String| BladeFileError::single(file, None, format!("[damping]: {m}"));
    match (d.model.as_str(), d.beta, d.ratio) {
        ("none", None, None) => Ok(Damping::None),
        ("stiffness_proportional", Some(beta), None) => Ok(Damping::StiffnessProportional { beta }),
        ("modal", None, Some(ratio)) => Ok(Damping::Modal { ratio }),
        ("none", _, _) => Err(e("model = \"none\" takes no `beta` or `ratio`".into())),
        ("stiffness_proportional", _, _) => Err(e("model = \"stiffness_proportional\" needs `beta` (s) and no `ratio`".into())),
        ("modal", _, _) => Err(e("model = \"modal\" needs `ratio` and no `beta`".into())),
        (o, _, _) => Err(e(format!("unknown damping model `{o}` (expected none, stiffness_proportional or modal)"))),
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AeroToml {
    /// Station arc lengths from the root (m).
    #[serde(default)]
    stations: Option<Vec<f64>>,
    /// Or: this many stations at the centres of equal strips.
    #[serde(default)]
    count: Option<usize>,
    /// Load application point (ξ, η) in the section axes (m), the same for every station.
    #[serde(default)]
    offset: [f64; 2],
}

/// Stations used when the file has no `[aero]` table.
pub const DEFAULT_AERO_STATIONS: usize = 10;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisToml {
    chord_reference: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StationToml {
    x: f64,
    #[serde(default)]
    y: f64,
    #[serde(default)]
    z: f64,
    #[serde(default)]
    twist_deg: f64,
    mass: f64,
    #[serde(default)]
    cg: [f64; 2],
    m_xixi: f64,
    m_etaeta: f64,
    #[serde(default)]
    m_xieta: f64,
    ea: f64,
    ei_flap: f64,
    ei_lag: f64,
    #[serde(default)]
    ei_flap_lag: f64,
    gj: f64,
    #[serde(default)]
    sc: [f64; 2],
    #[serde(default)]
    tc: [f64; 2],
    #[serde(default)]
    tension_torsion: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PointMassToml {
    s: f64,
    mass: f64,
    #[serde(default)]
    offset: [f64; 3],
    /// Ixx, Iyy, Izz, Ixy, Ixz, Iyz about the mass's own centre, section axes (kg·m²).
    #[serde(default)]
    inertia: [f64; 6],
}

fn line_of(text: &str, byte: usize) -> usize {
    text.as_bytes()[..byte.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

/// Parses and validates a TOML blade. `file` names the source in error messages.
pub fn parse(text: &str, file: &str) -> Result<Blade, BladeFileError> {
    let f: File = toml::from_str(text).map_err(|e| {
        let line = e.span().map(|s| line_of(text, s.start));
        BladeFileError::single(file, line, e.message().trim().to_string())
    })?;
    let discretisation = match (f.discretisation.elements, f.discretisation.boundaries) {
        (Some(n), None) => Discretisation::Uniform(n),
        (None, Some(b)) => Discretisation::Boundaries(b),
        _ => {
            return Err(BladeFileError::single(
                file,
                None,
                "[discretisation] needs exactly one of `elements` (a count) or `boundaries` (arc-length fractions 0..1)",
            ))
        }
    };
    let stations: Vec<Station> = f
        .station
        .iter()
        .map(|sp| {
            let s = sp.get_ref();
            Station {
                point: Vector3::new(s.x, s.y, s.z),
                section: Section {
                    mass: s.mass,
                    cg: s.cg,
                    m_xixi: s.m_xixi,
                    m_etaeta: s.m_etaeta,
                    m_xieta: s.m_xieta,
                    ea: s.ea,
                    ei_flap: s.ei_flap,
                    ei_lag: s.ei_lag,
                    ei_flap_lag: s.ei_flap_lag,
                    gj: s.gj,
                    sc: s.sc,
                    tc: s.tc,
                    tension_torsion: s.tension_torsion,
                    twist: s.twist_deg.to_radians(),
                },
            }
        })
        .collect();
    let point_masses = f
        .point_mass
        .iter()
        .map(|sp| {
            let p = sp.get_ref();
            let i = p.inertia;
            PointMass {
                s: p.s,
                mass: p.mass,
                offset: Vector3::from(p.offset),
                inertia: Matrix3::new(i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2]),
            }
        })
        .collect();
    let length = {
        let mut acc = 0.0;
        for w in f.station.windows(2) {
            let (a, b) = (w[0].get_ref(), w[1].get_ref());
            acc += ((b.x - a.x).powi(2) + (b.y - a.y).powi(2) + (b.z - a.z).powi(2)).sqrt();
        }
        acc
    };
    let aero = match f.aero {
        None => AeroLayout::strips(DEFAULT_AERO_STATIONS, length, [0.0, 0.0]),
        Some(a) => match (a.stations, a.count) {
            (Some(s), None) => AeroLayout { stations: s.into_iter().map(|s| AeroStation { s, offset: a.offset }).collect() },
            (None, Some(n)) if n <= crate::model::blade::MAX_AERO_STATIONS => AeroLayout::strips(n, length, a.offset),
            (None, Some(n)) => {
                return Err(BladeFileError::single(
                    file,
                    None,
                    format!("[aero] count = {n}: at most {} stations", crate::model::blade::MAX_AERO_STATIONS),
                ))
            }
            _ => return Err(BladeFileError::single(file, None, "[aero] needs exactly one of `stations` (arc lengths, m) or `count`")),
        },
    };
    let blade = Blade {
        name: f.name,
        stations,
        point_masses,
        rotor: Rotor {
            hub_radius: f.rotor.hub_radius,
            nominal_speed: f.rotor.nominal_speed,
            precone: f.rotor.precone_deg.to_radians(),
            pitch: f.rotor.pitch_deg.to_radians(),
        },
        root: root(&f.rotor, text, file)?,
        discretisation,
        damping: damping(f.damping, file)?,
        chord_reference: f.axis.map(|a| Vector3::from(a.chord_reference)).unwrap_or_else(Vector3::y),
        aero,
    };
    let mut v = blade.validate();
    for x in &mut v {
        x.field = toml_key(&x.field);
    }
    if !v.is_empty() {
        let lines: Vec<usize> = f.station.iter().map(|s| line_of(text, s.span().start)).collect();
        return Err(BladeFileError::from_violations(file, &v, |i| lines.get(i).copied()));
    }
    Ok(blade)
}

/// The TOML key of a model field, for error messages.
fn toml_key(field: &str) -> String {
    match field {
        "twist" => "twist_deg".into(),
        "rotor.precone" => "rotor.precone_deg".into(),
        "rotor.pitch" => "rotor.pitch_deg".into(),
        "chord_reference" => "axis.chord_reference".into(),
        "point" => "x, y, z".into(),
        o => o.into(),
    }
}
