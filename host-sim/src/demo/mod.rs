//! `ringtire demo`: the validation report of the bundled tire.
//!
//! Seven stages run in order, each with its own progress bar: the Table 2 identification, the
//! modal rig, static load, quasistatic envelopment, the cleat runs, `compare` and a short
//! `wcet`. Each stage writes its figures (SVG) and time histories (CSV) to the output folder
//! and adds its rows to the checks table. A stage that fails is recorded with its error and the
//! others go on; `report.html`, `summary.json` and `checks.md` are written at the end in any
//! case. Every file is written whole (temporary name, then rename).

pub mod checks;
pub mod config;
pub mod figures;
pub mod report;
pub mod stages;
pub mod summary;

use crate::cli::DemoArgs;
use crate::error::{Error, Result};
use crate::rigs::cleat::CleatRun;
use crate::tire_file::TireFile;
use checks::Check;
use config::Config;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A figure the run wrote.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Figure {
    /// File name in the output folder.
    pub file: String,
    /// Title.
    pub title: String,
    /// The stage that drew it.
    pub stage: String,
    /// What it shows, in a sentence.
    pub caption: String,
}

/// How a stage ended.
#[derive(Clone, Debug, serde::Serialize)]
pub struct StageRecord {
    /// Short name (`identification`, `modal`, ...).
    pub name: String,
    /// What it does.
    pub title: String,
    /// `"ok"` or `"failed"`.
    pub status: String,
    /// The error of a failed stage.
    pub error: Option<String>,
    /// Wall time, s.
    pub seconds: f64,
}

/// The full model's results that later stages reuse.
#[derive(Default)]
pub struct Shared {
    /// Cleat runs, one per speed (the compare stage judges the speeds it has).
    pub full_cleat: Option<Vec<CleatRun>>,
}

/// Everything the stages write into.
pub struct Context {
    /// Output folder.
    pub out: PathBuf,
    /// Run lengths.
    pub config: Config,
    /// The tire, or why it failed to load.
    pub tire: std::result::Result<TireFile, String>,
    /// `--modes` and `--fe-modes`.
    pub modes: (Option<String>, Option<String>),
    /// Reused results.
    pub shared: Shared,
    /// Figures written.
    pub figures: Vec<Figure>,
    /// CSV files written.
    pub csv: Vec<String>,
    /// Checks table.
    pub checks: Vec<Check>,
    /// Per-stage metrics for summary.json.
    pub metrics: serde_json::Map<String, serde_json::Value>,
    /// Per-size agreement table of the compare stage.
    pub compare_sizes: Vec<crate::rigs::compare::SizeAgreement>,
}

impl Context {
    /// The tire, or the error it failed to load with.
    ///
    /// # Errors
    /// The tire file's load error.
    pub fn tire(&self) -> Result<&TireFile> {
        self.tire.as_ref().map_err(|e| Error::Model(e.clone()))
    }

    /// The path of an output file.
    #[must_use]
    pub fn path(&self, file: &str) -> PathBuf {
        self.out.join(file)
    }

    /// Records a written figure.
    pub fn figure(&mut self, stage: &str, file: &str, title: &str, caption: &str) {
        self.figures.push(Figure {
            file: file.to_owned(),
            title: title.to_owned(),
            stage: stage.to_owned(),
            caption: caption.to_owned(),
        });
    }
}

/// One stage: name, description, number of progress units, and its function.
type StageFn = fn(&mut Context, &indicatif::ProgressBar) -> Result<()>;

/// Runs `ringtire demo`.
///
/// # Errors
/// The output folder cannot be made or the report cannot be written; a stage failed (after
/// the report is written); with `--strict`, a check failed.
pub fn run(args: &DemoArgs) -> Result<()> {
    let started = Instant::now();
    let config = if args.quick {
        Config::quick()
    } else {
        Config::full()
    };
    std::fs::create_dir_all(&args.out).map_err(|source| Error::Write {
        path: args.out.clone(),
        source,
    })?;
    let mut ctx = Context {
        out: args.out.clone(),
        config,
        tire: TireFile::load_or_default(args.tire.as_deref()).map_err(|e| e.to_string()),
        modes: (args.modes.clone(), args.fe_modes.clone()),
        shared: Shared::default(),
        figures: Vec::new(),
        csv: Vec::new(),
        checks: Vec::new(),
        metrics: serde_json::Map::new(),
        compare_sizes: Vec::new(),
    };
    let list: [(&str, &str, StageFn); 7] = [
        (
            "identification",
            "Table 2: ring coefficients identified from the measured modes",
            stages::identification,
        ),
        (
            "modal",
            "Modal rig: fixed spindle, unloaded, both models against Eq. 3 / Eq. 8",
            stages::modal,
        ),
        (
            "static",
            "Static load against deflection, both models",
            stages::static_load,
        ),
        (
            "envelopment",
            "Quasistatic envelopment of a 14 mm cleat at the preloads (Figs. 10, 11)",
            stages::envelopment,
        ),
        (
            "cleat",
            "Dynamic cleat runs, 10 mm semicircle: time histories, waterfall, orbit (Figs. 13-18)",
            stages::cleat,
        ),
        (
            "compare",
            "Reduced model at each size against the full model's finer reference (ringtire compare)",
            stages::compare,
        ),
        (
            "wcet",
            "Step time of the reduced model on 2 cores (short ringtire wcet)",
            stages::wcet,
        ),
    ];
    crate::rigs::QUIET_PROGRESS.store(true, std::sync::atomic::Ordering::Relaxed);
    let mut records = Vec::new();
    for (i, (name, title, f)) in list.iter().enumerate() {
        let pb = stage_bar(i + 1, list.len(), name);
        let t0 = Instant::now();
        let res = f(&mut ctx, &pb);
        pb.finish_and_clear();
        let seconds = t0.elapsed().as_secs_f64();
        let (status, error) = match &res {
            Ok(()) => ("ok".to_owned(), None),
            Err(e) => ("failed".to_owned(), Some(e.to_string())),
        };
        eprintln!(
            "[{}/{}] {name}: {status} in {seconds:.1} s{}",
            i + 1,
            list.len(),
            error.as_deref().map_or(String::new(), |e| format!(": {e}"))
        );
        records.push(StageRecord {
            name: (*name).to_owned(),
            title: (*title).to_owned(),
            status,
            error,
            seconds,
        });
    }
    crate::rigs::QUIET_PROGRESS.store(false, std::sync::atomic::Ordering::Relaxed);
    let total = started.elapsed().as_secs_f64();
    let doc = summary::document(&ctx, &records, args, total);
    let json = serde_json::to_string_pretty(&doc)
        .map_err(|e| Error::Model(format!("summary.json: {e}")))?;
    crate::output_file::write_text(&ctx.path("summary.json"), &json)?;
    crate::output_file::write_text(
        &ctx.path("checks.md"),
        &summary::markdown(&ctx, &records, total),
    )?;
    let html = report::html(&ctx, &records, args, total)?;
    crate::output_file::write_text(&ctx.path("report.html"), &html)?;
    let failed: Vec<&str> = records
        .iter()
        .filter(|r| r.error.is_some())
        .map(|r| r.name.as_str())
        .collect();
    let failed_checks = ctx.checks.iter().filter(|c| !c.pass).count();
    eprintln!(
        "demo: {} of {} checks pass, {failed_checks} fail; {} of {} stages ran; {total:.1} s; report: {}",
        ctx.checks.len() - failed_checks,
        ctx.checks.len(),
        records.len() - failed.len(),
        records.len(),
        display(&ctx.path("report.html"))
    );
    if !failed.is_empty() {
        return Err(Error::Model(format!(
            "demo: stage(s) failed: {} (the report marks each with its error)",
            failed.join(", ")
        )));
    }
    if args.strict && failed_checks > 0 {
        return Err(Error::ChecksFailed(format!(
            "demo --strict: {failed_checks} check(s) fail (see the checks table of the report)"
        )));
    }
    Ok(())
}

fn display(p: &Path) -> String {
    p.display().to_string()
}

/// The progress bar of one stage (hidden when stderr is not a terminal).
fn stage_bar(i: usize, n: usize, name: &str) -> indicatif::ProgressBar {
    let pb = indicatif::ProgressBar::new(1);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "[{prefix}] {msg:<15} [{bar:40}] {pos}/{len} {elapsed_precise}",
    ) {
        pb.set_style(style.progress_chars("=> "));
    }
    pb.set_prefix(format!("{i}/{n}"));
    pb.set_message(name.to_owned());
    pb
}
