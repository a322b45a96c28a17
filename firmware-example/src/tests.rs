//! The node driven by `embedded-hal-mock`: the exact SPI and pin traffic of good periods, bad
//! CRCs, malformed frames, sequence gaps and I/O failures, against a reference run of the
//! model stepped directly.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::node::{Clock, Node, NodeError, Period, Reject};
use embedded_hal::spi::{ErrorKind, ErrorType, Operation, SpiDevice};
use embedded_hal_mock::eh1::MockError;
use embedded_hal_mock::eh1::digital::{Mock as PinMock, State as PinState, Transaction as Pin};
use embedded_hal_mock::eh1::spi::{Mock as SpiMock, Transaction as Spi};
use ringtire::RingCoefficients;
use ringtire::reduced::{Coefficients, FlatRoad, Input, Output, Spin, State, TireParams, step};
use ringtire_frame::{FrameError, InputFrame, OutputFrame};

const N: usize = 8;
const M: usize = 16;

fn coefficients() -> Coefficients<f32, N, M> {
    let p = TireParams {
        belt_mass: 8.75,
        belt_radius: 0.371,
        tread_thickness: 0.021,
        tread_width: 0.18,
        ring: RingCoefficients {
            c_b: 0.0,
            c_i: 30448.0,
            c_r: 257_044.0,
            c_t: 66363.0,
        },
        damping_ratios: [0.03, 0.02, 0.02],
        tread_radial_stiffness: 2.5e8,
        tread_shear_stiffness: 6e7,
        tread_radial_damping: 5e4,
        tread_shear_damping: 2e4,
        sliding_friction_ratio: 0.8,
        friction_sliding_velocity: 2.0,
        wheel_inertia: 1.06,
        footprint_half_angle: 0.5,
        max_speed: 41.67,
        centrifugal_tension: false,
    };
    Coefficients::new(&p, 10_000.0).unwrap()
}

/// A clock that advances 100 cycles per reading.
#[derive(Default)]
struct Ticker(u32);

impl Clock for Ticker {
    fn now(&mut self) -> u32 {
        self.0 = self.0.wrapping_add(100);
        self.0
    }
}

/// The input frame of step `k` (rolling at 8 m/s, 14 mm deflection).
fn frame(seq: u32, k: u32) -> InputFrame {
    let v = 8.0f32;
    let spin = if k == 0 {
        Spin::Speed(v / 0.371)
    } else {
        Spin::Torque(0.0)
    };
    InputFrame::from_f32(
        seq,
        [v * k as f32 * 1e-4, 0.371 + 0.021 - 0.014],
        [v, 0.0],
        spin,
        1.0,
    )
    .unwrap()
}

/// The model stepped directly on the f32 values of the given frames (the reference).
fn reference(c: &Coefficients<f32, N, M>, frames: &[InputFrame]) -> Vec<Output<f32>> {
    let mut s = State::<f32, N, M>::rest();
    frames
        .iter()
        .map(|f| {
            let input = Input {
                spindle_position: [f.position[0].to_num(), f.position[1].to_num()],
                spindle_velocity: [f.velocity[0].to_num(), f.velocity[1].to_num()],
                spin: match f.spin_mode {
                    ringtire_frame::SpinMode::Speed => Spin::Speed(f.spin.to_num()),
                    ringtire_frame::SpinMode::Torque => Spin::Torque(f.spin.to_num()),
                },
                friction: f.friction.to_num(),
                road: &FlatRoad,
            };
            step(c, &mut s, &input)
        })
        .collect()
}

/// SPI traffic of a period that reads `input` and, if `output` is given, writes it.
fn spi_period(input: &[u8], output: Option<&[u8]>) -> Vec<Spi<u8>> {
    let mut t = vec![
        Spi::transaction_start(),
        Spi::read_vec(input.to_vec()),
        Spi::transaction_end(),
    ];
    if let Some(o) = output {
        t.extend([
            Spi::transaction_start(),
            Spi::write_vec(o.to_vec()),
            Spi::transaction_end(),
        ]);
    }
    t
}

fn corrupt(mut b: [u8; InputFrame::LEN], bit: usize) -> [u8; InputFrame::LEN] {
    b[bit / 8] ^= 1 << (bit % 8);
    b
}

fn bits(o: &Output<f32>) -> [u32; 6] {
    [o.fx, o.fz, o.my, o.contact_length, o.rolling_radius, o.spin].map(f32::to_bits)
}

/// The node over the mocks, on a flat road.
type MockNode<'a> = Node<'a, SpiMock<u8>, PinMock, Ticker, FlatRoad, N, M>;

/// The node stepping `c` on a flat road over an SPI and a pin mock that expect `spi` and
/// `pin`; the mocks come back too, for their `done`.
fn mocked<'a>(
    c: &'a Coefficients<f32, N, M>,
    spi: &[Spi<u8>],
    pin: &[Pin],
) -> (MockNode<'a>, SpiMock<u8>, PinMock) {
    let (spi_mock, pin_mock) = (SpiMock::new(spi), PinMock::new(pin));
    let node = Node::new(
        spi_mock.clone(),
        pin_mock.clone(),
        Ticker::default(),
        c,
        &FlatRoad,
    );
    (node, spi_mock, pin_mock)
}

#[test]
fn good_frames_step_the_model_and_answer() {
    let c = coefficients();
    let frames: Vec<InputFrame> = (0..5).map(|k| frame(100 + k, k)).collect();
    let want = reference(&c, &frames);
    assert!(
        want[4].flags.has(ringtire::reduced::Flags::CONTACT) && want[4].fz > 100.0,
        "the tire is in contact: {:?}",
        want[4]
    );
    let mut spi = Vec::new();
    let mut pin = vec![Pin::set(PinState::Low)];
    for (f, o) in frames.iter().zip(&want) {
        let out = OutputFrame::from_output(f.seq, o).encode();
        spi.extend(spi_period(&f.encode(), Some(&out)));
        pin.extend([Pin::set(PinState::High), Pin::set(PinState::Low)]);
    }
    let (mut node, mut spi_mock, mut pin_mock) = mocked(&c, &spi, &pin);
    for (f, o) in frames.iter().zip(&want) {
        match node.period().unwrap() {
            Period::Stepped {
                output,
                frame,
                cycles,
            } => {
                assert_eq!(bits(&output), bits(o));
                assert_eq!(frame.seq, f.seq);
                assert_eq!(cycles, 100);
            }
            other => panic!("{other:?}"),
        }
    }
    let n = node.counters();
    assert_eq!((n.steps, n.bad_crc, n.bad_frame, n.seq_gaps), (5, 0, 0, 0));
    let s = node.take_stats();
    assert_eq!(
        (s.steps, s.min_cycles, s.max_cycles, s.mean_cycles()),
        (5, 100, 100, 100)
    );
    assert_eq!(node.take_stats().steps, 0, "a new window");
    spi_mock.done();
    pin_mock.done();
}

#[test]
fn a_bad_crc_is_counted_and_ignored_and_the_node_goes_on() {
    let c = coefficients();
    let frames: Vec<InputFrame> = (0..4).map(|k| frame(k + 1, k)).collect();
    // Frame 2 (index 1) is corrupted on the wire: the model never sees it.
    let stepped = [frames[0], frames[2], frames[3]];
    let want = reference(&c, &stepped);
    let mut spi = spi_period(
        &frames[0].encode(),
        Some(&OutputFrame::from_output(1, &want[0]).encode()),
    );
    spi.extend(spi_period(&corrupt(frames[1].encode(), 77), None));
    spi.extend(spi_period(
        &frames[2].encode(),
        Some(&OutputFrame::from_output(3, &want[1]).encode()),
    ));
    spi.extend(spi_period(
        &frames[3].encode(),
        Some(&OutputFrame::from_output(4, &want[2]).encode()),
    ));
    let mut pin = vec![Pin::set(PinState::Low)];
    for _ in 0..3 {
        pin.extend([Pin::set(PinState::High), Pin::set(PinState::Low)]);
    }
    let (mut node, mut spi_mock, mut pin_mock) = mocked(&c, &spi, &pin);
    assert!(matches!(node.period(), Ok(Period::Stepped { .. })));
    assert!(matches!(
        node.period(),
        Ok(Period::Rejected(Reject::Frame(FrameError::Crc { .. })))
    ));
    for o in &want[1..] {
        match node.period().unwrap() {
            Period::Stepped { output, .. } => assert_eq!(bits(&output), bits(o)),
            other => panic!("{other:?}"),
        }
    }
    let n = node.counters();
    assert_eq!((n.steps, n.bad_crc, n.bad_frame, n.seq_gaps), (3, 1, 0, 0));
    spi_mock.done();
    pin_mock.done();
}

#[test]
fn sequence_gaps_and_repeats_are_counted_and_ignored() {
    let c = coefficients();
    // 1, 2, then 5 (gap: ignored, the sequence restarts), 6, then 6 again (repeat: ignored), 7.
    let seqs = [1u32, 2, 5, 6, 6, 7];
    let accepted = [true, true, false, true, false, true];
    let frames: Vec<InputFrame> = seqs.iter().map(|&s| frame(s, s - 1)).collect();
    let stepped: Vec<InputFrame> = frames
        .iter()
        .zip(accepted)
        .filter(|(_, a)| *a)
        .map(|(f, _)| *f)
        .collect();
    let want = reference(&c, &stepped);
    let mut spi = Vec::new();
    let mut pin = vec![Pin::set(PinState::Low)];
    let mut outs = want.iter();
    for (f, a) in frames.iter().zip(accepted) {
        if a {
            let o = outs.next().unwrap();
            spi.extend(spi_period(
                &f.encode(),
                Some(&OutputFrame::from_output(f.seq, o).encode()),
            ));
            pin.extend([Pin::set(PinState::High), Pin::set(PinState::Low)]);
        } else {
            spi.extend(spi_period(&f.encode(), None));
        }
    }
    let (mut node, mut spi_mock, mut pin_mock) = mocked(&c, &spi, &pin);
    let mut rejects = Vec::new();
    for _ in &frames {
        if let Period::Rejected(r) = node.period().unwrap() {
            rejects.push(r);
        }
    }
    assert_eq!(
        rejects,
        [
            Reject::Gap {
                expected: 3,
                got: 5
            },
            Reject::Gap {
                expected: 7,
                got: 6
            }
        ]
    );
    let n = node.counters();
    assert_eq!((n.steps, n.seq_gaps, n.bad_crc), (4, 2, 0));
    spi_mock.done();
    pin_mock.done();
}

#[test]
fn malformed_frames_are_counted_apart_from_bad_crcs() {
    let c = coefficients();
    let mut b = frame(1, 0).encode();
    b[2] = 7; // spin mode 7, CRC made good again
    let crc = ringtire_frame::crc32(&b[..40]);
    b[40..].copy_from_slice(&crc.to_le_bytes());
    let spi = spi_period(&b, None);
    let pin = [Pin::set(PinState::Low)];
    let (mut node, mut spi_mock, mut pin_mock) = mocked(&c, &spi, &pin);
    assert_eq!(
        node.period(),
        Ok(Period::Rejected(Reject::Frame(FrameError::SpinMode(7))))
    );
    assert_eq!((node.counters().bad_frame, node.counters().bad_crc), (1, 0));
    spi_mock.done();
    pin_mock.done();
}

#[test]
fn a_failing_pin_is_counted_and_the_step_still_runs() {
    let c = coefficients();
    let f = frame(1, 0);
    let want = reference(&c, &[f]);
    let spi = spi_period(
        &f.encode(),
        Some(&OutputFrame::from_output(1, &want[0]).encode()),
    );
    let pin = [
        Pin::set(PinState::Low),
        Pin::set(PinState::High).with_error(MockError::Io(std::io::ErrorKind::Other)),
        Pin::set(PinState::Low),
    ];
    let (mut node, mut spi_mock, mut pin_mock) = mocked(&c, &spi, &pin);
    assert!(matches!(node.period(), Ok(Period::Stepped { .. })));
    assert_eq!(node.counters().pin_errors, 1);
    spi_mock.done();
    pin_mock.done();
}

/// An SPI device whose reads fail every other time.
struct Flaky {
    frames: Vec<[u8; InputFrame::LEN]>,
    calls: usize,
    written: usize,
}

#[derive(Debug, PartialEq)]
struct Broken;

impl embedded_hal::spi::Error for Broken {
    fn kind(&self) -> ErrorKind {
        ErrorKind::Other
    }
}

impl ErrorType for Flaky {
    type Error = Broken;
}

impl SpiDevice for Flaky {
    fn transaction(&mut self, ops: &mut [Operation<'_, u8>]) -> Result<(), Broken> {
        for op in ops {
            match op {
                Operation::Read(buf) => {
                    self.calls += 1;
                    if self.calls.is_multiple_of(2) {
                        return Err(Broken);
                    }
                    let f = self.frames.remove(0);
                    buf.copy_from_slice(&f);
                }
                Operation::Write(w) => {
                    assert_eq!(w.len(), OutputFrame::LEN);
                    self.written += 1;
                }
                _ => panic!("unexpected operation"),
            }
        }
        Ok(())
    }
}

#[test]
fn a_failed_read_is_reported_and_the_next_period_works() {
    let c = coefficients();
    let spi = Flaky {
        frames: (0..3).map(|k| frame(k + 1, k).encode()).collect(),
        calls: 0,
        written: 0,
    };
    let pin = PinMock::new(&[
        Pin::set(PinState::Low),
        Pin::set(PinState::High),
        Pin::set(PinState::Low),
        Pin::set(PinState::High),
        Pin::set(PinState::Low),
    ]);
    let mut node = Node::new(spi, pin, Ticker::default(), &c, &FlatRoad);
    assert!(matches!(node.period(), Ok(Period::Stepped { .. })));
    assert_eq!(node.period(), Err(NodeError::Read(Broken)));
    assert!(matches!(node.period(), Ok(Period::Stepped { .. })));
    assert_eq!(node.counters().steps, 2);
    let (spi, mut pin, _) = node.release();
    assert_eq!(spi.written, 2);
    pin.done();
}
