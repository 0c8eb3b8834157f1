//! `legsight`: command-line front end of the legsight toolkit. A thin layer over
//! `legsight-solver`: it parses arguments, reads files and prints tables or JSON.

mod args;
mod atomic_file;
mod batch_stream;
mod commands;
mod output;
mod plot;

use clap::Parser;
use clap::error::ErrorKind;

/// One line naming the problem: clap's message without its usage and tips paragraphs.
fn one_line(text: &str) -> String {
    let first = text.trim().split("\n\n").next().unwrap_or_default();
    let msg = first.split_whitespace().collect::<Vec<_>>().join(" ");
    msg.strip_prefix("error: ").unwrap_or(&msg).to_string()
}

fn main() {
    let cli = match args::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => match e.kind() {
            ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => e.exit(),
            ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
                eprintln!("error: no command given (try 'legsight --help')");
                std::process::exit(2);
            }
            _ => {
                eprintln!(
                    "error: {} (try 'legsight --help')",
                    one_line(&e.to_string())
                );
                std::process::exit(2);
            }
        },
    };
    if let Err(e) = commands::run(cli) {
        let broken_pipe = e.chain().any(|c| {
            c.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
        });
        if broken_pipe {
            std::process::exit(0);
        }
        // One line, naming the problem; non-zero exit.
        let msg = format!("{e:#}").replace('\n', " ");
        eprintln!("error: {msg}");
        std::process::exit(2);
    }
}
