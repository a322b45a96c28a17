//! The rigs on the reduced model: the same procedures as the full model's, in the fixed frame
//! of the reduced model, with the same outputs.
//!
//! Quasistatic states use the reduced model's settling coefficients (all modes at 50 % of
//! critical damping), as the full model uses relaxation damping. Flat road only.

use super::cleat::CleatRun;
use super::envelop::Envelopment;
use super::static_rig::{AtPreload, StaticPoint};
use crate::cli::RigCommon;
use crate::error::{Error, Result};
use crate::full::{Cleat, CleatShape};
use crate::reduced_host::{self, ReducedModel};
use crate::tire_file::TireFile;
use ringtire::reduced::{FlatRoad, Input, Output, RoadProfile, SampledRoad, Spin};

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
}

/// Builds the reduced model for a rig.
///
/// # Errors
/// File errors, missing data, an unsupported size, a bad rate or unstable coefficients.
pub fn setup(rig: &RigCommon) -> Result<ReducedSetup> {
    let tire = TireFile::load_or_default(rig.tire.as_deref())?;
    let p = reduced_host::params_from_tire(&tire)?;
    let model = reduced_host::build(&p, rig.rate_hz, rig.modes, rig.elements)?;
    let full = crate::full::FullParams::from_tire(&tire, crate::full::params::DEFAULT_SEGMENTS)?;
    Ok(ReducedSetup {
        r0: full.unloaded_radius,
        max_deflection: full.tread_thickness + full.sidewall_height(),
        tire,
        model,
    })
}

/// Settled vertical force at a deflection (m) on a flat road.
pub fn at_deflection(model: &mut dyn ReducedModel, r0: f64, d: f64) -> Output<f64> {
    reduced_host::settle_at(model, &FlatRoad, [0.0, r0 - d])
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
        let o = at_deflection(su.model.as_mut(), su.r0, d);
        pts.push(StaticPoint {
            deflection: d,
            fz: o.fz,
            contact_length: o.contact_length,
            footprint_stiffness: f64::NAN,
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
    su.model.reset();
    let (r0, dmax) = (su.r0, su.max_deflection);
    let model = su.model.as_mut();
    let mut out = Output::default();
    let (d, _) = super::settle::search_deflection(preload, dmax, |d| {
        out = at_deflection(model, r0, d);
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
    let lo = at_deflection(su.model.as_mut(), su.r0, d - h);
    let hi = at_deflection(su.model.as_mut(), su.r0, d + h);
    let _ = at_deflection(su.model.as_mut(), su.r0, d);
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
            friction: 1.0,
            road: &road as &dyn RoadProfile<f64>,
        };
        let out = model.step(&input);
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
    })
}

/// One dynamic cleat run at `speed` (m/s) from the settled preload; same record as the full
/// model's ([`CleatRun`]): 0.4 s run-in, 0.5 s after the cleat passes the wheel centre.
///
/// # Errors
/// An impossible preload or a bad cleat.
pub fn cleat_run(
    su: &mut ReducedSetup,
    preload_n: f64,
    shape: &CleatShape,
    speed: f64,
) -> Result<CleatRun> {
    const RUN_IN: f64 = 0.4;
    const AFTER: f64 = 0.5;
    let (d, _) = preload(su, preload_n)?;
    let cleat_pos = speed * RUN_IN;
    let cleat = Cleat::new(shape, cleat_pos)?;
    let road = cleat_road(&cleat)?;
    let model = su.model.as_mut();
    let dt = model.dt();
    let steps = ((RUN_IN + AFTER) / dt).round() as usize;
    let every = ((1e-4 / dt).round() as usize).max(1);
    let z = su.r0 - d;
    // Start at the belt's rolling speed; the first half of the run-in uses the settling
    // coefficients, so that the start-up transient is gone before the cleat.
    let re = su.tire.belt.radius;
    let settle_steps = ((0.5 * RUN_IN) / dt).round() as usize;
    let mut samples = Vec::with_capacity(steps / every + 1);
    let (mut sx, mut sz, mut sw, mut cnt) = (0.0, 0.0, 0.0, 0usize);
    for i in 0..steps {
        model.set_settling(i < settle_steps);
        let t = i as f64 * dt;
        let xs = speed * t;
        let spin = if i == 0 {
            Spin::Speed(speed / re)
        } else {
            Spin::Torque(0.0)
        };
        let out = model.step(&Input {
            spindle_position: [xs, z],
            spindle_velocity: [speed, 0.0],
            spin,
            friction: 1.0,
            road: &road as &dyn RoadProfile<f64>,
        });
        let tr = t + dt - RUN_IN;
        if (-0.2..-0.1).contains(&tr) {
            sx += out.fx;
            sz += out.fz;
            sw += out.spin;
            cnt += 1;
        }
        if (i + 1) % every == 0 {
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
    })
}
