//! The rigs on the reduced model: the same procedures as the full model's, in the fixed frame
//! of the reduced model, with the same outputs.
//!
//! Quasistatic states use the reduced model's settling coefficients (all modes at 50 % of
//! critical damping), as the full model uses relaxation damping. The static and envelopment
//! rigs run on a flat road, the cleat rig on a flat road or a drum ([`DrumRoad`]), as the full
//! model's do.

use super::cleat::{self, CleatRun};
use super::envelop::Envelopment;
use super::static_rig::{AtPreload, StaticPoint};
use crate::cli::RigCommon;
use crate::error::{Error, Result};
use crate::full::{Cleat, CleatShape, Surface};
use crate::reduced_host::{self, DrumRoad, ReducedModel};
use crate::tire_file::TireFile;
use ringtire::reduced::{
    Coefficients, DEFAULT_M, DEFAULT_N, Flags, FlatRoad, Input, Output, RoadProfile, SampledRoad,
    Spin, State, TireParams, step,
};

/// The tire and the reduced model a rig runs on.
pub struct ReducedSetup {
    /// The tire file.
    pub tire: TireFile,
    /// The model.
    pub model: Box<dyn ReducedModel>,
    /// Unloaded radius, m.
    pub r0: f64,
    /// Tread plus sidewall, m: the deflection limit.
    pub max_deflection: f64,
    /// The road's friction coefficient in every step: the tire file's static coefficient
    /// (`friction.static_coefficient`), as the full model uses it.
    pub friction: f64,
}

impl ReducedSetup {
    /// The rig's view of `tire` and a model built from it.
    ///
    /// # Errors
    /// Missing or bad full-model data in the tire file (its radii and friction).
    pub fn new(tire: TireFile, model: Box<dyn ReducedModel>) -> Result<Self> {
        let full =
            crate::full::FullParams::from_tire(&tire, crate::full::params::DEFAULT_SEGMENTS)?;
        Ok(Self {
            r0: full.unloaded_radius,
            max_deflection: full.tread_thickness + full.sidewall_height(),
            friction: full.friction_static,
            tire,
            model,
        })
    }
}

/// Builds the reduced model for a rig.
///
/// # Errors
/// File errors, missing data, an unsupported size, a bad rate or unstable coefficients.
pub fn setup(rig: &RigCommon) -> Result<ReducedSetup> {
    let tire = TireFile::load_or_default(rig.tire.as_deref())?;
    let a = rig.window_half_angle;
    if !(a.is_finite() && a > 0.0 && a < std::f64::consts::FRAC_PI_2) {
        return Err(Error::option(
            "--window-half-angle",
            "must be in (0, pi/2) rad",
        ));
    }
    let p = TireParams {
        footprint_half_angle: a,
        ..reduced_host::params_from_tire(&tire)?
    };
    let model = reduced_host::build(&p, rig.rate_hz, rig.modes, rig.elements)?;
    ReducedSetup::new(tire, model)
}

/// Settled vertical force at a deflection (m) on a flat road of friction coefficient
/// `friction`.
pub fn at_deflection(model: &mut dyn ReducedModel, r0: f64, d: f64, friction: f64) -> Output<f64> {
    reduced_host::settle_at(model, &FlatRoad, [0.0, r0 - d], friction)
}

/// The standing road of a surface, without cleat: the plane, or the drum at rest.
fn base_road(surface: Surface) -> Box<dyn RoadProfile<f64>> {
    match surface {
        Surface::Flat => Box::new(FlatRoad),
        Surface::Drum { radius, .. } => Box::new(DrumRoad {
            radius,
            angular_velocity: 0.0,
            travel: 0.0,
            cleat: None,
        }),
    }
}

/// Load-deflection sweep.
///
/// # Errors
/// A load beyond the structure.
pub fn sweep(su: &mut ReducedSetup, step: f64, max_load: f64) -> Result<Vec<StaticPoint>> {
    let dmax = 0.8 * su.max_deflection;
    let mut pts = Vec::new();
    let mut d = step;
    su.model.reset();
    loop {
        if d > dmax {
            return Err(Error::Model(format!(
                "impossible load: {max_load:.0} N is not reached within {:.0} mm of deflection",
                dmax * 1e3
            )));
        }
        let o = at_deflection(su.model.as_mut(), su.r0, d, su.friction);
        pts.push(StaticPoint {
            deflection: d,
            fz: o.fz,
            contact_length: o.contact_length,
            footprint_stiffness: f64::NAN,
            window_edge: o.flags.has(Flags::WINDOW_EDGE),
        });
        if o.fz >= max_load {
            return Ok(pts);
        }
        d += step;
    }
}

/// Settles the preload; the model is left in that state. Returns (deflection, output).
///
/// # Errors
/// An impossible preload.
pub fn preload(su: &mut ReducedSetup, preload: f64) -> Result<(f64, Output<f64>)> {
    preload_on(su, Surface::Flat, preload)
}

/// As [`preload`], on `surface` (a drum at rest): the spindle at `R0 − deflection` above the
/// drum's top.
///
/// # Errors
/// An impossible preload.
pub fn preload_on(
    su: &mut ReducedSetup,
    surface: Surface,
    preload: f64,
) -> Result<(f64, Output<f64>)> {
    su.model.reset();
    let (r0, dmax, mu) = (su.r0, su.max_deflection, su.friction);
    let model = su.model.as_mut();
    let road = base_road(surface);
    let mut out = Output::default();
    let (d, _) = super::settle::search_deflection(preload, dmax, |d| {
        out = reduced_host::settle_at(model, road.as_ref(), [0.0, r0 - d], mu);
        Ok(out.fz)
    })?;
    Ok((d, out))
}

/// Stiffness and contact length at the preload.
///
/// # Errors
/// An impossible preload.
pub fn at_preload(su: &mut ReducedSetup, load: f64) -> Result<AtPreload> {
    let (d, o) = preload(su, load)?;
    let h = super::static_rig::STIFFNESS_STEP;
    let lo = at_deflection(su.model.as_mut(), su.r0, d - h, su.friction);
    let hi = at_deflection(su.model.as_mut(), su.r0, d + h, su.friction);
    let _ = at_deflection(su.model.as_mut(), su.r0, d, su.friction);
    Ok(AtPreload {
        load: o.fz,
        deflection: d,
        stiffness: (hi.fz - lo.fz) / (2.0 * h),
        contact_length: o.contact_length,
        footprint_stiffness: f64::NAN,
    })
}

fn cleat_road(cleat: &Cleat) -> Result<SampledRoad<'_, f64>> {
    let (s0, step, h) = cleat.samples();
    SampledRoad::new(s0, step, h)
        .ok_or_else(|| Error::Model("cleat profile is not a valid sampled road".into()))
}

/// Quasistatic envelopment at one preload over a square cleat (m) at `speed` (m/s).
///
/// # Errors
/// An impossible preload.
pub fn envelop_one(
    su: &mut ReducedSetup,
    preload_n: f64,
    h: f64,
    speed: f64,
) -> Result<Envelopment> {
    const APPROACH: f64 = 0.25;
    const BIN: f64 = 1e-3;
    let (d, o) = preload(su, preload_n)?;
    let xc = APPROACH;
    let cleat = Cleat::new(
        &CleatShape::Rectangular {
            height: h,
            width: h,
        },
        xc,
    )?;
    let road = cleat_road(&cleat)?;
    let model = su.model.as_mut();
    model.set_settling(true);
    let dt = model.dt();
    let (mut x, mut fz, mut fx) = (Vec::new(), Vec::new(), Vec::new());
    let (mut sz, mut sx, mut n) = (0.0, 0.0, 0usize);
    let mut next = BIN;
    let mut t = 0.0;
    let z = su.r0 - d;
    let mut window_edge = super::WindowEdge::default();
    // Spin up gently with the free wheel: start at the rolling speed.
    loop {
        let xs = speed * t;
        if xs > xc + APPROACH {
            break;
        }
        let input = Input {
            spindle_position: [xs, z],
            spindle_velocity: [speed, 0.0],
            spin: if t == 0.0 {
                Spin::Speed(speed / (su.r0 - d / 3.0))
            } else {
                Spin::Torque(0.0)
            },
            friction: su.friction,
            road: &road as &dyn RoadProfile<f64>,
        };
        let out = model.step(&input);
        window_edge.record(&out, xs - xc);
        sz += out.fz;
        sx += out.fx;
        n += 1;
        t += dt;
        if xs >= next {
            x.push(xs - 0.5 * BIN - xc);
            fz.push(sz / n as f64);
            fx.push(sx / n as f64);
            sz = 0.0;
            sx = 0.0;
            n = 0;
            next += BIN;
        }
    }
    model.set_settling(false);
    Ok(Envelopment {
        preload: preload_n,
        fz0: o.fz,
        deflection: d,
        x,
        fz,
        fx,
        window_edge,
    })
}

/// One dynamic cleat run at `speed` (m/s) from the settled preload; same record as the full
/// model's ([`CleatRun`]): the last [`cleat::RUN_IN`] of a [`cleat::LEAD`] run-in, and 0.5 s
/// after the cleat passes the wheel centre.
///
/// The tire starts rolling ([`ReducedModel::start_rolling`]: rim, belt and spindle at the
/// rolling speed) from the settled standing state,
/// on the settling coefficients for the first 0.1 s (the start-up transient, damped), then on
/// the dynamic ones, whose ring-down from that switch has died away (below 1 N) when the cleat
/// arrives.
///
/// # Errors
/// An impossible preload or a bad cleat.
pub fn cleat_run(
    su: &mut ReducedSetup,
    preload_n: f64,
    shape: &CleatShape,
    speed: f64,
) -> Result<CleatRun> {
    cleat_run_on(su, Surface::Flat, preload_n, shape, speed)
}

/// As [`cleat_run`], on `surface`. On a drum the spindle stands at the drum's top and the drum
/// turns at `speed / Rd` with the cleat on it, which starts [`cleat::LEAD`] of the drum's
/// circumference ahead of the top, as in the full model's rig ([`cleat::run_speed`]).
///
/// # Errors
/// An impossible preload or a bad cleat.
pub fn cleat_run_on(
    su: &mut ReducedSetup,
    surface: Surface,
    preload_n: f64,
    shape: &CleatShape,
    speed: f64,
) -> Result<CleatRun> {
    const SETTLE: f64 = 0.1;
    let (d, _) = preload_on(su, surface, preload_n)?;
    let cleat_pos = speed * cleat::LEAD;
    let cleat = Cleat::new(shape, cleat_pos)?;
    let flat_road = cleat_road(&cleat)?;
    let drum = match surface {
        Surface::Flat => None,
        Surface::Drum { radius, .. } => Some(DrumRoad {
            radius,
            angular_velocity: speed / radius,
            travel: 0.0,
            cleat: Some(&cleat),
        }),
    };
    // The spindle's velocity: forward over the road, or standing over the drum.
    let vs = if drum.is_some() { 0.0 } else { speed };
    let model = su.model.as_mut();
    let dt = model.dt();
    let steps = ((cleat::LEAD + cleat::AFTER) / dt).round() as usize;
    let every = ((1e-4 / dt).round() as usize).max(1);
    let z = su.r0 - d;
    let re = su.tire.belt.radius;
    let settle_steps = (SETTLE / dt).round() as usize;
    let mut samples = Vec::with_capacity(steps / every + 1);
    let (mut sx, mut sz, mut sw, mut cnt) = (0.0, 0.0, 0.0, 0usize);
    let mut window_edge = super::WindowEdge::default();
    model.start_rolling(speed / re, [vs, 0.0]);
    for i in 0..steps {
        model.set_settling(i < settle_steps);
        let t = i as f64 * dt;
        // How far the spindle has moved over the road's surface.
        let xs = speed * t;
        let drum_now = drum.map(|d| DrumRoad { travel: xs, ..d });
        let road: &dyn RoadProfile<f64> = match &drum_now {
            Some(d) => d,
            None => &flat_road,
        };
        let out = model.step(&Input {
            spindle_position: [vs * t, z],
            spindle_velocity: [vs, 0.0],
            spin: Spin::Torque(0.0),
            friction: su.friction,
            road,
        });
        let tr = t + dt - cleat::LEAD;
        window_edge.record(&out, tr);
        if (-0.2..-0.1).contains(&tr) {
            sx += out.fx;
            sz += out.fz;
            sw += out.spin;
            cnt += 1;
        }
        if (i + 1) % every == 0 && tr > -cleat::RUN_IN - 0.5 * dt {
            samples.push([tr, out.fx, out.fz, out.my, cleat_pos - xs, out.spin]);
        }
    }
    model.set_settling(false);
    let c = cnt.max(1) as f64;
    Ok(CleatRun {
        speed,
        samples,
        steady: [sx / c, sz / c],
        rolling_radius: speed / (sw / c),
        window_edge,
    })
}

/// The reduced model of `tire` at the default size (f64, 10 kHz), its parameters, and the
/// spindle's height (m) above a flat road at which it carries `load` (N) standing: where the
/// footprint studies start (the `footprint_response` example, the `spindle_kick` test).
///
/// # Errors
/// A bad tire file, or an impossible load.
pub fn standing_default(
    tire: &TireFile,
    load: f64,
) -> Result<(TireParams, Coefficients<f64, DEFAULT_N, DEFAULT_M>, f64)> {
    let p = reduced_host::params_from_tire(tire)?;
    let model = reduced_host::build(&p, 1e4, DEFAULT_N, DEFAULT_M)?;
    let mut su = ReducedSetup::new(tire.clone(), model)?;
    let (d, _) = preload(&mut su, load)?;
    let c = Coefficients::new(&p, 1e4).map_err(|e| Error::Model(format!("reduced model: {e}")))?;
    Ok((p, c, su.r0 - d))
}

/// The reduced model's static footprint loads under the two loads of
/// [`crate::full::linear::Linearised::static_footprint_shares`], standing and frictionless with
/// the spindle at height `z` (m) over a flat road: the elements' radial loads, less those of the
/// settled state, over the elements that carry one there, as shares of their mean. The rim
/// dips by 0.1 mm; the uniform force on the belt is a constant force on its vertical
/// translation (the n = 1 mode, which a uniform field loads alone), applied as an increment
/// of that mode's velocity after every step. Each state is settled for 2 s on `c`.
#[must_use]
pub fn static_footprint_shares<const N: usize, const M: usize>(
    c: &Coefficients<f64, N, M>,
    z: f64,
) -> (Vec<f64>, Vec<f64>) {
    let settle = |s: &mut State<f64, N, M>, z: f64, kick: f64| {
        for _ in 0..(2.0 / c.dt()).round() as usize {
            step(
                c,
                s,
                &Input {
                    spindle_position: [0.0, z],
                    spindle_velocity: [0.0, 0.0],
                    spin: Spin::Speed(0.0),
                    friction: 0.0,
                    road: &FlatRoad as &dyn RoadProfile<f64>,
                },
            );
            if let Some(v) = s.va.first_mut() {
                *v += kick;
            }
        }
    };
    let mut base = State::<f64, N, M>::rest();
    settle(&mut base, z, 0.0);
    let change = |s: &State<f64, N, M>| -> Vec<f64> {
        base.load
            .iter()
            .zip(&s.load)
            .filter(|(b, _)| **b != 0.0)
            .map(|(b, l)| l - b)
            .collect()
    };
    let (mut dip, mut body) = (base, base);
    settle(&mut dip, z - 1e-4, 0.0);
    settle(&mut body, z, 1e-5);
    let shares = crate::full::linear::shares;
    (shares(&change(&dip)), shares(&change(&body)))
}
