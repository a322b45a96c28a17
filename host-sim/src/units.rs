//! Physical quantities written with units in tire files and on the command line.
//!
//! A quantity is a number followed by a unit, `"8.75 kg"`, `"35 psi"`, `"29089 (rad/s)^2"`.
//! Each field has one [`Dimension`]; the unit must belong to it. Values are converted to SI.

use std::fmt;

/// The dimension a field expects.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dimension {
    /// kg.
    Mass,
    /// m.
    Length,
    /// Pa.
    Pressure,
    /// Hz (a cyclic frequency).
    Frequency,
    /// (rad/s)², ring coefficients.
    RingCoefficient,
    /// N/m³, sidewall bedding stiffness per unit belt area.
    StiffnessPerArea,
    /// N/m², stiffness per unit circumferential length.
    StiffnessPerLength,
    /// N/m, a spring.
    Stiffness,
    /// kg·m².
    Inertia,
    /// N.
    Force,
    /// N·s/m³, damping per unit contact area.
    DampingPerArea,
    /// m/s.
    Velocity,
    /// s.
    Time,
    /// Dimensionless (ratios, `%`).
    Ratio,
}

impl Dimension {
    /// The SI unit, as written in messages.
    #[must_use]
    pub const fn si(self) -> &'static str {
        match self {
            Dimension::Mass => "kg",
            Dimension::Length => "m",
            Dimension::Pressure => "Pa",
            Dimension::Frequency => "Hz",
            Dimension::RingCoefficient => "(rad/s)^2",
            Dimension::StiffnessPerArea => "N/m^3",
            Dimension::StiffnessPerLength => "N/m^2",
            Dimension::Stiffness => "N/m",
            Dimension::Inertia => "kg m^2",
            Dimension::Force => "N",
            Dimension::DampingPerArea => "N s/m^3",
            Dimension::Velocity => "m/s",
            Dimension::Time => "s",
            Dimension::Ratio => "1",
        }
    }

    /// Units accepted for this dimension and their factor to SI.
    fn units(self) -> &'static [(&'static str, f64)] {
        const PSI: f64 = 6_894.757_293_168_361;
        const TWO_PI: f64 = 2.0 * std::f64::consts::PI;
        match self {
            Dimension::Mass => &[("kg", 1.0), ("g", 1e-3), ("lb", 0.453_592_37)],
            Dimension::Length => &[("m", 1.0), ("cm", 1e-2), ("mm", 1e-3), ("in", 0.0254)],
            Dimension::Pressure => &[
                ("Pa", 1.0),
                ("kPa", 1e3),
                ("MPa", 1e6),
                ("bar", 1e5),
                ("psi", PSI),
            ],
            Dimension::Frequency => &[("Hz", 1.0), ("kHz", 1e3), ("rad/s", 1.0 / TWO_PI)],
            Dimension::RingCoefficient => &[("(rad/s)^2", 1.0), ("rad^2/s^2", 1.0), ("1/s^2", 1.0)],
            Dimension::StiffnessPerArea => &[("N/m^3", 1.0), ("MN/m^3", 1e6), ("N/mm^3", 1e9)],
            Dimension::StiffnessPerLength => &[("N/m^2", 1.0), ("MN/m^2", 1e6), ("N/mm^2", 1e6)],
            Dimension::Stiffness => &[("N/m", 1.0), ("kN/m", 1e3), ("MN/m", 1e6), ("N/mm", 1e3)],
            Dimension::Inertia => &[("kg m^2", 1.0), ("kg*m^2", 1.0), ("kg.m^2", 1.0)],
            Dimension::Force => &[("N", 1.0), ("kN", 1e3), ("lbf", 4.448_221_615_260_5)],
            Dimension::DampingPerArea => &[("N s/m^3", 1.0), ("N*s/m^3", 1.0), ("kN s/m^3", 1e3)],
            Dimension::Velocity => &[("m/s", 1.0), ("km/h", 1.0 / 3.6), ("mm/s", 1e-3)],
            Dimension::Time => &[("s", 1.0), ("ms", 1e-3), ("us", 1e-6)],
            Dimension::Ratio => &[("", 1.0), ("%", 0.01)],
        }
    }

    /// The accepted units, comma-separated, for messages.
    #[must_use]
    pub fn accepted(self) -> String {
        self.units()
            .iter()
            .map(|(u, _)| if u.is_empty() { "(none)" } else { u })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Why a quantity string was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum UnitError {
    /// No number at the start.
    NoNumber(String),
    /// A number but no unit, for a dimensional field.
    MissingUnit {
        /// The text given.
        text: String,
        /// The expected dimension.
        dimension: Dimension,
    },
    /// A unit that does not belong to the dimension.
    UnknownUnit {
        /// The unit given.
        unit: String,
        /// The expected dimension.
        dimension: Dimension,
    },
}

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UnitError::NoNumber(t) => write!(f, "{t:?} does not start with a number"),
            UnitError::MissingUnit { text, dimension } => write!(
                f,
                "{text:?} has no unit; write it with one, e.g. \"{text} {}\" (accepted: {})",
                dimension.si(),
                dimension.accepted()
            ),
            UnitError::UnknownUnit { unit, dimension } => write!(
                f,
                "unknown unit {unit:?} for a {dimension:?} (accepted: {})",
                dimension.accepted()
            ),
        }
    }
}

impl std::error::Error for UnitError {}

/// Parses `"<number> <unit>"` into SI. A bare number is refused unless the dimension is
/// [`Dimension::Ratio`]; see [`parse_or_si`] for the command line, where a bare number is SI.
///
/// # Errors
/// [`UnitError`] when the number or unit is missing or wrong.
pub fn parse(text: &str, dimension: Dimension) -> Result<f64, UnitError> {
    let t = text.trim();
    let split = t
        .char_indices()
        .find(|&(i, c)| {
            !(c.is_ascii_digit()
                || c == '.'
                || c == '_'
                || ((c == '-' || c == '+')
                    && (i == 0
                        || matches!(t.as_bytes().get(i.wrapping_sub(1)), Some(b'e' | b'E'))))
                || ((c == 'e' || c == 'E') && i > 0))
        })
        .map_or(t.len(), |(i, _)| i);
    let (num, unit) = t.split_at(split);
    let value: f64 = num
        .replace('_', "")
        .parse()
        .map_err(|_| UnitError::NoNumber(text.to_owned()))?;
    let unit = unit.trim();
    if unit.is_empty() && dimension != Dimension::Ratio {
        return Err(UnitError::MissingUnit {
            text: t.to_owned(),
            dimension,
        });
    }
    let factor = dimension
        .units()
        .iter()
        .find(|(u, _)| *u == unit)
        .map(|&(_, f)| f)
        .ok_or_else(|| UnitError::UnknownUnit {
            unit: unit.to_owned(),
            dimension,
        })?;
    Ok(value * factor)
}

/// As [`parse`], but a bare number is taken to be in SI units (for command-line options).
///
/// # Errors
/// [`UnitError`] for a bad number or an unknown unit.
pub fn parse_or_si(text: &str, dimension: Dimension) -> Result<f64, UnitError> {
    match text.trim().parse::<f64>() {
        Ok(v) => Ok(v),
        Err(_) => parse(text, dimension),
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the point of these checks
mod tests {
    use super::*;

    #[test]
    fn parses_and_converts() {
        assert_eq!(parse("8.75 kg", Dimension::Mass), Ok(8.75));
        assert!((parse("35 psi", Dimension::Pressure).unwrap() - 241_316.5).abs() < 0.1);
        assert!((parse("371 mm", Dimension::Length).unwrap() - 0.371).abs() < 1e-12);
        assert_eq!(
            parse("29_089 (rad/s)^2", Dimension::RingCoefficient),
            Ok(29_089.0)
        );
        assert_eq!(
            parse("7.27e6 N/m^3", Dimension::StiffnessPerArea),
            Ok(7.27e6)
        );
        assert_eq!(parse("-1.5e-3m", Dimension::Length), Ok(-1.5e-3));
        assert_eq!(parse("3 %", Dimension::Ratio), Ok(0.03));
        assert_eq!(parse("0.03", Dimension::Ratio), Ok(0.03));
    }

    #[test]
    fn refuses_bad_units() {
        assert!(matches!(
            parse("8.75", Dimension::Mass),
            Err(UnitError::MissingUnit { .. })
        ));
        assert!(matches!(
            parse("8.75 furlong", Dimension::Length),
            Err(UnitError::UnknownUnit { .. })
        ));
        assert!(matches!(
            parse("8.75 kg", Dimension::Length),
            Err(UnitError::UnknownUnit { .. })
        ));
        assert!(matches!(
            parse("kg", Dimension::Mass),
            Err(UnitError::NoNumber(_))
        ));
        assert_eq!(parse_or_si("1.5e6", Dimension::Stiffness), Ok(1.5e6));
        assert_eq!(parse_or_si("1.5 MN/m", Dimension::Stiffness), Ok(1.5e6));
    }
}
