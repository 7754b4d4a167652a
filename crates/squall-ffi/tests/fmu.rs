//! Packages the FMI 2.0 co-simulation FMU, `target/fmu/squall.fmu` (`modelDescription.xml`,
//! `binaries/linux64/squall.so` = this crate's cdylib, `resources/default.toml` = the SR1
//! scenario) with `squall_ffi::fmi2::package::write_fmu`, the function `cargo xtask fmu`
//! packages it with; reads it back with the `zip` crate and checks its contents, and, where
//! FMPy is installed (the Python of `SQUALL_FMPY_PYTHON`, or `target/fmpy-venv/bin/python`),
//! runs FMPy's `validate_fmu` and a simulation on it.

use squall::atmosphere::{Atmosphere, TrajectoryPoint};
use squall_ffi::fmi2::description::model_description_xml;
use squall_ffi::fmi2::package::{entry_names, write_fmu};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// `target/<profile>/deps/`, where cargo leaves `libsquall_ffi.so` when it builds the
/// library for this test (the test executable's directory).
fn deps_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    exe.parent().expect("target/<profile>/deps/<test>").to_path_buf()
}

/// The target directory (`target/`).
fn target_dir() -> PathBuf {
    deps_dir().parent().and_then(Path::parent).expect("target/<profile>/deps").to_path_buf()
}

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The FMU under `target/fmu/`, written afresh once per test run.
fn build_fmu() -> PathBuf {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(package_into_target).clone()
}

fn package_into_target() -> PathBuf {
    let fmu = target_dir().join("fmu/squall.fmu");
    let scenario = std::fs::read_to_string(repo_root().join("scenarios/downburst-sr1.toml")).expect("SR1 scenario");
    write_fmu(&deps_dir().join("libsquall_ffi.so"), &scenario, &fmu).expect("write the FMU");
    fmu
}

#[test]
fn the_fmu_holds_the_description_the_library_and_the_default_scenario() {
    let fmu = build_fmu();
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&fmu).expect("open the FMU")).expect("a zip");
    let names: Vec<String> =
        (0..zip.len()).map(|i| zip.by_index(i).expect("an entry").name().expect("a UTF-8 name").into_owned()).collect();
    assert_eq!(names, ["modelDescription.xml", "binaries/linux64/squall.so", "resources/default.toml"]);
    assert_eq!(names, entry_names());
    let mut xml = String::new();
    zip.by_name("modelDescription.xml").expect("entry").read_to_string(&mut xml).expect("UTF-8");
    assert_eq!(xml, model_description_xml());
    let lib = std::fs::read(deps_dir().join("libsquall_ffi.so")).expect("the cdylib");
    let mut packed = Vec::new();
    zip.by_name("binaries/linux64/squall.so").expect("entry").read_to_end(&mut packed).expect("read");
    assert!(packed == lib, "the packed library is the built one");
    let mut scenario = String::new();
    zip.by_name("resources/default.toml").expect("entry").read_to_string(&mut scenario).expect("UTF-8");
    assert_eq!(scenario, std::fs::read_to_string(repo_root().join("scenarios/downburst-sr1.toml")).unwrap());
    let mode = zip.by_name("binaries/linux64/squall.so").expect("entry").unix_mode();
    assert_eq!(mode, Some(0o100_755), "the library is executable once extracted");
}

fn fmpy_python() -> Option<PathBuf> {
    let candidates =
        [std::env::var_os("SQUALL_FMPY_PYTHON").map(PathBuf::from), Some(target_dir().join("fmpy-venv/bin/python"))];
    candidates
        .into_iter()
        .flatten()
        .find(|p| Command::new(p).args(["-c", "import fmpy"]).output().map(|o| o.status.success()).unwrap_or(false))
}

#[test]
fn fmpy_validates_and_simulates_the_fmu() {
    let Some(python) = fmpy_python() else {
        println!("skipped: FMPy not found (set SQUALL_FMPY_PYTHON, or pip install fmpy into target/fmpy-venv)");
        return;
    };
    let fmu = build_fmu();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fmpy_check.py");
    let out = Command::new(&python).arg(&script).arg(&fmu).output().expect("run python");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}\n{stdout}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("validate_fmu: no problems"), "{stdout}");
    assert!(stdout.contains("bad scenario: fmi2Error"), "{stdout}");
    // The co-simulation rows against the library on the bundled scenario (seed 1).
    let text = std::fs::read_to_string(repo_root().join("scenarios/downburst-sr1.toml")).expect("SR1 scenario");
    let mut atm = Atmosphere::from_scenario_toml(&text, "sr1", Path::new("."), 1).expect("the scenario builds");
    let h = 0.05;
    let mut rows = 0;
    let mut max_f = 0.0_f64;
    for line in stdout.lines().filter_map(|l| l.strip_prefix("step,")) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().expect("a number")).collect();
        assert_eq!(v.len(), 1 + 9 + 14, "{line}");
        let first = rows == 0;
        let point = TrajectoryPoint {
            t_s: if first { 0.0 } else { (v[0] - h) + h },
            position_ned_m: [v[1], v[2], v[3]],
            velocity_ned_m_s: [v[4], v[5], v[6]],
            euler_rad: [v[7], v[8], v[9]],
        };
        let expected = atm.step_point(&point, if first { 0.0 } else { h }).expect("library step").values();
        for (j, (&f, &e)) in v[10..].iter().zip(&expected).enumerate() {
            assert!((f - e).abs() <= 1e-9 * e.abs().max(1.0), "row {rows}, output {j}: FMU {f} vs library {e}");
        }
        max_f = max_f.max(expected[13]);
        rows += 1;
    }
    assert_eq!(rows, 600, "{stdout}");
    assert!(max_f > 0.05, "the approach flies through the cell: {max_f}");
}
