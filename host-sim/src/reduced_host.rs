//! The reduced model on the host: parameters from a tire file, a runtime choice of the const
//! generic sizes `(N, M)`, and the rigs' building blocks.

use crate::error::{Error, Result};
use crate::full::FullParams;
use crate::tire_file::TireFile;
use ringtire::reduced::{
    Coefficients, FlatRoad, Input, Output, RoadProfile, Spin, State, TireParams, step,
};

/// The highest speed the reduced model's coefficients are checked for: 150 km/h, m/s.
pub const MAX_SPEED: f64 = 150.0 / 3.6;
/// Footprint window half-angle of the contact elements, rad.
pub const FOOTPRINT_HALF_ANGLE: f64 = 0.5;
/// Damping ratio of the settling coefficients for quasistatic rigs.
pub const SETTLE_DAMPING: f64 = 0.5;
/// The (N, M) pairs the host supports.
pub const SIZES: [(usize, usize); 6] = [(8, 16), (12, 24), (16, 32), (16, 64), (24, 48), (32, 64)];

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

fn make<const N: usize, const M: usize>(
    p: &TireParams,
    rate_hz: f64,
) -> Result<Box<dyn ReducedModel>> {
    let dynamic = Coefficients::<f64, N, M>::new(p, rate_hz)
        .map_err(|e| Error::Model(format!("reduced model: {e}")))?;
    let mut ps = *p;
    ps.damping_ratios = [SETTLE_DAMPING; 3];
    let settle = Coefficients::<f64, N, M>::new(&ps, rate_hz)
        .map_err(|e| Error::Model(format!("reduced model (settling): {e}")))?;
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
    match (n, m) {
        (8, 16) => make::<8, 16>(p, rate_hz),
        (12, 24) => make::<12, 24>(p, rate_hz),
        (16, 32) => make::<16, 32>(p, rate_hz),
        (24, 48) => make::<24, 48>(p, rate_hz),
        (32, 64) => make::<32, 64>(p, rate_hz),
        (16, 64) => make::<16, 64>(p, rate_hz),
        _ => Err(Error::option(
            "--modes/--elements",
            format!("({n}, {m}) is not a supported size; use one of {SIZES:?}"),
        )),
    }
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
