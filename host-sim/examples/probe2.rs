#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]
use ringtire_host_sim::full::*;
use ringtire_host_sim::tire_file::TireFile;
fn main() {
    let tire = TireFile::load_or_default(None).unwrap();
    let p = FullParams::from_tire(&tire, 128).unwrap();
    let mut m = FullModel::new(p, ModelOptions { dt: None, damping: false, friction: false }).unwrap();
    let road = Road::flat();
    let mut s = m.initial_state([0.0, 1.0], [0.0, 0.0], std::f64::consts::TAU * 10.0);
    let ctl = Control { spindle: Spindle::Fixed, spin: Spin::Free { torque: 0.0 }, relax: 0.0 };
    let e0 = m.energy(&s).total();
    let mut emax: f64 = 0.0;
    let t = std::time::Instant::now();
    let steps = (1.0 / m.dt()).round() as usize;
    for i in 0..steps {
        m.step(&mut s, &road, &ctl);
        if i % 100 == 0 { let e = m.energy(&s).total(); emax = emax.max((e - e0).abs()); }
    }
    let el = t.elapsed();
    println!("steps {steps} {:?} per step {:.2} us; E0 {e0:.3} max drift {:.3e} rel {:.3e}", el, el.as_secs_f64()/steps as f64*1e6, emax, emax/e0);
    let ek = 0.5*(m.params.belt_mass*m.params.belt_radius.powi(2)+m.params.wheel_inertia)*(std::f64::consts::TAU*10.0f64).powi(2);
    println!("rigid KE {ek:.3}, omega now {:.4} Hz", s.omega/std::f64::consts::TAU);
}
