//! The 3-DOF rigid belt in ground contact (Eqs. 20-22): ring-model.md's worked example, and the
//! inverse problem.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp
)] // test code: a failed expectation is a test failure

use nalgebra::Matrix3;
use ringtire::rigid_ring::{self, RigidRing, RigidRingError};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

fn example() -> RigidRing {
    // P235/75R17: Table 5 torsion 41 Hz and translation 64 Hz; mB = 8.75 kg, R = 0.371 m,
    // KFP = 1.51e6 N/m, IW = 1.06 kg m^2 (ring-model.md).
    let ct = (TWO_PI * 41.0).powi(2);
    RigidRing {
        belt_mass: 8.75,
        belt_radius: 0.371,
        c_r: 2.0 * (TWO_PI * 64.0).powi(2) - ct,
        c_t: ct,
        footprint_stiffness: 1.51e6,
        wheel_inertia: 1.06,
    }
}

#[test]
fn forward_gives_the_papers_28_61_109_hz() {
    let m = example().modes().expect("modes");
    for (got, paper) in m.frequencies_hz.iter().zip([28.0, 61.0, 109.0]) {
        assert!((got - paper).abs() <= 1.0, "{got} vs {paper}");
    }
}

#[test]
fn forward_matches_an_independent_eigen_solution() {
    // Eigenvalues of M^-1 K from the energy expressions (Eq. 20/21) written out here.
    let r = example();
    let (rr, kt, kr, kfp) = (
        r.belt_radius,
        r.c_t * r.belt_mass,
        r.c_r * r.belt_mass,
        r.footprint_stiffness,
    );
    let ib = r.belt_mass * rr * rr;
    #[rustfmt::skip]
    let k = Matrix3::new(
        kt * rr * rr, -kt * rr * rr, 0.0,
        -kt * rr * rr, (kfp + kt) * rr * rr, kfp * rr,
        0.0, kfp * rr, kfp + 0.5 * (kr + kt),
    );
    let minv = Matrix3::from_diagonal(&nalgebra::Vector3::new(
        1.0 / r.wheel_inertia,
        1.0 / ib,
        1.0 / r.belt_mass,
    ));
    let mut f: Vec<f64> = (minv * k)
        .complex_eigenvalues()
        .iter()
        .map(|z| z.re.sqrt() / TWO_PI)
        .collect();
    f.sort_by(f64::total_cmp);
    let m = r.modes().expect("modes");
    for (a, b) in m.frequencies_hz.iter().zip(&f) {
        assert!((a - b).abs() < 1e-6 * b, "{a} vs {b}");
    }
    // The first mode rocks wheel and belt together against the footprint (Fig. 16).
    let s = m.shapes[0];
    assert!(s[0] > 0.0 && s[1] > 0.0, "{s:?}");
    // The second rotates them out of phase.
    let s = m.shapes[1];
    assert!(s[0] * s[1] < 0.0, "{s:?}");
}

#[test]
fn inverse_recovers_kfp_and_iw_within_2_percent() {
    let r = example();
    let m = r.modes().expect("modes");
    let back = rigid_ring::identify(
        r.belt_mass,
        r.belt_radius,
        r.c_r,
        r.c_t,
        m.frequencies_hz[0],
        m.frequencies_hz[1],
    )
    .expect("inverse");
    assert!(
        (back.footprint_stiffness / 1.51e6 - 1.0).abs() < 0.02,
        "{}",
        back.footprint_stiffness
    );
    assert!(
        (back.wheel_inertia / 1.06 - 1.0).abs() < 0.02,
        "{}",
        back.wheel_inertia
    );
    // From the frequencies rounded to the paper's printed 28/61 Hz the inverse still solves;
    // the answer moves because the printed digits are coarse.
    let rounded = rigid_ring::identify(r.belt_mass, r.belt_radius, r.c_r, r.c_t, 28.0, 61.0)
        .expect("rounded");
    let again = rounded.modes().expect("modes");
    assert!(
        (again.frequencies_hz[0] - 28.0).abs() < 1e-6
            && (again.frequencies_hz[1] - 61.0).abs() < 1e-6
    );
}

#[test]
fn inverse_without_a_physical_solution_is_an_error() {
    let r = example();
    // Both frequencies above the unloaded translation mode: the footprint only stiffens.
    assert_eq!(
        rigid_ring::identify(r.belt_mass, r.belt_radius, r.c_r, r.c_t, 100.0, 120.0),
        Err(RigidRingError::NoPhysicalSolution)
    );
    assert!(matches!(
        rigid_ring::identify(r.belt_mass, -1.0, r.c_r, r.c_t, 28.0, 61.0),
        Err(RigidRingError::NotPositive(..))
    ));
}
