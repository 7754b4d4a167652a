//! `squall turbulence`: CSV contract, plots, and the error contract.

mod support;
use support::*;

#[test]
fn writes_the_csv_and_a_plot_for_every_model() {
    for model in ["dryden", "von-karman", "m1", "sdg"] {
        let csv = tmp(&format!("{model}.csv"));
        let png = tmp(&format!("{model}.png"));
        let o = squall(&[
            "turbulence",
            "--model",
            model,
            "--height-m",
            "100",
            "--duration-s",
            "200",
            "--dt-s",
            "0.05",
            "--seed",
            "3",
            "--out",
            csv.to_str().unwrap(),
            "--plot",
            png.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{model}: {}", String::from_utf8_lossy(&o.stderr));
        let text = std::fs::read_to_string(&csv).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap(), "t_s,u_m_s,v_m_s,w_m_s,p_rad_s,q_rad_s,r_rad_s");
        let rows: Vec<&str> = lines.collect();
        assert_eq!(rows.len(), 4000);
        for r in &rows {
            let f: Vec<f64> = r.split(',').map(|x| x.parse().unwrap()).collect();
            assert_eq!(f.len(), 7);
            assert!(f.iter().all(|x| x.is_finite()));
        }
        let png_bytes = std::fs::read(&png).unwrap();
        assert_eq!(&png_bytes[1..4], b"PNG", "{model}: not a PNG");
        assert!(png_bytes.len() > 20_000, "{model}: suspiciously small plot");
    }
}

#[test]
fn same_seed_same_file() {
    let run = |name: &str, seed: &str| {
        let p = tmp(name);
        let o = squall(&[
            "turbulence",
            "--model",
            "m1",
            "--sigma-m-s",
            "1.5",
            "--length-scale-m",
            "300",
            "--duration-s",
            "20",
            "--seed",
            seed,
            "--out",
            p.to_str().unwrap(),
        ]);
        assert!(o.status.success());
        std::fs::read(p).unwrap()
    };
    assert_eq!(run("a.csv", "9"), run("b.csv", "9"));
    assert_ne!(run("a.csv", "9"), run("c.csv", "10"));
}

fn assert_error(args: &[&str], mention: &str) {
    let out = tmp("err.csv");
    let mut full = vec!["turbulence", "--out", out.to_str().unwrap()];
    full.extend_from_slice(args);
    let o = squall(&full);
    assert_eq!(o.status.code(), Some(2), "{args:?}");
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains(mention), "{args:?}: {e}");
    assert!(!e.contains("panicked"), "{e}");
}

#[test]
fn bad_inputs_exit_2_with_a_clear_message() {
    let base = ["--model", "dryden", "--height-m", "100"];
    let with = |extra: &[&'static str]| {
        let mut v: Vec<&str> = base.to_vec();
        v.extend_from_slice(extra);
        v
    };
    assert_error(&with(&["--airspeed-m-s", "-1"]), "--airspeed-m-s");
    assert_error(&with(&["--airspeed-m-s", "nan"]), "--airspeed-m-s");
    assert_error(&with(&["--duration-s", "-10"]), "--duration-s");
    assert_error(&with(&["--dt-s", "0"]), "--dt-s");
    assert_error(&with(&["--dt-s", "NaN"]), "--dt-s");
    assert_error(&with(&["--kurtosis", "2.5"]), "--kurtosis");
    assert_error(&with(&["--span-m", "-3"]), "--span-m");
    assert_error(&["--model", "dryden", "--sigma-m-s", "-1", "--length-scale-m", "300"], "--sigma-m-s");
    assert_error(&["--model", "dryden", "--sigma-m-s", "1", "--length-scale-m", "nan"], "--length-scale-m");
    assert_error(&["--model", "dryden", "--sigma-m-s", "1"], "--length-scale-m");
    assert_error(&["--model", "dryden"], "--height-m");
    assert_error(&["--model", "sdg", "--height-m", "100", "--intermittency", "0.9"], "--intermittency");
    assert_error(&["--model", "dryden", "--height-m", "-5"], "--height-m");
    assert_error(&with(&["--plot", "/tmp/x.jpg", "--duration-s", "10"]), ".png or .svg");
}

#[test]
fn unwritable_output_is_an_error() {
    let o = squall(&["turbulence", "--model", "dryden", "--height-m", "100", "--out", "/nonexistent-dir/x.csv"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent-dir/x.csv"));
}

/// The paper's wingtip construction is reachable for sdg and refused for the other models.
#[test]
fn sdg_rotary_option() {
    let csv = tmp("sdg-paper.csv");
    let o = squall(&[
        "turbulence",
        "--model",
        "sdg",
        "--sdg-rotary",
        "paper-wingtips",
        "--height-m",
        "100",
        "--duration-s",
        "10",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = squall(&[
        "turbulence",
        "--model",
        "m1",
        "--sdg-rotary",
        "paper-wingtips",
        "--height-m",
        "100",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--sdg-rotary applies to --model m2 (sdg) only"));
}
