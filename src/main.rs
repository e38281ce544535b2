fn main() -> std::process::ExitCode {
    ffr_blade::cli::run()
}
