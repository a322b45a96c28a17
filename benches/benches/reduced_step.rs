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
use ringtire_benches::flops::{Counted, count_steps};
use ringtire_benches::rolling::Rolling;
use std::hint::black_box;

fn bench_one<T: Float, const N: usize, const M: usize>(c: &mut Criterion, name: &str) {
    // The FLOP count beside the time: the same scenario's operations, counted.
    let ops = count_steps::<Counted<T>, N, M>(1_000).expect("scenario");
    println!(
        "{name}: {:.0} FLOPs per step ({}-{}), measured by ringtire_benches::flops",
        ops.flops_per_step(),
        ops.least_flops,
        ops.most_flops
    );
    let mut r = Rolling::<T, N, M>::new().expect("scenario");
    c.bench_function(name, |b| {
        b.iter(|| {
            r.advance();
            black_box(r.step())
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
