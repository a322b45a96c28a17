//! Export and import of the reduced model's [`Coefficients`]: a compact, checked binary blob,
//! and Rust source for a bit-identical `static`.
//!
//! # Blob layout
//!
//! A 32-byte header, then the payload. Everything is little-endian.
//!
//! | offset | size | field                                                    |
//! |-------:|-----:|----------------------------------------------------------|
//! |      0 |    4 | magic `b"RTCF"`                                          |
//! |      4 |    2 | format version, u16 (= [`VERSION`])                      |
//! |      6 |    1 | scalar kind, u8: 4 = `f32`, 8 = `f64`                    |
//! |      7 |    1 | reserved, 0                                              |
//! |      8 |    2 | `N` (ring modes), u16                                    |
//! |     10 |    2 | `M` (contact elements), u16                              |
//! |     12 |    8 | `rate_hz`, the bits of an f64                            |
//! |     20 |    4 | payload length in bytes, u32                             |
//! |     24 |    4 | CRC-32 (IEEE 802.3) of the payload, u32                  |
//! |     28 |    4 | reserved, 0                                              |
//!
//! The payload is every field of [`Coefficients`] but `rate_hz`, in declaration order, arrays
//! flattened row-major, each value as the little-endian bytes of the scalar type.
//!
//! [`Coefficients::from_blob`] refuses a blob that is not exactly what it expects: magic,
//! version, scalar type, shape, length, checksum, reserved bytes, finite values, and a rate
//! that agrees with the payload's step.

use super::coefficients::{Coefficients, RATE_RANGE_HZ};
use crate::float::Float;

/// The blob's first four bytes.
pub const MAGIC: [u8; 4] = *b"RTCF";
/// The format version written and accepted.
pub const VERSION: u16 = 4;
/// Length of the header, bytes.
pub const HEADER_LEN: usize = 32;

/// Number of payload values of `Coefficients<_, N, M>`.
const fn value_count(n: usize, m: usize) -> usize {
    // 8 scalars, 7 arrays of N, 3 scalars, gt and tv (N), 5 scalars, er (M×2), cs and sn
    // (M×N), res and res_slope (2×M), 15 scalars.
    8 + 7 * n + 3 + 2 * n + 5 + 2 * m + 2 * m * n + 4 * m + 15
}

/// Why a blob could not be written or read.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum BlobError {
    /// The blob does not start with `b"RTCF"`.
    BadMagic,
    /// The format version is not [`VERSION`].
    UnsupportedVersion(u16),
    /// The scalar type differs: 4 = `f32`, 8 = `f64`.
    ScalarKind {
        /// The kind of the type read into.
        expected: u8,
        /// The kind in the blob.
        found: u8,
    },
    /// The blob was made for another number of modes or contact elements.
    Shape {
        /// `N` of the type read into.
        expected_n: u16,
        /// `M` of the type read into.
        expected_m: u16,
        /// `N` in the blob.
        found_n: u16,
        /// `M` in the blob.
        found_m: u16,
    },
    /// The blob's length, in bytes, header included, differs from the length of this type's
    /// blob. `found` is the length of the bytes given, or, when they have the right length
    /// but the header says otherwise, the header length plus the payload length in the header.
    Length {
        /// The length of this type's blob.
        expected: usize,
        /// The length found.
        found: usize,
    },
    /// The payload's CRC-32 differs from the one in the header.
    Checksum {
        /// The CRC in the header.
        expected: u32,
        /// The CRC of the payload.
        found: u32,
    },
    /// The output buffer is too short.
    BufferTooSmall {
        /// Bytes needed.
        needed: usize,
        /// Bytes given.
        got: usize,
    },
    /// A payload value is NaN or infinite.
    NonFinite,
    /// A reserved header byte is not zero.
    Reserved,
    /// The header's rate is not finite, outside [`RATE_RANGE_HZ`], or disagrees with the
    /// payload's step.
    Rate(f64),
}

impl core::fmt::Display for BlobError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            BlobError::BadMagic => write!(f, "not a ringtire coefficient blob (bad magic)"),
            BlobError::UnsupportedVersion(v) => {
                write!(
                    f,
                    "unsupported blob format version {v} (expected {VERSION})"
                )
            }
            BlobError::ScalarKind { expected, found } => write!(
                f,
                "the blob holds {}-byte scalars, expected {}-byte ({})",
                found,
                expected,
                kind_name(*expected)
            ),
            BlobError::Shape {
                expected_n,
                expected_m,
                found_n,
                found_m,
            } => write!(
                f,
                "the blob has N = {found_n} modes and M = {found_m} contact elements, expected N = {expected_n}, M = {expected_m}"
            ),
            BlobError::Length { expected, found } => {
                write!(f, "the blob is {found} bytes long, expected {expected}")
            }
            BlobError::Checksum { expected, found } => write!(
                f,
                "the payload's CRC-32 is {found:#010x}, the header says {expected:#010x}: the blob is corrupted"
            ),
            BlobError::BufferTooSmall { needed, got } => {
                write!(
                    f,
                    "the output buffer has {got} bytes, the blob needs {needed}"
                )
            }
            BlobError::NonFinite => write!(f, "a coefficient is NaN or infinite"),
            BlobError::Reserved => write!(f, "a reserved header byte is not zero"),
            BlobError::Rate(r) => write!(
                f,
                "the blob's rate {r} Hz is outside {}..={} Hz or disagrees with its step",
                RATE_RANGE_HZ.0, RATE_RANGE_HZ.1
            ),
        }
    }
}

fn kind_name(kind: u8) -> &'static str {
    match kind {
        4 => "f32",
        8 => "f64",
        _ => "unknown",
    }
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// A scalar type that blobs hold: `f32` or `f64`.
pub trait BlobScalar: Copy + sealed::Sealed {
    /// The header's scalar kind: the size in bytes.
    const KIND: u8;
    /// The size in bytes.
    const SIZE: usize;
    /// The type's name in Rust source.
    const TYPE_NAME: &'static str;
    /// The little-endian bytes.
    type Bytes: AsRef<[u8]>;
    /// The little-endian bytes of the value.
    fn to_le(self) -> Self::Bytes;
    /// The value of `SIZE` little-endian bytes; `None` for any other length.
    fn from_le(bytes: &[u8]) -> Option<Self>;
}

impl BlobScalar for f32 {
    const KIND: u8 = 4;
    const SIZE: usize = 4;
    const TYPE_NAME: &'static str = "f32";
    type Bytes = [u8; 4];
    #[inline]
    fn to_le(self) -> [u8; 4] {
        self.to_le_bytes()
    }
    #[inline]
    fn from_le(bytes: &[u8]) -> Option<Self> {
        <[u8; 4]>::try_from(bytes).ok().map(f32::from_le_bytes)
    }
}

impl BlobScalar for f64 {
    const KIND: u8 = 8;
    const SIZE: usize = 8;
    const TYPE_NAME: &'static str = "f64";
    type Bytes = [u8; 8];
    #[inline]
    fn to_le(self) -> [u8; 8] {
        self.to_le_bytes()
    }
    #[inline]
    fn from_le(bytes: &[u8]) -> Option<Self> {
        <[u8; 8]>::try_from(bytes).ok().map(f64::from_le_bytes)
    }
}

use crate::crc::Crc32;
/// CRC-32 (IEEE 802.3, as zlib and PNG) of `bytes`: the blob's checksum.
pub use crate::crc::crc32;

/// Copies `src` to the start of `dst`, as far as both go (never panics).
fn put(dst: &mut [u8], src: &[u8]) {
    for (d, s) in dst.iter_mut().zip(src) {
        *d = *s;
    }
}

fn le_u16(b: &[u8], at: usize) -> u16 {
    let mut a = [0; 2];
    put(&mut a, b.get(at..).unwrap_or(&[]));
    u16::from_le_bytes(a)
}

fn le_u32(b: &[u8], at: usize) -> u32 {
    let mut a = [0; 4];
    put(&mut a, b.get(at..).unwrap_or(&[]));
    u32::from_le_bytes(a)
}

fn le_u64(b: &[u8], at: usize) -> u64 {
    let mut a = [0; 8];
    put(&mut a, b.get(at..).unwrap_or(&[]));
    u64::from_le_bytes(a)
}

/// Number of fields in the payload.
const FIELDS: usize = 45;

/// Field names, payload order (the declaration order), and their layout.
const FIELD_NAMES: [(&str, ShapeOf); FIELDS] = [
    ("dt", ShapeOf::Scalar),
    ("inv_dt", ShapeOf::Scalar),
    ("r", ShapeOf::Scalar),
    ("tread", ShapeOf::Scalar),
    ("mb", ShapeOf::Scalar),
    ("ib", ShapeOf::Scalar),
    ("inv_ib", ShapeOf::Scalar),
    ("inv_iw", ShapeOf::Scalar),
    ("kw", ShapeOf::Array),
    ("g", ShapeOf::Array),
    ("h", ShapeOf::Array),
    ("c", ShapeOf::Array),
    ("nf", ShapeOf::Array),
    ("inv_n", ShapeOf::Array),
    ("inv_m", ShapeOf::Array),
    ("k0", ShapeOf::Scalar),
    ("c0", ShapeOf::Scalar),
    ("k1", ShapeOf::Scalar),
    ("gt", ShapeOf::Array),
    ("tv", ShapeOf::Array),
    ("kr_psi", ShapeOf::Scalar),
    ("inv_2r", ShapeOf::Scalar),
    ("inv_4r", ShapeOf::Scalar),
    ("kr_wpsi", ShapeOf::Scalar),
    ("fr_floor", ShapeOf::Scalar),
    ("er", ShapeOf::MatrixTwo),
    ("cs", ShapeOf::MatrixM),
    ("sn", ShapeOf::MatrixM),
    ("res", ShapeOf::MatrixM),
    ("res_slope", ShapeOf::MatrixM),
    ("res_max", ShapeOf::Scalar),
    ("kn", ShapeOf::Scalar),
    ("cn", ShapeOf::Scalar),
    ("ks", ShapeOf::Scalar),
    ("inv_ks", ShapeOf::Scalar),
    ("csh", ShapeOf::Scalar),
    ("mu_ratio", ShapeOf::Scalar),
    ("inv_vs", ShapeOf::Scalar),
    ("dphi", ShapeOf::Scalar),
    ("inv_dphi", ShapeOf::Scalar),
    ("arc", ShapeOf::Scalar),
    ("sub_angle", ShapeOf::Scalar),
    ("sub_cos", ShapeOf::Scalar),
    ("sub_sin", ShapeOf::Scalar),
    ("max_speed", ShapeOf::Scalar),
];

/// How a field is laid out, for the Rust source.
#[derive(Clone, Copy)]
enum ShapeOf {
    Scalar,
    Array,
    /// Rows of two.
    MatrixTwo,
    /// Rows of `M`.
    MatrixM,
}

/// Whether `name` is a plain Rust identifier (ASCII).
fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    let first_ok = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    first_ok && name != "_" && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

impl<T: Float, const N: usize, const M: usize> Coefficients<T, N, M> {
    /// Builds the coefficients from their fields, in declaration order, unchecked. For the
    /// Rust source of [`Coefficients::to_rust_source`] only: use [`Coefficients::new`].
    #[doc(hidden)]
    #[allow(
        clippy::too_many_arguments,
        clippy::similar_names,
        clippy::many_single_char_names
    )]
    #[must_use]
    pub const fn from_raw_parts(
        dt: T,
        inv_dt: T,
        r: T,
        tread: T,
        mb: T,
        ib: T,
        inv_ib: T,
        inv_iw: T,
        kw: [T; N],
        g: [T; N],
        h: [T; N],
        c: [T; N],
        nf: [T; N],
        inv_n: [T; N],
        inv_m: [T; N],
        k0: T,
        c0: T,
        k1: T,
        gt: [T; N],
        tv: [T; N],
        kr_psi: T,
        inv_2r: T,
        inv_4r: T,
        kr_wpsi: T,
        fr_floor: T,
        er: [[T; 2]; M],
        cs: [[T; M]; N],
        sn: [[T; M]; N],
        res: [[T; M]; 2],
        res_slope: [[T; M]; 2],
        res_max: T,
        kn: T,
        cn: T,
        ks: T,
        inv_ks: T,
        csh: T,
        mu_ratio: T,
        inv_vs: T,
        dphi: T,
        inv_dphi: T,
        arc: T,
        sub_angle: T,
        sub_cos: T,
        sub_sin: T,
        max_speed: T,
        rate_hz: f64,
    ) -> Self {
        Self {
            dt,
            inv_dt,
            r,
            tread,
            mb,
            ib,
            inv_ib,
            inv_iw,
            kw,
            g,
            h,
            c,
            nf,
            inv_n,
            inv_m,
            k0,
            c0,
            k1,
            gt,
            tv,
            kr_psi,
            inv_2r,
            inv_4r,
            kr_wpsi,
            fr_floor,
            er,
            cs,
            sn,
            res,
            res_slope,
            res_max,
            kn,
            cn,
            ks,
            inv_ks,
            csh,
            mu_ratio,
            inv_vs,
            dphi,
            inv_dphi,
            arc,
            sub_angle,
            sub_cos,
            sub_sin,
            max_speed,
            rate_hz,
        }
    }

    /// Every field but `rate_hz`, as slices, in declaration order.
    fn sections(&self) -> [&[T]; FIELDS] {
        use core::slice::from_ref as one;
        [
            one(&self.dt),
            one(&self.inv_dt),
            one(&self.r),
            one(&self.tread),
            one(&self.mb),
            one(&self.ib),
            one(&self.inv_ib),
            one(&self.inv_iw),
            &self.kw,
            &self.g,
            &self.h,
            &self.c,
            &self.nf,
            &self.inv_n,
            &self.inv_m,
            one(&self.k0),
            one(&self.c0),
            one(&self.k1),
            &self.gt,
            &self.tv,
            one(&self.kr_psi),
            one(&self.inv_2r),
            one(&self.inv_4r),
            one(&self.kr_wpsi),
            one(&self.fr_floor),
            self.er.as_flattened(),
            self.cs.as_flattened(),
            self.sn.as_flattened(),
            self.res.as_flattened(),
            self.res_slope.as_flattened(),
            one(&self.res_max),
            one(&self.kn),
            one(&self.cn),
            one(&self.ks),
            one(&self.inv_ks),
            one(&self.csh),
            one(&self.mu_ratio),
            one(&self.inv_vs),
            one(&self.dphi),
            one(&self.inv_dphi),
            one(&self.arc),
            one(&self.sub_angle),
            one(&self.sub_cos),
            one(&self.sub_sin),
            one(&self.max_speed),
        ]
    }

    /// As [`Self::sections`], mutable.
    fn sections_mut(&mut self) -> [&mut [T]; FIELDS] {
        use core::slice::from_mut as one;
        [
            one(&mut self.dt),
            one(&mut self.inv_dt),
            one(&mut self.r),
            one(&mut self.tread),
            one(&mut self.mb),
            one(&mut self.ib),
            one(&mut self.inv_ib),
            one(&mut self.inv_iw),
            &mut self.kw,
            &mut self.g,
            &mut self.h,
            &mut self.c,
            &mut self.nf,
            &mut self.inv_n,
            &mut self.inv_m,
            one(&mut self.k0),
            one(&mut self.c0),
            one(&mut self.k1),
            &mut self.gt,
            &mut self.tv,
            one(&mut self.kr_psi),
            one(&mut self.inv_2r),
            one(&mut self.inv_4r),
            one(&mut self.kr_wpsi),
            one(&mut self.fr_floor),
            self.er.as_flattened_mut(),
            self.cs.as_flattened_mut(),
            self.sn.as_flattened_mut(),
            self.res.as_flattened_mut(),
            self.res_slope.as_flattened_mut(),
            one(&mut self.res_max),
            one(&mut self.kn),
            one(&mut self.cn),
            one(&mut self.ks),
            one(&mut self.inv_ks),
            one(&mut self.csh),
            one(&mut self.mu_ratio),
            one(&mut self.inv_vs),
            one(&mut self.dphi),
            one(&mut self.inv_dphi),
            one(&mut self.arc),
            one(&mut self.sub_angle),
            one(&mut self.sub_cos),
            one(&mut self.sub_sin),
            one(&mut self.max_speed),
        ]
    }

    /// Every payload value, in order.
    fn values(&self) -> impl Iterator<Item = T> + '_ {
        self.sections().into_iter().flatten().copied()
    }
}

impl<T: Float + BlobScalar, const N: usize, const M: usize> Coefficients<T, N, M> {
    /// Length of this type's blob, header included, bytes.
    #[must_use]
    pub const fn blob_len() -> usize {
        const { assert!(N >= 1 && N <= 64, "N (ring modes) must be in 1..=64") };
        const {
            assert!(
                M >= 2 && M <= 256,
                "M (contact elements) must be in 2..=256"
            )
        };
        HEADER_LEN + value_count(N, M) * T::SIZE
    }

    /// Length of the payload, bytes.
    const fn payload_len() -> usize {
        Self::blob_len() - HEADER_LEN
    }

    /// CRC-32 of the payload, as the blob's header holds it.
    #[must_use]
    pub fn payload_crc(&self) -> u32 {
        let mut crc = Crc32::new();
        for v in self.values() {
            crc.update(v.to_le().as_ref());
        }
        crc.finish()
    }

    /// Writes the blob to the start of `out`; returns its length, [`Self::blob_len`].
    ///
    /// # Errors
    /// [`BlobError::BufferTooSmall`] when `out` is shorter than [`Self::blob_len`];
    /// [`BlobError::NonFinite`] when a value is NaN or infinite. Nothing is written then.
    pub fn write_blob(&self, out: &mut [u8]) -> Result<usize, BlobError> {
        let len = Self::blob_len();
        let got = out.len();
        let Some(blob) = out.get_mut(..len) else {
            return Err(BlobError::BufferTooSmall { needed: len, got });
        };
        if !self.values().all(Float::is_finite) {
            return Err(BlobError::NonFinite);
        }
        let (header, payload) = blob.split_at_mut(HEADER_LEN.min(len));
        for (chunk, v) in payload.chunks_exact_mut(T::SIZE).zip(self.values()) {
            put(chunk, v.to_le().as_ref());
        }
        let crc = crc32(payload);
        header.fill(0);
        put(header, &MAGIC);
        put(
            header.get_mut(4..).unwrap_or_default(),
            &VERSION.to_le_bytes(),
        );
        put(header.get_mut(6..).unwrap_or_default(), &[T::KIND, 0]);
        // N <= 64 and M <= 256 (checked when compiling `blob_len`): no truncation.
        put(
            header.get_mut(8..).unwrap_or_default(),
            &(N as u16).to_le_bytes(),
        );
        put(
            header.get_mut(10..).unwrap_or_default(),
            &(M as u16).to_le_bytes(),
        );
        put(
            header.get_mut(12..).unwrap_or_default(),
            &self.rate_hz.to_bits().to_le_bytes(),
        );
        put(
            header.get_mut(20..).unwrap_or_default(),
            &(Self::payload_len() as u32).to_le_bytes(),
        );
        put(header.get_mut(24..).unwrap_or_default(), &crc.to_le_bytes());
        Ok(len)
    }

    /// Reads a blob written by [`Self::write_blob`] for the same `T`, `N` and `M`. No
    /// allocation: the coefficients are built in place.
    ///
    /// The checks, in order: magic, length of the header, version, scalar kind, shape, reserved
    /// bytes, lengths, checksum, finite values, rate.
    ///
    /// # Errors
    /// The first [`BlobError`] found; the blob is refused as a whole.
    pub fn from_blob(bytes: &[u8]) -> Result<Self, BlobError> {
        let expected_len = Self::blob_len();
        if bytes.get(..4).is_some_and(|m| m != MAGIC) {
            return Err(BlobError::BadMagic);
        }
        let Some(header) = bytes.get(..HEADER_LEN) else {
            return Err(BlobError::Length {
                expected: expected_len,
                found: bytes.len(),
            });
        };
        let version = le_u16(header, 4);
        if version != VERSION {
            return Err(BlobError::UnsupportedVersion(version));
        }
        let kind = header.get(6).copied().unwrap_or(0);
        if kind != T::KIND {
            return Err(BlobError::ScalarKind {
                expected: T::KIND,
                found: kind,
            });
        }
        let (found_n, found_m) = (le_u16(header, 8), le_u16(header, 10));
        if usize::from(found_n) != N || usize::from(found_m) != M {
            return Err(BlobError::Shape {
                expected_n: N as u16,
                expected_m: M as u16,
                found_n,
                found_m,
            });
        }
        let reserved_zero = header.get(7) == Some(&0)
            && header.get(28..).is_some_and(|r| r.iter().all(|&b| b == 0));
        if !reserved_zero {
            return Err(BlobError::Reserved);
        }
        if bytes.len() != expected_len {
            return Err(BlobError::Length {
                expected: expected_len,
                found: bytes.len(),
            });
        }
        let header_payload = le_u32(header, 20) as usize;
        if header_payload != Self::payload_len() {
            return Err(BlobError::Length {
                expected: expected_len,
                found: HEADER_LEN.saturating_add(header_payload),
            });
        }
        let payload = bytes.get(HEADER_LEN..).unwrap_or_default();
        let (expected, found) = (le_u32(header, 24), crc32(payload));
        if expected != found {
            return Err(BlobError::Checksum { expected, found });
        }
        let rate_hz = f64::from_bits(le_u64(header, 12));
        let z = T::ZERO;
        let mut coeffs = Self::from_raw_parts(
            z,
            z,
            z,
            z,
            z,
            z,
            z,
            z,
            [z; N],
            [z; N],
            [z; N],
            [z; N],
            [z; N],
            [z; N],
            [z; N],
            z,
            z,
            z,
            [z; N],
            [z; N],
            z,
            z,
            z,
            z,
            z,
            [[z; 2]; M],
            [[z; M]; N],
            [[z; M]; N],
            [[z; M]; 2],
            [[z; M]; 2],
            z,
            z,
            z,
            z,
            z,
            z,
            z,
            z,
            z,
            z,
            z,
            z,
            z,
            z,
            z,
            rate_hz,
        );
        let mut chunks = payload.chunks_exact(T::SIZE);
        for v in coeffs.sections_mut().into_iter().flatten() {
            let value = chunks.next().and_then(T::from_le).unwrap_or(z);
            if !value.is_finite() {
                return Err(BlobError::NonFinite);
            }
            *v = value;
        }
        let rate_ok = rate_hz.is_finite()
            && (RATE_RANGE_HZ.0..=RATE_RANGE_HZ.1).contains(&rate_hz)
            && coeffs.inv_dt.bits() == T::from_f64(rate_hz).bits()
            && coeffs.dt.bits() == T::from_f64(1.0 / rate_hz).bits();
        if !rate_ok {
            return Err(BlobError::Rate(rate_hz));
        }
        Ok(coeffs)
    }

    /// Writes Rust source that defines `pub static {name}: ringtire::reduced::Coefficients<T, N,
    /// M>`, bit-identical to `self`: every value is written as `f32::from_bits(..)` or
    /// `f64::from_bits(..)`. The source uses nothing from `std`, so a `#![no_std]` crate can
    /// `include!` it.
    ///
    /// # Errors
    /// An error of `w`, or [`core::fmt::Error`] when `name` is not a Rust identifier.
    pub fn to_rust_source(&self, name: &str, w: &mut impl core::fmt::Write) -> core::fmt::Result {
        if !is_identifier(name) {
            return Err(core::fmt::Error);
        }
        let ty = T::TYPE_NAME;
        let digits = 2 * T::SIZE;
        let lit = |w: &mut dyn core::fmt::Write, v: T| -> core::fmt::Result {
            write!(w, "{ty}::from_bits(0x{:0digits$x})", v.bits())
        };
        writeln!(
            w,
            "// Generated by ringtire: reduced-model coefficients. Do not edit."
        )?;
        writeln!(
            w,
            "// {ty}, N = {N} ring modes, M = {M} contact elements, {} Hz; payload CRC-32 {:#010x}.",
            self.rate_hz,
            self.payload_crc()
        )?;
        writeln!(w, "// Every value is an exact bit pattern.")?;
        writeln!(w)?;
        writeln!(
            w,
            "/// Reduced-model coefficients ({ty}, N = {N}, M = {M}) at {} Hz.",
            self.rate_hz
        )?;
        writeln!(w, "#[rustfmt::skip]")?;
        writeln!(w, "#[allow(clippy::unreadable_literal)]")?;
        writeln!(
            w,
            "pub static {name}: ringtire::reduced::Coefficients<{ty}, {N}, {M}> = ringtire::reduced::Coefficients::from_raw_parts("
        )?;
        for ((field, shape), values) in FIELD_NAMES.iter().zip(self.sections()) {
            writeln!(w, "    // {field}")?;
            match shape {
                ShapeOf::Scalar => {
                    write!(w, "    ")?;
                    for &v in values {
                        lit(w, v)?;
                    }
                    writeln!(w, ",")?;
                }
                ShapeOf::Array => {
                    writeln!(w, "    [")?;
                    for &v in values {
                        write!(w, "        ")?;
                        lit(w, v)?;
                        writeln!(w, ",")?;
                    }
                    writeln!(w, "    ],")?;
                }
                ShapeOf::MatrixTwo | ShapeOf::MatrixM => {
                    let cols = if matches!(shape, ShapeOf::MatrixTwo) {
                        2
                    } else {
                        M
                    };
                    writeln!(w, "    [")?;
                    for row in values.chunks(cols.max(1)) {
                        write!(w, "        [")?;
                        for (i, &v) in row.iter().enumerate() {
                            if i > 0 {
                                write!(w, ", ")?;
                            }
                            lit(w, v)?;
                        }
                        writeln!(w, "],")?;
                    }
                    writeln!(w, "    ],")?;
                }
            }
        }
        writeln!(w, "    // rate_hz")?;
        writeln!(w, "    f64::from_bits(0x{:016x}),", self.rate_hz.to_bits())?;
        writeln!(w, ");")
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp, clippy::unwrap_used)]
mod tests {
    use super::*;
    use std::string::String;
    use std::vec;
    use std::vec::Vec;

    const N: usize = 8;
    const M: usize = 16;
    const RATE: f64 = 10_000.0;

    fn coeffs<T: Float + BlobScalar>() -> Coefficients<T, N, M> {
        Coefficients::new(&crate::reduced::params::p235(), RATE).unwrap()
    }

    fn blob<T: Float + BlobScalar>() -> Vec<u8> {
        let c = coeffs::<T>();
        let mut out = vec![0u8; Coefficients::<T, N, M>::blob_len() + 7];
        let len = c.write_blob(&mut out).unwrap();
        assert_eq!(len, Coefficients::<T, N, M>::blob_len());
        out.truncate(len);
        out
    }

    /// Every value's bits, and the rate's, in payload order.
    fn bits<T: Float + BlobScalar>(c: &Coefficients<T, N, M>) -> Vec<u64> {
        let mut v: Vec<u64> = c.values().map(Float::bits).collect();
        v.push(c.rate_hz.to_bits());
        v
    }

    fn set_crc(b: &mut [u8]) {
        let crc = crc32(&b[HEADER_LEN..]);
        b[24..28].copy_from_slice(&crc.to_le_bytes());
    }

    #[test]
    fn value_count_matches_fields() {
        let c = coeffs::<f32>();
        assert_eq!(c.values().count(), value_count(N, M));
        assert_eq!(
            Coefficients::<f32, N, M>::blob_len(),
            32 + 4 * (31 + 9 * N + 6 * M + 2 * M * N)
        );
        assert_eq!(
            Coefficients::<f64, N, M>::blob_len(),
            32 + 8 * (31 + 9 * N + 6 * M + 2 * M * N)
        );
    }

    fn round_trip<T: Float + BlobScalar>() {
        let c = coeffs::<T>();
        let b = blob::<T>();
        assert_eq!(&b[..4], b"RTCF");
        assert_eq!(u16::from_le_bytes([b[4], b[5]]), 4);
        assert_eq!(b[6], T::KIND);
        assert_eq!(b[7], 0);
        assert_eq!(u16::from_le_bytes([b[8], b[9]]), N as u16);
        assert_eq!(u16::from_le_bytes([b[10], b[11]]), M as u16);
        assert_eq!(
            f64::from_bits(u64::from_le_bytes(b[12..20].try_into().unwrap())),
            RATE
        );
        assert_eq!(
            u32::from_le_bytes(b[20..24].try_into().unwrap()) as usize,
            b.len() - 32
        );
        assert_eq!(
            u32::from_le_bytes(b[24..28].try_into().unwrap()),
            crc32(&b[32..])
        );
        assert_eq!(
            u32::from_le_bytes(b[24..28].try_into().unwrap()),
            c.payload_crc()
        );
        assert_eq!(&b[28..32], &[0; 4]);
        // The first payload value is dt.
        assert_eq!(
            T::from_le(&b[32..32 + T::SIZE]).unwrap().bits(),
            c.dt.bits()
        );
        let back = Coefficients::<T, N, M>::from_blob(&b).unwrap();
        assert_eq!(back, c);
        assert_eq!(bits(&back), bits(&c));
        assert_eq!(std::format!("{back:?}"), std::format!("{c:?}"));
    }

    #[test]
    fn round_trip_f32() {
        round_trip::<f32>();
    }

    #[test]
    fn round_trip_f64() {
        round_trip::<f64>();
    }

    fn every_payload_byte_flip_is_a_checksum_error<T: Float + BlobScalar>() {
        let good = blob::<T>();
        let crc = u32::from_le_bytes(good[24..28].try_into().unwrap());
        let mut b = good.clone();
        for i in HEADER_LEN..b.len() {
            for flip in [0x01u8, 0x80, 0xFF] {
                b[i] ^= flip;
                match Coefficients::<T, N, M>::from_blob(&b) {
                    Err(BlobError::Checksum { expected, found }) => {
                        assert_eq!(expected, crc);
                        assert_ne!(found, crc);
                    }
                    other => panic!("byte {i} ^ {flip:#x}: {other:?}"),
                }
                b[i] ^= flip;
            }
        }
        assert_eq!(b, good);
    }

    #[test]
    fn payload_flip_f32() {
        every_payload_byte_flip_is_a_checksum_error::<f32>();
    }

    #[test]
    fn payload_flip_f64() {
        every_payload_byte_flip_is_a_checksum_error::<f64>();
    }

    #[test]
    fn every_header_bit_flip_is_refused_f64() {
        let good = blob::<f64>();
        for i in 0..HEADER_LEN {
            for bit in 0..8 {
                let mut b = good.clone();
                b[i] ^= 1 << bit;
                assert!(
                    Coefficients::<f64, N, M>::from_blob(&b).is_err(),
                    "byte {i} bit {bit}"
                );
            }
        }
    }

    #[test]
    fn header_flips_outside_the_rate_are_refused_f32() {
        // In an f32 blob a flip of a low bit of the f64 rate can round to the same f32 step,
        // which the blob cannot tell; every other header bit is checked.
        let good = blob::<f32>();
        for i in (0..12).chain(20..HEADER_LEN) {
            for bit in 0..8 {
                let mut b = good.clone();
                b[i] ^= 1 << bit;
                assert!(
                    Coefficients::<f32, N, M>::from_blob(&b).is_err(),
                    "byte {i} bit {bit}"
                );
            }
        }
        // The rate's exponent and high mantissa bits are checked.
        for bit in 29..64 {
            let mut b = good.clone();
            let r = u64::from_le_bytes(b[12..20].try_into().unwrap()) ^ (1 << bit);
            b[12..20].copy_from_slice(&r.to_le_bytes());
            assert!(
                matches!(
                    Coefficients::<f32, N, M>::from_blob(&b),
                    Err(BlobError::Rate(_))
                ),
                "rate bit {bit}"
            );
        }
    }

    #[test]
    fn wrong_shape() {
        let b = blob::<f32>();
        assert_eq!(
            Coefficients::<f32, 7, 16>::from_blob(&b),
            Err(BlobError::Shape {
                expected_n: 7,
                expected_m: 16,
                found_n: 8,
                found_m: 16
            })
        );
        assert_eq!(
            Coefficients::<f32, 8, 17>::from_blob(&b),
            Err(BlobError::Shape {
                expected_n: 8,
                expected_m: 17,
                found_n: 8,
                found_m: 16
            })
        );
        let b = blob::<f64>();
        assert_eq!(
            Coefficients::<f64, 16, 8>::from_blob(&b),
            Err(BlobError::Shape {
                expected_n: 16,
                expected_m: 8,
                found_n: 8,
                found_m: 16
            })
        );
    }

    #[test]
    fn wrong_scalar_kind() {
        assert_eq!(
            Coefficients::<f64, N, M>::from_blob(&blob::<f32>()),
            Err(BlobError::ScalarKind {
                expected: 8,
                found: 4
            })
        );
        assert_eq!(
            Coefficients::<f32, N, M>::from_blob(&blob::<f64>()),
            Err(BlobError::ScalarKind {
                expected: 4,
                found: 8
            })
        );
    }

    fn truncated<T: Float + BlobScalar>() {
        let b = blob::<T>();
        let expected = b.len();
        for cut in [
            b.len() - 1,
            b.len() - T::SIZE,
            HEADER_LEN + 1,
            HEADER_LEN,
            HEADER_LEN - 1,
            4,
            0,
        ] {
            assert_eq!(
                Coefficients::<T, N, M>::from_blob(&b[..cut]),
                Err(BlobError::Length {
                    expected,
                    found: cut
                }),
                "cut at {cut}"
            );
        }
        // Trailing bytes are refused too.
        let mut long = b.clone();
        long.push(0);
        assert_eq!(
            Coefficients::<T, N, M>::from_blob(&long),
            Err(BlobError::Length {
                expected,
                found: expected + 1
            })
        );
        // So is a payload length in the header that disagrees.
        let mut b = b;
        b[20] ^= 1;
        assert!(matches!(
            Coefficients::<T, N, M>::from_blob(&b),
            Err(BlobError::Length { .. })
        ));
    }

    #[test]
    fn truncated_f32() {
        truncated::<f32>();
    }

    #[test]
    fn truncated_f64() {
        truncated::<f64>();
    }

    #[test]
    fn bad_magic() {
        let mut b = blob::<f32>();
        b[0] = b'X';
        assert_eq!(
            Coefficients::<f32, N, M>::from_blob(&b),
            Err(BlobError::BadMagic)
        );
        assert_eq!(
            Coefficients::<f32, N, M>::from_blob(b"NOPE"),
            Err(BlobError::BadMagic)
        );
        let mut b = blob::<f64>();
        b[3] = b'G';
        assert_eq!(
            Coefficients::<f64, N, M>::from_blob(&b),
            Err(BlobError::BadMagic)
        );
    }

    #[test]
    fn other_versions() {
        // Version 1 (before the moving contact elements) and any later one are refused.
        for v in [1u16, 2, VERSION + 1] {
            let mut b = blob::<f64>();
            b[4..6].copy_from_slice(&v.to_le_bytes());
            assert_eq!(
                Coefficients::<f64, N, M>::from_blob(&b),
                Err(BlobError::UnsupportedVersion(v))
            );
            let mut b = blob::<f32>();
            b[4..6].copy_from_slice(&v.to_le_bytes());
            assert_eq!(
                Coefficients::<f32, N, M>::from_blob(&b),
                Err(BlobError::UnsupportedVersion(v))
            );
        }
    }

    #[test]
    fn reserved_bytes() {
        for at in [7, 28, 31] {
            let mut b = blob::<f32>();
            b[at] = 1;
            assert_eq!(
                Coefficients::<f32, N, M>::from_blob(&b),
                Err(BlobError::Reserved),
                "byte {at}"
            );
        }
    }

    fn non_finite<T: Float + BlobScalar>(bad: T) {
        let good = blob::<T>();
        let count = value_count(N, M);
        for k in [0, 1, 9, count / 2, count - 1] {
            let mut b = good.clone();
            let at = HEADER_LEN + k * T::SIZE;
            b[at..at + T::SIZE].copy_from_slice(bad.to_le().as_ref());
            set_crc(&mut b);
            assert_eq!(
                Coefficients::<T, N, M>::from_blob(&b),
                Err(BlobError::NonFinite),
                "value {k}"
            );
        }
    }

    #[test]
    fn nan_and_infinity_are_refused() {
        non_finite(f32::NAN);
        non_finite(f32::INFINITY);
        non_finite(f64::NAN);
        non_finite(f64::NEG_INFINITY);
    }

    #[test]
    fn rate_must_agree() {
        for rate in [f64::NAN, f64::INFINITY, 500.0, 60_000.0, 20_000.0] {
            let mut b = blob::<f64>();
            b[12..20].copy_from_slice(&rate.to_bits().to_le_bytes());
            let r = Coefficients::<f64, N, M>::from_blob(&b);
            assert!(
                matches!(r, Err(BlobError::Rate(x)) if x.to_bits() == rate.to_bits()),
                "{rate}: {r:?}"
            );
        }
    }

    #[test]
    fn write_needs_room() {
        let c = coeffs::<f64>();
        let len = Coefficients::<f64, N, M>::blob_len();
        let mut out = vec![0xAAu8; len - 1];
        assert_eq!(
            c.write_blob(&mut out),
            Err(BlobError::BufferTooSmall {
                needed: len,
                got: len - 1
            })
        );
        assert!(out.iter().all(|&b| b == 0xAA), "nothing written");
        assert_eq!(
            c.write_blob(&mut []),
            Err(BlobError::BufferTooSmall {
                needed: len,
                got: 0
            })
        );
    }

    #[test]
    fn write_refuses_non_finite() {
        let mut c = coeffs::<f32>();
        c.cs[2][3] = f32::NAN;
        let mut out = vec![0u8; Coefficients::<f32, N, M>::blob_len()];
        assert_eq!(c.write_blob(&mut out), Err(BlobError::NonFinite));
    }

    /// Parses the `from_bits` literals of the generated source, in order.
    fn literals(src: &str, ty: &str) -> Vec<u64> {
        let pat = std::format!("{ty}::from_bits(0x");
        let mut out = Vec::new();
        let mut rest = src;
        while let Some(i) = rest.find(pat.as_str()) {
            rest = &rest[i + pat.len()..];
            let end = rest.find(')').unwrap();
            out.push(u64::from_str_radix(&rest[..end], 16).unwrap());
            rest = &rest[end..];
        }
        out
    }

    fn rust_source<T: Float + BlobScalar>() {
        let c = coeffs::<T>();
        let mut src = String::new();
        c.to_rust_source("P235_COEFFS", &mut src).unwrap();
        let head = std::format!(
            "pub static P235_COEFFS: ringtire::reduced::Coefficients<{}, 8, 16> = ringtire::reduced::Coefficients::from_raw_parts(",
            T::TYPE_NAME
        );
        assert!(src.contains(&head), "{src}");
        assert!(!src.contains("std"), "no std in the generated source");
        let mut got = literals(&src, T::TYPE_NAME);
        if T::SIZE == 4 {
            got.extend(literals(&src, "f64"));
        }
        assert_eq!(got, bits(&c));
        // Brackets balance, and the argument list closes once.
        assert_eq!(src.matches('[').count(), src.matches(']').count());
        assert_eq!(src.matches('(').count(), src.matches(')').count());
        assert!(src.trim_end().ends_with(");"));
        assert!(
            c.to_rust_source("not an ident", &mut String::new())
                .is_err()
        );
        assert!(c.to_rust_source("9x", &mut String::new()).is_err());
        assert!(c.to_rust_source("", &mut String::new()).is_err());
    }

    #[test]
    fn rust_source_f32() {
        rust_source::<f32>();
        let mut src = String::new();
        coeffs::<f32>().to_rust_source("X", &mut src).unwrap();
        assert!(src.contains("f32::from_bits(0x"));
    }

    #[test]
    fn rust_source_f64() {
        rust_source::<f64>();
    }

    #[test]
    fn raw_parts_rebuild_is_identical() {
        let c = coeffs::<f64>();
        let d = Coefficients::<f64, N, M>::from_raw_parts(
            c.dt,
            c.inv_dt,
            c.r,
            c.tread,
            c.mb,
            c.ib,
            c.inv_ib,
            c.inv_iw,
            c.kw,
            c.g,
            c.h,
            c.c,
            c.nf,
            c.inv_n,
            c.inv_m,
            c.k0,
            c.c0,
            c.k1,
            c.gt,
            c.tv,
            c.kr_psi,
            c.inv_2r,
            c.inv_4r,
            c.kr_wpsi,
            c.fr_floor,
            c.er,
            c.cs,
            c.sn,
            c.res,
            c.res_slope,
            c.res_max,
            c.kn,
            c.cn,
            c.ks,
            c.inv_ks,
            c.csh,
            c.mu_ratio,
            c.inv_vs,
            c.dphi,
            c.inv_dphi,
            c.arc,
            c.sub_angle,
            c.sub_cos,
            c.sub_sin,
            c.max_speed,
            c.rate_hz,
        );
        assert_eq!(bits(&d), bits(&c));
    }

    #[test]
    fn display_is_one_line() {
        let errors = [
            BlobError::BadMagic,
            BlobError::UnsupportedVersion(2),
            BlobError::ScalarKind {
                expected: 4,
                found: 8,
            },
            BlobError::Shape {
                expected_n: 8,
                expected_m: 16,
                found_n: 7,
                found_m: 16,
            },
            BlobError::Length {
                expected: 10,
                found: 9,
            },
            BlobError::Checksum {
                expected: 1,
                found: 2,
            },
            BlobError::BufferTooSmall { needed: 10, got: 9 },
            BlobError::NonFinite,
            BlobError::Reserved,
            BlobError::Rate(f64::NAN),
        ];
        for e in errors {
            let s = std::format!("{e}");
            assert!(!s.is_empty() && !s.contains('\n'), "{s}");
        }
    }
}
