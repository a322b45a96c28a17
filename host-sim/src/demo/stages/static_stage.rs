//! Stage 3: static load against deflection, both models.

use super::*;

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
    let fsweep = static_rig::sweep(&mut full, cfg.static_step, cfg.static_max_load)?;
    pb.inc(1);
    let fs = static_rig::at_preload(&mut full, PRELOAD)?;
    pb.inc(1);
    let mut su = reduced_setup(&tire)?;
    let rsweep = red::sweep(&mut su, cfg.static_step, cfg.static_max_load)?;
    let rs = red::at_preload(&mut su, PRELOAD)?;
    pb.inc(1);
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
    crate::output_file::write_text(&ctx.path(csv), &text)?;
    ctx.csv.push(csv.into());
    pb.inc(1);
    let at = |a: &static_rig::AtPreload| json!({"load_n": a.load, "deflection_m": a.deflection, "stiffness_n_m": a.stiffness, "contact_length_m": a.contact_length, "footprint_stiffness_n_m": a.footprint_stiffness});
    ctx.metrics.insert(
        "static".into(),
        json!({"full": at(&fs), "reduced": at(&rs)}),
    );
    Ok(())
}
