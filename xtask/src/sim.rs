//! `cargo xtask sim [scenario ...] [--robot NAME|PATH ...] [--controller ...]`: run scenarios in the
//! closed-loop simulator.
//!
//! xtask never links the generated model: it spawns
//! `cargo run --release -p controller --features sim --bin sim -- ...` from the workspace root, passing
//! the scenario folder and the output folder explicitly, so a stale or broken model cannot break the
//! other xtask commands. Scenario files write `target/sim/<scenario>/`; `--robot NAME` runs the
//! default scenario of a robot under `model/robots/` into `target/sim/<NAME>/` (a robot added there
//! but not generated yet is generated first); `--robot path/to/robot.yaml` generates a robot kept
//! outside the repository into a harness crate under `target/sim/harness/` ([`harness`]) and runs its
//! default scenario there.

mod harness;

use anyhow::{Context, bail};
use std::path::{Path, PathBuf};

/// Command-line arguments of `cargo xtask sim`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario names under scenarios/ (without .yaml) or paths; every scenario when neither a
    /// scenario nor --robot is given.
    pub scenarios: Vec<String>,
    /// Run the default scenario of a robot: a name under model/robots/, or the path of a robot.yaml
    /// kept anywhere (repeat for several).
    #[arg(long = "robot", value_name = "NAME|PATH")]
    pub robots: Vec<String>,
    /// Run these controller variants instead of each scenario's list: feedback, nn, computed_torque,
    /// computed_torque_nn (repeat the flag or separate by commas).
    #[arg(long = "controller", value_delimiter = ',')]
    pub controllers: Vec<String>,
    /// Output folder (default target/sim).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Skip the PNG plots.
    #[arg(long)]
    pub no_plots: bool,
    /// A parameter file (as `cargo xtask identify --out` writes it) for the controller's nominal
    /// model in every run, in place of each scenario's `nominal_params_file`.
    #[arg(long, value_name = "FILE")]
    pub nominal_params: Option<PathBuf>,
    /// Build the simulator for this machine's CPU (`-C target-cpu=native`, in the target directory
    /// `sim-native` of its own). The outputs are the same; the runs are faster.
    #[arg(long)]
    pub native: bool,
}

/// The target directory, under the project's, of `--native` builds: their artifacts differ from the
/// portable build's, which would otherwise be rebuilt after every switch between the two.
const NATIVE_TARGET: &str = "sim-native";

/// Makes the cargo invocation `cmd` build for this machine's CPU, in [`NATIVE_TARGET`], keeping any
/// RUSTFLAGS of the caller; returns that target directory.
///
/// Rust never contracts a multiply and an add into a fused multiply-add, and the controller's and
/// the model's functions are plain IEEE arithmetic (libm in software), so the wider instructions
/// change the speed but not a bit of the results.
pub(crate) fn build_native(cmd: &mut std::process::Command) -> anyhow::Result<PathBuf> {
    let target = crate::workspace::target_dir()?.join(NATIVE_TARGET);
    let caller = std::env::var("RUSTFLAGS").ok();
    cmd.env("CARGO_TARGET_DIR", &target)
        .env("RUSTFLAGS", native_rustflags(caller.as_deref()));
    Ok(target)
}

/// The caller's RUSTFLAGS (if any) followed by `-C target-cpu=native`.
fn native_rustflags(caller: Option<&str>) -> String {
    match caller.map(str::trim).filter(|f| !f.is_empty()) {
        Some(f) => format!("{f} -C target-cpu=native"),
        None => "-C target-cpu=native".to_owned(),
    }
}

/// Whether a `--robot` value names a description file rather than a robot under model/robots/.
fn is_path(robot: &str) -> bool {
    let p = Path::new(robot);
    p.extension().is_some_and(|x| x == "yaml") || p.components().count() > 1
}

/// The simulator options every run gets: controllers, plots, output folder.
fn common_args(args: &Args, out: &Path) -> anyhow::Result<Vec<std::ffi::OsString>> {
    let mut v: Vec<std::ffi::OsString> = Vec::new();
    if let Some(p) = &args.nominal_params {
        // The simulator runs from the workspace root: the caller's relative path is resolved here.
        let abs = std::fs::canonicalize(p)
            .with_context(|| format!("--nominal-params {}: cannot read", p.display()))?;
        v.push("--nominal-params".into());
        v.push(abs.into());
    }
    for c in &args.controllers {
        v.push("--controller".into());
        v.push(c.into());
    }
    v.push("--out".into());
    v.push(out.into());
    if args.no_plots {
        v.push("--no-plots".into());
    }
    Ok(v)
}

/// Runs `cargo xtask sim`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let root = crate::workspace::root()?;
    let out = match &args.out {
        Some(o) if o.is_absolute() => o.clone(),
        Some(o) => std::env::current_dir()?.join(o),
        None => root.join("target").join("sim"),
    };
    let (paths, names): (Vec<&String>, Vec<&String>) = args.robots.iter().partition(|r| is_path(r));
    let mut missing = false;
    for n in &names {
        if !root
            .join("model/robots")
            .join(n)
            .join("robot.yaml")
            .is_file()
        {
            let known = crate::codegen::discover(&root.join("model/robots"))?
                .into_iter()
                .map(|(n, _)| n)
                .collect::<Vec<_>>()
                .join(", ");
            bail!("--robot {n}: no model/robots/{n}/robot.yaml (known: {known}; or give a path)");
        }
        missing |= !root.join("model/src").join(format!("{n}.rs")).is_file();
    }
    if missing {
        // A robot added as two files under model/robots/: generate the model crate so that the
        // simulator binary compiles it in.
        crate::codegen::run(crate::codegen::Args {
            check: false,
            robot: None,
            out: None,
        })?;
    }
    if !args.scenarios.is_empty() || !names.is_empty() || paths.is_empty() {
        let mut cmd = crate::workspace::simulator_bin(&root, "sim", false);
        if args.native {
            build_native(&mut cmd)?;
        }
        for s in &args.scenarios {
            // Paths given relative to the caller's directory stay valid from the workspace root.
            let p = Path::new(s);
            if p.exists() {
                let abs = std::fs::canonicalize(p)
                    .with_context(|| format!("{s}: cannot resolve scenario path"))?;
                cmd.arg(abs);
            } else {
                cmd.arg(s);
            }
        }
        for n in &names {
            cmd.arg("--robot").arg(n);
        }
        cmd.arg("--scenarios-dir").arg(root.join("scenarios"));
        cmd.args(common_args(&args, &out)?);
        let status = cmd
            .status()
            .context("cannot start cargo run for the simulator")?;
        if !status.success() {
            bail!("simulator failed ({status})");
        }
    }
    for p in paths {
        let yaml = std::fs::canonicalize(p).with_context(|| format!("--robot {p}: cannot read"))?;
        harness::run(&root, &yaml, &common_args(&args, &out)?, args.native)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::native_rustflags;

    #[test]
    fn native_builds_keep_the_callers_rustflags() {
        assert_eq!(native_rustflags(None), "-C target-cpu=native");
        assert_eq!(native_rustflags(Some("  ")), "-C target-cpu=native");
        assert_eq!(
            native_rustflags(Some("-C debuginfo=0")),
            "-C debuginfo=0 -C target-cpu=native"
        );
    }
}
