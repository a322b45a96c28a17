//! The timed loop of `ringtire wcet` allocates nothing, and reports every step.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)] // test code

use hdrhistogram::Histogram;
use ringtire_host_sim::tire_file::TireFile;
use ringtire_host_sim::wcet::{PeriodicCleat, timed_loop, tires};
use std::time::Duration;

#[test]
fn the_timed_loop_does_not_allocate() {
    let tire = TireFile::load_or_default(None).unwrap();
    let mut t = tires(&tire, 10_000.0, 2).unwrap();
    let road = PeriodicCleat::new(3.0).unwrap();
    let mut steps = Histogram::<u64>::new_with_bounds(1, 60_000_000_000, 3).unwrap();
    let mut jitter = Histogram::<u64>::new_with_bounds(1, 60_000_000_000, 3).unwrap();
    let info = allocation_counter::measure(|| {
        timed_loop(
            &mut t,
            &road,
            Duration::from_micros(100),
            5_000,
            &mut steps,
            &mut jitter,
            None,
        );
    });
    assert_eq!(info.count_total, 0, "{info:?}");
    assert_eq!(steps.len(), 10_000);
    assert_eq!(jitter.len(), 5_000);
}
