//! The reduced real-time model: free vibration of the discrete system against the consistent
//! ring formula and Eq. 8, no allocation, garbage inputs, and f32 against f64.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)] // test code

use ringtire::reduced::{
    CoefficientError, Coefficients, Flags, FlatRoad, Input, Output, RoadProfile, SampledRoad, Spin,
    State, TireParams, step,
};
use ringtire::{Formulation, Ring, dispersion, hz_to_rad_s, rad_s_to_hz};
use ringtire_host_sim::reduced_host::params_from_tire;
use ringtire_host_sim::tire_file::TireFile;

const N: usize = ringtire::reduced::DEFAULT_N;
const M: usize = ringtire::reduced::DEFAULT_M;

fn params() -> (TireParams, f64) {
    let tire = TireFile::load_or_default(None).unwrap();
    (
        params_from_tire(&tire).unwrap(),
        tire.unloaded_radius.unwrap(),
    )
}

/// Every mode's discrete frequencies (no contact) at 0, 5 and 15 Hz spin within 0.5 % of
/// `reference` (fixed-frame branches, rad/s), and the torsion's of the consistent ring.
fn assert_free_vibration(
    p: &TireParams,
    reference: fn(&Ring, f64, f64) -> Result<dispersion::Branches, dispersion::DispersionError>,
) {
    let ring = Ring::new(p.ring, Formulation::Consistent).unwrap();
    let c = Coefficients::<f64, N, M>::new(p, 10_000.0).unwrap();
    let tors = c.discrete_torsion_hz();
    assert!(
        (tors / ring.mode_frequency_hz(0) - 1.0).abs() < 0.005,
        "{tors}"
    );
    for spin_hz in [0.0, 5.0, 15.0] {
        let spin = hz_to_rad_s(spin_hz);
        for n in 1..=N {
            let [plus, minus] = c.discrete_frequencies_hz(n, spin).unwrap();
            let b = reference(&ring, n as f64, spin).unwrap();
            let (ep, em) = (rad_s_to_hz(b.plus), rad_s_to_hz(b.minus));
            assert!(
                (plus / ep - 1.0).abs() < 0.005,
                "n {n} spin {spin_hz}: {plus} vs {ep}"
            );
            assert!(
                (minus / em - 1.0).abs() < 0.005,
                "n {n} spin {spin_hz}: {minus} vs {em}"
            );
        }
    }
}

#[test]
fn discrete_free_vibration_matches_the_ring_and_eq8_within_half_a_percent() {
    let (p, _) = params();
    assert!(!p.centrifugal_tension);
    assert_free_vibration(&p, dispersion::fixed_frame);
}

/// With `TireParams::centrifugal_tension` the same, against the rotating ring that carries
/// its centrifugal hoop tension (`dispersion::fixed_frame_centrifugal`; the full model's
/// rotating modes follow it, `centrifugal_tension.rs`).
#[test]
fn with_the_centrifugal_tension_free_vibration_matches_the_ring_that_carries_it() {
    let (p, _) = params();
    let p = TireParams {
        centrifugal_tension: true,
        ..p
    };
    assert_free_vibration(&p, dispersion::fixed_frame_centrifugal);
}

#[test]
fn the_constructor_rejects_bad_rates_and_unstable_steps() {
    let (p, _) = params();
    assert!(matches!(
        Coefficients::<f64, N, M>::new(&p, 500.0),
        Err(CoefficientError::Rate(_))
    ));
    assert!(matches!(
        Coefficients::<f64, N, M>::new(&p, 1_000.0),
        Err(CoefficientError::Unstable { .. })
    ));
    // The default needs 3 kHz: below it the loaded elements' stiffness, which the step takes
    // explicitly, is too much for the stiffest combination of its modes (a dent under the
    // footprint; at 1.75 kHz, accepted before that combination was checked, (12, 24) rang by
    // 3.9 kN peak to peak rolling at 5 km/h, measured; see the test below). (6, 12) is
    // refused at 1 to 1.5 kHz on that count too (at 1.5 kHz since the tread's shear joined
    // that combination); at 1.75 kHz its tread would need more radial damping than the
    // bundled 5.0e4 N s/m^3 under the residual coupling's lag (with that check bypassed it
    // rings by 410-560 N at 1.25-1.5 kHz); it is accepted from 2 kHz.
    // (4, 16) is refused at any rate: its residual coupling between elements would not settle.
    assert!(Coefficients::<f64, N, M>::new(&p, 3_000.0).is_ok());
    // Refused in contact, and the message says so.
    let e = Coefficients::<f64, N, M>::new(&p, 2_750.0).err();
    assert!(
        matches!(
            e,
            Some(CoefficientError::Unstable {
                contact_stiffness: Some(k),
                ..
            }) if k > 0.0
        ),
        "{e:?}"
    );
    let text = e.map(|e| e.to_string()).unwrap_or_default();
    assert!(
        text.contains("in contact") && text.contains("raise the rate"),
        "{text}"
    );
    assert!(matches!(
        Coefficients::<f64, 12, 24>::new(&p, 2_250.0),
        Err(CoefficientError::Unstable { .. })
    ));
    assert!(Coefficients::<f64, 12, 24>::new(&p, 2_500.0).is_ok());
    assert!(matches!(
        Coefficients::<f64, 6, 12>::new(&p, 1_000.0),
        Err(CoefficientError::Unstable { .. })
    ));
    assert!(matches!(
        Coefficients::<f64, 6, 12>::new(&p, 1_500.0),
        Err(CoefficientError::Unstable { .. })
    ));
    assert!(matches!(
        Coefficients::<f64, 6, 12>::new(&p, 1_750.0),
        Err(CoefficientError::TreadDamping { .. })
    ));
    assert!(Coefficients::<f64, 6, 12>::new(&p, 2_000.0).is_ok());
    assert!(matches!(
        Coefficients::<f64, 4, 16>::new(&p, 50_000.0),
        Err(CoefficientError::ResidualCoupling(_))
    ));
    assert!(Coefficients::<f64, N, M>::new(&p, 50_000.0).is_ok());
    let mut bad = p;
    bad.belt_mass = -1.0;
    assert!(matches!(
        Coefficients::<f64, N, M>::new(&bad, 10_000.0),
        Err(CoefficientError::Param(_))
    ));
    // Four elements over the ±0.5 rad window are 0.33 rad apart: too coarse for the moving grid.
    match Coefficients::<f64, N, 4>::new(&p, 10_000.0) {
        Err(CoefficientError::ElementSpacing(d)) => assert!((d - 1.0 / 3.0).abs() < 1e-12, "{d}"),
        other => panic!("{other:?}"),
    }
    // Eight modes under a tread three times as stiff: the residual flexibility between the
    // elements, applied from the previous step's loads, would not settle (the bundled tread
    // gives a spectral radius of 0.92 at (8, 16)).
    assert!(Coefficients::<f64, 8, 16>::new(&p, 50_000.0).is_ok());
    let mut stiff = p;
    stiff.tread_radial_stiffness *= 3.0;
    match Coefficients::<f64, 8, 16>::new(&stiff, 50_000.0) {
        Err(CoefficientError::ResidualCoupling(rho)) => assert!(rho > 0.95 && rho < 3.0, "{rho}"),
        other => panic!("{other:?}"),
    }
}

/// Fz over the last 0.2 s of a run of size (NN, MM) rolling free on a flat road, as
/// [`roll_with`]: its peak to peak and mean (N), Fx's peak to peak (N), whether every step of
/// those 0.2 s was in contact, and whether any step of the run reset the state.
struct FzTail {
    peak_to_peak: f64,
    mean: f64,
    fx_peak_to_peak: f64,
    in_contact: bool,
    reset: bool,
}

/// Rolls size (NN, MM) with tire `p` at `rate_hz` and `kmh` for `seconds`; see [`FzTail`].
fn fz_tail<const NN: usize, const MM: usize>(
    p: &TireParams,
    r0: f64,
    rate_hz: f64,
    kmh: f64,
    seconds: f64,
) -> FzTail {
    let (mut lo, mut hi, mut sum, mut count) = (f64::INFINITY, f64::NEG_INFINITY, 0.0, 0.0);
    let (mut fx_lo, mut fx_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut in_contact, mut reset) = (true, false);
    let steps = (seconds * rate_hz) as u32;
    roll_with::<NN, MM>(p, r0, rate_hz, kmh, &FlatRoad, steps, |i, _, o| {
        reset |= o.flags.has(Flags::STATE_RESET);
        if f64::from(i) >= (seconds - 0.2) * rate_hz {
            in_contact &= o.flags.has(Flags::CONTACT);
            (lo, hi, sum, count) = (lo.min(o.fz), hi.max(o.fz), sum + o.fz, count + 1.0);
            (fx_lo, fx_hi) = (fx_lo.min(o.fx), fx_hi.max(o.fx));
        }
    });
    FzTail {
        peak_to_peak: hi - lo,
        mean: sum / count,
        fx_peak_to_peak: fx_hi - fx_lo,
        in_contact,
        reset,
    }
}

/// Fz's peak to peak over the last 0.2 s of 1 s rolling the default size free at 5 km/h
/// with tire `p` at `rate_hz`, N; every one of those steps in contact.
fn fz_ripple_rolling_slowly(p: &TireParams, r0: f64, rate_hz: f64) -> f64 {
    let tail = fz_tail::<N, M>(p, r0, rate_hz, 5.0, 1.0);
    assert!(tail.in_contact);
    tail.peak_to_peak
}

/// The residual flexibility between elements is applied from the previous step's loads. That
/// lag takes `kn·dt·|λ|/(1 − |λ|)` of damping from each element's tread damper along the
/// pattern of loads where `kn·C` has its most negative eigenvalue λ, so a tread with too
/// little radial damping rings by itself (bundled tire with 0 N s/m^3 at 10 kHz: 231 N of Fz
/// peak to peak at 5 km/h; 500 N s/m^3: 22 N, measured with the check bypassed). The
/// constructor refuses such a tread, naming the least damping it accepts, which halves when
/// the rate doubles; what it accepts rolls quietly.
#[test]
fn a_tread_damping_the_lagged_residual_coupling_would_overcome_is_refused() {
    let (p, r0) = params();
    let least_at = |rate: f64| {
        let mut low = p;
        low.tread_radial_damping = 500.0;
        match Coefficients::<f64, N, M>::new(&low, rate) {
            Err(CoefficientError::TreadDamping {
                radial_damping,
                least,
                rate_hz,
            }) => {
                assert_eq!((radial_damping, rate_hz), (500.0, rate));
                least
            }
            other => panic!("{rate} Hz: {other:?}"),
        }
    };
    let (least10, least20) = (least_at(10_000.0), least_at(20_000.0));
    eprintln!("least tread radial damping: {least10:.1} N s/m^3 at 10 kHz, {least20:.1} at 20 kHz");
    assert!(
        least10 > 500.0 && least10 < p.tread_radial_damping,
        "{least10}"
    );
    assert!(
        (least20 * 2.0 / least10 - 1.0).abs() < 1e-9,
        "{least20} {least10}"
    );
    // The message names the field to change.
    let mut low = p;
    low.tread_radial_damping = 500.0;
    let message = Coefficients::<f64, N, M>::new(&low, 10_000.0)
        .unwrap_err()
        .to_string();
    assert!(message.contains("tread.radial_damping"), "{message}");
    // ... and the least rate that takes it: the least damping scales with the step.
    let rate = (10_000.0 * least10 / 500.0_f64).ceil();
    assert!(
        message.contains(&format!("at least {rate:.0} Hz")),
        "{message}"
    );
    assert!(Coefficients::<f64, N, M>::new(&low, rate).is_ok());
    assert!(Coefficients::<f64, N, M>::new(&low, rate - 2.0).is_err());
    eprintln!("{message}");
    // At 50 kHz the lag is a fifth as long, and 500 N s/m^3 is accepted (least {least10}/5).
    let at50 = Coefficients::<f64, N, M>::new(&low, 50_000.0);
    assert!(least10 / 5.0 < 500.0 && at50.is_ok(), "{at50:?}");
    // What is accepted rolls quietly: just above the least at 10 kHz, and 500 N s/m^3 at 50 kHz,
    // within a newton peak to peak, as the bundled tread.
    let mut marginal = p;
    marginal.tread_radial_damping = least10 * 1.01;
    let ripple = [
        fz_ripple_rolling_slowly(&marginal, r0, 10_000.0),
        fz_ripple_rolling_slowly(&low, r0, 50_000.0),
        fz_ripple_rolling_slowly(&p, r0, 10_000.0),
    ];
    eprintln!(
        "Fz peak to peak at 5 km/h: {ripple:.3?} N (marginal at 10 kHz, 500 at 50 kHz, bundled)"
    );
    assert!(ripple.iter().all(|r| *r < 1.0), "{ripple:?}");
}

/// The lowest rate, in steps of 250 Hz from 1 kHz, at which the constructor accepts size
/// (NN, MM) for tire `p`, and Fz's peak-to-peak there over the last 0.2 s of 1.5 s rolling free
/// on a flat road at each of `speeds` (km/h), N, with the mean Fz.
fn ripple_at_lowest_rate<const NN: usize, const MM: usize>(
    p: &TireParams,
    r0: f64,
    speeds: &[f64],
) -> (f64, Vec<(f64, f64, f64)>) {
    let mut rate = 1_000.0;
    while Coefficients::<f64, NN, MM>::new(p, rate).is_err() {
        rate += 250.0;
        assert!(rate <= 50_000.0, "({NN}, {MM}) refused at every rate");
    }
    let ripple = speeds
        .iter()
        .map(|&kmh| {
            let tail = fz_tail::<NN, MM>(p, r0, rate, kmh, 1.5);
            assert!(!tail.reset, "({NN}, {MM}) at {rate} Hz, {kmh} km/h");
            (tail.peak_to_peak, tail.mean, tail.fx_peak_to_peak)
        })
        .collect();
    (rate, ripple)
}

/// The step takes the contact forces explicitly, from the positions at the start of the step;
/// the constructor checks each mode against the largest stiffness the loaded elements put on
/// any combination of the modes (a dent under the footprint, which all of them carry), not on
/// each mode alone. Every size the command line offers, at the lowest rate it accepts, rolls
/// from 30 to 150 km/h with Fz steady to within 5 % of the load peak to peak (most of that the
/// relabelling of coarse elements: (8, 16) ripples by 26 N at 5 km/h at 10 kHz too), and Fx
/// within 3 % ((8, 16) at 150 km/h: 82 N of 3,803 N). When each mode was checked alone, (12, 24) was accepted from 1.75 kHz, where it
/// rang by 3.9 kN peak to peak at 5 km/h and 6.7 kN at 150 km/h (measured). While the tread's
/// shear spring lagged the belt by a step (see
/// `the_tread_shear_damping_is_the_tires_at_any_rate`), (8, 16) at 2 kHz rang in Fx by 300 to
/// 700 N at 30 km/h.
#[test]
fn every_size_at_the_lowest_rate_it_is_accepted_rolls_steadily() {
    let (p, r0) = params();
    let speeds = [30.0, 150.0];
    let runs = [
        ("8:16", ripple_at_lowest_rate::<8, 16>(&p, r0, &speeds)),
        ("12:24", ripple_at_lowest_rate::<12, 24>(&p, r0, &speeds)),
        ("16:32", ripple_at_lowest_rate::<16, 32>(&p, r0, &speeds)),
        ("16:64", ripple_at_lowest_rate::<16, 64>(&p, r0, &speeds)),
        ("24:48", ripple_at_lowest_rate::<24, 48>(&p, r0, &speeds)),
        ("32:64", ripple_at_lowest_rate::<32, 64>(&p, r0, &speeds)),
    ];
    for (size, (rate, ripple)) in &runs {
        eprintln!(
            "{size} from {rate} Hz: Fz peak to peak (N) and mean (N), Fx peak to peak (N), at {speeds:?} km/h: {ripple:.1?}"
        );
        for (pp, mean, fx_pp) in ripple {
            assert!(*pp < 0.05 * mean, "{size} at {rate} Hz: {pp} N of {mean} N");
            assert!(
                *fx_pp < 0.03 * mean,
                "{size} at {rate} Hz: Fx {fx_pp} N, Fz {mean} N"
            );
        }
    }
}

/// Standing 14.5 mm down with the wheel free, a 5 ms drive torque of 100 N m sets the wheel and
/// the belt rocking on the tread's shear (the fore/aft mode, near 27 Hz). Returns its
/// frequency (Hz) and decay rate (1/s), from the extrema of Fx 30 to 400 ms after the pulse:
/// the mean spacing of the extrema, and a least-squares line through `ln |Fx − mean|`.
fn rocking<const NN: usize, const MM: usize>(p: &TireParams, r0: f64, rate: f64) -> (f64, f64) {
    let c = Coefficients::<f64, NN, MM>::new(p, rate).unwrap();
    let mut settling = *p;
    settling.damping_ratios = [0.5; 3];
    let cs = Coefficients::<f64, NN, MM>::new(&settling, rate).unwrap_or_else(|_| c.clone());
    let mut s = State::<f64, NN, MM>::rest();
    let dt = 1.0 / rate;
    let input = |spin| Input {
        spindle_position: [0.0, r0 - 0.0145],
        spindle_velocity: [0.0; 2],
        spin,
        friction: 1.0,
        road: &FlatRoad as &dyn RoadProfile<f64>,
    };
    for i in 0..(rate as usize) {
        let co = if i < (rate * 0.5) as usize { &cs } else { &c };
        step(co, &mut s, &input(Spin::Speed(0.0)));
    }
    let mut fx = Vec::new();
    for i in 0..(0.4 * rate) as usize {
        let t = i as f64 * dt;
        let torque = if t < 0.005 { 100.0 } else { 0.0 };
        let o = step(&c, &mut s, &input(Spin::Torque(torque)));
        assert!(
            o.flags.has(Flags::CONTACT) && !o.flags.has(Flags::SLIDING),
            "{o:?}"
        );
        fx.push((t, o.fx));
    }
    let tail: Vec<(f64, f64)> = fx.into_iter().filter(|(t, _)| *t >= 0.03).collect();
    let mean = tail.iter().map(|x| x.1).sum::<f64>() / tail.len() as f64;
    let ext: Vec<(f64, f64)> = tail
        .windows(3)
        .filter(|w| {
            let (a, b, c) = (w[0].1 - mean, w[1].1 - mean, w[2].1 - mean);
            (b.abs() > a.abs() && b.abs() >= c.abs()) && (a * b > 0.0 && b * c > 0.0)
        })
        .map(|w| (w[1].0, (w[1].1 - mean).abs().ln()))
        .collect();
    assert!(ext.len() >= 8, "{} extrema", ext.len());
    let n = ext.len() as f64;
    let (st, sy) = ext.iter().fold((0.0, 0.0), |(a, b), e| (a + e.0, b + e.1));
    let (tm, ym) = (st / n, sy / n);
    let (sxy, sxx) = ext.iter().fold((0.0, 0.0), |(a, b), e| {
        (a + (e.0 - tm) * (e.1 - ym), b + (e.0 - tm) * (e.0 - tm))
    });
    let half_period = (ext[ext.len() - 1].0 - ext[0].0) / (n - 1.0);
    (0.5 / half_period, -sxy / sxx)
}

/// The tread's shear spring acts with the shear deflection at the start of the step, where the
/// belt is when the normal force is taken, so the shear's damping is the tire's own at every
/// rate: the fore/aft rocking on the footprint's shear decays alike at 2.5 and 40 kHz. (With the
/// deflection of the step before, the spring lagged the belt by one step, a damper of −ks·dt
/// per area beside the tread's 2.0e4 N s/m^3: −2.4e4 at 2.5 kHz, −1.5e3 at 40 kHz.)
#[test]
fn the_tread_shear_damping_is_the_tires_at_any_rate() {
    let (p, r0) = params();
    let (f_slow, d_slow) = rocking::<12, 24>(&p, r0, 2_500.0);
    let (f_fast, d_fast) = rocking::<12, 24>(&p, r0, 40_000.0);
    eprintln!(
        "rocking mode: {f_slow:.2} Hz, decay {d_slow:.2} 1/s at 2.5 kHz; {f_fast:.2} Hz, {d_fast:.2} 1/s at 40 kHz"
    );
    assert!(
        d_fast > 0.0 && (d_slow / d_fast - 1.0).abs() < 0.05,
        "{d_slow} / {d_fast} 1/s"
    );
    assert!(
        (f_slow / f_fast - 1.0).abs() < 0.02,
        "{f_slow} / {f_fast} Hz"
    );
}

/// `Flags::WINDOW_EDGE` says that an element at either end of the footprint window (0.5 rad
/// from the bottom, 185 mm of arc) is in contact, where the contact may reach beyond the
/// elements. Standing at the rigs' 14.5 mm and rolling at 30 km/h the flag stays off. A 60 mm
/// curb 160 to 300 mm ahead meets the window's front element (the unloaded tread clears the
/// road there by about 34 mm); a 45 mm one, pushing the belt up, ends its contact one element
/// inside the window, and a 45 mm block 100 to 150 mm ahead meets only elements inside it.
/// Pressed 100 mm down, the footprint itself (377 mm long) fills the window.
#[test]
fn a_contact_at_the_window_edge_is_flagged() {
    let (p, r0) = params();
    let c = Coefficients::<f64, N, M>::new(&p, 10_000.0).unwrap();
    let block = |from: f64, to: f64, height: f64| -> Vec<f64> {
        (0..400)
            .map(|i| {
                let x = f64::from(i) * 1e-3;
                if (from..to).contains(&x) { height } else { 0.0 }
            })
            .collect()
    };
    let (tall, low, short) = (
        block(0.16, 0.30, 0.06),
        block(0.16, 0.30, 0.045),
        block(0.10, 0.15, 0.045),
    );
    let tall = SampledRoad::new(0.0, 1e-3, &tall).unwrap();
    let low = SampledRoad::new(0.0, 1e-3, &low).unwrap();
    let short = SampledRoad::new(0.0, 1e-3, &short).unwrap();
    let cases: [(&dyn RoadProfile<f64>, f64, bool); 5] = [
        (&FlatRoad, 0.0145, false),
        (&short, 0.0145, false),
        (&low, 0.0145, false),
        (&tall, 0.0145, true),
        (&FlatRoad, 0.1, true),
    ];
    for (road, deflection, expected) in cases {
        let mut s = State::<f64, N, M>::rest();
        let o = stand(&c, &mut s, road, r0 - deflection, 4_001);
        eprintln!(
            "deflection {deflection} m: Fz {:.0} N, contact length {:.3} m, flags {:#x}",
            o.fz, o.contact_length, o.flags.0
        );
        assert!(o.flags.has(Flags::CONTACT));
        assert_eq!(
            o.flags.has(Flags::WINDOW_EDGE),
            expected,
            "{deflection} m, {o:?}"
        );
    }
    let mut edge = false;
    roll_on_flat(8_000, |_, _, o| edge |= o.flags.has(Flags::WINDOW_EDGE));
    assert!(!edge);
}

/// The contact elements move with the belt and are relabelled every element pitch; steady
/// rolling on a flat road must stay steady (no force ripple at the pitch frequency, about
/// 1.4 kHz at 30 km/h at M = 64). The bound, 0.1 % of the load, is a tenth of what the paper's figures
/// resolve.
#[test]
fn steady_rolling_on_a_flat_road_is_steady() {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut relabelled = 0;
    let mut last = 0.0;
    roll_on_flat(20_000, |i, s, o| {
        assert!((0.0..1.0).contains(&s.grid_offset));
        if s.grid_offset < last {
            relabelled += 1;
        }
        last = s.grid_offset;
        if i >= 15_000 {
            lo = lo.min(o.fz);
            hi = hi.max(o.fz);
        }
    });
    // 2 s at 8.33 m/s over a pitch of about 6 mm: some 2,800 relabellings.
    eprintln!(
        "{relabelled} relabellings; Fz {lo:.3}..{hi:.3} N over the last 0.5 s ({:.4} %)",
        (hi - lo) / lo * 100.0
    );
    assert!(relabelled > 1_500, "{relabelled}");
    assert!((hi - lo) / lo < 1e-3, "Fz {lo}..{hi}");
}

/// Rolls the default model free at 30 km/h on a flat road, 14.5 mm below the unloaded radius
/// (about 4400 N), from a settled start (the first 0.4 s heavily damped); `each` sees every
/// step's index, state and output.
fn roll_on_flat(steps: u32, each: impl FnMut(u32, &State<f64, N, M>, &Output<f64>)) {
    roll_on(&FlatRoad, steps, each);
}

/// As [`roll_on_flat`], on `road`.
fn roll_on(
    road: &dyn RoadProfile<f64>,
    steps: u32,
    each: impl FnMut(u32, &State<f64, N, M>, &Output<f64>),
) {
    let (p, r0) = params();
    roll_with(&p, r0, 10_000.0, 30.0, road, steps, each);
}

/// As [`roll_on`], with tire `p` (unloaded radius `r0`, m) at `rate_hz` and `kmh`; the first
/// 0.4 s heavily damped.
fn roll_with<const NN: usize, const MM: usize>(
    p: &TireParams,
    r0: f64,
    rate_hz: f64,
    kmh: f64,
    road: &dyn RoadProfile<f64>,
    steps: u32,
    mut each: impl FnMut(u32, &State<f64, NN, MM>, &Output<f64>),
) {
    let c = Coefficients::<f64, NN, MM>::new(p, rate_hz).unwrap();
    let mut settling = *p;
    settling.damping_ratios = [0.5; 3];
    // (At the lowest rates the heavily damped modes may not be stable: then no settling.)
    let cs = Coefficients::<f64, NN, MM>::new(&settling, rate_hz).unwrap_or_else(|_| c.clone());
    let mut s = State::<f64, NN, MM>::rest();
    let (v, z, dt) = (kmh / 3.6, r0 - 0.0145, 1.0 / rate_hz);
    let settled = (0.4 * rate_hz) as u32;
    for i in 0..steps {
        let input = Input {
            spindle_position: [v * f64::from(i) * dt, z],
            spindle_velocity: [v, 0.0],
            spin: if i == 0 {
                Spin::Speed(v / p.belt_radius)
            } else {
                Spin::Torque(0.0)
            },
            friction: 1.0,
            road,
        };
        let o = step(if i < settled { &cs } else { &c }, &mut s, &input);
        each(i, &s, &o);
    }
}

/// The plane z = 0, but never said to be flat: every ray is marched against it and the
/// crossing found by bisection, as over a road feature.
struct LevelProfile;

impl RoadProfile<f64> for LevelProfile {
    fn height(&self, _x: f64) -> f64 {
        0.0
    }
    fn max_height(&self) -> f64 {
        0.0
    }
}

/// The step finds the rays of the elements over a flat part of the road from their heights
/// alone, in one pass; over a road feature it marches each ray against the profile. On the
/// plane z = 0 presented both ways the two must give the same forces, to the bisection's
/// resolution (the ray's 21 mm in 8 samples, then 10 halvings: 2.6 um per ray, against a
/// 14.5 mm deflection), and the same contact length to within one element's arc (an element
/// at the footprint's edge, its force near zero, may count in one and not in the other).
#[test]
fn flat_road_rays_agree_with_rays_marched_against_the_profile() {
    let mut flat = Vec::new();
    roll_on_flat(12_000, |i, _, o| {
        if i >= 8_000 {
            flat.push(*o);
        }
    });
    let mut marched = Vec::new();
    roll_on(&LevelProfile, 12_000, |i, _, o| {
        if i >= 8_000 {
            marched.push(*o);
        }
    });
    let (p, _) = params();
    let arc = p.belt_radius * 2.0 * p.footprint_half_angle / (M - 1) as f64;
    let (mut dz, mut dx, mut dl) = (0.0f64, 0.0f64, 0.0f64);
    for (a, b) in flat.iter().zip(&marched) {
        assert!(a.flags.has(Flags::CONTACT) && b.flags.has(Flags::CONTACT));
        dz = dz.max((a.fz - b.fz).abs() / a.fz);
        dx = dx.max((a.fx - b.fx).abs());
        dl = dl.max((a.contact_length - b.contact_length).abs());
    }
    eprintln!(
        "flat against marched: Fz {dz:.2e} of it, Fx {dx:.4} N, contact length {:.2} arcs",
        dl / arc
    );
    assert!(dz < 1e-4, "Fz differs by {dz} of it");
    assert!(dx < 0.5, "Fx differs by {dx} N");
    assert!(
        dl <= arc * (1.0 + 1e-9),
        "contact length differs by {dl} m (arc {arc} m)"
    );
}

fn settle<T: ringtire::float::Float>(
    c: &Coefficients<T, N, M>,
    s: &mut State<T, N, M>,
    z: f64,
    steps: usize,
) -> f64 {
    stand(c, s, &FlatRoad, z, steps).fz.to_f64()
}

/// `steps` steps standing (no spin, friction 1) with the spindle at height `z` over `road`;
/// the last step's output.
fn stand<T: ringtire::float::Float>(
    c: &Coefficients<T, N, M>,
    s: &mut State<T, N, M>,
    road: &dyn RoadProfile<T>,
    z: f64,
    steps: usize,
) -> Output<T> {
    let input = Input {
        spindle_position: [T::ZERO, T::from_f64(z)],
        spindle_velocity: [T::ZERO; 2],
        spin: Spin::Speed(T::ZERO),
        friction: T::ONE,
        road,
    };
    let mut o = Output::default();
    for _ in 0..steps {
        o = step(c, s, &input);
    }
    o
}

#[test]
fn no_heap_allocation_in_1e5_steps() {
    let (p, r0) = params();
    let c = Coefficients::<f64, N, M>::new(&p, 10_000.0).unwrap();
    let mut s = State::rest();
    let road = FlatRoad;
    let info = allocation_counter::measure(|| {
        for i in 0..100_000 {
            let x = i as f64 * 1e-4 * 8.0;
            let input = Input {
                spindle_position: [x, r0 - 0.015],
                spindle_velocity: [8.0, 0.0],
                spin: Spin::Torque(0.0),
                friction: 1.0,
                road: &road,
            };
            std::hint::black_box(step(&c, &mut s, &input));
        }
    });
    assert_eq!(info.count_total, 0, "{info:?}");
}

#[test]
fn garbage_inputs_never_panic_and_the_model_recovers() {
    let (p, r0) = params();
    let c = Coefficients::<f32, N, M>::new(&p, 10_000.0).unwrap();
    let mut s = State::rest();
    let reference = settle(&c, &mut s, r0 - 0.015, 30_000);
    let mut rng = 0x9E37_79B9_7F4A_7C15_u64;
    let mut next = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        rng
    };
    let pick = |bits: u64| -> f32 {
        match bits % 8 {
            0 => f32::NAN,
            1 => f32::INFINITY,
            2 => -f32::INFINITY,
            3 => f32::from_bits((bits >> 32) as u32),
            4 => 1e30,
            5 => -1e30,
            _ => ((bits >> 11) as f32 / (1u64 << 53) as f32 - 0.5) * 4.0,
        }
    };
    let road = FlatRoad;
    let mut flagged = 0u32;
    for _ in 0..1_000_000 {
        let input = Input {
            spindle_position: [pick(next()), pick(next())],
            spindle_velocity: [pick(next()), pick(next())],
            spin: if next() % 2 == 0 {
                Spin::Speed(pick(next()))
            } else {
                Spin::Torque(pick(next()))
            },
            friction: pick(next()),
            road: &road,
        };
        let o = step(&c, &mut s, &input);
        if o.flags.has(Flags::BAD_INPUT) {
            flagged += 1;
        }
        assert!(o.fx.is_finite() && o.fz.is_finite() && o.my.is_finite());
    }
    assert!(flagged > 500_000, "{flagged}");
    let sum: f32 =
        s.a.iter()
            .chain(&s.b)
            .chain(&s.va)
            .chain(&s.vb)
            .chain(&s.shear)
            .sum::<f32>()
            + s.theta
            + s.theta_rate
            + s.spin;
    assert!(sum.is_finite());
    // Sane inputs again: lifted off the road (which clears the tread's stuck shear, a real
    // friction memory) and loaded again, the tire carries the same load as before.
    settle(&c, &mut s, r0 + 0.05, 5_000);
    let after = settle(&c, &mut s, r0 - 0.015, 30_000);
    assert!(
        (after - reference).abs() < 1e-3 * reference,
        "{after} vs {reference}"
    );
}

#[test]
fn f32_tracks_f64() {
    let (p, r0) = params();
    let c64 = Coefficients::<f64, N, M>::new(&p, 10_000.0).unwrap();
    let c32 = Coefficients::<f32, N, M>::new(&p, 10_000.0).unwrap();
    let (mut s64, mut s32) = (State::rest(), State::rest());
    let f64_ = settle(&c64, &mut s64, r0 - 0.015, 3_000);
    let f32_ = settle(&c32, &mut s32, r0 - 0.015, 3_000);
    assert!((f32_ - f64_).abs() < 1e-4 * f64_, "{f32_} vs {f64_}");
    // Rolling at 30 km/h with the spin free: forces within 0.5 % of the static load.
    let v = 30.0 / 3.6;
    let road = FlatRoad;
    let (mut worst, mut w0) = (0.0_f64, 0.0_f64);
    s64.spin = v / 0.371;
    s32.spin = (v / 0.371) as f32;
    for i in 0..5_000 {
        let x = i as f64 * 1e-4 * v;
        let a = step(
            &c64,
            &mut s64,
            &Input {
                spindle_position: [x, r0 - 0.015],
                spindle_velocity: [v, 0.0],
                spin: Spin::Torque(0.0),
                friction: 1.0,
                road: &road,
            },
        );
        let b = step(
            &c32,
            &mut s32,
            &Input {
                spindle_position: [x as f32, (r0 - 0.015) as f32],
                spindle_velocity: [v as f32, 0.0],
                spin: Spin::Torque(0.0),
                friction: 1.0,
                road: &road,
            },
        );
        worst = worst
            .max((a.fz - f64::from(b.fz)).abs())
            .max((a.fx - f64::from(b.fx)).abs());
        w0 = w0.max(a.fz.abs());
    }
    eprintln!(
        "f32 against f64 over 0.5 s rolling: largest force difference {worst:.3} N of {w0:.0} N"
    );
    assert!(worst < 5e-3 * w0, "{worst} of {w0}");
}

/// Settles the model on `road` at a fixed spindle (no spin) with the heavily damped settling
/// coefficients and returns the vertical force.
fn settle_on<const NN: usize, const MM: usize>(
    p: &TireParams,
    road: &dyn ringtire::reduced::RoadProfile<f64>,
    s: &mut State<f64, NN, MM>,
    z: f64,
) -> f64 {
    let mut settling = *p;
    settling.damping_ratios = [0.5; 3];
    let c = Coefficients::<f64, NN, MM>::new(&settling, 10_000.0).unwrap();
    let input = Input {
        spindle_position: [0.0, z],
        spindle_velocity: [0.0; 2],
        spin: Spin::Speed(0.0),
        friction: 1.0,
        road,
    };
    let mut fz = 0.0;
    for _ in 0..6_000 {
        fz = step(&c, s, &input).fz;
    }
    fz
}

/// The tire standing on a 14 mm square cleat (the envelopment rig's) at the 2670 N preload's
/// spindle height, against (64, 256), whose modes and elements resolve the cleat directly. The
/// residual flexibility that couples neighbouring elements (their displacement and slope) makes
/// the coarse sizes carry nearly the same load: (24, 48) and the default within 2 % (1.6 % and
/// 1.5 % measured; with each element's residual flexibility on its own, 5.8 % and 2.4 % soft).
#[test]
fn a_narrow_cleat_is_carried_as_by_a_fine_model() {
    fn on_cleat<const NN: usize, const MM: usize>(p: &TireParams, z: f64) -> f64 {
        let dx = 2.5e-4;
        let heights: Vec<f64> = (0..=400)
            .map(|i| {
                let x = -0.05 + dx * f64::from(i);
                if x.abs() <= 0.007 { 0.014 } else { 0.0 }
            })
            .collect();
        let cleat = ringtire::reduced::SampledRoad::new(-0.05, dx, &heights).unwrap();
        let mut s = State::<f64, NN, MM>::rest();
        settle_on(p, &FlatRoad, &mut s, z);
        settle_on(p, &cleat, &mut s, z)
    }
    let (p, r0) = params();
    let z = r0 - 0.00942;
    let fine = on_cleat::<64, 256>(&p, z);
    assert!(fine > 4_000.0, "{fine}");
    for (size, f, tol) in [
        ((24, 48), on_cleat::<24, 48>(&p, z), 0.02),
        ((N, M), on_cleat::<N, M>(&p, z), 0.02),
    ] {
        assert!(
            (f / fine - 1.0).abs() < tol,
            "{size:?}: {f:.0} N, (64, 256): {fine:.0} N"
        );
    }
}

/// Free rolling on a flat road: the belt is inextensible and its footprint sticks, so the
/// effective rolling radius is the belt radius (the full model gives 371.0 mm for R = 371 mm).
/// The material's speed along the belt is Ω·R also where the belt bends into the footprint:
/// with the modes' linear kinematics alone it came out 1.2 mm too large.
#[test]
fn free_rolling_radius_is_the_belt_radius() {
    let (p, _) = params();
    let mut sum = 0.0;
    roll_on_flat(20_000, |i, _, o| {
        if i >= 10_000 {
            sum += o.rolling_radius;
        }
    });
    let radius = sum / 10_000.0;
    assert!(
        (radius - p.belt_radius).abs() < 0.5e-3,
        "rolling radius {:.2} mm, belt radius {:.2} mm",
        radius * 1e3,
        p.belt_radius * 1e3
    );
}

/// Load against deflection on a flat road, 6 to 30 mm, against the full nonlinear model: within
/// 2 % everywhere (measured 1.0 to 1.3 %). The belt's hoop tension falls under load (by about
/// ΣF_r/2π at the bottom, plus the sidewall's tangential reaction), which softens the tension
/// part of every flexible mode; and the bent belt shrinks to keep its length. Without the two the
/// linear ring was 2.5 to 6.5 % stiffer than the full model over this range.
#[test]
fn load_deflection_follows_the_full_model() {
    use ringtire_host_sim::full::{FullModel, FullParams, ModelOptions};
    use ringtire_host_sim::reduced_host;
    use ringtire_host_sim::rigs::{reduced, static_rig};
    let tire = TireFile::load_or_default(None).unwrap();
    let fp = FullParams::from_tire(&tire, 128).unwrap();
    let (r0, mu) = (fp.unloaded_radius, fp.friction_static);
    let mut full = FullModel::new(fp, ModelOptions::default()).unwrap();
    // The rigs' 2 mm steps: with friction the footprint's shear depends on the path.
    let pts = static_rig::sweep(&mut full, 2e-3, 10_500.0).unwrap();
    let p = params_from_tire(&tire).unwrap();
    let mut model = reduced_host::build(&p, 10_000.0, N, M).unwrap();
    let mut checked = 0;
    for q in pts.iter().filter(|q| q.deflection <= 0.0301) {
        let o = reduced::at_deflection(model.as_mut(), r0, q.deflection, mu);
        if q.deflection < 0.0059 {
            continue;
        }
        let ratio = o.fz / q.fz;
        assert!(
            (ratio - 1.0).abs() < 0.02,
            "at {:.0} mm: reduced {:.0} N, full {:.0} N",
            q.deflection * 1e3,
            o.fz,
            q.fz
        );
        checked += 1;
    }
    assert_eq!(checked, 13);
}

/// Heights of a semicircular cleat of `radius` sampled every `dx` from its front edge to its
/// rear one (`2·radius/dx` intervals), m.
fn semicircle(radius: f64, dx: f64) -> Vec<f64> {
    let intervals = (2.0 * radius / dx).round() as u32;
    (0..=intervals)
        .map(|i| {
            let x = -radius + dx * f64::from(i);
            (radius * radius - x * x).max(0.0).sqrt()
        })
        .collect()
}

/// A profile that answers everything as the one it wraps except `stands_still`, left at the
/// trait's default (`false`): the step then asks it for the surface velocity at every element.
struct Unsaid<'a>(ringtire::reduced::SampledRoad<'a, f64>);

impl RoadProfile<f64> for Unsaid<'_> {
    fn height(&self, x: f64) -> f64 {
        self.0.height(x)
    }
    fn flat_over(&self, x0: f64, x1: f64) -> bool {
        self.0.flat_over(x0, x1)
    }
    fn max_height(&self) -> f64 {
        self.0.max_height()
    }
}

/// A road that says it stands still (`SampledRoad`, `FlatRoad`) lets the step skip asking it
/// for the surface velocity; the result must be the same bits as asking (a zero velocity is
/// subtracted). Rolling at 30 km/h over a 10 mm semicircular cleat, with sliding: every output
/// of every step bit for bit.
#[test]
fn a_road_that_says_it_stands_still_gives_the_same_bits_as_asking_it() {
    let (dx, radius, at) = (2.5e-4, 0.01, 0.5);
    let heights = semicircle(radius, dx);
    let road = ringtire::reduced::SampledRoad::new(at - radius, dx, &heights).unwrap();
    assert!(road.stands_still() && RoadProfile::<f64>::stands_still(&FlatRoad));
    let unsaid = Unsaid(road);
    assert!(!unsaid.stands_still());
    let bits = |o: &Output<f64>| {
        [o.fx, o.fz, o.my, o.contact_length, o.rolling_radius, o.spin].map(f64::to_bits)
    };
    let (mut said, mut asked) = (Vec::new(), Vec::new());
    roll_on(&road, 9_000, |_, _, o| said.push((bits(o), o.flags)));
    roll_on(&unsaid, 9_000, |_, _, o| asked.push((bits(o), o.flags)));
    let sliding = said.iter().filter(|(_, f)| f.has(Flags::SLIDING)).count();
    let in_contact = said.iter().filter(|(_, f)| f.has(Flags::CONTACT)).count();
    assert!(
        sliding > 0 && in_contact > 8_000,
        "{sliding} sliding, {in_contact} in contact"
    );
    assert_eq!(said.len(), asked.len());
    for (i, (a, b)) in said.iter().zip(&asked).enumerate() {
        assert_eq!(a, b, "step {i}");
    }
}

/// A road whose surface runs at `speed` toward −x (a belt rig, or a drum of infinite radius)
/// under a standing spindle, carrying `profile` with it: the profile is moved to start at
/// `start − speed·t` before each step.
struct Treadmill<'a> {
    profile: ringtire::reduced::SampledRoad<'a, f64>,
    speed: f64,
}

impl RoadProfile<f64> for Treadmill<'_> {
    fn height(&self, x: f64) -> f64 {
        self.profile.height(x)
    }
    fn flat_over(&self, x0: f64, x1: f64) -> bool {
        self.profile.flat_over(x0, x1)
    }
    fn max_height(&self) -> f64 {
        self.profile.max_height()
    }
    fn surface_velocity(&self, _x: f64, _z: f64) -> [f64; 2] {
        [-self.speed, 0.0]
    }
}

/// Only the motion of the spindle relative to the road's surface matters: the tire rolling at
/// 30 km/h over a standing road and a 10 mm semicircular cleat on it, and the tire on a
/// standing spindle over a surface that carries the same cleat back at 30 km/h, must give the
/// same forces, moment and rolling radius at every step (the two differ only in rounding: the
/// road's velocity is subtracted from the belt's instead of the spindle's added). Through the
/// start, the steady rolling and the cleat's passage, with friction and sliding.
#[test]
fn a_moving_road_under_a_standing_spindle_rolls_as_the_spindle_over_the_road() {
    let (p, r0) = params();
    let c = Coefficients::<f64, N, M>::new(&p, 10_000.0).unwrap();
    let (v, z, dt) = (30.0 / 3.6, r0 - 0.0145, 1e-4);
    // The cleat's centre 5 m ahead of the spindle at the start: it passes at 0.6 s.
    let (dx, radius, ahead) = (2.5e-4, 0.01, 5.0);
    let heights = semicircle(radius, dx);
    let standing = ringtire::reduced::SampledRoad::new(ahead - radius, dx, &heights).unwrap();
    let mut belt = Treadmill {
        profile: standing,
        speed: v,
    };
    let (mut moving_spindle, mut moving_road) = (State::<f64, N, M>::rest(), State::rest());
    let (mut dz, mut dx_, mut dm, mut dr) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut fz_max, mut fz_min, mut sliding) = (0.0f64, f64::INFINITY, 0);
    for i in 0..7_000u32 {
        let t = f64::from(i) * dt;
        let spin = if i == 0 {
            Spin::Speed(v / p.belt_radius)
        } else {
            Spin::Torque(0.0)
        };
        let a = step(
            &c,
            &mut moving_spindle,
            &Input {
                spindle_position: [v * t, z],
                spindle_velocity: [v, 0.0],
                spin,
                friction: 1.0,
                road: &standing,
            },
        );
        belt.profile.set_start(ahead - radius - v * t);
        let b = step(
            &c,
            &mut moving_road,
            &Input {
                spindle_position: [0.0, z],
                spindle_velocity: [0.0, 0.0],
                spin,
                friction: 1.0,
                road: &belt,
            },
        );
        assert_eq!(a.flags, b.flags, "step {i}");
        dz = dz.max((a.fz - b.fz).abs());
        dx_ = dx_.max((a.fx - b.fx).abs());
        dm = dm.max((a.my - b.my).abs());
        dr = dr.max((a.rolling_radius - b.rolling_radius).abs());
        if i >= 5_000 {
            (fz_max, fz_min) = (fz_max.max(a.fz), fz_min.min(a.fz));
        }
        sliding += u32::from(a.flags.has(Flags::SLIDING));
    }
    println!(
        "Fz {fz_min:.0}..{fz_max:.0} N over the cleat; {sliding} steps sliding; largest differences: Fz {dz:.2e} N, Fx {dx_:.2e} N, My {dm:.2e} N m, rolling radius {dr:.2e} m"
    );
    // The cleat passed, and some elements slid.
    assert!(fz_max - fz_min > 1_000.0, "Fz {fz_min}..{fz_max}");
    assert!(sliding > 0);
    // Measured: 1.6e-11 N, 1.3e-11 N, 2.6e-12 N m and 2.8e-16 m.
    assert!(
        dz < 1e-6 && dx_ < 1e-6,
        "Fz differs by {dz} N, Fx by {dx_} N"
    );
    assert!(dm < 1e-7, "My differs by {dm} N m");
    assert!(dr < 1e-12, "rolling radius differs by {dr} m");
}
