//! Modal-data files: measured fixed-spindle modes, in TOML.
//!
//! ```toml
//! tire = "P235/70R17"                       # any other top-level fields are kept and shown
//! source = "Dorfi 2004, Table 1"
//!
//! [[mode]]
//! wave_number = 0                           # 0 is the torsion mode
//! frequency_hz = 45.9
//! damping_ratio = 0.03                      # optional, dimensionless (0.03 = 3 %)
//! label = "torsion"                         # optional
//! ```

use crate::error::{Error, Result};
use ringtire::identify::{MeasuredMode, ModeError, ModeSet};
use serde::Deserialize;

/// One `[[mode]]` table as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMode {
    wave_number: i64,
    frequency_hz: f64,
    damping_ratio: Option<f64>,
    label: Option<String>,
}

#[derive(Debug, Deserialize)]
struct RawModalFile {
    #[serde(default)]
    mode: Vec<RawMode>,
    #[serde(flatten)]
    extra: toml::Table,
}

/// One validated mode record.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeRecord {
    /// Wave number; 0 is torsion.
    pub wave_number: u32,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Modal damping ratio, if given (0.03 = 3 %).
    pub damping_ratio: Option<f64>,
    /// Label, if given.
    pub label: Option<String>,
}

/// A validated modal-data file.
#[derive(Clone, Debug)]
pub struct ModalData {
    /// Where it came from: a path, or `bundled:NAME`.
    pub file: String,
    /// The modes, sorted by wave number.
    pub modes: Vec<ModeRecord>,
    /// The other top-level fields (tire size, source, ...), as `key = value` text.
    pub info: Vec<(String, String)>,
    set: ModeSet,
}

impl ModalData {
    /// The validated mode set for identification.
    #[must_use]
    pub fn mode_set(&self) -> &ModeSet {
        &self.set
    }

    /// Parses modal data from TOML text; `file` names it in errors.
    ///
    /// # Errors
    /// [`Error::Syntax`] for bad TOML, [`Error::Field`] naming `mode[i].<field>` for bad values.
    pub fn parse(file: &str, text: &str) -> Result<Self> {
        let raw: RawModalFile = toml::from_str(text).map_err(|e| Error::Syntax {
            file: file.to_owned(),
            message: e.to_string(),
        })?;
        let modes = validate_modes(file, "mode", &raw.mode)?;
        let info = raw
            .extra
            .iter()
            .map(|(k, v)| (k.clone(), display_value(v)))
            .collect();
        let set = mode_set(file, "mode", &modes)?;
        let mut modes = modes;
        modes.sort_by_key(|m| m.wave_number);
        Ok(Self {
            file: file.to_owned(),
            modes,
            info,
            set,
        })
    }

    /// Reads and parses a modal-data file, or a bundled one (see [`crate::bundled`]).
    ///
    /// # Errors
    /// As [`Self::parse`], plus [`Error::Read`].
    pub fn load(path: &str) -> Result<Self> {
        let (name, text) = crate::bundled::read(path)?;
        Self::parse(&name, &text)
    }
}

/// Shows a TOML value without quotes around plain strings.
pub(crate) fn display_value(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Validates `[[mode]]` tables: the wave number is a non-negative integer, the damping ratio in
/// `[0, 1)`. Frequencies are checked by [`ModeSet::new`] in [`mode_set`].
pub(crate) fn validate_modes(file: &str, table: &str, raw: &[RawMode]) -> Result<Vec<ModeRecord>> {
    let mut out = Vec::with_capacity(raw.len());
    for (i, m) in raw.iter().enumerate() {
        let wave_number = u32::try_from(m.wave_number).map_err(|_| {
            Error::field(
                file,
                format!("{table}[{i}].wave_number"),
                format!(
                    "{} must be an integer >= 0 (0 is the torsion mode)",
                    m.wave_number
                ),
            )
        })?;
        if let Some(d) = m.damping_ratio
            && !(d.is_finite() && (0.0..1.0).contains(&d))
        {
            return Err(Error::field(
                file,
                format!("{table}[{i}].damping_ratio"),
                format!("{d} must be in [0, 1) (0.03 means 3 %)"),
            ));
        }
        out.push(ModeRecord {
            wave_number,
            frequency_hz: m.frequency_hz,
            damping_ratio: m.damping_ratio,
            label: m.label.clone(),
        });
    }
    Ok(out)
}

/// Builds the core's [`ModeSet`], mapping its errors to the file's field names.
pub(crate) fn mode_set(file: &str, table: &str, modes: &[ModeRecord]) -> Result<ModeSet> {
    let measured: Vec<MeasuredMode> = modes
        .iter()
        .map(|m| MeasuredMode {
            wave_number: m.wave_number,
            frequency_hz: m.frequency_hz,
        })
        .collect();
    ModeSet::new(&measured).map_err(|e| {
        let field = match e {
            ModeError::TooManyModes { .. } => table.to_owned(),
            ModeError::NonFiniteFrequency { index }
            | ModeError::NonPositiveFrequency { index, .. } => {
                format!("{table}[{index}].frequency_hz")
            }
            ModeError::DuplicateWaveNumber { .. } => format!("{table}.wave_number"),
        };
        Error::field(file, field, e)
    })
}
