//! The `hotmesh` command line. Thin: it parses arguments, calls the library and prints. Every
//! failure on user input exits with code 2 and a message naming the file and line; a number
//! that cannot be vouched for at the precision asked exits with code 3 ([`output`]).
//!
//! One file per command (`dec`, `optimize` and `regular` hold their closely related commands);
//! `commands` dispatches and holds what they share.

// The doc comments of `args.rs` are also the `--help` text, where `[M]`, `[H]` and `[N]` are
// citations (SPEC.md's references), not links; escaping them would print the backslashes.
#![allow(rustdoc::broken_intra_doc_links)]

mod args;
mod barrier;
mod commands;
mod convert;
mod dec;
mod energy;
mod experiment;
mod generate;
mod grad;
mod grad_compare;
mod guard;
mod info;
mod kernel;
mod optimize;
mod output;
mod paper;
mod plot;
mod progress;
mod regular;
mod retriangulation_study;
mod sweep;

use args::Cli;
use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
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
