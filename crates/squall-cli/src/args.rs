//! Command-line definitions (clap derive). Units are in every option name.

use clap::{Args, Parser, Subcommand, ValueEnum};

// The options of the commands that keep them next to their code.
pub use crate::commands::modes::ModesArgs;
pub use crate::commands::part60::Part60Args;

/// squall: turbulence, gusts, wind shear and downbursts for flight simulators
/// (Robinson & Reid, J. Aircraft 1990), coupled into an aircraft's equations of motion.
#[derive(Debug, Parser)]
#[command(name = "squall", version, propagate_version = true)]
pub struct Cli {
    /// Master seed for the commands that draw at random (turbulence, box, atmosphere, run,
    /// campaign run, demo, verify, stats latin-square); the same as giving --seed after the
    /// command, where its --help says what it seeds and its default. Given on the command
    /// line it wins over a scenario or campaign file's seed. Other commands refuse it.
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print turbulence intensities, length scales and the mean wind at a height.
    Profile(ProfileArgs),
    /// Generate a turbulence time history (Dryden, von Kármán, M1, SDG) as CSV, with an
    /// optional PSD-versus-theory plot.
    Turbulence(TurbulenceArgs),
    /// Generate a 3-D spectral turbulence box (M3/M4) as .npy, HAWC2 or TurbSim binary files.
    #[command(name = "box")]
    Box_(BoxArgs),
    /// Sample, draw or fit downburst models.
    #[command(subcommand)]
    Downburst(DownburstCommand),
    /// Fly one scenario (TOML) and write its time history, summary and plots.
    Run(RunArgs),
    /// Fly many scenarios and seeds in parallel, in shards, and merge shards.
    #[command(subcommand)]
    Campaign(CampaignCommand),
    /// Run the paper's study on the built-in scenarios and write DIR/report.md.
    Demo(DemoArgs),
    /// Evaluation statistics: ANOVA, paired comparisons, Latin squares.
    #[command(subcommand)]
    Stats(StatsCommand),
    /// Write the verification report (every model against its theory): DIR/verification.md
    /// and plots.
    Verify(VerifyArgs),
    /// Trim at a scenario's start, linearise the equations of motion there and print the five
    /// natural modes (controls fixed; with and without the pilot's yaw damper).
    Modes(ModesArgs),
    /// Sample a scenario's [atmosphere] along a recorded trajectory (CSV in, CSV out): the
    /// wind, gust rates, wind rates and F-factor an aircraft on that path meets.
    Atmosphere(AtmosphereArgs),
    /// Windshear check in the manner of 14 CFR Part 60 App. A Att. 5 (certification-style,
    /// not a qualification): fly every run of the list and write DIR/part60.md, tables as
    /// CSV and plots.
    Part60(Part60Args),
}

/// `squall atmosphere`.
#[derive(Debug, Args)]
pub struct AtmosphereArgs {
    /// Scenario file (TOML); its [atmosphere] section is used (and the [ils] runway and
    /// [aircraft] span/tail-arm keys that place and size it; other sections ignored).
    pub scenario: std::path::PathBuf,
    /// Trajectory CSV with the header columns t_s,x_m,y_m,z_m,vn_m_s,ve_m_s,vd_m_s,roll_rad,
    /// pitch_rad,yaw_rad (F_E north-east-down position in m, ground velocity in m/s, Euler
    /// angles in rad; any order, extra columns passed through), rows in time order.
    #[arg(long)]
    pub trajectory: std::path::PathBuf,
    /// Output CSV: the trajectory's columns, then wind_north_m_s … f_factor (written to a
    /// temporary file and renamed on success).
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Master seed; wins over the scenario file's top-level `seed` (absent: the file's
    /// seed, which defaults to 1).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
}

/// `squall run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (TOML; see scenarios/ for examples).
    pub scenario: std::path::PathBuf,
    /// Output directory (created): history.csv, summary.json, approach.png, wind.png.
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Master seed; wins over the scenario file's `seed` (absent: the file's seed, which
    /// defaults to 1).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Figures as png, svg, or both (each PNG with an SVG of the same name beside it).
    #[arg(long, value_enum, default_value_t = crate::plot::Format::Both)]
    pub format: crate::plot::Format,
}

/// `squall campaign …`.
#[derive(Debug, Subcommand)]
pub enum CampaignCommand {
    /// Fly a campaign file's scenarios × seeds (or one shard of them) and write the results
    /// as JSON.
    Run(CampaignRunArgs),
    /// Merge shard files of one campaign into one results file.
    Merge(CampaignMergeArgs),
}

/// `squall campaign run`.
#[derive(Debug, Args)]
pub struct CampaignRunArgs {
    /// Campaign file (TOML: name, scenarios = [...], seeds = { first, count }).
    pub campaign: std::path::PathBuf,
    /// Results file (JSON).
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Run only shard I of N (1-based), e.g. 2/8 for the second of eight batch jobs.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// First seed: the runs fly seeds N … N + seeds.count − 1, winning over the campaign
    /// file's seeds.first (absent: the file's seeds; the scenario files' own `seed` keys
    /// are never used by a campaign).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
}

/// `squall campaign merge`.
#[derive(Debug, Args)]
pub struct CampaignMergeArgs {
    /// Shard files written by `squall campaign run --shard`.
    #[arg(required = true)]
    pub shards: Vec<std::path::PathBuf>,
    /// Merged results file (JSON).
    #[arg(long)]
    pub out: std::path::PathBuf,
}

/// `squall verify`.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// Output directory (created).
    #[arg(long, default_value = "squall-verify")]
    pub out: std::path::PathBuf,
    /// First seed of the statistical checks: they draw from seeds N, N + 1, … where the
    /// default report draws from 1, 2, … [default: 1].
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Figures as png, svg, or both (each PNG with an SVG of the same name beside it).
    #[arg(long, value_enum, default_value_t = crate::plot::Format::Both)]
    pub format: crate::plot::Format,
}

/// `squall demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Output directory (created): report.md, plots, campaign results, the scenarios used.
    #[arg(long, default_value = "squall-demo")]
    pub out: std::path::PathBuf,
    /// Pilots (seeds) per scenario, 1–50.
    #[arg(long, default_value_t = 6, allow_negative_numbers = true, value_parser = at_least_one_u64)]
    pub pilots: u64,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// First pilot's seed: the pilots are seeds N … N + pilots − 1 (the built-in scenarios'
    /// own `seed` keys are not used) [default: 1].
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Figures as png, svg, or both (each PNG with an SVG of the same name beside it).
    #[arg(long, value_enum, default_value_t = crate::plot::Format::Both)]
    pub format: crate::plot::Format,
}

/// `squall stats …`.
#[derive(Debug, Subcommand)]
pub enum StatsCommand {
    /// Two-way ANOVA without replication from a long-format CSV with columns
    /// subject,treatment,value and an optional scale column (one table per scale plus a
    /// summary like the paper's Table 2).
    Anova(StatsFileArgs),
    /// Paired comparisons from a CSV with columns judge,winner,loser: circular triads,
    /// consistence per judge, agreement u, Kendall's W and the overall ranking.
    Paired(StatsFileArgs),
    /// A Latin-square presentation order (Williams-balanced for an even number of models);
    /// randomised when --seed is given.
    LatinSquare(LatinSquareArgs),
}

/// A CSV input and an output format.
#[derive(Debug, Args)]
pub struct StatsFileArgs {
    /// Input CSV file (with a header row).
    pub file: std::path::PathBuf,
    /// Print JSON instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// `squall stats latin-square`.
#[derive(Debug, Args)]
pub struct LatinSquareArgs {
    /// Number of models (within [2, 64]).
    #[arg(long, allow_negative_numbers = true, value_parser = at_least_one_usize)]
    pub n: usize,
    /// Model names, comma-separated (default M1, M2, …).
    #[arg(long, value_delimiter = ',')]
    pub models: Option<Vec<String>>,
    /// For an odd number of models, print the 2n-row Williams design balanced for
    /// first-order carry-over instead of a single square.
    #[arg(long)]
    pub balanced: bool,
    /// Randomise the presentation: the square's rows and the models' labels permuted with
    /// this seed (the column order kept, so a Williams square stays balanced). Without it
    /// the standard (unrandomised) square is printed, so there is no default seed.
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
}

/// `--model` of `squall turbulence`: a time-domain model of the library's one model enum
/// ([`squall::turbulence::TurbulenceKind`], whose names and help it shows; the boxes M3 and
/// M4 are made by `squall box`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TurbulenceModelArg(pub squall::turbulence::TurbulenceKind);

impl ValueEnum for TurbulenceModelArg {
    fn value_variants<'a>() -> &'a [Self] {
        use squall::turbulence::TurbulenceKind as K;
        &[Self(K::Dryden), Self(K::VonKarman), Self(K::M1), Self(K::M2)]
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let k = self.0;
        Some(clap::builder::PossibleValue::new(k.name()).help(k.description()).aliases(k.aliases().iter().copied()))
    }
}

/// Pitch-gust method for M1 (SDG: see --sdg-rotary).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PitchGustArg {
    /// Eq. 17 tail delay.
    TailDelay,
    /// MIL-F-8785C q filter (M1 only).
    MilFilter,
}

/// Shaping filters of the von Kármán model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum VonKarmanFilterArg {
    /// Band-limited filters fitted to the exact spectra (up to the frame's Nyquist
    /// frequency).
    Accurate,
    /// MIL-HDBK-1797 rational approximations (as JSBSim and MATLAB).
    MilHdbk1797,
}

/// How SDG makes p, q and r.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SdgRotaryArg {
    /// Rotary gust trains of their own: kurtosis as asked, MIL-F-8785C p, q, r variances.
    GradientTrains,
    /// The paper's: independent trains at each wingtip, q by Eq. 17 (kurtosis 4 for 5,
    /// variance 2σ²/b²).
    PaperWingtips,
}

/// `squall turbulence`.
#[derive(Debug, Args)]
pub struct TurbulenceArgs {
    /// Model.
    #[arg(long, value_enum)]
    pub model: TurbulenceModelArg,
    /// True airspeed, m/s (finite, ≥ 0; below 0.1 m/s the frozen field is not traversed).
    #[arg(long, default_value_t = 77.0, allow_negative_numbers = true)]
    pub airspeed_m_s: f64,
    /// Record length, s (finite, > 0).
    #[arg(long, default_value_t = 600.0, allow_negative_numbers = true)]
    pub duration_s: f64,
    /// Time step, s (finite, > 0, ≤ duration).
    #[arg(long, default_value_t = 0.02, allow_negative_numbers = true)]
    pub dt_s: f64,
    /// Height above ground, m: σ and L from the height model (MIL-F-8785C moderate unless
    /// --severity or --height-model say otherwise).
    #[arg(long, allow_negative_numbers = true, conflicts_with_all = ["sigma_m_s", "length_scale_m"])]
    pub height_m: Option<f64>,
    /// Height model used with --height-m.
    #[arg(long, value_enum, default_value_t = ProfileModel::MilF8785c)]
    pub height_model: ProfileModel,
    /// MIL-F-8785C severity used with --height-m and --height-model mil-f-8785c [default:
    /// moderate]; ESDU 85020 and a fixed σ have no severity.
    #[arg(long, value_enum, conflicts_with = "sigma_m_s")]
    pub severity: Option<SeverityArg>,
    /// The same σ for u, v and w, m/s (finite, > 0); needs --length-scale-m.
    #[arg(long, allow_negative_numbers = true, requires = "length_scale_m")]
    pub sigma_m_s: Option<f64>,
    /// The same length scale L for u, v and w, m (finite, > 0); needs --sigma-m-s.
    #[arg(long, allow_negative_numbers = true, requires = "sigma_m_s")]
    pub length_scale_m: Option<f64>,
    /// Wing span b for the rotary gusts, m.
    #[arg(long, default_value_t = squall::coupling::BOEING_747_SPAN_M, allow_negative_numbers = true)]
    pub span_m: f64,
    /// Tail arm l_h for the Eq. 17 pitch gust, m.
    #[arg(long, default_value_t = squall::coupling::BOEING_747_TAIL_ARM_M, allow_negative_numbers = true)]
    pub tail_arm_m: f64,
    /// Kurtosis of the gusts, within [3, 9] (3 = Gaussian) [default: 3 for dryden and
    /// von-karman, 5 for m1 and sdg, as in the paper]. For sdg it sets the intermittency.
    #[arg(long, allow_negative_numbers = true, conflicts_with = "intermittency")]
    pub kurtosis: Option<f64>,
    /// SDG intermittency F, within (0, 2/3]; kurtosis = 3/(1 − F) (the paper: F = 0.4).
    #[arg(long, allow_negative_numbers = true)]
    pub intermittency: Option<f64>,
    /// Time constant of the σ(t) patch generator, s.
    #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
    pub patch_time_constant_s: f64,
    /// Pitch-gust method for m1 (sdg's pitch gust follows --sdg-rotary).
    #[arg(long, value_enum, default_value_t = PitchGustArg::TailDelay)]
    pub pitch_gust: PitchGustArg,
    /// How sdg makes its rotary gusts p, q, r [default: gradient-trains].
    #[arg(long, value_enum)]
    pub sdg_rotary: Option<SdgRotaryArg>,
    /// Discretise the filters with Tustin's method instead of exactly.
    #[arg(long)]
    pub tustin: bool,
    /// Shaping filters of --model von-karman.
    #[arg(long, value_enum, default_value_t = VonKarmanFilterArg::Accurate)]
    pub von_karman_filter: VonKarmanFilterArg,
    /// Output CSV (header t_s,u_m_s,v_m_s,w_m_s,p_rad_s,q_rad_s,r_rad_s, body axes).
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Also draw the estimated PSD of each component over its theoretical spectrum
    /// (.png or .svg).
    #[arg(long)]
    pub plot: Option<std::path::PathBuf>,
    /// Master seed; every noise source draws its own named stream of it [default: 1].
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
}

/// `squall downburst …`.
#[derive(Debug, Subcommand)]
pub enum DownburstCommand {
    /// Evaluate a model at the points of a CSV (x_m,y_m,z_m,t_s; NED, z negative above
    /// ground) and write the wind and its nine gradient components.
    Sample(DownburstSampleArgs),
    /// Draw a vertical cross-section through the cell centre with a glide slope.
    Section(DownburstSectionArgs),
    /// Fit single- or triple-ring parameters to a glide-path wind profile.
    Fit(DownburstFitArgs),
}

/// Which downburst model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DownburstModelArg {
    /// One vortex ring and its ground image.
    Ring,
    /// Eq. 18's triple ring and images.
    TripleRing,
    /// Oseguera & Bowles (NASA TM-100632).
    OsegueraBowles,
    /// Vicroy (NASA TM-104053).
    Vicroy,
}

/// Core model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CoreArg {
    /// Rankine (solid body inside r_c).
    Rankine,
    /// Lamb–Oseen.
    LambOseen,
    /// Scully.
    Scully,
    /// No core (singular on the filament; zero there).
    None,
}

/// The parameters of a downburst model (SI, the library's names).
#[derive(Debug, Args, Clone)]
pub struct DownburstModelArgs {
    /// Model.
    #[arg(long, value_enum)]
    pub model: DownburstModelArg,
    /// Ring radius R (ring), reference radius r0 (triple ring), radius R (Oseguera–Bowles)
    /// or peak-outflow radius r_p (Vicroy), m.
    #[arg(long, default_value_t = 1000.0, allow_negative_numbers = true)]
    pub radius_m: f64,
    /// Ring height above ground, m (ring models only) [default: 500].
    #[arg(long, allow_negative_numbers = true)]
    pub height_m: Option<f64>,
    /// Circulation, m²/s; positive is a downburst (ring models only; Γ_ref for the triple
    /// ring) [default: 28000].
    #[arg(long, allow_negative_numbers = true)]
    pub circulation_m2_s: Option<f64>,
    /// Core radius, m (ring models only; of r0 for the triple ring, scaled with each ring)
    /// [default: 100].
    #[arg(long, allow_negative_numbers = true)]
    pub core_radius_m: Option<f64>,
    /// Core model (ring models only) [default: rankine].
    #[arg(long, value_enum)]
    pub core: Option<CoreArg>,
    /// Height of the maximum outflow z_m, m (Oseguera–Bowles and Vicroy only) [default: 75].
    #[arg(long, allow_negative_numbers = true)]
    pub outflow_height_m: Option<f64>,
    /// Maximum outflow, m/s (Oseguera–Bowles and Vicroy only) [default: 11].
    #[arg(long, allow_negative_numbers = true)]
    pub max_outflow_m_s: Option<f64>,
    /// Cell centre, north, m.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub x_m: f64,
    /// Cell centre, east, m.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub y_m: f64,
    /// Sample through a look-up table (ring models with a smooth or Rankine core) instead
    /// of the exact closed form.
    #[arg(long)]
    pub table: bool,
}

/// `squall downburst sample`.
#[derive(Debug, Args)]
pub struct DownburstSampleArgs {
    /// Model parameters.
    #[command(flatten)]
    pub model: DownburstModelArgs,
    /// Input CSV with columns x_m,y_m,z_m,t_s.
    #[arg(long)]
    pub points: std::path::PathBuf,
    /// Output CSV.
    #[arg(long)]
    pub out: std::path::PathBuf,
}

/// `squall downburst section`.
#[derive(Debug, Args)]
pub struct DownburstSectionArgs {
    /// Model parameters.
    #[command(flatten)]
    pub model: DownburstModelArgs,
    /// Half-width of the section either side of the centre, m.
    #[arg(long, default_value_t = 4000.0, allow_negative_numbers = true)]
    pub half_width_m: f64,
    /// Top of the section, m above ground.
    #[arg(long, default_value_t = 1500.0, allow_negative_numbers = true)]
    pub top_m: f64,
    /// Glide-slope angle, degrees (0 to omit).
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    pub glide_slope_deg: f64,
    /// Where the glide slope meets the ground, m north of the centre (the aircraft flies
    /// north toward it).
    #[arg(long, default_value_t = 3000.0, allow_negative_numbers = true)]
    pub touchdown_x_m: f64,
    /// Plot file (.png or .svg).
    #[arg(long)]
    pub plot: std::path::PathBuf,
    /// Ground speed for the hazard summary along the glide slope (F-factor, Part 60 cues),
    /// m/s.
    #[arg(long, default_value_t = 77.0, allow_negative_numbers = true)]
    pub approach_speed_m_s: f64,
    /// Also write the winds along the glide slope as CSV (distance, height, along-track
    /// and vertical wind), the input format of `squall downburst fit`.
    #[arg(long)]
    pub profile_out: Option<std::path::PathBuf>,
}

/// `squall downburst fit`.
#[derive(Debug, Args)]
pub struct DownburstFitArgs {
    /// Profile CSV: x_m (along track, north), z_m (height above ground, positive up),
    /// wx_m_s (along-track wind), wz_up_m_s (vertical wind, positive up).
    #[arg(long)]
    pub profile: std::path::PathBuf,
    /// Ring model to fit.
    #[arg(long, value_enum)]
    pub model: DownburstModelArg,
    /// Core model of the fitted rings.
    #[arg(long, value_enum, default_value_t = CoreArg::LambOseen)]
    pub core: CoreArg,
    /// Near-ground outflow target: the peak horizontal outflow, m/s, at
    /// --near-ground-height-m (e.g. the source microburst's maximum outflow).
    #[arg(long, allow_negative_numbers = true, requires = "near_ground_height_m")]
    pub near_ground_outflow_m_s: Option<f64>,
    /// Height of the near-ground outflow target, m above ground.
    #[arg(long, allow_negative_numbers = true, requires = "near_ground_outflow_m_s")]
    pub near_ground_height_m: Option<f64>,
    /// Physical bound on the fitted field's highest speed (at the ring cores), m/s: the fit
    /// is penalised above it and a fit still above it is rejected.
    #[arg(long, default_value_t = squall::downburst::fit::DEFAULT_MAX_SPEED_M_S, allow_negative_numbers = true)]
    pub max_speed_m_s: f64,
    /// Fit the glide path alone (core radius 0.1 min(R, h), no speed bound): the old fit,
    /// for comparison; the peaks are still reported.
    #[arg(long, conflicts_with_all = ["near_ground_outflow_m_s", "near_ground_height_m"])]
    pub glide_path_only: bool,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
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

/// Which intensity/scale model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ProfileModel {
    /// MIL-F-8785C (low altitude below 1000 ft, exceedance curves above 2000 ft).
    #[value(name = "mil-f-8785c")]
    MilF8785c,
    /// ESDU 85020 neutral boundary layer.
    #[value(name = "esdu-85020")]
    Esdu85020,
}

/// MIL-F-8785C severity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SeverityArg {
    /// W20 = 15 kt, exceedance 1e-2.
    Light,
    /// W20 = 30 kt, exceedance 1e-3.
    Moderate,
    /// W20 = 45 kt, exceedance 1e-5.
    Severe,
}

/// Spectral form for the MIL-F-8785C scales.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FormArg {
    /// Dryden (L = 1750 ft above 2000 ft).
    Dryden,
    /// von Kármán (L = 2500 ft above 2000 ft).
    VonKarman,
}

/// Mean-wind law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MeanWindArg {
    /// U = U_ref (h/h_ref)^α, α from Counihan's relation with z0 unless --exponent is given.
    PowerLaw,
    /// U = U_ref ln(h/z0)/ln(h_ref/z0).
    LogLaw,
    /// ESDU 85020 log-linear profile.
    #[value(name = "esdu-85020")]
    Esdu85020,
}

/// `squall profile`.
#[derive(Debug, Args)]
pub struct ProfileArgs {
    /// Height above ground level, m (finite, ≥ 0).
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub height_m: f64,
    /// Intensity and scale model.
    #[arg(long, value_enum, default_value_t = ProfileModel::MilF8785c)]
    pub model: ProfileModel,
    /// MIL-F-8785C severity (sets W20 and the exceedance curve) [default: moderate]; not
    /// with --model esdu-85020.
    #[arg(long, value_enum)]
    pub severity: Option<SeverityArg>,
    /// MIL-F-8785C: W20, wind speed at 20 ft that sets the low-altitude intensity, m/s
    /// (overrides the severity's value; within [0, 100]).
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    pub w20_m_s: Option<f64>,
    /// MIL-F-8785C: spectral form the length scales are for.
    #[arg(long, value_enum, default_value_t = FormArg::Dryden)]
    pub form: FormArg,
    /// Mean wind speed at the reference height, m/s (the paper: 8 m/s at 10 m).
    #[arg(long, default_value_t = 8.0, allow_negative_numbers = true)]
    pub reference_wind_m_s: f64,
    /// Reference height of the mean wind, m.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub reference_height_m: f64,
    /// Surface roughness length z0, m (ESDU 85020, log law, Counihan exponent).
    #[arg(long, default_value_t = 0.03, allow_negative_numbers = true)]
    pub roughness_length_m: f64,
    /// Latitude for ESDU 85020's Coriolis parameter, degrees (|φ| within [5, 90]).
    #[arg(long, default_value_t = 43.7, allow_negative_numbers = true)]
    pub latitude_deg: f64,
    /// Mean-wind law [default: power-law with --model mil-f-8785c, esdu-85020 with
    /// --model esdu-85020].
    #[arg(long, value_enum)]
    pub mean_wind: Option<MeanWindArg>,
    /// Power-law exponent α (default: Counihan's relation for z0); with --mean-wind
    /// power-law only.
    #[arg(long, allow_negative_numbers = true)]
    pub exponent: Option<f64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// A count that must be at least 1 (negative and zero values named in the message).
fn at_least_one_i128(s: &str) -> Result<i128, String> {
    let v: i128 = s.trim().parse().map_err(|_| format!("must be a whole number ≥ 1, got {s:?}"))?;
    if v < 1 {
        return Err(format!("must be ≥ 1, got {v}"));
    }
    Ok(v)
}

fn at_least_one_u64(s: &str) -> Result<u64, String> {
    let v = at_least_one_i128(s)?;
    u64::try_from(v).map_err(|_| format!("must be at most {}, got {v}", u64::MAX))
}

fn at_least_one_usize(s: &str) -> Result<usize, String> {
    let v = at_least_one_i128(s)?;
    usize::try_from(v).map_err(|_| format!("must be at most {}, got {v}", usize::MAX))
}
