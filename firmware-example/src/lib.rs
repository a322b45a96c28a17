//! The tire node of a HIL rig, HAL-agnostic: every period it reads one input frame over
//! an [`embedded_hal::spi::SpiDevice`], steps the ringtire reduced model, and writes one output
//! frame back; an [`embedded_hal::digital::OutputPin`] is high while the step runs. Frames are
//! those of [`ringtire_frame`]; a frame with a bad CRC or out of sequence is counted and
//! ignored, and the node goes on.
//!
//! [`schedule`] holds the fixed-rate scheduling and overrun accounting, [`markers`] the two
//! functions around the step that the QEMU instruction-count plugin looks for. The binary
//! (`src/main.rs`) wires these to the MPS2 AN386 board in QEMU; the tests drive them with
//! `embedded-hal-mock`.
#![cfg_attr(not(test), no_std)]

pub mod markers;
pub mod node;
pub mod schedule;

pub use node::{Clock, Counters, Node, NodeError, Period, Reject, StepStats};
pub use schedule::Schedule;

#[cfg(test)]
mod tests;
