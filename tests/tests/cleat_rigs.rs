//! The cleat rigs of both models, as `ringtire compare` uses them: each run meets the cleat
//! rolling steadily, the reduced model rolls on the tire file's friction, and the full-model
//! reference is converged in its belt segments.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)] // test code

use ringtire_host_sim::full::{CleatShape, FullModel, FullParams, ModelOptions, Surface};
use ringtire_host_sim::reduced_host::{self, params_from_tire};
use ringtire_host_sim::rigs::cleat::{self, CleatRun};
use ringtire_host_sim::rigs::compare::{self, REFERENCE_SEGMENTS};
use ringtire_host_sim::rigs::reduced::{self, ReducedSetup};
use ringtire_host_sim::tire_file::TireFile;

const CLEAT: CleatShape = CleatShape::Semicircular { radius: 0.01 };

fn full_run(tire: &TireFile, segments: usize, kmh: f64) -> CleatRun {
    full_run_over(tire, segments, &CLEAT, kmh)
}

fn full_run_over(tire: &TireFile, segments: usize, shape: &CleatShape, kmh: f64) -> CleatRun {
    let p = FullParams::from_tire(tire, segments).unwrap();
    let mut m = FullModel::new(p, ModelOptions::default()).unwrap();
    let prep = cleat::prepare(&mut m, Surface::Flat, 4450.0).unwrap();
    cleat::run_speed(&mut m, &prep, Surface::Flat, shape, kmh / 3.6).unwrap()
}

fn reduced_run(tire: &TireFile, kmh: f64) -> CleatRun {
    reduced_run_over(tire, &CLEAT, kmh)
}

/// The reduced model of `tire` at the default size and 10 kHz, on its rigs.
fn reduced_setup(tire: &TireFile) -> ReducedSetup {
    let p = params_from_tire(tire).unwrap();
    let model = reduced_host::build(
        &p,
        10_000.0,
        ringtire::reduced::DEFAULT_N,
        ringtire::reduced::DEFAULT_M,
    )
    .unwrap();
    ReducedSetup::new(tire.clone(), model).unwrap()
}

fn reduced_run_over(tire: &TireFile, shape: &CleatShape, kmh: f64) -> CleatRun {
    reduced::cleat_run(&mut reduced_setup(tire), 4450.0, shape, kmh / 3.6).unwrap()
}

/// The four force excursions from the steady level: Fz above and below, Fx above and below, N.
fn excursions(r: &CleatRun) -> [f64; 4] {
    let e = r.analyse().extremes;
    let [sx, sz] = r.steady;
    [e[0] - sz, sz - e[1], e[2] - sx, sx - e[3]]
}

/// Standard deviation of Fx and Fz over the steady window, 0.2 to 0.1 s before the cleat
/// passes the centre (where both rigs take the steady level the excursions are measured from).
fn unsteadiness(r: &CleatRun) -> [f64; 2] {
    let w: Vec<_> = r
        .samples
        .iter()
        .filter(|s| (-0.2..-0.1).contains(&s[0]))
        .collect();
    let sd = |k: usize| {
        let n = w.len() as f64;
        let mean = w.iter().map(|s| s[k]).sum::<f64>() / n;
        (w.iter().map(|s| (s[k] - mean).powi(2)).sum::<f64>() / n).sqrt()
    };
    [sd(1), sd(2)]
}

/// Both rigs start from the settled standing tire; the cleat must meet it rolling steadily, or
/// the start's ringing adds to the excursions. Measured below 0.5 N in both (the full model
/// at 20 km/h is the slowest to settle, its 26 Hz fore-aft mode); with a 0.4 s run-in the full
/// model's Fx still rang by 23 N (standard deviation) at 20 km/h, and the reduced model's Fz by
/// 45 N at 60 km/h after its switch from the settling coefficients.
#[test]
fn both_cleat_rigs_meet_the_cleat_rolling_steadily() {
    let tire = TireFile::load_or_default(None).unwrap();
    for kmh in [20.0, 60.0] {
        for (model, run) in [
            ("full", full_run(&tire, 128, kmh)),
            ("reduced", reduced_run(&tire, kmh)),
        ] {
            let [sx, sz] = unsteadiness(&run);
            assert!(
                sx < 1.0 && sz < 1.0,
                "{model} at {kmh} km/h: Fx and Fz vary by {sx:.2} and {sz:.2} N before the cleat"
            );
            // The record is the last 0.4 s of the run-in and 0.5 s after, as before.
            let (t0, t1) = (run.samples[0][0], run.samples[run.samples.len() - 1][0]);
            assert!(
                (t0 + 0.4).abs() < 2e-4 && (t1 - 0.5).abs() < 2e-4,
                "{t0} .. {t1}"
            );
        }
    }
}

/// The reduced model's rigs roll on the tire file's static friction coefficient, as the full
/// model does (they used 1.0 whatever the file said).
#[test]
fn the_reduced_rigs_take_the_friction_from_the_tire_file() {
    let bundled = TireFile::load_or_default(None).unwrap();
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../data/tires/p235-75r17.toml"
    ))
    .unwrap();
    let text = text
        .replace("static_coefficient = 1.0", "static_coefficient = 0.2")
        .replace("sliding_coefficient = 0.8", "sliding_coefficient = 0.16");
    let low = TireFile::parse("p235-75r17 on mu 0.2", &text).unwrap();
    let p = params_from_tire(&low).unwrap();
    let model = reduced_host::build(&p, 10_000.0, 16, 64).unwrap();
    assert_eq!(ReducedSetup::new(low.clone(), model).unwrap().friction, 0.2);
    // The same sliding ratio (0.8) in both files: only the coefficient differs, and with it
    // the force the tread can carry over the cleat (measured: Fx extremes 758 / -687 N at 1.0,
    // 710 / -710 N at 0.2).
    let (a, b) = (reduced_run(&bundled, 60.0), reduced_run(&low, 60.0));
    let (ea, eb) = (a.analyse().extremes, b.analyse().extremes);
    assert!(
        (ea[2] - eb[2]).abs() > 20.0 || (ea[3] - eb[3]).abs() > 20.0,
        "Fx extremes at mu 1.0 {:?} and 0.2 {:?}",
        &ea[2..],
        &eb[2..]
    );
}

/// The compare's reference is converged in its belt segments: at 60 km/h (the largest
/// excursions) the four cleat-force excursions at [`REFERENCE_SEGMENTS`] are within 2 % of
/// those at twice as many (measured within 0.7 %). At the rigs' default 128 segments the Fx
/// excursions are not: they move by up to 13 % with where the cleat meets the segments.
#[test]
fn the_compare_reference_is_converged_in_its_segments() {
    let tire = TireFile::load_or_default(None).unwrap();
    let a = excursions(&full_run(&tire, REFERENCE_SEGMENTS, 60.0));
    let b = excursions(&full_run(&tire, 2 * REFERENCE_SEGMENTS, 60.0));
    for (x, y) in a.iter().zip(&b) {
        assert!((x / y - 1.0).abs() < 0.02, "{a:?} against {b:?}");
    }
}

/// A bump the material carries through the footprint drives the fore-aft mode as in the full
/// model: the reduced model's material moves along the belt at `Ω(R + w_res)` there, not at the
/// standing footprint's `Ω(R − s²/(2R))`. A trapezoid 5 mm high, 10 mm across the top and
/// 300 mm at the base, long enough that the retained modes take it, with the tread sticking:
/// measured +1.9 / +3.2 % (30 km/h) and +1.3 / +2.2 % (60 km/h) on the Fx excursions above and
/// below steady, against +8.6 / +13.1 and +9.6 / +13.4 % with the standing footprint's material
/// speed everywhere. The Fz peak agrees within 1 %.
#[test]
fn a_long_bump_drives_the_fore_aft_mode_as_in_the_full_model() {
    let tire = TireFile::load_or_default(None).unwrap();
    let bump = CleatShape::Trapezoidal {
        height: 0.005,
        top_width: 0.01,
        bottom_width: 0.3,
    };
    for kmh in [30.0, 60.0] {
        let full = excursions(&full_run_over(&tire, REFERENCE_SEGMENTS, &bump, kmh));
        let red = excursions(&reduced_run_over(&tire, &bump, kmh));
        let rel: Vec<f64> = red.iter().zip(&full).map(|(r, f)| r / f - 1.0).collect();
        assert!(
            rel[0].abs() < 0.03,
            "{kmh} km/h: Fz peak {red:?} against {full:?}"
        );
        for k in [2, 3] {
            assert!(
                rel[k].abs() < 0.05,
                "{kmh} km/h: Fx excursions {red:?} against {full:?} ({rel:?})"
            );
        }
    }
}

/// The cleat rig on a drum: the spindle stands at the top of a 1.25 m drum (2.5 m across, a
/// common test drum) that turns with the 10 mm semicircular cleat on it. The reduced model
/// sees the drum as a height over x with the surface's velocity ([`reduced_host::DrumRoad`]),
/// the full model in the drum's polar coordinates with its own ray search, so the two rigs
/// share only the tire file. At 30 and 45 km/h the NRMSE (10 %) and spectral-peak
/// (3 Hz) targets must hold on the drum as on the flat road, and the steady rolling under the
/// standing spindle must carry the preload at the belt's rolling radius in both.
#[test]
fn on_a_drum_the_reduced_model_follows_the_full_model() {
    let tire = TireFile::load_or_default(None).unwrap();
    let drum = Surface::Drum {
        radius: 1.25,
        angular_velocity: 0.0,
    };
    let p = FullParams::from_tire(&tire, REFERENCE_SEGMENTS).unwrap();
    let mut m = FullModel::new(p, ModelOptions::default()).unwrap();
    let prep = cleat::prepare(&mut m, drum, 4450.0).unwrap();
    let belt_radius = params_from_tire(&tire).unwrap().belt_radius;
    let mut su = reduced_setup(&tire);
    for kmh in [30.0, 45.0] {
        let full = cleat::run_speed(&mut m, &prep, drum, &CLEAT, kmh / 3.6).unwrap();
        let red = reduced::cleat_run_on(&mut su, drum, 4450.0, &CLEAT, kmh / 3.6).unwrap();
        let a = compare::cleat_agreement(&full, &red);
        println!(
            "{kmh} km/h on the drum: NRMSE Fz {:.1} %, Fx {:.1} %, peaks within {:.1} Hz; excursions reduced {:.0?} N, full {:.0?} N; steady Fz {:.0} / {:.0} N, rolling radius {:.1} / {:.1} mm",
            100.0 * a.nrmse_fz,
            100.0 * a.nrmse_fx,
            a.peak_hz,
            a.excursions_reduced,
            a.excursions_full,
            red.steady[1],
            full.steady[1],
            1e3 * red.rolling_radius,
            1e3 * full.rolling_radius,
        );
        assert!(
            a.nrmse_fz <= 0.10 && a.nrmse_fx <= 0.10,
            "{kmh} km/h: {a:?}"
        );
        assert!(a.peak_hz <= 3.0, "{kmh} km/h: {a:?}");
        for r in [&red, &full] {
            assert!((r.steady[1] / 4450.0 - 1.0).abs() < 0.02, "{:?}", r.steady);
            assert!(
                (r.rolling_radius - belt_radius).abs() < 1e-3,
                "{}",
                r.rolling_radius
            );
        }
    }
}
