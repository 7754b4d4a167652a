//! One module per subcommand.

pub mod atmosphere;
pub mod boxcmd;
pub mod campaign;
pub mod downburst;
pub mod modes;
pub mod part60;
pub mod profile;
mod report;
pub mod sim;
pub mod stats;
pub mod turbulence;
pub mod verify;

use crate::args::{Cli, Command};
use crate::error::{CliResult, fail};
use campaign::CampaignCommand;
use stats::StatsCommand;

/// The seed of a command that takes one: `--seed` after the command or before it (the
/// same option; given in both places it must agree). `None` when neither gives one, so
/// each command applies its documented default (a scenario or campaign file's seed, or 1).
fn seed(cli: &Cli, own: Option<u64>) -> CliResult<Option<u64>> {
    match (cli.seed, own) {
        (Some(a), Some(b)) if a != b => {
            fail(format!("--seed is given twice with different values ({a} before the command, {b} after it)"))
        }
        (a, b) => Ok(b.or(a)),
    }
}

/// Refuse `--seed` (before the command) for a command that draws nothing at random.
fn no_seed(cli: &Cli, command: &str) -> CliResult {
    match cli.seed {
        Some(s) => fail(format!("--seed {s} does not apply to `squall {command}`: it draws nothing at random")),
        None => Ok(()),
    }
}

/// Dispatch a parsed command line.
pub fn run(cli: &Cli) -> CliResult {
    match &cli.command {
        Command::Profile(a) => no_seed(cli, "profile").and_then(|()| profile::run(a)),
        Command::Turbulence(a) => turbulence::run(a, seed(cli, a.seed)?.unwrap_or(1)),
        Command::Box_(a) => boxcmd::run(a, seed(cli, a.seed)?.unwrap_or(1)),
        Command::Downburst(c) => no_seed(cli, "downburst").and_then(|()| downburst::run(c)),
        Command::Run(a) => sim::run(a, seed(cli, a.seed)?),
        Command::Campaign(c) => {
            let s = match c {
                CampaignCommand::Run(a) => seed(cli, a.seed)?,
                CampaignCommand::Merge(_) => {
                    no_seed(cli, "campaign merge")?;
                    None
                }
            };
            campaign::run(c, s)
        }
        Command::Demo(a) => sim::demo(a, seed(cli, a.seed)?.unwrap_or(1)),
        Command::Stats(c) => {
            let s = match c {
                StatsCommand::LatinSquare(a) => seed(cli, a.seed)?,
                StatsCommand::Anova(_) | StatsCommand::Paired(_) => {
                    no_seed(cli, "stats")?;
                    None
                }
            };
            stats::run(c, s)
        }
        Command::Modes(a) => no_seed(cli, "modes").and_then(|()| modes::run(a)),
        Command::Verify(a) => verify::run(a, seed(cli, a.seed)?.unwrap_or(1)),
        Command::Atmosphere(a) => atmosphere::run(a, seed(cli, a.seed)?),
        Command::Part60(a) => no_seed(cli, "part60").and_then(|()| part60::run(a)),
    }
}
