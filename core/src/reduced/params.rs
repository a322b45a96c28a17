//! Physical parameters of the reduced model (SI units, f64), validated once.

use crate::ring::RingCoefficients;

/// The tire data the reduced model is built from. The ring coefficients are in the consistent
/// formulation (`ring-model.md`): the follower-pressure inextensible ring.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct TireParams {
    /// Belt mass, kg.
    pub belt_mass: f64,
    /// Belt radius, m.
    pub belt_radius: f64,
    /// Tread thickness from the belt to the tread surface, m.
    pub tread_thickness: f64,
    /// Tread contact width, m.
    pub tread_width: f64,
    /// Consistent ring coefficients, (rad/s)².
    pub ring: RingCoefficients,
    /// Modal damping ratios of torsion, translation (n = 1) and n = 2.
    pub damping_ratios: [f64; 3],
    /// Tread radial stiffness per contact area, N/m³.
    pub tread_radial_stiffness: f64,
    /// Tread shear stiffness per contact area, N/m³.
    pub tread_shear_stiffness: f64,
    /// Tread radial damping per contact area, N·s/m³.
    pub tread_radial_damping: f64,
    /// Tread shear damping per contact area, N·s/m³.
    pub tread_shear_damping: f64,
    /// Ratio of sliding to static friction (the input gives the static coefficient).
    pub sliding_friction_ratio: f64,
    /// Sliding speed over which friction falls from static to sliding, m/s.
    pub friction_sliding_velocity: f64,
    /// Wheel inertia (rim and everything rotating with it), kg·m².
    pub wheel_inertia: f64,
    /// Half-angle of the footprint window that the contact elements cover, rad.
    pub footprint_half_angle: f64,
    /// Highest rolling speed the coefficients are checked for, m/s.
    pub max_speed: f64,
    /// Whether the rotating belt carries its centrifugal hoop tension `m'·(ΩR)²` (`m'` the
    /// belt's mass per length, `Ω` its spin): the physical rotating ring, as the full model
    /// is. `false` is Eq. 8, which leaves that tension out (the paper's free vibration, which
    /// acceptance item 1 checks).
    ///
    /// The inextensible ring's second-order length, `w + v' = −(w' − v)²/(2R)`, with the
    /// centrifugal potential `−½m'Ω²|r|²` adds `Ω²(n² − 1)²/(n² + 1)` to each flexible mode's
    /// stiffness per unit modal mass over Eq. 8's: in the fixed frame it cancels Eq. 8's
    /// centripetal softening `−Ω²(n² − 1)²/(n² + 1)` exactly, leaving the gyroscopic coupling.
    /// Free vibration is then `ω = ±g·Ω + √(g²Ω² + ω_n²)`, `g = n(n² − 1)/(n² + 1)`, with no
    /// critical speed, and the loaded footprint does not soften with speed.
    pub centrifugal_tension: bool,
}

/// Which parameter is bad.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ParamField {
    /// [`TireParams::belt_mass`].
    BeltMass,
    /// [`TireParams::belt_radius`].
    BeltRadius,
    /// [`TireParams::tread_thickness`].
    TreadThickness,
    /// [`TireParams::tread_width`].
    TreadWidth,
    /// `ring.c_b`.
    CB,
    /// `ring.c_i`.
    CI,
    /// `ring.c_r`.
    CR,
    /// `ring.c_t`.
    CT,
    /// [`TireParams::damping_ratios`].
    DampingRatio,
    /// [`TireParams::tread_radial_stiffness`].
    TreadRadialStiffness,
    /// [`TireParams::tread_shear_stiffness`].
    TreadShearStiffness,
    /// [`TireParams::tread_radial_damping`].
    TreadRadialDamping,
    /// [`TireParams::tread_shear_damping`].
    TreadShearDamping,
    /// [`TireParams::sliding_friction_ratio`].
    SlidingFrictionRatio,
    /// [`TireParams::friction_sliding_velocity`].
    FrictionSlidingVelocity,
    /// [`TireParams::wheel_inertia`].
    WheelInertia,
    /// [`TireParams::footprint_half_angle`].
    FootprintHalfAngle,
    /// [`TireParams::max_speed`].
    MaxSpeed,
}

/// A parameter outside its range.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ParamError {
    /// The field.
    pub field: ParamField,
    /// Its value.
    pub value: f64,
}

impl core::fmt::Display for ParamError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{:?} = {} is out of range", self.field, self.value)
    }
}

impl TireParams {
    /// Checks every field: positive where a size or stiffness, non-negative where a damping,
    /// damping ratios in [0, 1), the footprint half-angle in (0, π/2).
    ///
    /// # Errors
    /// [`ParamError`] names the first bad field.
    pub fn validate(&self) -> Result<(), ParamError> {
        use ParamField as F;
        let pos = [
            (F::BeltMass, self.belt_mass),
            (F::BeltRadius, self.belt_radius),
            (F::TreadThickness, self.tread_thickness),
            (F::TreadWidth, self.tread_width),
            (F::CR, self.ring.c_r),
            (F::CT, self.ring.c_t),
            (F::TreadRadialStiffness, self.tread_radial_stiffness),
            (F::TreadShearStiffness, self.tread_shear_stiffness),
            (F::FrictionSlidingVelocity, self.friction_sliding_velocity),
            (F::WheelInertia, self.wheel_inertia),
            (F::MaxSpeed, self.max_speed),
        ];
        for (field, value) in pos {
            if !(value.is_finite() && value > 0.0) {
                return Err(ParamError { field, value });
            }
        }
        let nonneg = [
            (F::CB, self.ring.c_b),
            (F::CI, self.ring.c_i),
            (F::TreadRadialDamping, self.tread_radial_damping),
            (F::TreadShearDamping, self.tread_shear_damping),
        ];
        for (field, value) in nonneg {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ParamError { field, value });
            }
        }
        for &z in &self.damping_ratios {
            if !(z.is_finite() && (0.0..1.0).contains(&z)) {
                return Err(ParamError {
                    field: F::DampingRatio,
                    value: z,
                });
            }
        }
        let r = self.sliding_friction_ratio;
        if !(r.is_finite() && r > 0.0 && r <= 1.0) {
            return Err(ParamError {
                field: F::SlidingFrictionRatio,
                value: r,
            });
        }
        let a = self.footprint_half_angle;
        if !(a.is_finite() && a > 0.0 && a < core::f64::consts::FRAC_PI_2) {
            return Err(ParamError {
                field: F::FootprintHalfAngle,
                value: a,
            });
        }
        Ok(())
    }
}

/// Parameters near the bundled P235/75R17's, for unit tests.
#[cfg(test)]
pub(crate) fn p235() -> TireParams {
    TireParams {
        belt_mass: 8.75,
        belt_radius: 0.371,
        tread_thickness: 0.021,
        tread_width: 0.18,
        ring: RingCoefficients {
            c_b: 0.0,
            c_i: 30448.0,
            c_r: 257_044.0,
            c_t: 66363.0,
        },
        damping_ratios: [0.03, 0.02, 0.02],
        tread_radial_stiffness: 2.5e8,
        tread_shear_stiffness: 6e7,
        tread_radial_damping: 5e4,
        tread_shear_damping: 2e4,
        sliding_friction_ratio: 0.8,
        friction_sliding_velocity: 2.0,
        wheel_inertia: 1.06,
        footprint_half_angle: 0.5,
        max_speed: 41.67,
        centrifugal_tension: false,
    }
}
