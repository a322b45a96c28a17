//! The rigid belt in ground contact: 3 degrees of freedom, Eqs. 20-22.
//!
//! Degrees of freedom `q = (θW, θB, x)`: wheel rotation and belt rotation (rad, positive when
//! rolling forward, about +y in ISO 8855) and belt fore/aft translation (m, +x forward). The
//! footprint holds the belt's contact point through the shear stiffness `KFP` (N/m).
//!
//! ```text
//! T = mB·ẋ²/2 + IW·θ̇W²/2 + IB·θ̇B²/2                                          (Eq. 20)
//! V = KFP·(x + R·θB)²/2 + KT·R²·(θB - θW)²/2 + (KT + KR)/2·x²/2                (Eq. 21)
//! M = diag(IW, IB, mB)
//! K = [[KT·R², -KT·R², 0], [-KT·R², (KFP+KT)·R², KFP·R], [0, KFP·R, KFP+(KR+KT)/2]]  (Eq. 22)
//! ```
//!
//! with `IB = mB·R²`, `KT = cT·mB` and `KR = cR·mB` (`ring-model.md`): with the wheel held and no
//! footprint the model gives exactly the torsion frequency `sqrt(cT)` and the translation
//! frequency `sqrt((cR+cT)/2)` of Eq. 3 at `n = 1`.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// Inputs of the 3-DOF model.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct RigidRing {
    /// Belt mass `mB`, kg.
    pub belt_mass: f64,
    /// Belt radius `R`, m.
    pub belt_radius: f64,
    /// Radial sidewall coefficient `cR`, (rad/s)².
    pub c_r: f64,
    /// Tangential sidewall coefficient `cT`, (rad/s)².
    pub c_t: f64,
    /// Footprint fore/aft shear stiffness `KFP`, N/m.
    pub footprint_stiffness: f64,
    /// Wheel (rim plus everything rotating with it) inertia `IW`, kg·m².
    pub wheel_inertia: f64,
}

/// Which input is bad.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum RigidRingField {
    /// [`RigidRing::belt_mass`].
    BeltMass,
    /// [`RigidRing::belt_radius`].
    BeltRadius,
    /// [`RigidRing::c_r`].
    CR,
    /// [`RigidRing::c_t`].
    CT,
    /// [`RigidRing::footprint_stiffness`].
    FootprintStiffness,
    /// [`RigidRing::wheel_inertia`].
    WheelInertia,
    /// The first measured frequency.
    FirstFrequency,
    /// The second measured frequency.
    SecondFrequency,
}

/// Errors of the forward and inverse problems.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum RigidRingError {
    /// An input is not finite and positive.
    NotPositive(RigidRingField, f64),
    /// The two measured frequencies must satisfy `0 < f1 < f2`.
    FrequenciesNotAscending,
    /// No positive `KFP` and `IW` make `f1` and `f2` the two lowest modes.
    NoPhysicalSolution,
    /// Two distinct positive solutions exist; the data do not decide between them.
    Ambiguous {
        /// The two footprint stiffnesses, N/m.
        footprint_stiffness: [f64; 2],
    },
}

impl core::fmt::Display for RigidRingError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            RigidRingError::NotPositive(field, v) => {
                write!(f, "{field:?} = {v} must be finite and > 0")
            }
            RigidRingError::FrequenciesNotAscending => {
                write!(f, "the measured frequencies must satisfy 0 < f1 < f2")
            }
            RigidRingError::NoPhysicalSolution => write!(
                f,
                "no positive footprint stiffness and wheel inertia make these the two lowest \
                 fore/aft modes of the 3-DOF model (Eq. 22): check the frequencies against the \
                 unloaded torsion and translation frequencies of the tire"
            ),
            RigidRingError::Ambiguous {
                footprint_stiffness,
            } => write!(
                f,
                "two solutions fit: KFP = {:.4e} N/m and {:.4e} N/m",
                footprint_stiffness[0], footprint_stiffness[1]
            ),
        }
    }
}

/// The three modes, in ascending frequency.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct RigidRingModes {
    /// Natural frequencies, Hz, ascending.
    pub frequencies_hz: [f64; 3],
    /// Mode shapes `(θW [rad], θB [rad], x [m])`, each scaled so that its largest component in
    /// `(θW·R, θB·R, x)` (all in metres at the belt) is +1.
    pub shapes: [[f64; 3]; 3],
}

fn positive(field: RigidRingField, v: f64) -> Result<f64, RigidRingError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(RigidRingError::NotPositive(field, v))
    }
}

impl RigidRing {
    fn validate(&self) -> Result<(), RigidRingError> {
        use RigidRingField as F;
        positive(F::BeltMass, self.belt_mass)?;
        positive(F::BeltRadius, self.belt_radius)?;
        positive(F::CR, self.c_r)?;
        positive(F::CT, self.c_t)?;
        positive(F::FootprintStiffness, self.footprint_stiffness)?;
        positive(F::WheelInertia, self.wheel_inertia)?;
        Ok(())
    }

    /// Mass matrix `M = diag(IW, IB, mB)` (Eq. 22).
    #[must_use]
    pub fn mass_matrix(&self) -> Matrix3<f64> {
        let r = self.belt_radius;
        Matrix3::from_diagonal(&Vector3::new(
            self.wheel_inertia,
            self.belt_mass * r * r,
            self.belt_mass,
        ))
    }

    /// Stiffness matrix `K`, the Hessian of Eq. 21 (Eq. 22).
    #[must_use]
    pub fn stiffness_matrix(&self) -> Matrix3<f64> {
        let r = self.belt_radius;
        let kt = self.c_t * self.belt_mass;
        let kr = self.c_r * self.belt_mass;
        let kfp = self.footprint_stiffness;
        let a = kt * r * r;
        Matrix3::new(
            a,
            -a,
            0.0,
            -a,
            (kfp + kt) * r * r,
            kfp * r,
            0.0,
            kfp * r,
            kfp + 0.5 * (kr + kt),
        )
    }

    /// Eigenfrequencies and mode shapes of `K·q = ω²·M·q`.
    ///
    /// # Errors
    /// [`RigidRingError::NotPositive`] names a bad input.
    pub fn modes(&self) -> Result<RigidRingModes, RigidRingError> {
        self.validate()?;
        let m = self.mass_matrix();
        let inv_sqrt = Vector3::new(
            1.0 / libm::sqrt(m[(0, 0)]),
            1.0 / libm::sqrt(m[(1, 1)]),
            1.0 / libm::sqrt(m[(2, 2)]),
        );
        let s = Matrix3::from_diagonal(&inv_sqrt);
        // Symmetric standard form A = M^-1/2 K M^-1/2, same eigenvalues.
        let a = s * self.stiffness_matrix() * s;
        let eig = SymmetricEigen::new(a);
        let mut order = [0usize, 1, 2];
        order.sort_unstable_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let r = self.belt_radius;
        let mut out = RigidRingModes {
            frequencies_hz: [0.0; 3],
            shapes: [[0.0; 3]; 3],
        };
        for (k, &i) in order.iter().enumerate() {
            let lambda = eig.eigenvalues[i].max(0.0);
            out.frequencies_hz[k] = crate::rad_s_to_hz(libm::sqrt(lambda));
            let v = s * eig.eigenvectors.column(i);
            let belt_metres = [v[0] * r, v[1] * r, v[2]];
            let big = belt_metres
                .iter()
                .copied()
                .fold(0.0_f64, |acc, x| if x.abs() > acc.abs() { x } else { acc });
            let scale = if big == 0.0 { 1.0 } else { 1.0 / big };
            out.shapes[k] = [v[0] * scale, v[1] * scale, v[2] * scale];
        }
        Ok(out)
    }
}

/// Identifies `KFP` and `IW` from the two lowest measured loaded fore/aft frequencies `f1 < f2`
/// (Hz), given the belt mass, radius, `cR` and `cT`.
///
/// `det(K - λM)` is bilinear in `(KFP, IW)`: `α + β·KFP + IW·(γ + δ·KFP) = 0` at each measured
/// `λ = ω²`. Eliminating `IW` leaves a quadratic in `KFP`; each positive root with a positive
/// `IW` is checked by the forward model to make `f1` and `f2` the two lowest modes.
///
/// # Errors
/// [`RigidRingError::NoPhysicalSolution`] when no positive pair fits, [`RigidRingError::Ambiguous`]
/// when two do, and [`RigidRingError::NotPositive`] / [`RigidRingError::FrequenciesNotAscending`]
/// for bad inputs.
pub fn identify(
    belt_mass: f64,
    belt_radius: f64,
    c_r: f64,
    c_t: f64,
    f1_hz: f64,
    f2_hz: f64,
) -> Result<RigidRing, RigidRingError> {
    use RigidRingField as F;
    let mb = positive(F::BeltMass, belt_mass)?;
    let r = positive(F::BeltRadius, belt_radius)?;
    positive(F::CR, c_r)?;
    positive(F::CT, c_t)?;
    let f1 = positive(F::FirstFrequency, f1_hz)?;
    let f2 = positive(F::SecondFrequency, f2_hz)?;
    if f1 >= f2 {
        return Err(RigidRingError::FrequenciesNotAscending);
    }
    let kt = c_t * mb;
    let kr = c_r * mb;
    let ib = mb * r * r;
    let a = kt * r * r;
    let e = 0.5 * (kr + kt);
    // det(K - λM) = α + β·KFP + γ·IW + δ·KFP·IW, derived by expanding along the first row.
    let coeffs = |f_hz: f64| {
        let w = crate::hz_to_rad_s(f_hz);
        let lambda = w * w;
        let s = a - lambda * ib;
        let t = e - lambda * mb;
        let p1 = r * r * t + s;
        let p0 = s * t;
        [
            a * p0 - a * a * t,
            a * p1 - a * a,
            -lambda * p0,
            -lambda * p1,
        ]
    };
    let [a1, b1, g1, d1] = coeffs(f1);
    let [a2, b2, g2, d2] = coeffs(f2);
    // (α1 + β1 K)(γ2 + δ2 K) = (α2 + β2 K)(γ1 + δ1 K)
    let qa = b1 * d2 - b2 * d1;
    let qb = a1 * d2 + b1 * g2 - a2 * d1 - b2 * g1;
    let qc = a1 * g2 - a2 * g1;
    let mut roots = [f64::NAN; 2];
    let scale = qa.abs().max(qb.abs()).max(qc.abs());
    if scale == 0.0 || !scale.is_finite() {
        return Err(RigidRingError::NoPhysicalSolution);
    }
    let (qa, qb, qc) = (qa / scale, qb / scale, qc / scale);
    if qa.abs() < 1e-300 {
        if qb != 0.0 {
            roots[0] = -qc / qb;
        }
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc >= 0.0 {
            // Numerically stable quadratic roots.
            let q = -0.5 * (qb + libm::copysign(libm::sqrt(disc), qb));
            roots[0] = q / qa;
            roots[1] = if q == 0.0 { f64::NAN } else { qc / q };
        }
    }
    let mut found: [Option<RigidRing>; 2] = [None, None];
    for (slot, &kfp) in found.iter_mut().zip(roots.iter()) {
        if !(kfp.is_finite() && kfp > 0.0) {
            continue;
        }
        let den = g1 + d1 * kfp;
        let iw = -(a1 + b1 * kfp) / den;
        if !(iw.is_finite() && iw > 0.0) {
            continue;
        }
        let candidate = RigidRing {
            belt_mass: mb,
            belt_radius: r,
            c_r,
            c_t,
            footprint_stiffness: kfp,
            wheel_inertia: iw,
        };
        if let Ok(m) = candidate.modes() {
            let ok = |got: f64, want: f64| (got - want).abs() <= 1e-6 * want;
            if ok(m.frequencies_hz[0], f1) && ok(m.frequencies_hz[1], f2) {
                *slot = Some(candidate);
            }
        }
    }
    match found {
        [Some(x), None] | [None, Some(x)] => Ok(x),
        [Some(x), Some(y)] => {
            let (kx, ky) = (x.footprint_stiffness, y.footprint_stiffness);
            if (kx - ky).abs() <= 1e-9 * kx.max(ky) {
                Ok(x)
            } else {
                Err(RigidRingError::Ambiguous {
                    footprint_stiffness: [kx, ky],
                })
            }
        }
        [None, None] => Err(RigidRingError::NoPhysicalSolution),
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the point of these checks
mod tests {
    use super::*;

    fn p235() -> RigidRing {
        let ct = crate::hz_to_rad_s(41.0);
        let ct = ct * ct;
        let w1 = crate::hz_to_rad_s(64.0);
        RigidRing {
            belt_mass: 8.75,
            belt_radius: 0.371,
            c_r: 2.0 * w1 * w1 - ct,
            c_t: ct,
            footprint_stiffness: 1.51e6,
            wheel_inertia: 1.06,
        }
    }

    #[test]
    fn decoupled_limits_match_the_ring() {
        // Wheel held (huge IW) and a vanishing footprint: torsion sqrt(cT), translation
        // sqrt((cR+cT)/2).
        let mut r = p235();
        r.footprint_stiffness = 1e-9;
        r.wheel_inertia = 1e12;
        let m = r.modes().unwrap();
        let f_tor = crate::rad_s_to_hz(libm::sqrt(r.c_t));
        let f_tr = crate::rad_s_to_hz(libm::sqrt(0.5 * (r.c_r + r.c_t)));
        assert!((m.frequencies_hz[1] - f_tor).abs() < 1e-6, "{:?}", m);
        assert!((m.frequencies_hz[2] - f_tr).abs() < 1e-6, "{:?}", m);
    }

    #[test]
    fn inverse_recovers_forward() {
        let r = p235();
        let m = r.modes().unwrap();
        let back = identify(
            r.belt_mass,
            r.belt_radius,
            r.c_r,
            r.c_t,
            m.frequencies_hz[0],
            m.frequencies_hz[1],
        )
        .unwrap();
        assert!((back.footprint_stiffness / r.footprint_stiffness - 1.0).abs() < 1e-6);
        assert!((back.wheel_inertia / r.wheel_inertia - 1.0).abs() < 1e-6);
    }

    #[test]
    fn bad_inputs() {
        let r = p235();
        assert_eq!(
            identify(r.belt_mass, r.belt_radius, r.c_r, r.c_t, 61.0, 28.0),
            Err(RigidRingError::FrequenciesNotAscending)
        );
        // The lowest loaded fore/aft mode cannot lie above the unloaded translation mode.
        assert_eq!(
            identify(r.belt_mass, r.belt_radius, r.c_r, r.c_t, 150.0, 200.0),
            Err(RigidRingError::NoPhysicalSolution)
        );
        let mut bad = r;
        bad.wheel_inertia = 0.0;
        assert_eq!(
            bad.modes(),
            Err(RigidRingError::NotPositive(
                RigidRingField::WheelInertia,
                0.0
            ))
        );
    }
}
