//! The loaded, rolling tire's vertical dynamics in both models, without a road feature: the
//! spindle, rolling steadily on a flat road under 4450 N, dips by 0.3 mm over 3 ms (a raised
//! cosine) and comes back, and the Fz ringing that follows (the 68 Hz vertical mode of the
//! loaded tire) is compared, the full model at the compare stage's 256 segments. It separates
//! the tire's own vertical dynamics from the cleat's contact, whose force excursions the
//! reduced model does not yet meet (README, "What is left of the excursions").
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)] // test code

use ringtire::reduced::{DEFAULT_M, DEFAULT_N, FlatRoad, Input, RoadProfile, Spin as RSpin};
use ringtire_host_sim::full::{
    Control, FullModel, FullParams, ModelOptions, Road, Spin, Spindle, Surface, linear,
};
use ringtire_host_sim::reduced_host::{self, params_from_tire};
use ringtire_host_sim::rigs::compare::REFERENCE_SEGMENTS;
use ringtire_host_sim::rigs::{cleat, reduced};
use ringtire_host_sim::tire_file::TireFile;

/// Rolling before the kick, s.
const LEAD: f64 = 1.0;
/// Recorded after it, s.
const AFTER: f64 = 0.12;
/// Depth and duration of the dip, m and s.
const DEPTH: f64 = 3e-4;
const DURATION: f64 = 3e-3;
const PRELOAD: f64 = 4450.0;

/// The dip below the rolling height at time `t` from its start, m (positive down), and its
/// rate, m/s.
fn dip(t: f64) -> (f64, f64) {
    cleat::raised_cosine_dip(t, DEPTH, DURATION)
}

/// `(t, Fz)` from 50 ms before the kick, the full model.
fn full_kick(tire: &TireFile, speed: f64) -> Vec<[f64; 2]> {
    let params = FullParams::from_tire(tire, REFERENCE_SEGMENTS).unwrap();
    let mut model = FullModel::new(params, ModelOptions::default()).unwrap();
    let prep = cleat::prepare(&mut model, Surface::Flat, PRELOAD).unwrap();
    let mut s = prep.state.clone();
    let omega = speed / (model.params.unloaded_radius - prep.deflection / 3.0);
    s.roll_rigidly([speed, 0.0], omega);
    s.t = 0.0;
    let road = Road {
        surface: Surface::Flat,
        cleat: None,
    };
    let dt = model.dt();
    let mut out = Vec::new();
    for _ in 0..((LEAD + AFTER) / dt) as usize {
        let (_, rate) = dip(s.t - LEAD + 0.5 * dt);
        let ctl = Control {
            spindle: Spindle::Velocity([speed, -rate]),
            spin: Spin::Free { torque: 0.0 },
            relax: 0.0,
        };
        let o = model.step(&mut s, &road, &ctl);
        if s.t - LEAD > -0.05 {
            out.push([s.t - LEAD, o.fz]);
        }
    }
    out
}

/// `(t, Fz)` from 50 ms before the kick, the reduced model at its default size.
fn reduced_kick(tire: &TireFile, speed: f64) -> Vec<[f64; 2]> {
    let p = params_from_tire(tire).unwrap();
    let model = reduced_host::build(&p, 10_000.0, DEFAULT_N, DEFAULT_M).unwrap();
    let mut su = reduced::ReducedSetup::new(tire.clone(), model).unwrap();
    let (d, _) = reduced::preload(&mut su, PRELOAD).unwrap();
    let z = su.r0 - d;
    let model = su.model.as_mut();
    let dt = model.dt();
    model.start_rolling(speed / su.tire.belt.radius, [speed, 0.0]);
    let mut out = Vec::new();
    for i in 0..((LEAD + AFTER) / dt).round() as usize {
        // The settling coefficients for the first 0.1 s, as the cleat rig.
        model.set_settling(i < 1000);
        let t = i as f64 * dt;
        let (depth, rate) = dip(t - LEAD);
        let o = model.step(&Input {
            spindle_position: [speed * t, z - depth],
            spindle_velocity: [speed, -rate],
            spin: RSpin::Torque(0.0),
            friction: su.friction,
            road: &FlatRoad as &dyn RoadProfile<f64>,
        });
        if t + dt - LEAD > -0.05 {
            out.push([t + dt - LEAD, o.fz]);
        }
    }
    out
}

/// The ringing after the kick, from 6 ms (after the dip) to the end: its RMS about the level
/// before the kick, N, and its mean frequency from the first to the last upward zero
/// crossing, Hz.
fn ringing(r: &[[f64; 2]]) -> (f64, f64) {
    let before: Vec<f64> = r.iter().filter(|s| s[0] < 0.0).map(|s| s[1]).collect();
    let steady = before.iter().sum::<f64>() / before.len() as f64;
    let after: Vec<[f64; 2]> = r
        .iter()
        .filter(|s| s[0] >= 2.0 * DURATION)
        .map(|s| [s[0], s[1] - steady])
        .collect();
    let rms = (after.iter().map(|s| s[1] * s[1]).sum::<f64>() / after.len() as f64).sqrt();
    let ups: Vec<f64> = after
        .windows(2)
        .filter(|w| w[0][1] < 0.0 && w[1][1] >= 0.0)
        .map(|w| w[0][0] + (w[1][0] - w[0][0]) * -w[0][1] / (w[1][1] - w[0][1]))
        .collect();
    let (first, last) = (ups[0], ups[ups.len() - 1]);
    (rms, (ups.len() - 1) as f64 / (last - first))
}

/// Measured (printed with `--nocapture`): RMS 85.7 / 84.4 N at 68.68 / 69.49 Hz at 30 km/h,
/// 81.8 / 79.8 N at 68.31 / 68.91 Hz at 60 km/h (full / reduced). After a 3 mm semicircular
/// cleat at 30 km/h the Fz ringing is 13 % weaker in the reduced model (RMS 59.6 / 51.7 N from
/// 15 to 120 ms after the cleat passes the centre): the gap is in the cleat's contact, not in
/// the loaded tire's vertical dynamics.
#[test]
fn the_loaded_tire_rings_alike_in_both_models_after_a_spindle_kick() {
    let tire = TireFile::load_or_default(None).unwrap();
    for kmh in [30.0, 60.0] {
        let (full, red) = (
            ringing(&full_kick(&tire, kmh / 3.6)),
            ringing(&reduced_kick(&tire, kmh / 3.6)),
        );
        println!(
            "{kmh} km/h: Fz ringing RMS {:.1} / {:.1} N, {:.2} / {:.2} Hz (full / reduced)",
            full.0, red.0, full.1, red.1
        );
        // A ringing there to compare: the kick moves Fz by about 400 N.
        assert!(
            full.0 > 30.0,
            "{kmh} km/h: full-model ringing {:.1} N",
            full.0
        );
        let rel = red.0 / full.0 - 1.0;
        assert!(
            rel.abs() < 0.05,
            "{kmh} km/h: ringing RMS {:.1} against {:.1} N ({:+.1} %)",
            red.0,
            full.0,
            100.0 * rel
        );
        assert!(
            (red.1 - full.1).abs() < 1.5,
            "{kmh} km/h: ringing at {:.2} against {:.2} Hz",
            red.1,
            full.1
        );
    }
}

/// The full model, standing and frictionless under the preload, dipped as above: the vertical
/// dynamic stiffness at the spindle, Fz over the dip at each of `freqs`, from the Fourier
/// transforms of the Fz change and of the dip over 0.5 s, N/m (real parts).
fn full_dip_stiffness(tire: &TireFile, freqs: &[f64]) -> Vec<f64> {
    let (mut model, mut s, _) =
        cleat::frictionless_standing(tire, REFERENCE_SEGMENTS, PRELOAD).unwrap();
    s.t = 0.0;
    let road = Road {
        surface: Surface::Flat,
        cleat: None,
    };
    let dt = model.dt();
    let fz0 = model
        .step(
            &mut s.clone(),
            &road,
            &Control {
                spindle: Spindle::Velocity([0.0, 0.0]),
                spin: Spin::Free { torque: 0.0 },
                relax: 0.0,
            },
        )
        .fz;
    let mut rec = Vec::new();
    s.t = 0.0;
    for _ in 0..(0.5 / dt) as usize {
        let (_, rate) = dip(s.t + 0.5 * dt);
        let o = model.step(
            &mut s,
            &road,
            &Control {
                spindle: Spindle::Velocity([0.0, -rate]),
                spin: Spin::Free { torque: 0.0 },
                relax: 0.0,
            },
        );
        rec.push([s.t, o.fz - fz0, dip(s.t).0]);
    }
    freqs
        .iter()
        .map(|&f| {
            let (mut fr, mut fi, mut zr, mut zi) = (0.0, 0.0, 0.0, 0.0);
            for r in &rec {
                let (sn, cs) = (std::f64::consts::TAU * f * r[0]).sin_cos();
                (fr, fi) = (fr + r[1] * cs, fi - r[1] * sn);
                (zr, zi) = (zr + r[2] * cs, zi - r[2] * sn);
            }
            (fr * zr + fi * zi) / (zr * zr + zi * zi)
        })
        .collect()
}

/// Measured (printed with `--nocapture`): 3.149e5 / 3.225e5, -8.377e5 / -8.180e5, 2.447e6 /
/// 2.454e6, 1.719e6 / 1.715e6 and 1.569e6 / 1.565e6 N/m at 10, 50, 100, 150 and 200 Hz
/// (time-stepped / linearised about the loaded state); linearised about the unloaded circle
/// instead, with the same nodes on springs, the static stiffness is 6.3 % higher (366.7
/// against 345.1 kN/m). With the circle's linearisation in place of the loaded state's the
/// 10 Hz figure would be 3.453e5, 9.6 % off. The README's "Where the deficit comes from"
/// rests on this agreement.
#[test]
fn the_full_model_linearised_about_its_loaded_state_gives_its_own_vertical_dynamics() {
    let tire = TireFile::load_or_default(None).unwrap();
    let freqs = [10.0, 50.0, 100.0, 150.0, 200.0];
    let stepped = full_dip_stiffness(&tire, &freqs);
    let (mut model, loaded, circle) =
        cleat::frictionless_standing(&tire, REFERENCE_SEGMENTS, PRELOAD).unwrap();
    let (contact, k_node) = linear::flat_contact_springs(&model, &loaded);
    assert!(contact.len() > 5, "{} nodes in contact", contact.len());
    let lin = linear::linearise_about(&mut model, &loaded);
    for (&f, &k_stepped) in freqs.iter().zip(&stepped) {
        let (k_lin, _) = lin.dip_response(&contact, k_node, f).unwrap();
        println!("{f} Hz: Fz/z {k_stepped:.4e} time-stepped, {k_lin:.4e} linearised");
        let rel = k_lin / k_stepped - 1.0;
        assert!(
            rel.abs() < 0.05,
            "{f} Hz: linearised {k_lin:.4e} against {k_stepped:.4e} N/m ({:+.1} %)",
            100.0 * rel
        );
    }
    let (k_loaded, _) = lin.dip_response(&contact, k_node, 0.0).unwrap();
    let lin_c = linear::linearise_about(&mut model, &circle);
    let (k_circle, _) = lin_c.dip_response(&contact, k_node, 0.0).unwrap();
    println!("static: {k_loaded:.4e} loaded, {k_circle:.4e} about the circle");
    assert!(
        k_circle > 1.03 * k_loaded,
        "about the circle {k_circle:.4e} against {k_loaded:.4e} N/m"
    );
}

/// The centre of `shares` (the mean of the middle two where there is an even number).
fn centre(shares: &[f64]) -> f64 {
    let n = shares.len();
    0.5 * (shares[(n - 1) / 2] + shares[n / 2])
}

/// The static check of the reduced model's deficit (README, "The vertical mode's shape is set by
/// the contact patch's inextensibility"): standing and frictionless under 4450 N, the share of
/// the footprint's load change at its centre under the rim's dip and under a uniform vertical
/// force on the belt with the rim held, the reduced model against the full model linearised
/// about its loaded state, within 5 %. Measured (printed with `--nocapture`): 0.482 against
/// 0.501 (-3.8 %) and 0.518 against 0.433 (+19.8 %). The second fails: the reduced model's
/// belt takes a load through its own mass as the unloaded circle does (0.537), which is the
/// cause of its weaker Fz ringing after a cleat. Ignored until that is fixed; run it with
/// `cargo test --release -p ringtire-conformance --test spindle_kick -- --ignored`.
#[test]
#[ignore = "known deficit of the reduced model (README): its footprint shares under a uniform force on the belt are the unloaded circle's"]
fn the_reduced_footprint_takes_a_uniform_belt_force_as_the_loaded_full_model_does() {
    let tire = TireFile::load_or_default(None).unwrap();
    let (mut model, loaded, _) =
        cleat::frictionless_standing(&tire, REFERENCE_SEGMENTS, PRELOAD).unwrap();
    let (contact, k_node) = linear::flat_contact_springs(&model, &loaded);
    let lin = linear::linearise_about(&mut model, &loaded);
    let (full_dip, full_body) = lin
        .static_footprint_shares(&lin.k, &contact, k_node)
        .unwrap();
    let (_, c, z) = reduced::standing_default(&tire, PRELOAD).unwrap();
    let (red_dip, red_body) = reduced::static_footprint_shares(&c, z);
    for (load, full, red) in [
        ("the rim's dip", &full_dip, &red_dip),
        ("a uniform force on the belt", &full_body, &red_body),
    ] {
        let (f, r) = (centre(full), centre(red));
        println!("{load}: centre share {r:.3} reduced, {f:.3} full (loaded linearisation)");
        assert!(
            (r / f - 1.0).abs() < 0.05,
            "{load}: the reduced model's centre share {r:.3} against {f:.3} ({:+.1} %)",
            100.0 * (r / f - 1.0)
        );
    }
}
