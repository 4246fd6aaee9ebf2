//! The `hill` binary: parse the command line, run it, exit with its code.

use clap::Parser;
use hill_cli::args::Cli;

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    hill_cli::run(cli, &mut std::io::stdout().lock(), &mut std::io::stderr())
}
