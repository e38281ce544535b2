//! The outputs of the time integration (root loads, tip motion, motion of every aero
//! station) as precomputed linear maps of the integrator's own coordinates.
//!
//! Summing the inertial resultant over every mass sample and the aero resultant over every
//! load point costs far more than a time step of the modal form. Both are, to the first order
//! in the deformation that the model keeps, linear in (q, q̇, q̈) with coefficients linear in
//! the hub motion and the station loads ([`crate::model::resultants::InertialMaps`],
//! [`crate::model::loads::AeroModel::resultant_maps`]); the motion outputs are linear in q and q̇.
//! The maps are built once for nodal coordinates and, in modal form, multiplied by Φ, so an
//! evaluation costs a few dot products of the coordinate length and never rebuilds q = Φη.

use super::signals::{Outputs, StationLoads};
use crate::linalg::{dot, project_rows};
use crate::model::hub::N_FIELD_BASIS;
use crate::model::reference::compose;
use crate::model::resultants::InertialMaps;
use crate::model::{FfrModel, HubMotion};
use nalgebra::{Matrix3, Vector3};

#[derive(Clone, Debug)]
pub struct OutputMap {
    /// Number of coordinates (columns of every map).
    m: usize,
    stations: usize,
    zeroth: [[f64; 6]; N_FIELD_BASIS],
    inertial_q: Vec<f64>,
    inertial_qd: Vec<f64>,
    inertial_qdd: Vec<f64>,
    aero_weight: Vec<f64>,
    aero_point: Vec<Vector3<f64>>,
    aero_disp: Vec<f64>,
    tip: Vec<f64>,
    station_disp: Vec<f64>,
    station_rot: Vec<f64>,
    /// A deflected reference's own displacement and rotation of the tip and of each station,
    /// which the motion outputs add to the elastic motion about it (they are measured from the
    /// undeformed blade); None for the undeformed reference.
    reference: Option<ReferenceOffsets>,
}

#[derive(Clone, Debug)]
struct ReferenceOffsets {
    tip: (Vector3<f64>, Matrix3<f64>),
    stations: Vec<(Vector3<f64>, Matrix3<f64>)>,
}

impl OutputMap {
    /// Maps of the nodal coordinates q (length n), for the model's aero stations.
    pub fn new(model: &FfrModel) -> OutputMap {
        let n = model.n;
        let aero = &model.aero;
        let inertial = InertialMaps::new(model);
        let (aero_weight, aero_point, aero_disp) = aero.resultant_maps();
        let (station_disp, station_rot) = aero.motion_maps();
        let tipnode = model.mesh.nodes.len() - 1;
        let mut tip = vec![0.0; 6 * n];
        for d in 0..6 {
            if let Some(i) = model.dof[6 * tipnode + d] {
                tip[d * n + i] = 1.0;
            }
        }
        OutputMap {
            m: n,
            stations: aero.station_count(),
            zeroth: inertial.zeroth,
            inertial_q: inertial.q,
            inertial_qd: inertial.qd,
            inertial_qdd: inertial.qdd,
            aero_weight,
            aero_point,
            aero_disp,
            tip,
            station_disp,
            station_rot,
            reference: model.reference.as_ref().map(|r| ReferenceOffsets { tip: r.tip, stations: r.stations.clone() }),
        }
    }

    /// The same maps for modal coordinates η with q = Φη, Φ (n × m) stored column by column.
    pub fn projected(&self, phi: &[f64], m: usize) -> OutputMap {
        let n = self.m;
        let p = |rows: &[f64]| project_rows(rows, n, phi, m);
        OutputMap {
            m,
            stations: self.stations,
            zeroth: self.zeroth,
            inertial_q: p(&self.inertial_q),
            inertial_qd: p(&self.inertial_qd),
            inertial_qdd: p(&self.inertial_qdd),
            aero_weight: self.aero_weight.clone(),
            aero_point: self.aero_point.clone(),
            aero_disp: p(&self.aero_disp),
            tip: p(&self.tip),
            station_disp: p(&self.station_disp),
            station_rot: p(&self.station_rot),
            reference: self.reference.clone(),
        }
    }

    /// The root force and moment (root frame, about the root origin) for the field
    /// coefficients `c` and angular velocity `omega` of a hub motion, the station loads and
    /// the coordinates x, ẋ, ẍ: external minus inertial resultant. Linear in (c, ω, loads, ẍ)
    /// jointly at fixed (x, ẋ), so the same function of their changes is its exact tangent.
    pub fn root_loads<L: StationLoads + ?Sized>(
        &self,
        c: &[f64; N_FIELD_BASIS],
        omega: &Vector3<f64>,
        loads: &L,
        x: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> (Vector3<f64>, Vector3<f64>) {
        let m = self.m;
        let row = |maps: &[f64], r: usize, y: &[f64]| dot(&maps[r * m..(r + 1) * m], y);
        let vec3 = |maps: &[f64], r0: usize, y: &[f64]| Vector3::new(row(maps, r0, y), row(maps, r0 + 1, y), row(maps, r0 + 2, y));
        // inertial resultant [force; moment]
        let mut inertial = [0.0; 6];
        for (b, cb) in c.iter().enumerate() {
            if *cb != 0.0 {
                for (r, acc) in inertial.iter_mut().enumerate() {
                    *acc += cb * (self.zeroth[b][r] + row(&self.inertial_q, 6 * b + r, x));
                }
            }
        }
        for k in 0..3 {
            let wk = omega[k];
            if wk != 0.0 {
                for (r, acc) in inertial.iter_mut().enumerate() {
                    *acc += wk * row(&self.inertial_qd, 6 * k + r, v);
                }
            }
        }
        for (r, acc) in inertial.iter_mut().enumerate() {
            *acc += row(&self.inertial_qdd, r, a);
        }
        // aero resultant
        let (mut fe, mut me) = (Vector3::zeros(), Vector3::zeros());
        for j in 0..self.stations {
            let (f, mj) = loads.station(j);
            if f == Vector3::zeros() && mj == Vector3::zeros() {
                continue;
            }
            let w = self.aero_weight[j];
            fe += w * f;
            me += (self.aero_point[j] + vec3(&self.aero_disp, 3 * j, x)).cross(&f) + w * mj;
        }
        (fe - Vector3::new(inertial[0], inertial[1], inertial[2]), me - Vector3::new(inertial[3], inertial[4], inertial[5]))
    }

    /// Evaluates every output for the hub motion, the station loads and the coordinates
    /// x, ẋ, ẍ (no allocation).
    pub fn evaluate<L: StationLoads + ?Sized>(&self, motion: &HubMotion, loads: &L, x: &[f64], v: &[f64], a: &[f64], out: &mut Outputs) {
        let m = self.m;
        let row = |maps: &[f64], r: usize, y: &[f64]| dot(&maps[r * m..(r + 1) * m], y);
        let vec3 = |maps: &[f64], r0: usize, y: &[f64]| Vector3::new(row(maps, r0, y), row(maps, r0 + 1, y), row(maps, r0 + 2, y));
        (out.root_force, out.root_moment) = self.root_loads(&motion.field().coefficients(), &motion.omega, loads, x, v, a);
        out.tip_disp = vec3(&self.tip, 0, x);
        out.tip_rot = vec3(&self.tip, 3, x);
        for j in 0..self.stations {
            out.aero_disp[j] = vec3(&self.station_disp, 3 * j, x);
            out.aero_vel[j] = vec3(&self.station_disp, 3 * j, v);
            out.aero_rot[j] = vec3(&self.station_rot, 3 * j, x);
        }
        if let Some(r) = &self.reference {
            (out.tip_disp, out.tip_rot) = compose(&r.tip, out.tip_disp, out.tip_rot);
            for (j, s) in r.stations.iter().enumerate() {
                (out.aero_disp[j], out.aero_rot[j]) = compose(s, out.aero_disp[j], out.aero_rot[j]);
            }
        }
    }
}
