//! The simple enveloping model (Eqs. 16-19) against ring-model.md's table, and against an
//! independent solution: Newton's method for the footprint angle and Simpson quadrature.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)] // test code: a failed expectation is a test failure

use ringtire::envelope::{EnvelopeModel, LineElement};

const R0: f64 = 0.392;
const H: f64 = 0.014;
const GAMMA: f64 = 0.5;

#[test]
fn normalised_force_matches_ring_model_table() {
    let m = EnvelopeModel::new(R0, H, GAMMA, 1.0e6, LineElement::Exact).expect("model");
    for (d_mm, ratio) in [
        (2.5, 1.81),
        (5.0, 1.39),
        (10.0, 1.15),
        (20.0, 1.06),
        (50.0, 1.02),
    ] {
        let got = m.normalised_force(R0 - d_mm * 1e-3).expect("ratio");
        assert!((got - ratio).abs() < 0.005, "{d_mm} mm: {got} vs {ratio}");
    }
}

#[test]
fn ratio_falls_monotonically_with_deflection() {
    let m = EnvelopeModel::new(R0, H, GAMMA, 1.0e6, LineElement::Exact).expect("model");
    let mut last = f64::INFINITY;
    for i in 0..200 {
        let d = 2.5e-3 + f64::from(i) * 0.25e-3;
        let r = m.normalised_force(R0 - d).expect("ratio");
        assert!(r < last, "{d}: {r} >= {last}");
        last = r;
    }
}

fn independent_force(rl: f64, h: f64, exact: bool) -> f64 {
    use std::f64::consts::PI;
    // Eq. 16/17 by Newton from phi = 0.5.
    let target = R0 * PI - GAMMA * h;
    let g = |p: f64| rl * ((PI - p) / p.cos() + p.tan()) - target;
    let mut p: f64 = 0.5;
    for _ in 0..60 {
        let dg = (g(p + 1e-7) - g(p - 1e-7)) / 2e-7;
        p -= g(p) / dg;
    }
    let phi0 = h / (2.0 * rl);
    let f = |phi: f64| {
        let c = phi.cos();
        (R0 * c - rl) * if exact { rl / (c * c) } else { rl / c }
    };
    let n = 4000;
    let step = (p - phi0) / f64::from(n);
    let mut s = f(phi0) + f(p);
    for i in 1..n {
        s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(phi0 + f64::from(i) * step);
    }
    (R0 - rl + h) * h + 2.0 * s * step / 3.0
}

#[test]
fn force_matches_independent_solution_for_both_line_elements() {
    for (le, exact) in [(LineElement::Exact, true), (LineElement::Printed, false)] {
        let m = EnvelopeModel::new(R0, H, GAMMA, 1.0, le).expect("model");
        for d in [3e-3, 10e-3, 40e-3] {
            let rl = R0 - d;
            let got = m.evaluate(rl).expect("force").force;
            let want = independent_force(rl, H, exact);
            assert!(
                ((got - want) / want).abs() < 1e-8,
                "{le:?} {d}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn printed_line_element_differs_by_at_most_0_3_percent_in_the_ratio() {
    let a = EnvelopeModel::new(R0, H, GAMMA, 1.0, LineElement::Exact).expect("model");
    let b = EnvelopeModel::new(R0, H, GAMMA, 1.0, LineElement::Printed).expect("model");
    for i in 0..100 {
        let rl = R0 - 2.5e-3 - f64::from(i) * 0.5e-3;
        let (x, y) = (
            a.normalised_force(rl).expect("a"),
            b.normalised_force(rl).expect("b"),
        );
        assert!(((x - y) / x).abs() <= 0.003, "{rl}: {x} vs {y}");
    }
}
