//! The full nonlinear flexible-belt model: state, forces and the explicit integrator.
//!
//! In-plane, ISO 8855 axes (x forward, z up), SI units. The belt is a closed chain of `N_s`
//! point masses. Node `i` sits at `c + R·e_r(ψ_i + θ)` in the reference state, with
//! `e_r(φ) = (sin φ, cos φ)`: `φ` is measured from the top, increasing toward +x, so a positive
//! rim angle `θ` (about +y) is forward rolling. Forces on each node:
//! - **circumferential springs** between neighbours, tension `T = EA·(l − l0)/l0`;
//! - **bending**: a moment `(EI/L)·(β − β0)` on the turning angle `β` between neighbouring
//!   segments;
//! - **deformation damping**: `−c_def·m·w_i` on the velocity `w_i` of each node relative to the
//!   belt's own rigid-body motion (mean velocity and mean spin), so that it damps the belt's
//!   flexible deformation and leaves its rigid torsion and translation modes, its momentum and
//!   its angular momentum alone;
//! - **inflation**: the follower line load `q` normal to each segment, half to each end node
//!   (potential `−q·A`, `A` the enclosed area);
//! - **sidewall**: radial and tangential springs and dampers to the node's anchor on the rim,
//!   in the rim's rotating frame (large rotations exact);
//! - **tread and contact**: `K` massless tread elements per segment, each a radial and a shear
//!   spring-damper between the belt and the road along the belt normal, with a brush-type
//!   stick/slip limit `|F_shear| <= μ(p, v_slide)·F_normal`.
//!
//! The rim is rigid with spin inertia `IW`; the spindle is fixed, moves on a prescribed path,
//! or carries a force. Forces reported are those the tire applies to the wheel.
//!
//! **Integrator.** Symplectic (semi-implicit) Euler with a fixed step: velocities first, then
//! positions with the new velocities. It is explicit; its stability limit
//! `dt < (2/ω_max)·(sqrt(1+ζ²) − ζ)` is computed from the highest natural frequency of the
//! linearised belt (power iteration) plus the tread's stiffness, and checked when the model is
//! built ([`FullModel::new`]). Symplectic Euler keeps the energy of the undamped system bounded.

#![allow(clippy::needless_range_loop)] // node, segment and element arrays are indexed together

use super::params::FullParams;
use super::road::Road;
use crate::error::{Error, Result};

/// Options of one model instance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelOptions {
    /// Time step, s. `None`: 10 µs, or 80 % of the stability limit if that is smaller.
    pub dt: Option<f64>,
    /// Structural and tread damping on (the tire file's damping ratios).
    pub damping: bool,
    /// Friction on; off means frictionless contact (no shear force).
    pub friction: bool,
}

impl Default for ModelOptions {
    fn default() -> Self {
        Self {
            dt: None,
            damping: true,
            friction: true,
        }
    }
}

/// Constants derived once from the parameters.
#[derive(Clone, Debug)]
pub struct Derived {
    /// Nodes.
    pub n: usize,
    /// Tread elements per segment.
    pub k: usize,
    /// Node mass, kg.
    pub m: f64,
    /// Reference directions `e_r(ψ_i) = (sin ψ_i, cos ψ_i)`.
    pub dir: Vec<[f64; 2]>,
    /// Sidewall radial / tangential stiffness per node, N/m.
    pub kr: f64,
    /// Tangential sidewall stiffness per node, N/m.
    pub kt: f64,
    /// Sidewall radial damper per node, N·s/m.
    pub cr: f64,
    /// Sidewall tangential damper per node, N·s/m.
    pub ct: f64,
    /// Follower line load, N/m.
    pub q: f64,
    /// Reference pretension, N.
    pub t0: f64,
    /// Unstretched segment length, m.
    pub l0: f64,
    /// Axial segment stiffness `EA/l0`, N/m.
    pub ka: f64,
    /// Bending stiffness `EI/L`, N·m/rad.
    pub bend_k: f64,
    /// Deformation damping rate `c_def`, 1/s (force `−c_def·m·w`).
    pub c_def: f64,
    /// Reference turning angle, rad.
    pub beta0: f64,
    /// Tread thickness, m.
    pub tread_len: f64,
    /// Tread radial stiffness per element, N/m.
    pub kn: f64,
    /// Tread shear stiffness per element, N/m.
    pub ks: f64,
    /// Tread radial damping per element, N·s/m.
    pub cn: f64,
    /// Tread shear damping per element, N·s/m.
    pub cs: f64,
    /// Contact area per element, m².
    pub area: f64,
    /// Sidewall height, m.
    pub h_sw: f64,
    /// Time step, s.
    pub dt: f64,
    /// Stability limit of the step, s.
    pub dt_limit: f64,
    /// Area enclosed by the reference belt, m² (zero of the pressure potential).
    pub area0: f64,
    /// The least friction coefficient of the law for pressures up to [`PRESSURE_CAP`].
    pub mu_floor: f64,
}

/// Contact pressure up to which [`Derived::mu_floor`] bounds the friction law from below, Pa.
pub const PRESSURE_CAP: f64 = 5.0e6;

/// The state of the model.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Time, s.
    pub t: f64,
    /// Node positions, m.
    pub pos: Vec<[f64; 2]>,
    /// Node velocities, m/s.
    pub vel: Vec<[f64; 2]>,
    /// Rim angle about +y, rad (positive: rolling forward).
    pub theta: f64,
    /// Rim spin rate, rad/s.
    pub omega: f64,
    /// Spindle (wheel centre) position, m.
    pub center: [f64; 2],
    /// Spindle velocity, m/s.
    pub center_vel: [f64; 2],
    /// Shear deflection of each tread element, m.
    pub tread_u: Vec<f64>,
    /// Whether each tread element was in contact at the last step.
    pub tread_contact: Vec<bool>,
}

impl State {
    /// The velocity of a point at `p` that moves with the spindle and turns about it at the
    /// rim's spin, m/s.
    #[inline]
    #[must_use]
    pub fn rigid_velocity(&self, p: [f64; 2]) -> [f64; 2] {
        let (rx, rz) = (p[0] - self.center[0], p[1] - self.center[1]);
        [
            self.center_vel[0] + self.omega * rz,
            self.center_vel[1] - self.omega * rx,
        ]
    }

    /// Sets the spindle moving at `center_vel` (m/s) and the rim and the whole belt turning
    /// rigidly about it at `omega` (rad/s, positive rolling forward): each node's velocity
    /// becomes that of the rigid motion; the positions stay as they are.
    pub fn roll_rigidly(&mut self, center_vel: [f64; 2], omega: f64) {
        self.center_vel = center_vel;
        self.omega = omega;
        for i in 0..self.pos.len() {
            let v = self.rigid_velocity(self.pos[i]);
            self.vel[i] = v;
        }
    }

    /// Whether every value is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.pos
            .iter()
            .chain(&self.vel)
            .all(|p| p[0].is_finite() && p[1].is_finite())
            && self.theta.is_finite()
            && self.omega.is_finite()
            && self
                .center
                .iter()
                .chain(&self.center_vel)
                .all(|v| v.is_finite())
    }
}

/// How the spindle moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Spindle {
    /// Held where it is.
    Fixed,
    /// Moves at a constant velocity, m/s.
    Velocity([f64; 2]),
    /// Free, of mass `mass` (kg), loaded by the external force `load` (N) besides the tire,
    /// with a viscous damper `damping` (N·s/m) to ground (a rig's actuator).
    Force {
        /// External force on the spindle, N.
        load: [f64; 2],
        /// Spindle mass, kg.
        mass: f64,
        /// Damper to ground, N·s/m.
        damping: f64,
    },
}

/// How the rim spins.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Spin {
    /// At the state's constant spin rate (prescribed).
    Prescribed,
    /// Free, with a drive (positive) or brake torque on the wheel, N·m.
    Free {
        /// Torque on the wheel about +y, N·m.
        torque: f64,
    },
}

/// Boundary conditions of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Control {
    /// Spindle motion.
    pub spindle: Spindle,
    /// Rim spin.
    pub spin: Spin,
    /// Mass-proportional damping of the belt's motion relative to the rim's rigid motion,
    /// 1/s (0 for dynamics; > 0 to settle quasistatic states).
    pub relax: f64,
}

/// What one step reports.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Output {
    /// Force the tire applies to the wheel, x, N.
    pub fx: f64,
    /// Force the tire applies to the wheel, z, N.
    pub fz: f64,
    /// Moment the tire applies to the wheel about +y, N·m.
    pub my: f64,
    /// Contact length along the road (extent of the tread elements in contact), m.
    pub contact_length: f64,
    /// Tread elements in contact.
    pub contact_elements: usize,
    /// Sum of tread normal forces, N.
    pub normal_force: f64,
    /// Sum of tread shear stiffness in stick contact, N/m (the footprint stiffness KFP).
    pub stick_shear_stiffness: f64,
}

/// Energy of the state, J.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energy {
    /// Kinetic energy of the belt and the rim spin.
    pub kinetic: f64,
    /// Elastic energy of the belt, sidewall and tread.
    pub elastic: f64,
    /// Potential of the follower pressure, `−q·(A − A0)`, zero for the reference belt.
    pub pressure: f64,
}

impl Energy {
    /// The total.
    #[must_use]
    pub fn total(&self) -> f64 {
        self.kinetic + self.elastic + self.pressure
    }
}

/// The full model: parameters, derived constants, road and options.
#[derive(Clone, Debug)]
pub struct FullModel {
    /// The parameters.
    pub params: FullParams,
    /// Derived constants.
    pub d: Derived,
    /// Options.
    pub options: ModelOptions,
    scratch: Scratch,
}

#[derive(Clone, Debug, Default)]
struct Scratch {
    force: Vec<[f64; 2]>,
    seg_t: Vec<[f64; 2]>,
    seg_len: Vec<f64>,
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

impl FullModel {
    /// Builds the model and checks the step size against the stability limit.
    ///
    /// # Errors
    /// A step size beyond the stability limit, or parameters that give a non-physical belt.
    pub fn new(params: FullParams, options: ModelOptions) -> Result<Self> {
        let n = params.segments;
        let nf = n as f64;
        let m = params.belt_mass / nf;
        let r = params.belt_radius;
        let c = params.ring;
        let dir: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let psi = std::f64::consts::TAU * i as f64 / nf;
                [psi.sin(), psi.cos()]
            })
            .collect();
        let q = c.c_i * params.belt_mass / std::f64::consts::TAU;
        let half = std::f64::consts::PI / nf;
        let chord = 2.0 * r * half.sin();
        let t0 = q * r * half.cos();
        let mprime = params.belt_mass / (std::f64::consts::TAU * r);
        let w_ext = ringtire::hz_to_rad_s(params.extension_frequency_hz);
        let ea = mprime * r * r * (w_ext * w_ext - c.c_r);
        if ea.is_nan() || ea <= 0.0 {
            return Err(Error::Model(
                "belt extension frequency too low for the sidewall stiffness".into(),
            ));
        }
        let l0 = chord / (1.0 + t0 / ea);
        let ka = ea / l0;
        let ei = c.c_b * params.belt_mass * r * r * r / std::f64::consts::TAU;
        // Damping from the modal damping ratios (see params.rs).
        let [w0, w1, w2] = params.ring_omegas();
        let [z0, z1, z2] = params.damping_ratios;
        // Modal damping of the ring, per unit mass: 2ζ_n·ω_n = (cr·n² + ct)/(n²+1) + c_def.
        let (ct_m, cr_m, c_def) = if options.damping {
            let ct_m = 2.0 * z0 * w0;
            let cr_m = (4.0 * z1 * w1 - ct_m).max(0.0);
            let c_def = (2.0 * z2 * w2 - (4.0 * cr_m + ct_m) / 5.0).max(0.0);
            (ct_m, cr_m, c_def)
        } else {
            (0.0, 0.0, 0.0)
        };
        let seg_arc = std::f64::consts::TAU * r / nf;
        let k = params.tread_per_segment;
        let area = params.tread_width * seg_arc / k as f64;
        let damp = if options.damping { 1.0 } else { 0.0 };
        let beta0 = -2.0 * half;
        let mut d = Derived {
            n,
            k,
            m,
            dir,
            kr: c.c_r * m,
            kt: c.c_t * m,
            cr: cr_m * m,
            ct: ct_m * m,
            q,
            t0,
            l0,
            ka,
            bend_k: ei / seg_arc,
            c_def,
            beta0,
            tread_len: params.tread_thickness,
            kn: params.tread_radial_stiffness * area,
            ks: params.tread_shear_stiffness * area,
            cn: damp * params.tread_radial_damping * area,
            cs: damp * params.tread_shear_damping * area,
            area,
            h_sw: r - params.rim_radius,
            dt: 1e-5,
            dt_limit: f64::INFINITY,
            area0: 0.5 * nf * r * r * (2.0 * half).sin(),
            mu_floor: params.friction_static.min(params.friction_sliding)
                * (PRESSURE_CAP / params.friction_reference_pressure)
                    .powf(-params.friction_pressure_exponent),
        };
        let scratch = Scratch {
            force: vec![[0.0; 2]; n],
            seg_t: vec![[0.0; 2]; n],
            seg_len: vec![0.0; n],
        };
        let mut model = Self {
            params,
            d: d.clone(),
            options,
            scratch,
        };
        let limit = model.stability_limit();
        d.dt_limit = limit;
        d.dt = match options.dt {
            Some(dt) => {
                if !(dt.is_finite() && dt > 0.0) {
                    return Err(Error::option(
                        "--dt",
                        format!("{dt} must be finite and > 0"),
                    ));
                }
                if dt > limit {
                    return Err(Error::option(
                        "--dt",
                        format!(
                            "{:.3} µs exceeds the explicit integrator's stability limit of {:.3} µs for \
                             N_s = {n} (highest belt frequency {:.0} Hz): the run would diverge. Use --dt {:.1}us or less",
                            dt * 1e6,
                            limit * 1e6,
                            2.0 / limit / std::f64::consts::TAU,
                            (0.8 * limit * 1e7).floor() / 10.0
                        ),
                    ));
                }
                dt
            }
            None => (1e-5_f64).min(0.8 * limit),
        };
        model.d = d;
        Ok(model)
    }

    /// The reference state: the undeformed belt around the spindle at `center`, spinning at
    /// `omega` (rad/s) as a rigid body, moving at `center_vel`.
    #[must_use]
    pub fn initial_state(&self, center: [f64; 2], center_vel: [f64; 2], omega: f64) -> State {
        let d = &self.d;
        let r = self.params.belt_radius;
        let pos: Vec<[f64; 2]> = d
            .dir
            .iter()
            .map(|e| [center[0] + r * e[0], center[1] + r * e[1]])
            .collect();
        let vel = pos
            .iter()
            .map(|p| {
                let (rx, rz) = (p[0] - center[0], p[1] - center[1]);
                [center_vel[0] + omega * rz, center_vel[1] - omega * rx]
            })
            .collect();
        State {
            t: 0.0,
            pos,
            vel,
            theta: 0.0,
            omega,
            center,
            center_vel,
            tread_u: vec![0.0; d.n * d.k],
            tread_contact: vec![false; d.n * d.k],
        }
    }

    /// The time step, s.
    #[must_use]
    pub fn dt(&self) -> f64 {
        self.d.dt
    }

    /// Structural forces on every node (belt, inflation, sidewall; no contact, no relax), the
    /// force on the wheel and the moment on the wheel. Used by the linearisation.
    pub fn structural_forces(&mut self, s: &State) -> (&[[f64; 2]], [f64; 2], f64) {
        let (fw, my) = self.structure_forces(s);
        (&self.scratch.force, fw, my)
    }

    /// Structural forces into `scratch.force`; returns (force on wheel, moment on wheel).
    fn structure_forces(&mut self, s: &State) -> ([f64; 2], f64) {
        let d = &self.d;
        let n = d.n;
        let f = &mut self.scratch.force;
        let seg_t = &mut self.scratch.seg_t;
        let seg_len = &mut self.scratch.seg_len;
        for v in f.iter_mut() {
            *v = [0.0; 2];
        }
        // Segments: axial tension and follower pressure.
        for j in 0..n {
            let a = s.pos[j];
            let b = s.pos[if j + 1 == n { 0 } else { j + 1 }];
            let dx = b[0] - a[0];
            let dz = b[1] - a[1];
            let l = (dx * dx + dz * dz).sqrt();
            let t = [dx / l, dz / l];
            seg_t[j] = t;
            seg_len[j] = l;
            let tension = d.ka * (l - d.l0);
            let jn = if j + 1 == n { 0 } else { j + 1 };
            // Pressure q on the segment, outward normal (−dz, dx)/l times length l.
            let px = -0.5 * d.q * dz;
            let pz = 0.5 * d.q * dx;
            f[j][0] += tension * t[0] + px;
            f[j][1] += tension * t[1] + pz;
            f[jn][0] += -tension * t[0] + px;
            f[jn][1] += -tension * t[1] + pz;
        }
        // Bending on the turning angle at each node.
        if d.bend_k != 0.0 {
            for j in 0..n {
                let jp = if j == 0 { n - 1 } else { j - 1 };
                let jn = if j + 1 == n { 0 } else { j + 1 };
                let (ta, la) = (seg_t[jp], seg_len[jp]);
                let (tb, lb) = (seg_t[j], seg_len[j]);
                // d(beta)/dp for the end nodes: rotate the segment by +90° over its length.
                let gn = [-tb[1] / lb, tb[0] / lb];
                let gp = [-ta[1] / la, ta[0] / la];
                let gj = [-gn[0] - gp[0], -gn[1] - gp[1]];
                let cross = ta[0] * tb[1] - ta[1] * tb[0];
                let dotp = ta[0] * tb[0] + ta[1] * tb[1];
                let moment = d.bend_k * (cross.atan2(dotp) - d.beta0);
                f[jn][0] -= moment * gn[0];
                f[jn][1] -= moment * gn[1];
                f[jp][0] -= moment * gp[0];
                f[jp][1] -= moment * gp[1];
                f[j][0] -= moment * gj[0];
                f[j][1] -= moment * gj[1];
            }
        }
        // Deformation damping: relative to the belt's mean velocity and mean spin.
        if d.c_def != 0.0 {
            let inv_n = 1.0 / n as f64;
            let (mut pc, mut vc) = ([0.0; 2], [0.0; 2]);
            for i in 0..n {
                pc[0] += s.pos[i][0];
                pc[1] += s.pos[i][1];
                vc[0] += s.vel[i][0];
                vc[1] += s.vel[i][1];
            }
            pc = [pc[0] * inv_n, pc[1] * inv_n];
            vc = [vc[0] * inv_n, vc[1] * inv_n];
            // Spin about +y: velocity (w·rz, −w·rx); w = Σ(rz·vx − rx·vz)/Σ|r|².
            let (mut num, mut den) = (0.0, 0.0);
            for i in 0..n {
                let (rx, rz) = (s.pos[i][0] - pc[0], s.pos[i][1] - pc[1]);
                let (vx, vz) = (s.vel[i][0] - vc[0], s.vel[i][1] - vc[1]);
                num += rz * vx - rx * vz;
                den += rx * rx + rz * rz;
            }
            let w = num / den;
            let c = d.c_def * d.m;
            for i in 0..n {
                let (rx, rz) = (s.pos[i][0] - pc[0], s.pos[i][1] - pc[1]);
                f[i][0] -= c * (s.vel[i][0] - vc[0] - w * rz);
                f[i][1] -= c * (s.vel[i][1] - vc[1] + w * rx);
            }
        }
        // Sidewall, in the rim's rotating frame.
        let (st, ctheta) = s.theta.sin_cos();
        let r = self.params.belt_radius;
        let beta = self.params.sidewall_progression;
        let inv_h2 = 1.0 / (d.h_sw * d.h_sw);
        let mut fw = [0.0; 2];
        let mut my = 0.0;
        for i in 0..n {
            let e0 = d.dir[i];
            let er = [e0[0] * ctheta + e0[1] * st, e0[1] * ctheta - e0[0] * st];
            let et = [er[1], -er[0]];
            let dx = s.pos[i][0] - s.center[0] - r * er[0];
            let dz = s.pos[i][1] - s.center[1] - r * er[1];
            let ur = dx * er[0] + dz * er[1];
            let ut = dx * et[0] + dz * et[1];
            let rv = [s.vel[i][0] - s.center_vel[0], s.vel[i][1] - s.center_vel[1]];
            let urd = dot(rv, er) + s.omega * ut;
            let utd = dot(rv, et) - s.omega * (r + ur);
            let fr = d.kr * ur * (1.0 + beta * ur * ur * inv_h2) + d.cr * urd;
            let ft = d.kt * ut + d.ct * utd;
            let fx = fr * er[0] + ft * et[0];
            let fz = fr * er[1] + ft * et[1];
            f[i][0] -= fx;
            f[i][1] -= fz;
            fw[0] += fx;
            fw[1] += fz;
            my += ft * (r + ur) - fr * ut;
        }
        (fw, my)
    }

    /// Adds the tread contact forces to `scratch.force` and advances the tread states.
    fn contact_forces(&mut self, s: &mut State, road: &Road) -> Output {
        let d = &self.d;
        let n = d.n;
        let k = d.k;
        let p = &self.params;
        let f = &mut self.scratch.force;
        let seg_t = &self.scratch.seg_t;
        let mut out = Output::default();
        let mut xmin = f64::INFINITY;
        let mut xmax = f64::NEG_INFINITY;
        // Coarse reject: anything above this clearance cannot touch.
        let reach = d.tread_len + road.max_height() + 1e-3;
        for j in 0..n {
            let jn = if j + 1 == n { 0 } else { j + 1 };
            let (a, b) = (s.pos[j], s.pos[jn]);
            let t = seg_t[j];
            let nrm = [-t[1], t[0]];
            let lowest = a[1].min(b[1]);
            let near = match road.surface {
                super::road::Surface::Flat => lowest < reach,
                super::road::Surface::Drum { .. } => {
                    road.local(a, s.t).1.min(road.local(b, s.t).1) < reach
                }
            };
            for e in 0..k {
                let idx = j * k + e;
                if !near {
                    s.tread_contact[idx] = false;
                    s.tread_u[idx] = 0.0;
                    continue;
                }
                let w = (e as f64 + 0.5) / k as f64;
                let base = [a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1])];
                let Some(hit) = road.ray_hit(base, nrm, d.tread_len, s.t) else {
                    s.tread_contact[idx] = false;
                    s.tread_u[idx] = 0.0;
                    continue;
                };
                let vb = [
                    s.vel[j][0] + w * (s.vel[jn][0] - s.vel[j][0]),
                    s.vel[j][1] + w * (s.vel[jn][1] - s.vel[j][1]),
                ];
                let rel = [
                    vb[0] - hit.surface_velocity[0],
                    vb[1] - hit.surface_velocity[1],
                ];
                let delta = d.tread_len - hit.distance;
                let delta_rate = dot(rel, nrm);
                let fn_ = (d.kn * delta + d.cn * delta_rate).max(0.0);
                let mut fs = 0.0;
                let slide = dot(rel, t);
                if self.options.friction && fn_ > 0.0 {
                    let u = if s.tread_contact[idx] {
                        s.tread_u[idx]
                    } else {
                        0.0
                    };
                    let trial = d.ks * u + d.cs * slide;
                    let pressure = (fn_ / d.area).max(1.0);
                    // Cheap test first: below the least friction the law can give at this
                    // pressure (up to PRESSURE_CAP), the element sticks whatever its slip speed.
                    let stick_for_sure =
                        pressure <= PRESSURE_CAP && trial.abs() <= d.mu_floor * fn_;
                    let limit = if stick_for_sure {
                        f64::INFINITY
                    } else {
                        let pf = if p.friction_pressure_exponent == 0.0 {
                            1.0
                        } else {
                            (pressure / p.friction_reference_pressure)
                                .powf(-p.friction_pressure_exponent)
                        };
                        let mu = (p.friction_sliding
                            + (p.friction_static - p.friction_sliding)
                                * (-slide.abs() / p.friction_sliding_velocity).exp())
                            * pf;
                        mu * fn_
                    };
                    if trial.abs() <= limit {
                        fs = trial;
                        s.tread_u[idx] = u + d.dt * slide;
                        out.stick_shear_stiffness += d.ks;
                    } else {
                        fs = limit.copysign(trial);
                        s.tread_u[idx] = (limit / d.ks).copysign(trial);
                    }
                } else {
                    s.tread_u[idx] = 0.0;
                }
                s.tread_contact[idx] = fn_ > 0.0;
                if fn_ > 0.0 {
                    out.contact_elements += 1;
                    out.normal_force += fn_;
                    xmin = xmin.min(base[0]);
                    xmax = xmax.max(base[0]);
                }
                let fx = -fn_ * nrm[0] - fs * t[0];
                let fz = -fn_ * nrm[1] - fs * t[1];
                f[j][0] += (1.0 - w) * fx;
                f[j][1] += (1.0 - w) * fz;
                f[jn][0] += w * fx;
                f[jn][1] += w * fz;
            }
        }
        if out.contact_elements > 0 {
            // Extent of the element centres plus one element's arc.
            out.contact_length =
                xmax - xmin + std::f64::consts::TAU * self.params.belt_radius / (n * k) as f64;
        }
        out
    }

    /// Advances the state by one step.
    pub fn step(&mut self, s: &mut State, road: &Road, ctl: &Control) -> Output {
        let (fw, my) = self.structure_forces(s);
        let mut out = self.contact_forces(s, road);
        out.fx = fw[0];
        out.fz = fw[1];
        out.my = my;
        let d = &self.d;
        let dt = d.dt;
        let inv_m = 1.0 / d.m;
        let f = &self.scratch.force;
        let relax = ctl.relax;
        // Moment of the relaxation forces' reaction on the rim, N·m about +y.
        let mut relax_moment = 0.0;
        for i in 0..d.n {
            let mut a = [f[i][0] * inv_m, f[i][1] * inv_m];
            if relax > 0.0 {
                let rx = s.pos[i][0] - s.center[0];
                let rz = s.pos[i][1] - s.center[1];
                let vr = s.rigid_velocity(s.pos[i]);
                let da = [relax * (s.vel[i][0] - vr[0]), relax * (s.vel[i][1] - vr[1])];
                a[0] -= da[0];
                a[1] -= da[1];
                // The damping acts between the belt and the rim: the rim takes the reaction.
                relax_moment += d.m * (rz * da[0] - rx * da[1]);
            }
            s.vel[i][0] += dt * a[0];
            s.vel[i][1] += dt * a[1];
            s.pos[i][0] += dt * s.vel[i][0];
            s.pos[i][1] += dt * s.vel[i][1];
        }
        if let Spin::Free { torque } = ctl.spin {
            s.omega += dt * (my + relax_moment + torque) / self.params.wheel_inertia;
        }
        s.theta += dt * s.omega;
        match ctl.spindle {
            Spindle::Fixed => s.center_vel = [0.0, 0.0],
            Spindle::Velocity(v) => {
                s.center_vel = v;
                s.center[0] += dt * v[0];
                s.center[1] += dt * v[1];
            }
            Spindle::Force {
                load,
                mass,
                damping,
            } => {
                s.center_vel[0] += dt * (fw[0] + load[0] - damping * s.center_vel[0]) / mass;
                s.center_vel[1] += dt * (fw[1] + load[1] - damping * s.center_vel[1]) / mass;
                s.center[0] += dt * s.center_vel[0];
                s.center[1] += dt * s.center_vel[1];
            }
        }
        s.t += dt;
        out
    }

    /// The energy of a state (tread contact energy included for elements in contact).
    #[must_use]
    pub fn energy(&self, s: &State) -> Energy {
        let d = &self.d;
        let n = d.n;
        let r = self.params.belt_radius;
        let mut e = Energy::default();
        for v in &s.vel {
            e.kinetic += 0.5 * d.m * dot(*v, *v);
        }
        e.kinetic += 0.5 * self.params.wheel_inertia * s.omega * s.omega;
        let mut area2 = 0.0;
        for j in 0..n {
            let a = s.pos[j];
            let b = s.pos[(j + 1) % n];
            let l = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            e.elastic += 0.5 * d.ka * (l - d.l0).powi(2);
            area2 += b[0] * a[1] - a[0] * b[1];
            if d.bend_k != 0.0 {
                let c = s.pos[(j + n - 1) % n];
                let ta = [a[0] - c[0], a[1] - c[1]];
                let tb = [b[0] - a[0], b[1] - a[1]];
                let beta = (ta[0] * tb[1] - ta[1] * tb[0]).atan2(dot(ta, tb));
                e.elastic += 0.5 * d.bend_k * (beta - d.beta0).powi(2);
            }
        }
        e.pressure = -d.q * (0.5 * area2 - d.area0);
        let (st, ct) = s.theta.sin_cos();
        let beta = self.params.sidewall_progression;
        for i in 0..n {
            let e0 = d.dir[i];
            let er = [e0[0] * ct + e0[1] * st, e0[1] * ct - e0[0] * st];
            let et = [er[1], -er[0]];
            let dd = [
                s.pos[i][0] - s.center[0] - r * er[0],
                s.pos[i][1] - s.center[1] - r * er[1],
            ];
            let ur = dot(dd, er);
            let ut = dot(dd, et);
            e.elastic += 0.5 * d.kr * ur * ur * (1.0 + 0.5 * beta * ur * ur / (d.h_sw * d.h_sw))
                + 0.5 * d.kt * ut * ut;
        }
        e
    }

    /// Stability limit of the explicit step, s: `(2/ω_max)·(sqrt(1+ζ²) − ζ)` with `ω_max` of
    /// the linearised free belt (power iteration) plus the tread's radial stiffness on a node.
    fn stability_limit(&mut self) -> f64 {
        let s0 = self.initial_state([0.0, 0.0], [0.0, 0.0], 0.0);
        let lam = super::linear::max_eigenvalue(self, &s0, 60);
        let d = &self.d;
        let tread = d.k as f64 * 0.5 * d.kn / d.m;
        let w = (lam + tread).sqrt();
        // Damping ratio of the fastest mode: sidewall dampers, bending damper and tread damper.
        let c_node = d.cr + d.ct + d.k as f64 * 0.5 * d.cn + d.c_def * d.m;
        let zeta = c_node / (2.0 * d.m * w);
        (2.0 / w) * ((1.0 + zeta * zeta).sqrt() - zeta)
    }
}
