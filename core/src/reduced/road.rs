//! Road profiles the reduced model's contact elements sample.

use crate::float::Float;

/// A road profile in the wheel plane: surface height `z = height(x)` (m, ISO 8855 z up) over
/// the road's x (m, forward). Implementations must be cheap, bounded and must not panic.
pub trait RoadProfile<T: Float> {
    /// Surface height at `x`, m.
    fn height(&self, x: T) -> T;
    /// Whether the surface is the plane z = 0 everywhere on `[x0, x1]` (`x0 <= x1`), which lets
    /// the contact skip its ray search. The default answers `false` (always search).
    fn flat_over(&self, _x0: T, _x1: T) -> bool {
        false
    }
    /// The highest point of the surface, m.
    fn max_height(&self) -> T;
    /// Velocity `(ẋ, ż)` of the road's surface material at the point `(x, z)` on it, m/s, in
    /// the same frame as the spindle's: a drum whose top runs toward −x under a standing
    /// spindle, or a belt rig. The contact takes the tread's slip and compression rate relative
    /// to it. The default answers zero (a road that stands still).
    #[inline]
    fn surface_velocity(&self, _x: T, _z: T) -> [T; 2] {
        [T::ZERO; 2]
    }
    /// Whether `surface_velocity` is zero everywhere, so that the contact need not ask it at
    /// each element (the same result: it subtracts zero). The default answers `false`, which is
    /// always correct; a road that stands still may answer `true` to save the calls.
    #[inline]
    fn stands_still(&self) -> bool {
        false
    }
}

/// The plane z = 0.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FlatRoad;

impl<T: Float> RoadProfile<T> for FlatRoad {
    #[inline]
    fn height(&self, _x: T) -> T {
        T::ZERO
    }
    #[inline]
    fn flat_over(&self, _x0: T, _x1: T) -> bool {
        true
    }
    #[inline]
    fn max_height(&self) -> T {
        T::ZERO
    }
    #[inline]
    fn stands_still(&self) -> bool {
        true
    }
}

/// Heights sampled every `dx` from `x0` (m), linearly interpolated, zero outside: a cleat or
/// any measured profile, borrowed without allocation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledRoad<'a, T: Float> {
    x0: T,
    inv_dx: T,
    x1: T,
    heights: &'a [T],
    max: T,
}

impl<'a, T: Float> SampledRoad<'a, T> {
    /// A profile starting at `x0` with spacing `dx > 0`. Returns `None` for a non-positive or
    /// non-finite spacing or start, or non-finite heights.
    #[must_use]
    pub fn new(x0: T, dx: T, heights: &'a [T]) -> Option<Self> {
        if !(dx.is_finite() && dx > T::ZERO && x0.is_finite())
            || heights.iter().any(|h| !h.is_finite())
        {
            return None;
        }
        let max = heights.iter().copied().fold(T::ZERO, T::max);
        let span = T::from_f64(heights.len().saturating_sub(1) as f64) * dx;
        Some(Self {
            x0,
            inv_dx: T::ONE / dx,
            x1: x0 + span,
            heights,
            max,
        })
    }

    /// Moves the profile to start at `x0`.
    pub fn set_start(&mut self, x0: T) {
        let span = self.x1 - self.x0;
        self.x0 = x0;
        self.x1 = x0 + span;
    }
}

impl<T: Float> RoadProfile<T> for SampledRoad<'_, T> {
    fn height(&self, x: T) -> T {
        let u = (x - self.x0) * self.inv_dx;
        if !u.is_finite() || u < T::ZERO {
            return T::ZERO;
        }
        // u >= 0: its integer part and the fraction, exactly, in T (no f64 on the way).
        let iu = u.trunc_u32();
        let t = u - T::from_u32(iu);
        let i = iu as usize;
        match (self.heights.get(i), self.heights.get(i + 1)) {
            (Some(&a), Some(&b)) => a + (b - a) * t,
            _ => T::ZERO,
        }
    }
    fn flat_over(&self, x0: T, x1: T) -> bool {
        x1 < self.x0 || x0 > self.x1
    }
    fn max_height(&self) -> T {
        self.max
    }
    fn stands_still(&self) -> bool {
        true
    }
}
