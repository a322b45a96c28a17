//! `ringtire compare`: the reduced model against the full model on the same rigs.
//!
//! Metrics (issue: reduced model): static vertical stiffness and contact length at 4450 N;
//! the largest difference of the normalised envelopment curves at the five preloads; and for
//! each cleat speed the NRMSE of Fz and Fx over the passage (RMS difference over the full
//! model's peak-to-peak), the largest distance from each dominant full-model peak (15-150 Hz) to
//! the nearest reduced-model resonance ([`MATCH_RELATIVE`]), and the relative difference of the
//! largest force excursions.
//!
//! The full model runs these rigs at [`REFERENCE_SEGMENTS`] belt segments, not at its default
//! 128: at 128 its cleat-force excursions are not converged. Frictionless at 5 km/h its Fx
//! extremes are ±410 N at 128 segments against ±370 N at 256 and ±375 N at 512, and at 60 km/h
//! its largest Fx excursion moves by 13 % with where the cleat meets its 19 mm segments; at 256
//! segments that spread is about 1 %, and 512 segments move the excursions by under 1.5 %.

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

/// Belt segments of the full-model reference (`ringtire compare --segments`' default).
pub const REFERENCE_SEGMENTS: usize = 256;
/// The cleat of the dynamic runs: a 10 mm semicircle.
const CLEAT: CleatShape = CleatShape::Semicircular { radius: 0.01 };
/// The five preloads of the paper's envelopment tests (Figs. 10, 11), N.
pub const PRELOADS: [f64; 5] = [2670.0, 4450.0, 6230.0, 8010.0, 9790.0];
/// The cleat speeds of the agreement metrics, km/h (`ringtire compare`'s default).
pub const SPEEDS_KMH: [f64; 5] = [20.0, 30.0, 40.0, 45.0, 60.0];
const WINDOW: (f64, f64) = (-0.1, 0.5);

/// A dominant peak of the full model (one of the two largest of [`cleat::resonances`] at
/// [`cleat::DOMINANT_RELATIVE`]) is matched to the nearest resonance of the reduced model of
/// at least this fraction of the reduced model's largest peak: half the dominance cutoff, so
/// that a resonance both models have is not lost to the cutoff where its size relative to the
/// largest peak differs a little between them. (At 30 km/h the full model's 79 Hz Fx peak is
/// 33 % of its largest, the reduced model's 29 %.)
pub const MATCH_RELATIVE: f64 = 0.15;
/// At most this many reduced-model resonances per spectrum to match against.
const MATCH_MAX: usize = 8;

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
    /// The full model's four force excursions, N: Fz above and below steady, Fx above and
    /// below steady (each positive where the force goes that way).
    pub excursions_full: [f64; 4],
    /// The reduced model's, as `excursions_full`.
    pub excursions_reduced: [f64; 4],
}

/// The names of the four excursions of [`CleatAgreement::excursions_full`].
pub const EXCURSIONS: [&str; 4] = ["fz_above", "fz_below", "fx_above", "fx_below"];

impl CleatAgreement {
    /// The agreement as JSON (`ringtire compare --json`'s `cleat[]` and the demo's summary).
    #[must_use]
    pub fn json(&self) -> Value {
        json!({"speed_kmh": self.speed_kmh, "nrmse_fz": self.nrmse_fz, "nrmse_fx": self.nrmse_fx, "peak_hz": self.peak_hz, "peak_force_rel": self.peak_force, "excursions": self.excursions_json()})
    }

    /// The excursions as JSON: each model's four, N, and their relative differences.
    #[must_use]
    pub fn excursions_json(&self) -> Value {
        let named = |e: &[f64; 4]| {
            Value::Object(
                EXCURSIONS
                    .iter()
                    .zip(e)
                    .map(|(k, v)| ((*k).to_owned(), json!(v)))
                    .collect(),
            )
        };
        let rel: [f64; 4] =
            std::array::from_fn(|i| self.excursions_reduced[i] / self.excursions_full[i] - 1.0);
        json!({"full_n": named(&self.excursions_full), "reduced_n": named(&self.excursions_reduced), "rel": named(&rel)})
    }
}

fn window(r: &CleatRun) -> Vec<[f64; 6]> {
    r.samples
        .iter()
        .filter(|s| s[0] >= WINDOW.0 && s[0] <= WINDOW.1)
        .copied()
        .collect()
}

/// Column `k` of the record `w` (rows by increasing time) at time `t`, linearly interpolated;
/// `None` outside it.
fn at_time(w: &[[f64; 6]], t: f64, k: usize) -> Option<f64> {
    let i = w.partition_point(|s| s[0] < t);
    let hi = w.get(i)?;
    if i == 0 {
        return ((hi[0] - t).abs() < 1e-9).then_some(hi[k]);
    }
    let lo = w.get(i - 1)?;
    let span = hi[0] - lo[0];
    if span <= 0.0 {
        return Some(hi[k]);
    }
    let f = (t - lo[0]) / span;
    Some(lo[k] + f * (hi[k] - lo[k]))
}

/// Compares two cleat runs over the passage window, the full model's record interpolated to
/// the reduced model's sample times.
#[must_use]
pub fn cleat_agreement(full: &CleatRun, reduced: &CleatRun) -> CleatAgreement {
    let (a, b) = (window(full), window(reduced));
    let on_b = |k: usize| {
        b.iter()
            .filter_map(|s| at_time(&a, s[0], k).map(|v| (v, s[k])))
            .unzip::<f64, f64, Vec<f64>, Vec<f64>>()
    };
    let nr = |k: usize| {
        let (r, t) = on_b(k);
        signal::nrmse(&r, &t).unwrap_or(f64::INFINITY)
    };
    let (fa, fb) = (full.analyse(), reduced.analyse());
    let mut peak_hz: f64 = 0.0;
    let candidates = |sp| cleat::resonances(sp, MATCH_RELATIVE, MATCH_MAX);
    for (pa, pb) in [
        (&fa.fz_peaks, candidates(&fb.fz_spectrum)),
        (&fa.fx_peaks, candidates(&fb.fx_spectrum)),
    ] {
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
        excursions_full: ea,
        excursions_reduced: eb,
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
    /// The road of the cleat runs: flat or a drum.
    pub surface: Surface,
}

/// The full model's runs of the three rigs, owned: [`full_runs`].
pub struct FullRuns {
    /// Belt segments.
    pub segments: usize,
    /// Time step, s.
    pub dt: f64,
    /// Static result at 4450 N.
    pub at_preload: static_rig::AtPreload,
    /// Envelopment curves, one per preload of [`PRELOADS`].
    pub envelop: Vec<envelop::Envelopment>,
    /// Cleat runs, one per speed.
    pub cleat: Vec<CleatRun>,
    /// The road of the cleat runs: flat or a drum.
    pub surface: Surface,
}

impl FullRuns {
    /// The runs as a [`FullReference`].
    #[must_use]
    pub fn reference(&self) -> FullReference<'_> {
        FullReference {
            at_preload: &self.at_preload,
            envelop: &self.envelop,
            cleat: &self.cleat,
            surface: self.surface,
        }
    }
}

/// Runs the full model of `tire` at `segments` belt segments on the compare's rigs: static at
/// 4450 N, envelopment of the 14 mm square cleat at [`PRELOADS`] (both on a flat road), and the
/// 10 mm semicircular cleat at 4450 N at each speed (km/h) on `surface` (a flat road or a
/// drum). The cleat runs go on a second thread beside the other two. `step` is called after
/// each of the three parts.
///
/// # Errors
/// Setup errors of the full model, an impossible preload, divergence.
pub fn full_runs(
    tire: &TireFile,
    segments: usize,
    speeds_kmh: &[f64],
    surface: Surface,
    mut step: impl FnMut(),
) -> Result<FullRuns> {
    let fp = FullParams::from_tire(tire, segments)?;
    let mut full = FullModel::new(fp.clone(), ModelOptions::default())?;
    let mut for_cleat = FullModel::new(fp, ModelOptions::default())?;
    let dt = full.dt();
    let cleat_runs = |m: &mut FullModel| -> Result<Vec<CleatRun>> {
        let prep = cleat::prepare(m, surface, 4450.0)?;
        speeds_kmh
            .iter()
            .map(|&v| cleat::run_speed(m, &prep, surface, &CLEAT, v / 3.6))
            .collect()
    };
    let mut static_and_envelop = |step: &mut dyn FnMut()| -> Result<_> {
        let at_preload = static_rig::at_preload(&mut full, 4450.0)?;
        step();
        let envelop = PRELOADS
            .iter()
            .map(|&p| envelop::run_one(&mut full, p, 0.014, 0.5))
            .collect::<Result<Vec<_>>>()?;
        step();
        Ok((at_preload, envelop))
    };
    let (static_and_envelop, cleat) = std::thread::scope(|sc| {
        let cl = sc.spawn(|| cleat_runs(&mut for_cleat));
        let se = static_and_envelop(&mut step);
        let cleat = cl
            .join()
            .unwrap_or_else(|_| Err(Error::Model("the full model's cleat runs panicked".into())));
        step();
        (se, cleat)
    });
    let (at_preload, envelop) = static_and_envelop?;
    Ok(FullRuns {
        segments,
        dt,
        at_preload,
        envelop,
        cleat: cleat?,
        surface,
    })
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
    /// The reduced model's cleat runs, one per speed, as `cleat`.
    pub cleat_runs: Vec<CleatRun>,
    /// The reduced model's steps, over its envelopment and cleat runs, whose contact reached
    /// an end of its footprint window ([`ringtire::reduced::Flags::WINDOW_EDGE`]); where
    /// nonzero, its forces there leave part of the contact out.
    pub window_edge_steps: usize,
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

/// Runs the reduced model of size `(n, m)` at `rate_hz` on the rigs of `full` and compares.
///
/// # Errors
/// Setup errors of the reduced model, an impossible preload.
pub fn size_agreement(
    tire: &TireFile,
    full: &FullReference<'_>,
    n: usize,
    m: usize,
    rate_hz: f64,
) -> Result<SizeAgreement> {
    let tp = reduced_host::params_from_tire(tire)?;
    let model = reduced_host::build(&tp, rate_hz, n, m)?;
    let mut su = ReducedSetup::new(tire.clone(), model)?;
    let fs = full.at_preload;
    let rs = red::at_preload(&mut su, 4450.0)?;
    let mut window_edge_steps = 0;
    let envelop = full
        .envelop
        .iter()
        .map(|f| {
            red::envelop_one(&mut su, f.preload, 0.014, 0.5).map(|r| {
                window_edge_steps += r.window_edge.steps;
                (f.preload, max_curve_diff(f, &r))
            })
        })
        .collect::<Result<_>>()?;
    let cleat_runs = full
        .cleat
        .iter()
        .map(|f| red::cleat_run_on(&mut su, full.surface, 4450.0, &CLEAT, f.speed))
        .collect::<Result<Vec<_>>>()?;
    window_edge_steps += cleat_runs
        .iter()
        .map(|r| r.window_edge.steps)
        .sum::<usize>();
    let cleat = full
        .cleat
        .iter()
        .zip(&cleat_runs)
        .map(|(f, r)| cleat_agreement(f, r))
        .collect();
    Ok(SizeAgreement {
        size: (n, m),
        stiffness_rel: rs.stiffness / fs.stiffness - 1.0,
        contact_length_rel: rs.contact_length / fs.contact_length - 1.0,
        at_preload: rs,
        envelop,
        cleat,
        cleat_runs,
        window_edge_steps,
    })
}

/// The cleat metrics speed by speed, with the four excursions (reduced / full, N, and the
/// relative difference).
fn per_speed_table(cl: &[CleatAgreement]) -> String {
    let mut t = Table::new(&[
        "km/h",
        "NRMSE Fz",
        "NRMSE Fx",
        "peak Hz",
        "Fz above steady",
        "Fz below steady",
        "Fx above steady",
        "Fx below steady",
    ]);
    for c in cl {
        let mut row = vec![
            format!("{:.0}", c.speed_kmh),
            format!("{:.1} %", 100.0 * c.nrmse_fz),
            format!("{:.1} %", 100.0 * c.nrmse_fx),
            format!("{:.1}", c.peak_hz),
        ];
        for (r, f) in c.excursions_reduced.iter().zip(&c.excursions_full) {
            row.push(format!(
                "{r:.0} / {f:.0} N ({:+.1} %)",
                100.0 * (r / f - 1.0)
            ));
        }
        t.row(row);
    }
    format!("per speed (excursions: reduced / full):\n{}", t.render())
}

/// Runs `ringtire compare`.
///
/// # Errors
/// Setup errors of either model.
pub fn run(args: &CompareArgs) -> Result<()> {
    let out = Out { json: args.json };
    let sizes = parse_sizes(&args.sizes)?;
    let tire = TireFile::load_or_default(args.tire.as_deref())?;
    let pb = super::progress(3, "full model");
    let surface = cleat::surface(args.drum_radius.as_deref())?;
    let runs = full_runs(&tire, args.segments, &args.speeds, surface, || pb.inc(1))?;
    pb.finish_and_clear();
    out.human(&format!(
        "compare: {} ({}); full model N_s = {}, dt = {:.0} us, against the reduced model at {} Hz; cleat runs on a {}",
        tire.name,
        tire.file,
        runs.segments,
        runs.dt * 1e6,
        args.rate_hz,
        cleat::surface_text(surface)
    ));
    let reference = runs.reference();
    let fs = &runs.at_preload;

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
    let mut per_speed = Vec::new();
    let single = sizes.len() == 1;
    for (n, m) in sizes {
        let a = size_agreement(&tire, &reference, n, m, args.rate_hz)?;
        let (stiff, len) = (a.stiffness_rel, a.contact_length_rel);
        let rs = a.at_preload;
        let env_max = a.envelop_max();
        let nz = a.cleat_max(|c| c.nrmse_fz);
        let nx = a.cleat_max(|c| c.nrmse_fx);
        let ph = a.cleat_max(|c| c.peak_hz);
        let pf = a.cleat_max(|c| c.peak_force);
        let ok = a.within();
        let cl = &a.cleat;
        if single {
            per_speed = cl.clone();
        }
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
            "cleat": cl.iter().map(CleatAgreement::json).collect::<Vec<Value>>(),
            "within_thresholds": ok,
            "window_edge_steps": a.window_edge_steps,
        }));
        if a.window_edge_steps > 0 {
            out.warn(&format!(
                "reduced model {n}:{m}: the contact reached an end of the footprint window in {} steps of its envelopment and cleat runs; its forces there leave part of the contact out",
                a.window_edge_steps
            ));
        }
    }
    out.human(&t.render());
    out.human("thresholds: stiffness 3 %, contact length 5 %, envelopment 0.05, NRMSE 10 %, peaks 3 Hz, peak forces 10 %");
    if single {
        out.human(&per_speed_table(&per_speed));
    } else {
        out.human("per speed, with the four force excursions: --sizes N:M (one size), or --json");
    }
    out.json(&json!({"tire": tire.name, "rate_hz": args.rate_hz, "speeds_kmh": args.speeds, "full_segments": runs.segments, "drum_radius_m": surface.drum_radius(), "sizes": js}));
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// A run of `f(t)` in both force columns, sampled every `dt` s from −0.4 s to 0.5 s.
    fn run(dt: f64, f: impl Fn(f64) -> f64) -> CleatRun {
        let n = (0.9 / dt).round() as usize;
        let samples = (0..=n)
            .map(|i| {
                let t = -0.4 + i as f64 * dt;
                [t, f(t), 4450.0 + f(t), 0.0, 0.0, 20.0]
            })
            .collect();
        CleatRun {
            speed: 30.0 / 3.6,
            samples,
            steady: [0.0, 4450.0],
            rolling_radius: 0.371,
            window_edge: crate::rigs::WindowEdge::default(),
        }
    }

    #[test]
    fn nrmse_compares_records_at_the_same_times_whatever_their_step() {
        // A 69 Hz ringing after t = 0, sampled every 98 us (the full model's record at
        // 256 segments, dt = 7 us) and every 100 us (the reduced model's). Sample by sample,
        // the two drift apart by 2 us a sample: by 2 ms (a seventh of a period) when the
        // cleat passes the centre, 1000 samples into the window. By time they are the same
        // signal.
        let ring = |t: f64| {
            if t < 0.0 {
                0.0
            } else {
                500.0 * (-8.0 * t).exp() * (std::f64::consts::TAU * 69.0 * t).sin()
            }
        };
        let a = cleat_agreement(&run(98e-6, ring), &run(1e-4, ring));
        assert!(a.nrmse_fz < 2e-3, "{}", a.nrmse_fz);
        assert!(a.nrmse_fx < 2e-3, "{}", a.nrmse_fx);
        assert!(a.peak_force < 1e-2, "{}", a.peak_force);
        // And a real difference is still seen: 10 % more ringing.
        let b = cleat_agreement(&run(98e-6, ring), &run(1e-4, |t| 1.1 * ring(t)));
        assert!(
            b.peak_force > 0.09 && b.peak_force < 0.11,
            "{}",
            b.peak_force
        );
        assert!(b.nrmse_fz > 5e-3, "{}", b.nrmse_fz);
        // Each of the four excursions is the ringing's extreme (the steady force is 0 and
        // 4450 N), 10 % larger in the second run.
        let extreme = |sign: f64| {
            (0..9000)
                .map(|i| sign * ring(-0.4 + i as f64 * 1e-4))
                .fold(f64::NEG_INFINITY, f64::max)
        };
        for (i, sign) in [1.0, -1.0, 1.0, -1.0].into_iter().enumerate() {
            let (f, r) = (b.excursions_full[i], b.excursions_reduced[i]);
            assert!(
                (f - extreme(sign)).abs() < 0.02 * f,
                "{i}: {f} against {}",
                extreme(sign)
            );
            assert!((r / f - 1.1).abs() < 2e-3, "{i}: {r} / {f}");
        }
    }

    /// Two decaying ringings after t = 0: `a27` N at 27 Hz and `a_hi` N at `f_hi` Hz.
    fn two_modes(a_hi: f64, f_hi: f64) -> impl Fn(f64) -> f64 {
        move |t: f64| {
            if t < 0.0 {
                return 0.0;
            }
            let tau = std::f64::consts::TAU;
            (-8.0 * t).exp() * (300.0 * (tau * 27.0 * t).sin() + a_hi * (tau * f_hi * t).sin())
        }
    }

    #[test]
    fn a_resonance_both_have_matches_across_the_dominance_cutoff() {
        // The full model's 79 Hz peak is a third of its largest (dominant); the reduced
        // model's is 27 % of its largest (below the 30 % cutoff of a dominant peak, above
        // MATCH_RELATIVE): the same resonance, matched.
        let full = run(1e-4, two_modes(100.0, 79.0));
        let reduced = run(1e-4, two_modes(80.0, 79.0));
        assert_eq!(full.analyse().fx_peaks.len(), 2);
        assert_eq!(reduced.analyse().fx_peaks.len(), 1);
        let a = cleat_agreement(&full, &reduced);
        assert!(a.peak_hz < 0.5, "{}", a.peak_hz);
        // Negative controls: without that resonance, or with it 6 Hz away, the match fails.
        let b = cleat_agreement(&full, &run(1e-4, two_modes(0.0, 79.0)));
        assert!(b.peak_hz > 40.0, "{}", b.peak_hz);
        let c = cleat_agreement(&full, &run(1e-4, two_modes(80.0, 85.0)));
        assert!(c.peak_hz > 5.0 && c.peak_hz < 7.0, "{}", c.peak_hz);
        // Nor does a bump well under MATCH_RELATIVE count as the resonance.
        let d = cleat_agreement(&full, &run(1e-4, two_modes(20.0, 79.0)));
        assert!(d.peak_hz > 40.0, "{}", d.peak_hz);
    }

    #[test]
    fn a_resonance_is_found_among_the_ripple_of_the_passage() {
        // The broad pulse of the passage (a 10 ms Gaussian), a 20 N shift after it (the window
        // then cuts a step, whose spectrum ripples every 2 Hz over the pulse's), and a
        // decaying 69 Hz ringing: its peak is under the ripple's eight largest maxima between
        // 15 and 150 Hz, but it is the one resonance.
        let f = |t: f64| {
            let pulse = 800.0 * (-(t / 0.01).powi(2)).exp();
            if t < 0.0 {
                pulse
            } else {
                let tau = std::f64::consts::TAU;
                pulse + 20.0 + 62.0 * (-8.0 * t).exp() * (tau * 69.0 * t).sin()
            }
        };
        let a = run(1e-4, f).analyse();
        let near =
            |p: &[crate::signal::Peak]| p.iter().any(|p| (p.frequency_hz - 69.0).abs() < 1.0);
        let top8 = crate::signal::find_peaks(&a.fz_spectrum, 15.0, 150.0, 8, 0.3);
        assert!(!near(&top8), "{top8:?}");
        assert!(near(&a.fz_peaks), "{:?}", a.fz_peaks);
        // The ripple is not taken for a resonance.
        assert_eq!(a.fz_peaks.len(), 1, "{:?}", a.fz_peaks);
    }

    #[test]
    fn at_time_interpolates_and_refuses_outside_the_record() {
        let w = [
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [1.0, 2.0, 4.0, 0.0, 0.0, 0.0],
        ];
        assert_eq!(at_time(&w, 0.25, 1), Some(0.5));
        assert_eq!(at_time(&w, 0.5, 2), Some(2.0));
        assert_eq!(at_time(&w, 0.0, 2), Some(0.0));
        assert_eq!(at_time(&w, 1.0, 2), Some(4.0));
        assert_eq!(at_time(&w, 1.5, 2), None);
        assert_eq!(at_time(&w, -0.5, 2), None);
    }
}
