//! `ringtire stability`: the reduced model's whole discrete system, linearised, and its
//! eigenvalues.
//!
//! The constructor checks stability mode by mode, with the contact's stiffest combination of
//! the modes and the lagged residual coupling bounded apart ([`ringtire::reduced::Coefficients`]).
//! This computes the coupled system's transition matrix itself: the f64 step linearised by
//! central differences over every real variable of its state (each mode's position and rate,
//! the torsion and its rate, and each element's tread shear, lagged load and length term;
//! rolling, also the elements' place along the belt and the free wheel's spin), and the
//! eigenvalues of that Jacobian by QR (nalgebra's Schur decomposition, after balancing), and
//! its spectral radius by Gelfand's formula `lim ‖Jᵏ‖^(1/k)`, which needs no eigenvalue
//! solver.
//!
//! - **Standing** (spin held at zero): one step about a settled state. With the tread
//!   sticking, each element in contact holds whatever shear the belt leaves it with, so each
//!   is a neutral direction (an eigenvalue at 1: dry friction's memory, not an instability);
//!   `Jᵏ` then converges to the projector `P` onto them, and the rest of the spectrum is that
//!   of `J − P`.
//! - **Rolling** (wheel free, flat road): the elements move on and are relabelled, so the map
//!   is taken over the steps after which they come back nearest to where they were, a whole
//!   number of spacings on. The steady motion repeats over those steps but for the elements'
//!   place, which drifts against its ripple: that direction's multiplier is a clock's, and is
//!   reported apart (identified by its eigenvector). That it does not grow the belt's motion
//!   is checked without linearising ([`shifted_place`]): a copy with the place shifted by a
//!   thousandth of a spacing, run beside the unshifted state for 10 s, must keep its forces
//!   within the unshifted run's ripple.

use crate::cli::StabilityArgs;
use crate::error::{Error, Result};
use crate::output::Out;
use crate::reduced_host::{coefficients, least_rate, params_from_tire, with_size};
use crate::tire_file::TireFile;
use crate::units::{self, Dimension};
use nalgebra::linalg::Schur;
use nalgebra::{Complex, DMatrix, DVector};
use ringtire::reduced::TireParams;
use ringtire::reduced::{Coefficients, Flags, FlatRoad, Input, Output, Spin, State};

/// The state's real variables (see the module's text), in a fixed order, each with the step by
/// which it is perturbed: about a millionth of its size here (m for positions, m/s for rates, N
/// for loads, rad/s for the spin). [`flatten`], [`unflatten`] and [`steps_of`] all read this
/// one list.
fn variables<const N: usize, const M: usize>(
    s: &mut State<f64, N, M>,
    rolling: bool,
) -> Vec<(&mut [f64], f64)> {
    let mut v: Vec<(&mut [f64], f64)> = vec![
        (&mut s.a, 1e-9),
        (&mut s.b, 1e-9),
        (&mut s.va, 1e-6),
        (&mut s.vb, 1e-6),
        (core::slice::from_mut(&mut s.theta), 1e-9),
        (core::slice::from_mut(&mut s.theta_rate), 1e-6),
        (&mut s.shear, 1e-9),
        (&mut s.load, 1e-4),
        (&mut s.length_term, 1e-9),
    ];
    if rolling {
        v.push((core::slice::from_mut(&mut s.grid_offset), 1e-9));
        v.push((core::slice::from_mut(&mut s.spin), 1e-6));
    }
    v
}

/// The state's variables ([`variables`]) as one vector.
fn flatten<const N: usize, const M: usize>(s: &State<f64, N, M>, rolling: bool) -> Vec<f64> {
    let mut s = *s;
    variables(&mut s, rolling)
        .into_iter()
        .flat_map(|(f, _)| f.to_vec())
        .collect()
}

/// The perturbation of each variable of [`flatten`], `scale` times [`variables`]' steps.
fn steps_of<const N: usize, const M: usize>(rolling: bool, scale: f64) -> Vec<f64> {
    let mut s = State::<f64, N, M>::rest();
    variables(&mut s, rolling)
        .into_iter()
        .flat_map(|(f, h)| std::iter::repeat_n(h * scale, f.len()))
        .collect()
}

/// `base` with the variables of [`flatten`] set from `x` (of the same length).
fn unflatten<const N: usize, const M: usize>(
    base: &State<f64, N, M>,
    x: &[f64],
    rolling: bool,
) -> State<f64, N, M> {
    let mut s = *base;
    let mut values = x.iter().copied();
    for (f, _) in variables(&mut s, rolling) {
        for (d, v) in f.iter_mut().zip(&mut values) {
            *d = v;
        }
    }
    s
}

/// `j` without the variables whose column or row is zero (elements out of contact, whose shear
/// and load the step clears; a length term the step does not read): each is an eigenvalue 0
/// (expanding `det(J − λI)` along that column or row gives `−λ` times the minor), so the rest of
/// the spectrum is the reduced matrix's. Removed until none is left.
fn without_null_variables(mut j: DMatrix<f64>) -> DMatrix<f64> {
    loop {
        let n = j.nrows();
        let null = (0..n)
            .find(|&i| j.column(i).iter().all(|&v| v == 0.0) || j.row(i).iter().all(|&v| v == 0.0));
        match null {
            Some(i) => j = j.remove_row(i).remove_column(i),
            None => return j,
        }
    }
}

/// `j` balanced (Parlett and Reinsch): a diagonal similarity by powers of 2 that brings each
/// variable's row and column to the same norm, which leaves the eigenvalues as they are and lets
/// the QR iteration converge on a matrix whose variables differ in scale.
fn balanced(mut j: DMatrix<f64>) -> DMatrix<f64> {
    let n = j.nrows();
    for _ in 0..100 {
        let mut changed = false;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&k| k != i).map(|k| j[(k, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&k| k != i).map(|k| j[(i, k)].abs()).sum();
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let (mut f, mut doublings) = (1.0, 0_i32);
            while c * f * f < r / 4.0 {
                f *= 2.0;
                doublings += 1;
            }
            while c * f * f > 4.0 * r {
                f /= 2.0;
                doublings -= 1;
            }
            if doublings != 0 {
                changed = true;
                for k in 0..n {
                    j[(k, i)] *= f;
                    j[(i, k)] /= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
    j
}

/// `j^(2^p)` by `p` squarings.
fn power(j: &DMatrix<f64>, p: u32) -> DMatrix<f64> {
    let mut a = j.clone();
    for _ in 0..p {
        a = &a * &a;
    }
    a
}

/// The spectral radius by Gelfand's formula at `k = 2^p`: with `B_0 = A`, `n_i = ‖B_i‖` and
/// `B_(i+1) = (B_i/n_i)²`, `ln ‖A^(2^p)‖ / 2^p = Σ ln n_i / 2^i + ln ‖B_p‖ / 2^p`, so nothing
/// overflows or underflows.
fn gelfand(a: &DMatrix<f64>, p: u32) -> f64 {
    let mut b = a.clone();
    let mut log_radius = 0.0;
    let mut weight = 1.0;
    for _ in 0..p {
        let n = b.norm();
        if n == 0.0 {
            return 0.0;
        }
        log_radius += n.ln() * weight;
        b /= n;
        b = &b * &b;
        weight *= 0.5;
    }
    (log_radius + b.norm().ln() * weight).exp()
}

/// The eigenvalues by QR, or `None` where the iteration does not converge. nalgebra's Schur
/// iteration can stall on the neutral cluster at 1 at one tolerance and converge at the next,
/// so it tries 1e-13 to 1e-10 (relative to the neighbouring diagonal), in turn.
fn eigenvalues(j: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    let b = balanced(j.clone());
    [1e-13, 1e-12, 1e-11, 1e-10].into_iter().find_map(|eps| {
        Schur::try_new(b.clone(), eps, 200_000)
            .map(|s| s.complex_eigenvalues().iter().copied().collect())
    })
}

/// The Jacobian of `map` at `x0`, by central differences with steps `h`, in the variables
/// scaled by `h` (a similarity, so the eigenvalues are the same): `J[r][i] = Δx_r / (2 h_r)`.
fn jacobian(
    x0: &[f64],
    h: &[f64],
    mut map: impl FnMut(&[f64]) -> Result<Vec<f64>>,
) -> Result<DMatrix<f64>> {
    let n = x0.len();
    let mut jac = DMatrix::<f64>::zeros(n, n);
    for i in 0..n {
        let (mut plus, mut minus) = (x0.to_vec(), x0.to_vec());
        plus[i] += h[i];
        minus[i] -= h[i];
        let (fp, fm) = (map(&plus)?, map(&minus)?);
        for r in 0..n {
            jac[(r, i)] = (fp[r] - fm[r]) / (2.0 * h[r]);
        }
    }
    Ok(jac)
}

/// The standing tire's linearised step.
#[derive(Clone, Debug)]
pub struct Standing {
    /// The vertical force, N.
    pub fz: f64,
    /// The elements in contact.
    pub in_contact: usize,
    /// The eigenvalues at 1 (within 1e-6; from the projector's trace where the QR did not
    /// converge): the sticking elements' shear.
    pub neutral: usize,
    /// The largest eigenvalue modulus.
    pub radius: f64,
    /// The largest modulus of the others (by QR where it converged, else by Gelfand).
    pub radius_rest: f64,
    /// The same by Gelfand's formula on `J − P`.
    pub radius_rest_gelfand: f64,
    /// `‖P² − P‖` for `P = J^(2^18)`: near 0 where the neutral directions are semisimple and
    /// everything else decays (the differences put the neutral eigenvalues within about 1e-10
    /// of 1, which over 262,144 steps moves them by about 3e-5).
    pub projector_change: f64,
    /// Whether the QR iteration converged.
    pub qr: bool,
    /// The largest modulus of the eigenvalues above a quarter of the rate (the stiff end,
    /// where a step too long for the contact shows); NaN without the QR.
    pub radius_upper_band: f64,
    /// The frequencies, Hz, of the eigenvalues between 40 and 100 Hz (without the QR, none).
    pub band_40_100_hz: Vec<f64>,
}

/// Settles the tire standing (spin held at zero) with the spindle `deflection` m below the
/// unloaded radius `r0` on a flat road of friction `friction`, for 2 s, and linearises one
/// step about that state, with perturbations `h_scale` times the default.
///
/// # Errors
/// The contact reaches the footprint window's edge, or the state does not settle.
pub fn standing<const N: usize, const M: usize>(
    c: &Coefficients<f64, N, M>,
    r0: f64,
    deflection: f64,
    friction: f64,
    h_scale: f64,
) -> Result<Standing> {
    let rate = 1.0 / c.dt();
    let input = Input {
        spindle_position: [0.0, r0 - deflection],
        spindle_velocity: [0.0; 2],
        spin: Spin::Speed(0.0),
        friction,
        road: &FlatRoad,
    };
    // The elements half a spacing on, so that no perturbation of the belt's spin moves them
    // across a relabelling (at an offset of 0 a backward one would).
    let mut s = State::<f64, N, M> {
        grid_offset: 0.5,
        ..State::rest()
    };
    let mut o = Output::default();
    for _ in 0..(2.0 * rate) as usize {
        o = ringtire::reduced::step(c, &mut s, &input);
    }
    if o.flags.has(Flags::WINDOW_EDGE) {
        return Err(Error::Model(format!(
            "stability: standing {:.1} mm deep, the contact reaches the footprint window's edge",
            deflection * 1e3
        )));
    }
    let h = steps_of::<N, M>(false, h_scale);
    let x0 = flatten(&s, false);
    let mut next = s;
    ringtire::reduced::step(c, &mut next, &input);
    let drift = flatten(&next, false)
        .iter()
        .zip(&x0)
        .zip(&h)
        .map(|((a, b), h)| (a - b).abs() / h)
        .fold(0.0, f64::max);
    if drift >= 1.0 {
        return Err(Error::Model(format!(
            "stability: standing {:.1} mm deep, the state has not settled after 2 s (a step moves it by {drift:.1} perturbations)",
            deflection * 1e3
        )));
    }
    let jac = jacobian(&x0, &h, |x| {
        let mut t = unflatten(&s, x, false);
        ringtire::reduced::step(c, &mut t, &input);
        Ok(flatten(&t, false))
    })?;
    let jac = without_null_variables(jac);
    let projector = power(&jac, 18);
    let radius_rest_gelfand = gelfand(&(&jac - &projector), 40);
    let mut l = Standing {
        fz: o.fz,
        in_contact: s.load.iter().filter(|&&f| f != 0.0).count(),
        neutral: projector.trace().round().max(0.0) as usize,
        radius: radius_rest_gelfand.max(if projector.norm() > 0.5 { 1.0 } else { 0.0 }),
        radius_rest: radius_rest_gelfand,
        radius_rest_gelfand,
        projector_change: (&projector * &projector - &projector).norm(),
        qr: false,
        radius_upper_band: f64::NAN,
        band_40_100_hz: Vec::new(),
    };
    let Some(eig) = eigenvalues(&jac) else {
        return Ok(l);
    };
    (
        l.qr,
        l.neutral,
        l.radius,
        l.radius_rest,
        l.radius_upper_band,
    ) = (true, 0, 0.0, 0.0, 0.0);
    for e in &eig {
        let m = e.norm();
        let f = e.arg().abs() * rate / (2.0 * std::f64::consts::PI);
        l.radius = l.radius.max(m);
        if (e - 1.0).norm() < 1e-6 {
            l.neutral += 1;
        } else {
            l.radius_rest = l.radius_rest.max(m);
        }
        if f > rate / 4.0 {
            l.radius_upper_band = l.radius_upper_band.max(m);
        }
        if (40.0..100.0).contains(&f) && e.im > 0.0 {
            l.band_40_100_hz.push(f);
        }
    }
    l.band_40_100_hz.sort_by(f64::total_cmp);
    Ok(l)
}

/// The input of the free wheel rolling at `kmh` on a flat road of friction `friction`, the
/// spindle `deflection` m below `r0`, and the state after 2 s of it from a start at the
/// rolling spin, with the last step's output.
fn settled_rolling<const N: usize, const M: usize>(
    c: &Coefficients<f64, N, M>,
    r0: f64,
    deflection: f64,
    friction: f64,
    kmh: f64,
) -> (State<f64, N, M>, Output<f64>, Input<'static, f64, FlatRoad>) {
    let v = kmh / 3.6;
    let input = |spin| Input {
        spindle_position: [0.0, r0 - deflection],
        spindle_velocity: [v, 0.0],
        spin,
        friction,
        road: &FlatRoad,
    };
    let free = input(Spin::Torque(0.0));
    let mut s = State::<f64, N, M>::rest();
    let mut o = ringtire::reduced::step(c, &mut s, &input(Spin::Speed(v / (r0 - deflection))));
    let rate = 1.0 / c.dt();
    for _ in 0..(2.0 * rate) as usize {
        o = ringtire::reduced::step(c, &mut s, &free);
    }
    (s, o, free)
}

/// The rolling tire's multipliers.
#[derive(Clone, Debug)]
pub struct Rolling {
    /// The vertical force, N.
    pub fz: f64,
    /// The steps of the map.
    pub steps: usize,
    /// How far the elements end from where they started, in spacings.
    pub miss: f64,
    /// The multiplier of largest modulus.
    pub largest: f64,
    /// Its eigenvector's share on the elements' place (in the scaled variables): near 1 where
    /// it is the phase's.
    pub largest_phase_share: f64,
    /// The largest modulus of the others.
    pub rest: f64,
}

/// Rolls the tire free at `kmh` on a flat road of friction `friction`, the spindle `deflection` m below `r0`, for 2 s,
/// and linearises the map over the steps (at most 200) after which the elements come back
/// nearest to where they were.
///
/// # Errors
/// A perturbation moves a relabelling (the map is then not smooth there), or the QR iteration
/// does not converge.
pub fn rolling<const N: usize, const M: usize>(
    c: &Coefficients<f64, N, M>,
    r0: f64,
    deflection: f64,
    friction: f64,
    kmh: f64,
) -> Result<Rolling> {
    let (s, o, free) = settled_rolling(c, r0, deflection, friction, kmh);
    let mut t = s;
    let (mut k, mut miss) = (0, f64::INFINITY);
    for i in 1..=200 {
        ringtire::reduced::step(c, &mut t, &free);
        let d = (t.grid_offset - s.grid_offset).abs();
        let d = d.min(1.0 - d);
        if d < miss {
            (k, miss) = (i, d);
        }
    }
    let run = |x: &[f64]| {
        let mut t = unflatten(&s, x, true);
        for _ in 0..k {
            ringtire::reduced::step(c, &mut t, &free);
        }
        t
    };
    let x0 = flatten(&s, true);
    let end = run(&x0).grid_offset;
    let h = steps_of::<N, M>(true, 1.0);
    let jac = jacobian(&x0, &h, |x| {
        let t = run(x);
        if (t.grid_offset - end).abs() > 1e-3 {
            return Err(Error::Model(format!(
                "stability: rolling at {kmh} km/h, a perturbation moved a relabelling of the elements"
            )));
        }
        Ok(flatten(&t, true))
    })?;
    let n = x0.len();
    let eig = eigenvalues(&jac).ok_or_else(|| {
        Error::Model(format!(
            "stability: rolling at {kmh} km/h, the QR iteration did not converge"
        ))
    })?;
    let Some(top) = eig
        .iter()
        .copied()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
    else {
        return Err(Error::Model("stability: no eigenvalues".into()));
    };
    // Its eigenvector by inverse iteration.
    let shifted =
        jac.map(Complex::from) - DMatrix::<Complex<f64>>::identity(n, n) * (top * (1.0 + 1e-9));
    let lu = shifted.lu();
    let mut vec = DVector::from_element(n, Complex::from(1.0));
    for _ in 0..8 {
        let Some(next) = lu.solve(&vec) else { break };
        let norm = next.norm();
        vec = next / Complex::from(norm);
    }
    let rest = eig
        .iter()
        .filter(|e| (**e - top).norm() > 1e-9)
        .map(|e| e.norm())
        .fold(0.0, f64::max);
    Ok(Rolling {
        fz: o.fz,
        steps: k,
        miss,
        largest: top.norm(),
        largest_phase_share: vec[n - 2].norm(),
        rest,
    })
}

/// The shift of the elements' place that `ringtire stability` gives [`shifted_place`], in
/// element spacings.
pub const PLACE_SHIFT: f64 = 1e-3;
/// How long [`shifted_place`] follows the two runs, s, and the span at its end over which it
/// compares their forces, s.
pub const SHIFT_RUN_S: f64 = 10.0;
/// See [`SHIFT_RUN_S`].
pub const SHIFT_COMPARED_S: f64 = 8.0;

/// Two runs of the same steady rolling, one with the elements' place shifted
/// (see [`shifted_place`]). Forces in N, places in element spacings.
#[derive(Clone, Debug)]
pub struct ShiftedPlace {
    /// The unshifted run's least and largest Fz over the compared span.
    pub fz_range: [f64; 2],
    /// The same for Fx.
    pub fx_range: [f64; 2],
    /// The shifted run's least and largest Fz over the compared span.
    pub fz_range_shifted: [f64; 2],
    /// The same for Fx.
    pub fx_range_shifted: [f64; 2],
    /// The largest difference between the two runs' Fz, and Fx, over the compared span.
    pub largest_difference: [f64; 2],
    /// The largest difference between the two runs' places, over the whole run.
    pub largest_place_difference: f64,
    /// The steps, over the whole of both runs, flagged `STATE_RESET` or `BAD_INPUT`.
    pub flagged_steps: usize,
}

impl ShiftedPlace {
    /// Whether the shifted run stays within the unshifted run's ripple: its Fz and Fx over the
    /// compared span within the other's range, widened at each end by a tenth of that range and
    /// 1 N, and no step flagged. A multiplier above 1 that grew the belt's motion would carry
    /// it out of that range; the phase of a ripple that only wanders does not.
    #[must_use]
    pub fn within_ripple(&self) -> bool {
        let inside = |r: [f64; 2], s: [f64; 2]| {
            let margin = 0.1 * (r[1] - r[0]) + 1.0;
            s[0] >= r[0] - margin && s[1] <= r[1] + margin
        };
        self.flagged_steps == 0
            && inside(self.fz_range, self.fz_range_shifted)
            && inside(self.fx_range, self.fx_range_shifted)
    }
}

/// The rolling multiplier of the elements' place, checked without linearising: settles as
/// [`rolling`] does, then runs that state and a copy with the elements' place shifted by
/// `shift` spacings (`0 < |shift| < 0.5`; taken the other way where it would pass a whole
/// spacing) side by side for [`SHIFT_RUN_S`], and compares their forces over
/// the last [`SHIFT_COMPARED_S`]. Steps flagged `STATE_RESET` or `BAD_INPUT` are counted.
#[must_use]
pub fn shifted_place<const N: usize, const M: usize>(
    c: &Coefficients<f64, N, M>,
    r0: f64,
    deflection: f64,
    friction: f64,
    kmh: f64,
    shift: f64,
) -> ShiftedPlace {
    let rate = 1.0 / c.dt();
    let (mut s, _, free) = settled_rolling(c, r0, deflection, friction, kmh);
    let mut t = s;
    let shifted = s.grid_offset + shift;
    t.grid_offset = if (0.0..1.0).contains(&shifted) {
        shifted
    } else {
        s.grid_offset - shift
    };
    let steps = (SHIFT_RUN_S * rate) as usize;
    let compared_from = steps - (SHIFT_COMPARED_S * rate) as usize;
    let widen = |r: &mut [f64; 2], x: f64| *r = [r[0].min(x), r[1].max(x)];
    let empty = [f64::INFINITY, f64::NEG_INFINITY];
    let mut d = ShiftedPlace {
        fz_range: empty,
        fx_range: empty,
        fz_range_shifted: empty,
        fx_range_shifted: empty,
        largest_difference: [0.0; 2],
        largest_place_difference: 0.0,
        flagged_steps: 0,
    };
    let bad = |o: &Output<f64>| o.flags.has(Flags::STATE_RESET) || o.flags.has(Flags::BAD_INPUT);
    for i in 0..steps {
        let a = ringtire::reduced::step(c, &mut s, &free);
        let b = ringtire::reduced::step(c, &mut t, &free);
        d.flagged_steps += usize::from(bad(&a)) + usize::from(bad(&b));
        // The places are taken modulo a spacing (the elements are relabelled); the runs stay
        // far closer than half a spacing apart.
        let place = (t.grid_offset - s.grid_offset + 0.5).rem_euclid(1.0) - 0.5;
        d.largest_place_difference = d.largest_place_difference.max(place.abs());
        if i >= compared_from {
            widen(&mut d.fz_range, a.fz);
            widen(&mut d.fx_range, a.fx);
            widen(&mut d.fz_range_shifted, b.fz);
            widen(&mut d.fx_range_shifted, b.fx);
            d.largest_difference[0] = d.largest_difference[0].max((a.fz - b.fz).abs());
            d.largest_difference[1] = d.largest_difference[1].max((a.fx - b.fx).abs());
        }
    }
    d
}

/// What `run` needs of the tire besides its reduced-model parameters.
struct Setup {
    p: TireParams,
    name: String,
    r0: f64,
    max_deflection: f64,
    friction: f64,
}

/// Runs `ringtire stability`.
///
/// # Errors
/// Bad options, the tire file, the constructor's refusal, a linearisation that cannot be made;
/// [`Error::Rejected`] (after the report) where an eigenvalue other than the neutral ones lies
/// on or outside the unit circle, or a run with the elements' place shifted leaves the
/// unshifted run's ripple ([`shifted_place`]).
pub fn run(args: &StabilityArgs) -> Result<()> {
    let out = Out { json: args.json };
    if let Some(r) = args.rate_hz
        && !(r.is_finite() && (1_000.0..=50_000.0).contains(&r))
    {
        return Err(Error::option("--rate-hz", "must be in 1000..=50000"));
    }
    let tire = TireFile::load_or_default(args.tire.as_deref())?;
    let full = crate::full::FullParams::from_tire(&tire, crate::full::params::DEFAULT_SEGMENTS)?;
    let setup = Setup {
        p: params_from_tire(&tire)?,
        name: tire.name.clone(),
        r0: full.unloaded_radius,
        max_deflection: full.tread_thickness + full.sidewall_height(),
        friction: full.friction_static,
    };
    let mut deflections = Vec::new();
    for d in &args.deflection {
        let v = units::parse_or_si(d, Dimension::Length)
            .map_err(|e| Error::option("--deflection", e))?;
        if !(v > 0.0 && v < setup.max_deflection) {
            return Err(Error::option(
                "--deflection",
                format!(
                    "{d}: must be above 0 and below the tread and sidewall's {:.1} mm",
                    setup.max_deflection * 1e3
                ),
            ));
        }
        deflections.push(v);
    }
    if deflections.is_empty() {
        return Err(Error::option("--deflection", "give at least one"));
    }
    if let Some(v) = args
        .speeds_kmh
        .iter()
        .find(|v| !(v.is_finite() && **v > 0.0 && **v <= 300.0))
    {
        return Err(Error::option(
            "--speeds-kmh",
            format!("{v}: must be above 0 and at most 300"),
        ));
    }
    with_size!(
        (args.modes, args.elements),
        report(args, &out, &setup, &deflections)
    )
}

fn report<const N: usize, const M: usize>(
    args: &StabilityArgs,
    out: &Out,
    t: &Setup,
    deflections: &[f64],
) -> Result<()> {
    let rate = match args.rate_hz {
        Some(r) => r,
        None => least_rate::<N, M>(&t.p).ok_or_else(|| {
            Error::Model(format!(
                "reduced model: this tire at N = {N}, M = {M} is refused at every supported rate"
            ))
        })?,
    };
    let c = coefficients::<N, M>(&t.p, rate)?;
    out.human(&format!(
        "stability: {} at N = {N}, M = {M}, {rate} Hz{}: the step linearised by central differences, eigenvalues by QR and Gelfand's formula",
        t.name,
        if args.rate_hz.is_none() { " (the least rate accepted)" } else { "" }
    ));
    let mut unstable = Vec::new();
    let mut standing_json = Vec::new();
    for &d in deflections {
        for friction in [t.friction, 0.0] {
            let l = standing(&c, t.r0, d, friction, 1.0)?;
            out.human(&format!(
                "  standing {:.1} mm deep ({:.0} N, {} elements in contact), friction {friction}: {} eigenvalues at 1 (sticking elements), the rest within 1 - {:.2e}{}{}",
                d * 1e3,
                l.fz,
                l.in_contact,
                l.neutral,
                1.0 - l.radius_rest,
                if l.radius_upper_band.is_finite() {
                    format!(", above {:.0} Hz at most {:.3}", rate / 4.0, l.radius_upper_band)
                } else {
                    String::new()
                },
                if l.qr { "" } else { " (by Gelfand's formula; the QR did not converge)" },
            ));
            if l.radius_rest >= 1.0 {
                unstable.push(format!(
                    "standing {:.1} mm deep, friction {friction}",
                    d * 1e3
                ));
            }
            standing_json.push(serde_json::json!({
                "deflection_m": d,
                "friction": friction,
                "fz_n": l.fz,
                "elements_in_contact": l.in_contact,
                "neutral": l.neutral,
                "radius": l.radius,
                "radius_rest": l.radius_rest,
                "radius_rest_gelfand": l.radius_rest_gelfand,
                "radius_above_quarter_rate": if l.radius_upper_band.is_finite() { Some(l.radius_upper_band) } else { None },
                "qr_converged": l.qr,
                "frequencies_40_100_hz": l.band_40_100_hz,
            }));
        }
    }
    let mut rolling_json = Vec::new();
    let d = deflections[0];
    for &kmh in &args.speeds_kmh {
        let r = rolling(&c, t.r0, d, t.friction, kmh)?;
        out.human(&format!(
            "  rolling at {kmh} km/h, {:.1} mm deep ({:.0} N), over {} steps (the elements {:.1e} of a spacing from where they were): the largest multiplier {:.4} ({:.4} of its eigenvector the elements' place), the rest within 1 - {:.2e}",
            d * 1e3,
            r.fz,
            r.steps,
            r.miss,
            r.largest,
            r.largest_phase_share,
            1.0 - r.rest
        ));
        if r.rest >= 1.0 || (r.largest >= 1.0 && r.largest_phase_share < 0.99) {
            unstable.push(format!("rolling at {kmh} km/h"));
        }
        let sp = shifted_place(&c, t.r0, d, t.friction, kmh, PLACE_SHIFT);
        out.human(&format!(
            "    the same with the elements' place shifted by {PLACE_SHIFT:e} spacings, {SHIFT_RUN_S} s on: Fz {:.1} to {:.1} N and Fx {:.1} to {:.1} N over the last {SHIFT_COMPARED_S} s (unshifted: {:.1} to {:.1} and {:.1} to {:.1}), at most {:.2} / {:.2} N apart, places at most {:.1e} spacings apart; {}",
            sp.fz_range_shifted[0],
            sp.fz_range_shifted[1],
            sp.fx_range_shifted[0],
            sp.fx_range_shifted[1],
            sp.fz_range[0],
            sp.fz_range[1],
            sp.fx_range[0],
            sp.fx_range[1],
            sp.largest_difference[0],
            sp.largest_difference[1],
            sp.largest_place_difference,
            if sp.within_ripple() {
                "within the ripple"
            } else {
                "NOT within the ripple"
            }
        ));
        if !sp.within_ripple() {
            unstable.push(format!(
                "rolling at {kmh} km/h, the shifted place leaves the ripple"
            ));
        }
        rolling_json.push(serde_json::json!({
            "speed_kmh": kmh,
            "deflection_m": d,
            "fz_n": r.fz,
            "steps": r.steps,
            "miss_spacings": r.miss,
            "largest": r.largest,
            "largest_phase_share": r.largest_phase_share,
            "rest": r.rest,
            "shifted_place": {
                "shift_spacings": PLACE_SHIFT,
                "run_s": SHIFT_RUN_S,
                "compared_s": SHIFT_COMPARED_S,
                "fz_range_n": sp.fz_range,
                "fx_range_n": sp.fx_range,
                "fz_range_shifted_n": sp.fz_range_shifted,
                "fx_range_shifted_n": sp.fx_range_shifted,
                "largest_difference_fz_fx_n": sp.largest_difference,
                "largest_place_difference_spacings": sp.largest_place_difference,
                "flagged_steps": sp.flagged_steps,
                "within_ripple": sp.within_ripple(),
            },
        }));
    }
    out.json(&serde_json::json!({
        "tire": t.name,
        "modes": N,
        "elements": M,
        "rate_hz": rate,
        "least_rate": args.rate_hz.is_none(),
        "standing": standing_json,
        "rolling": rolling_json,
        "stable": unstable.is_empty(),
    }));
    if unstable.is_empty() {
        Ok(())
    } else {
        Err(Error::Rejected(format!(
            "stability: an eigenvalue lies on or outside the unit circle, or a shifted place leaves the ripple: {}",
            unstable.join("; ")
        )))
    }
}
