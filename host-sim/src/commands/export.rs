//! `ringtire export`: the reduced model's coefficients for a target, as Rust source (a `static`
//! that is bit-identical to the coefficients built here) and/or as a checked binary blob (see
//! [`ringtire::reduced::blob`]).

use crate::error::{Error, Result};
use crate::output::Out;
use crate::tire_file::TireFile;
use ringtire::float::Float;
use ringtire::reduced::coefficients::RATE_RANGE_HZ;
use ringtire::reduced::{BlobScalar, CoefficientError, Coefficients, DEFAULT_M, DEFAULT_N};
use serde_json::json;
use std::path::PathBuf;

/// The name of the `static` in the generated Rust source.
pub const STATIC_NAME: &str = "COEFFICIENTS";

/// `ringtire export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// Tire file (default: the bundled P235/75R17), or bundled:NAME.
    #[arg(long, value_name = "FILE")]
    pub tire: Option<String>,
    /// Step rate the coefficients are built and checked for, Hz (1000 to 50000).
    #[arg(long, value_name = "HZ", default_value_t = 10_000.0)]
    pub rate_hz: f64,
    /// Ring modes N (a supported size with --elements; see `ringtire compare`).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_N)]
    pub modes: usize,
    /// Contact elements M.
    #[arg(long, value_name = "M", default_value_t = DEFAULT_M)]
    pub elements: usize,
    /// Write Rust source defining `pub static COEFFICIENTS: ringtire::reduced::Coefficients<..>`
    /// (no_std; `include!` it in the firmware).
    #[arg(long, value_name = "OUT.rs")]
    pub rust: Option<PathBuf>,
    /// Write the binary blob (32-byte header with CRC-32, then the payload), for
    /// `Coefficients::from_blob`.
    #[arg(long, value_name = "OUT.bin")]
    pub blob: Option<PathBuf>,
    /// Export f64 coefficients instead of f32.
    #[arg(long = "f64")]
    pub f64: bool,
    /// Print one JSON document on stdout (the summary still goes to stderr).
    #[arg(long)]
    pub json: bool,
}

/// Runs `ringtire export`.
///
/// # Errors
/// File and option errors, parameters the reduced model refuses, a rate outside 1-50 kHz,
/// coefficients that are unstable at this rate, an output that cannot be written.
pub fn run(args: &ExportArgs) -> Result<()> {
    let rate = args.rate_hz;
    if !(rate.is_finite() && (RATE_RANGE_HZ.0..=RATE_RANGE_HZ.1).contains(&rate)) {
        return Err(Error::option(
            "--rate-hz",
            format!(
                "{rate} Hz is outside the supported {}..={} Hz",
                RATE_RANGE_HZ.0, RATE_RANGE_HZ.1
            ),
        ));
    }
    if let (Some(r), Some(b)) = (&args.rust, &args.blob)
        && r == b
    {
        return Err(Error::option(
            "--blob",
            format!("{} is also the --rust output; give two files", b.display()),
        ));
    }
    let tire = TireFile::load_or_default(args.tire.as_deref())?;
    let size = (args.modes, args.elements);
    if args.f64 {
        crate::reduced_host::with_size!(size, export::<f64>(args, &tire))
    } else {
        crate::reduced_host::with_size!(size, export::<f32>(args, &tire))
    }
}

/// What was exported, for the summary.
struct Exported {
    scalar: &'static str,
    dt: f64,
    blob_len: usize,
    crc: u32,
    rust_len: Option<usize>,
}

fn export<T: Float + BlobScalar, const N: usize, const M: usize>(
    args: &ExportArgs,
    tire: &TireFile,
) -> Result<()> {
    let p = crate::reduced_host::params_from_tire(tire)?;
    let rate = args.rate_hz;
    let coeffs = Coefficients::<T, N, M>::new(&p, rate)
        .map_err(|e| coefficient_error::<N, M>(&e, tire, T::TYPE_NAME, rate))?;
    let blob_len = Coefficients::<T, N, M>::blob_len();
    let mut blob = vec![0u8; blob_len];
    let written = coeffs.write_blob(&mut blob).map_err(|e| {
        Error::Model(format!(
            "reduced-model coefficients: cannot encode the blob: {e}"
        ))
    })?;
    // Read it back: what is written is what the target will accept.
    let back = Coefficients::<T, N, M>::from_blob(&blob).map_err(|e| {
        Error::Model(format!(
            "reduced-model coefficients: the blob does not read back: {e}"
        ))
    })?;
    if written != blob_len || back != coeffs {
        return Err(Error::Model(
            "reduced-model coefficients: the blob does not read back identically".to_owned(),
        ));
    }
    let crc = coeffs.payload_crc();
    let rust = match &args.rust {
        Some(_) => Some(rust_source(&coeffs, tire)?),
        None => None,
    };
    // Everything is built: now write, each file whole or not at all.
    if let (Some(path), Some(text)) = (&args.rust, &rust) {
        crate::output_file::write_text(path, text)?;
    }
    if let Some(path) = &args.blob {
        crate::output_file::write(path, &blob)?;
    }
    let e = Exported {
        scalar: T::TYPE_NAME,
        dt: coeffs.dt().to_f64(),
        blob_len,
        crc,
        rust_len: rust.as_ref().map(String::len),
    };
    report::<N, M>(args, tire, &e);
    Ok(())
}

fn coefficient_error<const N: usize, const M: usize>(
    e: &CoefficientError,
    tire: &TireFile,
    scalar: &str,
    rate: f64,
) -> Error {
    match e {
        CoefficientError::Rate(_) => Error::option("--rate-hz", e),
        CoefficientError::Param(_) => Error::Model(format!(
            "{}: the reduced model refuses the tire's parameters: {e}",
            tire.file
        )),
        CoefficientError::Unstable { .. } | CoefficientError::TreadDamping { .. } => {
            let least = crate::reduced_host::params_from_tire(tire)
                .ok()
                .and_then(|p| crate::reduced_host::least_rate::<N, M>(&p))
                .map_or_else(
                    || "; no supported rate is accepted".to_owned(),
                    |r| format!("; this tire is accepted from {r:.0} Hz (--rate-hz)"),
                );
            Error::Model(format!(
                "{}: the reduced model's {scalar} coefficients (N = {N}, M = {M}) at {rate} Hz are unusable: {e}{least}",
                tire.file
            ))
        }
        CoefficientError::ElementSpacing(_) | CoefficientError::ResidualCoupling(_) => {
            Error::Model(format!(
                "{}: the reduced model's {scalar} coefficients (N = {N}, M = {M}) at {rate} Hz are unusable: {e}",
                tire.file
            ))
        }
    }
}

fn rust_source<T: Float + BlobScalar, const N: usize, const M: usize>(
    coeffs: &Coefficients<T, N, M>,
    tire: &TireFile,
) -> Result<String> {
    let mut text = format!(
        "// Tire: {} ({}); written by `ringtire export`.\n",
        tire.name.replace('\n', " "),
        tire.file.replace('\n', " ")
    );
    coeffs.to_rust_source(STATIC_NAME, &mut text).map_err(|_| {
        Error::Model("reduced-model coefficients: cannot format the Rust source".to_owned())
    })?;
    Ok(text)
}

fn report<const N: usize, const M: usize>(args: &ExportArgs, tire: &TireFile, e: &Exported) {
    let out = Out { json: args.json };
    let payload = e.blob_len - ringtire::reduced::blob::HEADER_LEN;
    let mut text = format!(
        "{} ({}): reduced-model coefficients, {}, N = {N} ring modes, M = {M} contact elements, {} Hz (dt = {:.3} us)\n\
         blob: {} bytes ({} header + {payload} payload), payload CRC-32 {:#010x}",
        tire.name,
        tire.file,
        e.scalar,
        args.rate_hz,
        e.dt * 1e6,
        e.blob_len,
        ringtire::reduced::blob::HEADER_LEN,
        e.crc,
    );
    match &args.blob {
        Some(path) => text.push_str(&format!(" -> {}", path.display())),
        None => text.push_str(" (not written; give --blob OUT.bin)"),
    }
    match (&args.rust, e.rust_len) {
        (Some(path), Some(len)) => text.push_str(&format!(
            "\nrust: {len} bytes, `pub static {STATIC_NAME}` -> {}",
            path.display()
        )),
        _ => text.push_str("\nrust: not written (give --rust OUT.rs)"),
    }
    out.human(&text);
    let path = |p: &Option<PathBuf>| p.as_ref().map(|p| p.display().to_string());
    out.json(&json!({
        "tire": tire.name,
        "file": tire.file,
        "scalar": e.scalar,
        "n": N,
        "m": M,
        "rate_hz": args.rate_hz,
        "dt_s": e.dt,
        "blob": {
            "path": path(&args.blob),
            "bytes": e.blob_len,
            "header_bytes": ringtire::reduced::blob::HEADER_LEN,
            "payload_bytes": payload,
            "format_version": ringtire::reduced::blob::VERSION,
            "crc32": format!("{:#010x}", e.crc),
        },
        "rust": {
            "path": path(&args.rust),
            "bytes": e.rust_len,
            "static": STATIC_NAME,
        },
    }));
}
