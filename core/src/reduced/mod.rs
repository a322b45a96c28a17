//! The real-time reduced belt model: ring modes plus footprint contact, on precomputed
//! coefficients. `#![no_std]`, no allocation, bounded loops, generic over `f32` and `f64`.
//!
//! The API follows the split of read-only [`Coefficients`], a small `Copy` [`State`] and
//! [`step()`]. `N` (ring modes, n = 1..=N, n = 1 being the translation) and `M` (contact
//! elements) are const generics, checked when the coefficients are built.

pub mod blob;
pub mod coefficients;
pub mod params;
pub mod road;
pub mod step;

pub use blob::{BlobError, BlobScalar};
pub use coefficients::{CoefficientError, Coefficients};
pub use params::{ParamError, ParamField, TireParams};
pub use road::{FlatRoad, RoadProfile, SampledRoad};
pub use step::{Flags, Input, Output, Spin, State, step};

/// The default number of ring modes, chosen from the measured agreement with the full model
/// (README, `ringtire compare`): with the residual flexibility coupling the elements, the
/// footprint's stiffness and envelopment no longer change beyond n = 16.
pub const DEFAULT_N: usize = 16;
/// The default number of contact elements over the ±0.5 rad window (5.9 mm apart at the
/// belt): the envelopment of a 14 mm cleat needs elements at most about 6 mm apart.
pub const DEFAULT_M: usize = 64;
