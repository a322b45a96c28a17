//! Data files compiled into the binary, so that the defaults work from any directory.
//!
//! Name one with `bundled:NAME`, where NAME is its path under `data/` without `.toml`, for
//! example `bundled:modes/p235-70r17-exp`.

use crate::error::{Error, Result};
use std::path::Path;

/// The default tire: the paper's P235/75R17.
pub const DEFAULT_TIRE: &str = "bundled:tires/p235-75r17";

/// Every bundled file: name (path under `data/` without `.toml`) and text.
pub const FILES: &[(&str, &str)] = &[
    (
        "modes/p235-70r17-exp",
        include_str!("../../data/modes/p235-70r17-exp.toml"),
    ),
    (
        "modes/p235-70r17-fe",
        include_str!("../../data/modes/p235-70r17-fe.toml"),
    ),
    (
        "modes/p235-75r17-fixed-spindle",
        include_str!("../../data/modes/p235-75r17-fixed-spindle.toml"),
    ),
    (
        "tires/p235-70r17-240kpa",
        include_str!("../../data/tires/p235-70r17-240kpa.toml"),
    ),
    (
        "tires/p235-70r17-260kpa",
        include_str!("../../data/tires/p235-70r17-260kpa.toml"),
    ),
    (
        "tires/p175-70r14-240kpa",
        include_str!("../../data/tires/p175-70r14-240kpa.toml"),
    ),
    (
        "tires/p235-75r17",
        include_str!("../../data/tires/p235-75r17.toml"),
    ),
];

/// Reads `path` from disk, or a bundled file named `bundled:NAME`. Returns the display name
/// used in messages and the text.
///
/// # Errors
/// [`Error::Read`] when the file cannot be read or the bundled name is unknown.
pub fn read(path: &str) -> Result<(String, String)> {
    if let Some(name) = path.strip_prefix("bundled:") {
        let name = name.strip_suffix(".toml").unwrap_or(name);
        return FILES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(n, t)| (format!("bundled:{n}"), (*t).to_owned()))
            .ok_or_else(|| Error::Read {
                path: path.into(),
                source: std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    format!(
                        "no bundled file of that name; bundled: {}",
                        FILES.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
                    ),
                ),
            });
    }
    let text = std::fs::read_to_string(Path::new(path)).map_err(|source| Error::Read {
        path: path.into(),
        source,
    })?;
    Ok((path.to_owned(), text))
}
