//! Command-line definitions (clap derive). Units are in every option name.
//!
//! Here are the top level ([`Cli`], [`Command`]) and the pieces several commands share;
//! each command's own options are defined next to its code in `commands/`.

use clap::{Parser, Subcommand, ValueEnum};

pub use crate::commands::atmosphere::AtmosphereArgs;
pub use crate::commands::boxcmd::BoxArgs;
pub use crate::commands::campaign::CampaignCommand;
pub use crate::commands::downburst::DownburstCommand;
pub use crate::commands::modes::ModesArgs;
pub use crate::commands::part60::Part60Args;
pub use crate::commands::profile::ProfileArgs;
pub use crate::commands::sim::{DemoArgs, RunArgs};
pub use crate::commands::stats::StatsCommand;
pub use crate::commands::turbulence::TurbulenceArgs;
pub use crate::commands::verify::VerifyArgs;

/// squall: turbulence, gusts, wind shear and downbursts for flight simulators
/// (Robinson & Reid, J. Aircraft 1990), coupled into an aircraft's equations of motion.
#[derive(Debug, Parser)]
#[command(name = "squall", version, propagate_version = true)]
pub struct Cli {
    /// Master seed for the commands that draw at random (turbulence, box, atmosphere, run,
    /// campaign run, demo, verify, stats latin-square); the same as giving --seed after the
    /// command, where its --help says what it seeds and its default. Given on the command
    /// line it wins over a scenario or campaign file's seed. Other commands refuse it.
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print turbulence intensities, length scales and the mean wind at a height.
    Profile(ProfileArgs),
    /// Generate a turbulence time history (Dryden, von Kármán, M1, SDG) as CSV, with an
    /// optional PSD-versus-theory plot.
    Turbulence(TurbulenceArgs),
    /// Generate a 3-D spectral turbulence box (M3/M4) as .npy, HAWC2 or TurbSim binary files.
    #[command(name = "box")]
    Box_(BoxArgs),
    /// Sample, draw or fit downburst models.
    #[command(subcommand)]
    Downburst(DownburstCommand),
    /// Fly one scenario (TOML) and write its time history, summary and plots.
    Run(RunArgs),
    /// Fly many scenarios and seeds in parallel, in shards, and merge shards.
    #[command(subcommand)]
    Campaign(CampaignCommand),
    /// Run the paper's study on the built-in scenarios and write DIR/report.md.
    Demo(DemoArgs),
    /// Evaluation statistics: ANOVA, paired comparisons, Latin squares.
    #[command(subcommand)]
    Stats(StatsCommand),
    /// Write the verification report (every model against its theory): DIR/verification.md
    /// and plots.
    Verify(VerifyArgs),
    /// Trim at a scenario's start, linearise the equations of motion there and print the five
    /// natural modes (controls fixed; with and without the pilot's yaw damper).
    Modes(ModesArgs),
    /// Sample a scenario's [atmosphere] along a recorded trajectory (CSV in, CSV out): the
    /// wind, gust rates, wind rates and F-factor an aircraft on that path meets.
    Atmosphere(AtmosphereArgs),
    /// Windshear check in the manner of 14 CFR Part 60 App. A Att. 5 (certification-style,
    /// not a qualification): fly every run of the list and write DIR/part60.md, tables as
    /// CSV and plots.
    Part60(Part60Args),
}

// Shared by `squall profile` and `squall turbulence --height-m`.

/// Which intensity/scale model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ProfileModel {
    /// MIL-F-8785C (low altitude below 1000 ft, exceedance curves above 2000 ft).
    #[value(name = "mil-f-8785c")]
    MilF8785c,
    /// ESDU 85020 neutral boundary layer.
    #[value(name = "esdu-85020")]
    Esdu85020,
}

/// MIL-F-8785C severity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SeverityArg {
    /// W20 = 15 kt, exceedance 1e-2.
    Light,
    /// W20 = 30 kt, exceedance 1e-3.
    Moderate,
    /// W20 = 45 kt, exceedance 1e-5.
    Severe,
}

// Shared by `squall demo --pilots` and `squall stats latin-square --n`.

/// A count that must be at least 1 (negative and zero values named in the message).
fn at_least_one_i128(s: &str) -> Result<i128, String> {
    let v: i128 = s.trim().parse().map_err(|_| format!("must be a whole number ≥ 1, got {s:?}"))?;
    if v < 1 {
        return Err(format!("must be ≥ 1, got {v}"));
    }
    Ok(v)
}

pub(crate) fn at_least_one_u64(s: &str) -> Result<u64, String> {
    let v = at_least_one_i128(s)?;
    u64::try_from(v).map_err(|_| format!("must be at most {}, got {v}", u64::MAX))
}

pub(crate) fn at_least_one_usize(s: &str) -> Result<usize, String> {
    let v = at_least_one_i128(s)?;
    usize::try_from(v).map_err(|_| format!("must be at most {}, got {v}", usize::MAX))
}
