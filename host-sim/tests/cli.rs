//! The `ringtire` binary's contract: JSON on stdout only with `--json`, and a clear one-line
//! error naming the file and field (or option), with a non-zero exit, for every bad input.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)] // test code: a failed expectation is a test failure

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Output};

fn ringtire(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ringtire"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run ringtire")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A temporary file with the given content, removed on drop.
struct Temp(PathBuf);

impl Temp {
    fn new(name: &str, text: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("ringtire-cli-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let p = dir.join(name);
        let mut f = std::fs::File::create(&p).expect("create");
        f.write_all(text.as_bytes()).expect("write");
        Temp(p)
    }
    fn path(&self) -> &str {
        self.0.to_str().expect("utf-8 path")
    }
}

impl Drop for Temp {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// Asserts a clean failure: non-zero exit, no panic, and every `needle` in the message.
fn fails_with(o: &Output, needles: &[&str]) {
    let e = stderr(o);
    assert!(
        !o.status.success(),
        "expected failure, got success; stderr:\n{e}"
    );
    assert!(!e.contains("panicked"), "panic in:\n{e}");
    assert!(!e.contains("RUST_BACKTRACE"), "backtrace hint in:\n{e}");
    for n in needles {
        assert!(e.contains(n), "missing {n:?} in:\n{e}");
    }
}

const GOOD_TIRE: &str = r#"
[tire]
name = "test"
[belt]
mass = "8.75 kg"
radius = "0.371 m"
width = "0.175 m"
[inflation]
pressure = "35 psi"
[ring]
formulation = "paper"
c_b = "0 (rad/s)^2"
c_i = "29089 (rad/s)^2"
c_r = "339062 (rad/s)^2"
c_t = "78681 (rad/s)^2"
"#;

#[test]
fn fit_json_has_the_documented_keys_and_nothing_else_on_stdout() {
    let o = ringtire(&[
        "fit",
        "../data/modes/p235-70r17-exp.toml",
        "--max-wave-number",
        "4",
        "--bending",
        "zero",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_slice(&o.stdout).expect("stdout is one JSON document");
    for k in ["c_b", "c_i", "c_r", "c_t", "rms_error_hz"] {
        assert!(v[k].is_number(), "{k}: {v}");
    }
    // Table 2, "5 exp. modes, cB = 0": 0, 29,089, 339,062, 78,681.
    assert!((v["c_i"].as_f64().unwrap_or(0.0) - 29_089.0).abs() <= 1.0);
    let p = v["predicted_hz"].as_array().expect("predicted_hz list");
    assert_eq!(p.len(), 5);
    assert!(
        p.iter()
            .all(|e| e["wave_number"].is_u64() && e["frequency_hz"].is_number())
    );
    // The other formulation's RMS is reported too (ring-model.md: about 0.58 Hz).
    let c = v["other_formulation"]["rms_error_hz"]
        .as_f64()
        .expect("other RMS");
    assert!((c - 0.58).abs() < 0.01, "{c}");
    // The human table went to stderr.
    assert!(stderr(&o).contains("RMS"));
}

#[test]
fn tables_reproduce_the_paper() {
    let o = ringtire(&["tables", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert_eq!(v["failures"].as_array().map(Vec::len), Some(0), "{v}");
    assert!(stderr(&o).contains("All checks pass."));
}

#[test]
fn every_subcommand_runs_on_the_default_tire() {
    for args in [
        &["modes"][..],
        &["dispersion", "--spin-hz", "5"],
        &["rigid-ring", "--kfp", "1.51e6", "--iw", "1.06"],
        &["rigid-ring", "--f1", "27.67 Hz", "--f2", "61.23"],
        &["envelope"],
    ] {
        let mut a = args.to_vec();
        a.push("--json");
        let o = ringtire(&a);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let _: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    }
}

#[test]
fn plots_are_written_as_svg() {
    let dir = std::env::temp_dir().join(format!("ringtire-plots-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    for (name, args) in [
        ("fit.svg", vec!["fit", "bundled:modes/p235-70r17-exp"]),
        ("modes.svg", vec!["modes"]),
        ("dispersion.svg", vec!["dispersion", "--spin-hz", "5"]),
        ("envelope.svg", vec!["envelope"]),
    ] {
        let p = dir.join(name);
        let ps = p.to_str().expect("path").to_owned();
        let mut a = args.clone();
        a.extend(["--plot", ps.as_str()]);
        let o = ringtire(&a);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let svg = std::fs::read_to_string(&p).expect("svg written");
        assert!(svg.starts_with("<svg") && svg.contains("</svg>"), "{name}");
        assert!(
            svg.contains("(Hz)") || svg.contains("(mm)"),
            "{name}: axis label with unit"
        );
    }
    let o = ringtire(&["modes", "--plot", "/tmp/x.png"]);
    fails_with(&o, &["--plot", "SVG"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn missing_file() {
    fails_with(
        &ringtire(&["fit", "no/such/modes.toml"]),
        &["no/such/modes.toml", "cannot read"],
    );
    fails_with(
        &ringtire(&["modes", "bundled:nope"]),
        &["bundled:nope", "bundled:"],
    );
}

#[test]
fn bad_toml_names_file_and_line() {
    let t = Temp::new(
        "bad.toml",
        "[[mode]]\nwave_number = 0\nfrequency_hz = = 3\n",
    );
    fails_with(&ringtire(&["fit", t.path()]), &[t.path(), "line 3"]);
}

#[test]
fn missing_field_in_modes_file() {
    let t = Temp::new("nofreq.toml", "[[mode]]\nwave_number = 0\n");
    fails_with(&ringtire(&["fit", t.path()]), &[t.path(), "frequency_hz"]);
}

#[test]
fn bad_mode_values_name_the_field() {
    let neg = Temp::new(
        "neg.toml",
        "[[mode]]\nwave_number = 0\nfrequency_hz = 40\n[[mode]]\nwave_number = 1\nfrequency_hz = -60\n",
    );
    fails_with(
        &ringtire(&["fit", neg.path()]),
        &["mode[1].frequency_hz", "> 0"],
    );
    let dup = Temp::new(
        "dup.toml",
        "[[mode]]\nwave_number = 2\nfrequency_hz = 80\n[[mode]]\nwave_number = 2\nfrequency_hz = 81\n",
    );
    fails_with(
        &ringtire(&["fit", dup.path()]),
        &["wave_number", "more than once"],
    );
    let wn = Temp::new("wn.toml", "[[mode]]\nwave_number = -1\nfrequency_hz = 80\n");
    fails_with(&ringtire(&["fit", wn.path()]), &["mode[0].wave_number"]);
    let damp = Temp::new(
        "damp.toml",
        "[[mode]]\nwave_number = 1\nfrequency_hz = 80\ndamping_ratio = 3\n",
    );
    fails_with(&ringtire(&["fit", damp.path()]), &["mode[0].damping_ratio"]);
}

#[test]
fn too_few_modes_and_singular_systems() {
    fails_with(
        &ringtire(&[
            "fit",
            "../data/modes/p235-70r17-exp.toml",
            "--max-wave-number",
            "1",
        ]),
        &["2 modes selected", "4 coefficients"],
    );
    let t = Temp::new(
        "singular.toml",
        "[[mode]]\nwave_number = 4000000000\nfrequency_hz = 1e6\n[[mode]]\nwave_number = 4000000001\nfrequency_hz = 1e6\n[[mode]]\nwave_number = 4000000002\nfrequency_hz = 1e6\n",
    );
    fails_with(
        &ringtire(&["fit", t.path(), "--bending", "zero"]),
        &["singular"],
    );
}

#[test]
fn unphysical_fit_is_reported_with_the_fit() {
    // n = 1 below the torsion mode: cR = 2 w1^2 - cT < 0.
    let t = Temp::new(
        "unphysical.toml",
        "[[mode]]\nwave_number = 0\nfrequency_hz = 60\n[[mode]]\nwave_number = 1\nfrequency_hz = 30\n[[mode]]\nwave_number = 2\nfrequency_hz = 80\n",
    );
    let o = ringtire(&["fit", t.path(), "--bending", "zero", "--json"]);
    fails_with(&o, &["c_r", "physically meaningless"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON of the fit");
    assert_eq!(v["unphysical"], "c_r");
    assert!(v["c_r"].as_f64().unwrap_or(1.0) < 0.0);
    assert!(stderr(&o).contains("cR"), "the fit table is shown");
}

#[test]
fn tire_file_errors_name_the_field() {
    let cases = [
        (
            "belt.mass",
            GOOD_TIRE.replace("\"8.75 kg\"", "\"8.75\""),
            "has no unit",
        ),
        (
            "belt.mass",
            GOOD_TIRE.replace("\"8.75 kg\"", "\"8.75 stone\""),
            "unknown unit",
        ),
        (
            "belt.radius",
            GOOD_TIRE.replace("\"0.371 m\"", "\"-0.371 m\""),
            "> 0",
        ),
        (
            "inflation.pressure",
            GOOD_TIRE.replace("\"35 psi\"", "\"35 kg\""),
            "unknown unit",
        ),
        (
            "ring.c_r",
            GOOD_TIRE.replace("\"339062 (rad/s)^2\"", "\"-5 (rad/s)^2\""),
            "unphysical",
        ),
        (
            "ring.formulation",
            GOOD_TIRE.replace("\"paper\"", "\"fancy\""),
            "consistent",
        ),
        (
            "ring.c_t",
            GOOD_TIRE.replace("c_t = \"78681 (rad/s)^2\"", ""),
            "missing",
        ),
        (
            "ring",
            GOOD_TIRE.replace("[ring]", "[ring]\nidentify = { bending = \"zero\" }"),
            "not both",
        ),
        (
            "belt",
            GOOD_TIRE.replace(
                "width = \"0.175 m\"",
                "width = \"0.175 m\"\ncolour = \"red\"",
            ),
            "colour",
        ),
    ];
    for (field, text, needle) in cases {
        let t = Temp::new(&format!("tire-{}.toml", field.replace('.', "-")), &text);
        fails_with(&ringtire(&["modes", t.path()]), &[t.path(), field, needle]);
    }
    let good = Temp::new("good.toml", GOOD_TIRE);
    assert!(ringtire(&["modes", good.path()]).status.success());
}

#[test]
fn dispersion_past_the_critical_speed_is_an_error() {
    // n = 2 of the default tire: critical spin = f2 * 5/3, about 143 Hz.
    fails_with(
        &ringtire(&["dispersion", "--spin-hz", "200"]),
        &["critical speed"],
    );
    fails_with(
        &ringtire(&["dispersion", "--spin-hz", "5", "--step", "0"]),
        &["--step"],
    );
}

#[test]
fn rigid_ring_errors() {
    fails_with(
        &ringtire(&["rigid-ring", "--f1", "150", "--f2", "200"]),
        &["no positive footprint stiffness"],
    );
    fails_with(
        &ringtire(&["rigid-ring", "--f1", "61", "--f2", "28"]),
        &["f1 < f2"],
    );
    fails_with(&ringtire(&["rigid-ring"]), &["--f1"]);
    fails_with(
        &ringtire(&["rigid-ring", "--kfp", "1.5 furlong", "--iw", "1"]),
        &["--footprint-stiffness", "unknown unit"],
    );
    fails_with(
        &ringtire(&["rigid-ring", "--kfp", "0", "--iw", "1"]),
        &["FootprintStiffness"],
    );
}

#[test]
fn envelope_errors() {
    // gamma*h/pi = 2.2 mm of the deflection is taken up by the cleat: 1 mm leaves no footprint.
    fails_with(
        &ringtire(&["envelope", "--deflections-mm", "1"]),
        &["--deflections-mm", "no footprint"],
    );
    fails_with(&ringtire(&["envelope", "--gamma=-1"]), &["--gamma"]);
    fails_with(
        &ringtire(&["envelope", "--cleat", "14 parsecs"]),
        &["--cleat", "unknown unit"],
    );
}

#[test]
fn modal_rig_json_lists_wave_number_branch_and_frequency() {
    let o = ringtire(&["modal", "--json", "--max-wave-number", "4"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let modes = v["modes"].as_array().expect("modes");
    assert_eq!(modes.len(), 5);
    for m in modes {
        assert!(
            m["wave_number"].is_u64() && m["branch"].is_string() && m["frequency_hz"].is_number(),
            "{m}"
        );
        assert!(m.get("centrifugal_reference_hz").is_none(), "{m}");
    }
    // Rotating: each branch also against the ring with its centrifugal tension, which the
    // full model's belt carries (0.05 % at n = 2, against 0.27 % from Eq. 8).
    let o = ringtire(&[
        "modal",
        "--json",
        "--max-wave-number",
        "2",
        "--spin-hz",
        "5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let n2: Vec<&serde_json::Value> = v["modes"]
        .as_array()
        .expect("modes")
        .iter()
        .filter(|m| m["wave_number"] == 2)
        .collect();
    assert_eq!(n2.len(), 2);
    for m in n2 {
        let with = m["centrifugal_error_percent"]
            .as_f64()
            .expect("centrifugal");
        let eq8 = m["error_percent"].as_f64().expect("Eq. 8");
        assert!(with.abs() < 0.15 && eq8.abs() > 0.15, "{m}");
    }
    assert!(
        stderr(&o).contains("with centrifugal tension"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn rig_errors_are_clear() {
    // Paper-form coefficients are refused by the full model, with the reason and the fix.
    fails_with(
        &ringtire(&["modal", "--tire", "bundled:tires/p235-70r17-240kpa"]),
        &["ring.formulation", "consistent", "52 Hz", "Fix"],
    );
    // A step beyond the stability limit.
    fails_with(
        &ringtire(&["modal", "--dt", "50 us"]),
        &["--dt", "stability limit"],
    );
    fails_with(&ringtire(&["modal", "--dt", "fast"]), &["--dt"]);
    // An impossible preload.
    fails_with(
        &ringtire(&["cleat", "--preload", "1e6", "--segments", "64"]),
        &["impossible preload"],
    );
    // Missing full-model data.
    let t = Temp::new(
        "no-tread.toml",
        &GOOD_TIRE.replace("formulation = \"paper\"", "formulation = \"consistent\""),
    );
    fails_with(
        &ringtire(&["static", "--tire", t.path()]),
        &["geometry.unloaded_radius", "full model"],
    );
    fails_with(&ringtire(&["cleat", "--sweep", "10:5:5"]), &["--sweep"]);
    fails_with(&ringtire(&["cleat", "--orbit", "80"]), &["--orbit"]);
    fails_with(&ringtire(&["modal", "--segments", "4"]), &["--segments"]);
    // A rate the reduced model refuses: the message says why and names the least it takes
    // (found by bisection; `least_rate`'s test checks it against the constructor).
    fails_with(
        &ringtire(&["cleat", "--model", "reduced", "--rate-hz", "2000"]),
        &[
            "unstable",
            "in contact",
            "raise the rate",
            "N = 16, M = 64 is accepted from",
        ],
    );
}

/// A 60 mm block reaches the reduced model's footprint window edge at the rigs' default window
/// (±0.5 rad): the rig says so on stderr and in its JSON. A window of ±0.7 rad holds that
/// contact, and its forces differ (the narrow window left part of the contact out); the 10 mm
/// cleat stays inside the default window.
#[test]
fn the_cleat_rig_warns_when_the_contact_reaches_the_window_edge() {
    let run = |extra: &[&str]| {
        let mut args = vec!["cleat", "--model", "reduced", "--speed-kmh", "20", "--json"];
        args.extend_from_slice(extra);
        let o = ringtire(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let j: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
        let r = j["runs"][0].clone();
        (
            stderr(&o),
            r["window_edge_steps"].as_u64().expect("steps"),
            r,
        )
    };
    let block = ["--profile", "rectangular", "--cleat-size", "60mm"];
    let (e, steps, narrow) = run(&block);
    assert!(steps > 0, "no window-edge step under a 60 mm block");
    assert!(
        e.contains(
            "warning: reduced model, 20 km/h: the contact reached an end of the footprint window"
        ) && e.contains("--window-half-angle"),
        "{e}"
    );
    assert!(narrow["window_edge_first_s"].as_f64().is_some());
    let (e, steps, wide) = run(&[&block[..], &["--window-half-angle", "0.7"]].concat());
    assert_eq!(steps, 0, "{e}");
    assert!(!e.contains("footprint window"), "{e}");
    assert!(wide["window_edge_first_s"].is_null());
    let (fz_narrow, fz_wide) = (
        narrow["fz_max_n"].as_f64().expect("fz"),
        wide["fz_max_n"].as_f64().expect("fz"),
    );
    assert!(
        (fz_narrow - fz_wide).abs() > 0.02 * fz_wide,
        "Fz max {fz_narrow} N at 0.5 rad and {fz_wide} N at 0.7 rad"
    );
    let (e, steps, _) = run(&[]);
    assert_eq!(steps, 0, "{e}");
    fails_with(
        &ringtire(&["cleat", "--model", "reduced", "--window-half-angle", "2"]),
        &["--window-half-angle", "pi/2"],
    );
}

#[test]
fn rig_csv_has_the_documented_columns() {
    let dir = std::env::temp_dir().join(format!("ringtire-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let p = dir.join("cleat.csv");
    let ps = p.to_str().expect("path");
    let o = ringtire(&["cleat", "--segments", "64", "--csv", ps]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&p).expect("csv");
    let mut lines = text.lines();
    assert!(
        lines
            .next()
            .is_some_and(|l| l.starts_with('#') && l.contains("ISO 8855"))
    );
    let header = lines.next().expect("header");
    assert!(header.starts_with("time_s,fx_n,fz_n,my_nm"), "{header}");
    assert!(lines.count() > 1000);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn export_writes_a_blob_the_core_accepts_and_rust_source() {
    let dir = std::env::temp_dir().join(format!("ringtire-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let (rs, bin) = (dir.join("c.rs"), dir.join("c.bin"));
    // `ringtire export` with `extra` options into `rs` and `bin`: the blob it wrote.
    let export = |extra: &[&str]| {
        let mut args = vec![
            "export",
            "--rust",
            rs.to_str().expect("p"),
            "--blob",
            bin.to_str().expect("p"),
        ];
        args.extend_from_slice(extra);
        let o = ringtire(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read(&bin).expect("blob")
    };
    let blob = export(&[]);
    let c = ringtire::reduced::Coefficients::<
        f32,
        { ringtire::reduced::DEFAULT_N },
        { ringtire::reduced::DEFAULT_M },
    >::from_blob(&blob);
    assert!(c.is_ok(), "{c:?}");
    let mut bad = blob.clone();
    let last = bad.len() - 1;
    bad[last] ^= 0x10;
    assert!(
        ringtire::reduced::Coefficients::<
            f32,
            { ringtire::reduced::DEFAULT_N },
            { ringtire::reduced::DEFAULT_M },
        >::from_blob(&bad)
        .is_err()
    );
    let src = std::fs::read_to_string(&rs).expect("rust");
    assert!(src.contains("pub static COEFFICIENTS") && src.contains("from_bits"));
    fails_with(
        &ringtire(&[
            "export",
            "--rate-hz",
            "100",
            "--blob",
            bin.to_str().expect("p"),
        ]),
        &["--rate-hz"],
    );
    // Another size and rate: the blob is that size's, equal to coefficients built here, and
    // other sizes refuse it.
    let blob = export(&["--modes", "12", "--elements", "24", "--rate-hz", "2500"]);
    let tire = ringtire_host_sim::tire_file::TireFile::load_or_default(None).expect("tire");
    let p = ringtire_host_sim::reduced_host::params_from_tire(&tire).expect("params");
    let here = ringtire::reduced::Coefficients::<f32, 12, 24>::new(&p, 2500.0).expect("new");
    let read = ringtire::reduced::Coefficients::<f32, 12, 24>::from_blob(&blob).expect("blob");
    assert!(read == here);
    assert!(ringtire::reduced::Coefficients::<f32, 16, 64>::from_blob(&blob).is_err());
    let src = std::fs::read_to_string(&rs).expect("rust");
    assert!(src.contains("Coefficients<f32, 12, 24>"), "{}", &src[..400]);
    fails_with(
        &ringtire(&["export", "--modes", "9", "--elements", "16"]),
        &["--modes/--elements", "(9, 16) is not a supported size"],
    );
    // A rate this size refuses names the least it takes.
    fails_with(
        &ringtire(&[
            "export",
            "--modes",
            "12",
            "--elements",
            "24",
            "--rate-hz",
            "2000",
        ]),
        &[
            "unstable",
            "N = 12, M = 24",
            "this tire is accepted from",
            "(--rate-hz)",
        ],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn compare_reports_the_agreement_metrics() {
    let o = ringtire(&["compare", "--sizes", "12:24", "--speeds", "30", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let s = &v["sizes"][0];
    assert!(s["static"]["stiffness_rel"].is_number());
    assert_eq!(
        s["envelop_max_ratio_diff"].as_array().map(Vec::len),
        Some(5)
    );
    let c = &s["cleat"][0];
    assert!(c["nrmse_fz"].as_f64().is_some_and(|x| x < 0.10), "{c}");
    assert!(c["nrmse_fx"].as_f64().is_some_and(|x| x < 0.10), "{c}");
    // The four excursions of each model, and the largest relative difference among them.
    let e = &c["excursions"];
    let mut largest: f64 = 0.0;
    for k in ["fz_above", "fz_below", "fx_above", "fx_below"] {
        let (f, r) = (e["full_n"][k].as_f64(), e["reduced_n"][k].as_f64());
        assert!(
            f.is_some_and(|f| f > 100.0) && r.is_some_and(|r| r > 100.0),
            "{k}: {e}"
        );
        let rel = e["rel"][k].as_f64().expect("rel");
        assert!((rel - (r.unwrap_or(0.0) / f.unwrap_or(1.0) - 1.0)).abs() < 1e-12);
        largest = largest.max(rel.abs());
    }
    assert!(
        c["peak_force_rel"]
            .as_f64()
            .is_some_and(|p| (p - largest).abs() < 1e-12),
        "{c}"
    );
    // One size: the per-speed table on stderr.
    let o = ringtire(&["compare", "--sizes", "12:24", "--speeds", "30"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("Fz below steady"), "{}", stderr(&o));
}

#[test]
fn wcet_prints_the_summary_and_never_crashes_on_privileges() {
    let o = ringtire(&["wcet", "--seconds", "0.3", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let cores = v["cores"].as_array().expect("cores");
    assert_eq!(cores.len(), 2);
    for c in cores {
        for k in ["min", "median", "p99", "p99_9", "p99_99", "max"] {
            assert!(
                c["step_us"][k].as_f64().is_some_and(|x| x > 0.0),
                "{k}: {c}"
            );
        }
        assert!(c["overruns"].is_u64() && c["sched_fifo"].is_boolean() && c["pinned"].is_boolean());
    }
    assert!(v["mlockall"].is_boolean());
    assert_eq!((v["n"].as_u64(), v["m"].as_u64()), (Some(16), Some(64)));
    fails_with(&ringtire(&["wcet", "--rate-hz", "100"]), &["--rate-hz"]);
    // Another size, and one that is not supported.
    let o = ringtire(&[
        "wcet",
        "--seconds",
        "0.1",
        "--modes",
        "12",
        "--elements",
        "24",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert_eq!((v["n"].as_u64(), v["m"].as_u64()), (Some(12), Some(24)));
    assert!(stderr(&o).contains("N = 12, M = 24"));
    fails_with(
        &ringtire(&["wcet", "--modes", "9", "--elements", "24"]),
        &["--modes/--elements", "not a supported size"],
    );
}

#[test]
fn replay_export_and_check_errors_are_clear() {
    let dir = std::env::temp_dir().join(format!("ringtire-replay-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let inputs = dir.join("inputs.bin");
    let p = |x: &std::path::Path| x.to_str().expect("utf-8").to_owned();
    let o = ringtire(&["replay", "export", "--steps", "50", "--out", &p(&inputs)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&inputs).expect("inputs");
    assert_eq!(&bytes[..4], b"RTRI");
    // 32-byte header, 81 road samples, 50 frames of 44 bytes.
    assert_eq!(bytes.len(), 32 + 4 * 81 + 50 * 44);
    fails_with(
        &ringtire(&["replay", "export", "--speed-kmh", "0", "--out", &p(&inputs)]),
        &["--speed-kmh", "1..=200"],
    );
    let missing = dir.join("no-such-trace.bin");
    fails_with(
        &ringtire(&[
            "replay",
            "check",
            "--inputs",
            &p(&inputs),
            "--trace",
            &p(&missing),
            "--outputs",
            &p(&missing),
        ]),
        &["no-such-trace.bin", "cannot read"],
    );
    let garbage = Temp::new(
        "replay-garbage.bin",
        "not a replay file at all, but long enough",
    );
    fails_with(
        &ringtire(&[
            "replay",
            "check",
            "--inputs",
            garbage.path(),
            "--trace",
            &p(&missing),
            "--outputs",
            &p(&missing),
        ]),
        &["replay-garbage.bin", "bad magic"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn stability_reports_the_linearised_system_and_refuses_bad_options() {
    let o = ringtire(&[
        "stability",
        "--modes",
        "8",
        "--elements",
        "16",
        "--speeds-kmh",
        "30",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert_eq!(
        (v["modes"].as_u64(), v["elements"].as_u64()),
        (Some(8), Some(16))
    );
    // The least rate the constructor takes, as `export` reports it.
    assert_eq!(v["least_rate"], true);
    assert_eq!(v["rate_hz"].as_f64(), Some(1810.0));
    assert_eq!(v["stable"], true);
    let standing = v["standing"].as_array().expect("standing");
    // Two depths, with the tire's friction and without.
    assert_eq!(standing.len(), 4);
    for s in standing {
        assert!(s["radius_rest"].as_f64().is_some_and(|r| r < 1.0), "{s}");
        let neutral = s["neutral"].as_u64();
        if s["friction"].as_f64() == Some(0.0) {
            assert_eq!(neutral, Some(0), "{s}");
        } else {
            assert_eq!(neutral, s["elements_in_contact"].as_u64(), "{s}");
        }
    }
    let rolling = v["rolling"].as_array().expect("rolling");
    assert_eq!(rolling.len(), 1);
    assert!(rolling[0]["rest"].as_f64().is_some_and(|r| r < 1.0));
    let shifted = &rolling[0]["shifted_place"];
    assert_eq!(shifted["within_ripple"], true, "{shifted}");
    assert_eq!(shifted["flagged_steps"].as_u64(), Some(0), "{shifted}");
    assert!(
        shifted["largest_place_difference_spacings"]
            .as_f64()
            .is_some_and(|d| d > 0.0 && d < 0.05),
        "{shifted}"
    );
    assert!(
        stderr(&o).contains("standing 14.5 mm deep"),
        "{}",
        stderr(&o)
    );

    fails_with(
        &ringtire(&["stability", "--deflection", "0"]),
        &["--deflection"],
    );
    fails_with(
        &ringtire(&["stability", "--deflection", "1 m"]),
        &["--deflection", "176.1 mm"],
    );
    fails_with(
        &ringtire(&["stability", "--speeds-kmh=-5"]),
        &["--speeds-kmh"],
    );
    fails_with(
        &ringtire(&["stability", "--rate-hz", "100"]),
        &["--rate-hz"],
    );
    fails_with(
        &ringtire(&["stability", "--modes", "7", "--elements", "16"]),
        &["--modes/--elements"],
    );
    // Below the least rate the constructor's refusal, with the rate it takes.
    fails_with(
        &ringtire(&["stability", "--rate-hz", "1000"]),
        &["unstable", "accepted from 2780 Hz"],
    );
}
