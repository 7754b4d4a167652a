//! The FMI calling sequence from Rust: a co-simulation along an SR1 approach held to
//! `Atmosphere::step_point`, and the error paths (bad scenario, wrong GUID) as `fmi2Error`.

use super::description::{GUID, VR_FIRST_OUTPUT, VR_SCENARIO, VR_SEED};
use super::*;
use squall::atmosphere::{Atmosphere, TrajectoryPoint};

fn scenario_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/downburst-sr1.toml")
}

fn instantiate(guid: &CStr) -> *mut c_void {
    let callbacks = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let resources = CString::new(format!("file://{}", scenario_path().parent().unwrap().display())).unwrap();
    // SAFETY: NUL-terminated strings and a valid callback struct.
    unsafe { fmi2Instantiate(c"test".as_ptr(), 1, guid.as_ptr(), resources.as_ptr(), &callbacks, 0, 0) }
}

fn set_scenario(c: *mut c_void, path: &Path) -> Fmi2Status {
    let p = CString::new(path.to_str().unwrap()).unwrap();
    let value = [p.as_ptr()];
    // SAFETY: a live instance, one-element arrays.
    unsafe { fmi2SetString(c, &VR_SCENARIO, 1, value.as_ptr()) }
}

#[test]
fn a_co_simulation_along_the_approach_matches_the_library() {
    let guid = CString::new(GUID).unwrap();
    let c = instantiate(&guid);
    assert!(!c.is_null());
    assert_eq!(set_scenario(c, &scenario_path()), OK);
    // SAFETY: a live instance, one-element arrays.
    assert_eq!(unsafe { fmi2SetInteger(c, &VR_SEED, 1, &3) }, OK);
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
    assert_eq!(fmi2EnterInitializationMode(c), OK);
    let text = std::fs::read_to_string(scenario_path()).unwrap();
    let mut atm = Atmosphere::from_scenario_toml(&text, "sr1", scenario_path().parent().unwrap(), 3).unwrap();
    let gamma = 3.0_f64.to_radians();
    let (h, vr_in, vr_out): (f64, Vec<c_uint>, Vec<c_uint>) = (0.05, (0..9).collect(), (100..114).collect());
    let mut max_f = 0.0_f64;
    for k in 0..800 {
        let t = k as f64 * h;
        let p = TrajectoryPoint {
            t_s: t,
            position_ned_m: [-6000.0 + 77.0 * gamma.cos() * t, 5.0, -(6000.0 * gamma.tan() - 77.0 * gamma.sin() * t)],
            velocity_ned_m_s: [77.0 * gamma.cos(), 0.0, 77.0 * gamma.sin()],
            euler_rad: [0.01, 0.02, 0.005],
        };
        let inputs: Vec<f64> =
            p.position_ned_m.iter().chain(&p.velocity_ned_m_s).chain(&p.euler_rad).copied().collect();
        // SAFETY: a live instance, nine-element arrays.
        assert_eq!(unsafe { fmi2SetReal(c, vr_in.as_ptr(), 9, inputs.as_ptr()) }, OK);
        if k == 0 {
            assert_eq!(fmi2ExitInitializationMode(c), OK);
        } else {
            assert_eq!(fmi2DoStep(c, t - h, h, 1), OK);
        }
        let mut out = [0.0; 14];
        // SAFETY: a live instance, fourteen-element arrays.
        assert_eq!(unsafe { fmi2GetReal(c, vr_out.as_ptr(), 14, out.as_mut_ptr()) }, OK);
        let expected = atm.step_point(&p, if k == 0 { 0.0 } else { h }).unwrap().values();
        for j in 0..14 {
            assert!((out[j] - expected[j]).abs() <= 1e-12 * expected[j].abs().max(1.0), "k {k} column {j}");
        }
        max_f = max_f.max(out[13]);
    }
    assert!(max_f > 0.05, "through the cell: {max_f}");
    assert_eq!(fmi2Terminate(c), OK);
    // SAFETY: the live instance, freed once.
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn a_bad_scenario_is_an_error_at_initialization_not_a_crash() {
    let guid = CString::new(GUID).unwrap();
    let c = instantiate(&guid);
    assert_eq!(set_scenario(c, Path::new("/no/such/scenario.toml")), OK);
    assert_eq!(fmi2EnterInitializationMode(c), OK);
    assert_eq!(fmi2ExitInitializationMode(c), ERROR);
    assert_eq!(fmi2DoStep(c, 0.0, 0.01, 1), ERROR);
    let mut out = 0.0;
    // SAFETY: a live instance; an unknown reference is an error, not a read past anything.
    assert_eq!(unsafe { fmi2GetReal(c, &(VR_FIRST_OUTPUT + 14), 1, &mut out) }, ERROR);
    // SAFETY: the live instance, freed once.
    unsafe { fmi2FreeInstance(c) };
    assert_eq!(fmi2DoStep(std::ptr::null_mut(), 0.0, 0.01, 1), ERROR);
}

#[test]
fn the_bundled_default_scenario_is_found_through_the_resource_location() {
    // The resource location here is scenarios/, which has no default.toml: an error.
    let guid = CString::new(GUID).unwrap();
    let c = instantiate(&guid);
    assert_eq!(fmi2ExitInitializationMode(c), ERROR);
    // SAFETY: the live instance, freed once.
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn a_wrong_guid_or_type_is_null() {
    assert!(instantiate(c"{not-this-fmu}").is_null());
    let guid = CString::new(GUID).unwrap();
    // SAFETY: NUL-terminated strings; NULL callbacks are allowed.
    let me = unsafe { fmi2Instantiate(c"t".as_ptr(), 0, guid.as_ptr(), std::ptr::null(), std::ptr::null(), 0, 0) };
    assert!(me.is_null(), "model exchange is refused");
}

#[test]
fn resource_uris_become_paths() {
    assert_eq!(path_from_uri("file:///tmp/a%20b/resources"), Some(PathBuf::from("/tmp/a b/resources")));
    assert_eq!(path_from_uri("file:/tmp/r"), Some(PathBuf::from("/tmp/r")));
    assert_eq!(path_from_uri("file://localhost/tmp/r"), Some(PathBuf::from("/tmp/r")));
    assert_eq!(path_from_uri("http://x/r"), None);
}
