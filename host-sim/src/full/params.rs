//! Parameters of the full flexible-belt model, derived from a tire file.
//!
//! # How the stiffnesses follow from the ring coefficients
//! The model is the follower-pressure ring, (b) of `ring-model.md` ("Which physical ring the
//! formulas describe"), and so takes its coefficients in the consistent formulation:
//! - **Sidewall.** Unpreloaded radial and tangential springs from each belt node to the rim,
//!   `kR_node = cR·m_node` and `kT_node = cT·m_node` (N/m), so that the sum over the belt is
//!   `kR·AR` and `kT·AR` of Eq. 4.
//! - **Inflation.** A follower line load `q = cI·mb/(2π)` (N/m) normal to the belt, balanced in
//!   the reference state by the belt pretension `T0 = q·R·cos(π/N)` (the exact equilibrium of
//!   the N-gon; `T0 → TI = cI·mb·R/(2π)` of Eq. 4b as N grows).
//! - **Bending.** `EI = cB·mb·R³/(2π)` (Eq. 4a) on the turning angle between segments.
//! - **Extension.** Nearly inextensible: the circumferential stiffness `EA` puts the breathing
//!   (n = 0 extensional) mode at `belt.extension_frequency`, above 300 Hz.
//!
//! The dead-load pretension ring (a) gives the same frequencies with `(cR + cI, cT − cI)` and
//! preloaded sidewalls; the paper's coefficients (Eq. 3 with Eq. 10) describe neither and are
//! refused.
//!
//! # Damping
//! Dampers parallel to the sidewall springs (`cr`, `ct` per unit node mass) and a damping of the
//! belt's deformation relative to its own rigid-body motion (`c_def`, see the model) are chosen
//! so that, by the ring's modal damping `2ζ_n·ω_n = (cr·n² + ct)/(n²+1) + c_def`, the torsion
//! (n = 0, `ct` only), translation (n = 1, `(cr + ct)/2`) and first bending (n = 2) modes get the
//! tire file's damping ratios. Higher modes then have less damping, falling like 1/ω_n.

use crate::error::{Error, Result};
use crate::tire_file::TireFile;
use ringtire::{Formulation, RingCoefficients};

/// Physical parameters of the full model (SI units).
#[derive(Clone, Debug, PartialEq)]
pub struct FullParams {
    /// Tire name, for reports.
    pub name: String,
    /// Belt segments (= nodes) `N_s`.
    pub segments: usize,
    /// Tread elements per segment.
    pub tread_per_segment: usize,
    /// Belt mass, kg.
    pub belt_mass: f64,
    /// Belt radius, m.
    pub belt_radius: f64,
    /// Unloaded outer radius, m.
    pub unloaded_radius: f64,
    /// Tread thickness, belt to tread surface, m.
    pub tread_thickness: f64,
    /// Tread contact width, m.
    pub tread_width: f64,
    /// Consistent ring coefficients, (rad/s)².
    pub ring: RingCoefficients,
    /// Breathing-mode frequency that sets the belt's extensional stiffness, Hz.
    pub extension_frequency_hz: f64,
    /// Modal damping ratios of torsion, translation (n = 1) and n = 2.
    pub damping_ratios: [f64; 3],
    /// Tread radial stiffness per unit contact area, N/m³.
    pub tread_radial_stiffness: f64,
    /// Tread shear stiffness per unit contact area, N/m³.
    pub tread_shear_stiffness: f64,
    /// Tread radial damping per unit contact area, N·s/m³.
    pub tread_radial_damping: f64,
    /// Tread shear damping per unit contact area, N·s/m³.
    pub tread_shear_damping: f64,
    /// Static friction coefficient at the reference pressure.
    pub friction_static: f64,
    /// Sliding friction coefficient at high sliding speed.
    pub friction_sliding: f64,
    /// Sliding speed of the decay from static to sliding friction, m/s.
    pub friction_sliding_velocity: f64,
    /// Reference contact pressure of the friction law, Pa.
    pub friction_reference_pressure: f64,
    /// Pressure exponent: `μ ∝ (p/p_ref)^-exponent`.
    pub friction_pressure_exponent: f64,
    /// Wheel inertia (rim and everything rotating with it), kg·m².
    pub wheel_inertia: f64,
    /// Rim radius, m.
    pub rim_radius: f64,
    /// Progressive radial sidewall factor `β` (0: linear): `f = kR·u·(1 + β·(u/h_sw)²)`.
    pub sidewall_progression: f64,
}

/// Default number of belt segments.
pub const DEFAULT_SEGMENTS: usize = 128;
/// Largest supported number of belt segments.
pub const MAX_SEGMENTS: usize = 1024;
/// Default tread elements per segment.
pub const DEFAULT_TREAD_PER_SEGMENT: usize = 4;

fn need(file: &str, field: &str, v: Option<f64>) -> Result<f64> {
    v.ok_or_else(|| Error::field(file, field, "missing: the full model needs it"))
}

impl FullParams {
    /// Builds the full model's parameters from a tire file.
    ///
    /// # Errors
    /// Paper-form coefficients (with the reason and the fix), a missing full-model field, or a
    /// value out of range, each naming the field.
    pub fn from_tire(tire: &TireFile, segments: usize) -> Result<Self> {
        let file = tire.file.as_str();
        if tire.ring.formulation() == Formulation::Paper {
            return Err(Error::field(
                file,
                "ring.formulation",
                "the full model needs coefficients in the consistent formulation. The paper's \
                 Eq. 3 with Eq. 10 is the linearisation of no single physical ring: built from \
                 paper-form coefficients, the bundled tire's torsion mode comes out at 52 Hz \
                 instead of 41 Hz (ring-model.md, \"Which physical ring the formulas describe\"). \
                 Paper-form coefficients cannot be converted exactly. Fix: give the measured modes \
                 as [[mode]] tables with `formulation = \"consistent\"` and `identify = { bending = \"zero\" }`, \
                 or re-identify them with `ringtire fit MODES.toml --formulation consistent`",
            ));
        }
        if !(8..=MAX_SEGMENTS).contains(&segments) {
            return Err(Error::option(
                "--segments",
                format!("{segments} must be in 8..={MAX_SEGMENTS}"),
            ));
        }
        let f = &tire.full;
        let r0 = need(file, "geometry.unloaded_radius", tire.unloaded_radius)?;
        let tread_thickness = f.tread_thickness.unwrap_or(r0 - tire.belt.radius);
        if (tire.belt.radius + tread_thickness - r0).abs() > 1e-3 {
            return Err(Error::field(
                file,
                "tread.thickness",
                format!(
                    "belt radius {} m + tread {} m must equal the unloaded radius {} m (within 1 mm)",
                    tire.belt.radius, tread_thickness, r0
                ),
            ));
        }
        let damping = |n: u32| -> Result<f64> {
            tire.modes
                .iter()
                .find(|m| m.wave_number == n)
                .and_then(|m| m.damping_ratio)
                .ok_or_else(|| {
                    Error::field(
                        file,
                        "mode",
                        format!(
                            "the full model needs the damping_ratio of the wave number {n} mode \
                             (torsion, translation and n = 2 set the damping)"
                        ),
                    )
                })
        };
        let rim_radius = need(file, "wheel.rim_radius", f.rim_radius)?;
        if rim_radius >= tire.belt.radius {
            return Err(Error::field(
                file,
                "wheel.rim_radius",
                "must be smaller than the belt radius",
            ));
        }
        let ext = f.extension_frequency.unwrap_or(450.0);
        let c = tire.ring.coefficients();
        let w_ext = ringtire::hz_to_rad_s(ext);
        if ext < 300.0 || w_ext * w_ext < 2.0 * c.c_r {
            return Err(Error::field(
                file,
                "belt.extension_frequency",
                format!(
                    "{ext} Hz: the belt must be nearly inextensible, with its breathing mode above 300 Hz and well above the sidewall's"
                ),
            ));
        }
        Ok(Self {
            name: tire.name.clone(),
            segments,
            tread_per_segment: f
                .tread_elements_per_segment
                .map_or(DEFAULT_TREAD_PER_SEGMENT, |k| k as usize),
            belt_mass: tire.belt.mass,
            belt_radius: tire.belt.radius,
            unloaded_radius: r0,
            tread_thickness,
            tread_width: f.tread_width.unwrap_or(tire.belt.width),
            ring: c,
            extension_frequency_hz: ext,
            damping_ratios: [damping(0)?, damping(1)?, damping(2)?],
            tread_radial_stiffness: need(file, "tread.radial_stiffness", f.tread_radial_stiffness)?,
            tread_shear_stiffness: need(file, "tread.shear_stiffness", f.tread_shear_stiffness)?,
            tread_radial_damping: f.tread_radial_damping.unwrap_or(0.0),
            tread_shear_damping: f.tread_shear_damping.unwrap_or(0.0),
            friction_static: need(file, "friction.static_coefficient", f.friction_static)?,
            friction_sliding: f.friction_sliding.or(f.friction_static).unwrap_or(1.0),
            friction_sliding_velocity: f.friction_sliding_velocity.unwrap_or(1.0),
            friction_reference_pressure: f.friction_reference_pressure.unwrap_or(2.0e5),
            friction_pressure_exponent: f.friction_pressure_exponent.unwrap_or(0.0),
            wheel_inertia: need(file, "wheel.inertia", f.wheel_inertia)?,
            rim_radius,
            sidewall_progression: if f.sidewall_progressive {
                f.sidewall_progression.unwrap_or(1.0)
            } else {
                0.0
            },
        })
    }

    /// Sidewall height between rim and belt, m.
    #[must_use]
    pub fn sidewall_height(&self) -> f64 {
        self.belt_radius - self.rim_radius
    }

    /// Angular frequencies (rad/s) of torsion, n = 1 and n = 2 by the consistent ring formula.
    #[must_use]
    pub fn ring_omegas(&self) -> [f64; 3] {
        let ring = ringtire::Ring::new(self.ring, Formulation::Consistent);
        match ring {
            Ok(r) => [0, 1, 2].map(|n| ringtire::hz_to_rad_s(r.mode_frequency_hz(n))),
            Err(_) => [f64::NAN; 3],
        }
    }
}
