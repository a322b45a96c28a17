//! Where the reduced model's weaker Fz ringing after a cleat comes from: the footprint's
//! dynamic load under the loaded tire's vertical vibration.
//!
//! The tire stands (no rolling, friction off) under a preload on a flat road, its spindle
//! held, then dipped by 0.3 mm over 3 ms (a raised cosine) and held again. Printed:
//!
//! 1. **Transfer functions** from the spindle's dip `z` (m, positive down) to the spindle Fz
//!    and to the radial line load at the footprint's centre `q_c` (N/m, positive pressing the
//!    road), both models, as the ratio of the Fourier transforms of their changes over the
//!    0.5 s after the dip. For the full model (256 segments) `q_c` is the tread's radial
//!    stiffness times the centre node's penetration; for the reduced model it is the radial
//!    force on the centre element over its arc.
//! 2. The same transfer functions of the full model **linearised**
//!    (`ringtire_host_sim::full::linear::linearise_about`, its own force routine by central
//!    differences) with the nodes in contact held on vertical tread springs,
//!    `(K + K_c − ω²M)·u = ∂F/∂z_c·δz_c`, about two states:
//!    its loaded equilibrium (the flattened footprint), and the unloaded circle at the same
//!    spindle height with the same nodes on springs. Then the circle's stiffness with the
//!    belt chain's axial term `Σ EA/l·t·tᵀ` taken at the loaded shape, over all segments and
//!    over only the segments of the contact patch, and with the chain's tension term
//!    `Σ (T/l)(I − t·tᵀ)` taken at the loaded shape.
//! 3. The same from **modal models** of the linearised full model: a basis of
//!    [`MODAL_BASIS`] modes (the reduced model's count at its default size: torsion and 16
//!    cos/sin pairs), the stiffness projected on it, and the static residual flexibility
//!    `K⁻¹ − Φ(ΦᵀKΦ)⁻¹Φᵀ` for the rest, the nodes in contact on the same springs. The basis is
//!    the lowest modes of the unloaded circle (with the circle's stiffness: the reduced model's
//!    structure; and with the loaded state's) or of the loaded structure itself. Then the
//!    circle's modes with the circle's stiffness whose axial term is taken at the loaded shape
//!    over the contact patch ("patch K"), and the circle's modes enriched with the vertical
//!    displacement of each node in contact ("+ patch z"), with either stiffness.
//! 4. The radial line load along the footprint at the loaded vertical mode's frequency, per
//!    unit Fz, both models (by reciprocity, how strongly a road input at each point of the
//!    footprint excites the mode that rings after a cleat).
//! 5. **The vertical mode's shape in the footprint**, from the two linearisations with the
//!    nodes in contact on their springs: the free mode with the largest vertical translation
//!    (below 100 Hz) and the tread spring loads it puts on the nodes in contact, as shares of
//!    their mean. Also with the belt's deforming tangential inertia (the tangential
//!    displacement field's Fourier orders n >= 2, orthogonal to the rigid translations and
//!    rotation) scaled by 0.01 and by 3, and the same shares under two static loads: the rim's
//!    dip, and a uniform vertical force on every node with the rim held (the loading a belt's
//!    vertical vibration puts on it). Also for the circle's stiffness with the belt chain's
//!    axial term taken at the loaded shape over the contact patch only. Then the uniform force
//!    split: on the patch's nodes only, on the nodes outside it, and on those more than 30
//!    nodes beyond its ends. For the reduced model, the same two static loads, its elements'
//!    radial loads as shares of their mean.
//!
//! Run: `cargo run --release -p ringtire-host-sim --example footprint_response [PRELOAD_N]`.
//! The README ("What is left of the excursions") quotes its output.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use ringtire::reduced::{
    DEFAULT_M, DEFAULT_N, FlatRoad, Input, RoadProfile, Spin as RSpin, State, step,
};
use ringtire_host_sim::full::{Control, Road, Spin, Spindle, State as FullState, Surface, linear};
use ringtire_host_sim::rigs::{cleat, reduced};
use ringtire_host_sim::tire_file::TireFile;
use std::f64::consts::{PI, TAU};

/// Depth and duration of the spindle's dip, m and s.
const DEPTH: f64 = 3e-4;
const DURATION: f64 = 3e-3;
/// Recorded after the dip starts, s.
const AFTER: f64 = 0.5;
/// Full-model segments (the compare stage's reference).
const SEGMENTS: usize = 256;
/// Modes in the modal models' bases: the reduced model's torsion and 16 cos/sin pairs.
const MODAL_BASIS: usize = 33;
/// Frequencies of the transfer functions, Hz.
/// (At 0 Hz only the linearised model's, static.)
const FREQS: [f64; 7] = [0.0, 10.0, 50.0, 100.0, 150.0, 200.0, 250.0];

/// The dip at `t` from its start, m (positive down), and its rate, m/s.
fn dip(t: f64) -> (f64, f64) {
    cleat::raised_cosine_dip(t, DEPTH, DURATION)
}

/// A run: sample times (s, from the dip's start), spindle Fz (N), and the radial line load
/// at each footprint position `xs` (m ahead of the spindle), N/m.
struct Record {
    t: Vec<f64>,
    fz: Vec<f64>,
    xs: Vec<f64>,
    q: Vec<Vec<f64>>,
}

/// `∫ (y − base)·e^{−iωt} dt` over `t >= lo`, as (re, im).
fn fourier(t: &[f64], y: &[f64], f: f64, lo: f64, base: f64) -> (f64, f64) {
    let dt = t[1] - t[0];
    let (mut re, mut im) = (0.0, 0.0);
    for (&ti, &yi) in t.iter().zip(y) {
        if ti >= lo {
            let w = TAU * f * ti;
            re += (yi - base) * w.cos() * dt;
            im -= (yi - base) * w.sin() * dt;
        }
    }
    (re, im)
}

fn div(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let d = b.0 * b.0 + b.1 * b.1;
    ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
}

impl Record {
    fn before(&self, y: &[f64]) -> f64 {
        let v: Vec<f64> = self
            .t
            .iter()
            .zip(y)
            .filter(|p| *p.0 < 0.0)
            .map(|p| *p.1)
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    }
    fn column(&self, k: usize) -> Vec<f64> {
        self.q.iter().map(|v| v[k]).collect()
    }
    fn centre(&self) -> usize {
        (0..self.xs.len())
            .min_by(|&a, &b| self.xs[a].abs().total_cmp(&self.xs[b].abs()))
            .unwrap()
    }
    /// (Fz/z, q_c/z) at `f`, each (re, im).
    fn transfer(&self, f: f64) -> ((f64, f64), (f64, f64)) {
        let z: Vec<f64> = self.t.iter().map(|t| dip(*t).0).collect();
        let zf = fourier(&self.t, &z, f, -0.001, 0.0);
        let fz = fourier(&self.t, &self.fz, f, -0.001, self.before(&self.fz));
        let qc = self.column(self.centre());
        let q = fourier(&self.t, &qc, f, -0.001, self.before(&qc));
        (div(fz, zf), div(q, zf))
    }
    /// Mean frequency of the Fz ringing after the dip, from its upward zero crossings, Hz.
    fn ringing_hz(&self) -> f64 {
        let base = self.before(&self.fz);
        let ups: Vec<f64> = (1..self.t.len())
            .filter(|&i| self.t[i] > 2.0 * DURATION && self.t[i] < 0.15)
            .filter(|&i| self.fz[i - 1] < base && self.fz[i] >= base)
            .map(|i| {
                let (a, b) = (self.fz[i - 1] - base, self.fz[i] - base);
                self.t[i - 1] + (self.t[i] - self.t[i - 1]) * -a / (b - a)
            })
            .collect();
        (ups.len() - 1) as f64 / (ups[ups.len() - 1] - ups[0])
    }
}

fn full_run(tire: &TireFile, preload: f64) -> Record {
    let (mut model, mut s, _) = cleat::frictionless_standing(tire, SEGMENTS, preload).unwrap();
    s.t = 0.0;
    let road = Road {
        surface: Surface::Flat,
        cleat: None,
    };
    let (dt, tread) = (model.dt(), model.d.tread_len);
    let kx = model.params.tread_radial_stiffness * model.params.tread_width;
    let lead = 0.05;
    // The nodes under the spindle's lower half within the footprint window.
    let nodes: Vec<usize> = (0..s.pos.len())
        .filter(|&i| (s.pos[i][0] - s.center[0]).abs() < 0.16 && s.pos[i][1] < s.center[1])
        .collect();
    let mut rec = Record {
        t: vec![],
        fz: vec![],
        xs: nodes.iter().map(|&i| s.pos[i][0] - s.center[0]).collect(),
        q: vec![],
    };
    for _ in 0..((lead + AFTER) / dt) as usize {
        let (_, rate) = dip(s.t - lead + 0.5 * dt);
        let ctl = Control {
            spindle: Spindle::Velocity([0.0, -rate]),
            spin: Spin::Free { torque: 0.0 },
            relax: 0.0,
        };
        let o = model.step(&mut s, &road, &ctl);
        rec.t.push(s.t - lead);
        rec.fz.push(o.fz);
        rec.q.push(
            nodes
                .iter()
                .map(|&i| kx * (tread - s.pos[i][1]).max(0.0))
                .collect(),
        );
    }
    rec
}

fn reduced_run(tire: &TireFile, preload: f64) -> Record {
    const N: usize = DEFAULT_N;
    const M: usize = DEFAULT_M;
    let (p, c, z) = reduced::standing_default(tire, preload).unwrap();
    let mut s = State::<f64, N, M>::rest();
    let (a, r) = (p.footprint_half_angle, p.belt_radius);
    let dphi = 2.0 * a / (M - 1) as f64;
    let mut rec = Record {
        t: vec![],
        fz: vec![],
        xs: (0..M)
            .map(|j| r * (PI - a + dphi * j as f64).sin())
            .collect(),
        q: vec![],
    };
    // Settled from rest for 4 s (the modes' transients decay to well under 0.01 N).
    let lead = 4.0;
    let dt = c.dt();
    for i in 0..((lead + AFTER) / dt).round() as usize {
        let t = i as f64 * dt - lead;
        let (depth, rate) = dip(t);
        let o = step(
            &c,
            &mut s,
            &Input {
                spindle_position: [0.0, z - depth],
                spindle_velocity: [0.0, -rate],
                spin: RSpin::Torque(0.0),
                friction: 0.0,
                road: &FlatRoad as &dyn RoadProfile<f64>,
            },
        );
        if t + dt > -0.05 {
            rec.t.push(t + dt);
            rec.fz.push(o.fz);
            rec.q.push(s.load.iter().map(|l| -l / (r * dphi)).collect());
        }
    }
    rec
}

/// The dip response of the modal model with basis `phi` and stiffness `k` (symmetrised), the
/// rim and Fz terms of `lin`: `u = H·(−g + S·f)`, `H = Φ(ΦᵀKΦ − ω²m)⁻¹Φᵀ + K⁻¹ −
/// Φ(ΦᵀKΦ)⁻¹Φᵀ`, the contact forces `f = −k_node·Sᵀu` at the nodes `contact`. Returns Fz per
/// metre of the dip and `u`.
fn modal_dip(
    lin: &linear::Linearised,
    k: &DMatrix<f64>,
    phi: &DMatrix<f64>,
    contact: &[usize],
    k_node: f64,
    f_hz: f64,
) -> (f64, DVector<f64>) {
    let ks = (k + k.transpose()) * 0.5;
    let kr = phi.transpose() * &ks * phi;
    let w2m = (TAU * f_hz).powi(2) * lin.mass;
    let mut dyn_r = kr.clone();
    for i in 0..dyn_r.nrows() {
        dyn_r[(i, i)] -= w2m;
    }
    let h = ks.try_inverse().unwrap() - phi * kr.try_inverse().unwrap() * phi.transpose()
        + phi * dyn_r.try_inverse().unwrap() * phi.transpose();
    let u = linear::on_contact_springs(&h, &-&lin.g, contact, k_node);
    (lin.a.dot(&u) - lin.b, u)
}

/// Section 5 (module docs): the vertical mode's and two static loads' tread spring loads on
/// the nodes in contact, as shares of their mean, for each (name, stiffness, linearisation
/// whose rim and Fz terms go with it) in `lins`.
fn vertical_mode_shares(
    circle: &FullState,
    lins: &[(&str, &DMatrix<f64>, &linear::Linearised)],
    contact: &[usize],
    k_node: f64,
) {
    let nn = circle.pos.len();
    // The tangential field's orders n >= 2: Q = T (I − F Fᵀ) Tᵀ, with T the nodes' tangents
    // (the circle's) and F the orthonormal n = 0, 1 patterns.
    let er: Vec<[f64; 2]> = circle
        .pos
        .iter()
        .map(|p| {
            let d = [p[0] - circle.center[0], p[1] - circle.center[1]];
            let l = d[0].hypot(d[1]);
            [d[0] / l, d[1] / l]
        })
        .collect();
    let mut tm = DMatrix::<f64>::zeros(2 * nn, nn);
    for (i, e) in er.iter().enumerate() {
        (tm[(2 * i, i)], tm[(2 * i + 1, i)]) = (e[1], -e[0]);
    }
    let phi: Vec<f64> = er.iter().map(|e| e[1].atan2(e[0])).collect();
    let mut cols = vec![DVector::from_element(nn, 1.0 / (nn as f64).sqrt())];
    for trig in [f64::cos, f64::sin] {
        let v = DVector::from_iterator(nn, phi.iter().map(|&p| trig(p)));
        let norm = v.norm();
        cols.push(v / norm);
    }
    let f = DMatrix::from_columns(&cols);
    let q = &tm * (DMatrix::<f64>::identity(nn, nn) - &f * f.transpose()) * tm.transpose();
    let eye = DMatrix::<f64>::identity(2 * nn, 2 * nn);
    println!(
        "# the vertical mode's tread spring loads on the {} nodes in contact, as shares of their mean (outer to centre)",
        contact.len()
    );
    let half = contact.len().div_ceil(2);
    let row = |label: String, v: &[f64]| {
        print!("{label:>52}");
        for x in v.iter().take(half) {
            print!(" {x:6.3}");
        }
        println!();
    };
    for &(name, k_lin, lin) in lins {
        let k = linear::with_contact_springs(&((k_lin + k_lin.transpose()) * 0.5), contact, k_node);
        for alpha in [1.0f64, 0.01, 3.0] {
            // M^(−1/2) for M = m·(I − (1 − α)Q), Q a projector.
            let mh = (&eye - &q + &q * (1.0 / alpha.sqrt())) * (1.0 / lin.mass.sqrt());
            let e = SymmetricEigen::new(&mh * &k * &mh);
            let mut best: Option<(f64, f64, DVector<f64>)> = None;
            for (i, ev) in e.eigenvalues.iter().enumerate() {
                let hz = ev.max(0.0).sqrt() / TAU;
                if hz > 100.0 {
                    continue;
                }
                let v = &mh * e.eigenvectors.column(i);
                let z: f64 = (0..nn).map(|n| v[2 * n + 1]).sum();
                let part = z * z / (nn as f64 * v.norm_squared());
                if best.as_ref().is_none_or(|b| part > b.0) {
                    best = Some((part, hz, v));
                }
            }
            let (_, hz, v) = best.expect("a mode below 100 Hz");
            row(
                format!("{name}, mode at {hz:.1} Hz, deforming tangential inertia x{alpha}"),
                &linear::contact_shares(&v, contact),
            );
        }
        let (dip, body) = lin
            .static_footprint_shares(k_lin, contact, k_node)
            .expect("regular");
        row(format!("{name}, static, the rim's dip"), &dip);
        row(
            format!("{name}, static, a uniform force on the belt"),
            &body,
        );
    }
}

/// Section 5 for the reduced model, standing and frictionless under `preload`
/// (`rigs::reduced::static_footprint_shares`).
fn reduced_static_shares(tire: &TireFile, preload: f64) {
    let (_, c, z) = reduced::standing_default(tire, preload).unwrap();
    let (dip, body) = reduced::static_footprint_shares(&c, z);
    for (name, v) in [
        ("the rim's dip", &dip),
        ("a uniform force on the belt", &body),
    ] {
        print!("{:>52}", format!("reduced, static, {name}"));
        for x in v.iter().take(v.len().div_ceil(2)) {
            print!(" {x:6.3}");
        }
        println!("  ({} elements)", v.len());
    }
}

/// Section 5, the uniform force split: applied to the nodes of the contact patch only, to those
/// outside it only, and to those more than 30 nodes beyond its ends; the centre's share and the
/// end's, for each (name, stiffness, linearisation) in `lins`.
fn split_force_shares(
    lins: &[(&str, &DMatrix<f64>, &linear::Linearised)],
    contact: &[usize],
    k_node: f64,
) {
    let (c0, c1) = (contact[0], contact[contact.len() - 1]);
    let inside = move |i: usize| i >= c0 && i <= c1;
    let far = move |i: usize| i + 30 < c0 || i > c1 + 30;
    println!(
        "# a uniform vertical force on some of the nodes, rim held: shares at the footprint's centre and end"
    );
    for &(name, k_lin, _) in lins {
        let k = linear::with_contact_springs(k_lin, contact, k_node);
        let n = k.nrows();
        let lu = k.lu();
        let cases: [(&str, &dyn Fn(usize) -> bool); 3] = [
            ("on the patch's nodes", &inside),
            ("on the nodes outside the patch", &|i| !inside(i)),
            ("on the nodes 30 beyond its ends", &far),
        ];
        for (case, on) in cases {
            let f = DVector::from_iterator(
                n,
                (0..n).map(|i| if i % 2 == 1 && on(i / 2) { -1.0 } else { 0.0 }),
            );
            let u = lu.solve(&f).expect("regular");
            let sh = linear::contact_shares(&u, contact);
            println!(
                "{:>60}  centre {:.3}  end {:.3}",
                format!("{name}, {case}"),
                sh[sh.len() / 2],
                sh[0]
            );
        }
    }
}

fn main() {
    let preload: f64 = std::env::args()
        .nth(1)
        .map_or(4450.0, |s| s.parse().expect("PRELOAD_N: a number"));
    let tire = TireFile::load_or_default(None).unwrap();
    let full = full_run(&tire, preload);
    let red = reduced_run(&tire, preload);

    // The linearised full model.
    let (mut model, loaded, circle) =
        cleat::frictionless_standing(&tire, SEGMENTS, preload).unwrap();
    let nn = loaded.pos.len();
    let (contact, k_node) = linear::flat_contact_springs(&model, &loaded);
    let centre = *contact
        .iter()
        .min_by(|&&i, &&j| {
            let x = |k: usize| (loaded.pos[k][0] - loaded.center[0]).abs();
            x(i).total_cmp(&x(j))
        })
        .unwrap();
    let lin_l = linear::linearise_about(&mut model, &loaded);
    let lin_c = linear::linearise_about(&mut model, &circle);
    let (kl, kc) = (&lin_l.k, &lin_c.k);
    let (c0, c1) = (contact[0], contact[contact.len() - 1]);
    let patch = move |j: usize| j >= c0 && j < c1;
    let all = |_: usize| true;
    let [ax_l, ten_l] = linear::chain_terms(&model, &loaded, &all);
    let [ax_c, ten_c] = linear::chain_terms(&model, &circle, &all);
    let [ax_lp, _] = linear::chain_terms(&model, &loaded, &patch);
    let [ax_cp, _] = linear::chain_terms(&model, &circle, &patch);
    let rest = (kl - kc) - ((&ax_l + &ten_l) - (&ax_c + &ten_c));
    println!(
        "# {preload} N, {} nodes in contact; |K_loaded − K_circle| = {:.3e} N/m, of which the \
         belt chain's terms leave {:.3e}",
        contact.len(),
        (kl - kc).norm(),
        rest.norm()
    );
    // (name, stiffness, the linearisation whose rim and Fz terms go with it)
    let linear_cases = [
        ("loaded", kl.clone(), &lin_l),
        ("circle", kc.clone(), &lin_c),
        ("circle, axial loaded", kc + (&ax_l - &ax_c), &lin_c),
        (
            "circle, axial loaded (patch)",
            kc + (&ax_lp - &ax_cp),
            &lin_c,
        ),
        ("circle, tension loaded", kc + (&ten_l - &ten_c), &lin_c),
    ];
    println!("# transfer from the spindle's dip z: Fz/z (N/m) and q_c/z (N/m per m), real parts");
    print!(
        "{:>6}  {:>21}  {:>21}",
        "f Hz", "full model", "reduced model"
    );
    for (name, ..) in &linear_cases {
        print!("  {name:>29}");
    }
    println!();
    for f in FREQS {
        if f > 0.0 {
            let (ff, fq) = full.transfer(f);
            let (rf, rq) = red.transfer(f);
            print!(
                "{f:6.0}  {:10.3e} {:10.3e}  {:10.3e} {:10.3e}",
                ff.0, fq.0, rf.0, rq.0
            );
        } else {
            print!("{f:6.0}  {:>21}  {:>21}", "", "");
        }
        for (_, k, lin) in &linear_cases {
            let (fz, u) = lin.dip_response_with(k, &contact, k_node, f).unwrap();
            let qc = -k_node / (TAU * model.params.belt_radius / nn as f64) * u[2 * centre + 1];
            print!("  {fz:14.3e} {qc:14.3e}");
        }
        println!();
    }

    // Modal models of the linearised full model.
    let (phi_c, top_c) = linear::lowest_modes(kc, lin_l.mass, MODAL_BASIS);
    let (phi_l, top_l) = linear::lowest_modes(kl, lin_l.mass, MODAL_BASIS);
    // The circle's modes with the contact nodes' own vertical displacements added to the
    // basis (orthonormalised), and the circle's stiffness with the axial term loaded over the
    // contact patch.
    let k_patch = kc + (&ax_lp - &ax_cp);
    let mut cols: Vec<DVector<f64>> = phi_c.column_iter().map(|c| c.into_owned()).collect();
    for &i in &contact {
        let mut e = DVector::zeros(2 * nn);
        e[2 * i + 1] = 1.0;
        cols.push(e);
    }
    let phi_cz = DMatrix::from_columns(&cols).qr().q();
    let modal_cases = [
        ("circle modes, circle K", kc, &phi_c, &lin_c),
        ("circle modes, loaded K", kl, &phi_c, &lin_l),
        ("loaded modes, loaded K", kl, &phi_l, &lin_l),
        ("circle modes, patch K", &k_patch, &phi_c, &lin_c),
        ("circle modes + patch z, circle K", kc, &phi_cz, &lin_c),
        ("circle modes + patch z, patch K", &k_patch, &phi_cz, &lin_c),
    ];
    println!(
        "# modal models, {MODAL_BASIS} modes (to {top_c:.0} Hz on the circle, {top_l:.0} Hz \
         loaded) and the static residual: Fz/z and q_c/z"
    );
    print!("{:>6}", "f Hz");
    for (name, ..) in &modal_cases {
        print!("  {name:>29}");
    }
    println!();
    for f in FREQS {
        print!("{f:6.0}");
        for (_, k, phi, lin) in &modal_cases {
            let (fz, u) = modal_dip(lin, k, phi, &contact, k_node, f);
            let qc = -k_node / (TAU * model.params.belt_radius / nn as f64) * u[2 * centre + 1];
            print!("  {fz:14.3e} {qc:14.3e}");
        }
        println!();
    }

    let shape_cases = [
        ("loaded", kl, &lin_l),
        ("circle", kc, &lin_c),
        ("circle, axial loaded (patch)", &k_patch, &lin_c),
    ];
    vertical_mode_shares(&circle, &shape_cases, &contact, k_node);
    split_force_shares(&shape_cases, &contact, k_node);
    reduced_static_shares(&tire, preload);

    // The footprint's line load at the ringing frequency, per unit Fz.
    for (name, rec) in [("full", &full), ("reduced", &red)] {
        let f = rec.ringing_hz();
        let fz = fourier(&rec.t, &rec.fz, f, 2.0 * DURATION, rec.before(&rec.fz));
        println!(
            "# {name} model: Fz rings at {f:.2} Hz; x (mm), static line load (N/m), line load at {f:.2} Hz per unit Fz (1/m, re im)"
        );
        let mut order: Vec<usize> = (0..rec.xs.len()).collect();
        order.sort_by(|&a, &b| rec.xs[a].total_cmp(&rec.xs[b]));
        for k in order {
            let y = rec.column(k);
            let q0 = rec.before(&y);
            if q0 <= 0.0 {
                continue;
            }
            let q = div(fourier(&rec.t, &y, f, 2.0 * DURATION, q0), fz);
            println!("{:8.1} {q0:9.0} {:8.3} {:8.3}", rec.xs[k] * 1e3, q.0, q.1);
        }
    }
}
