//! `ringtire compare`: the reduced model against the full model on the same rigs.
//!
//! Metrics (issue: reduced model): static vertical stiffness and contact length at 4450 N;
//! the largest difference of the normalised envelopment curves at the five preloads; and for
//! each cleat speed the NRMSE of Fz and Fx over the passage (RMS difference over the full
//! model's peak-to-peak), the largest distance from each dominant full-model peak (15-150 Hz) to
//! the nearest reduced-model peak, and the relative difference of the largest force excursions.

use super::cleat::{self, CleatRun};
use super::envelop;
use super::reduced::{self as red, ReducedSetup};
use super::static_rig;
use crate::cli::CompareArgs;
use crate::error::{Error, Result};
use crate::full::{CleatShape, FullModel, FullParams, ModelOptions, Surface};
use crate::output::{Out, Table};
use crate::reduced_host;
use crate::signal;
use crate::tire_file::TireFile;
use serde_json::{Value, json};

/// The five preloads of the paper's envelopment tests (Figs. 10, 11), N.
pub const PRELOADS: [f64; 5] = [2670.0, 4450.0, 6230.0, 8010.0, 9790.0];
/// The cleat speeds of the agreement metrics, km/h (`ringtire compare`'s default).
pub const SPEEDS_KMH: [f64; 5] = [20.0, 30.0, 40.0, 45.0, 60.0];
const WINDOW: (f64, f64) = (-0.1, 0.5);

/// Cleat agreement at one speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CleatAgreement {
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// NRMSE of Fz.
    pub nrmse_fz: f64,
    /// NRMSE of Fx.
    pub nrmse_fx: f64,
    /// Largest peak-frequency distance, Hz.
    pub peak_hz: f64,
    /// Largest relative difference of the force excursions.
    pub peak_force: f64,
}

fn window(r: &CleatRun) -> Vec<[f64; 6]> {
    r.samples
        .iter()
        .filter(|s| s[0] >= WINDOW.0 && s[0] <= WINDOW.1)
        .copied()
        .collect()
}

/// Compares two cleat runs on the same time grid.
#[must_use]
pub fn cleat_agreement(full: &CleatRun, reduced: &CleatRun) -> CleatAgreement {
    let (a, b) = (window(full), window(reduced));
    let n = a.len().min(b.len());
    let col = |w: &[[f64; 6]], k: usize| w.iter().take(n).map(|s| s[k]).collect::<Vec<_>>();
    let nr = |k: usize| signal::nrmse(&col(&a, k), &col(&b, k)).unwrap_or(f64::INFINITY);
    let (fa, fb) = (full.analyse(), reduced.analyse());
    let mut peak_hz: f64 = 0.0;
    for (pa, pb) in [(&fa.fz_peaks, &fb.fz_peaks), (&fa.fx_peaks, &fb.fx_peaks)] {
        for p in pa.iter().take(2) {
            let d = pb
                .iter()
                .map(|q| (q.frequency_hz - p.frequency_hz).abs())
                .fold(f64::INFINITY, f64::min);
            peak_hz = peak_hz.max(d);
        }
    }
    let exc = |x: &[f64; 4], steady: [f64; 2]| {
        [
            x[0] - steady[1],
            steady[1] - x[1],
            x[2] - steady[0],
            steady[0] - x[3],
        ]
    };
    let (ea, eb) = (
        exc(&fa.extremes, full.steady),
        exc(&fb.extremes, reduced.steady),
    );
    let peak_force = ea
        .iter()
        .zip(&eb)
        .map(|(x, y)| ((y - x) / x).abs())
        .fold(0.0, f64::max);
    CleatAgreement {
        speed_kmh: full.speed * 3.6,
        nrmse_fz: nr(2),
        nrmse_fx: nr(1),
        peak_hz,
        peak_force,
    }
}

/// Largest difference of the normalised curves, both smoothed over ±5 mm (both models' tread
/// discretisation ripples at a few mm).
pub fn max_curve_diff(a: &envelop::Envelopment, b: &envelop::Envelopment) -> f64 {
    let (ra, rb) = (a.smoothed_ratio(5e-3), b.smoothed_ratio(5e-3));
    a.x.iter()
        .zip(&ra)
        .map(|(x, r)| {
            let j =
                b.x.iter()
                    .enumerate()
                    .min_by(|p, q| (p.1 - x).abs().total_cmp(&(q.1 - x).abs()))
                    .map_or(0, |(j, _)| j);
            (r - rb.get(j).copied().unwrap_or(f64::NAN)).abs()
        })
        .fold(0.0, f64::max)
}

fn parse_sizes(v: &[String]) -> Result<Vec<(usize, usize)>> {
    if v.is_empty() {
        return Ok(reduced_host::SIZES.to_vec());
    }
    v.iter()
        .map(|s| {
            let mut it = s.split(':').map(|x| x.trim().parse::<usize>());
            match (it.next(), it.next(), it.next()) {
                (Some(Ok(n)), Some(Ok(m)), None) => Ok((n, m)),
                _ => Err(Error::option("--sizes", format!("{s:?}: expected N:M"))),
            }
        })
        .collect()
}

/// Thresholds of the agreement (issue: reduced model): static stiffness, contact length
/// (relative), envelopment curves (absolute, normalised), cleat NRMSE of Fz and Fx, peak
/// frequencies (Hz) and force excursions (relative).
pub const THRESHOLDS: Thresholds = Thresholds {
    stiffness: 0.03,
    contact_length: 0.05,
    envelop: 0.05,
    nrmse: 0.10,
    peak_hz: 3.0,
    peak_force: 0.10,
};

/// The agreement thresholds; see [`THRESHOLDS`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds {
    /// Static vertical stiffness, relative.
    pub stiffness: f64,
    /// Contact length, relative.
    pub contact_length: f64,
    /// Largest difference of the normalised envelopment curves.
    pub envelop: f64,
    /// Cleat NRMSE of Fz and of Fx.
    pub nrmse: f64,
    /// Peak-frequency distance, Hz.
    pub peak_hz: f64,
    /// Force excursions, relative.
    pub peak_force: f64,
}

/// The full model's runs the reduced model is compared against.
pub struct FullReference<'a> {
    /// Static result at 4450 N.
    pub at_preload: &'a static_rig::AtPreload,
    /// Envelopment curves (14 mm square cleat, 0.5 m/s), one per preload.
    pub envelop: &'a [envelop::Envelopment],
    /// Cleat runs (10 mm semicircle, 4450 N), one per speed.
    pub cleat: &'a [CleatRun],
    /// Unloaded radius, m.
    pub unloaded_radius: f64,
    /// Tread plus sidewall, m.
    pub max_deflection: f64,
}

/// One reduced-model size against the full model.
#[derive(Clone, Debug, PartialEq)]
pub struct SizeAgreement {
    /// Modes N and contact elements M.
    pub size: (usize, usize),
    /// The reduced model's static result at 4450 N.
    pub at_preload: static_rig::AtPreload,
    /// Relative stiffness difference, reduced over full minus one.
    pub stiffness_rel: f64,
    /// Relative contact-length difference.
    pub contact_length_rel: f64,
    /// Per preload: the preload (N) and the largest difference of the normalised curves.
    pub envelop: Vec<(f64, f64)>,
    /// Per cleat speed.
    pub cleat: Vec<CleatAgreement>,
}

impl SizeAgreement {
    /// Largest envelopment difference.
    #[must_use]
    pub fn envelop_max(&self) -> f64 {
        self.envelop.iter().map(|e| e.1).fold(0.0, f64::max)
    }

    /// Largest of one cleat metric over the speeds.
    #[must_use]
    pub fn cleat_max(&self, metric: fn(&CleatAgreement) -> f64) -> f64 {
        self.cleat.iter().map(metric).fold(0.0, f64::max)
    }

    /// Whether every metric is within [`THRESHOLDS`].
    #[must_use]
    pub fn within(&self) -> bool {
        let t = THRESHOLDS;
        self.stiffness_rel.abs() <= t.stiffness
            && self.contact_length_rel.abs() <= t.contact_length
            && self.envelop_max() <= t.envelop
            && self.cleat_max(|c| c.nrmse_fz) <= t.nrmse
            && self.cleat_max(|c| c.nrmse_fx) <= t.nrmse
            && self.cleat_max(|c| c.peak_hz) <= t.peak_hz
            && self.cleat_max(|c| c.peak_force) <= t.peak_force
    }
}

/// Runs the reduced model of size `(n, m)` at 10 kHz on the rigs of `full` and compares.
///
/// # Errors
/// Setup errors of the reduced model, an impossible preload.
pub fn size_agreement(
    tire: &TireFile,
    full: &FullReference<'_>,
    n: usize,
    m: usize,
) -> Result<SizeAgreement> {
    let tp = reduced_host::params_from_tire(tire)?;
    let model = reduced_host::build(&tp, 10_000.0, n, m)?;
    let mut su = ReducedSetup::new(tire.clone(), model)?;
    let shape = CleatShape::Semicircular { radius: 0.01 };
    let fs = full.at_preload;
    let rs = red::at_preload(&mut su, 4450.0)?;
    let envelop = full
        .envelop
        .iter()
        .map(|f| {
            red::envelop_one(&mut su, f.preload, 0.014, 0.5)
                .map(|r| (f.preload, max_curve_diff(f, &r)))
        })
        .collect::<Result<_>>()?;
    let cleat = full
        .cleat
        .iter()
        .map(|f| red::cleat_run(&mut su, 4450.0, &shape, f.speed).map(|r| cleat_agreement(f, &r)))
        .collect::<Result<_>>()?;
    Ok(SizeAgreement {
        size: (n, m),
        stiffness_rel: rs.stiffness / fs.stiffness - 1.0,
        contact_length_rel: rs.contact_length / fs.contact_length - 1.0,
        at_preload: rs,
        envelop,
        cleat,
    })
}

/// Runs `ringtire compare`.
///
/// # Errors
/// Setup errors of either model.
pub fn run(args: &CompareArgs) -> Result<()> {
    let out = Out { json: args.json };
    let sizes = parse_sizes(&args.sizes)?;
    let tire = TireFile::load_or_default(args.tire.as_deref())?;
    let fp = FullParams::from_tire(&tire, crate::full::params::DEFAULT_SEGMENTS)?;
    let mut full = FullModel::new(fp, ModelOptions::default())?;
    out.human(&format!(
        "compare: {} ({}); full model N_s = {}, dt = {:.0} us, against the reduced model at 10 kHz",
        tire.name,
        tire.file,
        full.params.segments,
        full.dt() * 1e6
    ));
    let pb = super::progress(3, "full model");
    let fs = static_rig::at_preload(&mut full, 4450.0)?;
    pb.inc(1);
    let fenv: Vec<_> = PRELOADS
        .iter()
        .map(|&p| envelop::run_one(&mut full, p, 0.014, 0.5))
        .collect::<Result<_>>()?;
    pb.inc(1);
    let shape = CleatShape::Semicircular { radius: 0.01 };
    let prep = cleat::prepare(&mut full, Surface::Flat, 4450.0)?;
    let fcl: Vec<_> = args
        .speeds
        .iter()
        .map(|&v| cleat::run_speed(&mut full, &prep, Surface::Flat, &shape, v / 3.6))
        .collect::<Result<_>>()?;
    pb.finish_and_clear();
    let reference = FullReference {
        at_preload: &fs,
        envelop: &fenv,
        cleat: &fcl,
        unloaded_radius: full.params.unloaded_radius,
        max_deflection: full.params.tread_thickness + full.params.sidewall_height(),
    };

    let mut t = Table::new(&[
        "N:M",
        "stiffness",
        "contact length",
        "envelop max |d ratio|",
        "cleat NRMSE Fz max",
        "NRMSE Fx max",
        "peak Hz max",
        "peak force max",
        "all within",
    ]);
    let mut js = Vec::new();
    for (n, m) in sizes {
        let a = size_agreement(&tire, &reference, n, m)?;
        let (stiff, len) = (a.stiffness_rel, a.contact_length_rel);
        let rs = a.at_preload;
        let env_max = a.envelop_max();
        let nz = a.cleat_max(|c| c.nrmse_fz);
        let nx = a.cleat_max(|c| c.nrmse_fx);
        let ph = a.cleat_max(|c| c.peak_hz);
        let pf = a.cleat_max(|c| c.peak_force);
        let ok = a.within();
        let cl = &a.cleat;
        t.row(vec![
            format!("{n}:{m}"),
            format!("{:+.1} %", 100.0 * stiff),
            format!("{:+.1} %", 100.0 * len),
            format!("{env_max:.3}"),
            format!("{:.1} %", 100.0 * nz),
            format!("{:.1} %", 100.0 * nx),
            format!("{ph:.1}"),
            format!("{:.1} %", 100.0 * pf),
            if ok { "yes" } else { "no" }.into(),
        ]);
        js.push(json!({
            "n": n, "m": m,
            "static": {"stiffness_rel": stiff, "contact_length_rel": len, "reduced_stiffness_n_m": rs.stiffness, "full_stiffness_n_m": fs.stiffness,
                "reduced_contact_length_m": rs.contact_length, "full_contact_length_m": fs.contact_length},
            "envelop_max_ratio_diff": a.envelop.iter().map(|(p, d)| json!({"preload_n": p, "max_abs_diff": d})).collect::<Vec<Value>>(),
            "cleat": cl.iter().map(|c| json!({"speed_kmh": c.speed_kmh, "nrmse_fz": c.nrmse_fz, "nrmse_fx": c.nrmse_fx, "peak_hz": c.peak_hz, "peak_force_rel": c.peak_force})).collect::<Vec<Value>>(),
            "within_thresholds": ok,
        }));
    }
    out.human(&t.render());
    out.human("thresholds: stiffness 3 %, contact length 5 %, envelopment 0.05, NRMSE 10 %, peaks 3 Hz, peak forces 10 %");
    out.json(&json!({"tire": tire.name, "speeds_kmh": args.speeds, "sizes": js}));
    Ok(())
}
