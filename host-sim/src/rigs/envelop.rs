//! `ringtire envelop`: quasistatic cleat envelopment (SAE J2731 style; the paper's Figs. 10-12).
//!
//! For each preload the spindle height is found under displacement control on a flat road;
//! then the spindle moves forward slowly at that height, the wheel spinning freely, over a
//! square cleat. Relaxation damping (mass-proportional, on the belt's motion relative to the
//! rim's rigid motion) keeps the run quasistatic.

use super::settle::{self, RELAX};
use crate::cli::EnvelopArgs;
use crate::error::{Error, Result};
use crate::full::{
    Cleat, CleatShape, Control, FullModel, ModelOptions, Road, Spin, Spindle, Surface,
};
use crate::output::{Out, Table};
use crate::plot::{self, Chart, Series, Style};
use crate::units::{self, Dimension};
use serde_json::json;

/// Distance from the cleat at which the run starts and ends, m.
const APPROACH: f64 = 0.25;
/// Output resolution along the road, m.
const BIN: f64 = 1e-3;

/// One preload's envelopment curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Envelopment {
    /// Target preload, N.
    pub preload: f64,
    /// Settled load before the cleat, N (the normalisation).
    pub fz0: f64,
    /// Deflection, m.
    pub deflection: f64,
    /// Position of the wheel centre relative to the cleat, m, one per bin.
    pub x: Vec<f64>,
    /// Vertical force, N, one per bin.
    pub fz: Vec<f64>,
    /// Longitudinal force, N, one per bin.
    pub fx: Vec<f64>,
    /// The reduced model's steps whose contact reached an end of its footprint window, with
    /// the wheel centre's position relative to the cleat (m, as `x`) at the first.
    pub window_edge: super::WindowEdge,
}

/// Summary figures of one curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvelopmentMetrics {
    /// Largest `Fz/Fz0`.
    pub peak_ratio: f64,
    /// `Fz/Fz0` with the cleat under the wheel centre (|x| < 2 mm).
    pub centre_ratio: f64,
    /// Whether the centre value is a local minimum below both flanking maxima (by > 0.5 %).
    pub centre_minimum: bool,
}

impl Envelopment {
    /// Normalised force `Fz/Fz0`.
    #[must_use]
    pub fn ratio(&self) -> Vec<f64> {
        self.fz.iter().map(|f| f / self.fz0).collect()
    }

    /// `Fz/Fz0` smoothed by a moving average of ±`half_width` (m): the tread elements'
    /// discreteness leaves a ripple of a few per cent.
    #[must_use]
    pub fn smoothed_ratio(&self, half_width: f64) -> Vec<f64> {
        let raw = self.ratio();
        let half = (half_width / BIN).round() as usize;
        (0..raw.len())
            .map(|i| {
                let (a, b) = (i.saturating_sub(half), (i + half + 1).min(raw.len()));
                raw[a..b].iter().sum::<f64>() / (b - a) as f64
            })
            .collect()
    }

    /// The summary figures, from the curve smoothed over ±3 mm.
    #[must_use]
    pub fn metrics(&self) -> EnvelopmentMetrics {
        let r = self.smoothed_ratio(3e-3);
        let peak_ratio = r.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let centre: Vec<f64> = self
            .x
            .iter()
            .zip(&r)
            .filter(|(x, _)| x.abs() < 2e-3)
            .map(|(_, v)| *v)
            .collect();
        let centre_ratio = centre.iter().sum::<f64>() / centre.len().max(1) as f64;
        let before = self
            .x
            .iter()
            .zip(&r)
            .filter(|(x, _)| **x < -2e-3)
            .map(|(_, v)| *v)
            .fold(f64::NEG_INFINITY, f64::max);
        let after = self
            .x
            .iter()
            .zip(&r)
            .filter(|(x, _)| **x > 2e-3)
            .map(|(_, v)| *v)
            .fold(f64::NEG_INFINITY, f64::max);
        EnvelopmentMetrics {
            peak_ratio,
            centre_ratio,
            centre_minimum: centre_ratio < before - 0.005 && centre_ratio < after - 0.005,
        }
    }
}

/// Runs one preload over a square cleat of side `h` at `speed` (m/s).
///
/// # Errors
/// An impossible preload, divergence, or bad options.
pub fn run_one(model: &mut FullModel, preload: f64, h: f64, speed: f64) -> Result<Envelopment> {
    let flat = Road::flat();
    let (mut s, deflection, o) = settle::preload(model, &flat, preload)?;
    let x0 = s.center[0];
    let xc = x0 + APPROACH;
    let road = Road {
        surface: Surface::Flat,
        cleat: Some(Cleat::new(
            &CleatShape::Rectangular {
                height: h,
                width: h,
            },
            xc,
        )?),
    };
    let re = model.params.unloaded_radius - deflection / 3.0;
    let omega = speed / re;
    s.roll_rigidly([speed, 0.0], omega);
    let ctl = Control {
        spindle: Spindle::Velocity([speed, 0.0]),
        spin: Spin::Free { torque: 0.0 },
        relax: RELAX,
    };
    let nbins = (2.0 * APPROACH / BIN).round() as usize;
    let mut x = Vec::with_capacity(nbins);
    let mut fz = Vec::with_capacity(nbins);
    let mut fx = Vec::with_capacity(nbins);
    let (mut sum_z, mut sum_x, mut count) = (0.0, 0.0, 0usize);
    let mut next = x0 + BIN;
    let pb = super::progress(nbins as u64, &format!("{preload:.0} N"));
    while s.center[0] < xc + APPROACH {
        let out = model.step(&mut s, &road, &ctl);
        sum_z += out.fz;
        sum_x += out.fx;
        count += 1;
        if s.center[0] >= next {
            if !s.is_finite() {
                pb.finish_and_clear();
                return Err(Error::Model(
                    "the full model diverged in the envelopment run: reduce --dt".into(),
                ));
            }
            x.push(s.center[0] - 0.5 * BIN - xc);
            fz.push(sum_z / count as f64);
            fx.push(sum_x / count as f64);
            sum_z = 0.0;
            sum_x = 0.0;
            count = 0;
            next += BIN;
            pb.inc(1);
        }
    }
    pb.finish_and_clear();
    Ok(Envelopment {
        preload,
        fz0: o.fz,
        deflection,
        x,
        fz,
        fx,
        window_edge: super::WindowEdge::default(),
    })
}

/// Runs `ringtire envelop`.
///
/// # Errors
/// Setup errors, an impossible preload, divergence, a write error.
pub fn run(args: &EnvelopArgs) -> Result<()> {
    let out = Out {
        json: args.rig.common.json,
    };
    let h = units::parse_or_si(&args.cleat, Dimension::Length)
        .map_err(|e| Error::option("--cleat", e))?;
    if !(h.is_finite() && h > 0.0) {
        return Err(Error::option("--cleat", "must be > 0"));
    }
    if !(args.speed.is_finite() && args.speed > 0.0 && args.speed <= 5.0) {
        return Err(Error::option(
            "--speed",
            "must be in (0, 5] m/s for a quasistatic run",
        ));
    }
    if args.preloads.is_empty() || args.preloads.iter().any(|p| !(p.is_finite() && *p > 0.0)) {
        return Err(Error::option("--preloads", "give one or more loads > 0 N"));
    }
    let mut curves = Vec::new();
    let tire_name = if args.rig.model == crate::cli::ModelArg::Reduced {
        let mut su = super::reduced::setup(&args.rig)?;
        let (n, m) = su.model.size();
        out.human(&format!(
            "envelop rig, {} ({}): reduced model, N = {n}, M = {m}, {} Hz; {} mm square cleat at {} m/s, spindle height fixed at each preload, wheel free",
            su.tire.name, su.tire.file, args.rig.rate_hz, h * 1e3, args.speed
        ));
        for &p in &args.preloads {
            curves.push(super::reduced::envelop_one(&mut su, p, h, args.speed)?);
        }
        su.tire.name.clone()
    } else {
        let mut rig = super::setup(&args.rig, ModelOptions::default())?;
        out.human(&format!(
            "envelop rig, {} ({}): full model, N_s = {}, dt = {:.1} us; {} mm square cleat at {} m/s, spindle height fixed at each preload, wheel free",
            rig.tire.name, rig.tire.file, rig.model.params.segments, rig.model.dt() * 1e6, h * 1e3, args.speed
        ));
        for &p in &args.preloads {
            curves.push(run_one(&mut rig.model, p, h, args.speed)?);
        }
        rig.tire.name.clone()
    };
    let mut t = Table::new(&[
        "preload (N)",
        "deflection (mm)",
        "peak Fz (N)",
        "peak ratio",
        "ratio at centre",
        "local minimum at centre",
    ]);
    let mut js = Vec::new();
    for c in &curves {
        let m = c.metrics();
        t.row(vec![
            format!("{:.0}", c.preload),
            format!("{:.1}", c.deflection * 1e3),
            format!("{:.0}", m.peak_ratio * c.fz0),
            format!("{:.3}", m.peak_ratio),
            format!("{:.3}", m.centre_ratio),
            if m.centre_minimum { "yes" } else { "no" }.into(),
        ]);
        js.push(json!({
            "preload_n": c.preload, "fz0_n": c.fz0, "deflection_m": c.deflection,
            "peak_ratio": m.peak_ratio, "centre_ratio": m.centre_ratio, "centre_minimum": m.centre_minimum,
            "x_m": c.x, "fz_n": c.fz, "fx_n": c.fx,
            "window_edge_steps": c.window_edge.steps, "window_edge_first_x_m": c.window_edge.first,
        }));
    }
    out.human(&t.render());
    for c in &curves {
        let what = format!("{:.0} N", c.preload);
        if let Some(w) = c.window_edge.warning(&what, "step", |x| {
            format!("with the wheel centre at {:+.0} mm from the cleat", x * 1e3)
        }) {
            out.warn(&w);
        }
    }
    out.human("paper (Figs. 10, 11): above 180 % at 2670 N; a local minimum with the cleat at the centre from 6230 N; near 100 % at high load");
    out.json(&json!({ "tire": tire_name, "cleat_m": h, "speed_m_s": args.speed, "preloads": js }));
    if let Some(path) = &args.rig.csv {
        let hs: Vec<super::History> = curves
            .iter()
            .map(|c| {
                let mut hh = super::History::new(&["x_wheel_minus_cleat_m", "fz_over_preload"]);
                hh.rows =
                    c.x.iter()
                        .zip(&c.fz)
                        .zip(&c.fx)
                        .map(|((x, z), fx)| {
                            vec![(x + APPROACH) / args.speed, *fx, *z, 0.0, *x, z / c.fz0]
                        })
                        .collect();
                hh
            })
            .collect();
        let runs: Vec<(String, &super::History)> = curves
            .iter()
            .zip(&hs)
            .map(|(c, hh)| (format!("{:.0}", c.preload), hh))
            .collect();
        super::write_csv(path, "envelop", &runs)?;
    }
    if let Some(path) = &args.rig.common.plot {
        let series = curves
            .iter()
            .map(|c| {
                Series::new(
                    format!("{:.0} N", c.preload),
                    c.x.iter()
                        .zip(c.ratio())
                        .map(|(x, r)| (x * 1e3, r))
                        .collect(),
                    Style::Line,
                )
            })
            .collect();
        plot::line_chart(
            path,
            &Chart {
                title: format!(
                    "Quasistatic envelopment of a {} mm cleat, {} (Fig. 11)",
                    h * 1e3,
                    tire_name
                ),
                x_label: "wheel centre minus cleat position (mm)".into(),
                y_label: "Fz / preload (-)".into(),
                series,
            },
        )?;
        let series = curves
            .iter()
            .map(|c| {
                Series::new(
                    format!("{:.0} N", c.preload),
                    c.x.iter().zip(&c.fz).map(|(x, f)| (x * 1e3, *f)).collect(),
                    Style::Line,
                )
            })
            .collect();
        plot::line_chart(
            &sibling(path, "-force"),
            &Chart {
                title: format!(
                    "Quasistatic envelopment of a {} mm cleat, {} (Fig. 10)",
                    h * 1e3,
                    tire_name
                ),
                x_label: "wheel centre minus cleat position (mm)".into(),
                y_label: "vertical force Fz (N)".into(),
                series,
            },
        )?;
    }
    Ok(())
}

/// `dir/name.svg` → `dir/name<suffix>.svg`.
#[must_use]
pub fn sibling(path: &std::path::Path, suffix: &str) -> std::path::PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = path
        .extension()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "svg".into());
    path.with_file_name(format!("{stem}{suffix}.{ext}"))
}
