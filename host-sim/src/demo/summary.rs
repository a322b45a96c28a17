//! `summary.json`: every metric of the checks table, the stages with their status and time,
//! the figures and CSV files, and each stage's metrics.

use super::{Context, StageRecord};
use crate::cli::DemoArgs;
use serde_json::{Value, json};

/// Seconds since the Unix epoch as `YYYY-MM-DDTHH:MM:SSZ` (UTC).
#[must_use]
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (days, rem) = (secs / 86_400, secs % 86_400);
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

/// The summary document.
#[must_use]
pub fn document(ctx: &Context, stages: &[StageRecord], args: &DemoArgs, total_s: f64) -> Value {
    let failed = ctx.checks.iter().filter(|c| !c.pass).count();
    json!({
        "ringtire_version": env!("CARGO_PKG_VERSION"),
        "created_utc": utc_now(),
        "tire": ctx.tire.as_ref().map(|t| json!({"name": t.name, "file": t.file})).unwrap_or(Value::Null),
        "modes_file": args.modes,
        "fe_modes_file": args.fe_modes,
        "quick": args.quick,
        "config": ctx.config,
        "total_seconds": total_s,
        "stages": stages,
        "checks_total": ctx.checks.len(),
        "checks_passed": ctx.checks.len() - failed,
        "checks_failed": failed,
        "checks": ctx.checks,
        "figures": ctx.figures,
        "csv": ctx.csv,
        "metrics": ctx.metrics,
    })
}

/// The checks table as Markdown (`checks.md`), for the README.
#[must_use]
pub fn markdown(ctx: &Context, stages: &[StageRecord], total_s: f64) -> String {
    use super::checks::num;
    let cell = |s: &str| s.replace('|', "\\|");
    let mut m = String::new();
    let failed = ctx.checks.iter().filter(|c| !c.pass).count();
    m.push_str(&format!(
        "{} of {} checks pass, {failed} fail; {} of {} stages ran in {total_s:.1} s ({} run).\n\n",
        ctx.checks.len() - failed,
        ctx.checks.len(),
        stages.iter().filter(|s| s.error.is_none()).count(),
        stages.len(),
        if ctx.config.quick { "--quick" } else { "full" }
    ));
    m.push_str(
        "| stage | quantity | value | paper | threshold | result |\n|---|---|---|---|---|---|\n",
    );
    for c in &ctx.checks {
        let unit = if c.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", c.unit)
        };
        m.push_str(&format!(
            "| {} | {} | {}{unit} | {} | {} | {} |\n",
            c.stage,
            cell(&c.quantity),
            num(c.value),
            c.paper.map_or("-".into(), |p| format!("{}{unit}", num(p))),
            cell(&c.threshold_text),
            if c.pass { "pass" } else { "**FAIL**" }
        ));
    }
    m
}

#[cfg(test)]
mod tests {
    #[test]
    fn utc_format() {
        let s = super::utc_now();
        assert_eq!(s.len(), 20);
        assert!(s.starts_with("20") && s.ends_with('Z'));
    }
}
