//! Blade files: our TOML format ([`toml_blade`]), BModes decks ([`bmodes`]), read once as a
//! [`BladeSource`] (kind, bytes, the files it names), and the embedded default blade. Every reader returns a validated [`Blade`] or a [`BladeFileError`] that
//! names the file, the line where known, the station or field and the rule broken.

pub mod bmodes;
pub mod source;
pub mod toml_blade;

pub use source::{BladeKind, BladeSource};

use crate::model::blade::Blade;
use crate::model::validate::Violation;
use std::path::Path;

/// The embedded default blade (synthetic double-swept hingeless blade), TOML source.
pub const DEFAULT_BLADE_TOML: &str = include_str!("default_blade.toml");

/// One problem found in a blade file.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The file the problem is in when it is not the main one (a BModes section file).
    pub file: Option<String>,
    pub line: Option<usize>,
    pub message: String,
}

/// A blade file that could not be turned into a valid blade.
#[derive(Clone, Debug, PartialEq)]
pub struct BladeFileError {
    pub file: String,
    pub problems: Vec<Problem>,
}

impl std::fmt::Display for BladeFileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (i, p) in self.problems.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            let file = p.file.as_deref().unwrap_or(&self.file);
            match p.line {
                Some(l) => write!(f, "{file}:{l}: {}", p.message)?,
                None => write!(f, "{file}: {}", p.message)?,
            }
        }
        Ok(())
    }
}

impl std::error::Error for BladeFileError {}

impl BladeFileError {
    pub fn single(file: &str, line: Option<usize>, message: impl Into<String>) -> Self {
        BladeFileError { file: file.to_string(), problems: vec![Problem { file: None, line, message: message.into() }] }
    }
    /// Validation violations, each placed on the line of its station where known.
    pub fn from_violations(file: &str, v: &[Violation], station_line: impl Fn(usize) -> Option<usize>) -> Self {
        BladeFileError {
            file: file.to_string(),
            problems: v.iter().map(|x| Problem { file: None, line: x.station.and_then(&station_line), message: x.to_string() }).collect(),
        }
    }
}

/// Reads a blade from a file: `.bmi` as a BModes deck, anything else as TOML
/// ([`source::BladeKind`]).
pub fn load_blade(path: &Path) -> Result<Blade, BladeFileError> {
    BladeSource::read(path)?.parse()
}

/// The embedded default blade.
pub fn default_blade() -> Blade {
    match toml_blade::parse(DEFAULT_BLADE_TOML, "<embedded default blade>") {
        Ok(b) => b,
        // The embedded file is checked by the test suite; failing here is a build defect.
        Err(e) => unreachable!("embedded default blade is invalid: {e}"),
    }
}

/// Loads `path` when given, else the embedded default blade.
pub fn blade_or_default(path: Option<&Path>) -> Result<Blade, BladeFileError> {
    blade_or_default_with_warnings(path).map(|(b, _)| b)
}

/// As [`blade_or_default`], with what the file accepts but a reader should be told
/// (`file:line: warning: …`, [`BladeSource::warnings`]).
pub fn blade_or_default_with_warnings(path: Option<&Path>) -> Result<(Blade, Vec<String>), BladeFileError> {
    match path {
        Some(p) => {
            let source = BladeSource::read(p)?;
            let blade = source.parse()?;
            let warnings = source.warnings(&blade);
            Ok((blade, warnings))
        }
        None => Ok((default_blade(), Vec::new())),
    }
}
