//! The `ringtire` command line.
//!
//! The doc comments of the arguments are clap's `--help` text, which names each option's unit in
//! brackets (`[m]`, `[Hz]`); rustdoc would read those as links.
#![allow(rustdoc::broken_intra_doc_links)]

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
    /// Modal rig: fixed spindle, unloaded; torsion, translation and n = 2..8 against Eq. 3 / Eq. 8.
    Modal(ModalArgs),
    /// Static rig: vertical load against deflection, vertical stiffness and contact length.
    Static(StaticArgs),
    /// Quasistatic cleat envelopment (SAE J2731 style) at several preloads (Figs. 10 and 11).
    Envelop(EnvelopArgs),
    /// Dynamic cleat test (SAE J2730 style): spindle forces and spectra over a cleat (Figs. 13-18).
    Cleat(CleatArgs),
    /// Export the reduced model's precomputed coefficients for firmware (Rust source, binary blob).
    Export(crate::commands::export::ExportArgs),
    /// Run the reduced and the full model on the same rigs and report their agreement.
    Compare(CompareArgs),
    /// Worst-case step time of the reduced model on 2 cores, as a HIL rig runs it.
    Wcet(WcetArgs),
    /// The reduced model's whole discrete system linearised, standing and rolling: its
    /// eigenvalues and spectral radius at a size and rate.
    Stability(StabilityArgs),
    /// The firmware's QEMU replay: export the cleat scenario's input frames, check its outputs.
    Replay(crate::commands::replay::ReplayArgs),
    /// The validation report: every stage on the bundled tire, figures, CSV, checks table.
    ///
    /// Runs the identification (Table 2), the modal rig, static load, quasistatic envelopment,
    /// the cleat runs with waterfall and orbit, `compare` and a short `wcet`, and writes
    /// `report.html` (self-contained), every figure as SVG, every time history as CSV,
    /// `summary.json` and `checks.md` to --out.
    ///
    /// Exit status: 0 when every stage ran (failed checks are reported in the table and in
    /// summary.json, not in the exit status); 1 when a stage failed to run (the report is still
    /// written, with that stage marked failed and its error); with --strict, 2 when every stage
    /// ran but a check failed.
    Demo(DemoArgs),
}

/// `ringtire demo` (see [`Command::Demo`]).
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    /// A reduced version (fewer speeds, preloads and sizes, shorter runs) in under a minute.
    #[arg(long)]
    pub quick: bool,
    /// Exit with status 2 when a check fails (and every stage ran).
    #[arg(long)]
    pub strict: bool,
    /// Tire file (default: the bundled P235/75R17), or bundled:NAME.
    #[arg(long, value_name = "FILE")]
    pub tire: Option<String>,
    /// Measured modes for the Table 2 identification (default: the paper's Table 1,
    /// bundled:modes/p235-70r17-exp).
    #[arg(long, value_name = "FILE")]
    pub modes: Option<String>,
    /// FE modes for the last row of Table 2 (default: bundled:modes/p235-70r17-fe).
    #[arg(long, value_name = "FILE")]
    pub fe_modes: Option<String>,
}

/// `ringtire wcet`.
#[derive(Debug, Args)]
pub struct WcetArgs {
    /// Tire file (default: the bundled P235/75R17), or bundled:NAME.
    #[arg(long, value_name = "FILE")]
    pub tire: Option<String>,
    /// Tire instances, split over the 2 cores.
    #[arg(long, value_name = "N", default_value_t = 4)]
    pub tires: usize,
    /// Step rate [Hz].
    #[arg(long, value_name = "HZ", default_value_t = 10_000.0)]
    pub rate_hz: f64,
    /// Ring modes N of the reduced model (a supported size with --elements).
    #[arg(long, value_name = "N", default_value_t = ringtire::reduced::DEFAULT_N)]
    pub modes: usize,
    /// Contact elements M of the reduced model.
    #[arg(long, value_name = "M", default_value_t = ringtire::reduced::DEFAULT_M)]
    pub elements: usize,
    /// Length of the run [s] (ignored with --steps).
    #[arg(long, value_name = "S", default_value_t = 10.0)]
    pub seconds: f64,
    /// Steps per tire (periods), for long soaks.
    #[arg(long, value_name = "N")]
    pub steps: Option<u64>,
    /// A memory-streaming background load on both cores.
    #[arg(long)]
    pub load: bool,
    /// Evict the caches between periods (cold-cache bound; overruns are then not counted).
    #[arg(long)]
    pub cold: bool,
    /// Print one JSON document on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write the step-time percentile plot (from the HDR histograms) to FILE (SVG).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
}

/// `ringtire stability`.
#[derive(Debug, Args)]
pub struct StabilityArgs {
    /// Tire file (default: the bundled P235/75R17), or bundled:NAME.
    #[arg(long, value_name = "FILE")]
    pub tire: Option<String>,
    /// Step rate [Hz] (default: the least rate the constructor accepts for this tire and size).
    #[arg(long, value_name = "HZ")]
    pub rate_hz: Option<f64>,
    /// Ring modes N of the reduced model (a supported size with --elements).
    #[arg(long, value_name = "N", default_value_t = ringtire::reduced::DEFAULT_N)]
    pub modes: usize,
    /// Contact elements M of the reduced model.
    #[arg(long, value_name = "M", default_value_t = ringtire::reduced::DEFAULT_M)]
    pub elements: usize,
    /// Spindle below the unloaded radius [m], standing and rolling, comma-separated.
    #[arg(
        long,
        value_name = "D,...",
        value_delimiter = ',',
        default_value = "0.0145,0.028"
    )]
    pub deflection: Vec<String>,
    /// Rolling speeds [km/h], comma-separated; the rolling map is taken at the first deflection.
    #[arg(
        long,
        value_name = "KMH,...",
        value_delimiter = ',',
        default_value = "30,150"
    )]
    pub speeds_kmh: Vec<f64>,
    /// Print one JSON document on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `ringtire compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Tire file (default: the bundled P235/75R17), or bundled:NAME.
    #[arg(long, value_name = "FILE")]
    pub tire: Option<String>,
    /// Reduced-model sizes N:M to compare, comma-separated (default: all supported).
    #[arg(long, value_name = "N:M,...", value_delimiter = ',')]
    pub sizes: Vec<String>,
    /// Cleat speeds [km/h].
    #[arg(
        long,
        value_name = "KMH,...",
        value_delimiter = ',',
        default_values_t = crate::rigs::compare::SPEEDS_KMH
    )]
    pub speeds: Vec<f64>,
    /// Belt segments of the full-model reference (its cleat-force excursions converge from
    /// about 256; its rigs default to 128).
    #[arg(long, value_name = "N", default_value_t = crate::rigs::compare::REFERENCE_SEGMENTS)]
    pub segments: usize,
    /// Drum radius of the cleat runs [m]; default: a flat road (the static and envelopment
    /// rigs run on the flat road either way).
    #[arg(long, value_name = "R")]
    pub drum_radius: Option<String>,
    /// Step rate of the reduced model [Hz], for every size (each must accept it).
    #[arg(long, value_name = "HZ", default_value_t = 10_000.0)]
    pub rate_hz: f64,
    /// Print one JSON document on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Which tire model runs a rig.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    /// The full nonlinear flexible-belt model.
    Full,
    /// The real-time reduced model (ring modes plus footprint contact), f64.
    Reduced,
}

/// Options every rig shares.
#[derive(Debug, Args)]
pub struct RigCommon {
    /// Tire file (default: the bundled P235/75R17), or bundled:NAME.
    #[arg(long, value_name = "FILE")]
    pub tire: Option<String>,
    /// Tire model.
    #[arg(long, value_enum, default_value_t = ModelArg::Full)]
    pub model: ModelArg,
    /// Belt segments of the full model.
    #[arg(long, value_name = "N", default_value_t = crate::full::params::DEFAULT_SEGMENTS)]
    pub segments: usize,
    /// Ring modes N of the reduced model (with --model reduced).
    #[arg(long, value_name = "N", default_value_t = ringtire::reduced::DEFAULT_N)]
    pub modes: usize,
    /// Contact elements M of the reduced model (with --model reduced).
    #[arg(long, value_name = "M", default_value_t = ringtire::reduced::DEFAULT_M)]
    pub elements: usize,
    /// Step rate of the reduced model [Hz] (with --model reduced).
    #[arg(long, value_name = "HZ", default_value_t = 10_000.0)]
    pub rate_hz: f64,
    /// Half-angle of the reduced model's footprint window [rad]: its M contact elements are
    /// spread over it, under the spindle (with --model reduced). A contact that reaches its
    /// ends is warned of.
    #[arg(long, value_name = "RAD", default_value_t = crate::reduced_host::FOOTPRINT_HALF_ANGLE)]
    pub window_half_angle: f64,
    /// Time step [s], e.g. "10 us" (default: 10 us, or 80 % of the stability limit if smaller).
    #[arg(long, value_name = "S")]
    pub dt: Option<String>,
    /// Write the time histories to FILE (CSV: time_s, fx_n, fz_n, my_nm, then rig columns).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Shared output options.
    #[command(flatten)]
    pub common: Common,
}

/// `ringtire modal`.
#[derive(Debug, Args)]
pub struct ModalArgs {
    /// Spin rate [Hz]; 0 for the non-rotating modes (linearised eigenanalysis). Rotating
    /// modes come from an impulse response in the fixed frame.
    #[arg(long, value_name = "F", default_value_t = 0.0)]
    pub spin_hz: f64,
    /// Highest wave number reported.
    #[arg(long, value_name = "N", default_value_t = 8)]
    pub max_wave_number: u32,
    /// Length of the impulse response for the rotating case [s].
    #[arg(long, value_name = "S", default_value_t = 2.0)]
    pub duration: f64,
    /// Shared rig options.
    #[command(flatten)]
    pub rig: RigCommon,
}

/// `ringtire static`.
#[derive(Debug, Args)]
pub struct StaticArgs {
    /// Largest vertical load of the sweep [N].
    #[arg(long, value_name = "N", default_value_t = 10_000.0)]
    pub max_load: f64,
    /// Deflection step of the sweep [m], e.g. "2 mm".
    #[arg(long, value_name = "M", default_value = "2 mm")]
    pub step: String,
    /// Load at which the vertical stiffness and contact length are reported [N].
    #[arg(long, value_name = "N", default_value_t = 4450.0)]
    pub preload: f64,
    /// Also settle the preload under force control (a free spindle carrying the load) and
    /// report its deflection beside the displacement-controlled one.
    #[arg(long)]
    pub force_control: bool,
    /// Shared rig options.
    #[command(flatten)]
    pub rig: RigCommon,
}

/// `ringtire envelop`.
#[derive(Debug, Args)]
pub struct EnvelopArgs {
    /// Preloads [N], comma-separated, set under displacement control.
    #[arg(
        long,
        value_name = "N,...",
        value_delimiter = ',',
        default_value = "2670,4450,6230,8010,9790"
    )]
    pub preloads: Vec<f64>,
    /// Square cleat: height and width [m].
    #[arg(long, value_name = "M", default_value = "14 mm")]
    pub cleat: String,
    /// Rolling speed [m/s] (slow: quasistatic).
    #[arg(long, value_name = "M/S", default_value_t = 0.5)]
    pub speed: f64,
    /// Shared rig options.
    #[command(flatten)]
    pub rig: RigCommon,
}

/// Cleat profile of the dynamic test.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum CleatProfileArg {
    /// Semicircle of radius --cleat-size.
    Semicircular,
    /// Square of side --cleat-size.
    Rectangular,
    /// Trapezoid of height --cleat-size, with --top-width and --bottom-width.
    Trapezoidal,
}

/// `ringtire cleat`.
#[derive(Debug, Args)]
pub struct CleatArgs {
    /// Rolling speed [km/h].
    #[arg(long, value_name = "KMH", default_value_t = 30.0)]
    pub speed_kmh: f64,
    /// Speed sweep START:END:STEP [km/h] for the waterfall (Fig. 17).
    #[arg(long, value_name = "A:B:S")]
    pub sweep: Option<String>,
    /// Band-passed Fx-Fz orbit LOW:HIGH [Hz] (Fig. 18) and its direction of rotation.
    #[arg(long, value_name = "LO:HI")]
    pub orbit: Option<String>,
    /// Preload that sets the fixed spindle height [N].
    #[arg(long, value_name = "N", default_value_t = 4450.0)]
    pub preload: f64,
    /// Cleat profile.
    #[arg(long, value_enum, default_value_t = CleatProfileArg::Semicircular)]
    pub profile: CleatProfileArg,
    /// Cleat size: radius of the semicircle or side of the square [m].
    #[arg(long, value_name = "M", default_value = "10 mm")]
    pub cleat_size: String,
    /// Top width of a trapezoidal cleat [m].
    #[arg(long, value_name = "M", default_value = "20 mm")]
    pub top_width: String,
    /// Bottom width of a trapezoidal cleat [m].
    #[arg(long, value_name = "M", default_value = "40 mm")]
    pub bottom_width: String,
    /// Sampled cleat profile from a CSV file with columns s_m,h_m (overrides --profile).
    #[arg(long, value_name = "FILE")]
    pub cleat_csv: Option<PathBuf>,
    /// Drum radius [m]; default: a flat road.
    #[arg(long, value_name = "M")]
    pub drum_radius: Option<String>,
    /// Shared rig options.
    #[command(flatten)]
    pub rig: RigCommon,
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
