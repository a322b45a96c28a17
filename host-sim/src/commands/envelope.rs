//! `ringtire envelope`: the simple enveloping model of Eqs. 16-19.

use crate::cli::EnvelopeArgs;
use crate::error::{Error, Result};
use crate::output::{Out, Table, sig};
use crate::plot::{self, Chart, Series, Style};
use crate::tire_file::TireFile;
use crate::units::{self, Dimension};
use ringtire::envelope::EnvelopeModel;
use serde_json::json;

/// Runs `ringtire envelope`.
///
/// # Errors
/// File and option errors; a deflection with no footprint.
pub fn run(args: &EnvelopeArgs) -> Result<()> {
    let out = Out {
        json: args.common.json,
    };
    let tire = TireFile::load_or_default(args.tire.as_deref())?;
    let r0 = match &args.unloaded_radius {
        Some(t) => units::parse_or_si(t, Dimension::Length)
            .map_err(|e| Error::option("--unloaded-radius", e))?,
        None => tire.unloaded_radius.ok_or_else(|| {
            Error::field(
                &tire.file,
                "geometry.unloaded_radius",
                "missing: give it in the tire file or with --unloaded-radius",
            )
        })?,
    };
    let h = units::parse_or_si(&args.cleat, Dimension::Length)
        .map_err(|e| Error::option("--cleat", e))?;
    // kr = kR * b: bedding stiffness per unit area times belt width (Eq. 4c).
    let kr = match &args.kr {
        Some(t) => units::parse_or_si(t, Dimension::StiffnessPerLength)
            .map_err(|e| Error::option("--kr", e))?,
        None => {
            tire.belt
                .to_physical(tire.ring.coefficients())
                .radial_stiffness
                * tire.belt.width
        }
    };
    let model =
        EnvelopeModel::new(r0, h, args.gamma, kr, args.line_element.into()).map_err(|e| {
            let opt = match e {
                ringtire::envelope::EnvelopeError::BadParameter(f, _) => match f {
                    ringtire::envelope::EnvelopeField::UnloadedRadius => "--unloaded-radius",
                    ringtire::envelope::EnvelopeField::CleatSize => "--cleat",
                    ringtire::envelope::EnvelopeField::EnvelopmentFactor => "--gamma",
                    ringtire::envelope::EnvelopeField::RadialStiffness => "--kr",
                    ringtire::envelope::EnvelopeField::LoadedRadius => "--deflections-mm",
                },
                ringtire::envelope::EnvelopeError::NoContact { .. } => "--deflections-mm",
            };
            Error::option(opt, e)
        })?;
    out.human(&format!(
        "Simple enveloping model (Eqs. 16-19): R0 = {r0} m, cleat h = {} mm, gamma = {}, kr = {} N/m^2, line element {:?}\n\
         Normalised cleat-centre force = Fz(cleat)/Fz(flat) at the same loaded radius (displacement control).",
        h * 1e3,
        args.gamma,
        sig(kr, 4),
        args.line_element
    ));
    let mut t = Table::new(&[
        "deflection (mm)",
        "RL (m)",
        "phi1 (deg)",
        "a (mm)",
        "Fz cleat (N)",
        "Fz flat (N)",
        "ratio",
    ]);
    let mut rows = Vec::new();
    for &d in &args.deflections_mm {
        if !(d.is_finite() && d > 0.0) {
            return Err(Error::option(
                "--deflections-mm",
                format!("{d} must be > 0"),
            ));
        }
        let rl = r0 - d * 1e-3;
        let with = model
            .evaluate(rl)
            .map_err(|e| Error::option("--deflections-mm", e))?;
        let flat = model
            .with_cleat(0.0)
            .evaluate(rl)
            .map_err(|e| Error::option("--deflections-mm", e))?;
        let ratio = with.force / flat.force;
        t.row(vec![
            format!("{d}"),
            format!("{rl:.4}"),
            format!("{:.2}", with.footprint_angle.to_degrees()),
            format!("{:.1}", with.footprint_half_length * 1e3),
            format!("{:.0}", with.force),
            format!("{:.0}", flat.force),
            format!("{ratio:.3}"),
        ]);
        rows.push(json!({
            "deflection_mm": d,
            "loaded_radius_m": rl,
            "footprint_angle_rad": with.footprint_angle,
            "footprint_half_length_m": with.footprint_half_length,
            "force_cleat_n": with.force,
            "force_flat_n": flat.force,
            "ratio": ratio,
        }));
    }
    out.human(&t.render());
    out.human(
        "This model gets the trend right (the ratio falls with deflection), but no single kr gives both \
         the measured rise above 1.8 at 2670 N and the near 1.0 at 9790 N (Fig. 11); the paper claims only the trend (Fig. 12).",
    );
    out.json(&json!({
        "unloaded_radius_m": r0,
        "cleat_m": h,
        "gamma": args.gamma,
        "kr_n_m2": kr,
        "line_element": format!("{:?}", args.line_element).to_lowercase(),
        "points": rows,
    }));
    if let Some(path) = &args.common.plot {
        let dmax = args.deflections_mm.iter().copied().fold(10.0_f64, f64::max);
        let curve: Vec<(f64, f64)> = (1..=400)
            .filter_map(|i| {
                let d = dmax * f64::from(i) / 400.0;
                let rl = r0 - d * 1e-3;
                model.normalised_force(rl).ok().map(|r| (rl * 1e3, r))
            })
            .collect();
        let pts: Vec<(f64, f64)> = args
            .deflections_mm
            .iter()
            .filter_map(|&d| {
                let rl = r0 - d * 1e-3;
                model.normalised_force(rl).ok().map(|r| (rl * 1e3, r))
            })
            .collect();
        plot::line_chart(
            path,
            &Chart {
                title: format!(
                    "Normalised cleat-centre force, {} mm cleat, gamma = {} (Fig. 12)",
                    h * 1e3,
                    args.gamma
                ),
                x_label: "loaded radius RL (mm)".into(),
                y_label: "Fz(cleat) / Fz(flat) (-)".into(),
                series: vec![
                    Series::new("simple enveloping model, Eqs. 16-19", curve, Style::Line),
                    Series::new("tabulated deflections", pts, Style::Markers),
                ],
            },
        )?;
    }
    Ok(())
}
