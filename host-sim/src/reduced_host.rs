//! The reduced model on the host: parameters from a tire file, a runtime choice of the const
//! generic sizes `(N, M)`, and the rigs' building blocks.

use crate::error::{Error, Result};
use crate::full::FullParams;
use crate::tire_file::TireFile;
use ringtire::reduced::{
    CoefficientError, Coefficients, FlatRoad, Input, Output, RoadProfile, Spin, State, TireParams,
    step,
};

/// The highest speed the reduced model's coefficients are checked for: 150 km/h, m/s.
pub const MAX_SPEED: f64 = 150.0 / 3.6;
/// Footprint window half-angle of the contact elements, rad.
pub const FOOTPRINT_HALF_ANGLE: f64 = 0.5;
/// Damping ratio of the settling coefficients for quasistatic rigs (halved, then quartered,
/// then the tire's own, where the constructor refuses it at the rate asked for).
pub const SETTLE_DAMPING: f64 = 0.5;
/// The (N, M) pairs the host supports.
pub const SIZES: [(usize, usize); 6] = [(8, 16), (12, 24), (16, 32), (16, 64), (24, 48), (32, 64)];

/// The error for a size that is not in [`SIZES`], naming the options that chose it.
#[must_use]
pub fn unsupported_size(n: usize, m: usize) -> Error {
    Error::option(
        "--modes/--elements",
        format!("({n}, {m}) is not a supported size; use one of {SIZES:?}"),
    )
}

/// Calls `f::<N, M>(args)` (after any leading generic arguments given as `f::<T>`) for the
/// runtime size `size = (n, m)`, one instance per entry of [`SIZES`]; an unsupported size is
/// [`unsupported_size`]'s error.
macro_rules! with_size {
    ($size:expr, $f:ident $(::<$($pre:ty),*>)? ($($arg:expr),* $(,)?)) => {
        match $size {
            (8, 16) => $f::<$($($pre,)*)? 8, 16>($($arg),*),
            (12, 24) => $f::<$($($pre,)*)? 12, 24>($($arg),*),
            (16, 32) => $f::<$($($pre,)*)? 16, 32>($($arg),*),
            (16, 64) => $f::<$($($pre,)*)? 16, 64>($($arg),*),
            (24, 48) => $f::<$($($pre,)*)? 24, 48>($($arg),*),
            (32, 64) => $f::<$($($pre,)*)? 32, 64>($($arg),*),
            (n, m) => Err($crate::reduced_host::unsupported_size(n, m)),
        }
    };
}
pub(crate) use with_size;

/// The reduced model's parameters from a tire file (the same data as the full model's).
///
/// # Errors
/// As [`FullParams::from_tire`]: paper-form coefficients, missing or bad full-model data.
pub fn params_from_tire(tire: &TireFile) -> Result<TireParams> {
    let p = FullParams::from_tire(tire, crate::full::params::DEFAULT_SEGMENTS)?;
    Ok(TireParams {
        belt_mass: p.belt_mass,
        belt_radius: p.belt_radius,
        tread_thickness: p.tread_thickness,
        tread_width: p.tread_width,
        ring: p.ring,
        damping_ratios: p.damping_ratios,
        tread_radial_stiffness: p.tread_radial_stiffness,
        tread_shear_stiffness: p.tread_shear_stiffness,
        tread_radial_damping: p.tread_radial_damping,
        tread_shear_damping: p.tread_shear_damping,
        sliding_friction_ratio: (p.friction_sliding / p.friction_static).clamp(1e-3, 1.0),
        friction_sliding_velocity: p.friction_sliding_velocity,
        wheel_inertia: p.wheel_inertia,
        footprint_half_angle: FOOTPRINT_HALF_ANGLE,
        max_speed: MAX_SPEED,
        centrifugal_tension: tire.reduced_centrifugal_tension,
    })
}

/// A reduced model of any supported size, with its dynamic and settling coefficients.
pub trait ReducedModel {
    /// One step with the dynamic (or, when settling, the settling) coefficients.
    fn step(&mut self, input: &Input<'_, f64, dyn RoadProfile<f64> + '_>) -> Output<f64>;
    /// Use the heavily damped settling coefficients (`true`) or the dynamic ones.
    fn set_settling(&mut self, on: bool);
    /// Back to rest.
    fn reset(&mut self);
    /// Sets the wheel spinning at `spin` (rad/s) with the belt turning with it, and the
    /// spindle moving at `velocity` (m/s, x and z), as a tire that was already rolling: the
    /// belt's shape and the modes stay as they are, and the next step sees neither a spin
    /// acceleration (which a first step with `Spin::Speed` would put on the belt's torsion)
    /// nor a spindle acceleration (which the belt's translation would feel), as a jolt.
    fn start_rolling(&mut self, spin: f64, velocity: [f64; 2]);
    /// Time step, s.
    fn dt(&self) -> f64;
    /// `(N, M)`.
    fn size(&self) -> (usize, usize);
    /// A copy, state included.
    fn clone_box(&self) -> Box<dyn ReducedModel>;
    /// Discrete frequencies (Hz) of mode n at spin (rad/s), `+` branch first.
    fn discrete_frequencies_hz(&self, n: usize, spin: f64) -> Option<[f64; 2]>;
    /// Discrete torsion frequency, Hz.
    fn discrete_torsion_hz(&self) -> f64;
}

#[derive(Clone)]
struct Sized_<const N: usize, const M: usize> {
    dynamic: Coefficients<f64, N, M>,
    settle: Coefficients<f64, N, M>,
    settling: bool,
    state: State<f64, N, M>,
}

impl<const N: usize, const M: usize> ReducedModel for Sized_<N, M> {
    fn step(&mut self, input: &Input<'_, f64, dyn RoadProfile<f64> + '_>) -> Output<f64> {
        let c = if self.settling {
            &self.settle
        } else {
            &self.dynamic
        };
        step(c, &mut self.state, input)
    }
    fn set_settling(&mut self, on: bool) {
        self.settling = on;
    }
    fn reset(&mut self) {
        self.state = State::rest();
    }
    fn start_rolling(&mut self, spin: f64, velocity: [f64; 2]) {
        self.state.spin = spin;
        self.state.theta_rate = 0.0;
        self.state.prev_velocity = velocity;
    }
    fn dt(&self) -> f64 {
        self.dynamic.dt()
    }
    fn size(&self) -> (usize, usize) {
        (N, M)
    }
    fn clone_box(&self) -> Box<dyn ReducedModel> {
        Box::new(self.clone())
    }
    fn discrete_frequencies_hz(&self, n: usize, spin: f64) -> Option<[f64; 2]> {
        self.dynamic.discrete_frequencies_hz(n, spin)
    }
    fn discrete_torsion_hz(&self) -> f64 {
        self.dynamic.discrete_torsion_hz()
    }
}

/// The least step rate (Hz, a multiple of 10) at which the coefficients of size `(N, M)` are
/// accepted for `p`, found by bisection over the supported rates
/// ([`ringtire::reduced::coefficients::RATE_RANGE_HZ`]), or `None` if none is. Each try builds
/// the coefficients (about 5 ms at the default size). The constructor's checks become easier
/// to pass as the step shrinks, so the rates above the one found are accepted too; the one
/// returned is checked.
#[must_use]
pub fn least_rate<const N: usize, const M: usize>(p: &TireParams) -> Option<f64> {
    let ok = |rate: f64| Coefficients::<f64, N, M>::new(p, rate).is_ok();
    let (lowest, highest) = ringtire::reduced::coefficients::RATE_RANGE_HZ;
    if ok(lowest) {
        return Some(lowest);
    }
    if !ok(highest) {
        return None;
    }
    // Refused at `lo`, accepted at `hi`, both multiples of 10 Hz.
    let (mut lo, mut hi) = (lowest, highest);
    while hi - lo > 10.0 {
        let mid = (0.05 * (lo + hi)).floor() * 10.0;
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

/// The reduced model's constructor error, for a user: where the rate is the trouble, with the
/// least rate this tire and size take.
fn coefficient_error<const N: usize, const M: usize>(
    p: &TireParams,
    e: &CoefficientError,
) -> String {
    match e {
        CoefficientError::Unstable { .. } | CoefficientError::TreadDamping { .. } => {
            match least_rate::<N, M>(p) {
                Some(r) => {
                    format!("{e} (this tire at N = {N}, M = {M} is accepted from {r:.0} Hz)")
                }
                None => format!(
                    "{e} (this tire at N = {N}, M = {M} is refused at every supported rate)"
                ),
            }
        }
        _ => e.to_string(),
    }
}

/// The reduced model's f64 coefficients at size (N, M), with the constructor's error for a user
/// (the least rate this tire and size take, where the rate is the trouble).
///
/// # Errors
/// The constructor's refusal, as [`Error::Model`].
pub fn coefficients<const N: usize, const M: usize>(
    p: &TireParams,
    rate_hz: f64,
) -> Result<Coefficients<f64, N, M>> {
    Coefficients::<f64, N, M>::new(p, rate_hz).map_err(|e| {
        Error::Model(format!(
            "reduced model: {}",
            coefficient_error::<N, M>(p, &e)
        ))
    })
}

fn make<const N: usize, const M: usize>(
    p: &TireParams,
    rate_hz: f64,
) -> Result<Box<dyn ReducedModel>> {
    let dynamic = coefficients::<N, M>(p, rate_hz)?;
    // At the lowest rates the step may not take the settling damping explicitly: then half of
    // it, a quarter, and at last the dynamic coefficients themselves.
    let settle = [1.0, 0.5, 0.25]
        .into_iter()
        .find_map(|f| {
            let mut ps = *p;
            ps.damping_ratios = [SETTLE_DAMPING * f; 3];
            Coefficients::<f64, N, M>::new(&ps, rate_hz).ok()
        })
        .unwrap_or_else(|| dynamic.clone());
    Ok(Box::new(Sized_ {
        dynamic,
        settle,
        settling: false,
        state: State::rest(),
    }))
}

/// Builds the reduced model of size `(n, m)` at `rate_hz`.
///
/// # Errors
/// An unsupported size, a bad rate, or unstable coefficients.
pub fn build(p: &TireParams, rate_hz: f64, n: usize, m: usize) -> Result<Box<dyn ReducedModel>> {
    with_size!((n, m), make(p, rate_hz))
}

/// Steps at a fixed spindle (no spin) with the settling coefficients, on a road of friction
/// coefficient `friction`, until the vertical force is steady; returns the last output.
pub fn settle_at(
    model: &mut dyn ReducedModel,
    road: &dyn RoadProfile<f64>,
    center: [f64; 2],
    friction: f64,
) -> Output<f64> {
    model.set_settling(true);
    let dt = model.dt();
    let input = Input {
        spindle_position: center,
        spindle_velocity: [0.0, 0.0],
        spin: Spin::Speed(0.0),
        friction,
        road,
    };
    let check = ((1e-3 / dt).round() as usize).max(1);
    let mut last = f64::NAN;
    let mut out = Output::default();
    let max = (1.0 / dt) as usize;
    let min = (0.02 / dt) as usize;
    for i in 1..=max {
        out = model.step(&input);
        if i % check == 0 {
            if i >= min && (out.fz - last).abs() < 0.2 + 1e-4 * out.fz.abs() {
                break;
            }
            last = out.fz;
        }
    }
    model.set_settling(false);
    out
}

/// The flat road, as a trait object.
#[must_use]
pub fn flat() -> &'static dyn RoadProfile<f64> {
    &FlatRoad
}

/// A drum of radius `radius` (m) under a standing spindle, its axis at `(0, −radius)` so that
/// its top is at the origin, turning with its top toward −x at `angular_velocity` (rad/s), with
/// an optional cleat on it: the reduced model's view of the full model's
/// [`Surface::Drum`](crate::full::Surface) road, as a height over x.
///
/// The cleat raises the surface along the drum's radius by its profile height `p(s)` at the
/// drum's material coordinate `s = Rd·φ + travel` (`φ` from the top, toward +x, as in
/// [`crate::full::Road::local`]; `travel` is how far the surface has turned, `Rd·ω·t`). The
/// height over `x` is that of the highest surface point there (see [`DrumRoad::height`]). The
/// surface moves as the drum turns: `(−ω·(z + Rd), ω·x)`.
#[derive(Clone, Copy, Debug)]
pub struct DrumRoad<'a> {
    /// Drum radius, m.
    pub radius: f64,
    /// Angular velocity, rad/s, positive with the top moving toward −x.
    pub angular_velocity: f64,
    /// How far the surface has turned past the top, m (`Rd·ω·t`).
    pub travel: f64,
    /// The cleat on the drum, in the drum's material coordinate.
    pub cleat: Option<&'a crate::full::Cleat>,
}

/// Bisection steps for the surface point over x where the cleat may be: the bracket, at most
/// `|x|·h/Rd²/DRUM_SCAN` wide, shrinks below 1e-15 rad.
const DRUM_BISECTIONS: usize = 44;
/// Samples of the bracket before the bisection, so that it takes the highest of several
/// surface points over x (at a cleat's sides).
const DRUM_SCAN: usize = 16;

impl DrumRoad<'_> {
    fn profile(&self, phi: f64) -> f64 {
        self.cleat
            .map_or(0.0, |c| c.height(self.radius * phi + self.travel))
    }
}

impl RoadProfile<f64> for DrumRoad<'_> {
    /// The highest surface point over `x`: at the root of `(Rd + p(φ))·sin φ = x` nearest the
    /// top, between the cleat top's angle and the base circle's, `z = (Rd + p)·cos φ − Rd`
    /// (the base circle's point where no cleat is); `−Rd` beyond the drum's width.
    fn height(&self, x: f64) -> f64 {
        let rd = self.radius;
        if x.is_nan() || x.abs() >= rd {
            return -rd;
        }
        let base = (x / rd).asin();
        let on_base = rd * base.cos() - rd;
        let top = self.max_height();
        let (Some(cleat), true) = (self.cleat, top > 0.0) else {
            return on_base;
        };
        // The surface over x lies between the base circle's angle and the cleat top's.
        let high = (x / (rd + top)).asin();
        let (c0, c1) = cleat.extent();
        let s = |phi: f64| rd * phi + self.travel;
        if s(base.max(high)) < c0 || s(base.min(high)) > c1 {
            return on_base;
        }
        // The highest surface point over x: the first angle from the cleat top's toward the
        // base circle's at which the surface reaches out to |x| (`g >= 0`), on a grid of
        // DRUM_SCAN, then bisected; the base circle's point if none (it is a root itself).
        let g = |phi: f64| (rd + self.profile(phi)) * phi.sin().abs() - x.abs();
        let (mut a, mut b) = (high, base);
        let mut found = false;
        for k in 1..=DRUM_SCAN {
            let phi = high + (base - high) * (k as f64 / DRUM_SCAN as f64);
            if g(phi) >= 0.0 {
                b = phi;
                found = true;
                break;
            }
            a = phi;
        }
        if !found {
            return on_base;
        }
        for _ in 0..DRUM_BISECTIONS {
            let mid = 0.5 * (a + b);
            if g(mid) >= 0.0 {
                b = mid;
            } else {
                a = mid;
            }
        }
        let phi = 0.5 * (a + b);
        (rd + self.profile(phi)) * phi.cos() - rd
    }
    fn max_height(&self) -> f64 {
        self.cleat.map_or(0.0, crate::full::Cleat::max_height)
    }
    fn surface_velocity(&self, x: f64, z: f64) -> [f64; 2] {
        let w = self.angular_velocity;
        [-w * (z + self.radius), w * x]
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::full::{Cleat, CleatShape, Road, Surface};

    /// `with_size!` has an instance for every entry of `SIZES` and refuses any other.
    #[test]
    fn every_supported_size_dispatches() {
        fn size<const N: usize, const M: usize>() -> Result<(usize, usize)> {
            Ok((N, M))
        }
        for (n, m) in SIZES {
            assert_eq!(with_size!((n, m), size()).unwrap(), (n, m));
        }
        let e = with_size!((9, 16), size()).unwrap_err().to_string();
        assert!(
            e.contains("--modes/--elements") && e.contains("(9, 16)"),
            "{e}"
        );
    }

    /// `least_rate` against the constructor: accepted there, refused 10 Hz lower.
    #[test]
    fn the_least_rate_is_accepted_and_ten_hertz_less_is_not() {
        let tire = TireFile::load_or_default(None).unwrap();
        let p = params_from_tire(&tire).unwrap();
        fn check(least: Option<f64>, ok: impl Fn(f64) -> bool) {
            let r = least.unwrap();
            assert!(ok(r) && !ok(r - 10.0), "{r} Hz");
            // The conformance tests' bounds: (12, 24) from 2.25-2.5 kHz, (16, 64) 2.75-3 kHz.
            assert!((2_250.0..=3_000.0).contains(&r), "{r} Hz");
        }
        check(least_rate::<12, 24>(&p), |r| {
            Coefficients::<f64, 12, 24>::new(&p, r).is_ok()
        });
        check(least_rate::<16, 64>(&p), |r| {
            Coefficients::<f64, 16, 64>::new(&p, r).is_ok()
        });
        // A tread with 100 N s/m^3 of radial damping is refused at every supported rate (the
        // least at 50 kHz is about 490 N s/m^3 at (16, 64)).
        let mut soft = p;
        soft.tread_radial_damping = 100.0;
        assert_eq!(least_rate::<16, 64>(&soft), None);
    }

    /// At the lowest rate the constructor accepts for (12, 24), 2.5 kHz, the settling
    /// coefficients' heavy damping is refused (the step takes the tread's damping explicitly);
    /// the rigs then settle with less, and the model still settles under a standing load.
    #[test]
    fn the_rigs_settle_at_the_lowest_accepted_rate() {
        let tire = crate::tire_file::TireFile::load_or_default(None).unwrap();
        let p = params_from_tire(&tire).unwrap();
        let mut heavy = p;
        heavy.damping_ratios = [SETTLE_DAMPING; 3];
        assert!(Coefficients::<f64, 12, 24>::new(&heavy, 2_500.0).is_err());
        let mut model = build(&p, 2_500.0, 12, 24).unwrap();
        let r0 = tire.unloaded_radius.unwrap();
        let o = settle_at(&mut *model, &FlatRoad, [0.0, r0 - 0.0145], 1.0);
        assert!(o.fz > 4_000.0 && o.fz < 5_000.0, "{}", o.fz);
    }

    /// The drum's surface as a height over x lies on the full model's drum, whose clearance
    /// is computed in the drum's polar coordinates ([`Road::clearance`]): with no cleat on the
    /// base circle, and over a 10 mm semicircular and a 14 mm square cleat (their sides
    /// included) as they turn past the top. Its surface velocity is the full model's.
    #[test]
    fn the_drum_surface_lies_on_the_full_model_drum() {
        let (radius, w) = (1.25, 30.0 / 3.6 / 1.25);
        for shape in [
            CleatShape::Semicircular { radius: 0.01 },
            CleatShape::Rectangular {
                height: 0.014,
                width: 0.014,
            },
        ] {
            let cleat = Cleat::new(&shape, 0.3).unwrap();
            let full = Road {
                surface: Surface::Drum {
                    radius,
                    angular_velocity: w,
                },
                cleat: Some(cleat.clone()),
            };
            let mut worst: f64 = 0.0;
            let mut on_cleat = 0;
            for t in [0.0, 0.03, 0.036, 0.042] {
                let drum = DrumRoad {
                    radius,
                    angular_velocity: w,
                    travel: radius * w * t,
                    cleat: Some(&cleat),
                };
                for i in -400..=400 {
                    let x = 2.5e-4 * f64::from(i);
                    let z = drum.height(x);
                    if full.local([x, z], t).1 > 1e-4 {
                        on_cleat += 1;
                    }
                    worst = worst.max(full.clearance([x, z], t).abs());
                    let (a, b) = (drum.surface_velocity(x, z), full.surface_velocity([x, z]));
                    assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
                }
            }
            // The cleat was under the samples at three of the times (0.25 mm apart), and every
            // point lies on the surface to well below a micrometre.
            assert!(on_cleat > 150, "{shape:?}: {on_cleat}");
            assert!(worst < 1e-7, "{shape:?}: {worst} m off the surface");
        }
        let bare = DrumRoad {
            radius,
            angular_velocity: 0.0,
            travel: 0.0,
            cleat: None,
        };
        let x = 0.1_f64;
        assert!((bare.height(x) - ((radius * radius - x * x).sqrt() - radius)).abs() < 1e-15);
        assert_eq!(bare.max_height(), 0.0);
    }
}
