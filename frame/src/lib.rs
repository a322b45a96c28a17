//! The tire node's wire format, defined once and shared by the host (`ringtire replay`) and the
//! firmware (`firmware-example/`). `#![no_std]`, no allocation, no panic path in the codec.
//!
//! Every period the rig sends one [`InputFrame`] (spindle kinematics and wheel spin) and the
//! node answers with one [`OutputFrame`] (spindle forces). Values are fixed-point (the `fixed`
//! crate), little-endian, each frame carries a sequence number and ends with a CRC-32
//! (IEEE 802.3, [`crc32`]) of all the bytes before it. Axes and signs are those of the
//! `ringtire` core: ISO 8855 (x forward, z up), SI units, forces that the tire applies to the
//! wheel.
//!
//! # Input frame, 44 bytes
//!
//! | offset | size | field      | type            | unit          | resolution        |
//! |-------:|-----:|------------|-----------------|---------------|-------------------|
//! |      0 |    1 | kind       | u8 = `b'I'`     |               |                   |
//! |      1 |    1 | version    | u8 = 1          |               |                   |
//! |      2 |    1 | spin mode  | u8: 0 speed, 1 torque |         |                   |
//! |      3 |    1 | reserved   | u8 = 0          |               |                   |
//! |      4 |    4 | sequence   | u32             |               |                   |
//! |      8 |    8 | x          | I32F32          | m             | 2^-32 m (0.23 nm) |
//! |     16 |    8 | z          | I32F32          | m             | 2^-32 m           |
//! |     24 |    4 | ẋ          | I16F16          | m/s           | 2^-16 m/s         |
//! |     28 |    4 | ż          | I16F16          | m/s           | 2^-16 m/s         |
//! |     32 |    4 | spin       | I16F16          | rad/s (speed) or N·m (torque) | 2^-16 |
//! |     36 |    4 | friction   | I16F16          | 1 (static coefficient) | 2^-16    |
//! |     40 |    4 | CRC-32     | u32             | of bytes 0..40 |                  |
//!
//! # Output frame, 40 bytes
//!
//! | offset | size | field        | type        | unit  | resolution          |
//! |-------:|-----:|--------------|-------------|-------|---------------------|
//! |      0 |    1 | kind         | u8 = `b'O'` |       |                     |
//! |      1 |    1 | version      | u8 = 1      |       |                     |
//! |      2 |    1 | model flags  | u8, `ringtire::reduced::Flags` |  |              |
//! |      3 |    1 | frame status | u8, [`OutputFrame::SATURATED`] |  |              |
//! |      4 |    4 | sequence     | u32, of the input frame answered |  |            |
//! |      8 |    8 | Fx           | I32F32      | N     | 2^-32 N             |
//! |     16 |    8 | Fz           | I32F32      | N     | 2^-32 N             |
//! |     24 |    8 | My           | I32F32      | N·m   | 2^-32 N·m           |
//! |     32 |    4 | wheel spin   | I16F16      | rad/s | 2^-16 rad/s         |
//! |     36 |    4 | CRC-32       | u32         | of bytes 0..36 |            |
//!
//! Fixed-point `IaFb` is a two's-complement integer of a+b bits holding the value times 2^b:
//! I32F32 spans ±2^31 with steps of 2^-32, I16F16 spans ±32768 with steps of 2^-16.
//!
//! The model runs in `f32`. [`InputFrame::model_input`] converts the frame's values to `f32`
//! (round to nearest) and is what both the host and the firmware call, so both feed the model
//! identical bits. [`OutputFrame::from_output`] rounds the `f32` forces to the frame's
//! resolution; a NaN is sent as 0 and a value out of range saturates, both with
//! [`OutputFrame::SATURATED`] set.
//!
//! [`replay`] holds the files of the QEMU replay: the recorded inputs and the firmware's trace.
#![no_std]

pub mod replay;

pub use fixed::types::{I16F16, I32F32};
pub use ringtire::crc::crc32;

use ringtire::reduced::{Flags, Input, Output, RoadProfile, Spin};

/// The frame format version written and accepted.
pub const VERSION: u8 = 1;

/// Why a frame was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum FrameError {
    /// The CRC-32 in the frame differs from the CRC of its bytes.
    Crc {
        /// The CRC in the frame.
        expected: u32,
        /// The CRC of the bytes.
        found: u32,
    },
    /// The first byte is not this frame's kind.
    Kind(u8),
    /// The version byte is not [`VERSION`].
    Version(u8),
    /// The spin-mode byte is neither 0 (speed) nor 1 (torque).
    SpinMode(u8),
    /// A reserved byte is not zero.
    Reserved,
    /// A value cannot be encoded: NaN, infinite or outside the field's range.
    OutOfRange(Field),
}

/// A field of an input frame, to name the one that is out of range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Field {
    /// Spindle x.
    X,
    /// Spindle z.
    Z,
    /// Spindle ẋ.
    Vx,
    /// Spindle ż.
    Vz,
    /// Wheel spin speed or torque.
    Spin,
    /// Friction coefficient.
    Friction,
}

impl core::fmt::Display for Field {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Field::X => "spindle x",
            Field::Z => "spindle z",
            Field::Vx => "spindle x velocity",
            Field::Vz => "spindle z velocity",
            Field::Spin => "wheel spin",
            Field::Friction => "friction",
        })
    }
}

impl core::fmt::Display for FrameError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            FrameError::Crc { expected, found } => write!(
                f,
                "bad CRC-32: the frame says {expected:#010x}, its bytes give {found:#010x}"
            ),
            FrameError::Kind(k) => write!(f, "not this kind of frame (first byte {k:#04x})"),
            FrameError::Version(v) => {
                write!(f, "frame version {v}, expected {VERSION}")
            }
            FrameError::SpinMode(m) => {
                write!(f, "spin mode {m}, expected 0 (speed) or 1 (torque)")
            }
            FrameError::Reserved => write!(f, "a reserved byte is not zero"),
            FrameError::OutOfRange(field) => write!(
                f,
                "{field} is NaN, infinite or outside the frame's fixed-point range"
            ),
        }
    }
}

/// How the wheel spin is given.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum SpinMode {
    /// Prescribed spin rate, rad/s.
    Speed,
    /// Drive (positive) or brake torque, N·m; the model integrates the spin.
    Torque,
}

/// `K` bytes of `b` from `at` (constant offsets: the compiler drops the bounds checks).
#[inline(always)]
fn take<const L: usize, const K: usize>(b: &[u8; L], at: usize) -> [u8; K] {
    let mut a = [0u8; K];
    for (i, x) in a.iter_mut().enumerate() {
        if let Some(&v) = b.get(at + i) {
            *x = v;
        }
    }
    a
}

#[inline(always)]
fn put<const L: usize>(b: &mut [u8; L], at: usize, src: &[u8]) {
    for (i, &v) in src.iter().enumerate() {
        if let Some(x) = b.get_mut(at + i) {
            *x = v;
        }
    }
}

/// Checks the CRC in the last four bytes, then the kind and version bytes.
fn check<const L: usize>(b: &[u8; L], kind: u8) -> Result<(), FrameError> {
    let body = b.get(..L - 4).unwrap_or(&[]);
    let found = crc32(body);
    let expected = u32::from_le_bytes(take(b, L - 4));
    if found != expected {
        return Err(FrameError::Crc { expected, found });
    }
    if b[0] != kind {
        return Err(FrameError::Kind(b[0]));
    }
    if b[1] != VERSION {
        return Err(FrameError::Version(b[1]));
    }
    Ok(())
}

fn seal<const L: usize>(b: &mut [u8; L]) {
    let crc = crc32(b.get(..L - 4).unwrap_or(&[]));
    put(b, L - 4, &crc.to_le_bytes());
}

/// One input frame: what the rig sends every period.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct InputFrame {
    /// Sequence number; the rig adds one every period.
    pub seq: u32,
    /// Spindle position `(x, z)`, m.
    pub position: [I32F32; 2],
    /// Spindle velocity `(ẋ, ż)`, m/s.
    pub velocity: [I16F16; 2],
    /// How [`InputFrame::spin`] is meant.
    pub spin_mode: SpinMode,
    /// Wheel spin rate, rad/s, or wheel torque, N·m.
    pub spin: I16F16,
    /// Static friction coefficient of the road.
    pub friction: I16F16,
}

/// `v` as fixed point, or the field's error.
fn fix<F: fixed::traits::Fixed>(v: f32, field: Field) -> Result<F, FrameError> {
    F::checked_from_num(v).ok_or(FrameError::OutOfRange(field))
}

impl InputFrame {
    /// Length in bytes.
    pub const LEN: usize = 44;
    /// The kind byte.
    pub const KIND: u8 = b'I';

    /// The frame of `f32` values, each rounded to the nearest fixed-point value.
    ///
    /// # Errors
    /// [`FrameError::OutOfRange`] naming the first value that is NaN, infinite or outside its
    /// field's range.
    pub fn from_f32(
        seq: u32,
        position: [f32; 2],
        velocity: [f32; 2],
        spin: Spin<f32>,
        friction: f32,
    ) -> Result<Self, FrameError> {
        let (spin_mode, s) = match spin {
            Spin::Speed(w) => (SpinMode::Speed, w),
            Spin::Torque(t) => (SpinMode::Torque, t),
        };
        Ok(Self {
            seq,
            position: [fix(position[0], Field::X)?, fix(position[1], Field::Z)?],
            velocity: [fix(velocity[0], Field::Vx)?, fix(velocity[1], Field::Vz)?],
            spin_mode,
            spin: fix(s, Field::Spin)?,
            friction: fix(friction, Field::Friction)?,
        })
    }

    /// The frame's bytes, CRC included.
    #[must_use]
    pub fn encode(&self) -> [u8; Self::LEN] {
        let mut b = [0u8; Self::LEN];
        b[0] = Self::KIND;
        b[1] = VERSION;
        b[2] = match self.spin_mode {
            SpinMode::Speed => 0,
            SpinMode::Torque => 1,
        };
        put(&mut b, 4, &self.seq.to_le_bytes());
        put(&mut b, 8, &self.position[0].to_le_bytes());
        put(&mut b, 16, &self.position[1].to_le_bytes());
        put(&mut b, 24, &self.velocity[0].to_le_bytes());
        put(&mut b, 28, &self.velocity[1].to_le_bytes());
        put(&mut b, 32, &self.spin.to_le_bytes());
        put(&mut b, 36, &self.friction.to_le_bytes());
        seal(&mut b);
        b
    }

    /// The frame in `b`.
    ///
    /// # Errors
    /// A bad CRC (checked first), kind, version, spin mode or reserved byte.
    pub fn decode(b: &[u8; Self::LEN]) -> Result<Self, FrameError> {
        check(b, Self::KIND)?;
        let spin_mode = match b[2] {
            0 => SpinMode::Speed,
            1 => SpinMode::Torque,
            m => return Err(FrameError::SpinMode(m)),
        };
        if b[3] != 0 {
            return Err(FrameError::Reserved);
        }
        Ok(Self {
            seq: u32::from_le_bytes(take(b, 4)),
            position: [
                I32F32::from_le_bytes(take(b, 8)),
                I32F32::from_le_bytes(take(b, 16)),
            ],
            velocity: [
                I16F16::from_le_bytes(take(b, 24)),
                I16F16::from_le_bytes(take(b, 28)),
            ],
            spin_mode,
            spin: I16F16::from_le_bytes(take(b, 32)),
            friction: I16F16::from_le_bytes(take(b, 36)),
        })
    }

    /// The model's input: every value converted to `f32` (round to nearest). The host's check
    /// and the firmware both call this, so both step the model on the same bits.
    #[must_use]
    pub fn model_input<'a, R: RoadProfile<f32> + ?Sized>(&self, road: &'a R) -> Input<'a, f32, R> {
        let s: f32 = self.spin.to_num();
        Input {
            spindle_position: [self.position[0].to_num(), self.position[1].to_num()],
            spindle_velocity: [self.velocity[0].to_num(), self.velocity[1].to_num()],
            spin: match self.spin_mode {
                SpinMode::Speed => Spin::Speed(s),
                SpinMode::Torque => Spin::Torque(s),
            },
            friction: self.friction.to_num(),
            road,
        }
    }
}

/// One output frame: the node's answer to an input frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct OutputFrame {
    /// The sequence number of the input frame this answers.
    pub seq: u32,
    /// The model's status flags (`ringtire::reduced::Flags`).
    pub model_flags: u8,
    /// The frame's own status: [`OutputFrame::SATURATED`].
    pub status: u8,
    /// Spindle forces `(Fx, Fz)`, N.
    pub force: [I32F32; 2],
    /// Moment about +y, N·m.
    pub moment: I32F32,
    /// Wheel spin rate after the step, rad/s.
    pub spin: I16F16,
}

/// `v` as fixed point: NaN as 0, out of range saturated; `sat` is set in either case.
fn fix_saturating<F: fixed::traits::Fixed>(v: f32, sat: &mut bool) -> F {
    match F::checked_from_num(v) {
        Some(x) => x,
        None => {
            *sat = true;
            if v.is_nan() {
                F::ZERO
            } else if v > 0.0 {
                F::MAX
            } else {
                F::MIN
            }
        }
    }
}

impl OutputFrame {
    /// Length in bytes.
    pub const LEN: usize = 40;
    /// The kind byte.
    pub const KIND: u8 = b'O';
    /// Status bit: a value was NaN (sent as 0) or out of range (saturated).
    pub const SATURATED: u8 = 1;

    /// The frame answering input `seq` with the model's output.
    #[must_use]
    pub fn from_output(seq: u32, o: &Output<f32>) -> Self {
        let mut sat = false;
        let force = [
            fix_saturating(o.fx, &mut sat),
            fix_saturating(o.fz, &mut sat),
        ];
        let moment = fix_saturating(o.my, &mut sat);
        let spin = fix_saturating(o.spin, &mut sat);
        Self {
            seq,
            model_flags: o.flags.0,
            status: if sat { Self::SATURATED } else { 0 },
            force,
            moment,
            spin,
        }
    }

    /// The model flags.
    #[must_use]
    pub const fn flags(&self) -> Flags {
        Flags(self.model_flags)
    }

    /// The frame's bytes, CRC included.
    #[must_use]
    pub fn encode(&self) -> [u8; Self::LEN] {
        let mut b = [0u8; Self::LEN];
        b[0] = Self::KIND;
        b[1] = VERSION;
        b[2] = self.model_flags;
        b[3] = self.status;
        put(&mut b, 4, &self.seq.to_le_bytes());
        put(&mut b, 8, &self.force[0].to_le_bytes());
        put(&mut b, 16, &self.force[1].to_le_bytes());
        put(&mut b, 24, &self.moment.to_le_bytes());
        put(&mut b, 32, &self.spin.to_le_bytes());
        seal(&mut b);
        b
    }

    /// The frame in `b`.
    ///
    /// # Errors
    /// A bad CRC (checked first), kind or version, or unknown status bits.
    pub fn decode(b: &[u8; Self::LEN]) -> Result<Self, FrameError> {
        check(b, Self::KIND)?;
        if b[3] & !Self::SATURATED != 0 {
            return Err(FrameError::Reserved);
        }
        Ok(Self {
            seq: u32::from_le_bytes(take(b, 4)),
            model_flags: b[2],
            status: b[3],
            force: [
                I32F32::from_le_bytes(take(b, 8)),
                I32F32::from_le_bytes(take(b, 16)),
            ],
            moment: I32F32::from_le_bytes(take(b, 24)),
            spin: I16F16::from_le_bytes(take(b, 32)),
        })
    }
}
