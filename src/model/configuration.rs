//! A deformed configuration of the blade's axis and the mesh on it: what a model linearised
//! about its steady deflected shape is built on ([`super::reference`] finds the shape).
//!
//! A configuration gives every node its position and the rotation of its section from the
//! undeformed blade, both in the root frame. The mesh on it keeps the material arc lengths
//! (so sections and stations stay where they are on the blade) and gives each element the
//! chord between its deformed nodes and a corotated frame: the tangent along the chord, the
//! chord reference the mean of the two nodes' rotated chord references, made normal to it.
//! The elastic twist is so carried into the element frames, and a rigid rotation of the whole
//! configuration rotates every frame by it exactly.

use super::mesh::{ElementGeom, Mesh};
use nalgebra::{Matrix3, Rotation3, Vector3};

/// Node positions and section rotations of a deformed axis, root frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Configuration {
    /// Position of each node (m).
    pub pos: Vec<Vector3<f64>>,
    /// Rotation of each node's section from the undeformed blade.
    pub rot: Vec<Matrix3<f64>>,
}

impl Configuration {
    /// The undeformed configuration of `mesh`.
    pub fn undeformed(mesh: &Mesh) -> Configuration {
        Configuration { pos: mesh.nodes.clone(), rot: vec![Matrix3::identity(); mesh.nodes.len()] }
    }

    /// The configuration s of the way on from `a` to `b` and beyond (s = 1: one more such
    /// change): positions b + s (b − a), rotations exp(s log(R_b R_aᵀ)) R_b (the change taken as
    /// [`Self::advance`] takes its rotations). A start for Newton at a neighbouring load.
    pub fn extrapolated(a: &Configuration, b: &Configuration, s: f64) -> Configuration {
        let pos = a.pos.iter().zip(&b.pos).map(|(pa, pb)| pb + s * (pb - pa)).collect();
        let rot = a
            .rot
            .iter()
            .zip(&b.rot)
            .map(|(ra, rb)| {
                let change = Rotation3::from_matrix_unchecked(rb * ra.transpose()).scaled_axis();
                Rotation3::new(s * change).matrix() * rb
            })
            .collect();
        Configuration { pos, rot }
    }

    /// Moves node k by the small displacement `du` and turns it by the small rotation `dth`
    /// (root frame): x += Δu, R ← exp(Δθ̃) R.
    pub fn advance(&mut self, k: usize, du: Vector3<f64>, dth: Vector3<f64>) {
        self.pos[k] += du;
        self.rot[k] = Rotation3::new(dth).matrix() * self.rot[k];
    }
}

/// What a model built on a deformed configuration adds to its outputs so that they stay
/// measured from the undeformed blade: the reference's own displacement and rotation of the
/// tip node and of each aero station's load point.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceShape {
    pub configuration: Configuration,
    /// Tip node: displacement (m) and rotation from the undeformed blade.
    pub tip: (Vector3<f64>, Matrix3<f64>),
    /// Per aero station: its load point's displacement and its section's rotation.
    pub stations: Vec<(Vector3<f64>, Matrix3<f64>)>,
    /// The undeformed positions of the nodes.
    pub undeformed_nodes: Vec<Vector3<f64>>,
    /// Newton iterations the steady solve took and its final relative residual.
    pub iterations: usize,
    pub residual: f64,
}

impl Mesh {
    /// The mesh on configuration `c` of this (undeformed) mesh's nodes: chords between the
    /// deformed nodes, corotated element frames, material arc lengths unchanged.
    pub fn deformed(&self, c: &Configuration) -> Mesh {
        let elements = self
            .elements
            .iter()
            .map(|el| {
                let [a, b] = el.nodes;
                let d = c.pos[b] - c.pos[a];
                let length = d.norm();
                let t = d / length;
                let c0 = el.frame0.column(1).into_owned();
                let mean = c.rot[a] * c0 + c.rot[b] * c0;
                let ch = (mean - t * mean.dot(&t)).normalize();
                ElementGeom { nodes: el.nodes, length, s: el.s, frame0: Matrix3::from_columns(&[t, ch, t.cross(&ch)]), origin: c.pos[a] }
            })
            .collect();
        Mesh { nodes: c.pos.clone(), elements, ..self.clone() }
    }
}
