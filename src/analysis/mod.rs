//! Analyses of the linearised blade around a steady hub motion: eigen-analysis
//! ([`modal`]), Campbell diagrams over rotor speed ([`campbell`]) and the steady deflection
//! ([`statics`]). They read the model's invariants through their one evaluation
//! (`model::invariants`) and print nothing.

pub mod campbell;
pub mod modal;
pub mod statics;
