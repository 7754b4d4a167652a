//! `cargo xtask fmu [--profile P]`: build the FMI 2.0 co-simulation FMU,
//! `TARGET/fmu/squall.fmu` (`TARGET` = `CARGO_TARGET_DIR`, else `target/`).
//!
//! Two cargo runs: `cargo build --package squall-ffi --lib` (profile `release` unless
//! `--profile` says otherwise), which leaves the cdylib at `TARGET/<profile dir>/libsquall_ffi.so`,
//! then the crate's `squall-fmu` binary, which packages that library, `modelDescription.xml`
//! and `scenarios/downburst-sr1.toml` (as `resources/default.toml`) with
//! `squall_ffi::fmi2::package::write_fmu` — the function the FMU test
//! (`crates/squall-ffi/tests/fmu.rs`) packages its archive with, so both build the same FMU.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

/// The task: parse `--profile P`, build, package; a message and a non-zero exit on failure.
pub fn fmu(args: Vec<String>) -> ExitCode {
    match run(&args) {
        Ok(fmu) => {
            println!("xtask: wrote {}", fmu.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("xtask fmu: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: &[String]) -> Result<PathBuf, String> {
    let profile = match args {
        [] => "release".to_string(),
        [flag, p] if flag == "--profile" && !p.is_empty() => p.clone(),
        _ => return Err(format!("unexpected arguments {args:?}; usage: cargo xtask fmu [--profile release|dev|…]")),
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().ok_or("xtask/ has no parent directory")?;
    let target = target_dir(root);
    // cargo's output directory of a profile: `debug` for dev (and test), `release` for
    // release (and bench), the profile's own name otherwise
    let profile_dir = match profile.as_str() {
        "dev" | "test" => "debug",
        "bench" => "release",
        p => p,
    };
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    // `cargo SUBCOMMAND… --locked --package squall-ffi --profile P [-- TRAILING…]`
    let cargo_run = |subcommand: &[&str], trailing: &[&Path]| -> Result<(), String> {
        let mut cmd = Command::new(&cargo);
        cmd.current_dir(root).args(subcommand).args(["--locked", "--package", "squall-ffi", "--profile", &profile]);
        if !trailing.is_empty() {
            cmd.arg("--").args(trailing);
        }
        let status = cmd.status().map_err(|e| format!("cannot start {cargo}: {e}"))?;
        if status.success() { Ok(()) } else { Err(format!("cargo {} failed ({status})", subcommand.join(" "))) }
    };
    cargo_run(&["build", "--lib"], &[])?;
    let library = target.join(profile_dir).join("libsquall_ffi.so");
    if !library.is_file() {
        return Err(format!("the library is not at {} after the build", library.display()));
    }
    let fmu = target.join("fmu").join("squall.fmu");
    let scenario = root.join("scenarios/downburst-sr1.toml");
    cargo_run(&["run", "--quiet", "--bin", "squall-fmu"], &[&library, &scenario, &fmu])?;
    Ok(fmu)
}

/// Cargo's target directory: `CARGO_TARGET_DIR` (relative to the workspace root when
/// relative), else `ROOT/target`.
fn target_dir(root: &Path) -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) if !d.is_empty() => {
            let d = PathBuf::from(d);
            if d.is_absolute() { d } else { root.join(d) }
        }
        _ => root.join("target"),
    }
}
