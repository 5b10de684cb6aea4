//! `sous`: check, test, show and run behaviour-tree missions, print the tree format's JSON
//! Schema, and benchmark the engine. Wiring only: the work is done by the library crates.
//!
//! Exit codes: 0 when all is well; 1 when the input is wrong or the outcome failed (diagnostics,
//! failing tree tests, a mission that did not succeed); 2 when sous could not do its job
//! (bad command line, unreadable input directory, unwritable output); 130 (SIGINT) or 143
//! (SIGTERM) when a signal stopped a mission (`sous run`, `sous bench mission`), its outputs
//! written with the status `interrupted`; 141 when the reader of its output went away
//! (`sous nodes | head`), as a program stopped by SIGPIPE.

mod cli;

use std::process::ExitCode;

use clap::Parser;

/// A reader that closes the pipe early (`sous nodes | head`) is no error of sous: stop quietly,
/// as a program SIGPIPE stops would, instead of printing `println!`'s panic. Every other panic
/// goes to the default hook.
fn quiet_on_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map_or("", String::as_str);
        if message.starts_with("failed printing to stdout") && message.contains("Broken pipe") {
            std::process::exit(141);
        }
        default(info);
    }));
}

fn main() -> ExitCode {
    quiet_on_broken_pipe();
    let args = cli::Cli::parse();
    let code = match args.command.run() {
        Ok(cli::Outcome::Ok) => ExitCode::SUCCESS,
        Ok(cli::Outcome::Failed) => ExitCode::from(1),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    };
    // A signal asked sous to stop: say so to the shell, whatever the command made of it
    // (`sous bench mission` reports an interrupted run like any other).
    match cli::interrupt::requested() {
        Some(signal) => ExitCode::from(signal.exit_code()),
        None => code,
    }
}
