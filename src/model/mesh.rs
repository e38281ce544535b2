//! Discretised reference axis: nodes, straight two-node elements and their frames.
//!
//! Pitch is applied first: the whole blade turns about the root-frame x axis (the feathering
//! axis). The untwisted section frame (t, ĉ, n̂) is carried from element to element by the
//! minimal rotation that takes one tangent into the next (parallel transport), starting from
//! the chord reference projected onto the root normal plane. The structural twist then turns
//! the section about t, positive leading edge up.

use super::blade::{Blade, Discretisation, Section};
use super::element::{self, Mat12, GAUSS};
use nalgebra::{Matrix3, Rotation3, Vector3};

/// One straight element between two nodes.
#[derive(Clone, Debug)]
pub struct ElementGeom {
    /// Node indices.
    pub nodes: [usize; 2],
    /// Element length l (m).
    pub length: f64,
    /// Arc length of the two nodes along the original axis (m).
    pub s: [f64; 2],
    /// Untwisted frame: columns t (along the element), ĉ (chord reference), n̂ = t × ĉ.
    pub frame0: Matrix3<f64>,
    /// Position of node 0 in the root frame (m).
    pub origin: Vector3<f64>,
}

impl ElementGeom {
    /// Section frame at twist θ: columns (t, e₂, e₃).
    pub fn frame(&self, twist: f64) -> Matrix3<f64> {
        let (sn, cs) = twist.sin_cos();
        let t = self.frame0.column(0).into_owned();
        let c = self.frame0.column(1).into_owned();
        let n = self.frame0.column(2).into_owned();
        Matrix3::from_columns(&[t, cs * c + sn * n, -sn * c + cs * n])
    }
    /// Position at local coordinate σ ∈ [0, 1] (m).
    pub fn point(&self, sigma: f64) -> Vector3<f64> {
        self.origin + self.frame0.column(0) * (sigma * self.length)
    }
    /// Arc length along the original axis at σ (m).
    pub fn arc(&self, sigma: f64) -> f64 {
        self.s[0] + sigma * (self.s[1] - self.s[0])
    }
}

/// The discretised blade geometry.
#[derive(Clone, Debug)]
pub struct Mesh {
    pub nodes: Vec<Vector3<f64>>,
    pub node_s: Vec<f64>,
    pub elements: Vec<ElementGeom>,
    /// Arc length of each station (m).
    pub station_s: Vec<f64>,
    /// Sections at the stations.
    pub sections: Vec<Section>,
    /// Total arc length (m).
    pub length: f64,
}

impl Mesh {
    pub fn new(blade: &Blade) -> Mesh {
        let pitch = Rotation3::from_axis_angle(&Vector3::x_axis(), blade.rotor.pitch);
        let p0 = blade.stations[0].point;
        let pts: Vec<Vector3<f64>> = blade.stations.iter().map(|st| pitch * (st.point - p0)).collect();
        let station_s = blade.station_arc_lengths();
        let length = *station_s.last().unwrap_or(&0.0);
        let fractions: Vec<f64> = match &blade.discretisation {
            Discretisation::Uniform(n) => uniform_fractions(*n, &pts, &station_s),
            Discretisation::Boundaries(b) => b.clone(),
        };
        let node_s: Vec<f64> = fractions.iter().map(|f| f * length).collect();
        let nodes: Vec<Vector3<f64>> = node_s.iter().map(|&s| polyline_point(&pts, &station_s, s)).collect();
        let chord_ref = pitch * blade.chord_reference;
        let mut elements = Vec::with_capacity(nodes.len().saturating_sub(1));
        let mut prev: Option<Matrix3<f64>> = None;
        for e in 0..nodes.len().saturating_sub(1) {
            let d = nodes[e + 1] - nodes[e];
            let l = d.norm();
            let t = d / l;
            let frame0 = match prev {
                None => {
                    let c = (chord_ref - t * chord_ref.dot(&t)).normalize();
                    Matrix3::from_columns(&[t, c, t.cross(&c)])
                }
                Some(f) => {
                    // minimal rotation taking t₀ into t, applied to ĉ ⊥ t₀:
                    // R ĉ = ĉ − (t·ĉ) (t₀ + t) / (1 + t₀·t)  (t₀·t > 0 by validation)
                    let t0 = f.column(0).into_owned();
                    let c0 = f.column(1).into_owned();
                    let c = c0 - (t.dot(&c0) / (1.0 + t0.dot(&t))) * (t0 + t);
                    let c = (c - t * c.dot(&t)).normalize();
                    Matrix3::from_columns(&[t, c, t.cross(&c)])
                }
            };
            prev = Some(frame0);
            elements.push(ElementGeom { nodes: [e, e + 1], length: l, s: [node_s[e], node_s[e + 1]], frame0, origin: nodes[e] });
        }
        Mesh { nodes, node_s, elements, station_s, sections: blade.stations.iter().map(|s| s.section.clone()).collect(), length }
    }

    /// Section properties at arc length s, linearly interpolated between stations.
    pub fn section_at(&self, s: f64) -> Section {
        let ss = &self.station_s;
        let i = match ss.iter().position(|&x| x > s) {
            Some(0) => 0,
            Some(i) => i - 1,
            None => ss.len() - 2,
        }
        .min(ss.len() - 2);
        let t = ((s - ss[i]) / (ss[i + 1] - ss[i])).clamp(0.0, 1.0);
        Section::lerp(&self.sections[i], &self.sections[i + 1], t)
    }

    /// Element e's structural stiffness in its section frame at the mid twist (local DOFs,
    /// [`element::stiffness_local`] on its length) and that frame (columns t, e₂, e₃).
    pub fn element_stiffness(&self, e: usize) -> (Mat12, Matrix3<f64>) {
        let el = &self.elements[e];
        let mid = self.section_at(el.arc(0.5));
        let secs: [element::SectionStiffness; 4] = GAUSS.map(|(sig, _)| {
            let s = self.section_at(el.arc(sig));
            element::SectionStiffness {
                ea: s.ea,
                gj: s.gj,
                ei_flap: s.ei_flap,
                ei_lag: s.ei_lag,
                ei_flap_lag: s.ei_flap_lag,
                tc: [s.tc[0] - mid.sc[0], s.tc[1] - mid.sc[1]],
                delta: s.twist - mid.twist,
            }
        });
        (element::stiffness_local(el.length, &secs, mid.sc), el.frame(mid.twist))
    }

    /// Element containing arc length s and the local coordinate σ there.
    pub fn locate(&self, s: f64) -> (usize, f64) {
        let e = self.elements.iter().position(|el| s <= el.s[1]).unwrap_or(self.elements.len() - 1);
        let el = &self.elements[e];
        (e, ((s - el.s[0]) / (el.s[1] - el.s[0])).clamp(0.0, 1.0))
    }
}

fn polyline_point(pts: &[Vector3<f64>], s_pts: &[f64], s: f64) -> Vector3<f64> {
    let n = pts.len();
    let i = match s_pts.iter().position(|&x| x > s) {
        Some(0) => 0,
        Some(i) => i - 1,
        None => n - 2,
    }
    .min(n - 2);
    let t = ((s - s_pts[i]) / (s_pts[i + 1] - s_pts[i])).clamp(0.0, 1.0);
    pts[i] + (pts[i + 1] - pts[i]) * t
}

/// Kinks sharper than this (rad) become element boundaries.
pub const KINK_ANGLE: f64 = 1e-6;

/// Element boundaries for `n` elements of (nearly) equal length that never cut a kink of the
/// axis: each straight run between kinks gets elements in proportion to its length (at least
/// one), equal within the run.
fn uniform_fractions(n: usize, pts: &[Vector3<f64>], s: &[f64]) -> Vec<f64> {
    let len = s[s.len() - 1];
    let mut breaks = vec![0.0];
    for i in 1..pts.len() - 1 {
        let a = (pts[i] - pts[i - 1]).normalize();
        let b = (pts[i + 1] - pts[i]).normalize();
        if a.cross(&b).norm() > KINK_ANGLE {
            breaks.push(s[i]);
        }
    }
    breaks.push(len);
    let runs: Vec<f64> = breaks.windows(2).map(|w| w[1] - w[0]).collect();
    let mut counts: Vec<usize> = runs.iter().map(|r| ((n as f64 * r / len).round() as usize).max(1)).collect();
    // adjust to the requested total where possible, taking from / giving to the longest runs
    loop {
        let total: usize = counts.iter().sum();
        if total == n.max(runs.len()) {
            break;
        }
        let per = |k: usize, c: &[usize]| runs[k] / c[k] as f64;
        if total < n {
            let k = (0..runs.len()).max_by(|&a, &b| per(a, &counts).total_cmp(&per(b, &counts))).unwrap_or(0);
            counts[k] += 1;
        } else {
            let k = (0..runs.len()).filter(|&k| counts[k] > 1).min_by(|&a, &b| per(a, &counts).total_cmp(&per(b, &counts)));
            match k {
                Some(k) => counts[k] -= 1,
                None => break,
            }
        }
    }
    let mut f = vec![0.0];
    for (k, c) in counts.iter().enumerate() {
        for j in 1..=*c {
            f.push((breaks[k] + runs[k] * j as f64 / *c as f64) / len);
        }
    }
    f
}
