#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]
use ringtire_host_sim::full::{linear, FullModel, FullParams, ModelOptions};
use ringtire_host_sim::tire_file::TireFile;
fn main() {
    let tire = TireFile::load_or_default(None).unwrap();
    let ns: usize = std::env::args().nth(1).map_or(128, |s| s.parse().unwrap());
    let p = FullParams::from_tire(&tire, ns).unwrap();
    let t = std::time::Instant::now();
    let mut m = FullModel::new(p, ModelOptions::default()).unwrap();
    println!("dt {} limit {} ({:?})", m.dt(), m.d.dt_limit, t.elapsed());
    let all = linear::modes(&mut m);
    println!("eig {:?}", t.elapsed());
    let ring = tire.ring;
    for (i, md) in linear::ring_modes(&all, 8).iter().enumerate() {
        let f = ring.mode_frequency_hz(i as u32);
        if let Some(md) = md { println!("n={i} {:?} full {:.3} ring {:.3} err {:.3}% zeta {:.4}", md.kind, md.frequency_hz, f, 100.0*(md.frequency_hz/f-1.0), md.damping_ratio); }
    }
    for md in all.iter().filter(|m| m.kind == linear::ModeKind::Breathing).take(1) { println!("breathing {:.1}", md.frequency_hz); }
    println!("max {:.1}", all.last().unwrap().frequency_hz);
}
