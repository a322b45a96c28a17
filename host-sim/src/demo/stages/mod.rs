//! The demo's stages, one module each. Each runs the rigs' own functions, writes its figures
//! and CSV files, and adds its checks. The constants here are the paper's numbers (cited where they are used) and
//! the thresholds; every value checked against them is computed in the run.

mod cleat_stage;
mod compare_stage;
mod envelopment_stage;
mod identification_stage;
mod modal_stage;
mod static_stage;
mod wcet_stage;

pub use cleat_stage::cleat;
pub use compare_stage::compare;
pub use envelopment_stage::envelopment;
pub use identification_stage::identification;
pub use modal_stage::modal;
pub use static_stage::static_load;
pub use wcet_stage::wcet;

use crate::commands::tables::{self, TABLE2};
use crate::demo::Context;
use crate::demo::checks::{Checks, Row, Threshold};
use crate::demo::config::DEFAULT_SIZE;
use crate::demo::figures;
use crate::error::{Error, Result};
use crate::full::{CleatShape, FullModel, FullParams, ModelOptions, Surface};
use crate::modal_file::ModalData;
use crate::plot::{self, BarChart, Chart, Series, Style};
use crate::rigs::cleat::{self, CleatRun};
use crate::rigs::compare::{self, THRESHOLDS};
use crate::rigs::envelop::{self, Envelopment};
use crate::rigs::modal::{self, ModalResult};
use crate::rigs::reduced::{self as red, ReducedSetup};
use crate::rigs::{History, static_rig};
use crate::signal;
use crate::tire_file::TireFile;
use crate::{reduced_host, wcet};
use indicatif::ProgressBar;
use ringtire::identify::Bending;
use ringtire::{Formulation, Ring, dispersion, hz_to_rad_s, rad_s_to_hz};
use serde_json::json;

/// The paper's Table 5: fixed-spindle torsion, translation and n = 2 of the P235/75R17, Hz.
const TABLE5_HZ: [f64; 3] = [41.0, 64.0, 86.0];
/// The paper's dynamic cleat test (ring-model.md, "Dynamic cleat test"): vertical peak and
/// fore/aft peak at 30 km/h, and the component at 40-45 km/h, Hz.
const PAPER_FZ_PEAK_HZ: f64 = 68.0;
const PAPER_FX_PEAK_HZ: f64 = 28.0;
const PAPER_TRAVELLING_HZ: f64 = 76.0;
/// The paper's quasistatic envelopment: more than 180 % of the preload at 2670 N.
const PAPER_PEAK_RATIO_2670: f64 = 1.8;
/// The preload of the static rig, the cleat tests and the compare metrics, N.
const PRELOAD: f64 = 4450.0;
/// The orbit band (Fig. 18), Hz.
const ORBIT_BAND: (f64, f64) = (60.0, 80.0);

/// The RMS error of the five-mode fit without cB (paper formulation) over the five measured
/// modes, Hz, as ring-model.md's reading gives it ("The finding"); the paper prints no number.
const READING_RMS_5_NO_CB: f64 = 1.18;

fn model_error(e: impl std::fmt::Display) -> Error {
    Error::Model(e.to_string())
}

fn full_model(tire: &TireFile, damping: bool) -> Result<FullModel> {
    let p = FullParams::from_tire(tire, crate::full::params::DEFAULT_SEGMENTS)?;
    FullModel::new(
        p,
        ModelOptions {
            damping,
            ..ModelOptions::default()
        },
    )
}

fn reduced_setup(tire: &TireFile) -> Result<ReducedSetup> {
    let p = reduced_host::params_from_tire(tire)?;
    let model = reduced_host::build(&p, 10_000.0, DEFAULT_SIZE.0, DEFAULT_SIZE.1)?;
    ReducedSetup::new(tire.clone(), model)
}

fn reduced_label() -> String {
    format!("reduced model ({}:{})", DEFAULT_SIZE.0, DEFAULT_SIZE.1)
}
