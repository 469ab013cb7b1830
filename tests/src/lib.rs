//! Test support: the independent numeric rigid-body oracle used only to check generated models,
//! the list of checked-in robots the integration tests iterate over, seeded random states, and
//! the error scale at which a model quantity is compared with the oracle.

pub mod oracle;

use nalgebra::SVector;
use std::path::{Path, PathBuf};

/// Every checked-in robot as (directory name, path of its `robot.yaml`), sorted by name:
/// the descriptions `cargo xtask codegen` regenerates from `model/robots/<name>/`.
pub fn robots() -> Vec<(String, PathBuf)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model/robots");
    let mut v: Vec<(String, PathBuf)> = std::fs::read_dir(&dir)
        .expect("model/robots exists")
        .filter_map(|e| {
            let e = e.ok()?;
            let yaml = e.path().join("robot.yaml");
            yaml.is_file()
                .then(|| (e.file_name().to_string_lossy().into_owned(), yaml))
        })
        .collect();
    v.sort();
    v
}

/// `n` pseudo-random states (q, nu) with every entry in [-2, 2), from a xorshift generator seeded
/// with `seed` (nonzero): deterministic, and without a dependency.
pub fn random_states<const NQ: usize, const NV: usize>(
    seed: u64,
    n: usize,
) -> Vec<(SVector<f64, NQ>, SVector<f64, NV>)> {
    let mut x = seed;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
    };
    (0..n)
        .map(|_| {
            (
                SVector::from_fn(|_, _| next()),
                SVector::from_fn(|_, _| next()),
            )
        })
        .collect()
}

/// Names of the ten compared quantities, in the order the oracle tests list them.
pub const QUANTITIES: [&str; 10] = ["M", "C", "G", "A", "S", "B", "Mbar", "Cbar", "Gbar", "Bbar"];

/// The floor under the scale of quantity `name` when comparing it with the oracle: C and Cbar are
/// sums of M-sized (Mbar-sized) entries times rates that may cancel, and the oracle differentiates
/// M numerically, so their error scale is |M| |qd| (|Mbar| |nu|); G and Gbar vanish for some arms
/// at rest, so they are compared against a fraction of the mass scale; the rest only against 1e-12.
pub fn error_floor(name: &str, m_max: f64, mbar_max: f64, qd_max: f64, nu_max: f64) -> f64 {
    match name {
        "C" => m_max * qd_max,
        "Cbar" => mbar_max * nu_max,
        n if n.starts_with('G') => m_max * 1e-3,
        _ => 1e-12,
    }
}
