//! Identification of the ring coefficients from measured modes (the paper's Table 2).
//!
//! Ordinary unweighted least squares on `w²` in (rad/s)²: each belt mode `n` is the row of the
//! four factors of Eq. 3 (or of its consistent form), and the torsion mode is the row
//! `[0, 0, 0, 1]` of Eq. 10. See `ring-model.md`, "Identification from modal data".
//!
//! Validate, then fit: [`ModeSet::new`] checks the measured modes once; [`ModeSet::fit`] then
//! solves for one set of [`FitOptions`]. Nothing allocates: a mode set holds at most
//! [`MAX_MODES`] modes.

use crate::lstsq::{self, LstsqError};
use crate::ring::{Coefficient, Formulation, RingCoefficients};

/// Capacity of a [`ModeSet`]: torsion plus belt modes `n = 1..16` fit with room to spare.
pub const MAX_MODES: usize = 32;

/// One measured mode: `wave_number` 0 is the torsion mode.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct MeasuredMode {
    /// Circumferential wave number; 0 means the torsion mode.
    pub wave_number: u32,
    /// Measured natural frequency, Hz.
    pub frequency_hz: f64,
}

/// How the bending coefficient `cB` is treated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Bending {
    /// Fit `cB` with the other three.
    Fit,
    /// Fix `cB = 0` before the fit: three unknowns.
    Zero,
    /// Fit all four, then set `cB = 0` for the prediction ("cB → 0" in the paper's Fig. 3).
    ZeroAfterFit,
}

impl Bending {
    /// The command-line name: `fit`, `zero` or `zero-after`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Bending::Fit => "fit",
            Bending::Zero => "zero",
            Bending::ZeroAfterFit => "zero-after",
        }
    }
}

/// Options of one fit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FitOptions {
    /// Which ring equation to fit.
    pub formulation: Formulation,
    /// Treatment of `cB`.
    pub bending: Bending,
    /// Use the torsion mode and belt modes `n <= max_wave_number` only; `None` uses all.
    pub max_wave_number: Option<u32>,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            formulation: Formulation::Paper,
            bending: Bending::Fit,
            max_wave_number: None,
        }
    }
}

/// Why a list of measured modes was refused.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ModeError {
    /// More modes than [`MAX_MODES`].
    TooManyModes {
        /// The capacity, [`MAX_MODES`].
        capacity: usize,
    },
    /// The frequency of the mode at `index` is NaN or infinite.
    NonFiniteFrequency {
        /// Position in the input list.
        index: usize,
    },
    /// The frequency of the mode at `index` is zero or negative.
    NonPositiveFrequency {
        /// Position in the input list.
        index: usize,
        /// The value given, Hz.
        frequency_hz: f64,
    },
    /// Two modes share a wave number.
    DuplicateWaveNumber {
        /// The repeated wave number.
        wave_number: u32,
    },
}

impl core::fmt::Display for ModeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ModeError::TooManyModes { capacity } => {
                write!(f, "too many modes: at most {capacity} are supported")
            }
            ModeError::NonFiniteFrequency { index } => {
                write!(f, "mode {index}: frequency_hz is not a finite number")
            }
            ModeError::NonPositiveFrequency {
                index,
                frequency_hz,
            } => write!(f, "mode {index}: frequency_hz = {frequency_hz} must be > 0"),
            ModeError::DuplicateWaveNumber { wave_number } => {
                write!(f, "wave_number {wave_number} appears more than once")
            }
        }
    }
}

/// Why a fit has no acceptable result.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum FitError {
    /// Fewer modes selected than unknowns.
    TooFewModes {
        /// Modes selected by the options.
        modes: usize,
        /// Unknown coefficients.
        unknowns: usize,
    },
    /// The selected modes do not determine the coefficients (linearly dependent rows).
    Singular,
    /// The fit succeeded but a coefficient is physically meaningless (`cR <= 0`, `cT <= 0` or
    /// `cI < 0`). The fit is included so that it can be reported.
    Unphysical {
        /// The offending coefficient.
        coefficient: Coefficient,
        /// The complete fit.
        fit: Fit,
    },
}

impl core::fmt::Display for FitError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            FitError::TooFewModes { modes, unknowns } => write!(
                f,
                "{modes} modes selected but {unknowns} coefficients are unknown: \
                 add modes, raise --max-wave-number or fix cB = 0"
            ),
            FitError::Singular => write!(
                f,
                "the selected modes do not determine the coefficients (singular system)"
            ),
            FitError::Unphysical { coefficient, fit } => {
                let v = fit.coefficients.to_array()[*coefficient as usize];
                let need = match coefficient {
                    Coefficient::Inflation => ">= 0",
                    _ => "> 0",
                };
                write!(
                    f,
                    "the fit gives {} = {v:.1} (rad/s)^2, which is physically meaningless \
                     (it must be {need})",
                    coefficient.field()
                )
            }
        }
    }
}

/// The result of one fit.
///
/// Residuals and predictions are evaluated from the coefficients on demand, against the
/// [`ModeSet`] the fit came from, so the result stays small and `Copy`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Fit {
    /// The fitted coefficients, (rad/s)². With [`Bending::ZeroAfterFit`], `cB` is already 0.
    pub coefficients: RingCoefficients,
    /// `cB` as fitted, before [`Bending::ZeroAfterFit`] set it to zero; (rad/s)².
    pub fitted_c_b: f64,
    /// The options of the fit.
    pub options: FitOptions,
    /// Number of modes used.
    pub modes_used: usize,
    /// RMS of `f_predicted - f_measured` over the modes used, Hz.
    pub rms_error_hz: f64,
    /// RMS over every mode of the set, used or not, Hz.
    pub rms_error_all_hz: f64,
}

/// One mode's prediction and residual.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Residual {
    /// Wave number (0: torsion).
    pub wave_number: u32,
    /// Measured frequency, Hz.
    pub measured_hz: f64,
    /// Predicted frequency, Hz; NaN-free: a negative predicted `w²` gives `None`.
    pub predicted_hz: Option<f64>,
    /// Whether the mode was used in the fit.
    pub used: bool,
}

impl Residual {
    /// `predicted - measured`, Hz, if there is a real prediction.
    #[must_use]
    pub fn residual_hz(&self) -> Option<f64> {
        self.predicted_hz.map(|p| p - self.measured_hz)
    }
}

/// A validated list of measured modes, sorted by wave number.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ModeSet {
    modes: heapless::Vec<MeasuredMode, MAX_MODES>,
}

impl ModeSet {
    /// Validates measured modes: finite positive frequencies, distinct wave numbers, at most
    /// [`MAX_MODES`]. The set is kept sorted by wave number.
    ///
    /// # Errors
    /// [`ModeError`] names the first bad mode.
    pub fn new(modes: &[MeasuredMode]) -> Result<Self, ModeError> {
        if modes.len() > MAX_MODES {
            return Err(ModeError::TooManyModes {
                capacity: MAX_MODES,
            });
        }
        let mut out: heapless::Vec<MeasuredMode, MAX_MODES> = heapless::Vec::new();
        for (index, m) in modes.iter().enumerate() {
            if !m.frequency_hz.is_finite() {
                return Err(ModeError::NonFiniteFrequency { index });
            }
            if m.frequency_hz <= 0.0 {
                return Err(ModeError::NonPositiveFrequency {
                    index,
                    frequency_hz: m.frequency_hz,
                });
            }
            if out.iter().any(|o| o.wave_number == m.wave_number) {
                return Err(ModeError::DuplicateWaveNumber {
                    wave_number: m.wave_number,
                });
            }
            // Capacity was checked above.
            let _ = out.push(*m);
        }
        out.sort_unstable_by_key(|m| m.wave_number);
        Ok(Self { modes: out })
    }

    /// The modes, sorted by wave number.
    #[must_use]
    pub fn modes(&self) -> &[MeasuredMode] {
        &self.modes
    }

    fn selected(&self, max_wave_number: Option<u32>) -> impl Iterator<Item = &MeasuredMode> {
        self.modes
            .iter()
            .filter(move |m| max_wave_number.is_none_or(|k| m.wave_number <= k))
    }

    /// Fits the ring coefficients with the given options.
    ///
    /// # Errors
    /// [`FitError::TooFewModes`], [`FitError::Singular`], or [`FitError::Unphysical`] carrying
    /// the fit when `cR <= 0`, `cT <= 0` or `cI < 0`. A negative `cB` is reported by the
    /// paper itself (Table 2) and is not an error.
    pub fn fit(&self, options: FitOptions) -> Result<Fit, FitError> {
        let (first_col, unknowns) = match options.bending {
            Bending::Zero => (1, 3),
            Bending::Fit | Bending::ZeroAfterFit => (0, 4),
        };
        let mut a = [[0.0_f64; 4]; MAX_MODES];
        let mut b = [0.0_f64; MAX_MODES];
        let mut rows = 0;
        for (m, (row, rhs)) in self
            .selected(options.max_wave_number)
            .zip(a.iter_mut().zip(b.iter_mut()))
        {
            let f = options.formulation.mode_factors(m.wave_number);
            for (k, r) in row.iter_mut().take(unknowns).enumerate() {
                *r = f[k + first_col];
            }
            let w = crate::hz_to_rad_s(m.frequency_hz);
            *rhs = w * w;
            rows += 1;
        }
        if rows < unknowns {
            return Err(FitError::TooFewModes {
                modes: rows,
                unknowns,
            });
        }
        let x = lstsq::solve(&a, &b, rows, unknowns).map_err(|e| match e {
            LstsqError::Underdetermined => FitError::TooFewModes {
                modes: rows,
                unknowns,
            },
            LstsqError::RankDeficient => FitError::Singular,
        })?;
        let mut c = [0.0_f64; 4];
        c[first_col..].copy_from_slice(&x[..unknowns]);
        let fitted_c_b = c[0];
        if options.bending == Bending::ZeroAfterFit {
            c[0] = 0.0;
        }
        let coefficients = RingCoefficients::from_array(c);
        let mut fit = Fit {
            coefficients,
            fitted_c_b,
            options,
            modes_used: rows,
            rms_error_hz: 0.0,
            rms_error_all_hz: 0.0,
        };
        fit.rms_error_hz = self.rms_hz(&fit, true);
        fit.rms_error_all_hz = self.rms_hz(&fit, false);
        let checks = [
            (Coefficient::Radial, c[2] > 0.0),
            (Coefficient::Tangential, c[3] > 0.0),
            (Coefficient::Inflation, c[1] >= 0.0),
        ];
        if let Some((coefficient, _)) = checks.iter().find(|(_, ok)| !ok) {
            return Err(FitError::Unphysical {
                coefficient: *coefficient,
                fit,
            });
        }
        Ok(fit)
    }

    /// Fits the same options in both formulations; the entry for `options.formulation` first.
    pub fn fit_both(&self, options: FitOptions) -> [Result<Fit, FitError>; 2] {
        let other = FitOptions {
            formulation: options.formulation.other(),
            ..options
        };
        [self.fit(options), self.fit(other)]
    }

    /// Prediction and residual of every mode of the set for a fit.
    pub fn residuals<'a>(&'a self, fit: &'a Fit) -> impl Iterator<Item = Residual> + 'a {
        let k = fit.options.max_wave_number;
        self.modes.iter().map(move |m| {
            let w2 = fit
                .coefficients
                .omega_sq(fit.options.formulation.mode_factors(m.wave_number));
            Residual {
                wave_number: m.wave_number,
                measured_hz: m.frequency_hz,
                predicted_hz: (w2 >= 0.0).then(|| crate::rad_s_to_hz(libm::sqrt(w2))),
                used: k.is_none_or(|k| m.wave_number <= k),
            }
        })
    }

    /// RMS error in Hz over the used modes (`used_only`) or all modes. A mode whose predicted
    /// `w²` is negative counts with its whole measured frequency as error.
    fn rms_hz(&self, fit: &Fit, used_only: bool) -> f64 {
        let mut sum = 0.0;
        let mut count = 0usize;
        for r in self.residuals(fit).filter(|r| r.used || !used_only) {
            let e = r.residual_hz().unwrap_or(r.measured_hz);
            sum += e * e;
            count += 1;
        }
        if count == 0 {
            0.0
        } else {
            libm::sqrt(sum / count as f64)
        }
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the point of these checks
mod tests {
    use super::*;

    fn exp_modes() -> ModeSet {
        let f = [45.9, 70.8, 92.9, 113.6, 133.5];
        let modes: heapless::Vec<MeasuredMode, 8> = f
            .iter()
            .enumerate()
            .map(|(n, &frequency_hz)| MeasuredMode {
                wave_number: n as u32,
                frequency_hz,
            })
            .collect();
        ModeSet::new(&modes).unwrap()
    }

    #[test]
    fn exactly_determined_fit_has_zero_residual() {
        let set = exp_modes();
        let fit = set
            .fit(FitOptions {
                max_wave_number: Some(3),
                ..FitOptions::default()
            })
            .unwrap();
        assert_eq!(fit.modes_used, 4);
        assert!(fit.rms_error_hz < 1e-9, "{}", fit.rms_error_hz);
    }

    #[test]
    fn zero_after_keeps_fitted_cb() {
        let set = exp_modes();
        let fit = set
            .fit(FitOptions {
                bending: Bending::ZeroAfterFit,
                ..FitOptions::default()
            })
            .unwrap();
        assert!(fit.coefficients.c_b == 0.0 && fit.fitted_c_b < 0.0);
    }

    #[test]
    fn input_errors() {
        let m = |n, f| MeasuredMode {
            wave_number: n,
            frequency_hz: f,
        };
        assert_eq!(
            ModeSet::new(&[m(0, 40.0), m(1, -1.0)]),
            Err(ModeError::NonPositiveFrequency {
                index: 1,
                frequency_hz: -1.0
            })
        );
        assert_eq!(
            ModeSet::new(&[m(0, f64::INFINITY)]),
            Err(ModeError::NonFiniteFrequency { index: 0 })
        );
        assert_eq!(
            ModeSet::new(&[m(2, 80.0), m(2, 81.0)]),
            Err(ModeError::DuplicateWaveNumber { wave_number: 2 })
        );
        let many = [m(0, 1.0); MAX_MODES + 1];
        assert_eq!(
            ModeSet::new(&many),
            Err(ModeError::TooManyModes {
                capacity: MAX_MODES
            })
        );
        let two = ModeSet::new(&[m(0, 40.0), m(1, 60.0)]).unwrap();
        assert_eq!(
            two.fit(FitOptions::default()),
            Err(FitError::TooFewModes {
                modes: 2,
                unknowns: 4
            })
        );
    }

    #[test]
    fn singular_system() {
        // Distinct wave numbers give independent rows in exact arithmetic (the cB = 0 rows
        // times (n²+1) are (n⁴-2n²+1, n², 1), a Vandermonde system in n²). Neighbouring huge
        // wave numbers make the rows equal to within rounding: numerically singular.
        let m = |n, f| MeasuredMode {
            wave_number: n,
            frequency_hz: f,
        };
        let n0 = 4_000_000_000;
        let set = ModeSet::new(&[m(n0, 1.0e6), m(n0 + 1, 1.0e6), m(n0 + 2, 1.0e6)]).unwrap();
        let fit = set.fit(FitOptions {
            bending: Bending::Zero,
            ..FitOptions::default()
        });
        assert_eq!(fit, Err(FitError::Singular));
    }
}
