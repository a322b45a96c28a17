//! Steps the reduced model rolling at 30 km/h on a flat road under 4450 N, at 10 kHz:
//! `reduced_steps f32|f64 STEPS [N:M]` (default size 16:64; any supported size). Used for
//! instruction counts per step under callgrind: run with STEPS and with 0, subtract, divide by
//! STEPS.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ringtire::float::Float;
use ringtire::reduced::{Coefficients, FlatRoad, Input, Spin, State, step};
use ringtire_host_sim::reduced_host::params_from_tire;
use ringtire_host_sim::tire_file::TireFile;

fn run<T: Float, const N: usize, const M: usize>(steps: usize) -> f64 {
    let tire = TireFile::load_or_default(None).expect("tire");
    let p = params_from_tire(&tire).expect("params");
    let c = Coefficients::<T, N, M>::new(&p, 10_000.0).expect("coefficients");
    let mut s = State::<T, N, M>::rest();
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
    let size = args.next().unwrap_or_else(|| "16:64".into());
    macro_rules! sized {
        ($($n:literal, $m:literal);*) => {
            match (size.as_str(), kind == "f64") {
                $(
                    (s, false) if s == concat!($n, ":", $m) => run::<f32, $n, $m>(steps),
                    (s, true) if s == concat!($n, ":", $m) => run::<f64, $n, $m>(steps),
                )*
                _ => {
                    eprintln!("reduced_steps: {size} is not a supported size N:M");
                    std::process::exit(2);
                }
            }
        };
    }
    let acc = sized!(8, 16; 12, 24; 16, 32; 16, 64; 24, 48; 32, 64);
    println!("{kind} {steps} steps at {size}, sum Fz {acc:.3}");
}
