//! One module per subcommand.

mod atmosphere;
mod boxcmd;
mod downburst;
mod profile;
mod sim;
mod stats;
mod turbulence;
mod verify;

use crate::args::{Cli, Command};
use crate::error::CliResult;

/// Dispatch a parsed command line.
pub fn run(cli: &Cli) -> CliResult {
    match &cli.command {
        Command::Profile(a) => profile::run(a),
        Command::Turbulence(a) => turbulence::run(a, cli.seed.unwrap_or(1)),
        Command::Box_(a) => boxcmd::run(a, cli.seed.unwrap_or(1)),
        Command::Downburst(c) => downburst::run(c),
        Command::Run(a) => sim::run(a, cli.seed),
        Command::Campaign(c) => sim::campaign(c),
        Command::Demo(a) => sim::demo(a),
        Command::Stats(c) => stats::run(c, cli),
        Command::Verify(a) => verify::run(a),
        Command::Atmosphere(a) => atmosphere::run(a, cli.seed.unwrap_or(1)),
    }
}
