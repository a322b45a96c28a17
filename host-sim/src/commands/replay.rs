//! `ringtire replay`: the host side of the firmware's QEMU replay (`firmware-example/`).
//!
//! - `ringtire replay export --out inputs.bin` records the input frames of a cleat run (the
//!   reduced model's 30 km/h cleat scenario: a 10 mm semicircular cleat 3 m ahead, spindle at
//!   a fixed height, prescribed spin on the first step, free wheel after), with the road, in
//!   the inputs file of [`ringtire_frame::replay`].
//! - `ringtire replay check --inputs inputs.bin --trace trace.bin --outputs outputs.bin` runs
//!   the same f32 model on the very same decoded frames and compares, step by step, the bits
//!   of the firmware's outputs (NaNs made canonical) and its output frames' bytes.

use crate::error::{Error, Result};
use crate::output::Out;
use crate::tire_file::TireFile;
use ringtire::reduced::{
    Coefficients, DEFAULT_M, DEFAULT_N, Output, SampledRoad, Spin, State, step,
};
use ringtire_frame::replay::{InputsHeader, TraceHeader, TraceRecord};
use ringtire_frame::{InputFrame, OutputFrame, crc32};
use serde_json::json;
use std::path::{Path, PathBuf};

/// `ringtire replay`.
#[derive(Debug, clap::Args)]
pub struct ReplayArgs {
    /// What to do.
    #[command(subcommand)]
    pub action: ReplayAction,
}

/// `ringtire replay export|check`.
#[derive(Debug, clap::Subcommand)]
pub enum ReplayAction {
    /// Write the recorded input frames of the cleat scenario, with its road.
    Export(ReplayExportArgs),
    /// Compare the firmware's trace and output frames with this host's f32 run.
    Check(ReplayCheckArgs),
}

/// `ringtire replay export`.
// The doc comments are clap's `--help` text, with each unit in brackets (`[Hz]`), not links.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Debug, clap::Args)]
pub struct ReplayExportArgs {
    /// The inputs file to write.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Rolling speed [km/h].
    #[arg(long, value_name = "KMH", default_value_t = 30.0)]
    pub speed_kmh: f64,
    /// Number of steps (input frames).
    #[arg(long, value_name = "N", default_value_t = 9_000)]
    pub steps: u32,
    /// Step rate the firmware runs at [Hz]: the frames' spindle positions are 1/rate apart.
    #[arg(long, value_name = "HZ", default_value_t = 10_000.0)]
    pub rate_hz: f64,
    /// Insert two transmission faults, which the node must count and ignore: frame
    /// [`FAULT_CRC_AT`] arrives with one bit flipped (bad CRC), and the sequence numbers skip one
    /// from frame [`FAULT_GAP_AT`] on (a sequence gap).
    #[arg(long)]
    pub faults: bool,
}

/// With `--faults`: the frame sent with a flipped bit.
pub const FAULT_CRC_AT: u32 = 1000;
/// With `--faults`: the first frame after the skipped sequence number.
pub const FAULT_GAP_AT: u32 = 2000;

/// `ringtire replay check`.
// The doc comments are clap's `--help` text, with each unit in brackets (`[Hz]`), not links.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Debug, clap::Args)]
pub struct ReplayCheckArgs {
    /// The inputs file the firmware replayed (`ringtire replay export`).
    #[arg(long, value_name = "FILE")]
    pub inputs: PathBuf,
    /// The firmware's trace file (raw f32 bits of every output).
    #[arg(long, value_name = "FILE")]
    pub trace: PathBuf,
    /// The firmware's output frames.
    #[arg(long, value_name = "FILE")]
    pub outputs: PathBuf,
    /// Tire file the firmware's coefficients were exported from (default: the bundled
    /// P235/75R17), or bundled:NAME.
    #[arg(long, value_name = "FILE")]
    pub tire: Option<String>,
    /// Step rate the coefficients were exported for [Hz].
    #[arg(long, value_name = "HZ", default_value_t = 10_000.0)]
    pub rate_hz: f64,
    /// Ring modes N the coefficients were exported for.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_N)]
    pub modes: usize,
    /// Contact elements M the coefficients were exported for.
    #[arg(long, value_name = "M", default_value_t = DEFAULT_M)]
    pub elements: usize,
    /// Print one JSON document on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs `ringtire replay`.
///
/// # Errors
/// Bad options, unreadable or malformed files, and (for `check`) any difference between the
/// firmware and the host.
pub fn run(args: &ReplayArgs) -> Result<()> {
    match &args.action {
        ReplayAction::Export(a) => export(a),
        ReplayAction::Check(a) => check_command(a),
    }
}

/// The cleat scenario's road: a 10 mm semicircular cleat centred at x = 3 m, sampled every
/// 0.25 mm (as `host-sim/examples/f32_bits.rs`).
fn cleat_road() -> (f32, f32, Vec<f32>) {
    let heights = (0..=80)
        .map(|i| {
            let x = (i as f32) * 0.000_25 - 0.01;
            (0.01f32 * 0.01 - x * x).max(0.0).sqrt()
        })
        .collect();
    (3.0 - 0.01, 0.000_25, heights)
}

/// The bytes of the inputs file of the cleat scenario, `steps` frames `1/rate_hz` s apart, with
/// the transmission faults of `--faults` if `faults`.
///
/// # Errors
/// A speed outside 1..=200 km/h, no steps, or a rate outside the supported range.
pub fn scenario(speed_kmh: f64, steps: u32, rate_hz: f64, faults: bool) -> Result<Vec<u8>> {
    if !(speed_kmh.is_finite() && (1.0..=200.0).contains(&speed_kmh)) {
        return Err(Error::option(
            "--speed-kmh",
            format!("{speed_kmh} km/h is outside 1..=200 km/h"),
        ));
    }
    if steps == 0 {
        return Err(Error::option("--steps", "give at least one step"));
    }
    let (lowest, highest) = ringtire::reduced::coefficients::RATE_RANGE_HZ;
    if !(rate_hz.is_finite() && (lowest..=highest).contains(&rate_hz)) {
        return Err(Error::option(
            "--rate-hz",
            format!("{rate_hz} Hz is outside the supported {lowest}..={highest} Hz"),
        ));
    }
    // The step, s (at 10 kHz the same f32 as the literal 1e-4 of `f32_bits`).
    let dt = (1.0 / rate_hz) as f32;
    let (x0, dx, heights) = cleat_road();
    let road_bytes: Vec<u8> = heights.iter().flat_map(|h| h.to_le_bytes()).collect();
    let header = InputsHeader {
        steps,
        road_x0: x0,
        road_dx: dx,
        road_samples: heights.len() as u32,
        road_crc: crc32(&road_bytes),
    };
    let mut out = header.encode().to_vec();
    out.extend_from_slice(&road_bytes);
    let v = (speed_kmh / 3.6) as f32;
    let z = 0.392f32 - 0.0145;
    for i in 0..steps {
        let x = v * (i as f32) * dt;
        let spin = if i == 0 {
            Spin::Speed(v / 0.371)
        } else {
            Spin::Torque(0.0)
        };
        let seq = i + 1 + u32::from(faults && i >= FAULT_GAP_AT);
        let f = InputFrame::from_f32(seq, [x, z], [v, 0.0], spin, 1.0)
            .map_err(|e| Error::Model(format!("step {i}: cannot encode the input frame: {e}")))?;
        let mut bytes = f.encode();
        if faults && i == FAULT_CRC_AT {
            bytes[20] ^= 0x04;
        }
        out.extend_from_slice(&bytes);
    }
    Ok(out)
}

fn export(a: &ReplayExportArgs) -> Result<()> {
    let bytes = scenario(a.speed_kmh, a.steps, a.rate_hz, a.faults)?;
    crate::output_file::write(&a.out, &bytes)?;
    Out { json: false }.human(&format!(
        "replay inputs: cleat scenario at {} km/h, {} steps at {} Hz{} ({} bytes) -> {}",
        a.speed_kmh,
        a.steps,
        a.rate_hz,
        if a.faults {
            format!(", with a bad CRC at frame {FAULT_CRC_AT} and a sequence gap at frame {FAULT_GAP_AT}")
        } else {
            String::new()
        },
        bytes.len(),
        a.out.display()
    ));
    Ok(())
}

/// A parsed inputs file.
pub struct Inputs {
    /// The header.
    pub header: InputsHeader,
    /// Road heights, m.
    pub road: Vec<f32>,
    /// The input frames' bytes.
    pub frames: Vec<[u8; InputFrame::LEN]>,
}

/// Parses an inputs file.
///
/// # Errors
/// A bad header, road checksum or length, naming `file`.
pub fn parse_inputs(file: &str, b: &[u8]) -> Result<Inputs> {
    let bad = |m: String| Error::Model(format!("{file}: {m}"));
    let head: [u8; InputsHeader::LEN] = b
        .get(..InputsHeader::LEN)
        .and_then(|h| h.try_into().ok())
        .ok_or_else(|| bad("too short for the header".into()))?;
    let header = InputsHeader::decode(&head).map_err(|e| bad(e.to_string()))?;
    let road_end = InputsHeader::LEN + 4 * header.road_samples as usize;
    let road_bytes = b
        .get(InputsHeader::LEN..road_end)
        .ok_or_else(|| bad("the road samples are cut short".into()))?;
    if crc32(road_bytes) != header.road_crc {
        return Err(bad("the road samples' CRC-32 does not match".into()));
    }
    let road = road_bytes
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    let rest = &b[road_end..];
    let want = header.steps as usize * InputFrame::LEN;
    if rest.len() != want {
        return Err(bad(format!(
            "{} bytes of input frames, the header's {} steps need {want}",
            rest.len(),
            header.steps
        )));
    }
    let frames = rest
        .chunks_exact(InputFrame::LEN)
        .filter_map(|c| c.try_into().ok())
        .collect();
    Ok(Inputs {
        header,
        road,
        frames,
    })
}

/// The outcome of a comparison.
#[derive(Debug, Default)]
pub struct CheckReport {
    /// Steps compared.
    pub steps: usize,
    /// Steps whose output bits differ.
    pub bit_mismatches: usize,
    /// Steps whose output frame bytes differ.
    pub frame_mismatches: usize,
    /// Steps whose sequence number differs.
    pub seq_mismatches: usize,
    /// First differing steps, described.
    pub first: Vec<String>,
    /// Largest Fz of the host run, N.
    pub peak_fz: f32,
    /// Steps with NaN outputs (compared as the canonical NaN).
    pub nan_steps: usize,
    /// Input frames that fail to decode (bad CRC or malformed), which the node must ignore.
    pub rejected_frames: usize,
    /// Input frames out of sequence, which the node must ignore.
    pub rejected_gaps: usize,
}

impl CheckReport {
    /// Whether everything agrees.
    #[must_use]
    pub fn ok(&self) -> bool {
        self.bit_mismatches == 0 && self.frame_mismatches == 0 && self.seq_mismatches == 0
    }
}

/// Compares the firmware's trace and output frames with a host f32 run on the same inputs.
///
/// # Errors
/// Malformed files, coefficients other than the host's, or different numbers of steps.
pub fn check<const N: usize, const M: usize>(
    coeffs: &Coefficients<f32, N, M>,
    inputs: &Inputs,
    trace: &[u8],
    outputs: &[u8],
) -> Result<CheckReport> {
    let head: [u8; TraceHeader::LEN] = trace
        .get(..TraceHeader::LEN)
        .and_then(|h| h.try_into().ok())
        .ok_or_else(|| Error::Model("trace: too short for the header".into()))?;
    let th = TraceHeader::decode(&head).map_err(|e| Error::Model(format!("trace: {e}")))?;
    let host_crc = coeffs.payload_crc();
    if (usize::from(th.n), usize::from(th.m)) != (N, M) || th.coefficients_crc != host_crc {
        return Err(Error::Model(format!(
            "trace: the firmware stepped N = {}, M = {} coefficients with CRC-32 {:#010x}; the host's are N = {N}, M = {M}, CRC-32 {host_crc:#010x}: export them again, or give the size and rate they were exported for (--modes, --elements, --rate-hz)",
            th.n, th.m, th.coefficients_crc
        )));
    }
    // The node's rule (firmware-example/src/node.rs, written again here from its docs): a frame
    // that does not decode is ignored and counts as the expected number; a frame out of
    // sequence is ignored and restarts the sequence.
    let mut accepted = Vec::with_capacity(inputs.frames.len());
    let mut expected: Option<u32> = None;
    let mut r = CheckReport::default();
    for frame in &inputs.frames {
        match InputFrame::decode(frame) {
            Err(_) => {
                r.rejected_frames += 1;
                expected = expected.map(|e| e.wrapping_add(1));
            }
            Ok(f) => {
                let gap = expected.is_some_and(|e| e != f.seq);
                expected = Some(f.seq.wrapping_add(1));
                if gap {
                    r.rejected_gaps += 1;
                } else {
                    accepted.push(f);
                }
            }
        }
    }
    let records = &trace[TraceHeader::LEN..];
    let n = accepted.len();
    if records.len() != n * TraceRecord::LEN || outputs.len() != n * OutputFrame::LEN {
        return Err(Error::Model(format!(
            "the firmware wrote {} trace records and {} output frames (of {} and {} bytes) for {n} accepted input frames",
            records.len() as f64 / TraceRecord::LEN as f64,
            outputs.len() as f64 / OutputFrame::LEN as f64,
            TraceRecord::LEN,
            OutputFrame::LEN
        )));
    }
    let road = SampledRoad::new(inputs.header.road_x0, inputs.header.road_dx, &inputs.road)
        .ok_or_else(|| Error::Model("inputs: the road is not valid".into()))?;
    let mut s = State::<f32, N, M>::rest();
    r.steps = n;
    for (i, ((f, rec), out)) in accepted
        .iter()
        .zip(records.chunks_exact(TraceRecord::LEN))
        .zip(outputs.chunks_exact(OutputFrame::LEN))
        .enumerate()
    {
        let o: Output<f32> = step(coeffs, &mut s, &f.model_input(&road));
        r.peak_fz = r.peak_fz.max(o.fz);
        let host = TraceRecord::new(f.seq, &o);
        let rec: [u8; TraceRecord::LEN] = rec.try_into().unwrap_or([0xFF; TraceRecord::LEN]);
        let fw = TraceRecord::decode(&rec)
            .map_err(|e| Error::Model(format!("trace: record {i}: {e}")))?;
        if host.bits.iter().any(|b| f32::from_bits(*b).is_nan()) {
            r.nan_steps += 1;
        }
        let mut why = Vec::new();
        if fw.seq != f.seq {
            r.seq_mismatches += 1;
            why.push(format!("sequence {} (expected {})", fw.seq, f.seq));
        }
        if fw.canonical_bits() != host.canonical_bits() || fw.flags != host.flags {
            r.bit_mismatches += 1;
            why.push(format!(
                "firmware {:?} flags {:#x}, host {:?} flags {:#x}",
                fw.output(),
                fw.flags,
                o,
                host.flags
            ));
        }
        if out != OutputFrame::from_output(f.seq, &o).encode().as_slice() {
            r.frame_mismatches += 1;
            why.push("output frame bytes differ".into());
        }
        if !why.is_empty() && r.first.len() < 5 {
            r.first.push(format!("step {i}: {}", why.join("; ")));
        }
    }
    Ok(r)
}

fn read(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })
}

fn check_command(a: &ReplayCheckArgs) -> Result<()> {
    crate::reduced_host::with_size!((a.modes, a.elements), check_sized(a))
}

fn check_sized<const N: usize, const M: usize>(a: &ReplayCheckArgs) -> Result<()> {
    let tire = TireFile::load_or_default(a.tire.as_deref())?;
    let p = crate::reduced_host::params_from_tire(&tire)?;
    let coeffs = Coefficients::<f32, N, M>::new(&p, a.rate_hz)
        .map_err(|e| Error::Model(format!("{}: reduced-model coefficients: {e}", tire.file)))?;
    let inputs = parse_inputs(&a.inputs.display().to_string(), &read(&a.inputs)?)?;
    let r = check(&coeffs, &inputs, &read(&a.trace)?, &read(&a.outputs)?)?;
    let out = Out { json: a.json };
    let mut text = format!(
        "replay check: {} steps, firmware against host f32 (N = {N}, M = {M}, {} Hz, coefficients CRC-32 {:#010x})\n\
         output bits (fx fz my contact_length rolling_radius spin, flags): {} mismatches\n\
         output frame bytes: {} mismatches; sequence numbers: {} mismatches\n\
         steps with NaN outputs (compared canonically): {}; host peak Fz {:.1} N\n\
         input frames ignored, as the node must: {} that do not decode, {} out of sequence",
        r.steps,
        a.rate_hz,
        coeffs.payload_crc(),
        r.bit_mismatches,
        r.frame_mismatches,
        r.seq_mismatches,
        r.nan_steps,
        r.peak_fz,
        r.rejected_frames,
        r.rejected_gaps
    );
    for f in &r.first {
        text.push_str(&format!("\n  {f}"));
    }
    out.human(&text);
    out.json(&json!({
        "steps": r.steps,
        "bit_mismatches": r.bit_mismatches,
        "frame_mismatches": r.frame_mismatches,
        "seq_mismatches": r.seq_mismatches,
        "nan_steps": r.nan_steps,
        "rejected_frames": r.rejected_frames,
        "rejected_gaps": r.rejected_gaps,
        "peak_fz_n": r.peak_fz,
        "n": N,
        "m": M,
        "rate_hz": a.rate_hz,
        "coefficients_crc32": format!("{:#010x}", coeffs.payload_crc()),
        "identical": r.ok(),
    }));
    if r.ok() {
        Ok(())
    } else {
        Err(Error::Rejected(format!(
            "replay check: the firmware's outputs differ from the host's in {} of {} steps",
            r.bit_mismatches
                .max(r.frame_mismatches)
                .max(r.seq_mismatches),
            r.steps
        )))
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn coeffs() -> Coefficients<f32, DEFAULT_N, DEFAULT_M> {
        let tire = TireFile::load_or_default(None).unwrap();
        let p = crate::reduced_host::params_from_tire(&tire).unwrap();
        Coefficients::new(&p, 10_000.0).unwrap()
    }

    /// A stand-in for the firmware written independently of [`check`]: it steps the model
    /// with its own road and inputs (the scenario in f32, not decoded from the file).
    fn firmware_like<const N: usize, const M: usize>(
        c: &Coefficients<f32, N, M>,
        steps: u32,
        dt: f32,
    ) -> (Vec<u8>, Vec<u8>) {
        let (x0, dx, h) = cleat_road();
        let road = SampledRoad::new(x0, dx, &h).unwrap();
        let mut s = State::rest();
        let mut trace = TraceHeader {
            n: N as u16,
            m: M as u16,
            coefficients_crc: c.payload_crc(),
        }
        .encode()
        .to_vec();
        let mut outs = Vec::new();
        let v = (30.0f64 / 3.6) as f32;
        for i in 0..steps {
            let x = v * (i as f32) * dt;
            let spin = if i == 0 {
                Spin::Speed(v / 0.371)
            } else {
                Spin::Torque(0.0)
            };
            // x and z quantised as the frame does: the frame's resolution is finer than f32's
            // here, so the f32 value comes back.
            let f = InputFrame::from_f32(i + 1, [x, 0.392 - 0.0145], [v, 0.0], spin, 1.0).unwrap();
            let o = step(c, &mut s, &f.model_input(&road));
            trace.extend_from_slice(&TraceRecord::new(i + 1, &o).encode());
            outs.extend_from_slice(&OutputFrame::from_output(i + 1, &o).encode());
        }
        (trace, outs)
    }

    #[test]
    fn identical_runs_agree_and_one_flipped_bit_is_found() {
        let c = coeffs();
        let steps = 400;
        let inputs = parse_inputs("inputs", &scenario(30.0, steps, 1e4, false).unwrap()).unwrap();
        assert_eq!(inputs.frames.len(), steps as usize);
        let (trace, outs) = firmware_like(&c, steps, 1e-4);
        let r = check(&c, &inputs, &trace, &outs).unwrap();
        assert!(r.ok(), "{r:?}");
        assert!(r.peak_fz > 1000.0, "the tire carries load: {r:?}");
        // One bit of fz of step 300 flipped: one bit mismatch, frames still equal or not.
        let mut t = trace.clone();
        t[TraceHeader::LEN + 300 * TraceRecord::LEN + 8] ^= 1;
        let r = check(&c, &inputs, &t, &outs).unwrap();
        assert_eq!(r.bit_mismatches, 1);
        assert!(r.first[0].starts_with("step 300"), "{:?}", r.first);
        // One output frame byte changed.
        let mut o = outs.clone();
        o[17 * OutputFrame::LEN + 20] ^= 0x40;
        let r = check(&c, &inputs, &trace, &o).unwrap();
        assert_eq!((r.bit_mismatches, r.frame_mismatches), (0, 1));
        // A missing step is an error, not a pass.
        assert!(check(&c, &inputs, &trace[..trace.len() - TraceRecord::LEN], &outs).is_err());
        // Other coefficients are refused.
        let mut t = trace.clone();
        t[12] ^= 1;
        assert!(check(&c, &inputs, &t, &outs).is_err());
    }

    /// Another size and rate: the scenario's frames are 1/rate apart, and the check takes the
    /// coefficients of that size.
    #[test]
    fn a_smaller_model_at_its_own_rate_agrees() {
        let tire = TireFile::load_or_default(None).unwrap();
        let p = crate::reduced_host::params_from_tire(&tire).unwrap();
        let c = Coefficients::<f32, 12, 24>::new(&p, 2500.0).unwrap();
        let inputs = parse_inputs("inputs", &scenario(30.0, 300, 2500.0, false).unwrap()).unwrap();
        let (trace, outs) = firmware_like(&c, 300, 4e-4);
        let r = check(&c, &inputs, &trace, &outs).unwrap();
        assert!(r.ok() && r.peak_fz > 1000.0, "{r:?}");
        // The default size's coefficients are refused for this trace.
        assert!(check(&coeffs(), &inputs, &trace, &outs).is_err());
        assert!(scenario(30.0, 10, 500.0, false).is_err());
    }

    #[test]
    fn the_faults_are_where_they_are_said_to_be() {
        let inputs = parse_inputs("inputs", &scenario(30.0, 2100, 1e4, true).unwrap()).unwrap();
        let decoded: Vec<_> = inputs.frames.iter().map(InputFrame::decode).collect();
        let bad: Vec<usize> = (0..decoded.len())
            .filter(|&i| decoded[i].is_err())
            .collect();
        assert_eq!(bad, [FAULT_CRC_AT as usize]);
        let at = FAULT_GAP_AT as usize;
        assert_eq!(decoded[at - 1].unwrap().seq, FAULT_GAP_AT);
        assert_eq!(decoded[at].unwrap().seq, FAULT_GAP_AT + 2);
        // An empty firmware run of these inputs: the check expects 2098 accepted frames.
        let c = coeffs();
        let trace = TraceHeader {
            n: DEFAULT_N as u16,
            m: DEFAULT_M as u16,
            coefficients_crc: c.payload_crc(),
        }
        .encode();
        let e = check(&c, &inputs, &trace, &[]).unwrap_err().to_string();
        assert!(e.contains("for 2098 accepted input frames"), "{e}");
    }

    #[test]
    fn damaged_inputs_files_are_refused() {
        let b = scenario(30.0, 10, 1e4, false).unwrap();
        assert!(parse_inputs("f", &b[..b.len() - 1]).is_err());
        let mut bad = b.clone();
        bad[InputsHeader::LEN + 5] ^= 1;
        assert!(parse_inputs("f", &bad).is_err());
        assert!(parse_inputs("f", &b[..10]).is_err());
        assert!(scenario(0.0, 10, 1e4, false).is_err());
        assert!(scenario(30.0, 0, 1e4, false).is_err());
    }
}
