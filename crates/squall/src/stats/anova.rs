//! Two-way analysis of variance without replication (subjects × treatments, one
//! observation per cell), as Robinson & Reid (1990) Tables 1 and 2 use it ("one-sided
//! ANOVA" in the paper; structurally the two-factor design). Formulas in docs/models.md §4.2:
//!
//! `SS_subj = t Σ_i (ȳ_i· − ȳ)²`, `SS_treat = s Σ_j (ȳ_·j − ȳ)²`, `SS_tot = Σ (y_ij − ȳ)²`,
//! `SS_res = SS_tot − SS_subj − SS_treat`; df `s − 1`, `t − 1`, `(s − 1)(t − 1)`, `st − 1`;
//! `F = MS / MS_res`, `P(x > F)` from the F distribution's survival function (statrs).

use crate::error::{Error, Result};
use serde::Serialize;
use statrs::distribution::{ContinuousCDF, FisherSnedecor};
use std::collections::HashMap;

/// One observation in long format.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// Where it came from (a file row number, for error messages).
    pub row: usize,
    /// The subject (pilot).
    pub subject: String,
    /// The treatment (model).
    pub treatment: String,
    /// The observed value (a rating, a standard deviation …).
    pub value: f64,
}

/// The significance bands of the paper: 0–2.5 % very significant, 2.5–5 % significant,
/// 5–10 % mildly significant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Significance {
    /// P ≤ 2.5 %.
    VerySignificant,
    /// 2.5 % < P ≤ 5 %.
    Significant,
    /// 5 % < P ≤ 10 %.
    MildlySignificant,
    /// P > 10 %.
    NotSignificant,
}

impl Significance {
    /// The band of a probability given in percent.
    pub fn of_percent(p_percent: f64) -> Self {
        if p_percent <= 2.5 {
            Self::VerySignificant
        } else if p_percent <= 5.0 {
            Self::Significant
        } else if p_percent <= 10.0 {
            Self::MildlySignificant
        } else {
            Self::NotSignificant
        }
    }
}

/// One line of an ANOVA table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AnovaRow {
    /// Sum of squares.
    pub sum_of_squares: f64,
    /// Degrees of freedom.
    pub degrees_of_freedom: usize,
    /// Mean square `SS/df` (NaN for the total line's use is avoided: it is `SS/df` too).
    pub mean_square: f64,
    /// F value `MS/MS_res` (effects only). Infinite when the residual is exactly zero and
    /// the effect is not.
    pub f_value: Option<f64>,
    /// `P(x > F)` in percent (effects only).
    pub p_percent: Option<f64>,
}

/// A two-way ANOVA without replication.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TwoWayAnova {
    /// Subject labels in table order.
    pub subjects: Vec<String>,
    /// Treatment labels in table order.
    pub treatments: Vec<String>,
    /// Between-subjects effect.
    pub subject_effect: AnovaRow,
    /// Between-treatments effect.
    pub treatment_effect: AnovaRow,
    /// Residual (interaction + error).
    pub residual: AnovaRow,
    /// Total.
    pub total: AnovaRow,
}

/// `P(x > F)` in percent for an F(df1, df2) variable.
pub fn f_survival_percent(f: f64, df1: usize, df2: usize) -> Result<f64> {
    let d = FisherSnedecor::new(df1 as f64, df2 as f64)
        .map_err(|e| Error::Invalid(format!("F distribution with df ({df1}, {df2}): {e}")))?;
    Ok(100.0 * d.sf(f))
}

fn effect(ss: f64, df: usize, ms_res: f64, df_res: usize) -> Result<AnovaRow> {
    let ms = ss / df as f64;
    let (f, p) = if ms_res > 0.0 {
        let f = ms / ms_res;
        (Some(f), Some(f_survival_percent(f, df, df_res)?))
    } else if ms > 0.0 {
        (Some(f64::INFINITY), Some(0.0))
    } else {
        (None, None)
    };
    Ok(AnovaRow { sum_of_squares: ss, degrees_of_freedom: df, mean_square: ms, f_value: f, p_percent: p })
}

impl TwoWayAnova {
    /// From a complete matrix `y[i][j]` (subject i, treatment j), at least 2 × 2, finite.
    pub fn from_matrix(y: &[Vec<f64>], subjects: Vec<String>, treatments: Vec<String>) -> Result<Self> {
        let s = y.len();
        let t = y.first().map_or(0, |r| r.len());
        if s < 2 || t < 2 {
            return Err(Error::Invalid(format!(
                "ANOVA needs at least two subjects and two treatments (got {s} and {t})"
            )));
        }
        if subjects.len() != s || treatments.len() != t {
            return Err(Error::Invalid("ANOVA labels do not match the data matrix".into()));
        }
        for (i, row) in y.iter().enumerate() {
            if row.len() != t {
                return Err(Error::Invalid(format!("subject {} has {} values, expected {t}", subjects[i], row.len())));
            }
            if let Some(j) = row.iter().position(|v| !v.is_finite()) {
                return Err(Error::Invalid(format!(
                    "value for subject {} treatment {} is not finite",
                    subjects[i], treatments[j]
                )));
            }
        }
        let n = (s * t) as f64;
        let grand = y.iter().flatten().sum::<f64>() / n;
        let ss_tot: f64 = y.iter().flatten().map(|v| (v - grand).powi(2)).sum();
        let ss_subj: f64 = y.iter().map(|r| (r.iter().sum::<f64>() / t as f64 - grand).powi(2)).sum::<f64>() * t as f64;
        let ss_treat: f64 =
            (0..t).map(|j| (y.iter().map(|r| r[j]).sum::<f64>() / s as f64 - grand).powi(2)).sum::<f64>() * s as f64;
        // Clamp round-off: the residual of an additive data set is exactly zero in theory.
        let ss_res = (ss_tot - ss_subj - ss_treat).max(0.0);
        let df_res = (s - 1) * (t - 1);
        let ms_res = ss_res / df_res as f64;
        Ok(Self {
            subjects,
            treatments,
            subject_effect: effect(ss_subj, s - 1, ms_res, df_res)?,
            treatment_effect: effect(ss_treat, t - 1, ms_res, df_res)?,
            residual: AnovaRow {
                sum_of_squares: ss_res,
                degrees_of_freedom: df_res,
                mean_square: ms_res,
                f_value: None,
                p_percent: None,
            },
            total: AnovaRow {
                sum_of_squares: ss_tot,
                degrees_of_freedom: s * t - 1,
                mean_square: ss_tot / (n - 1.0),
                f_value: None,
                p_percent: None,
            },
        })
    }

    /// From long-format observations. Every (subject, treatment) cell must appear exactly
    /// once: a missing or repeated cell is an error naming the rows involved, never
    /// silently dropped. Subjects and treatments keep their order of first appearance.
    pub fn from_observations(obs: &[Observation]) -> Result<Self> {
        let mut subjects = Labels::default();
        let mut treatments = Labels::default();
        let mut cells: HashMap<(usize, usize), (usize, f64)> = HashMap::with_capacity(obs.len());
        for o in obs {
            if !o.value.is_finite() {
                return Err(Error::Invalid(format!("row {}: value {} is not a finite number", o.row, o.value)));
            }
            let i = subjects.index(&o.subject);
            let j = treatments.index(&o.treatment);
            if let Some((first, _)) = cells.insert((i, j), (o.row, o.value)) {
                return Err(Error::Invalid(format!(
                    "row {}: subject {:?} with treatment {:?} already appears in row {first} (one observation per cell)",
                    o.row, o.subject, o.treatment
                )));
            }
        }
        let (subjects, treatments) = (subjects.names, treatments.names);
        let (s, t) = (subjects.len(), treatments.len());
        if s < 2 || t < 2 {
            return Err(Error::Invalid(format!(
                "ANOVA needs at least two subjects and two treatments (got {s} and {t})"
            )));
        }
        // Every cell once: with no repeats, a complete table has exactly s·t observations.
        // Find the first missing cell (in subject, then treatment order) before the s × t
        // table is allocated, from the per-subject counts (memory of the input's size).
        if s.checked_mul(t) != Some(cells.len()) {
            let mut per_subject = vec![0usize; s];
            for (i, _) in cells.keys() {
                per_subject[*i] += 1;
            }
            let i = per_subject.iter().position(|c| *c < t).expect("fewer cells than s·t");
            let j = (0..t).find(|j| !cells.contains_key(&(i, *j))).expect("a subject short of cells");
            return Err(Error::Invalid(format!(
                "missing cell: subject {:?} has no value for treatment {:?} ({} of the {s} × {t} cells are present)",
                subjects[i],
                treatments[j],
                cells.len()
            )));
        }
        let mut y = vec![vec![0.0; t]; s];
        for ((i, j), (_, v)) in cells {
            y[i][j] = v;
        }
        Self::from_matrix(&y, subjects, treatments)
    }
}

/// Labels in order of first appearance, with a hash lookup.
#[derive(Debug, Default)]
pub(crate) struct Labels {
    /// The labels, in order of first appearance.
    pub(crate) names: Vec<String>,
    lookup: HashMap<String, usize>,
}

impl Labels {
    /// The index of `key`, added at the end when new.
    pub(crate) fn index(&mut self, key: &str) -> usize {
        if let Some(i) = self.lookup.get(key) {
            return *i;
        }
        self.names.push(key.to_string());
        self.lookup.insert(key.to_string(), self.names.len() - 1);
        self.names.len() - 1
    }
}

/// One ANOVA per rating scale (the paper's Table 2), scales in order of first appearance.
pub fn anova_by_scale(obs: &[(String, Observation)]) -> Result<Vec<(String, TwoWayAnova)>> {
    let mut scales = Labels::default();
    let mut groups: Vec<Vec<Observation>> = Vec::new();
    for (scale, o) in obs {
        let k = scales.index(scale);
        if groups.len() <= k {
            groups.push(Vec::new());
        }
        groups[k].push(o.clone());
    }
    scales
        .names
        .into_iter()
        .zip(groups)
        .map(|(s, g)| {
            TwoWayAnova::from_observations(&g)
                .map(|a| (s.clone(), a))
                .map_err(|e| Error::Invalid(format!("scale {s:?}: {e}")))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/verification.md, check 25, and the paper's Table 1: from its sums of squares,
    /// F(5, 15) = 1.5537 → 23.3 % and F(3, 15) = 1.9336 → 16.8 %.
    #[test]
    fn table_1_from_the_papers_sums_of_squares() {
        let (ss_s, ss_t, ss_r): (f64, f64, f64) = (12.0933, 9.0300, 23.3500);
        let ms_r = ss_r / 15.0;
        let f_s = (ss_s / 5.0) / ms_r;
        let f_t = (ss_t / 3.0) / ms_r;
        assert!((f_s - 1.5537).abs() < 5e-5, "{f_s}");
        assert!((f_t - 1.9336).abs() < 5e-5, "{f_t}");
        let p_s = f_survival_percent(f_s, 5, 15).unwrap();
        let p_t = f_survival_percent(f_t, 3, 15).unwrap();
        assert!((p_s - 23.264).abs() < 5e-3, "{p_s}");
        assert!((p_t - 16.754).abs() < 5e-3, "{p_t}");
        assert_eq!(format!("{p_s:.1}/{p_t:.1}"), "23.3/16.8");
        assert!((ss_s + ss_t + ss_r - 44.4733).abs() < 1e-9);
    }

    /// Critical values quoted in docs/models.md §4.2: P(F > F_crit) = 10/5/2.5 %.
    #[test]
    fn critical_f_values() {
        for (f, df1, p) in [
            (2.2730, 5, 10.0),
            (2.9013, 5, 5.0),
            (3.5764, 5, 2.5),
            (2.4898, 3, 10.0),
            (3.2874, 3, 5.0),
            (4.1528, 3, 2.5),
        ] {
            let got = f_survival_percent(f, df1, 15).unwrap();
            assert!((got - p).abs() < 2e-3, "F({df1},15) = {f}: {got} %");
        }
    }

    /// docs/models.md §4.2: the F values implied by Table 2's P values (subjects F(5, 15),
    /// treatments F(3, 15)) give back the printed percentages.
    #[test]
    fn table_2_implied_f_values() {
        for (f, df1, p) in [
            (5.6504, 5, 0.4),
            (1.6889, 3, 21.2),
            (6.5664, 5, 0.2),
            (3.9613, 3, 2.9),
            (4.1091, 5, 1.5),
            (4.5163, 3, 1.9),
        ] {
            let got = f_survival_percent(f, df1, 15).unwrap();
            assert_eq!(format!("{got:.1}"), format!("{p:.1}"), "F({df1},15) = {f}");
        }
    }

    /// A full ANOVA on a 3 × 3 data set computed by hand.
    ///
    /// y = [[1, 2, 3], [2, 4, 6], [3, 3, 6]]: grand mean 30/9 = 10/3;
    /// subject means 2, 4, 4 → SS_subj = 3[(2 − 10/3)² + 2(4 − 10/3)²] = 3[16/9 + 8/9] = 8;
    /// treatment means 2, 3, 5 → SS_treat = 3[(4/3)² + (1/3)² + (5/3)²] = 3·42/9 = 14;
    /// SS_tot = Σy² − 9·(10/3)² = 124 − 100 = 24 → SS_res = 2, df 2, 2, 4, 8;
    /// MS = 4, 7, 0.5 → F = 8 and 14.
    #[test]
    fn hand_computed_anova() {
        let y = vec![vec![1.0, 2.0, 3.0], vec![2.0, 4.0, 6.0], vec![3.0, 3.0, 6.0]];
        let labels = |p: &str| (1..=3).map(|i| format!("{p}{i}")).collect::<Vec<_>>();
        let a = TwoWayAnova::from_matrix(&y, labels("P"), labels("M")).unwrap();
        assert!((a.subject_effect.sum_of_squares - 8.0).abs() < 1e-12);
        assert!((a.treatment_effect.sum_of_squares - 14.0).abs() < 1e-12);
        assert!((a.residual.sum_of_squares - 2.0).abs() < 1e-12);
        assert!((a.total.sum_of_squares - 24.0).abs() < 1e-12);
        assert_eq!(
            (a.subject_effect.degrees_of_freedom, a.residual.degrees_of_freedom, a.total.degrees_of_freedom),
            (2, 4, 8)
        );
        assert!((a.subject_effect.f_value.unwrap() - 8.0).abs() < 1e-12);
        assert!((a.treatment_effect.f_value.unwrap() - 14.0).abs() < 1e-12);
        // F(2, 4) survival has the closed form (1 + F/2)^(−2): F = 8 → 1/25 = 4 %;
        // F = 14 → 1/64 = 1.5625 %.
        assert!((a.subject_effect.p_percent.unwrap() - 4.0).abs() < 1e-9);
        assert!((a.treatment_effect.p_percent.unwrap() - 1.5625).abs() < 1e-9);
        assert_eq!(Significance::of_percent(4.0), Significance::Significant);
        assert_eq!(Significance::of_percent(1.5625), Significance::VerySignificant);
        assert_eq!(Significance::of_percent(7.0), Significance::MildlySignificant);
        assert_eq!(Significance::of_percent(23.3), Significance::NotSignificant);
    }

    fn obs(row: usize, s: &str, t: &str, v: f64) -> Observation {
        Observation { row, subject: s.into(), treatment: t.into(), value: v }
    }

    #[test]
    fn long_format_and_its_errors() {
        let mut o = vec![obs(2, "a", "x", 1.0), obs(3, "a", "y", 2.0), obs(4, "b", "x", 2.0), obs(5, "b", "y", 5.0)];
        let a = TwoWayAnova::from_observations(&o).unwrap();
        assert_eq!(a.subjects, vec!["a", "b"]);
        o.pop();
        let e = TwoWayAnova::from_observations(&o).unwrap_err().to_string();
        assert!(e.contains("missing cell") && e.contains("\"b\"") && e.contains("\"y\""), "{e}");
        o.push(obs(6, "a", "x", 3.0));
        let e = TwoWayAnova::from_observations(&o).unwrap_err().to_string();
        assert!(e.contains("row 6") && e.contains("row 2"), "{e}");
        let e =
            TwoWayAnova::from_observations(&[obs(2, "a", "x", 1.0), obs(3, "a", "y", 1.0)]).unwrap_err().to_string();
        assert!(e.contains("two subjects"), "{e}");
        let e = TwoWayAnova::from_observations(&[obs(9, "a", "x", f64::NAN)]).unwrap_err().to_string();
        assert!(e.contains("row 9"), "{e}");
    }

    #[test]
    fn zero_residual_is_reported_not_nan() {
        // Purely additive data: residual exactly zero.
        let y = vec![vec![1.0, 2.0], vec![3.0, 4.0]];
        let a = TwoWayAnova::from_matrix(&y, vec!["a".into(), "b".into()], vec!["x".into(), "y".into()]).unwrap();
        assert_eq!(a.subject_effect.f_value, Some(f64::INFINITY));
        assert_eq!(a.subject_effect.p_percent, Some(0.0));
    }

    /// 20 000 distinct rows (each its own subject and treatment) are a missing-cell error
    /// found without the 20000² table; the lookup is hashed (linear).
    #[test]
    fn anova_with_many_distinct_rows() {
        let obs: Vec<Observation> = (0..20_000)
            .map(|i| Observation { row: i + 2, subject: format!("s{i}"), treatment: format!("t{i}"), value: 1.0 })
            .collect();
        let start = std::time::Instant::now();
        let e = TwoWayAnova::from_observations(&obs).unwrap_err().to_string();
        assert!(e.contains("missing cell") && e.contains("\"s0\"") && e.contains("\"t1\""), "{e}");
        assert!(e.contains("20000 of the 20000 × 20000 cells"), "{e}");
        assert!(start.elapsed().as_secs_f64() < 10.0, "{:?}", start.elapsed());
    }
}
