//! Prints a hash of every output bit of an f32, 10 kHz, 30 km/h cleat run of the reduced model
//! (default N and M, free wheel). `.ci/run` runs it in debug, in release and in a release built
//! with `-C target-cpu=native`, and compares: the real-time step must give the same bits whatever
//! the optimisation and the instruction set.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ringtire::float::Float;
use ringtire::reduced::{
    Coefficients, DEFAULT_M, DEFAULT_N, Input, SampledRoad, Spin, State, step,
};
use ringtire_host_sim::reduced_host::params_from_tire;
use ringtire_host_sim::tire_file::TireFile;

fn main() {
    let tire = TireFile::load_or_default(None).expect("tire");
    let p = params_from_tire(&tire).expect("params");
    let c = Coefficients::<f32, DEFAULT_N, DEFAULT_M>::new(&p, 10_000.0).expect("coefficients");
    // A 10 mm semicircular cleat 3 m ahead, sampled every 0.25 mm.
    let heights: Vec<f32> = (0..=80)
        .map(|i| {
            let x = (i as f32) * 0.000_25 - 0.01;
            (0.01f32 * 0.01 - x * x).max(0.0).sqrt()
        })
        .collect();
    let road = SampledRoad::new(3.0 - 0.01, 0.000_25, &heights).expect("road");
    let mut s = State::<f32, DEFAULT_N, DEFAULT_M>::rest();
    let (v, z) = (30.0f32 / 3.6, 0.392f32 - 0.0145);
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for i in 0..9_000u32 {
        let x = v * (i as f32) * 1e-4;
        let spin = if i == 0 {
            Spin::Speed(v / 0.371)
        } else {
            Spin::Torque(0.0)
        };
        let o = step(
            &c,
            &mut s,
            &Input {
                spindle_position: [x, z],
                spindle_velocity: [v, 0.0],
                spin,
                friction: 1.0,
                road: &road,
            },
        );
        for val in [o.fx, o.fz, o.my, o.contact_length, o.rolling_radius, o.spin] {
            // Canonical NaN before hashing.
            let b = if val.is_nan() {
                0x7fc0_0000
            } else {
                val.bits()
            };
            hash = (hash ^ b).wrapping_mul(0x0100_0000_01b3);
        }
        hash = (hash ^ u64::from(o.flags.0)).wrapping_mul(0x0100_0000_01b3);
    }
    println!("{hash:016x}");
}
