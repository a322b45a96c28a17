//! The benchmarks' scenario: the bundled tire rolling at 30 km/h under about 4450 N on a flat
//! road, wheel free, at 10 kHz; the same as `ringtire-host-sim`'s `reduced_steps` example,
//! whose callgrind counts the README quotes.

use ringtire::float::Float;
use ringtire::reduced::{
    CoefficientError, Coefficients, FlatRoad, Input, Output, Spin, State, step,
};
use ringtire_host_sim::reduced_host::params_from_tire;
use ringtire_host_sim::tire_file::TireFile;
use std::hint::black_box;

/// The step rate, Hz.
pub const RATE_HZ: f64 = 10_000.0;
/// The forward speed, m/s (30 km/h).
pub const SPEED: f64 = 30.0 / 3.6;
/// The spindle's height above the road, m: 14.5 mm below the unloaded radius (about 4450 N).
pub const HEIGHT: f64 = 0.392 - 0.0145;
/// The free wheel's spin at the start, rad/s (its rolling speed at 30 km/h).
pub const START_SPIN: f64 = 22.46;
/// Steps run by [`Rolling::new`] before it returns, to reach steady rolling contact.
pub const SETTLE_STEPS: usize = 3_000;

/// The reduced model rolling steadily (see the module's text).
pub struct Rolling<T: Float, const N: usize, const M: usize> {
    coefficients: Coefficients<T, N, M>,
    state: State<T, N, M>,
    x: T,
    v: T,
    z: T,
    dx: T,
}

/// Why the scenario could not be set up.
#[derive(Debug)]
pub enum SetupError {
    /// The bundled tire file did not load or convert.
    Tire(String),
    /// The reduced model's constructor refused the size or rate.
    Coefficients(CoefficientError),
}

impl<T: Float, const N: usize, const M: usize> Rolling<T, N, M> {
    /// Builds the coefficients for the bundled tire and rolls [`SETTLE_STEPS`] steps.
    ///
    /// # Errors
    /// The bundled tire's file or parameters, or the constructor's refusal.
    pub fn new() -> Result<Self, SetupError> {
        let tire = TireFile::load_or_default(None).map_err(|e| SetupError::Tire(e.to_string()))?;
        let p = params_from_tire(&tire).map_err(|e| SetupError::Tire(e.to_string()))?;
        let coefficients =
            Coefficients::<T, N, M>::new(&p, RATE_HZ).map_err(SetupError::Coefficients)?;
        let mut r = Self {
            coefficients,
            state: State::rest(),
            x: T::ZERO,
            v: T::from_f64(SPEED),
            z: T::from_f64(HEIGHT),
            dx: T::from_f64(SPEED / RATE_HZ),
        };
        r.step_with(Spin::Speed(T::from_f64(START_SPIN)));
        for _ in 1..SETTLE_STEPS {
            r.advance();
            r.step();
        }
        Ok(r)
    }

    /// Moves the spindle on by one step's travel.
    pub fn advance(&mut self) {
        self.x += self.dx;
    }

    /// One step at the spindle's present position, the wheel free. Nothing but the step itself
    /// operates on `T` here, so [`crate::flops`] counts the step alone.
    pub fn step(&mut self) -> Output<T> {
        self.step_with(Spin::Torque(T::ZERO))
    }

    fn step_with(&mut self, spin: Spin<T>) -> Output<T> {
        let input = Input {
            spindle_position: [black_box(self.x), self.z],
            spindle_velocity: [self.v, T::ZERO],
            spin,
            friction: T::ONE,
            road: &FlatRoad,
        };
        step(&self.coefficients, &mut self.state, &input)
    }
}
