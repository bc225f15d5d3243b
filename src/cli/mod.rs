//! The `hotmesh` command line. Thin: it parses arguments, calls the library and prints. Every
//! failure on user input exits with code 2 and a message naming the file and line.

mod args;
mod commands;
mod dec;
mod regular;

pub use args::{Cli, Command, EnergyArgs};

use clap::Parser;
use std::process::ExitCode;

/// Entry point of the binary.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn clap_definition_is_consistent() {
        use clap::CommandFactory;
        super::Cli::command().debug_assert();
    }
}
