//! Linearised eigenanalysis of the full model: fixed spindle, rim held, unloaded.
//!
//! The stiffness matrix `K = −∂F/∂x` and damping matrix `C = −∂F/∂v` of the node forces are
//! built by central differences of the model's own force routine about the reference state,
//! so they are exactly the linearisation of what the integrator steps. The undamped modes
//! solve `K·φ = ω²·M·φ` (M diagonal, symmetric standard form); each mode's damping ratio is
//! `φᵀCφ/(2ω·φᵀMφ)`. A mode's wave number is the dominant circumferential harmonic of its
//! radial and tangential displacement; for each n ≥ 1 the lowest mode is the inextensible
//! ring mode of Eq. 3, and at n = 0 the mode that is mostly tangential is the torsion mode.

use super::model::{FullModel, State};
use nalgebra::{DMatrix, DVector, SymmetricEigen};

/// Relative size of the finite-difference perturbation, times the belt radius.
const FD_REL: f64 = 1e-7;

/// What kind of ring mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModeKind {
    /// Rigid belt rotation against the sidewall (n = 0, tangential).
    Torsion,
    /// Uniform breathing (n = 0, radial): the belt's extension.
    Breathing,
    /// The inextensible bending mode of wave number n >= 1 (n = 1: translation).
    Bending,
    /// The extensional mode of wave number n >= 1.
    Extensional,
}

/// One identified mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearMode {
    /// Circumferential wave number.
    pub wave_number: usize,
    /// Kind.
    pub kind: ModeKind,
    /// Undamped natural frequency, Hz.
    pub frequency_hz: f64,
    /// Modal damping ratio.
    pub damping_ratio: f64,
}

fn forces(model: &mut FullModel, s: &State) -> Vec<f64> {
    forces_and_fz(model, s).0
}

/// `K·v` by central differences of the node forces about `s` (velocities zero).
fn k_apply(model: &mut FullModel, s: &State, v: &[f64]) -> Vec<f64> {
    let h = FD_REL * model.params.belt_radius;
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-300);
    let mut sp = s.clone();
    let mut sm = s.clone();
    for (i, p) in sp.pos.iter_mut().enumerate() {
        p[0] += h * v[2 * i] / norm;
        p[1] += h * v[2 * i + 1] / norm;
    }
    for (i, p) in sm.pos.iter_mut().enumerate() {
        p[0] -= h * v[2 * i] / norm;
        p[1] -= h * v[2 * i + 1] / norm;
    }
    let fp = forces(model, &sp);
    let fm = forces(model, &sm);
    fp.iter()
        .zip(&fm)
        .map(|(a, b)| -(a - b) / (2.0 * h) * norm)
        .collect()
}

/// The largest eigenvalue of `M⁻¹K` (rad²/s²) about `s` by power iteration.
pub fn max_eigenvalue(model: &mut FullModel, s: &State, iterations: usize) -> f64 {
    let n = 2 * s.pos.len();
    // Start from the highest spatial harmonic, where the largest eigenvalue lives.
    let mut v: Vec<f64> = (0..n)
        .map(|i| if (i / 2) % 2 == 0 { 1.0 } else { -1.0 } * if i % 2 == 0 { 1.0 } else { 0.7 })
        .collect();
    let m = model.d.m;
    let mut lam = 0.0;
    for _ in 0..iterations {
        let kv = k_apply(model, s, &v);
        let num: f64 = v.iter().zip(&kv).map(|(a, b)| a * b).sum();
        let den: f64 = v.iter().map(|a| a * a).sum::<f64>() * m;
        lam = num / den;
        let norm = kv.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm.is_nan() || norm <= 0.0 {
            break;
        }
        v = kv.iter().map(|x| x / norm).collect();
    }
    lam.max(0.0)
}

/// Stiffness and damping matrices about the reference state (rim held, spindle fixed).
#[must_use]
pub fn matrices(model: &mut FullModel) -> (DMatrix<f64>, DMatrix<f64>) {
    let s0 = model.initial_state([0.0, 0.0], [0.0, 0.0], 0.0);
    let n = 2 * s0.pos.len();
    let k = linearise_about(model, &s0).k;
    let mut c = DMatrix::zeros(n, n);
    let hv = 1e-4;
    for j in 0..n {
        let (node, comp) = (j / 2, j % 2);
        let mut vp = s0.clone();
        let mut vm = s0.clone();
        vp.vel[node][comp] += hv;
        vm.vel[node][comp] -= hv;
        let gp = forces(model, &vp);
        let gm = forces(model, &vm);
        for i in 0..n {
            c[(i, j)] = -(gp[i] - gm[i]) / (2.0 * hv);
        }
    }
    let ks = (&k + k.transpose()) * 0.5;
    let cs = (&c + c.transpose()) * 0.5;
    (ks, cs)
}

/// All modes of the linearised model, classified, in ascending frequency.
#[must_use]
pub fn modes(model: &mut FullModel) -> Vec<LinearMode> {
    let (k, c) = matrices(model);
    let m = model.d.m;
    let n_nodes = model.d.n;
    let eig = SymmetricEigen::new(&k / m);
    let dir = model.d.dir.clone();
    let mut out = Vec::with_capacity(eig.eigenvalues.len());
    for (idx, &lam) in eig.eigenvalues.iter().enumerate() {
        let phi: DVector<f64> = eig.eigenvectors.column(idx).into_owned();
        let w = lam.max(0.0).sqrt();
        let num = (phi.transpose() * &c * &phi)[(0, 0)];
        let den = m * phi.norm_squared();
        let zeta = if w > 0.0 { num / (2.0 * w * den) } else { 0.0 };
        // Radial and tangential displacement of each node.
        let mut ur = vec![0.0; n_nodes];
        let mut ut = vec![0.0; n_nodes];
        for i in 0..n_nodes {
            let e = dir[i];
            let d = [phi[2 * i], phi[2 * i + 1]];
            ur[i] = d[0] * e[0] + d[1] * e[1];
            ut[i] = d[0] * e[1] - d[1] * e[0];
        }
        let mut best = (0usize, -1.0_f64, 0.0_f64, 0.0_f64);
        for h in 0..=n_nodes / 2 {
            let (mut rc, mut rs, mut tc, mut ts) = (0.0, 0.0, 0.0, 0.0);
            for i in 0..n_nodes {
                let psi = std::f64::consts::TAU * (h * i) as f64 / n_nodes as f64;
                let (sn, cs) = psi.sin_cos();
                rc += ur[i] * cs;
                rs += ur[i] * sn;
                tc += ut[i] * cs;
                ts += ut[i] * sn;
            }
            let radial = rc * rc + rs * rs;
            let tangential = tc * tc + ts * ts;
            let a = radial + tangential;
            if a > best.1 {
                best = (h, a, radial, tangential);
            }
        }
        let (wave, _, radial, tangential) = best;
        // Inextensible modes move mostly radially (|u_t| = |u_r|/n), extensional ones mostly
        // tangentially; at n = 1 the two are alike and the lower one is the bending mode.
        let kind = match wave {
            0 if tangential > radial => ModeKind::Torsion,
            0 => ModeKind::Breathing,
            1 => ModeKind::Bending,
            _ if tangential <= radial => ModeKind::Bending,
            _ => ModeKind::Extensional,
        };
        out.push(LinearMode {
            wave_number: wave,
            kind,
            frequency_hz: ringtire::rad_s_to_hz(w),
            damping_ratio: zeta,
        });
    }
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    out
}

/// The ring modes: torsion, then the lowest (inextensible) mode of each wave number
/// `1..=max_wave_number`. `None` where no mode of that wave number was found.
#[must_use]
pub fn ring_modes(all: &[LinearMode], max_wave_number: usize) -> Vec<Option<LinearMode>> {
    let mut v = vec![all.iter().copied().find(|m| m.kind == ModeKind::Torsion)];
    for n in 1..=max_wave_number {
        v.push(
            all.iter()
                .copied()
                .find(|m| m.wave_number == n && m.kind == ModeKind::Bending),
        );
    }
    v
}

/// The full model linearised about a state `s` that need not be the reference: a loaded
/// equilibrium, say, with its flattened footprint. From the structural node forces `F` (belt,
/// inflation, sidewall; no contact) by central differences, with the rim at `s.center`:
/// `k = −∂F/∂x` (N/m, node-major `[x₀, z₀, x₁, …]`, not symmetrised: about a loaded state
/// the follower pressure makes it slightly unsymmetric), `g = ∂F/∂z_c` (the node forces per
/// metre of the rim's height, N/m), `a = ∂Fz/∂x` and `b = ∂Fz/∂z_c` for the force the tire
/// puts on the wheel, N/m. The spin angle is held.
#[derive(Clone, Debug)]
pub struct Linearised {
    /// Stiffness, N/m.
    pub k: DMatrix<f64>,
    /// Node forces per unit rim height, N/m.
    pub g: DVector<f64>,
    /// Wheel Fz per unit node displacement, N/m.
    pub a: DVector<f64>,
    /// Wheel Fz per unit rim height, N/m.
    pub b: f64,
    /// Node mass, kg.
    pub mass: f64,
}

/// Node forces and the wheel's Fz at `s`, node forces flattened.
fn forces_and_fz(model: &mut FullModel, s: &State) -> (Vec<f64>, f64) {
    let (f, fw, _) = model.structural_forces(s);
    (f.iter().flat_map(|v| [v[0], v[1]]).collect(), fw[1])
}

/// [`Linearised`] about `s`.
#[must_use]
pub fn linearise_about(model: &mut FullModel, s: &State) -> Linearised {
    let n = 2 * s.pos.len();
    let h = FD_REL * model.params.belt_radius;
    let mut k = DMatrix::zeros(n, n);
    let mut a = DVector::zeros(n);
    for j in 0..n {
        let (mut sp, mut sm) = (s.clone(), s.clone());
        sp.pos[j / 2][j % 2] += h;
        sm.pos[j / 2][j % 2] -= h;
        let ((fp, wp), (fm, wm)) = (forces_and_fz(model, &sp), forces_and_fz(model, &sm));
        for i in 0..n {
            k[(i, j)] = -(fp[i] - fm[i]) / (2.0 * h);
        }
        a[j] = (wp - wm) / (2.0 * h);
    }
    let (mut sp, mut sm) = (s.clone(), s.clone());
    sp.center[1] += h;
    sm.center[1] -= h;
    let ((fp, wp), (fm, wm)) = (forces_and_fz(model, &sp), forces_and_fz(model, &sm));
    let g = DVector::from_iterator(n, fp.iter().zip(&fm).map(|(p, q)| (p - q) / (2.0 * h)));
    Linearised {
        k,
        g,
        a,
        b: (wp - wm) / (2.0 * h),
        mass: model.d.m,
    }
}

/// The lowest `count` modes of the symmetric part of `k` over the node mass `mass` (kg), as
/// columns (unit vectors), and the highest one's frequency, Hz: the basis of a modal model of
/// a linearisation ([`Linearised::k`]), as the reduced model's ring modes are of the ring.
///
/// # Panics
/// If `count` exceeds `k`'s size.
#[must_use]
pub fn lowest_modes(k: &DMatrix<f64>, mass: f64, count: usize) -> (DMatrix<f64>, f64) {
    let e = SymmetricEigen::new((k + k.transpose()) * (0.5 / mass));
    let mut order: Vec<usize> = (0..e.eigenvalues.len()).collect();
    order.sort_by(|&a, &b| e.eigenvalues[a].total_cmp(&e.eigenvalues[b]));
    let cols: Vec<DVector<f64>> = order[..count]
        .iter()
        .map(|&i| e.eigenvectors.column(i).into_owned())
        .collect();
    let top = e.eigenvalues[order[count - 1]].max(0.0).sqrt() / std::f64::consts::TAU;
    (DMatrix::from_columns(&cols), top)
}

/// The belt chain's axial part `Σ EA/l0·t·tᵀ` and tension part `Σ (T/l)(I − t·tᵀ)` of the
/// stiffness at `s` (N/m, node-major), over the segments `keep` selects (segment `j` joins
/// nodes `j` and `j + 1`).
#[must_use]
pub fn chain_terms(m: &FullModel, s: &State, keep: &dyn Fn(usize) -> bool) -> [DMatrix<f64>; 2] {
    let nn = s.pos.len();
    let mut out = [
        DMatrix::zeros(2 * nn, 2 * nn),
        DMatrix::zeros(2 * nn, 2 * nn),
    ];
    for j in (0..nn).filter(|&j| keep(j)) {
        let jn = (j + 1) % nn;
        let d = [s.pos[jn][0] - s.pos[j][0], s.pos[jn][1] - s.pos[j][1]];
        let l = d[0].hypot(d[1]);
        let t = [d[0] / l, d[1] / l];
        let tension = m.d.ka * (l - m.d.l0);
        for (p, q) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            let tt = t[p] * t[q];
            let eye = if p == q { 1.0 } else { 0.0 };
            for (mat, v) in out.iter_mut().zip([m.d.ka * tt, tension / l * (eye - tt)]) {
                mat[(2 * j + p, 2 * j + q)] += v;
                mat[(2 * jn + p, 2 * jn + q)] += v;
                mat[(2 * j + p, 2 * jn + q)] -= v;
                mat[(2 * jn + p, 2 * j + q)] -= v;
            }
        }
    }
    out
}

/// The node displacements of a model with flexibility `h` (m/N, node-major) under the node
/// forces `load`, with the nodes `contact` held to the road by vertical springs `k_node`
/// (N/m): `u = h·(load + S·f)`, `f = −k_node·Sᵀu`, solved on the contact nodes.
///
/// # Panics
/// If the condensed system on the contact nodes is singular.
#[must_use]
pub fn on_contact_springs(
    h: &DMatrix<f64>,
    load: &DVector<f64>,
    contact: &[usize],
    k_node: f64,
) -> DVector<f64> {
    let z: Vec<usize> = contact.iter().map(|&i| 2 * i + 1).collect();
    let hl = h * load;
    let mut a = DMatrix::<f64>::identity(z.len(), z.len());
    let mut rhs = DVector::<f64>::zeros(z.len());
    for (p, &ip) in z.iter().enumerate() {
        rhs[p] = hl[ip];
        for (q, &iq) in z.iter().enumerate() {
            a[(p, q)] += k_node * h[(ip, iq)];
        }
    }
    #[allow(clippy::expect_used)] // documented panic: a host-side analysis helper
    let uc = a
        .lu()
        .solve(&rhs)
        .expect("the contact springs' system is singular");
    let mut force = load.clone();
    for (p, &ip) in z.iter().enumerate() {
        force[ip] -= k_node * uc[p];
    }
    h * force
}

/// A unit downward force on every node (node-major, `n` values), the load the belt's own
/// vertical vibration puts on it with the rim held.
#[must_use]
pub fn uniform_down(n: usize) -> DVector<f64> {
    DVector::from_iterator(n, (0..n).map(|i| if i % 2 == 1 { -1.0 } else { 0.0 }))
}

/// `k` with a vertical spring `k_node` (N/m) from each node of `contact` to the road (the
/// tread, linearised, as [`flat_contact_springs`] gives it).
#[must_use]
pub fn with_contact_springs(k: &DMatrix<f64>, contact: &[usize], k_node: f64) -> DMatrix<f64> {
    let mut am = k.clone();
    for &i in contact {
        am[(2 * i + 1, 2 * i + 1)] += k_node;
    }
    am
}

/// Shares of their mean, in order: `loads` divided by their mean.
#[must_use]
pub fn shares(loads: &[f64]) -> Vec<f64> {
    let mean = loads.iter().sum::<f64>() / loads.len() as f64;
    loads.iter().map(|x| x / mean).collect()
}

/// The vertical displacements `u` (node-major) of the nodes `contact`, as [`shares`]: with the
/// nodes on equal tread springs, the shares of their tread loads.
#[must_use]
pub fn contact_shares(u: &DVector<f64>, contact: &[usize]) -> Vec<f64> {
    shares(&contact.iter().map(|&i| u[2 * i + 1]).collect::<Vec<_>>())
}

impl Linearised {
    /// The undamped harmonic response to the rim moving down by a unit amplitude at `f_hz`,
    /// with the nodes `contact` each held to the road by a vertical spring `k_node` (N/m; the
    /// tread, linearised): `(K + K_c − ω²M)·u = −g`. Returns the wheel's Fz per metre of the
    /// dip (N/m; the vertical dynamic stiffness at the spindle) and the node displacements per
    /// metre `u` (node-major). `None` where the system is singular (at a resonance).
    #[must_use]
    pub fn dip_response(
        &self,
        contact: &[usize],
        k_node: f64,
        f_hz: f64,
    ) -> Option<(f64, DVector<f64>)> {
        self.dip_response_with(&self.k, contact, k_node, f_hz)
    }

    /// As [`Linearised::dip_response`] with the stiffness `k` in place of `self.k` (the same
    /// size), for a stiffness altered in part.
    #[must_use]
    pub fn dip_response_with(
        &self,
        k: &DMatrix<f64>,
        contact: &[usize],
        k_node: f64,
        f_hz: f64,
    ) -> Option<(f64, DVector<f64>)> {
        let mut am = with_contact_springs(k, contact, k_node);
        let w2 = (std::f64::consts::TAU * f_hz).powi(2);
        for i in 0..am.nrows() {
            am[(i, i)] -= w2 * self.mass;
        }
        // A dip lowers the rim: δz_c = −1.
        let u = -am.lu().solve(&self.g)?;
        let fz = self.a.dot(&u) - self.b;
        Some((fz, u))
    }

    /// The static tread spring loads on the nodes `contact` (each held to the road by a
    /// vertical spring `k_node`, N/m, as in [`Linearised::dip_response`]) under two loads, as
    /// shares of their mean ([`contact_shares`]), with the stiffness `k` (this linearisation's, or one
    /// altered in part): the rim's dip, and a uniform vertical force on every node with the rim
    /// held (the load that the belt's own vertical vibration puts on it). `None` where the
    /// system is singular.
    #[must_use]
    pub fn static_footprint_shares(
        &self,
        k: &DMatrix<f64>,
        contact: &[usize],
        k_node: f64,
    ) -> Option<(Vec<f64>, Vec<f64>)> {
        let am = with_contact_springs(k, contact, k_node);
        let n = am.nrows();
        let lu = am.lu();
        let dip = -lu.solve(&self.g)?;
        let body = lu.solve(&uniform_down(n))?;
        Some((
            contact_shares(&dip, contact),
            contact_shares(&body, contact),
        ))
    }
}

/// The nodes of `s` whose tread reaches a flat road at `z = 0` (below the rim's centre, less
/// than a tread thickness up), and the tread under each, linearised as a vertical spring:
/// radial stiffness per area × tread width × the node's share of the belt's length, N/m. For
/// [`Linearised::dip_response`].
#[must_use]
pub fn flat_contact_springs(model: &FullModel, s: &State) -> (Vec<usize>, f64) {
    let nodes = s.pos.len();
    let tread = model.d.tread_len;
    let contact = (0..nodes)
        .filter(|&i| s.pos[i][1] < tread && s.pos[i][1] < s.center[1])
        .collect();
    let p = &model.params;
    let k_node = p.tread_radial_stiffness * p.tread_width * std::f64::consts::TAU * p.belt_radius
        / nodes as f64;
    (contact, k_node)
}
