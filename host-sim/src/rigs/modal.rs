//! `ringtire modal`: fixed spindle, unloaded.
//!
//! Non-rotating: linearised eigenanalysis of the full model (see [`crate::full::linear`]),
//! each mode beside the consistent ring formula (Eq. 3 in its consistent form, Eq. 10 for
//! torsion) and its damping ratio beside the tire file's. Rotating at `--spin-hz`: the rim
//! turns at a constant rate, the belt is settled in that state, then struck at one node; the
//! radial displacement field in the fixed frame is projected on `exp(-i·n·φ)` for each wave
//! number, and the spectrum of that complex amplitude shows the two branches of Eq. 8 as its
//! positive and negative peaks (the convention `w = A·exp(i(n·φ + ω·t))`).

#![allow(clippy::needless_range_loop)] // per-wave-number arrays are indexed together

use super::settle::RELAX;
use crate::cli::ModalArgs;
use crate::error::{Error, Result};
use crate::full::linear::{self, LinearMode};
use crate::full::{Control, FullModel, ModelOptions, Road, Spin, Spindle};
use crate::output::{Out, Table};
use crate::plot::{self, Chart, Series, Style};
use ringtire::{Formulation, Ring, dispersion, hz_to_rad_s, rad_s_to_hz};
use rustfft::{FftPlanner, num_complex::Complex};
use serde_json::{Value, json};

/// One frequency the rig reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModalResult {
    /// Wave number (0: torsion).
    pub wave_number: u32,
    /// `"standing"` (non-rotating), `"plus"` or `"minus"` (Eq. 8 branches).
    pub branch: &'static str,
    /// The full model's frequency, Hz (signed for the rotating branches).
    pub frequency_hz: f64,
    /// The ring formula's, Hz.
    pub reference_hz: f64,
    /// The full model's damping ratio (non-rotating only).
    pub damping_ratio: Option<f64>,
}

/// Non-rotating modes by eigenanalysis: torsion and n = 1..=max.
#[must_use]
pub fn standing(model: &mut FullModel, ring: &Ring, max: u32) -> Vec<ModalResult> {
    let all: Vec<LinearMode> = linear::modes(model);
    linear::ring_modes(&all, max as usize)
        .iter()
        .enumerate()
        .filter_map(|(n, m)| {
            m.map(|m| ModalResult {
                wave_number: n as u32,
                branch: "standing",
                frequency_hz: m.frequency_hz,
                reference_hz: ring.mode_frequency_hz(n as u32),
                damping_ratio: Some(m.damping_ratio),
            })
        })
        .collect()
}

/// Rotating modes by impulse response in the fixed frame, n = 1..=max, both branches.
/// Also returns the sampled spindle-force history `(t, fx, fz, my)`.
///
/// # Errors
/// Divergence, or no peak found for a branch.
pub fn rotating(
    model: &mut FullModel,
    ring: &Ring,
    spin_hz: f64,
    max: u32,
    duration: f64,
) -> Result<(Vec<ModalResult>, Vec<[f64; 4]>)> {
    let omega = hz_to_rad_s(spin_hz);
    let road = Road::flat();
    let r = model.params.belt_radius;
    // Far above the road: no contact.
    let c = [0.0, 10.0];
    let mut s = model.initial_state(c, [0.0, 0.0], omega);
    let settle_ctl = Control {
        spindle: Spindle::Fixed,
        spin: Spin::Prescribed,
        relax: RELAX,
    };
    let dt = model.dt();
    for _ in 0..(0.1 / dt).round() as usize {
        model.step(&mut s, &road, &settle_ctl);
    }
    // Strike one node radially and tangentially.
    s.vel[0][0] += 0.05;
    s.vel[0][1] += 0.1;
    let ctl = Control {
        spindle: Spindle::Fixed,
        spin: Spin::Prescribed,
        relax: 0.0,
    };
    let every = ((1e-4 / dt).round() as usize).max(1);
    let ts = dt * every as f64;
    let samples = (duration / ts).round() as usize;
    let nw = max as usize;
    let mut z: Vec<Vec<Complex<f64>>> = vec![Vec::with_capacity(samples); nw + 1];
    let mut hist = Vec::with_capacity(samples);
    let pb = super::progress(samples as u64, "modal");
    for k in 0..samples {
        let mut o = Default::default();
        for _ in 0..every {
            o = model.step(&mut s, &road, &ctl);
        }
        if k % 1000 == 0 {
            pb.set_position(k as u64);
            if !s.is_finite() {
                pb.finish_and_clear();
                return Err(Error::Model(
                    "the full model diverged in the modal run: reduce --dt".into(),
                ));
            }
        }
        let crate::full::Output { fx, fz, my, .. } = o;
        hist.push([s.t, fx, fz, my]);
        for (n, zn) in z.iter_mut().enumerate().skip(1) {
            let mut acc = Complex::new(0.0, 0.0);
            for p in &s.pos {
                let (dx, dz) = (p[0] - s.center[0], p[1] - s.center[1]);
                let w = (dx * dx + dz * dz).sqrt() - r;
                let phi = dx.atan2(dz);
                acc += Complex::from_polar(w, -(n as f64) * phi);
            }
            zn.push(acc / s.pos.len() as f64);
        }
    }
    pb.finish_and_clear();
    let len = samples.next_power_of_two() * 8;
    let mut planner = FftPlanner::new();
    let fft = planner.plan_fft_forward(len);
    let mut results = Vec::new();
    for n in 1..=nw {
        let mut buf: Vec<Complex<f64>> = vec![Complex::new(0.0, 0.0); len];
        let mean = z[n].iter().sum::<Complex<f64>>() / samples as f64;
        for (k, v) in z[n].iter().enumerate() {
            let w = 0.5 - 0.5 * (std::f64::consts::TAU * k as f64 / samples as f64).cos();
            buf[k] = (*v - mean) * w;
        }
        fft.process(&mut buf);
        let df = 1.0 / (len as f64 * ts);
        let mag: Vec<f64> = buf.iter().map(|c| c.norm()).collect();
        let f_still = ring.mode_frequency_hz(n as u32);
        let br = dispersion::fixed_frame(ring, n as f64, omega)
            .map_err(|e| Error::Model(e.to_string()))?;
        for (name, reference, sign) in [
            ("plus", rad_s_to_hz(br.plus), 1.0),
            ("minus", rad_s_to_hz(br.minus), -1.0),
        ] {
            // Search |f| in [0.5, 1.5]·f_still on the side of the branch's sign.
            let lo = ((0.5 * f_still) / df).floor() as usize;
            let hi = ((1.5 * f_still) / df).ceil() as usize;
            let idx = |k: usize| if sign > 0.0 { k } else { len - k };
            let best =
                (lo.max(1)..hi.min(len / 2)).max_by(|&a, &b| mag[idx(a)].total_cmp(&mag[idx(b)]));
            let Some(k) = best else {
                return Err(Error::Model(format!(
                    "modal: no peak for n = {n}, branch {name}"
                )));
            };
            // Parabolic refinement on the log magnitude.
            let (a, b, cc) = (
                mag[idx(k - 1)].max(1e-300).ln(),
                mag[idx(k)].max(1e-300).ln(),
                mag[idx(k + 1)].max(1e-300).ln(),
            );
            let den = a - 2.0 * b + cc;
            let off = if den.abs() > 0.0 {
                0.5 * (a - cc) / den
            } else {
                0.0
            };
            let f = sign * (k as f64 + off.clamp(-0.5, 0.5)) * df;
            results.push(ModalResult {
                wave_number: n as u32,
                branch: name,
                frequency_hz: f,
                reference_hz: reference,
                damping_ratio: None,
            });
        }
    }
    Ok((results, hist))
}

fn result_json(r: &ModalResult) -> Value {
    json!({
        "wave_number": r.wave_number,
        "branch": r.branch,
        "frequency_hz": r.frequency_hz,
        "reference_hz": r.reference_hz,
        "error_percent": 100.0 * (r.frequency_hz / r.reference_hz - 1.0),
        "damping_ratio": r.damping_ratio,
    })
}

/// Runs `ringtire modal`.
///
/// # Errors
/// Setup errors, divergence, a write error.
pub fn run(args: &ModalArgs) -> Result<()> {
    let out = Out {
        json: args.rig.common.json,
    };
    if !(args.spin_hz.is_finite() && args.spin_hz >= 0.0) {
        return Err(Error::option("--spin-hz", "must be finite and >= 0"));
    }
    if !(args.duration.is_finite() && args.duration >= 0.2) {
        return Err(Error::option("--duration", "must be at least 0.2 s"));
    }
    let rotating_run = args.spin_hz > 0.0;
    if args.rig.model == crate::cli::ModelArg::Reduced {
        return run_reduced(args, &out);
    }
    let mut rig = super::setup(
        &args.rig,
        ModelOptions {
            damping: !rotating_run,
            ..ModelOptions::default()
        },
    )?;
    let ring = Ring::new(rig.model.params.ring, Formulation::Consistent)
        .map_err(|e| Error::Model(e.to_string()))?;
    out.human(&format!(
        "modal rig, {} ({}): full model, N_s = {}, dt = {:.1} us, fixed spindle, unloaded",
        rig.tire.name,
        rig.tire.file,
        rig.model.params.segments,
        rig.model.dt() * 1e6
    ));
    let (results, hist) = if rotating_run {
        out.human(&format!(
            "rotating at {} Hz: impulse response over {} s, fixed-frame spectra of each wave number (damping off), against Eq. 8 and against the ring with its centrifugal tension",
            args.spin_hz, args.duration
        ));
        rotating(
            &mut rig.model,
            &ring,
            args.spin_hz,
            args.max_wave_number,
            args.duration,
        )?
    } else {
        out.human("non-rotating: linearised eigenanalysis, against the consistent ring formula (Eq. 3 consistent form, Eq. 10)");
        (
            standing(&mut rig.model, &ring, args.max_wave_number),
            Vec::new(),
        )
    };
    let file_damping = |n: u32| {
        rig.tire
            .modes
            .iter()
            .find(|m| m.wave_number == n)
            .and_then(|m| m.damping_ratio)
    };
    // Rotating, also against the ring that carries its centrifugal hoop tension, as the full
    // model's belt does (`dispersion::fixed_frame_centrifugal`; Eq. 8 leaves it out).
    let centrifugal = |r: &ModalResult| {
        if !rotating_run {
            return None;
        }
        dispersion::fixed_frame_centrifugal(
            &ring,
            f64::from(r.wave_number),
            hz_to_rad_s(args.spin_hz),
        )
        .ok()
        .map(|b| rad_s_to_hz(if r.branch == "minus" { b.minus } else { b.plus }))
    };
    let mut columns = vec![
        "n",
        "mode",
        "branch",
        "full model (Hz)",
        "ring formula (Hz)",
        "error (%)",
    ];
    if rotating_run {
        columns.extend(["with centrifugal tension (Hz)", "error (%)"]);
    }
    columns.extend(["damping (%)", "tire file (%)"]);
    let mut t = Table::new(&columns);
    for r in &results {
        let label = match r.wave_number {
            0 => "torsion".to_owned(),
            1 => "translation".to_owned(),
            n => format!("belt n = {n}"),
        };
        let mut row = vec![
            r.wave_number.to_string(),
            label,
            r.branch.to_owned(),
            format!("{:.2}", r.frequency_hz),
            format!("{:.2}", r.reference_hz),
            format!("{:+.2}", 100.0 * (r.frequency_hz / r.reference_hz - 1.0)),
        ];
        if let Some(c) = centrifugal(r) {
            row.push(format!("{c:.2}"));
            row.push(format!("{:+.2}", 100.0 * (r.frequency_hz / c - 1.0)));
        }
        row.push(
            r.damping_ratio
                .map_or("-".into(), |z| format!("{:.2}", 100.0 * z)),
        );
        row.push(
            file_damping(r.wave_number)
                .filter(|_| r.damping_ratio.is_some())
                .map_or("-".into(), |z| format!("{:.1}", 100.0 * z)),
        );
        t.row(row);
    }
    out.human(&t.render());
    let modes: Vec<Value> = results
        .iter()
        .map(|r| {
            let mut v = result_json(r);
            if let Some(c) = centrifugal(r) {
                v["centrifugal_reference_hz"] = json!(c);
                v["centrifugal_error_percent"] = json!(100.0 * (r.frequency_hz / c - 1.0));
            }
            v
        })
        .collect();
    out.json(&json!({
        "tire": rig.tire.name,
        "segments": rig.model.params.segments,
        "dt_s": rig.model.dt(),
        "spin_hz": args.spin_hz,
        "modes": modes,
    }));
    if let Some(path) = &args.rig.csv {
        if hist.is_empty() {
            out.warn("the non-rotating modal rig has no time history; --csv writes nothing (use --spin-hz)");
        } else {
            let mut h = super::History::new(&[]);
            h.rows = hist.iter().map(|r| r.to_vec()).collect();
            super::write_csv(path, "modal impulse response", &[("modal".into(), &h)])?;
        }
    }
    if let Some(path) = &args.rig.common.plot {
        let pick = |b: &str| {
            results
                .iter()
                .filter(|r| r.branch == b)
                .map(|r| (f64::from(r.wave_number), r.frequency_hz))
                .collect::<Vec<_>>()
        };
        let pick_ref = |b: &str| {
            results
                .iter()
                .filter(|r| r.branch == b)
                .map(|r| (f64::from(r.wave_number), r.reference_hz))
                .collect::<Vec<_>>()
        };
        let series = if rotating_run {
            vec![
                Series::new("full model, + branch", pick("plus"), Style::Markers),
                Series::new("full model, - branch", pick("minus"), Style::Markers),
                Series::new("Eq. 8, + branch", pick_ref("plus"), Style::Dashed),
                Series::new("Eq. 8, - branch", pick_ref("minus"), Style::Dashed),
            ]
        } else {
            vec![
                Series::new(
                    "full model (eigenanalysis)",
                    pick("standing"),
                    Style::Markers,
                ),
                Series::new(
                    "ring formula (Eq. 3 consistent, Eq. 10)",
                    pick_ref("standing"),
                    Style::Dashed,
                ),
            ]
        };
        plot::line_chart(
            path,
            &Chart {
                title: format!(
                    "Fixed-spindle modes, {}, {} Hz spin (Figs. 3/4, 7)",
                    rig.tire.name, args.spin_hz
                ),
                x_label: "circumferential wave number n (0: torsion)".into(),
                y_label: "frequency (Hz)".into(),
                series,
            },
        )?;
    }
    Ok(())
}

/// The reduced model's modes: the frequencies of its discrete transition matrix (no contact)
/// at `spin_hz`, torsion (non-rotating only) and n = 1..=max, each beside the consistent ring
/// formula (non-rotating) or Eq. 8 (rotating, both branches); with the tire file's `[reduced]
/// centrifugal_tension`, beside the rotating ring that carries it
/// ([`ringtire::dispersion::fixed_frame_centrifugal`]).
///
/// # Errors
/// A spin past the critical speed of Eq. 8 (where it is the reference).
pub fn reduced_results(
    su: &super::reduced::ReducedSetup,
    ring: &Ring,
    spin_hz: f64,
    max_wave_number: u32,
) -> Result<Vec<ModalResult>> {
    let (n_modes, _) = su.model.size();
    let spin = hz_to_rad_s(spin_hz);
    let max = (max_wave_number as usize).min(n_modes);
    let mut results = Vec::new();
    if spin == 0.0 {
        results.push(ModalResult {
            wave_number: 0,
            branch: "standing",
            frequency_hz: su.model.discrete_torsion_hz(),
            reference_hz: ring.mode_frequency_hz(0),
            damping_ratio: None,
        });
    }
    for n in 1..=max {
        let Some([plus, minus]) = su.model.discrete_frequencies_hz(n, spin) else {
            continue;
        };
        if spin == 0.0 {
            results.push(ModalResult {
                wave_number: n as u32,
                branch: "standing",
                frequency_hz: plus,
                reference_hz: ring.mode_frequency_hz(n as u32),
                damping_ratio: None,
            });
        } else {
            let b = if su.tire.reduced_centrifugal_tension {
                dispersion::fixed_frame_centrifugal(ring, n as f64, spin)
            } else {
                dispersion::fixed_frame(ring, n as f64, spin)
            }
            .map_err(|e| Error::Model(e.to_string()))?;
            results.push(ModalResult {
                wave_number: n as u32,
                branch: "plus",
                frequency_hz: plus,
                reference_hz: rad_s_to_hz(b.plus),
                damping_ratio: None,
            });
            results.push(ModalResult {
                wave_number: n as u32,
                branch: "minus",
                frequency_hz: minus,
                reference_hz: rad_s_to_hz(b.minus),
                damping_ratio: None,
            });
        }
    }
    Ok(results)
}

/// The reduced model's modal rig: the frequencies of its discrete transition matrix (no
/// contact), each against the consistent ring formula, Eq. 8, or the ring with its
/// centrifugal tension.
fn run_reduced(args: &ModalArgs, out: &Out) -> Result<()> {
    let su = super::reduced::setup(&args.rig)?;
    let (n_modes, m) = su.model.size();
    let ring = Ring::new(su.tire.ring.coefficients(), Formulation::Consistent)
        .map_err(|e| Error::Model(e.to_string()))?;
    out.human(&format!(
        "modal rig, {} ({}): reduced model, N = {n_modes}, M = {m}, {} Hz; frequencies of the discrete transition matrix, fixed spindle, no contact{}",
        su.tire.name,
        su.tire.file,
        args.rig.rate_hz,
        if args.spin_hz == 0.0 {
            ""
        } else if su.tire.reduced_centrifugal_tension {
            "; rotating against the ring with its centrifugal tension ([reduced] centrifugal_tension)"
        } else {
            "; rotating against Eq. 8"
        }
    ));
    let results = reduced_results(&su, &ring, args.spin_hz, args.max_wave_number)?;
    let mut t = Table::new(&[
        "n",
        "branch",
        "reduced model (Hz)",
        "ring formula (Hz)",
        "error (%)",
    ]);
    for r in &results {
        t.row(vec![
            r.wave_number.to_string(),
            r.branch.to_owned(),
            format!("{:.3}", r.frequency_hz),
            format!("{:.3}", r.reference_hz),
            format!("{:+.4}", 100.0 * (r.frequency_hz / r.reference_hz - 1.0)),
        ]);
    }
    out.human(&t.render());
    out.json(&json!({
        "tire": su.tire.name,
        "model": "reduced",
        "n": n_modes,
        "m": m,
        "rate_hz": args.rig.rate_hz,
        "spin_hz": args.spin_hz,
        "modes": results.iter().map(result_json).collect::<Vec<_>>(),
    }));
    if args.rig.csv.is_some() || args.rig.common.plot.is_some() {
        out.warn("the reduced modal rig reports the discrete system's frequencies only; --csv and --plot write nothing");
    }
    Ok(())
}
