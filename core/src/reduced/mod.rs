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

/// The default number of ring modes.
pub const DEFAULT_N: usize = 24;
/// The default number of contact elements.
pub const DEFAULT_M: usize = 48;
