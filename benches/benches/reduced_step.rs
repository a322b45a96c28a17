//! Speed of one step of the reduced model, rolling at 30 km/h under 4450 N on a flat road,
//! f32 and f64, at the default (N, M) = (16, 64) and at every other supported size: (24, 48)
//! (the earlier default), (12, 24), (8, 16), (16, 32) and (32, 64), all at 10 kHz.
//! Run: `cargo bench -p ringtire-benches --bench reduced_step`.
#![allow(
    missing_docs,
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)]

use criterion::{Criterion, criterion_group, criterion_main};
use ringtire::float::Float;
use ringtire::reduced::{Coefficients, FlatRoad, Input, Spin, State, step};
use ringtire_host_sim::reduced_host::params_from_tire;
use ringtire_host_sim::tire_file::TireFile;
use std::hint::black_box;

fn bench_one<T: Float, const N: usize, const M: usize>(c: &mut Criterion, name: &str) {
    let tire = TireFile::load_or_default(None).expect("tire");
    let p = params_from_tire(&tire).expect("params");
    let co = Coefficients::<T, N, M>::new(&p, 10_000.0).expect("coefficients");
    let mut s = State::<T, N, M>::rest();
    let road = FlatRoad;
    let v = T::from_f64(30.0 / 3.6);
    let z = T::from_f64(0.392 - 0.0145);
    // Reach steady rolling contact first.
    let mut x = T::ZERO;
    for i in 0..3_000 {
        let spin = if i == 0 {
            Spin::Speed(T::from_f64(22.46))
        } else {
            Spin::Torque(T::ZERO)
        };
        step(
            &co,
            &mut s,
            &Input {
                spindle_position: [x, z],
                spindle_velocity: [v, T::ZERO],
                spin,
                friction: T::ONE,
                road: &road,
            },
        );
        x += v * T::from_f64(1e-4);
    }
    c.bench_function(name, |b| {
        b.iter(|| {
            x += v * T::from_f64(1e-4);
            let input = Input {
                spindle_position: [black_box(x), z],
                spindle_velocity: [v, T::ZERO],
                spin: Spin::Torque(T::ZERO),
                friction: T::ONE,
                road: &road,
            };
            black_box(step(&co, &mut s, &input))
        })
    });
}

fn bench(c: &mut Criterion) {
    bench_one::<f32, 16, 64>(c, "reduced_step_f32_N16_M64");
    bench_one::<f64, 16, 64>(c, "reduced_step_f64_N16_M64");
    bench_one::<f32, 24, 48>(c, "reduced_step_f32_N24_M48");
    bench_one::<f64, 24, 48>(c, "reduced_step_f64_N24_M48");
    bench_one::<f32, 12, 24>(c, "reduced_step_f32_N12_M24");
    bench_one::<f64, 12, 24>(c, "reduced_step_f64_N12_M24");
    bench_one::<f32, 8, 16>(c, "reduced_step_f32_N8_M16");
    bench_one::<f64, 8, 16>(c, "reduced_step_f64_N8_M16");
    bench_one::<f32, 16, 32>(c, "reduced_step_f32_N16_M32");
    bench_one::<f64, 16, 32>(c, "reduced_step_f64_N16_M32");
    bench_one::<f32, 32, 64>(c, "reduced_step_f32_N32_M64");
    bench_one::<f64, 32, 64>(c, "reduced_step_f64_N32_M64");
}

criterion_group!(benches, bench);
criterion_main!(benches);
