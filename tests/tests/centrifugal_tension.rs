//! The belt's centrifugal hoop tension: the full model's rotating belt carries it (as a
//! physical belt does), Eq. 8 leaves it out, and the reduced model takes it with the tire
//! file's `[reduced] centrifugal_tension = true` (`TireParams::centrifugal_tension`).
//!
//! The references are independent of the reduced model: the rotating ring's dispersion with
//! that tension (`ringtire::dispersion::fixed_frame_centrifugal`, from the ring's energy) and
//! the full model's own rotating modes and steady rolling. (The reduced model's free
//! vibration with the option is checked against that dispersion in `reduced_model.rs`.)
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)] // test code

use ringtire::reduced::{DEFAULT_M, DEFAULT_N};
use ringtire::{Formulation, Ring, dispersion, hz_to_rad_s, rad_s_to_hz};
use ringtire_host_sim::full::{CleatShape, FullModel, FullParams, ModelOptions, Surface};
use ringtire_host_sim::reduced_host::{self, params_from_tire};
use ringtire_host_sim::rigs::cleat;
use ringtire_host_sim::rigs::modal;
use ringtire_host_sim::rigs::reduced::{self, ReducedSetup};
use ringtire_host_sim::tire_file::TireFile;

fn tire(centrifugal_tension: bool) -> TireFile {
    let mut t = TireFile::load_or_default(None).unwrap();
    t.reduced_centrifugal_tension = centrifugal_tension;
    t
}

fn ring(t: &TireFile) -> Ring {
    Ring::new(t.ring.coefficients(), Formulation::Consistent).unwrap()
}

/// The full model's fixed-frame modes at 5 and 15 Hz spin (no contact, damping off, 128
/// segments) follow the ring with its centrifugal tension, within 0.14 and 0.55 % for n = 2..4,
/// both branches (required: 0.3 and 0.8 %), while Eq. 8 is 2.1 to 13.6 % off at 15 Hz. At rest
/// the full model is within 0.1 % of the ring formula for those modes. (A tension taken as a
/// follower load instead, `Ω²n²(n² − 1)/(n² + 1)`, would put n = 4 at 88.89 Hz, 1.3 % above.)
#[test]
fn the_full_models_rotating_belt_carries_its_centrifugal_tension() {
    let t = tire(false);
    let r = ring(&t);
    let p = FullParams::from_tire(&t, 128).unwrap();
    for (spin_hz, tol) in [(5.0, 0.003), (15.0, 0.008)] {
        let mut m = FullModel::new(
            p.clone(),
            ModelOptions {
                damping: false,
                ..ModelOptions::default()
            },
        )
        .unwrap();
        let (res, _) = modal::rotating(&mut m, &r, spin_hz, 4, 2.0).unwrap();
        let spin = hz_to_rad_s(spin_hz);
        let mut branches = 0;
        for x in res.iter().filter(|x| x.wave_number >= 2) {
            let n = f64::from(x.wave_number);
            let pick = |b: dispersion::Branches| {
                rad_s_to_hz(if x.branch == "plus" { b.plus } else { b.minus })
            };
            let with = pick(dispersion::fixed_frame_centrifugal(&r, n, spin).unwrap());
            let eq8 = pick(dispersion::fixed_frame(&r, n, spin).unwrap());
            println!(
                "{spin_hz} Hz, n = {} {}: full model {:.2} Hz, with the centrifugal tension {:.2} \
                 ({:+.2} %), Eq. 8 {:.2} ({:+.2} %)",
                x.wave_number,
                x.branch,
                x.frequency_hz,
                with,
                100.0 * (x.frequency_hz / with - 1.0),
                eq8,
                100.0 * (x.frequency_hz / eq8 - 1.0)
            );
            assert!(
                (x.frequency_hz / with - 1.0).abs() < tol,
                "{spin_hz} Hz n = {} {}: {} vs {with}",
                x.wave_number,
                x.branch,
                x.frequency_hz
            );
            if spin_hz == 15.0 {
                assert!(
                    (x.frequency_hz / eq8 - 1.0).abs() > 0.02,
                    "n = {} {}: {} vs Eq. 8 {eq8}",
                    x.wave_number,
                    x.branch,
                    x.frequency_hz
                );
            }
            branches += 1;
        }
        assert_eq!(branches, 6);
    }
}

/// The steady vertical force rolling free at the cleat rig's spindle height (4450 N standing):
/// Eq. 8's centripetal softening takes the reduced model 19 % below the full model at
/// 150 km/h; with the centrifugal tension it stays within 1 % at 60 km/h and 5 % at 150 km/h
/// (what is left is the full model's extensible belt growing at speed).
#[test]
fn the_centrifugal_tension_keeps_the_steady_load_at_speed() {
    let shape = CleatShape::Semicircular { radius: 1e-4 };
    let t = tire(false);
    let p = FullParams::from_tire(&t, 128).unwrap();
    let mut m = FullModel::new(p, ModelOptions::default()).unwrap();
    let prep = cleat::prepare(&mut m, Surface::Flat, 4450.0).unwrap();
    let reduced_fz = |centrifugal: bool, kmh: f64| {
        let tf = tire(centrifugal);
        let rp = params_from_tire(&tf).unwrap();
        let model = reduced_host::build(&rp, 10_000.0, DEFAULT_N, DEFAULT_M).unwrap();
        let mut su = ReducedSetup::new(tf, model).unwrap();
        reduced::cleat_run(&mut su, 4450.0, &shape, kmh / 3.6)
            .unwrap()
            .steady[1]
    };
    for (kmh, tol) in [(60.0, 0.01), (150.0, 0.05)] {
        let full = cleat::run_speed(&mut m, &prep, Surface::Flat, &shape, kmh / 3.6)
            .unwrap()
            .steady[1];
        let (with, eq8) = (reduced_fz(true, kmh), reduced_fz(false, kmh));
        println!(
            "{kmh} km/h: steady Fz full {full:.1} N, reduced with the centrifugal tension \
             {with:.1} N ({:+.2} %), with Eq. 8 {eq8:.1} N ({:+.2} %)",
            100.0 * (with / full - 1.0),
            100.0 * (eq8 / full - 1.0)
        );
        assert!(
            (with / full - 1.0).abs() < tol,
            "{kmh} km/h: {with} vs {full}"
        );
        if kmh == 150.0 {
            assert!(eq8 / full - 1.0 < -0.15, "{eq8} vs {full}");
        }
    }
}

/// `[reduced] centrifugal_tension` in a tire file: read, `false` by default and when absent,
/// and a misspelt key is refused, naming it.
#[test]
fn the_tire_file_sets_the_option() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../data/tires/p235-75r17.toml"
    ))
    .unwrap();
    let bundled = TireFile::parse("bundled", &text).unwrap();
    assert!(!bundled.reduced_centrifugal_tension);
    for (table, expect) in [
        ("\n[reduced]\ncentrifugal_tension = true\n", Some(true)),
        ("\n[reduced]\ncentrifugal_tension = false\n", Some(false)),
        ("\n[reduced]\n", Some(false)),
        ("\n[reduced]\ncentrifugal_tensoin = true\n", None),
        ("\n[reduced]\ncentrifugal_tension = \"yes\"\n", None),
    ] {
        let with = format!("{text}{table}");
        match (TireFile::parse("with [reduced]", &with), expect) {
            (Ok(t), Some(e)) => {
                assert_eq!(t.reduced_centrifugal_tension, e, "{table}");
                assert_eq!(params_from_tire(&t).unwrap().centrifugal_tension, e);
            }
            (Err(err), None) => {
                let msg = err.to_string();
                assert!(msg.contains("centrifugal_tens"), "{table}: {msg}");
            }
            (r, e) => panic!("{table}: {r:?}, expected {e:?}"),
        }
    }
}
