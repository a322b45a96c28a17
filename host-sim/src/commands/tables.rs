//! `ringtire tables`: the paper's Tables 2 and 4 recomputed from the bundled data, each number
//! checked against the printed one.
//!
//! The printed values below are the paper's (Dorfi 2004). They are the reference the
//! computation is checked against; nothing computed here is copied from them.

use crate::cli::TablesArgs;
use crate::commands::fit::{FitPair, fit_json, fit_of};
use crate::error::{Error, Result};
use crate::modal_file::ModalData;
use crate::output::{Out, Table, round_sig, sig, thousands};
use crate::tire_file::TireFile;
use ringtire::Formulation;
use ringtire::identify::{Bending, FitOptions};
use serde_json::{Value, json};

/// One row of Table 2 as printed: label, bundled modal file, max wave number, bending, and
/// `[cB, cI, cR, cT]` in (rad/s)².
pub const TABLE2: [(&str, &str, u32, Bending, [f64; 4]); 5] = [
    (
        "4 exp. modes",
        "bundled:modes/p235-70r17-exp",
        3,
        Bending::Fit,
        [-1_353.0, 46_518.0, 312_609.0, 83_174.0],
    ),
    (
        "4 exp. modes, cB = 0",
        "bundled:modes/p235-70r17-exp",
        2,
        Bending::Zero,
        [0.0, 41_107.0, 312_609.0, 83_174.0],
    ),
    (
        "5 exp. modes",
        "bundled:modes/p235-70r17-exp",
        4,
        Bending::Fit,
        [-511.0, 38_200.0, 319_787.0, 82_163.0],
    ),
    (
        "5 exp. modes, cB = 0",
        "bundled:modes/p235-70r17-exp",
        4,
        Bending::Zero,
        [0.0, 29_089.0, 339_062.0, 78_681.0],
    ),
    (
        "9 FE modes, cB = 0",
        "bundled:modes/p235-70r17-fe",
        8,
        Bending::Zero,
        [0.0, 22_722.0, 406_329.0, 67_089.0],
    ),
];

/// Table 4 as printed: bundled tire file, belt tension TI (N), hoop tension (N), kR and kT
/// (N/m³), and whether the printed hoop tension corresponds to the file's pressure (row 2's
/// does not; see `data/README.md`).
pub const TABLE4: [(&str, f64, f64, f64, f64, bool); 3] = [
    (
        "bundled:tires/p235-70r17-240kpa",
        15_030.0,
        15_670.0,
        7.27e6,
        1.69e6,
        true,
    ),
    (
        "bundled:tires/p235-70r17-260kpa",
        16_090.0,
        16_980.0,
        7.67e6,
        1.74e6,
        false,
    ),
    (
        "bundled:tires/p175-70r14-240kpa",
        8_760.0,
        8_940.0,
        9.35e6,
        2.78e6,
        true,
    ),
];

/// ring-model.md's RMS errors (Hz) of paper and consistent fits: data, bending, paper, consistent.
pub const FORMULATION_RMS: [(&str, &str, u32, Bending, f64, f64); 4] = [
    (
        "5 exp. modes, without cB",
        "bundled:modes/p235-70r17-exp",
        4,
        Bending::Zero,
        1.18,
        0.58,
    ),
    (
        "9 FE modes, without cB",
        "bundled:modes/p235-70r17-fe",
        8,
        Bending::Zero,
        3.83,
        3.39,
    ),
    (
        "5 exp. modes, with cB",
        "bundled:modes/p235-70r17-exp",
        4,
        Bending::Fit,
        0.35,
        0.12,
    ),
    (
        "9 FE modes, with cB",
        "bundled:modes/p235-70r17-fe",
        8,
        Bending::Fit,
        0.96,
        0.39,
    ),
];

/// The four options without cB of the paper's Fig. 3, all judged on the five measured modes.
const NO_CB_OPTIONS: [(&str, u32, Bending); 4] = [
    ("4 exp. modes, cB = 0 before the fit", 2, Bending::Zero),
    (
        "4 exp. modes, cB -> 0 after the fit",
        3,
        Bending::ZeroAfterFit,
    ),
    ("5 exp. modes, cB = 0 before the fit", 4, Bending::Zero),
    (
        "5 exp. modes, cB -> 0 after the fit",
        4,
        Bending::ZeroAfterFit,
    ),
];

/// The fit options of one row: formulation, highest wave number used, treatment of cB.
pub fn opts(formulation: Formulation, max: u32, bending: Bending) -> FitOptions {
    FitOptions {
        formulation,
        bending,
        max_wave_number: Some(max),
    }
}

fn mark(ok: bool) -> String {
    if ok { "ok".into() } else { "FAIL".into() }
}

/// Runs `ringtire tables`.
///
/// # Errors
/// A bundled file that fails to load, or any number that misses its printed value.
#[allow(clippy::too_many_lines)]
pub fn run(args: &TablesArgs) -> Result<()> {
    let out = Out {
        json: args.common.json,
    };
    let mut failures = Vec::new();

    // Table 2.
    out.human("Table 2 - ring coefficients from the P235/70R17 modes of Table 1, (rad/s)^2, paper formulation\n(each cell: computed / printed; check: within 1 of the printed integer)");
    let mut t2 = Table::new(&[
        "modes used",
        "max n",
        "bending",
        "cB",
        "cI",
        "cR",
        "cT",
        "check",
    ]);
    let mut t2_json = Vec::new();
    for (label, file, max, bending, printed) in TABLE2 {
        let data = ModalData::load(file)?;
        let fit = data
            .mode_set()
            .fit(opts(Formulation::Paper, max, bending))
            .map_err(|e| Error::Model(format!("Table 2, {label}: {e}")))?;
        let c = fit.coefficients.to_array();
        let ok = c.iter().zip(printed).all(|(a, p)| (a - p).abs() <= 1.0);
        if !ok {
            failures.push(format!("Table 2 row {label:?}"));
        }
        let mut row = vec![label.to_owned(), max.to_string(), bending.name().to_owned()];
        row.extend(
            c.iter()
                .zip(printed)
                .map(|(a, p)| format!("{} / {}", thousands(*a), thousands(p))),
        );
        row.push(mark(ok));
        t2.row(row);
        let mut j = fit_json(data.mode_set(), &fit);
        if let Some(o) = j.as_object_mut() {
            o.insert("label".into(), json!(label));
            o.insert("file".into(), json!(file));
            o.insert(
                "printed".into(),
                json!({"c_b": printed[0], "c_i": printed[1], "c_r": printed[2], "c_t": printed[3]}),
            );
            o.insert("matches_printed".into(), json!(ok));
        }
        t2_json.push(j);
    }
    out.human(&t2.render());
    out.human("");

    // The options without cB, judged on all five measured modes (Fig. 3).
    let exp = ModalData::load("bundled:modes/p235-70r17-exp")?;
    out.human("Options without cB, RMS error over all five measured modes (Hz), both formulations");
    let mut t3 = Table::new(&["option", "paper", "consistent"]);
    let mut nocb_json = Vec::new();
    let mut best: Option<(&str, f64)> = None;
    for (label, max, bending) in NO_CB_OPTIONS {
        let pair = FitPair::compute(exp.mode_set(), opts(Formulation::Paper, max, bending));
        let rms = |r| fit_of(r).map(|f| f.rms_error_all_hz);
        let (p, c) = (rms(&pair.primary), rms(&pair.other));
        if let Some(p) = p
            && best.is_none_or(|(_, b)| p < b)
        {
            best = Some((label, p));
        }
        let show = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:.3}"));
        t3.row(vec![label.into(), show(p), show(c)]);
        nocb_json.push(json!({"option": label, "max_wave_number": max, "bending": bending.name(), "rms_paper_hz": p, "rms_consistent_hz": c}));
    }
    out.human(&t3.render());
    let best_label = best.map(|b| b.0).unwrap_or_default();
    let best_ok = best_label == NO_CB_OPTIONS[2].0;
    out.human(&format!(
        "smallest RMS without cB (paper form): {best_label} -> {} (the paper: five modes, cB = 0 before the fit)\n",
        mark(best_ok)
    ));
    if !best_ok {
        failures.push("best option without cB".into());
    }

    // Paper against consistent formulation.
    out.human("Paper against consistent formulation: RMS error over the modes used (Hz); reference values from ring-model.md, check within 0.01 Hz");
    let mut t4f = Table::new(&["data", "paper", "consistent", "check"]);
    let mut form_json = Vec::new();
    for (label, file, max, bending, ref_p, ref_c) in FORMULATION_RMS {
        let data = ModalData::load(file)?;
        let pair = FitPair::compute(data.mode_set(), opts(Formulation::Paper, max, bending));
        let p = fit_of(&pair.primary).map_or(f64::NAN, |f| f.rms_error_hz);
        let c = fit_of(&pair.other).map_or(f64::NAN, |f| f.rms_error_hz);
        let ok = (p - ref_p).abs() <= 0.01 && (c - ref_c).abs() <= 0.01;
        if !ok {
            failures.push(format!("formulation RMS {label:?}"));
        }
        t4f.row(vec![
            label.into(),
            format!("{p:.3} / {ref_p}"),
            format!("{c:.3} / {ref_c}"),
            mark(ok),
        ]);
        form_json.push(json!({"data": label, "rms_paper_hz": p, "rms_consistent_hz": c, "reference_paper_hz": ref_p, "reference_consistent_hz": ref_c, "matches_reference": ok}));
    }
    out.human(&t4f.render());
    out.human("");

    // Table 4.
    out.human("Table 4 - physical quantities from the Table 3 coefficients (Eq. 4, 14); computed / printed, check to 3 significant digits");
    let mut t4 = Table::new(&[
        "tire",
        "pressure",
        "TI (N)",
        "T_hoop (N)",
        "kR (N/m^3)",
        "kT (N/m^3)",
        "check",
    ]);
    let mut t4_json = Vec::new();
    for (file, ti, hoop, kr, kt, hoop_checked) in TABLE4 {
        let tire = TireFile::load(file)?;
        let phys = tire.belt.to_physical(tire.ring.coefficients());
        let p = tire.pressure.unwrap_or(f64::NAN);
        let th = tire.belt.hoop_tension(p).unwrap_or(f64::NAN);
        let same = |a: f64, b: f64| (round_sig(a, 3) - round_sig(b, 3)).abs() <= 1e-9 * b.abs();
        let ok_core = same(phys.tension, ti)
            && same(phys.radial_stiffness, kr)
            && same(phys.tangential_stiffness, kt);
        let ok_hoop = !hoop_checked || same(th, hoop);
        let ok = ok_core && ok_hoop;
        if !ok {
            failures.push(format!("Table 4 row {}", tire.file));
        }
        t4.row(vec![
            tire.name.clone(),
            format!("{:.1} kPa", p / 1e3),
            format!("{} / {}", sig(phys.tension, 4), thousands(ti)),
            format!(
                "{} / {}{}",
                sig(th, 4),
                thousands(hoop),
                if hoop_checked { "" } else { " (not checked)" }
            ),
            format!("{} / {}", sig(phys.radial_stiffness, 3), sig(kr, 3)),
            format!("{} / {}", sig(phys.tangential_stiffness, 3), sig(kt, 3)),
            mark(ok),
        ]);
        t4_json.push(json!({
            "file": file, "tire": tire.name, "pressure_pa": p,
            "tension_n": phys.tension, "hoop_tension_n": th,
            "radial_stiffness_n_m3": phys.radial_stiffness, "tangential_stiffness_n_m3": phys.tangential_stiffness,
            "printed": {"tension_n": ti, "hoop_tension_n": hoop, "radial_stiffness_n_m3": kr, "tangential_stiffness_n_m3": kt},
            "hoop_checked": hoop_checked, "matches_printed": ok,
        }));
    }
    out.human(&t4.render());
    out.human("Row 2's printed hoop tension (16,980 N) is row 1 scaled by 260/240 and matches no round pressure; it is shown, not checked.");

    if let Some(path) = &args.common.plot {
        plot_fig3(path, &exp)?;
    }
    let doc: Value = json!({
        "table2": t2_json,
        "no_cb_options": nocb_json,
        "best_no_cb_option": best_label,
        "formulations": form_json,
        "table4": t4_json,
        "failures": failures,
    });
    out.json(&doc);
    if failures.is_empty() {
        out.human("All checks pass.");
        Ok(())
    } else {
        Err(Error::Rejected(format!(
            "checks failed: {}",
            failures.join(", ")
        )))
    }
}

/// Fig. 3: the five measured modes against the ring model fitted with four or five modes,
/// with cB fitted, zero before, or zero after the fit (paper formulation).
/// Fig. 3: the measured modes against the six fit options (paper formulation), to `path` (SVG).
///
/// # Errors
/// A write error.
pub fn plot_fig3(path: &std::path::Path, exp: &ModalData) -> Result<()> {
    use crate::plot::{Chart, Series, Style};
    let mut series = vec![Series::new(
        "measured (Table 1)",
        exp.modes
            .iter()
            .map(|m| (f64::from(m.wave_number), m.frequency_hz))
            .collect(),
        Style::Markers,
    )];
    let options = [
        ("4 modes, cB fitted", 3, Bending::Fit),
        ("5 modes, cB fitted", 4, Bending::Fit),
        ("4 modes, cB = 0 before", 2, Bending::Zero),
        ("5 modes, cB = 0 before", 4, Bending::Zero),
        ("4 modes, cB -> 0 after", 3, Bending::ZeroAfterFit),
        ("5 modes, cB -> 0 after", 4, Bending::ZeroAfterFit),
    ];
    for (label, max, bending) in options {
        let Ok(fit) = exp.mode_set().fit(opts(Formulation::Paper, max, bending)) else {
            continue;
        };
        // A negative fitted cB is evaluated as fitted, from the coefficients directly.
        let pts = (0..=8u32)
            .filter_map(|n| {
                let w2 = fit
                    .coefficients
                    .omega_sq(Formulation::Paper.mode_factors(n));
                (w2 > 0.0).then(|| (f64::from(n), ringtire::rad_s_to_hz(w2.sqrt())))
            })
            .collect();
        series.push(Series::new(
            format!("{label}, RMS {:.2} Hz", fit.rms_error_all_hz),
            pts,
            if bending == Bending::Fit {
                Style::LineMarkers
            } else {
                Style::Dashed
            },
        ));
    }
    crate::plot::line_chart(
        path,
        &Chart {
            title: "Ring model fitted to the P235/70R17 modes (Fig. 3), paper formulation".into(),
            x_label: "circumferential wave number n (0: torsion)".into(),
            y_label: "frequency (Hz)".into(),
            series,
        },
    )
}
