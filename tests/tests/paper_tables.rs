//! Tables 2 and 4 of Dorfi (2004), recomputed from the bundled data through the library.
//! Expected values are the paper's printed numbers.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)] // test code: a failed expectation is a test failure

use ringtire::Formulation;
use ringtire::identify::{Bending, FitOptions};
use ringtire_host_sim::modal_file::ModalData;
use ringtire_host_sim::tire_file::TireFile;

fn fit(
    file: &str,
    max: u32,
    bending: Bending,
    formulation: Formulation,
) -> ringtire::identify::Fit {
    let data = ModalData::load(file).expect("bundled modal data");
    data.mode_set()
        .fit(FitOptions {
            formulation,
            bending,
            max_wave_number: Some(max),
        })
        .expect("fit")
}

const EXP: &str = "bundled:modes/p235-70r17-exp";
const FE: &str = "bundled:modes/p235-70r17-fe";

#[test]
fn table2_all_five_rows_within_one_in_the_last_digit() {
    let rows: [(&str, u32, Bending, [f64; 4]); 5] = [
        (
            EXP,
            3,
            Bending::Fit,
            [-1_353.0, 46_518.0, 312_609.0, 83_174.0],
        ),
        (EXP, 2, Bending::Zero, [0.0, 41_107.0, 312_609.0, 83_174.0]),
        (
            EXP,
            4,
            Bending::Fit,
            [-511.0, 38_200.0, 319_787.0, 82_163.0],
        ),
        (EXP, 4, Bending::Zero, [0.0, 29_089.0, 339_062.0, 78_681.0]),
        (FE, 8, Bending::Zero, [0.0, 22_722.0, 406_329.0, 67_089.0]),
    ];
    for (file, max, bending, printed) in rows {
        let c = fit(file, max, bending, Formulation::Paper)
            .coefficients
            .to_array();
        for (k, (got, want)) in c.iter().zip(printed).enumerate() {
            assert!(
                (got - want).abs() <= 1.0,
                "{file} n<={max} {bending:?} coefficient {k}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn five_modes_with_cb_zero_before_the_fit_is_the_best_option_without_cb() {
    // Judged on all five measured modes, as in the paper's Fig. 3.
    let options = [
        (2, Bending::Zero),
        (3, Bending::ZeroAfterFit),
        (4, Bending::Zero),
        (4, Bending::ZeroAfterFit),
    ];
    let rms: Vec<f64> = options
        .iter()
        .map(|&(max, b)| fit(EXP, max, b, Formulation::Paper).rms_error_all_hz)
        .collect();
    let best = rms
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, _)| i);
    assert_eq!(best, Some(2), "{rms:?}");
    // ring-model.md: about 1.2 Hz.
    assert!((rms[2] - 1.18).abs() < 0.01, "{}", rms[2]);
}

#[test]
fn consistent_formulation_fits_table1_better() {
    // ring-model.md, "The finding": paper / consistent RMS (Hz).
    let cases = [
        (EXP, 4, Bending::Zero, 1.18, 0.58),
        (FE, 8, Bending::Zero, 3.83, 3.39),
        (EXP, 4, Bending::Fit, 0.35, 0.12),
        (FE, 8, Bending::Fit, 0.96, 0.39),
    ];
    for (file, max, b, paper, consistent) in cases {
        let p = fit(file, max, b, Formulation::Paper).rms_error_hz;
        let c = fit(file, max, b, Formulation::Consistent).rms_error_hz;
        assert!((p - paper).abs() < 0.006, "{file} {b:?} paper {p}");
        assert!(
            (c - consistent).abs() < 0.006,
            "{file} {b:?} consistent {c}"
        );
    }
}

#[test]
fn consistent_default_tire_matches_ring_model() {
    // ring-model.md: cT = (2*pi*41)^2, cR = 2*(2*pi*64)^2 - cT, cI about 30,400 (paper form
    // about 40,600), all from Table 5 with cB = 0.
    let tire = TireFile::load_or_default(None).expect("default tire");
    let c = tire.ring.coefficients();
    let w = |f: f64| (2.0 * std::f64::consts::PI * f).powi(2);
    assert_eq!(tire.ring.formulation(), Formulation::Consistent);
    assert!((c.c_t - w(41.0)).abs() < 1e-6 * w(41.0));
    assert!((c.c_r - (2.0 * w(64.0) - w(41.0))).abs() < 1e-6 * c.c_r);
    assert!((c.c_i - 30_400.0).abs() < 100.0, "{}", c.c_i);
    let paper = fit(
        "bundled:modes/p235-75r17-fixed-spindle",
        2,
        Bending::Zero,
        Formulation::Paper,
    );
    assert!(
        (paper.coefficients.c_i - 40_600.0).abs() < 100.0,
        "{}",
        paper.coefficients.c_i
    );
}

fn sig3(v: f64) -> f64 {
    let mag = v.abs().log10().floor() as i32;
    let f = 10f64.powi(2 - mag);
    (v * f).round() / f
}

#[test]
fn table4_to_three_significant_digits() {
    // Belt tension TI, hoop tension at 35 psi (rows 1 and 3), kR, kT.
    let rows = [
        (
            "bundled:tires/p235-70r17-240kpa",
            15_030.0,
            Some(15_670.0),
            7.27e6,
            1.69e6,
        ),
        (
            "bundled:tires/p235-70r17-260kpa",
            16_090.0,
            None,
            7.67e6,
            1.74e6,
        ),
        (
            "bundled:tires/p175-70r14-240kpa",
            8_760.0,
            Some(8_940.0),
            9.35e6,
            2.78e6,
        ),
    ];
    for (file, ti, hoop, kr, kt) in rows {
        let tire = TireFile::load(file).expect("bundled tire");
        let p = tire.belt.to_physical(tire.ring.coefficients());
        assert_eq!(sig3(p.tension), sig3(ti), "{file} TI {}", p.tension);
        assert_eq!(
            sig3(p.radial_stiffness),
            sig3(kr),
            "{file} kR {}",
            p.radial_stiffness
        );
        assert_eq!(
            sig3(p.tangential_stiffness),
            sig3(kt),
            "{file} kT {}",
            p.tangential_stiffness
        );
        if let Some(h) = hoop {
            let th = tire
                .belt
                .hoop_tension(tire.pressure.expect("pressure"))
                .expect("hoop");
            assert_eq!(sig3(th), sig3(h), "{file} hoop {th}");
        }
    }
}
