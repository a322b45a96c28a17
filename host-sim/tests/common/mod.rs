//! What the demo tests share: the figures the issue asks for.

/// The figures the issue asks for, by file name.
pub const FIGURES: [&str; 15] = [
    "fig03-identification.svg",
    "fig04-modes.svg",
    "fig06-contributions.svg",
    "fig07-dispersion.svg",
    "fig-static.svg",
    "fig10-envelopment-force.svg",
    "fig11-envelopment-ratio.svg",
    "fig13-cleat-fz-30kmh.svg",
    "fig14-cleat-fx-30kmh.svg",
    "fig13-spectra-30kmh.svg",
    "fig17-waterfall-full.svg",
    "fig17-waterfall-reduced.svg",
    "fig17-peaks.svg",
    "fig18-orbit-45kmh.svg",
    "fig-step-time-histogram.svg",
];
