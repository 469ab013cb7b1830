//! Build script: puts memory.x on the linker's path and writes the controller configuration the
//! firmware runs (the file named by WMM_FIRMWARE_CONFIG, written by `cargo xtask pil` from a scenario,
//! or the paper's configuration, sized from the robot's arm for another robot, when it is unset).

use std::path::PathBuf;

const DEFAULT_PAPER: &str = "\
use controller::config::Config;

/// The paper's controller configuration (no scenario given at build time).
pub fn config() -> Config<f32, NA> {
    Config::paper()
}

/// The description's nominal parameters.
pub fn params() -> Params<f32> {
    Params::<f64>::default().cast::<f32>()
}
";

const DEFAULT_OTHER: &str = "\
use controller::config::Config;

/// The paper's configuration sized from the robot's arm (no scenario given at build time).
pub fn config() -> Config<f32, NA> {
    Config::for_arm(&super::robot::ARM_JOINTS)
}

/// The description's nominal parameters.
pub fn params() -> Params<f32> {
    Params::<f64>::default().cast::<f32>()
}
";

fn main() {
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    std::fs::copy("memory.x", out.join("memory.x")).expect("memory.x is readable");
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-env-changed=WMM_FIRMWARE_CONFIG");
    let text = match std::env::var_os("WMM_FIRMWARE_CONFIG") {
        Some(path) => {
            println!("cargo:rerun-if-changed={}", PathBuf::from(&path).display());
            std::fs::read_to_string(&path).unwrap_or_else(|e| {
                panic!(
                    "WMM_FIRMWARE_CONFIG={}: {e}",
                    PathBuf::from(&path).display()
                )
            })
        }
        None if std::env::var_os("CARGO_FEATURE_PAPER").is_some() => DEFAULT_PAPER.to_string(),
        None => DEFAULT_OTHER.to_string(),
    };
    std::fs::write(out.join("config.rs"), text).expect("OUT_DIR is writable");
}
