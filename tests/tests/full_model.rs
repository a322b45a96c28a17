//! The full flexible-belt model against the ring formulas (consistent form, Eq. 8), energy
//! conservation, and the paper's envelopment and cleat observations (issue: full model).
//! Each runs at the default discretisation (N_s = 128, dt = 10 us), which the convergence test
//! shows is converged to well within the tolerances.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)] // test code

use ringtire::{Formulation, Ring, dispersion, hz_to_rad_s};
use ringtire_host_sim::full::{
    CleatShape, Control, FullModel, FullParams, ModelOptions, Road, Spin, Spindle, Surface,
};
use ringtire_host_sim::rigs::{cleat, envelop, modal, settle, static_rig};
use ringtire_host_sim::tire_file::TireFile;

fn model(segments: usize, options: ModelOptions) -> (TireFile, FullModel) {
    let tire = TireFile::load_or_default(None).unwrap();
    let p = FullParams::from_tire(&tire, segments).unwrap();
    (tire.clone(), FullModel::new(p, options).unwrap())
}

fn ring(tire: &TireFile) -> Ring {
    Ring::new(tire.ring.coefficients(), Formulation::Consistent).unwrap()
}

#[test]
fn fixed_spindle_modes_match_the_consistent_ring_within_2_percent() {
    let (tire, mut m) = model(128, ModelOptions::default());
    let res = modal::standing(&mut m, &ring(&tire), 6);
    assert_eq!(res.len(), 7, "torsion and n = 1..6");
    for r in &res {
        let err = (r.frequency_hz / r.reference_hz - 1.0).abs();
        assert!(
            err < 0.02,
            "n = {}: {} vs {} Hz",
            r.wave_number,
            r.frequency_hz,
            r.reference_hz
        );
    }
    // Table 5: torsion 41 Hz, translation 64 Hz, n = 2 86 Hz, with 3 %, 2 %, 2 % damping.
    for (n, f, z) in [(0usize, 41.0, 0.03), (1, 64.0, 0.02), (2, 86.0, 0.02)] {
        assert!(
            (res[n].frequency_hz - f).abs() < 0.02 * f,
            "n = {n}: {}",
            res[n].frequency_hz
        );
        let zeta = res[n].damping_ratio.unwrap();
        assert!((zeta - z).abs() < 0.1 * z, "n = {n}: damping {zeta}");
    }
}

#[test]
fn modes_converge_with_the_number_of_segments() {
    let (tire, _) = model(64, ModelOptions::default());
    let r = ring(&tire);
    let worst = |n_s: usize| {
        let (_, mut m) = model(n_s, ModelOptions::default());
        modal::standing(&mut m, &r, 6)
            .iter()
            .map(|x| (x.frequency_hz / x.reference_hz - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let (e64, e128, e256) = (worst(64), worst(128), worst(256));
    assert!(e128 < e64 && e256 < e128, "{e64} {e128} {e256}");
    assert!(e64 < 0.02, "{e64}");
}

#[test]
fn rolling_branches_match_eq8_within_3_percent_and_n1_does_not_move() {
    let (tire, mut m) = model(
        128,
        ModelOptions {
            damping: false,
            ..ModelOptions::default()
        },
    );
    let r = ring(&tire);
    let (res, _) = modal::rotating(&mut m, &r, 5.0, 4, 1.5).unwrap();
    for x in res.iter().filter(|x| x.wave_number >= 2) {
        let err = (x.frequency_hz / x.reference_hz - 1.0).abs();
        assert!(
            err < 0.03,
            "n = {} {}: {} vs {}",
            x.wave_number,
            x.branch,
            x.frequency_hz,
            x.reference_hz
        );
    }
    // The two branches of n = 2 are split by the spin, as Eq. 8 says.
    let n2: Vec<f64> = res
        .iter()
        .filter(|x| x.wave_number == 2)
        .map(|x| x.frequency_hz.abs())
        .collect();
    assert!((n2[0] - n2[1]).abs() > 5.0, "{n2:?}");
    // n = 1 at 5 Hz spin equals n = 1 standing.
    let still = modal::standing(&mut m, &r, 1)[1].frequency_hz;
    for x in res.iter().filter(|x| x.wave_number == 1) {
        assert!(
            (x.frequency_hz.abs() - still).abs() < 0.01 * still,
            "{} vs {still}",
            x.frequency_hz
        );
    }
    // And Eq. 8 itself has no spin dependence at n = 1.
    let b = dispersion::fixed_frame(&r, 1.0, hz_to_rad_s(5.0)).unwrap();
    assert!((b.plus + b.minus).abs() < 1e-9);
}

#[test]
fn energy_drifts_less_than_0_1_percent_in_1_s_spinning_unloaded() {
    let (_, mut m) = model(
        128,
        ModelOptions {
            dt: None,
            damping: false,
            friction: false,
        },
    );
    let road = Road::flat();
    let mut s = m.initial_state([0.0, 1.0], [0.0, 0.0], hz_to_rad_s(10.0));
    // Excite the belt too, not just the rigid spin.
    s.vel[5][1] += 0.5;
    let ctl = Control {
        spindle: Spindle::Fixed,
        spin: Spin::Free { torque: 0.0 },
        relax: 0.0,
    };
    let e0 = m.energy(&s).total();
    let mut worst: f64 = 0.0;
    let steps = (1.0 / m.dt()).round() as usize;
    for i in 0..steps {
        m.step(&mut s, &road, &ctl);
        if i % 50 == 0 {
            worst = worst.max((m.energy(&s).total() - e0).abs());
        }
    }
    eprintln!("energy drift over 1 s: {:.2e} of {e0:.1} J", worst / e0);
    assert!(worst / e0 < 1e-3, "drift {worst} J of {e0} J");
    assert!(e0 > 4000.0, "the rigid spin alone holds {e0} J");
}

/// Total angular momentum about the fixed spindle, rim plus belt nodes, kg·m²/s about +y.
fn angular_momentum(m: &FullModel, s: &ringtire_host_sim::full::State) -> f64 {
    let node_mass = m.params.belt_mass / m.params.segments as f64;
    let belt: f64 = s
        .pos
        .iter()
        .zip(&s.vel)
        .map(|(p, v)| {
            let (rx, rz) = (p[0] - s.center[0], p[1] - s.center[1]);
            node_mass * (rz * v[0] - rx * v[1])
        })
        .sum();
    m.params.wheel_inertia * s.omega + belt
}

/// Every force of the free tire (no road) is internal, the quasistatic rigs' relaxation damping
/// included: it damps the belt against the rim, and the rim takes its reaction. So the total
/// angular momentum of rim and belt is conserved by the step (symplectic Euler conserves it
/// exactly for internal forces, up to rounding), while the damping brings the belt to the rim's
/// spin. Without the reaction the relaxation damping drove a 10 Hz fore-aft oscillation of
/// several kN in the quasistatic envelopment.
#[test]
fn relaxation_damping_conserves_angular_momentum() {
    let (_, mut m) = model(128, ModelOptions::default());
    let road = Road::flat();
    // Rim at 10 rad/s, belt at 14 rad/s: the damping has work to do.
    let mut s = m.initial_state([0.0, 1.0], [0.0, 0.0], 10.0);
    for (p, v) in s.pos.iter().zip(s.vel.iter_mut()) {
        let (rx, rz) = (p[0] - s.center[0], p[1] - s.center[1]);
        *v = [14.0 * rz, -14.0 * rx];
    }
    let ctl = Control {
        spindle: Spindle::Fixed,
        spin: Spin::Free { torque: 0.0 },
        relax: settle::RELAX,
    };
    let l0 = angular_momentum(&m, &s);
    let mut worst: f64 = 0.0;
    for _ in 0..20_000 {
        m.step(&mut s, &road, &ctl);
        worst = worst.max((angular_momentum(&m, &s) - l0).abs());
    }
    // After 0.2 s (70 relaxation time constants) the belt turns with the rim, at the common
    // spin that conserves the momentum: (IW·10 + I_belt·14)/(IW + I_belt).
    let r = m.params.belt_radius;
    let ib = m.params.belt_mass * r * r;
    let iw = m.params.wheel_inertia;
    let common = (iw * 10.0 + ib * 14.0) / (iw + ib);
    assert!((s.omega - common).abs() < 0.02, "{} vs {common}", s.omega);
    assert!(worst / l0.abs() < 1e-9, "drift {worst} of {l0}");
}

#[test]
fn quasistatic_envelopment_shows_the_papers_trends() {
    let (_, mut m) = model(128, ModelOptions::default());
    let mut ratios = Vec::new();
    for p in [2670.0, 4450.0, 6230.0, 8010.0, 9790.0] {
        let c = envelop::run_one(&mut m, p, 0.014, 0.5).unwrap();
        let k = c.metrics();
        // A free wheel rolled slowly over the cleat: the fore-aft force is the cleat's
        // horizontal reaction, a fraction of the vertical one, never a sustained oscillation
        // (the unreacted relaxation damping once drove one of over 10 kN).
        let fx_max = c.fx.iter().fold(0.0f64, |a, f| a.max(f.abs()));
        let fz_max = c.fz.iter().fold(0.0f64, |a, f| a.max(*f));
        assert!(fx_max < 0.15 * fz_max, "{p} N: |Fx| up to {fx_max} N");
        if p >= 6230.0 {
            assert!(
                k.centre_minimum,
                "{p} N: no local minimum at the centre: {k:?}"
            );
        }
        ratios.push(k.peak_ratio);
    }
    assert!(ratios[0] >= 1.5, "peak ratio at 2670 N: {}", ratios[0]);
    assert!(ratios.windows(2).all(|w| w[1] < w[0]), "{ratios:?}");
}

#[test]
fn cleat_at_30_kmh_has_the_papers_peaks_and_the_rigid_belt_explains_fx() {
    let (_, mut m) = model(128, ModelOptions::default());
    let prep = cleat::prepare(&mut m, Surface::Flat, 4450.0).unwrap();
    let run = cleat::run_speed(
        &mut m,
        &prep,
        Surface::Flat,
        &CleatShape::Semicircular { radius: 0.01 },
        30.0 / 3.6,
    )
    .unwrap();
    let a = run.analyse();
    let fz = a.fz_peaks[0].frequency_hz;
    assert!((64.0..=75.0).contains(&fz), "dominant Fz peak {fz} Hz");
    let fx = a
        .fx_peaks
        .iter()
        .find(|p| (22.0..=34.0).contains(&p.frequency_hz))
        .map(|p| p.frequency_hz);
    let fx = fx.unwrap_or_else(|| panic!("no Fx peak in 22-34 Hz: {:?}", a.fx_peaks));
    // Eq. 22 with the model's own footprint stiffness and wheel inertia.
    let rigid = cleat::rigid_belt_prediction(&m, prep.footprint_stiffness).unwrap();
    assert!(
        (fx - rigid[0]).abs() < 0.1 * rigid[0],
        "Fx peak {fx} Hz vs rigid belt {} Hz",
        rigid[0]
    );
}

#[test]
fn static_stiffness_and_contact_length_are_plausible() {
    let (_, mut m) = model(128, ModelOptions::default());
    let p = static_rig::at_preload(&mut m, 4450.0).unwrap();
    assert!((p.load - 4450.0).abs() < 10.0);
    // A P235/75R17 carries 4450 N at 10-25 mm with a 80-200 mm footprint.
    assert!((0.010..0.025).contains(&p.deflection), "{}", p.deflection);
    assert!(
        (0.08..0.2).contains(&p.contact_length),
        "{}",
        p.contact_length
    );
    assert!(p.stiffness > 1e5 && p.stiffness < 6e5, "{}", p.stiffness);
}

#[test]
fn results_converge_with_the_step_size() {
    let peak = |dt: f64| {
        let (_, mut m) = model(
            128,
            ModelOptions {
                dt: Some(dt),
                ..ModelOptions::default()
            },
        );
        let prep = cleat::prepare(&mut m, Surface::Flat, 4450.0).unwrap();
        let run = cleat::run_speed(
            &mut m,
            &prep,
            Surface::Flat,
            &CleatShape::Semicircular { radius: 0.01 },
            30.0 / 3.6,
        )
        .unwrap();
        run.analyse().extremes[0]
    };
    let (a, b, c) = (peak(1.6e-5), peak(8e-6), peak(4e-6));
    assert!((b - c).abs() < (a - b).abs().max(2.0), "{a} {b} {c}");
    assert!((b - c).abs() < 0.01 * c, "{b} vs {c}");
}

#[test]
fn errors_are_clear() {
    // Paper-form coefficients are refused, naming the reason and the fix.
    let paper = TireFile::load("bundled:tires/p235-70r17-240kpa").unwrap();
    let e = FullParams::from_tire(&paper, 128).unwrap_err().to_string();
    assert!(
        e.contains("consistent") && e.contains("52 Hz") && e.contains("Fix"),
        "{e}"
    );
    // An impossible preload.
    let (_, mut m) = model(64, ModelOptions::default());
    let e = settle::preload(&mut m, &Road::flat(), 1.0e6)
        .unwrap_err()
        .to_string();
    assert!(e.contains("impossible preload"), "{e}");
    // A step size beyond the stability limit.
    let tire = TireFile::load_or_default(None).unwrap();
    let p = FullParams::from_tire(&tire, 128).unwrap();
    let e = FullModel::new(
        p,
        ModelOptions {
            dt: Some(5e-5),
            ..ModelOptions::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("stability limit"), "{e}");
    // ... and the limit is real: just above it the run diverges, below it stays finite.
    let p = FullParams::from_tire(&tire, 64).unwrap();
    let ok = FullModel::new(
        p.clone(),
        ModelOptions {
            dt: Some(2e-5),
            damping: false,
            friction: false,
        },
    )
    .unwrap();
    let limit = ok.d.dt_limit;
    for (scale, finite) in [(0.95, true), (1.3, false)] {
        let mut m = FullModel::new(
            p.clone(),
            ModelOptions {
                dt: Some(limit * 0.999),
                damping: false,
                friction: false,
            },
        )
        .unwrap();
        m.d.dt = limit * scale;
        let mut s = m.initial_state([0.0, 1.0], [0.0, 0.0], 0.0);
        s.vel[3][0] = 1e-3;
        let ctl = Control {
            spindle: Spindle::Fixed,
            spin: Spin::Prescribed,
            relax: 0.0,
        };
        for _ in 0..20_000 {
            m.step(&mut s, &Road::flat(), &ctl);
        }
        let big = s
            .pos
            .iter()
            .any(|q| !(q[0].is_finite() && q[1].is_finite()) || q[1].abs() > 10.0);
        assert_eq!(!big, finite, "dt = {scale} x limit");
    }
}

#[test]
fn force_control_and_displacement_control_agree() {
    let (_, mut m) = model(128, ModelOptions::default());
    let (_, d_disp, _) = settle::preload(&mut m, &Road::flat(), 4450.0).unwrap();
    let (_, d_force, o) = settle::preload_force_control(&mut m, &Road::flat(), 4450.0).unwrap();
    assert!((o.fz - 4450.0).abs() < 10.0, "{}", o.fz);
    assert!((d_disp - d_force).abs() < 1e-4, "{d_disp} vs {d_force}");
}

#[test]
fn progressive_sidewall_stiffens_and_drum_cleat_keeps_the_vertical_peak() {
    let mut tire = TireFile::load_or_default(None).unwrap();
    let linear = {
        let mut m = FullModel::new(
            FullParams::from_tire(&tire, 96).unwrap(),
            ModelOptions::default(),
        )
        .unwrap();
        static_rig::at_preload(&mut m, 6000.0).unwrap().stiffness
    };
    tire.full.sidewall_progressive = true;
    tire.full.sidewall_progression = Some(2.0);
    let mut m = FullModel::new(
        FullParams::from_tire(&tire, 96).unwrap(),
        ModelOptions::default(),
    )
    .unwrap();
    let progressive = static_rig::at_preload(&mut m, 6000.0).unwrap().stiffness;
    assert!(progressive > linear, "{progressive} vs {linear}");
    // On a 1.25 m drum the 30 km/h cleat still excites the loaded vertical mode.
    let (_, mut m) = model(96, ModelOptions::default());
    let drum = Surface::Drum {
        radius: 1.25,
        angular_velocity: 0.0,
    };
    let prep = cleat::prepare(&mut m, drum, 4450.0).unwrap();
    let run = cleat::run_speed(
        &mut m,
        &prep,
        drum,
        &CleatShape::Semicircular { radius: 0.01 },
        30.0 / 3.6,
    )
    .unwrap();
    let fz = run.analyse().fz_peaks[0].frequency_hz;
    assert!((64.0..=75.0).contains(&fz), "{fz}");
}
