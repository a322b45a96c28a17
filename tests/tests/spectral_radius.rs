//! The whole discrete system's spectral radius in contact, standing and rolling: the step
//! linearised by central differences (every mode, the torsion, each element's tread shear, its
//! lagged load and its length term; rolling, also the elements' place and the free wheel's
//! spin), and the eigenvalues of that Jacobian: about a settled standing state for one step,
//! and, rolling, over the steps after which the elements come back to where they were. The
//! constructor checks stability mode by mode, with the contact's stiffest combination and the
//! lagged coupling bounded apart; this computes the coupled system's transition matrix itself,
//! independently of that check, at every size at the least rate the constructor accepts, and
//! at 10 kHz.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp,
    clippy::cast_precision_loss
)] // test code

use nalgebra::DMatrix;
use nalgebra::linalg::Schur;
use ringtire::reduced::{Coefficients, FlatRoad, Input, Output, Spin, State, TireParams, step};
use ringtire_host_sim::reduced_host::{least_rate, params_from_tire};
use ringtire_host_sim::tire_file::TireFile;

fn params() -> (TireParams, f64) {
    let tire = TireFile::load_or_default(None).unwrap();
    (
        params_from_tire(&tire).unwrap(),
        tire.unloaded_radius.unwrap(),
    )
}

/// The state's real variables, in a fixed order, with the scale of a perturbation of each.
fn flatten<const N: usize, const M: usize>(s: &State<f64, N, M>) -> Vec<f64> {
    let mut x = Vec::with_capacity(4 * N + 2 + 3 * M);
    for f in [&s.a, &s.b, &s.va, &s.vb] {
        x.extend_from_slice(f);
    }
    x.push(s.theta);
    x.push(s.theta_rate);
    for f in [&s.shear, &s.load, &s.length_term] {
        x.extend_from_slice(f);
    }
    x
}

fn scales<const N: usize, const M: usize>() -> Vec<f64> {
    // m for positions, m/s for rates, N for loads: about a millionth of their sizes here.
    let mut h = Vec::new();
    h.extend(std::iter::repeat_n(1e-9, 2 * N));
    h.extend(std::iter::repeat_n(1e-6, 2 * N));
    h.push(1e-9);
    h.push(1e-6);
    h.extend(std::iter::repeat_n(1e-9, M));
    h.extend(std::iter::repeat_n(1e-4, M));
    h.extend(std::iter::repeat_n(1e-9, M));
    h
}

fn unflatten<const N: usize, const M: usize>(
    base: &State<f64, N, M>,
    x: &[f64],
) -> State<f64, N, M> {
    let mut s = *base;
    let mut it = x.iter().copied();
    for f in [&mut s.a, &mut s.b, &mut s.va, &mut s.vb] {
        for v in f.iter_mut() {
            *v = it.next().unwrap();
        }
    }
    s.theta = it.next().unwrap();
    s.theta_rate = it.next().unwrap();
    for f in [&mut s.shear, &mut s.load, &mut s.length_term] {
        for v in f.iter_mut() {
            *v = it.next().unwrap();
        }
    }
    assert!(it.next().is_none());
    s
}

/// `j` without the variables whose column or row is zero (elements out of contact, whose shear
/// and load the step clears; a state the step does not read): each such variable is an
/// eigenvalue 0 (expanding `det(J − λI)` along that column or row gives `−λ` times the minor),
/// so the rest of the spectrum is the reduced matrix's. Removed until none is left.
fn without_null_variables(mut j: DMatrix<f64>) -> DMatrix<f64> {
    loop {
        let n = j.nrows();
        let null = (0..n)
            .find(|&i| j.column(i).iter().all(|&v| v == 0.0) || j.row(i).iter().all(|&v| v == 0.0));
        match null {
            Some(i) => j = j.remove_row(i).remove_column(i),
            None => return j,
        }
    }
}

/// `j` balanced (Parlett and Reinsch): a diagonal similarity by powers of 2 that brings each
/// variable's row and column to the same norm, which leaves the eigenvalues as they are (and
/// exact) and lets the QR iteration converge on a matrix whose variables differ in scale.
fn balanced(mut j: DMatrix<f64>) -> DMatrix<f64> {
    let n = j.nrows();
    for _ in 0..100 {
        let mut changed = false;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&k| k != i).map(|k| j[(k, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&k| k != i).map(|k| j[(i, k)].abs()).sum();
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let mut f = 1.0;
            while c * f * f < r / 4.0 {
                f *= 2.0;
            }
            while c * f * f > 4.0 * r {
                f /= 2.0;
            }
            if f != 1.0 {
                changed = true;
                for k in 0..n {
                    j[(k, i)] *= f;
                    j[(i, k)] /= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
    j
}

/// `j^(2^p)` by `p` squarings.
fn power(j: &DMatrix<f64>, p: u32) -> DMatrix<f64> {
    let mut a = j.clone();
    for _ in 0..p {
        a = &a * &a;
    }
    a
}

/// The spectral radius by Gelfand's formula, `lim ‖Aᵏ‖^(1/k)`, at `k = 2^p`, with each square
/// normalised (its logarithm kept) so that nothing overflows or underflows.
fn gelfand(a: &DMatrix<f64>, p: u32) -> f64 {
    // A^(2^p) = Π n_i^(2^(p−i)) B_p, with n_i = ‖B_i‖, B_0 = A, B_(i+1) = (B_i/n_i)², so
    // ln ‖A^(2^p)‖ / 2^p = Σ ln n_i / 2^i + ln ‖B_p‖ / 2^p.
    let mut b = a.clone();
    let mut log_radius = 0.0;
    let mut weight = 1.0;
    for _ in 0..p {
        let n = b.norm();
        if n == 0.0 {
            return 0.0;
        }
        log_radius += n.ln() * weight;
        b /= n;
        b = &b * &b;
        weight *= 0.5;
    }
    (log_radius + b.norm().ln() * weight).exp()
}

struct Linearised {
    fz: f64,
    /// The elements in contact.
    in_contact: usize,
    /// The eigenvalues within 1e-6 of 1: with the tread sticking, every shear pattern the
    /// belt can hold is an equilibrium (dry friction's memory), a neutral direction.
    neutral: usize,
    /// The largest eigenvalue modulus.
    radius: f64,
    /// The largest modulus of the others.
    radius_rest: f64,
    /// The spectral radius of `J − P`, `P = lim Jᵏ` the projector onto the neutral directions
    /// (zero without them), by Gelfand's formula: the same as `radius_rest`, found without an
    /// eigenvalue solver.
    radius_rest_gelfand: f64,
    /// `‖J^(2k) − J^k‖` at `k = 2^18`: near 0 where the neutral directions are semisimple and
    /// everything else decays (the Jacobian's differences put the neutral eigenvalues within
    /// about 1e-10 of 1, which over 262,144 steps moves them by about 3e-5).
    projector_change: f64,
    /// Whether the QR iteration converged; where it did not, `radius`, `neutral` and
    /// `radius_rest` are from the projector (`P`'s trace counts the neutral directions).
    schur: bool,
    /// The largest modulus among eigenvalues above a quarter of the rate (the stiff end).
    radius_upper_band: f64,
    /// The frequencies, Hz, of the eigenvalues between 40 and 100 Hz.
    band: Vec<f64>,
}

/// Stands the tire with the spindle `deflection` below the unloaded radius `r0` at `rate` Hz,
/// settles it for 2 s, and linearises one step about that state.
fn linearise<const N: usize, const M: usize>(
    p: &TireParams,
    r0: f64,
    rate: f64,
    deflection: f64,
    friction: f64,
    h_scale: f64,
) -> Linearised {
    let c = Coefficients::<f64, N, M>::new(p, rate).unwrap();
    let input = Input {
        spindle_position: [0.0, r0 - deflection],
        spindle_velocity: [0.0; 2],
        spin: Spin::Speed(0.0),
        friction,
        road: &FlatRoad,
    };
    // The elements half a spacing on, so that no perturbation of the belt's spin moves them
    // across a relabelling (at an offset of 0 a backward one would).
    let mut s = State::<f64, N, M> {
        grid_offset: 0.5,
        ..State::rest()
    };
    let mut o = Output::default();
    for _ in 0..(2.0 * rate) as usize {
        o = step(&c, &mut s, &input);
    }
    assert!(!o.flags.has(ringtire::reduced::Flags::WINDOW_EDGE));
    // Settled: one more step moves the state by far less than the perturbations' response.
    let x0 = flatten(&s);
    let mut next = s;
    step(&c, &mut next, &input);
    let drift = flatten(&next)
        .iter()
        .zip(&x0)
        .zip(scales::<N, M>())
        .map(|((a, b), h)| (a - b).abs() / h)
        .fold(0.0, f64::max);
    assert!(drift < 1.0, "({N}, {M}) at {rate} Hz not settled: {drift}");

    let h: Vec<f64> = scales::<N, M>().iter().map(|h| h * h_scale).collect();
    let n = x0.len();
    let mut jac = DMatrix::<f64>::zeros(n, n);
    for i in 0..n {
        let mut plus = x0.clone();
        let mut minus = x0.clone();
        plus[i] += h[i];
        minus[i] -= h[i];
        let (mut sp, mut sm) = (unflatten(&s, &plus), unflatten(&s, &minus));
        step(&c, &mut sp, &input);
        step(&c, &mut sm, &input);
        let (fp, fm) = (flatten(&sp), flatten(&sm));
        for r in 0..n {
            // d(next_r)/d(x_i), in the scaled variables, so that the matrix is well scaled;
            // a similarity transform, which leaves the eigenvalues as they are.
            jac[(r, i)] = (fp[r] - fm[r]) / (2.0 * h[i]) * h[i] / h[r];
        }
    }
    let jac = balanced(without_null_variables(jac));
    let projector = power(&jac, 18);
    let projector_change = (&projector * &projector - &projector).norm();
    let radius_rest_gelfand = gelfand(&(&jac - &projector), 40);
    let dt = 1.0 / rate;
    let mut l = Linearised {
        fz: o.fz,
        in_contact: s.load.iter().filter(|&&f| f != 0.0).count(),
        neutral: projector.trace().round() as usize,
        radius: radius_rest_gelfand.max(if projector.norm() > 0.5 { 1.0 } else { 0.0 }),
        radius_rest: radius_rest_gelfand,
        radius_rest_gelfand,
        projector_change,
        schur: false,
        radius_upper_band: f64::NAN,
        band: Vec::new(),
    };
    let Some(schur) = Schur::try_new(jac, 1e-13, 1_000_000) else {
        return l;
    };
    let eig = schur.complex_eigenvalues();
    (
        l.schur,
        l.neutral,
        l.radius,
        l.radius_rest,
        l.radius_upper_band,
    ) = (true, 0, 0.0, 0.0, 0.0);
    for e in eig.iter() {
        let m = e.norm();
        let f = e.arg().abs() / (2.0 * std::f64::consts::PI * dt);
        l.radius = l.radius.max(m);
        if (e - 1.0).norm() < 1e-6 {
            l.neutral += 1;
        } else {
            l.radius_rest = l.radius_rest.max(m);
        }
        if f > rate / 4.0 {
            l.radius_upper_band = l.radius_upper_band.max(m);
        }
        if (40.0..100.0).contains(&f) && e.im > 0.0 {
            l.band.push(f);
        }
    }
    l.band.sort_by(f64::total_cmp);
    l
}

fn check<const N: usize, const M: usize>(p: &TireParams, r0: f64) {
    let least = least_rate::<N, M>(p).unwrap();
    for rate in [least, 10_000.0_f64.max(least)] {
        for deflection in [0.0145, 0.028] {
            for friction in [1.0, 0.0] {
                let l = linearise::<N, M>(p, r0, rate, deflection, friction, 1.0);
                println!(
                    "({N}, {M}) at {rate} Hz, {:.1} mm ({:.0} N, {} elements in contact), friction {friction}: \
                     radius 1 {:+.2e}; {} eigenvalues at 1, the rest within 1 - {:.2e} (Gelfand 1 - {:.2e}, projector change {:.1e}, QR {}); \
                     above rate/4 {:.4}; 40-100 Hz: {:?}",
                    deflection * 1e3,
                    l.fz,
                    l.in_contact,
                    l.radius - 1.0,
                    l.neutral,
                    1.0 - l.radius_rest,
                    1.0 - l.radius_rest_gelfand,
                    l.projector_change,
                    l.schur,
                    l.radius_upper_band,
                    l.band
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
                assert!(l.projector_change < 1e-3, "{at}: {}", l.projector_change);
                assert!(l.radius < 1.0 + 1e-8, "{at}: {}", l.radius);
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
/// 10 kHz, standing under about 4.4 kN and 10 kN: every eigenvalue of the linearised step lies
/// inside the unit circle.
#[test]
fn the_coupled_system_is_stable_wherever_the_constructor_accepts_it() {
    let (p, r0) = params();
    check::<8, 16>(&p, r0);
    check::<12, 24>(&p, r0);
    check::<16, 32>(&p, r0);
    check::<16, 64>(&p, r0);
    check::<24, 48>(&p, r0);
    check::<32, 64>(&p, r0);
}

/// The linearisation is the model's: at 10 kHz under 4.4 kN the loaded vertical mode that
/// rings after a spindle kick (69.5 Hz while rolling at 30 km/h, `spindle_kick`) is among its
/// eigenvalues, and the eigenvalues do not move when the perturbations are 10 times smaller.
#[test]
fn the_linearisation_holds_the_loaded_vertical_mode() {
    let (p, r0) = params();
    let l = linearise::<16, 64>(&p, r0, 10_000.0, 0.0145, 1.0, 1.0);
    assert!(l.schur);
    assert!(
        l.band.iter().any(|f| (66.0..73.0).contains(f)),
        "{:?}",
        l.band
    );
    let fine = linearise::<16, 64>(&p, r0, 10_000.0, 0.0145, 1.0, 0.1);
    assert!(fine.schur);
    assert_eq!(fine.neutral, l.neutral);
    assert!(
        (fine.radius_rest - l.radius_rest).abs() < 1e-7,
        "{} {}",
        fine.radius_rest,
        l.radius_rest
    );
    assert_eq!(fine.band.len(), l.band.len());
    for (a, b) in fine.band.iter().zip(&l.band) {
        assert!((a - b).abs() < 0.01, "{:?} {:?}", fine.band, l.band);
    }
}

/// Rolling: the variables of [`flatten`], and the two the rolling map also moves: the elements'
/// place along the belt (`grid_offset`, the motion's phase) and the free wheel's spin.
fn flatten_rolling<const N: usize, const M: usize>(s: &State<f64, N, M>) -> Vec<f64> {
    let mut x = flatten(s);
    x.push(s.grid_offset);
    x.push(s.spin);
    x
}

fn unflatten_rolling<const N: usize, const M: usize>(
    base: &State<f64, N, M>,
    x: &[f64],
) -> State<f64, N, M> {
    let n = x.len();
    let mut s = unflatten(base, &x[..n - 2]);
    s.grid_offset = x[n - 2];
    s.spin = x[n - 1];
    s
}

struct Rolling {
    /// The steps of the map.
    steps: usize,
    /// How far the elements end from where they started, in spacings.
    miss: f64,
    /// The eigenvalue whose eigenvector is the phase's, and that eigenvector's share on it.
    phase: f64,
    phase_share: f64,
    /// The largest modulus of the others.
    rest: f64,
}

/// The rolling tire's map over the steps after which its elements come back nearest to where
/// they were (a whole number of spacings on, within the first 200 steps), wheel free at `kmh`
/// on a flat road, spindle 14.5 mm down, linearised by central differences. Rolling steadily
/// the motion repeats over those steps, but for the elements' phase, which drifts; the phase's
/// own multiplier is a clock's, not the belt's (a shifted phase is another steady motion).
fn rolling_multipliers<const N: usize, const M: usize>(
    p: &TireParams,
    r0: f64,
    rate: f64,
    kmh: f64,
) -> Rolling {
    let c = Coefficients::<f64, N, M>::new(p, rate).unwrap();
    let v = kmh / 3.6;
    let input = |spin| Input {
        spindle_position: [0.0, r0 - 0.0145],
        spindle_velocity: [v, 0.0],
        spin,
        friction: 1.0,
        road: &FlatRoad,
    };
    let free = input(Spin::Torque(0.0));
    let mut s = State::<f64, N, M>::rest();
    step(&c, &mut s, &input(Spin::Speed(v / 0.371)));
    for _ in 0..(2.0 * rate) as usize {
        step(&c, &mut s, &free);
    }
    let mut t = s;
    let (mut k, mut miss) = (0, f64::INFINITY);
    for i in 1..=200 {
        step(&c, &mut t, &free);
        let d = (t.grid_offset - s.grid_offset).abs();
        let d = d.min(1.0 - d);
        if d < miss {
            (k, miss) = (i, d);
        }
    }
    let x0 = flatten_rolling(&s);
    let mut h = scales::<N, M>();
    h.push(1e-9);
    h.push(1e-6);
    let n = x0.len();
    let run = |x: &[f64]| {
        let mut s = unflatten_rolling(&s, x);
        for _ in 0..k {
            step(&c, &mut s, &free);
        }
        s
    };
    let end = run(&x0);
    let mut jac = DMatrix::<f64>::zeros(n, n);
    for i in 0..n {
        let (mut plus, mut minus) = (x0.clone(), x0.clone());
        plus[i] += h[i];
        minus[i] -= h[i];
        let (sp, sm) = (run(&plus), run(&minus));
        for e in [&sp, &sm] {
            // The same relabellings as the unperturbed run.
            assert!((e.grid_offset - end.grid_offset).abs() < 1e-3);
        }
        let (fp, fm) = (flatten_rolling(&sp), flatten_rolling(&sm));
        for r in 0..n {
            jac[(r, i)] = (fp[r] - fm[r]) / (2.0 * h[r]);
        }
    }
    let eig = Schur::try_new(balanced(jac.clone()), 1e-13, 1_000_000)
        .expect("Schur decomposition converges")
        .complex_eigenvalues();
    // The eigenvalue of largest modulus, its eigenvector by inverse iteration, and its share
    // on the phase (the scaled variables, as `jac` is scaled).
    let top = eig
        .iter()
        .copied()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
        .unwrap();
    let shifted = jac.map(nalgebra::Complex::from)
        - DMatrix::<nalgebra::Complex<f64>>::identity(n, n) * (top * (1.0 + 1e-9));
    let lu = shifted.lu();
    let mut vec = nalgebra::DVector::from_element(n, nalgebra::Complex::from(1.0));
    for _ in 0..8 {
        vec = lu.solve(&vec).unwrap();
        let norm = vec.norm();
        vec /= nalgebra::Complex::from(norm);
    }
    let phase_share = vec[n - 2].norm();
    let rest = eig
        .iter()
        .filter(|e| (**e - top).norm() > 1e-9)
        .map(|e| e.norm())
        .fold(0.0, f64::max);
    let r = Rolling {
        steps: k,
        miss,
        phase: top.norm(),
        phase_share,
        rest,
    };
    println!(
        "({N}, {M}) at {rate} Hz rolling at {kmh} km/h: over {k} steps (elements {miss:.1e} of a \
         spacing from where they were): the largest multiplier {:.4}, {:.4} of its eigenvector the \
         phase; the rest within 1 - {:.2e}",
        r.phase,
        r.phase_share,
        1.0 - r.rest
    );
    r
}

fn check_rolling<const N: usize, const M: usize>(p: &TireParams, r0: f64) {
    let least = least_rate::<N, M>(p).unwrap();
    for rate in [least, 10_000.0_f64.max(least)] {
        for kmh in [30.0, 150.0] {
            let r = rolling_multipliers::<N, M>(p, r0, rate, kmh);
            let at = format!("({N}, {M}) at {rate} Hz, {kmh} km/h");
            assert!(r.steps > 0 && r.miss < 0.05, "{at}: {} {}", r.steps, r.miss);
            assert!(r.rest < 1.0, "{at}: {}", r.rest);
            if r.phase >= 1.0 {
                assert!(r.phase_share > 0.99, "{at}: {} {}", r.phase, r.phase_share);
            }
        }
    }
}

/// Rolling free at 30 and 150 km/h, at every size at its least accepted rate and at 10 kHz:
/// every multiplier lies inside the unit circle but, where it does not, the phase's.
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
