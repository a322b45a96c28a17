//! The whole discrete system's spectral radius in contact, standing and rolling
//! (`ringtire_host_sim::stability`, which `ringtire stability` prints): the step linearised by
//! central differences, and the eigenvalues of that Jacobian. The constructor checks stability
//! mode by mode, with the contact's stiffest combination and the lagged coupling bounded apart;
//! these compute the coupled system's transition matrix itself, independently of that check,
//! at every size at the least rate the constructor accepts, and at 10 kHz.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)] // test code

use ringtire::reduced::{Coefficients, TireParams};
use ringtire_host_sim::reduced_host::{least_rate, params_from_tire};
use ringtire_host_sim::stability::{PLACE_SHIFT, rolling, shifted_place, standing};
use ringtire_host_sim::tire_file::TireFile;

fn params() -> (TireParams, f64) {
    let tire = TireFile::load_or_default(None).unwrap();
    (
        params_from_tire(&tire).unwrap(),
        tire.unloaded_radius.unwrap(),
    )
}

fn rates<const N: usize, const M: usize>(p: &TireParams) -> [f64; 2] {
    let least = least_rate::<N, M>(p).unwrap();
    [least, 10_000.0_f64.max(least)]
}

fn check_standing<const N: usize, const M: usize>(p: &TireParams, r0: f64) {
    for rate in rates::<N, M>(p) {
        let c = Coefficients::<f64, N, M>::new(p, rate).unwrap();
        for deflection in [0.0145, 0.028] {
            for friction in [1.0, 0.0] {
                let l = standing(&c, r0, deflection, friction, 1.0).unwrap();
                println!(
                    "({N}, {M}) at {rate} Hz, {:.1} mm ({:.0} N, {} elements in contact), friction {friction}: \
                     radius 1 {:+.2e}; {} eigenvalues at 1, the rest within 1 - {:.2e} (Gelfand 1 - {:.2e}, \
                     projector change {:.1e}, QR {}); above rate/4 {:.4}; 40-100 Hz: {:?}",
                    deflection * 1e3,
                    l.fz,
                    l.in_contact,
                    l.radius - 1.0,
                    l.neutral,
                    1.0 - l.radius_rest,
                    1.0 - l.radius_rest_gelfand,
                    l.projector_change,
                    l.qr,
                    l.radius_upper_band,
                    l.band_40_100_hz
                        .iter()
                        .map(|f| (f * 10.0).round() / 10.0)
                        .collect::<Vec<_>>()
                );
                let at = format!("({N}, {M}) at {rate} Hz, {deflection} m, friction {friction}");
                assert!(l.radius_rest < 1.0, "{at}: {}", l.radius_rest);
                assert!(
                    l.radius_rest_gelfand < 1.0,
                    "{at}: {}",
                    l.radius_rest_gelfand
                );
                assert!(l.radius < 1.0 + 1e-8, "{at}: {}", l.radius);
                assert!(l.projector_change < 1e-3, "{at}: {}", l.projector_change);
                if l.qr {
                    // Two independent ways to the same radius.
                    assert!(
                        (l.radius_rest - l.radius_rest_gelfand).abs() < 1e-6,
                        "{at}: {} {}",
                        l.radius_rest,
                        l.radius_rest_gelfand
                    );
                }
                if friction == 0.0 {
                    assert_eq!(l.neutral, 0, "{at}");
                } else {
                    // One neutral direction per sticking element: each holds whatever shear the
                    // belt leaves it with.
                    assert_eq!(l.neutral, l.in_contact, "{at}");
                }
            }
        }
    }
}

/// Every size the command line offers, at the least rate its constructor accepts and at
/// 10 kHz, standing under about 4.4 kN and 9.4 kN: without friction every eigenvalue of the
/// linearised step lies inside the unit circle; with it, those of the sticking elements' shear
/// lie on it, one per element, and the rest inside.
#[test]
fn the_coupled_system_is_stable_wherever_the_constructor_accepts_it() {
    let (p, r0) = params();
    check_standing::<8, 16>(&p, r0);
    check_standing::<12, 24>(&p, r0);
    check_standing::<16, 32>(&p, r0);
    check_standing::<16, 64>(&p, r0);
    check_standing::<24, 48>(&p, r0);
    check_standing::<32, 64>(&p, r0);
}

/// The linearisation is the model's: at 10 kHz under 4.4 kN the loaded vertical mode that
/// rings after a spindle kick (69.5 Hz while rolling at 30 km/h, `spindle_kick`) is among its
/// eigenvalues, and the eigenvalues do not move when the perturbations are 10 times smaller.
#[test]
fn the_linearisation_holds_the_loaded_vertical_mode() {
    let (p, r0) = params();
    let c = Coefficients::<f64, 16, 64>::new(&p, 10_000.0).unwrap();
    let l = standing(&c, r0, 0.0145, 1.0, 1.0).unwrap();
    assert!(l.qr);
    assert!(
        l.band_40_100_hz.iter().any(|f| (66.0..73.0).contains(f)),
        "{:?}",
        l.band_40_100_hz
    );
    let fine = standing(&c, r0, 0.0145, 1.0, 0.1).unwrap();
    assert!(fine.qr);
    assert_eq!(fine.neutral, l.neutral);
    assert!(
        (fine.radius_rest - l.radius_rest).abs() < 1e-7,
        "{} {}",
        fine.radius_rest,
        l.radius_rest
    );
    assert_eq!(fine.band_40_100_hz.len(), l.band_40_100_hz.len());
    for (a, b) in fine.band_40_100_hz.iter().zip(&l.band_40_100_hz) {
        assert!(
            (a - b).abs() < 0.01,
            "{:?} {:?}",
            fine.band_40_100_hz,
            l.band_40_100_hz
        );
    }
}

fn check_rolling<const N: usize, const M: usize>(p: &TireParams, r0: f64) {
    for rate in rates::<N, M>(p) {
        let c = Coefficients::<f64, N, M>::new(p, rate).unwrap();
        for kmh in [30.0, 150.0] {
            let r = rolling(&c, r0, 0.0145, 1.0, kmh).unwrap();
            println!(
                "({N}, {M}) at {rate} Hz rolling at {kmh} km/h: over {} steps (elements {:.1e} of a \
                 spacing from where they were): the largest multiplier {:.4}, {:.4} of its \
                 eigenvector the phase; the rest within 1 - {:.2e}",
                r.steps,
                r.miss,
                r.largest,
                r.largest_phase_share,
                1.0 - r.rest
            );
            let at = format!("({N}, {M}) at {rate} Hz, {kmh} km/h");
            assert!(r.steps > 0 && r.miss < 0.05, "{at}: {} {}", r.steps, r.miss);
            assert!(r.rest < 1.0, "{at}: {}", r.rest);
            if r.largest >= 1.0 {
                assert!(r.largest_phase_share > 0.99, "{at}: {r:?}");
            }
        }
    }
}

/// Rolling free at 30 and 150 km/h, at every size at its least accepted rate and at 10 kHz:
/// the multipliers over the steps after which the elements come back to where they were lie
/// inside the unit circle, but for the elements' place's (the motion's phase).
#[test]
fn rolling_multipliers_lie_inside_the_unit_circle() {
    let (p, r0) = params();
    check_rolling::<8, 16>(&p, r0);
    check_rolling::<12, 24>(&p, r0);
    check_rolling::<16, 32>(&p, r0);
    check_rolling::<16, 64>(&p, r0);
    check_rolling::<24, 48>(&p, r0);
    check_rolling::<32, 64>(&p, r0);
}

fn check_shifted_place<const N: usize, const M: usize>(p: &TireParams, r0: f64, shift: f64) {
    for rate in rates::<N, M>(p) {
        let c = Coefficients::<f64, N, M>::new(p, rate).unwrap();
        for kmh in [30.0, 150.0] {
            let d = shifted_place(&c, r0, 0.0145, 1.0, kmh, shift);
            println!(
                "({N}, {M}) at {rate} Hz rolling at {kmh} km/h, place shifted by {shift:e} spacings: \
                 Fz {:.1}..{:.1} N against {:.1}..{:.1} N, Fx {:.1}..{:.1} N against {:.1}..{:.1} N, \
                 at most {:.2} / {:.2} N apart; places at most {:.2e} spacings apart",
                d.fz_range_shifted[0],
                d.fz_range_shifted[1],
                d.fz_range[0],
                d.fz_range[1],
                d.fx_range_shifted[0],
                d.fx_range_shifted[1],
                d.fx_range[0],
                d.fx_range[1],
                d.largest_difference[0],
                d.largest_difference[1],
                d.largest_place_difference
            );
            let at = format!("({N}, {M}) at {rate} Hz, {kmh} km/h, shift {shift}");
            assert!(d.within_ripple(), "{at}: {d:?}");
            // The places wander apart but stay together: a clock that ran away would leave
            // them a whole spacing apart within the 10 s.
            assert!(d.largest_place_difference < 0.05, "{at}: {d:?}");
            assert!(d.largest_place_difference >= 0.5 * shift, "{at}: {d:?}");
        }
    }
}

/// The rolling multiplier above 1 is the phase's, checked without linearising: a copy of the
/// steady rolling with the elements' place shifted by a thousandth of a spacing, run beside it
/// for 10 s at every size, at its least accepted rate and at 10 kHz, at 30 and 150 km/h, keeps
/// its forces within the unshifted run's ripple over the last 8 s, and the two places stay
/// within 0.05 spacings. The same with a shift of a millionth at the default size, where at
/// 150 km/h the places drift about a thousand times further apart than they started and the ripples
/// phases part, but not their extent (950 and 2,700 times at 10 kHz and at the least rate).
#[test]
fn a_shifted_place_stays_within_the_ripple() {
    let (p, r0) = params();
    check_shifted_place::<8, 16>(&p, r0, PLACE_SHIFT);
    check_shifted_place::<12, 24>(&p, r0, PLACE_SHIFT);
    check_shifted_place::<16, 32>(&p, r0, PLACE_SHIFT);
    check_shifted_place::<16, 64>(&p, r0, PLACE_SHIFT);
    check_shifted_place::<24, 48>(&p, r0, PLACE_SHIFT);
    check_shifted_place::<32, 64>(&p, r0, PLACE_SHIFT);
    check_shifted_place::<16, 64>(&p, r0, 1e-6);
}
