//! Stage 5: the cleat runs, both models (Figs. 13-18).

use super::*;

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
