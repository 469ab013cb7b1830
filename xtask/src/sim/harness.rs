//! The simulator harness for a robot kept outside the repository: its module generated into a crate
//! under `target/sim/harness/`, compiled against snapshots of `model` and `controller` and run.
//!
//! It reuses the bench harness's mechanism ([`crate::bench::harness`]): the workspace's profiles,
//! dependency versions and lock file, the crates copied in at write time (so edits made meanwhile
//! neither trigger rebuilds nor mix versions) and the project's target directory (so dependencies
//! are built once).
//!
//! The copies live under `snapshot/`, not at the top of the harness workspace. Cargo derives a path
//! package's artifact names from its path relative to the workspace root, so copies at `model/` and
//! `controller/` would share the project's own release artifacts of those packages: each build of
//! one would replace the other's, and the project's next build would take the harness copy's
//! fingerprint for its own and could link a stale controller.

use crate::bench::harness::{copy_tree, inherited_manifest, write};
use anyhow::{Context, bail};
use std::ffi::OsString;
use std::path::Path;
use std::process::Command;

/// The runner's `main.rs`; `__ROBOT__` stands for the module name.
const MAIN: &str = "\
//! Simulator for robot __ROBOT__ (written by cargo xtask sim; do not edit).

// The generated module names the model crate's items through `crate::`.
pub use model::{ArmJoint, Dynamics, ForwardTerms, Identification, JointKind, MassFactor, ReducedTerms, ResidualPartials, body_of_standard, standard_of_body, trig};

#[rustfmt::skip]
#[allow(clippy::all, clippy::pedantic)]
pub mod __ROBOT__;

fn main() -> std::process::ExitCode {
    controller::sim::app::main(&[__ROBOT__::NAME], &|s, path, variants, progress| {
        if s.robot != __ROBOT__::NAME {
            return Err(controller::sim::Error::Scenario {
                path: path.to_path_buf(),
                element: \"robot\".into(),
                problem: format!(\"this harness simulates robot '__ROBOT__', not '{}'\", s.robot),
            });
        }
        controller::sim_run!(__ROBOT__, s, path, variants, progress)
    })
}
";

/// The manifest with the workspace dependencies on the copied crates pointing into `snapshot/`.
fn snapshot_paths(manifest: &str) -> String {
    let mut out = manifest.to_owned();
    for krate in SNAPSHOT {
        out = out.replace(
            &format!("{{ path = \"{krate}\""),
            &format!("{{ path = \"snapshot/{krate}\""),
        );
    }
    out
}

/// The crates the harness copies (under `snapshot/`).
const SNAPSHOT: [&str; 2] = ["model", "controller"];

/// The manifest without the profile overrides of packages the harness does not hold (`codegen`,
/// `tests`, `model-eval`), which cargo would warn about on every build.
fn without_absent_packages(manifest: &str) -> String {
    let mut out = String::new();
    let mut skip = false;
    for line in manifest.lines() {
        let t = line.trim();
        if t.starts_with('[') {
            // `[profile.dev.package."*"]` and the copied crates' overrides stay.
            skip = t.starts_with("[profile.")
                && t.split_once(".package.").is_some_and(|(_, rest)| {
                    let name = rest.trim_end_matches(']').trim_matches('"');
                    name != "*" && !SNAPSHOT.contains(&name)
                });
        }
        if !skip {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// Generates `yaml`, writes the harness, builds it (release) and runs the robot's default scenario
/// with the simulator options `sim_args`, compiled as `build` says ([`super::Build`]).
pub fn run(
    root: &Path,
    yaml: &Path,
    sim_args: &[OsString],
    build_for: super::Build,
) -> anyhow::Result<()> {
    let g = codegen::generate::generate(yaml).map_err(|e| anyhow::anyhow!("{e}"))?;
    let dir = root.join("target/sim/harness");
    let manifest = std::fs::read_to_string(root.join("Cargo.toml"))
        .with_context(|| format!("{}: cannot read", root.join("Cargo.toml").display()))?;
    write(
        &dir.join("Cargo.toml"),
        &format!(
            "# Written by cargo xtask sim; do not edit.\n[workspace]\nresolver = \"3\"\n\
             members = [\"runner\", \"snapshot/model\", \"snapshot/controller\"]\n\n{}",
            snapshot_paths(&without_absent_packages(&inherited_manifest(&manifest)))
        ),
    )?;
    for krate in SNAPSHOT {
        let dst = dir.join("snapshot").join(krate);
        if dst.exists() {
            std::fs::remove_dir_all(&dst)
                .with_context(|| format!("{}: cannot clear", dst.display()))?;
        }
        copy_tree(&root.join(krate), &dst)?;
    }
    std::fs::copy(root.join("Cargo.lock"), dir.join("Cargo.lock"))
        .with_context(|| format!("{}: cannot copy", root.join("Cargo.lock").display()))?;
    let runner = dir.join("runner");
    if runner.exists() {
        std::fs::remove_dir_all(&runner)
            .with_context(|| format!("{}: cannot clear", runner.display()))?;
    }
    write(
        &runner.join("Cargo.toml"),
        "[package]\nname = \"sim_harness\"\nversion = \"0.0.0\"\nedition = \"2024\"\npublish = false\n\n\
         [dependencies]\nmodel = { path = \"../snapshot/model\", features = [\"std\"] }\n\
         controller = { path = \"../snapshot/controller\", features = [\"sim\"] }\n\
         nalgebra = { version = \"0.35\", features = [\"std\"] }\n",
    )?;
    write(
        &runner.join("src/main.rs"),
        &MAIN.replace("__ROBOT__", &g.name),
    )?;
    write(&runner.join(format!("src/{}.rs", g.name)), &g.source)?;
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut build = Command::new(&cargo);
    build
        .args(["build", "--release", "-p", "sim_harness", "--manifest-path"])
        .arg(dir.join("Cargo.toml"));
    let target = build_for.apply(&mut build)?;
    let status = build
        .status()
        .context("cannot run cargo to build the simulator harness")?;
    if !status.success() {
        bail!("{}: the simulator harness failed to build", dir.display());
    }
    let status = Command::new(target.join("release/sim_harness"))
        .current_dir(root)
        .arg("--robot")
        .arg(&g.name)
        .arg("--scenarios-dir")
        .arg(root.join("scenarios"))
        .args(sim_args)
        .status()
        .context("cannot start the simulator harness")?;
    if !status.success() {
        bail!("simulator harness for {} failed ({status})", yaml.display());
    }
    Ok(())
}
