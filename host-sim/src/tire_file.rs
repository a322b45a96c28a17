//! Tire files: the physical data of one tire, in TOML with units.
//!
//! ```toml
//! [tire]
//! name = "P235/70R17"
//! source = "Dorfi 2004, Tables 3 and 4"
//!
//! [belt]
//! mass = "8.75 kg"
//! radius = "0.371 m"
//! width = "0.175 m"
//!
//! [inflation]
//! pressure = "35 psi"
//!
//! [geometry]                      # optional
//! unloaded_radius = "0.392 m"
//!
//! [ring]
//! formulation = "paper"           # or "consistent"
//! c_b = "0 (rad/s)^2"             # either the four coefficients ...
//! c_i = "29089 (rad/s)^2"
//! c_r = "339062 (rad/s)^2"
//! c_t = "78681 (rad/s)^2"
//! # identify = { bending = "zero", max_wave_number = 2 }   # ... or identify from [[mode]]
//!
//! [[mode]]                        # measured modes, as in a modal-data file
//! wave_number = 0
//! frequency_hz = 45.9
//!
//! [assumptions]                   # every value the source does not give, with its reason
//! "belt.mass" = "taken from ..."
//! ```
//!
//! Every quantity carries a unit (see [`crate::units`]). Unknown tables and fields are refused,
//! so that a misspelt key is not silently ignored. The full-model data (tread, wheel, damping)
//! join as further tables, and `[reduced] centrifugal_tension = true` gives the reduced model's
//! belt the centrifugal hoop tension that the full model's has (default: Eq. 8, without it).

use crate::error::{Error, Result};
use crate::modal_file::{self, ModeRecord, RawMode};
use crate::units::{self, Dimension};
use ringtire::identify::{Bending, Fit, FitOptions, ModeSet};
use ringtire::physical::Belt;
use ringtire::{Formulation, Ring, RingCoefficients};
use serde::Deserialize;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTire {
    tire: RawInfo,
    belt: RawBelt,
    inflation: Option<RawInflation>,
    geometry: Option<RawGeometry>,
    ring: RawRing,
    #[serde(default)]
    mode: Vec<RawMode>,
    #[serde(default)]
    assumptions: toml::Table,
    tread: Option<RawTread>,
    friction: Option<RawFriction>,
    wheel: Option<RawWheel>,
    sidewall: Option<RawSidewall>,
    reduced: Option<RawReduced>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawReduced {
    centrifugal_tension: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTread {
    thickness: Option<String>,
    width: Option<String>,
    radial_stiffness: Option<String>,
    shear_stiffness: Option<String>,
    radial_damping: Option<String>,
    shear_damping: Option<String>,
    elements_per_segment: Option<u32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFriction {
    static_coefficient: Option<f64>,
    sliding_coefficient: Option<f64>,
    sliding_velocity: Option<String>,
    reference_pressure: Option<String>,
    pressure_exponent: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWheel {
    inertia: Option<String>,
    rim_radius: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSidewall {
    radial_characteristic: Option<String>,
    radial_progression: Option<f64>,
}

/// The full-model data of a tire file, converted to SI. Each field is `None` when the file
/// does not give it; [`crate::full::FullParams::from_tire`] says which ones it needs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FullData {
    /// `belt.extension_frequency`: breathing (n = 0 extensional) frequency of the belt, Hz.
    pub extension_frequency: Option<f64>,
    /// `tread.thickness`, m (default: unloaded radius minus belt radius).
    pub tread_thickness: Option<f64>,
    /// `tread.width`, contact width, m (default: belt width).
    pub tread_width: Option<f64>,
    /// `tread.radial_stiffness`, N/m³ per unit contact area.
    pub tread_radial_stiffness: Option<f64>,
    /// `tread.shear_stiffness`, N/m³ per unit contact area.
    pub tread_shear_stiffness: Option<f64>,
    /// `tread.radial_damping`, N·s/m³ per unit contact area.
    pub tread_radial_damping: Option<f64>,
    /// `tread.shear_damping`, N·s/m³ per unit contact area.
    pub tread_shear_damping: Option<f64>,
    /// `tread.elements_per_segment`.
    pub tread_elements_per_segment: Option<u32>,
    /// `friction.static_coefficient` (at the reference pressure, no sliding).
    pub friction_static: Option<f64>,
    /// `friction.sliding_coefficient` (at high sliding speed).
    pub friction_sliding: Option<f64>,
    /// `friction.sliding_velocity`: speed of the decay from static to sliding, m/s.
    pub friction_sliding_velocity: Option<f64>,
    /// `friction.reference_pressure`, Pa.
    pub friction_reference_pressure: Option<f64>,
    /// `friction.pressure_exponent`: mu ~ (p/p_ref)^-exponent.
    pub friction_pressure_exponent: Option<f64>,
    /// `wheel.inertia`, kg·m².
    pub wheel_inertia: Option<f64>,
    /// `wheel.rim_radius`, m.
    pub rim_radius: Option<f64>,
    /// `sidewall.radial_characteristic`: `"linear"` (default) or `"progressive"`.
    pub sidewall_progressive: bool,
    /// `sidewall.radial_progression`: the progressive term's factor.
    pub sidewall_progression: Option<f64>,
}

#[derive(Debug, Deserialize)]
struct RawInfo {
    name: String,
    #[serde(flatten)]
    extra: toml::Table,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBelt {
    mass: String,
    radius: String,
    width: String,
    extension_frequency: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInflation {
    pressure: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGeometry {
    unloaded_radius: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRing {
    formulation: String,
    c_b: Option<String>,
    c_i: Option<String>,
    c_r: Option<String>,
    c_t: Option<String>,
    identify: Option<RawIdentify>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawIdentify {
    bending: Option<String>,
    max_wave_number: Option<u32>,
}

/// Where the ring coefficients of a tire file came from.
#[derive(Clone, Copy, Debug)]
pub enum RingOrigin {
    /// Written in `[ring]`.
    Given,
    /// Identified from the file's `[[mode]]` list.
    Identified(Fit),
}

/// A validated tire file.
#[derive(Clone, Debug)]
pub struct TireFile {
    /// Where it came from: a path, or `bundled:NAME`.
    pub file: String,
    /// `tire.name`.
    pub name: String,
    /// The other `[tire]` fields (size, source, ...), as text.
    pub info: Vec<(String, String)>,
    /// Belt mass and geometry.
    pub belt: Belt,
    /// Inflation pressure, Pa.
    pub pressure: Option<f64>,
    /// Unloaded outer radius, m.
    pub unloaded_radius: Option<f64>,
    /// The validated ring.
    pub ring: Ring,
    /// Where the coefficients came from.
    pub origin: RingOrigin,
    /// The measured modes, sorted by wave number (may be empty).
    pub modes: Vec<ModeRecord>,
    /// `[assumptions]`: field path and reason.
    pub assumptions: Vec<(String, String)>,
    /// The full-model tables (`[tread]`, `[friction]`, `[wheel]`, `[sidewall]`).
    pub full: FullData,
    /// `[reduced] centrifugal_tension` (default `false`): the reduced model's belt carries
    /// its centrifugal hoop tension, as the full model's does, instead of following Eq. 8
    /// (`ringtire::reduced::TireParams::centrifugal_tension`).
    pub reduced_centrifugal_tension: bool,
}

fn quantity(file: &str, field: &str, text: &str, dim: Dimension) -> Result<f64> {
    let v = units::parse(text, dim).map_err(|e| Error::field(file, field, e))?;
    if !v.is_finite() {
        return Err(Error::field(file, field, "is not a finite number"));
    }
    Ok(v)
}

fn positive(file: &str, field: &str, text: &str, dim: Dimension) -> Result<f64> {
    let v = quantity(file, field, text, dim)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(Error::field(file, field, format!("{text:?} must be > 0")))
    }
}

/// Parses a formulation name.
///
/// # Errors
/// A message listing the accepted names.
pub fn parse_formulation(s: &str) -> std::result::Result<Formulation, String> {
    match s {
        "paper" => Ok(Formulation::Paper),
        "consistent" => Ok(Formulation::Consistent),
        other => Err(format!(
            "unknown formulation {other:?}: use \"paper\" or \"consistent\""
        )),
    }
}

/// Parses a bending option name.
///
/// # Errors
/// A message listing the accepted names.
pub fn parse_bending(s: &str) -> std::result::Result<Bending, String> {
    match s {
        "fit" => Ok(Bending::Fit),
        "zero" => Ok(Bending::Zero),
        "zero-after" => Ok(Bending::ZeroAfterFit),
        other => Err(format!(
            "unknown bending option {other:?}: use \"fit\", \"zero\" or \"zero-after\""
        )),
    }
}

impl TireFile {
    /// Parses a tire file from TOML text; `file` names it in errors.
    ///
    /// # Errors
    /// [`Error::Syntax`] for bad TOML or unknown fields, [`Error::Field`] naming the field for
    /// bad values, missing units, unknown units and unphysical coefficients.
    pub fn parse(file: &str, text: &str) -> Result<Self> {
        let raw: RawTire = toml::from_str(text).map_err(|e| Error::Syntax {
            file: file.to_owned(),
            message: e.to_string(),
        })?;
        let belt = Belt::new(
            positive(file, "belt.mass", &raw.belt.mass, Dimension::Mass)?,
            positive(file, "belt.radius", &raw.belt.radius, Dimension::Length)?,
            positive(file, "belt.width", &raw.belt.width, Dimension::Length)?,
        )
        .map_err(|e| Error::field(file, "belt", e))?;
        let pressure = raw
            .inflation
            .as_ref()
            .map(|i| positive(file, "inflation.pressure", &i.pressure, Dimension::Pressure))
            .transpose()?;
        let unloaded_radius = raw
            .geometry
            .as_ref()
            .and_then(|g| g.unloaded_radius.as_deref())
            .map(|t| positive(file, "geometry.unloaded_radius", t, Dimension::Length))
            .transpose()?;
        if let Some(r0) = unloaded_radius
            && r0 <= belt.radius
        {
            return Err(Error::field(
                file,
                "geometry.unloaded_radius",
                format!(
                    "{r0} m must exceed the belt radius {} m (the tread lies outside the belt)",
                    belt.radius
                ),
            ));
        }
        let formulation = parse_formulation(&raw.ring.formulation)
            .map_err(|e| Error::field(file, "ring.formulation", e))?;
        let modes = modal_file::validate_modes(file, "mode", &raw.mode)?;
        let set = modal_file::mode_set(file, "mode", &modes)?;
        let mut modes = modes;
        modes.sort_by_key(|m| m.wave_number);
        let (coefficients, origin) = ring_coefficients(file, &raw.ring, formulation, &set)?;
        let ring = Ring::new(coefficients, formulation).map_err(|e| {
            let field = match e {
                ringtire::RingError::NotFinite(c) | ringtire::RingError::OutOfRange(c, _) => {
                    c.field()
                }
            };
            Error::field(file, format!("ring.{field}"), e)
        })?;
        let info = raw
            .tire
            .extra
            .iter()
            .map(|(k, v)| (k.clone(), modal_file::display_value(v)))
            .collect();
        let assumptions = raw
            .assumptions
            .iter()
            .map(|(k, v)| (k.clone(), modal_file::display_value(v)))
            .collect();
        let full = full_data(file, &raw)?;
        let reduced_centrifugal_tension = raw
            .reduced
            .as_ref()
            .and_then(|r| r.centrifugal_tension)
            .unwrap_or(false);
        Ok(Self {
            file: file.to_owned(),
            name: raw.tire.name,
            info,
            belt,
            pressure,
            unloaded_radius,
            ring,
            origin,
            modes,
            assumptions,
            full,
            reduced_centrifugal_tension,
        })
    }

    /// Reads and parses a tire file, or a bundled one (see [`crate::bundled`]).
    ///
    /// # Errors
    /// As [`Self::parse`], plus [`Error::Read`].
    pub fn load(path: &str) -> Result<Self> {
        let (name, text) = crate::bundled::read(path)?;
        Self::parse(&name, &text)
    }

    /// Loads `path`, or the bundled default tire when `None`.
    ///
    /// # Errors
    /// As [`Self::load`].
    pub fn load_or_default(path: Option<&str>) -> Result<Self> {
        Self::load(path.unwrap_or(crate::bundled::DEFAULT_TIRE))
    }

    /// The validated modes of the file, for identification.
    ///
    /// # Errors
    /// As for the file's `[[mode]]` list (already checked once by [`Self::parse`]).
    pub fn mode_set(&self) -> Result<ModeSet> {
        modal_file::mode_set(&self.file, "mode", &self.modes)
    }
}

fn ring_coefficients(
    file: &str,
    raw: &RawRing,
    formulation: Formulation,
    set: &ModeSet,
) -> Result<(RingCoefficients, RingOrigin)> {
    let given = [&raw.c_b, &raw.c_i, &raw.c_r, &raw.c_t];
    let any_given = given.iter().any(|c| c.is_some());
    match (&raw.identify, any_given) {
        (Some(_), true) => Err(Error::field(
            file,
            "ring",
            "give either the coefficients c_b, c_i, c_r, c_t or `identify` with [[mode]] data, \
             not both",
        )),
        (None, false) => Err(Error::field(
            file,
            "ring",
            "no ring data: give c_b, c_i, c_r and c_t, or `identify = { bending = \"zero\" }` \
             with [[mode]] tables",
        )),
        (None, true) => {
            let names = ["c_b", "c_i", "c_r", "c_t"];
            let mut c = [0.0; 4];
            for ((slot, text), name) in c.iter_mut().zip(given).zip(names) {
                let field = format!("ring.{name}");
                let text = text.as_deref().ok_or_else(|| {
                    Error::field(file, &field, "missing: give all four coefficients")
                })?;
                *slot = quantity(file, &field, text, Dimension::RingCoefficient)?;
            }
            Ok((RingCoefficients::from_array(c), RingOrigin::Given))
        }
        (Some(id), false) => {
            let bending = id
                .bending
                .as_deref()
                .map(parse_bending)
                .transpose()
                .map_err(|e| Error::field(file, "ring.identify.bending", e))?
                .unwrap_or(Bending::Zero);
            let fit = set
                .fit(FitOptions {
                    formulation,
                    bending,
                    max_wave_number: id.max_wave_number,
                })
                .map_err(|e| Error::field(file, "ring.identify", e))?;
            Ok((fit.coefficients, RingOrigin::Identified(fit)))
        }
    }
}

fn opt_positive(
    file: &str,
    field: &str,
    text: Option<&String>,
    dim: Dimension,
) -> Result<Option<f64>> {
    text.map(|t| positive(file, field, t, dim)).transpose()
}

fn opt_non_negative(
    file: &str,
    field: &str,
    text: Option<&String>,
    dim: Dimension,
) -> Result<Option<f64>> {
    text.map(|t| {
        let v = quantity(file, field, t, dim)?;
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(Error::field(file, field, format!("{t:?} must be >= 0")))
        }
    })
    .transpose()
}

fn ratio_in(file: &str, field: &str, v: Option<f64>, lo: f64, hi: f64) -> Result<Option<f64>> {
    match v {
        Some(x) if !(x.is_finite() && x >= lo && x <= hi) => Err(Error::field(
            file,
            field,
            format!("{x} must be in [{lo}, {hi}]"),
        )),
        other => Ok(other),
    }
}

fn full_data(file: &str, raw: &RawTire) -> Result<FullData> {
    use Dimension as D;
    let mut d = FullData {
        extension_frequency: opt_positive(
            file,
            "belt.extension_frequency",
            raw.belt.extension_frequency.as_ref(),
            D::Frequency,
        )?,
        ..FullData::default()
    };
    if let Some(t) = &raw.tread {
        d.tread_thickness = opt_positive(file, "tread.thickness", t.thickness.as_ref(), D::Length)?;
        d.tread_width = opt_positive(file, "tread.width", t.width.as_ref(), D::Length)?;
        d.tread_radial_stiffness = opt_positive(
            file,
            "tread.radial_stiffness",
            t.radial_stiffness.as_ref(),
            D::StiffnessPerArea,
        )?;
        d.tread_shear_stiffness = opt_positive(
            file,
            "tread.shear_stiffness",
            t.shear_stiffness.as_ref(),
            D::StiffnessPerArea,
        )?;
        d.tread_radial_damping = opt_non_negative(
            file,
            "tread.radial_damping",
            t.radial_damping.as_ref(),
            D::DampingPerArea,
        )?;
        d.tread_shear_damping = opt_non_negative(
            file,
            "tread.shear_damping",
            t.shear_damping.as_ref(),
            D::DampingPerArea,
        )?;
        if let Some(k) = t.elements_per_segment
            && !(1..=16).contains(&k)
        {
            return Err(Error::field(
                file,
                "tread.elements_per_segment",
                format!("{k} must be in 1..=16"),
            ));
        }
        d.tread_elements_per_segment = t.elements_per_segment;
    }
    if let Some(f) = &raw.friction {
        d.friction_static = ratio_in(
            file,
            "friction.static_coefficient",
            f.static_coefficient,
            0.0,
            5.0,
        )?;
        d.friction_sliding = ratio_in(
            file,
            "friction.sliding_coefficient",
            f.sliding_coefficient,
            0.0,
            5.0,
        )?;
        d.friction_sliding_velocity = opt_positive(
            file,
            "friction.sliding_velocity",
            f.sliding_velocity.as_ref(),
            D::Velocity,
        )?;
        d.friction_reference_pressure = opt_positive(
            file,
            "friction.reference_pressure",
            f.reference_pressure.as_ref(),
            D::Pressure,
        )?;
        d.friction_pressure_exponent = ratio_in(
            file,
            "friction.pressure_exponent",
            f.pressure_exponent,
            0.0,
            1.0,
        )?;
    }
    if let Some(w) = &raw.wheel {
        d.wheel_inertia = opt_positive(file, "wheel.inertia", w.inertia.as_ref(), D::Inertia)?;
        d.rim_radius = opt_positive(file, "wheel.rim_radius", w.rim_radius.as_ref(), D::Length)?;
    }
    if let Some(s) = &raw.sidewall {
        d.sidewall_progressive = match s.radial_characteristic.as_deref() {
            None | Some("linear") => false,
            Some("progressive") => true,
            Some(other) => {
                return Err(Error::field(
                    file,
                    "sidewall.radial_characteristic",
                    format!("unknown characteristic {other:?}: use \"linear\" or \"progressive\""),
                ));
            }
        };
        d.sidewall_progression = ratio_in(
            file,
            "sidewall.radial_progression",
            s.radial_progression,
            0.0,
            100.0,
        )?;
    }
    Ok(d)
}
