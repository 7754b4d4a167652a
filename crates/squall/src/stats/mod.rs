//! Statistics: series moments and spectra (one implementation, used by every statistical
//! test of the other models and by the CLI), and the evaluation statistics of Robinson &
//! Reid (1990) Tables 1–3: two-way ANOVA without replication, paired comparisons
//! (circular triads, coefficient of consistence, coefficient of agreement, Kendall's W)
//! and Latin-square experiment designs.

#[cfg(feature = "statistics")]
pub mod anova;
pub mod design;
#[cfg(feature = "statistics")]
pub mod paired;
pub mod series;

#[cfg(feature = "statistics")]
pub use anova::{AnovaRow, Observation, Significance, TwoWayAnova};
#[cfg(feature = "statistics")]
pub use paired::{Comparison, JudgeSummary, PairedComparisons};
pub use series::{Moments, Psd, Window, autocorrelation, cross_correlation, welch_psd};
