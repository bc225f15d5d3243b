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
            eprintln!("error: {}", error_text(&e));
            ExitCode::from(output::exit_code(&e))
        }
    }
}

/// The error and its causes joined by ": ", each cause once: the library's errors write their
/// source into their own message (so they read whole where no chain is printed, as in
/// Python), and a cause already at the end of the text before it is not repeated.
fn error_text(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let s = cause.to_string();
        if text.ends_with(&s) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&s);
    }
    text
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_cause_the_message_already_ends_with_is_printed_once() {
        /// An error that writes its source into its message, as the library's do.
        #[derive(Debug)]
        struct Outer(std::io::Error);
        impl std::fmt::Display for Outer {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(f, "objective: {}", self.0)
            }
        }
        impl std::error::Error for Outer {
            fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
                Some(&self.0)
            }
        }
        let e = anyhow::Error::new(Outer(std::io::Error::other("disk full"))).context("mesh.json");
        assert_eq!(super::error_text(&e), "mesh.json: objective: disk full");
        let plain = anyhow::anyhow!("inner").context("outer");
        assert_eq!(super::error_text(&plain), "outer: inner");
    }

    #[test]
    fn clap_definition_is_consistent() {
        use clap::CommandFactory;
        super::Cli::command().debug_assert();
    }
}
