//! Stage 7: a short `ringtire wcet`.

use super::*;

/// Stage 7: a short `ringtire wcet`: 4 tires at 10 kHz on 2 pinned cores.
///
/// # Errors
/// Setup errors.
pub fn wcet(ctx: &mut Context, pb: &ProgressBar) -> Result<()> {
    let tire = ctx.tire()?.clone();
    let cfg = ctx.config.clone();
    pb.set_length(2);
    let rate = 10_000.0;
    let (cores, locked) = wcet::run_rig(
        &tire,
        wcet::WcetOptions {
            tires: 4,
            rate_hz: rate,
            periods: (cfg.wcet_seconds * rate).round() as u64,
            load: false,
            cold: false,
            size: (ringtire::reduced::DEFAULT_N, ringtire::reduced::DEFAULT_M),
        },
    )?;
    pb.inc(1);
    let mut checks = Checks::new("wcet");
    let fig = "fig-step-time-histogram.svg";
    let us = |ns: u64| ns as f64 / 1e3;
    let p99 = cores
        .iter()
        .map(|c| us(c.steps.value_at_quantile(0.99)))
        .fold(0.0, f64::max);
    let max = cores.iter().map(|c| us(c.steps.max())).fold(0.0, f64::max);
    let overruns: u64 = cores.iter().map(|c| c.overruns).sum();
    let periods: u64 = cores.iter().map(|c| c.periods).sum();
    for (key, what, value) in [
        ("p99_step_us", "p99 step time per tire (worse core)", p99),
        ("max_step_us", "largest step time per tire", max),
    ] {
        checks.add(
            Row {
                key,
                figure: fig,
                quantity: format!(
                    "{what}, f64, N = {}, M = {}, {} s at 10 kHz (goal: 10 us)",
                    ringtire::reduced::DEFAULT_N,
                    ringtire::reduced::DEFAULT_M,
                    cfg.wcet_seconds
                ),
                model: "timing",
                unit: "us",
                paper: None,
            },
            value,
            Threshold::AtMost { limit: 10.0 },
        );
    }
    checks.add(
        Row {
            key: "overruns",
            figure: fig,
            quantity: format!("overrun periods of 100 us, both cores, of {periods}"),
            model: "timing",
            unit: "",
            paper: None,
        },
        overruns as f64,
        Threshold::AtMost { limit: 0.0 },
    );
    figures::step_histogram(ctx, fig, &cores)?;
    pb.inc(1);
    ctx.metrics.insert(
        "wcet".into(),
        json!({"seconds": cfg.wcet_seconds, "mlockall": locked,
            "cores": cores.iter().map(wcet::core_json).collect::<Vec<_>>()}),
    );
    ctx.checks.extend(checks.rows);
    Ok(())
}
