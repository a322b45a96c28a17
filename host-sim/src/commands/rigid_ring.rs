//! `ringtire rigid-ring`: the 3-DOF rigid belt in ground contact (Eq. 22), forward and inverse.

use crate::cli::RigidRingArgs;
use crate::error::{Error, Result};
use crate::output::{Out, Table, sig};
use crate::tire_file::TireFile;
use crate::units::{self, Dimension};
use ringtire::rigid_ring::{self, RigidRing, RigidRingModes};
use serde_json::json;

fn quantity(option: &str, text: &str, dim: Dimension) -> Result<f64> {
    units::parse_or_si(text, dim).map_err(|e| Error::option(option, e))
}

fn modes_text(r: &RigidRing, m: &RigidRingModes) -> String {
    let mut t = Table::new(&["mode", "frequency (Hz)", "thetaW*R", "thetaB*R", "x"]);
    for k in 0..3 {
        let s = m.shapes[k];
        t.row(vec![
            (k + 1).to_string(),
            format!("{:.2}", m.frequencies_hz[k]),
            format!("{:+.3}", s[0] * r.belt_radius),
            format!("{:+.3}", s[1] * r.belt_radius),
            format!("{:+.3}", s[2]),
        ]);
    }
    format!(
        "KFP = {} N/m, IW = {} kg m^2, mB = {} kg, R = {} m\n\
         Mode shapes as displacement at the belt radius (m), largest component +1:\n{}",
        sig(r.footprint_stiffness, 4),
        sig(r.wheel_inertia, 4),
        r.belt_mass,
        r.belt_radius,
        t.render()
    )
}

/// Runs `ringtire rigid-ring`.
///
/// # Errors
/// File and option errors; no physical solution of the inverse problem.
pub fn run(args: &RigidRingArgs) -> Result<()> {
    let out = Out {
        json: args.common.json,
    };
    let tire = TireFile::load_or_default(args.tire.as_deref())?;
    let c = tire.ring.coefficients();
    out.human(&format!(
        "{} ({}): cR = {:.0}, cT = {:.0} (rad/s)^2; unloaded torsion {:.2} Hz, translation {:.2} Hz",
        tire.name,
        tire.file,
        c.c_r,
        c.c_t,
        ringtire::rad_s_to_hz(c.c_t.sqrt()),
        ringtire::rad_s_to_hz((0.5 * (c.c_r + c.c_t)).sqrt())
    ));
    let forward = (&args.footprint_stiffness, &args.wheel_inertia);
    let inverse = (&args.f1, &args.f2);
    let (ring, direction) = match (forward, inverse) {
        ((Some(k), Some(i)), (None, None)) => (
            RigidRing {
                belt_mass: tire.belt.mass,
                belt_radius: tire.belt.radius,
                c_r: c.c_r,
                c_t: c.c_t,
                footprint_stiffness: quantity("--footprint-stiffness", k, Dimension::Stiffness)?,
                wheel_inertia: quantity("--wheel-inertia", i, Dimension::Inertia)?,
            },
            "forward",
        ),
        ((None, None), (Some(f1), Some(f2))) => {
            let f1 = quantity("--f1", f1, Dimension::Frequency)?;
            let f2 = quantity("--f2", f2, Dimension::Frequency)?;
            let r = rigid_ring::identify(tire.belt.mass, tire.belt.radius, c.c_r, c.c_t, f1, f2)
                .map_err(|e| {
                    Error::Model(format!(
                        "rigid-ring inverse (f1 = {f1} Hz, f2 = {f2} Hz): {e}"
                    ))
                })?;
            (r, "inverse")
        }
        _ => {
            return Err(Error::option(
                "--footprint-stiffness/--wheel-inertia or --f1/--f2",
                "give both --footprint-stiffness and --wheel-inertia (forward), or both --f1 and --f2 (inverse)",
            ));
        }
    };
    let m = ring
        .modes()
        .map_err(|e| Error::Model(format!("rigid-ring: {e}")))?;
    if direction == "inverse" {
        out.human("Identified from the two lowest loaded fore/aft frequencies:");
    }
    out.human(&modes_text(&ring, &m));
    if let Some(path) = &args.common.plot {
        let r = ring.belt_radius;
        let comp =
            |k: usize, scale: f64| m.shapes.iter().map(|s| s[k] * scale).collect::<Vec<f64>>();
        crate::plot::bar_chart(
            path,
            &crate::plot::BarChart {
                title: format!(
                    "Rigid belt in ground contact, mode shapes (Fig. 16), {}",
                    tire.name
                ),
                x_label: "mode".into(),
                y_label: "displacement at the belt radius (-)".into(),
                categories: m
                    .frequencies_hz
                    .iter()
                    .map(|f| format!("{f:.1} Hz"))
                    .collect(),
                components: vec![
                    ("wheel rotation thetaW*R".into(), comp(0, r)),
                    ("belt rotation thetaB*R".into(), comp(1, r)),
                    ("belt fore/aft x".into(), comp(2, 1.0)),
                ],
            },
        )?;
    }
    out.json(&json!({
        "tire": tire.name,
        "direction": direction,
        "belt_mass_kg": ring.belt_mass,
        "belt_radius_m": ring.belt_radius,
        "c_r": ring.c_r,
        "c_t": ring.c_t,
        "footprint_stiffness_n_m": ring.footprint_stiffness,
        "wheel_inertia_kg_m2": ring.wheel_inertia,
        "frequencies_hz": m.frequencies_hz,
        "mode_shapes": m.shapes.iter().map(|s| json!({
            "theta_w_rad": s[0], "theta_b_rad": s[1], "x_m": s[2],
        })).collect::<Vec<_>>(),
    }));
    Ok(())
}
