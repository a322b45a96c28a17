//! Stage 1: the Table 2 identification from the measured and the FE modes.

use super::*;

/// Stage 1: Table 2 from the measured modes (`--modes`) and the FE modes (`--fe-modes`).
///
/// # Errors
/// A modal-data file that fails to load, or a fit without a solution.
pub fn identification(ctx: &mut Context, pb: &ProgressBar) -> Result<()> {
    let exp_file = ctx
        .modes
        .0
        .clone()
        .unwrap_or_else(|| "bundled:modes/p235-70r17-exp".into());
    let fe_file = ctx
        .modes
        .1
        .clone()
        .unwrap_or_else(|| "bundled:modes/p235-70r17-fe".into());
    let exp = ModalData::load(&exp_file)?;
    let fe = ModalData::load(&fe_file)?;
    pb.set_length(TABLE2.len() as u64 + 1);
    let fig = "fig03-identification.svg";
    let mut checks = Checks::new("identification");
    let mut rows = Vec::new();
    for (label, file, max, bending, printed) in TABLE2 {
        let data = if file.ends_with("-fe") { &fe } else { &exp };
        let fit = data
            .mode_set()
            .fit(tables::opts(Formulation::Paper, max, bending))
            .map_err(|e| Error::Model(format!("Table 2, {label}: {e}")))?;
        let c = fit.coefficients.to_array();
        for (k, name) in ["cB", "cI", "cR", "cT"].iter().enumerate() {
            if k == 0 && bending == Bending::Zero {
                continue; // fixed at zero before the fit: nothing to check
            }
            checks.add(
                Row {
                    key: &format!("{}.{}", slug(label), name.to_lowercase()),
                    figure: fig,
                    quantity: format!("Table 2, {label}: {name}"),
                    model: "identification",
                    unit: "(rad/s)^2",
                    paper: Some(printed[k]),
                },
                c[k],
                Threshold::Near {
                    target: printed[k],
                    target_name: "Table 2".into(),
                    tolerance: 1.0,
                },
            );
        }
        rows.push(
            json!({"label": label, "data": data.file, "max_wave_number": max,
            "bending": bending.name(), "c_b": c[0], "c_i": c[1], "c_r": c[2], "c_t": c[3],
            "printed": printed, "rms_error_all_hz": fit.rms_error_all_hz}),
        );
        pb.inc(1);
    }
    let five = exp
        .mode_set()
        .fit(tables::opts(Formulation::Paper, 4, Bending::Zero))
        .map_err(model_error)?;
    checks.add(
        Row {
            key: "rms_5_modes_no_cb_hz",
            figure: fig,
            quantity: "RMS error of the 5-mode fit with cB = 0, over the five measured modes"
                .into(),
            model: "identification",
            unit: "Hz",
            paper: None,
        },
        five.rms_error_all_hz,
        Threshold::Near {
            target: READING_RMS_5_NO_CB,
            target_name: "ring-model.md, to its 2 decimals".into(),
            tolerance: 0.005,
        },
    );
    tables::plot_fig3(&ctx.path(fig), &exp)?;
    ctx.figure(
        "identification",
        fig,
        "Ring model fitted to the measured modes (Fig. 3)",
        "The measured modes (markers) against the six fit options of the paper's Fig. 3, paper formulation.",
    );
    pb.inc(1);
    ctx.metrics.insert(
        "identification".into(),
        json!({"modes_file": exp.file, "fe_modes_file": fe.file, "table2": rows}),
    );
    ctx.checks.extend(checks.rows);
    Ok(())
}

fn slug(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('_') {
            out.push('_');
        }
    }
    out.trim_matches('_').to_owned()
}
