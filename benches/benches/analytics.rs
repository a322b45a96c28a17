//! Criterion benchmarks of the ring analytics: identification (Table 2 fit), the rolling
//! dispersion and the rigid-ring eigenproblem. These are off the real-time path; the numbers
//! size the setup cost of building coefficients.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)] // test code: a failed expectation is a test failure
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use ringtire::identify::{Bending, FitOptions, MeasuredMode, ModeSet};
use ringtire::{Formulation, Ring, RingCoefficients, dispersion, rigid_ring};
use std::hint::black_box;

fn modes() -> ModeSet {
    let f = [45.9, 70.8, 92.9, 113.6, 133.5];
    let m: Vec<MeasuredMode> = f
        .iter()
        .enumerate()
        .map(|(n, &frequency_hz)| MeasuredMode {
            wave_number: n as u32,
            frequency_hz,
        })
        .collect();
    ModeSet::new(&m).expect("valid modes")
}

fn bench(c: &mut Criterion) {
    let set = modes();
    c.bench_function("fit_5_exp_modes_cb0", |b| {
        b.iter(|| {
            black_box(&set).fit(FitOptions {
                formulation: Formulation::Paper,
                bending: Bending::Zero,
                max_wave_number: None,
            })
        })
    });
    let ring = Ring::new(
        RingCoefficients {
            c_b: 0.0,
            c_i: 29_089.0,
            c_r: 339_062.0,
            c_t: 78_681.0,
        },
        Formulation::Paper,
    )
    .expect("valid ring");
    c.bench_function("dispersion_fixed_frame_n2_8", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for n in 2..=8 {
                if let Ok(br) = dispersion::fixed_frame(&ring, f64::from(n), black_box(31.4)) {
                    s += br.plus - br.minus;
                }
            }
            s
        })
    });
    let ct = (2.0 * std::f64::consts::PI * 41.0_f64).powi(2);
    let w1 = (2.0 * std::f64::consts::PI * 64.0_f64).powi(2);
    let rr = rigid_ring::RigidRing {
        belt_mass: 8.75,
        belt_radius: 0.371,
        c_r: 2.0 * w1 - ct,
        c_t: ct,
        footprint_stiffness: 1.51e6,
        wheel_inertia: 1.06,
    };
    c.bench_function("rigid_ring_modes", |b| b.iter(|| black_box(&rr).modes()));
}

criterion_group!(benches, bench);
criterion_main!(benches);
