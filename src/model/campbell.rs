//! Campbell diagram: modes over a range of rotor speeds, tracked by MAC.
//!
//! At every speed the blade is linearised around its steady rotation and its lowest modes
//! computed ([`super::modal::modes_at`]). Each Campbell line starts as one of the lowest
//! `count` modes at the first speed and continues, speed by speed, with the candidate whose
//! shape matches it best (M-weighted MAC, greedy assignment), so a line stays with its mode
//! where frequencies cross.

use super::blade::Rotor;
use super::ffr::{steady_rotation, FfrModel};
use super::modal::{mac, modes_at, Fractions, ModalError, Mode, ModeKind};
use std::collections::BTreeMap;

/// One point of a Campbell line.
#[derive(Clone, Debug)]
pub struct LinePoint {
    pub frequency_hz: f64,
    pub damping_ratio: f64,
    pub fractions: Fractions,
    /// MAC with the line's previous point (1 at the first speed).
    pub mac: f64,
}

/// A Campbell line: one mode followed across the speeds.
#[derive(Clone, Debug)]
pub struct Line {
    /// e.g. "flap 1", "torsion 1": kind and ordinal at the first speed.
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

/// Campbell diagram of `count` lines over `speeds` (rad/s).
pub fn campbell(model: &FfrModel, rotor: &Rotor, speeds: &[f64], count: usize) -> Result<Campbell, ModalError> {
    let mass = model.mass.to_dense();
    let extra = (count / 2).max(4);
    let mut lines: Vec<Line> = Vec::new();
    let mut last: Vec<Vec<faer::c64>> = Vec::new();
    for (si, &speed) in speeds.iter().enumerate() {
        let motion = steady_rotation(rotor, speed);
        let cand = modes_at(model, &motion, if si == 0 { count } else { count + extra })?;
        if si == 0 {
            let labels = label_modes(&cand);
            for (m, label) in cand.iter().zip(labels) {
                lines.push(Line {
                    label,
                    kind: m.kind,
                    points: vec![LinePoint { frequency_hz: m.frequency_hz, damping_ratio: m.damping_ratio, fractions: m.fractions, mac: 1.0 }],
                });
                last.push(m.shape.clone());
            }
            continue;
        }
        let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
        for (li, prev) in last.iter().enumerate() {
            for (ci, c) in cand.iter().enumerate() {
                pairs.push((mac(&mass, prev, &c.shape), li, ci));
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
            lines[li].points.push(LinePoint { frequency_hz: m.frequency_hz, damping_ratio: m.damping_ratio, fractions: m.fractions, mac: v });
            last[li] = m.shape.clone();
        }
    }
    Ok(Campbell { speeds: speeds.to_vec(), lines })
}
