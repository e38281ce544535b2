//! The `ffr-blade` command line (filled in below).
pub fn run() -> std::process::ExitCode { std::process::ExitCode::SUCCESS }
