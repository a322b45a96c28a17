//! Rolling dispersion (Eq. 2, 7, 8) against Eq. 8 written out here, and against an independent
//! computation: the eigenvalues of the fixed-frame modal equations of a cos/sin mode pair.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)] // test code: a failed expectation is a test failure

use nalgebra::Matrix4;
use ringtire::dispersion::{self, DispersionError};
use ringtire::{Formulation, Ring, RingCoefficients};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

fn rings() -> [Ring; 2] {
    let paper = Ring::new(
        RingCoefficients {
            c_b: 0.0,
            c_i: 29_089.0,
            c_r: 339_062.0,
            c_t: 78_681.0,
        },
        Formulation::Paper,
    )
    .expect("ring");
    let consistent = Ring::new(
        RingCoefficients {
            c_b: 120.0,
            c_i: 30_448.0,
            c_r: 257_044.0,
            c_t: 66_363.0,
        },
        Formulation::Consistent,
    )
    .expect("ring");
    [paper, consistent]
}

/// Eq. 3 written out independently of the crate.
fn omega_hat_sq(ring: &Ring, n: f64) -> f64 {
    let c = ring.coefficients();
    let (n2, d) = (n * n, n * n + 1.0);
    let infl = match ring.formulation() {
        Formulation::Paper => (n2 - 1.0).powi(2) / d,
        Formulation::Consistent => n2 * (n2 - 1.0) / d,
    };
    c.c_b * n2 * (n2 - 1.0).powi(2) / d + c.c_i * infl + c.c_r * n2 / d + c.c_t / d
}

#[test]
fn n1_fixed_frame_does_not_depend_on_spin() {
    for ring in rings() {
        let still = dispersion::fixed_frame(&ring, 1.0, 0.0).expect("still");
        for spin_hz in [1.0, 5.0, 15.0, 40.0] {
            let f = dispersion::fixed_frame(&ring, 1.0, TWO_PI * spin_hz).expect("rolling");
            assert_eq!(f, still, "spin {spin_hz} Hz");
        }
    }
}

#[test]
fn branches_n2_to_8_agree_with_eq8_at_5_hz() {
    let spin = TWO_PI * 5.0;
    for ring in rings() {
        for n in 2..=8 {
            let n = f64::from(n);
            let g = (n * n - 1.0) / (n * n + 1.0);
            let shift = -spin * n * g; // Eq. 8
            let root = (omega_hat_sq(&ring, n) - g * g * spin * spin).sqrt();
            let f = dispersion::fixed_frame(&ring, n, spin).expect("fixed");
            let b = dispersion::body_fixed(&ring, n, spin).expect("body");
            for (got, want) in [(f.plus, shift + root), (f.minus, shift - root)] {
                assert!(((got - want) / want).abs() < 1e-9, "n {n}: {got} vs {want}");
            }
            // Eq. 7: fixed = body-fixed - n*Omega.
            for (body, fixed) in [(b.plus, f.plus), (b.minus, f.minus)] {
                assert!(((body - n * spin - fixed) / fixed).abs() < 1e-9, "n {n}");
            }
        }
    }
}

/// The fixed-frame modal equations of the cos/sin pair (a, b) of wave number n:
/// q'' + 2G J q' + (w^2 - Omega^2 (n^2-1)^2/(n^2+1)) q = 0, G = n Omega (n^2-1)/(n^2+1),
/// J = [[0, -1], [1, 0]]. The eigenvalues of its state matrix are i*omega_I.
fn state_matrix_frequencies(ring: &Ring, n: f64, spin: f64) -> [f64; 2] {
    let (n2, d) = (n * n, n * n + 1.0);
    let g = n * spin * (n2 - 1.0) / d;
    let k = omega_hat_sq(ring, n) - spin * spin * (n2 - 1.0).powi(2) / d;
    #[rustfmt::skip]
    let a = Matrix4::new(
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        -k, 0.0, 0.0, 2.0 * g,
        0.0, -k, -2.0 * g, 0.0,
    );
    // A real system's eigenvalues come in conjugate pairs +-i*w: it sees the magnitudes of
    // the two branches, |plus| and |minus|, as the positive imaginary parts.
    let mut im: Vec<f64> = a
        .complex_eigenvalues()
        .iter()
        .map(|z| z.im)
        .filter(|&w| w > 0.0)
        .collect();
    im.sort_by(f64::total_cmp);
    [im[0], im[1]]
}

#[test]
fn eq8_matches_the_modal_equations_eigenvalues() {
    for ring in rings() {
        for spin_hz in [0.0, 5.0, 15.0] {
            let spin = TWO_PI * spin_hz;
            for n in 2..=8 {
                let n = f64::from(n);
                let f = dispersion::fixed_frame(&ring, n, spin).expect("fixed");
                let [lo, hi] = state_matrix_frequencies(&ring, n, spin);
                let (a, b) = (f.plus.abs(), f.minus.abs());
                let (mx, mn) = (a.max(b), a.min(b));
                assert!(
                    ((mx - hi) / hi).abs() < 1e-9,
                    "n {n} spin {spin_hz}: {mx} vs {hi}"
                );
                assert!(
                    ((mn - lo) / lo).abs() < 1e-9,
                    "n {n} spin {spin_hz}: {mn} vs {lo}"
                );
            }
        }
    }
}

#[test]
fn past_the_critical_speed_is_an_error_never_nan() {
    for ring in rings() {
        for n in [2.0, 3.5, 8.0] {
            let wc = dispersion::critical_spin(&ring, n);
            assert!(wc.is_finite() && wc > 0.0);
            for frame in [dispersion::fixed_frame, dispersion::body_fixed] {
                assert!(frame(&ring, n, 0.99 * wc).is_ok());
                match frame(&ring, n, 1.01 * wc) {
                    Err(DispersionError::PastCriticalSpeed { wave_number, .. }) => {
                        assert_eq!(wave_number, n)
                    }
                    other => panic!("n {n}: {other:?}"),
                }
            }
        }
    }
}
