//! `report.html`: one self-contained page. The figures are inlined as SVG elements; there is
//! no script, no external style sheet, font or image, and every link is an anchor on the page.

use super::checks::num;
use super::{Context, StageRecord};
use crate::cli::DemoArgs;
use crate::error::{Error, Result};
use std::fmt::Write as _;

/// Escapes text for HTML element content and attribute values.
#[must_use]
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// The anchor of a figure file.
#[must_use]
pub fn anchor(file: &str) -> String {
    format!(
        "fig-{}",
        file.trim_end_matches(".svg")
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
            .collect::<String>()
    )
}

const STYLE: &str =
    "body{font-family:sans-serif;margin:2em auto;max-width:1200px;color:#222;padding:0 1em}
table{border-collapse:collapse;margin:1em 0;font-size:0.9em}
th,td{border:1px solid #ccc;padding:3px 6px;text-align:left;vertical-align:top}
th{background:#eee}td.num{text-align:right;font-variant-numeric:tabular-nums}
.pass{color:#176f2c;font-weight:bold}.fail{color:#b00020;font-weight:bold}
figure{margin:1.5em 0;border-top:1px solid #ddd;padding-top:1em}
figure svg{max-width:100%;height:auto}figcaption{font-size:0.9em;color:#444}
.banner{padding:0.6em 1em;border-radius:4px}.ok{background:#e6f4ea}.bad{background:#fdecea}
code{background:#f4f4f4;padding:0 3px}";

fn value_cell(v: f64, unit: &str) -> String {
    if unit.is_empty() {
        num(v)
    } else {
        format!("{} {}", num(v), escape(unit))
    }
}

/// Renders the page.
///
/// # Errors
/// A figure file the run wrote cannot be read back.
#[allow(clippy::too_many_lines)]
pub fn html(
    ctx: &Context,
    stages: &[StageRecord],
    args: &DemoArgs,
    total_s: f64,
) -> Result<String> {
    let mut h = String::new();
    let tire = ctx.tire.as_ref().map_or_else(
        |e| format!("(tire failed to load: {e})"),
        |t| format!("{} ({})", t.name, t.file),
    );
    let failed_stages = stages.iter().filter(|s| s.error.is_some()).count();
    let failed_checks = ctx.checks.iter().filter(|c| !c.pass).count();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>ringtire validation report: {}</title><style>{STYLE}</style></head><body>\n",
        escape(&tire)
    );
    let _ = write!(
        h,
        "<h1>ringtire validation report</h1>\n<p>Tire: <b>{}</b>. {} run{}, ringtire {}, created {} (UTC), total {:.1} s. The full nonlinear flexible-belt model (128 segments, 10 us; {} segments in the compare stage, its reference there) beside the real-time reduced model ({}:{}, 10 kHz, f64) and, where the paper (Dorfi 2004) gives one, its number.</p>\n",
        escape(&tire),
        if args.quick {
            "Quick (<code>--quick</code>)"
        } else {
            "Full"
        },
        if args.quick {
            ": fewer speeds, preloads and sizes, shorter runs"
        } else {
            ""
        },
        env!("CARGO_PKG_VERSION"),
        super::summary::utc_now(),
        total_s,
        crate::rigs::compare::REFERENCE_SEGMENTS,
        super::config::DEFAULT_SIZE.0,
        super::config::DEFAULT_SIZE.1,
    );
    let _ = writeln!(
        h,
        "<p class=\"banner {}\">{} of {} stages ran; {} of {} checks pass, {} fail.</p>",
        if failed_stages == 0 && failed_checks == 0 {
            "ok"
        } else {
            "bad"
        },
        stages.len() - failed_stages,
        stages.len(),
        ctx.checks.len() - failed_checks,
        ctx.checks.len(),
        failed_checks
    );
    h.push_str("<h2 id=\"stages\">Stages</h2>\n<table><tr><th>#</th><th>stage</th><th>what</th><th>status</th><th>time (s)</th><th>checks pass / fail</th><th>error</th></tr>\n");
    for (i, s) in stages.iter().enumerate() {
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td class=\"{}\">{}</td><td class=\"num\">{:.1}</td><td class=\"num\">{} / {}</td><td>{}</td></tr>",
            i + 1,
            escape(&s.name),
            escape(&s.title),
            if s.error.is_none() { "pass" } else { "fail" },
            if s.error.is_none() { "ok" } else { "FAILED" },
            s.seconds,
            ctx.checks
                .iter()
                .filter(|c| c.stage == s.name && c.pass)
                .count(),
            ctx.checks
                .iter()
                .filter(|c| c.stage == s.name && !c.pass)
                .count(),
            escape(s.error.as_deref().unwrap_or(""))
        );
    }
    h.push_str("</table>\n");
    h.push_str("<h2 id=\"findings\">Failed checks</h2>\n");
    if failed_checks == 0 {
        h.push_str("<p>None.</p>\n");
    } else {
        h.push_str("<p>Each is reported as measured; the full table is <a href=\"#checks\">below the figures</a>.</p>\n<ul>\n");
        for c in ctx.checks.iter().filter(|c| !c.pass) {
            let _ = writeln!(
                h,
                "<li>{}: {} = {}, threshold {}</li>",
                escape(&c.stage),
                escape(&c.quantity),
                value_cell(c.value, &c.unit),
                escape(&c.threshold_text)
            );
        }
        h.push_str("</ul>\n");
    }
    h.push_str("<h2 id=\"figures\">Figures</h2>\n");
    for f in &ctx.figures {
        let path = ctx.path(&f.file);
        let svg = std::fs::read_to_string(&path).map_err(|source| Error::Read { path, source })?;
        let start = svg.find("<svg").unwrap_or(0);
        let _ = write!(
            h,
            "<figure id=\"{}\">\n{}\n<figcaption><b>{}</b> ({}, stage {}). {}</figcaption></figure>\n",
            anchor(&f.file),
            &svg[start..],
            escape(&f.title),
            escape(&f.file),
            escape(&f.stage),
            escape(&f.caption)
        );
    }
    h.push_str("<h2 id=\"checks\">Checks</h2>\n<p>Every value below is computed in this run; the thresholds and the paper's numbers are the only constants. A failed check is a finding, reported as measured.</p>\n<table><tr><th>stage</th><th>quantity</th><th>model</th><th>value</th><th>paper</th><th>threshold</th><th>result</th><th>figure</th></tr>\n");
    for c in &ctx.checks {
        let fig = if c.figure == "compare-table" {
            "<a href=\"#compare-table\">compare table</a>".to_owned()
        } else {
            format!(
                "<a href=\"#{}\">{}</a>",
                anchor(&c.figure),
                escape(&c.figure)
            )
        };
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td><td class=\"{}\">{}</td><td>{}</td></tr>",
            escape(&c.stage),
            escape(&c.quantity),
            escape(&c.model),
            value_cell(c.value, &c.unit),
            c.paper.map_or("-".into(), |p| value_cell(p, &c.unit)),
            escape(&c.threshold_text),
            if c.pass { "pass" } else { "fail" },
            if c.pass { "pass" } else { "FAIL" },
            fig
        );
    }
    h.push_str("</table>\n");
    h.push_str(&format!("<h2 id=\"compare-table\">Reduced model, every size, against the full model at {} segments</h2>\n", crate::rigs::compare::REFERENCE_SEGMENTS));
    h.push_str("<table><tr><th>N:M</th><th>stiffness</th><th>contact length</th><th>envelop max |d ratio|</th><th>cleat NRMSE Fz max</th><th>NRMSE Fx max</th><th>peak Hz max</th><th>peak force max</th><th>all within</th></tr>\n");
    for a in &ctx.compare_sizes {
        let _ = writeln!(
            h,
            "<tr><td>{}:{}</td><td class=\"num\">{:+.1} %</td><td class=\"num\">{:+.1} %</td><td class=\"num\">{:.3}</td><td class=\"num\">{:.1} %</td><td class=\"num\">{:.1} %</td><td class=\"num\">{:.1}</td><td class=\"num\">{:.1} %</td><td class=\"{}\">{}</td></tr>",
            a.size.0,
            a.size.1,
            100.0 * a.stiffness_rel,
            100.0 * a.contact_length_rel,
            a.envelop_max(),
            100.0 * a.cleat_max(|c| c.nrmse_fz),
            100.0 * a.cleat_max(|c| c.nrmse_fx),
            a.cleat_max(|c| c.peak_hz),
            100.0 * a.cleat_max(|c| c.peak_force),
            if a.within() { "pass" } else { "fail" },
            if a.within() { "yes" } else { "no" }
        );
    }
    let t = crate::rigs::compare::THRESHOLDS;
    let _ = writeln!(
        h,
        "</table>\n<p>Thresholds: stiffness {} %, contact length {} %, envelopment {}, NRMSE {} %, peaks {} Hz, peak forces {} %.</p>",
        100.0 * t.stiffness,
        100.0 * t.contact_length,
        t.envelop,
        100.0 * t.nrmse,
        t.peak_hz,
        100.0 * t.peak_force
    );
    h.push_str("<h2 id=\"files\">Files in this folder</h2>\n<ul>\n");
    for f in ctx.figures.iter().map(|f| &f.file).chain(&ctx.csv) {
        let _ = writeln!(h, "<li><code>{}</code></li>", escape(f));
    }
    h.push_str("<li><code>summary.json</code>: every metric of the checks table, the stages and each stage's results</li>\n<li><code>checks.md</code>: the checks table as Markdown</li>\n</ul>\n</body></html>\n");
    Ok(h)
}

#[cfg(test)]
mod tests {
    #[test]
    fn escapes_markup() {
        assert_eq!(super::escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
        assert_eq!(super::anchor("fig13-cleat.svg"), "fig-fig13-cleat");
    }
}
