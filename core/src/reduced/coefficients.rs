//! Precomputed, read-only coefficients of the reduced model.

use super::params::{ParamError, TireParams};
use super::step::SUB_RAYS;
use crate::float::Float;

/// Slowest and fastest supported step rates, Hz.
pub const RATE_RANGE_HZ: (f64, f64) = (1_000.0, 50_000.0);

/// Why coefficients could not be built.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum CoefficientError {
    /// A tire parameter is out of range.
    Param(ParamError),
    /// The step rate is outside [`RATE_RANGE_HZ`].
    Rate(f64),
    /// The discrete system is unstable at this spin: spectral radius > 1.
    Unstable {
        /// Wave number of the unstable mode (0: torsion).
        wave_number: u32,
        /// Spin at which it is unstable, rad/s.
        spin: f64,
        /// Its spectral radius.
        spectral_radius: f64,
        /// `None` without contact, and for the torsion mode (which is always checked on the
        /// tread's shear); in contact, the stiffness per unit modal mass that the step takes
        /// explicitly, (rad/s)²: the loaded elements on the stiffest combination of the modes
        /// (a dent under the footprint), radially plus along the belt (the tread's shear),
        /// which the check puts on every mode.
        contact_stiffness: Option<f64>,
    },
    /// The contact elements are farther apart than [`MAX_ELEMENT_SPACING`] (too few elements
    /// `M` for the footprint window).
    ElementSpacing(f64),
    /// The residual flexibility between elements, taken from the previous step's loads, would
    /// not settle: the spectral radius of `kn·C` between distinct elements (see
    /// `Coefficients::res`) is not below 1. Too few modes for the tread's stiffness.
    ResidualCoupling(f64),
    /// The tread's radial damping is too low for the step: the residual flexibility between
    /// elements, applied from the previous step's loads, lags the loads by one step, which for a
    /// pattern of element loads along which `kn·C` has the eigenvalue `λ < 0` adds the damping
    /// `kn·dt·λ/(1 + λ)` to each element's tread damper (to first order in `ω·dt`). The tread
    /// must carry more than the most negative of them, or the loaded tire can ring by itself.
    TreadDamping {
        /// The tire's `tread_radial_damping`, N·s/m³.
        radial_damping: f64,
        /// The least accepted at this rate, N·s/m³ (it scales with the step, 1/rate).
        least: f64,
        /// The step rate asked for, Hz.
        rate_hz: f64,
    },
}

/// Largest supported angle between neighbouring contact elements, rad: the step rotates the
/// moving element grid by at most this angle with plain polynomials.
pub const MAX_ELEMENT_SPACING: f64 = 0.2;

impl From<ParamError> for CoefficientError {
    fn from(e: ParamError) -> Self {
        CoefficientError::Param(e)
    }
}

impl core::fmt::Display for CoefficientError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            CoefficientError::Param(e) => write!(f, "{e}"),
            CoefficientError::Rate(r) => write!(
                f,
                "step rate {r} Hz is outside the supported {}..={} Hz",
                RATE_RANGE_HZ.0, RATE_RANGE_HZ.1
            ),
            CoefficientError::Unstable {
                wave_number,
                spin,
                spectral_radius,
                contact_stiffness,
            } => {
                write!(f, "the discrete system is unstable: ")?;
                match (wave_number, contact_stiffness) {
                    (0, _) => write!(f, "the belt's torsion mode, on the tread's shear,")?,
                    (n, None) => write!(f, "mode n = {n}, without contact,")?,
                    (n, Some(k)) => write!(
                        f,
                        "mode n = {n}, in contact (the loaded elements on the stiffest combination of the modes, {k:.3e} (rad/s)^2, which the step takes explicitly),"
                    )?,
                }
                write!(
                    f,
                    " has spectral radius {spectral_radius:.6} at spin {spin:.1} rad/s; raise the rate or use fewer modes"
                )
            }
            CoefficientError::ResidualCoupling(rho) => write!(
                f,
                "the residual flexibility between contact elements does not settle (spectral radius {rho:.3}, must be below 1): use more modes N"
            ),
            CoefficientError::TreadDamping {
                radial_damping,
                least,
                rate_hz,
            } => {
                write!(
                    f,
                    "the tread's radial damping {radial_damping} N s/m^3 is below {least:.0} N s/m^3, the least at {rate_hz} Hz: the residual flexibility between contact elements, applied from the previous step's loads, would make the tread's damping negative for some pattern of element loads and let the loaded tire ring by itself; raise tread.radial_damping"
                )?;
                // The least damping scales with the step: this tread's least rate.
                let rate = rate_hz * least / radial_damping;
                if rate.is_finite() && rate <= RATE_RANGE_HZ.1 {
                    write!(f, " or the rate to at least {:.0} Hz", libm::ceil(rate))
                } else {
                    write!(f, " (no supported rate takes this tread)")
                }
            }
            CoefficientError::ElementSpacing(d) => write!(
                f,
                "contact elements {d:.4} rad apart, more than {MAX_ELEMENT_SPACING} rad: use more elements or a smaller footprint window"
            ),
        }
    }
}

/// The reduced model's coefficients: `N` ring modes (n = 1..=N, n = 1 being the belt's
/// translation) plus torsion, and `M` contact elements. Everything the step needs, so that the
/// step does no trigonometry.
#[derive(Clone, Debug, PartialEq)]
pub struct Coefficients<T: Float, const N: usize, const M: usize> {
    /// Step, s.
    pub(crate) dt: T,
    /// 1/step, 1/s.
    pub(crate) inv_dt: T,
    /// Belt radius, m.
    pub(crate) r: T,
    /// Tread thickness, m.
    pub(crate) tread: T,
    /// Belt mass, kg.
    pub(crate) mb: T,
    /// Belt inertia `mb·R²`, kg·m².
    pub(crate) ib: T,
    /// 1/`ib`.
    pub(crate) inv_ib: T,
    /// 1/wheel inertia.
    pub(crate) inv_iw: T,
    /// Modal stiffness per unit modal mass `ŵ_n²` (`n = k + 1`), (rad/s)²; the step makes it
    /// discrete-exact at the current spin (`discrete_mode`).
    pub(crate) kw: [T; N],
    /// Gyroscopic factor `n(n²−1)/(n²+1)`.
    pub(crate) g: [T; N],
    /// Centripetal factor `(n²−1)²/(n²+1)` of Eq. 8; zero with the centrifugal tension
    /// ([`TireParams::centrifugal_tension`]), which cancels it.
    pub(crate) h: [T; N],
    /// Modal damping per unit modal mass, 1/s.
    pub(crate) c: [T; N],
    /// `n`.
    pub(crate) nf: [T; N],
    /// `1/n`.
    pub(crate) inv_n: [T; N],
    /// 1/modal mass `2n²/(mb(n²+1))`, 1/kg.
    pub(crate) inv_m: [T; N],
    /// Torsion stiffness per unit inertia `cT` (prewarped), (rad/s)².
    pub(crate) k0: T,
    /// Torsion damping per unit inertia, 1/s.
    pub(crate) c0: T,
    /// Translation stiffness per unit mass (unwarped, for the spindle force), (rad/s)².
    pub(crate) k1: T,
    /// Change of each mode's stiffness per unit mass with the belt's hoop tension under the
    /// footprint, `(n²−1)²/(mb·R·(n²+1))`, (rad/s)² per N of `2π·ΔT`. The inflation term of
    /// Eq. 3 is tension `T₀ = qR` and pressure `q` together; its tension part,
    /// `cI·(n²−1)²/(n²+1)`, scales with `T/T₀`. The inextensible belt's tension changes under
    /// load by `ΔT = ΣF_r/(2π)` (the uniform part of the radial contact load) plus, along the
    /// belt, the integral of the sidewall's tangential reaction (`tv`).
    pub(crate) gt: [T; N],
    /// The sidewall's part of `2π·ΔT` at the bottom of the belt (φ = π) per unit amplitude
    /// `a_n`: `2π·K_T·(−1)ⁿ/n² = cT·mb·(−1)ⁿ/n²`, N/m, from `dT/dφ = K_T·v`.
    pub(crate) tv: [T; N],
    /// `cR·mb/(4R)`, N/m²: the radial sidewall's reaction to the belt's uniform shrink, in
    /// `2π·ΔT`, per unit `Σ(n − 1/n)²(a_n² + b_n²)`.
    pub(crate) kr_psi: T,
    /// `1/(2R)`, 1/m: the second-order part of the material's speed along the belt.
    pub(crate) inv_2r: T,
    /// `1/(4R)`, 1/m: the belt's uniform shrink per unit `Σ(n − 1/n)²(a_n² + b_n²)`.
    pub(crate) inv_4r: T,
    /// `cR·mb·Δφ/(2R)`, N/m²: the radial sidewall's part of `2π·ΔT` at the bottom per unit
    /// `Σ_j sgn(φ_j − π)·w_j·s_j` (see the step).
    pub(crate) kr_wpsi: T,
    /// Most compressive `2π·ΔT` the stiffness follows, N (< 0): at it every mode keeps at least
    /// three quarters of its stiffness.
    pub(crate) fr_floor: T,
    /// Radial unit vector of each contact element, `(sin φ, cos φ)`.
    pub(crate) er: [[T; 2]; M],
    /// `cos(n·φ_j)`, mode-major: `cs[n − 1][j]` (the step's sums over elements run along
    /// rows).
    pub(crate) cs: [[T; M]; N],
    /// `sin(n·φ_j)`, mode-major as `cs`.
    pub(crate) sn: [[T; M]; N],
    /// Residual flexibility between elements `d = j − k` apart, `C(|d|Δφ)`, m/N, by signed
    /// distance: flattened, entry `M + d` (`−M < d < M`; row 1 is `d >= 0`, and the unused
    /// entry 0 is zero), so that the step reads the kernel of `BLOCK` consecutive elements as
    /// one contiguous row. `C(0)` is stored as 0: an element's own residual flexibility is in
    /// series with its tread, in `kn`.
    pub(crate) res: [[T; M]; 2],
    /// Its slope `sgn(d)·C'(|d|Δφ)`, m/(N·rad) (odd in the angle), laid out as `res`.
    pub(crate) res_slope: [[T; M]; 2],
    /// `max |res|`, m/N, for the step's bound on the belt's displacement.
    pub(crate) res_max: T,
    /// Tread radial stiffness per element, in series with the residual flexibility at the
    /// element, N/m.
    pub(crate) kn: T,
    /// Tread radial damping per element, N·s/m.
    pub(crate) cn: T,
    /// Tread shear stiffness per element, N/m.
    pub(crate) ks: T,
    /// 1/`ks`.
    pub(crate) inv_ks: T,
    /// Tread shear damping per element, N·s/m.
    pub(crate) csh: T,
    /// Sliding/static friction ratio.
    pub(crate) mu_ratio: T,
    /// 1/sliding velocity, s/m.
    pub(crate) inv_vs: T,
    /// Element spacing `Δφ`, rad.
    pub(crate) dphi: T,
    /// 1/element spacing, 1/rad.
    pub(crate) inv_dphi: T,
    /// Element arc length at the belt, m.
    pub(crate) arc: T,
    /// Spacing of the rays within an element, `ε = Δφ/SUB_RAYS`, rad (see
    /// `SUB_RAYS` in `reduced::step`).
    pub(crate) sub_angle: T,
    /// `cos ε`.
    pub(crate) sub_cos: T,
    /// `sin ε`.
    pub(crate) sub_sin: T,
    /// Highest checked speed, m/s.
    pub(crate) max_speed: T,
    /// The step rate, Hz.
    pub rate_hz: f64,
}

/// The shapes of a mode pair's amplitudes `a_k`, `b_k` at element j, as `shape(k, j)`.
type ModeShape<'a> = &'a dyn Fn(usize, usize) -> (f64, f64);

/// `tan(x)` by its Taylor series to x⁷ (|x| <= 0.5 is all the stability check admits).
#[inline]
fn tan_poly<T: Float>(x: T) -> T {
    let x2 = x * x;
    x * (T::ONE
        + x2 * (T::from_f64(1.0 / 3.0)
            + x2 * (T::from_f64(2.0 / 15.0) + x2 * T::from_f64(17.0 / 315.0))))
}

/// `cos(y)` from `y²` by its Taylor series to y¹⁰.
#[inline]
pub(crate) fn cos_poly_y2<T: Float>(y2: T) -> T {
    T::ONE
        - y2 * (T::from_f64(0.5)
            - y2 * (T::from_f64(1.0 / 24.0)
                - y2 * (T::from_f64(1.0 / 720.0)
                    - y2 * (T::from_f64(1.0 / 40_320.0) - y2 * T::from_f64(1.0 / 3_628_800.0)))))
}

/// `sin(y)` by its Taylor series to y¹¹.
#[inline]
pub(crate) fn sin_poly<T: Float>(y: T) -> T {
    let y2 = y * y;
    y * (T::ONE
        - y2 * (T::from_f64(1.0 / 6.0)
            - y2 * (T::from_f64(1.0 / 120.0)
                - y2 * (T::from_f64(1.0 / 5_040.0)
                    - y2 * (T::from_f64(1.0 / 362_880.0) - y2 * T::from_f64(1.0 / 39_916_800.0))))))
}

/// The discrete stiffness and gyroscopic step of one mode that make the step's free vibration
/// exact at the current spin: for modal stiffness `K` (per unit mass, `kdt2 = K·dt²`) and
/// gyroscopic rate `G` (`x = G·dt`), returns `(K'·dt², g')` with `g' = tan(x)` and
/// `K'·dt² = 2(1 − cos(s·dt)/cos(x))`, `s² = K + G²`: the midpoint gyroscopic rotation and
/// symplectic Euler then give `λ = exp(i(−G ± s)dt)`, Eq. 8 to the series' accuracy. Plain
/// polynomials and one square root: no trigonometry.
#[inline]
pub(crate) fn discrete_mode<T: Float>(kdt2: T, x: T) -> (T, T) {
    let x2 = x * x;
    let y2 = (kdt2 + x2).max(T::ZERO);
    let kp = T::from_f64(2.0) * (T::ONE - cos_poly_y2(y2) / cos_poly_y2(x2));
    (kp, tan_poly(x))
}

/// Fraction of the contact elements the stability check loads at once: a footprint of 60 % of
/// the window (±0.3 rad with the default ±0.5 rad), beyond the largest rated load.
const LOADED_FRACTION: f64 = 0.6;

/// Largest fraction of a mode's stiffness the hoop-tension change may take away (see
/// `Coefficients::gt`): reached at a total radial load far beyond any rated one (about
/// 25 kN on the bundled tire).
const TENSION_SOFTENING_LIMIT: f64 = 0.25;

/// Largest accepted spectral radius of the residual coupling between elements.
const COUPLING_LIMIT: f64 = 0.95;

/// Spectral radius of `kn·C` between distinct elements (the symmetric Toeplitz matrix
/// `kn·res[|i − j|]`, zero diagonal) over the whole window, by power iteration on its square.
/// The step applies that coupling from the previous step's loads; the fixed point it iterates
/// to converges when the radius is below 1 (that of any set of elements in contact is at most
/// this one's, by interlacing).
fn coupling_radius<const M: usize>(res: &[impl Float; M], kn: f64) -> f64 {
    let a = |i: usize, j: usize| kn * res[i.abs_diff(j)].to_f64();
    let mut x = [1.0f64; M];
    let mut y = [0.0f64; M];
    let mut lambda2 = 0.0;
    for _ in 0..200 {
        for _ in 0..2 {
            for (i, yi) in y.iter_mut().enumerate() {
                *yi = (0..M).map(|j| a(i, j) * x[j]).sum();
            }
            x = y;
        }
        let norm = libm::sqrt(x.iter().map(|v| v * v).sum::<f64>());
        if !(norm > 0.0 && norm.is_finite()) {
            return if norm == 0.0 { 0.0 } else { f64::INFINITY };
        }
        lambda2 = norm;
        for v in &mut x {
            *v /= norm;
        }
    }
    libm::sqrt(lambda2)
}

/// A lower bound on the eigenvalues of `kn·C` between distinct elements, the symmetric
/// Toeplitz matrix with zero diagonal and `kn·res[d]` at distance `d` (`res = C(d·Δφ)`, m/N;
/// `kn`, N/m): the largest `x` found by bisection at which `kn·C − x·I` is positive definite.
/// By Cauchy's interlacing theorem the eigenvalues of `kn·C` over any subset of the elements
/// (the elements in contact) lie at or above it too. The bound is taken 1e-9 of the
/// Gershgorin radius lower, against rounding. Positive definiteness of a symmetric
/// Toeplitz matrix is tested with Durbin's recursion (Golub and Van Loan, Algorithm 4.7.1):
/// every ratio of successive leading principal minors must be positive. O(M²) per test, two
/// arrays of M on the stack, no allocation. Returns 0 when no eigenvalue is negative.
fn coupling_floor<const M: usize>(res: &[impl Float; M], kn: f64) -> f64 {
    let t = |d: usize| kn * res.get(d).map_or(0.0, |v| v.to_f64());
    // `kn·C − x·I` for x < 0: its diagonal is −x > 0.
    let definite = |x: f64| {
        let t0 = -x;
        if t0.is_nan() || t0 <= 0.0 {
            return false;
        }
        let r = |d: usize| t(d) / t0;
        let mut y = [0.0f64; M];
        let mut z = [0.0f64; M];
        let mut alpha = -r(1);
        let mut beta = 1.0f64;
        if let Some(y0) = y.first_mut() {
            *y0 = alpha;
        }
        for k in 1..M {
            beta *= 1.0 - alpha * alpha;
            if beta.is_nan() || beta <= 0.0 {
                return false;
            }
            if k + 1 == M {
                break;
            }
            let mut sum = r(k + 1);
            for (i, yi) in y[..k].iter().enumerate() {
                sum += r(k - i) * yi;
            }
            alpha = -sum / beta;
            for (zi, (a, b)) in z[..k]
                .iter_mut()
                .zip(y[..k].iter().zip(y[..k].iter().rev()))
            {
                *zi = a + alpha * b;
            }
            y[..k].copy_from_slice(&z[..k]);
            y[k] = alpha;
        }
        true
    };
    // Gershgorin: every eigenvalue is at least −Σ_{d≠0}|kn·C(d)|.
    let reach: f64 = (1..M).map(|d| 2.0 * libm::fabs(t(d))).sum();
    if !(reach > 0.0 && reach.is_finite()) {
        return if reach == 0.0 { 0.0 } else { f64::NEG_INFINITY };
    }
    let mut lo = -reach * (1.0 + 1e-9) - f64::MIN_POSITIVE;
    if !definite(lo) {
        return f64::NEG_INFINITY;
    }
    let mut hi = 0.0f64;
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if definite(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    // Less a margin far above the rounding of the test near the least eigenvalue.
    lo - 1e-9 * reach
}

/// Highest wave number summed in the residual flexibility.
const RESIDUAL_MODES: usize = 4096;

/// Spins checked for stability: 0 to the maximum in this many steps.
const SPIN_CHECKS: usize = 24;

#[derive(Clone, Copy)]
struct C64 {
    re: f64,
    im: f64,
}

impl C64 {
    fn add(self, o: Self) -> Self {
        Self {
            re: self.re + o.re,
            im: self.im + o.im,
        }
    }
    fn sub(self, o: Self) -> Self {
        Self {
            re: self.re - o.re,
            im: self.im - o.im,
        }
    }
    fn mul(self, o: Self) -> Self {
        Self {
            re: self.re * o.re - self.im * o.im,
            im: self.re * o.im + self.im * o.re,
        }
    }
    fn scale(self, k: f64) -> Self {
        Self {
            re: self.re * k,
            im: self.im * k,
        }
    }
    fn abs(self) -> f64 {
        libm::hypot(self.re, self.im)
    }
    fn sqrt(self) -> Self {
        let r = self.abs();
        let re = libm::sqrt(0.5 * (r + self.re));
        let im = libm::sqrt(0.5 * (r - self.re).max(0.0));
        Self {
            re,
            im: if self.im < 0.0 { -im } else { im },
        }
    }
}

/// The two eigenvalues of one mode's discrete transition (the complex amplitude `Y = a − i·b`
/// of `w = a·cos nφ + b·sin nφ`), for modal stiffness `k` (made discrete-exact by
/// [`discrete_mode`], as the step makes it), stiffness taken explicitly `kx` (the tread's: the
/// step takes the contact forces from the positions at the start of the step), damping relative
/// to the rotating rim `c` and damping in the fixed frame `cf` (the tread's), per unit mass,
/// gyroscopic rate `gs` (= `G`), rotating-damping rate `ns` (= `n·Ω`) and step `dt`.
///
/// The step is symplectic Euler on `Ÿ + 2iGẎ + (K + Kx)Y + c(Ẏ + inΩY) + cf·Ẏ = F/M` with the
/// gyroscopic term taken at the midpoint of the velocity update (so that it does no work):
/// `V' = αY + βV`, `Y' = Y + dt·V'` with `α = −dt(K' + Kx + icnΩ)/(1 + iG·dt)` (`K'` the
/// discrete-exact `K`) and `β = (1 − iG·dt − dt(c + cf))/(1 + iG·dt)`, so the eigenvalues solve
/// `λ² − (1 + β + dt·α)λ + β = 0`.
pub(crate) fn mode_eigenvalues(
    k: f64,
    kx: f64,
    c: f64,
    cf: f64,
    gs: f64,
    ns: f64,
    dt: f64,
) -> [(f64, f64); 2] {
    let (kp, g) = discrete_mode(k * dt * dt, gs * dt);
    let kp = kp + kx * dt * dt;
    let inv_d = C64 {
        re: 1.0 / (1.0 + g * g),
        im: -g / (1.0 + g * g),
    };
    let alpha = C64 {
        re: -kp / dt,
        im: -dt * c * ns,
    }
    .mul(inv_d);
    let beta = C64 {
        re: 1.0 - dt * (c + cf),
        im: -g,
    }
    .mul(inv_d);
    let one = C64 { re: 1.0, im: 0.0 };
    let p = one.add(beta).add(alpha.scale(dt));
    let disc = p.mul(p).sub(beta.scale(4.0)).sqrt();
    let l1 = p.add(disc).scale(0.5);
    let l2 = p.sub(disc).scale(0.5);
    [(l1.re, l1.im), (l2.re, l2.im)]
}

/// Eigenvalues of the torsion step (symplectic Euler, stiffness `k` already prewarped).
fn torsion_eigenvalues(k: f64, c: f64, dt: f64) -> [(f64, f64); 2] {
    let one = C64 { re: 1.0, im: 0.0 };
    let beta = C64 {
        re: 1.0 - dt * c,
        im: 0.0,
    };
    let p = one.add(beta).add(C64 {
        re: -dt * dt * k,
        im: 0.0,
    });
    let disc = p.mul(p).sub(beta.scale(4.0)).sqrt();
    let l1 = p.add(disc).scale(0.5);
    let l2 = p.sub(disc).scale(0.5);
    [(l1.re, l1.im), (l2.re, l2.im)]
}

impl<T: Float, const N: usize, const M: usize> Coefficients<T, N, M> {
    /// Builds and checks the coefficients for a step rate (Hz).
    ///
    /// The step makes each mode's free vibration discrete-exact at the current spin (see
    /// `discrete_mode`); the torsion stiffness is prewarped, `k = ((2/dt)·sin(ŵ·dt/2))²`. The discrete system is then
    /// checked at every spin up to `max_speed/R` (24 steps), free and with every contact
    /// element loaded: each mode's spectral radius must not exceed 1.
    ///
    /// # Errors
    /// A bad parameter, a rate outside 1-50 kHz, or an unstable discrete system.
    pub fn new(p: &TireParams, rate_hz: f64) -> Result<Self, CoefficientError> {
        const { assert!(N >= 1 && N <= 64, "N (ring modes) must be in 1..=64") };
        const {
            assert!(
                M >= 2 && M <= 256,
                "M (contact elements) must be in 2..=256"
            )
        };
        p.validate()?;
        if !(rate_hz.is_finite() && rate_hz >= RATE_RANGE_HZ.0 && rate_hz <= RATE_RANGE_HZ.1) {
            return Err(CoefficientError::Rate(rate_hz));
        }
        let dt = 1.0 / rate_hz;
        let ring = crate::Ring::new(p.ring, crate::Formulation::Consistent).map_err(|_| {
            CoefficientError::Param(ParamError {
                field: super::params::ParamField::CR,
                value: p.ring.c_r,
            })
        })?;
        let w = |n: u32| crate::hz_to_rad_s(ring.mode_frequency_hz(n));
        let warp = |om: f64| {
            let s = libm::sin(0.5 * om * dt) * 2.0 / dt;
            s * s
        };
        let [z0, z1, z2] = p.damping_ratios;
        let ct = 2.0 * z0 * w(0);
        let cr = (4.0 * z1 * w(1) - ct).max(0.0);
        let cdef = (2.0 * z2 * w(2) - (4.0 * cr + ct) / 5.0).max(0.0);
        let mb = p.belt_mass;
        let r = p.belt_radius;
        let mut kw = [T::ZERO; N];
        let mut g = [T::ZERO; N];
        let mut h = [T::ZERO; N];
        let mut c = [T::ZERO; N];
        let mut nf = [T::ZERO; N];
        let mut inv_n = [T::ZERO; N];
        let mut inv_m = [T::ZERO; N];
        let mut gt = [T::ZERO; N];
        let mut tv = [T::ZERO; N];
        let mut fr_floor = f64::NEG_INFINITY;
        for k in 0..N {
            let n = (k + 1) as f64;
            let n2 = n * n;
            let wn = w(k as u32 + 1);
            kw[k] = T::from_f64(wn * wn);
            g[k] = T::from_f64(n * (n2 - 1.0) / (n2 + 1.0));
            h[k] = T::from_f64(if p.centrifugal_tension {
                0.0
            } else {
                (n2 - 1.0) * (n2 - 1.0) / (n2 + 1.0)
            });
            let damp = (cr * n2 + ct) / (n2 + 1.0) + if k == 0 { 0.0 } else { cdef };
            c[k] = T::from_f64(damp);
            nf[k] = T::from_f64(n);
            inv_n[k] = T::from_f64(1.0 / n);
            inv_m[k] = T::from_f64(2.0 * n2 / (mb * (n2 + 1.0)));
            let gk = (n2 - 1.0) * (n2 - 1.0) / (mb * p.belt_radius * (n2 + 1.0));
            gt[k] = T::from_f64(gk);
            let sign = if k % 2 == 0 { -1.0 } else { 1.0 };
            tv[k] = T::from_f64(p.ring.c_t * mb * sign / n2);
            if gk > 0.0 {
                fr_floor = fr_floor.max(-TENSION_SOFTENING_LIMIT * wn * wn / gk);
            }
        }
        if !fr_floor.is_finite() {
            fr_floor = 0.0;
        }
        // Contact elements, evenly over [π − a, π + a].
        let a = p.footprint_half_angle;
        let dphi = 2.0 * a / (M - 1) as f64;
        if dphi > MAX_ELEMENT_SPACING {
            return Err(CoefficientError::ElementSpacing(dphi));
        }
        let mut er = [[T::ZERO; 2]; M];
        let mut cs = [[T::ZERO; M]; N];
        let mut sn = [[T::ZERO; M]; N];
        for j in 0..M {
            let phi = core::f64::consts::PI - a + dphi * j as f64;
            er[j] = [T::from_f64(libm::sin(phi)), T::from_f64(libm::cos(phi))];
            for k in 0..N {
                let n = (k + 1) as f64;
                cs[k][j] = T::from_f64(libm::cos(n * phi));
                sn[k][j] = T::from_f64(libm::sin(n * phi));
            }
        }
        let arc = r * dphi;
        let area = arc * p.tread_width;
        // Residual (static) flexibility of the truncated modes n > N: the radial displacement
        // at angle Δ from a unit radial point load, C(Δ) = Σ 2n²·cos(nΔ)/(mb(n² + 1)ŵ_n²). Its
        // value at Δ = 0 is put in series with each element's tread; C(kΔφ) for k >= 1 moves
        // each element by its neighbours' loads (`res`), so the belt conforms to a road
        // feature narrower than the retained modes. cos(nkΔφ) by the Chebyshev recurrence.
        let comp = |n: usize| {
            let nf = n as f64;
            let n2 = nf * nf;
            let c = p.ring;
            let wn2 = (c.c_b * n2 * (n2 - 1.0) * (n2 - 1.0)
                + c.c_i * n2 * (n2 - 1.0)
                + c.c_r * n2
                + c.c_t)
                / (n2 + 1.0);
            2.0 * n2 / (mb * (n2 + 1.0) * wn2)
        };
        let c_res: f64 = ((N + 1)..=RESIDUAL_MODES).map(comp).sum();
        let mut res = [[T::ZERO; M]; 2];
        let mut res_slope = [[T::ZERO; M]; 2];
        let mut res_max = 0.0f64;
        for k in 1..M {
            let x = dphi * k as f64;
            let two_c = 2.0 * libm::cos(x);
            let (mut prev, mut cur) = (libm::cos(N as f64 * x), libm::cos((N + 1) as f64 * x));
            let (mut sprev, mut scur) = (libm::sin(N as f64 * x), libm::sin((N + 1) as f64 * x));
            let (mut sum, mut slope) = (0.0, 0.0);
            for n in (N + 1)..=RESIDUAL_MODES {
                let cn = comp(n);
                sum += cn * cur;
                slope -= cn * n as f64 * scur;
                (prev, cur) = (cur, two_c * cur - prev);
                (sprev, scur) = (scur, two_c * scur - sprev);
            }
            // d = k at [1][k], d = −k at [0][M − k].
            (res[1][k], res[0][M - k]) = (T::from_f64(sum), T::from_f64(sum));
            (res_slope[1][k], res_slope[0][M - k]) = (T::from_f64(slope), T::from_f64(-slope));
            res_max = res_max.max(libm::fabs(sum));
        }
        let kn_tread = p.tread_radial_stiffness * area;
        let kn = kn_tread / (1.0 + kn_tread * c_res);
        let ks = p.tread_shear_stiffness * area;
        let coeffs = Self {
            dt: T::from_f64(dt),
            inv_dt: T::from_f64(rate_hz),
            r: T::from_f64(r),
            tread: T::from_f64(p.tread_thickness),
            mb: T::from_f64(mb),
            ib: T::from_f64(mb * r * r),
            inv_ib: T::from_f64(1.0 / (mb * r * r)),
            inv_iw: T::from_f64(1.0 / p.wheel_inertia),
            kw,
            g,
            h,
            c,
            nf,
            inv_n,
            inv_m,
            k0: T::from_f64(warp(w(0))),
            c0: T::from_f64(ct),
            k1: T::from_f64(w(1) * w(1)),
            gt,
            tv,
            kr_psi: T::from_f64(p.ring.c_r * mb / (4.0 * r)),
            inv_2r: T::from_f64(0.5 / r),
            inv_4r: T::from_f64(0.25 / r),
            kr_wpsi: T::from_f64(p.ring.c_r * mb * dphi / (2.0 * r)),
            fr_floor: T::from_f64(fr_floor),
            er,
            cs,
            sn,
            res,
            res_slope,
            res_max: T::from_f64(res_max),
            kn: T::from_f64(kn),
            cn: T::from_f64(p.tread_radial_damping * area),
            ks: T::from_f64(ks),
            inv_ks: T::from_f64(1.0 / ks),
            csh: T::from_f64(p.tread_shear_damping * area),
            mu_ratio: T::from_f64(p.sliding_friction_ratio),
            inv_vs: T::from_f64(1.0 / p.friction_sliding_velocity),
            dphi: T::from_f64(dphi),
            inv_dphi: T::from_f64(1.0 / dphi),
            arc: T::from_f64(arc),
            sub_angle: T::from_f64(dphi / SUB_RAYS as f64),
            sub_cos: T::from_f64(libm::cos(dphi / SUB_RAYS as f64)),
            sub_sin: T::from_f64(libm::sin(dphi / SUB_RAYS as f64)),
            max_speed: T::from_f64(p.max_speed),
            rate_hz,
        };
        coeffs.check_stability(p, kn, p.tread_radial_damping * area)?;
        let rho = coupling_radius::<M>(&coeffs.res[1], kn);
        if rho.is_nan() || rho >= COUPLING_LIMIT {
            return Err(CoefficientError::ResidualCoupling(rho));
        }
        // The residual coupling's lag (`CoefficientError::TreadDamping`): with λ >= −ρ > −0.95
        // the most negative pattern takes kn·dt·|λ|/(1 − |λ|) from the tread damper.
        let lambda = -coupling_floor::<M>(&coeffs.res[1], kn);
        let least = kn * dt * lambda / (1.0 - lambda) / area;
        if !(lambda < 1.0 && p.tread_radial_damping >= least) {
            return Err(CoefficientError::TreadDamping {
                radial_damping: p.tread_radial_damping,
                least,
                rate_hz,
            });
        }
        Ok(coeffs)
    }

    /// The elements the stability check loads: the middle [`LOADED_FRACTION`] of the window.
    fn loaded_elements() -> core::ops::Range<usize> {
        let loaded = (libm::round(LOADED_FRACTION * M as f64) as usize).min(M);
        let first = (M - loaded) / 2;
        first..first + loaded
    }

    /// The largest stiffness per unit modal mass that the loaded elements (the middle
    /// [`LOADED_FRACTION`] of the window, each `kn` along the radius) put on any combination of
    /// the flexible modes: the largest eigenvalue of `M^−½·K_c·M^−½`, `K_c = kn·Σ_j φ_j·φ_jᵀ`
    /// with `φ_j` the modes' radial shapes (`cos nφ_j`, `sin nφ_j`, n = 1..N) at element j,
    /// (rad/s)². Near the footprint's centre every mode is near its crest, so their sum, a dent
    /// under the footprint, carries the loaded elements' stiffness on the modes' combined mass:
    /// up to about N times what one mode carries. Power iteration from a start with every
    /// mode in it (the matrix is symmetric and positive semi-definite) until its Rayleigh
    /// quotient changes by less than 1e-9 of itself (at most 500 rounds), taken 1 % larger.
    /// (The check takes it with the tread's shear: [`Self::stiffest_combination`].)
    #[cfg(test)]
    fn contact_stiffness(&self, kn: f64) -> f64 {
        self.stiffest_combination(kn, 0.0).0
    }

    /// The same for the tread's shear alone, `ks` per element along the belt: the modes'
    /// tangential shapes `(−sin nφ_j, cos nφ_j)/n` (the belt's tangential displacement
    /// `v = Σ (−a_n sin nφ + b_n cos nφ)/n`), (rad/s)².
    #[cfg(test)]
    fn shear_stiffness(&self, ks: f64) -> f64 {
        self.stiffest_combination(0.0, ks).0
    }

    /// The largest eigenvalue of `M^−½·(K_r + K_t)·M^−½` over the loaded elements, with
    /// `K_r = kn·Σ_j φ_j·φ_jᵀ` on the modes' radial shapes (see [`Self::contact_stiffness`]) and
    /// `K_t = ks·Σ_j τ_j·τ_jᵀ` on their tangential ones (the tread's shear), taken 1 % larger,
    /// and the radial part's share of it at its eigenvector (`xᵀK_r x / xᵀ(K_r + K_t)x`), by
    /// power iteration.
    fn stiffest_combination(&self, kn: f64, ks: f64) -> (f64, f64) {
        let scale: [f64; N] = core::array::from_fn(|k| libm::sqrt(self.inv_m[k].to_f64()));
        let radial = |k: usize, j: usize| (self.cs[k][j].to_f64(), self.sn[k][j].to_f64());
        let tangential = |k: usize, j: usize| {
            let inv_n = self.inv_n[k].to_f64();
            (
                -self.sn[k][j].to_f64() * inv_n,
                self.cs[k][j].to_f64() * inv_n,
            )
        };
        let mut x = [[1.0f64; N]; 2];
        let (mut lambda, mut share) = (0.0f64, 1.0f64);
        for round in 0..500 {
            let mut y = [[[0.0f64; N]; 2]; 2];
            for j in Self::loaded_elements() {
                let parts: [(f64, ModeShape<'_>); 2] = [(kn, &radial), (ks, &tangential)];
                for (p, (stiffness, shape)) in parts.into_iter().enumerate() {
                    let mut s = 0.0;
                    for k in 0..N {
                        let (sa, sb) = shape(k, j);
                        s += scale[k] * (x[0][k] * sa + x[1][k] * sb);
                    }
                    for k in 0..N {
                        let (sa, sb) = shape(k, j);
                        y[p][0][k] += stiffness * s * scale[k] * sa;
                        y[p][1][k] += stiffness * s * scale[k] * sb;
                    }
                }
            }
            let (mut xy, mut xy_radial, mut xx, mut yy) = (0.0, 0.0, 0.0, 0.0);
            for k in 0..N {
                let (ya, yb) = (y[0][0][k] + y[1][0][k], y[0][1][k] + y[1][1][k]);
                xy += x[0][k] * ya + x[1][k] * yb;
                xy_radial += x[0][k] * y[0][0][k] + x[1][k] * y[0][1][k];
                xx += x[0][k] * x[0][k] + x[1][k] * x[1][k];
                yy += ya * ya + yb * yb;
            }
            let norm = libm::sqrt(yy);
            if !(norm > 0.0 && norm.is_finite() && xx > 0.0) {
                return if norm == 0.0 {
                    (0.0, 1.0)
                } else {
                    (f64::INFINITY, 1.0)
                };
            }
            let previous = lambda;
            (lambda, share) = (xy / xx, xy_radial / xy);
            for k in 0..N {
                x[0][k] = (y[0][0][k] + y[1][0][k]) / norm;
                x[1][k] = (y[0][1][k] + y[1][1][k]) / norm;
            }
            // Settled: what is left is far below the margin.
            if round >= 20 && libm::fabs(lambda - previous) <= 1e-9 * lambda {
                break;
            }
        }
        (lambda * 1.01, share)
    }

    /// Spectral radius of every mode, free and fully loaded, at every checked spin.
    fn check_stability(&self, p: &TireParams, kn: f64, cn: f64) -> Result<(), CoefficientError> {
        let dt = self.dt.to_f64();
        let omega_max = p.max_speed / p.belt_radius;
        let ks = self.ks.to_f64();
        // The loaded elements' radial stiffness and the tread's shear on the stiffest
        // combination of the modes, and the radial part's share of it there.
        let (contact, radial_share) = self.stiffest_combination(kn, ks);
        for i in 0..=SPIN_CHECKS {
            let spin = omega_max * i as f64 / SPIN_CHECKS as f64;
            for k in 0..N {
                let n = (k + 1) as f64;
                // Free; loaded; loaded with the belt's tension at its floor (softest). The
                // loaded elements' stiffness is the largest any combination of the modes sees,
                // radially and along the belt (the tread's shear), with the dampers of each in
                // their share of it there, taken explicitly, as the step takes them.
                let soft = self.fr_floor.to_f64() * self.gt[k].to_f64();
                let (kl, cl) = (
                    contact,
                    contact
                        * (radial_share * cn / kn + (1.0 - radial_share) * self.csh.to_f64() / ks),
                );
                for (kc, cc, ks) in [(0.0, 0.0, 0.0), (kl, cl, 0.0), (kl, cl, soft)] {
                    let loaded = (kc > 0.0).then_some(kc);
                    let kk = self.kw[k].to_f64() - self.h[k].to_f64() * spin * spin + ks;
                    let ev = mode_eigenvalues(
                        kk,
                        kc,
                        self.c[k].to_f64(),
                        cc,
                        self.g[k].to_f64() * spin,
                        n * spin,
                        dt,
                    );
                    let rho = ev
                        .iter()
                        .map(|&(re, im)| libm::hypot(re, im))
                        .fold(0.0, f64::max);
                    if rho > 1.0 + 1e-12 {
                        return Err(CoefficientError::Unstable {
                            wave_number: n as u32,
                            spin,
                            spectral_radius: rho,
                            contact_stiffness: loaded,
                        });
                    }
                }
            }
            // Torsion, with the tread's shear on the belt's rotation.
            let kt = self.k0.to_f64()
                + LOADED_FRACTION
                    * M as f64
                    * self.ks.to_f64()
                    * self.r.to_f64()
                    * self.r.to_f64()
                    * self.inv_ib.to_f64();
            let ev = torsion_eigenvalues(kt, self.c0.to_f64(), dt);
            let rho = ev
                .iter()
                .map(|&(re, im)| libm::hypot(re, im))
                .fold(0.0, f64::max);
            if rho > 1.0 + 1e-12 {
                return Err(CoefficientError::Unstable {
                    wave_number: 0,
                    spin,
                    spectral_radius: rho,
                    contact_stiffness: None,
                });
            }
        }
        Ok(())
    }

    /// The step, s.
    #[must_use]
    pub fn dt(&self) -> T {
        self.dt
    }

    /// Discrete-time frequencies (Hz) of mode `n` (1..=N) with no contact at `spin` (rad/s),
    /// from the eigenvalues of its transition matrix: `arg(λ)/(2π·dt)`, the `+` branch first.
    #[must_use]
    pub fn discrete_frequencies_hz(&self, n: usize, spin: f64) -> Option<[f64; 2]> {
        let k = n.checked_sub(1).filter(|&k| k < N)?;
        let dt = self.dt.to_f64();
        let kk = self.kw[k].to_f64() - self.h[k].to_f64() * spin * spin;
        let ev = mode_eigenvalues(
            kk,
            0.0,
            0.0,
            0.0,
            self.g[k].to_f64() * spin,
            n as f64 * spin,
            dt,
        );
        let f = ev.map(|(re, im)| libm::atan2(im, re) / (crate::TWO_PI * dt));
        Some(if f[0] >= f[1] { f } else { [f[1], f[0]] })
    }

    /// Discrete torsion frequency (Hz) from its transition matrix, undamped.
    #[must_use]
    pub fn discrete_torsion_hz(&self) -> f64 {
        let dt = self.dt.to_f64();
        let ev = torsion_eigenvalues(self.k0.to_f64(), 0.0, dt);
        libm::fabs(libm::atan2(ev[0].1, ev[0].0)) / (crate::TWO_PI * dt)
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop, clippy::float_cmp)] // test code: textbook Jacobi
mod tests {
    use super::{Coefficients, coupling_floor};
    use crate::float::Float;

    /// The least eigenvalue of the leading `n × n` block of a small symmetric matrix, by
    /// cyclic Jacobi rotations (an independent computation: no Toeplitz structure, no
    /// definiteness test).
    fn jacobi_least_eigenvalue<const K: usize>(mut a: [[f64; K]; K], n: usize) -> f64 {
        for _ in 0..100 {
            let mut off = 0.0;
            for i in 0..n {
                for j in 0..n {
                    if i != j {
                        off += a[i][j] * a[i][j];
                    }
                }
            }
            if off < 1e-30 {
                break;
            }
            for p in 0..n {
                for q in (p + 1)..n {
                    if a[p][q] == 0.0 {
                        continue;
                    }
                    let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                    let t = theta.signum() / (theta.abs() + libm::sqrt(theta * theta + 1.0));
                    let t = if theta == 0.0 { 1.0 } else { t };
                    let c = 1.0 / libm::sqrt(t * t + 1.0);
                    let s = t * c;
                    for k in 0..n {
                        let (kp, kq) = (a[k][p], a[k][q]);
                        a[k][p] = c * kp - s * kq;
                        a[k][q] = s * kp + c * kq;
                    }
                    for k in 0..n {
                        let (pk, qk) = (a[p][k], a[q][k]);
                        a[p][k] = c * pk - s * qk;
                        a[q][k] = s * pk + c * qk;
                    }
                }
            }
        }
        (0..n).map(|i| a[i][i]).fold(f64::INFINITY, f64::min)
    }

    /// The floor lies at or below the least eigenvalue of `kn·C` over every run of
    /// neighbouring elements and over scattered subsets, and within 3e-9 (relative to the
    /// kernel's size) of the whole window's least eigenvalue, for kernels of both signs. (The
    /// floor is taken 1e-9 of the Gershgorin radius, `2·scale` here, below the bisection's
    /// result.)
    #[test]
    fn the_coupling_floor_bounds_the_eigenvalues_of_every_subset_of_elements() {
        const M: usize = 20;
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for case in 0..12 {
            // A decaying, oscillating kernel as the truncated modes give (m/N), and kn (N/m).
            let mut res = [0.0f64; M];
            for (d, r) in res.iter_mut().enumerate().skip(1) {
                let decay = libm::exp(-(d as f64) * (0.1 + 0.05 * case as f64));
                *r = 1e-7 * decay * (libm::cos(0.9 * d as f64 + next()) + 0.3 * next());
            }
            let kn = 2.4e5;
            let floor = coupling_floor::<M>(&res, kn);
            let scale: f64 = res.iter().map(|r| kn * r.abs()).sum();
            let matrix = |idx: &[usize]| {
                let mut a = [[0.0f64; M]; M];
                for (i, &ei) in idx.iter().enumerate() {
                    for (j, &ej) in idx.iter().enumerate() {
                        a[i][j] = kn * res[ei.abs_diff(ej)];
                    }
                }
                a
            };
            let all: [usize; M] = core::array::from_fn(|i| i);
            let whole = jacobi_least_eigenvalue(matrix(&all), M);
            assert!(floor <= whole, "case {case}: floor {floor} above {whole}");
            assert!(
                whole - floor < 3e-9 * scale,
                "case {case}: floor {floor}, least {whole}"
            );
            for len in 2..M {
                for start in 0..=(M - len) {
                    let run: [usize; M] = core::array::from_fn(|i| (start + i).min(M - 1));
                    let least = jacobi_least_eigenvalue(matrix(&run[..len]), len);
                    assert!(floor <= least, "case {case}: run {start}+{len}");
                }
            }
            let scattered = [0, 2, 3, 7, 11, 12, 13, 19];
            let least = jacobi_least_eigenvalue(matrix(&scattered), scattered.len());
            assert!(floor <= least, "case {case}: scattered");
        }
        // No coupling: nothing negative.
        assert_eq!(coupling_floor::<M>(&[0.0f64; M], 2.4e5), 0.0);
    }

    /// The stiffest combination of the modes under the loaded elements, by power iteration,
    /// against the largest eigenvalue of the explicit matrix `M^−½·K_c·M^−½` by Jacobi
    /// rotations (the least eigenvalue of its negative): within the 1 % margin above it.
    /// And it is far above what any one mode carries, the bound the check used before.
    #[test]
    fn the_contact_stiffness_is_the_largest_eigenvalue_of_the_loaded_modes() {
        const N: usize = 8;
        const M: usize = 16;
        let c = Coefficients::<f64, N, M>::new(&crate::reduced::params::p235(), 10_000.0).unwrap();
        let kn = c.kn.to_f64();
        let loaded = Coefficients::<f64, N, M>::loaded_elements();
        // Coordinates: a_1..a_N, then b_1..b_N.
        let shape = |i: usize, j: usize| {
            if i < N { c.cs[i][j] } else { c.sn[i - N][j] }
        };
        let mut a = [[0.0f64; 2 * N]; 2 * N];
        for i in 0..2 * N {
            for l in 0..2 * N {
                let s: f64 = loaded.clone().map(|j| shape(i, j) * shape(l, j)).sum();
                let (mi, ml) = (c.inv_m[i % N], c.inv_m[l % N]);
                a[i][l] = -kn * s * libm::sqrt(mi * ml);
            }
        }
        let largest = -jacobi_least_eigenvalue(a, 2 * N);
        let found = c.contact_stiffness(kn);
        assert!(
            found >= largest && found <= largest * 1.011,
            "{found} against {largest}"
        );
        let one_mode = (0..N)
            .map(|k| loaded.len() as f64 * kn * c.inv_m[k])
            .fold(0.0, f64::max);
        eprintln!(
            "contact stiffness {found:.4e} (Jacobi {largest:.4e}), one mode at most {one_mode:.4e} (rad/s)^2"
        );
        assert!(largest > 3.0 * one_mode, "{largest} against {one_mode}");
        // The tread's shear along the modes' tangential shapes, the same way.
        let ks = c.ks.to_f64();
        let tangential = |i: usize, j: usize| {
            let k = i % N;
            if i < N {
                -c.sn[k][j] * c.inv_n[k]
            } else {
                c.cs[k][j] * c.inv_n[k]
            }
        };
        let mut t = [[0.0f64; 2 * N]; 2 * N];
        for i in 0..2 * N {
            for l in 0..2 * N {
                let s: f64 = loaded
                    .clone()
                    .map(|j| tangential(i, j) * tangential(l, j))
                    .sum();
                let (mi, ml) = (c.inv_m[i % N], c.inv_m[l % N]);
                t[i][l] = -ks * s * libm::sqrt(mi * ml);
            }
        }
        let largest_shear = -jacobi_least_eigenvalue(t, 2 * N);
        let found_shear = c.shear_stiffness(ks);
        eprintln!("shear stiffness {found_shear:.4e} (Jacobi {largest_shear:.4e}) (rad/s)^2");
        assert!(
            found_shear >= largest_shear && found_shear <= largest_shear * 1.011,
            "{found_shear} against {largest_shear}"
        );
        // Both together, as the stability check takes them: the largest eigenvalue of the sum,
        // below the sum of the two largest, and the radial part's share of it.
        let mut both = a;
        for i in 0..2 * N {
            for l in 0..2 * N {
                both[i][l] += t[i][l];
            }
        }
        let largest_both = -jacobi_least_eigenvalue(both, 2 * N);
        let (found_both, share) = c.stiffest_combination(kn, ks);
        eprintln!("both {found_both:.4e} (Jacobi {largest_both:.4e}), radial share {share:.3}");
        assert!(
            found_both >= largest_both && found_both <= largest_both * 1.011,
            "{found_both} against {largest_both}"
        );
        assert!(largest_both < largest + largest_shear && largest_both > largest);
        assert!(share > 0.5 && share < 1.0, "{share}");
    }
}
