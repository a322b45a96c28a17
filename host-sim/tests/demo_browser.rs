//! The demo's `report.html` in headless Chromium: it loads with every figure rendered and no
//! missing or external resource, and a screenshot of it is taken.
//!
//! Ignored by default (it needs Debian's `chromium` and a demo run); `.ci/run` runs the demo
//! (the README's first command) and then
//! `cargo test -p ringtire-host-sim --test demo_browser -- --ignored`.
//!
//! Environment: `RINGTIRE_DEMO_REPORT` (default `out/report.html` at the workspace root),
//! `RINGTIRE_DEMO_SCREENSHOT` (default `report.png` beside the report), `CHROMIUM` (default
//! `/usr/bin/chromium`).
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
use std::process::Command;

/// Loads the page in an iframe of a probe page; once it has loaded, a script lists its inline
/// SVGs and their rendered size, broken images, every resource the page fetched, and every
/// src/href that is neither an anchor nor a data: URL.
const PROBE: &str = r#"<!DOCTYPE html><html><body><iframe id="f" src="PAGE" style="width:1280px;height:900px"></iframe>
<script>
document.getElementById('f').addEventListener('load', function () {
  var r = {};
  try {
    var d = this.contentDocument, w = this.contentWindow, map = Array.prototype.map, filter = Array.prototype.filter;
    r.figures = map.call(d.querySelectorAll('figure'), function (f) {
      var s = f.querySelector('svg'), b = s ? s.getBoundingClientRect() : null;
      return { id: f.id, svg: f.querySelectorAll('svg').length, width: b ? b.width : 0, height: b ? b.height : 0 };
    });
    r.broken = filter.call(d.images, function (i) { return !(i.complete && i.naturalWidth > 0); }).map(function (i) { return i.getAttribute('src'); });
    r.resources = w.performance.getEntriesByType('resource').map(function (e) { return e.name; });
    r.external = filter.call(d.querySelectorAll('[src],[href]'), function (e) {
      var u = e.getAttribute('src') || e.getAttribute('href');
      return !(u.charAt(0) === '#' || u.indexOf('data:') === 0);
    }).map(function (e) { return e.getAttribute('src') || e.getAttribute('href'); });
    r.title = d.title;
  } catch (e) { r.error = String(e); }
  var p = document.createElement('pre'); p.id = 'result'; p.textContent = JSON.stringify(r); document.body.appendChild(p);
});
</script></body></html>"#;

fn chromium() -> String {
    std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into())
}

/// A fresh folder, unique within this process (the tests run in parallel).
fn temp_dir(name: &str) -> PathBuf {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let d = std::env::temp_dir().join(format!(
        "ringtire-browser-{}-{name}-{k}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn url(p: &Path) -> String {
    format!("file://{}", std::fs::canonicalize(p).unwrap().display())
}

/// Headless Chromium with a fresh profile and everything that reaches the network turned off.
fn browser(profile: &Path) -> Command {
    let mut c = Command::new(chromium());
    c.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
    ])
    .arg(format!("--user-data-dir={}", profile.display()));
    c
}

/// What the probe saw of `page`.
fn inspect(page: &Path) -> Value {
    let dir = temp_dir("probe");
    let probe = dir.join("probe.html");
    std::fs::write(&probe, PROBE.replace("PAGE", &url(page))).unwrap();
    let o = browser(&dir.join("profile"))
        .args([
            "--allow-file-access-from-files",
            "--virtual-time-budget=10000",
            "--dump-dom",
        ])
        .arg(url(&probe))
        .output()
        .expect("run chromium");
    let dom = String::from_utf8_lossy(&o.stdout);
    let start = dom.find("<pre id=\"result\">").unwrap_or_else(|| {
        panic!(
            "no probe result; chromium said: {}",
            String::from_utf8_lossy(&o.stderr)
        )
    });
    let rest = &dom[start + "<pre id=\"result\">".len()..];
    let text = &rest[..rest.find("</pre>").unwrap()];
    let text = text
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    let _ = std::fs::remove_dir_all(&dir);
    serde_json::from_str(&text).unwrap()
}

fn report() -> PathBuf {
    std::env::var("RINGTIRE_DEMO_REPORT").map_or_else(
        |_| Path::new(env!("CARGO_MANIFEST_DIR")).join("../out/report.html"),
        PathBuf::from,
    )
}

#[test]
#[ignore = "needs chromium and a demo run (.ci/run)"]
fn the_probe_sees_a_missing_image() {
    // The negative control: a page with a missing image and an external link is caught.
    let dir = temp_dir("negative");
    let page = dir.join("page.html");
    std::fs::write(&page, "<html><body><img src=\"missing.png\"><a href=\"https://example.invalid/\">x</a></body></html>").unwrap();
    let r = inspect(&page);
    assert_eq!(r["broken"], serde_json::json!(["missing.png"]), "{r}");
    assert_eq!(r["external"].as_array().unwrap().len(), 2, "{r}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[ignore = "needs chromium and a demo run (.ci/run)"]
fn report_loads_with_every_figure_and_no_missing_resource() {
    let page = report();
    assert!(page.exists(), "{}: run the demo first", page.display());
    let r = inspect(&page);
    assert!(r.get("error").is_none(), "{r}");
    assert!(
        r["title"]
            .as_str()
            .unwrap()
            .starts_with("ringtire validation report")
    );
    assert_eq!(r["broken"], serde_json::json!([]), "broken images: {r}");
    assert_eq!(
        r["resources"],
        serde_json::json!([]),
        "the page fetched: {r}"
    );
    assert_eq!(
        r["external"],
        serde_json::json!([]),
        "links off the page: {r}"
    );
    let figures = r["figures"].as_array().unwrap();
    for f in FIGURES {
        let id = format!("fig-{}", f.trim_end_matches(".svg"));
        let fig = figures
            .iter()
            .find(|x| x["id"] == id.as_str())
            .unwrap_or_else(|| panic!("{f} is not on the page"));
        assert_eq!(fig["svg"], 1, "{f}");
        assert!(
            fig["width"].as_f64().unwrap() > 300.0,
            "{f} not rendered: {fig}"
        );
        assert!(
            fig["height"].as_f64().unwrap() > 200.0,
            "{f} not rendered: {fig}"
        );
    }

    // The screenshot.
    let shot = std::env::var("RINGTIRE_DEMO_SCREENSHOT")
        .map_or_else(|_| page.with_file_name("report.png"), PathBuf::from);
    let _ = std::fs::remove_file(&shot);
    let profile = temp_dir("shot");
    let o = browser(&profile)
        .arg(format!("--screenshot={}", shot.display()))
        .arg("--window-size=1280,2000")
        .arg(url(&page))
        .output()
        .expect("run chromium");
    let png = std::fs::read(&shot)
        .unwrap_or_else(|_| panic!("no screenshot: {}", String::from_utf8_lossy(&o.stderr)));
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"));
    assert!(
        png.len() > 50_000,
        "a {} byte screenshot is blank",
        png.len()
    );
    let _ = std::fs::remove_dir_all(&profile);
}
