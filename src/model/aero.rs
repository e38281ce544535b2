//! Aerodynamic stations: projection of distributed loads onto the flexible DOFs, their root
//! resultants, and the motion of each station's load point.
//!
//! The host gives, at N stations, a force f_j (N/m) and a moment m_j (N·m/m) per length in the
//! root frame. Between stations they are interpolated linearly in arc length, and held
//! constant from the first station to the root and from the last to the tip. A force acts at
//! the station's load point u_e (e.g. the quarter chord), so with the complemented projection
//! Q_e = ∫ Ŝᵀ [f; u_e × f + m] dζ: a lift ahead of the axis twists the blade.

use super::blade::AeroLayout;
use super::element::{self, Mat6x12, GAUSS};
use super::ffr::FfrModel;
use super::section::{tilde, Projection};
use nalgebra::{Matrix3, SMatrix, Vector3};

/// One integration point of the load distribution.
#[derive(Clone, Debug)]
struct LoadPoint {
    map: [Option<usize>; 12],
    shape: Mat6x12,
    /// Undeformed load point r + u_e (root frame) (m).
    point: Vector3<f64>,
    /// Offset u_e (root frame) (m).
    offset: Vector3<f64>,
    /// Interpolation: (station, weight × quadrature weight) pairs.
    stations: [(usize, f64); 2],
}

/// Output rows for one station.
#[derive(Clone, Debug)]
struct StationRows {
    map: [Option<usize>; 12],
    /// Displacement of the load point: [I, −ũ_e] Ŝ (3 × 12).
    disp: SMatrix<f64, 3, 12>,
    /// Section rotation S_rot (3 × 12).
    rot: SMatrix<f64, 3, 12>,
}

/// Precomputed aero projection and outputs for a model.
#[derive(Clone, Debug)]
pub struct AeroModel {
    pub layout: AeroLayout,
    n: usize,
    /// B (n × 6N, column-major): Q_e = B [f₁; m₁; …; f_N; m_N].
    b: Vec<f64>,
    points: Vec<LoadPoint>,
    rows: Vec<StationRows>,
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
    pub fn new(model: &FfrModel, layout: &AeroLayout) -> AeroModel {
        let n = model.n;
        let ns = layout.stations.len();
        let proj = model.options.projection;
        let mut points = Vec::new();
        for (e, el) in model.mesh.elements.iter().enumerate() {
            // split the element at the stations inside it: the integrand is then polynomial
            let mut cuts = vec![el.s[0]];
            cuts.extend(layout.stations.iter().map(|x| x.s).filter(|&s| s > el.s[0] && s < el.s[1]));
            cuts.push(el.s[1]);
            let map = model.map(e);
            for w in cuts.windows(2) {
                for (g, gw) in GAUSS {
                    let s = w[0] + g * (w[1] - w[0]);
                    let sig = (s - el.s[0]) / (el.s[1] - el.s[0]);
                    let weight = gw * (w[1] - w[0]) / (el.s[1] - el.s[0]) * el.length;
                    let shape = element::shape_global(&element::shape_local(sig, el.length), &el.frame0);
                    let fr = el.frame(model.mesh.section_at(s).twist);
                    let o = offset_at(layout, s);
                    let offset = o[0] * fr.column(1) + o[1] * fr.column(2);
                    let h = hat(layout, s);
                    points.push(LoadPoint { map, shape, point: el.point(sig) + offset, offset, stations: [(h[0].0, h[0].1 * weight), (h[1].0, h[1].1 * weight)] });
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
                let (e, sig) = model.mesh.locate(st.s);
                let el = &model.mesh.elements[e];
                let shape = element::shape_global(&element::shape_local(sig, el.length), &el.frame0);
                let fr = el.frame(model.mesh.section_at(st.s).twist);
                let u = st.offset[0] * fr.column(1) + st.offset[1] * fr.column(2);
                let mut bm = SMatrix::<f64, 3, 6>::zeros();
                bm.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
                bm.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-tilde(&u)));
                StationRows { map: model.map(e), disp: bm * shape, rot: shape.fixed_view::<3, 12>(3, 0).into_owned() }
            })
            .collect();
        AeroModel { layout: layout.clone(), n, b, points, rows }
    }

    pub fn station_count(&self) -> usize {
        self.layout.stations.len()
    }

    /// The projection matrix B (n × 6N, column-major).
    pub fn matrix(&self) -> &[f64] {
        &self.b
    }

    /// q_e += B loads, loads = [f₁; m₁; …] (6N).
    pub fn add_projection(&self, loads: &[f64], q: &mut [f64]) {
        for (c, l) in loads.iter().enumerate() {
            if *l != 0.0 {
                let col = &self.b[c * self.n..(c + 1) * self.n];
                for (x, bc) in q.iter_mut().zip(col) {
                    *x += l * bc;
                }
            }
        }
    }

    /// Resultant force and moment about the root origin of the aero loads on the deformed
    /// blade (first order in q): Σ w [f; (p + d + θ × u_e) × f + m].
    pub fn resultant(&self, q: &[f64], loads: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
        let mut f_tot = Vector3::zeros();
        let mut m_tot = Vector3::zeros();
        for p in &self.points {
            let mut f = Vector3::zeros();
            let mut m = Vector3::zeros();
            for (j, w) in p.stations {
                f += w * Vector3::new(loads[6 * j], loads[6 * j + 1], loads[6 * j + 2]);
                m += w * Vector3::new(loads[6 * j + 3], loads[6 * j + 4], loads[6 * j + 5]);
            }
            if f == Vector3::zeros() && m == Vector3::zeros() {
                continue;
            }
            let mut x = nalgebra::Vector6::zeros();
            for a in 0..12 {
                if let Some(i) = p.map[a] {
                    x += p.shape.column(a) * q[i];
                }
            }
            let d = Vector3::new(x[0], x[1], x[2]);
            let th = Vector3::new(x[3], x[4], x[5]);
            f_tot += f;
            m_tot += (p.point + d + th.cross(&p.offset)).cross(&f) + m;
        }
        (f_tot, m_tot)
    }

    /// The resultant as maps per station j: Σ wⱼ of its interpolation weights, Σ wⱼ P of
    /// the load points, and the 3 × n map Σ wⱼ (d + θ × u_e) of their displacement, so that
    /// force = Σⱼ wⱼ fⱼ and moment = Σⱼ (Pⱼ + Uⱼ q) × fⱼ + wⱼ mⱼ, exactly [`Self::resultant`].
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
    /// 3j..3j+3 of each), as [`Self::station_motion`].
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

    /// Displacement (m), velocity (m/s) and rotation (rad) of station j's load point, root frame.
    pub fn station_motion(&self, j: usize, q: &[f64], qd: &[f64]) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let r = &self.rows[j];
        let (mut d, mut v, mut th) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
        for a in 0..12 {
            if let Some(i) = r.map[a] {
                d += r.disp.column(a) * q[i];
                v += r.disp.column(a) * qd[i];
                th += r.rot.column(a) * q[i];
            }
        }
        (d, v, th)
    }
}
