//! Belt-ring frequencies of the non-rotating, fixed-spindle, unloaded tire.
//!
//! Eq. 3 of the paper gives, for wave number `n >= 1`,
//!
//! ```text
//! ŵ_n² = cB·n²(n²-1)²/(n²+1) + cI·(n²-1)²/(n²+1) + cR·n²/(n²+1) + cT/(n²+1)
//! ```
//!
//! and Eq. 10 gives the torsion mode, `w_tor² = cT`.
//!
//! These two equations together are not the linearisation of any single physical ring
//! (`ring-model.md`, "Which physical ring the formulas describe"). The *consistent* formulation
//! is the inextensible ring loaded by the inflation pressure as a follower load, whose tension
//! term is `cI·n²(n²-1)/(n²+1)`; its torsion mode is `cT`, which is also its Eq. 3 at `n = 0`.
//! Both are offered; [`Formulation`] picks one.

/// Which ring equation the coefficients belong to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Formulation {
    /// The paper's Eq. 3 for belt modes with Eq. 10 for torsion. Reproduces Table 2.
    Paper,
    /// The follower-pressure inextensible ring: tension term `cI·n²(n²-1)/(n²+1)`, torsion `cT`.
    /// The full and reduced models take their coefficients in this form.
    Consistent,
}

impl Formulation {
    /// Both formulations, paper first.
    pub const ALL: [Formulation; 2] = [Formulation::Paper, Formulation::Consistent];

    /// The other formulation.
    #[must_use]
    pub const fn other(self) -> Self {
        match self {
            Formulation::Paper => Formulation::Consistent,
            Formulation::Consistent => Formulation::Paper,
        }
    }

    /// Short lower-case name, as used in files and on the command line.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Formulation::Paper => "paper",
            Formulation::Consistent => "consistent",
        }
    }

    /// The factors multiplying `[cB, cI, cR, cT]` in `ŵ_n²` for a belt mode of real wave
    /// number `n` (Eq. 3, or its consistent form). Dimensionless.
    #[must_use]
    pub fn belt_factors(self, n: f64) -> [f64; 4] {
        let n2 = n * n;
        let m = n2 - 1.0;
        let d = n2 + 1.0;
        let inflation = match self {
            Formulation::Paper => m * m / d,       // Eq. 3
            Formulation::Consistent => n2 * m / d, // follower-pressure ring
        };
        [n2 * m * m / d, inflation, n2 / d, 1.0 / d]
    }

    /// The factors for a measured mode: the torsion mode (`wave_number == 0`) is the row
    /// `[0, 0, 0, 1]` of Eq. 10 in both formulations; belt modes use [`Self::belt_factors`].
    #[must_use]
    pub fn mode_factors(self, wave_number: u32) -> [f64; 4] {
        if wave_number == 0 {
            [0.0, 0.0, 0.0, 1.0] // Eq. 10
        } else {
            self.belt_factors(f64::from(wave_number))
        }
    }
}

/// The four ring coefficients of Eq. 4, in (rad/s)².
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct RingCoefficients {
    /// Bending coefficient `cB = 2π·EI/(mb·R³)`.
    pub c_b: f64,
    /// Inflation (belt-tension) coefficient `cI = 2π·TI/(mb·R)`.
    pub c_i: f64,
    /// Radial sidewall coefficient `cR = kR·AR/mb`.
    pub c_r: f64,
    /// Tangential (torsion) sidewall coefficient `cT = kT·AR/mb`.
    pub c_t: f64,
}

impl RingCoefficients {
    /// The coefficients as the array `[cB, cI, cR, cT]`.
    #[must_use]
    pub const fn to_array(self) -> [f64; 4] {
        [self.c_b, self.c_i, self.c_r, self.c_t]
    }

    /// Builds coefficients from `[cB, cI, cR, cT]`.
    #[must_use]
    pub const fn from_array(c: [f64; 4]) -> Self {
        Self {
            c_b: c[0],
            c_i: c[1],
            c_r: c[2],
            c_t: c[3],
        }
    }

    /// `ŵ²` in (rad/s)² for the given factor row: the dot product with `[cB, cI, cR, cT]`.
    /// No validation: fits with negative coefficients are evaluated too.
    #[must_use]
    pub fn omega_sq(self, factors: [f64; 4]) -> f64 {
        let c = self.to_array();
        factors[0] * c[0] + factors[1] * c[1] + factors[2] * c[2] + factors[3] * c[3]
    }
}

/// Names one of the four ring coefficients, for error reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Coefficient {
    /// `cB`.
    Bending,
    /// `cI`.
    Inflation,
    /// `cR`.
    Radial,
    /// `cT`.
    Tangential,
}

impl Coefficient {
    /// The field name used in files and JSON (`c_b`, `c_i`, `c_r`, `c_t`).
    #[must_use]
    pub const fn field(self) -> &'static str {
        match self {
            Coefficient::Bending => "c_b",
            Coefficient::Inflation => "c_i",
            Coefficient::Radial => "c_r",
            Coefficient::Tangential => "c_t",
        }
    }
}

/// Why a set of coefficients is not a physical ring.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum RingError {
    /// The coefficient is NaN or infinite.
    NotFinite(Coefficient),
    /// The coefficient is out of its physical range: `cR > 0`, `cT > 0`, `cI >= 0`, `cB >= 0`.
    OutOfRange(Coefficient, f64),
}

impl core::fmt::Display for RingError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            RingError::NotFinite(c) => write!(f, "{} is not a finite number", c.field()),
            RingError::OutOfRange(c, v) => {
                let need = match c {
                    Coefficient::Radial | Coefficient::Tangential => "> 0",
                    Coefficient::Bending | Coefficient::Inflation => ">= 0",
                };
                write!(
                    f,
                    "{} = {v} (rad/s)^2 is unphysical: it must be {need}",
                    c.field()
                )
            }
        }
    }
}

/// A validated belt ring: coefficients plus the formulation they belong to.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Ring {
    coefficients: RingCoefficients,
    formulation: Formulation,
}

/// The four components of Eq. 12/13, in Hz: `f_n = |(bending, inflation, radial, torsion)|`.
///
/// The paper gives the vector with `cB = 0` as `(x, y, z) = (inflation, radial, torsion)`;
/// the bending component generalises it.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Contributions {
    /// `sqrt(cB·n²(n²-1)²/(n²+1))/(2π)`, Hz.
    pub bending_hz: f64,
    /// `x = sqrt(cI·(n²-1)²/(n²+1))/(2π)` (paper form), Hz.
    pub inflation_hz: f64,
    /// `y = sqrt(cR·n²/(n²+1))/(2π)`, Hz.
    pub radial_hz: f64,
    /// `z = sqrt(cT/(n²+1))/(2π)`, Hz.
    pub torsion_hz: f64,
}

impl Contributions {
    /// The vector length, which equals `f_n` of Eq. 3 (Eq. 13).
    #[must_use]
    pub fn total_hz(&self) -> f64 {
        libm::sqrt(
            self.bending_hz * self.bending_hz
                + self.inflation_hz * self.inflation_hz
                + self.radial_hz * self.radial_hz
                + self.torsion_hz * self.torsion_hz,
        )
    }
}

impl Ring {
    /// Validates the coefficients: all finite, `cR > 0`, `cT > 0`, `cI >= 0`, `cB >= 0`.
    ///
    /// # Errors
    /// [`RingError`] names the first bad coefficient.
    pub fn new(
        coefficients: RingCoefficients,
        formulation: Formulation,
    ) -> Result<Self, RingError> {
        let named = [
            (Coefficient::Bending, coefficients.c_b, false),
            (Coefficient::Inflation, coefficients.c_i, false),
            (Coefficient::Radial, coefficients.c_r, true),
            (Coefficient::Tangential, coefficients.c_t, true),
        ];
        for (name, value, strict) in named {
            if !value.is_finite() {
                return Err(RingError::NotFinite(name));
            }
            if (strict && value <= 0.0) || (!strict && value < 0.0) {
                return Err(RingError::OutOfRange(name, value));
            }
        }
        Ok(Self {
            coefficients,
            formulation,
        })
    }

    /// The coefficients, (rad/s)².
    #[must_use]
    pub const fn coefficients(&self) -> RingCoefficients {
        self.coefficients
    }

    /// The formulation the coefficients belong to.
    #[must_use]
    pub const fn formulation(&self) -> Formulation {
        self.formulation
    }

    /// `ŵ_n²` in (rad/s)² at a real wave number `n >= 0` (Eq. 3 or its consistent form).
    ///
    /// This is the continuous dispersion ingredient. At `n = 0` the consistent form gives the
    /// torsion mode `cT`; the paper's Eq. 3 gives `cI + cT` there, which is not Eq. 10: use
    /// [`Self::torsion_omega`] for the torsion mode.
    #[must_use]
    pub fn omega_hat_sq(&self, n: f64) -> f64 {
        self.coefficients.omega_sq(self.formulation.belt_factors(n))
    }

    /// Frequency of belt mode `n >= 1` in Hz (Eq. 3); `n = 0` gives the torsion mode (Eq. 10).
    #[must_use]
    pub fn mode_frequency_hz(&self, wave_number: u32) -> f64 {
        let w2 = self
            .coefficients
            .omega_sq(self.formulation.mode_factors(wave_number));
        crate::rad_s_to_hz(libm::sqrt(w2))
    }

    /// Torsion mode angular frequency `sqrt(cT)` in rad/s (Eq. 10).
    #[must_use]
    pub fn torsion_omega(&self) -> f64 {
        libm::sqrt(self.coefficients.c_t)
    }

    /// The stiffness contributions of Eq. 12/13 for belt mode `n >= 1`, in Hz.
    #[must_use]
    pub fn contributions(&self, wave_number: u32) -> Contributions {
        let f = self.formulation.mode_factors(wave_number);
        let c = self.coefficients.to_array();
        let part = |k: usize| crate::rad_s_to_hz(libm::sqrt(f[k] * c[k]));
        Contributions {
            bending_hz: part(0),
            inflation_hz: part(1),
            radial_hz: part(2),
            torsion_hz: part(3),
        }
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the point of these checks
mod tests {
    use super::*;

    const BEST: RingCoefficients = RingCoefficients {
        c_b: 0.0,
        c_i: 29_089.0,
        c_r: 339_062.0,
        c_t: 78_681.0,
    };

    #[test]
    fn contributions_rebuild_eq3() {
        let ring = Ring::new(BEST, Formulation::Paper).unwrap();
        for n in 1..=8 {
            let c = ring.contributions(n);
            let rel = (c.total_hz() - ring.mode_frequency_hz(n)).abs() / ring.mode_frequency_hz(n);
            assert!(rel < 1e-12, "n = {n}: {rel}");
        }
        // ring-model.md: at n = 4, inflation/radial is about 1.10.
        let c4 = ring.contributions(4);
        let ratio = c4.inflation_hz / c4.radial_hz;
        assert!((ratio - 1.10).abs() < 0.01, "{ratio}");
    }

    #[test]
    fn consistent_torsion_is_eq3_at_zero() {
        let ring = Ring::new(BEST, Formulation::Consistent).unwrap();
        assert!((ring.omega_hat_sq(0.0) - BEST.c_t).abs() < 1e-9);
        let paper = Ring::new(BEST, Formulation::Paper).unwrap();
        assert!((paper.omega_hat_sq(0.0) - BEST.c_t - BEST.c_i).abs() < 1e-9);
    }

    #[test]
    fn rejects_unphysical() {
        let mut c = BEST;
        c.c_r = 0.0;
        assert_eq!(
            Ring::new(c, Formulation::Paper),
            Err(RingError::OutOfRange(Coefficient::Radial, 0.0))
        );
        c = BEST;
        c.c_i = f64::NAN;
        assert_eq!(
            Ring::new(c, Formulation::Paper),
            Err(RingError::NotFinite(Coefficient::Inflation))
        );
        c = BEST;
        c.c_b = -1.0;
        assert!(Ring::new(c, Formulation::Paper).is_err());
    }
}
