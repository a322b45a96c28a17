//! The demo's cleat and step-time figures (the other stages draw theirs inline).

use super::Context;
use super::config::DEFAULT_SIZE;
use crate::error::Result;
use crate::plot::{self, Chart, Series, Style};
use crate::rigs::cleat::{CleatAnalysis, CleatRun};
use crate::signal::Spectrum;
use crate::tire_file::TireFile;
use crate::wcet::CoreResult;

/// Window of the time-history figures around the cleat at the wheel centre, s.
const SHOWN: (f64, f64) = (-0.1, 0.5);

fn column(r: &CleatRun, k: usize) -> Vec<(f64, f64)> {
    r.samples
        .iter()
        .filter(|s| s[0] >= SHOWN.0 && s[0] <= SHOWN.1)
        .map(|s| (s[0], s[k]))
        .collect()
}

fn band(sp: &Spectrum, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    sp.frequency_hz
        .iter()
        .zip(&sp.amplitude)
        .filter(|(f, _)| **f >= lo && **f <= hi)
        .map(|(f, a)| (*f, *a))
        .collect()
}

fn find(runs: &[CleatRun], kmh: f64) -> Option<&CleatRun> {
    runs.iter().find(|r| (r.speed * 3.6 - kmh).abs() < 0.01)
}

/// Writes the time history of spindle force `name` (record column `k`) over the cleat of two
/// runs, each with its legend: the first solid, the second dashed.
fn force_history(
    ctx: &Context,
    file: &str,
    title: &str,
    name: &str,
    k: usize,
    runs: [(&str, &CleatRun); 2],
) -> Result<()> {
    let [(na, a), (nb, b)] = runs;
    plot::line_chart(
        &ctx.path(file),
        &Chart {
            title: title.to_owned(),
            x_label: "time from the cleat under the wheel centre (s)".into(),
            y_label: format!("spindle force {name} (N)"),
            series: vec![
                Series::new(na, column(a, k), Style::Line),
                Series::new(nb, column(b, k), Style::Dashed),
            ],
        },
    )
}

/// Writes an amplitude-spectrum chart.
fn spectrum_chart(ctx: &Context, file: &str, title: &str, series: Vec<Series>) -> Result<()> {
    plot::line_chart(
        &ctx.path(file),
        &Chart {
            title: title.to_owned(),
            x_label: "frequency (Hz)".into(),
            y_label: "amplitude (N)".into(),
            series,
        },
    )
}

/// The Fz and Fx spectra (0-150 Hz) of two runs' analyses, the first solid, the second
/// dashed, Fz and Fx in their own colours.
fn spectra_series(runs: [(&str, &CleatAnalysis); 2]) -> Vec<Series> {
    runs.iter()
        .zip([Style::Line, Style::Dashed])
        .flat_map(|((name, a), style)| {
            [(&a.fz_spectrum, "Fz", 0), (&a.fx_spectrum, "Fx", 1)].map(|(sp, f, c)| {
                Series::new(format!("{f}, {name}"), band(sp, 0.0, 150.0), style).with_color(c)
            })
        })
        .collect()
}

/// The compare stage's cleat figures: Fz and Fx over the cleat and their spectra at the speed
/// of `full` (30 km/h in the demo), the full model at `segments` belt segments (the compare's
/// reference) against the reduced model at the default size.
///
/// # Errors
/// A write error.
pub fn compare_figures(
    ctx: &mut Context,
    tire: &TireFile,
    full: &CleatRun,
    reduced: &CleatRun,
    segments: usize,
) -> Result<()> {
    let kmh = full.speed * 3.6;
    let red = format!("reduced model ({}:{})", DEFAULT_SIZE.0, DEFAULT_SIZE.1);
    let ref_name = format!("full model, {segments} segments");
    for (k, name, file) in [
        (2usize, "Fz", COMPARE_FZ_FIGURE),
        (1, "Fx", COMPARE_FX_FIGURE),
    ] {
        let title = format!(
            "{name} over a 10 mm cleat at {kmh:.0} km/h, 4450 N: the compare's reference, {}",
            tire.name
        );
        force_history(
            ctx,
            file,
            &title,
            name,
            k,
            [(&ref_name, full), (&red, reduced)],
        )?;
        ctx.figure("compare", file, &title, &format!("The runs the compare checks judge: the full model at {segments} belt segments (its cleat forces converged; the cleat stage's figures use its default 128) and the reduced model at the default size, spindle at the height of the 4450 N preload, wheel free."));
    }
    let (af, ar) = (full.analyse(), reduced.analyse());
    let file = COMPARE_SPECTRA_FIGURE;
    let title = format!(
        "Spectra over the cleat passage at {kmh:.0} km/h: the compare's reference, {}",
        tire.name
    );
    spectrum_chart(
        ctx,
        file,
        &title,
        spectra_series([(&ref_name, &af), (&red, &ar)]),
    )?;
    ctx.figure("compare", file, &title, "Amplitude spectra over the passage window (-0.1 to 0.5 s) of the runs above: the peak check matches each of the full model's two largest resonances in Fz and Fx (15-150 Hz, at least 30 % of its largest) to the reduced model's nearest of at least 15 % of its largest.");
    Ok(())
}

/// The compare stage's Fz figure.
pub const COMPARE_FZ_FIGURE: &str = "compare-cleat-fz-30kmh.svg";
/// The compare stage's Fx figure.
pub const COMPARE_FX_FIGURE: &str = "compare-cleat-fx-30kmh.svg";
/// The compare stage's spectra figure.
pub const COMPARE_SPECTRA_FIGURE: &str = "compare-spectra-30kmh.svg";

/// Figs. 13/14 (time histories and spectra at 30 km/h), Fig. 17 (waterfalls of both models and
/// the peak frequencies against speed) and Fig. 18 (the orbits at 45 km/h).
///
/// # Errors
/// A write error.
#[allow(clippy::too_many_lines)]
pub fn cleat_figures(
    ctx: &mut Context,
    tire: &TireFile,
    full: &[CleatRun],
    reduced: &[CleatRun],
    orbits: Vec<Series>,
    orbit_band: (f64, f64),
) -> Result<()> {
    let red = format!("reduced model ({}:{})", DEFAULT_SIZE.0, DEFAULT_SIZE.1);
    if let (Some(f), Some(r)) = (find(full, 30.0), find(reduced, 30.0)) {
        for (k, name, file, fig) in [
            (2usize, "Fz", "fig13-cleat-fz-30kmh.svg", "Fig. 13"),
            (1, "Fx", "fig14-cleat-fx-30kmh.svg", "Fig. 14"),
        ] {
            let title = format!(
                "{name} over a 10 mm cleat at 30 km/h, 4450 N ({fig}), {}",
                tire.name
            );
            force_history(ctx, file, &title, name, k, [("full model", f), (&red, r)])?;
            ctx.figure("cleat", file, &title, "The force the tire applies to the spindle, held at the height of the 4450 N preload, wheel free.");
        }
        let (af, ar) = (f.analyse(), r.analyse());
        let top = |s: &Spectrum| band(s, 0.0, 150.0).iter().map(|p| p.1).fold(0.0, f64::max);
        let ymax = top(&af.fz_spectrum).max(top(&af.fx_spectrum));
        let file = "fig13-spectra-30kmh.svg";
        let title = format!("Spectra over the cleat passage at 30 km/h, {}", tire.name);
        spectrum_chart(
            ctx,
            file,
            &title,
            spectra_series([("full model", &af), (&red, &ar)])
                .into_iter()
                .chain([
                    Series::new(
                        "paper: Fz peak 68 Hz",
                        vec![(68.0, 0.0), (68.0, ymax)],
                        Style::Dashed,
                    )
                    .with_color(0),
                    Series::new(
                        "paper: Fx peak 28 Hz",
                        vec![(28.0, 0.0), (28.0, ymax)],
                        Style::Dashed,
                    )
                    .with_color(1),
                ])
                .collect(),
        )?;
        ctx.figure("cleat", file, &title, "Amplitude spectra over the passage window (-0.1 to 0.5 s), with the paper's 68 Hz vertical and 28 Hz fore/aft peaks.");
    }
    for (runs, name, file) in [
        (full, "full model".to_owned(), "fig17-waterfall-full.svg"),
        (reduced, red.clone(), "fig17-waterfall-reduced.svg"),
    ] {
        let spectra: Vec<(f64, Vec<(f64, f64)>)> = runs
            .iter()
            .map(|r| (r.speed * 3.6, band(&r.analyse().fz_spectrum, 10.0, 150.0)))
            .collect();
        let amax = spectra
            .iter()
            .flat_map(|s| s.1.iter().map(|p| p.1))
            .fold(0.0, f64::max);
        let step = if spectra.len() > 1 {
            (spectra[spectra.len() - 1].0 - spectra[0].0) / (spectra.len() - 1) as f64
        } else {
            10.0
        };
        // Each spectrum is drawn on the baseline of its speed, scaled so that the largest
        // amplitude spans two speed steps.
        let scale = if amax > 0.0 { 2.0 * step / amax } else { 1.0 };
        let series = spectra
            .iter()
            .map(|(v, pts)| {
                Series::new(
                    format!("{v:.0} km/h"),
                    pts.iter().map(|(f, a)| (*f, v + a * scale)).collect(),
                    Style::Line,
                )
            })
            .collect();
        let title = format!(
            "Fz spectrum against speed (Fig. 17 waterfall), {name}, {}",
            tire.name
        );
        plot::line_chart(
            &ctx.path(file),
            &Chart {
                title: title.clone(),
                x_label: "frequency (Hz)".into(),
                y_label: format!(
                    "speed (km/h); spectra offset, {:.0} N per km/h",
                    1.0 / scale
                ),
                series,
            },
        )?;
        ctx.figure("cleat", file, &title, "Each speed's Fz amplitude spectrum drawn on the baseline of its speed: the 68 Hz vertical resonance fades towards 45 km/h as the travelling n = 2 component appears.");
    }
    let peak_series = |runs: &[CleatRun], fz: bool| -> Vec<(f64, f64)> {
        runs.iter()
            .filter_map(|r| {
                let a = r.analyse();
                let p = if fz { &a.fz_peaks } else { &a.fx_peaks };
                p.first().map(|p| (r.speed * 3.6, p.frequency_hz))
            })
            .collect()
    };
    let file = "fig17-peaks.svg";
    let title = format!(
        "Dominant spectral peaks against speed (Fig. 17), {}",
        tire.name
    );
    plot::line_chart(
        &ctx.path(file),
        &Chart {
            title: title.clone(),
            x_label: "speed (km/h)".into(),
            y_label: "frequency of the largest peak, 15-150 Hz (Hz)".into(),
            series: vec![
                Series::new(
                    "Fz, full model",
                    peak_series(full, true),
                    Style::LineMarkers,
                )
                .with_color(0),
                Series::new(
                    "Fx, full model",
                    peak_series(full, false),
                    Style::LineMarkers,
                )
                .with_color(1),
                Series::new(
                    format!("Fz, {red}"),
                    peak_series(reduced, true),
                    Style::Dashed,
                )
                .with_color(0),
                Series::new(
                    format!("Fx, {red}"),
                    peak_series(reduced, false),
                    Style::Dashed,
                )
                .with_color(1),
                Series::new(
                    "paper: 68 Hz Fz and 28 Hz Fx at 30 km/h, 76 Hz at 45 km/h",
                    vec![(30.0, 68.0), (30.0, 28.0), (45.0, 76.0)],
                    Style::Markers,
                ),
            ],
        },
    )?;
    ctx.figure(
        "cleat",
        file,
        &title,
        "The largest prominent peak of each run's Fz and Fx spectra, beside the paper's peaks.",
    );
    let file = "fig18-orbit-45kmh.svg";
    let title = format!(
        "{}-{} Hz band-passed force orbit at 45 km/h (Fig. 18), {}",
        orbit_band.0, orbit_band.1, tire.name
    );
    plot::line_chart(
        &ctx.path(file),
        &Chart {
            title: title.clone(),
            x_label: "band-passed Fx (N)".into(),
            y_label: "band-passed Fz (N)".into(),
            series: orbits,
        },
    )?;
    ctx.figure("cleat", file, &title, "The band-passed Fx-Fz orbit over the passage; the paper measured counter-clockwise rotation (against the rolling direction, the wheel rolling clockwise with x right and z up).");
    Ok(())
}

/// The step-time histogram of each core (share of the steps per 0.1 us bin, up to twice the
/// p99), and its CSV (every non-empty bin).
///
/// # Errors
/// A write error.
pub fn step_histogram(ctx: &mut Context, file: &str, cores: &[CoreResult]) -> Result<()> {
    const BIN_NS: u64 = 100;
    let mut series = Vec::new();
    let mut csv = format!(
        "# ringtire demo: step time of the reduced model (f64, N = {}, M = {}), per core\ncore,bin_start_us,bin_end_us,steps\n",
        ringtire::reduced::DEFAULT_N,
        ringtire::reduced::DEFAULT_M
    );
    for c in cores {
        let total = c.steps.len().max(1) as f64;
        let top = 2 * c.steps.value_at_quantile(0.99) / BIN_NS;
        // Each recorded HDR bucket counted once, in the bin of its highest equivalent value.
        let mut bins = std::collections::BTreeMap::<u64, u64>::new();
        for v in c.steps.iter_recorded() {
            *bins.entry(v.value_iterated_to() / BIN_NS).or_default() += v.count_at_value();
        }
        let first = bins.keys().next().copied().unwrap_or(0);
        // The figure runs to twice the p99 (the tail is in the legend); the CSV holds every
        // non-empty bin up to the maximum.
        let pts: Vec<(f64, f64)> = (first..=top)
            .map(|b| {
                let n = bins.get(&b).copied().unwrap_or(0);
                (
                    ((b * BIN_NS) as f64 + 0.5 * BIN_NS as f64) / 1e3,
                    100.0 * n as f64 / total,
                )
            })
            .collect();
        for (b, n) in &bins {
            csv.push_str(&format!(
                "{},{:.1},{:.1},{n}\n",
                c.core,
                (b * BIN_NS) as f64 / 1e3,
                ((b + 1) * BIN_NS) as f64 / 1e3
            ));
        }
        series.push(Series::new(
            format!(
                "core {} ({} tires): median {:.2}, p99 {:.2}, p99.9 {:.2}, max {:.1} us",
                c.core,
                c.tires,
                c.steps.value_at_quantile(0.5) as f64 / 1e3,
                c.steps.value_at_quantile(0.99) as f64 / 1e3,
                c.steps.value_at_quantile(0.999) as f64 / 1e3,
                c.steps.max() as f64 / 1e3
            ),
            pts,
            Style::Line,
        ));
    }
    let title = "Step-time histogram of the reduced model, 4 tires at 10 kHz on 2 cores";
    plot::line_chart(
        &ctx.path(file),
        &Chart {
            title: title.into(),
            x_label: "step time per tire (us), bins of 0.1 us, up to twice the p99 of each core"
                .into(),
            y_label: "share of the steps (%)".into(),
            series,
        },
    )?;
    ctx.figure("wcet", file, title, "Every step of every tire timed (HDR histograms); the legend gives median, p99 and the largest step time of each core.");
    let name = "wcet-histogram.csv";
    crate::output_file::write_text(&ctx.path(name), &csv)?;
    ctx.csv.push(name.into());
    Ok(())
}
