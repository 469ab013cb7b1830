//! `cargo xtask sim [scenario ...] [--controller ...]`: run the paper's scenarios in the simulator.
//!
//! xtask never links the generated model: it spawns
//! `cargo run --release -p controller --features sim --bin sim -- ...` from the workspace root, so a
//! stale or broken model cannot break the other xtask commands. Results land in `target/sim/<scenario>/`.

use anyhow::{Context, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Command-line arguments of `cargo xtask sim`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario names under scenarios/ (without .yaml) or paths; every scenario when none is given.
    pub scenarios: Vec<String>,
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
}

/// Runs `cargo xtask sim`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let root = crate::workspace::root()?;
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(&root).args([
        "run",
        "--release",
        "-p",
        "controller",
        "--features",
        "sim",
        "--bin",
        "sim",
        "--",
    ]);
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
    for c in &args.controllers {
        cmd.arg("--controller").arg(c);
    }
    if let Some(out) = &args.out {
        let out = if out.is_absolute() {
            out.clone()
        } else {
            std::env::current_dir()?.join(out)
        };
        cmd.arg("--out").arg(out);
    }
    if args.no_plots {
        cmd.arg("--no-plots");
    }
    let status = cmd
        .status()
        .context("cannot start cargo run for the simulator")?;
    if !status.success() {
        bail!("simulator failed ({status})");
    }
    Ok(())
}
