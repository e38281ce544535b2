//! When the iteration matrix must be factorised again: the drift of the motion and loads
//! since the last factorisation, measured by how much it moves the matrix.
//!
//! The integrator forms K, C and f exactly at every internal step, so its residual is exact,
//! but solves with S₀, the iteration matrix of the motion and loads it last factorised. In
//! increment form (a⁺ = a + S₀⁻¹ R(a)) the balance that step leaves unsatisfied is δS Δa, with
//! δS = S − S₀ and Δa the step's change of acceleration: relative to Δa (in the norm of the
//! estimates below) at most ρ = Σₚ |δcₚ| νₚ, the coefficients' changes δcₚ weighted by each
//! piece's sensitivity νₚ ≈ ‖S₀⁻¹ sₚ Xₚ‖ (Xₚ a piece of K or G, sₚ its weight in S:
//! (1 − α_f) β h² for K, (1 − α_f) γ h for G). The matrix is factorised again when ρ exceeds
//! the tolerance; a tolerance of 0 factorises at every change of K or C, which was the only
//! behaviour before (`Core::stale` decides that case itself; docs/theory.md §9.3).
//!
//! The sensitivities are estimated once, by power iteration at h = h_max: each grows with h
//! for the modes the step resolves (sₚ ∝ h or h² against M), so they bound those at the
//! shorter steps a communication step may be cut into.

use crate::model::hub::N_FIELD_BASIS;
use nalgebra::Vector3;

/// The drift tolerance used unless a simulation sets its own ([`super::Simulator::set_refactor_tolerance`]):
/// chosen by measurement, docs/theory.md §9.3.
pub const DEFAULT_REFACTOR_TOLERANCE: f64 = 1e-3;

/// Power iterations per sensitivity.
pub const POWER_ITERATIONS: usize = 8;

/// The state S was factorised at and the sensitivities of its pieces.
#[derive(Clone, Debug)]
pub struct Drift {
    /// h of the current factorisation (None: none valid).
    pub h: Option<f64>,
    coef: [f64; N_FIELD_BASIS],
    omega: Vector3<f64>,
    loads: Vec<f64>,
    /// νₚ for the field pieces and the gyroscopic pieces (None: not yet estimated).
    pub sensitivity: Option<Sensitivity>,
}

/// νₚ per piece of the motion ([`Drift`]).
#[derive(Clone, Debug)]
pub struct Sensitivity {
    pub field: [f64; N_FIELD_BASIS],
    pub gyroscopic: [f64; 3],
}

impl Drift {
    /// For `loads` packed load values that move K (0 where K does not depend on the loads).
    pub fn new(loads: usize) -> Drift {
        Drift { h: None, coef: [0.0; N_FIELD_BASIS], omega: Vector3::zeros(), loads: vec![0.0; loads], sensitivity: None }
    }

    /// S was factorised for step h at these coefficients, ω and loads.
    pub fn record(&mut self, h: f64, coef: &[f64; N_FIELD_BASIS], omega: &Vector3<f64>, loads: &[f64]) {
        self.h = Some(h);
        self.coef = *coef;
        self.omega = *omega;
        self.loads.copy_from_slice(loads);
    }

    /// ρ of the current coefficients, ω and loads against those of the factorisation (∞
    /// without sensitivities).
    pub fn measure(&self, coef: &[f64; N_FIELD_BASIS], omega: &Vector3<f64>, loads: &[f64]) -> f64 {
        let Some(nu) = &self.sensitivity else {
            return f64::INFINITY;
        };
        // the station loads are held over a communication step, at whose start S is made
        // current: a change within one (inputs interpolated over the step) factorises again
        if loads != &self.loads[..] {
            return f64::INFINITY;
        }
        let weigh = |a: &[f64], b: &[f64], w: &[f64]| -> f64 { a.iter().zip(b).zip(w).map(|((x, y), w)| (x - y).abs() * w).sum() };
        weigh(coef, &self.coef, &nu.field) + weigh(omega.as_slice(), self.omega.as_slice(), &nu.gyroscopic)
    }

    /// Whether S must be factorised for step h at these inputs: none valid, another h, or ρ
    /// above `tolerance` (not finite included).
    pub fn stale(&self, h: f64, tolerance: f64, coef: &[f64; N_FIELD_BASIS], omega: &Vector3<f64>, loads: &[f64]) -> bool {
        self.h != Some(h) || !(self.measure(coef, omega, loads) <= tolerance)
    }
}

/// |λ|max of the operator `apply` (y ← A y in place, with `work` as scratch) by power
/// iteration from a fixed start vector: the largest growth ratio over the iterations (a
/// lower estimate of ‖A‖ that the iterations bring close to it for the dominant modes).
pub fn power_estimate(y: &mut [f64], mut apply: impl FnMut(&mut [f64])) -> f64 {
    let n = y.len() as f64;
    y.iter_mut().enumerate().for_each(|(i, v)| *v = 1.0 + 0.5 * ((i as f64) * 0.7317).sin());
    let norm = |y: &[f64]| y.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut scale = norm(y);
    y.iter_mut().for_each(|v| *v /= scale);
    let mut best: f64 = 0.0;
    for _ in 0..POWER_ITERATIONS {
        apply(y);
        scale = norm(y);
        if !(scale.is_finite() && scale > 1e-300 * n) {
            return if scale.is_finite() { best } else { f64::INFINITY };
        }
        best = best.max(scale);
        y.iter_mut().for_each(|v| *v /= scale);
    }
    best
}
