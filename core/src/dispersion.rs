//! Rolling dispersion of the belt ring: Eq. 2 (body-fixed frame) and Eq. 7/8 (fixed frame).
//!
//! For a travelling wave `w = A·exp(i(nθ + ωt))` on a ring spinning at `Ω` (rad/s, positive
//! when rolling forward), the body-fixed frequencies are (Eq. 2)
//!
//! ```text
//! ω_B = 2Ωn/(n²+1) ± sqrt(ŵ_n² - (n²-1)²Ω²/(n²+1)²)
//! ```
//!
//! and the fixed-frame ones `ω_I = ω_B - nΩ` (Eq. 7), which is Eq. 8:
//!
//! ```text
//! ω_I = -Ωn(n²-1)/(n²+1) ± sqrt(ŵ_n² - (n²-1)²Ω²/(n²+1)²)
//! ```
//!
//! `ŵ_n²` comes from the ring's formulation ([`Ring::omega_hat_sq`]) at a real wave number
//! `n >= 0`; a rolling tire admits non-integer wave numbers. When the radicand is negative the
//! ring has passed a critical speed, and the result is [`DispersionError::PastCriticalSpeed`],
//! never NaN. The centrifugal tension is not included (as in the paper).
//!
//! [`fixed_frame_centrifugal`] gives the same ring carrying its centrifugal hoop tension
//! `m'·(ΩR)²` (`m'` the belt's mass per length), as a physical rotating belt does. Its kinetic
//! energy in the body frame, `½m'R∫|ṙ + Ω×r|²dθ` with `r = (R + w)e_r + v·e_θ`, holds
//! `½m'RΩ²∫(2Rw + w² + v²)dθ`, and the inextensible ring keeps its length to second order,
//! `w + v' = −(w' − v)²/(2R)`, so `∫w dθ = −∫(w' − v)²dθ/(2R)`. For the mode `w = cos nθ`,
//! `v = −sin(nθ)/n` that adds `Ω²(n² − 1)²/(n² + 1)` per unit modal mass to the stiffness of
//! Eq. 2 (whose radicand is that of a body-frame stiffness `ŵ_n² − Ω²`), which cancels Eq. 8's
//! centripetal term in the fixed frame:
//!
//! ```text
//! ω_I = -Ωn(n²-1)/(n²+1) ± sqrt(ŵ_n² + n²(n²-1)²Ω²/(n²+1)²)
//! ```
//!
//! The radicand never vanishes: the tension grows with the speed as the wave speed does, so
//! there is no critical speed. At `n = 1` both forms agree.

use crate::ring::Ring;

/// The two roots of Eq. 2 or Eq. 8, rad/s: `plus` takes `+sqrt`, `minus` takes `-sqrt`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Branches {
    /// The `+` root, rad/s.
    pub plus: f64,
    /// The `-` root, rad/s.
    pub minus: f64,
}

/// Why a dispersion point cannot be evaluated.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum DispersionError {
    /// The wave number is negative or not finite.
    BadWaveNumber(f64),
    /// The spin rate is not finite.
    BadSpin(f64),
    /// The radicand `ŵ_n² - (n²-1)²Ω²/(n²+1)²` is negative: past the critical speed of this
    /// wave number. `critical_spin` is the spin (rad/s) at which it vanishes.
    PastCriticalSpeed {
        /// Wave number.
        wave_number: f64,
        /// Spin rate given, rad/s.
        spin: f64,
        /// Critical spin rate of this wave number, rad/s.
        critical_spin: f64,
    },
}

impl core::fmt::Display for DispersionError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            DispersionError::BadWaveNumber(n) => {
                write!(f, "wave number {n} must be finite and >= 0")
            }
            DispersionError::BadSpin(w) => write!(f, "spin rate {w} rad/s is not finite"),
            DispersionError::PastCriticalSpeed {
                wave_number,
                spin,
                critical_spin,
            } => write!(
                f,
                "n = {wave_number}: spin {:.3} Hz is past the critical speed {:.3} Hz of this \
                 wave number (Eq. 2/8 radicand < 0)",
                crate::rad_s_to_hz(*spin),
                crate::rad_s_to_hz(*critical_spin)
            ),
        }
    }
}

/// A finite wave number `n >= 0` and a finite spin, or the error naming the bad one.
fn check_inputs(n: f64, spin: f64) -> Result<(), DispersionError> {
    if !(n.is_finite() && n >= 0.0) {
        return Err(DispersionError::BadWaveNumber(n));
    }
    if !spin.is_finite() {
        return Err(DispersionError::BadSpin(spin));
    }
    Ok(())
}

/// Eq. 8's gyroscopic shift of both fixed-frame branches, `−Ωn(n²−1)/(n²+1)`, rad/s.
fn fixed_frame_shift(n: f64, spin: f64) -> f64 {
    let n2 = n * n;
    -spin * n * (n2 - 1.0) / (n2 + 1.0)
}

/// The square root of the common radicand of Eq. 2 and Eq. 8, and the `(n²+1)` helpers.
fn root(ring: &Ring, n: f64, spin: f64) -> Result<f64, DispersionError> {
    check_inputs(n, spin)?;
    let n2 = n * n;
    let g = (n2 - 1.0) / (n2 + 1.0);
    let w2 = ring.omega_hat_sq(n);
    let radicand = w2 - g * g * spin * spin;
    if radicand < 0.0 {
        return Err(DispersionError::PastCriticalSpeed {
            wave_number: n,
            spin,
            critical_spin: critical_spin(ring, n),
        });
    }
    Ok(libm::sqrt(radicand))
}

/// The spin rate (rad/s, >= 0) at which the radicand of Eq. 2/8 vanishes for wave number `n`:
/// `ŵ_n·(n²+1)/|n²-1|`. Infinite at `n = 1`, where there is no critical speed. Zero if
/// `ŵ_n² <= 0`.
#[must_use]
pub fn critical_spin(ring: &Ring, n: f64) -> f64 {
    let n2 = n * n;
    let w2 = ring.omega_hat_sq(n);
    if w2 <= 0.0 {
        return 0.0;
    }
    let g = libm::fabs((n2 - 1.0) / (n2 + 1.0));
    if g == 0.0 {
        f64::INFINITY
    } else {
        libm::sqrt(w2) / g
    }
}

/// Body-fixed frequencies, Eq. 2, rad/s, at wave number `n >= 0` and spin `spin` (rad/s).
///
/// # Errors
/// [`DispersionError`] for a bad argument or past the critical speed.
pub fn body_fixed(ring: &Ring, n: f64, spin: f64) -> Result<Branches, DispersionError> {
    let s = root(ring, n, spin)?;
    let shift = 2.0 * spin * n / (n * n + 1.0); // Eq. 2
    Ok(Branches {
        plus: shift + s,
        minus: shift - s,
    })
}

/// Fixed-frame (non-rotating) frequencies, Eq. 8, rad/s. Equal to [`body_fixed`] minus `nΩ`
/// (Eq. 7). At `n = 1` they do not depend on the spin.
///
/// # Errors
/// [`DispersionError`] for a bad argument or past the critical speed.
pub fn fixed_frame(ring: &Ring, n: f64, spin: f64) -> Result<Branches, DispersionError> {
    let s = root(ring, n, spin)?;
    let shift = fixed_frame_shift(n, spin);
    Ok(Branches {
        plus: shift + s,
        minus: shift - s,
    })
}

/// Fixed-frame frequencies of the ring carrying its centrifugal hoop tension (module docs),
/// rad/s: `plus` takes `+sqrt`.
///
/// # Errors
/// [`DispersionError::BadWaveNumber`], [`DispersionError::BadSpin`]; and
/// [`DispersionError::PastCriticalSpeed`] only where `ŵ_n² < 0` makes the radicand negative.
pub fn fixed_frame_centrifugal(
    ring: &Ring,
    n: f64,
    spin: f64,
) -> Result<Branches, DispersionError> {
    check_inputs(n, spin)?;
    let shift = fixed_frame_shift(n, spin);
    let radicand = ring.omega_hat_sq(n) + shift * shift;
    if radicand < 0.0 {
        return Err(DispersionError::PastCriticalSpeed {
            wave_number: n,
            spin,
            critical_spin: critical_spin(ring, n),
        });
    }
    let s = libm::sqrt(radicand);
    Ok(Branches {
        plus: shift + s,
        minus: shift - s,
    })
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the point of these checks
mod tests {
    use super::*;
    use crate::{Formulation, RingCoefficients};

    fn ring() -> Ring {
        Ring::new(
            RingCoefficients {
                c_b: 0.0,
                c_i: 29_089.0,
                c_r: 339_062.0,
                c_t: 78_681.0,
            },
            Formulation::Paper,
        )
        .unwrap()
    }

    #[test]
    fn eq7_links_the_frames() {
        let r = ring();
        let spin = crate::hz_to_rad_s(5.0);
        for i in 0..40 {
            let n = f64::from(i) * 0.25;
            let b = body_fixed(&r, n, spin).unwrap();
            let f = fixed_frame(&r, n, spin).unwrap();
            assert!((b.plus - n * spin - f.plus).abs() < 1e-9 * b.plus.abs().max(1.0));
            assert!((b.minus - n * spin - f.minus).abs() < 1e-9 * b.minus.abs().max(1.0));
        }
    }

    #[test]
    fn the_centrifugal_tension_adds_its_term_to_eq8s_radicand() {
        let r = ring();
        let spin = crate::hz_to_rad_s(15.0);
        for i in 0..40 {
            let n = f64::from(i) * 0.25;
            let e = fixed_frame(&r, n, spin).unwrap();
            let c = fixed_frame_centrifugal(&r, n, spin).unwrap();
            // Both split by ±sqrt about the same shift.
            assert!((e.plus + e.minus - c.plus - c.minus).abs() < 1e-9 * e.plus.abs());
            let half = |b: Branches| 0.5 * (b.plus - b.minus);
            let n2 = n * n;
            let term = spin * spin * (n2 - 1.0) * (n2 - 1.0) / (n2 + 1.0);
            let gap = half(c).powi(2) - half(e).powi(2);
            assert!(
                (gap - term).abs() < 1e-9 * half(c).powi(2),
                "n {n}: {gap} {term}"
            );
        }
        // n = 1 and a standing ring: the same as Eq. 8.
        assert_eq!(
            fixed_frame_centrifugal(&r, 1.0, spin).unwrap(),
            fixed_frame(&r, 1.0, spin).unwrap()
        );
        assert_eq!(
            fixed_frame_centrifugal(&r, 3.0, 0.0).unwrap(),
            fixed_frame(&r, 3.0, 0.0).unwrap()
        );
        // No critical speed.
        let wc = critical_spin(&r, 3.0);
        assert!(fixed_frame(&r, 3.0, 2.0 * wc).is_err());
        assert!(fixed_frame_centrifugal(&r, 3.0, 2.0 * wc).is_ok());
        assert!(matches!(
            fixed_frame_centrifugal(&r, f64::NAN, 0.0),
            Err(DispersionError::BadWaveNumber(_))
        ));
        assert!(matches!(
            fixed_frame_centrifugal(&r, 2.0, f64::INFINITY),
            Err(DispersionError::BadSpin(_))
        ));
    }

    #[test]
    fn critical_speed_is_an_error() {
        let r = ring();
        let n = 3.0;
        let wc = critical_spin(&r, n);
        assert!(fixed_frame(&r, n, 0.999 * wc).is_ok());
        match fixed_frame(&r, n, 1.001 * wc) {
            Err(DispersionError::PastCriticalSpeed { critical_spin, .. }) => {
                assert!((critical_spin - wc).abs() < 1e-9 * wc);
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            body_fixed(&r, -1.0, 0.0),
            Err(DispersionError::BadWaveNumber(_))
        ));
        assert!(matches!(
            body_fixed(&r, 1.0, f64::NAN),
            Err(DispersionError::BadSpin(_))
        ));
    }
}
