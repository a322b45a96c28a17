//! How geometrically nonlinear is the full model's footprint? Settles the full model at a
//! deflection d (friction off), takes the settled contact forces, applies them to the full
//! model's own linearised stiffness (no contact), and compares the bottom node's linear
//! displacement with the nonlinear one. A linear (modal) model under the same forces is stiffer
//! by the printed ratio. Run: `cargo run --release -p ringtire-host-sim --example nonlinearity`.
#![allow(clippy::unwrap_used, clippy::expect_used)]
use ringtire_host_sim::full::*;
use ringtire_host_sim::rigs::settle;
use ringtire_host_sim::tire_file::TireFile;
fn main() {
    let tire = TireFile::load_or_default(None).unwrap();
    let p = FullParams::from_tire(&tire, 128).unwrap();
    let mut m = FullModel::new(
        p,
        ModelOptions {
            friction: false,
            ..ModelOptions::default()
        },
    )
    .unwrap();
    let (k, _) = linear::matrices(&mut m);
    let lu = k.clone().lu();
    let r0 = m.params.unloaded_radius;
    for d in [0.005, 0.010, 0.020, 0.029] {
        let mut s = m.initial_state([0.0, r0], [0.0, 0.0], 0.0);
        settle::at_deflection(&mut m, &mut s, &Road::flat(), d).unwrap();
        // Node forces from contact = -(structural forces) at equilibrium.
        let (f, _, _) = m.structural_forces(&s);
        let rhs =
            nalgebra::DVector::from_iterator(2 * f.len(), f.iter().flat_map(|v| [-v[0], -v[1]]));
        let u = lu.solve(&rhs).unwrap();
        let c = s.center;
        let b = 64;
        let nl = (s.pos[b][1] - c[1]) + m.params.belt_radius; // upward displacement of the bottom node
        let lin = u[2 * b + 1];
        println!(
            "d {:.0} mm: bottom node up {:.3} mm nonlinear, {:.3} mm linear under the same forces (ratio {:.3})",
            d * 1e3,
            nl * 1e3,
            lin * 1e3,
            lin / nl
        );
    }
}
