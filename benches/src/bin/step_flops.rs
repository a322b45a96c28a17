//! The measured floating-point operations of one step of the reduced model, rolling at 30 km/h
//! under about 4450 N at 10 kHz (the benchmarks' scenario, [`ringtire_benches::rolling`]), at
//! every supported size, in f32 (on this target's code path, and on the path the Cortex-M
//! firmware takes) and f64, as a Markdown table:
//! `cargo run --release -p ringtire-benches --bin step_flops [-- STEPS]` (default 2,000 steps
//! counted after 3,000 settling steps).

use ringtire::float::Float;
use ringtire_benches::flops::{Counted, Narrow, StepOps, count_steps};
use ringtire_benches::rolling::SetupError;
use std::process::ExitCode;

fn row<const N: usize, const M: usize>(steps: u64) -> Result<String, SetupError> {
    fn cells<F: Float, const N: usize, const M: usize>(steps: u64) -> Result<String, SetupError> {
        let o: StepOps = count_steps::<F, N, M>(steps)?;
        let t = &o.total;
        Ok(format!(
            "{:.0} ({}-{}) | {:.0} / {:.0} / {:.0} / {:.1} / {:.1}",
            o.flops_per_step(),
            o.least_flops,
            o.most_flops,
            o.per_step(t.add + t.sub),
            o.per_step(t.mul),
            o.per_step(t.div),
            o.per_step(t.sqrt),
            o.per_step(t.compare),
        ))
    }
    Ok(format!(
        "| ({N}, {M}) | {} | {} | {} |",
        cells::<Counted<f32>, N, M>(steps)?,
        cells::<Narrow<f32>, N, M>(steps)?,
        cells::<Counted<f64>, N, M>(steps)?
    ))
}

fn main() -> ExitCode {
    let steps = match std::env::args().nth(1).map(|s| s.parse::<u64>()) {
        None => 2_000,
        Some(Ok(n)) if n > 0 => n,
        Some(_) => {
            eprintln!("step_flops: STEPS must be a whole number above 0");
            return ExitCode::from(2);
        }
    };
    println!(
        "FLOPs per step (mean, least-most), then add+sub / mul / div / sqrt / comparisons per step; \
         {steps} steps rolling at 30 km/h, 10 kHz\n"
    );
    println!(
        "| Size | f32 FLOPs (x86_64) | by kind | f32 FLOPs (Arm path) | by kind | f64 FLOPs | by kind |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|");
    let rows = [
        row::<8, 16>,
        row::<12, 24>,
        row::<16, 32>,
        row::<16, 64>,
        row::<24, 48>,
        row::<32, 64>,
    ];
    for r in rows {
        match r(steps) {
            Ok(line) => println!("{line}"),
            Err(e) => {
                eprintln!("step_flops: {e:?}");
                return ExitCode::FAILURE;
            }
        }
    }
    ExitCode::SUCCESS
}
