//! Puts `memory.x` where cortex-m-rt's `link.x` finds it, and refuses to build the firmware
//! without the exported coefficients.
use std::path::PathBuf;

fn main() {
    let out = PathBuf::from(std::env::var_os("OUT_DIR").unwrap_or_default());
    if let Err(e) = std::fs::write(out.join("memory.x"), include_bytes!("memory.x")) {
        eprintln!("cannot write memory.x to {}: {e}", out.display());
        std::process::exit(1);
    }
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-changed=src/exported.rs");
    let bare_metal = std::env::var("CARGO_CFG_TARGET_OS").is_ok_and(|os| os == "none");
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    if bare_metal && !manifest.join("src/exported.rs").exists() {
        eprintln!(
            "error: firmware-example/src/exported.rs is missing: it holds the reduced model's \
             coefficients, generated at build time. From the repository root run\n  \
             cargo run --release -p ringtire-host-sim -- export --rate-hz 10000 --rust firmware-example/src/exported.rs"
        );
        std::process::exit(1);
    }
}
