//! The project's task runner, run as `cargo xtask <task>` (an alias in `.cargo/config.toml`).
//!
//! `cargo xtask test [ARGS…]` runs every test stage in [`STAGES`] in order — each one
//! installs what it needs — prints one summary line per stage and a closing total, and exits
//! non-zero if any stage failed. A stage that cannot run on this machine (the fuzz stage
//! without a C++ compiler for libFuzzer) says why and counts as skipped. `ARGS` go to `cargo test`.
//!
//! Only the standard library: the stages are external programs started with
//! [`std::process::Command`], their output passed through and their counts read from it.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::time::Instant;

mod fmu;
mod fuzz;

/// One test stage: a name for the summary and the function that runs it.
struct Stage {
    /// Shown in the summary line.
    name: &'static str,
    /// Runs the stage; an `Err` is a stage that could not run (message for a person).
    run: fn(&Context) -> Result<Outcome, String>,
}

/// Every test stage, in the order they run. A new kind of test (C ABI, FMU) is one more
/// entry here.
const STAGES: &[Stage] = &[
    Stage { name: "cargo test (workspace)", run: cargo_test },
    Stage { name: "python clients (tests/python)", run: python_clients },
    Stage { name: "python package (crates/squall-py)", run: python_package },
    FUZZ_STAGE,
];

/// The fuzz smoke run, also on its own as `cargo xtask fuzz`.
const FUZZ_STAGE: Stage = Stage { name: "fuzz smoke (libFuzzer, fuzz/)", run: fuzz::fuzz_smoke };

/// What every stage may use.
struct Context {
    /// The workspace root.
    root: PathBuf,
    /// Cargo's target directory (`CARGO_TARGET_DIR`, else `ROOT/target`).
    target_dir: PathBuf,
    /// The cargo to run (the one that started xtask).
    cargo: String,
    /// Extra arguments for `cargo test`.
    cargo_test_args: Vec<String>,
}

/// Test counts read from a runner's output.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
struct Counts {
    passed: u64,
    failed: u64,
    skipped: u64,
}

impl std::ops::AddAssign for Counts {
    fn add_assign(&mut self, o: Counts) {
        self.passed += o.passed;
        self.failed += o.failed;
        self.skipped += o.skipped;
    }
}

/// How a stage ended.
struct Outcome {
    /// The runner's exit status was success.
    success: bool,
    counts: Counts,
    /// The stage could not run here, and why (it counts as skipped, not as passed).
    skipped: Option<String>,
}

impl Outcome {
    /// A stage skipped for `reason`: one skipped, nothing passed.
    fn skipped(reason: String) -> Self {
        Self { success: true, counts: Counts { passed: 0, failed: 0, skipped: 1 }, skipped: Some(reason) }
    }
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    match args.next().as_deref() {
        Some("test") => run_stages(STAGES, args.collect()),
        Some("fuzz") => run_stages(&[FUZZ_STAGE], Vec::new()),
        Some("fmu") => fmu::fmu(args.collect()),
        Some("help" | "--help" | "-h") | None => {
            println!("usage: cargo xtask test [ARGS for cargo test…]   every stage");
            println!("       cargo xtask fuzz                           the fuzz smoke stage alone");
            println!("       cargo xtask fmu [--profile P]              the FMU, TARGET/fmu/squall.fmu");
            println!("stages: {}", STAGES.iter().map(|s| s.name).collect::<Vec<_>>().join(", "));
            ExitCode::SUCCESS
        }
        Some(other) => {
            eprintln!("xtask: unknown task \"{other}\"; the tasks are: test, fuzz, fmu");
            ExitCode::from(2)
        }
    }
}

/// Run `stages` in order (`cargo xtask test`: every stage), then the total.
fn run_stages(stages: &[Stage], cargo_test_args: Vec<String>) -> ExitCode {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask/ sits in the workspace root").to_path_buf();
    let target_dir = match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) if !d.is_empty() => {
            let d = PathBuf::from(d);
            if d.is_absolute() { d } else { root.join(d) }
        }
        _ => root.join("target"),
    };
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let cx = Context { root, target_dir, cargo, cargo_test_args };
    let start = Instant::now();
    let mut total = Counts::default();
    let mut lines = Vec::new();
    let mut all_ok = true;
    for stage in stages {
        println!("xtask: == stage {}", stage.name);
        let t0 = Instant::now();
        let line = match (stage.run)(&cx) {
            Ok(Outcome { skipped: Some(reason), counts, .. }) => {
                total += counts;
                format!("skip {}: {reason} ({:.1} s)", stage.name, t0.elapsed().as_secs_f64())
            }
            Ok(o) => {
                total += o.counts;
                let ok = o.success && o.counts.failed == 0 && o.counts.passed > 0;
                all_ok &= ok;
                format!(
                    "{} {}: {} passed, {} failed, {} skipped ({:.1} s){}",
                    if ok { "ok  " } else { "FAIL" },
                    stage.name,
                    o.counts.passed,
                    o.counts.failed,
                    o.counts.skipped,
                    t0.elapsed().as_secs_f64(),
                    if !o.success && o.counts.failed == 0 {
                        " — the runner failed (see its output above)"
                    } else if o.counts.passed == 0 && o.success {
                        " — ran no test"
                    } else {
                        ""
                    }
                )
            }
            Err(e) => {
                all_ok = false;
                format!("FAIL {}: could not run: {e} ({:.1} s)", stage.name, t0.elapsed().as_secs_f64())
            }
        };
        println!("xtask: {line}");
        lines.push(line);
    }
    println!("xtask: ==== summary ({} stages, {:.1} s)", stages.len(), start.elapsed().as_secs_f64());
    for l in &lines {
        println!("xtask: {l}");
    }
    // The closing line: the plain "N passed, N failed, N skipped" over every stage.
    println!("total: {} passed, {} failed, {} skipped", total.passed, total.failed, total.skipped);
    let _ = std::io::stdout().flush();
    if all_ok { ExitCode::SUCCESS } else { ExitCode::FAILURE }
}

/// Stage: `cargo test --workspace --locked ARGS`, counts summed over every `test result:`
/// line (unit, integration and doc tests). The virtualenv is made first, so the FMU test
/// (crates/squall-ffi/tests/fmu.rs) runs FMPy from it (`SQUALL_FMPY_PYTHON`).
fn cargo_test(cx: &Context) -> Result<Outcome, String> {
    let python = ensure_venv(&cx.target_dir.join("xtask-venv"), &cx.root.join("tools/requirements-test.txt"))?;
    let mut cmd = Command::new(&cx.cargo);
    cmd.current_dir(&cx.root)
        .args(["test", "--workspace", "--locked"])
        .args(&cx.cargo_test_args)
        .env("SQUALL_FMPY_PYTHON", &python);
    run_counting(cmd, parse_cargo_line)
}

/// Stage: the Python client tests. A virtualenv in `TARGET/xtask-venv` with exactly
/// `tools/requirements-test.txt` installed (made again only when that file changes), the
/// debug `squall` binary built, then `pytest tests/python` with `SQUALL_BIN` pointing at it.
fn python_clients(cx: &Context) -> Result<Outcome, String> {
    let venv = cx.target_dir.join("xtask-venv");
    let requirements = cx.root.join("tools/requirements-test.txt");
    let python = ensure_venv(&venv, &requirements)?;
    let squall = build_cli(cx)?;
    let mut cmd = Command::new(&python);
    cmd.current_dir(&cx.root)
        .args(["-m", "pytest", "tests/python", "-ra", "-p", "no:cacheprovider"])
        .env("SQUALL_BIN", &squall);
    run_counting(cmd, parse_pytest_line)
}

/// Stage: the `squall` Python package. `tools/requirements-examples.txt` (JSBSim) and
/// `pip install ./crates/squall-py` into the same virtualenv (maturin, pinned in
/// `tools/requirements-test.txt`, as the PEP 517 backend;
/// the dev profile, whose squall and squall-sim the first stage has built already), then
/// `pytest crates/squall-py/tests` with `SQUALL_BIN` pointing at the debug CLI they are
/// compared with.
fn python_package(cx: &Context) -> Result<Outcome, String> {
    let venv = cx.target_dir.join("xtask-venv");
    let python = ensure_venv(&venv, &cx.root.join("tools/requirements-test.txt"))?;
    let squall = build_cli(cx)?;
    // maturin's PEP 517 hooks start the `maturin` of the virtualenv by name.
    let bin = python.parent().expect("the interpreter sits in the virtualenv's bin/").to_path_buf();
    let path = std::env::join_paths(
        std::iter::once(bin).chain(std::env::var_os("PATH").iter().flat_map(std::env::split_paths)),
    )
    .map_err(|e| format!("cannot put the virtualenv on PATH: {e}"))?;
    // the examples' packages (JSBSim), pinned apart from the test tools; quick when present
    let examples = cx.root.join("tools/requirements-examples.txt");
    let ok = Command::new(&python)
        .args(["-m", "pip", "install", "--disable-pip-version-check", "--quiet", "--requirement"])
        .arg(&examples)
        .status()
        .map_err(|e| format!("cannot start {}: {e}", python.display()))?;
    if !ok.success() {
        return Err(format!("pip install --requirement {} failed", examples.display()));
    }
    let ok = Command::new(&python)
        .current_dir(&cx.root)
        .args(["-m", "pip", "install", "--disable-pip-version-check", "--quiet", "--no-build-isolation"])
        .args(["--no-deps", "--force-reinstall", "./crates/squall-py"])
        .env("MATURIN_PEP517_ARGS", "--profile dev --locked")
        .env("PATH", path)
        .env("CARGO_TARGET_DIR", &cx.target_dir)
        .status()
        .map_err(|e| format!("cannot start {}: {e}", python.display()))?;
    if !ok.success() {
        return Err("pip install ./crates/squall-py failed".into());
    }
    let mut cmd = Command::new(&python);
    cmd.current_dir(&cx.root)
        .args(["-m", "pytest", "crates/squall-py/tests", "-ra", "-p", "no:cacheprovider"])
        .env("SQUALL_BIN", &squall);
    run_counting(cmd, parse_pytest_line)
}

/// `cargo build` of the debug `squall` CLI; its path.
fn build_cli(cx: &Context) -> Result<PathBuf, String> {
    let status = Command::new(&cx.cargo)
        .current_dir(&cx.root)
        .args(["build", "--locked", "--package", "squall-cli", "--bin", "squall"])
        .status()
        .map_err(|e| format!("cannot start {}: {e}", cx.cargo))?;
    if !status.success() {
        return Err("cargo build --package squall-cli failed".into());
    }
    let squall = cx.target_dir.join("debug").join(format!("squall{}", std::env::consts::EXE_SUFFIX));
    if !squall.is_file() {
        return Err(format!("the squall binary is not at {}", squall.display()));
    }
    Ok(squall)
}

/// The virtualenv's interpreter, making the virtualenv and installing the requirements
/// when it is missing or the requirements file has changed since it was made.
fn ensure_venv(venv: &Path, requirements: &Path) -> Result<PathBuf, String> {
    let text = std::fs::read(requirements).map_err(|e| format!("cannot read {}: {e}", requirements.display()))?;
    let hash = format!("{:016x}", fnv1a64(&text));
    let stamp = venv.join("xtask-requirements.hash");
    let python = if cfg!(windows) { venv.join("Scripts/python.exe") } else { venv.join("bin/python") };
    if python.is_file() && std::fs::read_to_string(&stamp).is_ok_and(|s| s.trim() == hash) {
        println!("xtask: reusing {} (requirements unchanged)", venv.display());
        return Ok(python);
    }
    if venv.exists() {
        std::fs::remove_dir_all(venv).map_err(|e| format!("cannot remove the stale {}: {e}", venv.display()))?;
    }
    let host = std::env::var("XTASK_PYTHON").unwrap_or_else(|_| "python3".into());
    println!("xtask: making {} with {host}", venv.display());
    let ok = Command::new(&host).arg("-m").arg("venv").arg(venv).status().map_err(|e| {
        format!("cannot start {host} ({e}): install CPython ≥ 3.11 with venv and pip, or set XTASK_PYTHON")
    })?;
    if !ok.success() {
        return Err(format!("{host} -m venv {} failed", venv.display()));
    }
    let ok = Command::new(&python)
        .args(["-m", "pip", "install", "--disable-pip-version-check", "--quiet", "--requirement"])
        .arg(requirements)
        .status()
        .map_err(|e| format!("cannot start {}: {e}", python.display()))?;
    if !ok.success() {
        return Err(format!("pip install --requirement {} failed", requirements.display()));
    }
    std::fs::write(&stamp, &hash).map_err(|e| format!("cannot write {}: {e}", stamp.display()))?;
    Ok(python)
}

/// Run `cmd` with its standard output passed through line by line and read by `parse`
/// (standard error goes straight to the terminal).
fn run_counting(mut cmd: Command, parse: fn(&str) -> Option<Counts>) -> Result<Outcome, String> {
    let program = cmd.get_program().to_string_lossy().into_owned();
    let mut child = cmd.stdout(Stdio::piped()).spawn().map_err(|e| format!("cannot start {program}: {e}"))?;
    let mut counts = Counts::default();
    if let Some(out) = child.stdout.take() {
        let mut stdout = std::io::stdout();
        for line in BufReader::new(out).lines() {
            let line = line.map_err(|e| format!("reading the output of {program}: {e}"))?;
            let _ = writeln!(stdout, "{line}");
            if let Some(c) = parse(&line) {
                counts += c;
            }
        }
    }
    let status = child.wait().map_err(|e| format!("waiting for {program}: {e}"))?;
    Ok(Outcome { success: status.success(), counts, skipped: None })
}

/// The number standing before each of the words, in a line such as
/// `test result: ok. 12 passed; 0 failed; 1 ignored; …` or `== 3 passed, 1 skipped in 2.1s ==`.
fn count_before(line: &str, word: &str) -> u64 {
    let tokens: Vec<&str> = line.split(|c: char| c.is_whitespace() || c == ',' || c == ';').collect();
    tokens
        .windows(2)
        .filter(|w| w[1].trim_end_matches(['.', ';', ',']) == word)
        .filter_map(|w| w[0].parse::<u64>().ok())
        .sum()
}

/// One `cargo test` binary's result line.
fn parse_cargo_line(line: &str) -> Option<Counts> {
    line.starts_with("test result:").then(|| Counts {
        passed: count_before(line, "passed"),
        failed: count_before(line, "failed"),
        skipped: count_before(line, "ignored"),
    })
}

/// pytest's closing line (`==== 3 passed, 1 skipped in 2.10s ====`; with `-q`, unframed).
fn parse_pytest_line(line: &str) -> Option<Counts> {
    let l = line.trim().trim_matches('=').trim();
    let in_time = l.rsplit_once(" in ").is_some_and(|(_, t)| t.trim_end().ends_with('s'));
    let words = ["passed", "failed", "skipped", "error", "errors", "xfailed", "xpassed", "deselected"];
    if !in_time || !words.iter().any(|w| count_before(l, w) > 0) {
        return None;
    }
    Some(Counts {
        passed: count_before(l, "passed") + count_before(l, "xfailed"),
        failed: count_before(l, "failed")
            + count_before(l, "error")
            + count_before(l, "errors")
            + count_before(l, "xpassed"),
        skipped: count_before(l, "skipped"),
    })
}

/// FNV-1a, 64 bits: a stable hash of the requirements file (the standard library's hasher
/// may change between releases).
fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_cargo_result_lines() {
        let c = parse_cargo_line(
            "test result: ok. 12 passed; 3 failed; 2 ignored; 0 measured; 0 filtered out; finished in 0.01s",
        );
        assert_eq!(c, Some(Counts { passed: 12, failed: 3, skipped: 2 }));
        assert_eq!(parse_cargo_line("running 12 tests"), None);
    }

    #[test]
    fn reads_pytest_closing_lines() {
        let c = parse_pytest_line("========= 3 passed, 1 skipped, 2 failed in 2.10s =========");
        assert_eq!(c, Some(Counts { passed: 3, failed: 2, skipped: 1 }));
        assert_eq!(parse_pytest_line("1 failed, 1 error in 0.5s"), Some(Counts { passed: 0, failed: 2, skipped: 0 }));
        assert_eq!(parse_pytest_line("tests/python/test_x.py::test_y PASSED"), None);
        assert_eq!(parse_pytest_line("collected 3 items"), None);
    }

    #[test]
    fn fnv_is_the_reference_hash() {
        // FNV-1a 64 test vectors (Fowler, Noll, Vo).
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
    }
}
