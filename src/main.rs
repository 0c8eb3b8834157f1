//! `legsight`: command-line front end of the legsight toolkit. A thin layer over
//! `legsight-solver`: it parses arguments, reads files and prints tables or JSON.

mod args;
mod commands;
mod output;

use clap::Parser;

fn main() {
    let cli = args::Cli::parse();
    if let Err(e) = commands::run(cli) {
        // One line, naming the problem; non-zero exit.
        let msg = format!("{e:#}").replace('\n', " ");
        eprintln!("error: {msg}");
        std::process::exit(2);
    }
}
