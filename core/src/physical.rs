//! Conversion between ring coefficients and physical quantities: Eq. 4, 14 and 15.
//!
//! ```text
//! cB = 2π·EI/(mb·R³)   cI = 2π·TI/(mb·R)   cR = kR·AR/mb   cT = kT·AR/mb     (Eq. 4a-d)
//! AR = 2π·R·b                                    (belt surface area)
//! T_hoop = p·R·b                                                           (Eq. 14)
//! cI ≈ 2π·T_hoop/(mb·R) = p/(R·h·ρ_B)                                      (Eq. 15)
//! ```
//!
//! `kR` and `kT` are bedding stiffnesses per unit belt area, N/m³; multiplied by the belt width
//! they give stiffness per unit circumferential length, N/m².
//!
//! For [`Formulation::Consistent`](crate::Formulation::Consistent) coefficients, Eq. 4 read
//! literally is the follower-pressure ring (b) of `ring-model.md`: unpreloaded sidewall springs,
//! belt tension balancing the pressure. The dead-load pretension ring (a) describes the same
//! frequencies with `cR_a = cR + cI` and `cT_a = cT - cI` ([`dead_load_equivalent`]), and so maps
//! to different `kR`, `kT`.

use crate::TWO_PI;
use crate::ring::RingCoefficients;

/// Belt mass and geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Belt {
    /// Belt mass `mb`, kg.
    pub mass: f64,
    /// Belt radius `R`, m.
    pub radius: f64,
    /// Belt width `b`, m.
    pub width: f64,
}

/// Which belt quantity is bad.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum BeltField {
    /// [`Belt::mass`].
    Mass,
    /// [`Belt::radius`].
    Radius,
    /// [`Belt::width`].
    Width,
    /// An inflation pressure.
    Pressure,
}

/// A belt quantity that is not finite and positive.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct BeltError {
    /// The bad field.
    pub field: BeltField,
    /// Its value.
    pub value: f64,
}

impl core::fmt::Display for BeltError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let name = match self.field {
            BeltField::Mass => "belt mass",
            BeltField::Radius => "belt radius",
            BeltField::Width => "belt width",
            BeltField::Pressure => "pressure",
        };
        write!(f, "{name} = {} must be finite and > 0", self.value)
    }
}

fn positive(field: BeltField, value: f64) -> Result<f64, BeltError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(BeltError { field, value })
    }
}

impl Belt {
    /// Validates a belt: mass, radius and width finite and positive.
    ///
    /// # Errors
    /// [`BeltError`] names the bad field.
    pub fn new(mass: f64, radius: f64, width: f64) -> Result<Self, BeltError> {
        Ok(Self {
            mass: positive(BeltField::Mass, mass)?,
            radius: positive(BeltField::Radius, radius)?,
            width: positive(BeltField::Width, width)?,
        })
    }

    /// Belt surface area `AR = 2π·R·b`, m².
    #[must_use]
    pub fn area(&self) -> f64 {
        TWO_PI * self.radius * self.width
    }

    /// Hoop tension `T_hoop = p·R·b` of an inflated hoop without sidewalls, N (Eq. 14).
    ///
    /// # Errors
    /// A non-positive or non-finite pressure (Pa).
    pub fn hoop_tension(&self, pressure: f64) -> Result<f64, BeltError> {
        let p = positive(BeltField::Pressure, pressure)?;
        Ok(p * self.radius * self.width) // Eq. 14
    }

    /// The hoop estimate of the inflation coefficient, `cI ≈ 2π·T_hoop/(mb·R)`, (rad/s)²
    /// (Eq. 15). The sidewalls carry part of the pressure load, so a fitted `cI` is smaller.
    ///
    /// # Errors
    /// A non-positive or non-finite pressure (Pa).
    pub fn hoop_inflation_coefficient(&self, pressure: f64) -> Result<f64, BeltError> {
        Ok(TWO_PI * self.hoop_tension(pressure)? / (self.mass * self.radius)) // Eq. 15
    }

    /// Physical quantities from ring coefficients (Eq. 4 solved for EI, TI, kR, kT).
    #[must_use]
    pub fn to_physical(&self, c: RingCoefficients) -> PhysicalRing {
        let (m, r) = (self.mass, self.radius);
        PhysicalRing {
            bending_stiffness: c.c_b * m * r * r * r / TWO_PI, // Eq. 4a
            tension: c.c_i * m * r / TWO_PI,                   // Eq. 4b
            radial_stiffness: c.c_r * m / self.area(),         // Eq. 4c
            tangential_stiffness: c.c_t * m / self.area(),     // Eq. 4d
        }
    }

    /// Ring coefficients from physical quantities (Eq. 4).
    #[must_use]
    pub fn to_coefficients(&self, p: PhysicalRing) -> RingCoefficients {
        let (m, r) = (self.mass, self.radius);
        RingCoefficients {
            c_b: TWO_PI * p.bending_stiffness / (m * r * r * r), // Eq. 4a
            c_i: TWO_PI * p.tension / (m * r),                   // Eq. 4b
            c_r: p.radial_stiffness * self.area() / m,           // Eq. 4c
            c_t: p.tangential_stiffness * self.area() / m,       // Eq. 4d
        }
    }
}

/// The physical ring quantities of Eq. 4.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PhysicalRing {
    /// Belt in-plane bending stiffness `EI`, N·m².
    pub bending_stiffness: f64,
    /// Belt circumferential tension `TI`, N.
    pub tension: f64,
    /// Radial sidewall bedding stiffness `kR`, N/m³.
    pub radial_stiffness: f64,
    /// Tangential sidewall bedding stiffness `kT`, N/m³.
    pub tangential_stiffness: f64,
}

/// The dead-load pretension ring (a) with the same frequencies as consistent coefficients (b):
/// `(cB, cI, cR + cI, cT - cI)` (`ring-model.md`, "Which physical ring the formulas describe").
#[must_use]
pub fn dead_load_equivalent(consistent: RingCoefficients) -> RingCoefficients {
    RingCoefficients {
        c_r: consistent.c_r + consistent.c_i,
        c_t: consistent.c_t - consistent.c_i,
        ..consistent
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the point of these checks
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let belt = Belt::new(8.75, 0.371, 0.175).unwrap();
        let c = RingCoefficients {
            c_b: 120.0,
            c_i: 29_089.0,
            c_r: 339_062.0,
            c_t: 78_681.0,
        };
        let back = belt.to_coefficients(belt.to_physical(c)).to_array();
        for (a, b) in back.iter().zip(c.to_array()) {
            assert!((a - b).abs() < 1e-9 * b.abs());
        }
    }

    #[test]
    fn bad_belt() {
        assert_eq!(
            Belt::new(8.75, -0.1, 0.175),
            Err(BeltError {
                field: BeltField::Radius,
                value: -0.1
            })
        );
        let belt = Belt::new(8.75, 0.371, 0.175).unwrap();
        assert!(belt.hoop_tension(f64::NAN).is_err());
    }
}
