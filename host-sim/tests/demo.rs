//! `ringtire demo --quick`: every stage runs and writes its figures and CSV files; the report
//! and summary.json hold the same checks; every row of the checks table comes from the run (a
//! perturbed tire and perturbed modal data change every model-dependent row; the timing rows
//! are checked against the run's own histogram file); a failing stage still gives a report and a
//! non-zero exit.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)] // test code: a failed expectation is a test failure

mod common;
use common::FIGURES;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn demo(out: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ringtire"))
        .arg("demo")
        .arg("--quick")
        .arg("--out")
        .arg(out)
        .args(extra)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run ringtire demo")
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ringtire-demo-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn summary(out: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

fn data(rel: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../data")
            .join(rel),
    )
    .unwrap()
}

/// Replaces `from` by `to` in `text`, which must contain it.
fn swap(text: &str, from: &str, to: &str) -> String {
    assert!(
        text.contains(from),
        "the bundled file no longer has {from:?}"
    );
    text.replacen(from, to, 1)
}

const CSV: [&str; 6] = [
    "modal-impulse-full.csv",
    "static-sweep.csv",
    "envelopment.csv",
    "cleat-full.csv",
    "cleat-reduced.csv",
    "wcet-histogram.csv",
];

fn checks(s: &Value) -> Vec<(String, f64, Value)> {
    s["checks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["id"].as_str().unwrap().to_owned(),
                c["value"].as_f64().unwrap_or(f64::NAN),
                c.clone(),
            )
        })
        .collect()
}

/// The p99 and the largest step time (us) of each core, from the run's histogram CSV.
fn histogram_figures(out: &Path) -> Vec<(f64, f64, f64)> {
    let text = std::fs::read_to_string(out.join("wcet-histogram.csv")).unwrap();
    let mut cores: Vec<Vec<(f64, f64, u64)>> = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let core: usize = f[0].parse().unwrap();
        if cores.len() <= core {
            cores.resize(core + 1, Vec::new());
        }
        cores[core].push((
            f[1].parse().unwrap(),
            f[2].parse().unwrap(),
            f[3].parse().unwrap(),
        ));
    }
    cores
        .iter()
        .map(|bins| {
            let total: u64 = bins.iter().map(|b| b.2).sum();
            let mut acc = 0;
            let p99 = bins
                .iter()
                .find(|b| {
                    acc += b.2;
                    acc as f64 >= 0.99 * total as f64
                })
                .unwrap();
            let last = bins.last().unwrap();
            (p99.0, p99.1, last.1)
        })
        .collect()
}

/// Pass or fail of `value` under a threshold of summary.json, evaluated here.
fn judge(value: f64, t: &Value) -> bool {
    let f = |k: &str| t[k].as_f64().unwrap();
    value.is_finite()
        && match t["kind"].as_str().unwrap() {
            "at_most" => value <= f("limit"),
            "at_least" => value >= f("limit"),
            "near" => (value - f("target")).abs() <= f("tolerance"),
            "near_relative" => (value / f("target") - 1.0).abs() <= f("tolerance"),
            k => panic!("threshold kind {k}"),
        }
}

#[test]
fn quick_demo_writes_everything_and_every_check_comes_from_the_run() {
    let base = temp_dir("base");
    let o = demo(&base, &["--strict"]);
    let err = String::from_utf8_lossy(&o.stderr);
    let s = summary(&base);
    // Every stage ran; with --strict the exit status says whether a check failed.
    for st in s["stages"].as_array().unwrap() {
        assert_eq!(st["status"], "ok", "stage {st}: {err}");
    }
    let failed = s["checks_failed"].as_u64().unwrap();
    assert_eq!(
        o.status.code(),
        Some(if failed > 0 { 2 } else { 0 }),
        "{err}"
    );

    // Files: every figure (SVG), every CSV, the report; nothing half-written left behind.
    for f in FIGURES {
        let text = std::fs::read_to_string(base.join(f)).unwrap_or_else(|_| panic!("{f}"));
        assert!(text.starts_with("<svg"), "{f}");
    }
    for f in CSV {
        let text = std::fs::read_to_string(base.join(f)).unwrap_or_else(|_| panic!("{f}"));
        assert!(text.lines().count() > 3, "{f}");
    }
    for e in std::fs::read_dir(&base).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.starts_with('.'), "temporary file left: {name}");
    }
    let html = std::fs::read_to_string(base.join("report.html")).unwrap();
    for f in FIGURES {
        let anchor = format!("<figure id=\"fig-{}\">\n<svg", f.trim_end_matches(".svg"));
        assert!(html.contains(&anchor), "{f} not inlined in the report");
    }
    assert!(!html.contains("src="), "the report must not load anything");
    for (i, _) in html.match_indices("href=\"") {
        assert!(
            html[i + 6..].starts_with('#'),
            "a link that leaves the page"
        );
    }

    // The report's checks table is summary.json's.
    let rows = checks(&s);
    assert!(rows.len() >= 50, "{} checks", rows.len());
    let table_rows = html.matches("<td class=\"pass\">pass</td>").count()
        + html.matches("<td class=\"fail\">FAIL</td>").count();
    assert_eq!(table_rows, rows.len());
    for (id, value, c) in &rows {
        assert_eq!(
            c["pass"].as_bool(),
            Some(judge(*value, &c["threshold"])),
            "{id}"
        );
        let q = c["quantity"]
            .as_str()
            .unwrap()
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
            .replace('"', "&quot;")
            .replace('\'', "&#39;");
        assert!(html.contains(&q), "{id} not in the report");
        assert!(value.is_finite() || c["pass"] == false, "{id}: {value}");
    }

    // Timing rows against the run's own histogram file (they measure the machine, not the
    // tire: a perturbed tire cannot be expected to change them).
    let hist = histogram_figures(&base);
    let get = |rows: &[(String, f64, Value)], id: &str| {
        rows.iter()
            .find(|r| r.0 == id)
            .unwrap_or_else(|| panic!("{id}"))
            .1
    };
    let p99 = get(&rows, "wcet.p99_step_us");
    assert!(
        hist.iter().any(|h| p99 >= h.0 && p99 <= h.1 + 1e-9),
        "p99 {p99} against {hist:?}"
    );
    assert!(
        hist.iter().all(|h| p99 >= h.0 - 1e-9),
        "p99 is the worse core's"
    );
    let max = get(&rows, "wcet.max_step_us");
    assert!(
        hist.iter()
            .any(|h| max <= h.2 + 1e-9 && max >= h.2 - 0.1 - 1e-9),
        "max {max}"
    );
    let periods: f64 = s["metrics"]["wcet"]["cores"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["periods"].as_f64().unwrap())
        .sum();
    assert!(get(&rows, "wcet.overruns") <= periods);

    // Perturb the tire (all three Table 5 modes, tread radial and shear stiffness) and the
    // modal data of Table 2 (the three lowest modes of both files): every row that depends on a
    // model or on the identification must change; the paper's numbers must not.
    let tire = data("tires/p235-75r17.toml");
    let tire = swap(&tire, "frequency_hz = 41.0", "frequency_hz = 42.0");
    let tire = swap(&tire, "frequency_hz = 64.0", "frequency_hz = 65.5");
    let tire = swap(&tire, "frequency_hz = 86.0", "frequency_hz = 88.0");
    let tire = swap(
        &tire,
        "radial_stiffness = \"2.5e8 N/m^3\"",
        "radial_stiffness = \"2.8e8 N/m^3\"",
    );
    let tire = swap(
        &tire,
        "shear_stiffness = \"6.0e7 N/m^3\"",
        "shear_stiffness = \"6.6e7 N/m^3\"",
    );
    let exp = data("modes/p235-70r17-exp.toml");
    let exp = swap(&exp, "frequency_hz = 45.9", "frequency_hz = 46.4");
    let exp = swap(&exp, "frequency_hz = 70.8", "frequency_hz = 71.1");
    let exp = swap(&exp, "frequency_hz = 92.9", "frequency_hz = 93.6");
    let fe = data("modes/p235-70r17-fe.toml");
    let fe = swap(&fe, "frequency_hz = 47.8", "frequency_hz = 48.3");
    let fe = swap(&fe, "frequency_hz = 71.3", "frequency_hz = 71.6");
    let fe = swap(&fe, "frequency_hz = 93.5", "frequency_hz = 94.1");
    let pert = temp_dir("perturbed");
    let files = temp_dir("files");
    for (name, text) in [("tire.toml", &tire), ("exp.toml", &exp), ("fe.toml", &fe)] {
        std::fs::write(files.join(name), text).unwrap();
    }
    let arg = |n: &str| files.join(n).to_str().unwrap().to_owned();
    let o = demo(
        &pert,
        &[
            "--tire",
            &arg("tire.toml"),
            "--modes",
            &arg("exp.toml"),
            "--fe-modes",
            &arg("fe.toml"),
        ],
    );
    let sp = summary(&pert);
    for st in sp["stages"].as_array().unwrap() {
        assert_eq!(
            st["status"],
            "ok",
            "perturbed stage {st}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let prow = checks(&sp);
    assert_eq!(
        rows.iter().map(|r| &r.0).collect::<Vec<_>>(),
        prow.iter().map(|r| &r.0).collect::<Vec<_>>(),
        "the same checks"
    );
    let mut unchanged = Vec::new();
    for ((id, a, ca), (_, b, cb)) in rows.iter().zip(&prow) {
        assert_eq!(
            ca["paper"], cb["paper"],
            "{id}: the paper's number is a constant"
        );
        if id.starts_with("wcet.") {
            continue;
        }
        if a.to_bits() == b.to_bits() {
            unchanged.push(format!("{id} = {a}"));
        }
    }
    assert!(
        unchanged.is_empty(),
        "rows the perturbation did not change: {unchanged:?}"
    );
    let _ = std::fs::remove_dir_all(&base);
    let _ = std::fs::remove_dir_all(&pert);
    let _ = std::fs::remove_dir_all(&files);
}

#[test]
fn a_failing_stage_still_writes_the_report_and_exits_1() {
    // Paper-form coefficients: the identification runs, the full model refuses the tire.
    let out = temp_dir("failing");
    let o = demo(&out, &["--tire", "bundled:tires/p235-70r17-240kpa"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("stage(s) failed"), "{err}");
    let s = summary(&out);
    let stages = s["stages"].as_array().unwrap();
    assert_eq!(stages[0]["name"], "identification");
    assert_eq!(stages[0]["status"], "ok");
    for st in &stages[1..] {
        assert_eq!(st["status"], "failed", "{st}");
        assert!(!st["error"].as_str().unwrap().is_empty());
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("FAILED") && html.contains("consistent formulation"));
    let _ = std::fs::remove_dir_all(&out);
}
