//! The simple enveloping model of Eqs. 16-19 (after Pacejka), for a cleat of width and
//! height `h` centred under the wheel.
//!
//! ```text
//! R0·π = R1·(π - φ1) + a + γ·h                                  (Eq. 16, inextensible belt)
//! RL = R1·cos φ1,   a = RL·tan φ1                               (Eq. 17)
//! d(φ) = R0·cos φ - RL                                          (Eq. 18)
//! Fz = kr·(R0 - RL + h)·h + 2·kr·∫_{φ0}^{φ1} d(φ) ds,  φ0 = h/(2·RL)   (Eq. 19)
//! ```
//!
//! `R0` is the unloaded radius, `RL` the loaded radius (wheel centre to flat road), `γ` the
//! envelopment factor and `kr` the radial stiffness per unit length (N/m²). Along a flat
//! footprint the exact line element is `ds = RL/cos²φ dφ`; the paper prints `RL/cos φ dφ`,
//! which changes the result by at most 0.3 %. Both are offered ([`LineElement`]) and both
//! integrals are in closed form:
//!
//! ```text
//! exact:   ∫ d ds = RL·(R0·ln(sec φ + tan φ) - RL·tan φ)
//! printed: ∫ d ds = RL·(R0·φ - RL·ln(sec φ + tan φ))
//! ```
//!
//! The preload is applied under displacement control, so the normalised cleat-centre force
//! is `Fz(h)/Fz(0)` at the same `RL` ([`EnvelopeModel::normalised_force`]).
//!
//! This model gets the trend right (the ratio falls with deflection) but no single `kr` and
//! `γ` give both the measured rise above 1.8 at 2670 N and the near 1.0 at 9790 N of the
//! paper's Fig. 11; its own Fig. 12 claims only the trend.

use core::f64::consts::{FRAC_PI_2, PI};

/// The line element used along the footprint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum LineElement {
    /// `ds = RL/cos²φ dφ`, exact for a flat footprint (default).
    Exact,
    /// `ds = RL/cos φ dφ`, as printed with Eq. 19.
    Printed,
}

/// Which model input is bad.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum EnvelopeField {
    /// `R0`.
    UnloadedRadius,
    /// `h`.
    CleatSize,
    /// `γ`.
    EnvelopmentFactor,
    /// `kr`.
    RadialStiffness,
    /// `RL`.
    LoadedRadius,
}

/// Errors of the enveloping model.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum EnvelopeError {
    /// A parameter is out of range: `R0 > 0`, `h >= 0`, `0 <= γ`, `kr > 0`, all finite.
    BadParameter(EnvelopeField, f64),
    /// The loaded radius is not in `(0, R0 - γh/π)`: the tire does not touch the road (or the
    /// cleat takes up more belt than the deflection frees).
    NoContact {
        /// Loaded radius given, m.
        loaded_radius: f64,
        /// Largest loaded radius with contact, m.
        max_loaded_radius: f64,
    },
}

impl core::fmt::Display for EnvelopeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            EnvelopeError::BadParameter(field, v) => {
                let (name, need) = match field {
                    EnvelopeField::UnloadedRadius => ("unloaded radius R0", "> 0"),
                    EnvelopeField::CleatSize => ("cleat size h", ">= 0"),
                    EnvelopeField::EnvelopmentFactor => ("envelopment factor gamma", ">= 0"),
                    EnvelopeField::RadialStiffness => ("radial stiffness kr", "> 0"),
                    EnvelopeField::LoadedRadius => ("loaded radius RL", "> 0"),
                };
                write!(f, "{name} = {v} must be finite and {need}")
            }
            EnvelopeError::NoContact {
                loaded_radius,
                max_loaded_radius,
            } => write!(
                f,
                "loaded radius {loaded_radius} m gives no footprint: it must be below \
                 {max_loaded_radius} m (R0 - gamma*h/pi)"
            ),
        }
    }
}

/// The enveloping model's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct EnvelopeModel {
    unloaded_radius: f64,
    cleat_size: f64,
    envelopment_factor: f64,
    radial_stiffness: f64,
    line_element: LineElement,
}

/// The footprint geometry and force at one loaded radius.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct EnvelopePoint {
    /// Footprint half-angle `φ1`, rad.
    pub footprint_angle: f64,
    /// Radius of the free belt `R1`, m.
    pub free_radius: f64,
    /// Footprint half-length `a`, m.
    pub footprint_half_length: f64,
    /// Vertical force `Fz`, N (Eq. 19).
    pub force: f64,
}

/// Bisection steps for `φ1`: halving `π/2` 100 times resolves it far below f64 resolution.
const BISECTION_STEPS: usize = 100;

fn ln_sec_tan(phi: f64) -> f64 {
    libm::log(1.0 / libm::cos(phi) + libm::tan(phi))
}

impl EnvelopeModel {
    /// Validates the parameters (SI units).
    ///
    /// # Errors
    /// [`EnvelopeError::BadParameter`] names the bad field.
    pub fn new(
        unloaded_radius: f64,
        cleat_size: f64,
        envelopment_factor: f64,
        radial_stiffness: f64,
        line_element: LineElement,
    ) -> Result<Self, EnvelopeError> {
        let check = |field, v: f64, ok: bool| {
            if v.is_finite() && ok {
                Ok(())
            } else {
                Err(EnvelopeError::BadParameter(field, v))
            }
        };
        check(
            EnvelopeField::UnloadedRadius,
            unloaded_radius,
            unloaded_radius > 0.0,
        )?;
        check(EnvelopeField::CleatSize, cleat_size, cleat_size >= 0.0)?;
        check(
            EnvelopeField::EnvelopmentFactor,
            envelopment_factor,
            envelopment_factor >= 0.0,
        )?;
        check(
            EnvelopeField::RadialStiffness,
            radial_stiffness,
            radial_stiffness > 0.0,
        )?;
        Ok(Self {
            unloaded_radius,
            cleat_size,
            envelopment_factor,
            radial_stiffness,
            line_element,
        })
    }

    /// The same model with another cleat size (`h = 0`: flat road).
    #[must_use]
    pub fn with_cleat(self, cleat_size: f64) -> Self {
        Self { cleat_size, ..self }
    }

    /// The largest loaded radius with a footprint, `R0 - γh/π`, m.
    #[must_use]
    pub fn max_loaded_radius(&self) -> f64 {
        self.unloaded_radius - self.envelopment_factor * self.cleat_size / PI
    }

    fn integral(&self, rl: f64, phi: f64) -> f64 {
        let r0 = self.unloaded_radius;
        match self.line_element {
            LineElement::Exact => rl * (r0 * ln_sec_tan(phi) - rl * libm::tan(phi)),
            LineElement::Printed => rl * (r0 * phi - rl * ln_sec_tan(phi)),
        }
    }

    /// Footprint geometry and force at loaded radius `RL` (m).
    ///
    /// If the cleat is wider than the footprint (`φ0 >= φ1`) only the term under the cleat is
    /// kept.
    ///
    /// # Errors
    /// [`EnvelopeError::NoContact`] when `RL` gives no footprint;
    /// [`EnvelopeError::BadParameter`] for a non-positive `RL`.
    pub fn evaluate(&self, loaded_radius: f64) -> Result<EnvelopePoint, EnvelopeError> {
        let rl = loaded_radius;
        if !(rl.is_finite() && rl > 0.0) {
            return Err(EnvelopeError::BadParameter(EnvelopeField::LoadedRadius, rl));
        }
        let max = self.max_loaded_radius();
        if rl >= max {
            return Err(EnvelopeError::NoContact {
                loaded_radius: rl,
                max_loaded_radius: max,
            });
        }
        let (r0, h) = (self.unloaded_radius, self.cleat_size);
        // Eq. 16 with Eq. 17 substituted: RL·((π-φ)/cos φ + tan φ) = R0·π - γh, increasing in φ.
        let target = r0 * PI - self.envelopment_factor * h;
        let g = |phi: f64| rl * ((PI - phi) / libm::cos(phi) + libm::tan(phi)) - target;
        let (mut lo, mut hi) = (0.0_f64, FRAC_PI_2);
        for _ in 0..BISECTION_STEPS {
            let mid = 0.5 * (lo + hi);
            if g(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let phi1 = 0.5 * (lo + hi);
        let phi0 = h / (2.0 * rl);
        let kr = self.radial_stiffness;
        let under = kr * (r0 - rl + h) * h; // Eq. 19, under the cleat
        let outside = if phi0 < phi1 {
            2.0 * kr * (self.integral(rl, phi1) - self.integral(rl, phi0)) // Eq. 19
        } else {
            0.0
        };
        Ok(EnvelopePoint {
            footprint_angle: phi1,
            free_radius: rl / libm::cos(phi1),           // Eq. 17
            footprint_half_length: rl * libm::tan(phi1), // Eq. 17
            force: under + outside,
        })
    }

    /// The normalised cleat-centre force `Fz(h)/Fz(0)` at the same loaded radius.
    ///
    /// # Errors
    /// As [`Self::evaluate`], for either road.
    pub fn normalised_force(&self, loaded_radius: f64) -> Result<f64, EnvelopeError> {
        let with = self.evaluate(loaded_radius)?.force;
        let flat = self.with_cleat(0.0).evaluate(loaded_radius)?.force;
        Ok(with / flat)
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the point of these checks
mod tests {
    use super::*;

    #[test]
    fn no_cleat_footprint_matches_inextensibility() {
        // With h = 0 the free belt plus the footprint chord keep the circumference.
        let m = EnvelopeModel::new(0.392, 0.0, 0.5, 1e5, LineElement::Exact).unwrap();
        let rl = 0.372;
        let p = m.evaluate(rl).unwrap();
        let len = p.free_radius * (PI - p.footprint_angle) + p.footprint_half_length;
        assert!((len - 0.392 * PI).abs() < 1e-12);
    }

    #[test]
    fn closed_form_matches_quadrature() {
        // Simpson's rule on the integrand, independent of the closed forms.
        let (r0, rl, a, b) = (0.392, 0.37, 0.02, 0.3);
        for le in [LineElement::Exact, LineElement::Printed] {
            let m = EnvelopeModel::new(r0, 0.0, 0.5, 1.0, le).unwrap();
            let f = |phi: f64| {
                let c = libm::cos(phi);
                let ds = match le {
                    LineElement::Exact => rl / (c * c),
                    LineElement::Printed => rl / c,
                };
                (r0 * c - rl) * ds
            };
            let n = 2000;
            let hstep = (b - a) / f64::from(n);
            let mut s = f(a) + f(b);
            for i in 1..n {
                let x = a + f64::from(i) * hstep;
                s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(x);
            }
            let quad = s * hstep / 3.0;
            let closed = m.integral(rl, b) - m.integral(rl, a);
            assert!((quad - closed).abs() < 1e-10, "{le:?}: {quad} vs {closed}");
        }
    }

    #[test]
    fn errors() {
        assert!(matches!(
            EnvelopeModel::new(0.0, 0.01, 0.5, 1.0, LineElement::Exact),
            Err(EnvelopeError::BadParameter(
                EnvelopeField::UnloadedRadius,
                _
            ))
        ));
        let m = EnvelopeModel::new(0.392, 0.014, 0.5, 1.0, LineElement::Exact).unwrap();
        assert!(matches!(
            m.evaluate(0.392),
            Err(EnvelopeError::NoContact { .. })
        ));
        assert!(matches!(
            m.evaluate(-1.0),
            Err(EnvelopeError::BadParameter(EnvelopeField::LoadedRadius, _))
        ));
    }
}
