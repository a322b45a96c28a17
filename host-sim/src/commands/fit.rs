//! `ringtire fit`: least-squares identification of the ring coefficients (Table 2).

use crate::cli::FitArgs;
use crate::error::{Error, Result};
use crate::modal_file::ModalData;
use crate::output::{Out, Table, thousands};
use crate::plot::{self, Chart, Series, Style};
use ringtire::identify::{Fit, FitError, FitOptions, ModeSet};
use serde_json::{Value, json};

/// A fit in both formulations, the requested one first.
pub struct FitPair {
    /// The requested formulation's result.
    pub primary: std::result::Result<Fit, FitError>,
    /// The other formulation's result, same options.
    pub other: std::result::Result<Fit, FitError>,
}

impl FitPair {
    /// Fits `set` with `options` in both formulations.
    #[must_use]
    pub fn compute(set: &ModeSet, options: FitOptions) -> Self {
        let [primary, other] = set.fit_both(options);
        Self { primary, other }
    }
}

/// The fit itself, whether or not it passed the physical check.
#[must_use]
pub fn fit_of(r: &std::result::Result<Fit, FitError>) -> Option<&Fit> {
    match r {
        Ok(f) | Err(FitError::Unphysical { fit: f, .. }) => Some(f),
        Err(_) => None,
    }
}

/// The JSON object of one fit: `c_b`, `c_i`, `c_r`, `c_t` in (rad/s)^2, `predicted_hz`,
/// `residuals`, `rms_error_hz` (modes used) and `rms_error_all_hz` (every mode of the set).
#[must_use]
pub fn fit_json(set: &ModeSet, fit: &Fit) -> Value {
    let res: Vec<_> = set.residuals(fit).collect();
    json!({
        "formulation": fit.options.formulation.name(),
        "bending": fit.options.bending.name(),
        "max_wave_number": fit.options.max_wave_number,
        "modes_used": fit.modes_used,
        "c_b": fit.coefficients.c_b,
        "c_i": fit.coefficients.c_i,
        "c_r": fit.coefficients.c_r,
        "c_t": fit.coefficients.c_t,
        "fitted_c_b": fit.fitted_c_b,
        "predicted_hz": res.iter().map(|r| json!({
            "wave_number": r.wave_number,
            "frequency_hz": r.predicted_hz,
        })).collect::<Vec<_>>(),
        "residuals": res.iter().map(|r| json!({
            "wave_number": r.wave_number,
            "measured_hz": r.measured_hz,
            "predicted_hz": r.predicted_hz,
            "residual_hz": r.residual_hz(),
            "used_in_fit": r.used,
        })).collect::<Vec<_>>(),
        "rms_error_hz": fit.rms_error_hz,
        "rms_error_all_hz": fit.rms_error_all_hz,
    })
}

fn error_json(e: &FitError) -> Value {
    match e {
        FitError::Unphysical { coefficient, .. } => json!({
            "error": e.to_string(),
            "unphysical": coefficient.field(),
        }),
        other => json!({ "error": other.to_string() }),
    }
}

/// The JSON of a pair: the primary fit's keys at top level, the other formulation under
/// `other_formulation`.
#[must_use]
pub fn pair_json(set: &ModeSet, pair: &FitPair) -> Value {
    let mut v = match fit_of(&pair.primary) {
        Some(f) => fit_json(set, f),
        None => json!({}),
    };
    if let (Err(e), Some(obj)) = (&pair.primary, v.as_object_mut())
        && let Some(err) = error_json(e).as_object()
    {
        obj.extend(err.clone());
    }
    let other = match fit_of(&pair.other) {
        Some(f) => {
            let mut o = fit_json(set, f);
            if let (Err(e), Some(obj)) = (&pair.other, o.as_object_mut())
                && let Some(err) = error_json(e).as_object()
            {
                obj.extend(err.clone());
            }
            o
        }
        None => pair.other.as_ref().err().map_or(Value::Null, error_json),
    };
    if let Some(obj) = v.as_object_mut() {
        obj.insert("other_formulation".into(), other);
    }
    v
}

/// The human report of a pair.
#[must_use]
pub fn pair_text(data: &ModalData, pair: &FitPair) -> String {
    let mut s = String::new();
    let set = data.mode_set();
    match fit_of(&pair.primary) {
        Some(fit) => {
            let o = fit.options;
            s.push_str(&format!(
                "Fit: formulation {}, bending {}, modes used {} (torsion and n <= {}), least squares on w^2\n",
                o.formulation.name(),
                o.bending.name(),
                fit.modes_used,
                o.max_wave_number.map_or("all".to_owned(), |k| k.to_string()),
            ));
            let mut t = Table::new(&["coefficient", "(rad/s)^2"]);
            for (name, v) in [
                ("cB", fit.coefficients.c_b),
                ("cI", fit.coefficients.c_i),
                ("cR", fit.coefficients.c_r),
                ("cT", fit.coefficients.c_t),
            ] {
                t.row(vec![name.into(), thousands(v)]);
            }
            if o.bending == ringtire::identify::Bending::ZeroAfterFit {
                t.row(vec!["cB as fitted".into(), thousands(fit.fitted_c_b)]);
            }
            s.push_str(&t.render());
            let mut m = Table::new(&[
                "n",
                "mode",
                "measured Hz",
                "predicted Hz",
                "residual Hz",
                "in fit",
            ]);
            for (r, rec) in set.residuals(fit).zip(&data.modes) {
                m.row(vec![
                    r.wave_number.to_string(),
                    rec.label.clone().unwrap_or_else(|| {
                        if r.wave_number == 0 {
                            "torsion".into()
                        } else {
                            format!("belt n = {}", r.wave_number)
                        }
                    }),
                    format!("{:.1}", r.measured_hz),
                    r.predicted_hz
                        .map_or("(w^2 < 0)".into(), |p| format!("{p:.2}")),
                    r.residual_hz().map_or("-".into(), |e| format!("{e:+.2}")),
                    if r.used { "yes" } else { "no" }.into(),
                ]);
            }
            s.push('\n');
            s.push_str(&m.render());
        }
        None => {
            if let Err(e) = &pair.primary {
                s.push_str(&format!("Fit failed: {e}\n"));
            }
        }
    }
    s.push('\n');
    let mut r = Table::new(&[
        "formulation",
        "RMS error, modes used (Hz)",
        "RMS error, all modes (Hz)",
    ]);
    for res in [&pair.primary, &pair.other] {
        if let Some(f) = fit_of(res) {
            r.row(vec![
                format!(
                    "{}{}",
                    f.options.formulation.name(),
                    if res.is_err() { " (unphysical)" } else { "" }
                ),
                format!("{:.3}", f.rms_error_hz),
                format!("{:.3}", f.rms_error_all_hz),
            ]);
        }
    }
    s.push_str(&r.render());
    s
}

fn plot_fit(path: &std::path::Path, data: &ModalData, pair: &FitPair) -> Result<()> {
    let set = data.mode_set();
    let mut series = vec![Series::new(
        "measured",
        data.modes
            .iter()
            .map(|m| (f64::from(m.wave_number), m.frequency_hz))
            .collect(),
        Style::Markers,
    )];
    for res in [&pair.primary, &pair.other] {
        if let Some(f) = fit_of(res) {
            series.push(Series::new(
                format!(
                    "{} form, bending {}, RMS {:.2} Hz",
                    f.options.formulation.name(),
                    f.options.bending.name(),
                    f.rms_error_all_hz
                ),
                set.residuals(f)
                    .filter_map(|r| r.predicted_hz.map(|p| (f64::from(r.wave_number), p)))
                    .collect(),
                Style::LineMarkers,
            ));
        }
    }
    plot::line_chart(
        path,
        &Chart {
            title: format!("Ring-model fit to {} (n = 0: torsion)", data.file),
            x_label: "circumferential wave number n".into(),
            y_label: "frequency (Hz)".into(),
            series,
        },
    )
}

/// Runs `ringtire fit`.
///
/// # Errors
/// File errors; a failed or unphysical fit (after its report is printed).
pub fn run(args: &FitArgs) -> Result<()> {
    let out = Out {
        json: args.common.json,
    };
    let data = ModalData::load(&args.modes)?;
    let options = FitOptions {
        formulation: args.formulation.into(),
        bending: args.bending.into(),
        max_wave_number: args.max_wave_number,
    };
    let pair = FitPair::compute(data.mode_set(), options);
    let mut head = format!("{}\n", data.file);
    for (k, v) in &data.info {
        head.push_str(&format!("  {k}: {v}\n"));
    }
    out.human(&head);
    out.human(&pair_text(&data, &pair));
    let mut doc = pair_json(data.mode_set(), &pair);
    if let Some(o) = doc.as_object_mut() {
        o.insert("file".into(), json!(data.file));
    }
    out.json(&doc);
    if let Some(path) = &args.common.plot {
        plot_fit(path, &data, &pair)?;
    }
    match pair.primary {
        Ok(_) => Ok(()),
        Err(e @ FitError::Unphysical { .. }) => Err(Error::Rejected(format!("{}: {e}", data.file))),
        Err(e) => Err(Error::Model(format!("{}: {e}", data.file))),
    }
}
