//! Bare-metal link check for the `ringtire` core: no std, no allocator.
//!
//! The one unsafe attribute is the exported entry symbol `_start`, which a bare-metal binary
//! needs; this crate is CI tooling beside the firmware, outside the host workspace's lints.
#![no_std]
#![no_main]

use core::hint::black_box;
use core::panic::PanicInfo;
use ringtire::identify::{Bending, FitOptions, MeasuredMode, ModeSet};
use ringtire::{Formulation, Ring, dispersion, envelope, rigid_ring};

/// The file `ringtire export --rust src/exported.rs` writes (included, so that rustfmt does not
/// need it to exist).
#[cfg(feature = "exported")]
mod exported {
    include!(concat!(env!("CARGO_MANIFEST_DIR"), "/src/exported.rs"));
}

/// Steps the exported coefficients (a `static` written by `ringtire export --rust`).
#[cfg(feature = "exported")]
fn exercise_exported() -> f32 {
    use ringtire::reduced::{FlatRoad, Input, Spin, State, step};
    let mut s = State::rest();
    let road = FlatRoad;
    let mut acc = 0.0;
    for i in 0..100 {
        let input = Input {
            spindle_position: [black_box(i as f32 * 1e-3), black_box(0.377_f32)],
            spindle_velocity: [8.0, 0.0],
            spin: Spin::Torque(0.0),
            friction: 1.0,
            road: &road,
        };
        acc += step(&exported::COEFFICIENTS, &mut s, &input).fz;
    }
    acc
}

#[cfg(not(feature = "exported"))]
fn exercise_exported() -> f32 {
    0.0
}

#[panic_handler]
fn panic(_: &PanicInfo) -> ! {
    loop {}
}

fn exercise() -> f64 {
    let f = black_box([45.9, 70.8, 92.9, 113.6, 133.5]);
    let mut modes = [MeasuredMode {
        wave_number: 0,
        frequency_hz: 0.0,
    }; 5];
    for (i, m) in modes.iter_mut().enumerate() {
        *m = MeasuredMode {
            wave_number: i as u32,
            frequency_hz: f[i],
        };
    }
    let mut acc = 0.0;
    if let Ok(set) = ModeSet::new(&modes) {
        if let Ok(fit) = set.fit(FitOptions {
            formulation: Formulation::Consistent,
            bending: Bending::Zero,
            max_wave_number: None,
        }) {
            acc += fit.rms_error_hz;
            if let Ok(ring) = Ring::new(fit.coefficients, Formulation::Consistent) {
                if let Ok(b) = dispersion::fixed_frame(&ring, 2.5, black_box(31.4)) {
                    acc += b.plus;
                }
                let c = ring.coefficients();
                if let Ok(r) = rigid_ring::identify(8.75, 0.371, c.c_r, c.c_t, 28.0, 61.0) {
                    if let Ok(m) = r.modes() {
                        acc += m.frequencies_hz[2];
                    }
                }
            }
        }
    }
    if let Ok(e) =
        envelope::EnvelopeModel::new(0.392, 0.014, 0.5, 1e6, envelope::LineElement::Exact)
    {
        acc += e.normalised_force(black_box(0.38)).unwrap_or(0.0);
    }
    acc
}

/// Entry point.
#[unsafe(no_mangle)]
pub extern "C" fn _start() -> ! {
    black_box(exercise());
    black_box(exercise_exported());
    loop {}
}
