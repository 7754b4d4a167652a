//! `squall campaign run|merge`: many scenarios × seeds in parallel, in shards, and the
//! merge of shard files; with the helpers `squall demo` shares.

use super::sim::werr;
use crate::error::{CliError, CliResult, fail};
use crate::output::Output;
use clap::{Args, Subcommand};
use squall_sim::campaign::{Campaign, Shard, ShardResult, merge};
use std::path::{Path, PathBuf};

pub(super) fn progress_bar(n: u64, msg: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(n);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} runs ({elapsed})")
            .expect("valid template"),
    );
    bar.set_message(msg.to_string());
    bar
}

pub(super) fn write_json(path: &Path, r: &ShardResult) -> CliResult {
    let json = serde_json::to_string_pretty(r).map_err(|e| werr(path, e))?;
    std::fs::write(path, json).map_err(|e| werr(path, e))
}

/// `squall campaign …`.
#[derive(Debug, Subcommand)]
pub enum CampaignCommand {
    /// Fly a campaign file's scenarios × seeds (or one shard of them) and write the results
    /// as JSON.
    Run(CampaignRunArgs),
    /// Merge shard files of one campaign into one results file.
    Merge(CampaignMergeArgs),
}

/// `squall campaign run`.
#[derive(Debug, Args)]
pub struct CampaignRunArgs {
    /// Campaign file (TOML: name, scenarios = [...], seeds = { first, count }).
    pub campaign: std::path::PathBuf,
    /// Results file (JSON).
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Run only shard I of N (1-based), e.g. 2/8 for the second of eight batch jobs.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// First seed: the runs fly seeds N … N + seeds.count − 1, winning over the campaign
    /// file's seeds.first (absent: the file's seeds; the scenario files' own `seed` keys
    /// are never used by a campaign).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
}

/// `squall campaign merge`.
#[derive(Debug, Args)]
pub struct CampaignMergeArgs {
    /// Shard files written by `squall campaign run --shard`.
    #[arg(required = true)]
    pub shards: Vec<std::path::PathBuf>,
    /// Merged results file (JSON).
    #[arg(long)]
    pub out: std::path::PathBuf,
}

/// `squall campaign …`; `seed` is `campaign run --seed`, the first seed replacing the
/// file's `seeds.first` (the count kept).
pub fn run(c: &CampaignCommand, seed: Option<u64>) -> CliResult {
    match c {
        CampaignCommand::Run(a) => {
            let mut camp = Campaign::load(&a.campaign)?;
            if let Some(first) = seed {
                camp.seeds = seed_range(first, camp.seeds.len() as u64, "--seed", "the campaign's seeds.count")?;
            }
            let shard = match &a.shard {
                Some(s) => Shard::parse(s)?,
                None => Shard::ALL,
            };
            squall_sim::campaign::worker_threads(a.threads)?;
            let out = Output::reserve(&a.out)?;
            let n = (0..camp.len()).filter(|i| i % shard.count as usize == (shard.index - 1) as usize).count();
            let bar = progress_bar(n as u64, &camp.name);
            let r = camp.run_shard(shard, a.threads, &|| bar.inc(1))?;
            bar.finish_and_clear();
            write_json(out.path(), &r).map_err(|e| out.named(e))?;
            out.commit()?;
            let failed: Vec<_> = r.runs.iter().filter_map(|x| x.result.as_ref().err().map(|e| (x, e))).collect();
            println!(
                "{}: shard {}/{} — {} runs, {} failed; wrote {}",
                camp.name,
                shard.index,
                shard.count,
                r.runs.len(),
                failed.len(),
                a.out.display()
            );
            if failed.is_empty() {
                return Ok(());
            }
            // runs are numbered from 1 in messages (the JSON's `index` counts from 0)
            for (x, e) in &failed {
                eprintln!(
                    "failed: run {} of {}, scenario {}, seed {}: {e}",
                    x.index + 1,
                    r.total_runs,
                    x.scenario,
                    x.seed
                );
            }
            fail(format!(
                "{} of {} runs failed (listed above; their errors are also in {})",
                failed.len(),
                r.runs.len(),
                a.out.display()
            ))
        }
        CampaignCommand::Merge(a) => {
            let out = Output::reserve(&a.out)?;
            let mut shards = Vec::new();
            for p in &a.shards {
                let text = squall::limits::read_text(p)?;
                let s: ShardResult = serde_json::from_str(&text)
                    .map_err(|e| CliError(format!("{} is not a squall shard file: {e}", p.display())))?;
                shards.push(s);
            }
            check_shards(&a.shards, &shards)?;
            let m = merge(&shards)?;
            write_json(out.path(), &m).map_err(|e| out.named(e))?;
            out.commit()?;
            println!(
                "merged {} shards, {} runs of {}; wrote {}",
                shards.len(),
                m.runs.len(),
                m.campaign,
                a.out.display()
            );
            Ok(())
        }
    }
}

/// Refuse shard files of different campaigns, or holding the same run, naming the files
/// (runs numbered from 1, as in every message).
fn check_shards(paths: &[PathBuf], shards: &[ShardResult]) -> CliResult {
    let (Some(p0), Some(s0)) = (paths.first(), shards.first()) else { return Ok(()) };
    let mut seen: std::collections::HashMap<usize, &Path> = std::collections::HashMap::new();
    for (p, s) in paths.iter().zip(shards) {
        if s.fingerprint != s0.fingerprint || s.campaign != s0.campaign || s.total_runs != s0.total_runs {
            return fail(format!(
                "{} holds campaign {:?} ({} runs, fingerprint {}) but {} holds {:?} ({} runs, fingerprint {}): refusing to merge",
                p.display(),
                s.campaign,
                s.total_runs,
                s.fingerprint,
                p0.display(),
                s0.campaign,
                s0.total_runs,
                s0.fingerprint
            ));
        }
        for r in &s.runs {
            if let Some(q) = seen.insert(r.index, p) {
                let how = if q == p.as_path() { "is given twice" } else { "overlaps" };
                return fail(format!(
                    "{} and {} both hold run {} of {} (scenario {}, seed {}): {} {how}; merge each shard once",
                    q.display(),
                    p.display(),
                    r.index + 1,
                    s.total_runs,
                    r.scenario,
                    r.seed,
                    p.display()
                ));
            }
        }
    }
    Ok(())
}

/// Seeds `first` … `first + count − 1`, or an error naming both options when the last
/// would pass the largest seed.
pub(super) fn seed_range(first: u64, count: u64, first_name: &str, count_name: &str) -> CliResult<Vec<u64>> {
    match first.checked_add(count.saturating_sub(1)) {
        Some(last) => Ok((first..=last).collect()),
        None => fail(format!(
            "{first_name} {first} with {count_name} = {count} runs past the largest seed {}: {first_name} must be at most {}",
            u64::MAX,
            u64::MAX - (count - 1)
        )),
    }
}
