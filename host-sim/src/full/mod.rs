//! The full nonlinear flexible-belt tire model (FTIRE's kind): the reference the reduced
//! model is validated against.

pub mod linear;
pub mod model;
pub mod params;
pub mod road;

pub use model::{Control, Energy, FullModel, ModelOptions, Output, Spin, Spindle, State};
pub use params::FullParams;
pub use road::{Cleat, CleatShape, Road, Surface};
