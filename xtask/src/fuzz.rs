//! Stage: a short libFuzzer run of every target in `fuzz/` (`cargo fuzz`).
//!
//! cargo-fuzz is installed into `TARGET/tools` when missing (`cargo install cargo-fuzz
//! --locked`). It passes nightly-only flags (`-Zsanitizer=address`); on a stable toolchain
//! they are accepted with `RUSTC_BOOTSTRAP=1`, which this stage sets. Where that cannot
//! work (cargo-fuzz cannot be installed, rustc refuses `-Z` flags) the stage is skipped
//! with its reason — counted as skipped, never as passed.
//!
//! Each target runs for [`SECONDS_PER_TARGET`] from a working corpus under
//! `TARGET/fuzz-corpus/<target>` seeded from the committed `fuzz/corpus/<target>` (which
//! libFuzzer only reads), under a 2 GiB RSS limit and a per-input timeout: a crash, an
//! abort, a timeout or running out of memory fails the target, and the reproducer is left
//! in `fuzz/artifacts/<target>/`.

use crate::{Context, Counts, Outcome};
use std::path::PathBuf;
use std::process::Command;

/// Seconds of fuzzing per target (libFuzzer's `-max_total_time`).
pub const SECONDS_PER_TARGET: u32 = 25;

/// Every fuzz target and the longest input it is given (`-max_len`, bytes): the TOML and
/// CSV inputs a few kilobytes, a shard file enough for a few runs' summaries.
pub const TARGETS: &[(&str, usize)] = &[
    ("scenario_toml", 4096),
    ("atmosphere_toml", 4096),
    ("campaign_toml", 1024),
    ("grid_csv", 4096),
    ("stats_csv", 4096),
    ("netcdf", 4096),
    ("npy", 4096),
    ("campaign_merge_json", 32768),
];

/// Run the stage.
pub fn fuzz_smoke(cx: &Context) -> Result<Outcome, String> {
    // Opt-in: a cold run installs cargo-fuzz and builds every target with AddressSanitizer
    // (about 10 minutes on the 2-core machine before the 25 s runs), which would take CI
    // past its 20-minute budget. `SQUALL_FUZZ_SMOKE=1 cargo xtask test` runs it.
    if std::env::var_os("SQUALL_FUZZ_SMOKE").is_none_or(|v| v != "1") {
        return Ok(Outcome::skipped(
            "set SQUALL_FUZZ_SMOKE=1 to run it (a cold run builds cargo-fuzz and the ASan targets, ~10 min)".into(),
        ));
    }
    let cargo_fuzz = match ensure_cargo_fuzz(cx) {
        Ok(p) => p,
        Err(reason) => return Ok(Outcome::skipped(reason)),
    };
    if let Err(reason) = probe_unstable_flags() {
        return Ok(Outcome::skipped(reason));
    }
    let fuzz = |args: &[&str]| {
        let mut c = Command::new(&cargo_fuzz);
        c.current_dir(&cx.root).env("CARGO", &cx.cargo).env("RUSTC_BOOTSTRAP", "1").arg("fuzz").args(args);
        c
    };
    // The list of targets must be the table's: a new target is not silently left out.
    let listed = fuzz(&["list"]).output().map_err(|e| format!("cannot start {}: {e}", cargo_fuzz.display()))?;
    let mut listed: Vec<String> =
        String::from_utf8_lossy(&listed.stdout).lines().map(|l| l.trim().to_string()).collect();
    listed.retain(|l| !l.is_empty());
    listed.sort();
    let mut known: Vec<String> = TARGETS.iter().map(|(t, _)| t.to_string()).collect();
    known.sort();
    if listed != known {
        return Err(format!(
            "cargo fuzz list gives [{}] but xtask/src/fuzz.rs TARGETS has [{}]",
            listed.join(", "),
            known.join(", ")
        ));
    }
    let status = fuzz(&["build"]).status().map_err(|e| format!("cannot start {}: {e}", cargo_fuzz.display()))?;
    if !status.success() {
        return Err("cargo fuzz build failed (see its output above)".into());
    }
    let mut counts = Counts::default();
    for (target, max_len) in TARGETS {
        let work = cx.target_dir.join("fuzz-corpus").join(target);
        std::fs::create_dir_all(&work).map_err(|e| format!("cannot make {}: {e}", work.display()))?;
        let seeds = cx.root.join("fuzz/corpus").join(target);
        let t0 = std::time::Instant::now();
        let status = fuzz(&["run", target])
            .arg(&work)
            .arg(&seeds)
            .arg("--")
            .arg(format!("-max_total_time={SECONDS_PER_TARGET}"))
            .arg(format!("-max_len={max_len}"))
            .arg("-rss_limit_mb=2048")
            .arg("-timeout=20")
            .arg("-print_final_stats=1")
            .status()
            .map_err(|e| format!("cannot start {}: {e}", cargo_fuzz.display()))?;
        let secs = t0.elapsed().as_secs_f64();
        if status.success() {
            println!("xtask: fuzz {target}: nothing found in {secs:.1} s");
            counts.passed += 1;
        } else {
            println!(
                "xtask: fuzz {target}: FAILED after {secs:.1} s (the reproducer is in {})",
                cx.root.join("fuzz/artifacts").join(target).display()
            );
            counts.failed += 1;
        }
    }
    Ok(Outcome { success: counts.failed == 0, counts, skipped: None })
}

/// `TARGET/tools/bin/cargo-fuzz`, installed there first if missing; `Err` is the reason
/// it cannot be had.
fn ensure_cargo_fuzz(cx: &Context) -> Result<PathBuf, String> {
    let root = cx.target_dir.join("tools");
    let bin = root.join("bin").join(format!("cargo-fuzz{}", std::env::consts::EXE_SUFFIX));
    if bin.is_file() {
        return Ok(bin);
    }
    println!("xtask: installing cargo-fuzz into {}", root.display());
    let status = Command::new(&cx.cargo)
        .args(["install", "cargo-fuzz", "--locked", "--root"])
        .arg(&root)
        .status()
        .map_err(|e| format!("cannot start {} install: {e}", cx.cargo))?;
    if !status.success() || !bin.is_file() {
        return Err(format!("cargo install cargo-fuzz --locked --root {} failed", root.display()));
    }
    Ok(bin)
}

/// `Ok` when rustc takes the unstable flags cargo-fuzz passes (with `RUSTC_BOOTSTRAP=1`).
fn probe_unstable_flags() -> Result<(), String> {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = Command::new(&rustc)
        .env("RUSTC_BOOTSTRAP", "1")
        .args(["-Zsanitizer=address", "--print", "cfg"])
        .output()
        .map_err(|e| format!("cannot start {rustc}: {e}"))?;
    if out.status.success() {
        Ok(())
    } else {
        let why = String::from_utf8_lossy(&out.stderr);
        Err(format!(
            "{rustc} refuses the nightly flags cargo fuzz needs even with RUSTC_BOOTSTRAP=1: {}",
            why.lines().next().unwrap_or("no message")
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn every_target_has_a_source_and_a_committed_corpus() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
        for (t, max_len) in TARGETS {
            assert!(root.join("fuzz/fuzz_targets").join(format!("{t}.rs")).is_file(), "{t} has no source");
            let seeds = root.join("fuzz/corpus").join(t);
            let n = std::fs::read_dir(&seeds).map(|d| d.count()).unwrap_or(0);
            assert!(n > 0, "{t} has no committed seeds");
            for e in std::fs::read_dir(&seeds).unwrap() {
                let len = e.unwrap().metadata().unwrap().len();
                assert!(len as usize <= *max_len, "{t}: a seed of {len} bytes is above -max_len={max_len}");
            }
        }
    }
}
