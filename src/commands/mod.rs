//! One module per command.

pub mod accuracy;
pub mod demo;
pub mod fk;
pub mod gsfk;
pub mod map;
pub mod observe;
pub mod plan;
pub mod select;
pub mod simulate;
pub mod track;

use crate::args::{Cli, Command};
use anyhow::Result;

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Fk(a) => fk::run(&a),
        Command::Gsfk(a) => gsfk::run(&a),
        Command::Accuracy(a) => accuracy::run(&a),
        Command::Map(a) => map::run(&a),
        Command::Track(a) => track::run(&a),
        Command::Simulate(a) => simulate::run(&a),
        Command::Select(a) => select::run(&a),
        Command::Plan(a) => plan::run(&a),
        Command::Demo(a) => demo::run(&a),
        Command::Observe(a) => observe::run(&a),
    }
}
