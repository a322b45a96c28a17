//! The demo's stages. Each runs the rigs' own functions, writes its figures and CSV files, and
//! adds its checks. The constants here are the paper's numbers (cited where they are used) and
//! the thresholds; every value checked against them is computed in the run.

use super::Context;
use super::checks::{Checks, Row, Threshold};
use super::config::DEFAULT_SIZE;
use super::figures;
use crate::commands::tables::{self, TABLE2};
use crate::error::{Error, Result};
use crate::full::{CleatShape, FullModel, FullParams, ModelOptions, Surface};
use crate::modal_file::ModalData;
use crate::plot::{self, BarChart, Chart, Series, Style};
use crate::rigs::cleat::{self, CleatRun};
use crate::rigs::compare::{self, FullReference, THRESHOLDS};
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

/// The paper's RMS error of the five-mode fit without cB over the five measured modes, Hz
/// (ring-model.md, "Identification from modal data").
const PAPER_RMS_5_NO_CB: f64 = 1.18;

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
    let full = FullParams::from_tire(tire, crate::full::params::DEFAULT_SEGMENTS)?;
    Ok(ReducedSetup {
        r0: full.unloaded_radius,
        max_deflection: full.tread_thickness + full.sidewall_height(),
        tire: tire.clone(),
        model,
    })
}

fn reduced_label() -> String {
    format!("reduced model ({}:{})", DEFAULT_SIZE.0, DEFAULT_SIZE.1)
}

/// Stage 1: Table 2 from the measured modes (`--modes`) and the FE modes (`--fe-modes`).
///
/// # Errors
/// A modal-data file that fails to load, or a fit without a solution.
pub fn identification(ctx: &mut Context, pb: &ProgressBar) -> Result<()> {
    let exp_file = ctx
        .modes
        .0
        .clone()
        .unwrap_or_else(|| "bundled:modes/p235-70r17-exp".into());
    let fe_file = ctx
        .modes
        .1
        .clone()
        .unwrap_or_else(|| "bundled:modes/p235-70r17-fe".into());
    let exp = ModalData::load(&exp_file)?;
    let fe = ModalData::load(&fe_file)?;
    pb.set_length(TABLE2.len() as u64 + 1);
    let fig = "fig03-identification.svg";
    let mut checks = Checks::new("identification");
    let mut rows = Vec::new();
    for (label, file, max, bending, printed) in TABLE2 {
        let data = if file.ends_with("-fe") { &fe } else { &exp };
        let fit = data
            .mode_set()
            .fit(tables::opts(Formulation::Paper, max, bending))
            .map_err(|e| Error::Model(format!("Table 2, {label}: {e}")))?;
        let c = fit.coefficients.to_array();
        for (k, name) in ["cB", "cI", "cR", "cT"].iter().enumerate() {
            if k == 0 && bending == Bending::Zero {
                continue; // fixed at zero before the fit: nothing to check
            }
            checks.add(
                Row {
                    key: &format!("{}.{}", slug(label), name.to_lowercase()),
                    figure: fig,
                    quantity: format!("Table 2, {label}: {name}"),
                    model: "identification",
                    unit: "(rad/s)^2",
                    paper: Some(printed[k]),
                },
                c[k],
                Threshold::Near {
                    target: printed[k],
                    target_name: "Table 2".into(),
                    tolerance: 1.0,
                },
            );
        }
        rows.push(
            json!({"label": label, "data": data.file, "max_wave_number": max,
            "bending": bending.name(), "c_b": c[0], "c_i": c[1], "c_r": c[2], "c_t": c[3],
            "printed": printed, "rms_error_all_hz": fit.rms_error_all_hz}),
        );
        pb.inc(1);
    }
    let five = exp
        .mode_set()
        .fit(tables::opts(Formulation::Paper, 4, Bending::Zero))
        .map_err(model_error)?;
    checks.add(
        Row {
            key: "rms_5_modes_no_cb_hz",
            figure: fig,
            quantity: "RMS error of the 5-mode fit with cB = 0, over the five measured modes"
                .into(),
            model: "identification",
            unit: "Hz",
            paper: Some(PAPER_RMS_5_NO_CB),
        },
        five.rms_error_all_hz,
        Threshold::Near {
            target: PAPER_RMS_5_NO_CB,
            target_name: "the paper, to its 2 decimals".into(),
            tolerance: 0.005,
        },
    );
    tables::plot_fig3(&ctx.path(fig), &exp)?;
    ctx.figure(
        "identification",
        fig,
        "Ring model fitted to the measured modes (Fig. 3)",
        "The measured modes (markers) against the six fit options of the paper's Fig. 3, paper formulation.",
    );
    pb.inc(1);
    ctx.metrics.insert(
        "identification".into(),
        json!({"modes_file": exp.file, "fe_modes_file": fe.file, "table2": rows}),
    );
    ctx.checks.extend(checks.rows);
    Ok(())
}

fn slug(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('_') {
            out.push('_');
        }
    }
    out.trim_matches('_').to_owned()
}

fn results_json(r: &[ModalResult]) -> serde_json::Value {
    json!(
        r.iter()
            .map(|m| json!({"wave_number": m.wave_number, "branch": m.branch,
                "frequency_hz": m.frequency_hz, "reference_hz": m.reference_hz,
                "damping_ratio": m.damping_ratio}))
            .collect::<Vec<_>>()
    )
}

fn max_error_percent(r: &[ModalResult], from: u32) -> f64 {
    r.iter()
        .filter(|m| m.wave_number >= from)
        .map(|m| 100.0 * (m.frequency_hz / m.reference_hz - 1.0).abs())
        .fold(0.0, f64::max)
}

/// Stage 2: the modal rig, both models, non-rotating (Eq. 3 consistent form, Eq. 10) and at
/// the configured spin (Eq. 8).
///
/// # Errors
/// Setup errors or divergence.
#[allow(clippy::too_many_lines)]
pub fn modal(ctx: &mut Context, pb: &ProgressBar) -> Result<()> {
    let tire = ctx.tire()?.clone();
    let cfg = ctx.config.clone();
    pb.set_length(5);
    let ring = Ring::new(tire.ring.coefficients(), Formulation::Consistent).map_err(model_error)?;
    let mut full = full_model(&tire, true)?;
    let full_standing = modal::standing(&mut full, &ring, cfg.max_wave_number);
    pb.inc(1);
    let mut full_undamped = full_model(&tire, false)?;
    let (full_rot, hist) = modal::rotating(
        &mut full_undamped,
        &ring,
        cfg.spin_hz,
        cfg.max_wave_number.min(6),
        cfg.modal_duration,
    )?;
    pb.inc(1);
    let su = reduced_setup(&tire)?;
    let red_standing = modal::reduced_results(&su, &ring, 0.0, cfg.max_wave_number)?;
    let red_rot = modal::reduced_results(&su, &ring, cfg.spin_hz, cfg.max_wave_number.min(6))?;
    pb.inc(1);

    let mut checks = Checks::new("modal");
    let fig_modes = "fig04-modes.svg";
    let fig_contrib = "fig06-contributions.svg";
    let fig_disp = "fig07-dispersion.svg";
    for (model, res, tol, name) in [
        ("full", &full_standing, 0.01, "full model"),
        ("reduced", &red_standing, 1e-4, "reduced model"),
    ] {
        for n in 0..3u32 {
            let Some(m) = res.iter().find(|m| m.wave_number == n) else {
                return Err(Error::Model(format!("{name}: no mode n = {n}")));
            };
            checks.add(
                Row {
                    key: &format!("{model}.n{n}_hz"),
                    figure: fig_modes,
                    quantity: format!("{name}: {} frequency", mode_name(n)),
                    model,
                    unit: "Hz",
                    paper: Some(TABLE5_HZ[n as usize]),
                },
                m.frequency_hz,
                Threshold::NearRelative {
                    target: m.reference_hz,
                    target_name: "consistent ring formula".into(),
                    tolerance: tol,
                },
            );
        }
        checks.add(
            Row {
                key: &format!("{model}.max_error_n3_n{}_percent", cfg.max_wave_number),
                figure: fig_modes,
                quantity: format!(
                    "{name}: largest error of n = 3..{} against the consistent ring formula",
                    cfg.max_wave_number
                ),
                model,
                unit: "%",
                paper: None,
            },
            max_error_percent(res, 3),
            Threshold::AtMost { limit: 100.0 * tol },
        );
    }
    // Eq. 8 leaves out the centrifugal tension, which the full model has: 1.5 % at 5 Hz spin.
    for (model, res, limit, name) in [
        ("full", &full_rot, 1.5, "full model"),
        ("reduced", &red_rot, 0.01, "reduced model"),
    ] {
        checks.add(
            Row {
                key: &format!("{model}.eq8_max_error_percent"),
                figure: fig_disp,
                quantity: format!(
                    "{name}: largest error of both branches, n = 1..{}, against Eq. 8 at {} Hz spin",
                    cfg.max_wave_number.min(6),
                    cfg.spin_hz
                ),
                model,
                unit: "%",
                paper: None,
            },
            max_error_percent(res, 1),
            Threshold::AtMost { limit },
        );
    }
    let n1_still = full_standing
        .iter()
        .find(|m| m.wave_number == 1)
        .map_or(f64::NAN, |m| m.frequency_hz);
    let n1_rot = full_rot
        .iter()
        .find(|m| m.wave_number == 1 && m.branch == "plus")
        .map_or(f64::NAN, |m| m.frequency_hz);
    checks.add(
        Row {
            key: "full.n1_rolling_hz",
            figure: fig_disp,
            quantity: format!(
                "full model: n = 1 at {} Hz spin (the paper: does not shift with speed)",
                cfg.spin_hz
            ),
            model: "full",
            unit: "Hz",
            paper: None,
        },
        n1_rot,
        Threshold::Near {
            target: n1_still,
            target_name: "full model, not rotating".into(),
            tolerance: 0.5,
        },
    );

    // Figures.
    let pts = |r: &[ModalResult], branch: &str, reference: bool| -> Vec<(f64, f64)> {
        r.iter()
            .filter(|m| m.branch == branch)
            .map(|m| {
                (
                    f64::from(m.wave_number),
                    if reference {
                        m.reference_hz
                    } else {
                        m.frequency_hz
                    },
                )
            })
            .collect()
    };
    let ring_curve: Vec<(f64, f64)> = (0..=cfg.max_wave_number)
        .map(|n| (f64::from(n), ring.mode_frequency_hz(n)))
        .collect();
    let title = format!("Fixed-spindle modes, {} (Figs. 3/4 style)", tire.name);
    plot::line_chart(
        &ctx.path(fig_modes),
        &Chart {
            title: title.clone(),
            x_label: "circumferential wave number n (0: torsion)".into(),
            y_label: "frequency (Hz)".into(),
            series: vec![
                Series::new(
                    "ring formula (Eq. 3 consistent, Eq. 10)",
                    ring_curve,
                    Style::Dashed,
                ),
                Series::new(
                    "full model (eigenanalysis)",
                    pts(&full_standing, "standing", false),
                    Style::Markers,
                ),
                Series::new(
                    format!("{} (transition matrix)", reduced_label()),
                    pts(&red_standing, "standing", false),
                    Style::LineMarkers,
                ),
                Series::new(
                    "paper, Table 5",
                    TABLE5_HZ
                        .iter()
                        .enumerate()
                        .map(|(n, f)| (n as f64, *f))
                        .collect(),
                    Style::Markers,
                ),
            ],
        },
    )?;
    ctx.figure("modal", fig_modes, &title, "Frequency against wave number: both models beside the consistent ring formula and the paper's Table 5 (torsion, translation, n = 2).");

    let ns: Vec<u32> = (1..=cfg.max_wave_number).collect();
    let contrib = |k: usize| -> Vec<f64> {
        ns.iter()
            .map(|&n| {
                let c = ring.contributions(n);
                [c.bending_hz, c.inflation_hz, c.radial_hz, c.torsion_hz][k]
            })
            .collect()
    };
    let freq_of = |r: &[ModalResult]| -> Vec<f64> {
        ns.iter()
            .map(|&n| {
                r.iter()
                    .find(|m| m.wave_number == n)
                    .map_or(f64::NAN, |m| m.frequency_hz)
            })
            .collect()
    };
    let title = format!(
        "Stiffness contributions to the ring modes (Figs. 5/6), {}",
        tire.name
    );
    plot::bar_chart(
        &ctx.path(fig_contrib),
        &BarChart {
            title: title.clone(),
            x_label: "circumferential wave number n".into(),
            y_label: "frequency or contribution (Hz)".into(),
            categories: ns.iter().map(ToString::to_string).collect(),
            components: vec![
                ("inflation x (Eq. 12)".into(), contrib(1)),
                ("radial y (Eq. 12)".into(), contrib(2)),
                ("torsion z (Eq. 12)".into(), contrib(3)),
                (
                    "f_n = |(x, y, z)| (Eq. 13)".into(),
                    ns.iter().map(|&n| ring.mode_frequency_hz(n)).collect(),
                ),
                ("full model".into(), freq_of(&full_standing)),
                (reduced_label(), freq_of(&red_standing)),
            ],
        },
    )?;
    ctx.figure("modal", fig_contrib, &title, "The Eq. 12 vector components of each mode, their length (Eq. 13), and the two models' frequencies.");

    let w = hz_to_rad_s(cfg.spin_hz);
    let mut plus = Vec::new();
    let mut minus = Vec::new();
    let steps = (f64::from(cfg.max_wave_number.min(6)) / 0.05).round() as usize;
    for k in 0..=steps {
        let n = 1.0 + k as f64 * 0.05;
        if n > f64::from(cfg.max_wave_number.min(6)) {
            break;
        }
        if let Ok(b) = dispersion::fixed_frame(&ring, n, w) {
            plus.push((n, rad_s_to_hz(b.plus)));
            minus.push((n, rad_s_to_hz(b.minus)));
        }
    }
    let title = format!(
        "Rolling dispersion at {} Hz spin, fixed frame (Fig. 7), {}",
        cfg.spin_hz, tire.name
    );
    plot::line_chart(
        &ctx.path(fig_disp),
        &Chart {
            title: title.clone(),
            x_label: "circumferential wave number n".into(),
            y_label: "frequency in the fixed frame (Hz)".into(),
            series: vec![
                Series::new("Eq. 8, + branch", plus, Style::Dashed),
                Series::new("Eq. 8, - branch", minus, Style::Dashed),
                Series::new(
                    "full model, + branch",
                    pts(&full_rot, "plus", false),
                    Style::Markers,
                ),
                Series::new(
                    "full model, - branch",
                    pts(&full_rot, "minus", false),
                    Style::Markers,
                ),
                Series::new(
                    format!("{}, + branch", reduced_label()),
                    pts(&red_rot, "plus", false),
                    Style::LineMarkers,
                ),
                Series::new(
                    format!("{}, - branch", reduced_label()),
                    pts(&red_rot, "minus", false),
                    Style::LineMarkers,
                ),
            ],
        },
    )?;
    ctx.figure("modal", fig_disp, &title, "Both branches of Eq. 8 (signed: the - branch travels the other way) against the full model's impulse response and the reduced model's transition matrix.");
    let mut h = History::new(&[]);
    h.rows = hist.iter().map(|r| r.to_vec()).collect();
    let csv = "modal-impulse-full.csv";
    crate::rigs::write_csv(
        &ctx.path(csv),
        "modal impulse response (full model, rotating)",
        &[("full".into(), &h)],
    )?;
    ctx.csv.push(csv.into());
    pb.inc(2);
    ctx.metrics.insert(
        "modal".into(),
        json!({"spin_hz": cfg.spin_hz, "full_standing": results_json(&full_standing),
            "reduced_standing": results_json(&red_standing), "full_rotating": results_json(&full_rot),
            "reduced_rotating": results_json(&red_rot)}),
    );
    ctx.checks.extend(checks.rows);
    Ok(())
}

fn mode_name(n: u32) -> String {
    match n {
        0 => "torsion".into(),
        1 => "translation".into(),
        n => format!("belt n = {n}"),
    }
}

/// Stage 3: load against deflection for both models, and the full model at 4450 N (reused by
/// the compare stage). The checks of the reduced model against it are the compare stage's.
///
/// # Errors
/// Setup errors, an impossible load.
pub fn static_load(ctx: &mut Context, pb: &ProgressBar) -> Result<()> {
    let tire = ctx.tire()?.clone();
    let cfg = ctx.config.clone();
    pb.set_length(4);
    let mut full = full_model(&tire, true)?;
    ctx.shared.geometry = Some((
        full.params.unloaded_radius,
        full.params.tread_thickness + full.params.sidewall_height(),
    ));
    let fsweep = static_rig::sweep(&mut full, cfg.static_step, cfg.static_max_load)?;
    pb.inc(1);
    let fs = static_rig::at_preload(&mut full, PRELOAD)?;
    pb.inc(1);
    let mut su = reduced_setup(&tire)?;
    let rsweep = red::sweep(&mut su, cfg.static_step, cfg.static_max_load)?;
    let rs = red::at_preload(&mut su, PRELOAD)?;
    pb.inc(1);
    ctx.shared.full_static = Some(fs);
    let fig = "fig-static.svg";
    let title = format!("Static load against deflection, flat road, {}", tire.name);
    let curve = |p: &[static_rig::StaticPoint]| {
        p.iter()
            .map(|q| (q.deflection * 1e3, q.fz))
            .collect::<Vec<_>>()
    };
    plot::line_chart(
        &ctx.path(fig),
        &Chart {
            title: title.clone(),
            x_label: "deflection (mm)".into(),
            y_label: "vertical force Fz (N)".into(),
            series: vec![
                Series::new("full model", curve(&fsweep), Style::LineMarkers),
                Series::new(reduced_label(), curve(&rsweep), Style::LineMarkers),
                Series::new(
                    format!("full model at {PRELOAD} N"),
                    vec![(fs.deflection * 1e3, fs.load)],
                    Style::Markers,
                ),
                Series::new(
                    format!("reduced model at {PRELOAD} N"),
                    vec![(rs.deflection * 1e3, rs.load)],
                    Style::Markers,
                ),
            ],
        },
    )?;
    ctx.figure("static", fig, &title, "Settled vertical force against deflection under displacement control; the points at the 4450 N preload give the stiffness and contact length of the compare stage.");
    let csv = "static-sweep.csv";
    let mut text = String::from(
        "# ringtire demo: static sweep, flat road, displacement control; SI units\nmodel,deflection_m,fz_n,contact_length_m,footprint_stiffness_n_m\n",
    );
    for (name, pts) in [("full", &fsweep), ("reduced", &rsweep)] {
        for p in pts.iter() {
            text.push_str(&format!(
                "{name},{:.9e},{:.9e},{:.9e},{:.9e}\n",
                p.deflection, p.fz, p.contact_length, p.footprint_stiffness
            ));
        }
    }
    plot::write_atomic(&ctx.path(csv), &text)?;
    ctx.csv.push(csv.into());
    pb.inc(1);
    let at = |a: &static_rig::AtPreload| json!({"load_n": a.load, "deflection_m": a.deflection, "stiffness_n_m": a.stiffness, "contact_length_m": a.contact_length, "footprint_stiffness_n_m": a.footprint_stiffness});
    ctx.metrics.insert(
        "static".into(),
        json!({"full": at(&fs), "reduced": at(&rs)}),
    );
    Ok(())
}

/// The centre ratio, the flanking maxima and the peak of a curve smoothed over ±3 mm (as
/// [`Envelopment::metrics`]).
fn centre_figures(e: &Envelopment) -> (f64, f64, f64) {
    let r = e.smoothed_ratio(3e-3);
    let m = e.metrics();
    let flank = |keep: fn(f64) -> bool| {
        e.x.iter()
            .zip(&r)
            .filter(|(x, _)| keep(**x))
            .map(|(_, v)| *v)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let before = flank(|x| x < -2e-3);
    let after = flank(|x| x > 2e-3);
    (
        m.centre_ratio,
        before.min(after) - m.centre_ratio,
        m.peak_ratio,
    )
}

/// Stage 4: quasistatic envelopment at the preloads, both models.
///
/// # Errors
/// Setup errors, an impossible preload, divergence.
#[allow(clippy::too_many_lines)]
pub fn envelopment(ctx: &mut Context, pb: &ProgressBar) -> Result<()> {
    let tire = ctx.tire()?.clone();
    let cfg = ctx.config.clone();
    pb.set_length(2 * cfg.preloads.len() as u64 + 1);
    let mut full = full_model(&tire, true)?;
    let mut fenv = Vec::new();
    for &p in &cfg.preloads {
        pb.set_message(format!("envelopment {p:.0} N"));
        fenv.push(envelop::run_one(&mut full, p, 0.014, 0.5)?);
        pb.inc(1);
    }
    let mut su = reduced_setup(&tire)?;
    let mut renv = Vec::new();
    for &p in &cfg.preloads {
        renv.push(red::envelop_one(&mut su, p, 0.014, 0.5)?);
        pb.inc(1);
    }
    let fig_f = "fig10-envelopment-force.svg";
    let fig_r = "fig11-envelopment-ratio.svg";
    let mut checks = Checks::new("envelopment");
    for (model, curves, name) in [
        ("full", &fenv, "full model".to_owned()),
        ("reduced", &renv, reduced_label()),
    ] {
        for e in curves.iter() {
            let (centre, depth, peak) = centre_figures(e);
            let p = e.preload;
            if (p - 2670.0).abs() < 1.0 {
                checks.add(
                    Row {
                        key: &format!("{model}.peak_ratio_{p:.0}n"),
                        figure: fig_r,
                        quantity: format!(
                            "{name}: peak Fz/Fz0 at {p:.0} N (the paper: above 180 %)"
                        ),
                        model,
                        unit: "",
                        paper: Some(PAPER_PEAK_RATIO_2670),
                    },
                    peak,
                    Threshold::AtLeast {
                        limit: PAPER_PEAK_RATIO_2670,
                    },
                );
            }
            if p >= 6230.0 - 1.0 {
                checks.add(
                    Row {
                        key: &format!("{model}.centre_minimum_depth_{p:.0}n"),
                        figure: fig_r,
                        quantity: format!("{name}: depth of the local minimum of Fz/Fz0 with the cleat under the centre, {p:.0} N (the paper: a minimum from 6230 N)"),
                        model,
                        unit: "",
                        paper: None,
                    },
                    depth,
                    Threshold::AtLeast { limit: 0.005 },
                );
            }
            if (p - 9790.0).abs() < 1.0 {
                checks.add(
                    Row {
                        key: &format!("{model}.centre_ratio_{p:.0}n"),
                        figure: fig_r,
                        quantity: format!("{name}: Fz/Fz0 with the cleat under the centre, {p:.0} N (the paper: nearly back to the preload)"),
                        model,
                        unit: "",
                        paper: None,
                    },
                    centre,
                    Threshold::AtMost { limit: 1.05 },
                );
            }
        }
    }
    let series = |k: usize| -> Vec<Series> {
        let mut s = Vec::new();
        for (curves, name, style) in [
            (&fenv, "full".to_owned(), Style::Line),
            (
                &renv,
                format!("reduced {}:{}", DEFAULT_SIZE.0, DEFAULT_SIZE.1),
                Style::Dashed,
            ),
        ] {
            for e in curves.iter() {
                let y: Vec<f64> = if k == 0 {
                    e.fz.clone()
                } else {
                    e.smoothed_ratio(3e-3)
                };
                s.push(Series::new(
                    format!("{:.0} N, {name}", e.preload),
                    e.x.iter().map(|x| x * 1e3).zip(y).collect(),
                    style,
                ));
            }
        }
        s
    };
    let title = format!(
        "Envelopment of a 14 mm square cleat, vertical force (Fig. 10), {}",
        tire.name
    );
    plot::line_chart(
        &ctx.path(fig_f),
        &Chart {
            title: title.clone(),
            x_label: "wheel centre relative to the cleat (mm)".into(),
            y_label: "vertical force Fz (N)".into(),
            series: series(0),
        },
    )?;
    ctx.figure("envelopment", fig_f, &title, "Quasistatic rolling (0.5 m/s) over the cleat at each preload under displacement control; full model solid, reduced model dashed.");
    let mut rs = series(1);
    rs.push(Series::new(
        "paper: above 1.8 at 2670 N",
        vec![(0.0, PAPER_PEAK_RATIO_2670)],
        Style::Markers,
    ));
    let title = format!("Envelopment, normalised Fz/Fz0 (Fig. 11), {}", tire.name);
    plot::line_chart(
        &ctx.path(fig_r),
        &Chart {
            title: title.clone(),
            x_label: "wheel centre relative to the cleat (mm)".into(),
            y_label: "Fz / Fz before the cleat (-), smoothed over +-3 mm".into(),
            series: rs,
        },
    )?;
    ctx.figure("envelopment", fig_r, &title, "The same curves normalised by the load before the cleat; the paper measured more than 1.8 at 2670 N, a minimum with the cleat under the centre from 6230 N, and nearly 1.0 at 9790 N.");
    let csv = "envelopment.csv";
    let mut text = String::from(
        "# ringtire demo: quasistatic envelopment, 14 mm square cleat, 0.5 m/s; forces the tire applies to the spindle, ISO 8855 axes, SI units\nmodel,preload_n,x_m,fz_n,fx_n\n",
    );
    for (name, curves) in [("full", &fenv), ("reduced", &renv)] {
        for e in curves.iter() {
            for ((x, z), fx) in e.x.iter().zip(&e.fz).zip(&e.fx) {
                text.push_str(&format!(
                    "{name},{:.0},{x:.6e},{z:.9e},{fx:.9e}\n",
                    e.preload
                ));
            }
        }
    }
    plot::write_atomic(&ctx.path(csv), &text)?;
    ctx.csv.push(csv.into());
    pb.inc(1);
    let m = |c: &[Envelopment]| {
        c.iter()
            .map(|e| {
                let (centre, depth, peak) = centre_figures(e);
                json!({"preload_n": e.preload, "fz0_n": e.fz0, "deflection_m": e.deflection,
                    "peak_ratio": peak, "centre_ratio": centre, "centre_minimum_depth": depth})
            })
            .collect::<Vec<_>>()
    };
    ctx.metrics.insert(
        "envelopment".into(),
        json!({"full": m(&fenv), "reduced": m(&renv)}),
    );
    ctx.shared.full_envelop = Some(fenv);
    ctx.checks.extend(checks.rows);
    Ok(())
}

fn at_speed(runs: &[CleatRun], kmh: f64) -> Result<&CleatRun> {
    runs.iter()
        .find(|r| (r.speed * 3.6 - kmh).abs() < 0.01)
        .ok_or_else(|| Error::Model(format!("no cleat run at {kmh} km/h")))
}

fn amplitude_at(sp: &signal::Spectrum, f: f64) -> f64 {
    sp.frequency_hz
        .iter()
        .zip(&sp.amplitude)
        .min_by(|a, b| (a.0 - f).abs().total_cmp(&(b.0 - f).abs()))
        .map_or(f64::NAN, |p| *p.1)
}

/// Stage 5: the cleat runs at every speed, both models: time histories at 30 km/h, spectra,
/// the waterfall and the orbit at 45 km/h.
///
/// # Errors
/// Setup errors, an impossible preload, divergence.
#[allow(clippy::too_many_lines)]
pub fn cleat(ctx: &mut Context, pb: &ProgressBar) -> Result<()> {
    let tire = ctx.tire()?.clone();
    let cfg = ctx.config.clone();
    pb.set_length(2 * cfg.speeds_kmh.len() as u64 + 1);
    let shape = CleatShape::Semicircular { radius: 0.01 };
    let mut full = full_model(&tire, true)?;
    let prep = cleat::prepare(&mut full, Surface::Flat, PRELOAD)?;
    let rigid = cleat::rigid_belt_prediction(&full, prep.footprint_stiffness);
    let mut fruns = Vec::new();
    for &v in &cfg.speeds_kmh {
        pb.set_message(format!("cleat {v:.0} km/h"));
        fruns.push(cleat::run_speed(
            &mut full,
            &prep,
            Surface::Flat,
            &shape,
            v / 3.6,
        )?);
        pb.inc(1);
    }
    let mut su = reduced_setup(&tire)?;
    let mut rruns = Vec::new();
    for &v in &cfg.speeds_kmh {
        rruns.push(red::cleat_run(&mut su, PRELOAD, &shape, v / 3.6)?);
        pb.inc(1);
    }
    let ring = Ring::new(tire.ring.coefficients(), Formulation::Consistent).map_err(model_error)?;
    let mut checks = Checks::new("cleat");
    let fig_spec = "fig13-spectra-30kmh.svg";
    let fig_orbit = "fig18-orbit-45kmh.svg";
    let fig_peaks = "fig17-peaks.svg";
    let mut orbits = Vec::new();
    for (model, runs, name) in [
        ("full", &fruns, "full model".to_owned()),
        ("reduced", &rruns, reduced_label()),
    ] {
        let r30 = at_speed(runs, 30.0)?;
        let r45 = at_speed(runs, 45.0)?;
        let (a30, a45) = (r30.analyse(), r45.analyse());
        let fz = a30.fz_peaks.first().map_or(f64::NAN, |p| p.frequency_hz);
        let fx = a30.fx_peaks.first().map_or(f64::NAN, |p| p.frequency_hz);
        checks.add(
            Row {
                key: &format!("{model}.fz_peak_30kmh_hz"),
                figure: fig_spec,
                quantity: format!("{name}: dominant Fz peak at 30 km/h"),
                model,
                unit: "Hz",
                paper: Some(PAPER_FZ_PEAK_HZ),
            },
            fz,
            Threshold::Near {
                target: PAPER_FZ_PEAK_HZ,
                target_name: "the paper".into(),
                tolerance: 3.0,
            },
        );
        checks.add(
            Row {
                key: &format!("{model}.fx_peak_30kmh_hz"),
                figure: fig_spec,
                quantity: format!("{name}: dominant Fx peak at 30 km/h"),
                model,
                unit: "Hz",
                paper: Some(PAPER_FX_PEAK_HZ),
            },
            fx,
            Threshold::Near {
                target: PAPER_FX_PEAK_HZ,
                target_name: "the paper".into(),
                tolerance: 3.0,
            },
        );
        if let (true, Some(r)) = (model == "full", rigid) {
            checks.add(
                    Row {
                        key: "full.fx_peak_against_eq22_hz",
                        figure: fig_spec,
                        quantity: format!("full model: dominant Fx peak at 30 km/h against Eq. 22 with its own KFP = {:.3e} N/m", prep.footprint_stiffness),
                        model,
                        unit: "Hz",
                        paper: Some(PAPER_FX_PEAK_HZ),
                    },
                    fx,
                    Threshold::Near {
                        target: r[0],
                        target_name: "Eq. 22".into(),
                        tolerance: 2.0,
                    },
                );
        }
        let fade = amplitude_at(&a45.fz_spectrum, fz) / amplitude_at(&a30.fz_spectrum, fz);
        checks.add(
            Row {
                key: &format!("{model}.fz_peak_fade_45kmh"),
                figure: fig_peaks,
                quantity: format!("{name}: Fz amplitude at the 30 km/h peak frequency, 45 over 30 km/h (the paper: the resonance nearly vanishes)"),
                model,
                unit: "",
                paper: None,
            },
            fade,
            Threshold::AtMost { limit: 0.5 },
        );
        let spin = r45.speed / r45.rolling_radius;
        let travelling = dispersion::fixed_frame(&ring, 2.0, spin)
            .map(|b| rad_s_to_hz(b.plus).abs())
            .map_err(model_error)?;
        let f76 = signal::dominant_peak(&a45.fx_spectrum, 70.0, 85.0)
            .map_or(f64::NAN, |p| p.frequency_hz);
        checks.add(
            Row {
                key: &format!("{model}.fx_travelling_45kmh_hz"),
                figure: fig_peaks,
                quantity: format!("{name}: largest Fx peak in 70-85 Hz at 45 km/h, against Eq. 8 n = 2 at the spin of {:.2} Hz", rad_s_to_hz(spin)),
                model,
                unit: "Hz",
                paper: Some(PAPER_TRAVELLING_HZ),
            },
            f76,
            Threshold::Near {
                target: travelling,
                target_name: "Eq. 8".into(),
                tolerance: 2.0,
            },
        );
        let (pts, rot, ratio) = r45.orbit(ORBIT_BAND.0, ORBIT_BAND.1)?;
        checks.add(
            Row {
                key: &format!("{model}.orbit_45kmh_area_ratio"),
                figure: fig_orbit,
                quantity: format!("{name}: signed-area ratio of the 60-80 Hz Fx-Fz orbit at 45 km/h, positive = counter-clockwise, against the rolling direction (the paper: counter-clockwise); here {rot:?}"),
                model,
                unit: "",
                paper: None,
            },
            ratio,
            Threshold::AtLeast { limit: 0.2 },
        );
        orbits.push(Series::new(
            format!("{name} ({rot:?}, ratio {ratio:+.2})"),
            pts,
            Style::Line,
        ));
    }
    figures::cleat_figures(ctx, &tire, &fruns, &rruns, orbits, ORBIT_BAND)?;
    for (name, runs) in [("full", &fruns), ("reduced", &rruns)] {
        let hs: Vec<History> = runs
            .iter()
            .map(|r| {
                let mut h = History::new(&["cleat_ahead_of_centre_m", "spin_rad_s"]);
                h.rows = r.samples.iter().map(|s| s.to_vec()).collect();
                h
            })
            .collect();
        let named: Vec<(String, &History)> = runs
            .iter()
            .zip(&hs)
            .map(|(r, h)| (format!("{:.0}", r.speed * 3.6), h))
            .collect();
        let csv = format!("cleat-{name}.csv");
        crate::rigs::write_csv(
            &ctx.path(&csv),
            &format!("demo cleat ({name} model; run = km/h)"),
            &named,
        )?;
        ctx.csv.push(csv);
    }
    pb.inc(1);
    let m = |runs: &[CleatRun]| {
        runs.iter()
            .map(|r| {
                let a = r.analyse();
                json!({"speed_kmh": r.speed * 3.6,
                    "fz_peaks_hz": a.fz_peaks.iter().map(|p| p.frequency_hz).collect::<Vec<_>>(),
                    "fx_peaks_hz": a.fx_peaks.iter().map(|p| p.frequency_hz).collect::<Vec<_>>(),
                    "fz_max_n": a.extremes[0], "fz_min_n": a.extremes[1], "fx_max_n": a.extremes[2], "fx_min_n": a.extremes[3],
                    "rolling_radius_m": r.rolling_radius})
            })
            .collect::<Vec<_>>()
    };
    ctx.metrics.insert(
        "cleat".into(),
        json!({"preload_n": prep.load, "deflection_m": prep.deflection,
            "footprint_stiffness_n_m": prep.footprint_stiffness, "rigid_belt_hz": rigid,
            "full": m(&fruns), "reduced": m(&rruns)}),
    );
    ctx.shared.full_cleat = Some(fruns);
    ctx.checks.extend(checks.rows);
    Ok(())
}

/// Stage 6: `ringtire compare` at each size, against the full model's runs of the static,
/// envelopment and cleat stages.
///
/// # Errors
/// A missing full-model result (its stage failed), setup errors of the reduced model.
#[allow(clippy::too_many_lines)]
pub fn compare(ctx: &mut Context, pb: &ProgressBar) -> Result<()> {
    let tire = ctx.tire()?.clone();
    let cfg = ctx.config.clone();
    let sh = &ctx.shared;
    let (Some(fs), Some(fenv), Some(fcl), Some(geom)) = (
        sh.full_static.as_ref(),
        sh.full_envelop.as_ref(),
        sh.full_cleat.as_ref(),
        sh.geometry,
    ) else {
        return Err(Error::Model(
            "compare needs the full model's static, envelopment and cleat results; a stage before it failed".into(),
        ));
    };
    pb.set_length(cfg.sizes.len() as u64);
    let reference = FullReference {
        at_preload: fs,
        envelop: fenv,
        cleat: fcl,
        unloaded_radius: geom.0,
        max_deflection: geom.1,
    };
    let mut all = Vec::new();
    for &(n, m) in &cfg.sizes {
        pb.set_message(format!("compare {n}:{m}"));
        all.push(compare::size_agreement(&tire, &reference, n, m)?);
        pb.inc(1);
    }
    let t = THRESHOLDS;
    let mut checks = Checks::new("compare");
    for a in &all {
        let (n, m) = a.size;
        let def = a.size == DEFAULT_SIZE;
        let fig = |f: &'static str| if def { f } else { "compare-table" };
        let model = "reduced vs full";
        let mut add = |key: &str, figure: &str, what: &str, unit: &str, value: f64, limit: f64| {
            checks.add(
                Row {
                    key: &format!("{n}x{m}.{key}"),
                    figure,
                    quantity: format!("{n}:{m}: {what}"),
                    model,
                    unit,
                    paper: None,
                },
                value,
                Threshold::AtMost { limit },
            );
        };
        add(
            "stiffness_percent",
            fig("fig-static.svg"),
            "|vertical stiffness difference| at 4450 N",
            "%",
            100.0 * a.stiffness_rel.abs(),
            100.0 * t.stiffness,
        );
        add(
            "contact_length_percent",
            fig("fig-static.svg"),
            "|contact length difference| at 4450 N",
            "%",
            100.0 * a.contact_length_rel.abs(),
            100.0 * t.contact_length,
        );
        add(
            "envelop_max_diff",
            fig("fig11-envelopment-ratio.svg"),
            "largest difference of the normalised envelopment curves",
            "",
            a.envelop_max(),
            t.envelop,
        );
        add(
            "nrmse_fz_percent",
            fig("fig13-cleat-fz-30kmh.svg"),
            "largest cleat NRMSE of Fz over the speeds",
            "%",
            100.0 * a.cleat_max(|c| c.nrmse_fz),
            100.0 * t.nrmse,
        );
        add(
            "nrmse_fx_percent",
            fig("fig14-cleat-fx-30kmh.svg"),
            "largest cleat NRMSE of Fx over the speeds",
            "%",
            100.0 * a.cleat_max(|c| c.nrmse_fx),
            100.0 * t.nrmse,
        );
        add(
            "peak_hz",
            fig("fig17-peaks.svg"),
            "largest distance of the full model's two main Fz and Fx peaks to the reduced model's nearest",
            "Hz",
            a.cleat_max(|c| c.peak_hz),
            t.peak_hz,
        );
        add(
            "peak_force_percent",
            fig("fig13-cleat-fz-30kmh.svg"),
            "largest relative difference of the force excursions",
            "%",
            100.0 * a.cleat_max(|c| c.peak_force),
            100.0 * t.peak_force,
        );
    }
    ctx.metrics.insert(
        "compare".into(),
        json!(all.iter().map(|a| json!({"n": a.size.0, "m": a.size.1,
            "stiffness_rel": a.stiffness_rel, "contact_length_rel": a.contact_length_rel,
            "reduced_stiffness_n_m": a.at_preload.stiffness,
            "envelop": a.envelop.iter().map(|(p, d)| json!({"preload_n": p, "max_abs_diff": d})).collect::<Vec<_>>(),
            "cleat": a.cleat.iter().map(|c| json!({"speed_kmh": c.speed_kmh, "nrmse_fz": c.nrmse_fz, "nrmse_fx": c.nrmse_fx, "peak_hz": c.peak_hz, "peak_force_rel": c.peak_force})).collect::<Vec<_>>(),
            "within_thresholds": a.within()})).collect::<Vec<_>>()),
    );
    ctx.compare_sizes = all;
    ctx.checks.extend(checks.rows);
    Ok(())
}

/// Stage 7: a short `ringtire wcet`: 4 tires at 10 kHz on 2 pinned cores.
///
/// # Errors
/// Setup errors.
pub fn wcet(ctx: &mut Context, pb: &ProgressBar) -> Result<()> {
    let tire = ctx.tire()?.clone();
    let cfg = ctx.config.clone();
    pb.set_length(2);
    let rate = 10_000.0;
    let (cores, locked) = wcet::run_rig(
        &tire,
        wcet::WcetOptions {
            tires: 4,
            rate_hz: rate,
            periods: (cfg.wcet_seconds * rate).round() as u64,
            load: false,
            cold: false,
        },
    )?;
    pb.inc(1);
    let mut checks = Checks::new("wcet");
    let fig = "fig-step-time-histogram.svg";
    let us = |ns: u64| ns as f64 / 1e3;
    let p99 = cores
        .iter()
        .map(|c| us(c.steps.value_at_quantile(0.99)))
        .fold(0.0, f64::max);
    let max = cores.iter().map(|c| us(c.steps.max())).fold(0.0, f64::max);
    let overruns: u64 = cores.iter().map(|c| c.overruns).sum();
    let periods: u64 = cores.iter().map(|c| c.periods).sum();
    for (key, what, value) in [
        ("p99_step_us", "p99 step time per tire (worse core)", p99),
        ("max_step_us", "largest step time per tire", max),
    ] {
        checks.add(
            Row {
                key,
                figure: fig,
                quantity: format!(
                    "{what}, f64, N = 24, M = 48, {} s at 10 kHz (goal: 10 us)",
                    cfg.wcet_seconds
                ),
                model: "timing",
                unit: "us",
                paper: None,
            },
            value,
            Threshold::AtMost { limit: 10.0 },
        );
    }
    checks.add(
        Row {
            key: "overruns",
            figure: fig,
            quantity: format!("overrun periods of 100 us, both cores, of {periods}"),
            model: "timing",
            unit: "",
            paper: None,
        },
        overruns as f64,
        Threshold::AtMost { limit: 0.0 },
    );
    figures::step_histogram(ctx, fig, &cores)?;
    pb.inc(1);
    ctx.metrics.insert(
        "wcet".into(),
        json!({"seconds": cfg.wcet_seconds, "mlockall": locked,
            "cores": cores.iter().map(wcet::core_json).collect::<Vec<_>>()}),
    );
    ctx.checks.extend(checks.rows);
    Ok(())
}
