#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]
use ringtire_host_sim::full::*;
use ringtire_host_sim::rigs::cleat;
use ringtire_host_sim::tire_file::TireFile;
fn main() {
    let tire = TireFile::load_or_default(None).unwrap();
    let p = FullParams::from_tire(&tire, 128).unwrap();
    let mut m = FullModel::new(p, ModelOptions::default()).unwrap();
    let prep = cleat::prepare(&mut m, Surface::Flat, 4450.0).unwrap();
    let t = std::time::Instant::now();
    for _ in 0..3 { let r = cleat::run_speed(&mut m, &prep, Surface::Flat, &CleatShape::Semicircular { radius: 0.01 }, 30.0/3.6).unwrap(); let a = r.analyse(); if a.fz_peaks.is_empty() { println!("x"); } }
    let el = t.elapsed().as_secs_f64() / 3.0;
    println!("0.9 s sim in {el:.3} s: real-time factor {:.3}, {:.2} us/step", el / 0.9, el / 0.9 * 1e5);
}
