//! The `ringtire` command line.

use clap::{Args, Parser, Subcommand, ValueEnum};
use ringtire::Formulation;
use ringtire::envelope::LineElement;
use ringtire::identify::Bending;
use std::path::PathBuf;

/// ringtire: a real-time in-plane ring tire model. Ring analytics and identification after
/// Dorfi (2004).
///
/// Output: with --json, stdout carries one JSON document and nothing else. Tables for humans,
/// warnings and progress go to stderr. Quantities on the command line may carry a unit
/// ("14 mm", "1.5 MN/m"); a bare number is in the SI unit named in the option's help.
#[derive(Debug, Parser)]
#[command(name = "ringtire", version, propagate_version = true)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Identify the ring coefficients from measured modes by least squares (Table 2).
    Fit(FitArgs),
    /// Eq. 3 / Eq. 10 frequencies and the Eq. 12 stiffness contributions (Figs. 5 and 6).
    Modes(ModesArgs),
    /// Rolling dispersion: both branches in the body-fixed (Eq. 2) and fixed (Eq. 8) frames (Fig. 7).
    Dispersion(DispersionArgs),
    /// The 3-DOF rigid belt in ground contact (Eq. 22): forward, or identify KFP and IW.
    RigidRing(RigidRingArgs),
    /// The simple enveloping model (Eqs. 16-19): normalised cleat-centre force against deflection.
    Envelope(EnvelopeArgs),
    /// Reproduce the paper's Tables 2 and 4 from the bundled data and check every number.
    Tables(TablesArgs),
}

/// Options every subcommand shares.
#[derive(Debug, Args)]
pub struct Common {
    /// Print one JSON document on stdout (tables still go to stderr).
    #[arg(long)]
    pub json: bool,
    /// Write the subcommand's figure to FILE (SVG).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
}

/// Ring formulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FormulationArg {
    /// Eq. 3 with Eq. 10 (reproduces Table 2).
    Paper,
    /// The follower-pressure ring of ring-model.md (what the full and reduced models use).
    Consistent,
}

impl From<FormulationArg> for Formulation {
    fn from(f: FormulationArg) -> Self {
        match f {
            FormulationArg::Paper => Formulation::Paper,
            FormulationArg::Consistent => Formulation::Consistent,
        }
    }
}

/// Treatment of the bending coefficient.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BendingArg {
    /// Fit cB with the others.
    Fit,
    /// Fix cB = 0 before the fit.
    Zero,
    /// Fit all four, then set cB = 0.
    ZeroAfter,
}

impl From<BendingArg> for Bending {
    fn from(b: BendingArg) -> Self {
        match b {
            BendingArg::Fit => Bending::Fit,
            BendingArg::Zero => Bending::Zero,
            BendingArg::ZeroAfter => Bending::ZeroAfterFit,
        }
    }
}

/// Line element of Eq. 19.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LineElementArg {
    /// ds = RL/cos^2(phi) dphi, exact for a flat footprint.
    Exact,
    /// ds = RL/cos(phi) dphi, as printed.
    Printed,
}

impl From<LineElementArg> for LineElement {
    fn from(l: LineElementArg) -> Self {
        match l {
            LineElementArg::Exact => LineElement::Exact,
            LineElementArg::Printed => LineElement::Printed,
        }
    }
}

/// `ringtire fit`.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// Modal-data file (TOML with [[mode]] tables), or bundled:NAME.
    #[arg(value_name = "MODES.toml")]
    pub modes: String,
    /// Use the torsion mode and belt modes n <= N only.
    #[arg(long, value_name = "N")]
    pub max_wave_number: Option<u32>,
    /// Treatment of cB.
    #[arg(long, value_enum, default_value_t = BendingArg::Fit)]
    pub bending: BendingArg,
    /// Ring formulation to fit; the RMS error of the other is reported too.
    #[arg(long, value_enum, default_value_t = FormulationArg::Paper)]
    pub formulation: FormulationArg,
    /// Shared options.
    #[command(flatten)]
    pub common: Common,
}

/// `ringtire modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    /// Tire file (default: the bundled P235/75R17), or bundled:NAME.
    #[arg(value_name = "TIRE.toml")]
    pub tire: Option<String>,
    /// Highest belt wave number shown.
    #[arg(long, value_name = "N", default_value_t = 8)]
    pub max_wave_number: u32,
    /// Shared options.
    #[command(flatten)]
    pub common: Common,
}

/// `ringtire dispersion`.
#[derive(Debug, Args)]
pub struct DispersionArgs {
    /// Tire file (default: the bundled P235/75R17), or bundled:NAME.
    #[arg(value_name = "TIRE.toml")]
    pub tire: Option<String>,
    /// Wheel spin rate, Hz (revolutions per second).
    #[arg(long, value_name = "F")]
    pub spin_hz: f64,
    /// Highest wave number.
    #[arg(long, value_name = "N", default_value_t = 8)]
    pub max_wave_number: u32,
    /// Wave-number step of the continuous curve in the JSON and the figure.
    #[arg(long, value_name = "DN", default_value_t = 0.05)]
    pub step: f64,
    /// Shared options.
    #[command(flatten)]
    pub common: Common,
}

/// `ringtire rigid-ring`.
#[derive(Debug, Args)]
pub struct RigidRingArgs {
    /// Tire file for mB, R, cR and cT (default: the bundled P235/75R17), or bundled:NAME.
    #[arg(long, value_name = "FILE")]
    pub tire: Option<String>,
    /// Forward: footprint fore/aft shear stiffness KFP [N/m].
    #[arg(long, visible_alias = "kfp", value_name = "N/m")]
    pub footprint_stiffness: Option<String>,
    /// Forward: wheel inertia IW [kg m^2].
    #[arg(long, visible_alias = "iw", value_name = "kg m^2")]
    pub wheel_inertia: Option<String>,
    /// Inverse: the lowest measured loaded fore/aft frequency [Hz].
    #[arg(long, value_name = "Hz")]
    pub f1: Option<String>,
    /// Inverse: the second measured loaded fore/aft frequency [Hz].
    #[arg(long, value_name = "Hz")]
    pub f2: Option<String>,
    /// Shared options.
    #[command(flatten)]
    pub common: Common,
}

/// `ringtire envelope`.
#[derive(Debug, Args)]
pub struct EnvelopeArgs {
    /// Tire file for R0 and kr (default: the bundled P235/75R17), or bundled:NAME.
    #[arg(long, value_name = "FILE")]
    pub tire: Option<String>,
    /// Unloaded radius R0 [m] (default: the tire's geometry.unloaded_radius).
    #[arg(long, value_name = "m")]
    pub unloaded_radius: Option<String>,
    /// Cleat width and height h [m].
    #[arg(long, value_name = "m", default_value = "14 mm")]
    pub cleat: String,
    /// Envelopment factor gamma.
    #[arg(long, value_name = "GAMMA", default_value_t = 0.5)]
    pub gamma: f64,
    /// Radial stiffness per unit length kr [N/m^2] (default: kR*b of the tire, Eq. 4).
    #[arg(long, value_name = "N/m^2")]
    pub kr: Option<String>,
    /// Deflections R0 - RL to tabulate, comma-separated [mm].
    #[arg(
        long,
        value_name = "MM,...",
        value_delimiter = ',',
        default_value = "2.5,5,10,20,50"
    )]
    pub deflections_mm: Vec<f64>,
    /// Line element along the footprint.
    #[arg(long, value_enum, default_value_t = LineElementArg::Exact)]
    pub line_element: LineElementArg,
    /// Shared options.
    #[command(flatten)]
    pub common: Common,
}

/// `ringtire tables`.
#[derive(Debug, Args)]
pub struct TablesArgs {
    /// Shared options.
    #[command(flatten)]
    pub common: Common,
}
