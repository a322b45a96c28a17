//! Stage 6: the reduced model against the full model at each size (`ringtire compare`).

use super::*;

/// Stage 6: `ringtire compare` at each size, against the full model's runs of the static,
/// envelopment and cleat stages.
///
/// # Errors
/// A missing full-model result (its stage failed), setup errors of the reduced model.
#[allow(clippy::too_many_lines)]
pub fn compare(ctx: &mut Context, pb: &ProgressBar) -> Result<()> {
    let tire = ctx.tire()?.clone();
    let cfg = ctx.config.clone();
    let Some(fcl) = ctx.shared.full_cleat.as_ref() else {
        return Err(Error::Model(
            "compare needs the full model's cleat runs; the cleat stage failed".into(),
        ));
    };
    // The agreement is judged at the speeds `ringtire compare` uses (the reduced-model issue's
    // 20, 30, 40, 45 and 60 km/h), those of them this run has; the cleat stage's other speeds
    // are for the waterfall. The full model runs them again, with the static and envelopment
    // rigs, at the reference's finer belt (`compare::REFERENCE_SEGMENTS`), as `ringtire
    // compare` does.
    let judged: Vec<f64> = compare::SPEEDS_KMH
        .iter()
        .copied()
        .filter(|v| fcl.iter().any(|r| (r.speed * 3.6 - v).abs() < 1e-6))
        .collect();
    pb.set_length(cfg.sizes.len() as u64 + 3);
    pb.set_message(format!(
        "compare: full model at {} segments",
        compare::REFERENCE_SEGMENTS
    ));
    let runs = compare::full_runs(
        &tire,
        compare::REFERENCE_SEGMENTS,
        &judged,
        crate::full::Surface::Flat,
        || pb.inc(1),
    )?;
    let reference = runs.reference();
    let mut all = Vec::new();
    for &(n, m) in &cfg.sizes {
        pb.set_message(format!("compare {n}:{m}"));
        all.push(compare::size_agreement(&tire, &reference, n, m, 10_000.0)?);
        pb.inc(1);
    }
    // The runs the checks judge, at 30 km/h, drawn beside them (the cleat stage's figures show
    // the full model at its default belt).
    let at30 = |r: &&CleatRun| (r.speed * 3.6 - 30.0).abs() < 1e-6;
    let pair = all.iter().find(|a| a.size == DEFAULT_SIZE).and_then(|a| {
        Some((
            runs.cleat.iter().find(at30)?,
            a.cleat_runs.iter().find(at30)?,
        ))
    });
    let drawn = pair.is_some();
    if let Some((f, r)) = pair {
        figures::compare_figures(ctx, &tire, f, r, runs.segments)?;
    }
    let t = THRESHOLDS;
    let mut checks = Checks::new("compare");
    for a in &all {
        let (n, m) = a.size;
        let def = a.size == DEFAULT_SIZE;
        let fig = |f: &'static str| if def && drawn { f } else { "compare-table" };
        let model = &format!("reduced vs full ({} segments)", compare::REFERENCE_SEGMENTS);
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
            fig(figures::COMPARE_FZ_FIGURE),
            "largest cleat NRMSE of Fz at 20, 30, 40, 45, 60 km/h (those run)",
            "%",
            100.0 * a.cleat_max(|c| c.nrmse_fz),
            100.0 * t.nrmse,
        );
        add(
            "nrmse_fx_percent",
            fig(figures::COMPARE_FX_FIGURE),
            "largest cleat NRMSE of Fx at 20, 30, 40, 45, 60 km/h (those run)",
            "%",
            100.0 * a.cleat_max(|c| c.nrmse_fx),
            100.0 * t.nrmse,
        );
        add(
            "peak_hz",
            fig(figures::COMPARE_SPECTRA_FIGURE),
            "largest distance of the full model's two main Fz and Fx peaks to the reduced model's nearest resonance of at least 15 % of its largest peak, at 20, 30, 40, 45, 60 km/h (those run)",
            "Hz",
            a.cleat_max(|c| c.peak_hz),
            t.peak_hz,
        );
        add(
            "peak_force_percent",
            fig(figures::COMPARE_FZ_FIGURE),
            "largest relative difference of the force excursions, at 20, 30, 40, 45, 60 km/h (those run)",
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
            "cleat": a.cleat.iter().map(compare::CleatAgreement::json).collect::<Vec<_>>(),
            "within_thresholds": a.within()})).collect::<Vec<_>>()),
    );
    ctx.compare_sizes = all;
    ctx.checks.extend(checks.rows);
    Ok(())
}
