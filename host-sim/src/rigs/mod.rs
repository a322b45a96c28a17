//! The test rigs: `ringtire modal | static | envelop | cleat`.
//!
//! Every rig takes `--tire` (default: the bundled tire), `--model full`, `--json`, `--csv` and
//! `--plot`. The CSV columns start with `time_s`, `fx_n`, `fz_n`, `my_nm`: the forces and the
//! moment that the tire applies to the spindle, in ISO 8855 axes (x forward, z up), SI units.

pub mod cleat;
pub mod compare;
pub mod envelop;
pub mod modal;
pub mod reduced;
pub mod settle;
pub mod static_rig;

use crate::cli::RigCommon;
use crate::error::{Error, Result};
use crate::full::{FullModel, FullParams, ModelOptions};
use crate::tire_file::TireFile;
use crate::units::{self, Dimension};
use ringtire::reduced::{Flags, Output};
use std::path::Path;

/// The tire and the full model a rig runs on.
pub struct RigSetup {
    /// The tire file.
    pub tire: TireFile,
    /// The model.
    pub model: FullModel,
}

/// Builds the model for a rig.
///
/// # Errors
/// File errors, paper-form coefficients, missing full-model data, or a step size beyond the
/// stability limit.
pub fn setup(rig: &RigCommon, options: ModelOptions) -> Result<RigSetup> {
    let tire = TireFile::load_or_default(rig.tire.as_deref())?;
    let params = FullParams::from_tire(&tire, rig.segments)?;
    let dt = rig
        .dt
        .as_deref()
        .map(|t| units::parse_or_si(t, Dimension::Time).map_err(|e| Error::option("--dt", e)))
        .transpose()?;
    let model = FullModel::new(params, ModelOptions { dt, ..options })?;
    Ok(RigSetup { tire, model })
}

/// The steps of a reduced-model run whose contact reached an end of the footprint window
/// ([`Flags::WINDOW_EDGE`]). The contact may then reach past the model's elements, where it
/// sees no road, so the forces leave out what lies there. Always empty for the full model.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WindowEdge {
    /// Steps flagged.
    pub steps: usize,
    /// Where the rig was at the first of them: a cleat run's time (s, 0 with the cleat under
    /// the wheel centre), an envelopment's wheel centre relative to the cleat (m), a static
    /// point's deflection (m).
    pub first: Option<f64>,
}

impl WindowEdge {
    /// Counts `out` if it carries the flag, `at` being where the rig is.
    pub fn record(&mut self, out: &Output<f64>, at: f64) {
        self.count(out.flags.has(Flags::WINDOW_EDGE), at);
    }

    /// Counts one step or settled point at `at` if `reached`.
    pub fn count(&mut self, reached: bool, at: f64) {
        if reached {
            self.steps += 1;
            self.first.get_or_insert(at);
        }
    }

    /// The warning for a user, if any step was flagged: `what` names the run, `unit` what was
    /// counted (`"step"`, or `"settled point"` for a static sweep), and `first` puts the first
    /// flagged position in words.
    #[must_use]
    pub fn warning(&self, what: &str, unit: &str, first: impl Fn(f64) -> String) -> Option<String> {
        let at = self.first?;
        Some(format!(
            "reduced model, {what}: the contact reached an end of the footprint window in {} {unit}{} (the first {}); the model has no contact elements beyond it, so the forces leave out any contact there. Widen the window (--window-half-angle; the rigs' default is 0.5 rad) or lower the deflection or the road feature",
            self.steps,
            if self.steps == 1 { "" } else { "s" },
            first(at)
        ))
    }
}

/// A time-history table for CSV output.
#[derive(Clone, Debug, Default)]
pub struct History {
    /// Column names after `time_s, fx_n, fz_n, my_nm`.
    pub extra: Vec<String>,
    /// Rows: time, fx, fz, my, extra...
    pub rows: Vec<Vec<f64>>,
}

impl History {
    /// A history with these extra columns.
    #[must_use]
    pub fn new(extra: &[&str]) -> Self {
        Self {
            extra: extra.iter().map(|s| (*s).to_owned()).collect(),
            rows: Vec::new(),
        }
    }
}

/// Writes histories as one CSV file (whole or not at all). With several histories, a first
/// column `run` numbers them.
///
/// # Errors
/// A write error.
pub fn write_csv(path: &Path, rig: &str, runs: &[(String, &History)]) -> Result<()> {
    let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
    let csv_err = |e: csv::Error| Error::Write {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    };
    let extra = runs.first().map(|r| r.1.extra.clone()).unwrap_or_default();
    let mut header = vec![
        "time_s".to_owned(),
        "fx_n".into(),
        "fz_n".into(),
        "my_nm".into(),
    ];
    header.extend(extra);
    if runs.len() > 1 {
        header.push("run".into());
    }
    w.write_record(&header).map_err(csv_err)?;
    for (name, h) in runs {
        for row in &h.rows {
            let mut rec: Vec<String> = row.iter().map(|v| format!("{v:.9e}")).collect();
            if runs.len() > 1 {
                rec.push(name.clone());
            }
            w.write_record(&rec).map_err(csv_err)?;
        }
    }
    let bytes = w.into_inner().map_err(|e| Error::Write {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    })?;
    let mut text = format!(
        "# ringtire {rig}: forces and moment the tire applies to the spindle, ISO 8855 axes (x forward, z up, y left), SI units\n"
    );
    text.push_str(&String::from_utf8_lossy(&bytes));
    crate::output_file::write_text(path, &text)
}

/// When set, [`progress`] hands out hidden bars: a caller that draws its own progress (the
/// demo's bar per stage) sets it so that the rigs' bars do not draw over it.
pub static QUIET_PROGRESS: std::sync::atomic::AtomicBool =
    std::sync::atomic::AtomicBool::new(false);

/// A progress bar on stderr (hidden when stderr is not a terminal, or with
/// [`QUIET_PROGRESS`] set).
#[must_use]
pub fn progress(len: u64, what: &str) -> indicatif::ProgressBar {
    if QUIET_PROGRESS.load(std::sync::atomic::Ordering::Relaxed) {
        return indicatif::ProgressBar::hidden();
    }
    let pb = indicatif::ProgressBar::new(len);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{msg:>12} [{bar:40}] {pos}/{len} {elapsed_precise} eta {eta}",
    ) {
        pb.set_style(style.progress_chars("=> "));
    }
    pb.set_message(what.to_owned());
    pb
}
