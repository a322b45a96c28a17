//! Quasistatic states: dynamic relaxation to equilibrium, and the loaded height of a preload.

use crate::error::{Error, Result};
use crate::full::{Control, FullModel, Output, Road, Spin, Spindle, State};

/// Relaxation damping rate, 1/s: about 0.7 of critical for the lowest (about 40 Hz) modes.
pub const RELAX: f64 = 350.0;

/// Settles `s` to equilibrium under `ctl` (with relaxation damping), for at least `min_time`
/// and at most `max_time` seconds; returns the output averaged over the last 1 ms.
///
/// # Errors
/// A state that stops being finite (divergence).
pub fn settle(
    model: &mut FullModel,
    s: &mut State,
    road: &Road,
    spindle: Spindle,
    min_time: f64,
    max_time: f64,
) -> Result<Output> {
    let ctl = Control {
        spindle,
        spin: Spin::Prescribed,
        relax: RELAX,
    };
    let dt = model.dt();
    let check = ((1e-3 / dt).round() as usize).max(1);
    let max_steps = (max_time / dt).ceil() as usize;
    let min_steps = (min_time / dt).ceil() as usize;
    let mut last_fz = f64::NAN;
    let mut acc = Output::default();
    for i in 1..=max_steps {
        let o = model.step(s, road, &ctl);
        acc.fx += o.fx;
        acc.fz += o.fz;
        acc.my += o.my;
        if i % check == 0 {
            if !s.is_finite() {
                return Err(Error::Model(format!(
                    "the full model diverged while settling (t = {:.3} s): reduce --dt",
                    s.t
                )));
            }
            let k = check as f64;
            let avg = Output {
                fx: acc.fx / k,
                fz: acc.fz / k,
                my: acc.my / k,
                ..o
            };
            acc = Output::default();
            let vmax = s.vel.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max);
            let steady = (avg.fz - last_fz).abs() < 0.2 + 1e-4 * avg.fz.abs() && vmax < 2e-4;
            last_fz = avg.fz;
            if i >= min_steps && steady {
                return Ok(avg);
            }
            if i + check > max_steps {
                return Ok(avg);
            }
        }
    }
    Ok(acc)
}

/// Translates the whole tire (spindle and belt) vertically by `dz`.
pub fn shift(s: &mut State, dz: f64) {
    s.center[1] += dz;
    for p in &mut s.pos {
        p[1] += dz;
    }
}

/// The settled state at deflection `deflection` (m) on `road`: spindle at `R0 − deflection`
/// above the road's base, rim held.
///
/// # Errors
/// Divergence.
pub fn at_deflection(
    model: &mut FullModel,
    s: &mut State,
    road: &Road,
    deflection: f64,
) -> Result<Output> {
    let target = model.params.unloaded_radius - deflection;
    let dz = target - s.center[1];
    shift(s, dz);
    settle(model, s, road, Spindle::Fixed, 0.02, 0.4)
}

/// The largest deflection the structure allows: tread plus sidewall height, m.
#[must_use]
pub fn max_deflection(model: &FullModel) -> f64 {
    model.params.tread_thickness + model.params.sidewall_height()
}

/// Finds the deflection (m) at which `eval(deflection)` (the settled vertical force, N) equals
/// `preload`: a 5 mm bracket search from zero, then secant steps to 0.1 %. `dmax` is the
/// structure's limit, tread plus sidewall. Returns the deflection and the last force.
///
/// # Errors
/// A preload that needs more than 80 % of `dmax`, a bad preload, or `eval`'s error.
pub fn search_deflection(
    preload: f64,
    dmax: f64,
    mut eval: impl FnMut(f64) -> Result<f64>,
) -> Result<(f64, f64)> {
    if !(preload.is_finite() && preload > 0.0) {
        return Err(Error::option(
            "--preload",
            format!("{preload} N must be finite and > 0"),
        ));
    }
    let limit = 0.8 * dmax;
    let (mut d_lo, mut f_lo) = (0.0, 0.0);
    let mut d = 0.005;
    let mut f;
    loop {
        if d > limit {
            return Err(Error::Model(format!(
                "impossible preload: {preload:.0} N needs a deflection beyond {:.0} mm, 80 % of the tread plus the sidewall ({:.0} mm): the belt would reach the rim",
                limit * 1e3,
                dmax * 1e3
            )));
        }
        f = eval(d)?;
        if f >= preload {
            break;
        }
        d_lo = d;
        f_lo = f;
        d += 0.005;
    }
    let (mut d_hi, mut f_hi) = (d, f);
    let mut dn = d;
    for _ in 0..8 {
        dn = d_lo + (preload - f_lo) * (d_hi - d_lo) / (f_hi - f_lo);
        f = eval(dn)?;
        if (f - preload).abs() < 1e-3 * preload {
            break;
        }
        if f < preload {
            d_lo = dn;
            f_lo = f;
        } else {
            d_hi = dn;
            f_hi = f;
        }
    }
    Ok((dn, f))
}

/// Finds and settles the spindle height that carries `preload` (N) on `road` under
/// displacement control. Returns the settled state, its deflection (m) and its output.
///
/// # Errors
/// A preload that needs a deflection beyond the tread plus the sidewall, or divergence.
pub fn preload(model: &mut FullModel, road: &Road, preload: f64) -> Result<(State, f64, Output)> {
    let r0 = model.params.unloaded_radius;
    let mut s = model.initial_state([0.0, r0], [0.0, 0.0], 0.0);
    let dmax = max_deflection(model);
    let mut out = Output::default();
    let (d, _) = search_deflection(preload, dmax, |d| {
        out = at_deflection(model, &mut s, road, d)?;
        Ok(out.fz)
    })?;
    Ok((s, d, out))
}

/// Spindle mass of the force-controlled preload, kg (a light hub; only the settling uses it).
pub const SPINDLE_MASS: f64 = 20.0;

/// Settles the preload under force control: the spindle is free, carries `preload` (N)
/// downward, and finds its own height. Returns the settled state and its deflection (m).
///
/// # Errors
/// An impossible preload (the belt reaches the rim) or divergence.
pub fn preload_force_control(
    model: &mut FullModel,
    road: &Road,
    preload: f64,
) -> Result<(State, f64, Output)> {
    if !(preload.is_finite() && preload > 0.0) {
        return Err(Error::option(
            "--preload",
            format!("{preload} N must be finite and > 0"),
        ));
    }
    let r0 = model.params.unloaded_radius;
    let mut s = model.initial_state([0.0, r0], [0.0, 0.0], 0.0);
    // About critical damping of the spindle on a 300 kN/m tire.
    let spindle = Spindle::Force {
        load: [0.0, -preload],
        mass: SPINDLE_MASS,
        damping: 2.0 * (3.0e5 * SPINDLE_MASS).sqrt(),
    };
    let dmax = 0.8 * max_deflection(model);
    let mut out = Output::default();
    for _ in 0..20 {
        out = settle(model, &mut s, road, spindle, 0.05, 0.2)?;
        let d = r0 - s.center[1];
        if d > dmax {
            return Err(Error::Model(format!(
                "impossible preload: {preload:.0} N pushes the spindle beyond {:.0} mm of deflection (80 % of the tread plus the sidewall)",
                dmax * 1e3
            )));
        }
        if (out.fz - preload).abs() < 1e-3 * preload {
            break;
        }
    }
    let d = r0 - s.center[1];
    Ok((s, d, out))
}
