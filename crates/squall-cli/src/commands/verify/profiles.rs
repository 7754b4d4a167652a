//! `downburst-profiles`: the built-in shears' winds along the 3° glide path, over the
//! target profiles their rings were fitted to (scenarios/profiles/, see scenarios/README.md).

use crate::error::{CliError, CliResult};
use crate::plot::{self, Panel, Series, Style, scenario_colour};
use squall::field::Vec3;

/// The fitted profiles: name, text, and the shears fitted to it.
const TARGETS: [(&str, &str, [&str; 2]); 2] = [
    ("target profile 1", include_str!("../../../scenarios/profiles/shear1-vicroy.csv"), ["SR1", "TR1"]),
    ("target profile 2", include_str!("../../../scenarios/profiles/shear2-vicroy.csv"), ["SR2", "TR2"]),
];

/// A target profile as (distance from the threshold, along-track wind, vertical wind down
/// positive): the file's x runs along the glide path to its touchdown (z = 0), which is the
/// glide path's aim point `aim_m` past the threshold.
fn target(text: &str, aim_m: f64) -> CliResult<Vec<(f64, f64, f64)>> {
    let mut rows = Vec::new();
    let mut r = csv::Reader::from_reader(text.as_bytes());
    for rec in r.records() {
        let rec = rec.map_err(|e| CliError(format!("built-in profile: {e}")))?;
        let v: Vec<f64> = rec.iter().filter_map(|x| x.parse().ok()).collect();
        if v.len() == 4 {
            rows.push((v[0], v[1], v[2], v[3]));
        }
    }
    let touchdown = rows.iter().min_by(|a, b| a.1.total_cmp(&b.1)).map_or(0.0, |r| r.0);
    Ok(rows.iter().map(|&(x, _, wx, wz_up)| (x - touchdown + aim_m, wx, -wz_up)).collect())
}

/// Draw `dir/downburst-profiles.png` (and its SVG, per `--format`).
pub fn plot(dir: &std::path::Path, seed: u64) -> CliResult {
    let mut along = Vec::new();
    let mut down = Vec::new();
    let mut names = Vec::new();
    let mut aim = 300.0;
    for (name, text) in
        crate::commands::sim::BUILT_IN.iter().filter(|(n, _)| n.starts_with("downburst-") && !n.ends_with("ns.toml"))
    {
        let sc = squall_sim::scenario::parse(text, name)?;
        aim = sc.ils.aim_point_m;
        let atm =
            squall_sim::atmosphere::build(&sc, seed, Vec3::new(-9000.0, 0.0, -470.0), 77.0, std::path::Path::new("."))?;
        let pts: Vec<f64> = (0..=180).map(|i| -9000.0 + 50.0 * i as f64).collect();
        let samples: Vec<Vec3> = pts
            .iter()
            .map(|x| {
                let h = sc.ils.glide_slope_height_m(*x);
                atm.field().sample(sc.ils.point(*x, 0.0, h), 0.0).wind_ned_m_s
            })
            .collect();
        let i = scenario_colour(&sc.name, along.len() + 1);
        along.push(Series {
            label: sc.name.clone(),
            x: pts.clone(),
            y: samples.iter().map(|w| w.x).collect(),
            style: Style::Line(i),
        });
        down.push(Series {
            label: sc.name.clone(),
            x: pts,
            y: samples.iter().map(|w| w.z).collect(),
            style: Style::Line(i),
        });
        names.push(sc.name);
    }
    for (k, (label, text, _)) in TARGETS.iter().enumerate() {
        let t = target(text, aim)?;
        let style = Style::Dashed(if k == 0 { 7 } else { 6 });
        let x: Vec<f64> = t.iter().map(|r| r.0).collect();
        along.push(Series { label: label.to_string(), x: x.clone(), y: t.iter().map(|r| r.1).collect(), style });
        down.push(Series { label: label.to_string(), x, y: t.iter().map(|r| r.2).collect(), style });
    }
    let fitted = TARGETS.iter().map(|(l, _, s)| format!("{} to {}", s.join(", "), &l[7..])).collect::<Vec<_>>();
    let panels = vec![
        Panel {
            title: "along-track wind on the 3° glide path".into(),
            x_label: "distance from the threshold (m)".into(),
            y_label: "along-track wind (m/s; negative = headwind)".into(),
            series: along,
            log_x: false,
            log_y: false,
        },
        Panel {
            title: "vertical wind on the 3° glide path".into(),
            x_label: "distance from the threshold (m)".into(),
            y_label: "vertical wind w (m/s; down positive)".into(),
            series: down,
            log_x: false,
            log_y: false,
        },
    ];
    plot::draw(
        &dir.join("downburst-profiles.png"),
        &format!("built-in shears {} and their target profiles (fitted: {})", names.join(", "), fitted.join("; ")),
        &panels,
        2,
    )
}
