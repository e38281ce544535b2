//! Reader for BModes decks: a `.bmi` main file and the section-property file it names.
//!
//! Both files are read by position, as BModes does: after the two title lines, each value is
//! the first token of the next line that starts with a value (comment and header lines start
//! with text or dashes). Only blade decks (`beam_type = 1`) are accepted.
//!
//! Sign conventions (docs/blade-format.md, "BModes decks"): for a blade, BModes negates the
//! structural twist and the chordwise offsets internally, because its input frame has the
//! chordwise axis toward the trailing edge. Mapped to our frame (y toward the leading edge,
//! twist positive nose up):
//!   twist = −str_tw, pitch = −bl_thp, cg ξ = −cg_offst, sc ξ = −sc_offst, tc ξ = −tc_offst,
//!   tip-mass ξ = −cm_loc; principal inertias rotated by (str_tw − tw_iner) onto the
//!   structural axes; EI_lag = edge_stff − EA (tc − sc)², because our element adds EA·e² for
//!   a tension centre at e from the elastic line and BModes does not.

use super::BladeFileError;
use crate::model::blade::{Blade, Damping, Discretisation, PointMass, RootCondition, Rotor, Section, Station};
use nalgebra::{Matrix3, Vector3};

/// A cursor over the value lines of a file.
struct Values<'a> {
    file: String,
    lines: Vec<(usize, &'a str)>,
    pos: usize,
}

fn first_token(line: &str) -> Option<&str> {
    line.split_whitespace().next()
}

fn is_value_line(line: &str) -> bool {
    match first_token(line) {
        None => false,
        Some(t) => {
            t.parse::<f64>().is_ok()
                || matches!(t.to_ascii_lowercase().as_str(), "t" | "f" | "true" | "false" | ".true." | ".false.")
                || t.starts_with('\'')
                || t.starts_with('"')
        }
    }
}

impl<'a> Values<'a> {
    fn new(file: &str, text: &'a str, skip: usize) -> Self {
        let lines = text.lines().enumerate().skip(skip).filter(|(_, l)| is_value_line(l)).map(|(i, l)| (i + 1, l)).collect();
        Values { file: file.to_string(), lines, pos: 0 }
    }
    fn next_line(&mut self, what: &str) -> Result<(usize, &'a str), BladeFileError> {
        let r = self.lines.get(self.pos).copied().ok_or_else(|| {
            BladeFileError::single(&self.file, None, format!("ends before `{what}`: the deck is truncated or not a BModes file"))
        })?;
        self.pos += 1;
        Ok(r)
    }
    fn num(&mut self, what: &str) -> Result<f64, BladeFileError> {
        let (ln, l) = self.next_line(what)?;
        let t = first_token(l).unwrap_or("");
        let v: f64 =
            t.parse().map_err(|_| BladeFileError::single(&self.file, Some(ln), format!("`{what}`: expected a number, found `{t}`")))?;
        if !v.is_finite() {
            return Err(BladeFileError::single(&self.file, Some(ln), format!("`{what}` must be finite, got {v}")));
        }
        Ok(v)
    }
    fn int(&mut self, what: &str) -> Result<(usize, i64), BladeFileError> {
        let (ln, l) = self.next_line(what)?;
        let t = first_token(l).unwrap_or("");
        let v: f64 =
            t.parse().map_err(|_| BladeFileError::single(&self.file, Some(ln), format!("`{what}`: expected an integer, found `{t}`")))?;
        if v.fract() != 0.0 || !v.is_finite() || v.abs() > 1e9 {
            return Err(BladeFileError::single(&self.file, Some(ln), format!("`{what}`: expected an integer, found `{t}`")));
        }
        Ok((ln, v as i64))
    }
    fn skip(&mut self, what: &str) -> Result<(), BladeFileError> {
        self.next_line(what).map(|_| ())
    }
    fn string(&mut self, what: &str) -> Result<(usize, String), BladeFileError> {
        let (ln, l) = self.next_line(what)?;
        let l = l.trim_start();
        let q = l.chars().next().unwrap_or(' ');
        if q != '\'' && q != '"' {
            return Err(BladeFileError::single(&self.file, Some(ln), format!("`{what}`: expected a quoted file name")));
        }
        let rest = &l[1..];
        let end = rest.find(q).ok_or_else(|| BladeFileError::single(&self.file, Some(ln), format!("`{what}`: unterminated quote")))?;
        Ok((ln, rest[..end].to_string()))
    }
    /// `count` numbers, possibly spread over several lines.
    fn numbers(&mut self, count: usize, what: &str) -> Result<(usize, Vec<f64>), BladeFileError> {
        let mut out = Vec::with_capacity(count);
        let mut first_line = 0;
        while out.len() < count {
            let (ln, l) = self.next_line(what)?;
            if first_line == 0 {
                first_line = ln;
            }
            for t in l.split_whitespace() {
                if out.len() == count {
                    break;
                }
                match t.parse::<f64>() {
                    Ok(v) if v.is_finite() => out.push(v),
                    _ => break,
                }
            }
        }
        Ok((first_line, out))
    }
}

/// The section-property file a deck names (its `sec_props_file`), read by the parser
/// itself so that the two cannot disagree.
pub fn section_file_name(text: &str, file: &str) -> Result<String, BladeFileError> {
    let named = std::cell::RefCell::new(None);
    let r = parse_deck(text, file, |name| {
        *named.borrow_mut() = Some(name.to_string());
        Err(BladeFileError::single(file, None, "(section file lookup)"))
    });
    match (named.into_inner(), r) {
        (Some(name), _) => Ok(name),
        (None, Err(e)) => Err(e),
        (None, Ok(_)) => Err(BladeFileError::single(file, None, "the deck names no section-property file (sec_props_file)")),
    }
}

/// Parses a deck; `section_file` loads the named section-property file (name, text).
pub fn parse_deck(
    text: &str,
    file: &str,
    section_file: impl Fn(&str) -> Result<(String, String), BladeFileError>,
) -> Result<Blade, BladeFileError> {
    let err = |line: Option<usize>, m: String| BladeFileError::single(file, line, m);
    let mut v = Values::new(file, text, 2);
    v.skip("Echo")?;
    let (ln, beam_type) = v.int("beam_type")?;
    if beam_type != 1 {
        return Err(err(Some(ln), format!("beam_type = {beam_type}: only blade decks (beam_type = 1) are supported, not towers")));
    }
    let rot_rpm = v.num("rot_rpm")?;
    let rpm_mult = v.num("rpm_mult")?;
    let radius = v.num("radius")?;
    let hub_rad = v.num("hub_rad")?;
    let precone = v.num("precone")?;
    let bl_thp = v.num("bl_thp")?;
    let (ln_hc, hub_conn) = v.int("hub_conn")?;
    let root = match hub_conn {
        1 => RootCondition::Cantilevered,
        // BModes has no hinge springs or dampers
        4 => RootCondition::FREE_HINGES,
        2 | 3 => {
            return Err(err(
                Some(ln_hc),
                format!(
                    "hub_conn = {hub_conn} ({}) is not supported: use 1 (cantilevered) or 4 (pinned-free, flap and lag hinges)",
                    if hub_conn == 2 { "free-free" } else { "axial and torsion only" }
                ),
            ))
        }
        o => return Err(err(Some(ln_hc), format!("hub_conn = {o} is not a BModes root condition (1, 2, 3 or 4)"))),
    };
    v.skip("modepr")?;
    v.skip("TabDelim")?;
    v.skip("mid_node_tw")?;
    let tip_mass = v.num("tip_mass")?;
    let cm_loc = v.num("cm_loc")?;
    let cm_axial = v.num("cm_axial")?;
    let ixx = v.num("ixx_tip")?;
    let iyy = v.num("iyy_tip")?;
    let izz = v.num("izz_tip")?;
    let ixy = v.num("ixy_tip")?;
    let izx = v.num("izx_tip")?;
    let iyz = v.num("iyz_tip")?;
    v.skip("id_mat")?;
    let (ln_sec, sec_name) = v.string("sec_props_file")?;
    let mut mult = [0.0; 10];
    for (k, name) in [
        "sec_mass_mult",
        "flp_iner_mult",
        "lag_iner_mult",
        "flp_stff_mult",
        "edge_stff_mult",
        "tor_stff_mult",
        "axial_stff_mult",
        "cg_offst_mult",
        "sc_offst_mult",
        "tc_offst_mult",
    ]
    .iter()
    .enumerate()
    {
        mult[k] = v.num(name)?;
    }
    let (ln_ne, nselt) = v.int("nselt")?;
    if nselt < 1 || nselt as usize > crate::model::blade::MAX_ELEMENTS {
        return Err(err(Some(ln_ne), format!("nselt = {nselt}: must be between 1 and {}", crate::model::blade::MAX_ELEMENTS)));
    }
    let (_, el_loc) = v.numbers(nselt as usize + 1, "el_loc")?;
    let length = radius - hub_rad;
    if !(length > 0.0) || hub_rad < 0.0 {
        return Err(err(
            None,
            format!("radius = {radius} m and hub_rad = {hub_rad} m: the flexible length radius − hub_rad must be positive"),
        ));
    }
    let (sec_file, sec_text) = section_file(&sec_name).map_err(|mut e| {
        e.problems.iter_mut().for_each(|p| p.message = format!("{} (section file named on {file} line {ln_sec})", p.message));
        e
    })?;
    let mut sv = Values::new(&sec_file, &sec_text, 1);
    let (ln_n, n_secs) = sv.int("n_secs")?;
    if !(2..=100_000).contains(&n_secs) {
        return Err(BladeFileError::single(&sec_file, Some(ln_n), format!("n_secs = {n_secs}: at least 2 stations are needed")));
    }
    let mut stations = Vec::with_capacity(n_secs as usize);
    let mut station_lines = Vec::new();
    for i in 0..n_secs as usize {
        let (ln, row) = sv.numbers(13, "section row")?;
        if row.len() < 13 {
            return Err(BladeFileError::single(&sec_file, Some(ln), format!("section row {}: 13 numbers expected", i + 1)));
        }
        station_lines.push(ln);
        let [sec_loc, str_tw, tw_iner, mass_den, flp_iner, edge_iner, flp_stff, edge_stff, tor_stff, axial_stff, cg_offst, sc_offst, tc_offst] =
            [row[0], row[1], row[2], row[3], row[4], row[5], row[6], row[7], row[8], row[9], row[10], row[11], row[12]];
        let (flp, edge) = (flp_iner * mult[1], edge_iner * mult[2]);
        let alpha = (str_tw - tw_iner).to_radians();
        let (sa, ca) = alpha.sin_cos();
        let ea = axial_stff * mult[6];
        let sc = -sc_offst * mult[8];
        let tc = -tc_offst * mult[9];
        stations.push(Station {
            point: Vector3::new(sec_loc * length, 0.0, 0.0),
            section: Section {
                mass: mass_den * mult[0],
                cg: [-cg_offst * mult[7], 0.0],
                m_xixi: edge * ca * ca + flp * sa * sa,
                m_etaeta: edge * sa * sa + flp * ca * ca,
                m_xieta: (edge - flp) * sa * ca,
                ea,
                ei_flap: flp_stff * mult[3],
                ei_lag: edge_stff * mult[4] - ea * (tc - sc) * (tc - sc),
                ei_flap_lag: 0.0,
                gj: tor_stff * mult[5],
                sc: [sc, 0.0],
                tc: [tc, 0.0],
                tension_torsion: 0.0,
                twist: -str_tw.to_radians(),
            },
        });
    }
    let first = stations[0].point.x / length;
    let last = stations[stations.len() - 1].point.x / length;
    if first.abs() > 1e-9 || (last - 1.0).abs() > 1e-9 {
        return Err(BladeFileError::single(
            &sec_file,
            Some(station_lines[0]),
            format!("sec_loc must run from 0 to 1 (normalised flexible span), got {first} … {last}"),
        ));
    }
    let mut point_masses = Vec::new();
    if tip_mass != 0.0 {
        point_masses.push(PointMass {
            s: length,
            mass: tip_mass,
            offset: Vector3::new(cm_axial, -cm_loc, 0.0),
            inertia: Matrix3::new(izz, -iyz, izx, -iyz, iyy, -ixy, izx, -ixy, ixx),
        });
    }
    let blade = Blade {
        name: first_line_title(text),
        stations,
        point_masses,
        rotor: Rotor {
            hub_radius: hub_rad,
            nominal_speed: rot_rpm * rpm_mult * std::f64::consts::PI / 30.0,
            precone: precone.to_radians(),
            pitch: -bl_thp.to_radians(),
        },
        root,
        discretisation: Discretisation::Boundaries(el_loc),
        damping: Damping::None,
        chord_reference: Vector3::y(),
        aero: crate::model::blade::AeroLayout::strips(super::toml_blade::DEFAULT_AERO_STATIONS, length, [0.0, 0.0]),
    };
    let mut viol = blade.validate();
    for x in &mut viol {
        x.field = bmodes_key(&x.field);
    }
    if !viol.is_empty() {
        // station problems belong to the section file, the rest to the main file
        let problems = viol
            .iter()
            .map(|x| match x.station {
                Some(i) => super::Problem { file: Some(sec_file.clone()), line: station_lines.get(i).copied(), message: x.to_string() },
                None => super::Problem { file: None, line: None, message: x.to_string() },
            })
            .collect();
        return Err(BladeFileError { file: file.to_string(), problems });
    }
    Ok(blade)
}

fn first_line_title(text: &str) -> String {
    text.lines().nth(1).map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).unwrap_or_else(|| "BModes blade".into())
}

/// The BModes name of a model field, for error messages.
fn bmodes_key(field: &str) -> String {
    let k = match field {
        "mass" => "mass_den",
        "m_xixi" => "edge_iner",
        "m_etaeta" => "flp_iner",
        "m_xixi + m_etaeta" => "flp_iner + edge_iner",
        "ea" => "axial_stff",
        "ei_flap" => "flp_stff",
        "ei_lag" => "edge_stff (less EA·(tc_offst − sc_offst)²)",
        "gj" => "tor_stff",
        "cg" => "cg_offst",
        "sc" => "sc_offst",
        "tc" => "tc_offst",
        "twist" => "str_tw",
        "point" => "sec_loc",
        "rotor.hub_radius" => "hub_rad",
        "rotor.nominal_speed" => "rot_rpm",
        "rotor.precone" => "precone",
        "rotor.pitch" => "bl_thp",
        "discretisation.boundaries" => "el_loc",
        o if o.starts_with("point_mass[0].") => return format!("tip mass ({})", &o["point_mass[0].".len()..]),
        o => o,
    };
    k.to_string()
}
