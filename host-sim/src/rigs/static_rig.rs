//! `ringtire static`: vertical load against deflection on a flat road, under displacement
//! control, with the vertical stiffness and contact length at a preload.

use super::settle;
use crate::cli::StaticArgs;
use crate::error::{Error, Result};
use crate::full::{FullModel, ModelOptions, Road};
use crate::output::{Out, Table};
use crate::plot::{self, Chart, Series, Style};
use crate::units::{self, Dimension};
use serde_json::json;

/// One settled point of the sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticPoint {
    /// Deflection, m.
    pub deflection: f64,
    /// Vertical force the tire applies to the wheel, N.
    pub fz: f64,
    /// Contact length, m.
    pub contact_length: f64,
    /// Footprint shear stiffness (tread elements in stick), N/m.
    pub footprint_stiffness: f64,
    /// The reduced model's settled contact reaches an end of its footprint window
    /// ([`ringtire::reduced::Flags::WINDOW_EDGE`]); always false for the full model.
    pub window_edge: bool,
}

/// The result at the preload.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AtPreload {
    /// Load, N.
    pub load: f64,
    /// Deflection, m.
    pub deflection: f64,
    /// Vertical stiffness dFz/dd, N/m.
    pub stiffness: f64,
    /// Contact length, m.
    pub contact_length: f64,
    /// Footprint shear stiffness, N/m.
    pub footprint_stiffness: f64,
}

/// Half-width of the central difference of the vertical stiffness, m.
pub const STIFFNESS_STEP: f64 = 2e-3;

/// Sweeps the deflection in steps of `step` until the load exceeds `max_load`.
///
/// # Errors
/// Divergence, or a load beyond what the structure can carry.
pub fn sweep(model: &mut FullModel, step: f64, max_load: f64) -> Result<Vec<StaticPoint>> {
    let road = Road::flat();
    let mut s = model.initial_state([0.0, model.params.unloaded_radius], [0.0, 0.0], 0.0);
    let dmax = 0.8 * settle::max_deflection(model);
    let mut pts = Vec::new();
    let mut d = step;
    let pb = super::progress((dmax / step).ceil() as u64, "static");
    loop {
        if d > dmax {
            pb.finish_and_clear();
            return Err(Error::Model(format!(
                "impossible load: {max_load:.0} N is not reached within {:.0} mm of deflection (80 % of the tread plus the sidewall)",
                dmax * 1e3
            )));
        }
        let o = settle::at_deflection(model, &mut s, &road, d)?;
        pts.push(StaticPoint {
            deflection: d,
            fz: o.fz,
            contact_length: o.contact_length,
            footprint_stiffness: o.stick_shear_stiffness,
            window_edge: false,
        });
        pb.inc(1);
        if o.fz >= max_load {
            break;
        }
        d += step;
    }
    pb.finish_and_clear();
    Ok(pts)
}

/// Settles at the preload, and takes the stiffness from two settled points 2 mm either side
/// (wide enough to average over the tread elements entering the footprint).
///
/// # Errors
/// As [`settle::preload`].
pub fn at_preload(model: &mut FullModel, preload: f64) -> Result<AtPreload> {
    let road = Road::flat();
    let (mut s, d, o) = settle::preload(model, &road, preload)?;
    let h = STIFFNESS_STEP;
    let lo = settle::at_deflection(model, &mut s, &road, d - h)?;
    let hi = settle::at_deflection(model, &mut s, &road, d + h)?;
    Ok(AtPreload {
        load: o.fz,
        deflection: d,
        stiffness: (hi.fz - lo.fz) / (2.0 * h),
        contact_length: o.contact_length,
        footprint_stiffness: o.stick_shear_stiffness,
    })
}

/// Runs `ringtire static`.
///
/// # Errors
/// Setup errors, an impossible load, divergence, or a write error.
pub fn run(args: &StaticArgs) -> Result<()> {
    let out = Out {
        json: args.rig.common.json,
    };
    let step = units::parse_or_si(&args.step, Dimension::Length)
        .map_err(|e| Error::option("--step", e))?;
    if !(step.is_finite() && step > 0.0) {
        return Err(Error::option("--step", "must be > 0"));
    }
    if !(args.max_load.is_finite() && args.max_load > 0.0) {
        return Err(Error::option("--max-load", "must be > 0"));
    }
    let reduced = args.rig.model == crate::cli::ModelArg::Reduced;
    let (tire_name, pts, p, force, header) = if reduced {
        let mut su = super::reduced::setup(&args.rig)?;
        let (n, m) = su.model.size();
        out.human(&format!(
            "static rig, {} ({}): reduced model, N = {n}, M = {m}, {} Hz; displacement control on a flat road, each point settled",
            su.tire.name, su.tire.file, args.rig.rate_hz
        ));
        if args.force_control {
            out.warn("--force-control is implemented for the full model only");
        }
        let pts = super::reduced::sweep(&mut su, step, args.max_load)?;
        let p = super::reduced::at_preload(&mut su, args.preload)?;
        (
            su.tire.name.clone(),
            pts,
            p,
            None,
            json!({"model": "reduced", "n": n, "m": m, "rate_hz": args.rig.rate_hz}),
        )
    } else {
        let mut rig = super::setup(&args.rig, ModelOptions::default())?;
        let model = &mut rig.model;
        out.human(&format!(
            "static rig, {} ({}): full model, N_s = {}, dt = {:.1} us; displacement control on a flat road, each point settled",
            rig.tire.name, rig.tire.file, model.params.segments, model.dt() * 1e6
        ));
        let pts = sweep(model, step, args.max_load)?;
        let p = at_preload(model, args.preload)?;
        let force = if args.force_control {
            let (_, d, o) = settle::preload_force_control(model, &Road::flat(), args.preload)?;
            out.human(&format!(
                "force control: {:.0} N settles at a deflection of {:.2} mm (displacement control: {:.2} mm)",
                o.fz,
                d * 1e3,
                p.deflection * 1e3
            ));
            Some(json!({"fz_n": o.fz, "deflection_m": d}))
        } else {
            None
        };
        let header =
            json!({"model": "full", "segments": model.params.segments, "dt_s": model.dt()});
        (rig.tire.name.clone(), pts, p, force, header)
    };
    let label = if reduced {
        "reduced model"
    } else {
        "full model"
    };
    let mut t = Table::new(&[
        "deflection (mm)",
        "Fz (N)",
        "contact length (mm)",
        "KFP (N/m)",
    ]);
    for q in &pts {
        t.row(vec![
            format!("{:.1}", q.deflection * 1e3),
            format!("{:.0}", q.fz),
            format!("{:.1}", q.contact_length * 1e3),
            format!("{:.3e}", q.footprint_stiffness),
        ]);
    }
    out.human(&t.render());
    let mut window_edge = super::WindowEdge::default();
    for q in &pts {
        window_edge.count(q.window_edge, q.deflection);
    }
    if let Some(w) = window_edge.warning("load-deflection sweep", "settled point", |d| {
        format!("at {:.1} mm of deflection", d * 1e3)
    }) {
        out.warn(&w);
    }
    out.human(&format!(
        "at {:.0} N: deflection {:.2} mm, vertical stiffness {:.1} kN/m, contact length {:.1} mm, footprint shear stiffness KFP {:.3e} N/m",
        p.load,
        p.deflection * 1e3,
        p.stiffness / 1e3,
        p.contact_length * 1e3,
        p.footprint_stiffness
    ));
    let mut doc = header;
    let body = json!({
        "force_control": force,
        "tire": tire_name,
        "sweep": pts.iter().map(|q| json!({
            "deflection_m": q.deflection, "fz_n": q.fz, "contact_length_m": q.contact_length, "footprint_stiffness_n_m": q.footprint_stiffness,
            "window_edge": q.window_edge,
        })).collect::<Vec<_>>(),
        "preload": {
            "fz_n": p.load, "deflection_m": p.deflection, "vertical_stiffness_n_m": p.stiffness,
            "contact_length_m": p.contact_length, "footprint_stiffness_n_m": p.footprint_stiffness,
        },
    });
    if let (Some(o), Some(b)) = (doc.as_object_mut(), body.as_object()) {
        o.extend(b.clone());
    }
    out.json(&doc);
    if let Some(path) = &args.rig.csv {
        let mut h = super::History::new(&["deflection_m", "contact_length_m"]);
        for q in &pts {
            h.rows
                .push(vec![0.0, 0.0, q.fz, 0.0, q.deflection, q.contact_length]);
        }
        super::write_csv(
            path,
            "static (settled points; time_s is 0)",
            &[("static".into(), &h)],
        )?;
    }
    if let Some(path) = &args.rig.common.plot {
        plot::line_chart(
            path,
            &Chart {
                title: format!("Static load-deflection, {tire_name} ({label})"),
                x_label: "deflection (mm)".into(),
                y_label: "vertical force Fz (N)".into(),
                series: vec![Series::new(
                    format!("{label}, {:.0} kN/m at {:.0} N", p.stiffness / 1e3, p.load),
                    pts.iter().map(|q| (q.deflection * 1e3, q.fz)).collect(),
                    Style::LineMarkers,
                )],
            },
        )?;
    }
    Ok(())
}
