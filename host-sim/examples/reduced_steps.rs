//! Steps the reduced model (default N and M) rolling at 30 km/h on a flat road under 4450 N:
//! `reduced_steps f32|f64 STEPS`. Used for instruction counts per step under callgrind:
//! run with STEPS and with 0, subtract, divide by STEPS.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ringtire::float::Float;
use ringtire::reduced::{Coefficients, DEFAULT_M, DEFAULT_N, FlatRoad, Input, Spin, State, step};
use ringtire_host_sim::reduced_host::params_from_tire;
use ringtire_host_sim::tire_file::TireFile;

fn run<T: Float>(steps: usize) -> f64 {
    let tire = TireFile::load_or_default(None).expect("tire");
    let p = params_from_tire(&tire).expect("params");
    let c = Coefficients::<T, DEFAULT_N, DEFAULT_M>::new(&p, 10_000.0).expect("coefficients");
    let mut s = State::<T, DEFAULT_N, DEFAULT_M>::rest();
    let road = FlatRoad;
    let v = T::from_f64(30.0 / 3.6);
    let z = T::from_f64(0.392 - 0.0145);
    let mut acc = 0.0;
    for i in 0..steps {
        let x = v * T::from_f64(i as f64 * 1e-4);
        let spin = if i == 0 {
            Spin::Speed(T::from_f64(22.46))
        } else {
            Spin::Torque(T::ZERO)
        };
        let o = step(
            &c,
            &mut s,
            &Input {
                spindle_position: [x, z],
                spindle_velocity: [v, T::ZERO],
                spin,
                friction: T::ONE,
                road: &road,
            },
        );
        acc += o.fz.to_f64();
    }
    acc
}

fn main() {
    let mut args = std::env::args().skip(1);
    let kind = args.next().unwrap_or_else(|| "f32".into());
    let steps: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let acc = if kind == "f64" {
        run::<f64>(steps)
    } else {
        run::<f32>(steps)
    };
    println!("{kind} {steps} steps, sum Fz {acc:.3}");
}
