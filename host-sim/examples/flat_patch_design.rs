//! A design check for a flat footprint patch on the reduced model's ring, in the linearised
//! full model (the next step after `footprint_response`; docs/reduced-model-investigations.md,
//! "A flat patch string").
//!
//! The standing, frictionless tire under a preload (4450 N by default), the full model at 256
//! segments linearised about its loaded state and about the unloaded circle
//! (`full::linear::linearise_about`), the nodes in contact on vertical tread springs, as in
//! `footprint_response`. "nopen" is the circle's stiffness less the belt chain's axial term
//! `Σ EA/l·t·tᵀ` over the contact patch's segments: the patch's belt with no stiffness in
//! extension, where a vertical motion of the flat belt stretches nothing.
//!
//! 1. **The patch string, analytic against the FE.** A radial displacement `z` of the belt
//!    in the patch, on top of the ring modes and with no tangential part, has the energy of
//!    the consistent ring's radial sidewall and follower pressure with tension,
//!    `½∫[m'R·cR·u² + m'R·cI·(u'² − u²)] dφ` of the total `u = w + z` (`'` = d/dφ, `m'` the
//!    belt's mass per length). Its coupling to mode n (`w = cos nφ`, `v = −sin nφ/n`) per node
//!    is `m'R(cR + cI(n² − 1))Δφ·cos nφ`, and it is a string on a foundation: `m'R(cR −
//!    cI)Δφ + 2m'R·cI/Δφ` on the diagonal and `−m'R·cI/Δφ` between neighbours. Printed beside
//!    nopen's own blocks (`nopen·u_n` at a node of the patch for the ring mode `u_n` laid on the
//!    nodes).
//! 2. **Modal models** (as `footprint_response`'s section 3: the 33 lowest modes of the circle
//!    by default, or MODES of them,
//!    the stiffness projected on the basis, the static residual of the rest where named), the
//!    circle's modes enriched with the vertical displacement `z` of each node in contact. For
//!    each: Fz and the centre's line load per metre of the rim's dip at 0 to 200 Hz, the static
//!    centre shares under the rim's dip and under a uniform force on the belt (rim held), and
//!    the loaded vertical mode's centre share (the dip response's, at the frequency of its
//!    largest |Fz| between 64 and 74 Hz; the full model's time-stepped ringing gives 0.268, the
//!    reduced model's 0.423). "z massless": the z freedoms carry no mass, the modes all of
//!    theirs; then also the lowest free frequencies, z condensed statically. "patch K": the
//!    circle's stiffness with the axial term over the patch's segments taken along the loaded,
//!    flattened belt instead of along the circle; "+ x and z", both components of each node in
//!    contact added to the basis. Run with MODES = 33, 49, 65 and 97 to see
//!    which models converge as the basis grows (the reduced model's N = 16 is 33).
//! 3. **The reduced model's ring with the analytic string**, static: the 16 analytic mode pairs
//!    with Eq. 3's consistent stiffness, the string of section 1 on the 20 elements of the
//!    reduced model's footprint at its default size (pinned one element beyond each end), the
//!    tread's springs; the centre shares under the rim's dip and under a uniform force on the
//!    belt (on its translation, and on the string's nodes by their share of the belt's mass).
//!
//! Run: `cargo run --release -p ringtire-host-sim --example flat_patch_design [PRELOAD_N [MODES]]`
//! (about 25 s on the 2-core AMD EPYC VM, at 33 or 65 modes).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use ringtire_host_sim::full::{State as FullState, linear};
use ringtire_host_sim::reduced_host::params_from_tire;
use ringtire_host_sim::rigs::cleat;
use ringtire_host_sim::tire_file::TireFile;
use std::f64::consts::{PI, TAU};

/// Full-model segments (the compare stage's reference).
const SEGMENTS: usize = 256;
/// Modes in the modal models' bases by default: the reduced model's torsion and 16 cos/sin
/// pairs.
const MODAL_BASIS: usize = 33;
/// Frequencies of the transfer functions, Hz.
const FREQS: [f64; 6] = [0.0, 10.0, 50.0, 100.0, 150.0, 200.0];

fn sym(k: &DMatrix<f64>) -> DMatrix<f64> {
    (k + k.transpose()) * 0.5
}

/// One modal model: its basis (columns), the stiffness on it, the stiffness whose static
/// residual it adds (none: no residual), the node mass, and whether the columns past the
/// first `basis` (the added `z`) carry no mass.
struct Modal<'a> {
    name: &'static str,
    phi: DMatrix<f64>,
    k: &'a DMatrix<f64>,
    residual: Option<&'a DMatrix<f64>>,
    mass: DVector<f64>,
    z_massless: bool,
    /// How many of `phi`'s columns are the circle's modes.
    basis: usize,
}

impl Modal<'_> {
    /// The reduced mass matrix.
    fn mass_matrix(&self) -> DMatrix<f64> {
        let mut m = self.phi.transpose() * DMatrix::from_diagonal(&self.mass) * &self.phi;
        if self.z_massless {
            for i in 0..m.nrows() {
                for j in 0..m.ncols() {
                    if i >= self.basis || j >= self.basis {
                        m[(i, j)] = 0.0;
                    }
                }
            }
        }
        m
    }

    /// The node displacements under the node forces `load` at `f_hz`, with the nodes
    /// `contact` on vertical springs `k_node`: `u = H·(load + S·f)`, `H` the model's
    /// flexibility, `f = −k_node·Sᵀu`.
    fn response(
        &self,
        contact: &[usize],
        k_node: f64,
        f_hz: f64,
        load: &DVector<f64>,
    ) -> DVector<f64> {
        let kb = sym(self.k);
        let kred = self.phi.transpose() * &kb * &self.phi;
        let dyn_r = &kred - self.mass_matrix() * (TAU * f_hz).powi(2);
        let mut h = &self.phi * dyn_r.try_inverse().unwrap() * self.phi.transpose();
        if let Some(kr) = self.residual {
            let krs = sym(kr);
            let kr_red = self.phi.transpose() * &krs * &self.phi;
            h += krs.try_inverse().unwrap()
                - &self.phi * kr_red.try_inverse().unwrap() * self.phi.transpose();
        }
        linear::on_contact_springs(&h, load, contact, k_node)
    }

    /// The lowest free frequencies (Hz) with the contact springs, the massless `z` condensed
    /// statically (no residual).
    fn free_hz(&self, contact: &[usize], k_node: f64) -> Vec<f64> {
        let mut kk = self.phi.transpose() * sym(self.k) * &self.phi;
        for &i in contact {
            let row = self.phi.row(2 * i + 1).into_owned();
            kk += row.transpose() * row * k_node;
        }
        let nm = self.basis;
        let nz = kk.nrows() - nm;
        let kqq = kk.view((0, 0), (nm, nm)).into_owned();
        let kqz = kk.view((0, nm), (nm, nz)).into_owned();
        let kzz = kk.view((nm, nm), (nz, nz)).into_owned();
        let ks = &kqq - &kqz * kzz.try_inverse().unwrap() * kqz.transpose();
        let mq = self.mass_matrix().view((0, 0), (nm, nm)).into_owned();
        let li = mq.cholesky().unwrap().l().try_inverse().unwrap();
        let a = &li * ks * li.transpose();
        let mut hz: Vec<f64> = SymmetricEigen::new(sym(&a))
            .eigenvalues
            .iter()
            .map(|x| x.signum() * x.abs().sqrt() / TAU)
            .collect();
        hz.sort_by(f64::total_cmp);
        hz.truncate(5);
        hz
    }
}

/// Section 1.
fn string_blocks(
    circle: &FullState,
    nopen: &DMatrix<f64>,
    contact: &[usize],
    p: &ringtire::reduced::TireParams,
) {
    let nn = circle.pos.len();
    let mr = p.belt_mass / TAU;
    let dphi = TAU / nn as f64;
    // Angles from the bottom, increasing toward +x.
    let phis: Vec<f64> = circle
        .pos
        .iter()
        .map(|q| (q[0] - circle.center[0]).atan2(-(q[1] - circle.center[1])))
        .collect();
    let j = contact[contact.len() / 2 + 2];
    println!(
        "# 1. the patch string's coupling to mode n per node, N/m (node {j}; nopen·u_n radially / cos nφ, and analytic)"
    );
    for n in 1..=6usize {
        let nf = n as f64;
        let mut u = DVector::zeros(2 * nn);
        for (i, &ph) in phis.iter().enumerate() {
            let (w, v) = ((nf * ph).cos(), -(nf * ph).sin() / nf);
            let (er, et) = ([ph.sin(), -ph.cos()], [ph.cos(), ph.sin()]);
            u[2 * i] = w * er[0] + v * et[0];
            u[2 * i + 1] = w * er[1] + v * et[1];
        }
        let f = nopen * &u;
        let analytic = mr * (p.ring.c_r + p.ring.c_i * (nf * nf - 1.0)) * dphi;
        let fe = -f[2 * j + 1] / (nf * phis[j]).cos();
        println!(
            "  n = {n}: FE {fe:.4e}, analytic {analytic:.4e} ({:+.2} %)",
            100.0 * (fe / analytic - 1.0)
        );
    }
    let c = contact[contact.len() / 2];
    let (diag, off) = (
        mr * ((p.ring.c_r - p.ring.c_i) * dphi + 2.0 * p.ring.c_i / dphi),
        -mr * p.ring.c_i / dphi,
    );
    println!(
        "  the string: diagonal FE {:.4e}, analytic {diag:.4e}; neighbours FE {:.4e}, analytic {off:.4e}",
        nopen[(2 * c + 1, 2 * c + 1)],
        nopen[(2 * c + 1, 2 * c + 3)]
    );
}

/// Section 3.
fn reduced_ring_with_string(p: &ringtire::reduced::TireParams) {
    let (nmodes, ne, m_el) = (16usize, 20usize, 64usize);
    let dphi = 2.0 * p.footprint_half_angle / (m_el - 1) as f64;
    let (r, mb, c) = (p.belt_radius, p.belt_mass, p.ring);
    let mr = mb / TAU;
    let ke = p.tread_radial_stiffness * p.tread_width * r * dphi;
    // Angles from the top (the reduced model's), the footprint centred on φ = π.
    let phis: Vec<f64> = (0..ne)
        .map(|j| PI + (j as f64 - 0.5 * (ne as f64 - 1.0)) * dphi)
        .collect();
    println!(
        "# 3. the reduced model's ring with the analytic string on its {ne} elements in contact, static centre shares"
    );
    for with_z in [false, true] {
        let nq = 2 * nmodes;
        let n = nq + if with_z { ne } else { 0 };
        let mut k = DMatrix::<f64>::zeros(n, n);
        // The radial displacement at the elements.
        let mut b = DMatrix::<f64>::zeros(ne, n);
        for m in 1..=nmodes {
            let nf = m as f64;
            let n2 = nf * nf;
            let w2 = (c.c_i * n2 * (n2 - 1.0) + c.c_r * n2 + c.c_t) / (n2 + 1.0);
            let mass = 0.5 * mb * (n2 + 1.0) / n2;
            let (ca, cb) = (2 * (m - 1), 2 * m - 1);
            k[(ca, ca)] = mass * w2;
            k[(cb, cb)] = mass * w2;
            let pz = mr * (c.c_r + c.c_i * (n2 - 1.0)) * dphi;
            for (j, &ph) in phis.iter().enumerate() {
                b[(j, ca)] = (nf * ph).cos();
                b[(j, cb)] = (nf * ph).sin();
                if with_z {
                    for (col, shape) in [(ca, (nf * ph).cos()), (cb, (nf * ph).sin())] {
                        k[(col, nq + j)] += pz * shape;
                        k[(nq + j, col)] += pz * shape;
                    }
                }
            }
        }
        if with_z {
            for j in 0..ne {
                b[(j, nq + j)] = 1.0;
                k[(nq + j, nq + j)] = mr * ((c.c_r - c.c_i) * dphi + 2.0 * c.c_i / dphi);
                if j + 1 < ne {
                    k[(nq + j, nq + j + 1)] = -mr * c.c_i / dphi;
                    k[(nq + j + 1, nq + j)] = -mr * c.c_i / dphi;
                }
            }
        }
        let lu = (&k + b.transpose() * &b * ke).lu();
        let centre_share = |loads: &[f64]| loads[ne / 2] * ne as f64 / loads.iter().sum::<f64>();
        // The rim's dip: the road moves toward the belt by cos(angle from the bottom).
        let d = DVector::from_iterator(ne, phis.iter().map(|ph| (ph - PI).cos()));
        let u = &b * lu.solve(&(-(b.transpose() * &d) * ke)).unwrap();
        let dip = centre_share(&(0..ne).map(|j| d[j] + u[j]).collect::<Vec<_>>());
        let mut f = DVector::zeros(n);
        f[0] = -1.0;
        let u = &b * lu.solve(&f).unwrap();
        let body = centre_share(&(0..ne).map(|j| -u[j]).collect::<Vec<_>>());
        let mut text = format!("rim's dip {dip:.3}, uniform force on the translation {body:.3}");
        if with_z {
            for j in 0..ne {
                f[nq + j] = dphi / TAU * (phis[j] - PI).cos();
            }
            let u = &b * lu.solve(&f).unwrap();
            let both = centre_share(&(0..ne).map(|j| -u[j]).collect::<Vec<_>>());
            text += &format!(", and on the string's nodes too {both:.3}");
        }
        println!(
            "  {}: {text}",
            if with_z {
                "with the string"
            } else {
                "modes alone (no residual)"
            }
        );
    }
}

fn main() {
    let preload: f64 = std::env::args()
        .nth(1)
        .map_or(4450.0, |s| s.parse().expect("PRELOAD_N: a number"));
    let basis: usize = std::env::args()
        .nth(2)
        .map_or(MODAL_BASIS, |s| s.parse().expect("MODES: a whole number"));
    let tire = TireFile::load_or_default(None).unwrap();
    let p = params_from_tire(&tire).unwrap();
    let (mut model, loaded, circle) =
        cleat::frictionless_standing(&tire, SEGMENTS, preload).unwrap();
    let nn = loaded.pos.len();
    let (contact, k_node) = linear::flat_contact_springs(&model, &loaded);
    let centre = contact[contact.len() / 2];
    let lin_l = linear::linearise_about(&mut model, &loaded);
    let lin_c = linear::linearise_about(&mut model, &circle);
    let (kl, kc) = (&lin_l.k, &lin_c.k);
    let (c0, c1) = (contact[0], contact[contact.len() - 1]);
    let patch = move |j: usize| j >= c0 && j < c1;
    let [ax_cp, _] = linear::chain_terms(&model, &circle, &patch);
    let [ax_lp, _] = linear::chain_terms(&model, &loaded, &patch);
    let k_patch = kc + (ax_lp - &ax_cp);
    let nopen = kc - &ax_cp;
    println!(
        "# {preload} N, {} nodes in contact ({c0} to {c1})",
        contact.len()
    );
    string_blocks(&circle, &nopen, &contact, &p);

    let (phi_c, _) = linear::lowest_modes(kc, lin_l.mass, basis);
    println!("# {basis} circle modes in the modal models' bases");
    let with = |extra: Vec<DVector<f64>>| {
        let mut cols: Vec<DVector<f64>> = phi_c.column_iter().map(|c| c.into_owned()).collect();
        cols.extend(extra);
        DMatrix::from_columns(&cols)
    };
    let unit_z = |i: usize| {
        let mut e = DVector::zeros(2 * nn);
        e[2 * i + 1] = 1.0;
        e
    };
    let phi_z = with(contact.iter().map(|&i| unit_z(i)).collect());
    // Both components of each node in contact (x along the road, then z).
    let phi_xz = with(
        contact
            .iter()
            .flat_map(|&i| {
                let mut e = DVector::zeros(2 * nn);
                e[2 * i] = 1.0;
                [e, unit_z(i)]
            })
            .collect(),
    );
    // Half-sine shapes over the patch, from the node before it to the node after it.
    let bubbles = |count: usize| {
        let (a, b) = (c0 - 1, c1 + 1);
        with(
            (1..=count)
                .map(|k| {
                    let mut e = DVector::zeros(2 * nn);
                    for i in a..=b {
                        e[2 * i + 1] = (k as f64 * PI * (i - a) as f64 / (b - a) as f64).sin();
                    }
                    e
                })
                .collect(),
        )
    };
    let all = DVector::from_element(2 * nn, lin_l.mass);
    let mut no_patch_mass = all.clone();
    for &i in &contact {
        no_patch_mass[2 * i + 1] = 0.0;
    }
    let every = DMatrix::identity(2 * nn, 2 * nn);
    let (pc, pz, pxz, b3, b5) = (&phi_c, &phi_z, &phi_xz, &bubbles(3), &bubbles(5));
    let (kp, np) = (&k_patch, &nopen);
    // (name, basis, stiffness, residual's stiffness, z massless, the patch's vertical mass
    // off); the first two are the linearisations themselves, every node free.
    #[allow(clippy::type_complexity)]
    #[rustfmt::skip]
    let table: [(&str, &DMatrix<f64>, &DMatrix<f64>, Option<&DMatrix<f64>>, bool, bool); 17] = [
        ("loaded, every node", &every, kl, None, false, false),
        ("patch K, every node", &every, kp, None, false, false),
        ("circle modes, circle K", pc, kc, Some(kc), false, false),
        ("circle modes, circle K, patch's mass off", pc, kc, Some(kc), false, true),
        ("+ z, patch K", pz, kp, Some(kp), false, false),
        ("+ z, circle K, z massless", pz, kc, Some(kc), true, false),
        ("+ z, nopen, no residual", pz, np, None, false, false),
        ("+ z, nopen, no residual, z massless", pz, np, None, true, false),
        ("+ z, nopen, circle's residual, z massless", pz, np, Some(kc), true, false),
        ("circle modes, patch K, no residual", pc, kp, None, false, false),
        ("circle modes, patch K, its residual", pc, kp, Some(kp), false, false),
        ("+ z, patch K, no residual", pz, kp, None, false, false),
        ("+ z, patch K, no residual, z massless", pz, kp, None, true, false),
        ("+ x and z, patch K, no residual", pxz, kp, None, false, false),
        ("+ x and z, patch K, no residual, x and z massless", pxz, kp, None, true, false),
        ("+ 3 half-sines, patch K", b3, kp, Some(kp), false, false),
        ("+ 5 half-sines, patch K", b5, kp, Some(kp), false, false),
    ];
    let cases = table.map(|(name, phi, k, residual, z_massless, off)| {
        let m = Modal {
            name,
            phi: phi.clone(),
            k,
            residual,
            mass: if off {
                no_patch_mass.clone()
            } else {
                all.clone()
            },
            z_massless,
            basis,
        };
        (
            m,
            if name.starts_with("loaded") {
                &lin_l
            } else {
                &lin_c
            },
        )
    });
    let n = 2 * nn;
    let down = linear::uniform_down(n);
    let len = TAU * model.params.belt_radius / nn as f64;
    println!(
        "# 2. modal models: Fz/z (N/m) and the centre's line load/z (N/m per m) at 0, 10, 50, 100, 150, 200 Hz;"
    );
    println!(
        "#    static centre shares (rim's dip, uniform force); the loaded mode's centre share"
    );
    for (m, lin) in &cases {
        println!("  {}", m.name);
        print!("   ");
        for f in FREQS {
            let u = -m.response(&contact, k_node, f, &lin.g);
            let fz = lin.a.dot(&u) - lin.b;
            let qc = -k_node / len * u[2 * centre + 1];
            print!(" {fz:9.2e} {qc:9.2e} |");
        }
        println!();
        let share = |u: &DVector<f64>| {
            let s = linear::contact_shares(u, &contact);
            s[s.len() / 2]
        };
        let dip = share(&-m.response(&contact, k_node, 0.0, &lin.g));
        let body = share(&m.response(&contact, k_node, 0.0, &down));
        let mut best = (0.0, 0.0, 0.0);
        for i in 0..=20 {
            let f = 64.0 + 0.5 * f64::from(i);
            let u = -m.response(&contact, k_node, f, &lin.g);
            let fz = (lin.a.dot(&u) - lin.b).abs();
            if fz > best.0 {
                best = (fz, f, share(&u));
            }
        }
        print!(
            "    static {dip:.3} / {body:.3}; the mode ({:.1} Hz) {:.3}",
            best.1, best.2
        );
        if m.z_massless {
            print!("; free, Hz: {:.1?}", m.free_hz(&contact, k_node));
        }
        println!();
    }
    reduced_ring_with_string(&p);
}
