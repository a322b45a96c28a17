//! `ringtire cleat`: the dynamic cleat test (SAE J2730 style; the paper's Figs. 13-18).
//!
//! The spindle is held at the loaded height of the preload; the wheel rolls freely over a
//! cleat at constant speed (on a flat road the spindle moves forward; on a drum it stays and
//! the drum turns). After a run-in on the smooth road the cleat passes; the spindle forces over
//! the passage, their spectra and dominant peaks are reported.

use super::envelop::sibling;
use super::settle;
use crate::cli::{CleatArgs, CleatProfileArg};
use crate::error::{Error, Result};
use crate::full::{
    Cleat, CleatShape, Control, FullModel, FullParams, ModelOptions, Road, Spin, Spindle, State,
    Surface,
};
use crate::output::{Out, Table};
use crate::plot::{self, Chart, Series, Style};
use crate::signal::{self, Peak, Rotation, Window};
use crate::tire_file::TireFile;
use crate::units::{self, Dimension};
use ringtire::rigid_ring::RigidRing;
use serde_json::{Value, json};

/// Run-in recorded before the cleat reaches the wheel centre, s.
pub const RUN_IN: f64 = 0.4;
/// Rolling before the cleat reaches the wheel centre, s, of which the last [`RUN_IN`] is
/// recorded. The start from the settled standing tire rings (the lightly damped 26 Hz fore-aft
/// mode: Fx varies by 260 N, as a standard deviation, over the first 0.1 s at 20 km/h, and still
/// by 23 N 0.2 s before the cleat with a 0.4 s run-in); after 1 s it has died away (below
/// 0.1 N), and the cleat meets a steadily rolling tire.
pub const LEAD: f64 = 1.0;
/// Record kept after the cleat passes the centre, s.
pub const AFTER: f64 = 0.5;
/// Window of the spectra: from this long before the cleat is under the centre, s.
const BEFORE: f64 = 0.1;
/// Output sample interval, s.
const SAMPLE: f64 = 1e-4;

/// A band-passed orbit: `(Fx, Fz)` points, its direction and signed-area ratio.
pub type Orbit = (Vec<(f64, f64)>, Rotation, f64);

/// One cleat run.
#[derive(Clone, Debug, PartialEq)]
pub struct CleatRun {
    /// Speed, m/s.
    pub speed: f64,
    /// Samples: time (s, 0 with the cleat under the wheel centre), fx, fz, my (N, N m),
    /// cleat position relative to the wheel centre (m), spin rate (rad/s).
    pub samples: Vec<[f64; 6]>,
    /// Mean Fx and Fz before the cleat, N.
    pub steady: [f64; 2],
    /// Effective rolling radius before the cleat, m.
    pub rolling_radius: f64,
    /// The reduced model's steps whose contact reached an end of its footprint window, with
    /// the first one's time (s, as `samples`); over the whole run, run-in included.
    pub window_edge: super::WindowEdge,
}

/// The spectral analysis of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct CleatAnalysis {
    /// Fz spectrum over the passage window (mean removed).
    pub fz_spectrum: signal::Spectrum,
    /// Fx spectrum.
    pub fx_spectrum: signal::Spectrum,
    /// The dominant Fz peaks in 15-150 Hz ([`resonances`] of at least [`DOMINANT_RELATIVE`]
    /// of the largest), largest first.
    pub fz_peaks: Vec<Peak>,
    /// The dominant Fx peaks in 15-150 Hz, as `fz_peaks`.
    pub fx_peaks: Vec<Peak>,
    /// Peak-to-peak and extremes over the passage: [fz_max, fz_min, fx_max, fx_min], N.
    pub extremes: [f64; 4],
}

/// Everything a cleat test needs, prepared once: the settled preload state and its height.
pub struct Prepared {
    /// Settled, rim held, on the road's base surface.
    pub state: State,
    /// Deflection, m.
    pub deflection: f64,
    /// Footprint shear stiffness in the static state, N/m.
    pub footprint_stiffness: f64,
    /// Load, N.
    pub load: f64,
}

/// Settles the preload on the chosen surface.
///
/// # Errors
/// An impossible preload or divergence.
pub fn prepare(model: &mut FullModel, surface: Surface, preload: f64) -> Result<Prepared> {
    let road = Road {
        surface: match surface {
            Surface::Drum { radius, .. } => Surface::Drum {
                radius,
                angular_velocity: 0.0,
            },
            Surface::Flat => Surface::Flat,
        },
        cleat: None,
    };
    let (state, deflection, o) = settle::preload(model, &road, preload)?;
    Ok(Prepared {
        state,
        deflection,
        footprint_stiffness: o.stick_shear_stiffness,
        load: o.fz,
    })
}

/// A raised-cosine dip of the spindle below its height, the kick the dip-response studies give
/// it (the `footprint_response` example, the `spindle_kick` test): `depth·(1 − cos(2πt/T))/2`
/// at `t` (s) from its start for `0 <= t <= T = duration`, m (positive down), and its rate,
/// m/s; zero before and after.
#[must_use]
pub fn raised_cosine_dip(t: f64, depth: f64, duration: f64) -> (f64, f64) {
    if (0.0..=duration).contains(&t) {
        let w = std::f64::consts::TAU / duration;
        (
            0.5 * depth * (1.0 - (w * t).cos()),
            0.5 * depth * w * (w * t).sin(),
        )
    } else {
        (0.0, 0.0)
    }
}

/// A frictionless full model of `tire` at `segments` belt segments, standing (rim held, no
/// spin) under `preload` (N) on the flat road, and the unloaded circle at the same rim
/// position and spin angle: the two states the dip-response studies linearise about
/// (`full::linear`, the `footprint_response` example, the `spindle_kick` test).
///
/// # Errors
/// A bad tire file, an impossible preload or divergence.
pub fn frictionless_standing(
    tire: &TireFile,
    segments: usize,
    preload: f64,
) -> Result<(FullModel, State, State)> {
    let params = FullParams::from_tire(tire, segments)?;
    let opts = ModelOptions {
        friction: false,
        ..ModelOptions::default()
    };
    let mut model = FullModel::new(params, opts)?;
    let loaded = prepare(&mut model, Surface::Flat, preload)?.state;
    let mut circle = model.initial_state(loaded.center, [0.0, 0.0], 0.0);
    circle.theta = loaded.theta;
    Ok((model, loaded, circle))
}

/// Runs one speed (m/s) over the cleat.
///
/// # Errors
/// Divergence.
pub fn run_speed(
    model: &mut FullModel,
    prep: &Prepared,
    surface: Surface,
    shape: &CleatShape,
    speed: f64,
) -> Result<CleatRun> {
    let mut s = prep.state.clone();
    let re = model.params.unloaded_radius - prep.deflection / 3.0;
    let omega = speed / re;
    let x0 = s.center[0];
    let distance = speed * LEAD;
    let (surface, spindle, cleat_pos) = match surface {
        Surface::Flat => (
            Surface::Flat,
            Spindle::Velocity([speed, 0.0]),
            x0 + distance,
        ),
        Surface::Drum { radius, .. } => (
            Surface::Drum {
                radius,
                angular_velocity: speed / radius,
            },
            Spindle::Fixed,
            distance,
        ),
    };
    let road = Road {
        surface,
        cleat: Some(Cleat::new(shape, cleat_pos)?),
    };
    let cv = if matches!(spindle, Spindle::Velocity(_)) {
        [speed, 0.0]
    } else {
        [0.0, 0.0]
    };
    s.roll_rigidly(cv, omega);
    s.t = 0.0;
    let ctl = Control {
        spindle,
        spin: Spin::Free { torque: 0.0 },
        relax: 0.0,
    };
    let dt = model.dt();
    let every = ((SAMPLE / dt).round() as usize).max(1);
    let total = LEAD + AFTER;
    let n = (total / (dt * every as f64)).round() as usize;
    let mut samples = Vec::with_capacity(n);
    let (mut sx, mut sz, mut sw, mut cnt) = (0.0, 0.0, 0.0, 0usize);
    for k in 0..n {
        let mut o = Default::default();
        for _ in 0..every {
            o = model.step(&mut s, &road, &ctl);
        }
        if k % 500 == 0 && !s.is_finite() {
            return Err(Error::Model(format!(
                "the full model diverged in the cleat run at {:.1} km/h: reduce --dt",
                speed * 3.6
            )));
        }
        let crate::full::Output { fx, fz, my, .. } = o;
        let t = s.t - LEAD;
        let rel = match surface {
            Surface::Flat => cleat_pos - s.center[0],
            Surface::Drum {
                radius,
                angular_velocity,
            } => cleat_pos - radius * angular_velocity * s.t,
        };
        if (-2.0 * BEFORE..-BEFORE).contains(&t) {
            sx += fx;
            sz += fz;
            sw += s.omega;
            cnt += 1;
        }
        if t > -RUN_IN - 0.5 * SAMPLE {
            samples.push([t, fx, fz, my, rel, s.omega]);
        }
    }
    let c = cnt.max(1) as f64;
    Ok(CleatRun {
        speed,
        samples,
        steady: [sx / c, sz / c],
        rolling_radius: speed / (sw / c),
        window_edge: super::WindowEdge::default(),
    })
}

impl CleatRun {
    /// Spectra and peaks over the passage window `[−BEFORE, AFTER]` s around the cleat at the
    /// wheel centre. Rectangular window (the response is a decaying transient), zero-padded.
    #[must_use]
    pub fn analyse(&self) -> CleatAnalysis {
        let win: Vec<&[f64; 6]> = self
            .samples
            .iter()
            .filter(|r| r[0] >= -BEFORE && r[0] <= AFTER)
            .collect();
        let fx: Vec<f64> = win.iter().map(|r| r[1]).collect();
        let fz: Vec<f64> = win.iter().map(|r| r[2]).collect();
        let dt = if win.len() > 1 {
            win[1][0] - win[0][0]
        } else {
            SAMPLE
        };
        let fz_spectrum = signal::amplitude_spectrum(&fz, dt, Window::Rectangular, Some(1 << 16));
        let fx_spectrum = signal::amplitude_spectrum(&fx, dt, Window::Rectangular, Some(1 << 16));
        let fz_peaks = resonances(&fz_spectrum, DOMINANT_RELATIVE, DOMINANT_MAX);
        let fx_peaks = resonances(&fx_spectrum, DOMINANT_RELATIVE, DOMINANT_MAX);
        let mx = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let mn = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
        CleatAnalysis {
            extremes: [mx(&fz), mn(&fz), mx(&fx), mn(&fx)],
            fz_spectrum,
            fx_spectrum,
            fz_peaks,
            fx_peaks,
        }
    }

    /// The band-passed Fx-Fz orbit over the passage window and its direction.
    ///
    /// # Errors
    /// Bad band edges.
    pub fn orbit(&self, lo: f64, hi: f64) -> Result<Orbit> {
        let win: Vec<&[f64; 6]> = self
            .samples
            .iter()
            .filter(|r| r[0] >= -BEFORE && r[0] <= AFTER)
            .collect();
        let dt = if win.len() > 1 {
            win[1][0] - win[0][0]
        } else {
            SAMPLE
        };
        let fx: Vec<f64> = win.iter().map(|r| r[1]).collect();
        let fz: Vec<f64> = win.iter().map(|r| r[2]).collect();
        let bx = signal::bandpass(&fx, dt, lo, hi, 4).map_err(|e| Error::option("--orbit", e))?;
        let bz = signal::bandpass(&fz, dt, lo, hi, 4).map_err(|e| Error::option("--orbit", e))?;
        // Skip the first 10 ms of the window, before the cleat touches.
        let start = (0.05 / dt) as usize;
        let (rot, ratio) =
            signal::orbit_rotation(&bx[start.min(bx.len())..], &bz[start.min(bz.len())..]);
        Ok((bx.into_iter().zip(bz).collect(), rot, ratio))
    }
}

/// Half-width of the neighbourhood a resonance peak must stand out of, Hz.
pub const PROMINENCE_HZ: f64 = 6.0;
/// How far above the lower of its two neighbourhood minima a resonance peak must rise.
pub const PROMINENCE_RATIO: f64 = 1.5;

/// A dominant peak of a cleat spectrum is at least this fraction of the largest peak between
/// 15 and 150 Hz ([`CleatAnalysis::fz_peaks`], [`CleatAnalysis::fx_peaks`]).
pub const DOMINANT_RELATIVE: f64 = 0.3;
/// At most this many dominant peaks per spectrum.
const DOMINANT_MAX: usize = 5;

/// The resonances of `sp` between 15 and 150 Hz, largest first, at most `max`: its local
/// maxima of at least `min_relative` times the largest one that rise at least
/// [`PROMINENCE_RATIO`] above the smallest amplitude within ±[`PROMINENCE_HZ`] on each side
/// (the higher of the two minima), so resonances and not the ripple of the broad
/// low-frequency pulse of the passage. Every local maximum is tested, so that the ripple's
/// many small maxima cannot crowd a resonance out of the candidates (they did, at 45 km/h,
/// for the reduced model's 69.4 Hz Fz resonance, the ninth largest maximum).
#[must_use]
pub fn resonances(sp: &signal::Spectrum, min_relative: f64, max: usize) -> Vec<Peak> {
    prominent(
        sp,
        signal::find_peaks(sp, 15.0, 150.0, usize::MAX, min_relative),
        max,
    )
}

/// Keeps the peaks that rise at least [`PROMINENCE_RATIO`] above the smallest amplitude within
/// ±[`PROMINENCE_HZ`] on each side (the higher of the two minima). At most `max`, largest first.
fn prominent(sp: &signal::Spectrum, peaks: Vec<Peak>, max: usize) -> Vec<Peak> {
    let side_min = |lo: f64, hi: f64| {
        sp.frequency_hz
            .iter()
            .zip(&sp.amplitude)
            .filter(|(f, _)| **f >= lo && **f <= hi)
            .map(|(_, a)| *a)
            .fold(f64::INFINITY, f64::min)
    };
    peaks
        .into_iter()
        .filter(|p| {
            let left = side_min(p.frequency_hz - PROMINENCE_HZ, p.frequency_hz);
            let right = side_min(p.frequency_hz, p.frequency_hz + PROMINENCE_HZ);
            p.amplitude >= PROMINENCE_RATIO * left.max(right)
        })
        .take(max)
        .collect()
}

fn peaks_json(p: &[Peak]) -> Value {
    json!(
        p.iter()
            .map(|k| json!({"frequency_hz": k.frequency_hz, "amplitude_n": k.amplitude}))
            .collect::<Vec<_>>()
    )
}

fn peaks_text(p: &[Peak]) -> String {
    p.iter()
        .map(|k| format!("{:.1} Hz ({:.0} N)", k.frequency_hz, k.amplitude))
        .collect::<Vec<_>>()
        .join(", ")
}

fn parse_range(opt: &str, text: &str, parts: usize) -> Result<Vec<f64>> {
    let v: std::result::Result<Vec<f64>, _> = text
        .split(':')
        .map(str::trim)
        .map(str::parse::<f64>)
        .collect();
    match v {
        Ok(v) if v.len() == parts && v.iter().all(|x| x.is_finite()) => Ok(v),
        _ => Err(Error::option(
            opt,
            format!("{text:?}: expected {parts} numbers separated by ':'"),
        )),
    }
}

/// The 3-DOF rigid-belt prediction (Eq. 22) with the model's own footprint stiffness and
/// wheel inertia: the lowest two fore/aft frequencies, Hz.
#[must_use]
pub fn rigid_belt_prediction(model: &FullModel, footprint_stiffness: f64) -> Option<[f64; 2]> {
    let p = &model.params;
    RigidRing {
        belt_mass: p.belt_mass,
        belt_radius: p.belt_radius,
        c_r: p.ring.c_r,
        c_t: p.ring.c_t,
        footprint_stiffness,
        wheel_inertia: p.wheel_inertia,
    }
    .modes()
    .ok()
    .map(|m| [m.frequencies_hz[0], m.frequencies_hz[1]])
}

/// The cleat shape from the options.
///
/// # Errors
/// Bad size or an unreadable CSV profile.
pub fn shape(args: &CleatArgs) -> Result<CleatShape> {
    if let Some(path) = &args.cleat_csv {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
            path: path.clone(),
            source,
        })?;
        let mut pts = Vec::new();
        let mut rdr = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        for (i, rec) in rdr.records().enumerate() {
            let rec = rec.map_err(|e| {
                Error::field(&path.display().to_string(), format!("row {}", i + 1), e)
            })?;
            let get = |k: usize| -> Result<f64> {
                rec.get(k)
                    .and_then(|v| v.trim().parse::<f64>().ok())
                    .ok_or_else(|| {
                        Error::field(
                            &path.display().to_string(),
                            format!("row {} column {}", i + 1, k + 1),
                            "not a number",
                        )
                    })
            };
            pts.push((get(0)?, get(1)?));
        }
        return Ok(CleatShape::Sampled(pts));
    }
    let size = units::parse_or_si(&args.cleat_size, Dimension::Length)
        .map_err(|e| Error::option("--cleat-size", e))?;
    Ok(match args.profile {
        CleatProfileArg::Semicircular => CleatShape::Semicircular { radius: size },
        CleatProfileArg::Rectangular => CleatShape::Rectangular {
            height: size,
            width: size,
        },
        CleatProfileArg::Trapezoidal => CleatShape::Trapezoidal {
            height: size,
            top_width: units::parse_or_si(&args.top_width, Dimension::Length)
                .map_err(|e| Error::option("--top-width", e))?,
            bottom_width: units::parse_or_si(&args.bottom_width, Dimension::Length)
                .map_err(|e| Error::option("--bottom-width", e))?,
        },
    })
}

/// The road from `--drum-radius`: a drum of that radius (at rest; the rig sets it turning), or
/// the flat road without it.
///
/// # Errors
/// A radius that is not a length above 0.5 m.
pub fn surface(drum_radius: Option<&str>) -> Result<Surface> {
    let Some(t) = drum_radius else {
        return Ok(Surface::Flat);
    };
    let r =
        units::parse_or_si(t, Dimension::Length).map_err(|e| Error::option("--drum-radius", e))?;
    if !(r.is_finite() && r > 0.5) {
        return Err(Error::option("--drum-radius", "must be > 0.5 m"));
    }
    Ok(Surface::Drum {
        radius: r,
        angular_velocity: 0.0,
    })
}

/// The road in words: "flat road" or "drum of radius R m".
#[must_use]
pub fn surface_text(surface: Surface) -> String {
    match surface {
        Surface::Flat => "flat road".to_owned(),
        Surface::Drum { radius, .. } => format!("drum of radius {radius} m"),
    }
}

/// Runs `ringtire cleat`.
///
/// # Errors
/// Setup errors, an impossible preload, divergence, bad options, a write error.
#[allow(clippy::too_many_lines)]
pub fn run(args: &CleatArgs) -> Result<()> {
    let out = Out {
        json: args.rig.common.json,
    };
    let speeds: Vec<f64> = match &args.sweep {
        Some(text) => {
            let v = parse_range("--sweep", text, 3)?;
            if !(v[0] > 0.0 && v[1] >= v[0] && v[2] > 0.0) {
                return Err(Error::option(
                    "--sweep",
                    "need 0 < START <= END and STEP > 0",
                ));
            }
            let n = ((v[1] - v[0]) / v[2]).floor() as usize + 1;
            (0..n).map(|i| v[0] + i as f64 * v[2]).collect()
        }
        None => vec![args.speed_kmh],
    };
    if speeds
        .iter()
        .any(|v| !(v.is_finite() && *v > 0.0 && *v <= 200.0))
    {
        return Err(Error::option("--speed-kmh", "must be in (0, 200] km/h"));
    }
    let orbit = args
        .orbit
        .as_deref()
        .map(|t| parse_range("--orbit", t, 2))
        .transpose()?;
    let surface = surface(args.drum_radius.as_deref())?;
    let shape = shape(args)?;
    let (tire_name, runs, header) = if args.rig.model == crate::cli::ModelArg::Reduced {
        let mut su = super::reduced::setup(&args.rig)?;
        let (n, m) = su.model.size();
        out.human(&format!(
            "cleat rig, {} ({}): reduced model, N = {n}, M = {m}, {} Hz; {:?} cleat, {}, spindle at the height of {:.0} N, wheel free",
            su.tire.name,
            su.tire.file,
            args.rig.rate_hz,
            shape,
            surface_text(surface),
            args.preload
        ));
        let mut runs = Vec::new();
        for &v in &speeds {
            runs.push(super::reduced::cleat_run_on(
                &mut su,
                surface,
                args.preload,
                &shape,
                v / 3.6,
            )?);
        }
        (
            su.tire.name.clone(),
            runs,
            json!({"model": "reduced", "n": n, "m": m, "rate_hz": args.rig.rate_hz}),
        )
    } else {
        let mut rig = super::setup(&args.rig, ModelOptions::default())?;
        let model = &mut rig.model;
        out.human(&format!(
            "cleat rig, {} ({}): full model, N_s = {}, dt = {:.1} us; {:?} cleat, {}, spindle at the height of {:.0} N, wheel free",
            rig.tire.name,
            rig.tire.file,
            model.params.segments,
            model.dt() * 1e6,
            shape,
            surface_text(surface),
            args.preload
        ));
        let prep = prepare(model, surface, args.preload)?;
        let rigid = rigid_belt_prediction(model, prep.footprint_stiffness);
        out.human(&format!(
            "preload {:.0} N at deflection {:.2} mm; footprint shear stiffness KFP = {:.3e} N/m, IW = {} kg m^2 -> 3-DOF rigid belt (Eq. 22): {}",
            prep.load,
            prep.deflection * 1e3,
            prep.footprint_stiffness,
            model.params.wheel_inertia,
            rigid.map_or("-".into(), |f| format!("{:.1} Hz and {:.1} Hz", f[0], f[1]))
        ));
        let pb = super::progress(speeds.len() as u64, "cleat");
        let mut runs = Vec::new();
        for &v in &speeds {
            pb.set_message(format!("{v:.0} km/h"));
            runs.push(run_speed(model, &prep, surface, &shape, v / 3.6)?);
            pb.inc(1);
        }
        pb.finish_and_clear();
        let header = json!({
            "model": "full",
            "segments": model.params.segments,
            "dt_s": model.dt(),
            "preload_n": prep.load,
            "deflection_m": prep.deflection,
            "footprint_stiffness_n_m": prep.footprint_stiffness,
            "wheel_inertia_kg_m2": model.params.wheel_inertia,
            "rigid_belt_hz": rigid,
        });
        (rig.tire.name.clone(), runs, header)
    };
    let mut t = Table::new(&[
        "speed (km/h)",
        "Fz peaks 15-150 Hz",
        "Fx peaks 15-150 Hz",
        "Fz max/min (N)",
        "Fx max/min (N)",
        "rolling radius (mm)",
    ]);
    let mut js = Vec::new();
    let mut analyses = Vec::new();
    for r in &runs {
        let a = r.analyse();
        t.row(vec![
            format!("{:.0}", r.speed * 3.6),
            peaks_text(&a.fz_peaks),
            peaks_text(&a.fx_peaks),
            format!("{:.0} / {:.0}", a.extremes[0], a.extremes[1]),
            format!("{:.0} / {:.0}", a.extremes[2], a.extremes[3]),
            format!("{:.1}", r.rolling_radius * 1e3),
        ]);
        let mut j = json!({
            "speed_kmh": r.speed * 3.6,
            "fz_peaks": peaks_json(&a.fz_peaks),
            "fx_peaks": peaks_json(&a.fx_peaks),
            "fz_max_n": a.extremes[0], "fz_min_n": a.extremes[1], "fx_max_n": a.extremes[2], "fx_min_n": a.extremes[3],
            "steady_fx_n": r.steady[0], "steady_fz_n": r.steady[1],
            "rolling_radius_m": r.rolling_radius,
            "window_edge_steps": r.window_edge.steps, "window_edge_first_s": r.window_edge.first,
        });
        if let (Some(o), Some(obj)) = (&orbit, j.as_object_mut()) {
            let (_, rot, ratio) = r.orbit(o[0], o[1])?;
            obj.insert(
                "orbit".into(),
                json!({"band_hz": o, "rotation": format!("{rot:?}"), "signed_area_ratio": ratio,
                "against_rolling": rot == Rotation::CounterClockwise}),
            );
        }
        js.push(j);
        analyses.push(a);
    }
    out.human(&t.render());
    for r in &runs {
        let what = format!("{:.0} km/h", r.speed * 3.6);
        if let Some(w) = r.window_edge.warning(&what, "step", |t| {
            format!(
                "at {:+.1} ms from the cleat's passage under the wheel centre",
                t * 1e3
            )
        }) {
            out.warn(&w);
        }
    }
    if let Some(o) = &orbit {
        for r in &runs {
            let (_, rot, ratio) = r.orbit(o[0], o[1])?;
            let sense = match rot {
                Rotation::CounterClockwise => {
                    "counter-clockwise: against the rolling direction (the wheel rolls clockwise with x right, z up)"
                }
                Rotation::Clockwise => "clockwise: with the rolling direction",
                Rotation::None => "no clear rotation",
            };
            out.human(&format!("{:.0} km/h: {}-{} Hz band-passed Fx-Fz orbit turns {sense} (signed-area ratio {ratio:+.2})", r.speed * 3.6, o[0], o[1]));
        }
    }
    let label = if args.rig.model == crate::cli::ModelArg::Reduced {
        "reduced model"
    } else {
        "full model"
    };
    let mut doc = header;
    if let Some(o) = doc.as_object_mut() {
        o.insert("tire".into(), json!(tire_name));
        o.insert("drum_radius_m".into(), json!(surface.drum_radius()));
        o.insert("runs".into(), json!(js));
    }
    out.json(&doc);
    if let Some(path) = &args.rig.csv {
        let hs: Vec<super::History> = runs
            .iter()
            .map(|r| {
                let mut h = super::History::new(&["cleat_ahead_of_centre_m", "spin_rad_s"]);
                h.rows = r.samples.iter().map(|s| s.to_vec()).collect();
                h
            })
            .collect();
        let named: Vec<(String, &super::History)> = runs
            .iter()
            .zip(&hs)
            .map(|(r, h)| (format!("{:.0}", r.speed * 3.6), h))
            .collect();
        super::write_csv(path, "cleat", &named)?;
    }
    if let Some(path) = &args.rig.common.plot {
        if runs.len() == 1 {
            let r = &runs[0];
            let sel = |k: usize| {
                r.samples
                    .iter()
                    .filter(|s| s[0] >= -BEFORE && s[0] <= AFTER)
                    .map(|s| (s[0], s[k]))
                    .collect::<Vec<_>>()
            };
            plot::line_chart(
                path,
                &Chart {
                    title: format!(
                        "Cleat at {:.0} km/h, {} (Figs. 13/14)",
                        r.speed * 3.6,
                        tire_name
                    ),
                    x_label: "time from the cleat under the wheel centre (s)".into(),
                    y_label: "spindle force (N)".into(),
                    series: vec![
                        Series::new(format!("Fz, {label}"), sel(2), Style::Line),
                        Series::new(format!("Fx, {label}"), sel(1), Style::Line),
                    ],
                },
            )?;
            let a = &analyses[0];
            let band = |sp: &signal::Spectrum| {
                sp.frequency_hz
                    .iter()
                    .zip(&sp.amplitude)
                    .filter(|(f, _)| **f <= 200.0)
                    .map(|(f, a)| (*f, *a))
                    .collect::<Vec<_>>()
            };
            plot::line_chart(
                &sibling(path, "-spectrum"),
                &Chart {
                    title: format!(
                        "Spectra over the cleat passage at {:.0} km/h, {}",
                        r.speed * 3.6,
                        tire_name
                    ),
                    x_label: "frequency (Hz)".into(),
                    y_label: "amplitude (N)".into(),
                    series: vec![
                        Series::new(format!("Fz, {label}"), band(&a.fz_spectrum), Style::Line),
                        Series::new(format!("Fx, {label}"), band(&a.fx_spectrum), Style::Line),
                    ],
                },
            )?;
        } else {
            for (k, name, suffix) in [(2usize, "Fz", ""), (1, "Fx", "-fx")] {
                let series = runs
                    .iter()
                    .zip(&analyses)
                    .map(|(r, a)| {
                        let sp = if k == 2 {
                            &a.fz_spectrum
                        } else {
                            &a.fx_spectrum
                        };
                        Series::new(
                            format!("{:.0} km/h", r.speed * 3.6),
                            sp.frequency_hz
                                .iter()
                                .zip(&sp.amplitude)
                                .filter(|(f, _)| **f >= 10.0 && **f <= 150.0)
                                .map(|(f, a)| (*f, *a))
                                .collect(),
                            Style::Line,
                        )
                    })
                    .collect();
                plot::line_chart(
                    &sibling(path, suffix),
                    &Chart {
                        title: format!(
                            "{name} spectrum against speed (Fig. 17 waterfall), {}",
                            tire_name
                        ),
                        x_label: "frequency (Hz)".into(),
                        y_label: format!("{name} amplitude (N)"),
                        series,
                    },
                )?;
            }
        }
        if let Some(o) = &orbit {
            let series = runs
                .iter()
                .map(|r| {
                    r.orbit(o[0], o[1]).map(|(pts, rot, _)| {
                        Series::new(
                            format!("{:.0} km/h ({rot:?})", r.speed * 3.6),
                            pts,
                            Style::Line,
                        )
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            plot::line_chart(
                &sibling(path, "-orbit"),
                &Chart {
                    title: format!(
                        "{}-{} Hz band-passed force orbit (Fig. 18), {}",
                        o[0], o[1], tire_name
                    ),
                    x_label: "Fx (N)".into(),
                    y_label: "Fz (N)".into(),
                    series,
                },
            )?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::raised_cosine_dip;

    /// The dip is zero outside its duration, reaches its depth at half of it, and its rate is
    /// the derivative of its displacement (central differences, against the closed form).
    #[test]
    fn the_raised_cosine_dip_and_its_rate() {
        let (depth, duration) = (3e-4, 3e-3);
        assert_eq!(raised_cosine_dip(-1e-6, depth, duration), (0.0, 0.0));
        assert_eq!(
            raised_cosine_dip(duration + 1e-6, depth, duration),
            (0.0, 0.0)
        );
        let (mid, mid_rate) = raised_cosine_dip(0.5 * duration, depth, duration);
        assert!(
            (mid - depth).abs() < 1e-15 && mid_rate.abs() < 1e-12,
            "{mid} {mid_rate}"
        );
        let h = 1e-8;
        for i in 1..30 {
            let t = duration * f64::from(i) / 30.0;
            let numeric = (raised_cosine_dip(t + h, depth, duration).0
                - raised_cosine_dip(t - h, depth, duration).0)
                / (2.0 * h);
            let (_, rate) = raised_cosine_dip(t, depth, duration);
            assert!(
                (numeric - rate).abs() < 1e-6 * 0.2,
                "t {t}: {numeric} against {rate}"
            );
        }
    }
}
