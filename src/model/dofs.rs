//! The free degrees of freedom: which of the six DOFs of each node the root condition leaves
//! free, each element's map onto them, and the scatter of element matrices and vectors into
//! the assembled storage.

use super::blade::RootCondition;
use super::element::{Mat12, Vec12};
use super::mesh::Mesh;
use super::section::Projection;
use crate::linalg::Band;

/// Half bandwidth of every matrix: two nodes of six DOFs.
pub const KD: usize = 11;

/// The free-DOF index of each nodal DOF (6 per node, root frame), None where the root
/// condition fixes it, and the number n of free DOFs.
pub fn number(nodes: usize, root: RootCondition) -> (Vec<Option<usize>>, usize) {
    let mut dof = vec![None; 6 * nodes];
    let mut n = 0;
    for (g, d) in dof.iter_mut().enumerate() {
        let (node, k) = (g / 6, g % 6);
        let fixed = node == 0
            && match root {
                RootCondition::Cantilevered => true,
                RootCondition::Hinged { .. } => k < 4,
            };
        if !fixed {
            *d = Some(n);
            n += 1;
        }
    }
    (dof, n)
}

/// A mesh with its free-DOF numbering and the projection of loads onto the DOFs: what the
/// assembly of element matrices and loads needs, lent by the model to the station loads
/// ([`super::loads::AeroModel`]) it builds.
#[derive(Clone, Copy, Debug)]
pub struct Assembly<'a> {
    pub mesh: &'a Mesh,
    /// Free index of each nodal DOF ([`number`]).
    pub dof: &'a [Option<usize>],
    /// Number of free DOFs.
    pub n: usize,
    pub projection: Projection,
}

impl Assembly<'_> {
    /// Element DOF → free index.
    pub fn map(&self, e: usize) -> [Option<usize>; 12] {
        let el = &self.mesh.elements[e];
        let mut m = [None; 12];
        for a in 0..2 {
            for k in 0..6 {
                m[6 * a + k] = self.dof[6 * el.nodes[a] + k];
            }
        }
        m
    }

    /// A zero band matrix of the free DOFs.
    pub fn band(&self) -> Band {
        Band::zeros(self.n, KD)
    }
}

/// Adds the element matrix `k` to `band` at the free DOFs of `map`.
pub fn scatter(band: &mut Band, map: &[Option<usize>; 12], k: &Mat12) {
    for a in 0..12 {
        let Some(i) = map[a] else { continue };
        for b in 0..12 {
            if let Some(j) = map[b] {
                band.add(i, j, k[(a, b)]);
            }
        }
    }
}

/// Adds the element vector `x` to `v` at the free DOFs of `map`.
pub fn scatter_vec(v: &mut [f64], map: &[Option<usize>; 12], x: &Vec12) {
    for a in 0..12 {
        if let Some(i) = map[a] {
            v[i] += x[a];
        }
    }
}
