//! Whether the linearisation about the model's reference can vouch for a deformation
//! (docs/theory.md §10.3).
//!
//! The model is linear in the deformation about the configuration it is built on: the steady
//! stress resultants of its geometric stiffness and its Coriolis and centrifugal couplings are
//! those of that shape. What a deformation changes in them is the geometry that makes the
//! loads: the height of the blade above the rotor plane (the coning, whose centrifugal lever
//! arms give the flap moment resultants) and its in-plane angle from the radial line (the
//! sweep). So the check measures the elastic change of the axis's out-of-plane and in-plane
//! slopes against the reference's own slopes, not against fixed fractions of the length: a
//! 3° precone that the centrifugal load flattens by 3° changes its flap resultants by an order
//! of magnitude, while the same slope on a straight blade changes them by little. Where the
//! reference has no cone or sweep the slopes are measured against [`ANGLE_FLOOR`]. The
//! largest rotation and the foreshortening of the bent axis are checked in absolute terms.

use super::ffr::FfrModel;
use nalgebra::Vector3;

/// An elastic slope change above this fraction of the reference's slope (or of the floor)
/// is outside what the linearisation vouches for. Calibrated against the geometrically
/// exact beam (docs/theory.md §10.3, the coned blade at lift fractions 1, ¾, ½, 0): at 0.25
/// the undeformed reference's in-plane 1/rev loads are within 2 % and its small flap-side
/// ones within 50 %; at 0.5 they are 5–16 % and 2–3 times off.
pub const SLOPE_RATIO_LIMIT: f64 = 0.25;
/// The slope (rad) the ratios are taken against where the reference's own is smaller.
pub const ANGLE_FLOOR: f64 = 0.05;
/// Largest section rotation (rad).
pub const ROTATION_LIMIT: f64 = 0.1;
/// Largest foreshortening ½∫|θ × t|² ds of the bent axis, as a fraction of its length.
pub const FORESHORTENING_LIMIT: f64 = 0.005;

/// The measures of a deformation q about the model's reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearisationCheck {
    /// Largest elastic change of the out-of-plane slope over the reference's largest
    /// out-of-plane slope (the coning), or over [`ANGLE_FLOOR`].
    pub flap_ratio: f64,
    /// The same for the in-plane slope and the sweep.
    pub lag_ratio: f64,
    /// Largest section rotation (rad).
    pub rotation: f64,
    /// Foreshortening of the axis over its length.
    pub foreshortening: f64,
    /// The reference's largest coning and sweep angles (rad).
    pub coning: f64,
    pub sweep: f64,
}

impl LinearisationCheck {
    /// The measures of q (free DOFs) about `model`'s reference; `axis` is the shaft axis in
    /// the root frame (the rotor plane's normal).
    pub fn new(model: &FfrModel, axis: &Vector3<f64>, q: &[f64]) -> LinearisationCheck {
        let z = axis.try_normalize(1e-300).unwrap_or_else(Vector3::z);
        let mesh = &model.mesh;
        // the radial direction in the rotor plane: the root frame's x projected on it
        let radial = (Vector3::x() - z * z.x).try_normalize(1e-12).unwrap_or_else(Vector3::x);
        let (mut coning, mut sweep, mut d_flap, mut d_lag, mut rotation, mut fore) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64, 0.0);
        for el in &mesh.elements {
            let t = el.frame0.column(0).into_owned();
            let tp = t - z * t.dot(&z);
            coning = coning.max(t.dot(&z).clamp(-1.0, 1.0).asin().abs());
            sweep = sweep.max(radial.cross(&tp).dot(&z).atan2(radial.dot(&tp)).abs());
            let lateral = z.cross(&tp).try_normalize(1e-12).unwrap_or_else(Vector3::y);
            let mut sq = 0.0;
            for k in el.nodes {
                let (_, th) = model.node_motion(q, k);
                let dt = th.cross(&t);
                d_flap = d_flap.max(dt.dot(&z).abs());
                d_lag = d_lag.max(dt.dot(&lateral).abs());
                rotation = rotation.max(th.norm());
                sq += 0.5 * dt.norm_squared();
            }
            fore += 0.5 * el.length * sq;
        }
        LinearisationCheck {
            flap_ratio: d_flap / coning.max(ANGLE_FLOOR),
            lag_ratio: d_lag / sweep.max(ANGLE_FLOOR),
            rotation,
            foreshortening: fore / mesh.length,
            coning,
            sweep,
        }
    }

    /// Whether any measure is beyond its limit.
    pub fn exceeded(&self) -> bool {
        self.flap_ratio > SLOPE_RATIO_LIMIT
            || self.lag_ratio > SLOPE_RATIO_LIMIT
            || self.rotation > ROTATION_LIMIT
            || self.foreshortening > FORESHORTENING_LIMIT
    }

    /// The measures and their limits, for a warning.
    pub fn describe(&self) -> String {
        format!(
            "elastic flap slope {:.2} × the coning (limit {SLOPE_RATIO_LIMIT}; coning {:.2}°, floor {:.1}°), lag slope {:.2} × the sweep (limit {SLOPE_RATIO_LIMIT}; sweep {:.2}°), largest rotation {:.2}° (limit {:.1}°), foreshortening {:.2} % of the length (limit {:.1} %)",
            self.flap_ratio,
            self.coning.to_degrees(),
            ANGLE_FLOOR.to_degrees(),
            self.lag_ratio,
            self.sweep.to_degrees(),
            self.rotation.to_degrees(),
            ROTATION_LIMIT.to_degrees(),
            100.0 * self.foreshortening,
            100.0 * FORESHORTENING_LIMIT
        )
    }
}
