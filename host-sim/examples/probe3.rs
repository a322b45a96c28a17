#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]
use ringtire_host_sim::full::*;
use ringtire_host_sim::rigs::settle;
use ringtire_host_sim::tire_file::TireFile;
fn main() {
    let tire = TireFile::load_or_default(None).unwrap();
    let p = FullParams::from_tire(&tire, 128).unwrap();
    let mut m = FullModel::new(p, ModelOptions::default()).unwrap();
    let road = Road::flat();
    let t = std::time::Instant::now();
    let mut s = m.initial_state([0.0, m.params.unloaded_radius], [0.0, 0.0], 0.0);
    for i in 1..=12 {
        let d = 0.004 * i as f64;
        let o = settle::at_deflection(&mut m, &mut s, &road, d).unwrap();
        println!("d {:.1} mm Fz {:.0} N len {:.1} mm n {} KFP {:.3e} t {:.3}", d*1e3, o.fz, o.contact_length*1e3, o.contact_elements, o.stick_shear_stiffness, s.t);
    }
    println!("{:?}", t.elapsed());
}
