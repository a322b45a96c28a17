//! Puts `memory.x` where cortex-m-rt's `link.x` finds it, and the exported coefficients where
//! `src/main.rs` includes them from: `src/exported.rs`, or the file named by the environment
//! variable `RINGTIRE_EXPORTED` (another size or rate, as `ringtire export --modes N --elements
//! M --rate-hz F --rust FILE` writes it). Refuses to build the firmware without them.
use std::path::PathBuf;

fn main() {
    let out = PathBuf::from(std::env::var_os("OUT_DIR").unwrap_or_default());
    if let Err(e) = std::fs::write(out.join("memory.x"), include_bytes!("memory.x")) {
        eprintln!("cannot write memory.x to {}: {e}", out.display());
        std::process::exit(1);
    }
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-env-changed=RINGTIRE_EXPORTED");
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let exported = std::env::var_os("RINGTIRE_EXPORTED")
        .map_or_else(|| manifest.join("src/exported.rs"), PathBuf::from);
    println!("cargo:rerun-if-changed={}", exported.display());
    let bare_metal = std::env::var("CARGO_CFG_TARGET_OS").is_ok_and(|os| os == "none");
    if !bare_metal {
        return;
    }
    if let Err(e) = std::fs::copy(&exported, out.join("exported.rs")) {
        eprintln!(
            "error: cannot read {}: {e}. It holds the reduced model's coefficients, generated at \
             build time. From the repository root run\n  \
             cargo run --release -p ringtire-host-sim -- export --rate-hz 10000 --rust firmware-example/src/exported.rs",
            exported.display()
        );
        std::process::exit(1);
    }
}
