//! Blade definition: the physical data the FE/FFR model is built from.
//!
//! Pure data, format independent. The readers in [`crate::io`] fill it from a TOML file or a
//! BModes deck; [`Blade::validate`] checks every physical rule and names the station or field
//! that breaks it, so a bad file never gives a silently wrong model.
//!
//! Conventions (blade root frame): x spanwise root → tip, y chordwise toward the leading edge
//! in the plane of rotation, z flapwise (along the shaft at zero precone). Section
//! coordinates (ξ, η) = (chordwise toward the leading edge, flapwise) in the twisted section.

use nalgebra::{Matrix3, Vector3};

/// Cross-section properties at one station. SI units throughout.
#[derive(Clone, Debug, PartialEq)]
pub struct Section {
    /// Mass per length m (kg/m).
    pub mass: f64,
    /// Mass-centre offset from the reference axis (ξ_c, η_c) (m).
    pub cg: [f64; 2],
    /// Section mass moment ∫ρξ² dA about the reference axis (chordwise, "lag inertia") (kg·m).
    pub m_xixi: f64,
    /// Section mass moment ∫ρη² dA (flapwise, "flap inertia") (kg·m).
    pub m_etaeta: f64,
    /// Section mass product ∫ρξη dA (kg·m).
    pub m_xieta: f64,
    /// Axial stiffness EA (N).
    pub ea: f64,
    /// Flapwise bending stiffness (bending in z, about the chordwise axis) (N·m²).
    pub ei_flap: f64,
    /// Lead-lag (chordwise) bending stiffness (N·m²).
    pub ei_lag: f64,
    /// Flap–lag bending coupling stiffness (N·m²), 0 for principal axes.
    pub ei_flap_lag: f64,
    /// Torsional stiffness GJ (N·m²).
    pub gj: f64,
    /// Shear-centre offset (ξ_s, η_s) from the reference axis (m).
    pub sc: [f64; 2],
    /// Tension-centre (area-centroid) offset (ξ_t, η_t) (m).
    pub tc: [f64; 2],
    /// Tension–torsion ("trapeze") term k_A² (m²): adds N·k_A² to the torsional stiffness.
    pub tension_torsion: f64,
    /// Structural twist, positive leading edge up (rad).
    pub twist: f64,
}

impl Section {
    /// Linear interpolation between two sections, `t` in [0, 1].
    pub fn lerp(a: &Section, b: &Section, t: f64) -> Section {
        let l = |x: f64, y: f64| x + (y - x) * t;
        let l2 = |x: [f64; 2], y: [f64; 2]| [l(x[0], y[0]), l(x[1], y[1])];
        Section {
            mass: l(a.mass, b.mass),
            cg: l2(a.cg, b.cg),
            m_xixi: l(a.m_xixi, b.m_xixi),
            m_etaeta: l(a.m_etaeta, b.m_etaeta),
            m_xieta: l(a.m_xieta, b.m_xieta),
            ea: l(a.ea, b.ea),
            ei_flap: l(a.ei_flap, b.ei_flap),
            ei_lag: l(a.ei_lag, b.ei_lag),
            ei_flap_lag: l(a.ei_flap_lag, b.ei_flap_lag),
            gj: l(a.gj, b.gj),
            sc: l2(a.sc, b.sc),
            tc: l2(a.tc, b.tc),
            tension_torsion: l(a.tension_torsion, b.tension_torsion),
            twist: l(a.twist, b.twist),
        }
    }
}

/// A station: a point of the reference axis with the section properties there.
#[derive(Clone, Debug, PartialEq)]
pub struct Station {
    /// Reference-axis point in the blade root frame (m). Only differences matter: the root of
    /// the flexible blade is the first station.
    pub point: Vector3<f64>,
    pub section: Section,
}

/// A concentrated mass (tip mass, balance weight) rigidly attached to the reference axis.
#[derive(Clone, Debug, PartialEq)]
pub struct PointMass {
    /// Arc length along the reference axis from the root (m).
    pub s: f64,
    /// Mass (kg).
    pub mass: f64,
    /// Offset of its centre of mass in the section axes (along the axis, ξ chordwise, η
    /// flapwise) (m).
    pub offset: Vector3<f64>,
    /// Inertia tensor about its own centre of mass, in the section axes (kg·m²).
    pub inertia: Matrix3<f64>,
}

/// A linear spring and viscous damper on a hinge: moment −K θ − C θ̇ about its axis.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Hinge {
    /// Spring stiffness K (N·m/rad).
    pub stiffness: f64,
    /// Viscous damping coefficient C (N·m·s/rad).
    pub damping: f64,
}

/// How the blade is held at the root.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RootCondition {
    /// Hingeless: all six root DOFs fixed.
    Cantilevered,
    /// Articulated: flap and lag hinges at the root (root translations and pitch fixed, the
    /// rotations about the root-frame y (flap) and z (lag) axes free), each with its own
    /// spring and damper (zero: a free hinge).
    Hinged { flap: Hinge, lag: Hinge },
}

impl RootCondition {
    /// Coincident root hinges with neither spring nor damper.
    pub const FREE_HINGES: RootCondition =
        RootCondition::Hinged { flap: Hinge { stiffness: 0.0, damping: 0.0 }, lag: Hinge { stiffness: 0.0, damping: 0.0 } };
}

/// Rotor data the blade sits in.
#[derive(Clone, Debug, PartialEq)]
pub struct Rotor {
    /// Distance of the blade root from the rotor axis e (m).
    pub hub_radius: f64,
    /// Nominal rotor speed Ω (rad/s).
    pub nominal_speed: f64,
    /// Precone β_p, blade coned up out of the hub plane (rad).
    pub precone: f64,
    /// Collective pitch θ₀, a rotation of the whole blade about the root-frame x axis (the
    /// feathering axis), positive leading edge up (rad).
    pub pitch: f64,
}

/// Element layout along the reference axis.
#[derive(Clone, Debug, PartialEq)]
pub enum Discretisation {
    /// N elements of equal arc length.
    Uniform(usize),
    /// Element boundaries as fractions of the arc length, from 0 to 1, increasing.
    Boundaries(Vec<f64>),
}

/// Structural damping.
#[derive(Clone, Debug, PartialEq)]
pub enum Damping {
    None,
    /// D = β K_s (s).
    StiffnessProportional {
        beta: f64,
    },
    /// The same damping ratio ζ in every non-rotating mode.
    Modal {
        ratio: f64,
    },
}

/// An aerodynamic station: where the host applies distributed loads and reads back motion.
#[derive(Clone, Debug, PartialEq)]
pub struct AeroStation {
    /// Arc length along the reference axis from the root (m).
    pub s: f64,
    /// Load application point (e.g. the quarter chord) in the section axes (ξ, η) (m).
    pub offset: [f64; 2],
}

/// Where the aerodynamic loads act. Loads per length are interpolated linearly between
/// stations and held constant from the first station to the root and from the last to the tip.
#[derive(Clone, Debug, PartialEq)]
pub struct AeroLayout {
    pub stations: Vec<AeroStation>,
}

/// Largest number of aero stations accepted.
pub const MAX_AERO_STATIONS: usize = 500;

impl AeroLayout {
    /// `n` stations at the centres of equal strips of a blade of arc length `length`.
    pub fn strips(n: usize, length: f64, offset: [f64; 2]) -> AeroLayout {
        AeroLayout { stations: (0..n).map(|i| AeroStation { s: length * (i as f64 + 0.5) / n as f64, offset }).collect() }
    }
}

/// A complete blade description.
#[derive(Clone, Debug, PartialEq)]
pub struct Blade {
    pub name: String,
    pub stations: Vec<Station>,
    pub point_masses: Vec<PointMass>,
    pub rotor: Rotor,
    pub root: RootCondition,
    pub discretisation: Discretisation,
    pub damping: Damping,
    /// Direction of the untwisted chord (toward the leading edge) at the root, in the root
    /// frame; projected onto the plane normal to the root tangent. Default +y.
    pub chord_reference: Vector3<f64>,
    /// Aerodynamic stations.
    pub aero: AeroLayout,
}

/// Largest element count accepted (a guard against absurd input, not a solver limit).
pub const MAX_ELEMENTS: usize = 2000;

impl Blade {
    /// Arc length of each station from the root (m).
    pub fn station_arc_lengths(&self) -> Vec<f64> {
        let mut s = Vec::with_capacity(self.stations.len());
        let mut acc = 0.0;
        for (i, st) in self.stations.iter().enumerate() {
            if i > 0 {
                acc += (st.point - self.stations[i - 1].point).norm();
            }
            s.push(acc);
        }
        s
    }

    /// Total arc length of the reference axis (m).
    pub fn length(&self) -> f64 {
        self.station_arc_lengths().last().copied().unwrap_or(0.0)
    }
}
