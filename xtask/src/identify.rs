//! `cargo xtask identify --robot NAME --log PATH.csv [--json] [--out FILE.yaml] [--friction]`: fit a
//! robot's base inertial parameters to an identification log.
//!
//! xtask never links the generated model: it spawns
//! `cargo run --release -p controller --features sim --bin identify -- ...` from the workspace root
//! with the paths made absolute, so the binary's standard output (the summary, or with `--json`
//! exactly one JSON object) and its exit status are the command's. The method is in
//! docs/identification.md.

use anyhow::{Context, bail};
use std::path::{Path, PathBuf};

/// Command-line arguments of `cargo xtask identify`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Robot module (generated with `parameters: symbolic`).
    #[arg(long)]
    pub robot: String,
    /// The identification log (`target/sim/<scenario>/identification_<run>.csv`).
    #[arg(long)]
    pub log: PathBuf,
    /// Print exactly one JSON object instead of the summary.
    #[arg(long)]
    pub json: bool,
    /// Write the fitted parameters to this file (for a scenario's `nominal_params_file:` or
    /// `cargo xtask sim --nominal-params`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Fit joint friction (Coulomb and viscous) too; on whenever the log's plant has friction.
    #[arg(long)]
    pub friction: bool,
    /// Further options of the identify binary (`--cutoff HZ`, `--decimate N`, `--trim S`,
    /// `--validation-fraction F`, `--nominal FILE`, `--numeric-regressor`), after `--`.
    #[arg(last = true)]
    pub rest: Vec<String>,
}

/// `p` made absolute against the caller's directory.
fn absolute(p: &Path) -> anyhow::Result<PathBuf> {
    Ok(if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir()?.join(p)
    })
}

/// Runs `cargo xtask identify`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let root = crate::workspace::root()?;
    let log = absolute(&args.log)?;
    if !log.is_file() {
        bail!("--log {}: no such file", args.log.display());
    }
    let mut cmd = crate::workspace::simulator_bin(&root, "identify", true);
    cmd.args(["--robot", &args.robot]);
    cmd.arg("--log").arg(&log);
    if let Some(o) = &args.out {
        cmd.arg("--out").arg(absolute(o)?);
    }
    if args.json {
        cmd.arg("--json");
    }
    if args.friction {
        cmd.arg("--friction");
    }
    let mut rest = args.rest.iter();
    while let Some(a) = rest.next() {
        cmd.arg(a);
        // A file given to the binary is resolved here, where the caller's directory is known.
        if a == "--nominal"
            && let Some(p) = rest.next()
        {
            cmd.arg(absolute(Path::new(p))?);
        }
    }
    let status = cmd
        .status()
        .context("cannot start cargo run for the identify binary")?;
    if !status.success() {
        bail!("identify failed ({status})");
    }
    Ok(())
}
