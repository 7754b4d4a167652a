//! Campaigns: many scenarios × seeds, in parallel (rayon), deterministic, splittable into
//! shards for several machines or batch-array jobs, and merged back.
//!
//! Run `i` of a campaign is scenario `i / n_seeds` flown with seed `seeds[i % n_seeds]`;
//! shard `k` of `N` (1-based) takes the runs with `i % N == k − 1`. Each run depends only
//! on its scenario and seed, so on one platform, with one binary, results are the same bits
//! whatever the thread count or sharding, and merged shards equal the unsharded file byte
//! for byte (shards flown on machines with a different libm or CPU may differ in the last
//! bits: see squall's Reproducibility notes). A shard file carries the campaign's fingerprint (FNV-1a over the name, the
//! canonical scenarios and the seeds) and [`merge`] refuses shards of different campaigns,
//! duplicates and gaps.

use crate::scenario::{Scenario, load};
use crate::sim::Summary;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use squall::error::{Error, Result};
use std::path::{Path, PathBuf};

/// The campaign file (TOML).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignFile {
    /// Name.
    pub name: String,
    /// Scenario files, relative to the campaign file.
    pub scenarios: Vec<PathBuf>,
    /// Seeds: `first` … `first + count − 1`.
    pub seeds: SeedRange,
}

/// A range of seeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeedRange {
    /// First seed.
    pub first: u64,
    /// How many (1 … 100 000).
    pub count: u64,
}

/// A loaded campaign.
#[derive(Debug, Clone)]
pub struct Campaign {
    /// Name.
    pub name: String,
    /// Scenarios with the directory their relative paths resolve against.
    pub scenarios: Vec<(Scenario, PathBuf)>,
    /// Seeds.
    pub seeds: Vec<u64>,
}

/// Which part of a campaign to run: shard `index` (1-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1 … count.
    pub index: u32,
    /// Number of shards.
    pub count: u32,
}

impl Shard {
    /// The whole campaign.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Parse `I/N`.
    pub fn parse(s: &str) -> Result<Self> {
        let bad = || Error::Invalid(format!("--shard must be I/N with 1 ≤ I ≤ N ≤ 10000, got {s:?}"));
        let (a, b) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (u32, u32) = (a.trim().parse().map_err(|_| bad())?, b.trim().parse().map_err(|_| bad())?);
        if index == 0 || count == 0 || index > count || count > 10_000 {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

/// One run's record. In JSON: `index`, `scenario`, `seed`, `status` (`"ok"` or
/// `"failed"`), then `summary` (ok) or `error` (failed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "RunRecordJson", try_from = "RunRecordJson")]
pub struct RunRecord {
    /// Index in the campaign (from 0; messages count runs from 1).
    pub index: usize,
    /// Scenario name.
    pub scenario: String,
    /// Seed.
    pub seed: u64,
    /// The summary, or the error that stopped the run.
    pub result: std::result::Result<Summary, String>,
}

/// A run's outcome in the results file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RunStatus {
    /// Flown to its end; `summary` holds the metrics.
    Ok,
    /// Stopped by an error; `error` says why.
    Failed,
}

/// [`RunRecord`] as the results file spells it.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RunRecordJson {
    index: usize,
    scenario: String,
    seed: u64,
    status: RunStatus,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    summary: Option<Summary>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    error: Option<String>,
}

impl From<RunRecord> for RunRecordJson {
    fn from(r: RunRecord) -> Self {
        let (status, summary, error) = match r.result {
            Ok(s) => (RunStatus::Ok, Some(s), None),
            Err(e) => (RunStatus::Failed, None, Some(e)),
        };
        Self { index: r.index, scenario: r.scenario, seed: r.seed, status, summary, error }
    }
}

impl TryFrom<RunRecordJson> for RunRecord {
    type Error = String;
    fn try_from(j: RunRecordJson) -> std::result::Result<Self, String> {
        let result = match (j.status, j.summary, j.error) {
            (RunStatus::Ok, Some(s), None) => Ok(s),
            (RunStatus::Failed, None, Some(e)) => Err(e),
            (st, _, _) => {
                return Err(format!(
                    "run {} (index {}): status {} needs {} alone",
                    j.index + 1,
                    j.index,
                    if st == RunStatus::Ok { "\"ok\"" } else { "\"failed\"" },
                    if st == RunStatus::Ok { "a summary" } else { "an error" }
                ));
            }
        };
        Ok(Self { index: j.index, scenario: j.scenario, seed: j.seed, result })
    }
}

/// A shard's results (the shard file, JSON).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardResult {
    /// Campaign name.
    pub campaign: String,
    /// Fingerprint of the campaign definition.
    pub fingerprint: String,
    /// Which shard.
    pub shard: Shard,
    /// Runs in the whole campaign.
    pub total_runs: usize,
    /// This shard's runs, by index.
    pub runs: Vec<RunRecord>,
}

fn fnv1a(bytes: &[u8], mut h: u64) -> u64 {
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

impl Campaign {
    /// Load a campaign file and its scenarios.
    pub fn load(path: &Path) -> Result<Self> {
        // Bounded: a device or binary file named as a campaign is an error, not an endless read.
        let text = squall::limits::read_text(path).map_err(|e| Error::Invalid(format!("campaign: {e}")))?;
        let f: CampaignFile = toml::from_str(&text)
            .map_err(|e| squall::atmosphere::config::toml_error(&text, &path.display().to_string(), &e))?;
        if f.scenarios.is_empty() {
            return Err(Error::Invalid(format!("{}: scenarios must list at least one file", path.display())));
        }
        if !(1..=100_000).contains(&f.seeds.count) {
            return Err(Error::Invalid(format!(
                "{}: seeds.count must be within [1, 100000], got {}",
                path.display(),
                f.seeds.count
            )));
        }
        if f.seeds.first.checked_add(f.seeds.count - 1).is_none() {
            return Err(Error::Invalid(format!(
                "{}: seeds.first + seeds.count − 1 must not exceed {} (the largest seed), got first = {}, count = {}",
                path.display(),
                u64::MAX,
                f.seeds.first,
                f.seeds.count
            )));
        }
        let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        let mut scenarios = Vec::new();
        for s in &f.scenarios {
            let p = dir.join(s);
            let sc = load(&p)?;
            // results are keyed by scenario name: two scenarios of one name could not be told apart
            if scenarios.iter().any(|(o, _): &(Scenario, PathBuf)| o.name == sc.name) {
                return Err(Error::Invalid(format!(
                    "{}: scenarios: {} has the name {:?} of an earlier scenario; names must be unique (the results are keyed by them)",
                    path.display(),
                    p.display(),
                    sc.name
                )));
            }
            scenarios.push((sc, p.parent().unwrap_or(Path::new(".")).to_path_buf()));
        }
        Ok(Self { name: f.name, scenarios, seeds: (f.seeds.first..=f.seeds.first + (f.seeds.count - 1)).collect() })
    }

    /// Number of runs.
    pub fn len(&self) -> usize {
        self.scenarios.len() * self.seeds.len()
    }

    /// True with no runs.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The fingerprint (hex).
    pub fn fingerprint(&self) -> String {
        let mut h = fnv1a(self.name.as_bytes(), 0xcbf2_9ce4_8422_2325);
        for (s, _) in &self.scenarios {
            let canon = serde_json::to_string(s).unwrap_or_default();
            h = fnv1a(canon.as_bytes(), h);
        }
        for s in &self.seeds {
            h = fnv1a(&s.to_le_bytes(), h);
        }
        format!("{h:016x}")
    }

    /// Fly run `index`.
    pub fn run_one(&self, index: usize) -> RunRecord {
        let (sc, dir) = &self.scenarios[index / self.seeds.len()];
        let seed = self.seeds[index % self.seeds.len()];
        let result =
            sc.build(seed, dir).and_then(|sim| sim.run()).map(|r| r.summary).map_err(|e| format!("{}: {e}", sc.name));
        RunRecord { index, scenario: sc.name.clone(), seed, result }
    }

    /// Fly one shard on `threads` threads (0 = all cores; at most [`MAX_THREADS`], and
    /// no more than 4 per core are started), calling `progress` after each run.
    pub fn run_shard(&self, shard: Shard, threads: usize, progress: &(dyn Fn() + Sync)) -> Result<ShardResult> {
        let threads = worker_threads(threads)?;
        let indices: Vec<usize> =
            (0..self.len()).filter(|i| i % shard.count as usize == (shard.index - 1) as usize).collect();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| Error::Invalid(format!("cannot start the thread pool: {e}")))?;
        let runs = pool.install(|| {
            indices
                .par_iter()
                .map(|&i| {
                    let r = self.run_one(i);
                    progress();
                    r
                })
                .collect()
        });
        Ok(ShardResult {
            campaign: self.name.clone(),
            fingerprint: self.fingerprint(),
            shard,
            total_runs: self.len(),
            runs,
        })
    }
}

/// The most worker threads a campaign accepts.
pub const MAX_THREADS: usize = 1024;

/// The threads to start for a request of `threads` (0 = all cores): an error above
/// [`MAX_THREADS`], otherwise at most 4 per available core (more only contend).
pub fn worker_threads(threads: usize) -> Result<usize> {
    if threads > MAX_THREADS {
        return Err(Error::Invalid(format!(
            "--threads must be within [0, {MAX_THREADS}] (0 = all cores), got {threads}"
        )));
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    Ok(threads.min(4 * cores))
}

/// Merge shard results into one, in run order. Refuses shards of different campaigns,
/// overlapping shards and incomplete sets.
pub fn merge(shards: &[ShardResult]) -> Result<ShardResult> {
    let first = shards.first().ok_or_else(|| Error::Invalid("merge needs at least one shard".into()))?;
    for s in shards {
        if s.fingerprint != first.fingerprint || s.campaign != first.campaign || s.total_runs != first.total_runs {
            return Err(Error::Invalid(format!(
                "shard {}/{} belongs to campaign {:?} ({}), not {:?} ({}): refusing to merge",
                s.shard.index, s.shard.count, s.campaign, s.fingerprint, first.campaign, first.fingerprint
            )));
        }
    }
    // The shards' own runs bound the table: a total beyond them is a gap, found without
    // allocating the (possibly corrupted, enormous) total.
    let present: usize = shards.iter().map(|s| s.runs.len()).sum();
    if first.total_runs > present {
        let mut have: Vec<usize> = shards.iter().flat_map(|s| s.runs.iter().map(|r| r.index)).collect();
        have.sort_unstable();
        have.dedup();
        let missing = have.iter().enumerate().find(|(k, i)| *k != **i).map_or(have.len(), |(k, _)| k);
        return Err(Error::Invalid(format!(
            "{} runs are missing (the first is run {} of {}, counting from 1): a shard is absent",
            first.total_runs - have.iter().filter(|i| **i < first.total_runs).count(),
            missing + 1,
            first.total_runs
        )));
    }
    let mut slots: Vec<Option<RunRecord>> = vec![None; first.total_runs];
    for s in shards {
        for r in &s.runs {
            if r.index >= slots.len() {
                return Err(Error::Invalid(format!(
                    "run {} (index {}) is outside the campaign's {} runs",
                    r.index + 1,
                    r.index,
                    slots.len()
                )));
            }
            if slots[r.index].is_some() {
                return Err(Error::Invalid(format!(
                    "run {} of {} (counting from 1) appears in more than one shard",
                    r.index + 1,
                    slots.len()
                )));
            }
            slots[r.index] = Some(r.clone());
        }
    }
    if let Some(missing) = slots.iter().position(|s| s.is_none()) {
        let n = slots.iter().filter(|s| s.is_none()).count();
        return Err(Error::Invalid(format!(
            "{n} runs are missing (the first is run {} of {}, counting from 1): a shard is absent",
            missing + 1,
            slots.len()
        )));
    }
    Ok(ShardResult {
        campaign: first.campaign.clone(),
        fingerprint: first.fingerprint.clone(),
        shard: Shard::ALL,
        total_runs: first.total_runs,
        runs: slots.into_iter().flatten().collect(),
    })
}
