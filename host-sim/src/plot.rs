//! SVG figures: titled, with axis labels carrying units and a legend.
//!
//! Figures are rendered to memory and written whole (temporary name, then rename), so a failed
//! run never leaves half a file.

use crate::error::{Error, Result};
use plotters::prelude::*;
use std::path::Path;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// A solid line.
    Line,
    /// A dashed line.
    Dashed,
    /// Markers only (measurements).
    Markers,
    /// A line with markers.
    LineMarkers,
}

/// One named series of `(x, y)` points.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// Points; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// Drawing style.
    pub style: Style,
    /// Index into the palette; `None`: the series' position in the chart.
    pub color: Option<usize>,
}

impl Series {
    /// A series.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Self {
        Self {
            name: name.into(),
            points,
            style,
            color: None,
        }
    }

    /// The same series drawn in palette colour `index` (e.g. to pair a solid and a dashed
    /// series of the same case).
    #[must_use]
    pub fn with_color(mut self, index: usize) -> Self {
        self.color = Some(index);
        self
    }
}

/// An x-y chart.
#[derive(Clone, Debug)]
pub struct Chart {
    /// Title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Series, drawn in order.
    pub series: Vec<Series>,
}

const WIDTH: u32 = 900;
const HEIGHT: u32 = 600;

fn color(i: usize) -> RGBColor {
    const PALETTE: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(23, 190, 207),
    ];
    PALETTE[i % PALETTE.len()]
}

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
    (lo - 0.05 * span, hi + 0.05 * span)
}

fn draw_err(e: impl std::fmt::Display) -> Error {
    Error::Model(format!("plot: {e}"))
}

/// The legend every figure carries: upper left, on a light background.
fn draw_legend<'a, DB, CT>(c: &mut ChartContext<'a, DB, CT>) -> Result<()>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate,
{
    c.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(draw_err)
}

fn check_svg(path: &Path) -> Result<()> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("svg") => Ok(()),
        _ => Err(Error::option(
            "--plot",
            format!(
                "{}: figures are written as SVG: name the file *.svg",
                path.display()
            ),
        )),
    }
}

/// Renders an x-y chart to an SVG file.
///
/// # Errors
/// A path that is not `*.svg`, or a write error.
pub fn line_chart(path: &Path, chart: &Chart) -> Result<()> {
    check_svg(path)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let xs = bounds(
            chart
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0)),
        );
        let ys = bounds(
            chart
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1)),
        );
        let mut c = ChartBuilder::on(&root)
            .caption(&chart.title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d(xs.0..xs.1, ys.0..ys.1)
            .map_err(draw_err)?;
        c.configure_mesh()
            .x_desc(&chart.x_label)
            .y_desc(&chart.y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(draw_err)?;
        for (i, s) in chart.series.iter().enumerate() {
            let col = color(s.color.unwrap_or(i));
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            let legend_col = col;
            match s.style {
                Style::Line | Style::LineMarkers => {
                    c.draw_series(LineSeries::new(pts.clone(), col.stroke_width(2)))
                        .map_err(draw_err)?
                        .label(&s.name)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], legend_col.stroke_width(2))
                        });
                    if s.style == Style::LineMarkers {
                        c.draw_series(pts.iter().map(|&p| Circle::new(p, 3, col.filled())))
                            .map_err(draw_err)?;
                    }
                }
                Style::Dashed => {
                    c.draw_series(DashedLineSeries::new(pts, 8, 5, col.stroke_width(2)))
                        .map_err(draw_err)?
                        .label(&s.name)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], legend_col.stroke_width(2))
                        });
                }
                Style::Markers => {
                    c.draw_series(pts.iter().map(|&p| Cross::new(p, 6, col.stroke_width(2))))
                        .map_err(draw_err)?
                        .label(&s.name)
                        .legend(move |(x, y)| {
                            Cross::new((x + 10, y), 5, legend_col.stroke_width(2))
                        });
                }
            }
        }
        draw_legend(&mut c)?;
        root.present().map_err(draw_err)?;
    }
    crate::output_file::write_text(path, &svg)
}

/// A grouped bar chart: one group of bars per category, one bar per named component.
#[derive(Clone, Debug)]
pub struct BarChart {
    /// Title.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Category names, along x.
    pub categories: Vec<String>,
    /// Components: name and one value per category.
    pub components: Vec<(String, Vec<f64>)>,
}

/// Renders a grouped bar chart to an SVG file.
///
/// # Errors
/// A path that is not `*.svg`, or a write error.
pub fn bar_chart(path: &Path, chart: &BarChart) -> Result<()> {
    check_svg(path)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let ncat = chart.categories.len().max(1);
        let ncomp = chart.components.len().max(1);
        let values = || {
            chart
                .components
                .iter()
                .flat_map(|(_, v)| v.iter().copied())
                .filter(|v| v.is_finite())
        };
        let ymax = values().fold(0.0_f64, f64::max) * 1.15;
        let ymin = values().fold(0.0_f64, f64::min) * 1.15;
        let ymax = if ymax > ymin { ymax } else { ymin + 1.0 };
        let mut c = ChartBuilder::on(&root)
            .caption(&chart.title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d(0.0..ncat as f64, ymin..ymax)
            .map_err(draw_err)?;
        let cats = chart.categories.clone();
        c.configure_mesh()
            .disable_x_mesh()
            .x_labels(ncat * 2 + 1)
            .x_label_formatter(&|x| {
                let i = x.floor();
                if (x - i - 0.5).abs() < 0.26 && i >= 0.0 {
                    cats.get(i as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .x_desc(&chart.x_label)
            .y_desc(&chart.y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(draw_err)?;
        let width = 0.8 / ncomp as f64;
        for (k, (name, values)) in chart.components.iter().enumerate() {
            let col = color(k);
            c.draw_series(
                values
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| v.is_finite())
                    .map(|(i, &v)| {
                        let x0 = i as f64 + 0.1 + k as f64 * width;
                        Rectangle::new([(x0, 0.0), (x0 + width * 0.9, v)], col.filled())
                    }),
            )
            .map_err(draw_err)?
            .label(name)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], col.filled()));
        }
        draw_legend(&mut c)?;
        root.present().map_err(draw_err)?;
    }
    crate::output_file::write_text(path, &svg)
}
