//! Signal processing for the rigs: spectra, peaks, band-pass filters, orbits.
//!
//! Everything works on `f64` samples in SI units taken at a uniform time step `dt` in seconds:
//! spindle forces of a cleat impact in N, accelerations of a modal impulse test in m/s², and so
//! on. Frequencies are in Hz. Amplitudes keep the unit of the signal.

use std::f64::consts::PI;

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// A taper applied to the record before the FFT.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Window {
    /// No taper (every weight 1). Exact amplitudes at bin frequencies, strong leakage elsewhere.
    Rectangular,
    /// The periodic Hann window `w_i = 0.5 (1 - cos(2 pi i / n))`, coherent gain 0.5.
    Hann,
}

impl Window {
    /// The window's weights for a record of `n` samples (dimensionless).
    fn weights(self, n: usize) -> Vec<f64> {
        match self {
            Window::Rectangular => vec![1.0; n],
            Window::Hann => (0..n)
                .map(|i| 0.5 * (1.0 - (2.0 * PI * i as f64 / n as f64).cos()))
                .collect(),
        }
    }
}

/// A one-sided amplitude spectrum.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Spectrum {
    /// The bin frequencies in Hz, from 0 up to the Nyquist frequency, evenly spaced.
    pub frequency_hz: Vec<f64>,
    /// The single-sided amplitude at each bin, in the unit of the signal: a sinusoid of
    /// amplitude `A` at a bin frequency shows as a peak of about `A`.
    pub amplitude: Vec<f64>,
}

impl Spectrum {
    /// The bin spacing in Hz, or `None` for a spectrum of fewer than two bins.
    pub fn bin_width_hz(&self) -> Option<f64> {
        match self.frequency_hz.as_slice() {
            [f0, f1, ..] => Some(f1 - f0),
            _ => None,
        }
    }
}

/// The single-sided amplitude spectrum of the real signal `x` sampled every `dt` seconds.
///
/// The mean is removed and `window` applied to the `x.len()` samples; the record is then padded
/// with zeros to the next power of two at or above `max(x.len(), zero_pad_to)` when
/// `zero_pad_to` is given (no padding when it is `None`). Amplitudes are divided by the window's
/// coherent gain, so that a sinusoid of amplitude `A` (in the unit of `x`) at a bin frequency gives
/// a peak of `A`; the DC and Nyquist bins are not doubled. Frequencies are in Hz, with bin spacing
/// `1 / (N dt)` for the padded length `N`.
///
/// An input of fewer than two samples, or a `dt` that is not finite and positive, gives an empty
/// spectrum.
pub fn amplitude_spectrum(
    x: &[f64],
    dt: f64,
    window: Window,
    zero_pad_to: Option<usize>,
) -> Spectrum {
    let n = x.len();
    if n < 2 || !dt.is_finite() || dt <= 0.0 {
        return Spectrum::default();
    }
    let len = match zero_pad_to {
        Some(p) => p.max(n).next_power_of_two(),
        None => n,
    };
    let mean = x.iter().sum::<f64>() / n as f64;
    let w = window.weights(n);
    let gain: f64 = w.iter().sum();
    if gain <= 0.0 {
        return Spectrum::default();
    }
    let mut buffer: Vec<Complex<f64>> = x
        .iter()
        .zip(&w)
        .map(|(&xi, &wi)| Complex::new((xi - mean) * wi, 0.0))
        .collect();
    buffer.resize(len, Complex::new(0.0, 0.0));
    FftPlanner::<f64>::new()
        .plan_fft_forward(len)
        .process(&mut buffer);

    let bins = len / 2 + 1;
    let df = 1.0 / (len as f64 * dt);
    let frequency_hz = (0..bins).map(|k| k as f64 * df).collect();
    let amplitude = buffer
        .iter()
        .take(bins)
        .enumerate()
        .map(|(k, c)| {
            let single = k == 0 || (len % 2 == 0 && k == len / 2);
            let scale = if single { 1.0 } else { 2.0 };
            scale * c.norm() / gain
        })
        .collect();
    Spectrum {
        frequency_hz,
        amplitude,
    }
}

/// A spectral peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// The interpolated frequency of the peak in Hz.
    pub frequency_hz: f64,
    /// The interpolated amplitude of the peak, in the unit of the spectrum.
    pub amplitude: f64,
}

/// The local maxima of `s` with a frequency in `[f_min, f_max]` (Hz), largest first.
///
/// A local maximum is a bin strictly above its lower neighbour and at least as high as its upper
/// neighbour (the first and last bins never qualify). Each is refined by a parabola through the
/// three bins around it, fitted to the logarithm of the amplitudes when all three are positive
/// (exact for a Gaussian-shaped peak, close for a Hann window) and to the amplitudes otherwise.
/// The peaks are sorted by amplitude, descending; a peak below `min_relative` times the largest
/// one is dropped, as is a peak within 2 bins of a larger one already kept. At most `max_peaks`
/// are returned.
pub fn find_peaks(
    s: &Spectrum,
    f_min: f64,
    f_max: f64,
    max_peaks: usize,
    min_relative: f64,
) -> Vec<Peak> {
    let a = &s.amplitude;
    let f = &s.frequency_hz;
    let n = a.len().min(f.len());
    if n < 3 || max_peaks == 0 || f_min.is_nan() || f_max.is_nan() || f_min > f_max {
        return Vec::new();
    }
    let df = f[1] - f[0];

    // (bin, refined peak)
    let mut candidates: Vec<(usize, Peak)> = (1..n - 1)
        .filter(|&k| f[k] >= f_min && f[k] <= f_max && a[k] > a[k - 1] && a[k] >= a[k + 1])
        .map(|k| (k, refine(a[k - 1], a[k], a[k + 1], f[k], df)))
        .collect();
    candidates.sort_by(|p, q| q.1.amplitude.total_cmp(&p.1.amplitude));

    let Some(largest) = candidates.first().map(|c| c.1.amplitude) else {
        return Vec::new();
    };
    let threshold = min_relative * largest;
    let mut kept: Vec<(usize, Peak)> = Vec::new();
    for (k, peak) in candidates {
        if kept.len() >= max_peaks {
            break;
        }
        if peak.amplitude < threshold {
            // Sorted descending: every later candidate is smaller still.
            break;
        }
        if kept.iter().any(|&(j, _)| j.abs_diff(k) <= 2) {
            continue;
        }
        kept.push((k, peak));
    }
    kept.into_iter().map(|(_, p)| p).collect()
}

/// The largest local maximum of `s` with a frequency in `[f_min, f_max]` (Hz), refined as in
/// [`find_peaks`]; `None` when the band holds no local maximum (e.g. a monotonic stretch).
pub fn dominant_peak(s: &Spectrum, f_min: f64, f_max: f64) -> Option<Peak> {
    find_peaks(s, f_min, f_max, 1, 0.0).into_iter().next()
}

/// Parabolic interpolation of a peak at bin frequency `fc` (Hz) with bin width `df` (Hz), from
/// the amplitudes `l`, `c`, `r` of the bins below, at and above it.
fn refine(l: f64, c: f64, r: f64, fc: f64, df: f64) -> Peak {
    let log = l > 0.0 && c > 0.0 && r > 0.0;
    let (yl, yc, yr) = if log {
        (l.ln(), c.ln(), r.ln())
    } else {
        (l, c, r)
    };
    let denom = yl - 2.0 * yc + yr;
    if !(denom.is_finite() && denom < 0.0) {
        return Peak {
            frequency_hz: fc,
            amplitude: c,
        };
    }
    let p = (0.5 * (yl - yr) / denom).clamp(-0.5, 0.5);
    let y = yc - 0.25 * (yl - yr) * p;
    Peak {
        frequency_hz: fc + p * df,
        amplitude: if log { y.exp() } else { y },
    }
}

/// Why a filter could not be applied.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SignalError {
    /// The band edges do not satisfy `0 < f_low < f_high < Nyquist`.
    #[error(
        "bad band edges: need 0 < f_low ({f_low} Hz) < f_high ({f_high} Hz) < Nyquist ({nyquist} Hz)"
    )]
    BadBand {
        /// The lower edge in Hz.
        f_low: f64,
        /// The upper edge in Hz.
        f_high: f64,
        /// The Nyquist frequency `1 / (2 dt)` in Hz.
        nyquist: f64,
    },
    /// The filter order is not even and at least 2.
    #[error("bad filter order {order}: it must be even and at least 2")]
    BadOrder {
        /// The order asked for.
        order: usize,
    },
    /// The time step is not finite and positive.
    #[error("bad time step {dt} s: it must be finite and positive")]
    BadDt {
        /// The time step asked for, in s.
        dt: f64,
    },
    /// The signal has too few samples for the filter.
    #[error("signal too short: {len} samples, the filter needs at least {min}")]
    TooShort {
        /// The number of samples given.
        len: usize,
        /// The least number of samples accepted.
        min: usize,
    },
}

/// One second-order section `H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)`.
#[derive(Debug, Clone, Copy)]
struct Biquad {
    b0: f64,
    b1: f64,
    b2: f64,
    a1: f64,
    a2: f64,
}

impl Biquad {
    /// The gain at DC, `H(1)`.
    fn dc_gain(&self) -> f64 {
        (self.b0 + self.b1 + self.b2) / (1.0 + self.a1 + self.a2)
    }
}

/// The Butterworth sections of even order `order` with a cut-off at `k = tan(pi fc dt)`
/// (the pre-warped, normalised analogue cut-off), by the bilinear transform.
fn butterworth_sections(order: usize, k: f64, highpass: bool) -> Vec<Biquad> {
    (0..order / 2)
        .map(|i| {
            // Analogue section s^2 + a s + 1 of the normalised Butterworth polynomial.
            let a = 2.0 * (PI * (2 * i + 1) as f64 / (2 * order) as f64).sin();
            let k2 = k * k;
            let a0 = 1.0 + a * k + k2;
            let a1 = 2.0 * (k2 - 1.0) / a0;
            let a2 = (1.0 - a * k + k2) / a0;
            if highpass {
                Biquad {
                    b0: 1.0 / a0,
                    b1: -2.0 / a0,
                    b2: 1.0 / a0,
                    a1,
                    a2,
                }
            } else {
                Biquad {
                    b0: k2 / a0,
                    b1: 2.0 * k2 / a0,
                    b2: k2 / a0,
                    a1,
                    a2,
                }
            }
        })
        .collect()
}

/// Runs the cascade over `data` in place (transposed direct form II), each section starting in
/// the steady state for a constant input equal to `data[0]`.
fn run_cascade(sections: &[Biquad], data: &mut [f64]) {
    let Some(&first) = data.first() else {
        return;
    };
    let mut u = first;
    for s in sections {
        // Steady state for the constant input u.
        let y = s.dc_gain() * u;
        let mut z2 = s.b2 * u - s.a2 * y;
        let mut z1 = s.b1 * u - s.a1 * y + z2;
        for v in data.iter_mut() {
            let x = *v;
            let out = s.b0 * x + z1;
            z1 = s.b1 * x - s.a1 * out + z2;
            z2 = s.b2 * x - s.a2 * out;
            *v = out;
        }
        u = y;
    }
}

/// Zero-phase Butterworth band-pass of `x` sampled every `dt` seconds, between `f_low` and
/// `f_high` (Hz).
///
/// The filter is a cascade of second-order sections: a high-pass Butterworth of order `order` with
/// its cut-off at `f_low` and a low-pass Butterworth of order `order` at `f_high`, each designed
/// by the bilinear transform with frequency pre-warping. It is run forward and then backward, so
/// the phase is zero and the magnitude response is squared: the band edges are the -6 dB points
/// (single pass -3 dB). The ends are extended by odd reflection about the end samples, over about
/// five time constants of the slowest pole (at most `x.len() - 1` samples), and each pass starts
/// in the steady state of its first sample, which keeps end transients small.
///
/// `order` must be even and at least 2; the signal must have at least `3 * order` samples.
///
/// # Errors
///
/// [`SignalError::BadDt`] when `dt` is not finite and positive, [`SignalError::BadBand`] unless
/// `0 < f_low < f_high < 1 / (2 dt)`, [`SignalError::BadOrder`] for an odd or zero order and
/// [`SignalError::TooShort`] for a signal shorter than `3 * order` samples.
pub fn bandpass(
    x: &[f64],
    dt: f64,
    f_low: f64,
    f_high: f64,
    order: usize,
) -> Result<Vec<f64>, SignalError> {
    if !dt.is_finite() || dt <= 0.0 {
        return Err(SignalError::BadDt { dt });
    }
    let nyquist = 0.5 / dt;
    if !(f_low > 0.0 && f_low < f_high && f_high < nyquist) {
        return Err(SignalError::BadBand {
            f_low,
            f_high,
            nyquist,
        });
    }
    if order < 2 || !order.is_multiple_of(2) {
        return Err(SignalError::BadOrder { order });
    }
    let n = x.len();
    let min = 3 * order;
    if n < min {
        return Err(SignalError::TooShort { len: n, min });
    }

    let mut sections = butterworth_sections(order, (PI * f_low * dt).tan(), true);
    sections.extend(butterworth_sections(order, (PI * f_high * dt).tan(), false));

    // Slowest pole: the least damped high-pass pair, real part 2 pi f_low sin(pi / (2 order)).
    let sigma = 2.0 * PI * f_low * (PI / (2 * order) as f64).sin();
    let tau_samples = 1.0 / (sigma * dt);
    let pad = if tau_samples.is_finite() {
        // Truncation is fine: the value is clamped right after.
        ((5.0 * tau_samples).ceil().min(n as f64) as usize).clamp(1, n - 1)
    } else {
        n - 1
    };

    let (x0, xn) = (x[0], x[n - 1]);
    let mut data = Vec::with_capacity(n + 2 * pad);
    data.extend((1..=pad).rev().map(|j| 2.0 * x0 - x[j]));
    data.extend_from_slice(x);
    data.extend((1..=pad).map(|j| 2.0 * xn - x[n - 1 - j]));

    run_cascade(&sections, &mut data);
    data.reverse();
    run_cascade(&sections, &mut data);
    data.reverse();

    Ok(data[pad..pad + n].to_vec())
}

/// The sense of rotation of a planar orbit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rotation {
    /// Clockwise, as plotted with x to the right and z up (negative signed area).
    Clockwise,
    /// Counter-clockwise, as plotted with x to the right and z up (positive signed area).
    CounterClockwise,
    /// No clear sense of rotation (a line, a figure eight, noise, or too short an input).
    None,
}

/// The sense of rotation of the trajectory `(x(t), z(t))` in the x-z plane (x to the right, z up),
/// e.g. a wheel centre orbit in m.
///
/// The area swept about the trajectory's mean is summed over consecutive samples,
/// `(x_i z_{i+1} - x_{i+1} z_i) / 2` (positive = counter-clockwise). The second value is
/// `ratio = signed sum / sum of absolute per-step areas`, dimensionless in `[-1, 1]`; `|ratio|`
/// near 1 is a clean rotation. The rotation is [`Rotation::None`] (with ratio 0) when `x` and `z`
/// differ in length, have fewer than 3 samples or sweep no area, and [`Rotation::None`] with the
/// ratio when `|ratio| < 0.2`.
pub fn orbit_rotation(x: &[f64], z: &[f64]) -> (Rotation, f64) {
    let n = x.len();
    if n != z.len() || n < 3 {
        return (Rotation::None, 0.0);
    }
    let mx = x.iter().sum::<f64>() / n as f64;
    let mz = z.iter().sum::<f64>() / n as f64;
    let (mut signed, mut unsigned) = (0.0, 0.0);
    for i in 0..n - 1 {
        let (xa, za) = (x[i] - mx, z[i] - mz);
        let (xb, zb) = (x[i + 1] - mx, z[i + 1] - mz);
        let area = 0.5 * (xa * zb - xb * za);
        signed += area;
        unsigned += area.abs();
    }
    let ratio = signed / unsigned;
    if !ratio.is_finite() {
        return (Rotation::None, 0.0);
    }
    let rotation = if ratio.abs() < 0.2 {
        Rotation::None
    } else if ratio > 0.0 {
        Rotation::CounterClockwise
    } else {
        Rotation::Clockwise
    };
    (rotation, ratio)
}

/// The root mean square of `x`, in the unit of `x`; 0 for an empty slice.
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// The normalised RMS error of `test` against `reference`: the RMS of the difference divided by
/// the reference's peak-to-peak value (dimensionless).
///
/// `None` when the lengths differ, the slices are empty, or the reference's peak-to-peak is zero
/// (or not finite).
pub fn nrmse(reference: &[f64], test: &[f64]) -> Option<f64> {
    if reference.len() != test.len() || reference.is_empty() {
        return None;
    }
    let max = reference.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = reference.iter().copied().fold(f64::INFINITY, f64::min);
    let ptp = max - min;
    if !(ptp.is_finite() && ptp > 0.0) {
        return None;
    }
    let diff: Vec<f64> = reference.iter().zip(test).map(|(r, t)| t - r).collect();
    Some(rms(&diff) / ptp)
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    const DT: f64 = 1e-4;

    fn sine(f: f64, a: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| a * (2.0 * PI * f * i as f64 * DT).sin())
            .collect()
    }

    fn two_tones() -> Vec<f64> {
        let a = sine(28.0, 1.0, 10_000);
        let b = sine(68.0, 0.5, 10_000);
        a.iter().zip(&b).map(|(p, q)| p + q + 3.0).collect()
    }

    fn check_two_peaks(peaks: &[Peak]) {
        assert_eq!(peaks.len(), 2, "{peaks:?}");
        assert!((peaks[0].frequency_hz - 28.0).abs() < 0.2, "{peaks:?}");
        assert!((peaks[0].amplitude - 1.0).abs() < 0.05, "{peaks:?}");
        assert!((peaks[1].frequency_hz - 68.0).abs() < 0.2, "{peaks:?}");
        assert!((peaks[1].amplitude - 0.5).abs() < 0.025, "{peaks:?}");
    }

    #[test]
    fn two_sinusoids_hann() {
        let s = amplitude_spectrum(&two_tones(), DT, Window::Hann, None);
        assert_eq!(s.frequency_hz.len(), 5001);
        assert!((s.bin_width_hz().unwrap() - 1.0).abs() < 1e-12);
        check_two_peaks(&find_peaks(&s, 5.0, 500.0, 5, 0.1));
    }

    #[test]
    fn two_sinusoids_hann_zero_padded() {
        let s = amplitude_spectrum(&two_tones(), DT, Window::Hann, Some(20_000));
        assert_eq!(s.frequency_hz.len(), 32_768 / 2 + 1);
        check_two_peaks(&find_peaks(&s, 5.0, 500.0, 5, 0.1));
    }

    #[test]
    fn off_bin_tone_is_interpolated() {
        let x = sine(28.37, 2.0, 10_000);
        let s = amplitude_spectrum(&x, DT, Window::Hann, None);
        let p = dominant_peak(&s, 10.0, 100.0).unwrap();
        assert!((p.frequency_hz - 28.37).abs() < 0.05, "{p:?}");
        assert!((p.amplitude - 2.0).abs() < 0.1, "{p:?}");
    }

    #[test]
    fn rectangular_at_bin_is_exact() {
        let x = sine(50.0, 0.7, 10_000);
        let s = amplitude_spectrum(&x, DT, Window::Rectangular, None);
        let p = dominant_peak(&s, 0.0, 5000.0).unwrap();
        // The neighbours are rounding noise, so the interpolated offset is not exactly zero.
        assert!((p.frequency_hz - 50.0).abs() < 1e-3, "{p:?}");
        assert!((p.amplitude - 0.7).abs() < 1e-6, "{p:?}");
    }

    #[test]
    fn peak_band_and_threshold() {
        let s = amplitude_spectrum(&two_tones(), DT, Window::Hann, None);
        let only_high = find_peaks(&s, 50.0, 100.0, 5, 0.1);
        assert_eq!(only_high.len(), 1);
        assert!((only_high[0].frequency_hz - 68.0).abs() < 0.2);
        assert_eq!(find_peaks(&s, 5.0, 500.0, 5, 0.6).len(), 1);
        assert_eq!(find_peaks(&s, 5.0, 500.0, 1, 0.1).len(), 1);
        assert!(find_peaks(&s, 100.0, 50.0, 5, 0.1).is_empty());
        assert!(dominant_peak(&Spectrum::default(), 0.0, 1.0).is_none());
    }

    #[test]
    fn close_peaks_are_merged() {
        let s = Spectrum {
            frequency_hz: (0..8).map(f64::from).collect(),
            amplitude: vec![0.0, 1.0, 3.0, 1.0, 2.0, 1.0, 0.5, 0.0],
        };
        let peaks = find_peaks(&s, 0.0, 10.0, 5, 0.0);
        assert_eq!(peaks.len(), 1, "{peaks:?}");
        assert!((peaks[0].frequency_hz - 2.0).abs() < 1e-12);
    }

    #[test]
    fn short_inputs_give_empty_spectrum() {
        let s = amplitude_spectrum(&[], DT, Window::Hann, None);
        assert!(s.frequency_hz.is_empty() && s.amplitude.is_empty());
        let s = amplitude_spectrum(&[1.0], DT, Window::Rectangular, Some(64));
        assert!(s.frequency_hz.is_empty() && s.amplitude.is_empty());
    }

    /// The (linearly interpolated) time of the first upward zero crossing at or after sample `from`.
    fn upward_crossing(x: &[f64], from: usize) -> f64 {
        let i = (from..x.len() - 1)
            .find(|&i| x[i] <= 0.0 && x[i + 1] > 0.0)
            .unwrap();
        (i as f64 + x[i] / (x[i] - x[i + 1])) * DT
    }

    #[test]
    fn bandpass_keeps_70_hz_without_phase_shift() {
        let n = 10_000;
        let x = sine(70.0, 1.0, n);
        let y = bandpass(&x, DT, 60.0, 80.0, 20).unwrap();
        assert_eq!(y.len(), n);
        let mid = &y[3000..7000];
        let ratio = rms(mid) / rms(&x[3000..7000]);
        assert!((ratio - 1.0).abs() < 0.03, "ratio {ratio}");
        // Upward crossings of the input fall at t = k / 70 s; start between two of them.
        let tx = upward_crossing(&x, 5050);
        let ty = upward_crossing(&y, 5050);
        assert!((tx - 36.0 / 70.0).abs() < DT, "{tx}");
        assert!((tx - ty).abs() < DT, "{tx} vs {ty}");
    }

    #[test]
    fn bandpass_attenuates_out_of_band() {
        let n = 10_000;
        for f in [28.0, 150.0] {
            let x = sine(f, 1.0, n);
            let y = bandpass(&x, DT, 60.0, 80.0, 20).unwrap();
            let db = 20.0 * (rms(&y[2000..8000]) / rms(&x[2000..8000])).log10();
            assert!(db < -20.0, "{f} Hz: {db} dB");
        }
    }

    #[test]
    fn bandpass_low_order_sanity() {
        // Order 2, wide band: a 100 Hz tone between 10 Hz and 1 kHz passes nearly unchanged.
        let x = sine(100.0, 1.0, 10_000);
        let y = bandpass(&x, DT, 10.0, 1000.0, 2).unwrap();
        let ratio = rms(&y[3000..7000]) / rms(&x[3000..7000]);
        assert!((ratio - 1.0).abs() < 0.03, "ratio {ratio}");
    }

    #[test]
    fn bandpass_errors() {
        let x = sine(70.0, 1.0, 1000);
        assert_eq!(
            bandpass(&x, 0.0, 60.0, 80.0, 4),
            Err(SignalError::BadDt { dt: 0.0 })
        );
        assert!(matches!(
            bandpass(&x, f64::NAN, 60.0, 80.0, 4),
            Err(SignalError::BadDt { .. })
        ));
        for (lo, hi) in [
            (0.0, 80.0),
            (80.0, 60.0),
            (60.0, 60.0),
            (60.0, 5000.0),
            (f64::NAN, 80.0),
        ] {
            assert!(
                matches!(
                    bandpass(&x, DT, lo, hi, 4),
                    Err(SignalError::BadBand { .. })
                ),
                "{lo} {hi}"
            );
        }
        assert_eq!(
            bandpass(&x, DT, 60.0, 80.0, 3),
            Err(SignalError::BadOrder { order: 3 })
        );
        assert_eq!(
            bandpass(&x, DT, 60.0, 80.0, 0),
            Err(SignalError::BadOrder { order: 0 })
        );
        assert_eq!(
            bandpass(&x[..5], DT, 60.0, 80.0, 2),
            Err(SignalError::TooShort { len: 5, min: 6 })
        );
        let msg = SignalError::BadOrder { order: 3 }.to_string();
        assert!(msg.contains('3'));
    }

    #[test]
    fn orbit_directions() {
        let n = 1000;
        let t: Vec<f64> = (0..n)
            .map(|i| 2.0 * PI * 3.0 * i as f64 / n as f64)
            .collect();
        let x: Vec<f64> = t.iter().map(|w| w.cos()).collect();
        let z: Vec<f64> = t.iter().map(|w| w.sin()).collect();
        let zm: Vec<f64> = z.iter().map(|v| -v).collect();

        let (rot, ratio) = orbit_rotation(&x, &z);
        assert_eq!(rot, Rotation::CounterClockwise);
        assert!(ratio > 0.95, "{ratio}");

        let (rot, ratio) = orbit_rotation(&x, &zm);
        assert_eq!(rot, Rotation::Clockwise);
        assert!(ratio < -0.95, "{ratio}");

        // A straight line sweeps no area.
        assert_eq!(orbit_rotation(&x, &x), (Rotation::None, 0.0));
        assert_eq!(orbit_rotation(&x[..2], &z[..2]).0, Rotation::None);
        assert_eq!(orbit_rotation(&x, &z[..10]).0, Rotation::None);
    }

    #[test]
    fn rms_and_nrmse() {
        assert_eq!(rms(&[]), 0.0);
        assert!((rms(&[3.0, -3.0, 3.0, -3.0]) - 3.0).abs() < 1e-12);
        let x = sine(10.0, 1.0, 1000);
        assert_eq!(nrmse(&x, &x), Some(0.0));
        assert_eq!(nrmse(&[2.0; 10], &[1.0; 10]), None);
        assert_eq!(nrmse(&x, &x[..10]), None);
        assert_eq!(nrmse(&[], &[]), None);
        let e = nrmse(&[0.0, 2.0], &[1.0, 1.0]).unwrap();
        assert!((e - 0.5).abs() < 1e-12);
    }
}
