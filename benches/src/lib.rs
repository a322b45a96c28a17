//! Benchmarks of ringtire (in `benches/`), the scenario they share ([`rolling`]) and the
//! measured floating-point operation count of the reduced model's step ([`flops`]).

pub mod flops;
pub mod rolling;
