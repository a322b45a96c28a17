//! `ringtire modes`: Eq. 3 / Eq. 10 frequencies, Eq. 12/13 contributions, and the physical
//! quantities of Eq. 4, 14 and 15.

use crate::cli::ModesArgs;
use crate::error::Result;
use crate::output::{Out, Table, sig, thousands};
use crate::plot::{self, BarChart};
use crate::tire_file::{RingOrigin, TireFile};
use serde_json::{Value, json};

/// The human-readable header of a tire file: name, info, ring and its origin, assumptions.
#[must_use]
pub fn tire_header(tire: &TireFile) -> String {
    let mut s = format!("{} ({})\n", tire.name, tire.file);
    for (k, v) in &tire.info {
        s.push_str(&format!("  {k}: {v}\n"));
    }
    let c = tire.ring.coefficients();
    s.push_str(&format!(
        "  ring ({} formulation): cB = {}, cI = {}, cR = {}, cT = {} (rad/s)^2\n",
        tire.ring.formulation().name(),
        thousands(c.c_b),
        thousands(c.c_i),
        thousands(c.c_r),
        thousands(c.c_t)
    ));
    match tire.origin {
        RingOrigin::Given => s.push_str("  coefficients as given in the file\n"),
        RingOrigin::Identified(f) => s.push_str(&format!(
            "  identified from the file's {} modes (bending {}), RMS error {:.3} Hz\n",
            f.modes_used,
            f.options.bending.name(),
            f.rms_error_hz
        )),
    }
    if !tire.assumptions.is_empty() {
        s.push_str("  assumptions:\n");
        for (k, v) in &tire.assumptions {
            s.push_str(&format!("    {k}: {v}\n"));
        }
    }
    s
}

/// Runs `ringtire modes`.
///
/// # Errors
/// File errors.
pub fn run(args: &ModesArgs) -> Result<()> {
    let out = Out {
        json: args.common.json,
    };
    let tire = TireFile::load_or_default(args.tire.as_deref())?;
    let ring = tire.ring;
    out.human(&tire_header(&tire));

    let mut t = Table::new(&[
        "n",
        "f Eq.3/10 (Hz)",
        "measured (Hz)",
        "bending (Hz)",
        "inflation x (Hz)",
        "radial y (Hz)",
        "torsion z (Hz)",
    ]);
    let mut rows = Vec::new();
    for n in 0..=args.max_wave_number {
        let f = ring.mode_frequency_hz(n);
        let c = ring.contributions(n);
        let measured = tire
            .modes
            .iter()
            .find(|m| m.wave_number == n)
            .map(|m| m.frequency_hz);
        t.row(vec![
            if n == 0 {
                "0 (torsion)".into()
            } else {
                n.to_string()
            },
            format!("{f:.2}"),
            measured.map_or("-".into(), |m| format!("{m:.1}")),
            format!("{:.2}", c.bending_hz),
            format!("{:.2}", c.inflation_hz),
            format!("{:.2}", c.radial_hz),
            format!("{:.2}", c.torsion_hz),
        ]);
        rows.push(json!({
            "wave_number": n,
            "frequency_hz": f,
            "measured_hz": measured,
            "contributions_hz": {
                "bending": c.bending_hz,
                "inflation": c.inflation_hz,
                "radial": c.radial_hz,
                "torsion": c.torsion_hz,
            },
        }));
    }
    out.human("\nFrequencies (n = 0: Eq. 10; n >= 1: Eq. 3 in the ring's formulation) and the Eq. 12/13 vector components");
    out.human(&t.render());

    let phys = tire.belt.to_physical(ring.coefficients());
    let mut p = Table::new(&["quantity", "value", "unit"]);
    p.row(vec![
        "belt bending stiffness EI (Eq. 4a)".into(),
        sig(phys.bending_stiffness, 4),
        "N m^2".into(),
    ]);
    p.row(vec![
        "belt tension TI (Eq. 4b)".into(),
        sig(phys.tension, 4),
        "N".into(),
    ]);
    p.row(vec![
        "radial bedding stiffness kR (Eq. 4c)".into(),
        sig(phys.radial_stiffness, 4),
        "N/m^3".into(),
    ]);
    p.row(vec![
        "tangential bedding stiffness kT (Eq. 4d)".into(),
        sig(phys.tangential_stiffness, 4),
        "N/m^3".into(),
    ]);
    let mut hoop = Value::Null;
    let mut ci_hoop = Value::Null;
    if let Some(pr) = tire.pressure {
        let th = tire.belt.hoop_tension(pr).unwrap_or(f64::NAN);
        let ci = tire.belt.hoop_inflation_coefficient(pr).unwrap_or(f64::NAN);
        p.row(vec![
            format!("hoop tension p*R*b at {:.1} kPa (Eq. 14)", pr / 1e3),
            sig(th, 4),
            "N".into(),
        ]);
        p.row(vec![
            "hoop estimate of cI (Eq. 15)".into(),
            thousands(ci),
            "(rad/s)^2".into(),
        ]);
        hoop = json!(th);
        ci_hoop = json!(ci);
    }
    out.human(&format!(
        "\nPhysical quantities (belt {} kg, R = {} m, b = {} m)",
        tire.belt.mass, tire.belt.radius, tire.belt.width
    ));
    out.human(&p.render());

    let c = ring.coefficients();
    out.json(&json!({
        "tire": tire.name,
        "file": tire.file,
        "formulation": ring.formulation().name(),
        "c_b": c.c_b, "c_i": c.c_i, "c_r": c.c_r, "c_t": c.c_t,
        "modes": rows,
        "physical": {
            "bending_stiffness_n_m2": phys.bending_stiffness,
            "tension_n": phys.tension,
            "radial_stiffness_n_m3": phys.radial_stiffness,
            "tangential_stiffness_n_m3": phys.tangential_stiffness,
            "pressure_pa": tire.pressure,
            "hoop_tension_n": hoop,
            "hoop_c_i": ci_hoop,
        },
    }));

    if let Some(path) = &args.common.plot {
        let ns: Vec<u32> = (1..=args.max_wave_number).collect();
        let comp = |k: usize| -> Vec<f64> {
            ns.iter()
                .map(|&n| {
                    let c = ring.contributions(n);
                    [c.bending_hz, c.inflation_hz, c.radial_hz, c.torsion_hz][k]
                })
                .collect()
        };
        let mut components = vec![
            ("inflation x (Hz)".to_owned(), comp(1)),
            ("radial y (Hz)".to_owned(), comp(2)),
            ("torsion z (Hz)".to_owned(), comp(3)),
        ];
        if c.c_b != 0.0 {
            components.insert(0, ("bending (Hz)".to_owned(), comp(0)));
        }
        components.push((
            "f_n, Eq. 3 (Hz)".to_owned(),
            ns.iter().map(|&n| ring.mode_frequency_hz(n)).collect(),
        ));
        plot::bar_chart(
            path,
            &BarChart {
                title: format!(
                    "Stiffness contributions to the ring modes (Fig. 6), {}",
                    tire.name
                ),
                x_label: "circumferential wave number n".into(),
                y_label: "contribution (Hz)".into(),
                categories: ns.iter().map(ToString::to_string).collect(),
                components,
            },
        )?;
    }
    Ok(())
}
