//! Speed of the full model: the 30 km/h cleat run at the default N_s = 128, dt = 10 us.
//!
//! One iteration is the whole rolling part of `ringtire cleat` at 30 km/h: 0.4 s of run-in on
//! the flat road and 0.5 s after the cleat passes the wheel centre, 0.9 s of simulated time
//! (90,000 steps), from the settled preload state. The real-time factor is the median time
//! divided by 0.9 s. Run: `cargo bench -p ringtire-benches --bench full_model`.
#![allow(
    missing_docs,
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)]

use criterion::{Criterion, criterion_group, criterion_main};
use ringtire_host_sim::full::{CleatShape, FullModel, FullParams, ModelOptions, Surface};
use ringtire_host_sim::rigs::cleat;
use ringtire_host_sim::tire_file::TireFile;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let tire = TireFile::load_or_default(None).expect("tire");
    let params = FullParams::from_tire(&tire, 128).expect("params");
    let mut model = FullModel::new(params, ModelOptions::default()).expect("model");
    let prep = cleat::prepare(&mut model, Surface::Flat, 4450.0).expect("preload");
    let shape = CleatShape::Semicircular { radius: 0.01 };
    let mut g = c.benchmark_group("full_model");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    g.bench_function("cleat_run_30kmh_0.9s_simulated", |b| {
        b.iter(|| {
            cleat::run_speed(&mut model, &prep, Surface::Flat, &shape, 30.0 / 3.6)
                .expect("run")
                .samples
                .len()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
