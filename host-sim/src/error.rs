//! The host tools' error type: every message names the file and field, or the option, at fault.

use std::path::PathBuf;

/// An error of the `ringtire` host tools. Printed as one line, never as a panic.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("{}: cannot read the file: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("{}: cannot write the file: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not valid TOML, or does not have the expected shape.
    #[error("{file}: {message}")]
    Syntax {
        /// The file (a path, or `bundled:NAME`).
        file: String,
        /// The parser's message, with line, column and key.
        message: String,
    },
    /// A field has a bad value.
    #[error("{file}: field `{field}`: {message}")]
    Field {
        /// The file.
        file: String,
        /// The dotted field path, e.g. `belt.mass` or `mode[2].frequency_hz`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A command-line option has a bad value.
    #[error("option {option}: {message}")]
    Option {
        /// The option, e.g. `--spin-hz`.
        option: String,
        /// What is wrong.
        message: String,
    },
    /// A computation has no valid result for these inputs.
    #[error("{0}")]
    Model(String),
    /// The result was computed but fails a physical check; the report was still printed.
    #[error("{0}")]
    Rejected(String),
    /// `demo --strict`: every stage ran, the report was written, and some checks failed.
    #[error("{0}")]
    ChecksFailed(String),
}

impl Error {
    /// The process exit status for this error: 2 for [`Error::ChecksFailed`], 1 otherwise.
    #[must_use]
    pub fn exit_code(&self) -> u8 {
        if matches!(self, Self::ChecksFailed(_)) {
            2
        } else {
            1
        }
    }

    /// A field error.
    pub fn field(file: &str, field: impl Into<String>, message: impl ToString) -> Self {
        Error::Field {
            file: file.to_owned(),
            field: field.into(),
            message: message.to_string(),
        }
    }

    /// An option error.
    pub fn option(option: &str, message: impl ToString) -> Self {
        Error::Option {
            option: option.to_owned(),
            message: message.to_string(),
        }
    }
}

/// The host tools' result type.
pub type Result<T> = std::result::Result<T, Error>;
