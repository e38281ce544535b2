//! The pure blade model: no I/O, no FFI.
//!
//! Data flow: [`blade::Blade`] (validated physical data) → [`mesh::Mesh`] (elements and
//! frames) → [`ffr::FfrModel`] (assembles the [`invariants::Invariants`] of the
//! floating-frame equations once, on the free DOFs of [`dofs`]) → for any [`hub::HubMotion`]
//! the one evaluation of K, G + D and Q₀ in [`invariants`]. [`loads`] projects the aero
//! stations' loads, [`geometric`] holds the steady-stress stiffness both the body forces and
//! the station loads go through, [`kinematics`] turns rotor terms into the hub motion,
//! [`resultants`] gives the inertial root resultant as maps, and [`oracle`] holds the plain
//! summations the tests check the fast paths against.

pub mod blade;
pub mod configuration;
pub mod damping;
pub mod dofs;
pub mod element;
pub mod ffr;
pub mod geometric;
pub mod hub;
pub mod invariants;
pub mod kinematics;
pub mod linearisation;
pub mod loads;
pub mod mesh;
pub mod oracle;
pub mod reference;
pub mod resultants;
pub mod section;
pub mod validate;

pub use blade::{AeroLayout, AeroStation, Blade, Damping, Discretisation, Hinge, PointMass, RootCondition, Rotor, Section, Station};
pub use ffr::{FfrModel, GeometricFields, LoadStiffness, ModelOptions};
pub use geometric::GeometricStiffness;
pub use hub::HubMotion;
pub use kinematics::steady_rotation;
pub use section::Projection;
