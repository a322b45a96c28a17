//! Stage 4: quasistatic envelopment at the preloads, both models (Figs. 10, 11).

use super::*;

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
            for (j, e) in curves.iter().enumerate() {
                let y: Vec<f64> = if k == 0 {
                    e.fz.clone()
                } else {
                    e.smoothed_ratio(3e-3)
                };
                s.push(
                    Series::new(
                        format!("{:.0} N, {name}", e.preload),
                        e.x.iter().map(|x| x * 1e3).zip(y).collect(),
                        style,
                    )
                    .with_color(j),
                );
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
    crate::output_file::write_text(&ctx.path(csv), &text)?;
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
    ctx.checks.extend(checks.rows);
    Ok(())
}
