//! The aero stations' loads: the projection of their distributed loads onto the flexible
//! DOFs, their root resultant as maps, the motion of each station's load point as maps, and
//! the geometric stiffness of the loads' steady stress. The model builds its [`AeroModel`]
//! from the blade's `[aero]` layout (point and distributed loads given as functions are
//! `FfrModel::point_load` and `distributed_load`).
//!
//! The host gives, at N stations, a force f_j (N/m) and a moment m_j (N·m/m) per length in the
//! root frame. Between stations they are interpolated linearly in arc length, and held
//! constant from the first station to the root and from the last to the tip. A force acts at
//! the station's load point u_e (e.g. the quarter chord), so with the complemented projection
//! Q_e = ∫ Ŝᵀ [f; u_e × f + m] dζ: a lift ahead of the axis twists the blade.

use super::blade::AeroLayout;
use super::dofs::{scatter, Assembly};
use super::element::{self, Mat6x12, GAUSS};
use super::geometric::{elastic_offset, UnitResultants};
use super::section::Projection;
use crate::linalg::{tilde, Band};
use nalgebra::{Matrix3, SMatrix, Vector3};

/// One integration point of the load distribution.
#[derive(Clone, Debug)]
pub(crate) struct LoadPoint {
    pub(crate) map: [Option<usize>; 12],
    pub(crate) shape: Mat6x12,
    /// Undeformed load point r + u_e (root frame) (m).
    pub(crate) point: Vector3<f64>,
    /// Offset u_e (root frame) (m).
    pub(crate) offset: Vector3<f64>,
    /// Interpolation: (station, weight × quadrature weight) pairs.
    pub(crate) stations: [(usize, f64); 2],
    /// Element of the point.
    pub(crate) element: usize,
}

/// Output rows for one station.
#[derive(Clone, Debug)]
pub(crate) struct StationRows {
    pub(crate) map: [Option<usize>; 12],
    /// Displacement of the load point: [I, −ũ_e] Ŝ (3 × 12).
    pub(crate) disp: SMatrix<f64, 3, 12>,
    /// Section rotation S_rot (3 × 12).
    pub(crate) rot: SMatrix<f64, 3, 12>,
    /// The undeformed load point and section axes, root frame.
    pub(crate) frame: StationFrame,
}

/// Where a station's load point is and how its section is turned before deformation, in
/// the root frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StationFrame {
    /// Load point r + u_e (m).
    pub point: Vector3<f64>,
    /// Section axes as columns: tangent to the reference axis, chordwise toward the leading
    /// edge, flapwise normal (built-in twist included).
    pub axes: Matrix3<f64>,
}

/// Load points of part of an element: (station, interpolation × quadrature weight, point).
type StationPoints = Vec<(usize, f64, Vector3<f64>)>;

/// Precomputed aero projection and outputs for a model.
#[derive(Clone, Debug)]
pub struct AeroModel {
    pub layout: AeroLayout,
    n: usize,
    /// B (n × 6N, column-major): Q_e = B [f₁; m₁; …; f_N; m_N].
    b: Vec<f64>,
    pub(crate) points: Vec<LoadPoint>,
    pub(crate) rows: Vec<StationRows>,
}

fn hat(layout: &AeroLayout, s: f64) -> [(usize, f64); 2] {
    let st = &layout.stations;
    let n = st.len();
    if s <= st[0].s {
        return [(0, 1.0), (0, 0.0)];
    }
    if s >= st[n - 1].s {
        return [(n - 1, 1.0), (n - 1, 0.0)];
    }
    let j = st.iter().position(|x| x.s > s).unwrap_or(n - 1).max(1) - 1;
    let t = (s - st[j].s) / (st[j + 1].s - st[j].s);
    [(j, 1.0 - t), (j + 1, t)]
}

fn offset_at(layout: &AeroLayout, s: f64) -> [f64; 2] {
    let h = hat(layout, s);
    let o = |k: usize| h[0].1 * layout.stations[h[0].0].offset[k] + h[1].1 * layout.stations[h[1].0].offset[k];
    [o(0), o(1)]
}

impl AeroModel {
    /// The projection and output rows of the stations of `layout` on the model's mesh and
    /// free DOFs (built by [`super::ffr::FfrModel::new`]).
    pub fn new(asm: &Assembly<'_>, layout: &AeroLayout) -> AeroModel {
        let n = asm.n;
        let ns = layout.stations.len();
        let proj = asm.projection;
        let mut points = Vec::new();
        for (e, el) in asm.mesh.elements.iter().enumerate() {
            // split the element at the stations inside it: the integrand is then polynomial
            let mut cuts = vec![el.s[0]];
            cuts.extend(layout.stations.iter().map(|x| x.s).filter(|&s| s > el.s[0] && s < el.s[1]));
            cuts.push(el.s[1]);
            let map = asm.map(e);
            for w in cuts.windows(2) {
                for (g, gw) in GAUSS {
                    let s = w[0] + g * (w[1] - w[0]);
                    let sig = (s - el.s[0]) / (el.s[1] - el.s[0]);
                    let weight = gw * (w[1] - w[0]) / (el.s[1] - el.s[0]) * el.length;
                    let shape = element::shape_global(&element::shape_local(sig, el.length), &el.frame0);
                    let fr = el.frame(asm.mesh.section_at(s).twist);
                    let o = offset_at(layout, s);
                    let offset = o[0] * fr.column(1) + o[1] * fr.column(2);
                    let h = hat(layout, s);
                    points.push(LoadPoint {
                        map,
                        shape,
                        point: el.point(sig) + offset,
                        offset,
                        stations: [(h[0].0, h[0].1 * weight), (h[1].0, h[1].1 * weight)],
                        element: e,
                    });
                }
            }
        }
        let mut b = vec![0.0; n * 6 * ns];
        for p in &points {
            let arm = if proj == Projection::Complemented { tilde(&p.offset) } else { Matrix3::zeros() };
            // Ŝᵀ [I; ũ_e] for forces, Ŝᵀ [0; I] for moments
            let mut bf = SMatrix::<f64, 6, 3>::zeros();
            bf.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
            bf.fixed_view_mut::<3, 3>(3, 0).copy_from(&arm);
            let mut bm = SMatrix::<f64, 6, 3>::zeros();
            bm.fixed_view_mut::<3, 3>(3, 0).copy_from(&Matrix3::identity());
            let cf = p.shape.transpose() * bf;
            let cm = p.shape.transpose() * bm;
            for (j, wj) in p.stations {
                if wj == 0.0 {
                    continue;
                }
                for a in 0..12 {
                    let Some(i) = p.map[a] else { continue };
                    for k in 0..3 {
                        b[(6 * j + k) * n + i] += wj * cf[(a, k)];
                        b[(6 * j + 3 + k) * n + i] += wj * cm[(a, k)];
                    }
                }
            }
        }
        let rows = layout
            .stations
            .iter()
            .map(|st| {
                let (e, sig) = asm.mesh.locate(st.s);
                let el = &asm.mesh.elements[e];
                let shape = element::shape_global(&element::shape_local(sig, el.length), &el.frame0);
                let fr = el.frame(asm.mesh.section_at(st.s).twist);
                let u = st.offset[0] * fr.column(1) + st.offset[1] * fr.column(2);
                let mut bm = SMatrix::<f64, 3, 6>::zeros();
                bm.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
                bm.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-tilde(&u)));
                let frame = StationFrame { point: el.point(sig) + u, axes: fr };
                StationRows { map: asm.map(e), disp: bm * shape, rot: shape.fixed_view::<3, 12>(3, 0).into_owned(), frame }
            })
            .collect();
        AeroModel { layout: layout.clone(), n, b, points, rows }
    }

    pub fn station_count(&self) -> usize {
        self.layout.stations.len()
    }

    /// The undeformed load point and section axes of station j.
    pub fn station_frame(&self, j: usize) -> StationFrame {
        self.rows[j].frame
    }

    /// Replaces the stations' undeformed frames: a model built on a deflected reference
    /// gives those of the undeformed blade, from which its outputs are measured.
    pub(crate) fn set_station_frames(&mut self, frames: Vec<StationFrame>) {
        for (row, f) in self.rows.iter_mut().zip(frames) {
            row.frame = f;
        }
    }

    /// The projection matrix B (n × 6N, column-major).
    pub fn matrix(&self) -> &[f64] {
        &self.b
    }

    /// The generalised load B l of packed station loads l (6 per station, root frame).
    pub fn project(&self, loads: &[f64]) -> Vec<f64> {
        let mut q = vec![0.0; self.n];
        crate::linalg::add_columns(&mut q, &self.b, loads.iter().copied());
        q
    }

    /// The resultant as maps per station j: Σ wⱼ of its interpolation weights, Σ wⱼ P of
    /// the load points, and the 3 × n map Σ wⱼ (d + θ × u_e) of their displacement, so that
    /// force = Σⱼ wⱼ fⱼ and moment = Σⱼ (Pⱼ + Uⱼ q) × fⱼ + wⱼ mⱼ, exactly the summation
    /// [`super::oracle::aero_resultant`].
    pub fn resultant_maps(&self) -> (Vec<f64>, Vec<Vector3<f64>>, Vec<f64>) {
        let (n, ns) = (self.n, self.station_count());
        let (mut w, mut pw, mut u) = (vec![0.0; ns], vec![Vector3::zeros(); ns], vec![0.0; ns * 3 * n]);
        for p in &self.points {
            // d + θ × u_e = [I, −ũ_e] x
            let mut du = SMatrix::<f64, 3, 6>::zeros();
            du.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
            du.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-tilde(&p.offset)));
            let rows = du * p.shape;
            for (j, wj) in p.stations {
                if wj == 0.0 {
                    continue;
                }
                w[j] += wj;
                pw[j] += wj * p.point;
                for a in 0..12 {
                    let Some(i) = p.map[a] else { continue };
                    for k in 0..3 {
                        u[(3 * j + k) * n + i] += wj * rows[(k, a)];
                    }
                }
            }
        }
        (w, pw, u)
    }

    /// Per station j, the 3 × n maps of its load point's displacement and rotation (rows
    /// 3j..3j+3 of each), as [`super::oracle::station_motion`].
    pub fn motion_maps(&self) -> (Vec<f64>, Vec<f64>) {
        let (n, ns) = (self.n, self.station_count());
        let (mut d, mut r) = (vec![0.0; ns * 3 * n], vec![0.0; ns * 3 * n]);
        for (j, row) in self.rows.iter().enumerate() {
            for a in 0..12 {
                let Some(i) = row.map[a] else { continue };
                for k in 0..3 {
                    d[(3 * j + k) * n + i] += row.disp[(k, a)];
                    r[(3 * j + k) * n + i] += row.rot[(k, a)];
                }
            }
        }
        (d, r)
    }

    /// The geometric stiffness of the steady stress the station loads put on the blade, one
    /// band matrix per packed load value (6 per station: force, moment per length; the
    /// stiffness is linear in them): the stress resultants of a unit load of station j, exact
    /// outboard sums over the load points at their offsets, through the element matrices of
    /// unit resultants the body-force fields use too (`unit`, with the resultant components of
    /// the model's choice); and, with the complemented projection, K_θ of a force at the offset
    /// load point (the point turns with the section). The model's `inv.k_load`, built with it.
    pub(crate) fn load_stiffness(&self, asm: &Assembly<'_>, unit: &UnitResultants) -> Vec<Band> {
        let mesh = asm.mesh;
        let ne = mesh.elements.len();
        let ns = self.station_count();
        let complemented = asm.projection == Projection::Complemented;
        let mut out = Vec::with_capacity(6 * ns);
        let mut by_element: Vec<Vec<usize>> = vec![Vec::new(); ne];
        for (i, p) in self.points.iter().enumerate() {
            by_element[p.element].push(i);
        }
        // per element and σ_g, the load points of its own part outboard of σ_g, integrated
        // exactly (split at the stations, 4 Gauss points per piece): (station, weight, point)
        let own_parts: Vec<[StationPoints; 4]> = mesh
            .elements
            .iter()
            .map(|el| {
                GAUSS.map(|(sigma, _)| {
                    let s0 = el.arc(sigma);
                    let mut cuts = vec![s0];
                    cuts.extend(self.layout.stations.iter().map(|x| x.s).filter(|&s| s > s0 && s < el.s[1]));
                    cuts.push(el.s[1]);
                    let mut list = Vec::new();
                    for piece in cuts.windows(2) {
                        for (gs, gw) in GAUSS {
                            let s = piece[0] + gs * (piece[1] - piece[0]);
                            let sig = (s - el.s[0]) / (el.s[1] - el.s[0]);
                            let fr = el.frame(mesh.section_at(s).twist);
                            let o = offset_at(&self.layout, s);
                            let point = el.point(sig) + o[0] * fr.column(1) + o[1] * fr.column(2);
                            let w = gw * (piece[1] - piece[0]) / (el.s[1] - el.s[0]) * el.length;
                            for (st, h) in hat(&self.layout, s) {
                                if h != 0.0 {
                                    list.push((st, h * w, point));
                                }
                            }
                        }
                    }
                    list
                })
            })
            .collect();
        for j in 0..ns {
            // per element, Σ w and Σ w P of station j's load points, then the suffix sums
            let weight = |p: &LoadPoint| p.stations.iter().filter(|(st, _)| *st == j).map(|(_, w)| *w).sum::<f64>();
            let mut suffix = vec![(0.0, Vector3::zeros()); ne + 1];
            for e in (0..ne).rev() {
                let (mut w, mut wp) = suffix[e + 1];
                for &i in &by_element[e] {
                    let p = &self.points[i];
                    let pw = weight(p);
                    w += pw;
                    wp += pw * p.point;
                }
                suffix[e] = (w, wp);
            }
            // the element's own part outboard of each σ_g for station j
            let own: Vec<[(f64, Vector3<f64>); 4]> = own_parts
                .iter()
                .map(|parts| {
                    parts.each_ref().map(|list| {
                        list.iter()
                            .filter(|(st, _, _)| *st == j)
                            .fold((0.0, Vector3::zeros()), |(w, wp), (_, pw, p)| (w + *pw, wp + *pw * p))
                    })
                })
                .collect();
            for c in 0..6 {
                let mut k = asm.band();
                let dir = Vector3::ith(c % 3, 1.0);
                for e in 0..ne {
                    let mut kg = unit.element(mesh, e, |g| {
                        let (mut w, mut wp) = suffix[e + 1];
                        let (ow, owp) = own[e][g];
                        w += ow;
                        wp += owp;
                        if c < 3 {
                            (w * dir, wp.cross(&dir))
                        } else {
                            (Vector3::zeros(), w * dir)
                        }
                    });
                    if complemented && c < 3 {
                        let elastic = elastic_offset(mesh, e);
                        for &i in &by_element[e] {
                            let p = &self.points[i];
                            let pw = weight(p);
                            if pw != 0.0 {
                                // ½ θᵀ [(f·u) I − sym(f uᵀ)] θ of the force f at offset u
                                // from the elastic line
                                let u = p.offset - elastic;
                                let fu = dir * u.transpose();
                                let kt = dir.dot(&u) * Matrix3::identity() - 0.5 * (fu + fu.transpose());
                                let sr = p.shape.fixed_view::<3, 12>(3, 0).into_owned();
                                kg += pw * sr.transpose() * kt * sr;
                            }
                        }
                    }
                    scatter(&mut k, &asm.map(e), &kg);
                }
                out.push(k);
            }
        }
        out
    }
}
