//! `ringtire dispersion`: both branches of Eq. 2 (body-fixed) and Eq. 8 (fixed frame) (Fig. 7).

use crate::cli::DispersionArgs;
use crate::error::{Error, Result};
use crate::output::{Out, Table};
use crate::plot::{self, Chart, Series, Style};
use crate::tire_file::TireFile;
use ringtire::dispersion::{self, Branches, DispersionError};
use ringtire::{hz_to_rad_s, rad_s_to_hz};
use serde_json::{Value, json};

fn branches_json(b: &std::result::Result<Branches, DispersionError>) -> Value {
    match b {
        Ok(b) => json!({ "plus_hz": rad_s_to_hz(b.plus), "minus_hz": rad_s_to_hz(b.minus) }),
        Err(e) => json!({ "error": e.to_string() }),
    }
}

/// Runs `ringtire dispersion`.
///
/// # Errors
/// File and option errors; any integer wave number past its critical speed (after the table).
pub fn run(args: &DispersionArgs) -> Result<()> {
    let out = Out {
        json: args.common.json,
    };
    if !args.spin_hz.is_finite() {
        return Err(Error::option("--spin-hz", "must be a finite number"));
    }
    if !(args.step.is_finite() && args.step > 0.0 && args.step <= 1.0) {
        return Err(Error::option("--step", "must be in (0, 1]"));
    }
    let tire = TireFile::load_or_default(args.tire.as_deref())?;
    let ring = tire.ring;
    let spin = hz_to_rad_s(args.spin_hz);
    out.human(&format!(
        "{} ({}), {} formulation, spin {} Hz = {:.2} rad/s\n\
         Branches of w = A exp(i(n*theta + omega*t)): plus takes +sqrt, minus takes -sqrt.",
        tire.name,
        tire.file,
        ring.formulation().name(),
        args.spin_hz,
        spin
    ));
    let mut t = Table::new(&[
        "n",
        "non-rolling (Hz)",
        "body-fixed + (Hz)",
        "body-fixed - (Hz)",
        "fixed frame + (Hz)",
        "fixed frame - (Hz)",
    ]);
    let fmt = |b: &std::result::Result<Branches, DispersionError>, plus: bool| match b {
        Ok(b) => format!("{:.2}", rad_s_to_hz(if plus { b.plus } else { b.minus })),
        Err(DispersionError::PastCriticalSpeed { .. }) => "past critical".into(),
        Err(_) => "error".into(),
    };
    let mut first_error = None;
    let mut integer = Vec::new();
    for n in 0..=args.max_wave_number {
        let nf = f64::from(n);
        let w0 = ring.omega_hat_sq(nf);
        let b = dispersion::body_fixed(&ring, nf, spin);
        let f = dispersion::fixed_frame(&ring, nf, spin);
        if let (Err(e), None) = (&f, &first_error) {
            first_error = Some(*e);
        }
        t.row(vec![
            n.to_string(),
            format!("{:.2}", rad_s_to_hz(w0.max(0.0).sqrt())),
            fmt(&b, true),
            fmt(&b, false),
            fmt(&f, true),
            fmt(&f, false),
        ]);
        integer.push(json!({
            "wave_number": n,
            "non_rolling_hz": rad_s_to_hz(w0.max(0.0).sqrt()),
            "body_fixed": branches_json(&b),
            "fixed_frame": branches_json(&f),
        }));
    }
    out.human(&t.render());
    if ring.formulation() == ringtire::Formulation::Paper {
        out.human("note: in the paper's formulation Eq. 3 at n = 0 is cI + cT, not the torsion mode of Eq. 10.");
    }

    let steps = (f64::from(args.max_wave_number) / args.step).round() as usize;
    let mut curve = Vec::with_capacity(steps + 1);
    let mut s_np = Vec::new();
    let mut s_bp = Vec::new();
    let mut s_bm = Vec::new();
    let mut s_fp = Vec::new();
    let mut s_fm = Vec::new();
    for i in 0..=steps {
        let n = i as f64 * args.step;
        let w0 = rad_s_to_hz(ring.omega_hat_sq(n).max(0.0).sqrt());
        let b = dispersion::body_fixed(&ring, n, spin);
        let f = dispersion::fixed_frame(&ring, n, spin);
        s_np.push((n, w0));
        if let Ok(b) = b {
            s_bp.push((n, rad_s_to_hz(b.plus)));
            s_bm.push((n, rad_s_to_hz(b.minus)));
        }
        if let Ok(f) = f {
            s_fp.push((n, rad_s_to_hz(f.plus)));
            s_fm.push((n, rad_s_to_hz(f.minus)));
        }
        curve.push(json!({
            "wave_number": n,
            "body_fixed": branches_json(&b),
            "fixed_frame": branches_json(&f),
        }));
    }
    out.json(&json!({
        "tire": tire.name,
        "file": tire.file,
        "formulation": ring.formulation().name(),
        "spin_hz": args.spin_hz,
        "integer": integer,
        "curve": curve,
    }));
    if let Some(path) = &args.common.plot {
        plot::line_chart(
            path,
            &Chart {
                title: format!(
                    "Dispersion, {} at {} Hz spin (Fig. 7)",
                    tire.name, args.spin_hz
                ),
                x_label: "circumferential wave number n".into(),
                y_label: "frequency (Hz)".into(),
                series: vec![
                    Series::new("non-rolling, +/- Eq. 3", s_np.clone(), Style::Line),
                    Series::new(
                        "",
                        s_np.iter().map(|&(n, f)| (n, -f)).collect(),
                        Style::Line,
                    ),
                    Series::new("fixed frame +, Eq. 8", s_fp, Style::Line),
                    Series::new("fixed frame -, Eq. 8", s_fm, Style::Line),
                    Series::new("body-fixed +, Eq. 2", s_bp, Style::Dashed),
                    Series::new("body-fixed -, Eq. 2", s_bm, Style::Dashed),
                ],
            },
        )?;
    }
    match first_error {
        None => Ok(()),
        Some(e) => Err(Error::Model(e.to_string())),
    }
}
