//! The real-time step of the reduced model.
//!
//! Fixed (non-rotating) frame centred on the spindle; angles `φ` from the top, increasing toward
//! +x (forward), so a forward-rolling wheel turns at a positive rate. Belt displacement relative
//! to the rim centre: radial `w(φ) = Σ a_n cos nφ + b_n sin nφ`, tangential from
//! inextensibility `v = Σ (−a_n sin nφ + b_n cos nφ)/n` (n = 1 is the rigid translation,
//! `a_1 = z`, `b_1 = x`), plus the torsion angle `θ` relative to the rim. Each mode pair obeys
//!
//! ```text
//! ä + 2G·ḃ + K·a + c·(ȧ + nΩ·b) = Q_a/M_n      b̈ − 2G·ȧ + K·b + c·(ḃ − nΩ·a) = Q_b/M_n
//! G = Ω·n(n²−1)/(n²+1),   K = ŵ_n² − Ω²(n²−1)²/(n²+1),   M_n = (mb/2)(n²+1)/n²
//! ```
//!
//! whose free vibration is Eq. 8 at any belt spin `Ω`; `c` damps the motion relative to the
//! rotating rim. The contact elements are pieces of tread that move with the belt's material
//! through a window under the spindle, as the full model's tread elements do, so that each keeps
//! its own stick/slip shear history (no transport between elements, hence no numerical
//! diffusion of the shear) and a road feature stays under the same elements while it rolls
//! through. Symplectic Euler, fixed step.
//!
//! Beyond the linear ring, four terms make the footprint follow the full nonlinear belt (each
//! measured against it; README):
//! - **Hoop tension under load.** The inextensible belt's tension carries the uniform part of
//!   the radial contact load, `ΔT = ΣF_r/(2π)`, and along the belt follows
//!   `dT/dφ = K_T·v + K_R·w·ψ` (sidewall tangential reaction, and the radial one tilted by the
//!   belt's rotation `ψ = (w' − v)/R`). Its value at the bottom scales the tension part
//!   `cI·(n²−1)²/(n²+1)` of each mode's stiffness (Eq. 3's `cI` term is tension and pressure).
//! - **Shrink.** The bent belt keeps its length by a uniform radial shrink `w₀ = −⟨Rψ²/2⟩`.
//! - **Residual flexibility between elements.** The truncated modes' static displacement
//!   `C(Δ)` and slope `C'(Δ)` from the neighbours' loads of the previous step move each element,
//!   so the belt conforms to a road feature narrower than the retained modes.
//! - **Material speed.** The inextensible belt's tangential displacement grows along it as
//!   `v' = −w − s²/(2R)` to second order. The modes carry the linear part; the rest, `q = w_res +
//!   s²/(2R)` (the residual dent and the bent belt's shortening), moves the material along the
//!   belt at `Ω·w_res − ∫ Dq/Dt dφ` on top of `Ω·R` and the modes' rate, with `Dq/Dt` the rate at
//!   the moving element. Under a pattern that stands still under the spindle (the footprint)
//!   that is `Ω(R − s²/(2R))`, which sets the effective rolling radius; under one the material
//!   carries (a road feature in the footprint) the material moves on at `Ω(R + w_res)`.

use super::coefficients::Coefficients;
use super::road::RoadProfile;
use crate::float::Float;

/// How the wheel spins.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Spin<T> {
    /// Prescribed wheel spin rate, rad/s (positive: rolling forward).
    Speed(T),
    /// Spin free under a drive (positive) or brake torque on the wheel, N·m.
    Torque(T),
}

/// The inputs of one step.
#[derive(Clone, Copy, Debug)]
pub struct Input<'a, T: Float, R: RoadProfile<T> + ?Sized> {
    /// Spindle position `(x, z)`, m, ISO 8855.
    pub spindle_position: [T; 2],
    /// Spindle velocity `(ẋ, ż)`, m/s.
    pub spindle_velocity: [T; 2],
    /// Wheel spin.
    pub spin: Spin<T>,
    /// Static friction coefficient of the road.
    pub friction: T,
    /// The road under the tire: its surface and the surface's velocity (a drum's or a belt
    /// rig's; zero for a road that stands still).
    pub road: &'a R,
}

/// Status flags of an output.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Flags(pub u8);

impl Flags {
    /// An input was NaN, infinite or far outside the physical range: the state was not
    /// advanced and the forces are zero.
    pub const BAD_INPUT: u8 = 1;
    /// The state had become non-finite and was reset to rest.
    pub const STATE_RESET: u8 = 2;
    /// At least one contact element slides.
    pub const SLIDING: u8 = 4;
    /// The spin is too small for an effective rolling radius (reported as 0).
    pub const NO_ROLLING_RADIUS: u8 = 8;
    /// The tire is in contact with the road.
    pub const CONTACT: u8 = 16;
    /// An element at either end of the footprint window is in contact: the contact may reach
    /// beyond the window, where the model has no elements, and the forces then leave out what
    /// lies there. A wider window (`TireParams::footprint_half_angle`) or a smaller deflection
    /// is needed.
    pub const WINDOW_EDGE: u8 = 32;

    /// Whether a flag is set.
    #[must_use]
    pub const fn has(self, flag: u8) -> bool {
        self.0 & flag != 0
    }
}

/// The outputs of one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Output<T> {
    /// Force the tire applies to the wheel, x, N.
    pub fx: T,
    /// Force the tire applies to the wheel, z, N.
    pub fz: T,
    /// Moment the tire applies to the wheel about +y, N·m.
    pub my: T,
    /// Contact length, m: the belt arc of the rays that reach the road, over the elements in
    /// contact (each element's arc split evenly among its [`SUB_RAYS`] rays).
    pub contact_length: T,
    /// Effective rolling radius `(ẋ − ẋ_road)/ω`, m: the spindle's speed over the road's
    /// surface under it ([`RoadProfile::surface_velocity`]) over the spin (0 with
    /// [`Flags::NO_ROLLING_RADIUS`]).
    pub rolling_radius: T,
    /// Wheel spin rate after the step, rad/s.
    pub spin: T,
    /// Status.
    pub flags: Flags,
}

/// The state: small and `Copy`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State<T: Float, const N: usize, const M: usize> {
    /// Cosine amplitudes `a_n`, m.
    pub a: [T; N],
    /// Sine amplitudes `b_n`, m.
    pub b: [T; N],
    /// `ȧ_n`, m/s.
    pub va: [T; N],
    /// `ḃ_n`, m/s.
    pub vb: [T; N],
    /// Belt torsion relative to the rim, rad.
    pub theta: T,
    /// Its rate, rad/s.
    pub theta_rate: T,
    /// Wheel spin rate, rad/s.
    pub spin: T,
    /// Shear deflection of the tread at each contact element, m. The elements move with the
    /// belt's material (see [`State::grid_offset`]), so each keeps its own shear history.
    pub shear: [T; M],
    /// Radial force the road put on the belt at each contact element in the previous step, N
    /// (negative: inward), for the residual flexibility between elements. Moves with the
    /// elements as `shear` does.
    pub load: [T; M],
    /// The belt's length term `q = w_res + s²/(2R)` at each element in the previous step, m (see
    /// [`step`]), for its rate at the moving element. Moves with the elements as `shear` does.
    pub length_term: [T; M],
    /// Whether `length_term` holds the previous step's value at each element.
    pub length_term_set: [bool; M],
    /// Position of the contact elements, which move with the belt: element `j` sits at
    /// `φ_j + grid_offset·Δφ`, `0 <= grid_offset < 1`. When the offset passes a whole spacing
    /// the elements are relabelled by one and a fresh, unsheared element enters at the edge.
    pub grid_offset: T,
    /// Spindle velocity of the previous step, m/s.
    pub prev_velocity: [T; 2],
    /// Whether `prev_velocity` and `spin` hold a previous step's values.
    pub primed: bool,
}

impl<T: Float, const N: usize, const M: usize> Default for State<T, N, M> {
    fn default() -> Self {
        Self::rest()
    }
}

impl<T: Float, const N: usize, const M: usize> State<T, N, M> {
    /// The undeformed tire at rest.
    #[must_use]
    pub const fn rest() -> Self {
        Self {
            a: [T::ZERO; N],
            b: [T::ZERO; N],
            va: [T::ZERO; N],
            vb: [T::ZERO; N],
            theta: T::ZERO,
            theta_rate: T::ZERO,
            spin: T::ZERO,
            shear: [T::ZERO; M],
            load: [T::ZERO; M],
            length_term: [T::ZERO; M],
            length_term_set: [false; M],
            grid_offset: T::ZERO,
            prev_velocity: [T::ZERO; 2],
            primed: false,
        }
    }

    fn is_finite(&self) -> bool {
        // x·0 is 0 for a finite x and NaN otherwise, so these sums are all 0 exactly when every
        // field is finite, in any order and with no overflow: BLOCK independent sums, which
        // vectorise.
        let scalars = [
            self.theta,
            self.theta_rate,
            self.spin,
            self.grid_offset,
            self.prev_velocity[0],
            self.prev_velocity[1],
        ];
        let mut acc = [T::ZERO; BLOCK];
        for field in [
            &self.a[..],
            &self.b,
            &self.va,
            &self.vb,
            &self.shear,
            &self.load,
            &self.length_term,
            &scalars,
        ] {
            for chunk in field.chunks(BLOCK) {
                for (a, x) in acc.iter_mut().zip(chunk) {
                    *a += *x * T::ZERO;
                }
            }
        }
        acc.iter().all(|a| *a == T::ZERO)
    }
}

/// Samples along a contact ray on a rough road, and bisection steps on the crossing.
const RAY_SAMPLES: usize = 8;
const RAY_BISECTIONS: usize = 10;
/// Rays per contact element, spread evenly over its arc (odd).
pub const SUB_RAYS: usize = 2 * SUB_HALF + 1;
/// Rays on each side of an element's centre ray.
const SUB_HALF: usize = 4;

/// Distance along the ray `p + s·n` (0 <= s <= len) to the plane z = 0, if the ray reaches it.
#[inline]
fn flat_ray_distance<T: Float>(p: [T; 2], tip: [T; 2], len: T) -> Option<T> {
    if tip[1] > T::ZERO {
        return None;
    }
    if p[1] <= T::ZERO {
        return Some(T::ZERO);
    }
    Some(len * p[1] / (p[1] - tip[1]))
}

/// [`flat_ray_distance`] from the heights alone, without a branch: the distance along a ray
/// from height `pz` to the tip at height `tz` (`len` long) to the plane z = 0, and whether the
/// ray reaches it (the distance is meaningless where it does not).
#[inline]
fn flat_ray_z<T: Float>(pz: T, tz: T, len: T) -> (T, bool) {
    // (Not `tz <= 0`: a NaN height counts as reaching, as in `flat_ray_distance`.)
    let reaches = tz.partial_cmp(&T::ZERO) != Some(core::cmp::Ordering::Greater);
    let d = if pz <= T::ZERO {
        T::ZERO
    } else {
        len * pz / (pz - tz)
    };
    (d, reaches)
}

/// Distance along the ray `p + s·n` (0 <= s <= len) to the road profile, if the ray reaches
/// it (the plane z = 0 where the road says it is flat under the ray).
#[inline]
fn ray_distance<T: Float, R: RoadProfile<T> + ?Sized>(
    road: &R,
    p: [T; 2],
    n: [T; 2],
    len: T,
) -> Option<T> {
    let tip = [p[0] + len * n[0], p[1] + len * n[1]];
    let (x0, x1) = if p[0] < tip[0] {
        (p[0], tip[0])
    } else {
        (tip[0], p[0])
    };
    if road.flat_over(x0, x1) {
        return flat_ray_distance(p, tip, len);
    }
    if tip[1] > road.max_height() && p[1] > road.max_height() {
        return None;
    }
    let g = |s: T| p[1] + s * n[1] - road.height(p[0] + s * n[0]);
    if g(T::ZERO) <= T::ZERO {
        return Some(T::ZERO);
    }
    let step = len * T::from_f64(1.0 / RAY_SAMPLES as f64);
    let mut lo = T::ZERO;
    let mut hi = T::ZERO;
    let mut found = false;
    for k in 1..=RAY_SAMPLES as u32 {
        let s = step * T::from_u32(k);
        if g(s) <= T::ZERO {
            hi = s;
            found = true;
            break;
        }
        lo = s;
    }
    if !found {
        return None;
    }
    let half = T::from_f64(0.5);
    for _ in 0..RAY_BISECTIONS {
        let mid = (lo + hi) * half;
        if g(mid) > T::ZERO {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some((lo + hi) * half)
}

/// The first and one past the last index of `lo..hi` (`hi <= M`) at which `reaches` holds, an
/// empty range if it holds nowhere: the elements between are the ones to evaluate.
#[inline]
fn reach_range<const M: usize>(
    lo: usize,
    hi: usize,
    reaches: impl Fn(usize) -> bool,
) -> (usize, usize) {
    let hi = hi.min(M);
    let mut first = hi;
    for j in lo..hi {
        if reaches(j) {
            first = j;
            break;
        }
    }
    let mut last = first;
    for j in (first..hi).rev() {
        if reaches(j) {
            last = j + 1;
            break;
        }
    }
    (first.min(last), last)
}

/// Elements whose modal sums are kept in registers over the modes at once.
const BLOCK: usize = 8;

/// The same for the belt's velocity at the elements (two sums, one with a third product per
/// term): on 32-bit Arm, whose FPU has 32 single-precision registers and no SIMD, eight
/// elements' two sums and the table rows do not fit them and spill. Measured on the
/// Cortex-M4F (median instructions per step): 72,485 with 8, 71,031 with 4, 71,599 with 5,
/// 70,032 with 6, 70,477 with 7. On x86_64 eight are faster (SSE and AVX hold them in a few
/// vector registers; four cost 1.9 % more in f32). The sums are the same bits either way: each
/// element is summed in mode order.
const VELOCITY_BLOCK: usize = if cfg!(target_arch = "arm") { 6 } else { BLOCK };

/// Elements per block of the displacement, slope and residual sums in f32 on targets with SIMD
/// registers (x86_64: SSE holds sixteen f32 sums in four registers per sum). Callgrind
/// instructions per step at (16, 64), f32, rolling at 30 km/h on a flat road through a `&dyn
/// RoadProfile` (a scratch harness): 26,684 with 8 for all three, 25,854 with 16 for the two
/// modal sums and 25,279 with the residual's too (with the rays below, 24,584, 23,985 and
/// 24,256 at 12, 16 and 24); the velocity sums at 16 cost 250 more, and f64 at 16 costs 1,400
/// to 4,100 more (its registers hold half as many), so those keep [`BLOCK`] and
/// [`VELOCITY_BLOCK`].
const WIDE_BLOCK: usize = 16;

/// Whether the displacement, slope and residual sums take [`WIDE_BLOCK`] elements at a time:
/// in f32, except on 32-bit Arm (whose FPU has no SIMD; see [`VELOCITY_BLOCK`]). The bits are
/// the same either way, as each element is summed in the same order.
#[inline(always)]
const fn wide_blocks<T>() -> bool {
    core::mem::size_of::<T>() == 4 && !cfg!(target_arch = "arm")
}

/// The residual flexibility's displacement `wres[j] = Σ_k C((j − k)Δφ)·F_k` and slope
/// `sres[j] = Σ_k C'·F_k` at the elements `b0..b1` (`b1 <= M`), from the loads `loads` of the
/// elements `k0..` (N, negative inward), summed in load order. `kern` and `kern_slope` are
/// the kernels by signed distance d = j − k at `[M + d]` ([`Coefficients::res`] flattened), so
/// that a block of `B` elements reads one contiguous row per load; a block may reach past
/// `b0..b1` and fill a few more elements, with the same sums.
#[inline(always)]
fn residual_sums<const B: usize, T: Float, const M: usize>(
    kern: &[T],
    kern_slope: &[T],
    loads: &[T],
    k0: usize,
    b0: usize,
    b1: usize,
    (wres, sres): (&mut [T; M], &mut [T; M]),
) {
    let block = B.min(M);
    let mut j = b0;
    while j < b1 {
        let base = j.min(M - block);
        let (mut acc_w, mut acc_s) = ([T::ZERO; B], [T::ZERO; B]);
        for (k, &f) in (k0..).zip(loads) {
            let rows = (M + base - k)..(M + base - k + block);
            if let (Some(r), Some(rs)) = (kern.get(rows.clone()), kern_slope.get(rows)) {
                for (((w, sl), r), rs) in acc_w.iter_mut().zip(&mut acc_s).zip(r).zip(rs) {
                    *w += f * *r;
                    *sl += f * *rs;
                }
            }
        }
        if let (Some(w), Some(sl)) = (
            wres.get_mut(base..base + block),
            sres.get_mut(base..base + block),
        ) {
            for ((w, sl), (aw, asl)) in w.iter_mut().zip(sl).zip(acc_w.iter().zip(&acc_s)) {
                (*w, *sl) = (*aw, *asl);
            }
        }
        j = base + block;
    }
}

/// `out[i][j] = Σ_k term(k, cos nφ_j, sin nφ_j)[i]` for the elements `j0..j1` (`j1 <= M`),
/// summed from zero in mode order into `out`, which holds zeros. The table rows are read
/// [`WIDE_BLOCK`] elements at a time where [`wide_blocks`] holds and [`BLOCK`] elsewhere, with
/// the sums held over the modes ([`modal_sums_by`]); a block may reach past `j0..j1` and fill a
/// few more elements, with the same sums.
#[inline(always)]
fn modal_sums<T: Float, const N: usize, const M: usize, const K: usize>(
    cs: &[[T; M]; N],
    sn: &[[T; M]; N],
    j0: usize,
    j1: usize,
    out: [&mut [T; M]; K],
    term: impl Fn(usize, T, T) -> [T; K],
) {
    if wide_blocks::<T>() {
        modal_sums_by::<WIDE_BLOCK, T, N, M, K>(cs, sn, j0, j1, out, term);
    } else {
        modal_sums_by::<BLOCK, T, N, M, K>(cs, sn, j0, j1, out, term);
    }
}

/// [`modal_sums`], `BLOCK` elements at a time (a block size of its own for the velocity sums:
/// [`VELOCITY_BLOCK`]).
#[inline(always)]
fn modal_sums_by<const BLOCK: usize, T: Float, const N: usize, const M: usize, const K: usize>(
    cs: &[[T; M]; N],
    sn: &[[T; M]; N],
    j0: usize,
    j1: usize,
    mut out: [&mut [T; M]; K],
    term: impl Fn(usize, T, T) -> [T; K],
) {
    if M < BLOCK {
        for (k, (csk, snk)) in cs.iter().zip(sn).enumerate() {
            for j in j0..j1.min(M) {
                let t = term(k, csk[j], snk[j]);
                for (o, t) in out.iter_mut().zip(t) {
                    o[j] += t;
                }
            }
        }
        return;
    }
    let mut j = j0;
    while j < j1 {
        let base = j.min(M - BLOCK);
        let mut acc = [[T::ZERO; BLOCK]; K];
        for (k, (csk, snk)) in cs.iter().zip(sn).enumerate() {
            if let (Some(c), Some(s)) = (csk.get(base..base + BLOCK), snk.get(base..base + BLOCK)) {
                for l in 0..BLOCK {
                    let t = term(k, c[l], s[l]);
                    for (a, t) in acc.iter_mut().zip(t) {
                        a[l] += t;
                    }
                }
            }
        }
        for (o, a) in out.iter_mut().zip(&acc) {
            if let Some(o) = o.get_mut(base..base + BLOCK) {
                for (o, a) in o.iter_mut().zip(a) {
                    *o = *a;
                }
            }
        }
        j = base + BLOCK;
    }
}

/// The height of the road under the spindle if the inputs are sane, `None` otherwise.
fn input_ok<T: Float, R: RoadProfile<T> + ?Sized>(
    c: &T,
    r: T,
    input: &Input<'_, T, R>,
) -> Option<T> {
    let vmax = *c;
    let p = input.spindle_position;
    let v = input.spindle_velocity;
    let spin_ok = match input.spin {
        Spin::Speed(w) | Spin::Torque(w) => w.is_finite(),
    };
    let fin = p[0].is_finite()
        && p[1].is_finite()
        && v[0].is_finite()
        && v[1].is_finite()
        && input.friction.is_finite();
    if !(fin && spin_ok) {
        return None;
    }
    let two = T::from_f64(2.0);
    let ground = input.road.height(p[0]);
    let h = p[1] - ground;
    let speed_ok = v[0].abs() <= two * vmax && v[1].abs() <= two * vmax;
    let spin_range = match input.spin {
        Spin::Speed(w) => w.abs() * r <= two * vmax,
        Spin::Torque(t) => t.abs() <= T::from_f64(1.0e5),
    };
    // The spindle must lie between half the belt radius and four belt radii above the road.
    let ok = fin
        && speed_ok
        && spin_range
        && h > r * T::from_f64(0.5)
        && h < r * T::from_f64(4.0)
        && input.friction >= T::ZERO
        && input.friction <= T::from_f64(5.0);
    ok.then_some(ground)
}

/// Advances the state by one step and returns the spindle forces.
///
/// No allocation, no panic path, bounded loops (N modes, M elements, [`SUB_RAYS`] rays per
/// element, at most 18 road samples per ray, M × M element pairs for the residual flexibility). Bad inputs (NaN, infinity, a spindle closer than R/2 to the road or farther than
/// 4R, speeds beyond twice the checked maximum) give zero forces with [`Flags::BAD_INPUT`] and
/// leave the state as it was; the next sane input carries on from it.
#[allow(clippy::needless_range_loop)] // mode and element tables are indexed together
pub fn step<T: Float, R: RoadProfile<T> + ?Sized, const N: usize, const M: usize>(
    c: &Coefficients<T, N, M>,
    s: &mut State<T, N, M>,
    input: &Input<'_, T, R>,
) -> Output<T> {
    let Some(ground) = input_ok(&c.max_speed, c.r, input) else {
        s.primed = false;
        return Output {
            flags: Flags(Flags::BAD_INPUT),
            spin: s.spin,
            ..Output::default()
        };
    };
    let mut flags = 0u8;
    let dt = c.dt;
    let pc = input.spindle_position;
    let vc = input.spindle_velocity;
    let accel = if s.primed {
        [
            (vc[0] - s.prev_velocity[0]) * c.inv_dt,
            (vc[1] - s.prev_velocity[1]) * c.inv_dt,
        ]
    } else {
        [T::ZERO; 2]
    };
    // Wheel spin and its rate of change (prescribed), before the belt moves.
    let (spin_now, spin_accel_prescribed) = match input.spin {
        Spin::Speed(w) => {
            let acc = if s.primed {
                (w - s.spin) * c.inv_dt
            } else {
                T::ZERO
            };
            (w, Some(acc))
        }
        Spin::Torque(_) => (s.spin, None),
    };
    let omega_b = spin_now + s.theta_rate;

    // The contact elements move with the belt's material: this step they sit at
    // φ_j + δ, δ = grid_offset·Δφ. The mode shapes there come from the tables at φ_j by
    // rotating each mode's amplitudes by nδ (the field a·cos n(φ + δ) + b·sin n(φ + δ) is
    // a'·cos nφ + b'·sin nφ with a' = a·cos nδ + b·sin nδ, b' = b·cos nδ − a·sin nδ), and the
    // generalised forces found on the tables are rotated back. cos nδ and sin nδ are powers
    // of (cos δ, sin δ), from polynomials (|δ| < Δφ <= 0.2 rad): no trigonometry.
    let delta = s.grid_offset * c.dphi;
    let (cd, sd) = (
        super::coefficients::cos_poly_y2(delta * delta),
        super::coefficients::sin_poly(delta),
    );
    let mut rot_c = [T::ZERO; N];
    let mut rot_s = [T::ZERO; N];
    let (mut cn_, mut sn_) = (T::ONE, T::ZERO);
    for k in 0..N {
        (cn_, sn_) = (cn_ * cd - sn_ * sd, sn_ * cd + cn_ * sd);
        rot_c[k] = cn_;
        rot_s[k] = sn_;
    }
    // The bent belt keeps its length: its rotation ψ = (w' − v)/R takes up Rψ²/2 of it at
    // second order, which the belt gives back by a uniform radial shrink
    // w₀ = −⟨Rψ²/2⟩ = −Σ(n − 1/n)²(a² + b²)/(4R) (∫ψ²dφ = (π/R²)Σ(n − 1/n)²(a² + b²)).
    let mut psi2 = T::ZERO;
    for k in 0..N {
        let rot = c.nf[k] - c.inv_n[k];
        psi2 += rot * rot * (s.a[k] * s.a[k] + s.b[k] * s.b[k]);
    }
    let shrink = psi2 * c.inv_4r;
    let mut ra = [T::ZERO; N];
    let mut rb = [T::ZERO; N];
    let mut rva = [T::ZERO; N];
    let mut rvb = [T::ZERO; N];
    for k in 0..N {
        let (cc, ss) = (rot_c[k], rot_s[k]);
        ra[k] = s.a[k] * cc + s.b[k] * ss;
        rb[k] = s.b[k] * cc - s.a[k] * ss;
        rva[k] = s.va[k] * cc + s.vb[k] * ss;
        rvb[k] = s.vb[k] * cc - s.va[k] * ss;
    }

    // Contact: forces at each element and the generalised forces on the modes (on the
    // tables' grid; rotated to the modes below).
    let mut qa = [T::ZERO; N];
    let mut qb = [T::ZERO; N];
    let mut q_theta = T::ZERO;
    // Total radial contact force on the belt, N (negative: inward).
    let mut fr_sum = T::ZERO;
    let mut contacts = 0u32;
    // Rays of the elements in contact that reach the road: the contact length in rays.
    let mut contact_rays = 0u32;
    let r = c.r;
    let mu_s = input.friction;
    // The least friction coefficient the law gives at any slip speed: μ_s·r for a sliding
    // ratio r <= 1 (the fraction (1 − r)/(1 + |v|/v_s) is >= 0), and μ_s·(r + (1 − r)) at
    // zero slip for r > 1. Every rounding in μ is monotone and μ_s >= 0 (`input_ok`), so the
    // rounded μ is never below it.
    let mu_least = mu_s * (c.mu_ratio + (T::ONE - c.mu_ratio).min(T::ZERO));
    let road_top = input.road.max_height();
    let road_moves = !input.road.stands_still();
    // The elements that cannot reach the road are found before any sums over the modes. The
    // n = 1 pair is the belt's rigid translation by (b₁, a₁) (x, z), the same at every element,
    // and is taken exactly; with |w| <= bw and |v| <= bv for the flexible modes n >= 2 and the
    // residual (the sums of their |amplitudes|), element j's belt point lies at least at pc_z +
    // a₁ + R·er_z − bw·|er_z| − bv·|er_x| (the uniform shrink only lifts it), and its rays start
    // at most half an element's arc × |er_x| lower still. Those that stay above the road's
    // highest point by more than the tread are the two ends of the window; they keep no shear.
    // The residual flexibility moves element j by Σ_k C(|j − k|Δφ)·F_k from the previous
    // step's loads, at most res_max·Σ|F_k|.
    let mut load_abs = T::ZERO;
    for f in &s.load {
        load_abs += f.abs();
    }
    let (mut bw, mut bv) = (c.res_max * load_abs, T::ZERO);
    for k in 1..N {
        let m = ra[k].abs() + rb[k].abs();
        bw += m;
        bv += m * c.inv_n[k];
    }
    let lift = if N > 0 { s.a[0] } else { T::ZERO };
    // |v| over all the modes, the translation's included, for the check on the modal position
    // below. (A loop of its own: written as `bv` plus the translation's term, the same bound,
    // the step compiled 1,800 instructions per step worse on the Cortex-M4F.)
    let mut bv_all = T::ZERO;
    for k in 0..N {
        bv_all += (ra[k].abs() + rb[k].abs()) * c.inv_n[k];
    }
    let half_arc = c.arc * T::from_f64(0.5);
    let rotated = |e: [T; 2]| [e[0] * cd + e[1] * sd, e[1] * cd - e[0] * sd];
    let may_reach = |e: [T; 2]| {
        let er = rotated(e);
        pc[1] + lift + r * er[1] - bw * er[1].abs() - (bv + half_arc) * er[0].abs() - c.tread
            <= road_top
    };
    let (j0, j1) = reach_range::<M>(0, M, |j| c.er.get(j).is_some_and(|e| may_reach(*e)));
    // (Clamped here too, so that the compiler sees every index below M.)
    let j1 = j1.min(M);
    // The belt's length term and its rate are taken over all of these elements (the bent belt
    // around the footprint).
    let (b0, b1) = (j0, j1);
    // Radial belt displacement and the belt's slope at those elements, summed mode by mode
    // along the tables' rows (contiguous, so the element loop vectorises where the target
    // can): w_j = Σ a'cos nφ_j + b'sin nφ_j and s_j = w'_j − v_j = Σ (n − 1/n)(b'cos nφ_j −
    // a'sin nφ_j). The tangential displacement v_j = Σ (b'cos nφ_j − a'sin nφ_j)/n is summed
    // below, where the road may be reached.
    let mut wj = [T::ZERO; M];
    let mut vj = [T::ZERO; M];
    let mut sj = [T::ZERO; M];
    let (mut as_, mut bs) = ([T::ZERO; N], [T::ZERO; N]);
    for k in 0..N {
        let rot = c.nf[k] - c.inv_n[k];
        (as_[k], bs[k]) = (ra[k] * rot, rb[k] * rot);
    }
    modal_sums(&c.cs, &c.sn, j0, j1, [&mut wj, &mut sj], |k, cs, sn| {
        [ra[k] * cs + rb[k] * sn, bs[k] * cs - as_[k] * sn]
    });
    // The radial sidewall force, tilted by the belt's rotation ψ = s/R, has a component along
    // the belt that the tension carries: dT/dφ ⊃ K_R·w·ψ. Concentrated where the belt bends
    // into the footprint; it raises the tension at the bottom over its mean by
    // −½Σ K_R·w_j·ψ_j·sgn(φ_j − π)·Δφ (`kr_wpsi` = cR·mb·Δφ/(2R) per unit w·s, times 2π).
    let mid = T::from_f64(0.5 * (M as f64 - 1.0));
    // (The signed products first, in a loop without a chain, then their sum in element order.)
    let mut signed = [T::ZERO; M];
    for j in j0..j1 {
        let rel = c.dphi * (T::from_u32(j as u32) - mid) + delta;
        let ws = wj[j] * sj[j];
        signed[j] = if rel > T::ZERO { ws } else { -ws };
    }
    let mut tilt = T::ZERO;
    for ws in signed.get(j0..j1).unwrap_or(&[]) {
        tilt += *ws;
    }
    // The elements that can reach the road, from their modal position: the residual
    // flexibility moves each by at most res_max·Σ|F_k| (taken 10 µm larger, for rounding), and
    // the full check on each element's position below decides. Only these need the residual
    // flexibility, the belt's velocity and the rays.
    let res_bound = c.res_max * load_abs + T::from_f64(1e-5);
    let may_touch = |j: usize| {
        let er = rotated(c.er[j]);
        let rw = r + (wj[j] - shrink);
        pc[1] + rw * er[1] - res_bound * er[1].abs() - (bv_all + half_arc) * er[0].abs() - c.tread
            <= road_top
    };
    let (j0, j1) = reach_range::<M>(j0, j1, may_touch);
    let j1 = j1.min(M);
    // Element j moves by Σ_k C(|j − k|Δφ)·F_k and turns by Σ_k sgn(j − k)·C'(|j − k|Δφ)·F_k
    // (both zero at j = k): at every element of the bent belt, for its length term below.
    let mut wres = [T::ZERO; M];
    let mut sres = [T::ZERO; M];
    if load_abs > T::ZERO {
        // The kernels by signed distance d = j − k at [M + d] (`Coefficients::res`), so that a
        // block of elements reads one contiguous row per load.
        let (kern, kern_slope) = (c.res.as_flattened(), c.res_slope.as_flattened());
        // The sums held over the loads, from the first loaded element to the last. (An
        // unloaded one between them adds a zero product, ±0, which leaves every sum's bits as
        // they are: a sum that starts at +0 never becomes −0.)
        let (k0, k1) = reach_range::<M>(0, M, |k| s.load.get(k).is_some_and(|f| *f != T::ZERO));
        let loads = s.load.get(k0..k1).unwrap_or(&[]);
        let out = (&mut wres, &mut sres);
        if wide_blocks::<T>() {
            residual_sums::<WIDE_BLOCK, T, M>(kern, kern_slope, loads, k0, b0, b1, out);
        } else {
            residual_sums::<BLOCK, T, M>(kern, kern_slope, loads, k0, b0, b1, out);
        }
    }
    // The belt's tangential displacement at those elements, along the tables' rows.
    let (mut an, mut bn) = ([T::ZERO; N], [T::ZERO; N]);
    for k in 0..N {
        (an[k], bn[k]) = (ra[k] * c.inv_n[k], rb[k] * c.inv_n[k]);
    }
    modal_sums(&c.cs, &c.sn, j0, j1, [&mut vj], |k, cs, sn| {
        [bn[k] * cs - an[k] * sn]
    });
    // Each element's belt point; an element whose tread cannot reach the road's highest point
    // is skipped before its velocity is summed.
    let point = |j: usize| {
        // (j < M already: this lets the compiler see it.)
        let j = j.min(M - 1);
        let (w, v) = (wj[j] - shrink + wres[j], vj[j]);
        let er = rotated(c.er[j]);
        let et = [er[1], -er[0]];
        let rw = r + w;
        let p = [
            pc[0] + rw * er[0] + v * et[0],
            pc[1] + rw * er[1] + v * et[1],
        ];
        let reaches = p[1] - c.tread - half_arc * er[0].abs() <= road_top;
        (er, et, rw, p, reaches)
    };
    let (j0, j1) = reach_range::<M>(j0, j1, |j| point(j).4);
    let j1 = j1.min(M);
    // Their radial and tangential velocity, along the tables' rows.
    let mut wdj = [T::ZERO; M];
    let mut vdj = [T::ZERO; M];
    modal_sums_by::<VELOCITY_BLOCK, T, N, M, 2>(
        &c.cs,
        &c.sn,
        j0,
        j1,
        [&mut wdj, &mut vdj],
        |k, cs, sn| {
            [
                rva[k] * cs + rvb[k] * sn,
                (rvb[k] * cs - rva[k] * sn) * c.inv_n[k],
            ]
        },
    );
    // The rays' rotations from an element's centre, cos kε and sin kε (k = 1..SUB_HALF), as
    // powers of (cos ε, sin ε), and their arc offsets kε.
    let mut sub_rays = [(T::ONE, T::ZERO, T::ZERO); SUB_HALF];
    let (mut ce, mut se) = (T::ONE, T::ZERO);
    for (k, ray) in (1u32..).zip(sub_rays.iter_mut()) {
        (ce, se) = (
            ce * c.sub_cos - se * c.sub_sin,
            se * c.sub_cos + ce * c.sub_sin,
        );
        *ray = (ce, se, c.sub_angle * T::from_u32(k));
    }
    // The elements' geometry, then the tread compression of each from its rays, then the
    // forces, each over all the elements in turn, so that the rays of the elements over a
    // flat part of the road (all of them on a flat road) are found in a loop without a
    // branch, which the compiler vectorises where the target can.
    // The elements' geometry, one array per quantity, so that a pass over the elements reads
    // each contiguously (and vectorises where the target can): the radial direction `e_r`
    // rotated to where the element sits (x, z), the belt point's radius `R + w` (m) and height
    // (m, ISO 8855 z), the belt slope `s = w' − v` (m), and the outward belt normal (x, z). On
    // 32-bit Arm the seven lie in one block, which a loop over the elements addresses from one
    // register (Cortex-M4F median 69,927 instructions per step; 70,775 in three blocks);
    // elsewhere in three, each under the 2 KiB from which glibc's `memset` clears in f64 with
    // a string store, which callgrind counts byte by byte (as for [`WIDE_BLOCK`]: f64 38,764
    // in one block, 35,476 in three; f32 23,799 and 23,985).
    #[cfg(target_arch = "arm")]
    let mut geo = [[T::ZERO; M]; 7];
    #[cfg(target_arch = "arm")]
    let [geo_er0, geo_er1, geo_rw, geo_pz, geo_slope, geo_n0, geo_n1] = &mut geo;
    #[cfg(not(target_arch = "arm"))]
    let (mut geo_a, mut geo_b, mut geo_c) =
        ([[T::ZERO; M]; 3], [[T::ZERO; M]; 2], [[T::ZERO; M]; 2]);
    #[cfg(not(target_arch = "arm"))]
    let ([geo_er0, geo_er1, geo_rw], [geo_n0, geo_n1], [geo_pz, geo_slope]) =
        (&mut geo_a, &mut geo_b, &mut geo_c);
    let mut reach = [false; M];
    let mut flat = [false; M];
    for j in j0..j1 {
        let (er, et, rw, p, reaches) = point(j);
        // Belt slope s = w' − v: outward normal ∝ R·e_r − s·e_t, tangent ∝ R·e_t + s·e_r.
        let slope = sj[j] + sres[j];
        let inv_len = T::ONE / (r * r + slope * slope).sqrt();
        let nrm = [
            (r * er[0] - slope * et[0]) * inv_len,
            (r * er[1] - slope * et[1]) * inv_len,
        ];
        // One question to the road for the whole element: its rays start within half an arc
        // of the centre point and are a tread long, so they all lie within this span.
        let span = half_arc + c.tread;
        if let (Some(re), Some(fl)) = (reach.get_mut(j), flat.get_mut(j)) {
            (geo_er0[j], geo_er1[j], geo_n0[j], geo_n1[j]) = (er[0], er[1], nrm[0], nrm[1]);
            (geo_rw[j], geo_pz[j], geo_slope[j]) = (rw, p[1], slope);
            *re = reaches;
            *fl = reaches && input.road.flat_over(p[0] - span, p[0] + span);
        }
    }
    // Tread compression: the sum over SUB_RAYS rays spread evenly over the element's arc, at
    // φ_j + k·ε (ε = Δφ/SUB_RAYS, |k| <= (SUB_RAYS − 1)/2), so that a road feature narrower
    // than an element loads it in proportion to the part of its arc it covers. The belt
    // between the rays is the tangent circle `R + w + w'·kε`; the rotations by kε come from
    // powers of (cos ε, sin ε): no trigonometry. Over a flat part of the road only the rays'
    // heights matter, and the elements there are done in one pass without a branch.
    let mut compression = [T::ZERO; M];
    let mut hits = [0u32; M];
    // The elements from the first to the last that reach the road but are not over a flat
    // part (a road feature under the footprint) go ray by ray; the others at either side of
    // them in one pass each.
    let (p0, p1) = reach_range::<M>(j0, j1, |j| {
        reach.get(j).is_some_and(|r| *r) && flat.get(j).is_some_and(|f| !*f)
    });
    let (p0, p1) = (p0.min(j1), p1.min(j1));
    // Over the flat parts: with SIMD (`wide_blocks`), one ray at a time over all the elements,
    // in the same order for each element (its centre ray, then the ±kε pairs) as element by
    // element, so that each element's sums are the same bits. The range is padded to a whole
    // number of [`BLOCK`] elements (within M), so that no ray ends in a scalar remainder loop; the
    // padded elements' sums are not used (the force loop takes j0..j1, and the road feature's
    // elements p0..p1 are found again below). Callgrind instructions per step, as for
    // [`WIDE_BLOCK`]: f32 25,279 element by element, 24,546 ray by ray, 23,938 padded; f64
    // 36,131 and 36,732 (two doubles to a register), so f64 and 32-bit Arm go element by
    // element.
    for (lo, hi) in [(j0, p0), (p1, j1)] {
        let hi = if wide_blocks::<T>() && hi > lo {
            (lo + (hi - lo).next_multiple_of(BLOCK)).min(M)
        } else {
            hi
        };
        let (Some(er0), Some(er1), Some(rw), Some(pz), Some(slope), Some(n0), Some(n1), Some(v)) = (
            geo_er0.get(lo..hi),
            geo_er1.get(lo..hi),
            geo_rw.get(lo..hi),
            geo_pz.get(lo..hi),
            geo_slope.get(lo..hi),
            geo_n0.get(lo..hi),
            geo_n1.get(lo..hi),
            vj.get(lo..hi),
        ) else {
            continue;
        };
        let (Some(comp), Some(hit)) = (compression.get_mut(lo..hi), hits.get_mut(lo..hi)) else {
            continue;
        };
        // A ray from height `pz` along a normal with z component `nz`: its compression of the
        // tread, and whether it reaches the road (1 or 0).
        let centre = |pz: T, nz: T| {
            let (d, h) = flat_ray_z(pz, pz + c.tread * nz, c.tread);
            (if h { c.tread - d } else { T::ZERO }, u32::from(h))
        };
        // The ray at `sign·kε` from the element's centre (cos kε, sin kε, kε).
        let ray =
            |(e0, e1): (T, T), (rw, wp, v): (T, T, T), (m0, m1): (T, T), (ce, se, offset), sign| {
                let (er, et) = ([e0, e1], [e1, -e0]);
                let sk = sign * se;
                let ers = [er[0] * ce + et[0] * sk, er[1] * ce + et[1] * sk];
                let rws = rw + wp * sign * offset;
                let pz = pc[1] + rws * ers[1] + v * -ers[0];
                centre(pz, m1 * ce - m0 * sk)
            };
        let rows = || {
            (er0.iter().zip(er1))
                .zip(rw.iter().zip(slope).zip(v))
                .zip(n0.iter().zip(n1).zip(pz))
        };
        if wide_blocks::<T>() {
            for ((comp, hit), (&pz, &nz)) in
                comp.iter_mut().zip(hit.iter_mut()).zip(pz.iter().zip(n1))
            {
                (*comp, *hit) = centre(pz, nz);
            }
            for &sub in &sub_rays {
                for sign in [T::ONE, -T::ONE] {
                    for ((((&e0, &e1), ((&rw, &sl), &v)), ((&m0, &m1), _)), (comp, hit)) in
                        rows().zip(comp.iter_mut().zip(hit.iter_mut()))
                    {
                        let (d, h) = ray((e0, e1), (rw, sl + v, v), (m0, m1), sub, sign);
                        *comp += d;
                        *hit += h;
                    }
                }
            }
        } else {
            for ((((&e0, &e1), ((&rw, &sl), &v)), ((&m0, &m1), &pz)), (comp, hit)) in
                rows().zip(comp.iter_mut().zip(hit.iter_mut()))
            {
                let (mut sum, mut count) = centre(pz, m1);
                for &sub in &sub_rays {
                    for sign in [T::ONE, -T::ONE] {
                        let (d, h) = ray((e0, e1), (rw, sl + v, v), (m0, m1), sub, sign);
                        sum += d;
                        count += h;
                    }
                }
                (*comp, *hit) = (sum, count);
            }
        }
    }
    for j in p0..p1 {
        let j = j.min(M - 1);
        let (rw, slope, v) = (geo_rw[j], geo_slope[j], vj[j]);
        if !reach[j] {
            continue;
        }
        let er = [geo_er0[j], geo_er1[j]];
        let nrm = [geo_n0[j], geo_n1[j]];
        let et = [er[1], -er[0]];
        let p = [
            pc[0] + rw * er[0] + v * et[0],
            pc[1] + rw * er[1] + v * et[1],
        ];
        let wp = slope + v;
        let mut count = 0u32;
        let mut sum = T::ZERO;
        // (An element over a flat part between two that are not gives the same sums here:
        // each ray asks the road whether it is flat under it.)
        if let Some(d) = ray_distance(input.road, p, nrm, c.tread) {
            sum = c.tread - d;
            count += 1;
        }
        for &(ce, se, offset) in &sub_rays {
            for sign in [T::ONE, -T::ONE] {
                let sk = sign * se;
                let ers = [er[0] * ce + et[0] * sk, er[1] * ce + et[1] * sk];
                let ets = [ers[1], -ers[0]];
                let rws = rw + wp * sign * offset;
                let ps = [
                    pc[0] + rws * ers[0] + v * ets[0],
                    pc[1] + rws * ers[1] + v * ets[1],
                ];
                let ns = [nrm[0] * ce + nrm[1] * sk, nrm[1] * ce - nrm[0] * sk];
                if let Some(d) = ray_distance(input.road, ps, ns, c.tread) {
                    sum += c.tread - d;
                    count += 1;
                }
            }
        }
        if let (Some(comp), Some(hit)) = (compression.get_mut(j), hits.get_mut(j)) {
            (*comp, *hit) = (sum, count);
        }
    }
    // The material's speed along the belt beyond the modes' (module docs): the tangential
    // displacement the modes leave out grows along the belt at −q, q = w_res + s²/(2R), so the
    // material moves along it at Ω·w_res − ∫ Dq/Dt dφ, with Dq/Dt at the moving element from
    // the previous step (zero where there is none yet, and in the first step after a bad
    // input). The integral runs from both ends of
    // the bent belt, halved, and the belt beyond either end is taken as standing still under
    // the spindle (Dq/Dt = Ω·q'), so that under a standing pattern it is exactly −Ω·q.
    let (b0, b1) = (b0.min(M), b1.min(M));
    let primed = s.primed;
    let mut rate = [T::ZERO; M];
    let q_range = (
        s.length_term.get_mut(b0..b1),
        s.length_term_set.get_mut(b0..b1),
        rate.get_mut(b0..b1),
        sj.get(b0..b1),
        sres.get(b0..b1),
        wres.get(b0..b1),
    );
    if let (Some(q), Some(set), Some(rate), Some(sj), Some(sres), Some(wres)) = q_range {
        let rows = q.iter_mut().zip(set.iter_mut()).zip(rate.iter_mut());
        for (((q, set), rate), ((sj, sres), wres)) in rows.zip(sj.iter().zip(sres).zip(wres)) {
            let slope = *sj + *sres;
            let q_now = *wres + slope * slope * c.inv_2r;
            let r = (q_now - *q) * c.inv_dt;
            // (Not after a bad input: the previous value may be many periods old.)
            *rate = if *set && primed { r } else { T::ZERO };
            (*q, *set) = (q_now, true);
        }
    }
    // Their sum, in element order (a loop of its own, so that the one above has no chain).
    let mut total = T::ZERO;
    for r in rate.get(b0..b1).unwrap_or(&[]) {
        total += *r;
    }
    // The elements beyond the bent belt at either side keep no length term.
    for ends in [0..b0, b1..M] {
        let (Some(q), Some(set)) = (
            s.length_term.get_mut(ends.clone()),
            s.length_term_set.get_mut(ends),
        ) else {
            continue;
        };
        for (q, set) in q.iter_mut().zip(set) {
            (*q, *set) = (T::ZERO, false);
        }
    }
    let half = T::from_f64(0.5);
    let ends = match (s.length_term.get(b0), b1.checked_sub(1)) {
        (Some(qa), Some(last)) if b1 > b0 => {
            omega_b * (*qa + s.length_term[last.min(M - 1)]) * half
        }
        _ => T::ZERO,
    };
    // Only the elements evaluated in full need it; the sum of the rates before each.
    let mut carried = [T::ZERO; M];
    let mut before = T::ZERO;
    for r in rate.get(b0..j0.max(b0)).unwrap_or(&[]) {
        before += *r;
    }
    let half_dphi = c.dphi * half;
    for j in j0..j1 {
        let after = total - before - rate[j];
        carried[j] = omega_b * wres[j] - half_dphi * (before - after) - ends;
        before += rate[j];
    }
    // Only the elements from j0 to j1 can carry a load or keep their shear.
    s.load = [T::ZERO; M];
    for ends in [0..j0, j1..M] {
        for u in s.shear.get_mut(ends).unwrap_or(&mut []) {
            *u = T::ZERO;
        }
    }
    for j in j0..j1 {
        if !reach[j] || hits[j] == 0 {
            s.shear[j] = T::ZERO;
            continue;
        }
        let (rw, pz, slope) = (geo_rw[j], geo_pz[j], geo_slope[j]);
        let nrm = [geo_n0[j], geo_n1[j]];
        let er = [geo_er0[j], geo_er1[j]];
        let et = [er[1], -er[0]];
        let tan = [-nrm[1], nrm[0]];
        let (wd, vd) = (wdj[j], vdj[j]);
        let dist = c.tread - compression[j] * T::from_f64(1.0 / SUB_RAYS as f64);
        // Material velocity of the belt point: radial Ω·s and the modes' rate; along the belt
        // Ω·R, the modes' rate and the length term's part (`carried`, above). Under the
        // standing footprint the latter is −Ω·s²/(2R): the material moves along the bent belt
        // at Ω·R·√(1 − ψ²), ψ = s/R.
        let vr = wd + omega_b * slope;
        let vt = vd + omega_b * r + carried[j];
        // Relative to the road's surface where the element's ray meets it: its mean
        // compression along the belt normal from the belt point (zero on a road that stands
        // still, which leaves these sums' bits as they are: x − 0 is x; the point is then not
        // computed, and the road not asked).
        let road_vel = if road_moves {
            let px = pc[0] + rw * er[0] + vj[j] * et[0];
            input
                .road
                .surface_velocity(px + dist * nrm[0], pz + dist * nrm[1])
        } else {
            [T::ZERO; 2]
        };
        let vel = [
            vc[0] + vr * er[0] + vt * et[0] - road_vel[0],
            vc[1] + vr * er[1] + vt * et[1] - road_vel[1],
        ];
        let delta = c.tread - dist;
        let delta_rate = vel[0] * nrm[0] + vel[1] * nrm[1];
        let fn_ = (c.kn * delta + c.cn * delta_rate).max(T::ZERO);
        if fn_ <= T::ZERO {
            s.shear[j] = T::ZERO;
            continue;
        }
        contacts += 1;
        contact_rays += hits[j];
        let slide = vel[0] * tan[0] + vel[1] * tan[1];
        // The shear deflection where the belt is at the start of the step, where the normal
        // force is taken too. (`s.shear` lags it by one step: the modes move by dt times their
        // updated velocity, the shear by dt times the slip found here. Taken from `s.shear`
        // alone, the spring's force lagged the belt by one step, which acts as a damper of
        // −ks·dt per area beside the tread's own csh: at (8, 16) and 2 kHz the 6.0e7 N/m³ tread
        // on 2.0e4 N s/m³ then rang by itself, Fx 300 to 700 N peak to peak at 126 Hz rolling
        // at 30 km/h.)
        let u = s.shear[j] + dt * slide;
        let trial = c.ks * u + c.csh * slide;
        // Below the least limit the law gives the element sticks whatever its slip speed, and
        // its friction coefficient (a division) is not needed. Exactly the same decision:
        // `mu_least <= mu` holds after rounding too (see `mu_least`).
        let stick_for_sure = trial.abs() <= mu_least * fn_;
        let limit = if stick_for_sure {
            T::ZERO
        } else {
            let mu =
                mu_s * (c.mu_ratio + (T::ONE - c.mu_ratio) / (T::ONE + slide.abs() * c.inv_vs));
            mu * fn_
        };
        let fs = if stick_for_sure || trial.abs() <= limit {
            s.shear[j] = u;
            trial
        } else {
            flags |= Flags::SLIDING;
            let f = limit.copysign(trial);
            s.shear[j] = f * c.inv_ks;
            f
        };
        let f = [-fn_ * nrm[0] - fs * tan[0], -fn_ * nrm[1] - fs * tan[1]];
        let fr = f[0] * er[0] + f[1] * er[1];
        let ft = f[0] * et[0] + f[1] * et[1];
        fr_sum += fr;
        s.load[j] = fr;
        for k in 0..N {
            let ftn = ft * c.inv_n[k];
            let (cc, ss) = (c.cs[k][j], c.sn[k][j]);
            qa[k] += fr * cc - ftn * ss;
            qb[k] += fr * ss + ftn * cc;
        }
        q_theta += ft * rw;
    }
    if contacts > 0 {
        flags |= Flags::CONTACT;
    }
    // An element at either end of the window in contact: its load is set (a contact's radial
    // force is never zero: its normal force is positive and the belt normal near radial).
    if s.load.first().is_some_and(|f| *f != T::ZERO) || s.load.last().is_some_and(|f| *f != T::ZERO)
    {
        flags |= Flags::WINDOW_EDGE;
    }
    // Generalised forces from the grid at φ_j to the one at φ_j + δ: Q_a = cos nδ·qa −
    // sin nδ·qb, Q_b = cos nδ·qb + sin nδ·qa.
    for k in 0..N {
        let (cc, ss, x, y) = (rot_c[k], rot_s[k], qa[k], qb[k]);
        qa[k] = cc * x - ss * y;
        qb[k] = cc * y + ss * x;
    }

    // The elements move on with the belt by Ω·dt; past a whole spacing they are relabelled
    // (their shear moves with them) and fresh material enters at the edge.
    let moved = (s.grid_offset + omega_b * dt * c.inv_dphi)
        .max(T::from_f64(-(M as f64)))
        .min(T::from_f64(M as f64));
    // floor(moved), in T: moved + M >= 0, and both it and its integer part are exact.
    let m_t = T::from_u32(M as u32);
    let up = (moved + m_t).trunc_u32();
    let mut whole = i64::from(up) - M as i64;
    let mut base = T::from_u32(up) - m_t;
    if base > moved {
        whole -= 1;
        base -= T::ONE;
    }
    s.grid_offset = moved - base;
    if s.grid_offset >= T::ONE {
        // moved a hair below an integer, rounded up by the subtraction.
        s.grid_offset -= T::ONE;
        whole += 1;
    }
    if whole != 0 {
        let (old, old_load) = (s.shear, s.load);
        let (old_q, old_set) = (s.length_term, s.length_term_set);
        for j in 0..M {
            let i = j as i64 - whole;
            if i >= 0 && (i as usize) < M {
                let i = i as usize;
                (s.shear[j], s.load[j]) = (old[i], old_load[i]);
                (s.length_term[j], s.length_term_set[j]) = (old_q[i], old_set[i]);
            } else {
                (s.shear[j], s.load[j]) = (T::ZERO, T::ZERO);
                (s.length_term[j], s.length_term_set[j]) = (T::ZERO, false);
            }
        }
    }

    // Spindle force and moment on the wheel from the sidewall (translation and torsion modes).
    let fz = c.mb * (c.k1 * s.a[0] + c.c[0] * (s.va[0] + spin_now * s.b[0]));
    let fx = c.mb * (c.k1 * s.b[0] + c.c[0] * (s.vb[0] - spin_now * s.a[0]));
    let my = c.ib * (c.k0 * s.theta + c.c0 * s.theta_rate);

    // Rim spin.
    let spin_accel = match (spin_accel_prescribed, input.spin) {
        (Some(a), _) => a,
        (None, Spin::Torque(t)) => (my + t) * c.inv_iw,
        (None, Spin::Speed(_)) => T::ZERO,
    };
    let spin_next = match input.spin {
        Spin::Speed(w) => w,
        Spin::Torque(_) => s.spin + dt * spin_accel,
    };

    // Modes: symplectic Euler.
    let om2 = omega_b * omega_b;
    let dt2 = dt * dt;
    // The belt's hoop tension under the footprint, 2π·ΔT. Its mean carries the uniform part of
    // the radial load: the contact's ΣF_r, less the radial sidewall's reaction to the uniform
    // shrink −⟨Rψ²/2⟩ that the bent belt's length needs (2π·K_R·R·∫ψ²/(4π), with
    // ∫ψ²dφ = (π/R²)Σ(n − 1/n)²(a² + b²)). Along the belt it follows dT/dφ = K_T·v + K_R·w·ψ
    // to the bottom (`tv`, `tilt`). The tension part of each mode's stiffness follows it.
    let mut tension = fr_sum - c.kr_wpsi * tilt + c.kr_psi * psi2;
    for k in 0..N {
        tension += c.tv[k] * s.a[k];
    }
    let tension = tension.max(c.fr_floor).min(T::ZERO);
    // The belt's translation (n = 1) is relative to the accelerating spindle; the other modes
    // subtract zero, exactly, and the loop has no branch.
    let (mut frame_a, mut frame_b) = ([T::ZERO; N], [T::ZERO; N]);
    if let (Some(fa), Some(fb)) = (frame_a.first_mut(), frame_b.first_mut()) {
        (*fa, *fb) = (accel[1], accel[0]);
    }
    for k in 0..N {
        let (kdt2, g) = super::coefficients::discrete_mode(
            (c.kw[k] + tension * c.gt[k] - c.h[k] * om2) * dt2,
            c.g[k] * omega_b * dt,
        );
        let kk = kdt2 * c.inv_dt * c.inv_dt;
        let ns = c.nf[k] * omega_b;
        let (a, b, va, vb) = (s.a[k], s.b[k], s.va[k], s.vb[k]);
        let fa = -kk * a - c.c[k] * (va + ns * b) + qa[k] * c.inv_m[k] - frame_a[k];
        let fb = -kk * b - c.c[k] * (vb - ns * a) + qb[k] * c.inv_m[k] - frame_b[k];
        // Velocity update with the gyroscopic coupling at the midpoint (it does no work):
        // va' = va + dt(−G(vb + vb') + fa), vb' = vb + dt(G(va + va') + fb).
        let p = va - g * vb + dt * fa;
        let q = vb + g * va + dt * fb;
        let inv = T::ONE / (T::ONE + g * g);
        let va = (p - g * q) * inv;
        let vb = (q + g * p) * inv;
        s.va[k] = va;
        s.vb[k] = vb;
        s.a[k] = a + dt * va;
        s.b[k] = b + dt * vb;
    }
    // Torsion relative to the rim, whose spin acceleration the belt feels.
    let acc_t = -c.k0 * s.theta - c.c0 * s.theta_rate + q_theta * c.inv_ib - spin_accel;
    s.theta_rate += dt * acc_t;
    s.theta += dt * s.theta_rate;
    s.spin = spin_next;
    s.prev_velocity = vc;
    s.primed = true;

    if !s.is_finite() {
        *s = State::rest();
        flags |= Flags::STATE_RESET;
    }
    let eps = T::from_f64(1e-3);
    // The spindle's speed over the road's surface under it.
    let ground_speed = vc[0] - input.road.surface_velocity(pc[0], ground)[0];
    let rolling_radius = if spin_next.abs() > eps {
        ground_speed / spin_next
    } else {
        flags |= Flags::NO_ROLLING_RADIUS;
        T::ZERO
    };
    Output {
        fx,
        fz,
        my,
        contact_length: c.arc * T::from_u32(contact_rays) * T::from_f64(1.0 / SUB_RAYS as f64),
        rolling_radius,
        spin: spin_next,
        flags: Flags(flags),
    }
}
