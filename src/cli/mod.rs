//! The `hotmesh` command line. Thin: it parses arguments, calls the library and prints. Every
//! failure on user input exits with code 2 and a message naming the file and line; a number
//! that cannot be vouched for at the precision asked exits with code 3 ([`output`]).

mod args;
mod commands;
mod dec;
mod energy;
mod grad_compare;
mod guard;
pub mod output;
mod generate;
mod optimize;
mod regular;

pub use args::{Cli, Command, EnergyArgs};
pub use energy::energy_report;

use clap::Parser;
use std::process::ExitCode;

/// Entry point of the binary.
pub fn main() -> ExitCode {
    output::install_stream_handling();
    let cli = Cli::parse();
    match commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(output::exit_code(&e))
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
