//! Paired comparisons (Kendall & Babington Smith, *Biometrika* 31, 1940; Kendall, *Rank
//! Correlation Methods*), as used by Robinson & Reid (1990) Table 3 through Seaver &
//! Stillwell (NUREG/CR-2743). Formulas in docs/models.md §4.3:
//!
//! * circular triads of a judge: `d = C(n,3) − Σ_i C(a_i, 2)` (a_i = wins of object i);
//! * coefficient of consistence: `ζ = 1 − 24d/(n³ − n)` (n odd), `1 − 24d/(n³ − 4n)` (n even);
//! * coefficient of agreement: `u = 2Σ/(C(m,2) C(n,2)) − 1`, `Σ = Σ_{i≠j} C(γ_ij, 2)`,
//!   γ_ij = number of judges preferring i to j;
//! * Kendall's concordance `W = 12S/(m²(n³ − n))`, `S = Σ_j (R_j − m(n+1)/2)²` over the rank
//!   sums R_j of the judges' rankings (ties take mid-ranks; W is the uncorrected form the
//!   paper's 0.122 corresponds to), with `χ² = m(n − 1)W` on n − 1 degrees of freedom.
//!
//! The paper's κ "coefficient of within-pilot consistency" is ζ; its W is Kendall's W
//! (docs/models.md §4.3 shows W = 0.1222 for rank sums 11, 16, 16, 17).
//!
//! Overall ranking: by rank sum (smaller is better). Objects with equal rank sums are
//! ordered head to head: within the tied group each object scores its wins against the
//! other members (γ_ij summed over the group; for two objects, the pair's direct
//! comparisons decide); a subgroup still level is ordered the same way among itself, and
//! objects that no head-to-head count separates are tied and share a place (the best of
//! the positions they occupy, "1, 2, 2, 4"). Order of appearance never decides.

use crate::error::{Error, Result};
use crate::stats::anova::Labels;
use serde::Serialize;
use statrs::distribution::{ChiSquared, ContinuousCDF};
use std::collections::HashMap;

/// One comparison: `judge` preferred `winner` to `loser`.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Source row, for error messages.
    pub row: usize,
    /// The judge (pilot).
    pub judge: String,
    /// The preferred object (model).
    pub winner: String,
    /// The other object.
    pub loser: String,
}

/// One judge's results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JudgeSummary {
    /// The judge.
    pub judge: String,
    /// Wins per object, in the order of [`PairedComparisons::objects`].
    pub scores: Vec<usize>,
    /// Number of circular triads d.
    pub circular_triads: usize,
    /// Coefficient of consistence ζ (1 = perfectly transitive).
    pub consistence: f64,
    /// The judge's ranks (1 = best; ties take the mid-rank), per object.
    pub ranks: Vec<f64>,
}

/// The analysis of a complete paired-comparison experiment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairedComparisons {
    /// Objects in order of first appearance.
    pub objects: Vec<String>,
    /// Per-judge results, judges in order of first appearance.
    pub judges: Vec<JudgeSummary>,
    /// γ_ij: how many judges preferred object i to object j.
    pub preference_counts: Vec<Vec<usize>>,
    /// Coefficient of agreement u.
    pub agreement: f64,
    /// Rank sums R_j over judges.
    pub rank_sums: Vec<f64>,
    /// Kendall's W.
    pub kendall_w: f64,
    /// χ² = m(n − 1)W.
    pub chi_squared: f64,
    /// P(χ²_{n−1} > χ²), in percent.
    pub p_percent: f64,
    /// Overall ranking, best first (indices into `objects`): by rank sum, ties broken head
    /// to head (module docs); tied objects are adjacent, in order of appearance.
    pub ranking: Vec<usize>,
    /// Overall place per object (1 = best), in the order of `objects`; tied objects share
    /// a place.
    pub places: Vec<usize>,
}

/// Order a group of objects tied on rank sum head to head (module docs): the classes of
/// still-tied objects, best first.
fn head_to_head(group: Vec<usize>, gamma: &[Vec<usize>]) -> Vec<Vec<usize>> {
    if group.len() < 2 {
        return vec![group];
    }
    let score = |i: usize| group.iter().filter(|&&j| j != i).map(|&j| gamma[i][j]).sum::<usize>();
    let mut sorted = group.clone();
    sorted.sort_by(|&a, &b| score(b).cmp(&score(a)).then(a.cmp(&b)));
    let mut classes: Vec<Vec<usize>> = Vec::new();
    for i in sorted {
        match classes.last_mut() {
            Some(c) if score(c[0]) == score(i) => c.push(i),
            _ => classes.push(vec![i]),
        }
    }
    if classes.len() == 1 {
        return classes;
    }
    classes.into_iter().flat_map(|c| head_to_head(c, gamma)).collect()
}

/// Best-first ranking and shared places from rank sums and preference counts.
fn overall_ranking(rank_sums: &[f64], gamma: &[Vec<usize>]) -> (Vec<usize>, Vec<usize>) {
    let n = rank_sums.len();
    let mut by_sum: Vec<usize> = (0..n).collect();
    by_sum.sort_by(|&a, &b| rank_sums[a].total_cmp(&rank_sums[b]).then(a.cmp(&b)));
    let mut ranking = Vec::with_capacity(n);
    let mut places = vec![0; n];
    let mut k = 0;
    while k < n {
        let mut end = k + 1;
        while end < n && rank_sums[by_sum[end]] == rank_sums[by_sum[k]] {
            end += 1;
        }
        for class in head_to_head(by_sum[k..end].to_vec(), gamma) {
            let place = ranking.len() + 1;
            for &i in &class {
                places[i] = place;
            }
            ranking.extend(class);
        }
        k = end;
    }
    (ranking, places)
}

fn choose2(k: usize) -> usize {
    k * k.saturating_sub(1) / 2
}

/// Circular triads from a judge's score vector (wins per object).
pub fn circular_triads(scores: &[usize]) -> usize {
    let n = scores.len();
    let c3 = n * n.saturating_sub(1) * n.saturating_sub(2) / 6;
    c3 - scores.iter().map(|&a| choose2(a)).sum::<usize>()
}

/// Coefficient of consistence ζ for `d` circular triads among `n` objects (n ≥ 3).
pub fn consistence(d: usize, n: usize) -> f64 {
    let n = n as f64;
    let denom = if (n as usize) % 2 == 1 { n * n * n - n } else { n * n * n - 4.0 * n };
    1.0 - 24.0 * d as f64 / denom
}

/// Kendall's W from rank sums over `m` judges (uncorrected for ties).
pub fn kendall_w_from_rank_sums(rank_sums: &[f64], m: usize) -> f64 {
    let n = rank_sums.len() as f64;
    let m = m as f64;
    let mean = m * (n + 1.0) / 2.0;
    let s: f64 = rank_sums.iter().map(|r| (r - mean).powi(2)).sum();
    12.0 * s / (m * m * (n * n * n - n))
}

/// Mid-ranks (1 = largest score).
fn ranks_from_scores(scores: &[usize]) -> Vec<f64> {
    scores
        .iter()
        .map(|&a| {
            let better = scores.iter().filter(|&&b| b > a).count() as f64;
            let tied = scores.iter().filter(|&&b| b == a).count() as f64;
            better + (tied + 1.0) / 2.0
        })
        .collect()
}

impl PairedComparisons {
    /// Analyse comparisons. Each judge must compare every pair of objects exactly once
    /// (a complete design); a judge comparing an object with itself, a pair compared twice
    /// by one judge, or a missing pair is an error naming the row or the pair. At least two
    /// judges and three objects are needed.
    pub fn analyse(comparisons: &[Comparison]) -> Result<Self> {
        let mut objects = Labels::default();
        let mut judges = Labels::default();
        // (judge, lower object, higher object) → row, and (judge, winner, loser), from the
        // input alone: nothing is sized by the number of labels before the design is known
        // to be complete.
        let mut seen: HashMap<(usize, usize, usize), usize> = HashMap::with_capacity(comparisons.len());
        let mut coded = Vec::with_capacity(comparisons.len());
        for c in comparisons {
            if c.winner == c.loser {
                return Err(Error::Invalid(format!(
                    "row {}: judge {:?} compares {:?} with itself",
                    c.row, c.judge, c.winner
                )));
            }
            let (w, l) = (objects.index(&c.winner), objects.index(&c.loser));
            let k = judges.index(&c.judge);
            coded.push((k, w, l));
        }
        let (n, m) = (objects.names.len(), judges.names.len());
        if n < 3 || m < 2 {
            return Err(Error::Invalid(format!(
                "paired comparisons need at least two judges and three objects (got {m} and {n})"
            )));
        }
        for (c, &(k, w, l)) in comparisons.iter().zip(&coded) {
            if let Some(first) = seen.insert((k, w.min(l), w.max(l)), c.row) {
                return Err(Error::Invalid(format!(
                    "row {}: judge {:?} already compared {:?} and {:?} in row {first}",
                    c.row, c.judge, c.winner, c.loser
                )));
            }
        }
        // With no repeats, a complete design has m·n(n − 1)/2 comparisons; find the first
        // missing pair (judge, then pair order) from per-judge, per-object counts.
        let pairs = n.checked_mul(n - 1).map(|p| p / 2);
        if pairs.and_then(|p| p.checked_mul(m)) != Some(seen.len()) {
            let mut count: HashMap<(usize, usize), usize> = HashMap::new();
            for &(k, a, b) in seen.keys() {
                *count.entry((k, a)).or_default() += 1;
                *count.entry((k, b)).or_default() += 1;
            }
            let short = |k: usize, a: usize| count.get(&(k, a)).copied().unwrap_or(0) < n - 1;
            let k = (0..m).find(|&k| (0..n).any(|a| short(k, a))).expect("fewer comparisons than a complete design");
            let a = (0..n).find(|&a| short(k, a)).expect("a judge short of comparisons");
            let b = (a + 1..n).find(|&b| !seen.contains_key(&(k, a, b))).expect("the first object short of a pair");
            return Err(Error::Invalid(format!(
                "judge {:?} never compared {:?} and {:?} (every judge must compare every pair once)",
                judges.names[k], objects.names[a], objects.names[b]
            )));
        }
        let (objects, judges) = (objects.names, judges.names);
        let mut gamma = vec![vec![0usize; n]; n];
        let mut wins = vec![vec![0usize; n]; m];
        for &(k, w, l) in &coded {
            gamma[w][l] += 1;
            wins[k][w] += 1;
        }
        let mut summaries = Vec::with_capacity(m);
        for k in 0..m {
            let d = circular_triads(&wins[k]);
            summaries.push(JudgeSummary {
                judge: judges[k].clone(),
                scores: wins[k].clone(),
                circular_triads: d,
                consistence: consistence(d, n),
                ranks: ranks_from_scores(&wins[k]),
            });
        }
        let sigma: usize = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .filter(|(i, j)| i != j)
            .map(|(i, j)| choose2(gamma[i][j]))
            .sum();
        let agreement = 2.0 * sigma as f64 / (choose2(m) * choose2(n)) as f64 - 1.0;
        let rank_sums: Vec<f64> = (0..n).map(|j| summaries.iter().map(|s| s.ranks[j]).sum()).collect();
        let w = kendall_w_from_rank_sums(&rank_sums, m);
        let chi2 = m as f64 * (n as f64 - 1.0) * w;
        let p = 100.0
            * ChiSquared::new(n as f64 - 1.0).map_err(|e| Error::Invalid(format!("χ² distribution: {e}")))?.sf(chi2);
        let (ranking, places) = overall_ranking(&rank_sums, &gamma);
        Ok(Self {
            objects,
            judges: summaries,
            preference_counts: gamma,
            agreement,
            rank_sums,
            kendall_w: w,
            chi_squared: chi2,
            p_percent: p,
            ranking,
            places,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/models.md §4.3: for n = 4, d_max = 2 and ζ ∈ {1, 0.5, 0}; score vectors
    /// (3,2,1,0) → d = 0, (3,1,1,1) and (2,2,2,0) → d = 1, (2,2,1,1) → d = 2.
    #[test]
    fn circular_triads_and_consistence_for_four_objects() {
        assert_eq!(circular_triads(&[3, 2, 1, 0]), 0);
        assert_eq!(circular_triads(&[3, 1, 1, 1]), 1);
        assert_eq!(circular_triads(&[2, 2, 2, 0]), 1);
        assert_eq!(circular_triads(&[2, 2, 1, 1]), 2);
        assert_eq!(consistence(0, 4), 1.0);
        assert_eq!(consistence(1, 4), 0.5);
        assert_eq!(consistence(2, 4), 0.0);
        // Odd n: n = 3 has d_max = 1 → ζ = 1 − 24/24 = 0; n = 5: d_max = 5 → 1 − 120/120 = 0.
        assert_eq!(consistence(1, 3), 0.0);
        assert_eq!(consistence(5, 5), 0.0);
    }

    /// W = 0.1222 for rank sums 11, 16, 16, 17 with m = 6, n = 4 (Table 3's 0.122);
    /// χ² = 2.2 on 3 df, P = 53.2 %.
    #[test]
    fn kendall_w_of_table_3() {
        let w = kendall_w_from_rank_sums(&[11.0, 16.0, 16.0, 17.0], 6);
        assert!((w - 22.0 / 180.0).abs() < 1e-15);
        assert_eq!(format!("{w:.4}"), "0.1222");
        let chi2 = 6.0 * 3.0 * w;
        assert!((chi2 - 2.2).abs() < 1e-12);
        let p = 100.0 * ChiSquared::new(3.0).unwrap().sf(chi2);
        assert!((p - 53.2).abs() < 0.05, "{p}");
    }

    fn cmp(row: usize, j: &str, w: &str, l: &str) -> Comparison {
        Comparison { row, judge: j.into(), winner: w.into(), loser: l.into() }
    }

    /// Hand example, m = 3 judges, n = 3 objects:
    /// J1: A>B, A>C, B>C; J2: A>B, A>C, C>B; J3: B>A, A>C, B>C.
    /// γ(A>B) = 2, γ(B>A) = 1, γ(A>C) = 3, γ(C>A) = 0, γ(B>C) = 2, γ(C>B) = 1, so
    /// Σ = 1 + 0 + 3 + 0 + 1 + 0 = 5 and u = 2·5/(3·3) − 1 = 1/9.
    /// Wins and ranks: J1 A 2, B 1, C 0 → (1, 2, 3); J2 A 2, B 0, C 1 → (1, 3, 2);
    /// J3 A 1, B 2, C 0 → (2, 1, 3). Rank sums 4, 6, 8 → S = 8, W = 12·8/(9·24) = 4/9.
    #[test]
    fn agreement_and_w_by_hand() {
        let c = vec![
            cmp(1, "J1", "A", "B"),
            cmp(2, "J1", "A", "C"),
            cmp(3, "J1", "B", "C"),
            cmp(4, "J2", "A", "B"),
            cmp(5, "J2", "A", "C"),
            cmp(6, "J2", "C", "B"),
            cmp(7, "J3", "B", "A"),
            cmp(8, "J3", "A", "C"),
            cmp(9, "J3", "B", "C"),
        ];
        let p = PairedComparisons::analyse(&c).unwrap();
        assert!((p.agreement - 1.0 / 9.0).abs() < 1e-15);
        assert_eq!(p.rank_sums, vec![4.0, 6.0, 8.0]);
        assert!((p.kendall_w - 4.0 / 9.0).abs() < 1e-15);
        assert_eq!(p.ranking, vec![0, 1, 2]);
        assert!(p.judges.iter().all(|j| j.circular_triads == 0 && j.consistence == 1.0));
    }

    #[test]
    fn unanimous_and_split_agreement() {
        let pairs = [("A", "B"), ("A", "C"), ("B", "C")];
        let all: Vec<Comparison> =
            ["J1", "J2"].iter().flat_map(|j| pairs.iter().map(move |(w, l)| cmp(0, j, w, l))).collect();
        assert!((PairedComparisons::analyse(&all).unwrap().agreement - 1.0).abs() < 1e-15);
        // Two judges who disagree on every pair: u = −1 = −1/(m − 1).
        let mut split: Vec<Comparison> = pairs.iter().map(|(w, l)| cmp(0, "J1", w, l)).collect();
        split.extend(pairs.iter().map(|(w, l)| cmp(0, "J2", l, w)));
        assert!((PairedComparisons::analyse(&split).unwrap().agreement + 1.0).abs() < 1e-15);
    }

    #[test]
    fn a_circular_judge_has_consistence_zero_for_three_objects() {
        let c = vec![
            cmp(1, "J1", "A", "B"),
            cmp(2, "J1", "B", "C"),
            cmp(3, "J1", "C", "A"),
            cmp(4, "J2", "A", "B"),
            cmp(5, "J2", "B", "C"),
            cmp(6, "J2", "A", "C"),
        ];
        let p = PairedComparisons::analyse(&c).unwrap();
        assert_eq!(p.judges[0].circular_triads, 1);
        assert_eq!(p.judges[0].consistence, 0.0);
        assert_eq!(p.judges[1].consistence, 1.0);
    }

    /// Rank-sum ties are broken head to head, not by order of appearance:
    /// J1: A>B, A>C, B>C (ranks A 1, B 2, C 3); J2: B>A, A>C, B>C (A 2, B 1, C 3);
    /// J3: B>A, A>C, C>B (circular: 2, 2, 2). Rank sums A 5, B 5, C 8; total wins A 4,
    /// B 4 (level too), but B beat A twice out of three: B first although A appears first.
    #[test]
    fn rank_sum_ties_are_broken_head_to_head() {
        let c = vec![
            cmp(1, "J1", "A", "B"),
            cmp(2, "J1", "A", "C"),
            cmp(3, "J1", "B", "C"),
            cmp(4, "J2", "B", "A"),
            cmp(5, "J2", "A", "C"),
            cmp(6, "J2", "B", "C"),
            cmp(7, "J3", "B", "A"),
            cmp(8, "J3", "A", "C"),
            cmp(9, "J3", "C", "B"),
        ];
        let p = PairedComparisons::analyse(&c).unwrap();
        assert_eq!(p.rank_sums, vec![5.0, 5.0, 8.0]);
        assert_eq!(p.ranking, vec![1, 0, 2]);
        assert_eq!(p.places, vec![2, 1, 3]);
    }

    /// A pair level on rank sum and head to head is tied and shares the place:
    /// J1: A>B>C, J2: B>A>C → rank sums A 3, B 3, C 6, γ_AB = γ_BA = 1.
    /// Reversing the order of appearance changes nothing.
    #[test]
    fn a_tie_nothing_separates_shares_the_place() {
        let rows = [
            ("J1", "A", "B"),
            ("J1", "A", "C"),
            ("J1", "B", "C"),
            ("J2", "B", "A"),
            ("J2", "A", "C"),
            ("J2", "B", "C"),
        ];
        let c: Vec<Comparison> = rows.iter().enumerate().map(|(i, (j, w, l))| cmp(i + 1, j, w, l)).collect();
        let p = PairedComparisons::analyse(&c).unwrap();
        assert_eq!(p.objects, vec!["A", "B", "C"]);
        assert_eq!(p.places, vec![1, 1, 3]);
        let rev: Vec<Comparison> = c.iter().rev().cloned().collect();
        let q = PairedComparisons::analyse(&rev).unwrap();
        let place = |r: &PairedComparisons, o: &str| r.places[r.objects.iter().position(|x| x == o).unwrap()];
        for o in ["A", "B", "C"] {
            assert_eq!(place(&p, o), place(&q, o), "{o}");
        }
    }

    /// Three objects level on rank sum: the mini-league among them decides where it can.
    /// γ within the group: A beats B 2–0, A–C 1–1, B–C 1–1 → A 3, C 2, B 1 wins: a strict
    /// order with no second round needed.
    #[test]
    fn a_three_way_tie_uses_the_group_head_to_head() {
        let gamma = vec![vec![0, 2, 1], vec![0, 0, 1], vec![1, 1, 0]];
        let (ranking, places) = overall_ranking(&[4.0, 4.0, 4.0], &gamma);
        assert_eq!(ranking, vec![0, 2, 1]);
        assert_eq!(places, vec![1, 3, 2]);
        // all level: one class sharing place 1
        let gamma = vec![vec![0, 1, 1], vec![1, 0, 1], vec![1, 1, 0]];
        assert_eq!(overall_ranking(&[4.0, 4.0, 4.0], &gamma).1, vec![1, 1, 1]);
    }

    #[test]
    fn bad_designs_are_errors_naming_the_row() {
        let e = PairedComparisons::analyse(&[cmp(7, "J1", "A", "A")]).unwrap_err().to_string();
        assert!(e.contains("row 7") && e.contains("itself"), "{e}");
        let c = vec![cmp(1, "J1", "A", "B"), cmp(2, "J1", "B", "A"), cmp(3, "J2", "A", "C")];
        let e = PairedComparisons::analyse(&c).unwrap_err().to_string();
        assert!(e.contains("row 2") && e.contains("row 1"), "{e}");
        let c = vec![cmp(1, "J1", "A", "B"), cmp(2, "J1", "B", "C"), cmp(3, "J2", "A", "C")];
        let e = PairedComparisons::analyse(&c).unwrap_err().to_string();
        assert!(e.contains("never compared"), "{e}");
    }

    /// 3000 distinct objects with a few comparisons: a missing-pair error without the
    /// judges × objects² table (860 GB for 3000 judges).
    #[test]
    fn paired_with_many_distinct_labels() {
        let c: Vec<Comparison> = (0..3000)
            .map(|i| Comparison { row: i + 2, judge: format!("j{i}"), winner: format!("a{i}"), loser: format!("b{i}") })
            .collect();
        let e = PairedComparisons::analyse(&c).unwrap_err().to_string();
        assert!(e.contains("judge \"j0\" never compared \"a0\" and \"a1\""), "{e}");
        // a repeat is still named with both rows
        let mut c = c[..2].to_vec();
        c.push(Comparison { row: 9, judge: "j0".into(), winner: "b0".into(), loser: "a0".into() });
        let e = PairedComparisons::analyse(&c).unwrap_err().to_string();
        assert!(e.contains("row 9") && e.contains("in row 2"), "{e}");
    }
}
