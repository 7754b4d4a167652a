//! The stats inputs: a CSV read as `squall stats` reads it (trimmed, `#` comments,
//! lower-case headers), its rows turned into ANOVA observations (`subject`, `treatment`,
//! `value`, optional `scale`) or paired comparisons (`judge`, `winner`, `loser`) and
//! analysed by the library.
#![no_main]

use libfuzzer_sys::fuzz_target;
use squall::stats::anova::{Observation, anova_by_scale};
use squall::stats::paired::{Comparison, PairedComparisons};

fuzz_target!(|data: &[u8]| {
    let mut r = csv::ReaderBuilder::new().trim(csv::Trim::All).comment(Some(b'#')).from_reader(data);
    let Ok(headers) = r.headers().map(|h| h.iter().map(str::to_ascii_lowercase).collect::<Vec<_>>()) else {
        return;
    };
    let col = |name: &str| headers.iter().position(|h| h == name);
    let mut rows = Vec::new();
    for (k, rec) in r.records().enumerate() {
        let Ok(rec) = rec else { return };
        rows.push((k + 2, rec.iter().map(str::to_string).collect::<Vec<_>>()));
    }
    if let (Some(cs), Some(ct), Some(cv)) = (col("subject"), col("treatment"), col("value")) {
        let csc = col("scale");
        let mut obs = Vec::new();
        for (row, f) in &rows {
            let Some(value) = f.get(cv).and_then(|v| v.parse::<f64>().ok()).filter(|v| v.is_finite()) else {
                return;
            };
            let (Some(subject), Some(treatment)) = (f.get(cs), f.get(ct)) else { return };
            let scale = csc.and_then(|c| f.get(c)).cloned().unwrap_or_default();
            obs.push((scale, Observation { row: *row, subject: subject.clone(), treatment: treatment.clone(), value }));
        }
        let _ = anova_by_scale(&obs);
    }
    if let (Some(cj), Some(cw), Some(cl)) = (col("judge"), col("winner"), col("loser")) {
        let mut cmp = Vec::new();
        for (row, f) in &rows {
            let (Some(judge), Some(winner), Some(loser)) = (f.get(cj), f.get(cw), f.get(cl)) else { return };
            cmp.push(Comparison { row: *row, judge: judge.clone(), winner: winner.clone(), loser: loser.clone() });
        }
        let _ = PairedComparisons::analyse(&cmp);
    }
});
