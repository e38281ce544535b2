//! Time integration of the blade under prescribed hub motion and aero loads.
//!
//! [`Simulator`] owns the model and runs the [`integrator`] (generalised-α) on the nodal
//! invariants or on their modal [`reduction`]; its [`signals`] are typed views over the
//! packed input and output vectors the FMU addresses; [`outputs`] evaluates root loads, tip
//! and station motion as precomputed linear maps of the integrator's coordinates.

pub mod coupling;
pub mod drift;
pub mod integrator;
pub mod options;
pub mod outputs;
pub mod reduction;
pub mod rotor;
pub mod scenario;
pub mod signals;
pub mod simulator;
pub mod soft;

pub use options::{DynamicsError, DynamicsOptions, Form, InitialState};
pub use signals::{Inputs, Outputs};
pub use simulator::Simulator;
