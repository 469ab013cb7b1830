//! Module emission: a verified symbolic model becomes one checked-in Rust module.
//!
//! [`generate`] loads a description, derives and verifies its dynamics (every
//! property must pass before anything is emitted), and returns the module source
//! together with a readable summary and statistics. The pieces:
//!
//! - [`module`]: the generated module and its ten functions; `items` the constants, `Params` and
//!   `Model`; `forward` the sparse factorisation of Mbar, forward and inverse dynamics; [`doc`] the module's documentation with the verifier's report;
//! - [`summary`] and [`print`](mod@print): the text summary a reviewer reads;
//! - [`modlist`]: the crate root `model/src/lib.rs` listing every robot module;
//! - [`report`]: numeric evaluation of a model at one state (the `eval` JSON);
//! - `shared`: the names and the error every other part uses (a leaf, so the parts form a DAG:
//!   this file -> `module`, `summary`; `module` -> `items`, `doc`; `summary` -> `doc`; all of
//!   them -> `print`, `shared`).

mod bias;
mod derivatives;
pub mod doc;
mod forward;
mod items;
mod meta;
pub mod modlist;
pub mod module;
pub mod print;
pub mod regressor;
pub mod report;
mod shared;
pub mod summary;
mod trig_input;

pub use shared::HEADER;

use crate::Error;
use crate::derive::{Derived, VerifyReport, derive, verify};
use crate::description::{Robot, load};
use crate::expr::count::OpCount;
use std::path::Path;
use std::time::{Duration, Instant};

/// One generated robot module.
#[derive(Debug, Clone)]
pub struct Generated {
    /// Module name (the description's `name`), also the file stem `model/src/<name>.rs`.
    pub name: String,
    /// The module source; deterministic bytes.
    pub source: String,
    /// Readable summary: coordinates, parameters, and for small robots every nonzero entry.
    pub summary: String,
    /// Non-fatal findings of the description loader, with numbers.
    pub warnings: Vec<String>,
    /// What the verifier established, property by property (also in the module's doc).
    pub verification: VerifyReport,
    /// Timing and size statistics (not part of the deterministic output).
    pub stats: GenStats,
}

/// Costs of one generation.
#[derive(Debug, Clone, Copy, Default)]
pub struct GenStats {
    /// Time to load the description.
    pub load: Duration,
    /// Time to derive M, C, G, A, S, B and the reduced terms.
    pub derive: Duration,
    /// Time to verify every property.
    pub verify: Duration,
    /// Time to emit and format the module.
    pub emit: Duration,
    /// Operations of the ten functions written as trees (no sharing): the cost before CSE.
    pub ops_before: OpCount,
    /// Operations actually emitted after common-subexpression elimination.
    pub ops_after: OpCount,
    /// Operations emitted for `reduced_dynamics_partials` (after CSE), not in `ops_after`.
    pub ops_derivatives: OpCount,
    /// Lines of the generated module.
    pub lines: usize,
}

/// Loads, derives, verifies and emits the robot described by `yaml`.
///
/// # Errors
/// The description's validation error, the derivation's error, the first failed
/// property (naming property and entry), or an emission error.
pub fn generate(yaml: &Path) -> Result<Generated, Error> {
    let t = Instant::now();
    let robot = load(yaml)?;
    let load_time = t.elapsed();
    let mut g = generate_robot(&robot)?;
    g.stats.load = load_time;
    Ok(g)
}

/// Derives, verifies and emits an already loaded robot; see [`generate`].
///
/// # Errors
/// As [`generate`], without the loading errors.
pub fn generate_robot(robot: &Robot) -> Result<Generated, Error> {
    let t = Instant::now();
    let mut d = derive(robot)?;
    let derive_time = t.elapsed();
    let t = Instant::now();
    let verification = verify(&mut d)?;
    let verify_time = t.elapsed();
    let t = Instant::now();
    let emitted = module::emit_module(&d, &verification)?;
    let summary = summary::summarize(&d, &verification);
    let emit_time = t.elapsed();
    let lines = emitted.source.lines().count();
    Ok(Generated {
        name: d.robot.name.clone(),
        source: emitted.source,
        summary,
        warnings: d.robot.warnings.clone(),
        verification,
        stats: GenStats {
            load: Duration::ZERO,
            derive: derive_time,
            verify: verify_time,
            emit: emit_time,
            ops_before: emitted.ops_before,
            ops_after: emitted.ops_after,
            ops_derivatives: emitted.ops_derivatives,
            lines,
        },
    })
}

/// Loads and derives (without verification or emission) for numeric inspection.
///
/// # Errors
/// The description's or the derivation's error.
pub fn derive_only(yaml: &Path) -> Result<Derived, Error> {
    derive(&load(yaml)?)
}
