//! `squall stats anova|paired|latin-square`.

use crate::args::at_least_one_usize;
use crate::error::{CliError, CliResult, fail};
use clap::{Args, Subcommand};
use squall::stats::anova::{AnovaRow, Observation, Significance, TwoWayAnova, anova_by_scale};
use squall::stats::design::{latin_square, williams_design};
use squall::stats::paired::{Comparison, PairedComparisons};
use std::path::Path;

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

/// `seed` is latin-square's `--seed` (`None`: the standard, unrandomised square).
pub fn run(c: &StatsCommand, seed: Option<u64>) -> CliResult {
    match c {
        StatsCommand::Anova(a) => anova(a),
        StatsCommand::Paired(a) => paired(a),
        StatsCommand::LatinSquare(a) => latin(a, seed),
    }
}

/// A parsed CSV: header names and rows (line number, fields).
struct Table {
    headers: Vec<String>,
    rows: Vec<(usize, Vec<String>)>,
}

fn read_csv(path: &Path) -> CliResult<Table> {
    let shown = path.display();
    let mut r = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(squall::limits::open_text(path)?);
    let headers: Vec<String> = r
        .headers()
        .map_err(|e| CliError(format!("{shown}: cannot read the header row: {e}")))?
        .iter()
        .map(|h| h.to_ascii_lowercase())
        .collect();
    let mut rows = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(|e| match e.kind() {
            csv::ErrorKind::UnequalLengths { pos, expected_len, len } => CliError(format!(
                "{shown} row {}: has {len} fields, expected {expected_len} like the header (ragged row)",
                pos.as_ref().map_or(0, |p| p.line())
            )),
            _ => CliError(format!("{shown}: {e}")),
        })?;
        let line = rec.position().map_or(0, |p| p.line() as usize);
        rows.push((line, rec.iter().map(str::to_string).collect()));
    }
    if rows.is_empty() {
        return fail(format!("{shown}: no data rows after the header"));
    }
    Ok(Table { headers, rows })
}

fn column(t: &Table, path: &Path, name: &str, required: bool) -> CliResult<Option<usize>> {
    match t.headers.iter().position(|h| h == name) {
        Some(i) => Ok(Some(i)),
        None if required => fail(format!(
            "{}: the header must have a column named {name:?} (found {})",
            path.display(),
            t.headers.join(",")
        )),
        None => Ok(None),
    }
}

fn anova(a: &StatsFileArgs) -> CliResult {
    let t = read_csv(&a.file)?;
    let p = &a.file;
    let cs = column(&t, p, "subject", true)?.expect("required");
    let ct = column(&t, p, "treatment", true)?.expect("required");
    let cv = column(&t, p, "value", true)?.expect("required");
    let csc = column(&t, p, "scale", false)?;
    let mut obs = Vec::with_capacity(t.rows.len());
    for (line, f) in &t.rows {
        let raw = &f[cv];
        let value: f64 = raw
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| CliError(format!("{} row {line}: value {raw:?} is not a finite number", p.display())))?;
        for (c, what) in [(cs, "subject"), (ct, "treatment")] {
            if f[c].is_empty() {
                return fail(format!("{} row {line}: the {what} is empty", p.display()));
            }
        }
        let o = Observation { row: *line, subject: f[cs].clone(), treatment: f[ct].clone(), value };
        obs.push((csc.map(|c| f[c].clone()).unwrap_or_default(), o));
    }
    let results = anova_by_scale(&obs).map_err(|e| CliError(format!("{}: {e}", p.display())))?;
    if a.json {
        let v: Vec<_> = results.iter().map(|(s, r)| serde_json::json!({"scale": s, "anova": r})).collect();
        println!("{}", serde_json::to_string_pretty(&v).expect("serialisable"));
        return Ok(());
    }
    for (scale, r) in &results {
        if !scale.is_empty() {
            println!("Scale: {scale}");
        }
        print_anova(r);
        println!();
    }
    if results.len() > 1 || !results[0].0.is_empty() {
        println!("Summary, P(x>F)%  (≤2.5 very significant, ≤5 significant, ≤10 mildly significant)");
        let w = results.iter().map(|(s, _)| s.chars().count()).max().unwrap_or(6).max(6);
        println!("{:<w$}  {:>10}  {:>10}", "Rating", "Subjects", "Treatments");
        for (s, r) in &results {
            println!("{:<w$}  {:>10}  {:>10}", s, pct(&r.subject_effect), pct(&r.treatment_effect));
        }
    }
    Ok(())
}

fn pct(r: &AnovaRow) -> String {
    match r.p_percent {
        Some(p) => {
            let mark = match Significance::of_percent(p) {
                Significance::VerySignificant => "**",
                Significance::Significant => "*",
                Significance::MildlySignificant => "+",
                Significance::NotSignificant => "",
            };
            format!("{p:.1}{mark}")
        }
        None => "—".into(),
    }
}

fn print_anova(r: &TwoWayAnova) {
    println!(
        "{:<12} {:>14} {:>14} {:>12} {:>9} {:>9}",
        "Effect", "Deg of freedom", "Sum of squares", "Mean square", "F value", "P(x>F)%"
    );
    let line = |name: &str, row: &AnovaRow, show_ms: bool| {
        let f = row.f_value.map_or(String::new(), |f| format!("{f:.4}"));
        let p = row.p_percent.map_or(String::new(), |p| format!("{p:.1}"));
        let ms = if show_ms { format!("{:.4}", row.mean_square) } else { String::new() };
        println!("{name:<12} {:>14} {:>14.4} {ms:>12} {f:>9} {p:>9}", row.degrees_of_freedom, row.sum_of_squares);
    };
    line("Subjects", &r.subject_effect, true);
    line("Treatments", &r.treatment_effect, true);
    line("Residual", &r.residual, true);
    line("Total", &r.total, false);
}

fn paired(a: &StatsFileArgs) -> CliResult {
    let t = read_csv(&a.file)?;
    let p = &a.file;
    let cj = column(&t, p, "judge", true)?.expect("required");
    let cw = column(&t, p, "winner", true)?.expect("required");
    let cl = column(&t, p, "loser", true)?.expect("required");
    let mut comps = Vec::with_capacity(t.rows.len());
    for (line, f) in &t.rows {
        for (c, what) in [(cj, "judge"), (cw, "winner"), (cl, "loser")] {
            if f[c].is_empty() {
                return fail(format!("{} row {line}: the {what} is empty", p.display()));
            }
        }
        comps.push(Comparison { row: *line, judge: f[cj].clone(), winner: f[cw].clone(), loser: f[cl].clone() });
    }
    let r = PairedComparisons::analyse(&comps).map_err(|e| CliError(format!("{}: {e}", p.display())))?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r).expect("serialisable"));
        return Ok(());
    }
    println!("{:<12} {:>16} {:>12}   scores ({})", "Judge", "circular triads", "consistence", r.objects.join(", "));
    for j in &r.judges {
        let scores: Vec<String> = j.scores.iter().map(|s| s.to_string()).collect();
        println!("{:<12} {:>16} {:>12.3}   {}", j.judge, j.circular_triads, j.consistence, scores.join(", "));
    }
    println!();
    println!("coefficient of agreement u = {:.4}", r.agreement);
    let sums: Vec<String> = r.objects.iter().zip(&r.rank_sums).map(|(o, s)| format!("{o} {s}")).collect();
    println!("rank sums: {}", sums.join(", "));
    println!(
        "Kendall's W = {:.4}, chi-squared = {:.3} on {} df, P = {:.1} %",
        r.kendall_w,
        r.chi_squared,
        r.objects.len() - 1,
        r.p_percent
    );
    // tied objects (same place) are joined by "=" and flagged "(tied)"
    let mut order = String::new();
    for (k, &i) in r.ranking.iter().enumerate() {
        if k > 0 {
            order.push_str(if r.places[i] == r.places[r.ranking[k - 1]] { "=" } else { "-" });
        }
        order.push_str(&r.objects[i]);
    }
    let tied = r.ranking.windows(2).any(|w| r.places[w[0]] == r.places[w[1]]);
    println!("overall ranking (best - worst): {order}{}", if tied { " (= tied: shared place)" } else { "" });
    let places: Vec<String> = r.ranking.iter().map(|&i| format!("{} {}", r.places[i], r.objects[i])).collect();
    println!("places: {}", places.join(", "));
    Ok(())
}

fn latin(a: &LatinSquareArgs, seed: Option<u64>) -> CliResult {
    let names: Vec<String> = match &a.models {
        Some(m) => {
            if m.len() != a.n {
                return fail(format!("--models must name exactly --n = {} models, got {}", a.n, m.len()));
            }
            let m: Vec<String> = m.iter().map(|s| s.trim().to_string()).collect();
            if let Some(k) = m.iter().position(String::is_empty) {
                return fail(format!(
                    "--models: name {} of {} is empty (two commas or a trailing comma?)",
                    k + 1,
                    m.len()
                ));
            }
            for (k, name) in m.iter().enumerate() {
                if let Some(j) = m[..k].iter().position(|o| o == name) {
                    return fail(format!(
                        "--models: {name:?} is given twice (names {} and {}); every model needs its own name",
                        j + 1,
                        k + 1
                    ));
                }
            }
            m
        }
        None => (1..=a.n).map(|i| format!("M{i}")).collect(),
    };
    let rows = if a.balanced { williams_design(a.n, seed) } else { latin_square(a.n, seed) }
        .map_err(|e| CliError(e.to_string().replace("the number of models", "--n")))?;
    for (i, r) in rows.iter().enumerate() {
        let order: Vec<&str> = r.iter().map(|&k| names[k].as_str()).collect();
        println!("pilot {:>2}: {}", i + 1, order.join(" "));
    }
    Ok(())
}
