//! Stage 2: the modal rig, both models, against Eq. 3 (consistent form), Eq. 10 and Eq. 8.

use super::*;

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
