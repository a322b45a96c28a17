//! The floating-point types the real-time model runs on: `f32` and `f64`.
//!
//! Every operation the step uses is IEEE-754 basic arithmetic or a correctly rounded square
//! root (from `libm`, or from the standard library with the `std` feature), so the same inputs
//! give the same bits on every target. No fused multiply-add is used (Rust never fuses on its
//! own).

use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real number type for the reduced model.
pub trait Float:
    Copy
    + PartialOrd
    + Default
    + core::fmt::Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// Conversion from f64 (rounding to nearest for f32).
    fn from_f64(v: f64) -> Self;
    /// Conversion to f64 (exact).
    fn to_f64(self) -> f64;
    /// Correctly rounded square root. With `std` (the host) it is the standard library's: the
    /// compiler emits the target's instruction in the encoding of the surrounding code (VEX
    /// where AVX is enabled; libm's inline SSE `sqrt` is not, and mixing the two stalls).
    /// Without it, libm's. Both are the IEEE-754 square root, so the bits are the same.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Whether the value is finite.
    fn is_finite(self) -> bool;
    /// The larger of two values (the first if either is NaN).
    #[inline]
    fn max(self, o: Self) -> Self {
        if o > self { o } else { self }
    }
    /// The smaller of two values (the first if either is NaN).
    #[inline]
    fn min(self, o: Self) -> Self {
        if o < self { o } else { self }
    }
    /// `self` with the sign of `s`.
    #[inline]
    fn copysign(self, s: Self) -> Self {
        let a = self.abs();
        if s < Self::ZERO { -a } else { a }
    }
    /// The raw bits, widened to u64 (f32 bits in the low half), for bit-exact comparisons.
    fn bits(self) -> u64;
    /// Conversion from a small integer (exact below 2^24 for f32), with the target's native
    /// conversion: no detour through f64, which is soft-float on a Cortex-M4F.
    fn from_u32(v: u32) -> Self;
    /// The integer part toward zero, saturating (NaN gives 0): `as u32`.
    fn trunc_u32(self) -> u32;
}

impl Float for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    #[inline]
    fn from_f64(v: f64) -> Self {
        v as f32
    }
    #[inline]
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        // (See `Float::sqrt`.)
        #[cfg(any(test, feature = "std"))]
        {
            f32::sqrt(self)
        }
        #[cfg(not(any(test, feature = "std")))]
        {
            libm::sqrtf(self)
        }
    }
    #[inline]
    fn abs(self) -> Self {
        libm::fabsf(self)
    }
    #[inline]
    fn is_finite(self) -> bool {
        f32::is_finite(self)
    }
    #[inline]
    fn bits(self) -> u64 {
        u64::from(self.to_bits())
    }
    #[inline]
    #[allow(clippy::cast_precision_loss)] // exact for the small counts it is used for
    fn from_u32(v: u32) -> Self {
        v as f32
    }
    #[inline]
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    fn trunc_u32(self) -> u32 {
        self as u32
    }
}

impl Float for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    #[inline]
    fn from_f64(v: f64) -> Self {
        v
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline]
    fn sqrt(self) -> Self {
        // (See `Float::sqrt`.)
        #[cfg(any(test, feature = "std"))]
        {
            f64::sqrt(self)
        }
        #[cfg(not(any(test, feature = "std")))]
        {
            libm::sqrt(self)
        }
    }
    #[inline]
    fn abs(self) -> Self {
        libm::fabs(self)
    }
    #[inline]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline]
    fn bits(self) -> u64 {
        self.to_bits()
    }
    #[inline]
    fn from_u32(v: u32) -> Self {
        f64::from(v)
    }
    #[inline]
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    fn trunc_u32(self) -> u32 {
        self as u32
    }
}
