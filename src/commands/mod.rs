//! One module per command.

pub mod fk;

use crate::args::{Cli, Command};
use anyhow::Result;

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Fk(a) => fk::run(&a),
    }
}
