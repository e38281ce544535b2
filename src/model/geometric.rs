//! The geometric (initial-stress) stiffness of steady stress resultants, shared by the
//! body-force fields of the hub motion ([`super::ffr`]) and the station loads
//! ([`super::loads`]): what the full/axial/none choice includes, the element matrices of unit
//! resultants (formed once per model) and an element's matrix under any steady load.

use super::element::{self, Mat12, GAUSS};
use super::mesh::Mesh;
use nalgebra::Vector3;

/// Which steady stress resultants enter the geometric (initial-stress) stiffness.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GeometricStiffness {
    /// None: no centrifugal stiffening (for comparison only).
    None,
    /// The axial force N only (and K_θ of the offset mass particles).
    Axial,
    /// All six steady resultants N, V₂, V₃, M₁, M₂, M₃ (and K_θ).
    #[default]
    Full,
}

impl GeometricStiffness {
    /// The one place that says what the choice includes: how many of the steady resultant
    /// components (N, V₂, V₃, M₁, M₂, M₃), in this order, enter the geometric stiffness —
    /// 6, 1 (the axial force) or 0.
    pub fn components(self) -> usize {
        match self {
            GeometricStiffness::None => 0,
            GeometricStiffness::Axial => 1,
            GeometricStiffness::Full => 6,
        }
    }

    /// Whether steady stress stiffens the blade at all: some resultant components, and with
    /// them K_θ of the offset mass particles and load points.
    pub fn includes_stress(self) -> bool {
        self.components() > 0
    }
}

impl std::str::FromStr for GeometricStiffness {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "full" => Ok(GeometricStiffness::Full),
            "axial" => Ok(GeometricStiffness::Axial),
            "none" => Ok(GeometricStiffness::None),
            o => Err(format!("unknown geometric stiffness `{o}` (expected full, axial or none)")),
        }
    }
}

impl std::fmt::Display for GeometricStiffness {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            GeometricStiffness::None => "none",
            GeometricStiffness::Axial => "axial",
            GeometricStiffness::Full => "full",
        })
    }
}

/// Per element, the geometric stiffness (root frame) of each unit steady resultant component
/// the choice includes, at each of the element's four sampling points σ_g: the element matrix
/// is linear in the sampled resultants, so every steady load's is a weighted sum of these.
#[derive(Clone, Debug)]
pub struct UnitResultants {
    components: usize,
    /// Per element, at index g · components + c: sampling point g, component c; empty when
    /// the element matrices are formed directly (`direct`).
    matrices: Vec<Vec<Mat12>>,
    /// Per element, the elastic line's offset in the element frame and k_A² at the sampling
    /// points, for [`Self::direct`]'s element matrices; empty otherwise.
    direct: Vec<([f64; 2], [f64; 4])>,
}

impl UnitResultants {
    /// Without the unit matrices: each element matrix formed from its sampled resultants
    /// directly (the same sum, four products instead of 4 × 6 per element and one turn to the
    /// root frame instead of 24). For a model that forms one or two loads' matrices, where
    /// the unit matrices would be used once.
    pub fn direct(mesh: &Mesh, choice: GeometricStiffness) -> UnitResultants {
        let direct = (0..mesh.elements.len()).map(|e| elastic_line(mesh, e)).collect();
        UnitResultants { components: choice.components(), matrices: Vec::new(), direct }
    }

    /// The matrices of every element of `mesh`, for the components `choice` includes.
    pub fn new(mesh: &Mesh, choice: GeometricStiffness) -> UnitResultants {
        let components = choice.components();
        let matrices = mesh
            .elements
            .iter()
            .enumerate()
            .map(|(e, el)| {
                let (o, tt) = elastic_line(mesh, e);
                (0..4 * components)
                    .map(|gc| {
                        let (g, c) = (gc / components, gc % components);
                        let local = element::on_elastic_line(&element::geometric_unit_local(el.length, g, c, tt[g]), o);
                        element::matrix_global(&local, &el.frame0)
                    })
                    .collect()
            })
            .collect();
        UnitResultants { components, matrices, direct: Vec::new() }
    }

    /// The geometric stiffness of element e (root frame) under the steady load whose
    /// resultant on everything outboard of σ_g is `outboard(g)` = (force, moment about the
    /// root origin), both in the root frame.
    pub fn element(&self, mesh: &Mesh, e: usize, outboard: impl Fn(usize) -> (Vector3<f64>, Vector3<f64>)) -> Mat12 {
        let el = &mesh.elements[e];
        let unit: &[Mat12] = self.matrices.get(e).map_or(&[], |m| &m[..]);
        let r0t = el.frame0.transpose();
        let offset = elastic_offset(mesh, e);
        let mut kg = Mat12::zeros();
        for (g, (sigma, _)) in GAUSS.iter().enumerate() {
            let (force, moment) = outboard(g);
            // about the section's elastic-line point, in the element frame
            let fl = r0t * force;
            let ml = r0t * (moment - (el.point(*sigma) + offset).cross(&force));
            let mut res = [fl[0], fl[1], fl[2], ml[0], ml[1], ml[2]];
            if let Some((_, ka2)) = self.direct.get(e) {
                res.iter_mut().skip(self.components).for_each(|r| *r = 0.0);
                kg += element::geometric_point_local(el.length, g, &res, ka2[g]);
                continue;
            }
            for (c, r) in res.iter().enumerate().take(self.components) {
                if *r != 0.0 {
                    let r = *r;
                    kg.zip_apply(&unit[g * self.components + c], |a, b| *a += r * b);
                }
            }
        }
        match self.direct.get(e) {
            Some((o, _)) => element::matrix_global(&element::on_elastic_line(&kg, *o), &el.frame0),
            None => kg,
        }
    }
}

/// Element e's elastic (shear-centre) line, on which its strains are taken: its offset in
/// the element frame (ξ, η) and k_A² at the four sampling points.
fn elastic_line(mesh: &Mesh, e: usize) -> ([f64; 2], [f64; 4]) {
    let el = &mesh.elements[e];
    let o = el.frame0.transpose() * elastic_offset(mesh, e);
    ([o.y, o.z], GAUSS.map(|(sig, _)| mesh.section_at(el.arc(sig)).tension_torsion))
}

/// Offset (root frame) of element e's elastic line, on which its strains are taken, from
/// its reference axis: the shear centre of its mid section, as in the structural stiffness.
pub fn elastic_offset(mesh: &Mesh, e: usize) -> Vector3<f64> {
    let el = &mesh.elements[e];
    let mid = mesh.section_at(el.arc(0.5));
    let fr = el.frame(mid.twist);
    mid.sc[0] * fr.column(1) + mid.sc[1] * fr.column(2)
}
