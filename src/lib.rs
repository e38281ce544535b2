//! ffr-blade: a helicopter rotor blade as a finite-element beam in a floating frame of
//! reference (Weiss & Merlis, DLR), with the complemented shape function matrix
//! S = S_tra − ũ_A S_rot that makes the propeller moment appear.
//!
//! - [`model`]: the pure physics (blade data, FE/FFR invariants, eigen-analysis, Campbell).
//! - [`io`]: blade files (our TOML format, BModes decks) and the embedded default blade.
//! - [`cli`]: the `ffr-blade` command line.

pub mod cli;
pub mod fmi;
pub mod fuzzing;
pub mod io;
pub mod model;
pub mod package;
