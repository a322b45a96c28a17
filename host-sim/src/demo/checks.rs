//! The demo's checks: one row per checked number, each with its figure, threshold, the
//! paper's number where there is one, and pass or fail. Every value is computed in the run;
//! the thresholds and the paper's numbers are the only constants.

use serde::Serialize;

/// How a value is judged.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Threshold {
    /// `value <= limit`.
    AtMost {
        /// The limit.
        limit: f64,
    },
    /// `value >= limit`.
    AtLeast {
        /// The limit.
        limit: f64,
    },
    /// `|value - target| <= tolerance`.
    Near {
        /// The target value.
        target: f64,
        /// What the target is (e.g. "Eq. 8", "the paper").
        target_name: String,
        /// Allowed absolute difference.
        tolerance: f64,
    },
    /// `|value / target - 1| <= tolerance`.
    NearRelative {
        /// The target value.
        target: f64,
        /// What the target is.
        target_name: String,
        /// Allowed relative difference.
        tolerance: f64,
    },
}

impl Threshold {
    /// Whether `value` passes; a non-finite value never does.
    #[must_use]
    pub fn passes(&self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Self::AtMost { limit } => value <= *limit,
                Self::AtLeast { limit } => value >= *limit,
                Self::Near {
                    target, tolerance, ..
                } => (value - target).abs() <= *tolerance,
                Self::NearRelative {
                    target, tolerance, ..
                } => (value / target - 1.0).abs() <= *tolerance,
            }
    }

    /// The threshold in words, with the unit.
    #[must_use]
    pub fn text(&self, unit: &str) -> String {
        let u = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        match self {
            Self::AtMost { limit } => format!("<= {}{u}", num(*limit)),
            Self::AtLeast { limit } => format!(">= {}{u}", num(*limit)),
            Self::Near {
                target,
                target_name,
                tolerance,
            } => format!(
                "within {}{u} of {} ({target_name})",
                num(*tolerance),
                num(*target)
            ),
            Self::NearRelative {
                target,
                target_name,
                tolerance,
            } => format!(
                "within {} % of {}{u} ({target_name})",
                num(100.0 * tolerance),
                num(*target)
            ),
        }
    }
}

/// A number for a table: four significant digits, no exponent for ordinary magnitudes.
#[must_use]
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e7).contains(&a) {
        format!("{v:.3e}")
    } else if a >= 1000.0 {
        format!("{v:.0}")
    } else if a >= 100.0 {
        format!("{v:.1}")
    } else if a >= 10.0 {
        format!("{v:.2}")
    } else {
        format!("{v:.3}")
    }
}

/// One row of the checks table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Check {
    /// A stable key, e.g. `cleat.full.fz_peak_30kmh_hz`.
    pub id: String,
    /// The stage that computed it.
    pub stage: String,
    /// The figure that shows it (its file name in the output folder).
    pub figure: String,
    /// What is checked.
    pub quantity: String,
    /// Which model: `full`, `reduced`, `reduced vs full`, `identification`, `timing`.
    pub model: String,
    /// The value computed in this run.
    pub value: f64,
    /// Its unit (empty for a ratio).
    pub unit: String,
    /// The paper's number, where it gives one.
    pub paper: Option<f64>,
    /// The threshold.
    pub threshold: Threshold,
    /// The threshold in words.
    pub threshold_text: String,
    /// Whether the value passes the threshold.
    pub pass: bool,
}

/// Collects the checks of one stage.
#[derive(Debug, Default)]
pub struct Checks {
    /// The rows, in order.
    pub rows: Vec<Check>,
    stage: String,
}

/// Everything a row needs except the stage.
pub struct Row<'a> {
    /// Key within the stage.
    pub key: &'a str,
    /// Figure file name.
    pub figure: &'a str,
    /// What is checked.
    pub quantity: String,
    /// Which model.
    pub model: &'a str,
    /// Unit.
    pub unit: &'a str,
    /// The paper's number.
    pub paper: Option<f64>,
}

impl Checks {
    /// An empty collection for `stage`.
    #[must_use]
    pub fn new(stage: &str) -> Self {
        Self {
            rows: Vec::new(),
            stage: stage.to_owned(),
        }
    }

    /// Adds a row judged by `threshold`.
    pub fn add(&mut self, row: Row<'_>, value: f64, threshold: Threshold) {
        self.rows.push(Check {
            id: format!("{}.{}", self.stage, row.key),
            stage: self.stage.clone(),
            figure: row.figure.to_owned(),
            quantity: row.quantity,
            model: row.model.to_owned(),
            value,
            unit: row.unit.to_owned(),
            paper: row.paper,
            threshold_text: threshold.text(row.unit),
            pass: threshold.passes(value),
            threshold,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thresholds_judge_and_reject_nan() {
        assert!(Threshold::AtMost { limit: 1.0 }.passes(1.0));
        assert!(!Threshold::AtMost { limit: 1.0 }.passes(1.5));
        assert!(!Threshold::AtMost { limit: 1.0 }.passes(f64::NAN));
        assert!(Threshold::AtLeast { limit: 1.8 }.passes(1.802));
        let near = Threshold::Near {
            target: 68.0,
            target_name: "the paper".into(),
            tolerance: 3.0,
        };
        assert!(near.passes(70.9) && !near.passes(71.1));
        let rel = Threshold::NearRelative {
            target: 100.0,
            target_name: "x".into(),
            tolerance: 0.01,
        };
        assert!(rel.passes(100.9) && !rel.passes(101.1));
        assert_eq!(near.text("Hz"), "within 3.000 Hz of 68.00 (the paper)");
    }
}
