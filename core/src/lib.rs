//! # ringtire — a real-time in-plane ring tire model
//!
//! `#![no_std]`, no allocator. This crate holds the analytic belt-ring models of
//! H.R. Dorfi, "A Study of the In-Plane Force Transmission of Tires", *Tire Science and
//! Technology* 32(4), 2004 (called "the paper" below), and the identification of their
//! parameters from modal test data.
//!
//! ## Conventions
//! - SI units throughout; angles in radians; frequencies in rad/s unless a name ends in `_hz`.
//! - Ring coefficients `c_b`, `c_i`, `c_r`, `c_t` are in (rad/s)².
//! - Axes follow ISO 8855: x forward (rolling direction), z up, y to the left. Rotation about y
//!   is positive when the wheel rolls forward.
//! - Spindle forces are those that the tire applies to the wheel.
//! - Wave number `n = 0` denotes the torsion mode (rigid belt rotation against the sidewall).
//!
//! ## Modules
//! - [`ring`]: belt-ring frequencies, Eq. 3 and Eq. 10, and the stiffness contributions of
//!   Eq. 12/13, in the paper's and in the consistent formulation.
//! - [`dispersion`]: rolling dispersion, Eq. 2 (body-fixed frame) and Eq. 7/8 (fixed frame).
//! - [`identify`]: least-squares identification of the ring coefficients from measured modes.
//! - [`physical`]: conversion between coefficients and physical stiffnesses, Eq. 4, 14 and 15.
//! - [`rigid_ring`]: the 3-DOF rigid belt in ground contact, Eqs. 20-22, forward and inverse.
//! - [`envelope`]: the simple enveloping model, Eqs. 16-19.
//! - [`reduced`]: the real-time reduced belt model (ring modes plus footprint contact).
//! - [`float`]: the `f32`/`f64` abstraction of the real-time code.
//! - [`crc`]: CRC-32 (IEEE 802.3), for the coefficient blob and the tire node's frames.
#![cfg_attr(not(any(test, feature = "std")), no_std)]

pub mod crc;
pub mod dispersion;
pub mod envelope;
pub mod float;
pub mod identify;
pub mod physical;
pub mod reduced;
pub mod rigid_ring;
pub mod ring;

mod lstsq;

pub use ring::{Coefficient, Formulation, Ring, RingCoefficients, RingError};

/// 2π, written out once.
pub(crate) const TWO_PI: f64 = 2.0 * core::f64::consts::PI;

/// Converts an angular frequency in rad/s to Hz.
#[inline]
#[must_use]
pub fn rad_s_to_hz(omega: f64) -> f64 {
    omega / TWO_PI
}

/// Converts a frequency in Hz to an angular frequency in rad/s.
#[inline]
#[must_use]
pub fn hz_to_rad_s(f: f64) -> f64 {
    f * TWO_PI
}
