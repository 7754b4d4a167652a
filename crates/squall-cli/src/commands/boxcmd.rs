//! `squall box`: a 3-D spectral turbulence box.

use crate::error::{CliError, CliResult, fail};
use crate::output::Output;
use crate::plot::{self, Panel, Series, Style};
use clap::{Args, ValueEnum};
use squall::field3d::{
    BoxComponents, BoxPlan, BoxSpec, BoxSpectrum, LowWavenumberCorrection, TurbSimOptions, TurbulenceBox,
    one_dimensional_spectra, turbsim_default_hub_height_m, turbsim_min_hub_height_m, write_f32_le,
};
use std::io::Write;

/// Below this fraction of σ² held (expected, weakest component) `squall box` warns: the
/// box is written (a small box is a legitimate test input) but most of the variance the
/// spectrum asks for is missing. Half: the study's boxes hold ≥ 0.85 (squall verify).
pub const MIN_CAPTURED_FRACTION: f64 = 0.5;

/// `squall box`.
#[derive(Debug, Args)]
pub struct BoxArgs {
    /// Points N1 N2 N3 (x north, y east, z down).
    #[arg(long, num_args = 3, value_names = ["N1", "N2", "N3"], allow_negative_numbers = true, required = true)]
    pub n: Vec<i64>,
    /// Spacings D1 D2 D3, m.
    #[arg(long, num_args = 3, value_names = ["D1", "D2", "D3"], allow_negative_numbers = true, required = true)]
    pub spacing_m: Vec<f64>,
    /// σ of the spectrum (of the continuum; the box captures a fraction, reported after
    /// the run, with a warning below 50 % of σ²), m/s.
    #[arg(long, allow_negative_numbers = true)]
    pub sigma_m_s: f64,
    /// Length scale L, m.
    #[arg(long, allow_negative_numbers = true)]
    pub length_scale_m: f64,
    /// Correlated (M4) or uncorrelated (M3) components.
    #[arg(long, value_enum, default_value_t = BoxComponentsArg::Correlated)]
    pub components: BoxComponentsArg,
    /// Energy spectrum of the isotropic tensor.
    #[arg(long, value_enum, default_value_t = BoxSpectrumArg::VonKarman)]
    pub spectrum: BoxSpectrumArg,
    /// Average the tensor over each wavenumber cell near the origin (for boxes narrow
    /// across, width ~ L; see `squall::field3d::BoxPlan`). The flag alone means `on`.
    #[arg(long, value_enum, default_value_t = LowWavenumberCorrectionArg::Auto, num_args = 0..=1,
          default_missing_value = "on")]
    pub low_wavenumber_correction: LowWavenumberCorrectionArg,
    /// Output file (.npy or .bts), or the prefix of the HAWC2 files.
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t = BoxFormatArg::Npy)]
    pub format: BoxFormatArg,
    /// TurbSim only (required there): mean wind speed U along x, m/s, within (0, 500]. The
    /// time step is D1/U, and U is added to u and written as the reference speed.
    #[arg(long, allow_negative_numbers = true)]
    pub mean_speed_m_s: Option<f64>,
    /// TurbSim only: reference ("hub") height of the grid's centre above ground, m, at
    /// least (N3 − 1)·D3/2 so the grid is not below ground [default: (N3 − 1)·D3/2 + D3,
    /// the bottom row one spacing above ground].
    #[arg(long, allow_negative_numbers = true)]
    pub hub_height_m: Option<f64>,
    /// Also draw the 1-D spectra along x over F11 and F22 (.png or .svg).
    #[arg(long)]
    pub plot: Option<std::path::PathBuf>,
    /// Seed of the box's random Fourier coefficients [default: 1].
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
}

/// Box energy spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BoxSpectrumArg {
    /// von Kármán (Eq. 10).
    VonKarman,
    /// Dryden (isotropic tensor with the Dryden 1-D spectra).
    Dryden,
}

/// M3 or M4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BoxComponentsArg {
    /// M4: lower-triangular factor, the cross-correlations of isotropic turbulence.
    Correlated,
    /// M3: diagonal factor, independent components.
    Uncorrelated,
}

/// When the box averages the tensor over the wavenumber cells near the origin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LowWavenumberCorrectionArg {
    /// Wherever it changes a component's variance by more than 1 % of σ² (boxes narrow
    /// across, width of the order of L).
    Auto,
    /// Always.
    On,
    /// Never (the plain midpoint rule).
    Off,
}

/// Box file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BoxFormatArg {
    /// NumPy .npy, float32, shape (3, N1, N2, N3).
    Npy,
    /// HAWC2/Mann: three headerless little-endian float32 files (OUT_u.bin, OUT_v.bin,
    /// OUT_w.bin), x slowest.
    Hawc2,
    /// TurbSim full-field binary (.bts, periodic, int16) as OpenFAST's InflowWind reads it;
    /// needs --mean-speed-m-s (the time step is D1/U); the y and z axes are turned 180°
    /// about x to TurbSim's (z up), see `squall::field3d::TurbulenceBox::write_turbsim`.
    Turbsim,
}

pub fn run(a: &BoxArgs, seed: u64) -> CliResult {
    let mut n = [0usize; 3];
    for (j, v) in a.n.iter().enumerate() {
        if !(2..=1 << 20).contains(v) {
            return fail(format!("--n must be three integers within [2, 1048576], got {v} for N{}", j + 1));
        }
        n[j] = *v as usize;
    }
    let mut d = [0.0; 3];
    for (j, v) in a.spacing_m.iter().enumerate() {
        if !(v.is_finite() && (1e-3..=1e5).contains(v)) {
            return fail(format!("--spacing-m must be three numbers within [1e-3, 1e5] m, got {v} for D{}", j + 1));
        }
        d[j] = *v;
    }
    for (name, v, lo, hi, unit) in
        [("--sigma-m-s", a.sigma_m_s, 0.0, 100.0, "m/s"), ("--length-scale-m", a.length_scale_m, 1e-2, 1e6, "m")]
    {
        if !(v.is_finite() && v > lo && v <= hi) {
            return fail(format!("{name} must be within ({lo}, {hi:e}] {unit}, got {v}"));
        }
    }
    if let Some(p) = &a.plot {
        plot::check_extension(p)?;
    }
    let turbsim = turbsim_options(a, n, d, seed)?;
    let spec = BoxSpec {
        n,
        spacing_m: d,
        sigma_m_s: a.sigma_m_s,
        length_scale_m: a.length_scale_m,
        components: match a.components {
            BoxComponentsArg::Correlated => BoxComponents::Correlated,
            BoxComponentsArg::Uncorrelated => BoxComponents::Uncorrelated,
        },
        spectrum: match a.spectrum {
            BoxSpectrumArg::VonKarman => BoxSpectrum::VonKarman,
            BoxSpectrumArg::Dryden => BoxSpectrum::Dryden,
        },
        low_wavenumber_correction: match a.low_wavenumber_correction {
            LowWavenumberCorrectionArg::Auto => LowWavenumberCorrection::Auto,
            LowWavenumberCorrectionArg::On => LowWavenumberCorrection::On,
            LowWavenumberCorrectionArg::Off => LowWavenumberCorrection::Off,
        },
    };
    let need = BoxPlan::peak_bytes(&spec);
    if let Some(avail) = squall::limits::available_memory_bytes()
        && need > avail
    {
        return fail(format!(
            "a {}×{}×{} box needs {:.2} GiB of memory ({:.1} bytes per point), but only {:.2} GiB is available",
            n[0],
            n[1],
            n[2],
            need as f64 / (1u64 << 30) as f64,
            need as f64 / spec.points() as f64,
            avail as f64 / (1u64 << 30) as f64
        ));
    }
    // Reserve the outputs before the work (nothing is replaced until all are written).
    let targets: Vec<std::path::PathBuf> = match a.format {
        BoxFormatArg::Npy | BoxFormatArg::Turbsim => vec![a.out.clone()],
        BoxFormatArg::Hawc2 => ["u", "v", "w"]
            .iter()
            .map(|c| {
                let stem = a.out.file_stem().and_then(|s| s.to_str()).unwrap_or("box");
                a.out.with_file_name(format!("{stem}_{c}.bin"))
            })
            .collect(),
    };
    let files = targets.iter().map(|t| Output::reserve(t)).collect::<CliResult<Vec<Output>>>()?;
    let plot_out = a.plot.as_deref().map(Output::reserve).transpose()?;
    let clock = std::time::Instant::now();
    let plan = BoxPlan::new(spec)?;
    let plan_s = clock.elapsed().as_secs_f64();
    let bar = indicatif::ProgressBar::new(1000);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {percent}% ({elapsed})").expect("valid template"),
    );
    bar.set_message(format!("box {}×{}×{}", n[0], n[1], n[2]));
    let werr = |t: &std::path::Path, e: std::io::Error| CliError(format!("cannot write {}: {e}", t.display()));
    let progress = |f: f64| bar.set_position((f * 1000.0) as u64);
    // .npy and HAWC2 files are written component by component while the next component is
    // transformed (each component's values are contiguous in both); the TurbSim file
    // interleaves the components, so it waits for the box.
    let (b, var, frac, made) = match a.format {
        BoxFormatArg::Npy | BoxFormatArg::Hawc2 => {
            let mut writers = files.iter().map(|f| f.writer()).collect::<CliResult<Vec<_>>>()?;
            if a.format == BoxFormatArg::Npy {
                TurbulenceBox::write_npy_header(n, &mut writers[0]).map_err(|e| werr(files[0].target(), e))?;
            }
            let (mut var, mut frac) = ([0.0; 3], [0.0; 3]);
            let mut made = None;
            let b = plan.realise_streaming(seed, &progress, |c, values| -> CliResult {
                if c == 2 {
                    // the last component is final: the box is made
                    made = Some(clock.elapsed().as_secs_f64() - plan_s);
                }
                let i = if writers.len() == 1 { 0 } else { c };
                write_f32_le(values, &mut writers[i]).map_err(|e| werr(files[i].target(), e))?;
                var[c] = mean_square(values);
                if c == 0 {
                    frac = plan.captured_fractions();
                }
                Ok(())
            })?;
            for (w, f) in writers.iter_mut().zip(&files) {
                w.flush().map_err(|e| werr(f.target(), e))?;
            }
            (b, var.to_vec(), frac, made)
        }
        BoxFormatArg::Turbsim => {
            let b = plan.realise_with_progress(seed, &progress);
            let o = turbsim.as_ref().expect("checked before the work");
            // the statistics on the other core while the file is written (the kernel's copy
            // into the page cache)
            let (written, (var, frac)) = std::thread::scope(|scope| {
                let stats = scope.spawn(|| {
                    ((0..3).map(|c| mean_square(b.component(c))).collect::<Vec<f64>>(), plan.captured_fractions())
                });
                let written = files[0].writer().and_then(|mut w| {
                    b.write_turbsim(o, &mut w).and_then(|_| w.flush()).map_err(|e| werr(files[0].target(), e))
                });
                (written, stats.join().expect("the statistics do not panic"))
            });
            written?;
            eprintln!(
                "TurbSim: {} steps of {:.6} s (periodic), grid {} × {} from {} m to {} m above ground, zRef {} m, uRef {} m/s",
                n[0],
                d[0] / o.mean_speed_m_s,
                n[1],
                n[2],
                o.hub_height_m - turbsim_min_hub_height_m(n[2], d[2]),
                o.hub_height_m + turbsim_min_hub_height_m(n[2], d[2]),
                o.hub_height_m,
                o.mean_speed_m_s
            );
            (b, var, frac, None)
        }
    };
    bar.finish_and_clear();
    let total_s = clock.elapsed().as_secs_f64() - plan_s;
    let s2 = a.sigma_m_s.powi(2);
    eprintln!(
        "variance u, v, w: {:.4}, {:.4}, {:.4} m²/s² = {:.3}, {:.3}, {:.3} σ² (σ² = {s2:.4} m²/s²)",
        var[0],
        var[1],
        var[2],
        var[0] / s2,
        var[1] / s2,
        var[2] / s2
    );
    eprintln!(
        "the box holds {:.3}, {:.3}, {:.3} of σ² in expectation (u, v, w; {}; wavelengths {} to {} m)",
        frac[0],
        frac[1],
        frac[2],
        if plan.low_wavenumber_corrected() { "low-wavenumber corrected" } else { "no low-wavenumber correction" },
        2.0 * d.iter().cloned().fold(0.0, f64::max),
        n.iter().zip(&d).map(|(n, d)| *n as f64 * d).fold(0.0, f64::max)
    );
    let least = frac.iter().cloned().fold(f64::INFINITY, f64::min);
    if least < MIN_CAPTURED_FRACTION {
        eprintln!(
            "warning: this box holds only {:.0} % of σ² in its weakest component (u, v, w: {:.3}, {:.3}, {:.3}), below \
             {:.0} %: its variance is mostly missing, so it is not turbulence of σ = {} m/s. Make each side N·D several \
             L = {} m long and the spacing D well below L",
            100.0 * least,
            frac[0],
            frac[1],
            frac[2],
            100.0 * MIN_CAPTURED_FRACTION,
            a.sigma_m_s,
            a.length_scale_m
        );
    }
    match made {
        Some(g) => eprintln!(
            "time: plan {plan_s:.2} s, generation {g:.2} s (u and v written meanwhile), the rest written {:.2} s \
             after it (the statistics alongside): {total_s:.2} s in all",
            total_s - g
        ),
        None => eprintln!(
            "time: plan {plan_s:.2} s, generation and writing {total_s:.2} s (the TurbSim file after the box; the \
             statistics alongside)"
        ),
    }
    if let Some(p) = &plot_out {
        let (k, s) = b.spectra_along_x();
        let title = format!(
            "squall box {}×{}×{}, Δ = {} m, L = {} m, {}, {} spectrum{}: spectra along x",
            n[0],
            n[1],
            n[2],
            d[0],
            a.length_scale_m,
            match a.components {
                BoxComponentsArg::Correlated => "correlated (M4)",
                BoxComponentsArg::Uncorrelated => "uncorrelated (M3)",
            },
            match a.spectrum {
                BoxSpectrumArg::VonKarman => "von Kármán",
                BoxSpectrumArg::Dryden => "Dryden",
            },
            if plan.low_wavenumber_corrected() { ", low-k corrected" } else { "" }
        );
        spectra_plot(p.path(), &title, &k, &s, &spec, "box").map_err(|e| p.named(e))?;
    }
    for f in files.into_iter().chain(plot_out) {
        let shown = f.target().display().to_string();
        f.commit()?;
        eprintln!("wrote {shown}");
    }
    Ok(())
}

/// The mean of the squares, in f64 with eight running sums (independent additions the
/// compiler vectorises: a 4096×64×64 box's three components in a few tens of ms).
fn mean_square(v: &[f32]) -> f64 {
    let mut acc = [0.0f64; 8];
    let blocks = v.chunks_exact(8);
    let tail: f64 = blocks.remainder().iter().map(|x| f64::from(*x).powi(2)).sum();
    for block in blocks {
        for (a, x) in acc.iter_mut().zip(block) {
            *a += f64::from(*x) * f64::from(*x);
        }
    }
    (acc.iter().sum::<f64>() + tail) / v.len() as f64
}

/// The TurbSim options from --mean-speed-m-s and --hub-height-m (None for other formats,
/// which take neither).
fn turbsim_options(a: &BoxArgs, n: [usize; 3], d: [f64; 3], seed: u64) -> CliResult<Option<TurbSimOptions>> {
    if a.format != BoxFormatArg::Turbsim {
        if a.mean_speed_m_s.is_some() || a.hub_height_m.is_some() {
            return fail("--mean-speed-m-s and --hub-height-m apply to --format turbsim only");
        }
        return Ok(None);
    }
    let Some(u) = a.mean_speed_m_s else {
        return fail(
            "--format turbsim needs --mean-speed-m-s U, the mean wind speed along x within (0, 500] m/s \
             (the file's time step is D1/U)",
        );
    };
    if !(u.is_finite() && u > 0.0 && u <= 500.0) {
        return fail(format!("--mean-speed-m-s must be within (0, 500] m/s, got {u}"));
    }
    let min = turbsim_min_hub_height_m(n[2], d[2]);
    let hub = a.hub_height_m.unwrap_or_else(|| turbsim_default_hub_height_m(n[2], d[2]));
    if !(hub.is_finite() && hub >= min && hub <= 1e5) {
        return fail(format!(
            "--hub-height-m must be within [{min}, 1e5] m for {} rows {} m apart (half the grid's height, so its \
             bottom row is not below ground), got {hub}",
            n[2], d[2]
        ));
    }
    let mut description = format!(
        "squall {} box, seed {seed}, {} spectrum, {}, sigma {} m/s, L {} m; squall's x, y east, z down turned \
         180 deg about x",
        env!("CARGO_PKG_VERSION"),
        match a.spectrum {
            BoxSpectrumArg::VonKarman => "von Karman",
            BoxSpectrumArg::Dryden => "Dryden",
        },
        match a.components {
            BoxComponentsArg::Correlated => "correlated (M4)",
            BoxComponentsArg::Uncorrelated => "uncorrelated (M3)",
        },
        a.sigma_m_s,
        a.length_scale_m
    );
    description.truncate(200);
    Ok(Some(TurbSimOptions { mean_speed_m_s: u, hub_height_m: hub, description }))
}

/// A box's two-sided 1-D spectra along x (`k`, cycles/m; `s`, per component) against the
/// continuum's F11 (u) and F22 (v, w) of the box's spectrum, σ and L (Eq. 9 integrated over
/// k2, k3: `squall::field3d::one_dimensional_spectra`).
pub(crate) fn spectra_plot(
    path: &std::path::Path,
    title: &str,
    k: &[f64],
    s: &[Vec<f64>; 3],
    spec: &BoxSpec,
    label: &str,
) -> CliResult {
    let theory: Vec<(f64, f64)> =
        k.iter().map(|&k| one_dimensional_spectra(spec.spectrum, k, spec.sigma_m_s, spec.length_scale_m)).collect();
    let f11: Vec<f64> = theory.iter().map(|t| t.0).collect();
    let f22: Vec<f64> = theory.iter().map(|t| t.1).collect();
    let panel = |name: &str, est: &[f64], th: &[f64], th_name: &str| Panel {
        title: name.into(),
        x_label: "wavenumber k1 (cycles/m)".into(),
        y_label: "two-sided PSD (m²/s² per cycle/m)".into(),
        series: vec![
            Series { label: label.into(), x: k[1..].to_vec(), y: est[1..].to_vec(), style: Style::Line(0) },
            Series { label: th_name.into(), x: k[1..].to_vec(), y: th[1..].to_vec(), style: Style::Theory },
        ],
        log_x: true,
        log_y: true,
    };
    let panels = [
        panel("u (longitudinal)", &s[0], &f11, "F11"),
        panel("v (lateral)", &s[1], &f22, "F22"),
        panel("w (lateral)", &s[2], &f22, "F22"),
    ];
    plot::draw(path, title, &panels, 3)
}
