//! Host tools of ringtire: the `ringtire` command line, file formats with units, figures.
//!
//! The library half exists so that the conformance tests can drive the same code as the binary.

pub mod bundled;
pub mod cli;
pub mod commands;
pub mod demo;
pub mod error;
pub mod full;
pub mod modal_file;
pub mod output;
pub mod output_file;
pub mod plot;
pub mod reduced_host;
pub mod rigs;
pub mod signal;
pub mod stability;
pub mod tire_file;
pub mod units;
pub mod wcet;
