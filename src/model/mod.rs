//! The pure blade model: no I/O, no FFI.
//!
//! Data flow: [`blade::Blade`] (validated physical data) → [`mesh::Mesh`] (elements and
//! frames) → [`ffr::FfrModel`] (invariants of the floating-frame equations) →
//! [`modal`] / [`campbell`] (linearised analysis around a steady hub motion).

pub mod aero;
pub mod band;
pub mod blade;
pub mod campbell;
pub mod eigen;
pub mod element;
pub mod lanczos;
pub mod ffr;
pub mod mesh;
pub mod dense;
pub mod dynamics;
pub mod modal;
pub mod outputs;
pub mod section;
pub mod statics;

pub use blade::{AeroLayout, AeroStation, Blade, Damping, Discretisation, PointMass, RootCondition, Rotor, Section, Station};
pub use ffr::{steady_rotation, FfrModel, HubMotion, ModelOptions};
pub use section::Projection;
