//! The files of the QEMU replay of `firmware-example/` (see "Firmware example" in the README).
//!
//! **Inputs file** (written by `ringtire replay export`, read by the firmware's replay build
//! through semihosting): an [`InputsHeader`], the road's samples (`road_samples` × f32,
//! little-endian: heights in m, every `road_dx` m from `road_x0`, linearly interpolated, zero
//! outside), then `steps` [`InputFrame`](crate::InputFrame)s.
//!
//! **Trace file** (written by the firmware, read by `ringtire replay check`): a
//! [`TraceHeader`], then one [`TraceRecord`] per step: the raw `f32` bits of the model's output,
//! so that the host compares bits, not values rounded to the output frame's resolution. The
//! firmware also writes the output frames themselves to a third file, and the host checks
//! those too.
//!
//! All integers and floats are little-endian.

use crate::crc32;
use ringtire::reduced::{Flags, Output};

/// The version of both files.
pub const VERSION: u16 = 1;
/// The most road samples a replay may carry (the firmware's buffer).
pub const MAX_ROAD_SAMPLES: u32 = 1024;

/// Why a replay file header was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ReplayError {
    /// Not this kind of file.
    Magic,
    /// Unsupported version.
    Version(u16),
    /// The header's CRC-32 does not match.
    HeaderCrc,
    /// A reserved field is not zero.
    Reserved,
    /// The road has no samples, more than [`MAX_ROAD_SAMPLES`], or a bad start or spacing.
    Road,
}

impl core::fmt::Display for ReplayError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ReplayError::Magic => write!(f, "not a ringtire replay file (bad magic)"),
            ReplayError::Version(v) => {
                write!(f, "replay file version {v}, expected {VERSION}")
            }
            ReplayError::HeaderCrc => write!(f, "the header's CRC-32 does not match"),
            ReplayError::Reserved => write!(f, "a reserved header field is not zero"),
            ReplayError::Road => write!(
                f,
                "the road must have 2..={MAX_ROAD_SAMPLES} samples, a finite start and a positive spacing"
            ),
        }
    }
}

fn u16_at<const L: usize>(b: &[u8; L], at: usize) -> u16 {
    u16::from_le_bytes(crate::take(b, at))
}

fn u32_at<const L: usize>(b: &[u8; L], at: usize) -> u32 {
    u32::from_le_bytes(crate::take(b, at))
}

/// The inputs file's 32-byte header.
///
/// | offset | size | field                                       |
/// |-------:|-----:|---------------------------------------------|
/// |      0 |    4 | magic `b"RTRI"`                             |
/// |      4 |    2 | version, u16 (= [`VERSION`])                |
/// |      6 |    2 | reserved, 0                                 |
/// |      8 |    4 | steps (input frames), u32                   |
/// |     12 |    4 | road start x0, f32, m                       |
/// |     16 |    4 | road spacing dx, f32, m                     |
/// |     20 |    4 | road samples, u32                           |
/// |     24 |    4 | CRC-32 of the road samples' bytes           |
/// |     28 |    4 | CRC-32 of bytes 0..28                       |
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct InputsHeader {
    /// Number of input frames after the road.
    pub steps: u32,
    /// Road start, m.
    pub road_x0: f32,
    /// Road sample spacing, m.
    pub road_dx: f32,
    /// Number of road samples.
    pub road_samples: u32,
    /// CRC-32 of the road samples' bytes.
    pub road_crc: u32,
}

impl InputsHeader {
    /// Length in bytes.
    pub const LEN: usize = 32;
    /// Magic.
    pub const MAGIC: [u8; 4] = *b"RTRI";

    /// The header's bytes.
    #[must_use]
    pub fn encode(&self) -> [u8; Self::LEN] {
        let mut b = [0u8; Self::LEN];
        crate::put(&mut b, 0, &Self::MAGIC);
        crate::put(&mut b, 4, &VERSION.to_le_bytes());
        crate::put(&mut b, 8, &self.steps.to_le_bytes());
        crate::put(&mut b, 12, &self.road_x0.to_bits().to_le_bytes());
        crate::put(&mut b, 16, &self.road_dx.to_bits().to_le_bytes());
        crate::put(&mut b, 20, &self.road_samples.to_le_bytes());
        crate::put(&mut b, 24, &self.road_crc.to_le_bytes());
        let crc = crc32(b.get(..28).unwrap_or(&[]));
        crate::put(&mut b, 28, &crc.to_le_bytes());
        b
    }

    /// The header in `b`.
    ///
    /// # Errors
    /// Bad magic, version, header CRC, reserved field or road description.
    pub fn decode(b: &[u8; Self::LEN]) -> Result<Self, ReplayError> {
        if crate::take::<32, 4>(b, 0) != Self::MAGIC {
            return Err(ReplayError::Magic);
        }
        if crc32(b.get(..28).unwrap_or(&[])) != u32_at(b, 28) {
            return Err(ReplayError::HeaderCrc);
        }
        let v = u16_at(b, 4);
        if v != VERSION {
            return Err(ReplayError::Version(v));
        }
        if u16_at(b, 6) != 0 {
            return Err(ReplayError::Reserved);
        }
        let h = Self {
            steps: u32_at(b, 8),
            road_x0: f32::from_bits(u32_at(b, 12)),
            road_dx: f32::from_bits(u32_at(b, 16)),
            road_samples: u32_at(b, 20),
            road_crc: u32_at(b, 24),
        };
        let road_ok = (2..=MAX_ROAD_SAMPLES).contains(&h.road_samples)
            && h.road_x0.is_finite()
            && h.road_dx.is_finite()
            && h.road_dx > 0.0;
        if !road_ok {
            return Err(ReplayError::Road);
        }
        Ok(h)
    }
}

/// The trace file's 16-byte header.
///
/// | offset | size | field                                         |
/// |-------:|-----:|-----------------------------------------------|
/// |      0 |    4 | magic `b"RTRT"`                               |
/// |      4 |    2 | version, u16 (= [`VERSION`])                  |
/// |      6 |    2 | `N`, ring modes, u16                          |
/// |      8 |    2 | `M`, contact elements, u16                    |
/// |     10 |    2 | reserved, 0                                   |
/// |     12 |    4 | payload CRC-32 of the coefficients stepped    |
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct TraceHeader {
    /// Ring modes.
    pub n: u16,
    /// Contact elements.
    pub m: u16,
    /// `Coefficients::payload_crc` of the coefficients the firmware stepped.
    pub coefficients_crc: u32,
}

impl TraceHeader {
    /// Length in bytes.
    pub const LEN: usize = 16;
    /// Magic.
    pub const MAGIC: [u8; 4] = *b"RTRT";

    /// The header's bytes.
    #[must_use]
    pub fn encode(&self) -> [u8; Self::LEN] {
        let mut b = [0u8; Self::LEN];
        crate::put(&mut b, 0, &Self::MAGIC);
        crate::put(&mut b, 4, &VERSION.to_le_bytes());
        crate::put(&mut b, 6, &self.n.to_le_bytes());
        crate::put(&mut b, 8, &self.m.to_le_bytes());
        crate::put(&mut b, 12, &self.coefficients_crc.to_le_bytes());
        b
    }

    /// The header in `b`.
    ///
    /// # Errors
    /// Bad magic, version or reserved field.
    pub fn decode(b: &[u8; Self::LEN]) -> Result<Self, ReplayError> {
        if crate::take::<16, 4>(b, 0) != Self::MAGIC {
            return Err(ReplayError::Magic);
        }
        let v = u16_at(b, 4);
        if v != VERSION {
            return Err(ReplayError::Version(v));
        }
        if u16_at(b, 10) != 0 {
            return Err(ReplayError::Reserved);
        }
        Ok(Self {
            n: u16_at(b, 6),
            m: u16_at(b, 8),
            coefficients_crc: u32_at(b, 12),
        })
    }
}

/// One step of the trace: the raw `f32` bits of the model's output.
///
/// Bytes: sequence u32; then the bits of `fx`, `fz`, `my`, `contact_length`,
/// `rolling_radius`, `spin` (u32 each); the flags byte; three zero bytes. 32 bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct TraceRecord {
    /// Sequence number of the input frame.
    pub seq: u32,
    /// Bits of `fx, fz, my, contact_length, rolling_radius, spin`.
    pub bits: [u32; 6],
    /// Model flags.
    pub flags: u8,
}

impl TraceRecord {
    /// Length in bytes.
    pub const LEN: usize = 32;

    /// The record of the output of step `seq`.
    #[must_use]
    pub fn new(seq: u32, o: &Output<f32>) -> Self {
        Self {
            seq,
            bits: [
                o.fx.to_bits(),
                o.fz.to_bits(),
                o.my.to_bits(),
                o.contact_length.to_bits(),
                o.rolling_radius.to_bits(),
                o.spin.to_bits(),
            ],
            flags: o.flags.0,
        }
    }

    /// The output, from the bits.
    #[must_use]
    pub fn output(&self) -> Output<f32> {
        let f = |i: usize| f32::from_bits(self.bits[i]);
        Output {
            fx: f(0),
            fz: f(1),
            my: f(2),
            contact_length: f(3),
            rolling_radius: f(4),
            spin: f(5),
            flags: Flags(self.flags),
        }
    }

    /// The bits, each NaN replaced by the canonical quiet NaN `0x7fc00000` (NaN payloads
    /// differ between targets; everything else must not).
    #[must_use]
    pub fn canonical_bits(&self) -> [u32; 6] {
        self.bits.map(|b| {
            if f32::from_bits(b).is_nan() {
                0x7fc0_0000
            } else {
                b
            }
        })
    }

    /// The record's bytes.
    #[must_use]
    pub fn encode(&self) -> [u8; Self::LEN] {
        let mut b = [0u8; Self::LEN];
        crate::put(&mut b, 0, &self.seq.to_le_bytes());
        for (i, v) in self.bits.iter().enumerate() {
            crate::put(&mut b, 4 + 4 * i, &v.to_le_bytes());
        }
        b[28] = self.flags;
        b
    }

    /// The record in `b`.
    ///
    /// # Errors
    /// [`ReplayError::Reserved`] if a padding byte is not zero.
    pub fn decode(b: &[u8; Self::LEN]) -> Result<Self, ReplayError> {
        if b[29] != 0 || b[30] != 0 || b[31] != 0 {
            return Err(ReplayError::Reserved);
        }
        Ok(Self {
            seq: u32_at(b, 0),
            bits: core::array::from_fn(|i| u32_at(b, 4 + 4 * i)),
            flags: b[28],
        })
    }
}
