//! One module per subcommand.

pub mod dispersion;
pub mod envelope;
pub mod export;
pub mod fit;
pub mod modes;
pub mod replay;
pub mod rigid_ring;
pub mod tables;

use crate::cli::{Cli, Command};
use crate::error::Result;

/// Runs one parsed command line.
///
/// # Errors
/// Whatever the subcommand reports; the caller prints it and exits non-zero.
pub fn run(cli: &Cli) -> Result<()> {
    match &cli.command {
        Command::Fit(a) => fit::run(a),
        Command::Modes(a) => modes::run(a),
        Command::Dispersion(a) => dispersion::run(a),
        Command::RigidRing(a) => rigid_ring::run(a),
        Command::Envelope(a) => envelope::run(a),
        Command::Tables(a) => tables::run(a),
        Command::Modal(a) => crate::rigs::modal::run(a),
        Command::Static(a) => crate::rigs::static_rig::run(a),
        Command::Envelop(a) => crate::rigs::envelop::run(a),
        Command::Cleat(a) => crate::rigs::cleat::run(a),
        Command::Export(a) => export::run(a),
        Command::Compare(a) => crate::rigs::compare::run(a),
        Command::Wcet(a) => crate::wcet::run(a),
        Command::Stability(a) => crate::stability::run(a),
        Command::Replay(a) => replay::run(a),
        Command::Demo(a) => crate::demo::run(a),
    }
}
