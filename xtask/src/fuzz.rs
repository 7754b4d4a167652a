//! Stage: a short libFuzzer run of every target in `fuzz/`.
//!
//! The targets are cargo-fuzz targets (`cargo fuzz run NAME` works on them for a long
//! run). This stage does not need cargo-fuzz: it builds them the way `cargo fuzz build
//! --sanitizer none` does — release, debug assertions on, `--cfg fuzzing` and LLVM's
//! SanitizerCoverage passes given to rustc with `-C` flags, which stable rustc takes, for
//! the host target only so that build scripts and proc-macros stay uninstrumented — into
//! `TARGET/fuzz/`. No AddressSanitizer: squall and its readers are safe Rust (`unsafe` is
//! forbidden outside the C-ABI crate, which no target links), so what a fuzzer can find is
//! a panic, an abort, a hang or a runaway allocation, which libFuzzer catches itself; ASan
//! would cost a second instrumented build and twice the run time for nothing it could add.
//!
//! Each target runs for [`SECONDS_PER_TARGET`] from a working corpus under
//! `TARGET/fuzz-corpus/<target>` seeded from the committed `fuzz/corpus/<target>` (which
//! libFuzzer only reads), under a 2 GiB RSS limit and a 20 s per-input timeout, as many at
//! once as there are cores; a crash, a timeout or running out of memory fails the target,
//! its log is printed and the reproducer is left in `fuzz/artifacts/<target>/`. The stage
//! is skipped, with the reason, only where the toolchain cannot be had: no C++ compiler
//! for libFuzzer's runtime (libfuzzer-sys builds it), or a platform libFuzzer does not run
//! on. `SQUALL_FUZZ_SMOKE=0` skips it by request (say so when you report a run).

use crate::{Context, Counts, Outcome};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

/// Seconds of fuzzing per target (libFuzzer's `-max_total_time`).
pub const SECONDS_PER_TARGET: u32 = 20;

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

/// The rustc flags of `cargo fuzz build --sanitizer none` (cargo-fuzz 0.12/0.13): coverage
/// counters, the PC table and comparison tracing for libFuzzer, and `cfg(fuzzing)`.
const COVERAGE_FLAGS: &[&str] = &[
    "--cfg",
    "fuzzing",
    "-Cpasses=sancov-module",
    "-Cllvm-args=-sanitizer-coverage-level=4",
    "-Cllvm-args=-sanitizer-coverage-inline-8bit-counters",
    "-Cllvm-args=-sanitizer-coverage-pc-table",
    "-Cllvm-args=-sanitizer-coverage-trace-compares",
    "-Cdebug-assertions",
    "-Coverflow-checks",
];

/// Run the stage.
pub fn fuzz_smoke(cx: &Context) -> Result<Outcome, String> {
    if std::env::var_os("SQUALL_FUZZ_SMOKE").is_some_and(|v| v == "0") {
        return Ok(Outcome::skipped("skipped by request (SQUALL_FUZZ_SMOKE=0)".into()));
    }
    if !(cfg!(target_os = "linux") || cfg!(target_os = "macos")) {
        return Ok(Outcome::skipped("libFuzzer (libfuzzer-sys) runs on Linux and macOS only".into()));
    }
    let cxx = std::env::var("CXX").unwrap_or_else(|_| "c++".into());
    if Command::new(&cxx).arg("--version").stdout(Stdio::null()).stderr(Stdio::null()).status().is_err() {
        return Ok(Outcome::skipped(format!("no C++ compiler ({cxx}) to build libFuzzer's runtime")));
    }
    check_target_list(&cx.root)?;
    let host = host_triple()?;
    let build_dir = cx.target_dir.join("fuzz");
    let t0 = Instant::now();
    let status = Command::new(&cx.cargo)
        .current_dir(cx.root.join("fuzz"))
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .env("RUSTFLAGS", COVERAGE_FLAGS.join(" "))
        .env("CARGO_TARGET_DIR", &build_dir)
        // A smoke run needs the coverage, not the speed of opt-level 3: at opt-level 1 the
        // build takes 2 min 18 s instead of 2 min 47 s on 2 idle cores (`cargo fuzz run`
        // for a long run keeps the release profile's opt-level 3).
        .env("CARGO_PROFILE_RELEASE_OPT_LEVEL", "1")
        .args(["build", "--release", "--locked", "--bins", "--target", &host])
        .status()
        .map_err(|e| format!("cannot start {}: {e}", cx.cargo))?;
    if !status.success() {
        return Err("building the fuzz targets failed (see the output above)".into());
    }
    println!("xtask: fuzz targets built in {:.1} s", t0.elapsed().as_secs_f64());
    // The npy target's seed is made by the tool, not committed (fuzz/corpus/npy/.gitignore).
    let squall = crate::build_cli(cx)?;
    let npy_work = cx.target_dir.join("fuzz-corpus").join("npy");
    std::fs::create_dir_all(&npy_work).map_err(|e| format!("cannot make {}: {e}", npy_work.display()))?;
    let made = Command::new(&squall)
        .args(["--seed", "1", "box", "--n", "8", "4", "4", "--spacing-m", "2", "2", "2"])
        .args(["--sigma-m-s", "1", "--length-scale-m", "4", "--out"])
        .arg(npy_work.join("box-8x4x4.npy"))
        .stdout(Stdio::null())
        .status()
        .map_err(|e| format!("cannot start {}: {e}", squall.display()))?;
    if !made.success() {
        return Err(format!("{} box could not make the npy target's seed", squall.display()));
    }
    let bin_dir = build_dir.join(&host).join("release");
    let logs = cx.target_dir.join("fuzz-logs");
    std::fs::create_dir_all(&logs).map_err(|e| format!("cannot make {}: {e}", logs.display()))?;
    let parallel = std::thread::available_parallelism().map_or(1, |n| n.get()).min(TARGETS.len());
    let mut counts = Counts::default();
    for batch in TARGETS.chunks(parallel) {
        let mut running = Vec::new();
        for (target, max_len) in batch {
            running.push((*target, start_target(cx, &bin_dir, &logs, target, *max_len)?));
        }
        for (target, (mut child, log, t0)) in running {
            let status = child.wait().map_err(|e| format!("fuzz {target}: {e}"))?;
            let secs = t0.elapsed().as_secs_f64();
            if status.success() {
                println!("xtask: fuzz {target}: nothing found in {secs:.1} s ({})", final_stats(&log));
                counts.passed += 1;
            } else {
                let text = std::fs::read_to_string(&log).unwrap_or_default();
                let tail: Vec<&str> = text.lines().rev().take(40).collect();
                for l in tail.iter().rev() {
                    println!("  {l}");
                }
                println!(
                    "xtask: fuzz {target}: FAILED after {secs:.1} s ({status}); log {}, reproducer in {}",
                    log.display(),
                    cx.root.join("fuzz/artifacts").join(target).display()
                );
                counts.failed += 1;
            }
        }
    }
    Ok(Outcome { success: counts.failed == 0, counts, skipped: None })
}

/// Start one target's run in the background; its libFuzzer output goes to a log file.
fn start_target(
    cx: &Context,
    bin_dir: &Path,
    logs: &Path,
    target: &str,
    max_len: usize,
) -> Result<(std::process::Child, PathBuf, Instant), String> {
    let work = cx.target_dir.join("fuzz-corpus").join(target);
    std::fs::create_dir_all(&work).map_err(|e| format!("cannot make {}: {e}", work.display()))?;
    let artifacts = cx.root.join("fuzz/artifacts").join(target);
    std::fs::create_dir_all(&artifacts).map_err(|e| format!("cannot make {}: {e}", artifacts.display()))?;
    let log = logs.join(format!("{target}.log"));
    let file = std::fs::File::create(&log).map_err(|e| format!("cannot write {}: {e}", log.display()))?;
    let err = file.try_clone().map_err(|e| format!("{}: {e}", log.display()))?;
    let child = Command::new(bin_dir.join(target))
        .arg(&work)
        .arg(cx.root.join("fuzz/corpus").join(target))
        .arg(format!("-max_total_time={SECONDS_PER_TARGET}"))
        .arg(format!("-max_len={max_len}"))
        .arg("-rss_limit_mb=2048")
        .arg("-timeout=20")
        .arg("-print_final_stats=1")
        .arg(format!("-artifact_prefix={}/", artifacts.display()))
        .stdout(file)
        .stderr(err)
        .spawn()
        .map_err(|e| format!("cannot start fuzz target {target} in {}: {e}", bin_dir.display()))?;
    Ok((child, log, Instant::now()))
}

/// "N runs, corpus M" from a libFuzzer log's final statistics.
fn final_stats(log: &Path) -> String {
    let text = std::fs::read_to_string(log).unwrap_or_default();
    let stat = |name: &str| {
        text.lines().find_map(|l| l.strip_prefix(name).map(|v| v.trim_start_matches([':', ' ']).trim().to_string()))
    };
    match (stat("stat::number_of_executed_units"), stat("stat::new_units_added")) {
        (Some(runs), Some(new)) => format!("{runs} inputs run, {new} new in the corpus"),
        _ => "no final statistics in the log".into(),
    }
}

/// The host's target triple, from `rustc -vV`.
fn host_triple() -> Result<String, String> {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = Command::new(&rustc).arg("-vV").output().map_err(|e| format!("cannot start {rustc}: {e}"))?;
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .find_map(|l| l.strip_prefix("host: ").map(str::to_string))
        .ok_or_else(|| format!("{rustc} -vV names no host"))
}

/// The `[[bin]]` names of fuzz/Cargo.toml must be the table's: a new target is not silently
/// left out of the smoke run.
fn check_target_list(root: &Path) -> Result<(), String> {
    let manifest = root.join("fuzz/Cargo.toml");
    let text = std::fs::read_to_string(&manifest).map_err(|e| format!("cannot read {}: {e}", manifest.display()))?;
    let mut listed = bin_names(&text);
    listed.sort();
    let mut known: Vec<String> = TARGETS.iter().map(|(t, _)| t.to_string()).collect();
    known.sort();
    if listed == known {
        Ok(())
    } else {
        Err(format!(
            "{} declares the targets [{}] but xtask/src/fuzz.rs TARGETS has [{}]",
            manifest.display(),
            listed.join(", "),
            known.join(", ")
        ))
    }
}

/// The `name` of every `[[bin]]` table of a Cargo manifest.
fn bin_names(manifest: &str) -> Vec<String> {
    let mut names = Vec::new();
    let mut in_bin = false;
    for line in manifest.lines().map(str::trim) {
        if line.starts_with('[') {
            in_bin = line == "[[bin]]";
        } else if in_bin
            && let Some(v) = line.strip_prefix("name").map(str::trim_start).and_then(|v| v.strip_prefix('='))
        {
            names.push(v.trim().trim_matches('"').to_string());
        }
    }
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_target_has_a_source_and_a_committed_corpus() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
        check_target_list(root).unwrap();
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

    #[test]
    fn reads_bin_names_from_a_manifest() {
        let m = "[package]\nname = \"x\"\n\n[[bin]]\nname = \"a\"\npath = \"a.rs\"\n\n[[bin]]\nname=\"b\"\n[profile.release]\n";
        assert_eq!(bin_names(m), ["a", "b"]);
    }
}
