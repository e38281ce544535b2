//! Campbell diagram: modes over a range of rotor speeds, tracked by MAC.
//!
//! At every speed the blade is linearised around its steady rotation and its lowest modes
//! computed ([`super::modal::modes_at`]). Each Campbell line starts as one of the lowest
//! `count` modes at the first speed and continues, speed by speed, with the candidate whose
//! shape matches it best (M-weighted MAC, greedy assignment), so a line stays with its mode
//! where frequencies cross.

use super::modal::{mac, modes_at, Fractions, ModalError, Mode, ModeKind, Weighted};
use crate::model::configuration::Configuration;
use crate::model::mesh::Mesh;
use crate::model::reference::{model_about_from, Reference};
use crate::model::GeometricFields;
use crate::model::{dofs, steady_rotation, Blade, FfrModel, HubMotion, ModelOptions, Rotor};
use std::collections::BTreeMap;

/// One point of a Campbell line.
#[derive(Clone, Debug)]
pub struct LinePoint {
    pub frequency_hz: f64,
    pub damping_ratio: f64,
    pub fractions: Fractions,
    /// MAC with the line's previous point (1 at the first speed).
    pub mac: f64,
    /// Character at this speed.
    pub kind: ModeKind,
    /// Kind and ordinal at this speed among the lines (by frequency), e.g. "lag 1".
    pub label: String,
}

/// A Campbell line: one mode followed across the speeds.
#[derive(Clone, Debug)]
pub struct Line {
    /// The line's name: kind and ordinal at the first speed, e.g. "flap 1". Where modes
    /// couple and veer, the line keeps its name while its character (the points' labels)
    /// changes.
    pub label: String,
    pub kind: ModeKind,
    pub points: Vec<LinePoint>,
}

#[derive(Clone, Debug)]
pub struct Campbell {
    /// Rotor speeds (rad/s).
    pub speeds: Vec<f64>,
    pub lines: Vec<Line>,
}

/// Names modes "kind ordinal" in frequency order.
pub fn label_modes(modes: &[Mode]) -> Vec<String> {
    let mut count: BTreeMap<ModeKind, usize> = BTreeMap::new();
    modes
        .iter()
        .map(|m| {
            let c = count.entry(m.kind).or_insert(0);
            *c += 1;
            format!("{} {}", m.kind.name(), c)
        })
        .collect()
}

fn point(m: &Mode, mac: f64) -> LinePoint {
    LinePoint {
        frequency_hz: m.frequency_hz,
        damping_ratio: m.damping_ratio,
        fractions: m.fractions,
        mac,
        kind: m.kind,
        label: String::new(),
    }
}

/// Labels the points at speed index `si` by kind and frequency order.
fn relabel(lines: &mut [Line], si: usize) {
    let mut order: Vec<usize> = (0..lines.len()).filter(|&l| lines[l].points.len() > si).collect();
    order.sort_by(|&a, &b| lines[a].points[si].frequency_hz.total_cmp(&lines[b].points[si].frequency_hz));
    let mut count: BTreeMap<ModeKind, usize> = BTreeMap::new();
    for l in order {
        let p = &mut lines[l].points[si];
        let c = count.entry(p.kind).or_insert(0);
        *c += 1;
        p.label = format!("{} {}", p.kind.name(), c);
    }
}

/// Campbell diagram of `count` lines over `speeds` (rad/s), every speed linearised about the
/// one model (the undeformed blade, or any one reference).
pub fn campbell(model: &FfrModel, rotor: &Rotor, speeds: &[f64], count: usize) -> Result<Campbell, ModalError> {
    campbell_of(speeds, count, model.n, |si, wanted, _: &mut ()| {
        let modes = modes_at(model, &steady_rotation(rotor, speeds[si]), wanted)?;
        let weighted = modes.iter().map(|m| Weighted::new(&model.inv.mass, &m.shape)).collect();
        Ok((modes, weighted))
    })
}

/// Campbell diagram with the model linearised at each speed about `reference` under the
/// steady rotation and the steady station loads `loads` (packed, root frame; empty: none):
/// with [`Reference::Deflected`] a model per speed, on that speed's steady deflected shape.
/// The DOF numbering is the same at every speed, so the lines are tracked as for one model.
pub fn campbell_about(
    blade: &Blade,
    options: ModelOptions,
    reference: Reference,
    loads: &[f64],
    speeds: &[f64],
    count: usize,
) -> Result<Campbell, ModalError> {
    if reference == Reference::Undeformed {
        let model = model_about_from(blade, options, reference, &HubMotion::default(), loads, None, GeometricFields::Basis)
            .map_err(|e| ModalError::Reference(e.to_string()))?;
        return campbell(&model, &blade.rotor, speeds, count);
    }
    let n = dofs::number(Mesh::new(blade).nodes.len(), blade.root).1;
    // each worker's speeds are neighbours: the Newton solve of one starts from the shape of
    // the one before
    // the start extrapolated in Ω² (the centrifugal load's measure) from the last two
    campbell_of(speeds, count, n, |si, wanted, previous: &mut Vec<(f64, Configuration)>| {
        let motion = steady_rotation(&blade.rotor, speeds[si]);
        let w2 = speeds[si] * speeds[si];
        let start = match &previous[..] {
            // (at most three of the last change ahead: an uneven speed list extrapolates no further)
            [.., (wa, a), (wb, b)] if (wb - wa).abs() > 0.0 => {
                Some(Configuration::extrapolated(a, b, ((w2 - wb) / (wb - wa)).clamp(-3.0, 3.0)))
            }
            [.., (_, b)] => Some(b.clone()),
            [] => None,
        };
        // a model of this speed alone: the geometric stiffness of its own field only
        let own = GeometricFields::Motion(motion.field());
        // a warm start that fails is tried again from the undeformed blade
        let model = model_about_from(blade, options, reference, &motion, loads, start.as_ref(), own)
            .or_else(|e| if start.is_some() { model_about_from(blade, options, reference, &motion, loads, None, own) } else { Err(e) })
            .map_err(|e| ModalError::Reference(at_speed(speeds[si], &e)))?;
        if let Some(r) = &model.reference {
            previous.push((w2, r.configuration.clone()));
            if previous.len() > 2 {
                previous.remove(0);
            }
        }
        let modes = modes_at(&model, &motion, wanted)?;
        let weighted = modes.iter().map(|m| Weighted::new(&model.inv.mass, &m.shape)).collect();
        Ok((modes, weighted))
    })
}

fn at_speed(speed: f64, e: &dyn std::fmt::Display) -> String {
    format!("at rotor speed {speed:.4} rad/s ({:.2} rpm): {e}", speed * 30.0 / std::f64::consts::PI)
}

/// The modes at speed index si (`wanted` of them) with their M-weighted shapes.
type SpeedModes = Result<(Vec<Mode>, Vec<Weighted>), ModalError>;

/// The diagram from `solve`, which gives the modes of each speed: the speeds solved on all
/// cores, then tracked sequentially.
/// `solve(si, wanted, state)` carries `state` from one speed to the next a worker solves (its
/// speeds are contiguous and in order).
fn campbell_of<S: Default>(
    speeds: &[f64],
    count: usize,
    n: usize,
    solve: impl Fn(usize, usize, &mut S) -> SpeedModes + Sync,
) -> Result<Campbell, ModalError> {
    let extra = (count / 2).clamp(3, 4);
    let workers = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1).min(speeds.len().max(1));
    let solve = |si: usize, state: &mut S| solve(si, if si == 0 { count } else { (count + extra).min(n.max(count)) }, state);
    let mut all: Vec<Option<SpeedModes>> = (0..speeds.len()).map(|_| None).collect();
    if workers <= 1 {
        let mut state = S::default();
        for (si, slot) in all.iter_mut().enumerate() {
            *slot = Some(solve(si, &mut state));
        }
    } else {
        std::thread::scope(|scope| {
            let chunks: Vec<_> = all.chunks_mut(speeds.len().div_ceil(workers)).enumerate().collect();
            let per = speeds.len().div_ceil(workers);
            for (c, chunk) in chunks {
                let solve = &solve;
                scope.spawn(move || {
                    let mut state = S::default();
                    for (k, slot) in chunk.iter_mut().enumerate() {
                        *slot = Some(solve(c * per + k, &mut state));
                    }
                });
            }
        });
    }
    let mut lines: Vec<Line> = Vec::new();
    let mut last: Vec<Weighted> = Vec::new();
    for (si, res) in all.into_iter().enumerate() {
        let (cand, weighted) = res.unwrap_or(Err(ModalError::NoConvergence))?;
        if si == 0 {
            let labels = label_modes(&cand);
            for (m, label) in cand.iter().zip(labels) {
                lines.push(Line { label, kind: m.kind, points: vec![point(m, 1.0)] });
            }
            last = weighted;
            relabel(&mut lines, 0);
            continue;
        }
        let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
        for (li, prev) in last.iter().enumerate() {
            for (ci, c) in weighted.iter().enumerate() {
                pairs.push((mac(prev, c), li, ci));
            }
        }
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut line_done = vec![false; lines.len()];
        let mut cand_used = vec![false; cand.len()];
        for (v, li, ci) in pairs {
            if line_done[li] || cand_used[ci] {
                continue;
            }
            line_done[li] = true;
            cand_used[ci] = true;
            let m = &cand[ci];
            lines[li].points.push(point(m, v));
            last[li] = weighted[ci].clone();
        }
        relabel(&mut lines, si);
    }
    Ok(Campbell { speeds: speeds.to_vec(), lines })
}
