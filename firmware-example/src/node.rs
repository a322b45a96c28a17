//! The node: frames in, the model step, frames out.
//!
//! One period ([`Node::period`]):
//! 1. read one input frame ([`InputFrame::LEN`] bytes) with `SpiDevice::read`;
//! 2. decode it: a bad CRC, a malformed frame or a sequence gap is counted and the frame is
//!    ignored (no step, no output frame this period); the node keeps running;
//! 3. raise the overrun pin, step the model, lower the pin;
//! 4. write the output frame ([`OutputFrame::LEN`] bytes) with `SpiDevice::write`.
//!
//! Sequence numbers: the first frame is accepted whatever its number; after it, each frame
//! must carry the previous accepted number plus one (wrapping). A frame that breaks the
//! sequence is counted as a gap and ignored, and the sequence restarts from it, so the next
//! frame in the new sequence is accepted. A frame that fails its CRC or decoding is assumed to
//! have carried the expected number, so the frame after it is not also counted as a gap.
//!
//! Nothing here allocates or can panic (checked at link time by the firmware's `panic-free`
//! build); the model step is [`ringtire::reduced::step`].

use crate::markers::{ringtire_step_begin, ringtire_step_end};
use embedded_hal::digital::OutputPin;
use embedded_hal::spi::SpiDevice;
use ringtire::reduced::{Coefficients, Output, RoadProfile, State, step};
use ringtire_frame::{FrameError, InputFrame, OutputFrame};

/// A free-running cycle counter (wrapping), for the step statistics.
pub trait Clock {
    /// The current count, cycles.
    fn now(&mut self) -> u32;
}

/// Counts of everything the node has seen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    /// Model steps run.
    pub steps: u32,
    /// Frames refused for a bad CRC.
    pub bad_crc: u32,
    /// Frames refused for another reason (kind, version, spin mode, reserved bytes).
    pub bad_frame: u32,
    /// Frames ignored because their sequence number broke the sequence.
    pub seq_gaps: u32,
    /// Failures of the overrun pin (the step runs anyway).
    pub pin_errors: u32,
}

/// Step-time statistics over a window (see [`Node::take_stats`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepStats {
    /// Steps in the window.
    pub steps: u32,
    /// Longest step, clock cycles.
    pub max_cycles: u32,
    /// Shortest step, clock cycles (0 when no step).
    pub min_cycles: u32,
    /// Sum of the step times, clock cycles.
    pub total_cycles: u64,
}

impl StepStats {
    /// Mean step time, cycles (0 when no step).
    #[must_use]
    pub fn mean_cycles(&self) -> u32 {
        let mean = self
            .total_cycles
            .checked_div(u64::from(self.steps))
            .unwrap_or(0);
        u32::try_from(mean).unwrap_or(u32::MAX)
    }

    fn add(&mut self, cycles: u32) {
        self.min_cycles = if self.steps == 0 {
            cycles
        } else {
            self.min_cycles.min(cycles)
        };
        self.steps = self.steps.saturating_add(1);
        self.max_cycles = self.max_cycles.max(cycles);
        self.total_cycles = self.total_cycles.saturating_add(u64::from(cycles));
    }
}

/// Why a frame was ignored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reject {
    /// The frame did not decode (bad CRC or malformed).
    Frame(FrameError),
    /// The sequence number is not the expected one.
    Gap {
        /// The number expected.
        expected: u32,
        /// The number received.
        got: u32,
    },
}

/// What one period did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Period {
    /// The model stepped and the output frame was written.
    Stepped {
        /// The model's output (f32).
        output: Output<f32>,
        /// The frame written.
        frame: OutputFrame,
        /// Step time, clock cycles.
        cycles: u32,
    },
    /// The input frame was ignored; nothing was written.
    Rejected(Reject),
}

/// An I/O failure: the SPI transfer failed (the period is lost; the caller decides).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NodeError<E> {
    /// Reading the input frame failed.
    Read(E),
    /// Writing the output frame failed (the model did step).
    Write(E),
}

/// The tire node. `N` ring modes and `M` contact elements, f32.
pub struct Node<'a, S, P, C, R: RoadProfile<f32> + ?Sized, const N: usize, const M: usize> {
    spi: S,
    pin: P,
    clock: C,
    coefficients: &'a Coefficients<f32, N, M>,
    road: &'a R,
    state: State<f32, N, M>,
    expected: Option<u32>,
    counters: Counters,
    stats: StepStats,
}

impl<'a, S, P, C, R, const N: usize, const M: usize> Node<'a, S, P, C, R, N, M>
where
    S: SpiDevice,
    P: OutputPin,
    C: Clock,
    R: RoadProfile<f32> + ?Sized,
{
    /// A node at rest. The pin is driven low.
    pub fn new(
        spi: S,
        mut pin: P,
        clock: C,
        coefficients: &'a Coefficients<f32, N, M>,
        road: &'a R,
    ) -> Self {
        let mut counters = Counters::default();
        if pin.set_low().is_err() {
            counters.pin_errors = counters.pin_errors.wrapping_add(1);
        }
        Self {
            spi,
            pin,
            clock,
            coefficients,
            road,
            state: State::rest(),
            expected: None,
            counters,
            stats: StepStats::default(),
        }
    }

    /// The counters so far.
    #[must_use]
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// The model state.
    #[must_use]
    pub fn state(&self) -> &State<f32, N, M> {
        &self.state
    }

    /// The step statistics since the last call; starts a new window.
    pub fn take_stats(&mut self) -> StepStats {
        core::mem::take(&mut self.stats)
    }

    /// The SPI device, pin and clock back.
    pub fn release(self) -> (S, P, C) {
        (self.spi, self.pin, self.clock)
    }

    /// Runs one period.
    ///
    /// # Errors
    /// The SPI device's error, on reading or writing. Bad frames are not errors.
    pub fn period(&mut self) -> Result<Period, NodeError<S::Error>> {
        let mut buf = [0u8; InputFrame::LEN];
        self.spi.read(&mut buf).map_err(NodeError::Read)?;
        let frame = match InputFrame::decode(&buf) {
            Ok(f) => f,
            Err(e) => {
                match e {
                    FrameError::Crc { .. } => {
                        self.counters.bad_crc = self.counters.bad_crc.wrapping_add(1)
                    }
                    _ => self.counters.bad_frame = self.counters.bad_frame.wrapping_add(1),
                }
                self.expected = self.expected.map(|s| s.wrapping_add(1));
                return Ok(Period::Rejected(Reject::Frame(e)));
            }
        };
        let expected = self.expected;
        self.expected = Some(frame.seq.wrapping_add(1));
        if let Some(e) = expected
            && e != frame.seq
        {
            self.counters.seq_gaps = self.counters.seq_gaps.wrapping_add(1);
            return Ok(Period::Rejected(Reject::Gap {
                expected: e,
                got: frame.seq,
            }));
        }
        let input = frame.model_input(self.road);
        if self.pin.set_high().is_err() {
            self.counters.pin_errors = self.counters.pin_errors.wrapping_add(1);
        }
        let t0 = self.clock.now();
        ringtire_step_begin();
        let output = step(self.coefficients, &mut self.state, &input);
        ringtire_step_end();
        let cycles = self.clock.now().wrapping_sub(t0);
        if self.pin.set_low().is_err() {
            self.counters.pin_errors = self.counters.pin_errors.wrapping_add(1);
        }
        self.counters.steps = self.counters.steps.wrapping_add(1);
        self.stats.add(cycles);
        #[cfg(feature = "panic-on-purpose")]
        if output.fz > 1.0e9 {
            panic!("a deliberately reachable panic, for the link check's failing case");
        }
        let out = OutputFrame::from_output(frame.seq, &output);
        self.spi.write(&out.encode()).map_err(NodeError::Write)?;
        Ok(Period::Stepped {
            output,
            frame: out,
            cycles,
        })
    }
}
